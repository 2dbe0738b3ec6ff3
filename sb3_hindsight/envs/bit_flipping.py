"""Bit flipping (thesis 4.1.1): reach a random configuration of ``k`` bits from all zeros in at most ``k`` flips; as
options, from a random start and towards the fixed goal of all ones, as SB3's ``BitFlippingEnv``."""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces

from sb3_hindsight.envs.core import OBS_KEYS, GoalEnv


def render_bits_rgb(state: np.ndarray, goal: np.ndarray, cell: int = 16) -> np.ndarray:
    """
    Picture of one bit-flipping state: top row the current bits, bottom row the goal (white = 1, black = 0,
    a red frame marks the bits that differ).

    :param state: the ``k`` current bits.
    :param goal: the ``k`` goal bits.
    :param cell: side of one bit in pixels.
    :return: uint8 image of shape ``(2 * cell, k * cell, 3)``.
    """
    state = np.asarray(state) > 0.5
    goal = np.asarray(goal) > 0.5
    rows = np.stack([state, goal]).astype(np.uint8) * 255
    img = np.repeat(np.repeat(rows, cell, axis=0), cell, axis=1)
    img = np.repeat(img[:, :, None], 3, axis=2)
    for i in np.flatnonzero(state != goal):
        img[:cell, i * cell : (i + 1) * cell][[0, -1], :] = (255, 0, 0)
        img[:cell, i * cell : (i + 1) * cell][:, [0, -1]] = (255, 0, 0)
    return img


class BitFlippingEnv(GoalEnv):
    """
    Bit flipping with ``n_bits = k`` bits (thesis 4.1.1, REFERENCE "Environments").

    By default the state starts at all zeros and the goal is uniform over ``{0,1}^k`` (the start is *not* excluded:
    such a goal needs two flips, since the reset state is never checked). Action ``i`` flips bit ``i``. At most ``k``
    actions (``T = k + 1`` states); reaching the goal after ``j`` actions gives ``k + 1 - j`` and terminates.
    Observation, achieved goal and desired goal are float32 0/1 vectors of length ``k``.
    Optimal expected return: 4.992 for ``k = 8``, 9.000 for ``k = 16``.

    Most third-party goal envs start elsewhere: ``start="uniform"`` draws the start uniformly (and a uniform goal
    then differs from it), and ``goal="ones"`` fixes the goal at all ones (SB3's ``BitFlippingEnv``, whose start is
    uniform too). Every goal is reachable within the ``k`` actions.

    :param n_bits: number of bits ``k``.
    :param start: ``"zeros"`` (the thesis) or ``"uniform"``.
    :param goal: ``"uniform"`` (the thesis) or ``"ones"``.
    :param render_mode: ``None``, ``"ansi"`` or ``"rgb_array"``.
    """

    STARTS = ("zeros", "uniform")
    GOALS = ("uniform", "ones")

    def __init__(self, n_bits: int = 8, start: str = "zeros", goal: str = "uniform", render_mode: str | None = None) -> None:
        if n_bits < 1:
            raise ValueError(f"n_bits must be >= 1, got {n_bits}")
        if start not in self.STARTS:
            raise ValueError(f"start must be one of {self.STARTS}, got {start!r}")
        if goal not in self.GOALS:
            raise ValueError(f"goal must be one of {self.GOALS}, got {goal!r}")
        super().__init__(max_episode_steps=n_bits, render_mode=render_mode)
        self.n_bits = int(n_bits)
        self.start, self.goal_distribution = start, goal
        self.observation_space = spaces.Dict(
            {key: spaces.Box(0.0, 1.0, shape=(self.n_bits,), dtype=np.float32) for key in OBS_KEYS}
        )
        self.action_space = spaces.Discrete(self.n_bits)
        self.state = np.zeros(self.n_bits, dtype=np.float32)
        self.goal = np.zeros(self.n_bits, dtype=np.float32)

    def _random_bits(self, rng: np.random.Generator) -> np.ndarray:
        # each bit is 1 with probability exactly 1/2 (uniform over {0,1}^k); much cheaper than rng.integers(0, 2, k)
        return (rng.random(self.n_bits) < 0.5).astype(np.float32)

    def sample_episode(self, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """
        Draw one episode's start and goal (the only random draws of an episode; the numpy VecEnv calls this too).
        The thesis's configuration draws the goal alone, ``rng.random(n_bits) < 0.5``.

        :param rng: the env's generator.
        :return: float32 0/1 vectors of length ``n_bits``: the start state and the goal.
        """
        state = self._random_bits(rng) if self.start == "uniform" else np.zeros(self.n_bits, dtype=np.float32)
        if self.goal_distribution == "ones":
            return state, np.ones(self.n_bits, dtype=np.float32)
        goal = self._random_bits(rng)
        while self.start == "uniform" and np.array_equal(goal, state):
            goal = self._random_bits(rng)
        return state, goal

    def _get_obs(self) -> dict[str, np.ndarray]:
        return {"observation": self.state.copy(), "achieved_goal": self.state.copy(), "desired_goal": self.goal.copy()}

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """
        Start an episode (by default all-zero state, uniform goal; see the class's ``start`` and ``goal``).

        :param seed: reseeds ``self.np_random`` when given (standard gymnasium semantics).
        :param options: unused.
        :return: ``(observation dict, info)`` with ``info = {"is_success": False, "time_step": 0}``.
        """
        super().reset(seed=seed)
        self.state, self.goal = self.sample_episode(self.np_random)
        return self._get_obs(), self._start_episode()

    def step(self, action: int):
        """
        Flip bit ``action``.

        :param action: index of the bit to flip.
        :return: ``(obs, reward, terminated, truncated, info)``; info holds ``is_success`` and ``time_step``.
        """
        action = int(action)
        if not 0 <= action < self.n_bits:
            raise ValueError(f"Invalid action {action} for {self.n_bits} bits")
        self.state[action] = 1.0 - self.state[action]
        reward, terminated, truncated, info = self._finish_step(self.state, self.goal)
        return self._get_obs(), reward, terminated, truncated, info

    def render(self) -> str | np.ndarray | None:
        """Render the current bits and the goal (``"ansi"``: text, ``"rgb_array"``: image)."""
        if self.render_mode == "ansi":
            bits = "".join(str(int(b)) for b in self.state)
            goal = "".join(str(int(b)) for b in self.goal)
            return f"state {bits}\ngoal  {goal}\nt={self.time_step}/{self.max_episode_steps}"
        if self.render_mode == "rgb_array":
            return render_bits_rgb(self.state, self.goal)
        return None
