"""The actor-critic that HAC and HAHC share: the hindsight advantage actor, and the critic kinds it can be wired to.

A critic kind (:class:`Critic`) says what its network outputs, which state values the actor takes from them, which
goals it is fit on and what it regresses on; the targets themselves are the pure functions of
:mod:`sb3_hindsight.common.hindsight`. An algorithm names its kinds in :attr:`ActorCritic.critic_classes`, and its
``critic`` option picks one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import torch as th
from gymnasium import spaces
from stable_baselines3.common.type_aliases import GymEnv, Schedule
from stable_baselines3.common.utils import explained_variance

from sb3_hindsight.common import hindsight
from sb3_hindsight.common.base import HindsightAlgorithm
from sb3_hindsight.common.episode_buffer import HindsightData
from sb3_hindsight.common.policies import GoalConditionedPolicy


@dataclass
class CriticBatch:
    """
    What a critic is fit on: a batch under the critic's goals ``G'`` (the original goals, or the hindsight goals then
    the original ones).

    :param rewards: ``[E, G', T]`` reward after each action.
    :param alive: ``[E, G', T]`` actions of the (relabelled) episodes.
    :param bootstrap: ``[E, G', T]`` last actions of cut-short relabelled episodes, or ``None``.
    :param log_probs: ``[E, G', T]`` ``log pi(a_t | s_t, g)`` (no gradient).
    :param original_log_probs: ``[E, T]`` ``log pi(a_t | s_t, g_i)`` of the goals the episodes pursued (no gradient).
    :param probs: ``[E, G', T + 1, n_actions]`` ``pi(. | s_t, g)`` of every state, or ``None`` (see
        :attr:`Critic.needs_probs`).
    :param actions: ``[E, T]`` action indices.
    :param action_mask: ``[E, T]`` real actions.
    """

    rewards: th.Tensor
    alive: th.Tensor
    bootstrap: th.Tensor | None
    log_probs: th.Tensor
    original_log_probs: th.Tensor
    probs: th.Tensor | None
    actions: th.Tensor
    action_mask: th.Tensor


class Critic:
    """
    A kind of goal-conditional critic of ``(state, goal, time step)``, by default a state-value critic ``V``.

    The critic's outputs ``critic_out`` are ``[E, G', T + 1, n_out]``, one slot per state.
    """

    #: the critic network the policy carries: ``"value"`` (one output) or ``"q"`` (one output per action)
    output: ClassVar[str] = "value"
    #: fit on every hindsight goal of the batch as well as on the original goals (an off-policy estimator), else on the
    #: original goals only, which no episode is cut short under
    fits_hindsight_goals: ClassVar[bool] = False
    #: needs ``pi(. | s_t, g)`` of every state
    needs_probs: ClassVar[bool] = False
    #: ``(what, option)`` where the targets are unbounded: what they are, and the option that bounds them (``None``:
    #: they are bounded)
    unbounded: tuple[str, str] | None = None

    def state_values(self, critic_out: th.Tensor, probs: th.Tensor | None) -> th.Tensor:
        """
        The actor's state values.

        :param critic_out: ``[E, G, T + 1, n_out]``.
        :param probs: ``[E, G, T + 1, n_actions]`` or ``None``.
        :return: ``[E, G, T + 1]`` ``V(s_t, g, t)``.
        """
        return critic_out[..., 0]

    def predictions(self, critic_out: th.Tensor, batch: CriticBatch) -> th.Tensor:
        """
        What the critic regresses: ``V(s_t, g, t)`` of the state before each action.

        :param critic_out: ``[E, G', T + 1, n_out]`` (with gradient).
        :param batch: the critic's batch.
        :return: ``[E, G', T]`` (with gradient).
        """
        return critic_out[..., :-1, 0]

    def targets(self, critic_out: th.Tensor, batch: CriticBatch) -> th.Tensor:
        """
        The regression targets of :meth:`predictions`.

        :param critic_out: ``[E, G', T + 1, n_out]`` (bootstrapped targets use it without gradient).
        :param batch: the critic's batch.
        :return: ``[E, G', T]`` (no gradient; 0 where not alive).
        """
        raise NotImplementedError

    def loss(self, critic_out: th.Tensor, batch: CriticBatch) -> tuple[th.Tensor, th.Tensor, th.Tensor]:
        """
        The mean squared error of the predictions against the targets over the alive slots.

        :param critic_out: ``[E, G', T + 1, n_out]`` (with gradient).
        :param batch: the critic's batch.
        :return: the loss, the predictions ``[E, G', T]`` and the targets ``[E, G', T]``.
        """
        predictions, targets = self.predictions(critic_out, batch), self.targets(critic_out, batch)
        return hindsight.critic_regression_loss(predictions, targets, batch.alive), predictions, targets


class MonteCarloCritic(Critic):
    """State values of the original goals regressed on the empirical return-to-go (HAC_MCCRITIC)."""

    def targets(self, critic_out: th.Tensor, batch: CriticBatch) -> th.Tensor:
        return hindsight.returns_to_go(batch.rewards) * batch.alive


class TDCritic(Critic):
    """State values of the original goals fit by TD(0), target ``r_{t+1} + V(s_{t+1})`` (HAC_BCRITIC)."""

    def targets(self, critic_out: th.Tensor, batch: CriticBatch) -> th.Tensor:
        return hindsight.td_targets(batch.rewards, critic_out[..., 1:, 0].detach(), batch.alive, batch.bootstrap)


class HindsightMonteCarloCritic(Critic):
    """
    State values of every goal regressed on per-decision importance-sampling estimates of the return, weighted by
    default (eq. 3.10, HAHC_MCCRITIC: :func:`~sb3_hindsight.common.hindsight.hindsight_value_targets`); a cut-short
    relabelled episode's return ends with the critic's value of its last state.

    :param correct_first_action: the ratios start at the state's own action (a ``V`` target) instead of the next one.
    :param weighted: normalise the ratios over the episodes of the batch; ``False``: ordinary importance sampling.
    """

    fits_hindsight_goals = True

    def __init__(self, correct_first_action: bool = False, weighted: bool = True) -> None:
        self.correct_first_action = correct_first_action
        self.weighted = weighted
        if not weighted:
            self.unbounded = ("ordinary importance-sampling critic targets", "weighted_critic_targets=True")

    def targets(self, critic_out: th.Tensor, batch: CriticBatch) -> th.Tensor:
        rewards = batch.rewards
        if batch.bootstrap is not None:
            rewards = hindsight.bootstrapped_rewards(rewards, critic_out[..., 1:, 0], batch.bootstrap)
        targets = hindsight.hindsight_value_targets(
            batch.log_probs, batch.original_log_probs, batch.action_mask, rewards, self.correct_first_action, self.weighted
        )
        return targets * batch.alive


class ExpectedSarsaCritic(Critic):
    """
    Action values ``Q(s, a, g, t)`` of every goal fit by goal-conditional Expected SARSA (eq. 3.12, HAHC_BCRITIC:
    :func:`~sb3_hindsight.common.hindsight.expected_sarsa_targets`); the actor's state values are
    ``V(s, g) = sum_a pi(a|s,g) Q(s, a, g)`` (eq. 3.13).
    """

    output = "q"
    fits_hindsight_goals = True
    needs_probs = True

    def state_values(self, critic_out: th.Tensor, probs: th.Tensor | None) -> th.Tensor:
        assert probs is not None
        return hindsight.expected_values(critic_out, probs)

    def predictions(self, critic_out: th.Tensor, batch: CriticBatch) -> th.Tensor:
        return hindsight.taken_action_values(critic_out[..., :-1, :], batch.actions)

    def targets(self, critic_out: th.Tensor, batch: CriticBatch) -> th.Tensor:
        assert batch.probs is not None
        next_q_values, next_probs = critic_out[..., 1:, :].detach(), batch.probs[..., 1:, :]
        return hindsight.expected_sarsa_targets(batch.rewards, next_q_values, next_probs, batch.alive, batch.bootstrap)


class ActorCritic(HindsightAlgorithm):
    """
    The hindsight advantage actor (eq. 3.8-3.9) wired to a goal-conditional critic of one of
    :attr:`critic_classes`.

    One training step per batch: the goals ``[E, G + 1, D]`` (the batch's hindsight goals, then each episode's
    original goal) go through one policy forward; the critic's values of the hindsight goals are taken *before*
    the critic is fit, the critic takes ``critic_steps`` Adam steps, then the actor takes one.

    :param policy: policy alias or class.
    :param env: GoalEnv (VecEnv, env or env id).
    :param learning_rate: policy learning rate.
    :param batch_size: episodes per training step.
    :param critic: the name of the critic's kind, a key of :attr:`critic_classes`.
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

    #: the critic kinds, by the name the ``critic`` option gives
    critic_classes: ClassVar[dict[str, type[Critic]]] = {}
    #: the critic of the ``critic`` option (built with the model)
    critic_estimator: Critic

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
        if critic not in self.critic_classes:
            raise ValueError(f"Unknown critic {critic!r} for {type(self).__name__}: use one of {tuple(self.critic_classes)}.")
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

    def _check_action_space(self, action_space: spaces.Space) -> None:
        if isinstance(action_space, spaces.Box) and self.critic_classes[self.critic].output == "q":
            raise ValueError(
                f"critic={self.critic!r} needs a Discrete action space: its Q(s, a, g) has one output per action and its "
                "targets sum over the actions; use critic='mc' for a Box action space."
            )

    def _make_critic(self) -> Critic:
        """The critic of the ``critic`` option, with the options of its kind."""
        return self.critic_classes[self.critic]()

    def _setup_model(self) -> None:
        # Built here rather than in __init__: a loaded model sets its saved options just before this.
        self.critic_estimator = self._make_critic()
        super()._setup_model()

    def _critic_kind(self) -> str | None:
        return self.critic_estimator.output

    def _excluded_save_params(self) -> list[str]:
        return [*super()._excluded_save_params(), "critic_estimator"]

    # ----------------------------------------------------------------- pieces
    def _policy_log_probs(self, data: HindsightData, goals: th.Tensor) -> tuple[th.Tensor, th.Tensor | None]:
        """
        ``log pi(a_t | s_t, g)`` for every goal, and ``pi(. | s_t, g)`` of every state when the critic needs it.

        :param data: the batch.
        :param goals: ``[E, G', D]``.
        :return: ``[E, G', T]`` log-probabilities (with gradient) and ``[E, G', T + 1, n_actions]`` probabilities
            (without) or ``None``.
        """
        if not self.critic_estimator.needs_probs:
            return self.policy.goal_log_probs(data.states, goals, data.actions, data.action_mask), None
        # One forward over every state, the last included, for pi(. | s_{t+1}, g).
        logits = self.policy.goal_logits(data.observations, goals)
        log_probs = hindsight.taken_action_values(self.policy.action_log_probs(logits[:, :, :-1]), data.actions)
        return log_probs, th.softmax(logits.detach(), dim=-1)

    def _bootstrap(self, data: HindsightData) -> th.Tensor | None:
        """``[E, G, T]`` the last actions whose next state's value is bootstrapped, or ``None`` (the thesis's rule)."""
        return data.goal_bootstrap if self.bootstrap_cut_short else None

    def _critic_batch(
        self, data: HindsightData, goals: th.Tensor, log_probs: th.Tensor, probs: th.Tensor | None
    ) -> tuple[th.Tensor, CriticBatch]:
        """
        The goals the critic is fit on, and its batch under them.

        :param data: the batch.
        :param goals: ``[E, G + 1, D]`` hindsight goals then original goals.
        :param log_probs: ``[E, G + 1, T]`` ``log pi(a_t | s_t, g)`` of those goals.
        :param probs: ``[E, G + 1, T + 1, n_actions]`` or ``None``.
        :return: goals ``[E, G', D]`` and the :class:`CriticBatch`.
        """
        rewards, alive = data.rewards.unsqueeze(1), data.action_mask.unsqueeze(1)
        if self.critic_estimator.fits_hindsight_goals:
            columns = slice(None)
            bootstrap = self._bootstrap(data)
            if bootstrap is not None:  # an episode is never cut short under the goal it pursued
                bootstrap = th.cat([bootstrap, th.zeros_like(alive)], dim=1)
            rewards, alive = th.cat([data.goal_rewards, rewards], dim=1), th.cat([data.goal_alive, alive], dim=1)
        else:
            columns, bootstrap = slice(-1, None), None
        log_probs = log_probs.detach()
        batch = CriticBatch(
            rewards=rewards,
            alive=alive,
            bootstrap=bootstrap,
            log_probs=log_probs[:, columns],
            original_log_probs=log_probs[:, -1],
            probs=None if probs is None else probs[:, columns],
            actions=data.actions,
            action_mask=data.action_mask,
        )
        return goals[:, columns], batch

    def _fit_critic(
        self, data: HindsightData, goals: th.Tensor, log_probs: th.Tensor, probs: th.Tensor | None
    ) -> dict[str, float]:
        """``critic_steps`` Adam steps of the critic; the statistics are those of the first (pre-update) step."""
        assert self.policy.critic_optimizer is not None
        critic = self.critic_estimator
        critic_goals, batch = self._critic_batch(data, goals, log_probs, probs)
        stats: dict[str, float] = {}
        for step in range(self.critic_steps):
            critic_out = self.policy.critic_values(data.observations, critic_goals)
            loss, predictions, targets = critic.loss(critic_out, batch)
            if critic.unbounded is not None:
                self._refuse_overflow(targets, *critic.unbounded)
            value = self._step(loss, self.policy.critic_optimizer, "critic loss")
            if step == 0:
                stats["critic_loss"] = value
                mask = batch.alive.expand_as(predictions)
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
            values = self.critic_estimator.state_values(critic_out, None if probs is None else probs[:, :n_goals])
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
        stats.update(self.weight_statistics(log_probs, original_log_probs, weights, data))
        return stats
