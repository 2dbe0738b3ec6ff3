"""Numpy VecEnvs: bit-for-bit equal to SB3's DummyVecEnv of Monitor-wrapped single envs, SB3 VecEnv API."""

from __future__ import annotations

import time
import warnings

import numpy as np
import pytest
import torch
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv

from sb3_hindsight.envs import (
    OBS_KEYS,
    BitFlippingEnv,
    BitFlippingVecEnv,
    FourRoomsEnv,
    GoalVecEnv,
    GridWorldEnv,
    GridWorldVecEnv,
    make_goal_vec_env,
)

torch.set_num_threads(1)

CASES = [
    ("sb3_hindsight/BitFlipping-v0", {"n_bits": 3}),
    ("sb3_hindsight/BitFlipping8-v0", {}),
    ("sb3_hindsight/BitFlipping16-v0", {}),
    ("sb3_hindsight/BitFlipping-v0", {"n_bits": 5, "start": "uniform"}),
    ("sb3_hindsight/BitFlipping-v0", {"n_bits": 5, "start": "uniform", "goal": "ones"}),
    ("sb3_hindsight/EmptyRoom-v0", {}),
    ("sb3_hindsight/FourRooms-v0", {}),
    ("sb3_hindsight/FourRooms-v0", {"noise": 1.0}),
]


def _greedy(obs: dict[str, np.ndarray], n_actions: int) -> np.ndarray:
    """A goal-seeking action per env (so that episodes end both ways: success and time limit)."""
    achieved, desired = obs["achieved_goal"], obs["desired_goal"]
    if achieved.shape[1] == 2:  # grid: up, down, left, right
        (row, col), (goal_row, goal_col) = achieved.T, desired.T
        return np.select([row < goal_row, row > goal_row, col < goal_col], [1, 0, 3], 2)
    diff = achieved != desired
    return np.where(diff.any(1), diff.argmax(1), 0)


def _assert_obs_equal(obs_a: dict, obs_b: dict) -> None:
    assert set(obs_a) == set(obs_b) == set(OBS_KEYS)
    for key in OBS_KEYS:
        assert obs_a[key].dtype == obs_b[key].dtype == np.float32
        np.testing.assert_array_equal(obs_a[key], obs_b[key])


@pytest.mark.parametrize("env_id, env_kwargs", CASES)
@pytest.mark.parametrize("seed", [0, 1, 12345])
def test_vec_env_matches_dummy_vec_env(env_id, env_kwargs, seed):
    n_envs, n_steps = 5, 150
    ours = make_goal_vec_env(env_id, n_envs=n_envs, seed=seed, env_kwargs=env_kwargs)
    reference = make_vec_env(env_id, n_envs=n_envs, seed=seed, env_kwargs=env_kwargs)
    assert isinstance(ours, GoalVecEnv) and isinstance(reference, DummyVecEnv)
    obs, obs_ref = ours.reset(), reference.reset()
    _assert_obs_equal(obs, obs_ref)
    assert ours.reset_infos == reference.reset_infos
    rng = np.random.default_rng(seed)
    n_actions = ours.action_space.n
    seen = {"success": 0, "time_limit": 0}
    for _ in range(n_steps):
        actions = np.where(rng.random(n_envs) < 0.5, rng.integers(n_actions, size=n_envs), _greedy(obs, n_actions))
        obs, rewards, dones, infos = ours.step(actions)
        obs_ref, rewards_ref, dones_ref, infos_ref = reference.step(actions)
        _assert_obs_equal(obs, obs_ref)
        assert rewards.dtype == rewards_ref.dtype == np.float32
        np.testing.assert_array_equal(rewards, rewards_ref)
        np.testing.assert_array_equal(dones, dones_ref)
        for info, info_ref in zip(infos, infos_ref, strict=True):
            assert set(info) == set(info_ref)
            for key in ("is_success", "time_step", "TimeLimit.truncated"):
                assert info[key] == info_ref[key] and type(info[key]) is type(info_ref[key]), key
            if "terminal_observation" in info:
                _assert_obs_equal(info["terminal_observation"], info_ref["terminal_observation"])
                assert set(info["episode"]) == {"r", "l", "t"}
                assert info["episode"]["r"] == info_ref["episode"]["r"]
                assert info["episode"]["l"] == info_ref["episode"]["l"]
                seen["success" if info["is_success"] else "time_limit"] += 1
        assert ours.reset_infos == reference.reset_infos
    assert seen["success"] > 0 and (seen["time_limit"] > 0 or "BitFlipping" in env_id), seen


@pytest.mark.parametrize("env_id, env_kwargs", [CASES[1], CASES[6]])
def test_vec_env_reseed_midway(env_id, env_kwargs):
    """``seed()`` takes effect at the next ``reset()`` (once), exactly like a freshly built VecEnv."""
    vec_env = make_goal_vec_env(env_id, n_envs=4, seed=0, env_kwargs=env_kwargs)
    vec_env.reset()
    for _ in range(7):
        vec_env.step(np.zeros(4, dtype=np.int64))
    assert vec_env.seed(99) == [99, 100, 101, 102]
    obs = vec_env.reset()
    fresh = make_goal_vec_env(env_id, n_envs=4, seed=99, env_kwargs=env_kwargs)
    _assert_obs_equal(obs, fresh.reset())
    for step in range(40):
        actions = np.full(4, step % vec_env.action_space.n)
        out, out_fresh = vec_env.step(actions), fresh.step(actions)
        _assert_obs_equal(out[0], out_fresh[0])
        np.testing.assert_array_equal(out[1], out_fresh[1])
    # a plain reset() does not reseed again
    obs_a, obs_b = vec_env.reset(), fresh.reset()
    _assert_obs_equal(obs_a, obs_b)


def test_vec_env_unseeded_envs_differ():
    vec_env = make_goal_vec_env("sb3_hindsight/BitFlipping16-v0", n_envs=8)
    goals = vec_env.reset()["desired_goal"]
    assert len({tuple(goal) for goal in goals}) > 1


@pytest.mark.parametrize("n_envs", [1, 3])
@pytest.mark.parametrize(
    "env_id, vec_class",
    [
        ("sb3_hindsight/BitFlipping-v0", BitFlippingVecEnv),
        ("sb3_hindsight/BitFlipping16-v0", BitFlippingVecEnv),
        ("sb3_hindsight/EmptyRoom-v0", GridWorldVecEnv),
        ("sb3_hindsight/FourRooms-v0", GridWorldVecEnv),
    ],
)
def test_make_goal_vec_env_returns_numpy_vec_env(env_id, vec_class, n_envs):
    vec_env = make_goal_vec_env(env_id, n_envs=n_envs, seed=0)
    assert type(vec_env) is vec_class and isinstance(vec_env, VecEnv) and vec_env.num_envs == n_envs
    assert vec_env.observation_space == make_vec_env(env_id, n_envs=1).observation_space


def test_make_goal_vec_env_classes_and_foreign_ids():
    assert isinstance(make_goal_vec_env(FourRoomsEnv, n_envs=2, seed=0), GridWorldVecEnv)
    assert make_goal_vec_env(FourRoomsEnv, n_envs=2).template.layout.name == "four_rooms"
    assert make_goal_vec_env(BitFlippingEnv, 2, env_kwargs={"n_bits": 5}).template.n_bits == 5
    other = make_goal_vec_env("CartPole-v1", n_envs=2, seed=0)
    assert isinstance(other, DummyVecEnv) and other.env_is_wrapped(Monitor) == [True, True]
    assert make_goal_vec_env("sb3_hindsight/BitFlipping-v0", env_kwargs={"n_bits": 12}).template.n_bits == 12


@pytest.mark.parametrize("env_id", ["sb3_hindsight/BitFlipping8-v0", "sb3_hindsight/FourRooms-v0"])
@pytest.mark.parametrize("info_form", ["list", "dict"])
def test_vec_env_compute_methods_match_step(env_id, info_form):
    vec_env = make_goal_vec_env(env_id, n_envs=16, seed=3)
    obs = vec_env.reset()
    rng = np.random.default_rng(0)
    achieved, desired, infos, rewards, terminated, truncated = [], [], [], [], [], []
    n_actions = vec_env.action_space.n
    for _ in range(100):
        actions = np.where(rng.random(16) < 0.3, rng.integers(n_actions, size=16), _greedy(obs, n_actions))
        prev_desired = obs["desired_goal"]
        obs, reward, dones, info = vec_env.step(actions)
        next_achieved = obs["achieved_goal"].copy()
        for i in np.flatnonzero(dones):
            next_achieved[i] = info[i]["terminal_observation"]["achieved_goal"]
        achieved.append(next_achieved)
        desired.append(prev_desired)
        infos.extend(info)
        rewards.append(reward)
        terminated.append(np.array([i["is_success"] for i in info]))
        truncated.append(np.array([i["TimeLimit.truncated"] for i in info]))
    achieved, desired = np.concatenate(achieved), np.concatenate(desired)
    rewards, terminated, truncated = np.concatenate(rewards), np.concatenate(terminated), np.concatenate(truncated)
    assert terminated.any() and truncated.any()
    info_arg = infos if info_form == "list" else {"time_step": np.array([i["time_step"] for i in infos])}
    np.testing.assert_array_equal(vec_env.compute_reward(achieved, desired, info_arg), rewards)
    np.testing.assert_array_equal(vec_env.compute_terminated(achieved, desired, info_arg), terminated)
    np.testing.assert_array_equal(vec_env.compute_truncated(achieved, desired, info_arg), truncated)
    # SB3 HerReplayBuffer style
    (her_reward,) = vec_env.env_method("compute_reward", achieved, desired, np.array(infos, dtype=object), indices=[0])
    np.testing.assert_array_equal(her_reward, rewards)


def test_vec_env_api():
    vec_env = make_goal_vec_env("sb3_hindsight/FourRooms-v0", n_envs=3, seed=0)
    obs = vec_env.reset()
    assert vec_env.render_mode is None and vec_env.get_attr("render_mode") == [None] * 3
    assert vec_env.get_attr("max_episode_steps") == [31] * 3 and vec_env.max_episode_steps == 31 and vec_env.horizon == 32
    np.testing.assert_array_equal(np.stack(vec_env.get_attr("goal")), obs["desired_goal"])
    np.testing.assert_array_equal(np.stack(vec_env.get_attr("position")), obs["observation"])
    rngs = vec_env.get_attr("np_random")
    assert len({id(rng) for rng in rngs}) == 3
    single = GridWorldEnv("four_rooms")
    single.reset(seed=1)
    assert rngs[1].bit_generator.state == single.np_random.bit_generator.state
    assert vec_env.get_attr("time_step", indices=[2]) == [0]
    assert vec_env.env_is_wrapped(Monitor) == [True] * 3 and vec_env.env_is_wrapped(DummyVecEnv) == [False] * 3
    assert len(vec_env.env_method("compute_terminated", obs["achieved_goal"], obs["desired_goal"], None, indices=[0])) == 1
    with pytest.raises(NotImplementedError):
        vec_env.env_method("reset")
    vec_env.set_attr("noise", 0.0)
    assert vec_env.get_attr("noise") == [0.0] * 3
    vec_env.reset()
    assert not vec_env._replace.any()
    with pytest.raises(NotImplementedError):
        vec_env.set_attr("noise", 0.5, indices=[0])
    with pytest.raises(ValueError):
        vec_env.step(np.zeros(2, dtype=np.int64))
    with pytest.raises(ValueError):
        vec_env.step(np.full(3, 4))
    with pytest.raises(RuntimeError):
        make_goal_vec_env("sb3_hindsight/FourRooms-v0", n_envs=2).step(np.zeros(2, dtype=np.int64))
    vec_env.close()


def test_vec_env_accepts_column_actions_and_auto_resets():
    vec_env = make_goal_vec_env("sb3_hindsight/BitFlipping-v0", n_envs=2, seed=0, env_kwargs={"n_bits": 2})
    vec_env.reset()
    for t in range(1, 3):
        obs, _, dones, infos = vec_env.step(np.array([[0], [0]]))
        assert [info["time_step"] for info in infos] == [t, t]
    # both episodes are over after two actions; the returned obs are the new episodes' start states
    assert dones.all() and not obs["observation"].any()
    assert vec_env.get_attr("time_step") == [0, 0] and vec_env.reset_infos == [{"is_success": False, "time_step": 0}] * 2
    for info in infos:
        np.testing.assert_array_equal(info["terminal_observation"]["observation"], [0.0, 0.0])  # flipped twice


def test_vec_env_render():
    vec_env = make_goal_vec_env("sb3_hindsight/EmptyRoom-v0", n_envs=4, seed=0, env_kwargs={"render_mode": "rgb_array"})
    vec_env.reset()
    image = vec_env.render()
    assert image.dtype == np.uint8 and image.ndim == 3 and image.shape[0] == 2 * 88


def test_evaluate_policy_uses_episode_info():
    """SB3's evaluate_policy sees a Monitor-like env (no warning) and reads the ``episode`` infos."""
    vec_env = make_goal_vec_env("sb3_hindsight/EmptyRoom-v0", n_envs=8, seed=0)

    class Greedy:
        def predict(self, obs, state=None, episode_start=None, deterministic=True):
            return _greedy(obs, 4), None

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        mean, _ = evaluate_policy(Greedy(), vec_env, n_eval_episodes=400)
    assert not [w for w in caught if "Monitor" in str(w.message)]
    assert abs(mean - 21.917) < 0.6


def test_sb3_ppo_logs_episodes():
    from stable_baselines3 import PPO

    vec_env = make_goal_vec_env("sb3_hindsight/BitFlipping-v0", n_envs=4, seed=0, env_kwargs={"n_bits": 3})
    model = PPO("MultiInputPolicy", vec_env, n_steps=32, batch_size=64, n_epochs=1, seed=0, device="cpu")
    model.learn(128)
    assert len(model.ep_info_buffer) > 0 and {"r", "l", "t"} <= set(model.ep_info_buffer[0])
    assert len(model.ep_success_buffer) > 0


def test_step_overhead_256_bit_flipping_envs():
    n_envs, n_steps = 256, 300
    vec_env = BitFlippingVecEnv(n_envs, n_bits=8)
    vec_env.seed(0)
    vec_env.reset()
    actions = np.random.default_rng(0).integers(8, size=(n_steps, n_envs))
    start = time.perf_counter()
    for t in range(n_steps):
        vec_env.step(actions[t])
    per_env_step = (time.perf_counter() - start) / (n_steps * n_envs)
    assert per_env_step < 20e-6, f"{per_env_step * 1e6:.2f} us per env-step"  # ~1 us on an idle core
