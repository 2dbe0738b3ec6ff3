"""What reaches the estimator from a third-party GoalEnv (SB3's BitFlippingEnv) is what the env produced: states,
the terminal observation of a truncated episode, actions, -1/0 rewards shifted by the offset, the env's dtypes, and
nothing that depends on the key order of the observation dict."""

from __future__ import annotations

from collections import OrderedDict

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from stable_baselines3.common.envs import BitFlippingEnv
from stable_baselines3.common.vec_env import DummyVecEnv

from sb3_hindsight import HAHC, HPG

th.set_num_threads(1)
N_BITS = 4


class Recorder(gym.Wrapper):
    """Keep every episode as the env gave it: observations, actions, rewards and how it ended."""

    def __init__(self, env: gym.Env, reverse_keys: bool = False) -> None:
        super().__init__(env)
        self.reverse_keys = reverse_keys
        if reverse_keys:
            self.observation_space = gym.spaces.Dict(OrderedDict(reversed(list(env.observation_space.spaces.items()))))
        self.episodes: list[dict] = []

    def _order(self, obs: dict) -> dict:
        return OrderedDict(reversed(list(obs.items()))) if self.reverse_keys else obs

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self.episodes.append({"obs": [{k: np.copy(v) for k, v in obs.items()}], "actions": [], "rewards": []})
        return self._order(obs), info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        episode = self.episodes[-1]
        episode["obs"].append({k: np.copy(v) for k, v in obs.items()})
        episode["actions"].append(int(action))
        episode["rewards"].append(float(reward))
        episode["terminated"] = terminated
        return self._order(obs), reward, terminated, truncated, info


def first_batch(algo, reverse_keys: bool = False, seed: int = 3):
    recorders: list[Recorder] = []

    def make() -> gym.Env:
        recorders.append(Recorder(BitFlippingEnv(n_bits=N_BITS, max_steps=N_BITS), reverse_keys))
        return recorders[-1]

    model = algo("MultiInputPolicy", DummyVecEnv([make]), batch_size=8, seed=seed, policy_kwargs={"net_arch": [16]})
    _, callback = model._setup_learn(10**6)
    model.collect_rollouts(model.env, callback, model.rollout_buffer, 1)
    return model, model.prepare_batch(), recorders[0].episodes


@pytest.mark.parametrize("algo", [HPG, HAHC])
def test_the_batch_holds_the_episodes_the_env_produced(algo):
    model, data, episodes = first_batch(algo)
    assert model._reward_offset_value == 1.0  # failure reward -1 becomes 0
    for key, space in model.observation_space.spaces.items():  # kept as the env gave them (int8 here), not cast
        assert data.observations[key].numpy().dtype == space.dtype, key
    truncated = 0
    for e in range(data.actions.shape[0]):
        episode = episodes[e]
        length = len(episode["actions"])
        assert int(data.action_mask[e].sum()) == length
        for t, obs in enumerate(episode["obs"]):  # the last one is the terminal observation
            for key, value in obs.items():
                np.testing.assert_array_equal(data.observations[key][e, t].numpy(), value)
        assert data.actions[e, :length].tolist() == episode["actions"]
        np.testing.assert_array_equal(data.rewards[e, :length].numpy(), np.asarray(episode["rewards"]) + 1.0)
        truncated += int(not episode["terminated"])
        if not episode["terminated"]:
            assert length == N_BITS and data.rewards[e, :length].sum() == 0
        else:
            assert data.rewards[e, length - 1] == 1.0 and data.rewards[e, : length - 1].sum() == 0
    assert 0 < truncated < data.actions.shape[0]  # both endings are checked
    # the final achieved goal of a truncated episode (from its terminal observation) is a hindsight goal
    last_goals = {tuple(ep["obs"][-1]["achieved_goal"].tolist()) for ep in episodes[: data.actions.shape[0]]}
    assert last_goals <= {tuple(goal.tolist()) for goal in data.goals.numpy()}


def test_the_key_order_of_the_observation_dict_changes_nothing():
    _, data, _ = first_batch(HPG)
    model, reversed_data, _ = first_batch(HPG, reverse_keys=True)
    assert list(model.observation_space.spaces) != ["observation", "achieved_goal", "desired_goal"]
    for name in ("actions", "rewards", "goals", "goal_rewards", "goal_alive"):
        assert th.equal(getattr(data, name), getattr(reversed_data, name)), name
    for key, value in data.observations.items():
        assert th.equal(value, reversed_data.observations[key]), key
