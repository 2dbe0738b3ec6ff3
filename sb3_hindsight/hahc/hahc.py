"""HAHC: the hindsight actor with a hindsight critic (thesis 3.4)."""

from __future__ import annotations

from typing import Any

from stable_baselines3.common.type_aliases import GymEnv, Schedule

from sb3_hindsight.common.actor_critic import ActorCritic, Critic, ExpectedSarsaCritic, HindsightMonteCarloCritic
from sb3_hindsight.common.policies import GoalConditionedPolicy


class HAHC(ActorCritic):
    """
    Hindsight actor hindsight critic (thesis 3.4): the actor of :class:`~sb3_hindsight.HAC`, with a critic that is
    fit in hindsight on every hindsight goal of the batch as well as on the original goals, by off-policy
    policy evaluation. Every critic target is computed batched over (episode, goal, step):

    - ``critic="mc"`` (HAHC_MCCRITIC): a state-value critic regressed on weighted per-decision importance
      sampling estimates of the return (eq. 3.10, see
      :func:`~sb3_hindsight.common.hindsight.hindsight_value_targets` for the index translation and the
      normalisation). For the original goals every ratio is 1 and the target is the empirical return.
    - ``critic="expected_sarsa"`` (HAHC_BCRITIC): an action-value critic ``Q(s, a, g, t)`` (one output per
      action) trained by goal-conditional Expected SARSA (eq. 3.12), target
      ``r_{t+1}(g) + sum_a pi(a|s_{t+1},g) Q(s_{t+1}, a, g, t+1)`` (0 after the relabelled episode's last
      action); the actor's ``V(s, g) = sum_a pi(a|s,g) Q(s, a, g)`` (eq. 3.13).

    The critic sees the 1-based time step of each state, raw by default; ``policy_kwargs=dict(time_scale=1 /
    horizon)`` feeds it normalised to ``(0, 1]``. Logged as :class:`~sb3_hindsight.HAC` (the explained variance
    is that of the critic's predictions -- ``V`` or ``Q(s_t, a_t)`` -- against their targets).

    The defaults are the best settings the searches found on bit flipping 8 and empty room at batch size 2
    (``benchmarks/results/RESULTS.md``): policy rate 1e-3 and critic rate 1e-6 (bit flipping 8's best for
    ``expected_sarsa``; for ``mc`` 1e-7 scores 4.60 against 4.50, within the seeds' spread, as on empty room).

    :param policy: policy alias or class.
    :param env: GoalEnv (VecEnv, env or env id).
    :param learning_rate: policy learning rate.
    :param batch_size: episodes per training step.
    :param critic: ``"mc"`` (Monte-Carlo, importance sampling) or ``"expected_sarsa"`` (bootstrapped).
    :param critic_learning_rate: learning rate of the critic. The thesis searched it down to ``1e-7`` (range R3);
        at such rates the critic stays near its initial, almost-zero output and the actor's factor is close to
        ``w * r_{t+1}(g)``.
    :param critic_steps: critic Adam steps per batch (default 1, as the thesis).
    :param max_active_goals: hindsight goals sampled per episode (``None``: all achieved goals of the batch).
    :param bootstrap_cut_short: as :class:`~sb3_hindsight.HAC`'s, for the actor's advantages and every critic target
        (the Monte-Carlo targets end a cut-short relabelled episode with the critic's value of its last state).
    :param include_pursued_goals: as :class:`~sb3_hindsight.HAC`'s (the critic is fit on that goal set too).
    :param correct_first_action: Monte-Carlo critic only. ``False`` (the thesis's eq. 3.10): the ratios weighting
        the rewards that follow state ``s_t`` start at ``a_{t+1}``, so ``s_t``'s own action is not corrected and
        the target estimates ``sum_a pi(a|s_t,g_i) Q(s_t,a,g)``. ``True``: they start at ``a_t``, and the target
        estimates ``V(s_t, g)`` of the policy itself.
    :param weighted_critic_targets: Monte-Carlo critic only. ``True`` (eq. 3.10): weighted importance sampling, the
        ratios normalised over the episodes of the batch. ``False``: ordinary per-decision importance sampling,
        whose target is unbiased for each episode's own state.
    :param kwargs: the rest of :class:`~sb3_hindsight.common.base.HindsightAlgorithm`'s parameters.
    """

    critic_classes = {"mc": HindsightMonteCarloCritic, "expected_sarsa": ExpectedSarsaCritic}

    def __init__(
        self,
        policy: str | type[GoalConditionedPolicy],
        env: GymEnv | str,
        learning_rate: float | Schedule = 1e-3,
        batch_size: int = 2,
        critic: str = "mc",
        critic_learning_rate: float = 1e-6,
        critic_steps: int = 1,
        max_active_goals: int | None = None,
        bootstrap_cut_short: bool = True,
        include_pursued_goals: bool = True,
        correct_first_action: bool = False,
        weighted_critic_targets: bool = True,
        **kwargs: Any,
    ) -> None:
        self.correct_first_action = correct_first_action
        self.weighted_critic_targets = weighted_critic_targets
        super().__init__(
            policy,
            env,
            learning_rate=learning_rate,
            batch_size=batch_size,
            critic=critic,
            critic_learning_rate=critic_learning_rate,
            critic_steps=critic_steps,
            max_active_goals=max_active_goals,
            bootstrap_cut_short=bootstrap_cut_short,
            include_pursued_goals=include_pursued_goals,
            **kwargs,
        )

    def _make_critic(self) -> Critic:
        critic_class = self.critic_classes[self.critic]
        if issubclass(critic_class, HindsightMonteCarloCritic):  # the options are the Monte-Carlo critic's
            return critic_class(self.correct_first_action, self.weighted_critic_targets)
        return critic_class()
