"""Greedy evaluation callbacks: schedule, one episode per sub-env, seeding, file format and TensorBoard logging."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from stable_baselines3.common.callbacks import CallbackList

from sb3_hindsight import HPG
from sb3_hindsight.envs import make_goal_vec_env
from sb3_hindsight.evaluation import (
    BatchProgressBarCallback,
    GreedyEvalCallback,
    StopTrainingAfterNBatches,
    eval_seed,
    evaluate_greedy,
    load_evaluations,
)

th.set_num_threads(1)

BITS = "sb3_hindsight/BitFlipping8-v0"
ROOMS = "sb3_hindsight/FourRooms-v0"
SMALL = {"net_arch": [32, 32]}


def make_model(env_id: str = BITS, seed: int = 0, **kwargs) -> HPG:
    env = make_goal_vec_env(env_id, n_envs=1, seed=seed)
    return HPG(
        "MultiInputPolicy", env, batch_size=2, learning_rate=1e-2, seed=seed, policy_kwargs=SMALL, device="cpu", **kwargs
    )


def train(model: HPG, n_batches: int, eval_freq: int, n_episodes: int = 8, log_path=None, **kwargs) -> GreedyEvalCallback:
    eval_env = make_goal_vec_env(BITS, n_envs=n_episodes, seed=eval_seed(model.seed))
    evaluation = GreedyEvalCallback(eval_env, eval_freq=eval_freq, n_eval_episodes=n_episodes, log_path=log_path, **kwargs)
    model.learn(10**9, callback=CallbackList([evaluation, StopTrainingAfterNBatches(n_batches)]))
    return evaluation


def test_one_greedy_episode_per_sub_env_matches_single_envs():
    model = make_model(ROOMS)
    n, seed = 24, 123
    returns, lengths, successes = evaluate_greedy(model, make_goal_vec_env(ROOMS, n_envs=n, seed=seed))
    assert returns.shape == lengths.shape == successes.shape == (n,)
    for i in range(n):  # sub-env i behaves as a single env seeded seed + i; auto-reset episodes are ignored
        env = gym.make(ROOMS)
        obs, _ = env.reset(seed=seed + i)
        total, steps, done, info = 0.0, 0, False, {}
        while not done:
            action, _ = model.predict(obs, deterministic=True)
            obs, reward, terminated, truncated, info = env.step(int(action))
            total += float(reward)
            steps += 1
            done = terminated or truncated
        assert (returns[i], lengths[i], successes[i]) == (pytest.approx(total), steps, bool(info["is_success"]))
    assert 1 <= lengths.min() and lengths.max() <= 31


def test_schedule_stop_and_file_format(tmp_path):
    model = make_model()
    evaluation = train(model, n_batches=6, eval_freq=2, log_path=tmp_path, metadata={"config": {"x": 1}, "seed": 0})
    assert model._n_updates == 6
    assert evaluation.evaluations_batches == [0, 2, 4, 6]  # before training, every eval_freq batches, after the last
    data = load_evaluations(tmp_path / "evaluations.npz")
    assert data["results"].shape == data["ep_lengths"].shape == data["successes"].shape == (4, 8)
    assert list(data["batches"]) == [0, 2, 4, 6]
    assert data["timesteps"][0] == 0 and np.all(np.diff(data["timesteps"]) > 0)
    assert data["metadata"] == {"config": {"x": 1}, "seed": 0}
    assert evaluation.average_performance == pytest.approx(data["results"].mean(axis=1).mean())
    with np.load(tmp_path / "evaluations.npz") as raw:  # SB3 EvalCallback's keys, readable without pickle
        assert {"timesteps", "results", "ep_lengths", "successes"} <= set(raw.files)


def test_final_evaluation_when_eval_freq_does_not_divide(tmp_path):
    model = make_model()
    evaluation = train(model, n_batches=5, eval_freq=3, log_path=tmp_path)
    assert evaluation.evaluations_batches == [0, 3, 5]
    meta = load_evaluations(tmp_path)["metadata"]  # default provenance
    assert meta["seed"] == 0
    assert set(meta["versions"]) == {"sb3_hindsight", "stable_baselines3", "torch", "gymnasium", "numpy"}
    assert set(meta["git"]) == {"revision", "dirty"}
    assert meta["machine"]["torch_cpu_capability"] == th.backends.cpu.get_cpu_capability()


def test_evaluation_does_not_change_training():
    params = []
    for eval_freq in (1, 4):
        model = make_model(seed=3)
        train(model, n_batches=4, eval_freq=eval_freq)
        params.append(th.nn.utils.parameters_to_vector(model.policy.parameters()).detach().clone())
    th.testing.assert_close(params[0], params[1], rtol=0, atol=0)


def test_eval_env_from_id_is_seeded_from_run_seed():
    results = []
    for _ in range(2):
        model = make_model(seed=5)
        evaluation = GreedyEvalCallback(BITS, eval_freq=1, n_eval_episodes=16)
        model.learn(10**9, callback=CallbackList([evaluation, StopTrainingAfterNBatches(1), BatchProgressBarCallback(1)]))
        results.append(np.stack(evaluation.evaluations_results))
        assert evaluation.eval_env.num_envs == 16
    np.testing.assert_array_equal(results[0], results[1])
    assert eval_seed(5) == eval_seed(5) != eval_seed(6)


def test_tensorboard_logging(tmp_path):
    event_accumulator = pytest.importorskip("tensorboard.backend.event_processing.event_accumulator")
    env = make_goal_vec_env(BITS, n_envs=1, seed=0)
    model = HPG("MultiInputPolicy", env, seed=0, policy_kwargs=SMALL, tensorboard_log=str(tmp_path), device="cpu")
    train(model, n_batches=2, eval_freq=1)
    model.logger.close()
    (run,) = [p for p in tmp_path.iterdir() if p.is_dir()]
    accumulator = event_accumulator.EventAccumulator(str(run))
    accumulator.Reload()
    tags = set(accumulator.Tags()["scalars"])
    assert {"eval/mean_reward", "eval/success_rate"} <= tags
    assert len(accumulator.Scalars("eval/mean_reward")) == 3


def test_invalid_arguments():
    with pytest.raises(ValueError, match="sub-envs"):
        GreedyEvalCallback(make_goal_vec_env(BITS, n_envs=4, seed=0), eval_freq=1, n_eval_episodes=8)
    with pytest.raises(ValueError):
        GreedyEvalCallback(BITS, eval_freq=0)
    with pytest.raises(ValueError):
        StopTrainingAfterNBatches(-1)
