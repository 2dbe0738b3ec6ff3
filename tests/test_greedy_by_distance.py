"""benchmarks/studies/greedy_by_distance/greedy_by_distance.py: the probe's exact greedy returns and right-action shares on
hand-made policies."""

import numpy as np
import pytest
import torch as th

import sb3_hindsight  # noqa: F401  (registers the envs)
from tests.scripts import load_benchmark_script

ENV_ID = "sb3_hindsight/BitFlipping8-v0"


@pytest.fixture(scope="module")
def script():
    return load_benchmark_script("studies/greedy_by_distance/greedy_by_distance.py")


class FixedPolicy:
    """Stands in for a model: ``choose(state, goal)`` picks each action; ``value(state, goal, t)`` is its critic."""

    _n_updates = 0

    def __init__(self, choose, value=None):
        self.choose = choose
        self.policy = StateValueCritic(value)

    def predict(self, observation, deterministic=False):
        assert deterministic
        pairs = zip(observation["observation"], observation["desired_goal"], strict=True)
        return np.array([self.choose(state, goal) for state, goal in pairs]), None


class StateValueCritic:
    """The probe's view of a policy with a critic: ``critic.forward_goals`` of one state per episode."""

    time_scale = 1.0

    def __init__(self, value):
        self.value = value
        self.critic = None if value is None else self

    def preprocess(self, obs):
        return obs

    def forward_goals(self, obs, goals, time_steps):
        states, goals = obs["observation"][:, 0].numpy(), goals[:, 0].numpy()
        values = [self.value(state, goal, int(time_steps.item())) for state, goal in zip(states, goals, strict=True)]
        return th.tensor(values, dtype=th.float32).reshape(-1, 1, 1, 1)


def optimal_value(state, goal, time_step):
    """V of the optimal policy: the goal is ``d`` flips away and ``time_step - 1`` actions are taken (T = 9)."""
    distance = int((state != goal).sum())
    return max(10 - time_step - distance, 0)


def first_missing_bit(state, goal):
    """An optimal policy: flip the first bit the goal has and the state lacks, else the first that differs, else 0."""
    for candidates in (np.flatnonzero((goal > 0.5) & (state < 0.5)), np.flatnonzero(goal != state)):
        if len(candidates):
            return int(candidates[0])
    return 0


def probe_of(script, choose, value=None):
    probe = script.GreedyByDistanceProbe(ENV_ID, probe_every=10, critic=value is not None)
    probe.init_callback(FixedPolicy(choose, value))  # probes once, at batch 0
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


def test_optimal_critic_ranks_a_right_action_first_everywhere(script):
    # its one-step advantage is 0 for a right action and -2 for a wrong one, at every pair
    probe = probe_of(script, first_missing_bit, optimal_value)
    assert probe.critic_right[0].all()
    assert "The critic's best one-step advantage" in "\n".join(script.distance_tables(probe, n_rows=1))
    row = script.summary_table({"optimal": [probe]}, [(0, 0)], shares="critic_right")[-1]
    assert row.startswith("| optimal | 0-0 | 4.99 | 100.0% |")


def test_critic_probe_refuses_action_values(script):
    class ActionValueCritic(StateValueCritic):
        def forward_goals(self, obs, goals, time_steps):
            return th.zeros(len(goals), 1, 1, 8)  # HAHC_B's expected-SARSA critic: one output per action

    model = FixedPolicy(first_missing_bit)
    model.policy = ActionValueCritic(optimal_value)
    with pytest.raises(ValueError, match="state-value critic"):
        script.GreedyByDistanceProbe(ENV_ID, probe_every=10, critic=True).init_callback(model)


@pytest.mark.parametrize("constant, right_at_d1", [(0.0, True), (100.0, False)])
def test_constant_critic_ranks_only_where_the_reward_decides(script, constant, right_at_d1):
    probe = probe_of(script, first_missing_bit, lambda state, goal, time_step: constant)
    ranked, distances = probe.critic_right[0], probe.pair_distances
    last_action = probe.pair_states.sum(axis=1) == 7  # the 8th action: every next state ends the episode (V = 0)
    # one flip away a right action earns 8 - j (j flips so far) and ends the episode, a wrong one earns 0
    np.testing.assert_array_equal(ranked[distances == 1], right_at_d1 | last_action[distances == 1])
    # elsewhere every advantage is 0, so no right action is strictly best, except at d = 8, where every action is right
    assert not ranked[(distances > 1) & (distances < 8)].any() and ranked[distances == 8].all()


def test_critic_probe_needs_a_critic(script):
    probe = script.GreedyByDistanceProbe(ENV_ID, probe_every=10, critic=True)
    with pytest.raises(ValueError, match="needs a model with a critic"):
        probe.init_callback(FixedPolicy(first_missing_bit))
