"""Ms. Pac-man as a goal-conditional task (thesis 4.1.4), directly over the Arcade Learning Environment (ale-py).

Dynamics
    4 actions (up, right, left, down), each repeated for 13 frames; no sticky actions (repeat probability 0)
    and no random start: ALE's Ms. Pac-man is fully deterministic given the actions. At reset the start-up
    phase, in which Ms. Pac-man cannot move, is skipped with :data:`STARTUP_FRAMES` no-op frames (the joystick
    is first read on the frame after them; measured, see ``tests/test_ms_pacman.py``). The post-start-up
    emulator state is built once per env instance and restored at every reset.

Goals
    The screen is partitioned into a 14 x 19 grid (:func:`ram_to_cell`). The achieved goal is the cell that
    holds Ms. Pac-man, read every step from RAM (player x / y bytes :data:`RAM_PLAYER_X` / :data:`RAM_PLAYER_Y`;
    the sprite's screen centre is about ``(x - 8.5, y + 5.5)``, checked against the screen in the tests).
    Desired goals are drawn uniformly from the reachable cells (:data:`REACHABLE_CELLS`, 160 cells) other than
    the initial one (:data:`INITIAL_CELL`): 159 goals.

Termination
    On reaching the goal (reward ``T - j``, ``T = max_episode_steps + 1 = 28``), on losing a life, or after
    ``max_episode_steps = 27`` actions (truncation; T = 28 states as REFERENCE.md and the original code count
    it). A life counts as lost at the capture by a ghost, when the
    game enters its death animation (RAM byte :data:`RAM_GAME_PHASE` in :data:`DEATH_PHASE_VALUES`); the lives
    counter itself only drops ~77 frames (6 steps) later, at the end of the animation. With
    ``end_on_capture=False`` the episode ends at that drop instead (as the original HPG code).
    :meth:`compute_terminated` reports success only: a relabelled episode ends where the original one did.

Observation
    4 stacked 84 x 84 uint8 grayscale frames, channel-first ``(4, 84, 84)`` (SB3 image convention). Frame ``k``
    is taken at frame ``4k`` (0, 4, 8, 12) of the 13-frame step as the per-channel maximum of that frame and the
    one before it, converted to grayscale (ITU-R 601 luma), cropped to the maze (rows 2-169, columns 2-157 of the
    210 x 160 screen, as the original code) and resized to 84 x 84 by area averaging (:func:`preprocess_frame`).
    The resize is exact integer arithmetic in numpy (no OpenCV / PIL, no BLAS), so observations are
    bit-identical on every machine. One stored observation is 28,224 bytes.

Reachable cells
    :data:`REACHABLE_CELLS` is a committed table computed by :func:`find_reachable_cells` (script
    ``benchmarks/studies/ms_pacman_cells/build_ms_pacman_cells.py``): a breadth-first search over emulator states
    from the post-start-up state, trying every action and keeping the states whose (player position, direction byte,
    frame parity) is new, with the ghosts parked in their pen (RAM writes, search only) so that no branch dies. The
    search at 2-frame granularity (every player position) and the one at the env's 13-frame steps give the same 160
    cells, all within 17 steps of the start, and the table equals the ``is_valid_goal`` table of the original
    HPG code. ``tests/test_ms_pacman.py`` reruns the fast search and checks it against the table.

Requires the optional dependency ``ale-py >= 0.12`` (ships the ROM; ``pip install sb3_hindsight[atari]``),
imported only when the env is built.
"""

from __future__ import annotations

import collections
import math
from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces

from sb3_hindsight.envs.core import GoalEnv

# --- ALE / ROM facts (measured on ale-py 0.12, ROM "Ms. Pac-Man (1982) (Atari)", MD5 87e79cd4...) ---------------
ROM_NAME = "ms_pacman"
#: ALE action codes of the env's actions, in order: up, right, left, down.
ALE_ACTIONS = (2, 3, 4, 5)
ACTION_NAMES = ("up", "right", "left", "down")
NOOP = 0
FRAME_SKIP = 13
#: Frames of a step (0-based) at which a stacked frame is taken (each the max with the frame before).
CAPTURE_FRAMES = (0, 4, 8, 12)
#: No-op frames skipped at reset: the game ignores input and Ms. Pac-man stands still before them.
STARTUP_FRAMES = 264
RAM_PLAYER_X = 10
RAM_PLAYER_Y = 16
#: RAM byte of the game phase: 255 in normal play, 73..83 during the death animation, 51..53 while a ghost
#: is being eaten, other values during the start-up / respawn sequences.
RAM_GAME_PHASE = 39
DEATH_PHASE_VALUES = (73, 83)
#: RAM bytes of the four ghosts' x and y (used only to park the ghosts in :func:`find_reachable_cells`).
RAM_GHOSTS_X = (6, 7, 8, 9)
RAM_GHOSTS_Y = (12, 13, 14, 15)
_GHOST_PEN_RAM = (88, 80)
#: Player RAM position after the start-up phase.
INITIAL_RAM_POSITION = (88, 98)

# --- the 14 x 19 goal grid ------------------------------------------------------------------------------------
GRID_SHAPE = (14, 19)
#: The sprite's screen centre is about ``(ram_x - 8.5, ram_y + 5.5)`` (the screen shows the previous frame's RAM).
RAM_TO_SCREEN_OFFSET = (-8.5, 5.5)
#: Column edges in RAM x: the vertical corridors lie on an 8-pixel lattice in each half of the (mirror-symmetric)
#: maze, the two halves 4 pixels apart; columns are centred on the lattice points (ram x 18, 26, ..., 82 | 88 |
#: 94, ..., 158), the middle one 6 pixels wide. Column = number of edges ``<= x`` (the side tunnels fall in the
#: outer columns).
COLUMN_EDGES = np.array([22 + 8 * k for k in range(8)] + [85, 91] + [98 + 8 * k for k in range(8)], dtype=np.int64)
#: Rows are 12-pixel bands of the screen centre ``y = ram_y + 5.5``: row = floor((2 ram_y + 11) / 24).
ROW_HEIGHT = 12

_REACHABLE_ROWS = (
    "1111011111111101111",
    "1001010000000101001",
    "1111111111111111111",
    "0101001000001001010",
    "1101111111111111011",
    "0100001000001000010",
    "0111111000001111110",
    "0100001000001000010",
    "1101111111111111011",
    "0101010100010101010",
    "1111010111110101111",
    "1001011100011101001",
    "1001000100010001001",
    "1111111111111111111",
)
#: Bool ``(14, 19)`` table of the cells Ms. Pac-man can occupy (see the module docstring for how it was built).
REACHABLE_CELLS = np.array([[c == "1" for c in row] for row in _REACHABLE_ROWS], dtype=bool)
#: The cell of the player after the start-up phase (never a desired goal).
INITIAL_CELL = (8, 9)

# --- frame preprocessing --------------------------------------------------------------------------------------
SCREEN_SHAPE = (210, 160, 3)
CROP_ROWS = (2, 170)
CROP_COLS = (2, 158)
FRAME_SIZE = 84
OBS_SHAPE = (len(CAPTURE_FRAMES), FRAME_SIZE, FRAME_SIZE)
_LUMA = (299, 587, 114)  # ITU-R 601 luma weights x 1000


def _area_weights(n_in: int, n_out: int) -> np.ndarray:
    """Integer area-resampling weights ``(n_out, n_in)`` (each row sums to ``n_in / gcd(n_in, n_out)``)."""
    weights = np.zeros((n_out, n_in), dtype=np.int64)
    for j in range(n_out):
        for p in range(n_in):
            weights[j, p] = max(0, min((p + 1) * n_out, (j + 1) * n_in) - max(p * n_out, j * n_in))
    return weights // math.gcd(n_in, n_out)


def _column_taps() -> tuple[np.ndarray, np.ndarray]:
    """The (at most 3) input columns and integer weights of every output column of the 156 -> 84 area resize."""
    weights = _area_weights(CROP_COLS[1] - CROP_COLS[0], FRAME_SIZE)
    n_taps = int((weights > 0).sum(axis=1).max())
    index = np.zeros((n_taps, FRAME_SIZE), dtype=np.int64)
    tap_weights = np.zeros((n_taps, FRAME_SIZE), dtype=np.int32)
    for j in range(FRAME_SIZE):
        nonzero = np.flatnonzero(weights[j])
        index[: len(nonzero), j] = nonzero
        tap_weights[: len(nonzero), j] = weights[j, nonzero]
    return index, tap_weights


assert CROP_ROWS[1] - CROP_ROWS[0] == 2 * FRAME_SIZE, "rows are resized by summing pairs"
_COL_INDEX, _COL_WEIGHTS = _column_taps()
_DENOMINATOR = 2 * int(_COL_WEIGHTS[:, 0].sum()) * sum(_LUMA)  # 2 rows x 13 column units x 1000


def preprocess_frame(previous_rgb: np.ndarray, rgb: np.ndarray) -> np.ndarray:
    """
    One observation frame from two consecutive screens: per-channel max, grayscale, crop, area resize to 84 x 84.

    Integer arithmetic throughout (luma x 1000, rows summed in pairs, columns by the exact 13/7 area weights),
    with one rounding division at the end: bit-identical everywhere, and no BLAS call (small matrix products
    are slow under a multithreaded BLAS on busy cores).

    :param previous_rgb: the screen before ``rgb``, uint8 ``(210, 160, 3)``.
    :param rgb: the screen, uint8 ``(210, 160, 3)``.
    :return: uint8 ``(84, 84)``.
    """
    (r0, r1), (c0, c1) = CROP_ROWS, CROP_COLS
    maxed = np.maximum(previous_rgb[r0:r1, c0:c1], rgb[r0:r1, c0:c1]).astype(np.int32)
    luma = maxed[..., 0] * _LUMA[0] + maxed[..., 1] * _LUMA[1] + maxed[..., 2] * _LUMA[2]  # (168, 156)
    rows = luma[0::2] + luma[1::2]  # (84, 156)
    resized = rows[:, _COL_INDEX[0]] * _COL_WEIGHTS[0]
    for tap in range(1, len(_COL_INDEX)):
        resized += rows[:, _COL_INDEX[tap]] * _COL_WEIGHTS[tap]
    return ((resized + _DENOMINATOR // 2) // _DENOMINATOR).astype(np.uint8)


def ram_to_cell(ram_x: Any, ram_y: Any) -> tuple[np.ndarray, np.ndarray]:
    """
    Grid cell of a player RAM position (vectorised).

    :param ram_x: player x byte(s).
    :param ram_y: player y byte(s).
    :return: ``(row, col)`` int64 arrays, clipped to the grid.
    """
    x = np.asarray(ram_x, dtype=np.int64)
    y = np.asarray(ram_y, dtype=np.int64)
    row = np.clip((2 * y + 11) // (2 * ROW_HEIGHT), 0, GRID_SHAPE[0] - 1)
    col = np.searchsorted(COLUMN_EDGES, x, side="right")
    return row, col


def make_ale(seed: int = 0) -> Any:
    """
    An ALE interface with the Ms. Pac-man ROM shipped by ale-py: no sticky actions, one frame per ``act``.

    :param seed: ALE's random seed (unused by the game without sticky actions).
    :return: the ``ale_py.ALEInterface``.
    """
    from ale_py import ALEInterface, LoggerMode, __version__, roms

    ALEInterface.setLoggerMode(LoggerMode.Error)
    ale = ALEInterface()
    ale.setInt("random_seed", int(seed))
    ale.setFloat("repeat_action_probability", 0.0)
    ale.setInt("frame_skip", 1)
    rom_path = roms.get_rom_path(ROM_NAME)
    if rom_path is None:
        raise FileNotFoundError(f"ale-py {__version__} ships no {ROM_NAME!r} ROM; ale-py >= 0.9 includes it.")
    ale.loadROM(rom_path)
    return ale


def find_reachable_cells(frames_per_action: int = 2, max_states: int = 200_000) -> tuple[np.ndarray, np.ndarray]:
    """
    Breadth-first search of the cells the player can occupy, from the post-start-up state.

    Every expanded state tries the four actions for ``frames_per_action`` frames; a child is kept when its
    (player x, player y, RAM byte 56, frame parity) is new. The ghosts are parked in their pen before every frame
    (RAM writes; the env itself never does this), so no branch is cut short by a capture.

    :param frames_per_action: frames per action: 2 (the joystick is read every other frame) visits every player
        position in about a second; 13 (the env's step) takes about 25 s and gives the same cells.
    :param max_states: safety cap on the number of states expanded.
    :return: ``(reachable, actions)``: bool ``(14, 19)`` table of reachable cells, and int ``(14, 19)`` table of
        the fewest actions (of ``frames_per_action`` frames) that first reach each cell (-1 where unreachable).
    """
    ale = make_ale()
    ale.reset_game()
    for _ in range(STARTUP_FRAMES):
        ale.act(NOOP)
    lives = ale.lives()

    def act(action: int) -> None:
        for i in RAM_GHOSTS_X:
            ale.setRAM(i, _GHOST_PEN_RAM[0])
        for i in RAM_GHOSTS_Y:
            ale.setRAM(i, _GHOST_PEN_RAM[1])
        ale.act(action)

    def key(depth: int) -> tuple[int, int, int, int]:
        ram = ale.getRAM()
        return int(ram[RAM_PLAYER_X]), int(ram[RAM_PLAYER_Y]), int(ram[56]), (depth * frames_per_action) % 2

    actions = np.full(GRID_SHAPE, -1, dtype=np.int64)
    actions[INITIAL_CELL] = 0
    seen = {key(0)}
    queue = collections.deque([(ale.cloneState(), 0)])
    while queue and len(seen) < max_states:
        state, depth = queue.popleft()
        for action in ALE_ACTIONS:
            ale.restoreState(state)
            for _ in range(frames_per_action):
                act(action)
            ram = ale.getRAM()
            phase = int(ram[RAM_GAME_PHASE])
            if ale.lives() < lives or ale.game_over() or DEATH_PHASE_VALUES[0] <= phase <= DEATH_PHASE_VALUES[1]:
                continue
            row, col = ram_to_cell(ram[RAM_PLAYER_X], ram[RAM_PLAYER_Y])
            if actions[int(row), int(col)] < 0:
                actions[int(row), int(col)] = depth + 1
            child = key(depth + 1)
            if child not in seen:
                seen.add(child)
                queue.append((ale.cloneState(), depth + 1))
    return actions >= 0, actions


class MsPacmanGoalEnv(GoalEnv):
    """
    Goal-conditional Ms. Pac-man (thesis 4.1.4; REFERENCE "Environments"). See the module docstring.

    Observation dict: ``observation`` uint8 ``(4, 84, 84)``; ``achieved_goal`` / ``desired_goal`` float32
    ``(row, col)`` cells of the 14 x 19 grid. ``step`` info also holds ``life_lost`` (bool) and ``lives``.
    ``reset(seed=s)`` is deterministic for a given ``s`` (the goal draw is the only randomness);
    ``reset(options={"goal": (row, col)})`` sets the goal explicitly.

    :param max_episode_steps: maximum number of actions per episode (``T - 1``); 28 as in the thesis.
    :param end_on_capture: end the episode at the capture by a ghost (default) rather than when the lives
        counter drops at the end of the death animation (the original code).
    :param render_mode: ``None`` or ``"rgb_array"`` (the last emulator screen, no extra emulation).
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 60 / FRAME_SKIP}
    _state_excluded_attributes: ClassVar[tuple[str, ...]] = ("ale", "_start")  # _start: the start-up, replayed on demand

    def __init__(self, max_episode_steps: int = 27, end_on_capture: bool = True, render_mode: str | None = None) -> None:
        super().__init__(max_episode_steps=max_episode_steps, render_mode=render_mode)
        self.end_on_capture = bool(end_on_capture)
        self.ale = make_ale()
        if tuple(self.ale.getScreenDims()) != SCREEN_SHAPE[:2]:
            raise RuntimeError(f"Unexpected ALE screen size {self.ale.getScreenDims()}")
        self.observation_space = spaces.Dict(
            {
                "observation": spaces.Box(0, 255, shape=OBS_SHAPE, dtype=np.uint8),
                "achieved_goal": spaces.Box(0.0, np.array(GRID_SHAPE, dtype=np.float32) - 1, shape=(2,), dtype=np.float32),
                "desired_goal": spaces.Box(0.0, np.array(GRID_SHAPE, dtype=np.float32) - 1, shape=(2,), dtype=np.float32),
            }
        )
        self.action_space = spaces.Discrete(len(ALE_ACTIONS))
        cells = np.argwhere(REACHABLE_CELLS)
        self.goal_cells = cells[np.any(cells != np.array(INITIAL_CELL), axis=1)].astype(np.float32)
        self._screens = (np.zeros(SCREEN_SHAPE, dtype=np.uint8), np.zeros(SCREEN_SHAPE, dtype=np.uint8))
        self._latest = 0  # index in self._screens of the most recent screen
        self._ram = np.zeros(128, dtype=np.uint8)
        self._frames = np.zeros(OBS_SHAPE, dtype=np.uint8)
        self._position = INITIAL_RAM_POSITION
        self._lives = 0
        self._start: tuple[Any, np.ndarray, np.ndarray] | None = None
        self.goal = self.goal_cells[0].copy()
        self.achieved_goal = np.array(INITIAL_CELL, dtype=np.float32)

    # --- emulation ---------------------------------------------------------------------------------------
    def _repeat(self, ale_action: int) -> bool:
        """
        Play ``ale_action`` for 13 frames, filling ``self._frames`` and tracking the player position.

        :return: whether a life was lost during the step.
        """
        ale, screens = self.ale, self._screens
        life_lost = False
        for i in range(FRAME_SKIP):
            ale.act(ale_action)
            if not life_lost:
                ale.getRAM(self._ram)
                phase = int(self._ram[RAM_GAME_PHASE])
                if ale.lives() < self._lives or ale.game_over():
                    # The respawn moves the player in this very frame: keep the position of the frame before.
                    life_lost = True
                else:
                    self._position = (int(self._ram[RAM_PLAYER_X]), int(self._ram[RAM_PLAYER_Y]))
                    life_lost = self.end_on_capture and DEATH_PHASE_VALUES[0] <= phase <= DEATH_PHASE_VALUES[1]
            if i % 4 == 0:  # frames 0, 4, 8, 12: max with the screen before
                newest = 1 - self._latest
                ale.getScreenRGB(screens[newest])
                self._frames[i // 4] = preprocess_frame(screens[self._latest], screens[newest])
                self._latest = newest
            elif i % 4 == 3:  # frames 3, 7, 11: the "screen before" of the next capture
                ale.getScreenRGB(screens[self._latest])
        return life_lost

    def _build_start(self) -> None:
        """Play the start-up phase once and keep the emulator state, screen and frame stack after it."""
        self.ale.reset_game()
        self._lives = self.ale.lives()
        for _ in range(STARTUP_FRAMES - FRAME_SKIP - 1):
            self.ale.act(NOOP)
        self.ale.act(NOOP)
        self.ale.getScreenRGB(self._screens[self._latest])
        self._repeat(NOOP)
        if self._position != INITIAL_RAM_POSITION:
            raise RuntimeError(f"Unexpected start position {self._position} (another ROM?)")
        self._start = (self.ale.cloneState(), self._screens[self._latest].copy(), self._frames.copy())

    def _get_simulator_state(self) -> Any:
        return self.ale.cloneState(include_rng=True)

    def _set_simulator_state(self, state: Any) -> None:
        self.ale.restoreState(state)

    @property
    def player_ram_position(self) -> tuple[int, int]:
        """The player's RAM ``(x, y)`` after the last step (the one the achieved goal is computed from)."""
        return self._position

    @property
    def last_screen(self) -> np.ndarray:
        """Copy of the last emulator screen, uint8 ``(210, 160, 3)``."""
        return self._screens[self._latest].copy()

    def _get_obs(self) -> dict[str, np.ndarray]:
        return {
            "observation": self._frames.copy(),
            "achieved_goal": self.achieved_goal.copy(),
            "desired_goal": self.goal.copy(),
        }

    # --- gymnasium API -----------------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """
        Restore the post-start-up state and draw a goal uniformly from the non-initial reachable cells.

        :param seed: reseeds ``self.np_random`` when given.
        :param options: ``{"goal": (row, col)}`` to choose the goal (a non-initial reachable cell).
        :return: ``(observation dict, info)`` with ``info = {"is_success": False, "time_step": 0}``.
        """
        super().reset(seed=seed)
        if self._start is None:
            self._build_start()
        assert self._start is not None
        state, screen, frames = self._start
        self.ale.restoreState(state)
        self._screens[self._latest][:] = screen
        self._frames[:] = frames
        self._lives = self.ale.lives()
        self._position = INITIAL_RAM_POSITION
        self.achieved_goal = np.array(INITIAL_CELL, dtype=np.float32)
        if options is not None and options.get("goal") is not None:
            goal = np.asarray(options["goal"], dtype=np.float32).reshape(2)
            if not np.any(np.all(self.goal_cells == goal, axis=1)):
                raise ValueError(f"Goal {tuple(goal)} is not a non-initial reachable cell")
            self.goal = goal
        else:
            self.goal = self.goal_cells[int(self.np_random.integers(len(self.goal_cells)))].copy()
        return self._get_obs(), self._start_episode()

    def step(self, action: int):
        """
        Repeat the action for 13 frames.

        :param action: 0 up, 1 right, 2 left, 3 down.
        :return: ``(obs, reward, terminated, truncated, info)``; info holds ``is_success``, ``time_step``,
            ``life_lost`` and ``lives``.
        """
        action = int(action)
        if not 0 <= action < len(ALE_ACTIONS):
            raise ValueError(f"Invalid action {action}, expected 0..{len(ALE_ACTIONS) - 1}")
        life_lost = self._repeat(ALE_ACTIONS[action])
        row, col = ram_to_cell(*self._position)
        self.achieved_goal = np.array([row, col], dtype=np.float32)
        reward, terminated, truncated, info = self._finish_step(self.achieved_goal, self.goal)
        if life_lost and not terminated:
            terminated, truncated = True, False
        info["life_lost"] = life_lost
        info["lives"] = int(self.ale.lives())
        return self._get_obs(), reward, terminated, truncated, info

    def render(self) -> np.ndarray | None:
        """``"rgb_array"``: the last emulator screen (uint8 ``(210, 160, 3)``)."""
        if self.render_mode == "rgb_array":
            return self.last_screen
        return None
