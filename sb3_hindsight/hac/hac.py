"""HAC: the hindsight actor-critic (thesis 3.3), and the actor-critic wiring it shares with HAHC."""

from __future__ import annotations

from typing import Any, ClassVar

import torch as th
from stable_baselines3.common.type_aliases import GymEnv, Schedule
from stable_baselines3.common.utils import explained_variance

from sb3_hindsight.common import hindsight
from sb3_hindsight.common.base import HindsightAlgorithm
from sb3_hindsight.common.episode_buffer import HindsightData
from sb3_hindsight.common.policies import GoalConditionedPolicy


class _ActorCritic(HindsightAlgorithm):
    """
    Shared wiring of HAC and HAHC: the hindsight advantage actor (eq. 3.8-3.9) and a goal-conditional critic.

    One training step per batch: the goals ``[E, G + 1, D]`` (the batch's hindsight goals, then each episode's
    original goal) go through one policy forward; the critic's values of the hindsight goals are taken *before*
    the critic is fit, the critic takes ``critic_steps`` Adam steps, then the actor takes one.

    Subclasses say which goals the critic is fit on (:attr:`hindsight_critic`), which critics they offer
    (:attr:`critic_choices`) and how the critic's targets are made (:meth:`_critic_loss`).

    :param policy: policy alias or class.
    :param env: GoalEnv (VecEnv, env or env id).
    :param learning_rate: policy learning rate.
    :param batch_size: episodes per training step.
    :param critic: which critic (see the subclass).
    :param critic_learning_rate: learning rate of the critic.
    :param critic_steps: critic Adam steps per batch (1 in the thesis); the bootstrapped targets are recomputed
        with the updated critic before every step.
    :param max_active_goals: hindsight goals sampled per episode (``None``: all achieved goals of the batch).
    :param bootstrap_cut_short: where a relabelled episode's data stops before its goal was achieved because the
        episode ended at the goal it pursued, the advantages and targets bootstrap the value of the state the data
        stops in (``False``: the thesis's rule, 0 after every episode's last state).
    :param include_pursued_goals: the actor's goal set holds the goals the episodes pursued as well as the achieved
        ones: with a critic, the advantage of an unreached goal is not 0 (``False``: achieved goals only, the thesis's
        goal set).
    :param kwargs: the rest of :class:`~sb3_hindsight.common.base.HindsightAlgorithm`'s parameters.
    """

    critic_choices: ClassVar[tuple[str, ...]] = ()
    hindsight_critic: ClassVar[bool] = False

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
        **kwargs: Any,
    ) -> None:
        if critic not in self.critic_choices:
            raise ValueError(f"Unknown critic {critic!r} for {type(self).__name__}: use one of {self.critic_choices}.")
        if int(critic_steps) != critic_steps or critic_steps < 1:
            raise ValueError(f"critic_steps must be a positive integer, got {critic_steps}.")
        self.critic = critic
        self.critic_steps = int(critic_steps)
        self.bootstrap_cut_short = bootstrap_cut_short
        self.include_pursued_goals = include_pursued_goals
        super().__init__(
            policy,
            env,
            learning_rate=learning_rate,
            batch_size=batch_size,
            max_active_goals=max_active_goals,
            critic_learning_rate=critic_learning_rate,
            **kwargs,
        )

    def _critic_kind(self) -> str | None:
        return "value"

    # ----------------------------------------------------------------- pieces
    def _policy_log_probs(self, data: HindsightData, goals: th.Tensor) -> tuple[th.Tensor, th.Tensor | None]:
        """
        ``log pi(a_t | s_t, g)`` for every goal, and ``pi(. | s_t, g)`` of every state when the critic needs it.

        :param data: the batch.
        :param goals: ``[E, G', D]``.
        :return: ``[E, G', T]`` log-probabilities (with gradient) and ``[E, G', T + 1, n_actions]`` probabilities
            (without) or ``None``.
        """
        return self.policy.goal_log_probs(data.states, goals, data.actions, data.action_mask), None

    def _state_values(self, critic_out: th.Tensor, probs: th.Tensor | None) -> th.Tensor:
        """``V(s_t, g, t)`` ``[E, G', T + 1]`` from the critic's output ``[E, G', T + 1, n_out]``."""
        return critic_out[..., 0]

    def _bootstrap(self, data: HindsightData) -> th.Tensor | None:
        """``[E, G, T]`` the last actions whose next state's value is bootstrapped, or ``None`` (the thesis's rule)."""
        return data.goal_bootstrap if self.bootstrap_cut_short else None

    def _critic_data(self, data: HindsightData, goals: th.Tensor) -> tuple[th.Tensor, th.Tensor, th.Tensor, th.Tensor | None]:
        """
        The goals the critic is fit on, with their rewards, relabelled-episode masks and bootstrap slots.

        :param data: the batch.
        :param goals: ``[E, G + 1, D]`` hindsight goals then original goals.
        :return: goals ``[E, G', D]``, rewards ``[E, G', T]``, alive ``[E, G', T]`` and bootstrap ``[E, G', T]`` or
            ``None`` (an episode is never cut short under the goal it pursued).
        """
        rewards, alive = data.rewards.unsqueeze(1), data.action_mask.unsqueeze(1)
        if not self.hindsight_critic:
            return goals[:, -1:], rewards, alive, None
        bootstrap = self._bootstrap(data)
        if bootstrap is not None:
            bootstrap = th.cat([bootstrap, th.zeros_like(alive)], dim=1)
        return goals, th.cat([data.goal_rewards, rewards], dim=1), th.cat([data.goal_alive, alive], dim=1), bootstrap

    def _critic_loss(
        self,
        data: HindsightData,
        critic_out: th.Tensor,
        rewards: th.Tensor,
        alive: th.Tensor,
        bootstrap: th.Tensor | None,
        log_probs: th.Tensor,
        probs: th.Tensor | None,
    ) -> tuple[th.Tensor, th.Tensor, th.Tensor]:
        """
        The critic's predictions, targets and mask on its goals.

        :param data: the batch.
        :param critic_out: ``[E, G', T + 1, n_out]`` critic output (with gradient).
        :param rewards: ``[E, G', T]``.
        :param alive: ``[E, G', T]``.
        :param bootstrap: ``[E, G', T]`` last actions of cut-short relabelled episodes, or ``None``.
        :param log_probs: ``[E, G', T]`` ``log pi(a_t | s_t, g)`` of the critic's goals (no gradient).
        :param probs: ``[E, G', T + 1, n_actions]`` or ``None``.
        :return: predictions ``[E, G', T]`` (with gradient), targets and mask of the same shape.
        """
        raise NotImplementedError

    def _fit_critic(self, data: HindsightData, goals: th.Tensor, log_probs: th.Tensor, probs: th.Tensor | None) -> dict:
        """``critic_steps`` Adam steps of the critic; the statistics are those of the first (pre-update) step."""
        assert self.policy.critic_optimizer is not None
        critic_goals, rewards, alive, bootstrap = self._critic_data(data, goals)
        if not self.hindsight_critic:
            log_probs = log_probs[:, -1:]
            probs = None if probs is None else probs[:, -1:]
        log_probs = log_probs.detach()
        stats: dict[str, float] = {}
        for step in range(self.critic_steps):
            critic_out = self.policy.critic_values(data.observations, critic_goals)
            predictions, targets, mask = self._critic_loss(data, critic_out, rewards, alive, bootstrap, log_probs, probs)
            loss = hindsight.critic_regression_loss(predictions, targets, mask)
            value = self._step(loss, self.policy.critic_optimizer, "critic loss")
            if step == 0:
                stats["critic_loss"] = value
                mask = mask.expand_as(predictions)
                if bool(mask.any()):
                    y_pred = predictions.detach()[mask].cpu().numpy()
                    y_true = targets.detach()[mask].cpu().numpy()
                    stats["explained_variance"] = float(explained_variance(y_pred, y_true))
                else:
                    stats["explained_variance"] = float("nan")
        return stats

    # ----------------------------------------------------------------- update
    def _update(self, data: HindsightData) -> dict[str, float]:
        n_goals = data.goals.shape[0]
        goals = data.goals_per_episode()
        all_log_probs, probs = self._policy_log_probs(data, goals)
        log_probs, original_log_probs = all_log_probs[:, :n_goals], all_log_probs[:, n_goals]
        weights = hindsight.hindsight_weights(log_probs, original_log_probs, data.action_mask)
        # The advantage uses the critic as it was before this batch's critic steps.
        with th.no_grad():
            critic_out = self.policy.critic_values(data.observations, goals[:, :n_goals])
            values = self._state_values(critic_out, None if probs is None else probs[:, :n_goals])
        advantages = hindsight.td_advantages(data.goal_rewards, values, data.goal_alive, self._bootstrap(data))
        stats = self._fit_critic(data, goals, all_log_probs, probs)
        terms = hindsight.hac_advantage_term(weights, advantages, data.goal_alive)
        loss = hindsight.policy_gradient_loss(log_probs, terms, data.goal_alive)
        stats["policy_loss"] = self._step(loss, self.policy.optimizer, "policy loss")
        n_alive = data.goal_alive.sum()
        stats["advantage"] = float(advantages.sum() / n_alive) if int(n_alive) > 0 else 0.0
        # Where the actor's signal comes from: the actions whose relabelled reward is non-zero, or the critic alone.
        rewarded = data.goal_rewards != 0
        stats["rewarded_term"] = float(terms.detach()[rewarded].sum())
        stats["unrewarded_term"] = float(terms.detach()[~rewarded].sum())
        stats["effective_sample_size"] = float(hindsight.effective_sample_size(weights, data.action_mask))
        return stats


class HAC(_ActorCritic):
    """
    Hindsight actor-critic (thesis 3.3): the advantage formulation of the hindsight policy gradient.

    The factor of ``grad log pi(a_t|s_t,g)`` for every hindsight goal ``g`` is the weighted per-decision
    importance weight of ``a_t`` (ratio product over ``a_0 .. a_t``, normalised over the batch's episodes, as
    in :class:`~sb3_hindsight.HPG`) times the one-step advantage ``r_{t+1}(g) + V(s_{t+1},g,t+1) - V(s_t,g,t)``
    (eq. 3.8-3.9; ``V(s_{t+1}) = 0`` after the relabelled episode's last action). The state-value critic of
    (state, goal, time step) is fit on the original goals only:

    - ``critic="mc"`` (HAC_MCCRITIC): regression on the empirical return-to-go;
    - ``critic="td"`` (HAC_BCRITIC): TD(0), target ``r_{t+1} + V(s_{t+1})`` (0 after the last state).

    The critic sees the 1-based time step of each state, raw by default; ``policy_kwargs=dict(time_scale=1 /
    horizon)`` feeds it normalised to ``(0, 1]``.

    The defaults are the best settings the searches found on bit flipping 8 and empty room at batch size 2
    (``benchmarks/results/RESULTS.md``): policy rate 1e-3 and critic rate 1e-6 (bit flipping 8: HAC_MC 4.55, HAC_B
    4.57, against 3.40 and 3.04 at the thesis grid's best, 5e-4 / 1e-5).

    Logged: ``train/policy_loss``, ``train/critic_loss``, ``train/explained_variance`` (critic predictions
    against their targets before the step), ``train/advantage`` (mean over the relabelled actions),
    ``train/rewarded_term`` / ``train/unrewarded_term`` (the batch's sums of the actor's factor ``w * A`` over the
    actions whose relabelled reward is non-zero / zero) and ``train/effective_sample_size`` (of the importance
    weights).

    :param policy: policy alias or class.
    :param env: GoalEnv (VecEnv, env or env id).
    :param learning_rate: policy learning rate.
    :param batch_size: episodes per training step.
    :param critic: ``"mc"`` (Monte-Carlo) or ``"td"`` (bootstrapped).
    :param critic_learning_rate: learning rate of the critic.
    :param critic_steps: critic Adam steps per batch (default 1, as the thesis).
    :param max_active_goals: hindsight goals sampled per episode (``None``: all achieved goals of the batch).
    :param bootstrap_cut_short: ``True``: where a relabelled episode's data stops before its goal was achieved because
        the episode ended at the goal it pursued, the advantage bootstraps ``V`` of the state the data stops in;
        ``False``: the thesis's rule, ``V = 0`` after every episode's last state.
    :param include_pursued_goals: ``True``: the actor's goal set holds the goals the episodes pursued as well as the
        achieved ones (with a critic an unreached goal's advantage is not 0); ``False``: achieved goals only, as the
        thesis.
    :param kwargs: the rest of :class:`~sb3_hindsight.common.base.HindsightAlgorithm`'s parameters.
    """

    critic_choices = ("mc", "td")

    def _critic_loss(
        self,
        data: HindsightData,
        critic_out: th.Tensor,
        rewards: th.Tensor,
        alive: th.Tensor,
        bootstrap: th.Tensor | None,
        log_probs: th.Tensor,
        probs: th.Tensor | None,
    ) -> tuple[th.Tensor, th.Tensor, th.Tensor]:
        values = critic_out[..., 0]  # [E, 1, T + 1]: the original goals, never cut short
        if self.critic == "mc":
            targets = hindsight.returns_to_go(rewards) * alive
        else:
            targets = hindsight.td_targets(rewards, values[..., 1:].detach(), alive)
        return values[..., :-1], targets, alive
