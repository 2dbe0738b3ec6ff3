"""Whole-episode storage for on-policy hindsight learning, and relabelling through the GoalEnv methods."""

from __future__ import annotations

import contextlib
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.vec_env import VecEnv

ACHIEVED_KEY = "achieved_goal"
DESIRED_KEY = "desired_goal"
STATE_KEY = "observation"
GOAL_ENV_KEYS = (STATE_KEY, ACHIEVED_KEY, DESIRED_KEY)


def check_goal_env(observation_space: spaces.Space, env: VecEnv | None = None) -> None:
    """
    Raise a one-sentence error when an environment does not follow the GoalEnv convention.

    :param observation_space: the env's observation space.
    :param env: the VecEnv, to check for ``compute_reward``.
    """
    if not isinstance(observation_space, spaces.Dict):
        raise ValueError(
            f"Hindsight algorithms need a GoalEnv with a Dict observation space (keys {', '.join(GOAL_ENV_KEYS)}), "
            f"got {type(observation_space).__name__}: wrap your env so it returns observation/achieved_goal/desired_goal."
        )
    missing = [key for key in GOAL_ENV_KEYS if key not in observation_space.spaces]
    if missing:
        raise ValueError(
            f"The observation space lacks the GoalEnv key(s) {missing}: it needs observation, achieved_goal and desired_goal."
        )
    achieved, desired = observation_space[ACHIEVED_KEY], observation_space[DESIRED_KEY]
    if achieved.shape != desired.shape:
        raise ValueError(
            f"achieved_goal has shape {achieved.shape} but desired_goal has shape {desired.shape}: "
            "hindsight relabels desired goals with achieved goals, so the two must have the same shape."
        )
    if env is not None and not _has_method(env, "compute_reward"):
        raise ValueError(
            "The environment has no compute_reward(achieved_goal, desired_goal, info) method: hindsight needs it to "
            "relabel rewards (follow the gymnasium-robotics GoalEnv convention)."
        )


def env_name(env: VecEnv) -> str:
    """The id of a VecEnv's environment (its spec's), else the class name of its first sub-env, for messages."""
    with contextlib.suppress(Exception):
        spec = env.get_attr("spec", indices=[0])[0]
        if spec is not None:
            return str(spec.id)
    with contextlib.suppress(Exception):
        return type(env.get_attr("unwrapped", indices=[0])[0]).__name__
    return type(env).__name__


def is_vectorised(method: Callable[..., Any], goal_shape: tuple[int, ...], sample: dict) -> bool:
    """
    Whether a GoalEnv method returns one value per (achieved, desired) pair of a batch.

    :param method: ``compute_reward`` or ``compute_terminated``.
    :param goal_shape: the shape of one goal.
    :param sample: a (batched) reset observation.
    """
    n_pairs = 3
    achieved = goal_rows(np.repeat(np.asarray(sample[ACHIEVED_KEY])[:1], n_pairs, axis=0), goal_shape)
    desired = goal_rows(np.repeat(np.asarray(sample[DESIRED_KEY])[:1], n_pairs, axis=0), goal_shape)
    return np.asarray(method(achieved, desired, {"time_step": np.arange(1, n_pairs + 1)})).size == n_pairs


def check_vectorised(method: Callable[..., Any], name: str, goal_shape: tuple[int, ...], sample: dict, env: str) -> None:
    """
    Raise a one-sentence error when a GoalEnv method does not return one value per (achieved, desired) pair.

    :param method: ``compute_reward`` or ``compute_terminated``.
    :param name: its name, for the message.
    :param goal_shape: the shape of one goal.
    :param sample: a (batched) reset observation.
    :param env: the env's name, for the message.
    """
    if not is_vectorised(method, goal_shape, sample):
        raise ValueError(
            f"{name} of the env {env} does not return one value per row for a batch of (achieved_goal, desired_goal) "
            f"pairs of shape [N, {', '.join(map(str, goal_shape)) or 1}]: hindsight relabels whole batches, so it must "
            "be vectorised (as gymnasium-robotics' compute_reward and SB3's HER require)."
        )


def row_by_row(method: Callable[..., Any]) -> Callable[..., np.ndarray]:
    """
    A vectorised ``compute_terminated`` from one that takes a single pair (gymnasium-robotics' Fetch and PointMaze
    envs return one bool whatever they are given): it is called on each row, with that row's ``info`` values.

    :param method: the env's ``compute_terminated``.
    :return: a function of ``[N, *goal shape]`` batches returning ``[N]`` bools.
    """

    def call(achieved: np.ndarray, desired: np.ndarray, info: dict[str, np.ndarray]) -> np.ndarray:
        rows = ({key: value[k] for key, value in info.items()} for k in range(len(achieved)))
        return np.fromiter(
            (bool(np.asarray(method(a, d, i)).reshape(-1)[0]) for a, d, i in zip(achieved, desired, rows, strict=True)),
            dtype=bool,
            count=len(achieved),
        )

    return call


def check_finite(batch: EpisodeBatch, goal_rewards: np.ndarray, env: str) -> None:
    """
    Raise a one-sentence error, naming the env, the key and the step, when the data of a batch is not finite, or its
    returns so large that their squares (the critics' losses) overflow float32.

    :param batch: the episodes, as collected.
    :param goal_rewards: ``[E, G, T]`` the rewards ``compute_reward`` gave the hindsight goals.
    :param env: the env's name, for the message.
    """
    arrays = {f"observation key {key!r}": value for key, value in batch.observations.items()}
    arrays["the reward of step()"] = batch.rewards
    arrays["the rewards of compute_reward"] = goal_rewards
    for what, values in arrays.items():
        if values.dtype.kind != "f" or bool(np.isfinite(values).all()):
            continue
        index = np.argwhere(~np.isfinite(values))[0]
        episode, step = int(index[0]), int(index[-1] if what.endswith("compute_reward") else index[1])
        raise ValueError(
            f"The env {env} gave a non-finite value ({values[tuple(index)]}) in {what} at step {step} of episode {episode}"
            " of this batch: the batch was not trained on and the parameters are unchanged; check the env."
        )
    limit = float(np.sqrt(np.finfo(np.float32).max))
    for what, values in (("the reward of step()", batch.rewards), ("the rewards of compute_reward", goal_rewards)):
        if values.size and float(np.abs(values.astype(np.float64)).sum(-1).max()) > limit:
            index = np.unravel_index(np.argmax(np.abs(values)), values.shape)
            raise ValueError(
                f"The env {env} gave {values[index]:.3g} in {what} at step {index[-1]} of episode {index[0]} of this batch:"
                f" returns beyond {limit:.1e} overflow the float32 squared errors of the critics; rescale the rewards."
            )


def _has_method(env: VecEnv, name: str) -> bool:
    if callable(getattr(env, name, None)):
        return True
    try:
        return bool(env.has_attr(name))
    except AttributeError:
        return False


def goal_env_method(env: VecEnv, name: str) -> Callable[..., np.ndarray] | None:
    """
    The vectorised GoalEnv method ``name`` of a VecEnv (its own, or that of its first sub-env), or ``None``.

    :param env: the VecEnv.
    :param name: ``compute_reward``, ``compute_terminated`` or ``compute_truncated``.
    """
    method = getattr(env, name, None)
    if callable(method):
        return method
    if not _has_method(env, name):
        return None

    def call(*args: Any) -> np.ndarray:
        return env.env_method(name, *args, indices=[0])[0]

    return call


@dataclass
class EpisodeBatch:
    """
    A batch of whole episodes, padded to the longest one (``T`` actions).

    :param observations: each key ``[E, T + 1, ...]``: states ``s_0 .. s_L`` (the last from
        ``terminal_observation``), padded by repeating the final state.
    :param actions: ``[E, T, *action shape]`` actions as the policy sampled them: indices for Discrete spaces,
        unclipped vectors for Box ones (0 at padded slots).
    :param rewards: ``[E, T]`` rewards the env gave for the original goals.
    :param action_mask: ``[E, T]`` real actions.
    :param lengths: ``[E]`` number of actions of each episode.
    :param terminated: ``[E]`` the env terminated the episode (``False``: it was truncated, at a time limit).
    """

    observations: dict[str, np.ndarray]
    actions: np.ndarray
    rewards: np.ndarray
    action_mask: np.ndarray
    lengths: np.ndarray
    terminated: np.ndarray

    @property
    def n_episodes(self) -> int:
        return int(self.actions.shape[0])

    @property
    def achieved_goals(self) -> np.ndarray:
        return self.observations[ACHIEVED_KEY]

    @property
    def desired_goals(self) -> np.ndarray:
        """``[E, D]`` the goal each episode pursued."""
        return self.observations[DESIRED_KEY][:, 0]


@dataclass
class HindsightData:
    """
    Tensors of one batch, relabelled for its hindsight goals (see :mod:`sb3_hindsight.common.hindsight`).

    :param observations: each key ``[E, T + 1, ...]``.
    :param actions: ``[E, T, *action shape]``.
    :param action_mask: ``[E, T]``.
    :param rewards: ``[E, T]`` original-goal rewards.
    :param goals: ``[G, *goal shape]`` the hindsight goal set shared by the batch.
    :param goal_rewards: ``[E, G, T]`` relabelled rewards (cut after the goal is first achieved).
    :param goal_alive: ``[E, G, T]`` actions that belong to each relabelled episode.
    :param goal_bootstrap: ``[E, G, T]`` the last action of each relabelled episode whose data was cut short (see
        :func:`relabel`): the value of the state after it is the value of an unfinished episode, not 0.
    """

    observations: dict[str, th.Tensor]
    actions: th.Tensor
    action_mask: th.Tensor
    rewards: th.Tensor
    goals: th.Tensor
    goal_rewards: th.Tensor
    goal_alive: th.Tensor
    goal_bootstrap: th.Tensor

    @property
    def states(self) -> dict[str, th.Tensor]:
        """The states before each action, ``[E, T, ...]``."""
        return {key: value[:, :-1] for key, value in self.observations.items()}

    @property
    def desired_goals(self) -> th.Tensor:
        return self.observations[DESIRED_KEY][:, 0]

    def goals_per_episode(self) -> th.Tensor:
        """``[E, G + 1, *goal shape]``: the hindsight goals of the batch, then the goal each episode pursued."""
        n_episodes = self.actions.shape[0]
        hindsight_goals = self.goals.unsqueeze(0).expand(n_episodes, *self.goals.shape)
        return th.cat([hindsight_goals, self.desired_goals.to(self.goals.dtype).unsqueeze(1)], dim=1)


class EpisodeBuffer:
    """
    Collects whole episodes from a VecEnv of any size, ``batch_size`` complete episodes per training step.

    Episodes still running when a batch is full continue into the next batch; episodes that complete
    beyond ``batch_size`` wait for the next batch. No step is dropped or counted twice.

    :param batch_size: complete episodes per batch.
    :param observation_space: the Dict observation space.
    :param n_envs: number of sub-envs of the VecEnv.
    :param initial_capacity: steps preallocated per running episode (grows when exceeded).
    :param action_space: the action space (``None``: one integer per action, as a Discrete space's).
    """

    def __init__(
        self,
        batch_size: int,
        observation_space: spaces.Dict,
        n_envs: int,
        initial_capacity: int = 64,
        action_space: spaces.Space | None = None,
    ) -> None:
        if batch_size < 1:
            raise ValueError(f"batch_size must be a positive number of episodes, got {batch_size}.")
        self.batch_size = batch_size
        self.observation_space = observation_space
        self.n_envs = n_envs
        self._capacity = initial_capacity
        self._obs = {
            key: np.zeros((n_envs, initial_capacity + 1, *(space.shape or ())), dtype=space.dtype)
            for key, space in observation_space.spaces.items()
        }
        self._action_shape: tuple[int, ...]
        self._action_dtype: np.dtype
        if action_space is None or isinstance(action_space, spaces.Discrete):
            self._action_shape, self._action_dtype = (), np.dtype(np.int64)
        else:
            self._action_shape, self._action_dtype = tuple(action_space.shape or ()), np.dtype(np.float32)
        self._actions = np.zeros((n_envs, initial_capacity, *self._action_shape), dtype=self._action_dtype)
        self._rewards = np.zeros((n_envs, initial_capacity), dtype=np.float32)
        self._steps = np.zeros(n_envs, dtype=np.int64)
        self._completed: deque[tuple[dict[str, np.ndarray], np.ndarray, np.ndarray, bool]] = deque()
        self._env_index = np.arange(n_envs)

    @property
    def n_completed(self) -> int:
        return len(self._completed)

    @property
    def full(self) -> bool:
        return len(self._completed) >= self.batch_size

    def reset_running(self) -> None:
        """Forget the episodes in progress (after the env was reset)."""
        self._steps[:] = 0

    def _grow(self) -> None:
        extra = self._capacity
        self._obs = {key: np.concatenate([value, np.zeros_like(value[:, :extra])], axis=1) for key, value in self._obs.items()}
        self._actions = np.concatenate([self._actions, np.zeros_like(self._actions)], axis=1)
        self._rewards = np.concatenate([self._rewards, np.zeros_like(self._rewards)], axis=1)
        self._capacity += extra

    def add(
        self,
        obs: dict[str, np.ndarray],
        actions: np.ndarray,
        rewards: np.ndarray,
        dones: np.ndarray,
        infos: list[dict[str, Any]],
    ) -> None:
        """
        Store one step of every sub-env.

        :param obs: the observations the actions were taken in (each ``[n_envs, ...]``).
        :param actions: ``[n_envs, *action shape]`` as the policy sampled them.
        :param rewards: ``[n_envs]``.
        :param dones: ``[n_envs]`` episode ended (terminated or truncated) with this step.
        :param infos: per-env infos; ended episodes carry ``terminal_observation``, and ``TimeLimit.truncated`` when
            they were truncated (SB3's VecEnv convention).
        """
        if int(self._steps.max()) >= self._capacity:
            self._grow()
        steps = self._steps
        for key, value in obs.items():
            self._obs[key][self._env_index, steps] = value
        self._actions[self._env_index, steps] = np.asarray(actions).reshape(self.n_envs, *self._action_shape)
        self._rewards[self._env_index, steps] = rewards
        self._steps += 1
        if dones.any():
            for env_idx in np.flatnonzero(dones):
                info = infos[env_idx]
                self._finish(int(env_idx), info["terminal_observation"], not info.get("TimeLimit.truncated", False))

    def _finish(self, env_idx: int, terminal_obs: dict[str, np.ndarray], terminated: bool) -> None:
        length = int(self._steps[env_idx])
        observations = {}
        for key, value in self._obs.items():
            episode = value[env_idx, : length + 1].copy()
            episode[length] = terminal_obs[key]
            observations[key] = episode
        actions, rewards = self._actions[env_idx, :length].copy(), self._rewards[env_idx, :length].copy()
        self._completed.append((observations, actions, rewards, terminated))
        self._steps[env_idx] = 0

    def get(self) -> EpisodeBatch:
        """Remove and return the oldest ``batch_size`` complete episodes, padded."""
        assert self.full, f"Only {len(self._completed)} of {self.batch_size} episodes are complete."
        episodes = [self._completed.popleft() for _ in range(self.batch_size)]
        lengths = np.array([len(actions) for _, actions, _, _ in episodes], dtype=np.int64)
        horizon = int(lengths.max())
        n = self.batch_size
        observations = {}
        for key in self._obs:
            stacked = np.empty((n, horizon + 1, *self._obs[key].shape[2:]), dtype=self._obs[key].dtype)
            for i, (obs, _, _, _) in enumerate(episodes):
                stacked[i, : lengths[i] + 1] = obs[key]
                stacked[i, lengths[i] + 1 :] = obs[key][-1]
            observations[key] = stacked
        actions = np.zeros((n, horizon, *self._action_shape), dtype=self._action_dtype)
        rewards = np.zeros((n, horizon), dtype=np.float32)
        for i, (_, episode_actions, episode_rewards, _) in enumerate(episodes):
            actions[i, : lengths[i]] = episode_actions
            rewards[i, : lengths[i]] = episode_rewards
        action_mask = np.arange(horizon)[None, :] < lengths[:, None]
        terminated = np.array([episode_terminated for *_, episode_terminated in episodes], dtype=bool)
        return EpisodeBatch(observations, actions, rewards, action_mask, lengths, terminated)


def unique_rows(rows: np.ndarray) -> np.ndarray:
    """
    ``np.unique(rows, axis=0)``: the distinct rows in lexicographic order, several times faster on the few short
    rows of a batch (``np.unique`` with an axis goes through a structured-dtype view).

    :param rows: ``[N, D]``.
    :return: ``[M, D]`` distinct rows, sorted.
    """
    if len(rows) < 2:
        return rows.copy()
    rows = rows[np.lexsort(rows.T[::-1])]
    distinct = np.ones(len(rows), dtype=bool)
    distinct[1:] = (rows[1:] != rows[:-1]).any(axis=1)
    return rows[distinct]


def hindsight_goals(
    batch: EpisodeBatch, max_active_goals: int | None, rng: np.random.Generator, include_pursued: bool = False
) -> np.ndarray:
    """
    The hindsight goal set of a batch: the unique goals achieved after at least one action.

    A goal achieved only in a reset state earns nothing (the reset state is never checked), so it is left
    out. With ``max_active_goals``, at most that many of each episode's achieved goals are sampled without
    replacement; the union is the goal set, and every episode is evaluated on every goal of it.

    :param batch: the episodes.
    :param max_active_goals: cap per episode, or ``None`` for all.
    :param rng: the generator used for the sampling.
    :param include_pursued: add the goals the episodes pursued (reached or not) to the set.
    :return: ``[G, *goal_shape]`` goals (may be empty).
    """
    achieved = batch.achieved_goals[:, 1:]
    goal_shape = achieved.shape[2:]
    flat = achieved.reshape(achieved.shape[0], achieved.shape[1], -1)
    if max_active_goals is None:
        chosen = [flat[batch.action_mask]]
    else:
        chosen = []
        for i in range(batch.n_episodes):
            episode_goals = unique_rows(flat[i, : batch.lengths[i]])
            if len(episode_goals) > max_active_goals:
                episode_goals = episode_goals[rng.choice(len(episode_goals), size=max_active_goals, replace=False)]
            chosen.append(episode_goals)
    if include_pursued:
        chosen.append(batch.desired_goals.reshape(batch.n_episodes, -1).astype(flat.dtype))
    goals = unique_rows(np.concatenate(chosen, axis=0))
    return goals.reshape(len(goals), *goal_shape)


def goal_rows(goals: np.ndarray, goal_shape: tuple[int, ...]) -> np.ndarray:
    """
    Goals as a batch for ``compute_reward`` / ``compute_terminated``: ``[N, *goal_shape]``, scalar (Discrete) goals as
    ``[N, 1]``, the layout SB3's ``HerReplayBuffer`` passes (a vectorised ``compute_reward`` of a Discrete goal, such
    as SB3's ``BitFlippingEnv(discrete_obs_space=True)``, reads one goal per row).

    :param goals: any array of goals with ``goal_shape`` as its trailing shape.
    :param goal_shape: the shape of one goal.
    :return: the goals, reshaped.
    """
    return goals.reshape(-1, *goal_shape) if goal_shape else goals.reshape(-1, 1)


def relabel(
    batch: EpisodeBatch,
    goals: np.ndarray,
    compute_reward: Callable[..., np.ndarray],
    compute_terminated: Callable[..., np.ndarray] | None,
    reward_offset: float = 0.0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """
    Rewards, relabelled-episode masks and bootstrap slots of every (episode, goal, action), vectorised.

    The reward after action ``t`` is ``compute_reward(achieved_goal[t + 1], goal, info)`` with ``info`` a
    dict of arrays holding ``time_step = t + 1``. A relabelled episode ends with the first action after
    which ``compute_terminated`` is true (never, when the env does not define it), or with the episode's data.

    Where the data ends first, the relabelled episode is *cut short* when the env terminated the episode because it
    reached the goal it pursued: under another goal it would have gone on, so the state after its last action has
    the value of an unfinished episode. A truncated episode ends at the task's horizon (value 0 after it, the
    finite-horizon value of a time-aware critic), and an episode the env terminated without reaching its goal ended
    in a terminal state for every goal.

    :param batch: the episodes.
    :param goals: ``[G, *goal_shape]``.
    :param compute_reward: the env's vectorised ``compute_reward``.
    :param compute_terminated: the env's vectorised ``compute_terminated`` or ``None``.
    :param reward_offset: added to every relabelled reward (see the algorithms' ``reward_offset``).
    :return: ``rewards``, ``alive`` and ``bootstrap`` (the last action of each cut-short relabelled episode), each
        ``[E, G, T]``.
    """
    n_episodes, horizon = batch.actions.shape[:2]
    n_goals = len(goals)
    if n_goals == 0:
        empty = np.zeros((n_episodes, 0, horizon), dtype=np.float32)
        return empty, empty.astype(bool), empty.astype(bool)
    goal_shape = goals.shape[1:]
    achieved = np.broadcast_to(batch.achieved_goals[:, None, 1:], (n_episodes, n_goals, horizon, *goal_shape))
    desired = np.broadcast_to(goals[None, :, None], (n_episodes, n_goals, horizon, *goal_shape))
    time_step = np.broadcast_to(np.arange(1, horizon + 1), (n_episodes, n_goals, horizon))
    rows = n_episodes * n_goals * horizon
    achieved = goal_rows(achieved, goal_shape)
    desired = goal_rows(desired, goal_shape)
    info = {"time_step": time_step.reshape(rows)}
    rewards = np.asarray(compute_reward(achieved, desired, info), dtype=np.float32).reshape(n_episodes, n_goals, horizon)
    mask = np.broadcast_to(batch.action_mask[:, None], rewards.shape)
    last_action = np.arange(horizon) == (batch.lengths - 1)[:, None, None]  # [E, 1, T]
    if compute_terminated is None:
        alive = mask.copy()
        bootstrap = np.zeros_like(alive)
    else:
        terminated = np.asarray(compute_terminated(achieved, desired, info), dtype=bool).reshape(rewards.shape)
        ended_before = np.cumsum(terminated, axis=-1) - terminated > 0
        alive = mask & ~ended_before
        final = np.arange(n_episodes), batch.lengths
        final_info = {"time_step": batch.lengths}
        final_achieved, pursued = goal_rows(batch.achieved_goals[final], goal_shape), goal_rows(
            batch.desired_goals, goal_shape
        )
        reached_own_goal = np.asarray(compute_terminated(final_achieved, pursued, final_info), dtype=bool).reshape(n_episodes)
        cut_short = (batch.terminated & reached_own_goal)[:, None, None]
        bootstrap = cut_short & last_action & alive & ~terminated
    rewards = (rewards + reward_offset) * alive
    return rewards, alive, bootstrap


def failure_reward(observation_space: spaces.Dict, compute_reward: Callable[..., np.ndarray], sample: dict) -> float | None:
    """
    The reward the env gives when the goal is *not* achieved, probed on a reset observation.

    :param observation_space: the Dict observation space.
    :param compute_reward: the env's vectorised ``compute_reward``.
    :param sample: a (batched) observation from ``reset``.
    :return: the reward for a pair (achieved, desired) that differs, or ``None`` when no such pair is found.
    """
    achieved = np.asarray(sample[ACHIEVED_KEY])[:1]
    desired_space = observation_space[DESIRED_KEY]
    desired = np.asarray(sample[DESIRED_KEY])[:1]
    candidates = [desired]
    if isinstance(desired_space, spaces.Box):
        high = np.where(np.isfinite(desired_space.high), desired_space.high, 1e6)
        low = np.where(np.isfinite(desired_space.low), desired_space.low, -1e6)
        candidates += [high[None].astype(desired_space.dtype), low[None].astype(desired_space.dtype)]
    elif isinstance(desired_space, spaces.Discrete):
        candidates.append((desired - desired_space.start + 1) % desired_space.n + desired_space.start)
    elif isinstance(desired_space, spaces.MultiBinary):
        candidates.append(1 - desired)
    elif isinstance(desired_space, spaces.MultiDiscrete):
        candidates.append((desired + 1) % desired_space.nvec)
    goal_shape = tuple(desired_space.shape or ())
    for candidate in candidates:
        if np.array_equal(candidate, achieved):
            continue
        info = {"time_step": np.ones(1, dtype=np.int64)}
        reward = np.asarray(compute_reward(goal_rows(achieved, goal_shape), goal_rows(candidate, goal_shape), info))
        return float(reward.astype(np.float64).reshape(-1)[0])
    return None


def to_torch(
    batch: EpisodeBatch,
    goals: np.ndarray,
    goal_rewards: np.ndarray,
    goal_alive: np.ndarray,
    goal_bootstrap: np.ndarray,
    device: th.device,
) -> HindsightData:
    """Move a relabelled batch to ``device`` as :class:`HindsightData`."""

    def tensor(array: np.ndarray, dtype: th.dtype | None = None) -> th.Tensor:
        return th.as_tensor(np.ascontiguousarray(array), device=device, dtype=dtype)

    return HindsightData(
        observations={key: tensor(value) for key, value in batch.observations.items()},
        actions=tensor(batch.actions),
        action_mask=tensor(batch.action_mask),
        rewards=tensor(batch.rewards),
        goals=tensor(goals, th.float32),
        goal_rewards=tensor(goal_rewards),
        goal_alive=tensor(goal_alive),
        goal_bootstrap=tensor(goal_bootstrap),
    )
