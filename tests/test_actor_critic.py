"""HAC and HAHC: the batched actor terms and critic targets against loops, exact values on tiny MDPs, the SB3 surface."""

import copy
import itertools
import math

import numpy as np
import pytest
import torch as th

from sb3_hindsight import ALGOS, HAC, HAHC
from sb3_hindsight.common import hindsight
from sb3_hindsight.common.actor_critic import (
    CriticBatch,
    ExpectedSarsaCritic,
    HindsightMonteCarloCritic,
    MonteCarloCritic,
    TDCritic,
)
from sb3_hindsight.envs import make_goal_vec_env
from tests import reference
from tests.scripts import load_benchmark_script

th.set_num_threads(1)
BITS = "sb3_hindsight/BitFlipping-v0"
SMALL = {"net_arch": [32, 32]}
#: the thesis's rules: V = 0 after every episode's last state, and a goal set of achieved goals only
THESIS = {"bootstrap_cut_short": False, "include_pursued_goals": False}
SETTINGS = [
    (HAC, {"critic": "mc"}),
    (HAC, {"critic": "td"}),
    (HAHC, {"critic": "mc"}),
    (HAHC, {"critic": "mc", "correct_first_action": True}),
    (HAHC, {"critic": "mc", "weighted_critic_targets": False}),
    (HAHC, {"critic": "expected_sarsa"}),
    (HAHC, {"critic": "expected_sarsa", "policy_kwargs": {"probability_floor": 1e-3}}),
    (HAC, {"critic": "td", "policy_kwargs": {"probability_floor": 1e-3}}),
    (HAC, {"critic": "td", **THESIS}),
    (HAHC, {"critic": "mc", **THESIS}),
    (HAHC, {"critic": "expected_sarsa", **THESIS}),
]
IDS = [
    "hac-mc",
    "hac-td",
    "hahc-mc",
    "hahc-mc-first",
    "hahc-mc-ordinary",
    "hahc-es",
    "hahc-es-floor",
    "hac-td-floor",
    "hac-td-thesis",
    "hahc-mc-thesis",
    "hahc-es-thesis",
]


# --------------------------------------------------------------------------------------------------------------
# batched functions against the loop references (random batches, uneven episode lengths)
# --------------------------------------------------------------------------------------------------------------
def random_batch(seed: int, n_episodes: int = 4, n_goals: int = 3, horizon: int = 5, n_actions: int = 3):
    rng = np.random.default_rng(seed)
    lengths = rng.integers(1, horizon + 1, size=n_episodes)
    lengths[0] = horizon
    mask = np.arange(horizon)[None] < lengths[:, None]
    log_probs = np.log(rng.uniform(0.05, 1.0, size=(n_episodes, n_goals, horizon)))
    original = np.log(rng.uniform(0.05, 1.0, size=(n_episodes, horizon)))
    first_success = rng.integers(0, horizon + 2, size=(n_episodes, n_goals))
    steps = np.arange(horizon)
    alive = mask[:, None] & (steps[None, None] <= first_success[..., None])
    rewards = np.where(steps[None, None] == first_success[..., None], horizon - steps[None, None], 0.0) * alive
    rewards = rewards + rng.normal(size=rewards.shape) * alive  # dense rewards exercise every slot
    values = rng.normal(size=(n_episodes, n_goals, horizon + 1))
    q_values = rng.normal(size=(n_episodes, n_goals, horizon + 1, n_actions))
    probs = rng.dirichlet(np.ones(n_actions), size=(n_episodes, n_goals, horizon + 1))
    return lengths, mask, log_probs, original, rewards, alive, values, q_values, probs


def random_bootstrap(seed: int, lengths: np.ndarray, alive: np.ndarray) -> np.ndarray:
    """Cut-short flags at the last action of about half of the relabelled episodes still alive there."""
    rng = np.random.default_rng(seed + 100)
    last = np.arange(alive.shape[-1])[None, None] == (lengths - 1)[:, None, None]
    return last & alive & (rng.random(alive.shape[:2])[..., None] < 0.5)


def t(array):
    return th.as_tensor(np.asarray(array))


def optional(array):
    return None if array is None else t(array)


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("cut_short", [False, True])
def test_hac_actor_terms_match_reference(seed, cut_short):
    lengths, mask, log_probs, original, rewards, alive, values, _, _ = random_batch(seed)
    bootstrap = random_bootstrap(seed, lengths, alive) if cut_short else None
    assert bootstrap is None or bootstrap.any()
    weights = hindsight.hindsight_weights(t(log_probs), t(original), t(mask))
    advantages = hindsight.td_advantages(t(rewards), t(values), t(alive), optional(bootstrap))
    got = hindsight.hac_advantage_term(weights, advantages, t(alive)).numpy()
    expected = reference.hac_terms(log_probs, original, lengths, rewards, alive, values, bootstrap)
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-12)


def test_cut_short_advantage_bootstraps_the_last_state():
    # An episode that ended at the goal it pursued, relabelled with a goal it did not reach, values [4, 4.5, 5].
    values = th.tensor([[[4.0, 4.5, 5.0]]])
    rewards, alive = th.zeros(1, 1, 2), th.ones(1, 1, 2, dtype=th.bool)
    bootstrap = th.tensor([[[False, True]]])
    assert hindsight.td_advantages(rewards, values, alive).tolist() == [[[0.5, -4.5]]]
    assert hindsight.td_advantages(rewards, values, alive, bootstrap).tolist() == [[[0.5, 0.5]]]


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("cut_short", [False, True])
@pytest.mark.parametrize("gamma", [1.0, 0.9])
def test_td_and_mc_value_targets_match_reference(seed, cut_short, gamma):
    lengths, mask, _, _, rewards, alive, values, _, _ = random_batch(seed)
    bootstrap = random_bootstrap(seed, lengths, alive) if cut_short else None
    got = hindsight.td_targets(t(rewards), t(values[..., 1:]), t(alive), optional(bootstrap), gamma).numpy()
    expected = reference.td_value_targets(lengths, rewards, alive, values, bootstrap, gamma)
    np.testing.assert_allclose(got, expected, rtol=1e-12)
    original_rewards = rewards[:, 0] * mask
    got = (hindsight.returns_to_go(t(original_rewards), gamma) * t(mask)).numpy()
    np.testing.assert_allclose(got, reference.gcpg_terms(lengths, original_rewards, gamma=gamma), rtol=1e-12)


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("correct_first_action", [False, True])
@pytest.mark.parametrize("weighted", [True, False])
@pytest.mark.parametrize("cut_short", [False, True])
def test_hindsight_value_targets_match_reference(seed, correct_first_action, weighted, cut_short):
    lengths, mask, log_probs, original, rewards, alive, values, _, _ = random_batch(seed)
    bootstrap = random_bootstrap(seed, lengths, alive) if cut_short else None
    targets_of = t(rewards)
    if cut_short:
        targets_of = hindsight.bootstrapped_rewards(targets_of, t(values[..., 1:]), t(bootstrap))
    got = hindsight.hindsight_value_targets(t(log_probs), t(original), t(mask), targets_of, correct_first_action, weighted)
    expected = reference.hindsight_value_targets(
        log_probs, original, lengths, rewards, correct_first_action, weighted, values, bootstrap
    )
    np.testing.assert_allclose(got.numpy(), expected, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("cut_short", [False, True])
def test_expected_sarsa_targets_match_reference(seed, cut_short):
    lengths, _, _, _, rewards, alive, _, q_values, probs = random_batch(seed)
    bootstrap = random_bootstrap(seed, lengths, alive) if cut_short else None
    next_q, next_probs = t(q_values[:, :, 1:]), t(probs[:, :, 1:])
    got = hindsight.expected_sarsa_targets(t(rewards), next_q, next_probs, t(alive), optional(bootstrap)).numpy()
    expected = reference.expected_sarsa_targets(lengths, rewards, alive, q_values, probs, bootstrap)
    np.testing.assert_allclose(got, expected, rtol=1e-12)
    np.testing.assert_allclose(hindsight.expected_values(t(q_values), t(probs)).numpy(), (q_values * probs).sum(-1))


def test_critic_regression_loss_matches_reference():
    _, _, _, _, rewards, alive, values, _, _ = random_batch(0)
    predictions = t(values[..., :-1]).requires_grad_()
    loss = hindsight.critic_regression_loss(predictions, t(rewards), t(alive))
    assert float(loss.detach()) == pytest.approx(reference.masked_mse(values[..., :-1], rewards, alive), rel=1e-12)
    loss.backward()
    assert float(predictions.grad[~t(alive)].abs().max()) == 0.0
    assert float(hindsight.critic_regression_loss(predictions.detach(), t(rewards), th.zeros_like(t(alive)))) == 0.0


def test_on_policy_hindsight_value_targets_are_returns():
    lengths, mask, _, original, rewards, _, _, _, _ = random_batch(1)
    on_policy = np.repeat(original[:, None], rewards.shape[1], axis=1)
    for correct_first_action, weighted in itertools.product((False, True), (False, True)):
        got = hindsight.hindsight_value_targets(t(on_policy), t(original), t(mask), t(rewards), correct_first_action, weighted)
        np.testing.assert_allclose(got.numpy(), hindsight.returns_to_go(t(rewards)).numpy() * mask[:, None], rtol=1e-12)


@pytest.mark.parametrize("scale", [1000.0, -1000.0])
def test_hindsight_value_targets_finite_for_extreme_ratios(scale):
    log_probs = th.zeros(3, 2, 4)
    log_probs[0] = scale
    mask = th.ones(3, 4, dtype=th.bool)
    targets = hindsight.hindsight_value_targets(log_probs, th.zeros(3, 4), mask, th.ones(3, 2, 4), True)
    assert th.isfinite(targets).all()
    # All the weight goes to (or away from) the first episode: it carries 3x (or 0x) its own rewards.
    expected_first = 3.0 * 4 if scale > 0 else 0.0
    assert float(targets[0, :, 0].mean()) == pytest.approx(expected_first, rel=1e-5, abs=1e-5)
    # Ordinary targets: no NaN from an overflowing ratio times a zero reward, finite wherever the rewards are 0.
    rewards = th.ones(3, 2, 4)
    rewards[0] = 0.0
    mask[2, 2:] = False
    targets = hindsight.hindsight_value_targets(log_probs, th.zeros(3, 4), mask, rewards * mask.unsqueeze(1), True, False)
    assert not th.isnan(targets).any() and th.isfinite(targets[0]).all()
    assert float(targets[1, 0, 0]) == pytest.approx(4.0) and float(targets[2, 0, 0]) == pytest.approx(2.0)


def test_taken_action_values_picks_each_taken_action():
    rng = np.random.default_rng(0)
    values, actions = rng.normal(size=(4, 3, 5, 2)), rng.integers(2, size=(4, 5))
    expected = np.take_along_axis(values, actions[:, None, :, None].repeat(3, 1), -1)[..., 0]
    np.testing.assert_array_equal(hindsight.taken_action_values(t(values), t(actions)).numpy(), expected)


# --------------------------------------------------------------------------------------------------------------
# the critic kinds: targets, predictions and loss against the loop references
# --------------------------------------------------------------------------------------------------------------
CRITICS = [
    MonteCarloCritic(),
    TDCritic(),
    HindsightMonteCarloCritic(),
    HindsightMonteCarloCritic(correct_first_action=True),
    HindsightMonteCarloCritic(weighted=False),
    ExpectedSarsaCritic(),
]
CRITIC_IDS = ["mc", "td", "hindsight-mc", "hindsight-mc-first", "hindsight-mc-ordinary", "expected-sarsa"]


def reference_critic(critic, lengths, log_probs, original, rewards, alive, values, q_values, probs, actions, bootstrap):
    """The loop references' predictions and targets of ``critic``."""
    if isinstance(critic, ExpectedSarsaCritic):
        predictions = np.take_along_axis(q_values[:, :, :-1], actions[:, None, :, None].repeat(rewards.shape[1], 1), -1)
        return predictions[..., 0], reference.expected_sarsa_targets(lengths, rewards, alive, q_values, probs, bootstrap)
    if isinstance(critic, MonteCarloCritic):
        targets = np.stack([reference.gcpg_terms(lengths, rewards[:, g]) for g in range(rewards.shape[1])], axis=1)
    elif isinstance(critic, TDCritic):
        targets = reference.td_value_targets(lengths, rewards, alive, values, bootstrap)
    else:
        targets = reference.hindsight_value_targets(
            log_probs, original, lengths, rewards, critic.correct_first_action, critic.weighted, values, bootstrap
        )
    return values[..., :-1], targets * alive


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("critic", CRITICS, ids=CRITIC_IDS)
def test_critic_kinds_match_references(seed, critic):
    lengths, mask, log_probs, original, rewards, alive, values, q_values, probs = random_batch(seed)
    if not critic.fits_hindsight_goals:  # the original goals: every real action is alive, no episode is cut short
        alive = np.repeat(mask[:, None], alive.shape[1], axis=1)
    actions = np.random.default_rng(seed).integers(q_values.shape[-1], size=mask.shape)
    critic_out = t(q_values if critic.output == "q" else values[..., None]).requires_grad_()
    for bootstrap in [None, random_bootstrap(seed, lengths, alive)] if critic.fits_hindsight_goals else [None]:
        assert bootstrap is None or bootstrap.any()
        batch = CriticBatch(
            rewards=t(rewards),
            alive=t(alive),
            bootstrap=optional(bootstrap),
            log_probs=t(log_probs),
            original_log_probs=t(original),
            probs=t(probs),
            actions=t(actions),
            action_mask=t(mask),
        )
        loss, predictions, targets = critic.loss(critic_out, batch)
        expected_predictions, expected_targets = reference_critic(
            critic, lengths, log_probs, original, rewards, alive, values, q_values, probs, actions, bootstrap
        )
        np.testing.assert_allclose(targets.numpy(), expected_targets, rtol=1e-9, atol=1e-12)
        np.testing.assert_array_equal(predictions.detach().numpy(), expected_predictions)
        expected_loss = reference.masked_mse(expected_predictions, expected_targets, alive)
        assert float(loss.detach()) == pytest.approx(expected_loss, rel=1e-9)
        assert not targets.requires_grad  # the regression never moves its own targets
    expected_values = (probs * q_values).sum(-1) if critic.output == "q" else values
    np.testing.assert_allclose(critic.state_values(critic_out.detach(), t(probs)).numpy(), expected_values, rtol=1e-12)


def test_critic_classes_by_name():
    assert HAC.critic_classes == {"mc": MonteCarloCritic, "td": TDCritic}
    assert HAHC.critic_classes == {"mc": HindsightMonteCarloCritic, "expected_sarsa": ExpectedSarsaCritic}
    model = make(HAHC, {"critic": "mc", "correct_first_action": True, "weighted_critic_targets": False})
    critic = model.critic_estimator
    assert isinstance(critic, HindsightMonteCarloCritic) and critic.correct_first_action and not critic.weighted
    assert critic.unbounded is not None and HindsightMonteCarloCritic().unbounded is None


# --------------------------------------------------------------------------------------------------------------
# exact values on a tiny tree MDP (deterministic transitions, stochastic goal-conditional policies)
# --------------------------------------------------------------------------------------------------------------
N_ACTIONS, HORIZON, N_GOALS = 2, 3, 3
BEHAVIOUR_CHOICES = [(0.25, 0.75), (0.75, 0.25), (0.5, 0.5)]


class TreeMDP:
    """
    States are action histories; each non-root state achieves one of ``N_GOALS`` goals; reaching goal ``g`` after
    ``a_t`` gives ``HORIZON - t`` and ends the relabelled episode; trap states end the episode for every goal.
    """

    def __init__(self, seed: int, traps: bool) -> None:
        rng = np.random.default_rng(seed)
        self.nodes = [n for length in range(HORIZON + 1) for n in itertools.product(range(N_ACTIONS), repeat=length)]
        self.achieved = {n: int(rng.integers(N_GOALS)) for n in self.nodes if n}
        depth_two = [n for n in self.nodes if len(n) == 2]
        n_traps = int(rng.integers(1, len(depth_two))) if traps else 0  # some but not all: uneven lengths
        self.traps = {depth_two[k] for k in rng.choice(len(depth_two), size=n_traps, replace=False)}
        inner = [n for n in self.nodes if len(n) < HORIZON]
        self.pi = {(n, g): rng.dirichlet(np.ones(N_ACTIONS)) for n in inner for g in range(N_GOALS)}
        self.behaviour = {n: np.array(BEHAVIOUR_CHOICES[rng.integers(3)]) for n in inner}

    def terminal(self, node) -> bool:
        return len(node) == HORIZON or node in self.traps

    def reward(self, node, goal) -> float:
        return float(HORIZON - (len(node) - 1)) if self.achieved[node] == goal else 0.0

    def q(self, node, action, goal) -> float:
        """Exact ``Q^pi(node, action, goal)`` by enumeration."""
        child = (*node, action)
        value = self.reward(child, goal)
        if self.terminal(child) or self.achieved[child] == goal:
            return value
        return value + sum(self.pi[child, goal][b] * self.q(child, b, goal) for b in range(N_ACTIONS))

    def v(self, node, goal, policy=None) -> float:
        probs = self.pi[node, goal] if policy is None else policy
        return sum(probs[a] * self.q(node, a, goal) for a in range(N_ACTIONS))

    def episodes(self):
        """Every complete history (a trap or the horizon ends it)."""
        return [n for n in self.nodes if self.terminal(n) and not any(self.terminal(n[:k]) for k in range(1, len(n)))]

    def batch(self, histories):
        """Batched tensors of the histories (behaviour = the behaviour policy, goals = every goal)."""
        n_episodes = len(histories)
        log_probs = np.zeros((n_episodes, N_GOALS, HORIZON))
        original = np.zeros((n_episodes, HORIZON))
        rewards = np.zeros((n_episodes, N_GOALS, HORIZON))
        alive = np.zeros((n_episodes, N_GOALS, HORIZON), dtype=bool)
        mask = np.zeros((n_episodes, HORIZON), dtype=bool)
        for i, history in enumerate(histories):
            for step, action in enumerate(history):
                node, child = history[:step], history[: step + 1]
                mask[i, step] = True
                original[i, step] = np.log(self.behaviour[node][action])
                for g in range(N_GOALS):
                    log_probs[i, g, step] = np.log(self.pi[node, g][action])
                    alive[i, g, step] = not any(self.achieved[history[: k + 1]] == g for k in range(step))
                    rewards[i, g, step] = self.reward(child, g) * alive[i, g, step]
        return log_probs, original, rewards, alive, mask


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("correct_first_action", [False, True])
def test_mc_hindsight_targets_equal_exact_values_on_the_exact_population(seed, correct_first_action):
    """
    A batch that holds every history in proportion to its behaviour probability (multiplicities out of 4^3) is
    the exact population: the batch's normalisers are exactly 1 and the targets of the episodes through a state
    average to the exact value of every goal. With ``correct_first_action`` that is ``V^pi(s, g)``; with the
    thesis's products (from ``a_{t+1}``) it is ``sum_a beta(a|s) Q^pi(s, a, g)``.
    """
    mdp = TreeMDP(seed, traps=False)
    histories = []
    for history in mdp.episodes():
        count = np.prod([4 * mdp.behaviour[history[:k]][a] for k, a in enumerate(history)])
        histories += [history] * int(round(count))
    assert len(histories) == 4**HORIZON
    log_probs, original, rewards, alive, mask = mdp.batch(histories)
    targets = hindsight.hindsight_value_targets(t(log_probs), t(original), t(mask), t(rewards), correct_first_action).numpy()
    checked = 0
    for node in mdp.nodes:
        if len(node) == HORIZON:
            continue
        through = [i for i, h in enumerate(histories) if h[: len(node)] == node]
        for g in range(N_GOALS):
            if not alive[through[0], g, len(node)]:
                continue  # the relabelled episode ended before this state
            expected = mdp.v(node, g, policy=None if correct_first_action else mdp.behaviour[node])
            assert targets[through, g, len(node)].mean() == pytest.approx(expected, rel=1e-9, abs=1e-9)
            checked += 1
    assert checked > 10


@pytest.mark.parametrize("seed", range(3))
def test_ordinary_mc_hindsight_targets_are_unbiased_in_batches_of_two(seed):
    """
    Exact expectation over every batch of two episodes drawn from the behaviour policy: the ordinary
    (unweighted) targets of the first episode average to ``V^pi(s, g)`` at every state it visits; the weighted
    targets of eq. 3.10 do not (their normaliser depends on the other episode).
    """
    mdp = TreeMDP(seed, traps=True)
    histories = mdp.episodes()
    probability = {h: np.prod([mdp.behaviour[h[:k]][a] for k, a in enumerate(h)]) for h in histories}
    pairs = list(itertools.product(histories, repeat=2))
    targets = {}
    for weighted in (False, True):
        per_pair = []
        for pair in pairs:
            log_probs, original, rewards, _, mask = mdp.batch(list(pair))
            per_pair.append(
                hindsight.hindsight_value_targets(t(log_probs), t(original), t(mask), t(rewards), True, weighted)[0].numpy()
            )
        targets[weighted] = per_pair
    largest_weighted_error, checked = 0.0, 0
    for node in mdp.nodes:
        if mdp.terminal(node) or not node or any(mdp.terminal(node[:k]) for k in range(1, len(node))):
            continue
        through = [k for k, (first, _) in enumerate(pairs) if first[: len(node)] == node]
        weights = np.array([probability[pairs[k][0]] * probability[pairs[k][1]] for k in through])
        for g in range(N_GOALS):
            if any(mdp.achieved[node[:k]] == g for k in range(1, len(node) + 1)):
                continue  # the relabelled episode ended at or before this state
            exact = mdp.v(node, g)
            ordinary = np.average([targets[False][k][g, len(node)] for k in through], weights=weights)
            weighted = np.average([targets[True][k][g, len(node)] for k in through], weights=weights)
            assert ordinary == pytest.approx(exact, rel=1e-9, abs=1e-9)
            largest_weighted_error = max(largest_weighted_error, abs(weighted - exact))
            checked += 1
    assert checked > 0
    assert largest_weighted_error > 1e-3


@pytest.mark.parametrize("seed", range(3))
def test_expected_sarsa_fixed_point_is_exact_q(seed):
    """Iterating the batched Expected SARSA target on a tabular Q converges to Q^pi of every goal (traps included)."""
    mdp = TreeMDP(seed, traps=True)
    histories = mdp.episodes()
    log_probs, original, rewards, alive, mask = mdp.batch(histories)
    assert len(set(mask.sum(1))) > 1  # uneven episode lengths
    rng = np.random.default_rng(seed)
    table = {(n, g): rng.normal(size=N_ACTIONS) for n in mdp.nodes for g in range(N_GOALS)}
    n_episodes = len(histories)
    for _ in range(HORIZON + 1):
        q_values = np.zeros((n_episodes, N_GOALS, HORIZON + 1, N_ACTIONS))
        probs = np.full((n_episodes, N_GOALS, HORIZON + 1, N_ACTIONS), 1.0 / N_ACTIONS)
        for i, history in enumerate(histories):
            for step in range(len(history) + 1):
                for g in range(N_GOALS):
                    q_values[i, g, step] = table[history[:step], g]
                    if (history[:step], g) in mdp.pi:
                        probs[i, g, step] = mdp.pi[history[:step], g]
        targets = hindsight.expected_sarsa_targets(t(rewards), t(q_values[:, :, 1:]), t(probs[:, :, 1:]), t(alive)).numpy()
        for i, history in enumerate(histories):
            for step, action in enumerate(history):
                for g in range(N_GOALS):
                    if alive[i, g, step]:
                        table[history[:step], g][action] = targets[i, g, step]
    checked = 0
    for i, history in enumerate(histories):
        for step, action in enumerate(history):
            for g in range(N_GOALS):
                if alive[i, g, step]:
                    node = history[:step]
                    assert table[node, g][action] == pytest.approx(mdp.q(node, action, g), rel=1e-12, abs=1e-12)
                    checked += 1
    assert checked > 10


# --------------------------------------------------------------------------------------------------------------
# the algorithms' wiring: one update's losses against the references, from the networks before the update
# --------------------------------------------------------------------------------------------------------------
def parameters(model) -> np.ndarray:
    return th.cat([p.detach().flatten() for p in model.policy.parameters()]).numpy().copy()


def make(algo, kwargs, seed=0, **extra):
    env = make_goal_vec_env(BITS, n_envs=2, seed=seed, env_kwargs={"n_bits": 3})
    kwargs = dict(kwargs)
    policy_kwargs = {"net_arch": [16], "weight_init": "default", **kwargs.pop("policy_kwargs", {})}
    return algo("MultiInputPolicy", env, batch_size=4, seed=seed, device="cpu", policy_kwargs=policy_kwargs, **kwargs, **extra)


def find_batch(model, wanted, what):
    _, callback = model._setup_learn(10**6)
    for _ in range(50):
        model.collect_rollouts(model.env, callback, model.rollout_buffer, 1)
        data = model.prepare_batch()
        if wanted(data):
            return data
    raise AssertionError(f"no {what} batch")


def uneven_batch(model):
    def uneven(data):
        lengths = data.action_mask.sum(1)
        return int(lengths.min()) < int(lengths.max()) and data.goals.shape[0] > 1

    return find_batch(model, uneven, "uneven")


def expected_losses(model, policy, data):
    """The policy and critic losses of one update, and the actor's sums over rewarded / unrewarded actions."""
    n_episodes, n_goals = data.actions.shape[0], data.goals.shape[0]
    goals = th.cat([data.goals.unsqueeze(0).expand(n_episodes, -1, -1), data.desired_goals.unsqueeze(1)], dim=1)
    with th.no_grad():
        log_probs = policy.goal_log_probs(data.states, goals, data.actions).double().numpy()
        out = policy.critic_values(data.observations, goals).double().numpy()
        probs = policy.goal_action_probs(data.observations, goals).double().numpy()
    lengths = data.action_mask.sum(1).numpy()
    mask, actions = data.action_mask.numpy(), data.actions.numpy()
    goal_rewards, goal_alive = data.goal_rewards.double().numpy(), data.goal_alive.numpy()
    goal_bootstrap = data.goal_bootstrap.numpy() if model.bootstrap_cut_short else None
    values = (probs * out).sum(-1) if model.critic == "expected_sarsa" else out[..., 0]
    terms = reference.hac_terms(
        log_probs[:, :n_goals], log_probs[:, n_goals], lengths, goal_rewards, goal_alive, values, goal_bootstrap
    )
    policy_loss = reference.surrogate_loss(log_probs[:, :n_goals], terms, goal_alive)
    rewards = np.concatenate([goal_rewards, data.rewards.double().numpy()[:, None]], axis=1)
    alive = np.concatenate([goal_alive, mask[:, None]], axis=1)
    bootstrap = None if goal_bootstrap is None else np.concatenate([goal_bootstrap, np.zeros_like(mask[:, None])], axis=1)
    if isinstance(model, HAC):
        predictions, rewards, alive = values[:, n_goals:, :-1], rewards[:, n_goals:], alive[:, n_goals:]
        if model.critic == "mc":
            targets = reference.gcpg_terms(lengths, rewards[:, 0])[:, None]
        else:
            targets = reference.td_value_targets(lengths, rewards, alive, values[:, n_goals:])
    elif model.critic == "mc":
        predictions = values[..., :-1]
        targets = reference.hindsight_value_targets(
            log_probs,
            log_probs[:, n_goals],
            lengths,
            rewards,
            model.correct_first_action,
            model.weighted_critic_targets,
            values,
            bootstrap,
        )
    else:
        predictions = np.take_along_axis(out[:, :, :-1], actions[:, None, :, None].repeat(n_goals + 1, 1), -1)[..., 0]
        targets = reference.expected_sarsa_targets(lengths, rewards, alive, out, probs, bootstrap)
    rewarded = goal_rewards != 0
    signal = float((terms * rewarded).sum()), float((terms * ~rewarded).sum())
    return policy_loss, reference.masked_mse(predictions, targets, alive), signal


@pytest.mark.parametrize("algo,kwargs", SETTINGS, ids=IDS)
def test_update_losses_match_references(algo, kwargs):
    model = make(algo, kwargs)
    losses = {}
    step = model._step

    def spy(loss, optimizer, name):
        losses[name] = loss.detach().item()
        return step(loss, optimizer, name)

    model._step = spy  # type: ignore[method-assign]
    cut_short = 0
    for _ in range(3):  # a few updates, so that the networks differ from their initialisation
        data = uneven_batch(model)
        cut_short += int(data.goal_bootstrap.sum())
        before = copy.deepcopy(model.policy)
        stats = model._update(data)
        policy_loss, critic_loss, (rewarded_term, unrewarded_term) = expected_losses(model, before, data)
        assert losses["policy loss"] == pytest.approx(policy_loss, rel=1e-4, abs=1e-6)
        assert losses["critic loss"] == pytest.approx(critic_loss, rel=1e-4, abs=1e-6)
        assert stats["rewarded_term"] == pytest.approx(rewarded_term, rel=1e-4, abs=1e-6)
        assert stats["unrewarded_term"] == pytest.approx(unrewarded_term, rel=1e-4, abs=1e-6)
    for key in ("policy_loss", "critic_loss", "explained_variance", "advantage", "effective_sample_size"):
        assert key in stats
    assert cut_short > 0  # the batches exercise the bootstrapped slots


def unreached_pursued_goals(data):
    """(episode, goal column) of the pursued goals that no episode of the batch reached."""
    column = {tuple(goal): j for j, goal in enumerate(data.goals.tolist())}
    pursued = [(i, column.get(tuple(goal))) for i, goal in enumerate(data.desired_goals.tolist())]
    return [(i, j) for i, j in pursued if j is not None and not data.goal_rewards[:, j].any()]


def test_unreached_pursued_goal_has_a_term_only_with_a_critic():
    model = make(HAC, {"critic": "mc"})
    data = find_batch(model, unreached_pursued_goals, "unsuccessful")
    goals = {tuple(goal) for goal in data.goals.tolist()}
    assert {tuple(goal) for goal in data.desired_goals.tolist()} <= goals
    unreached = unreached_pursued_goals(data)
    i, j = unreached[0]
    values = th.randn(data.actions.shape[0], data.goals.shape[0], data.actions.shape[1] + 1)
    weights = th.ones_like(data.goal_rewards)
    # With a critic, the advantage of an unreached goal is not 0: its term carries signal and must be in the set.
    advantages = hindsight.td_advantages(data.goal_rewards, values, data.goal_alive, data.goal_bootstrap)
    assert hindsight.hac_advantage_term(weights, advantages, data.goal_alive)[i, j].abs().sum() > 0
    # HPG's term for it is exactly 0 (no reward under that goal anywhere in the batch): HPG needs no such goal.
    assert hindsight.hpg_return_term(weights, data.goal_rewards, data.goal_alive)[:, j].abs().sum() == 0
    thesis = make(HAC, {"critic": "mc", **THESIS})
    thesis_data = uneven_batch(thesis)
    achieved = {tuple(goal) for goal in thesis_data.observations["achieved_goal"][:, 1:][thesis_data.action_mask].tolist()}
    assert {tuple(goal) for goal in thesis_data.goals.tolist()} == achieved


def test_critic_steps_take_several_critic_steps():
    model = make(HAHC, {"critic": "expected_sarsa", "critic_steps": 3})
    names = []
    step = model._step
    model._step = lambda loss, optimizer, name: names.append(name) or step(loss, optimizer, name)  # type: ignore
    model._update(uneven_batch(model))
    assert names == ["critic loss"] * 3 + ["policy loss"]


# --------------------------------------------------------------------------------------------------------------
# the SB3 surface
# --------------------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("algo,kwargs", SETTINGS, ids=IDS)
def test_learn_predict_and_tensorboard(algo, kwargs, tmp_path):
    model = make(algo, kwargs, tensorboard_log=str(tmp_path))
    assert model.policy.critic_kind == ("q" if kwargs["critic"] == "expected_sarsa" else "value")
    before = parameters(model)
    model.learn(120)
    assert model._n_updates > 0 and not np.allclose(before, parameters(model))
    obs = make_goal_vec_env(BITS, n_envs=5, seed=1, env_kwargs={"n_bits": 3}).reset()
    actions, _ = model.predict(obs, deterministic=True)
    assert actions.shape == (5,) and all(model.action_space.contains(int(a)) for a in actions)
    assert any(path.name.startswith("events") for path in tmp_path.rglob("*"))


@pytest.mark.parametrize("algo,kwargs", [SETTINGS[1], SETTINGS[3], SETTINGS[4]], ids=["hac-td", "hahc-mc-first", "hahc-es"])
def test_save_load_round_trip_with_critic_optimizer(algo, kwargs, tmp_path):
    model = make(algo, kwargs, critic_learning_rate=3e-3).learn(120)
    model.save(tmp_path / "model.zip")
    loaded = algo.load(tmp_path / "model.zip", device="cpu")
    np.testing.assert_array_equal(parameters(model), parameters(loaded))
    assert loaded.critic == model.critic and loaded.critic_steps == model.critic_steps
    assert loaded.policy.critic_kind == model.policy.critic_kind
    assert getattr(loaded, "correct_first_action", None) == getattr(model, "correct_first_action", None)
    assert type(loaded.critic_estimator) is type(model.critic_estimator)
    assert vars(loaded.critic_estimator) == vars(model.critic_estimator)
    saved, restored = model.policy.critic_optimizer.state_dict(), loaded.policy.critic_optimizer.state_dict()
    assert restored["param_groups"][0]["lr"] == 3e-3 and restored["state"]
    for key, state in saved["state"].items():
        for name, value in state.items():
            np.testing.assert_array_equal(th.as_tensor(value).numpy(), th.as_tensor(restored["state"][key][name]).numpy())
    obs = make_goal_vec_env(BITS, n_envs=8, seed=3, env_kwargs={"n_bits": 3}).reset()
    np.testing.assert_array_equal(model.predict(obs, deterministic=True)[0], loaded.predict(obs, deterministic=True)[0])


@pytest.mark.parametrize("algo,kwargs", [SETTINGS[0], SETTINGS[2], SETTINGS[4]], ids=["hac-mc", "hahc-mc", "hahc-es"])
def test_same_seed_same_learning(algo, kwargs):
    runs = [make(algo, kwargs, seed=7).learn(100) for _ in range(2)]
    np.testing.assert_array_equal(parameters(runs[0]), parameters(runs[1]))
    other = make(algo, kwargs, seed=8).learn(100)
    assert not np.allclose(parameters(runs[0]), parameters(other))


def test_registry_and_bad_arguments():
    assert ALGOS["hac"] is HAC and ALGOS["hahc"] is HAHC
    with pytest.raises(ValueError, match="Unknown critic"):
        HAC("MultiInputPolicy", BITS, critic="expected_sarsa", device="cpu")
    with pytest.raises(ValueError, match="Unknown critic"):
        HAHC("MultiInputPolicy", BITS, critic="td", device="cpu")
    with pytest.raises(ValueError, match="critic_steps"):
        HAHC("MultiInputPolicy", BITS, critic_steps=0, device="cpu")


# --------------------------------------------------------------------------------------------------------------
# benchmarks/studies/hahc_critic/eq310_as_printed.py: the experiment's estimator against a loop
# --------------------------------------------------------------------------------------------------------------
def _printed_eq310_reference(log_probs, original, lengths, rewards, alive):
    """target[g, u] = sum_i sum_{j>=u} r rho / sum_i sum_{j>=u} rho over the alive steps, shared by the episodes."""
    n_episodes, n_goals, horizon = log_probs.shape
    targets = np.zeros((n_episodes, n_goals, horizon))
    for g in range(n_goals):
        for u in range(horizon):
            numerator = denominator = 0.0
            for i in range(n_episodes):
                if u >= lengths[i] or not alive[i, g, u]:
                    continue
                for j in range(u, lengths[i]):
                    if alive[i, g, j]:
                        rho = math.exp(sum(log_probs[i, g, m] - original[i, m] for m in range(u + 1, j + 1)))
                        numerator += rewards[i, g, j] * rho
                        denominator += rho
            for i in range(n_episodes):
                if u < lengths[i] and alive[i, g, u]:
                    targets[i, g, u] = numerator / denominator
    return targets


@pytest.mark.parametrize("seed", range(3))
def test_printed_eq310_targets_match_reference(seed):
    module = load_benchmark_script("studies/hahc_critic/eq310_as_printed.py")
    lengths, mask, log_probs, original, rewards, alive, _, _, _ = random_batch(seed)
    rewards = np.abs(rewards) * alive
    got = module.printed_eq310_targets(t(log_probs), t(original), t(mask), t(rewards), t(alive)).numpy()
    expected = _printed_eq310_reference(log_probs, original, lengths, rewards, alive)
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-12)
    # on-policy: the batch's return from u over its number of remaining steps
    on_policy = np.repeat(original[:, None], log_probs.shape[1], axis=1)
    got = module.printed_eq310_targets(t(on_policy), t(original), t(mask), t(rewards), t(alive)).numpy()
    returns = (hindsight.returns_to_go(t(rewards)).numpy() * alive).sum(0)
    remaining = (np.flip(np.flip(alive, -1).cumsum(-1), -1) * alive).sum(0)
    expected = np.where(alive, np.divide(returns, remaining, out=np.zeros_like(returns), where=remaining > 0), 0.0)
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-12)
