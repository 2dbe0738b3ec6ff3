"""Random starts and a fixed goal (SB3's BitFlippingEnv): the settings the docs recommend learn it, and the pursued-goal
weight that they need is checked on its input."""

from __future__ import annotations

import gymnasium as gym
import pytest
import torch as th
from stable_baselines3.common.envs import BitFlippingEnv
from stable_baselines3.common.vec_env import DummyVecEnv
from torch import nn

from sb3_hindsight import HPG
from tests.scripts import load_benchmark_script

th.set_num_threads(1)
greedy_successes = load_benchmark_script("studies/random_starts/sb3_bit_flipping").greedy_successes

#: docs/guide/struggles.rst's settings for envs with random starts or a goal distribution unlike the achieved goals
RECOMMENDED = {
    "batch_size": 4,
    "pursued_goal_weight": 1.0,
    "policy_kwargs": {"activation_fn": nn.ReLU, "weight_init": "default", "relative_goal": True, "raw_goal": False},
}


def sb3_env(n_envs: int = 1) -> DummyVecEnv:
    return DummyVecEnv([lambda: BitFlippingEnv(n_bits=8, max_steps=8) for _ in range(n_envs)])


def test_the_recommended_hpg_learns_sb3_bit_flipping_in_20k_steps():
    """HPG with its defaults succeeds 2 or 3 times in 100 here; seed 5 of the benchmark succeeds 100 times at 5k, 10k
    and 20k steps (benchmarks/results/random_starts/sb3_8.jsonl), every seed 98-100 at 20k."""
    model = HPG("MultiInputPolicy", sb3_env(), seed=5, **RECOMMENDED).learn(20_000)
    assert greedy_successes(model, BitFlippingEnv(n_bits=8, max_steps=8)) >= 90


def test_the_recommended_hpg_learns_random_start_random_goal_bit_flipping_in_20k_steps():
    """HPG with its defaults: 0-3 successes; seed 5 of the benchmark: 99, 100, 100 at 5k, 10k, 20k."""
    make = lambda: gym.make("sb3_hindsight/BitFlipping-v0", n_bits=8, start="uniform")  # noqa: E731
    model = HPG("MultiInputPolicy", DummyVecEnv([make]), seed=5, **RECOMMENDED).learn(20_000)
    assert greedy_successes(model, make()) >= 90


@pytest.mark.parametrize("weight", [-0.5, float("nan"), float("inf")])
def test_a_pursued_goal_weight_that_is_not_a_finite_non_negative_number_is_refused(weight):
    with pytest.raises(ValueError, match="pursued_goal_weight must be a finite number >= 0"):
        HPG("MultiInputPolicy", sb3_env(), pursued_goal_weight=weight)


def test_hpg_with_a_baseline_and_a_pursued_goal_weight_trains():
    model = HPG("MultiInputPolicy", sb3_env(2), batch_size=4, seed=1, baseline=True, pursued_goal_weight=1.0)
    model.learn(200)
    assert model._n_updates >= 2
    assert all(th.isfinite(p).all() for p in model.policy.parameters())
