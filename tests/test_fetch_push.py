"""FetchPush with discrete velocity actions: velocity dynamics, success and reward rule, relabelling, seeding."""

import numpy as np
import pytest

pytest.importorskip("mujoco")
pytest.importorskip("gymnasium_robotics")

import gymnasium as gym  # noqa: E402

import sb3_hindsight.envs  # noqa: E402, F401  (registers the ids)
from sb3_hindsight.envs.fetch_push import ACTION_DELTAS, FetchPushDiscreteEnv, newest_fetch_push_id  # noqa: E402

T = 50  # horizon in states (REFERENCE.md, original code): at most 49 actions


@pytest.fixture(scope="module")
def env():
    env = FetchPushDiscreteEnv()
    yield env
    env.close()


def test_spaces_and_base_env(env):
    assert newest_fetch_push_id() == env.base_env_id
    assert int(env.base_env_id.rsplit("-v", 1)[1]) >= 4
    space = env.observation_space
    assert space["observation"].shape == (29,) and space["observation"].dtype == np.float32
    assert space["achieved_goal"].shape == space["desired_goal"].shape == (3,)
    assert space["desired_goal"].dtype == np.float32
    assert env.action_space.n == 8
    assert env.max_episode_steps == T - 1 and env.horizon == T
    assert env.distance_threshold == pytest.approx(0.05)
    obs, info = env.reset(seed=0)
    assert info == {"is_success": False, "time_step": 0}
    assert all(space[key].contains(obs[key]) for key in obs)
    np.testing.assert_array_equal(obs["observation"][25:], 0.0)


def test_registered_id():
    made = gym.make("sb3_hindsight/FetchPushDiscrete-v0")
    try:
        obs, _ = made.reset(seed=1)
        assert obs["observation"].shape == (29,)
        assert isinstance(made.unwrapped, FetchPushDiscreteEnv)
    finally:
        made.close()


def test_action_table():
    # +-0.1 and +-1 along x or y, the original code's order
    expected = [(0.1, 0), (0, 0.1), (-0.1, 0), (0, -0.1), (1, 0), (0, 1), (-1, 0), (0, -1)]
    np.testing.assert_allclose(ACTION_DELTAS, expected)


def test_velocity_dynamics_and_clipping(env):
    env.reset(seed=3)
    sent = []
    base_step = env.base_env.step

    def recording_step(action):
        sent.append(np.array(action, copy=True))
        return base_step(action)

    env.base_env.step = recording_step
    try:
        expected = np.zeros(2)
        # +0.1 x three times, then +1 x (clip at 1), -0.1 x, +1 y twice (clip), -1 y, -0.1 y, -1 x three times (clip at -1)
        actions = [0, 0, 0, 4, 2, 5, 5, 7, 3, 6, 6, 6, 1]
        for action in actions:
            obs, reward, terminated, truncated, info = env.step(action)
            expected = np.clip(np.round(expected + ACTION_DELTAS[action], 10), -1.0, 1.0)
            velocity = np.array([expected[0], expected[1], 0.0, 0.0], dtype=np.float32)
            np.testing.assert_array_equal(obs["observation"][25:], velocity)  # exact: no drift of 0.1 steps
            np.testing.assert_array_equal(sent[-1], velocity)  # the velocity is the continuous action sent
            np.testing.assert_array_equal(env.velocity, velocity)
        np.testing.assert_allclose(expected, [-1.0, 0.0], atol=1e-12)
        # ten +0.1 steps from 0 give exactly 1.0, an eleventh stays at 1.0
        env.reset(seed=3)
        for _ in range(11):
            obs, *_ = env.step(0)
        assert obs["observation"][25] == np.float32(1.0)
    finally:
        env.base_env.step = base_step
    # a reset zeroes the velocity
    obs, _ = env.reset(seed=4)
    np.testing.assert_array_equal(obs["observation"][25:], 0.0)


def test_goal_reached_terminates_with_remaining_steps(env):
    obs, _ = env.reset(seed=5)
    block = obs["achieved_goal"].astype(np.float64)
    # put the target 3 cm from the resting block: reached as soon as the first action is taken
    env.base_env.goal = block + np.array([0.03, 0.0, 0.0])
    obs, reward, terminated, truncated, info = env.step(1)
    assert terminated and not truncated and info["is_success"] and info["time_step"] == 1
    assert reward == T - 1
    np.testing.assert_allclose(obs["desired_goal"], block + [0.03, 0.0, 0.0], rtol=0, atol=1e-6)


def test_threshold_is_base_env_distance(env):
    goal = np.array([1.3, 0.75, 0.42], dtype=np.float32)
    offsets = np.array([0.0, 0.03, 0.049, 0.051, 0.2], dtype=np.float32)
    achieved = goal + np.stack([offsets, np.zeros(5), np.zeros(5)], axis=1).astype(np.float32)
    np.testing.assert_array_equal(env.compute_terminated(achieved, goal, None), [True, True, True, False, False])
    base = env.base_env.compute_reward(achieved, np.broadcast_to(goal, achieved.shape), {}) == 0
    np.testing.assert_array_equal(env.compute_terminated(achieved, goal, None), base)


def run_episode(env, seed, actions=None):
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    achieved, desired, infos, rewards, terminated_flags, truncated_flags = [], [], [], [], [], []
    done = False
    while not done:
        action = rng.integers(8) if actions is None else actions[len(rewards)]
        obs, reward, terminated, truncated, info = env.step(action)
        achieved.append(obs["achieved_goal"])
        desired.append(obs["desired_goal"])
        infos.append(info)
        rewards.append(reward)
        terminated_flags.append(terminated)
        truncated_flags.append(truncated)
        done = terminated or truncated
    return (
        np.array(achieved),
        np.array(desired),
        infos,
        np.array(rewards, dtype=np.float32),
        terminated_flags,
        truncated_flags,
    )


def test_truncation_after_50_actions(env):
    achieved, desired, infos, rewards, terminated, truncated = run_episode(env, seed=11)
    assert len(rewards) == T - 1 and infos[-1]["time_step"] == T - 1
    assert truncated[-1] and not terminated[-1] and not any(truncated[:-1])
    assert np.all(rewards == 0)


def test_compute_reward_matches_step_rewards(env):
    achieved, desired, infos, rewards, terminated, truncated = run_episode(env, seed=12)
    time_steps = np.array([info["time_step"] for info in infos])
    np.testing.assert_array_equal(env.compute_reward(achieved, desired, {"time_step": time_steps}), rewards)
    np.testing.assert_array_equal(env.compute_reward(achieved, desired, infos), rewards)
    np.testing.assert_array_equal(env.compute_reward(achieved, desired, np.array(infos, dtype=object)), rewards)
    np.testing.assert_array_equal(env.compute_terminated(achieved, desired, infos), terminated)
    np.testing.assert_array_equal(env.compute_truncated(achieved, desired, infos), truncated)
    # a successful episode too
    obs, _ = env.reset(seed=13)
    env.base_env.goal = obs["achieved_goal"].astype(np.float64) + np.array([0.0, 0.02, 0.0])
    obs, reward, terminated_now, truncated_now, info = env.step(0)
    assert reward == T - 1
    assert env.compute_reward(obs["achieved_goal"], obs["desired_goal"], info) == reward
    assert env.compute_reward(obs["achieved_goal"][None], obs["desired_goal"][None], [info])[0] == reward


def test_hindsight_relabelling_broadcasts(env):
    achieved, desired, infos, rewards, terminated, truncated = run_episode(env, seed=14)
    n = len(achieved)
    time_steps = np.arange(1, n + 1)
    # every state relabelled with its own achieved goal earns T - j
    np.testing.assert_array_equal(env.compute_reward(achieved, achieved, {"time_step": time_steps}), T - time_steps)
    # [N, 1, 3] states against [1, G, 3] goals
    goals = achieved[[0, n // 2, n - 1]]
    grid = env.compute_reward(achieved[:, None], goals[None], {"time_step": time_steps[:, None]})
    assert grid.shape == (n, 3) and grid.dtype == np.float32
    for g in range(3):
        close = np.linalg.norm(achieved - goals[g], axis=-1) <= 0.05
        np.testing.assert_array_equal(grid[:, g], np.where(close, T - time_steps, 0))
    # the reset state is never a success
    assert env.compute_reward(achieved[:1], achieved[:1], {"time_step": np.array([0])})[0] == 0


def test_deterministic_reset_for_seed(env):
    first = run_episode(env, seed=21, actions=[4] * 10 + [5] * 10 + [6] * 30)
    other = FetchPushDiscreteEnv()
    try:
        second = run_episode(other, seed=21, actions=[4] * 10 + [5] * 10 + [6] * 30)
        obs_a, _ = env.reset(seed=22)
        obs_b, _ = other.reset(seed=22)
    finally:
        other.close()
    np.testing.assert_array_equal(first[0], second[0])
    np.testing.assert_array_equal(first[1], second[1])
    for key in obs_a:
        np.testing.assert_array_equal(obs_a[key], obs_b[key])
    obs_c, _ = env.reset(seed=23)
    assert not np.array_equal(obs_a["desired_goal"], obs_c["desired_goal"])
