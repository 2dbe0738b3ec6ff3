"""Random starts and a fixed goal (SB3's BitFlippingEnv): HPG's defaults learn it, and the pursued-goal weight that they
need is checked on its input."""

from __future__ import annotations

import gymnasium as gym
import pytest
import torch as th
from stable_baselines3.common.envs import BitFlippingEnv
from stable_baselines3.common.vec_env import DummyVecEnv
from torch import nn

from sb3_hindsight import HPG
from sb3_hindsight.common.cnn import GoalMlpExtractor
from tests.scripts import load_benchmark_script

th.set_num_threads(1)
greedy_successes = load_benchmark_script("studies/random_starts/sb3_bit_flipping.py").greedy_successes


def sb3_env(n_envs: int = 1) -> DummyVecEnv:
    return DummyVecEnv([lambda: BitFlippingEnv(n_bits=8, max_steps=8) for _ in range(n_envs)])


def test_hpg_with_its_defaults_learns_sb3_bit_flipping_in_20k_steps():
    """The thesis's settings succeed 2 or 3 times in 100 here; HPG's defaults on seed 5 of the benchmark 100 times at
    5k, 10k and 20k steps (benchmarks/results/random_starts/sb3_8.jsonl), and every seed 100 at 20k."""
    model = HPG("MultiInputPolicy", sb3_env(), seed=5).learn(20_000)
    assert greedy_successes(model, BitFlippingEnv(n_bits=8, max_steps=8)) >= 90


def test_hpg_with_its_defaults_learns_random_start_random_goal_bit_flipping_in_20k_steps():
    """The thesis's settings: 0-3 successes; HPG's defaults on seed 5 of the benchmark: 95, 100, 100 at 5k, 10k, 20k."""
    make = lambda: gym.make("sb3_hindsight/BitFlipping-v0", n_bits=8, start="uniform")  # noqa: E731
    model = HPG("MultiInputPolicy", DummyVecEnv([make]), seed=5).learn(20_000)
    assert greedy_successes(model, make()) >= 90


def test_hpg_with_its_defaults_learns_sb3_bit_flipping_with_image_observations_in_10k_steps():
    """SB3's image variant through the CNN policy: search seeds 11 and 12 succeed 100 times from 5k steps on
    (benchmarks/results/random_starts/search/sb3_8.jsonl)."""
    make = lambda: BitFlippingEnv(n_bits=8, max_steps=8, image_obs_space=True)  # noqa: E731
    model = HPG("CnnPolicy", DummyVecEnv([make]), seed=11).learn(10_000)
    assert greedy_successes(model, make()) >= 90


def test_hpg_defaults_give_the_policy_relu_units_and_the_relative_goal_unless_told_otherwise():
    policy = HPG("MultiInputPolicy", sb3_env()).policy
    assert (policy.activation_fn, policy.weight_init, policy.relative_goal, policy.raw_goal) == (
        nn.ReLU,
        "default",
        True,
        False,
    )
    raw = HPG("MultiInputPolicy", sb3_env(), policy_kwargs={"relative_goal": False}).policy
    assert not raw.relative_goal and raw.raw_goal  # the networks still see the goal
    thesis = {"activation_fn": nn.Tanh, "weight_init": "truncated_normal", "relative_goal": False}
    assert HPG("MultiInputPolicy", sb3_env(), policy_kwargs=thesis).policy.activation_fn is nn.Tanh

    class OwnExtractor(GoalMlpExtractor):
        """A user's extractor: the relative-goal input needs one of the package's, so it is off by default."""

    own = HPG("MultiInputPolicy", sb3_env(), policy_kwargs={"features_extractor_class": OwnExtractor}).policy
    assert not own.relative_goal and own.raw_goal


@pytest.mark.parametrize("weight", [-0.5, float("nan"), float("inf")])
def test_a_pursued_goal_weight_that_is_not_a_finite_non_negative_number_is_refused(weight):
    with pytest.raises(ValueError, match="pursued_goal_weight must be a finite number >= 0"):
        HPG("MultiInputPolicy", sb3_env(), pursued_goal_weight=weight)


def test_hpg_with_a_baseline_and_a_pursued_goal_weight_trains():
    model = HPG("MultiInputPolicy", sb3_env(2), seed=1, baseline=True)
    assert model.pursued_goal_weight == 1.0
    model.learn(200)
    assert model._n_updates >= 2
    assert all(th.isfinite(p).all() for p in model.policy.parameters())


@pytest.mark.parametrize("gamma", [0.0, 1.5, float("nan")])
def test_a_discount_factor_outside_zero_to_one_is_refused(gamma):
    with pytest.raises(ValueError, match=r"gamma must be a discount factor in \(0, 1\]"):
        HPG("MultiInputPolicy", sb3_env(), gamma=gamma)
