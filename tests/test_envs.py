"""Single goal envs: dynamics, reward rule, relabelling methods, registration, exact optimal returns."""

from __future__ import annotations

import itertools
import warnings

import gymnasium as gym
import numpy as np
import pytest
import torch
from gymnasium.utils.env_checker import check_env

from sb3_hindsight.envs import (
    OBS_KEYS,
    BitFlippingEnv,
    EmptyRoomEnv,
    FourRoomsEnv,
    GridWorldEnv,
    make_goal_vec_env,
    register_envs,
)
from sb3_hindsight.envs.grid_world import empty_room_layout, four_rooms_layout

torch.set_num_threads(1)

UP, DOWN, LEFT, RIGHT = 0, 1, 2, 3
CORNERS = {(0, 0), (0, 10), (10, 0), (10, 10)}
OUR_IDS = [
    "sb3_hindsight/BitFlipping-v0",
    "sb3_hindsight/BitFlipping8-v0",
    "sb3_hindsight/BitFlipping16-v0",
    "sb3_hindsight/EmptyRoom-v0",
    "sb3_hindsight/FourRooms-v0",
]
OPTIMUM = {"bits8": 4.992, "bits16": 9.000, "empty_room": 21.917, "four_rooms": 18.841}


def _make(name: str, **kwargs) -> gym.Env:
    if name.startswith("bits"):
        return BitFlippingEnv(n_bits=int(name[4:]), **kwargs)
    return GridWorldEnv(layout=name, **kwargs)


def _place(env: GridWorldEnv, cell: tuple[int, int], goal: tuple[int, int]) -> None:
    env.cell = env.layout.cell_index(*cell)
    env.goal_cell = env.layout.cell_index(*goal)


# --------------------------------------------------------------------------------------------------------------
# registration and gymnasium API
# --------------------------------------------------------------------------------------------------------------
def test_register_envs_idempotent():
    register_envs()
    register_envs()
    for env_id in OUR_IDS:
        assert env_id in gym.registry
        assert gym.spec(env_id).max_episode_steps is None  # the envs truncate themselves


@pytest.mark.parametrize(
    "env_id, cls, horizon",
    [
        ("sb3_hindsight/BitFlipping-v0", BitFlippingEnv, 9),
        ("sb3_hindsight/BitFlipping8-v0", BitFlippingEnv, 9),
        ("sb3_hindsight/BitFlipping16-v0", BitFlippingEnv, 17),
        ("sb3_hindsight/EmptyRoom-v0", GridWorldEnv, 32),
        ("sb3_hindsight/FourRooms-v0", GridWorldEnv, 32),
    ],
)
def test_gym_make(env_id, cls, horizon):
    env = gym.make(env_id)
    assert isinstance(env.unwrapped, cls)
    assert env.unwrapped.horizon == horizon
    obs, info = env.reset(seed=0)
    assert set(obs) == set(OBS_KEYS) and info == {"is_success": False, "time_step": 0}
    for key in OBS_KEYS:
        assert obs[key].dtype == np.float32 and obs[key] in env.observation_space[key]


def test_bit_flipping_n_bits_kwarg():
    env = gym.make("sb3_hindsight/BitFlipping-v0", n_bits=5)
    assert env.unwrapped.n_bits == 5 and env.action_space.n == 5 and env.unwrapped.max_episode_steps == 5
    assert gym.make("sb3_hindsight/BitFlipping-v0").unwrapped.n_bits == 8


def test_grid_layouts_from_ids():
    assert gym.make("sb3_hindsight/EmptyRoom-v0").unwrapped.layout.name == "empty_room"
    four = gym.make("sb3_hindsight/FourRooms-v0").unwrapped
    assert four.layout.name == "four_rooms" and four.noise == pytest.approx(0.2)
    assert EmptyRoomEnv().noise == 0.0 and FourRoomsEnv().noise == pytest.approx(0.2)


@pytest.mark.parametrize("name", ["bits8", "bits16", "empty_room", "four_rooms"])
@pytest.mark.parametrize("render_mode", [None, "ansi", "rgb_array"])
def test_check_env(name, render_mode):
    env_id = {"bits8": "BitFlipping8-v0", "bits16": "BitFlipping16-v0", "empty_room": "EmptyRoom-v0"}.get(name, "FourRooms-v0")
    env = gym.make(f"sb3_hindsight/{env_id}", render_mode=render_mode).unwrapped  # with a spec: all render modes checked
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env, skip_render_check=False)
    assert not [w for w in caught if "sb3_hindsight" in str(w.filename) or "env_checker" in str(w.filename)], [
        str(w.message) for w in caught
    ]
    env.reset(seed=1)
    frame = env.render()
    if render_mode == "ansi":
        assert isinstance(frame, str)
    elif render_mode == "rgb_array":
        assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3


@pytest.mark.parametrize("name", ["bits8", "four_rooms"])
def test_seeding_reproducible(name):
    env_a, env_b = _make(name), _make(name)
    for seed in (0, 7):
        obs_a, _ = env_a.reset(seed=seed)
        obs_b, _ = env_b.reset(seed=seed)
        rng = np.random.default_rng(seed)
        for _ in range(40):
            action = int(rng.integers(env_a.action_space.n))
            out_a, out_b = env_a.step(action), env_b.step(action)
            for key in OBS_KEYS:
                np.testing.assert_array_equal(out_a[0][key], out_b[0][key])
            assert out_a[1:] == out_b[1:]
            if out_a[2] or out_a[3]:
                env_a.reset()
                env_b.reset()


# --------------------------------------------------------------------------------------------------------------
# bit flipping dynamics
# --------------------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("n_bits", [1, 3, 8, 16])
def test_bit_flipping_reset(n_bits):
    env = BitFlippingEnv(n_bits)
    goals = []
    for seed in range(200 if n_bits <= 3 else 20):
        obs, info = env.reset(seed=seed)
        np.testing.assert_array_equal(obs["observation"], np.zeros(n_bits))
        np.testing.assert_array_equal(obs["achieved_goal"], obs["observation"])
        np.testing.assert_array_equal(obs["desired_goal"], env.goal)
        assert set(np.unique(obs["desired_goal"])) <= {0.0, 1.0}
        assert info == {"is_success": False, "time_step": 0}
        goals.append(tuple(obs["desired_goal"]))
    if n_bits <= 3:  # uniform over {0,1}^k, the all-zeros start included
        assert set(goals) == set(itertools.product([0.0, 1.0], repeat=n_bits))


@pytest.mark.parametrize("goal", ["uniform", "ones"])
def test_bit_flipping_random_start_and_fixed_goal(goal):
    n_bits = 3
    env = BitFlippingEnv(n_bits, start="uniform", goal=goal)
    pairs = set()
    for seed in range(1000):
        obs, _ = env.reset(seed=seed)
        start, target = tuple(obs["observation"]), tuple(obs["desired_goal"])
        assert start != target or goal == "ones"  # a uniform goal differs from the random start
        pairs.add((start, target))
    every_state = set(itertools.product([0.0, 1.0], repeat=n_bits))
    assert {start for start, _ in pairs} == every_state
    if goal == "ones":
        assert {target for _, target in pairs} == {(1.0,) * n_bits}
    else:
        assert pairs == {(a, b) for a in every_state for b in every_state if a != b}
    with pytest.raises(ValueError, match="start must be one of"):
        BitFlippingEnv(n_bits, start="random")


@pytest.mark.parametrize("n_bits", [4, 8])
def test_bit_flipping_flip_action(n_bits):
    env = BitFlippingEnv(n_bits)
    env.reset(seed=0)
    env.goal = np.ones(n_bits, dtype=np.float32)  # reached only after all k flips
    expected = np.zeros(n_bits, dtype=np.float32)
    for j, i in enumerate([0, n_bits - 1, 0], start=1):
        obs, reward, terminated, truncated, info = env.step(i)
        expected[i] = 1 - expected[i]
        np.testing.assert_array_equal(obs["observation"], expected)
        np.testing.assert_array_equal(obs["achieved_goal"], expected)
        np.testing.assert_array_equal(obs["desired_goal"], np.ones(n_bits))
        assert reward == 0.0 and not terminated and not truncated
        assert info == {"is_success": False, "time_step": j}
    with pytest.raises(ValueError):
        env.step(n_bits)


@pytest.mark.parametrize("n_bits", [4, 8])
@pytest.mark.parametrize("j", [1, 2, 4])
def test_bit_flipping_success_reward(n_bits, j):
    env = BitFlippingEnv(n_bits)
    env.reset(seed=0)
    env.goal = np.zeros(n_bits, dtype=np.float32)
    env.goal[:j] = 1.0
    for t in range(1, j + 1):
        obs, reward, terminated, truncated, info = env.step(t - 1)
        if t < j:
            assert (reward, terminated, truncated, info["is_success"]) == (0.0, False, False, False)
    assert reward == n_bits + 1 - j and terminated and not truncated
    assert info == {"is_success": True, "time_step": j}


@pytest.mark.parametrize("n_bits", [2, 8, 16])
def test_bit_flipping_zero_goal_needs_two_flips(n_bits):
    """The reset state is never checked: a goal equal to the start is reached by flip + flip back."""
    env = BitFlippingEnv(n_bits)
    env.reset(seed=0)
    env.goal = np.zeros(n_bits, dtype=np.float32)
    _, reward, terminated, truncated, info = env.step(1)
    assert (reward, terminated, truncated, info["is_success"]) == (0.0, False, False, False)
    _, reward, terminated, truncated, info = env.step(1)
    assert reward == n_bits - 1 and terminated and not truncated and info["is_success"]


@pytest.mark.parametrize("n_bits", [3, 8])
def test_bit_flipping_truncation(n_bits):
    env = BitFlippingEnv(n_bits)
    env.reset(seed=0)
    env.goal = np.ones(n_bits, dtype=np.float32)
    env.goal[0] = 0.0
    for t in range(1, n_bits + 1):  # flipping bit 0 over and over never reaches the goal
        _, reward, terminated, truncated, info = env.step(0)
        assert reward == 0.0 and not terminated and info["time_step"] == t
        assert truncated == (t == n_bits)


def test_bit_flipping_success_on_last_step_is_not_truncated():
    env = BitFlippingEnv(4)
    env.reset(seed=0)
    env.goal = np.ones(4, dtype=np.float32)
    for i in range(4):
        _, reward, terminated, truncated, info = env.step(i)
    assert reward == 1.0 and terminated and not truncated and info == {"is_success": True, "time_step": 4}


# --------------------------------------------------------------------------------------------------------------
# grid world dynamics
# --------------------------------------------------------------------------------------------------------------
def test_four_rooms_layout():
    layout = four_rooms_layout()
    walls = {(r, c) for r in range(11) for c in range(11) if layout.walls[r, c]}
    expected = {(r, 5) for r in range(11)} | {(5, c) for c in range(5)} | {(6, c) for c in range(6, 11)}
    expected -= {(5, 1), (2, 5), (6, 8), (9, 5)}
    assert walls == expected and len(walls) == 17
    assert set(layout.start_cells) == CORNERS
    assert len(layout.goal_cells) == 121 - 17 - 4
    assert not set(layout.goal_cells) & (walls | CORNERS)


def test_empty_room_layout():
    layout = empty_room_layout()
    assert not layout.walls.any() and layout.start_cells == ((0, 0),)
    assert len(layout.goal_cells) == 120 and (0, 0) not in layout.goal_cells


@pytest.mark.parametrize("layout", ["empty_room", "four_rooms"])
@pytest.mark.parametrize(
    "action, expected",
    [(UP, (2, 3)), (DOWN, (4, 3)), (LEFT, (3, 2)), (RIGHT, (3, 4))],
)
def test_grid_action_effects(layout, action, expected):
    env = GridWorldEnv(layout, noise=0.0)
    env.reset(seed=0)
    _place(env, (3, 3), (8, 8))
    obs, reward, terminated, truncated, info = env.step(action)
    np.testing.assert_array_equal(obs["observation"], np.array(expected, dtype=np.float32))
    np.testing.assert_array_equal(obs["achieved_goal"], obs["observation"])
    np.testing.assert_array_equal(obs["desired_goal"], np.array([8, 8], dtype=np.float32))
    assert (reward, terminated, truncated, info) == (0.0, False, False, {"is_success": False, "time_step": 1})


@pytest.mark.parametrize("layout", ["empty_room", "four_rooms"])
@pytest.mark.parametrize(
    "cell, action",
    [((0, 0), UP), ((0, 0), LEFT), ((10, 10), DOWN), ((10, 10), RIGHT), ((0, 10), UP), ((10, 0), LEFT)],
)
def test_grid_stays_on_grid(layout, cell, action):
    env = GridWorldEnv(layout, noise=0.0)
    env.reset(seed=0)
    _place(env, cell, (3, 3))
    obs, *_ = env.step(action)
    np.testing.assert_array_equal(obs["observation"], np.array(cell, dtype=np.float32))


@pytest.mark.parametrize(
    "cell, action",
    [
        ((4, 4), RIGHT),  # column-5 wall
        ((4, 6), LEFT),
        ((4, 0), DOWN),  # row-5 wall (left half)
        ((6, 2), UP),
        ((5, 6), DOWN),  # row-6 wall (right half)
        ((7, 9), UP),
        ((0, 4), RIGHT),
        ((10, 6), LEFT),
    ],
)
def test_four_rooms_walls_block(cell, action):
    env = GridWorldEnv("four_rooms", noise=0.0)
    env.reset(seed=0)
    _place(env, cell, (3, 3))
    obs, *_ = env.step(action)
    np.testing.assert_array_equal(obs["observation"], np.array(cell, dtype=np.float32))


@pytest.mark.parametrize(
    "start, actions, path",
    [
        ((4, 1), [DOWN, DOWN], [(5, 1), (6, 1)]),
        ((2, 4), [RIGHT, RIGHT], [(2, 5), (2, 6)]),
        ((5, 8), [DOWN, DOWN], [(6, 8), (7, 8)]),
        ((9, 6), [LEFT, LEFT], [(9, 5), (9, 4)]),
        ((2, 5), [UP, DOWN, DOWN], [(2, 5), (2, 5), (2, 5)]),  # a door cell has walls above and below
    ],
)
def test_four_rooms_doors(start, actions, path):
    env = GridWorldEnv("four_rooms", noise=0.0)
    env.reset(seed=0)
    _place(env, start, (10, 9))
    for action, expected in zip(actions, path, strict=True):
        obs, *_ = env.step(action)
        np.testing.assert_array_equal(obs["observation"], np.array(expected, dtype=np.float32))


@pytest.mark.parametrize("layout", ["empty_room", "four_rooms"])
def test_grid_reset_distribution(layout):
    env = GridWorldEnv(layout)
    starts, goals = [], []
    env.reset(seed=3)
    for _ in range(2000):
        obs, info = env.reset()
        assert info == {"is_success": False, "time_step": 0}
        starts.append(tuple(obs["observation"].astype(int)))
        goals.append(tuple(obs["desired_goal"].astype(int)))
    counts = {cell: starts.count(cell) for cell in set(starts)}
    assert set(goals) <= set(env.layout.goal_cells)
    assert len(set(goals)) > 0.9 * len(env.layout.goal_cells)
    if layout == "empty_room":
        assert counts == {(0, 0): 2000}
    else:
        assert set(counts) == CORNERS and min(counts.values()) > 400  # ~500 each


@pytest.mark.parametrize("layout", ["empty_room", "four_rooms"])
@pytest.mark.parametrize("j", [1, 5, 31])
def test_grid_success_reward(layout, j):
    env = GridWorldEnv(layout, noise=0.0)
    env.reset(seed=0)
    # bounce against the top wall j - 1 times, then step right onto the goal
    _place(env, (0, 0), (0, 1))
    for t in range(1, j + 1):
        obs, reward, terminated, truncated, info = env.step(UP if t < j else RIGHT)
        if t < j:
            assert (reward, terminated, truncated) == (0.0, False, False)
    assert reward == 32 - j and terminated and not truncated
    assert info == {"is_success": True, "time_step": j}


@pytest.mark.parametrize("layout", ["empty_room", "four_rooms"])
def test_grid_reset_state_never_counts(layout):
    """Starting on the goal is not a success; leaving it and coming back is (at j = 2)."""
    env = GridWorldEnv(layout, noise=0.0)
    env.reset(seed=0)
    _place(env, (0, 0), (0, 0))
    _, reward, terminated, truncated, info = env.step(RIGHT)
    assert (reward, terminated, truncated, info["is_success"]) == (0.0, False, False, False)
    _, reward, terminated, truncated, info = env.step(LEFT)
    assert reward == 30 and terminated and info == {"is_success": True, "time_step": 2}


@pytest.mark.parametrize("layout", ["empty_room", "four_rooms"])
def test_grid_staying_on_goal_after_an_action_is_success(layout):
    env = GridWorldEnv(layout, noise=0.0)
    env.reset(seed=0)
    _place(env, (0, 0), (0, 0))
    _, reward, terminated, truncated, info = env.step(UP)  # bumps the edge, stays on the goal
    assert reward == 31 and terminated and not truncated and info == {"is_success": True, "time_step": 1}


@pytest.mark.parametrize("layout", ["empty_room", "four_rooms"])
def test_grid_truncation(layout):
    env = GridWorldEnv(layout, noise=0.0)
    env.reset(seed=0)
    _place(env, (0, 0), (10, 9))
    for t in range(1, 32):
        _, reward, terminated, truncated, info = env.step(UP)
        assert reward == 0.0 and not terminated and info["time_step"] == t
        assert truncated == (t == 31)


def test_four_rooms_noise_block():
    env = GridWorldEnv("four_rooms")
    env.reset(seed=0)
    masks = []
    for _ in range(500):
        env.reset()
        masks.append(env._replace.copy())
    rate = np.mean(masks)
    assert abs(rate - 0.2) < 0.01  # 15500 Bernoulli(0.2) draws: std ~0.003
    assert not GridWorldEnv("empty_room")._replace.any()


def test_four_rooms_noise_replaces_action():
    """With noise 1 every action is the pre-drawn random one, whatever the agent chooses."""
    env_a, env_b = GridWorldEnv("four_rooms", noise=1.0), GridWorldEnv("four_rooms", noise=1.0)
    env_a.reset(seed=5)
    env_b.reset(seed=5)
    random_actions = env_a._random_actions.copy()
    env_c = GridWorldEnv("four_rooms", noise=0.0)
    env_c.reset(seed=0)
    env_c.cell, env_c.goal_cell = env_a.cell, env_a.goal_cell
    for j in range(31):
        out_a, out_b = env_a.step(UP), env_b.step(RIGHT)
        out_c = env_c.step(int(random_actions[j]))
        np.testing.assert_array_equal(out_a[0]["observation"], out_b[0]["observation"])
        np.testing.assert_array_equal(out_a[0]["observation"], out_c[0]["observation"])
        if out_a[2] or out_a[3]:
            break


# --------------------------------------------------------------------------------------------------------------
# relabelling methods against step
# --------------------------------------------------------------------------------------------------------------
def _random_transitions(name: str, n_episodes: int, seed: int):
    env = _make(name)
    rng = np.random.default_rng(seed)
    achieved, desired, infos, rewards, terminated, truncated = [], [], [], [], [], []
    env.reset(seed=seed)
    for _ in range(n_episodes):
        obs, _ = env.reset()
        done = False
        while not done:
            action = int(rng.integers(env.action_space.n))
            if name.startswith("bits") and rng.random() < 0.7:  # mostly greedy to see successes
                diff = np.flatnonzero(obs["achieved_goal"] != obs["desired_goal"])
                action = int(diff[0]) if diff.size else action
            obs, reward, term, trunc, info = env.step(action)
            achieved.append(obs["achieved_goal"])
            desired.append(obs["desired_goal"])
            infos.append(info)
            rewards.append(reward)
            terminated.append(term)
            truncated.append(trunc)
            done = term or trunc
    return env, np.array(achieved), np.array(desired), infos, np.array(rewards), np.array(terminated), np.array(truncated)


@pytest.mark.parametrize("name", ["bits4", "bits8", "empty_room", "four_rooms"])
@pytest.mark.parametrize("info_form", ["list", "object_array", "dict"])
def test_compute_methods_match_step(name, info_form):
    env, achieved, desired, infos, rewards, terminated, truncated = _random_transitions(name, 60, seed=1)
    assert terminated.any() and (name.startswith("bits") or truncated.any())
    if info_form == "list":
        info = infos
    elif info_form == "object_array":
        info = np.array(infos, dtype=object)
    else:
        info = {"time_step": np.array([i["time_step"] for i in infos])}
    reward = env.compute_reward(achieved, desired, info)
    assert reward.dtype == np.float32 and reward.shape == rewards.shape
    np.testing.assert_array_equal(reward, rewards)
    np.testing.assert_array_equal(env.compute_terminated(achieved, desired, info), terminated)
    np.testing.assert_array_equal(env.compute_truncated(achieved, desired, info), truncated)
    np.testing.assert_array_equal(env.compute_terminated(achieved, desired, info), [i["is_success"] for i in infos])


@pytest.mark.parametrize("name", ["bits8", "four_rooms"])
def test_compute_reward_relabelled_and_batched(name):
    env, achieved, desired, infos, *_ = _random_transitions(name, 20, seed=2)
    n = len(infos)
    time_steps = np.array([i["time_step"] for i in infos])
    # relabel every transition with every achieved goal: batch shape (n, n), time steps broadcast over goals
    reward = env.compute_reward(achieved[:, None, :], achieved[None, :, :], {"time_step": time_steps[:, None]})
    assert reward.shape == (n, n)
    np.testing.assert_array_equal(np.diag(reward), env.horizon - time_steps)
    success = (achieved[:, None, :] == achieved[None, :, :]).all(-1)
    np.testing.assert_array_equal(reward, np.where(success, env.horizon - time_steps[:, None], 0))
    # the per-row dict form with a 2-D object array
    info_2d = np.empty((n, n), dtype=object)
    for i in range(n):
        for k in range(n):
            info_2d[i, k] = infos[i]
    np.testing.assert_array_equal(env.compute_reward(achieved[:, None, :], achieved[None, :, :], info_2d), reward)
    # a single transition gives a 0-d array
    single = env.compute_reward(achieved[0], achieved[0], infos[0])
    assert single.shape == () and float(single) == env.horizon - infos[0]["time_step"]


@pytest.mark.parametrize("name", ["bits8", "empty_room"])
def test_compute_methods_reset_state_and_time_limit(name):
    env = _make(name)
    goal = np.zeros((3, env.observation_space["desired_goal"].shape[0]), dtype=np.float32)
    info = {"time_step": np.array([0, 1, env.max_episode_steps])}
    np.testing.assert_array_equal(env.compute_reward(goal, goal, info), [0.0, env.horizon - 1, 1.0])
    np.testing.assert_array_equal(env.compute_terminated(goal, goal, info), [False, True, True])
    np.testing.assert_array_equal(env.compute_truncated(goal, goal, info), [False, False, False])
    other = goal + 1
    np.testing.assert_array_equal(env.compute_truncated(goal, other, info), [False, False, True])
    np.testing.assert_array_equal(env.compute_terminated(goal, goal, None), [True, True, True])
    with pytest.raises(ValueError):
        env.compute_reward(goal, goal, None)


# --------------------------------------------------------------------------------------------------------------
# exact optimal returns (REFERENCE "Environments") and optimal policies rolled out
# --------------------------------------------------------------------------------------------------------------
def bit_flipping_optimal_return(n_bits: int) -> float:
    """Exact enumeration over all 2^k goals: shortest path of at least one action from the all-zeros start."""
    goals = np.arange(2**n_bits)
    ones = np.array([bin(g).count("1") for g in goals])
    actions = np.where(ones == 0, 2, ones)  # the start is never checked: flip and flip back
    return float(np.mean(n_bits + 1 - actions))


def grid_dp(layout, noise: float, max_steps: int = 31):
    """
    Exact finite-horizon DP. ``policy[goal_cell, j, cell]`` is the optimal action after ``j`` actions;
    returns ``(expected return from the start distribution, policy)``.
    """
    n_cells, horizon = layout.n_cells, max_steps + 1
    transition = np.zeros((4, n_cells, n_cells))
    for chosen in range(4):
        for taken in range(4):
            transition[chosen, np.arange(n_cells), layout.next_cell[:, taken]] += (1 - noise) * (chosen == taken) + noise / 4
    goal_cells = layout.goal_indices
    is_goal = np.arange(n_cells)[None, :] == goal_cells[:, None]  # (G, n_cells)
    value = np.zeros((len(goal_cells), n_cells))  # value after max_steps actions
    policy = np.zeros((n_cells, max_steps, n_cells), dtype=np.int64)
    for j in range(max_steps - 1, -1, -1):  # j actions taken; choose action j + 1
        target = np.where(is_goal, horizon - (j + 1), value)
        q_values = np.einsum("asn,gn->gsa", transition, target)
        policy[goal_cells, j] = q_values.argmax(-1)
        value = q_values.max(-1)
    return float(value[:, layout.start_indices].mean()), policy


def test_exact_bit_flipping_returns():
    assert round(bit_flipping_optimal_return(8), 3) == OPTIMUM["bits8"]
    assert round(bit_flipping_optimal_return(16), 3) == OPTIMUM["bits16"]


def test_bit_flipping_enumeration_matches_bfs():
    """For small k, BFS over the real dynamics (paths of >= 1 action) agrees with the closed form."""
    for n_bits in (1, 2, 3, 5):
        env = BitFlippingEnv(n_bits)
        states = list(itertools.product([0.0, 1.0], repeat=n_bits))
        best = {}
        for goal in states:
            frontier, best[goal] = {tuple([0.0] * n_bits)}, 0.0  # 0 if unreachable within the horizon (k = 1)
            for depth in range(1, n_bits + 1):
                nxt = set()
                for state in frontier:
                    for a in range(n_bits):
                        env.state, env.goal, env.time_step = np.array(state, np.float32), np.array(goal, np.float32), depth - 1
                        obs, reward, terminated, *_ = env.step(a)
                        if terminated:
                            best[goal] = max(best[goal], reward)
                        nxt.add(tuple(obs["observation"]))
                frontier = nxt
        assert np.mean(list(best.values())) == pytest.approx(bit_flipping_optimal_return(n_bits))


def test_exact_grid_returns():
    empty_value, _ = grid_dp(empty_room_layout(), 0.0)
    assert round(empty_value, 3) == OPTIMUM["empty_room"]
    four_value, _ = grid_dp(four_rooms_layout(), 0.2)
    assert round(four_value, 3) == OPTIMUM["four_rooms"]


def _rollout_returns(env_id: str, policy, n_episodes: int, n_envs: int = 500, seed: int = 0) -> np.ndarray:
    vec_env = make_goal_vec_env(env_id, n_envs=n_envs, seed=seed)
    obs = vec_env.reset()
    time_steps = np.zeros(n_envs, dtype=np.int64)
    returns: list[float] = []
    while len(returns) < n_episodes:
        obs, _, dones, infos = vec_env.step(policy(obs, time_steps))
        time_steps = np.where(dones, 0, [info["time_step"] for info in infos])
        returns.extend(info["episode"]["r"] for info in infos if "episode" in info)
    return np.array(returns[:n_episodes])


def _bit_policy(obs, time_steps):
    diff = obs["achieved_goal"] != obs["desired_goal"]
    return np.where(diff.any(1), diff.argmax(1), 0)  # at the start with a zero goal: flip bit 0 (then back)


def _empty_room_policy(obs, time_steps):
    (row, col), (goal_row, goal_col) = obs["achieved_goal"].T, obs["desired_goal"].T
    return np.select([row < goal_row, row > goal_row, col < goal_col], [DOWN, UP, RIGHT], LEFT)


@pytest.mark.parametrize(
    "env_id, key, policy, n_episodes",
    [
        ("sb3_hindsight/BitFlipping8-v0", "bits8", _bit_policy, 10000),
        ("sb3_hindsight/BitFlipping16-v0", "bits16", _bit_policy, 10000),
        ("sb3_hindsight/EmptyRoom-v0", "empty_room", _empty_room_policy, 10000),
        ("sb3_hindsight/FourRooms-v0", "four_rooms", None, 20000),
    ],
)
def test_optimal_policy_rollout(env_id, key, policy, n_episodes):
    if policy is None:
        layout = four_rooms_layout()
        _, table = grid_dp(layout, 0.2)
        coords_to_cell = np.array([layout.shape[1], 1])

        def policy(obs, time_steps):
            cell = obs["achieved_goal"].astype(np.int64) @ coords_to_cell
            goal = obs["desired_goal"].astype(np.int64) @ coords_to_cell
            return table[goal, time_steps, cell]

    returns = _rollout_returns(env_id, policy, n_episodes)
    standard_error = returns.std() / np.sqrt(len(returns))
    assert abs(returns.mean() - OPTIMUM[key]) < 4 * standard_error + 1e-3, (returns.mean(), standard_error)
