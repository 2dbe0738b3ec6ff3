"""HPG (weighted per-decision hindsight policy gradient) and GCPG (goal-conditional policy gradient)."""

from __future__ import annotations

from typing import Any

import torch as th
from stable_baselines3.common.type_aliases import GymEnv, Schedule

from sb3_hindsight.common import hindsight
from sb3_hindsight.common.base import (
    HindsightAlgorithm,
    check_discount,
    check_pursued_goal_weight,
    relative_goal_network,
)
from sb3_hindsight.common.episode_buffer import HindsightData
from sb3_hindsight.common.policies import GoalConditionedPolicy


class _PolicyGradient(HindsightAlgorithm):
    """Shared wiring of the policy-gradient family: an optional value baseline of (state, goal, time step)."""

    def __init__(
        self,
        policy: str | type[GoalConditionedPolicy],
        env: GymEnv | str,
        learning_rate: float | Schedule = 5e-4,
        batch_size: int = 2,
        baseline: bool = False,
        baseline_learning_rate: float = 1e-5,
        gamma: float = 1.0,
        **kwargs: Any,
    ) -> None:
        check_discount(gamma)
        self.baseline = baseline
        self.baseline_learning_rate = baseline_learning_rate
        super().__init__(
            policy,
            env,
            learning_rate=learning_rate,
            batch_size=batch_size,
            critic_learning_rate=baseline_learning_rate,
            **kwargs,
        )
        self.gamma = gamma  # after SB3's constructor, which sets its own

    def _critic_kind(self) -> str | None:
        return "value" if self.baseline else None

    def _fit_baseline(self, data: HindsightData) -> float:
        """One Adam step of the value baseline on the original goals, TD(0) target ``r + V(s')`` (as the original code)."""
        assert self.policy.critic_optimizer is not None
        values = self.policy.critic_values(data.observations, data.desired_goals.unsqueeze(1))[:, 0, :, 0]
        targets = hindsight.td_targets(data.rewards, values[:, 1:], data.action_mask, gamma=self.gamma)
        mask = data.action_mask.to(values.dtype)
        loss = (((values[:, :-1] - targets) * mask) ** 2).sum() / mask.sum().clamp(min=1.0)
        return self._step(loss, self.policy.critic_optimizer, "baseline loss")


class HPG(_PolicyGradient):
    """
    Hindsight policy gradient (Rauber et al., 2019; thesis section 3.2), with an optional value baseline (HPG+B).

    Every episode of a batch is evaluated on every hindsight goal (the goals achieved in the batch); the
    reward that follows each action is weighted by the per-decision importance ratio of the goal against
    the goal the episode pursued, normalised over the batch's episodes (eq. 3.6). ``baseline=True``
    subtracts ``w * b(s_t, g, t)`` (eq. 3.4-3.5), with ``b`` fit on the original goals by TD(0).

    The defaults are the settings that learn from random starts and fixed goals (:doc:`/guide/struggles`), which
    also beat the thesis's tuned settings on its four tasks at equal episodes: batch size 4, policy rate 3e-4,
    ``pursued_goal_weight=1``, and a policy of ReLU units with PyTorch's init that sees the goal relative to the
    achieved goal (``policy_kwargs=dict(activation_fn=nn.ReLU, weight_init="default", relative_goal=True,
    raw_goal=False)``). With a baseline: baseline rate 1e-5 and the original code's probability floor
    (``probability_floor=1e-12``; without it HPG+B collapses after learning on empty room, 13.87 against 19.81). The
    thesis's settings (batch size 2, rate 1e-3, tanh units with weights of std 0.01 and the raw goal) are what the
    shipped configs of the reproduction state.

    :param policy: policy alias or class.
    :param env: GoalEnv (VecEnv, env or env id).
    :param learning_rate: policy learning rate.
    :param batch_size: episodes per training step.
    :param baseline: use a value baseline (HPG+B).
    :param baseline_learning_rate: learning rate of the baseline.
    :param max_active_goals: hindsight goals sampled per episode (``None``: all achieved goals of the batch).
    :param weighted: weighted importance sampling (normalise over episodes); ``False``: ordinary.
    :param per_decision: per-decision ratios (eq. 3.2/3.6); ``False``: whole-trajectory ratios (eq. 3.1).
    :param importance_weights: ``False`` gives the thesis ablation without importance weights.
    :param pursued_goal_weight: the weight of the goals the episodes pursued, as a share of all hindsight goals
        together: the loss adds GCPG's on-policy term of each episode's own goal (eq. 2.43, with the baseline if
        any) times this weight times the number of hindsight goals. Eq. 3.6 weighs every achieved goal alike, as if
        the goal distribution were uniform over them; where it is not (SB3's ``BitFlippingEnv`` always pursues all
        ones), the goals that matter get a vanishing share of the gradient. 0 is eq. 3.6.
    :param gamma: discount factor of the returns, ``sum_{t' >= t} gamma^(t' - t) r_{t'+1}``, and of the baseline's
        TD target (the importance weights stay as they are). 1 is the thesis's undiscounted return, under which a goal
        reached by a detour earns as much as one reached directly.
    :param kwargs: the rest of :class:`~sb3_hindsight.common.base.HindsightAlgorithm`'s parameters.
    """

    def __init__(
        self,
        policy: str | type[GoalConditionedPolicy],
        env: GymEnv | str,
        learning_rate: float | Schedule = 3e-4,
        batch_size: int = 4,
        baseline: bool = False,
        baseline_learning_rate: float = 1e-5,
        max_active_goals: int | None = None,
        weighted: bool = True,
        per_decision: bool = True,
        importance_weights: bool = True,
        pursued_goal_weight: float = 1.0,
        gamma: float = 0.9,
        **kwargs: Any,
    ) -> None:
        self.pursued_goal_weight = check_pursued_goal_weight(pursued_goal_weight)
        self.weighted = weighted
        self.per_decision = per_decision
        self.importance_weights = importance_weights
        super().__init__(
            policy,
            env,
            learning_rate=learning_rate,
            batch_size=batch_size,
            baseline=baseline,
            baseline_learning_rate=baseline_learning_rate,
            max_active_goals=max_active_goals,
            gamma=gamma,
            **kwargs,
        )

    def _default_policy_kwargs(self, policy_kwargs: dict[str, Any], continuous: bool) -> dict[str, Any]:
        return {**super()._default_policy_kwargs(policy_kwargs, continuous), **relative_goal_network(policy_kwargs)}

    def _default_probability_floor(self) -> float:
        return 1e-12 if self.baseline else 0.0

    def _update(self, data: HindsightData) -> dict[str, float]:
        n_goals = data.goals.shape[0]
        goals = data.goals_per_episode()
        all_log_probs = self.policy.goal_log_probs(data.states, goals, data.actions, data.action_mask)
        log_probs, original_log_probs = all_log_probs[:, :n_goals], all_log_probs[:, n_goals]
        weights = hindsight.hindsight_weights(
            log_probs, original_log_probs, data.action_mask, self.weighted, self.per_decision, self.importance_weights
        )
        if not self.weighted:
            self._refuse_overflow(weights, "ordinary importance weights (weighted=False)", "weighted=True")
        stats = {}
        values = original_values = None
        if self.baseline:
            # the pursued goals' values only where their term is added
            valued_goals = goals if self.pursued_goal_weight > 0 else goals[:, :n_goals]
            with th.no_grad():
                all_values = self.policy.critic_values(data.states, valued_goals)[..., 0]
            values = all_values[:, :n_goals]
            original_values = all_values[:, n_goals] if self.pursued_goal_weight > 0 else None
            stats["baseline_loss"] = self._fit_baseline(data)
        returns = hindsight.hpg_return_term(weights, data.goal_rewards, data.goal_alive, values, self.gamma)
        loss = hindsight.policy_gradient_loss(log_probs, returns, data.goal_alive)
        if self.pursued_goal_weight > 0:
            original_returns = hindsight.gcpg_return_term(data.rewards, data.action_mask, original_values, self.gamma)
            original_loss = hindsight.policy_gradient_loss(original_log_probs, original_returns, data.action_mask)
            loss = loss + self.pursued_goal_weight * max(n_goals, 1) * original_loss
        stats["policy_loss"] = self._step(loss, self.policy.optimizer, "policy loss")
        stats["effective_sample_size"] = float(hindsight.effective_sample_size(weights, data.action_mask))
        stats.update(self.weight_statistics(log_probs, original_log_probs, weights, data))
        return stats


class GCPG(_PolicyGradient):
    """
    Goal-conditional policy gradient (thesis eq. 2.43), optionally with a value baseline (GCPG+B, eq. 2.44).

    The same estimator as :class:`HPG` without hindsight: only the goal each episode pursued. The defaults are the
    searches' best on bit flipping 8 (policy rate 5e-4; empty room's 1e-4 is within the seeds' spread of it) and, for
    GCPG+B, empty room's baseline rate 1e-5 (on bit flipping 8 every GCPG+B setting fails alike).

    :param policy: policy alias or class.
    :param env: GoalEnv (VecEnv, env or env id).
    :param learning_rate: policy learning rate.
    :param batch_size: episodes per training step.
    :param baseline: use a value baseline (GCPG+B).
    :param baseline_learning_rate: learning rate of the baseline.
    :param gamma: discount factor of the returns and of the baseline's TD target (1: eq. 2.43's undiscounted return).
    :param kwargs: the rest of :class:`~sb3_hindsight.common.base.HindsightAlgorithm`'s parameters.
    """

    hindsight = False

    def _update(self, data: HindsightData) -> dict[str, float]:
        original_goals = data.desired_goals.unsqueeze(1)
        log_probs = self.policy.goal_log_probs(data.states, original_goals, data.actions, data.action_mask)[:, 0]
        stats = {}
        values = None
        if self.baseline:
            with th.no_grad():
                values = self.policy.critic_values(data.states, data.desired_goals.unsqueeze(1))[:, 0, :, 0]
            stats["baseline_loss"] = self._fit_baseline(data)
        returns = hindsight.gcpg_return_term(data.rewards, data.action_mask, values, self.gamma)
        loss = hindsight.policy_gradient_loss(log_probs, returns, data.action_mask)
        stats["policy_loss"] = self._step(loss, self.policy.optimizer, "policy loss")
        return stats
