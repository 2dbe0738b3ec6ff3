"""Goal-conditional Ms. Pac-man: RAM position reader against the screen, reachable cells, start-up skip,
frame preprocessing and stacking, termination rules, relabelling and deterministic resets."""

import numpy as np
import pytest

pytest.importorskip("ale_py")

import gymnasium as gym  # noqa: E402
from stable_baselines3.common.preprocessing import is_image_space, is_image_space_channels_first  # noqa: E402

import sb3_hindsight.envs  # noqa: E402, F401  (registers the ids)
from sb3_hindsight.envs import ms_pacman as mp  # noqa: E402
from sb3_hindsight.envs.ms_pacman import MsPacmanGoalEnv  # noqa: E402

T = 28  # horizon in states (REFERENCE.md, original code): at most 27 actions
MS_PACMAN_RGB = (210, 164, 74)
UP, RIGHT, LEFT, DOWN = range(4)


@pytest.fixture(scope="module")
def env():
    return MsPacmanGoalEnv()


def random_episode(env, seed, actions=None, options=None):
    """Play one episode (random actions from ``seed`` unless given); return per-step records."""
    obs, _ = env.reset(seed=seed, options=options)
    rng = np.random.default_rng(seed)
    steps = []
    done = False
    while not done:
        action = int(rng.integers(4)) if actions is None else actions[len(steps)]
        obs, reward, terminated, truncated, info = env.step(action)
        steps.append((obs, reward, terminated, truncated, info, env.player_ram_position, env.last_screen))
        done = terminated or truncated
    return steps


# --- spaces and memory ------------------------------------------------------------------------------------------
def test_spaces_and_memory_per_state(env):
    space = env.observation_space
    assert space["observation"].shape == (4, 84, 84) and space["observation"].dtype == np.uint8
    assert is_image_space(space["observation"]) and is_image_space_channels_first(space["observation"])
    assert space["achieved_goal"].shape == space["desired_goal"].shape == (2,)
    assert space["desired_goal"].dtype == np.float32
    assert env.action_space.n == 4 and env.max_episode_steps == T - 1 and env.horizon == T
    obs, info = env.reset(seed=0)
    assert info == {"is_success": False, "time_step": 0}
    assert all(space[key].contains(obs[key]) for key in obs)
    # memory note: one stored observation is 4 x 84 x 84 uint8 = 28,224 bytes
    assert obs["observation"].dtype == np.uint8 and obs["observation"].nbytes == 28_224
    # the returned arrays are copies, not views of the env's buffers
    obs["observation"][:] = 0
    obs2, *_ = env.step(RIGHT)
    assert obs2["observation"].any()


def test_registered_id():
    made = gym.make("sb3_hindsight/MsPacmanGoal-v0")
    obs, _ = made.reset(seed=1)
    assert obs["observation"].shape == (4, 84, 84)
    assert isinstance(made.unwrapped, MsPacmanGoalEnv)


# --- grid and reachable cells -----------------------------------------------------------------------------------
def test_reachable_cells_table():
    table = mp.REACHABLE_CELLS
    assert table.shape == mp.GRID_SHAPE == (14, 19)
    assert table.sum() == 160
    np.testing.assert_array_equal(table, table[:, ::-1])  # the maze is mirror-symmetric
    assert table[mp.INITIAL_CELL]
    row, col = mp.ram_to_cell(*mp.INITIAL_RAM_POSITION)
    assert (int(row), int(col)) == mp.INITIAL_CELL


def test_reachable_cells_rebuilt_by_search():
    """The committed table is what the breadth-first search over emulator states finds (2-frame granularity)."""
    reachable, actions = mp.find_reachable_cells(frames_per_action=2)
    np.testing.assert_array_equal(reachable, mp.REACHABLE_CELLS)
    assert actions[mp.INITIAL_CELL] == 0


def test_goals_are_non_initial_reachable_cells(env):
    assert len(env.goal_cells) == 159
    goals = set()
    for seed in range(400):
        obs, _ = env.reset(seed=seed)
        goals.add(tuple(int(v) for v in obs["desired_goal"]))
        np.testing.assert_array_equal(obs["achieved_goal"], mp.INITIAL_CELL)
    assert mp.INITIAL_CELL not in goals
    assert all(mp.REACHABLE_CELLS[goal] for goal in goals)
    assert len(goals) > 100  # uniform over 159 cells
    with pytest.raises(ValueError):
        env.reset(options={"goal": mp.INITIAL_CELL})
    with pytest.raises(ValueError):
        env.reset(options={"goal": (1, 1)})  # a wall


def test_ram_to_cell_vectorised():
    x = np.array([18, 21, 22, 84, 85, 90, 91, 158, 171, 12], dtype=np.uint8)
    y = np.array([2, 2, 26, 98, 98, 98, 98, 158, 50, 98], dtype=np.uint8)  # uint8 like the RAM: no overflow
    row, col = mp.ram_to_cell(x, y)
    np.testing.assert_array_equal(col, [0, 0, 1, 8, 9, 9, 10, 18, 18, 0])
    np.testing.assert_array_equal(row, [0, 0, 2, 8, 8, 8, 8, 13, 4, 8])


# --- the RAM position reader against the screen -----------------------------------------------------------------
def sprite_centre(screen):
    """Centre of Ms. Pac-man's yellow pixels in the maze area, or None when not cleanly visible."""
    mask = np.all(screen[:172] == MS_PACMAN_RGB, axis=2)
    ys, xs = np.nonzero(mask)
    if len(xs) < 20:
        return None
    if xs.max() - xs.min() > 8 or ys.max() - ys.min() > 10:  # partly off-screen in a tunnel, or not the sprite
        return None
    return (xs.min() + xs.max()) / 2.0, (ys.min() + ys.max()) / 2.0


def test_ram_position_agrees_with_screen(env):
    checked = agree = 0
    for seed in range(100, 200):
        steps = random_episode(env, seed)
        for obs, _, _, _, info, (ram_x, ram_y), screen in steps:
            row, col = mp.ram_to_cell(ram_x, ram_y)
            np.testing.assert_array_equal(obs["achieved_goal"], [row, col])  # the achieved goal comes from RAM
            if info["life_lost"]:
                continue
            centre = sprite_centre(screen)
            if centre is None:
                continue
            cx, cy = centre
            # sprite centre ~ (ram_x - 8.5, ram_y + 5.5), x modulo the 160-pixel screen (side tunnels); the
            # bounding box moves with the animation and the screen lags the RAM by one frame: within 3 px
            dx = (cx - (ram_x + mp.RAM_TO_SCREEN_OFFSET[0]) + 80) % 160 - 80
            assert abs(dx) <= 3, (cx, ram_x)
            assert abs(cy - (ram_y + mp.RAM_TO_SCREEN_OFFSET[1])) <= 3, (cy, ram_y)
            if not 8 <= cx <= 152:
                continue  # in a tunnel mouth: the sprite is drawn on the other side
            screen_row, screen_col = mp.ram_to_cell(
                round(cx - mp.RAM_TO_SCREEN_OFFSET[0]), round(cy - mp.RAM_TO_SCREEN_OFFSET[1])
            )
            assert abs(int(screen_row) - int(row)) + abs(int(screen_col) - int(col)) <= 1
            checked += 1
            agree += int(screen_row == row and screen_col == col)
        if checked >= 200:
            break
    assert checked >= 200
    assert agree / checked >= 0.9


# --- start-up phase ---------------------------------------------------------------------------------------------
def test_startup_phase_is_skipped():
    ale = mp.make_ale()
    reference = []
    ale.reset_game()
    for _ in range(mp.STARTUP_FRAMES):
        ale.act(mp.NOOP)
        ram = ale.getRAM()
        reference.append(ram.copy())
        assert (int(ram[mp.RAM_PLAYER_X]), int(ram[mp.RAM_PLAYER_Y])) == mp.INITIAL_RAM_POSITION  # cannot move
    after_startup = ale.cloneState()
    for action in mp.ALE_ACTIONS:  # input during the start-up changes nothing
        ale.reset_game()
        for _ in range(mp.STARTUP_FRAMES):
            ale.act(action)
        np.testing.assert_array_equal(ale.getRAM(), reference[-1])
    # ... and is read on the very next frame
    ale.restoreState(after_startup)
    ale.act(mp.NOOP)
    noop_ram = ale.getRAM().copy()
    ale.restoreState(after_startup)
    ale.act(mp.ALE_ACTIONS[RIGHT])
    assert not np.array_equal(ale.getRAM(), noop_ram)


def test_first_action_moves_player(env):
    env.reset(seed=0)
    env.step(RIGHT)
    x, y = env.player_ram_position
    assert x > mp.INITIAL_RAM_POSITION[0] and y == mp.INITIAL_RAM_POSITION[1]


# --- frames -----------------------------------------------------------------------------------------------------
def area_resize_reference(image, out_h, out_w):
    """Plain-loop area average: each output pixel is the mean of the input over its rectangle."""
    in_h, in_w = image.shape
    out = np.zeros((out_h, out_w))
    for i in range(out_h):
        y0, y1 = i * in_h / out_h, (i + 1) * in_h / out_h
        for j in range(out_w):
            x0, x1 = j * in_w / out_w, (j + 1) * in_w / out_w
            total = 0.0
            for y in range(int(np.floor(y0)), int(np.ceil(y1))):
                wy = min(y + 1, y1) - max(y, y0)
                for x in range(int(np.floor(x0)), int(np.ceil(x1))):
                    total += wy * (min(x + 1, x1) - max(x, x0)) * image[y, x]
            out[i, j] = total / ((y1 - y0) * (x1 - x0))
    return out


def test_preprocess_frame_against_reference():
    rng = np.random.default_rng(0)
    previous = rng.integers(0, 256, size=mp.SCREEN_SHAPE, dtype=np.uint8)
    screen = rng.integers(0, 256, size=mp.SCREEN_SHAPE, dtype=np.uint8)
    frame = mp.preprocess_frame(previous, screen)
    assert frame.shape == (84, 84) and frame.dtype == np.uint8
    # per-channel max, then luma, then crop (rows 2-169, cols 2-157), then area resize
    maxed = np.maximum(previous, screen)[2:170, 2:158].astype(np.float64)
    luma = maxed @ np.array([0.299, 0.587, 0.114])
    reference = area_resize_reference(luma, 84, 84)
    assert np.abs(frame - reference).max() <= 0.5 + 1e-6  # exact up to the final rounding
    for value in (0, 255):
        constant = np.full(mp.SCREEN_SHAPE, value, dtype=np.uint8)
        assert np.all(mp.preprocess_frame(constant, constant) == value)
    # the max is taken before the grayscale conversion: red + green pixels become a yellow-ish pixel
    red = np.zeros(mp.SCREEN_SHAPE, dtype=np.uint8)
    red[..., 0] = 255
    green = np.zeros(mp.SCREEN_SHAPE, dtype=np.uint8)
    green[..., 1] = 255
    assert np.all(mp.preprocess_frame(red, green) == round(0.299 * 255 + 0.587 * 255))


def test_observation_stacks_frames_0_4_8_12(env):
    env.reset(seed=1)
    env.step(LEFT)
    state = env.ale.cloneState()
    screens = [env.last_screen]
    for _ in range(mp.FRAME_SKIP):
        env.ale.act(mp.ALE_ACTIONS[DOWN])
        screens.append(env.ale.getScreenRGB())
    expected = np.stack([mp.preprocess_frame(screens[i], screens[i + 1]) for i in mp.CAPTURE_FRAMES])
    env.ale.restoreState(state)
    obs, *_ = env.step(DOWN)
    np.testing.assert_array_equal(obs["observation"], expected)
    assert len({frame.tobytes() for frame in obs["observation"]}) == 4  # four different frames


def test_deterministic_reset_for_seed(env):
    actions = [RIGHT, RIGHT, UP, UP, LEFT, DOWN, DOWN, RIGHT, UP, LEFT] * 3
    first = random_episode(env, seed=7, actions=actions)
    other = MsPacmanGoalEnv()
    second = random_episode(other, seed=7, actions=actions)
    assert len(first) == len(second)
    for a, b in zip(first, second, strict=True):
        for key in a[0]:
            np.testing.assert_array_equal(a[0][key], b[0][key])
        assert a[1:6] == b[1:6]
        np.testing.assert_array_equal(a[6], b[6])
    # the same seed again after other episodes gives the same reset
    obs_a, _ = env.reset(seed=9)
    random_episode(env, seed=10)
    obs_b, _ = env.reset(seed=9)
    for key in obs_a:
        np.testing.assert_array_equal(obs_a[key], obs_b[key])
    assert len({tuple(env.reset(seed=s)[0]["desired_goal"]) for s in range(5)}) > 1


# --- termination and rewards ------------------------------------------------------------------------------------
def test_goal_reached_terminates_with_remaining_steps(env):
    actions = [RIGHT] * 4 + [UP] * 10
    steps = random_episode(env, seed=0, actions=actions + [UP] * 28, options={"goal": (13, 0)})
    seen = {mp.INITIAL_CELL}
    target, reach_step = None, None
    for j, step in enumerate(steps, start=1):
        cell = tuple(int(v) for v in step[0]["achieved_goal"])
        if cell not in seen and j >= 3:
            target, reach_step = cell, j
            break
        seen.add(cell)
    assert target is not None
    steps = random_episode(env, seed=0, actions=actions + [UP] * 28, options={"goal": target})
    obs, reward, terminated, truncated, info = steps[-1][:5]
    assert len(steps) == reach_step and terminated and not truncated and info["is_success"]
    assert reward == T - reach_step
    assert all(s[1] == 0 and not s[2] for s in steps[:-1])


def find_episode(env, predicate, seeds=range(300, 400)):
    for seed in seeds:
        steps = random_episode(env, seed)
        if predicate(steps):
            return seed, steps
    pytest.fail("no such episode")


def test_truncation_after_28_actions(env):
    _, steps = find_episode(env, lambda s: len(s) == T - 1 and not s[-1][2])
    obs, reward, terminated, truncated, info = steps[-1][:5]
    assert truncated and not terminated and info["time_step"] == T - 1
    assert not any(s[3] for s in steps[:-1])


def test_capture_ends_episode_before_the_lives_counter_drops(env):
    # a capture early enough that the lives counter drops (~6 steps later) within the 28 steps
    seed, steps = find_episode(env, lambda s: s[-1][4]["life_lost"] and not s[-1][4]["is_success"] and len(s) <= 18)
    obs, reward, terminated, truncated, info, position = steps[-1][:6]
    assert terminated and not truncated and reward == 0 and info["lives"] == 3
    # the emulator is in the death animation: the player stays put, then the counter drops and she respawns
    lives = env.ale.lives()
    frames = 0
    while env.ale.lives() == lives:
        assert frames < 120, "lives did not drop after the capture"
        ram = env.ale.getRAM()
        assert (int(ram[mp.RAM_PLAYER_X]), int(ram[mp.RAM_PLAYER_Y])) == position
        assert mp.DEATH_PHASE_VALUES[0] <= ram[mp.RAM_GAME_PHASE] <= mp.DEATH_PHASE_VALUES[1]
        env.ale.act(mp.NOOP)
        frames += 1
    assert frames >= 13  # at least a step later

    # with end_on_capture=False the episode only ends at the drop (original code), and the achieved goal is the
    # capture cell, not the respawn cell
    late = MsPacmanGoalEnv(end_on_capture=False)
    late_steps = random_episode(late, seed)
    assert len(late_steps) > len(steps)
    obs_late, reward_late, terminated_late, truncated_late, info_late = late_steps[-1][:5]
    assert terminated_late and info_late["life_lost"] and info_late["lives"] == 2
    np.testing.assert_array_equal(obs_late["achieved_goal"], obs["achieved_goal"])


def test_compute_reward_matches_step_rewards(env):
    records = []
    for seed in range(20, 40):
        records += random_episode(env, seed)
    _, success_steps = find_episode(env, lambda s: s[-1][4]["is_success"], seeds=range(40, 400))
    records += success_steps
    achieved = np.array([r[0]["achieved_goal"] for r in records])
    desired = np.array([r[0]["desired_goal"] for r in records])
    infos = [r[4] for r in records]
    rewards = np.array([r[1] for r in records], dtype=np.float32)
    successes = np.array([r[4]["is_success"] for r in records])
    truncations = np.array([r[3] for r in records])
    assert rewards.max() > 0
    time_steps = np.array([info["time_step"] for info in infos])
    np.testing.assert_array_equal(env.compute_reward(achieved, desired, {"time_step": time_steps}), rewards)
    np.testing.assert_array_equal(env.compute_reward(achieved, desired, infos), rewards)
    np.testing.assert_array_equal(env.compute_terminated(achieved, desired, infos), successes)
    # A capture on the last step terminates the episode, which compute_truncated cannot see: compare the rest.
    no_capture = ~np.array([info.get("life_lost", False) for info in infos])
    np.testing.assert_array_equal(env.compute_truncated(achieved, desired, infos)[no_capture], truncations[no_capture])
    # hindsight: [N, 1, 2] achieved goals against [1, G, 2] goals
    goals = np.unique(achieved, axis=0)[:5]
    grid = env.compute_reward(achieved[:, None], goals[None], {"time_step": time_steps[:, None]})
    assert grid.shape == (len(achieved), len(goals))
    expected = np.where(np.all(achieved[:, None] == goals[None], axis=-1), T - time_steps[:, None], 0)
    np.testing.assert_array_equal(grid, expected)


def test_missing_rom_is_a_clear_error(monkeypatch):
    from ale_py import roms

    monkeypatch.setattr(roms, "get_rom_path", lambda name: None)
    with pytest.raises(FileNotFoundError, match="ships no 'ms_pacman' ROM"):
        mp.make_ale(seed=0)
