"""The shared on-policy algorithm: collect whole episodes -> relabel in hindsight -> one update per batch."""

from __future__ import annotations

import io
import math
import pathlib
import warnings
from collections.abc import Callable, Iterable
from typing import Any, ClassVar, TypeVar

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.callbacks import BaseCallback, ConvertCallback
from stable_baselines3.common.on_policy_algorithm import OnPolicyAlgorithm
from stable_baselines3.common.type_aliases import GymEnv, MaybeCallback, Schedule
from stable_baselines3.common.vec_env import VecEnv
from torch import nn

from sb3_hindsight.common import hindsight
from sb3_hindsight.common.cnn import GoalCnnExtractor, GoalMlpExtractor
from sb3_hindsight.common.episode_buffer import (
    DESIRED_KEY,
    EpisodeBatch,
    EpisodeBuffer,
    HindsightData,
    check_finite,
    check_goal_env,
    check_vectorised,
    env_name,
    failure_reward,
    goal_env_method,
    hindsight_goals,
    is_vectorised,
    relabel,
    row_by_row,
    to_torch,
)
from sb3_hindsight.common.policies import (
    CnnPolicy,
    GoalConditionedPolicy,
    MlpPolicy,
    MultiInputPolicy,
    check_action_space,
)
from sb3_hindsight.evaluation import BatchProgressBarCallback

SelfHindsightAlgorithm = TypeVar("SelfHindsightAlgorithm", bound="HindsightAlgorithm")

#: ``learn``'s timestep budget when only ``n_batches`` bounds training.
UNBOUNDED_TIMESTEPS = 2**62


def _make_env(env: GymEnv | str, n_envs: int, seed: int | None) -> GymEnv:
    if isinstance(env, str):
        from sb3_hindsight.envs import make_goal_vec_env

        return make_goal_vec_env(env, n_envs=n_envs, seed=seed)
    return env


def check_discount(gamma: float) -> None:
    """Refuse a discount factor outside (0, 1]."""
    if not 0.0 < gamma <= 1.0:
        raise ValueError(f"gamma must be a discount factor in (0, 1], got {gamma}.")


def check_pursued_goal_weight(weight: float) -> float:
    """:return: the pursued goals' weight as a float; refuse one that is not a finite number >= 0."""
    if not (math.isfinite(weight) and weight >= 0):
        raise ValueError(f"pursued_goal_weight must be a finite number >= 0, got {weight}.")
    return float(weight)


def relative_goal_network(policy_kwargs: dict[str, Any]) -> dict[str, Any]:
    """
    The policy defaults that learn from random starts and fixed goals (:doc:`/guide/struggles`): ReLU units with
    PyTorch's init, seeing the goal relative to the achieved goal instead of the raw goal. The relative goal needs one
    of the package's extractors, so with another one it is off and the raw goal stays.

    :param policy_kwargs: what the user passed.
    :return: keyword arguments that ``policy_kwargs`` overrides.
    """
    extractor = policy_kwargs.get("features_extractor_class")
    relative_goal = policy_kwargs.get("relative_goal", extractor in (None, GoalMlpExtractor, GoalCnnExtractor))
    return {"activation_fn": nn.ReLU, "weight_init": "default", "relative_goal": relative_goal, "raw_goal": not relative_goal}


class HindsightAlgorithm(OnPolicyAlgorithm):
    """
    Base class of the hindsight algorithms: one training step per batch of ``batch_size`` whole episodes.

    Subclasses say which critic the policy carries (:meth:`_critic_kind`) and implement :meth:`_update`,
    which turns a relabelled :class:`~sb3_hindsight.common.episode_buffer.HindsightData` into gradient
    steps by calling the pure functions of :mod:`sb3_hindsight.common.hindsight`.

    :param policy: ``"MultiInputPolicy"`` / ``"MlpPolicy"`` / ``"CnnPolicy"`` or a policy class.
    :param env: a GoalEnv VecEnv, a gymnasium env or an env id (ours are built as fast numpy VecEnvs).
    :param learning_rate: policy learning rate (or schedule).
    :param batch_size: complete episodes per training step.
    :param max_active_goals: hindsight goals sampled per episode (``None``: every achieved goal of the batch).
    :param hindsight: learn from hindsight goals (``False`` for the goal-conditional baselines).
    :param critic_learning_rate: learning rate of the value/Q network, when there is one.
    :param reward_offset: added to every reward the estimator sees. ``"auto"`` makes the reward of an
        unachieved goal 0 (the hindsight goal set assumes it; e.g. ``+1`` for the -1/0 convention of
        gymnasium-robotics and SB3's ``BitFlippingEnv``); evaluation always reports the env's own reward.
    :param n_envs: sub-envs when ``env`` is an id.
    :param stats_window_size: episodes averaged for the rollout logs.
    :param tensorboard_log: TensorBoard log folder.
    :param policy_kwargs: keyword arguments of the policy (``net_arch``, ``weight_init``, ...).
    :param verbose: 0, 1 or 2.
    :param seed: seed of the policy, the env and the goal sampling.
    :param device: torch device.
    :param _init_setup_model: build the networks at construction.
    """

    # Ignored types: the aliases, policy and buffer narrow SB3's (dict and attribute types are invariant).
    policy_aliases: ClassVar[dict[str, type[GoalConditionedPolicy]]] = {  # type: ignore[assignment]
        "MlpPolicy": MlpPolicy,
        "MultiInputPolicy": MultiInputPolicy,
        "CnnPolicy": CnnPolicy,
    }
    policy: GoalConditionedPolicy  # type: ignore[assignment]
    rollout_buffer: EpisodeBuffer  # type: ignore[assignment]
    hindsight: bool = True
    #: add the goals the episodes pursued to the hindsight goal set (an unreached one earns no reward, so only an
    #: estimator with a critic has a term for it)
    include_pursued_goals: bool = False
    #: ``learn``'s batch budget while it runs (``None``: the timestep budget alone)
    _n_batches: int | None = None

    def __init__(
        self,
        policy: str | type[GoalConditionedPolicy],
        env: GymEnv | str,
        learning_rate: float | Schedule = 5e-4,
        batch_size: int = 2,
        max_active_goals: int | None = None,
        critic_learning_rate: float = 1e-3,
        reward_offset: float | str = "auto",
        n_envs: int = 1,
        stats_window_size: int = 100,
        tensorboard_log: str | None = None,
        policy_kwargs: dict[str, Any] | None = None,
        verbose: int = 0,
        seed: int | None = None,
        device: th.device | str = "auto",
        _init_setup_model: bool = True,
    ) -> None:
        if max_active_goals is not None and max_active_goals < 1:
            raise ValueError(f"max_active_goals must be None or a positive number of goals, got {max_active_goals}.")
        if not (reward_offset == "auto" or isinstance(reward_offset, (int, float))):
            raise ValueError(f"reward_offset must be 'auto' or a number, got {reward_offset!r}.")
        self.batch_size = batch_size
        self.max_active_goals = max_active_goals
        self.critic_learning_rate = critic_learning_rate
        self.reward_offset = reward_offset
        if isinstance(policy, str) and policy in self.policy_aliases:
            # SB3 refuses alias strings other than "MultiInputPolicy" for Dict spaces; ours all take Dict spaces.
            policy = self.policy_aliases[policy]
        env = _make_env(env, n_envs, seed)
        action_space = getattr(env, "action_space", None)
        if action_space is not None:
            check_action_space(action_space, type(self).__name__)
            self._check_action_space(action_space)
        # The class's policy defaults go into the saved policy_kwargs, so a loaded model keeps the ones it trained with.
        continuous = isinstance(action_space, spaces.Box)
        policy_kwargs = {**self._default_policy_kwargs(policy_kwargs or {}, continuous), **(policy_kwargs or {})}
        super().__init__(
            policy,  # type: ignore[arg-type]  # a GoalConditionedPolicy, not an ActorCriticPolicy
            env,
            learning_rate=learning_rate,
            n_steps=1,
            gamma=1.0,
            gae_lambda=1.0,
            ent_coef=0.0,
            vf_coef=0.0,
            max_grad_norm=float("inf"),
            use_sde=False,
            sde_sample_freq=-1,
            stats_window_size=stats_window_size,
            tensorboard_log=tensorboard_log,
            policy_kwargs=policy_kwargs,
            verbose=verbose,
            seed=seed,
            device=device,
            _init_setup_model=False,
            supported_action_spaces=(spaces.Discrete, spaces.Box),
        )
        if _init_setup_model:
            self._setup_model()

    # ------------------------------------------------------------------ set-up
    def _critic_kind(self) -> str | None:
        """``None``, ``"value"`` or ``"q"``: the critic the policy must carry."""
        return None

    def _check_action_space(self, action_space: spaces.Space) -> None:
        """Raise a one-sentence error for an action space (Discrete or bounded Box) that this algorithm's options refuse."""

    def _default_policy_kwargs(self, policy_kwargs: dict[str, Any], continuous: bool) -> dict[str, Any]:
        """
        The class's own defaults of the policy's keyword arguments, where they differ from the policy's.

        :param policy_kwargs: what the user passed (a default may depend on it).
        :param continuous: the action space is a Box (a Gaussian policy, which normalises its observations by default,
            as continuous control needs: their scales differ by orders of magnitude).
        :return: keyword arguments that ``policy_kwargs`` overrides.
        """
        if continuous:
            return {"normalize_observations": True}
        return {"probability_floor": self._default_probability_floor()}

    def _default_probability_floor(self) -> float:
        """The policy's ``probability_floor`` when ``policy_kwargs`` does not set it (0: the exact ``log pi``)."""
        return 0.0

    def _setup_model(self) -> None:
        check_goal_env(self.observation_space, self.env)
        self._setup_lr_schedule()
        self.set_random_seed(self.seed)
        if not hasattr(self, "_goal_rng"):  # a loaded model keeps its saved generator and update count
            self._goal_rng = np.random.default_rng(self.seed)
            self._n_updates = 0
        policy_kwargs = dict(self.policy_kwargs)
        policy_kwargs.setdefault("critic", self._critic_kind())
        policy_kwargs.setdefault("critic_learning_rate", self.critic_learning_rate)
        self.policy = self.policy_class(  # type: ignore[assignment]
            self.observation_space, self.action_space, self.lr_schedule, **policy_kwargs
        )
        self.policy = self.policy.to(self.device)
        self.rollout_buffer = self._make_buffer()
        if self.env is not None:
            self._bind_goal_env(self.env)

    def _bind_goal_env(self, env: VecEnv) -> None:
        check_goal_env(env.observation_space, env)
        compute_reward = goal_env_method(env, "compute_reward")
        assert compute_reward is not None, "check_goal_env lets no env without compute_reward through"
        self._compute_reward = compute_reward
        self._compute_terminated = goal_env_method(env, "compute_terminated")
        self._env_name = env_name(env)

    def set_env(self, env: GymEnv, force_reset: bool = True) -> None:
        super().set_env(env, force_reset)
        self._bind_goal_env(self.env)  # type: ignore[arg-type]
        if force_reset:
            self.rollout_buffer = self._make_buffer()

    def _make_buffer(self) -> EpisodeBuffer:
        return EpisodeBuffer(
            self.batch_size, self.observation_space, self.n_envs, action_space=self.action_space  # type: ignore[arg-type]
        )

    def _resolve_reward_offset(self) -> float:
        """The numeric reward offset (probing the env's failure reward for ``"auto"``)."""
        if self.reward_offset != "auto":
            return float(self.reward_offset)
        assert self._last_obs is not None
        failure = failure_reward(self.observation_space, self._compute_reward, self._last_obs)  # type: ignore[arg-type]
        if failure is None or failure == 0.0:
            return 0.0
        if self.verbose >= 1:
            print(f"{type(self).__name__}: the env gives {failure} for an unachieved goal; rewards are shifted by {-failure}.")
        return -failure

    def _setup_learn(
        self,
        total_timesteps: int,
        callback: Any = None,
        reset_num_timesteps: bool = True,
        tb_log_name: str = "run",
        progress_bar: bool = False,
    ) -> tuple[int, BaseCallback]:
        if not reset_num_timesteps:
            self._restore_training_state()
        if reset_num_timesteps or self._last_obs is None:  # the env is about to be reset
            self.rollout_buffer.reset_running()
        total_timesteps, callback = super()._setup_learn(
            total_timesteps, callback, reset_num_timesteps, tb_log_name, progress_bar
        )
        self._reward_offset_value = self._resolve_reward_offset()
        if self._compute_terminated is None:
            self._compute_terminated = self._terminated_from_reward
        goal_shape = tuple(self.observation_space[DESIRED_KEY].shape or ())  # type: ignore[index]
        if not is_vectorised(self._compute_terminated, goal_shape, self._last_obs):  # type: ignore[arg-type]
            self._compute_terminated = row_by_row(self._compute_terminated)
        for name, method in (("compute_reward", self._compute_reward), ("compute_terminated", self._compute_terminated)):
            check_vectorised(method, name, goal_shape, self._last_obs, self._env_name)  # type: ignore[arg-type]
        return total_timesteps, callback

    def _terminated_from_reward(self, achieved: np.ndarray, desired: np.ndarray, info: dict) -> np.ndarray:
        # Envs without compute_terminated (SB3's BitFlippingEnv): success is any reward but the failure one.
        reward = np.asarray(self._compute_reward(achieved, desired, info), dtype=np.float64)
        return reward + self._reward_offset_value != 0

    # ------------------------------------------------------------- collection
    def collect_rollouts(
        self,
        env: VecEnv,
        callback: BaseCallback,
        rollout_buffer: EpisodeBuffer,  # type: ignore[override]
        n_rollout_steps: int,
    ) -> bool:
        """
        Step the VecEnv until ``batch_size`` complete episodes are stored (``n_rollout_steps`` is unused).

        :return: ``False`` if a callback stopped training.
        """
        assert self._last_obs is not None, "No previous observation was provided"
        if self._n_batches is not None and self._n_updates >= self._n_batches:
            return False  # the batch budget is spent: stop before stepping the env again
        callback.on_rollout_start()
        sample_actions = self._behaviour_sampler()
        continuous = self.policy.continuous
        while not rollout_buffer.full:
            actions = sample_actions(self._last_obs)  # type: ignore[arg-type]
            if continuous and not np.isfinite(actions).all():
                self._refuse_non_finite_actions()
            new_obs, rewards, dones, infos = env.step(self.policy.env_actions(actions))
            self.num_timesteps += env.num_envs
            callback.update_locals(locals())
            if not callback.on_step():
                return False
            self._update_info_buffer(infos, dones)
            rollout_buffer.add(self._last_obs, actions, rewards, dones, infos)  # type: ignore[arg-type]
            self._last_obs = new_obs  # type: ignore[assignment]
        callback.update_locals(locals())
        callback.on_rollout_end()
        return True

    def _refuse_non_finite_actions(self) -> None:
        obs = self._last_obs
        assert isinstance(obs, dict)
        bad = [key for key, value in obs.items() if np.asarray(value).dtype.kind == "f" and not np.isfinite(value).all()]
        cause = (
            f"the env {self._env_name} gave a non-finite observation (key {bad[0]!r}); check the env"
            if bad
            else "the policy's parameters are not finite; lower the learning rate"
        )
        raise RuntimeError(
            f"The policy sampled a non-finite action at env step {self.num_timesteps} because {cause}: the env was not "
            "stepped with it and the parameters are unchanged."
        )

    def _behaviour_sampler(self) -> Callable[[dict[str, np.ndarray]], np.ndarray]:
        """The policy that collects the batches, from raw VecEnv observations to actions: the current policy here."""
        return self.policy.action_sampler()  # puts a torch-sampling policy in evaluation mode

    # ---------------------------------------------------------------- training
    def prepare_batch(self) -> HindsightData:
        """Take the next batch from the buffer, find its hindsight goals and relabel it."""
        batch = self.rollout_buffer.get()
        offset = self._reward_offset_value
        if self.hindsight:
            goals = self._select_goals(
                batch, hindsight_goals(batch, self.max_active_goals, self._goal_rng, self.include_pursued_goals)
            )
            goal_rewards, goal_alive, goal_bootstrap = relabel(
                batch, goals, self._compute_reward, self._compute_terminated, offset
            )
        else:
            goals = np.zeros((0, *batch.desired_goals.shape[1:]), dtype=np.float32)
            goal_rewards = np.zeros((batch.n_episodes, 0, batch.actions.shape[1]), dtype=np.float32)
            goal_alive = goal_bootstrap = goal_rewards.astype(bool)
        check_finite(batch, goal_rewards, self._env_name)
        batch.rewards = (batch.rewards + offset) * batch.action_mask
        return to_torch(batch, goals, goal_rewards, goal_alive, goal_bootstrap, self.device)

    def _select_goals(self, batch: EpisodeBatch, goals: np.ndarray) -> np.ndarray:
        """
        The hindsight goals a batch is relabelled with, from its goal set (all of them here).

        :param batch: the episodes.
        :param goals: ``[G, *goal shape]`` the batch's hindsight goal set.
        :return: ``[G', *goal shape]``.
        """
        return goals

    def train(self) -> None:
        """One training step on the next batch of whole episodes."""
        self.policy.set_training_mode(True)
        self._update_learning_rate(self.policy.optimizer)
        data = self.prepare_batch()
        stats = self._update(data)
        if self.policy.normalizer is not None:
            # after the step: the batch was trained on the log-probabilities it was collected with
            self.policy.normalizer.update(self._real_observations(data))
        self._n_updates += 1
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        self.logger.record("train/n_goals", int(data.goals.shape[0]))
        self.logger.record("train/batch_steps", int(data.action_mask.sum()))
        for key, value in stats.items():
            self.logger.record(f"train/{key}", value)

    def _update(self, data: HindsightData) -> dict[str, float]:
        """Gradient steps on one relabelled batch; returns the values to log."""
        raise NotImplementedError

    @staticmethod
    def _real_observations(data: HindsightData) -> dict[str, np.ndarray]:
        """``{key: [N, ...]}`` every state of the batch's episodes, the final ones included and the padding left out."""
        real = th.nn.functional.pad(data.action_mask, (1, 0), value=True)  # s_0 .. s_L of each episode
        return {key: value[real].cpu().numpy() for key, value in data.observations.items()}

    @staticmethod
    def weight_statistics(
        log_probs: th.Tensor, original_log_probs: th.Tensor, weights: th.Tensor, data: HindsightData
    ) -> dict[str, float]:
        """
        What shows importance-weight degeneracy, for the logs: the minimum and mean over goals of each goal's effective
        sample size, and the largest ``|log rho|`` of a per-decision ratio product.

        :param log_probs: ``[E, G, T]`` under the hindsight goals.
        :param original_log_probs: ``[E, T]`` under the goals pursued.
        :param weights: ``[E, G, T]`` the importance weights.
        :param data: the batch.
        """
        if weights.shape[1] == 0:
            return {}
        per_goal = hindsight.goal_effective_sample_sizes(weights, data.action_mask)
        log_rho = hindsight.log_ratio_cumsum(log_probs, original_log_probs, data.action_mask)
        return {
            "effective_sample_size_min_goal": float(per_goal.min()),
            "effective_sample_size_mean_goal": float(per_goal.mean()),
            "max_abs_log_ratio": float(hindsight.max_abs_log_ratio(log_rho, data.action_mask)),
        }

    def _refuse_overflow(self, values: th.Tensor, what: str, option: str) -> None:
        """
        Stop, before any parameter changes, when ordinary importance sampling overflowed.

        :param values: the ordinary weights (or targets built from them).
        :param what: what they are, for the message.
        :param option: the setting that gives weighted importance sampling instead.
        """
        if hindsight.overflowed(values):
            raise RuntimeError(
                f"The {what} overflowed at training batch {self._n_updates + 1}: under some goal a trajectory is more than "
                f"{th.finfo(values.dtype).max:.0e} times likelier than under the goal it pursued, so its ordinary "
                f"importance ratio is infinite; the parameters are unchanged; use {option} (weights normalised over the "
                "batch stay finite)."
            )

    def _step(self, loss: th.Tensor, optimizer: th.optim.Optimizer, name: str, max_grad_norm: float | None = None) -> float:
        """
        Back-propagate ``loss`` and step ``optimizer``, refusing non-finite losses before any change.

        :param max_grad_norm: clip the gradient of the optimiser's parameters to this norm first (``None``: no clipping).
        """
        value = float(loss.detach())
        if not np.isfinite(value):
            raise RuntimeError(
                f"The {name} is {value} at training batch {self._n_updates + 1}: the update was skipped and the "
                "parameters are unchanged; the batch's data was finite, so the optimiser diverged: lower the learning rate."
            )
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        if max_grad_norm is not None:
            th.nn.utils.clip_grad_norm_([p for group in optimizer.param_groups for p in group["params"]], max_grad_norm)
        optimizer.step()
        return value

    # ---------------------------------------------------------- save and load
    def _get_torch_save_params(self) -> tuple[list[str], list[str]]:
        state_dicts = ["policy", "policy.optimizer"]
        if self.policy.critic_optimizer is not None:
            state_dicts.append("policy.critic_optimizer")
        return state_dicts, []

    def _excluded_save_params(self) -> list[str]:
        excluded = ["_compute_reward", "_compute_terminated", "_reward_offset_value", "_env_name", "_n_batches"]
        return [*super()._excluded_save_params(), *excluded]

    def save(
        self,
        path: str | pathlib.Path | io.BufferedIOBase,
        exclude: Iterable[str] | None = None,
        include: Iterable[str] | None = None,
    ) -> None:
        """
        Save the model; also records the RNG states (and the env's, when it has ``get_state``) so that a
        loaded model continued with ``learn(..., reset_num_timesteps=False)`` on ``env=`` the same kind of env
        repeats an uninterrupted run exactly.
        """
        self._training_state = {
            "torch": th.get_rng_state(),
            "numpy": np.random.get_state(),
            "env": self.env.get_state() if self.env is not None and hasattr(self.env, "get_state") else None,
            "last_obs": self._last_obs,
            "buffer": self.rollout_buffer,  # episodes in progress belong with the env state
        }
        try:
            super().save(path, exclude, include)
        finally:
            del self._training_state

    def _restore_training_state(self) -> None:
        state = getattr(self, "_training_state", None)
        if state is None:
            return
        th.set_rng_state(state["torch"])
        np.random.set_state(state["numpy"])
        if state["env"] is not None and self.env is not None and hasattr(self.env, "set_state"):
            self.env.set_state(state["env"])
            self._last_obs = state["last_obs"]
            self.rollout_buffer = state["buffer"]
        elif self.env is not None:
            warnings.warn(
                "The env cannot restore its saved state (no get_state/set_state): training continues with freshly "
                "reset episodes, so the run will not repeat an uninterrupted one exactly.",
                stacklevel=3,
            )
        del self._training_state

    def _init_callback(self, callback: MaybeCallback, progress_bar: bool = False) -> BaseCallback:
        if progress_bar and self._n_batches is not None:  # SB3's bar would count env steps toward the unbounded budget
            if isinstance(callback, list):
                callbacks = callback
            elif callback is None:
                callbacks = []
            else:
                callbacks = [callback if isinstance(callback, BaseCallback) else ConvertCallback(callback)]
            callback, progress_bar = [*callbacks, BatchProgressBarCallback(self._n_batches)], False
        return super()._init_callback(callback, progress_bar)

    def _update_current_progress_remaining(self, num_timesteps: int, total_timesteps: int) -> None:
        if self._n_batches is None:
            super()._update_current_progress_remaining(num_timesteps, total_timesteps)
            return
        # As SB3 counts the rollout just collected, the batch about to be trained counts as done.
        self._current_progress_remaining = 1.0 - (self._n_updates + 1) / self._n_batches

    def learn(
        self: SelfHindsightAlgorithm,
        total_timesteps: int | None = None,
        callback: MaybeCallback = None,
        log_interval: int = 1,
        tb_log_name: str = "run",
        reset_num_timesteps: bool = True,
        progress_bar: bool = False,
        n_batches: int | None = None,
    ) -> SelfHindsightAlgorithm:
        """
        Train until ``total_timesteps`` env steps, or until the model has made ``n_batches`` training batches.

        :param total_timesteps: env steps (whole episodes are kept together, so the last batch may end a few steps
            past the budget); may be left out when ``n_batches`` is given
        :param callback: SB3 callback(s) called at every step
        :param log_interval: batches between two dumps of the logs
        :param tb_log_name: name of the TensorBoard run
        :param reset_num_timesteps: count env steps from 0 (``False``: continue a loaded or earlier ``learn``)
        :param progress_bar: show a progress bar (over batches when ``n_batches`` is given)
        :param n_batches: stop once the model has made this many training batches in all, those of earlier ``learn``
            calls and of a loaded model included, so that a run continued from a checkpoint ends at the same batch.
            Learning-rate schedules then follow the batches: batch ``k`` trains at progress remaining
            ``1 - k / n_batches``.
        :return: the trained model
        """
        if total_timesteps is None and n_batches is None:
            raise ValueError("learn needs total_timesteps or n_batches.")
        if n_batches is not None and n_batches < 0:
            raise ValueError(f"n_batches must be a non-negative number of training batches, got {n_batches}.")
        self._n_batches = n_batches
        try:
            return super().learn(
                total_timesteps=UNBOUNDED_TIMESTEPS if total_timesteps is None else total_timesteps,
                callback=callback,
                log_interval=log_interval,
                tb_log_name=tb_log_name,
                reset_num_timesteps=reset_num_timesteps,
                progress_bar=progress_bar,
            )
        finally:
            self._n_batches = None
