"""Goal envs beyond float vectors: SB3's BitFlippingEnv in every discrete-action variant, with discrete and image goals."""

from __future__ import annotations

import numpy as np
import pytest
import torch as th
from stable_baselines3.common.envs import BitFlippingEnv
from stable_baselines3.common.vec_env import DummyVecEnv

from sb3_hindsight import HAC, HAHC, HPG
from sb3_hindsight.common.episode_buffer import relabel

th.set_num_threads(1)
VARIANTS = {"vector": {}, "discrete": {"discrete_obs_space": True}, "image": {"image_obs_space": True}}
SMALL = {"net_arch": [32]}


def sb3_env(variant: str, n_envs: int = 2) -> DummyVecEnv:
    return DummyVecEnv([lambda: BitFlippingEnv(n_bits=4, max_steps=4, **VARIANTS[variant]) for _ in range(n_envs)])


def next_batch(model):
    """The episodes of the next batch the model would train on, as collected."""
    _, callback = model._setup_learn(10**6, reset_num_timesteps=model.num_timesteps == 0)
    model.collect_rollouts(model.env, callback, model.rollout_buffer, 1)
    return model.rollout_buffer.get()


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize(
    "algo,kwargs,policy",
    [
        (HPG, {}, "MultiInputPolicy"),
        (HPG, {"baseline": True}, "MultiInputPolicy"),
        (HAC, {"critic": "td"}, "MultiInputPolicy"),
        (HAHC, {"critic": "expected_sarsa"}, "MultiInputPolicy"),
        (HAHC, {"critic": "mc"}, "CnnPolicy"),
    ],
)
def test_every_variant_trains(variant, algo, kwargs, policy):
    if policy == "CnnPolicy" and variant != "image":
        pytest.skip("the CNN needs image observations")
    model = algo(policy, sb3_env(variant), batch_size=4, seed=0, policy_kwargs=SMALL, **kwargs)
    model.learn(120)
    assert model._n_updates >= 3 and model._reward_offset_value == 1.0  # SB3's -1/0 rewards, shifted
    assert all(np.isfinite(p.detach().numpy()).all() for p in model.policy.parameters())


@pytest.mark.parametrize("variant", VARIANTS)
def test_relabelled_rewards_match_the_env_one_pair_at_a_time(variant):
    env = sb3_env(variant)
    model = HPG("MultiInputPolicy", env, batch_size=6, seed=1, policy_kwargs=SMALL)
    batch = next_batch(model)
    goals = np.unique(batch.achieved_goals[:, 1:].reshape(-1, *batch.achieved_goals.shape[2:]), axis=0)
    rewards, alive, _ = relabel(batch, goals, model._compute_reward, model._compute_terminated)
    single = env.envs[0].unwrapped
    for i in range(batch.n_episodes):
        for j, goal in enumerate(goals):
            for t in range(batch.lengths[i]):
                achieved = batch.achieved_goals[i, t + 1]
                if variant == "discrete":
                    achieved, goal_value = int(achieved), int(goal)  # the env's own step() passes Python ints
                else:
                    goal_value = goal
                expected = float(np.asarray(single.compute_reward(achieved, goal_value, None)).reshape(-1)[0])
                if alive[i, j, t]:
                    assert rewards[i, j, t] == expected, (i, j, t)


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("relative_goal, raw_goal", [(False, True), (True, True), (True, False)])
@pytest.mark.parametrize("policy", ["MultiInputPolicy", "CnnPolicy"])
def test_batched_log_probs_match_one_state_and_goal_at_a_time(variant, relative_goal, raw_goal, policy):
    if policy == "CnnPolicy" and variant != "image":
        pytest.skip("the CNN needs image observations")
    policy_kwargs = {**SMALL, "relative_goal": relative_goal, "raw_goal": raw_goal}
    model = HAC(policy, sb3_env(variant), batch_size=3, seed=2, policy_kwargs=policy_kwargs)
    model.learn(30)
    _, callback = model._setup_learn(10**6, reset_num_timesteps=False)
    model.collect_rollouts(model.env, callback, model.rollout_buffer, 1)
    data = model.prepare_batch()
    goals = data.goals_per_episode()
    with th.no_grad():
        batched = model.policy.goal_log_probs(data.states, goals, data.actions)
        values = model.policy.critic_values(data.states, goals)
    for i in range(data.actions.shape[0]):
        for g in range(goals.shape[1]):
            for t in range(int(data.action_mask[i].sum())):
                obs = {key: value[i, t][None] for key, value in data.observations.items()}
                obs["desired_goal"] = goals[i, g][None].to(obs["desired_goal"].dtype)
                with th.no_grad():
                    log_prob = th.log_softmax(model.policy.logits(obs), -1)[0, data.actions[i, t]]
                assert float(batched[i, g, t]) == pytest.approx(float(log_prob), abs=1e-5)
    assert th.isfinite(values).all()


@pytest.mark.parametrize("variant", ["discrete", "image"])
def test_the_numpy_actor_serves_only_float_vector_observations(variant):
    model = HPG("MultiInputPolicy", sb3_env(variant), seed=0, policy_kwargs=SMALL)
    model.policy.action_sampler()
    assert model.policy._mirror is None
    vector = HPG("MultiInputPolicy", sb3_env("vector"), seed=0, policy_kwargs=SMALL)
    vector.policy.action_sampler()
    assert vector.policy._mirror is not None


@pytest.mark.parametrize("relative_goal, raw_goal", [(False, True), (True, True), (True, False)])
def test_the_numpy_actor_equals_the_torch_actor_on_multibinary_observations(relative_goal, raw_goal):
    env = sb3_env("vector", n_envs=5)
    policy_kwargs = {"net_arch": [32, 32], "relative_goal": relative_goal, "raw_goal": raw_goal}
    model = HPG("MultiInputPolicy", env, seed=0, policy_kwargs=policy_kwargs)
    model.learn(64)  # trained weights, not the near-zero initial ones
    obs = env.reset()
    assert obs["observation"].dtype != np.float32
    with th.no_grad():
        expected = model.policy.logits({key: th.as_tensor(value) for key, value in obs.items()}).numpy()
    np.testing.assert_allclose(model.policy._mirror.outputs(obs), expected, rtol=1e-5, atol=1e-6)


def test_the_relative_goal_input_is_the_goal_its_difference_from_the_achieved_goal_and_its_magnitude():
    with_raw = {**SMALL, "relative_goal": True, "raw_goal": True}
    model = HPG("MultiInputPolicy", sb3_env("vector"), seed=0, policy_kwargs=with_raw)
    obs = {
        "observation": th.tensor([[1.0, 0.0, 1.0, 0.0]]),
        "achieved_goal": th.tensor([[1.0, 0.0, 1.0, 0.0]]),
        "desired_goal": th.tensor([[1.0, 1.0, 0.0, 0.0]]),
    }
    features = model.policy.actor.features_extractor(obs)
    expected = [1, 0, 1, 0] + [1, 1, 0, 0] + [0, 1, -1, 0] + [0, 1, 1, 0]
    assert features.tolist() == [[float(x) for x in expected]]
    assert model.policy.critic is None and model.policy.actor.head[0].in_features == 16
    saved = HPG("MultiInputPolicy", sb3_env("vector"), seed=0, policy_kwargs=with_raw)
    assert saved.policy._get_constructor_parameters()["relative_goal"] is True


def test_without_the_raw_goal_the_input_is_the_goals_difference_from_the_achieved_goal_and_its_magnitude(tmp_path):
    policy_kwargs = {**SMALL, "relative_goal": True, "raw_goal": False}
    model = HPG("MultiInputPolicy", sb3_env("vector"), seed=0, policy_kwargs=policy_kwargs)
    obs = {
        "observation": th.tensor([[1.0, 0.0, 1.0, 0.0]]),
        "achieved_goal": th.tensor([[1.0, 0.0, 1.0, 0.0]]),
        "desired_goal": th.tensor([[1.0, 1.0, 0.0, 0.0]]),
    }
    expected = [1, 0, 1, 0] + [0, 1, -1, 0] + [0, 1, 1, 0]
    assert model.policy.actor.features_extractor(obs).tolist() == [[float(x) for x in expected]]
    assert model.policy.actor.head[0].in_features == 12
    model.save(tmp_path / "model")
    loaded = HPG.load(tmp_path / "model", env=sb3_env("vector"))
    assert loaded.policy.raw_goal is False and loaded.policy.actor.head[0].in_features == 12


@pytest.mark.parametrize("policy", ["MultiInputPolicy", "CnnPolicy"])
def test_a_network_that_would_not_see_the_goal_is_refused(policy):
    with pytest.raises(ValueError, match="raw_goal=False needs relative_goal=True"):
        HPG(policy, sb3_env("image"), policy_kwargs={**SMALL, "relative_goal": False, "raw_goal": False})
