"""benchmarks/greedy_by_distance.py: the probe's exact greedy returns and right-action shares on hand-made policies."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

import sb3_hindsight  # noqa: F401  (registers the envs)

ENV_ID = "sb3_hindsight/BitFlipping8-v0"


@pytest.fixture(scope="module")
def script():
    path = Path(__file__).parents[1] / "benchmarks" / "greedy_by_distance.py"
    spec = importlib.util.spec_from_file_location("greedy_by_distance", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class FixedPolicy:
    """Stands in for a model: ``choose(state, goal)`` picks each action; the probe only calls ``predict``."""

    _n_updates = 0

    def __init__(self, choose):
        self.choose = choose

    def predict(self, observation, deterministic=False):
        assert deterministic
        pairs = zip(observation["observation"], observation["desired_goal"], strict=True)
        return np.array([self.choose(state, goal) for state, goal in pairs]), None


def first_missing_bit(state, goal):
    """An optimal policy: flip the first bit the goal has and the state lacks, else the first that differs, else 0."""
    for candidates in (np.flatnonzero((goal > 0.5) & (state < 0.5)), np.flatnonzero(goal != state)):
        if len(candidates):
            return int(candidates[0])
    return 0


def probe_of(script, choose):
    probe = script.GreedyByDistanceProbe(ENV_ID, probe_every=10)
    probe.init_callback(FixedPolicy(choose))  # probes once, at batch 0
    return probe


def test_optimal_policy_scores_the_optimum(script):
    probe = probe_of(script, first_missing_bit)
    distances = script.goal_distances(probe.goals)
    assert len(probe.goals) == 256 and distances[0] == 2 and distances[-1] == 8  # the all-zero goal needs two flips
    np.testing.assert_array_equal(probe.returns[0], 9 - distances)
    assert probe.returns[0].mean() == pytest.approx(4.992, abs=1e-3)  # the env's optimal expected return
    assert probe.correct[0].all()
    # the pairs of the optimal paths: every state strictly inside every goal
    assert len(probe.pair_states) == 3**8 - 2**8
    assert ((probe.pair_states <= probe.pair_goals).all(axis=1) & (probe.pair_states != probe.pair_goals).any(axis=1)).all()


def test_policy_that_always_flips_bit_zero(script):
    probe = probe_of(script, lambda state, goal: 0)
    goals, returns = probe.goals, probe.returns[0]
    reached = np.zeros(len(goals), dtype=bool)
    reached[[0, 128]] = True  # the goals 00000000 (two flips) and 10000000 (one flip)
    np.testing.assert_array_equal(returns > 0, reached)
    assert returns[0] == 7 and returns[128] == 8
    # right exactly where bit 0 is missing
    np.testing.assert_array_equal(probe.correct[0], (probe.pair_goals[:, 0] > 0.5) & (probe.pair_states[:, 0] < 0.5))
    table = "\n".join(script.distance_tables(probe, n_rows=1))
    assert "| 0 | 0.06 |" in table  # (7 + 8) / 256
    cells = [cell.strip() for cell in script.summary_table({"bit 0": [probe]}, [(0, 0)])[-1].strip("|").split("|")]
    # one of the 8 missing bits at d=1 is bit 0; at d=8 (from 00000000) bit 0 is always missing
    assert cells[:3] == ["bit 0", "0-0", "0.06"] and cells[4] == "12.5%" and cells[-1] == "100.0%"


def test_probe_refuses_too_many_bits(script):
    probe = script.GreedyByDistanceProbe("sb3_hindsight/BitFlipping16-v0", probe_every=10)
    with pytest.raises(ValueError, match="k <= 10"):
        probe.init_callback(FixedPolicy(first_missing_bit))
