"""Grid worlds (thesis 4.1.2): empty room and four rooms, one class parametrised by a layout."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from gymnasium import spaces

from sb3_hindsight.envs.core import OBS_KEYS, GoalEnv

#: Action index -> (row delta, col delta): up, down, left, right.
ACTION_DELTAS = np.array([[-1, 0], [1, 0], [0, -1], [0, 1]], dtype=np.int64)
ACTION_NAMES = ("up", "down", "left", "right")


@dataclass(frozen=True, eq=False)
class GridLayout:
    """
    A grid-world layout: walls, candidate start cells and candidate goal cells (cells are ``(row, col)``).

    :param name: short name.
    :param walls: bool array ``(n_rows, n_cols)``, ``True`` for a wall cell.
    :param start_cells: the cells an episode may start from (drawn uniformly).
    :param goal_cells: the cells a goal may be (drawn uniformly).
    :param noise: default probability that the chosen action is replaced by one drawn uniformly from all four.
    """

    name: str
    walls: np.ndarray
    start_cells: tuple[tuple[int, int], ...]
    goal_cells: tuple[tuple[int, int], ...]
    noise: float = 0.0
    # derived tables (filled in __post_init__)
    next_cell: np.ndarray = field(init=False, repr=False, compare=False)
    cell_coords: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        walls = np.asarray(self.walls, dtype=bool)
        n_rows, n_cols = walls.shape
        for row, col in self.start_cells + self.goal_cells:
            if walls[row, col]:
                raise ValueError(f"Layout {self.name!r}: start/goal cell {(row, col)} is a wall")
        rows, cols = np.divmod(np.arange(n_rows * n_cols), n_cols)
        next_cell = np.empty((n_rows * n_cols, len(ACTION_DELTAS)), dtype=np.int64)
        for a, (dr, dc) in enumerate(ACTION_DELTAS):
            new_r, new_c = rows + dr, cols + dc
            inside = (new_r >= 0) & (new_r < n_rows) & (new_c >= 0) & (new_c < n_cols)
            new_r, new_c = np.where(inside, new_r, rows), np.where(inside, new_c, cols)
            blocked = walls[new_r, new_c]
            next_cell[:, a] = np.where(blocked, rows * n_cols + cols, new_r * n_cols + new_c)
        object.__setattr__(self, "walls", walls)
        object.__setattr__(self, "next_cell", next_cell)
        object.__setattr__(self, "cell_coords", np.stack([rows, cols], axis=1).astype(np.float32))

    @property
    def shape(self) -> tuple[int, int]:
        """``(n_rows, n_cols)``."""
        return self.walls.shape  # type: ignore[return-value]

    @property
    def n_cells(self) -> int:
        """Number of cells (walls included); cell index is ``row * n_cols + col``."""
        return int(self.walls.size)

    def cell_index(self, row: int, col: int) -> int:
        """
        :param row: row.
        :param col: column.
        :return: the flat cell index ``row * n_cols + col``.
        """
        return int(row) * self.shape[1] + int(col)

    @property
    def start_indices(self) -> np.ndarray:
        """Flat indices of the start cells."""
        return np.array([self.cell_index(r, c) for r, c in self.start_cells], dtype=np.int64)

    @property
    def goal_indices(self) -> np.ndarray:
        """Flat indices of the goal cells."""
        return np.array([self.cell_index(r, c) for r, c in self.goal_cells], dtype=np.int64)


def empty_room_layout(size: int = 11) -> GridLayout:
    """
    Empty room: no walls, start ``(0, 0)``, goals uniform over every other cell, no action noise.

    :param size: side of the square grid.
    :return: the layout.
    """
    walls = np.zeros((size, size), dtype=bool)
    cells = [(r, c) for r in range(size) for c in range(size)]
    return GridLayout("empty_room", walls, ((0, 0),), tuple(cell for cell in cells if cell != (0, 0)), noise=0.0)


def four_rooms_layout() -> GridLayout:
    """
    Four rooms (11x11): walls on column 5, on row 5 for columns 0-4 and on row 6 for columns 6-10, with doors
    (open wall cells) at (5, 1), (2, 5), (6, 8), (9, 5). Start uniform over the four corners; goals uniform over
    the valid cells that are not corners; action noise 0.2.

    :return: the layout.
    """
    size = 11
    walls = np.zeros((size, size), dtype=bool)
    walls[:, 5] = True
    walls[5, 0:5] = True
    walls[6, 6:11] = True
    for row, col in ((5, 1), (2, 5), (6, 8), (9, 5)):
        walls[row, col] = False
    corners = ((0, 0), (0, size - 1), (size - 1, 0), (size - 1, size - 1))
    goals = tuple((r, c) for r in range(size) for c in range(size) if not walls[r, c] and (r, c) not in corners)
    return GridLayout("four_rooms", walls, corners, goals, noise=0.2)


LAYOUTS = {"empty_room": empty_room_layout, "four_rooms": four_rooms_layout}
"""Built-in layouts by name."""


def get_layout(layout: str | GridLayout) -> GridLayout:
    """
    :param layout: a name from :data:`LAYOUTS` (``"empty_room"``, ``"four_rooms"``) or a :class:`GridLayout`.
    :return: the layout.
    """
    if isinstance(layout, GridLayout):
        return layout
    if layout not in LAYOUTS:
        raise ValueError(f"Unknown layout {layout!r}, expected one of {sorted(LAYOUTS)} or a GridLayout")
    return LAYOUTS[layout]()


#: The groups of :func:`goal_groups`, nearest first.
GOAL_GROUPS = ("same room", "adjacent room", "far room", "door")


def room_labels(layout: GridLayout) -> np.ndarray:
    """
    The room of every cell: the connected free cells once the doors are taken out. A door is a free cell with a wall
    (or the grid's edge) on both sides along one axis and free cells on both sides along the other.

    :param layout: the layout.
    :return: ``(n_rows, n_cols)`` int array: rooms 0, 1, ..., -1 for walls, -2 for doors.
    """
    walls = layout.walls
    blocked = np.pad(walls, 1, constant_values=True)  # the edge counts as a wall
    up, down, left, right = blocked[:-2, 1:-1], blocked[2:, 1:-1], blocked[1:-1, :-2], blocked[1:-1, 2:]
    doors = ~walls & ((up & down & ~left & ~right) | (left & right & ~up & ~down))
    labels = np.where(walls, -1, np.where(doors, -2, -3))
    n_rooms = 0
    for start in zip(*np.nonzero(labels == -3), strict=True):
        if labels[start] != -3:
            continue
        stack = [start]
        labels[start] = n_rooms
        while stack:
            row, col = stack.pop()
            for d_row, d_col in ACTION_DELTAS:
                r, c = row + d_row, col + d_col
                if 0 <= r < labels.shape[0] and 0 <= c < labels.shape[1] and labels[r, c] == -3:
                    labels[r, c] = n_rooms
                    stack.append((r, c))
        n_rooms += 1
    return labels


def goal_groups(layout: GridLayout, start_cells: np.ndarray, goal_cells: np.ndarray) -> np.ndarray:
    """
    Where each goal lies from its episode's start: ``"same room"``, ``"adjacent room"`` (one door away), ``"far room"``
    or ``"door"`` (the goal is a door cell).

    :param layout: the layout.
    :param start_cells: ``(N,)`` flat start cells.
    :param goal_cells: ``(N,)`` flat goal cells.
    :return: ``(N,)`` array of names from :data:`GOAL_GROUPS`.
    """
    labels = room_labels(layout).ravel()
    n_rooms = int(labels.max()) + 1
    adjacent = np.eye(n_rooms, dtype=bool)
    for door in np.flatnonzero(labels == -2):
        rooms = {int(labels[layout.next_cell[door, action]]) for action in range(len(ACTION_DELTAS))} - {-1, -2}
        for first in rooms:
            for second in rooms:
                adjacent[first, second] = True
    start_rooms, goal_rooms = labels[np.asarray(start_cells)], labels[np.asarray(goal_cells)]
    if (start_rooms < 0).any():
        raise ValueError(f"Layout {layout.name!r}: every start cell must lie in a room, not on a wall or a door.")
    safe_goal_rooms = np.maximum(goal_rooms, 0)
    same = start_rooms == goal_rooms
    next_door = adjacent[start_rooms, safe_goal_rooms] & ~same
    names = np.where(same, GOAL_GROUPS[0], np.where(next_door, GOAL_GROUPS[1], GOAL_GROUPS[2]))
    return np.where(goal_rooms == -2, GOAL_GROUPS[3], names)


def render_grid_rgb(layout: GridLayout, cell: int, goal_cell: int, pixels: int = 8) -> np.ndarray:
    """
    Picture of one grid-world state: walls black, floor white, goal green, agent blue.

    :param layout: the layout.
    :param cell: flat index of the agent's cell.
    :param goal_cell: flat index of the goal cell.
    :param pixels: side of one cell in pixels.
    :return: uint8 image ``(n_rows * pixels, n_cols * pixels, 3)``.
    """
    img = np.where(layout.walls[:, :, None], 0, 255).astype(np.uint8).repeat(3, axis=2)
    n_cols = layout.shape[1]
    img[goal_cell // n_cols, goal_cell % n_cols] = (0, 200, 0)
    img[cell // n_cols, cell % n_cols] = (0, 0, 255)
    return np.repeat(np.repeat(img, pixels, axis=0), pixels, axis=1)


class GridWorldEnv(GoalEnv):
    """
    Goal-conditional grid world (thesis 4.1.2, REFERENCE "Environments").

    Actions 0-3 move up, down, left, right; moving into a wall or off the grid leaves the agent in place. With
    probability ``noise`` the chosen action is replaced by one drawn uniformly from all four. Observation,
    achieved goal and desired goal are the float32 ``(row, col)`` of the agent / the goal. Reaching the goal
    after ``j`` actions gives ``T - j`` (``T = max_episode_steps + 1 = 32``) and terminates.

    Randomness: at reset the env draws, from ``self.np_random`` and in this order, the start (only if the
    layout has several start cells, ``rng.integers(n_starts)``), the goal (``rng.integers(n_goals)``), and (only
    if ``noise > 0``) the whole episode's noise block ``u = rng.random((2, max_episode_steps))``: action ``j``
    (1-based) is replaced by ``a_rand[j - 1] = floor(4 u[1, j - 1])`` when ``u[0, j - 1] < noise``. Steps draw
    nothing, which lets the numpy VecEnv reproduce it exactly.

    :param layout: ``"empty_room"``, ``"four_rooms"`` or a :class:`GridLayout`.
    :param max_episode_steps: maximum number of actions (31, so ``T = 32`` states).
    :param noise: action-replacement probability; ``None`` for the layout's default (empty room 0, four rooms 0.2).
    :param render_mode: ``None``, ``"ansi"`` or ``"rgb_array"``.
    """

    def __init__(
        self,
        layout: str | GridLayout = "empty_room",
        max_episode_steps: int = 31,
        noise: float | None = None,
        render_mode: str | None = None,
    ) -> None:
        super().__init__(max_episode_steps=max_episode_steps, render_mode=render_mode)
        self.layout = get_layout(layout)
        self.noise = float(self.layout.noise if noise is None else noise)
        if not 0.0 <= self.noise <= 1.0:
            raise ValueError(f"noise must be in [0, 1], got {self.noise}")
        n_rows, n_cols = self.layout.shape
        high = np.array([n_rows - 1, n_cols - 1], dtype=np.float32)
        self.observation_space = spaces.Dict(
            {key: spaces.Box(np.zeros(2, dtype=np.float32), high, dtype=np.float32) for key in OBS_KEYS}
        )
        self.action_space = spaces.Discrete(len(ACTION_DELTAS))
        self._start_indices = self.layout.start_indices
        self._goal_indices = self.layout.goal_indices
        self.cell = int(self._start_indices[0])
        self.goal_cell = int(self._goal_indices[0])
        self._replace = np.zeros(self.max_episode_steps, dtype=bool)
        self._random_actions = np.zeros(self.max_episode_steps, dtype=np.int64)

    def sample_episode(self, rng: np.random.Generator) -> tuple[int, int, np.ndarray, np.ndarray]:
        """
        Draw everything random about one episode (the numpy VecEnv calls this too, with each sub-env's generator).

        :param rng: the env's generator.
        :return: ``(start cell, goal cell, replace mask (max_episode_steps,) bool, random actions (max_episode_steps,)
            int64)`` with flat cell indices.
        """
        n_starts = len(self._start_indices)
        start = int(self._start_indices[rng.integers(n_starts)]) if n_starts > 1 else int(self._start_indices[0])
        goal = int(self._goal_indices[rng.integers(len(self._goal_indices))])
        if self.noise > 0.0:
            uniforms = rng.random((2, self.max_episode_steps))
            replace = uniforms[0] < self.noise
            # floor(4 u) is exactly uniform over the 4 actions (4 u is exact in floating point)
            random_actions = (uniforms[1] * len(ACTION_DELTAS)).astype(np.int64)
        else:
            replace = np.zeros(self.max_episode_steps, dtype=bool)
            random_actions = np.zeros(self.max_episode_steps, dtype=np.int64)
        return start, goal, replace, random_actions

    @property
    def position(self) -> np.ndarray:
        """The agent's ``(row, col)`` as float32."""
        return self.layout.cell_coords[self.cell].copy()

    @property
    def goal(self) -> np.ndarray:
        """The goal's ``(row, col)`` as float32."""
        return self.layout.cell_coords[self.goal_cell].copy()

    def _get_obs(self) -> dict[str, np.ndarray]:
        return {"observation": self.position, "achieved_goal": self.position, "desired_goal": self.goal}

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """
        Start an episode: draw start, goal and the episode's noise block.

        :param seed: reseeds ``self.np_random`` when given (standard gymnasium semantics).
        :param options: unused.
        :return: ``(observation dict, info)`` with ``info = {"is_success": False, "time_step": 0}``.
        """
        super().reset(seed=seed)
        self.cell, self.goal_cell, self._replace, self._random_actions = self.sample_episode(self.np_random)
        return self._get_obs(), self._start_episode()

    def step(self, action: int):
        """
        Move (the action may be replaced by the episode's pre-drawn noise).

        :param action: 0 up, 1 down, 2 left, 3 right.
        :return: ``(obs, reward, terminated, truncated, info)``; info holds ``is_success`` and ``time_step``.
        """
        action = int(action)
        if not 0 <= action < len(ACTION_DELTAS):
            raise ValueError(f"Invalid action {action}")
        j = self.time_step
        if j < self.max_episode_steps and self._replace[j]:
            action = int(self._random_actions[j])
        self.cell = int(self.layout.next_cell[self.cell, action])
        reward, terminated, truncated, info = self._finish_step(self.position, self.goal)
        return self._get_obs(), reward, terminated, truncated, info

    def render(self) -> str | np.ndarray | None:
        """Render the grid (``"ansi"``: ``#`` wall, ``A`` agent, ``G`` goal; ``"rgb_array"``: image)."""
        if self.render_mode == "ansi":
            chars = np.where(self.layout.walls, "#", ".")
            n_cols = self.layout.shape[1]
            chars[self.goal_cell // n_cols, self.goal_cell % n_cols] = "G"
            chars[self.cell // n_cols, self.cell % n_cols] = "A"
            return "\n".join("".join(row) for row in chars) + f"\nt={self.time_step}/{self.max_episode_steps}"
        if self.render_mode == "rgb_array":
            return render_grid_rgb(self.layout, self.cell, self.goal_cell)
        return None


class EmptyRoomEnv(GridWorldEnv):
    """
    :class:`GridWorldEnv` with the empty-room layout (optimal expected return 21.917).

    :param max_episode_steps: maximum number of actions.
    :param noise: action-replacement probability (default 0).
    :param render_mode: ``None``, ``"ansi"`` or ``"rgb_array"``.
    """

    def __init__(self, max_episode_steps: int = 31, noise: float | None = None, render_mode: str | None = None) -> None:
        super().__init__("empty_room", max_episode_steps=max_episode_steps, noise=noise, render_mode=render_mode)


class FourRoomsEnv(GridWorldEnv):
    """
    :class:`GridWorldEnv` with the four-rooms layout (optimal expected return 18.841).

    :param max_episode_steps: maximum number of actions.
    :param noise: action-replacement probability (default 0.2).
    :param render_mode: ``None``, ``"ansi"`` or ``"rgb_array"``.
    """

    def __init__(self, max_episode_steps: int = 31, noise: float | None = None, render_mode: str | None = None) -> None:
        super().__init__("four_rooms", max_episode_steps=max_episode_steps, noise=noise, render_mode=render_mode)
