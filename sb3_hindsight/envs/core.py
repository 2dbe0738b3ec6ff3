"""Shared base of the package's goal-conditional environments (the GoalEnv convention of ``docs/dev_conventions.md``).

Reward rule (thesis 4.1): with ``T = max_episode_steps + 1`` the horizon in *states* and ``j`` the number of
actions taken so far (1-based, counting the action that reached the goal), reaching the goal gives ``T - j`` and
terminates the episode; every other step gives 0. The goal is never checked at the reset state (``j = 0``).
The episode is truncated after ``max_episode_steps`` actions unless the last action reached the goal
(``truncated`` is ``j >= max_episode_steps and not terminated``, so ``terminated`` and ``truncated`` are never
both true).
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np

OBS_KEYS = ("observation", "achieved_goal", "desired_goal")
"""Keys of every goal env's ``spaces.Dict`` observation, in this order."""

GoalInfo = Mapping[str, Any] | Any
"""Either a dict of arrays (``{"time_step": array}``, broadcastable to the batch shape) or a sequence / object
array of per-row info dicts (SB3 ``HerReplayBuffer`` style), each holding ``"time_step"``."""


def extract_time_steps(info: GoalInfo, batch_shape: tuple[int, ...] | None = None) -> np.ndarray | None:
    """
    Read the ``time_step`` (actions taken so far) out of either info form.

    :param info: a dict of arrays (``{"time_step": array}``), a sequence / object array of per-row info dicts,
        or ``None``.
    :param batch_shape: the leading batch shape of the goals; the result is broadcast to it when given.
    :return: an int64 array (broadcast to ``batch_shape`` when given), or ``None`` when ``info`` is ``None`` or
        holds no time step.
    """
    if info is None:
        return None
    if isinstance(info, Mapping):
        if "time_step" not in info:
            return None
        time_steps = np.asarray(info["time_step"], dtype=np.int64)
    else:
        infos = np.asarray(info, dtype=object)
        if infos.size == 0:
            time_steps = np.zeros(infos.shape, dtype=np.int64)
        else:
            flat = [row["time_step"] for row in infos.reshape(-1)]
            time_steps = np.asarray(flat, dtype=np.int64).reshape(infos.shape)
    if batch_shape is not None:
        time_steps = np.broadcast_to(time_steps, batch_shape)
    return time_steps


def goal_success(achieved_goal: np.ndarray, desired_goal: np.ndarray) -> np.ndarray:
    """
    Exact goal equality over the last axis (goals of our discrete envs are small integers stored as float32).

    :param achieved_goal: achieved goals, shape ``(*batch, goal_dim)``.
    :param desired_goal: desired goals, broadcastable to ``achieved_goal``.
    :return: bool array of shape ``batch``.
    """
    return np.all(np.asarray(achieved_goal) == np.asarray(desired_goal), axis=-1)


def goal_reward_terminated_truncated(
    success: np.ndarray, time_steps: np.ndarray, max_episode_steps: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """
    The shared reward rule, vectorised: ``T - j`` on success at action ``j`` (``1 <= j <= max_episode_steps``).

    :param success: bool array (goal equality of the state reached after ``j`` actions).
    :param time_steps: int array ``j``, broadcastable to ``success``.
    :param max_episode_steps: the maximum number of actions per episode (``T - 1``).
    :return: ``(reward float32, terminated bool, truncated bool)``.
    """
    time_steps = np.asarray(time_steps, dtype=np.int64)
    valid = (time_steps >= 1) & (time_steps <= max_episode_steps)
    terminated = np.asarray(success, dtype=bool) & valid
    reward = np.where(terminated, max_episode_steps + 1 - time_steps, 0).astype(np.float32)
    truncated = (time_steps >= max_episode_steps) & ~terminated
    return reward, terminated, truncated


class GoalEnv(gym.Env):
    """
    Base of the package's discrete goal-conditional envs: episode clock, reward rule and relabelling methods.

    Subclasses set ``observation_space`` / ``action_space``, call ``super().__init__(max_episode_steps, ...)``,
    call ``self._start_episode()`` in ``reset`` and ``self._finish_step(achieved_goal, desired_goal)`` in ``step``.

    :param max_episode_steps: maximum number of actions per episode (the horizon in states is one more).
    :param render_mode: ``None``, ``"ansi"`` or ``"rgb_array"``.
    """

    metadata: dict[str, Any] = {"render_modes": ["ansi", "rgb_array"], "render_fps": 4}
    #: attributes :meth:`get_state` leaves out: simulator handles (their state comes from
    #: :meth:`_get_simulator_state`) and caches the env rebuilds when it needs them
    _state_excluded_attributes: ClassVar[tuple[str, ...]] = ()

    def __init__(self, max_episode_steps: int, render_mode: str | None = None) -> None:
        if max_episode_steps < 1:
            raise ValueError(f"max_episode_steps must be >= 1, got {max_episode_steps}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"Unsupported render_mode {render_mode!r}, expected one of {self.metadata['render_modes']}")
        self.max_episode_steps = int(max_episode_steps)
        self.render_mode = render_mode
        self.time_step = 0

    @property
    def horizon(self) -> int:
        """The horizon ``T`` in states (``max_episode_steps + 1``)."""
        return self.max_episode_steps + 1

    # --- state, for exact resumption -----------------------------------------------------------------------
    def get_state(self) -> dict[str, Any]:
        """
        A deep copy of everything that evolves (RNG, episode clock, goal, simulator state), so that a run can
        stop mid-episode and continue exactly in a freshly built env.

        :return: state for :meth:`set_state`.
        """
        attributes = {key: value for key, value in self.__dict__.items() if key not in self._state_excluded_attributes}
        return {"attributes": copy.deepcopy(attributes), "simulator": self._get_simulator_state()}

    def set_state(self, state: dict[str, Any]) -> None:
        """
        Restore a state from :meth:`get_state` (of an env of the same class and configuration).

        :param state: the saved state.
        """
        self.__dict__.update(copy.deepcopy(state["attributes"]))
        self._set_simulator_state(state["simulator"])

    def _get_simulator_state(self) -> Any:
        """The state of the simulators among :attr:`_state_excluded_attributes` (``None`` for pure-numpy envs)."""
        return None

    def _set_simulator_state(self, state: Any) -> None:
        """Restore :meth:`_get_simulator_state`'s state."""

    # --- episode clock ------------------------------------------------------------------------------------
    def _start_episode(self) -> dict[str, Any]:
        """Reset the clock; return the reset info (the reset state is never a success)."""
        self.time_step = 0
        return {"is_success": False, "time_step": 0}

    def _finish_step(self, achieved_goal: np.ndarray, desired_goal: np.ndarray) -> tuple[float, bool, bool, dict[str, Any]]:
        """Advance the clock by one action and apply the reward rule to the state just reached."""
        self.time_step += 1
        success = bool(goal_success(achieved_goal, desired_goal))
        reward, terminated, truncated = goal_reward_terminated_truncated(
            np.asarray(success), np.asarray(self.time_step), self.max_episode_steps
        )
        info = {"is_success": bool(terminated), "time_step": self.time_step}
        return float(reward), bool(terminated), bool(truncated), info

    # --- vectorised relabelling ---------------------------------------------------------------------------
    def _relabel(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: GoalInfo, need_time: bool):
        success = goal_success(achieved_goal, desired_goal)
        time_steps = extract_time_steps(info, success.shape)
        if time_steps is None:
            if need_time:
                raise ValueError("info must provide 'time_step' (a dict of arrays or a sequence of info dicts)")
            return success, None
        return success, time_steps

    def compute_reward(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: GoalInfo) -> np.ndarray:
        """
        Reward ``T - j`` where ``achieved_goal`` equals ``desired_goal`` after ``j >= 1`` actions, else 0.

        :param achieved_goal: shape ``(*batch, goal_dim)``.
        :param desired_goal: broadcastable to ``achieved_goal``.
        :param info: ``{"time_step": array}`` (broadcastable to ``batch``) or a sequence / object array of info
            dicts with ``"time_step"``.
        :return: float32 array of shape ``batch``.
        """
        success, time_steps = self._relabel(achieved_goal, desired_goal, info, need_time=True)
        return goal_reward_terminated_truncated(success, time_steps, self.max_episode_steps)[0]

    def compute_terminated(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: GoalInfo) -> np.ndarray:
        """
        Success (the episode terminates): goal equality, masked to ``1 <= j <= max_episode_steps`` when ``info``
        gives the time step (so the reset state never terminates). With ``info=None``: plain goal equality.

        :param achieved_goal: shape ``(*batch, goal_dim)``.
        :param desired_goal: broadcastable to ``achieved_goal``.
        :param info: either info form (see :meth:`compute_reward`) or ``None``.
        :return: bool array of shape ``batch``.
        """
        success, time_steps = self._relabel(achieved_goal, desired_goal, info, need_time=False)
        if time_steps is None:
            return success
        return goal_reward_terminated_truncated(success, time_steps, self.max_episode_steps)[1]

    def compute_truncated(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: GoalInfo) -> np.ndarray:
        """
        Time limit: ``j >= max_episode_steps`` and not terminated.

        :param achieved_goal: shape ``(*batch, goal_dim)``.
        :param desired_goal: broadcastable to ``achieved_goal``.
        :param info: either info form (see :meth:`compute_reward`).
        :return: bool array of shape ``batch``.
        """
        success, time_steps = self._relabel(achieved_goal, desired_goal, info, need_time=True)
        return goal_reward_terminated_truncated(success, time_steps, self.max_episode_steps)[2]
