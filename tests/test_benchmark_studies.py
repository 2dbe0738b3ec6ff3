"""The studies of ``benchmarks/studies/`` that train runs of their own: their training is the runner's protocol with one
change, that change is the one their README describes, and what a study restates of a suite script agrees with it."""

import gymnasium as gym
import numpy as np
import pytest
import torch as th

from sb3_hindsight import HPG, HPPO
from sb3_hindsight.envs import make_goal_vec_env
from sb3_hindsight.experiments.config import resolve_run_config
from sb3_hindsight.experiments.training import build_model, run_single
from tests.scripts import load_benchmark_script

ENV_ID = "sb3_hindsight/BitFlipping8-v0"
TAKEOFF = ["studies/four_rooms_takeoff/constant_baseline.py", "studies/four_rooms_takeoff/generator_state.py"]
#: summary fields that differ between two trainings of the same run
TIMES = ("wall_time_s", "finished_at")


def tiny_config(**hyperparams):
    return resolve_run_config("hpg", ENV_ID, seed=0, hyperparams=hyperparams, n_batches=4, eval_freq=2, n_eval_episodes=4)


def test_a_study_builder_trains_the_run_the_default_one_trains(tmp_path):
    built = []

    def build(config, env, **kwargs):
        built.append(config.run_name())
        return build_model(config, env, **kwargs)

    config = tiny_config(baseline=True, learning_rate=1e-3)
    ours, summary, trained = run_single(config, tmp_path / "ours", checkpoint_interval_s=None, build=build)
    theirs, expected, _ = run_single(config, tmp_path / "default")
    assert trained and built == [config.run_name()]
    assert ours.relative_to(tmp_path / "ours") == theirs.relative_to(tmp_path / "default")
    for key in ("results", "batches", "successes"):
        np.testing.assert_array_equal(np.load(ours / "evaluations.npz")[key], np.load(theirs / "evaluations.npz")[key])
    assert {k: v for k, v in summary.items() if k not in TIMES} == {k: v for k, v in expected.items() if k not in TIMES}
    assert run_single(config, tmp_path / "ours", build=build)[2] is False and len(built) == 1  # finished: skipped


def test_constant_baseline_builds_the_constant():
    script = load_benchmark_script(TAKEOFF[0])
    config = tiny_config(baseline=True)
    env = make_goal_vec_env(ENV_ID, n_envs=1, seed=0)
    model = script.constant_baseline_builder(0.25)(config, env)
    obs = {key: th.as_tensor(value).float().unsqueeze(1) for key, value in env.reset().items()}  # [E=1, T=1, ...]
    values = model.policy.critic_values(obs, obs["desired_goal"][:, 0].unsqueeze(1))
    np.testing.assert_allclose(values.detach().numpy(), 0.25)


def test_reseeded_generator_state_keeps_the_initial_policy():
    script = load_benchmark_script(TAKEOFF[1])
    config = tiny_config()
    env = make_goal_vec_env(ENV_ID, n_envs=1, seed=0)
    plain = build_model(config, env)
    after_plain = th.rand(3)
    reseeded = script.generator_state_builder("reseeded", 1e-3)(config, env)
    for a, b in zip(plain.policy.parameters(), reseeded.policy.parameters(), strict=True):
        assert th.equal(a, b)
    th.manual_seed(10_000 + config.seed)
    expected = th.rand(3)
    script.generator_state_builder("reseeded", 1e-3)(config, env)
    assert th.equal(th.rand(3), expected) and not th.equal(expected, after_plain)


@pytest.mark.parametrize("baseline", [False, True])
def test_ratio_epsilon_hpg_without_the_epsilon_trains_as_hpg(baseline, monkeypatch):
    script = load_benchmark_script("studies/probability_floor/original_code_details.py")
    monkeypatch.setattr(script, "EPSILON", 1e-300)  # exp(log 1e-300) vanishes next to any ratio of float32
    kwargs = dict(batch_size=2, pursued_goal_weight=0.0, baseline=baseline, seed=3, device="cpu")
    models = [cls("MultiInputPolicy", ENV_ID, **kwargs).learn(n_batches=5) for cls in (HPG, script.RatioEpsilonHPG)]
    for a, b in zip(models[0].policy.parameters(), models[1].policy.parameters(), strict=True):
        th.testing.assert_close(a, b)


def test_ratio_epsilon_weights():
    script = load_benchmark_script("studies/probability_floor/original_code_details.py")
    log_rho = th.log(th.tensor([[[1.0, 2.0]], [[3.0, 0.5]]], dtype=th.float64))  # [E=2, G=1, T=2]
    mask = th.tensor([[True, True], [True, False]])
    weights = script.normalized_weights_with_epsilon(log_rho, mask)
    eps = script.EPSILON
    expected = [[[(1 + eps) / (4 + 2 * eps), (2 + eps) / (2 + 2 * eps)]], [[(3 + eps) / (4 + 2 * eps), eps / (2 + 2 * eps)]]]
    th.testing.assert_close(weights, th.tensor(expected, dtype=th.float64))


def test_random_starts_dqn_her_is_the_reference_rows():
    study = load_benchmark_script("studies/random_starts/sb3_bit_flipping.py")
    reference = load_benchmark_script("dqn_her.py")
    assert study.dqn_kwargs_for(1000, 8) == reference.dqn_kwargs_for(1000, 8)
    envs = [wrapper(gym.make(ENV_ID)) for wrapper in (study.MinusOneRewardWrapper, reference.MinusOneRewardWrapper)]
    rng = np.random.default_rng(0)
    for env in envs:
        env.reset(seed=0)
    for action in rng.integers(8, size=20):
        steps = [env.step(int(action)) for env in envs]
        assert steps[0][1:4] == steps[1][1:4]
        if steps[0][2] or steps[0][3]:
            for env in envs:
                env.reset()
    achieved, desired = rng.integers(2, size=(2, 5, 8)).astype(np.float32)
    desired[:2] = achieved[:2]
    for env in envs[1:]:
        np.testing.assert_array_equal(envs[0].compute_reward(achieved, desired, {}), env.compute_reward(achieved, desired, {}))


def test_far_goal_weights_split_each_goal_weight_over_the_goal_groups(tmp_path):
    script = load_benchmark_script("studies/hppo/far_goal_weights.py")
    env = make_goal_vec_env(script.ENV_ID, n_envs=1, seed=0)
    model = HPPO("MultiInputPolicy", env, seed=0, batch_size=4, policy_kwargs={"net_arch": [16]}).learn(200)
    model.save(tmp_path / "model.zip")
    shares = script.weight_shares(tmp_path / "model.zip", episodes=12, seed=0)
    assert set(shares) == {"same room", "adjacent room", "far room", "door"}
    assert sum(row["weight_share"] for row in shares.values()) == pytest.approx(1.0)
    for row in shares.values():
        assert 0.0 <= row["weight_share_of_reaching_pairs"] <= row["weight_share"] + 1e-12 and 0.0 <= row["reached"] <= 1.0
    assert shares["same room"]["reached"] > 0  # an episode reaches the goals it passes through
