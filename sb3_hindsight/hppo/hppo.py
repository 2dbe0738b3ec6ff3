"""HPPO: hindsight proximal policy optimisation, the clipped surrogate of HPG's weighted per-decision estimator."""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.type_aliases import GymEnv, Schedule
from stable_baselines3.common.utils import FloatSchedule, explained_variance

from sb3_hindsight.common import hindsight
from sb3_hindsight.common.base import (
    HindsightAlgorithm,
    check_discount,
    check_pursued_goal_weight,
    relative_goal_network,
)
from sb3_hindsight.common.episode_buffer import EpisodeBatch, HindsightData
from sb3_hindsight.common.policies import GoalConditionedPolicy

#: how ``n_batch_goals`` goals are drawn from a batch's goal set
GOAL_SELECTIONS = ("uniform", "rare")


class HPPO(HindsightAlgorithm):
    """
    Hindsight PPO: each batch of whole episodes is reused for ``n_epochs`` epochs of minibatches, under PPO's clipped
    surrogate, for every goal at once.

    One batch gives the rows ``(episode i, goal g)`` of its hindsight goals (the goals achieved in the batch) and of
    each episode's pursued goal. Before the epochs, one batched forward stores ``log pi_old(a_t | s_t, g)`` ``[E, G + 1,
    T]``; from it come

    - the hindsight weights of HPG (eq. 3.6: per-decision ratios against the pursued goal, normalised over the
      episodes), fixed during the epochs; a pursued goal's weight is ``pursued_goal_weight`` times the number of
      hindsight goals, as in :class:`~sb3_hindsight.HPG`;
    - the advantages, weighted per-decision GAE (:func:`~sb3_hindsight.common.hindsight.hindsight_gae`) of a
      goal-conditional value ``V(s, g, t)``, or with ``baseline=False`` HPG's own return term;
    - the value targets, V-trace of every goal (:func:`~sb3_hindsight.common.hindsight.vtrace_targets`).

    Each minibatch step takes the clipped surrogate of the ratio ``pi(a_t|s_t,g) / pi_old(a_t|s_t,g)`` under the row's
    own goal, minus ``ent_coef`` times the mean entropy over the rows' actions, and a step of the value on its targets.
    With one epoch of one minibatch, ``normalize_advantage=False`` and no clipping of the gradient, the step is HPG's
    (with ``baseline=False``; with a baseline and ``gae_lambda=0``, HAC's advantage).

    Logged: ``train/policy_loss``, ``train/value_loss``, ``train/entropy``, ``train/approx_kl``,
    ``train/clip_fraction`` (means over the minibatch steps taken), ``train/n_epochs`` (epochs begun before
    ``target_kl`` stopped them), ``train/explained_variance`` and ``train/effective_sample_size``.

    :param policy: policy alias or class.
    :param env: GoalEnv (VecEnv, env or env id).
    :param learning_rate: policy learning rate (or schedule).
    :param batch_size: whole episodes per batch.
    :param n_epochs: passes over each batch.
    :param n_minibatches: minibatches of (episode, goal) rows per epoch.
    :param clip_range: PPO's ``eps`` (or a schedule of the progress remaining).
    :param target_kl: stop the batch's epochs once the approximate KL of a minibatch passes ``1.5 * target_kl``
        (``None``: never).
    :param ent_coef: weight of the entropy bonus, averaged over the active goals' actions.
    :param normalize_advantage: divide the advantages by their root mean square over the batch's actions, and average
        the surrogate over the minibatch's actions (``False``: HPG's scale, the sum over goals and steps averaged over
        episodes). No mean is subtracted: each advantage carries its importance weight.
    :param max_grad_norm: clip the policy's and the value's gradients to this norm (``None``: no clipping).
    :param baseline: advantages from a goal-conditional value ``V(s, g, t)``; ``False``: HPG's return term.
    :param critic_learning_rate: learning rate of the value.
    :param gamma: discount factor.
    :param gae_lambda: GAE's lambda, of the advantages and of the value targets (unused without a baseline).
    :param max_active_goals: hindsight goals sampled per episode (``None``: every achieved goal of the batch).
    :param n_batch_goals: hindsight goals per batch, drawn without replacement from the batch's goal set (``None``:
        all of them). Every epoch goes over all of them, so this bounds an update's cost.
    :param goal_selection: how they are drawn: ``"uniform"``, or ``"rare"``, with a probability inversely proportional
        to the number of batches whose goal set held the goal so far (for goals that recur, such as grid cells; the
        counts are saved with the model).
    :param pursued_goal_weight: the weight of the goals the episodes pursued, as a share of all hindsight goals
        together (as :class:`~sb3_hindsight.HPG`'s).
    :param importance_weights: ``False`` drops the hindsight weights (every weight 1, as HPG's ablation): each
        hindsight goal's relabelled episodes count as if they had pursued it, which biases the estimate but lets an
        episode that reached a goal by a path its policy finds unlikely teach that path.
    :param value_replay: after each batch's epochs, the value also takes one step on each of this many earlier
        batches (their goal columns as relabelled then), on V-trace targets of the current policy from the stored
        log-probabilities of the policy that collected them; the policy stays on-policy. 0: the current batch only.
    :param exploration_epsilon: the batches are collected by ``mu = (1 - epsilon) pi + epsilon / n_actions``: a
        uniformly random action with this probability (per step, as DQN's epsilon-greedy). Every goal's weights,
        the pursued goals' included, are then ratios against ``mu``, so the estimate stays the one of ``pi``.
    :param kwargs: the rest of :class:`~sb3_hindsight.common.base.HindsightAlgorithm`'s parameters.
    """

    def __init__(
        self,
        policy: str | type[GoalConditionedPolicy],
        env: GymEnv | str,
        learning_rate: float | Schedule = 3e-4,
        batch_size: int = 10,
        n_epochs: int = 4,
        n_minibatches: int = 4,
        clip_range: float | Schedule = 0.2,
        target_kl: float | None = None,
        ent_coef: float = 0.0,
        normalize_advantage: bool = True,
        max_grad_norm: float | None = 0.5,
        baseline: bool = True,
        critic_learning_rate: float = 1e-3,
        gamma: float = 0.9,
        gae_lambda: float = 0.95,
        max_active_goals: int | None = None,
        n_batch_goals: int | None = 16,
        goal_selection: str = "uniform",
        pursued_goal_weight: float = 1.0,
        importance_weights: bool = True,
        value_replay: int = 0,
        exploration_epsilon: float = 0.0,
        **kwargs: Any,
    ) -> None:
        if int(value_replay) != value_replay or value_replay < 0:
            raise ValueError(f"value_replay must be a number of batches >= 0, got {value_replay}.")
        if value_replay > 0 and not baseline:
            raise ValueError("value_replay needs a value to train: set baseline=True.")
        if n_batch_goals is not None and (int(n_batch_goals) != n_batch_goals or n_batch_goals < 1):
            raise ValueError(f"n_batch_goals must be None or a positive integer, got {n_batch_goals}.")
        if not 0.0 <= exploration_epsilon < 1.0:
            raise ValueError(f"exploration_epsilon must be in [0, 1), got {exploration_epsilon}.")
        if goal_selection not in GOAL_SELECTIONS:
            raise ValueError(f"Unknown goal_selection {goal_selection!r}: use one of {GOAL_SELECTIONS}.")
        for name, value in (("n_epochs", n_epochs), ("n_minibatches", n_minibatches)):
            if int(value) != value or value < 1:
                raise ValueError(f"{name} must be a positive integer, got {value}.")
        check_discount(gamma)
        if not 0.0 <= gae_lambda <= 1.0:
            raise ValueError(f"gae_lambda must be in [0, 1], got {gae_lambda}.")
        if not callable(clip_range) and not clip_range > 0:
            raise ValueError(f"clip_range must be positive, got {clip_range}.")
        if target_kl is not None and not target_kl > 0:
            raise ValueError(f"target_kl must be None or positive, got {target_kl}.")
        if max_grad_norm is not None and not max_grad_norm > 0:
            raise ValueError(f"max_grad_norm must be None or positive, got {max_grad_norm}.")
        if not (math.isfinite(ent_coef) and ent_coef >= 0):
            raise ValueError(f"ent_coef must be a finite number >= 0, got {ent_coef}.")
        self.n_epochs = int(n_epochs)
        self.n_minibatches = int(n_minibatches)
        self.clip_range = clip_range
        self.target_kl = target_kl
        self.normalize_advantage = normalize_advantage
        self.baseline = baseline
        self.pursued_goal_weight = check_pursued_goal_weight(pursued_goal_weight)
        self.n_batch_goals = None if n_batch_goals is None else int(n_batch_goals)
        self.goal_selection = goal_selection
        self._goal_counts: dict[str, int] = {}
        self.importance_weights = importance_weights
        self.value_replay = int(value_replay)
        self.exploration_epsilon = float(exploration_epsilon)
        self._value_replay: deque[tuple[HindsightData, th.Tensor]] = deque(maxlen=max(self.value_replay, 1))
        super().__init__(
            policy,
            env,
            learning_rate=learning_rate,
            batch_size=batch_size,
            max_active_goals=max_active_goals,
            critic_learning_rate=critic_learning_rate,
            **kwargs,
        )
        # after SB3's constructor, which sets its own
        self.gamma = gamma
        self.gae_lambda = gae_lambda
        self.ent_coef = float(ent_coef)
        self.max_grad_norm = max_grad_norm  # type: ignore[assignment]

    def _critic_kind(self) -> str | None:
        return "value" if self.baseline else None

    def _check_action_space(self, action_space: spaces.Space) -> None:
        if isinstance(action_space, spaces.Box) and self.exploration_epsilon > 0:
            raise ValueError(
                f"exploration_epsilon={self.exploration_epsilon} mixes the policy with uniformly random actions, which a "
                "Box action space has no finite set of; a Gaussian policy explores through its std (log_std_init)."
            )

    def _default_policy_kwargs(self, policy_kwargs: dict[str, Any], continuous: bool) -> dict[str, Any]:
        return {**super()._default_policy_kwargs(policy_kwargs, continuous), **relative_goal_network(policy_kwargs)}

    def _setup_model(self) -> None:
        super()._setup_model()
        self.clip_range_schedule = FloatSchedule(self.clip_range)

    def _excluded_save_params(self) -> list[str]:
        return [*super()._excluded_save_params(), "clip_range_schedule"]

    def _behaviour_sampler(self) -> Callable[[dict[str, np.ndarray]], np.ndarray]:
        sample = super()._behaviour_sampler()
        epsilon, n_actions = self.exploration_epsilon, self.policy.n_actions
        if epsilon == 0.0:
            return sample

        def explore(obs: dict[str, np.ndarray]) -> np.ndarray:
            actions = sample(obs)
            # torch's generator, as the policy's own draws: seeding and saved RNG states cover these too
            uniform = th.rand(len(actions)).numpy() < epsilon
            return np.where(uniform, th.randint(n_actions, (len(actions),)).numpy(), actions)

        return explore

    # ----------------------------------------------------------------- pieces
    def _select_goals(self, batch: EpisodeBatch, goals: np.ndarray) -> np.ndarray:
        probabilities = None
        if self.goal_selection == "rare":
            rows = [goal.tobytes().hex() for goal in goals.reshape(len(goals), -1)]
            for row in rows:
                self._goal_counts[row] = self._goal_counts.get(row, 0) + 1
            # the fewer the batches a goal was achieved in so far, the likelier it is relabelled with
            preference = 1.0 / np.array([self._goal_counts[row] for row in rows], dtype=np.float64)
            probabilities = preference / preference.sum()
        if self.n_batch_goals is None or len(goals) <= self.n_batch_goals:
            return goals
        chosen = self._goal_rng.choice(len(goals), size=self.n_batch_goals, replace=False, p=probabilities)
        return goals[np.sort(chosen)]

    @staticmethod
    def goal_columns(data: HindsightData) -> tuple[th.Tensor, th.Tensor, th.Tensor, th.Tensor]:
        """
        A batch as ``G + 1`` goal columns: its hindsight goals, then each episode's pursued goal.

        :param data: the relabelled batch.
        :return: goals ``[E, G + 1, D]``, rewards, alive and bootstrap flags ``[E, G + 1, T]``.
        """
        pursued_alive = data.action_mask.unsqueeze(1)
        rewards = th.cat([data.goal_rewards, data.rewards.unsqueeze(1)], dim=1)
        alive = th.cat([data.goal_alive, pursued_alive], dim=1)
        bootstrap = th.cat([data.goal_bootstrap, th.zeros_like(pursued_alive)], dim=1)
        return data.goals_per_episode(), rewards, alive, bootstrap

    def _deltas_and_targets(
        self, data: HindsightData, values: th.Tensor, log_probs: th.Tensor, behaviour_log_probs: th.Tensor
    ) -> tuple[th.Tensor, th.Tensor | None]:
        """
        The TD errors and V-trace targets of a batch's goal columns.

        :param data: the batch.
        :param values: ``[E, G + 1, T + 1]`` state values (no gradient flows from them).
        :param log_probs: ``[E, G + 1, T]`` ``log pi(a_t | s_t, g)`` of the policy whose values are wanted.
        :param behaviour_log_probs: ``[E, T]`` ``log mu(a_t | s_t, g_i)`` of the policy that collected the batch.
        :return: TD errors and targets ``[E, G + 1, T]`` (no gradient; no targets without a baseline).
        """
        _, rewards, alive, bootstrap = self.goal_columns(data)
        deltas = hindsight.td_advantages(rewards, values, alive, bootstrap, self.gamma)
        if not self.baseline:
            return deltas, None
        step_log_ratios = log_probs - behaviour_log_probs.unsqueeze(1)
        return deltas, hindsight.vtrace_targets(values, deltas, step_log_ratios, alive, self.gamma, self.gae_lambda)

    def rollout_tensors(self, data: HindsightData) -> dict[str, th.Tensor]:
        """
        What the epochs reuse, computed once from the policy that collected the batch: every ``[E, G + 1, T]`` but the
        goals ``[E, G + 1, D]`` and the values ``[E, G + 1, T + 1]`` (column ``G`` is each episode's pursued goal).

        :param data: the relabelled batch.
        :return: ``goals``, ``alive``, ``old_log_probs``, ``behaviour`` (``[E, T]`` ``log mu(a_t | s_t, g_i)`` of the
            policy that collected the batch), ``weights``, ``advantages``, ``values`` (0 without a baseline) and, with a
            baseline, ``targets``.
        """
        n_goals = data.goals.shape[0]
        goals, _, alive, _ = self.goal_columns(data)
        with th.no_grad():
            old_log_probs = self.policy.goal_log_probs(data.states, goals, data.actions, data.action_mask)
            behaviour = hindsight.epsilon_mixture_log_probs(
                old_log_probs[:, n_goals], self.exploration_epsilon, self.policy.n_actions
            )
            hindsight_weights = hindsight.hindsight_weights(
                old_log_probs[:, :n_goals], behaviour, data.action_mask, importance_weights=self.importance_weights
            )
            # the pursued goals' per-decision ratios against the behaviour, unnormalised as in HPG's on-policy term:
            # exactly 1 where the policy itself collected the batch (epsilon = 0)
            pursued_weights = hindsight.hindsight_weights(
                old_log_probs[:, n_goals:], behaviour, data.action_mask, False, importance_weights=self.importance_weights
            )
            weights = th.cat([hindsight_weights, self.pursued_goal_weight * max(n_goals, 1) * pursued_weights], dim=1)
            if self.baseline:
                values = self.policy.critic_values(data.observations, goals)[..., 0]
            else:
                values = old_log_probs.new_zeros((*alive.shape[:-1], alive.shape[-1] + 1))
            deltas, targets = self._deltas_and_targets(data, values, old_log_probs, behaviour)
            gae_lambda = self.gae_lambda if self.baseline else 1.0
            advantages = hindsight.hindsight_gae(weights, deltas, alive, self.gamma, gae_lambda)
        if self.normalize_advantage and bool(alive.any()):
            advantages = advantages / advantages[alive].square().mean().sqrt().clamp_min(1e-8)
        rollout = {
            "goals": goals,
            "alive": alive,
            "old_log_probs": old_log_probs,
            "behaviour": behaviour,
            "weights": weights,
            "advantages": advantages,
            "values": values,
        }
        if targets is not None:
            rollout["targets"] = targets
        return rollout

    def _replay_value_steps(self) -> list[float]:
        """
        One step of the value on each stored earlier batch, on V-trace targets of the current policy (its ratios
        against the stored behaviour of the goals pursued); returns the losses.
        """
        assert self.policy.critic_optimizer is not None
        losses = []
        for data, behaviour in self._value_replay:
            goals, _, alive, _ = self.goal_columns(data)
            with th.no_grad():
                log_probs = self.policy.goal_log_probs(data.states, goals, data.actions, data.action_mask)
            values = self.policy.critic_values(data.observations, goals)[..., 0]  # one forward: targets and loss
            _, targets = self._deltas_and_targets(data, values, log_probs, behaviour)
            assert targets is not None, "value_replay needs a baseline"
            loss = hindsight.critic_regression_loss(values[..., :-1], targets, alive)
            losses.append(self._step(loss, self.policy.critic_optimizer, "value loss", self.max_grad_norm))
        return losses

    def row_log_probs(
        self, data: HindsightData, goals: th.Tensor, episodes: th.Tensor, columns: th.Tensor
    ) -> tuple[th.Tensor, th.Tensor]:
        """
        ``log pi(a_t | s_t, g)`` and the entropy of ``pi(. | s_t, g)`` of some (episode, goal) rows.

        :param data: the batch.
        :param goals: ``[E, G + 1, D]``.
        :param episodes: ``[M]`` episode of each row.
        :param columns: ``[M]`` goal column of each row.
        :return: two ``[M, T]`` tensors (with gradient).
        """
        states = {key: value[episodes] for key, value in data.states.items()}
        log_probs, entropy = self.policy.evaluate_goal_actions(
            states, goals[episodes, columns].unsqueeze(1), data.actions[episodes]
        )
        return log_probs[:, 0], entropy[:, 0]

    # ----------------------------------------------------------------- update
    def _update(self, data: HindsightData) -> dict[str, float]:
        rollout = self.rollout_tensors(data)
        goals, alive = rollout["goals"], rollout["alive"]
        n_episodes, n_columns = alive.shape[:2]
        clip_range = self.clip_range_schedule(self._current_progress_remaining)
        stats: dict[str, list[float]] = {k: [] for k in ("policy_loss", "value_loss", "entropy", "approx_kl", "clip_fraction")}

        epochs_begun = 0
        for _ in range(self.n_epochs):
            epochs_begun += 1
            stop = False
            order = self._goal_rng.permutation(n_episodes * n_columns)
            for rows in np.array_split(order, min(self.n_minibatches, len(order))):
                rows_t = th.as_tensor(rows, device=alive.device)
                episodes, columns = rows_t // n_columns, rows_t % n_columns
                mask = alive[episodes, columns]
                old_log_probs = rollout["old_log_probs"][episodes, columns]
                log_probs, entropy = self.row_log_probs(data, goals, episodes, columns)
                kl = hindsight.approx_kl(log_probs, old_log_probs, mask)
                if self.target_kl is not None and float(kl) > 1.5 * self.target_kl:
                    stop = True
                    break
                n_actions = int(mask.sum())
                if self.normalize_advantage:
                    scale = 1.0 / max(n_actions, 1)
                else:
                    scale = n_columns / len(rows)  # estimates the whole batch's sum over the E episodes, divided by E
                loss = hindsight.clipped_surrogate_loss(
                    log_probs, old_log_probs, rollout["advantages"][episodes, columns], mask, clip_range, scale
                )
                mean_entropy = entropy[mask].mean() if n_actions > 0 else entropy.new_zeros(())
                stats["policy_loss"].append(
                    self._step(loss - self.ent_coef * mean_entropy, self.policy.optimizer, "policy loss", self.max_grad_norm)
                )
                stats["entropy"].append(float(mean_entropy.detach()))
                stats["approx_kl"].append(float(kl))
                ratio = th.exp(log_probs.detach() - old_log_probs)[mask]
                stats["clip_fraction"].append(float(((ratio - 1.0).abs() > clip_range).float().mean()) if n_actions else 0.0)
                if self.baseline:
                    stats["value_loss"].append(self._fit_value(data, goals, rollout["targets"], mask, episodes, columns))
            if stop:
                break
        if self.value_replay > 0:
            replay_losses = self._replay_value_steps()
            if replay_losses:
                stats["replay_value_loss"] = replay_losses
            self._value_replay.append((data, rollout["behaviour"]))
        logged = {key: float(np.mean(values)) for key, values in stats.items() if values}
        logged["n_epochs"] = float(epochs_begun)
        n_goals = n_columns - 1
        logged["effective_sample_size"] = float(
            hindsight.effective_sample_size(rollout["weights"][:, :n_goals], data.action_mask)
        )
        old_log_probs = rollout["old_log_probs"]
        logged.update(
            self.weight_statistics(old_log_probs[:, :n_goals], rollout["behaviour"], rollout["weights"][:, :n_goals], data)
        )
        if self.baseline and bool(alive.any()):
            predicted = rollout["values"][..., :-1][alive].cpu().numpy()
            logged["explained_variance"] = float(explained_variance(predicted, rollout["targets"][alive].cpu().numpy()))
        return logged

    def _fit_value(
        self,
        data: HindsightData,
        goals: th.Tensor,
        targets: th.Tensor,
        mask: th.Tensor,
        episodes: th.Tensor,
        columns: th.Tensor,
    ) -> float:
        """One step of the value on its targets, over a minibatch's rows; returns the loss."""
        assert self.policy.critic_optimizer is not None
        observations = {key: value[episodes] for key, value in data.observations.items()}
        values = self.policy.critic_values(observations, goals[episodes, columns].unsqueeze(1))[:, 0, :-1, 0]
        loss = hindsight.critic_regression_loss(values, targets[episodes, columns], mask)
        return self._step(loss, self.policy.critic_optimizer, "value loss", self.max_grad_norm)
