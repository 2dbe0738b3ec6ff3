"""FetchPush with discrete velocity actions (thesis 4.1.3), over gymnasium-robotics' MuJoCo ``FetchPush``.

Eight actions add ``+-0.1`` or ``+-1.0`` to a persistent desired velocity of the gripper along ``x`` or ``y``
(clipped to ``[-1, 1]``); that velocity, with ``0`` for ``z`` and the gripper, is the 4-D continuous action sent
to the base env at every step. The observation is the base 25-D observation followed by the 4-D velocity
state (29-D, as the original HPG code; the thesis text says 28-D). The goal is the 3-D target of the block;
success is the base env's own distance test (block within ``distance_threshold`` = 0.05 of the target).

Reward rule of the package (``docs/dev_conventions.md``): ``T - j`` on success after ``j`` actions, with
``T = max_episode_steps + 1`` states, then termination; 0 otherwise. The default horizon is T = 50 states (at
most 49 actions, reward ``50 - j``), as REFERENCE.md and the original HPG code count it.

Requires the optional dependencies ``gymnasium-robotics`` and ``mujoco<3.12`` (``pip install
sb3_hindsight[robotics]``); they are imported only when the env is built.
"""

from __future__ import annotations

import copy
import re
from typing import Any, ClassVar, cast

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from sb3_hindsight.envs.core import OBS_KEYS, GoalEnv, GoalInfo, extract_time_steps, goal_reward_terminated_truncated
from sb3_hindsight.envs.registration import import_gymnasium_robotics

#: Velocity increments of the 8 actions along ``(x, y)``, in the original code's order:
#: ``+0.1 x, +0.1 y, -0.1 x, -0.1 y, +1 x, +1 y, -1 x, -1 y``.
ACTION_DELTAS = np.array(
    [[0.1, 0.0], [0.0, 0.1], [-0.1, 0.0], [0.0, -0.1], [1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]], dtype=np.float64
)
ACTION_NAMES = ("+0.1x", "+0.1y", "-0.1x", "-0.1y", "+1x", "+1y", "-1x", "-1y")
# The velocity is kept exactly, in integer tenths in [-10, 10], so that repeated +-0.1 steps never drift.
_DELTA_TENTHS = np.rint(ACTION_DELTAS * 10).astype(np.int64)
_MAX_TENTHS = 10

BASE_OBS_DIM = 25
VELOCITY_DIM = 4
GOAL_DIM = 3


def newest_fetch_push_id() -> str:
    """
    The newest sparse ``FetchPush-v*`` id registered by the installed gymnasium-robotics (``FetchPush-v4`` for 1.4).

    :return: the gymnasium id.
    """
    import_gymnasium_robotics()
    versions = [int(m.group(1)) for env_id in gym.registry if (m := re.fullmatch(r"FetchPush-v(\d+)", env_id))]
    if not versions:
        raise RuntimeError("gymnasium-robotics registers no FetchPush-v* env")
    return f"FetchPush-v{max(versions)}"


class FetchPushDiscreteEnv(GoalEnv):
    """
    Discrete-action FetchPush (thesis 4.1.3; REFERENCE "Environments").

    Observation dict (all float32): ``observation`` (29,) = base observation (25,) + velocity state
    ``(vx, vy, 0, 0)``; ``achieved_goal`` (3,) = block position; ``desired_goal`` (3,) = target.
    ``reset(seed=s)`` reseeds the base env with ``s`` (block and target positions are its only randomness) and
    zeroes the velocity. Success is tested on the float32 goals the env emits, with the base env's own
    ``compute_reward`` (sparse: distance ``<=`` threshold), so relabelling reproduces the step rewards exactly.

    :param max_episode_steps: maximum number of actions per episode (``T - 1``); 50 as in the thesis.
    :param base_env_id: gymnasium-robotics id of the base env; default the newest ``FetchPush-v*``.
    :param base_env_kwargs: extra keyword arguments for the base env (``reward_type`` is forced to sparse).
    :param render_mode: ``None`` or ``"rgb_array"`` (passed to the base env, which renders only when asked).
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 25}
    _state_excluded_attributes: ClassVar[tuple[str, ...]] = ("base_env",)

    def __init__(
        self,
        max_episode_steps: int = 49,
        base_env_id: str | None = None,
        base_env_kwargs: dict[str, Any] | None = None,
        render_mode: str | None = None,
    ) -> None:
        super().__init__(max_episode_steps=max_episode_steps, render_mode=render_mode)
        import_gymnasium_robotics()
        self.base_env_id = base_env_id or newest_fetch_push_id()
        kwargs = {**(base_env_kwargs or {}), "reward_type": "sparse"}
        # Any: a gymnasium-robotics MujocoFetchEnv, whose model/data/goal attributes gymnasium.Env does not declare.
        base_env = gym.make(self.base_env_id, disable_env_checker=True, render_mode=render_mode, **kwargs).unwrapped
        self.base_env: Any = cast(Any, base_env)
        base_space = self.base_env.observation_space["observation"]
        if base_space.shape != (BASE_OBS_DIM,):
            raise ValueError(f"{self.base_env_id}: expected a {BASE_OBS_DIM}-D observation, got {base_space.shape}")
        self.distance_threshold = float(self.base_env.distance_threshold)
        self.observation_space = spaces.Dict(
            {
                "observation": spaces.Box(-np.inf, np.inf, shape=(BASE_OBS_DIM + VELOCITY_DIM,), dtype=np.float32),
                "achieved_goal": spaces.Box(-np.inf, np.inf, shape=(GOAL_DIM,), dtype=np.float32),
                "desired_goal": spaces.Box(-np.inf, np.inf, shape=(GOAL_DIM,), dtype=np.float32),
            }
        )
        self.action_space = spaces.Discrete(len(ACTION_DELTAS))
        self._velocity_tenths = np.zeros(2, dtype=np.int64)
        self._obs: dict[str, np.ndarray] = {}

    # --- state -------------------------------------------------------------------------------------------
    @property
    def velocity(self) -> np.ndarray:
        """The desired velocity state ``(vx, vy, 0, 0)`` (float32), i.e. the continuous action sent to the arm."""
        velocity = np.zeros(VELOCITY_DIM, dtype=np.float32)
        velocity[:2] = self._velocity_tenths / 10.0
        return velocity

    def _make_obs(self, base_obs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        observation = np.concatenate([np.asarray(base_obs["observation"], dtype=np.float32), self.velocity])
        obs = {
            "observation": observation,
            "achieved_goal": np.asarray(base_obs["achieved_goal"], dtype=np.float32).copy(),
            "desired_goal": np.asarray(base_obs["desired_goal"], dtype=np.float32).copy(),
        }
        self._obs = obs
        return {key: obs[key].copy() for key in OBS_KEYS}

    def _get_simulator_state(self) -> dict[str, Any]:
        import mujoco

        base = self.base_env
        physics = np.empty(mujoco.mj_stateSize(base.model, mujoco.mjtState.mjSTATE_INTEGRATION))
        mujoco.mj_getState(base.model, base.data, physics, mujoco.mjtState.mjSTATE_INTEGRATION)
        return {"physics": physics, "goal": base.goal.copy(), "np_random": copy.deepcopy(base.np_random)}

    def _set_simulator_state(self, state: dict[str, Any]) -> None:
        import mujoco

        base = self.base_env
        mujoco.mj_setState(base.model, base.data, state["physics"], mujoco.mjtState.mjSTATE_INTEGRATION)
        mujoco.mj_forward(base.model, base.data)  # the positions the next action is computed from
        base.goal = state["goal"].copy()
        base.np_random = copy.deepcopy(state["np_random"])

    # --- gymnasium API -----------------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """
        Start an episode: base env reset (block and target drawn by it), velocity set to zero.

        :param seed: seeds this env and the base env (standard gymnasium semantics).
        :param options: passed to the base env's reset.
        :return: ``(observation dict, info)`` with ``info = {"is_success": False, "time_step": 0}``.
        """
        super().reset(seed=seed)
        base_obs, _ = self.base_env.reset(seed=seed, options=options)
        self._velocity_tenths[:] = 0
        return self._make_obs(base_obs), self._start_episode()

    def step(self, action: int):
        """
        Add the action's increment to the velocity state (clipped to ``[-1, 1]``) and send it to the arm.

        :param action: index in ``0..7`` (see :data:`ACTION_NAMES`).
        :return: ``(obs, reward, terminated, truncated, info)``; info holds ``is_success`` and ``time_step``.
        """
        action = int(action)
        if not 0 <= action < len(ACTION_DELTAS):
            raise ValueError(f"Invalid action {action}, expected 0..{len(ACTION_DELTAS) - 1}")
        self._velocity_tenths = np.clip(self._velocity_tenths + _DELTA_TENTHS[action], -_MAX_TENTHS, _MAX_TENTHS)
        base_obs, _, _, _, _ = self.base_env.step(self.velocity)
        obs = self._make_obs(base_obs)
        self.time_step += 1
        success = self.goal_success(obs["achieved_goal"], obs["desired_goal"])
        reward, terminated, truncated = goal_reward_terminated_truncated(
            success, np.asarray(self.time_step), self.max_episode_steps
        )
        info = {"is_success": bool(terminated), "time_step": self.time_step}
        return obs, float(reward), bool(terminated), bool(truncated), info

    def render(self) -> np.ndarray | None:
        """The base env's RGB frame with ``render_mode="rgb_array"`` (needs OpenGL then), else ``None``."""
        return self.base_env.render() if self.render_mode == "rgb_array" else None

    def close(self) -> None:
        """Close the base env."""
        self.base_env.close()
        super().close()

    # --- vectorised relabelling --------------------------------------------------------------------------
    def goal_success(self, achieved_goal: np.ndarray, desired_goal: np.ndarray) -> np.ndarray:
        """
        The base env's success test, vectorised: its sparse ``compute_reward`` is 0 iff the distance is within
        ``distance_threshold``.

        :param achieved_goal: block positions, shape ``(*batch, 3)``.
        :param desired_goal: targets, broadcastable to ``achieved_goal``.
        :return: bool array of shape ``batch``.
        """
        achieved_goal, desired_goal = np.broadcast_arrays(
            np.asarray(achieved_goal, dtype=np.float32), np.asarray(desired_goal, dtype=np.float32)
        )
        return np.asarray(self.base_env.compute_reward(achieved_goal, desired_goal, {}) == 0)

    def _success_and_time(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: GoalInfo, need_time: bool):
        success = self.goal_success(achieved_goal, desired_goal)
        time_steps = extract_time_steps(info, success.shape)
        if time_steps is None and need_time:
            raise ValueError("info must provide 'time_step' (a dict of arrays or a sequence of info dicts)")
        return success, time_steps

    def compute_reward(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: GoalInfo) -> np.ndarray:
        """
        Reward ``T - j`` where the block is within the threshold of ``desired_goal`` after ``j >= 1`` actions.

        :param achieved_goal: shape ``(*batch, 3)``.
        :param desired_goal: broadcastable to ``achieved_goal``.
        :param info: ``{"time_step": array}`` (broadcastable to ``batch``) or a sequence / object array of info
            dicts with ``"time_step"``.
        :return: float32 array of shape ``batch``.
        """
        success, time_steps = self._success_and_time(achieved_goal, desired_goal, info, need_time=True)
        return goal_reward_terminated_truncated(success, time_steps, self.max_episode_steps)[0]

    def compute_terminated(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: GoalInfo) -> np.ndarray:
        """
        Success (the episode terminates), masked to ``1 <= j <= max_episode_steps`` when ``info`` gives ``j``;
        with ``info=None`` plain success.

        :param achieved_goal: shape ``(*batch, 3)``.
        :param desired_goal: broadcastable to ``achieved_goal``.
        :param info: either info form (see :meth:`compute_reward`) or ``None``.
        :return: bool array of shape ``batch``.
        """
        success, time_steps = self._success_and_time(achieved_goal, desired_goal, info, need_time=False)
        if time_steps is None:
            return success
        return goal_reward_terminated_truncated(success, time_steps, self.max_episode_steps)[1]

    def compute_truncated(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: GoalInfo) -> np.ndarray:
        """
        Time limit: ``j >= max_episode_steps`` and not terminated.

        :param achieved_goal: shape ``(*batch, 3)``.
        :param desired_goal: broadcastable to ``achieved_goal``.
        :param info: either info form (see :meth:`compute_reward`).
        :return: bool array of shape ``batch``.
        """
        success, time_steps = self._success_and_time(achieved_goal, desired_goal, info, need_time=True)
        return goal_reward_terminated_truncated(success, time_steps, self.max_episode_steps)[2]
