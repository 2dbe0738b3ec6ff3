"""Numpy-batched SB3 VecEnvs of the package's goal envs, and :func:`make_goal_vec_env`.

A :class:`GoalVecEnv` steps all ``n_envs`` sub-envs as arrays. It is bit-for-bit the same as ``n_envs`` single
envs seeded ``seed + i`` in a ``DummyVecEnv`` of ``Monitor``-wrapped envs (what SB3's ``make_vec_env`` builds):
it keeps one ``np.random.Generator`` per sub-env, created exactly as gymnasium's ``reset(seed=...)`` does, and
draws from it only at resets, through the single env's own sampling method. Infos follow SB3: every step gives
``is_success``, ``time_step`` and ``TimeLimit.truncated``; an episode end adds ``terminal_observation`` and
``episode`` (``{"r", "l", "t"}`` like ``Monitor``), and the sub-env is reset automatically.
"""

from __future__ import annotations

import copy
import time
from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.envs.registration import load_env_creator
from gymnasium.utils import seeding
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv
from stable_baselines3.common.vec_env.base_vec_env import VecEnvIndices, VecEnvObs, VecEnvStepReturn

from sb3_hindsight.envs.bit_flipping import BitFlippingEnv, render_bits_rgb
from sb3_hindsight.envs.core import GoalEnv, GoalInfo, goal_reward_terminated_truncated
from sb3_hindsight.envs.grid_world import GridWorldEnv, render_grid_rgb
from sb3_hindsight.envs.registration import register_envs, register_third_party

_GOAL_METHODS = ("compute_reward", "compute_terminated", "compute_truncated")
_STATEFUL_METHODS = ("reset", "step", "render", "close")


class GoalVecEnv(VecEnv):
    """
    Base of the numpy-batched VecEnvs: seeding, auto-reset, SB3/Monitor infos, relabelling methods.

    A template instance of the single env (``self.template``) holds the configuration (spaces, horizon,
    sampling methods, relabelling methods); the per-env state lives in arrays. Subclasses implement
    :meth:`_reset_indices`, :meth:`_advance`, :meth:`_observations` and optionally :meth:`_env_attr` /
    :meth:`_render_env`.

    :param n_envs: number of sub-envs.
    :param env_class: the single-env class (a subclass of the class's ``env_class``); default ``env_class``.
    :param env_kwargs: keyword arguments of the single env's constructor.
    """

    env_class: type[GoalEnv] = GoalEnv

    def __init__(self, n_envs: int = 1, env_class: type[GoalEnv] | None = None, **env_kwargs: Any) -> None:
        if n_envs < 1:
            raise ValueError(f"n_envs must be >= 1, got {n_envs}")
        env_class = env_class or self.env_class
        if not issubclass(env_class, self.env_class):
            raise TypeError(f"{type(self).__name__} needs a subclass of {self.env_class.__name__}, got {env_class}")
        self.env_kwargs = dict(env_kwargs)
        self.template = env_class(**env_kwargs)
        self._rngs: list[np.random.Generator | None] = [None] * n_envs
        self._rng_seeds: list[int | None] = [None] * n_envs
        self.num_envs = n_envs  # needed by get_attr during VecEnv.__init__
        super().__init__(n_envs, self.template.observation_space, self.template.action_space)
        self.max_episode_steps = self.template.max_episode_steps
        self._arange = np.arange(n_envs)
        self._t = np.zeros(n_envs, dtype=np.int64)
        self._ep_return = np.zeros(n_envs, dtype=np.float64)
        self._t_start = time.time()
        self._actions: np.ndarray | None = None
        self._needs_reset = True

    @property
    def horizon(self) -> int:
        """The horizon ``T`` in states (``max_episode_steps + 1``)."""
        return self.max_episode_steps + 1

    @property
    def time_steps(self) -> np.ndarray:
        """Actions taken so far in each sub-env's current episode (copy)."""
        return self._t.copy()

    # --- hooks for subclasses -----------------------------------------------------------------------------
    def _reset_indices(self, indices: np.ndarray, rngs: list[np.random.Generator]) -> None:
        """Start new episodes in the sub-envs ``indices``, drawing from ``rngs`` (one per index, in order)."""
        raise NotImplementedError

    def _advance(self, actions: np.ndarray) -> np.ndarray:
        """Apply one action per sub-env (``self._t`` is still the pre-step count); return goal equality (bool)."""
        raise NotImplementedError

    def _observations(self) -> dict[str, np.ndarray]:
        """Fresh (not aliased) observation arrays of all sub-envs."""
        raise NotImplementedError

    def _env_attr(self, name: str, index: int) -> Any:
        """Per-env attribute ``name`` of sub-env ``index``; raise ``KeyError`` when it is not per-env state."""
        if name == "np_random":
            return self._rng(index)
        if name == "time_step":
            return int(self._t[index])
        raise KeyError(name)

    def _render_env(self, index: int) -> np.ndarray:
        """RGB image of sub-env ``index``."""
        raise NotImplementedError

    # --- RNGs ---------------------------------------------------------------------------------------------
    def _rng(self, index: int) -> np.random.Generator:
        rng = self._rngs[index]
        if rng is None:  # gymnasium creates an unseeded generator lazily in the same way
            rng, self._rng_seeds[index] = seeding.np_random()
            self._rngs[index] = rng
        return rng

    def _start(self, indices: np.ndarray) -> None:
        indices = np.asarray(indices, dtype=np.int64)
        self._reset_indices(indices, [self._rng(i) for i in indices.tolist()])
        self._t[indices] = 0
        self._ep_return[indices] = 0.0
        for i in indices.tolist():
            self.reset_infos[i] = {"is_success": False, "time_step": 0}

    # --- VecEnv API ---------------------------------------------------------------------------------------
    def reset(self) -> VecEnvObs:
        """
        Reset all sub-envs; a seed set by :meth:`seed` reseeds sub-env ``i`` with ``seed + i`` (used once).

        :return: the observation dict of arrays.
        """
        for i, seed in enumerate(self._seeds):
            if seed is not None:
                self._rngs[i], self._rng_seeds[i] = seeding.np_random(seed)
        self._start(self._arange)
        self._reset_seeds()
        self._reset_options()
        self._needs_reset = False
        return self._observations()

    def step_async(self, actions: np.ndarray) -> None:
        """
        :param actions: one discrete action per sub-env, shape ``(n_envs,)``.
        """
        self._actions = actions

    def step_wait(self) -> VecEnvStepReturn:
        """
        Step all sub-envs; finished ones are reset and their infos get ``terminal_observation`` / ``episode``.

        :return: ``(obs, rewards float32, dones bool, infos)``.
        """
        if self._needs_reset:
            raise RuntimeError("Call reset() before step()")
        if self._actions is None:
            raise RuntimeError("Call step_async() before step_wait()")
        actions = np.asarray(self._actions).reshape(-1).astype(np.int64, copy=False)
        self._actions = None
        if actions.shape[0] != self.num_envs:
            raise ValueError(f"Expected {self.num_envs} actions, got shape {np.shape(actions)}")
        n_actions = self.action_space.n  # type: ignore[attr-defined]
        if actions.min() < 0 or actions.max() >= n_actions:
            raise ValueError(f"Actions must be in [0, {n_actions}), got {actions}")

        success = self._advance(actions)
        self._t += 1
        rewards, terminated, truncated = goal_reward_terminated_truncated(success, self._t, self.max_episode_steps)
        dones = terminated | truncated
        self._ep_return += rewards
        obs = self._observations()
        infos: list[dict[str, Any]] = [
            {"is_success": s, "time_step": j, "TimeLimit.truncated": tr}
            for s, j, tr in zip(terminated.tolist(), self._t.tolist(), truncated.tolist(), strict=True)
        ]
        done_idx = np.flatnonzero(dones)
        if done_idx.size:
            terminal = {key: value[done_idx] for key, value in obs.items()}
            elapsed = round(time.time() - self._t_start, 6)
            returns, lengths = self._ep_return[done_idx].tolist(), self._t[done_idx].tolist()
            for m, i in enumerate(done_idx.tolist()):
                infos[i]["terminal_observation"] = {key: value[m] for key, value in terminal.items()}
                infos[i]["episode"] = {"r": round(returns[m], 6), "l": lengths[m], "t": elapsed}
            self._start(done_idx)
            obs = self._observations()
        return obs, rewards, dones, infos

    def close(self) -> None:
        """Nothing to release."""
        self.template.close()

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """
        Per-env state (``np_random``, ``time_step``, the current goal, ...) per sub-env; any other attribute is
        read from the shared template env (the configuration, identical for all sub-envs).

        :param attr_name: attribute name.
        :param indices: sub-env indices.
        :return: one value per index.
        """
        values = []
        for i in self._get_indices(indices):
            try:
                values.append(self._env_attr(attr_name, int(i)))
            except KeyError:
                values.append(getattr(self.template, attr_name))
        return values

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """
        Set a configuration attribute on the shared template env (all sub-envs share it, and it takes effect at
        the next episode draws). Setting it for a subset of the sub-envs is not supported.

        :param attr_name: attribute name.
        :param value: new value.
        :param indices: must cover all sub-envs (or be ``None``).
        """
        if sorted(int(i) for i in self._get_indices(indices)) != list(range(self.num_envs)):
            raise NotImplementedError(f"{type(self).__name__} shares one configuration; set attributes for all envs")
        setattr(self.template, attr_name, value)

    def env_method(self, method_name: str, *method_args, indices: VecEnvIndices = None, **method_kwargs) -> list[Any]:
        """
        Call a method once per index: the relabelling methods (``compute_reward`` etc.) and other stateless
        methods of the template env. Stateful methods (``reset``, ``step``, ...) are not available per sub-env.

        :param method_name: method name.
        :param method_args: positional arguments.
        :param indices: sub-env indices.
        :param method_kwargs: keyword arguments.
        :return: one result per index.
        """
        if method_name in _STATEFUL_METHODS:
            raise NotImplementedError(f"{type(self).__name__} cannot call {method_name!r} on single sub-envs")
        method = getattr(self, method_name) if method_name in _GOAL_METHODS else getattr(self.template, method_name)
        return [method(*method_args, **method_kwargs) for _ in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None) -> list[bool]:
        """
        The sub-envs behave as if wrapped in ``Monitor`` (they emit its ``episode`` info) and in nothing else.

        :param wrapper_class: wrapper class.
        :param indices: sub-env indices.
        :return: one bool per index.
        """
        return [wrapper_class is Monitor for _ in self._get_indices(indices)]

    def get_state(self) -> dict[str, Any]:
        """
        A deep copy of everything that evolves (per-env arrays, RNGs, pending seeds), for exact resumption.

        :return: state for :meth:`set_state`.
        """
        return copy.deepcopy({key: value for key, value in self.__dict__.items() if key != "template"})

    def set_state(self, state: dict[str, Any]) -> None:
        """
        Restore a state from :meth:`get_state` (of a VecEnv of the same class and configuration).

        :param state: the saved state.
        """
        if state.get("num_envs") != self.num_envs:
            raise ValueError(f"The saved env state has {state.get('num_envs')} sub-envs, this VecEnv has {self.num_envs}.")
        self.__dict__.update(copy.deepcopy(state))

    def get_images(self) -> Sequence[np.ndarray | None]:
        """RGB images of all sub-envs (needs ``render_mode="rgb_array"``)."""
        if self.render_mode != "rgb_array":
            return [None for _ in range(self.num_envs)]
        return [self._render_env(i) for i in range(self.num_envs)]

    # --- relabelling --------------------------------------------------------------------------------------
    def compute_reward(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: GoalInfo) -> np.ndarray:
        """Same as the single env's :meth:`~sb3_hindsight.envs.core.GoalEnv.compute_reward`."""
        return self.template.compute_reward(achieved_goal, desired_goal, info)

    def compute_terminated(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: GoalInfo) -> np.ndarray:
        """Same as the single env's :meth:`~sb3_hindsight.envs.core.GoalEnv.compute_terminated`."""
        return self.template.compute_terminated(achieved_goal, desired_goal, info)

    def compute_truncated(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: GoalInfo) -> np.ndarray:
        """Same as the single env's :meth:`~sb3_hindsight.envs.core.GoalEnv.compute_truncated`."""
        return self.template.compute_truncated(achieved_goal, desired_goal, info)


class BitFlippingVecEnv(GoalVecEnv):
    """
    ``n_envs`` :class:`~sb3_hindsight.envs.bit_flipping.BitFlippingEnv` stepped as arrays.

    :param n_envs: number of sub-envs.
    :param env_class: the single-env class (default ``BitFlippingEnv``).
    :param env_kwargs: ``n_bits`` (default 8), ``start``, ``goal``, ``render_mode``.
    """

    env_class = BitFlippingEnv
    template: BitFlippingEnv

    def __init__(self, n_envs: int = 1, env_class: type[GoalEnv] | None = None, **env_kwargs: Any) -> None:
        super().__init__(n_envs, env_class, **env_kwargs)
        self.n_bits = self.template.n_bits
        self._state = np.zeros((n_envs, self.n_bits), dtype=np.float32)
        self._goal = np.zeros((n_envs, self.n_bits), dtype=np.float32)

    def _reset_indices(self, indices: np.ndarray, rngs: list[np.random.Generator]) -> None:
        starts, goals = zip(*(self.template.sample_episode(rng) for rng in rngs), strict=True)
        self._state[indices] = np.stack(starts)
        self._goal[indices] = np.stack(goals)

    def _advance(self, actions: np.ndarray) -> np.ndarray:
        flipped = 1.0 - self._state[self._arange, actions]
        self._state[self._arange, actions] = flipped
        return (self._state == self._goal).all(axis=1)

    def _observations(self) -> dict[str, np.ndarray]:
        return {"observation": self._state.copy(), "achieved_goal": self._state.copy(), "desired_goal": self._goal.copy()}

    def _env_attr(self, name: str, index: int) -> Any:
        if name == "state":
            return self._state[index].copy()
        if name == "goal":
            return self._goal[index].copy()
        return super()._env_attr(name, index)

    def _render_env(self, index: int) -> np.ndarray:
        return render_bits_rgb(self._state[index], self._goal[index])


class GridWorldVecEnv(GoalVecEnv):
    """
    ``n_envs`` :class:`~sb3_hindsight.envs.grid_world.GridWorldEnv` stepped as arrays (the action noise comes
    from each episode's noise block, drawn at reset exactly as the single env draws it).

    :param n_envs: number of sub-envs.
    :param env_class: the single-env class (``GridWorldEnv`` or a subclass such as ``FourRoomsEnv``).
    :param env_kwargs: ``layout``, ``max_episode_steps``, ``noise``, ``render_mode``.
    """

    env_class = GridWorldEnv
    template: GridWorldEnv

    def __init__(self, n_envs: int = 1, env_class: type[GoalEnv] | None = None, **env_kwargs: Any) -> None:
        super().__init__(n_envs, env_class, **env_kwargs)
        self.layout = self.template.layout
        self._next_cell = self.layout.next_cell
        self._coords = self.layout.cell_coords
        self._cell = np.zeros(n_envs, dtype=np.int64)
        self._goal_cell = np.zeros(n_envs, dtype=np.int64)
        self._replace = np.zeros((n_envs, self.max_episode_steps), dtype=bool)
        self._random_actions = np.zeros((n_envs, self.max_episode_steps), dtype=np.int64)

    def _reset_indices(self, indices: np.ndarray, rngs: list[np.random.Generator]) -> None:
        sample = self.template.sample_episode
        starts, goals, replace, random_actions = zip(*[sample(rng) for rng in rngs], strict=True)
        self._cell[indices] = starts
        self._goal_cell[indices] = goals
        self._replace[indices] = np.stack(replace)
        self._random_actions[indices] = np.stack(random_actions)

    def _advance(self, actions: np.ndarray) -> np.ndarray:
        j = self._t  # every sub-env has j < max_episode_steps here (it is reset at the limit)
        actions = np.where(self._replace[self._arange, j], self._random_actions[self._arange, j], actions)
        self._cell = self._next_cell[self._cell, actions]
        return self._cell == self._goal_cell

    def _observations(self) -> dict[str, np.ndarray]:
        position = self._coords[self._cell]
        return {"observation": position, "achieved_goal": position.copy(), "desired_goal": self._coords[self._goal_cell]}

    def _env_attr(self, name: str, index: int) -> Any:
        if name == "cell":
            return int(self._cell[index])
        if name == "goal_cell":
            return int(self._goal_cell[index])
        if name == "position":
            return self._coords[self._cell[index]].copy()
        if name == "goal":
            return self._coords[self._goal_cell[index]].copy()
        return super()._env_attr(name, index)

    def _render_env(self, index: int) -> np.ndarray:
        return render_grid_rgb(self.layout, int(self._cell[index]), int(self._goal_cell[index]))


NUMPY_VEC_ENVS: dict[type[GoalEnv], type[GoalVecEnv]] = {BitFlippingEnv: BitFlippingVecEnv, GridWorldEnv: GridWorldVecEnv}
"""Single-env class -> numpy VecEnv class (subclasses of a key use the same VecEnv)."""


def numpy_vec_env_class(env_class: Any) -> type[GoalVecEnv] | None:
    """
    :param env_class: a single-env class (or anything else).
    :return: the numpy VecEnv class for it, or ``None`` when there is none.
    """
    if not isinstance(env_class, type):
        return None
    for base, vec_class in NUMPY_VEC_ENVS.items():
        if issubclass(env_class, base):
            return vec_class
    return None


class StatefulDummyVecEnv(DummyVecEnv):
    """
    SB3's ``DummyVecEnv`` plus :meth:`get_state` / :meth:`set_state`, for sub-envs that have them (the package's
    FetchPush and Ms. Pac-man envs): a run can then stop between any two steps and continue exactly.
    """

    def get_state(self) -> dict[str, Any] | None:
        """
        A deep copy of everything that evolves: this VecEnv's buffers and seeds, each wrapper's attributes
        (``Monitor``'s episode so far, ...) and each sub-env's :meth:`~sb3_hindsight.envs.core.GoalEnv.get_state`.

        :return: state for :meth:`set_state`, or ``None`` when a sub-env has no ``get_state``.
        """
        if not all(hasattr(env.unwrapped, "get_state") for env in self.envs):
            return None
        sub_envs = []
        for env in self.envs:
            wrappers = []
            while isinstance(env, gym.Wrapper):
                wrappers.append(copy.deepcopy({key: value for key, value in vars(env).items() if key != "env"}))
                env = env.env
            sub_envs.append({"wrappers": wrappers, "env": env.get_state()})  # type: ignore[attr-defined]
        own = copy.deepcopy({key: value for key, value in self.__dict__.items() if key != "envs"})
        return {"vec_env": own, "sub_envs": sub_envs}

    def set_state(self, state: dict[str, Any]) -> None:
        """
        Restore a state from :meth:`get_state` (of a VecEnv of the same env and configuration).

        :param state: the saved state.
        """
        if len(state["sub_envs"]) != self.num_envs:
            raise ValueError(f"The saved env state has {len(state['sub_envs'])} sub-envs, this VecEnv has {self.num_envs}.")
        for env, saved in zip(self.envs, state["sub_envs"], strict=True):
            for attributes in saved["wrappers"]:
                vars(env).update(copy.deepcopy(attributes))
                env = env.env  # type: ignore[attr-defined]
            env.set_state(saved["env"])  # type: ignore[attr-defined]
        self.__dict__.update(copy.deepcopy(state["vec_env"]))


def make_goal_vec_env(
    env_id: str | Callable[..., gym.Env],
    n_envs: int = 1,
    seed: int | None = None,
    env_kwargs: dict[str, Any] | None = None,
) -> VecEnv:
    """
    Build a VecEnv: our numpy-batched VecEnv when ``env_id`` is one of ours (a registered id whose entry point
    is a bit-flipping / grid-world env class, or such a class itself), for any ``n_envs``; otherwise SB3's
    ``make_vec_env`` (a :class:`StatefulDummyVecEnv` of ``Monitor``-wrapped envs). Seeding is the same in both
    cases: sub-env ``i`` is seeded ``seed + i`` at the first reset (a random base seed when ``seed`` is ``None``).

    :param env_id: a gymnasium id (e.g. ``"sb3_hindsight/FourRooms-v0"``) or an env class / callable.
    :param n_envs: number of sub-envs.
    :param seed: base seed.
    :param env_kwargs: keyword arguments for the env constructor (override the registered ones).
    :return: the VecEnv.
    """
    env_kwargs = dict(env_kwargs or {})
    env_class: Any = env_id
    kwargs = env_kwargs
    if isinstance(env_id, str):
        register_envs()
        register_third_party(env_id)
        env_class = None
        if env_id in gym.registry:
            spec = gym.spec(env_id)
            entry_point = spec.entry_point
            env_class = load_env_creator(entry_point) if isinstance(entry_point, str) else entry_point
            kwargs = {**spec.kwargs, **env_kwargs}
    vec_class = numpy_vec_env_class(env_class)
    if vec_class is None:
        return make_vec_env(env_id, n_envs=n_envs, seed=seed, env_kwargs=env_kwargs, vec_env_cls=StatefulDummyVecEnv)
    vec_env = vec_class(n_envs, env_class, **kwargs)
    vec_env.seed(seed)
    if seed is not None:
        vec_env.action_space.seed(seed)
    return vec_env
