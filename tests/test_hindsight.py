"""The batched estimator functions against the loop references, and their numerical safety."""

import numpy as np
import pytest
import torch as th

from sb3_hindsight.common import hindsight
from tests import reference

th.set_num_threads(1)


def random_batch(seed: int, n_episodes: int = 3, n_goals: int = 4, horizon: int = 5):
    rng = np.random.default_rng(seed)
    lengths = rng.integers(1, horizon + 1, size=n_episodes)
    lengths[0] = horizon  # at least one full-length episode
    mask = np.arange(horizon)[None] < lengths[:, None]
    log_probs = np.log(rng.uniform(0.05, 1.0, size=(n_episodes, n_goals, horizon)))
    original = np.log(rng.uniform(0.05, 1.0, size=(n_episodes, horizon)))
    # Goals reached mid-episode: the relabelled episode is cut after the first success.
    first_success = rng.integers(0, horizon + 2, size=(n_episodes, n_goals))
    alive = np.zeros((n_episodes, n_goals, horizon), dtype=bool)
    rewards = np.zeros((n_episodes, n_goals, horizon))
    for i in range(n_episodes):
        for g in range(n_goals):
            for t in range(lengths[i]):
                alive[i, g, t] = t <= first_success[i, g]
                if t == first_success[i, g]:
                    rewards[i, g, t] = horizon - t
    baseline = rng.normal(size=(n_episodes, n_goals, horizon))
    return lengths, mask, log_probs, original, rewards, alive, baseline


def batched_terms(
    log_probs, original, mask, rewards, alive, weighted, per_decision, importance_weights, baseline=None, gamma=1.0
):
    lp = th.tensor(log_probs)
    weights = hindsight.hindsight_weights(
        lp,
        th.tensor(original),
        th.tensor(mask),
        weighted=weighted,
        per_decision=per_decision,
        importance_weights=importance_weights,
    )
    b = None if baseline is None else th.tensor(baseline)
    return hindsight.hpg_return_term(weights, th.tensor(rewards), th.tensor(alive), b, gamma)


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("weighted", [True, False])
@pytest.mark.parametrize("per_decision", [True, False])
@pytest.mark.parametrize("with_baseline", [False, True])
@pytest.mark.parametrize("gamma", [1.0, 0.9])
def test_hpg_terms_match_reference(seed, weighted, per_decision, with_baseline, gamma):
    lengths, mask, log_probs, original, rewards, alive, baseline = random_batch(seed)
    b = baseline if with_baseline else None
    expected = reference.hpg_terms(log_probs, original, lengths, rewards, alive, weighted, per_decision, True, b, gamma)
    got = batched_terms(log_probs, original, mask, rewards, alive, weighted, per_decision, True, b, gamma)
    np.testing.assert_allclose(got.numpy(), expected, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("seed", range(3))
def test_ablation_without_importance_weights(seed):
    lengths, mask, log_probs, original, rewards, alive, _ = random_batch(seed)
    expected = reference.hpg_terms(log_probs, original, lengths, rewards, alive, True, True, False)
    got = batched_terms(log_probs, original, mask, rewards, alive, True, True, False)
    np.testing.assert_allclose(got.numpy(), expected, rtol=1e-12)
    # Without weights the term is the plain relabelled return-to-go.
    assert np.allclose(got.numpy()[:, :, 0] * alive[:, :, 0], (rewards * alive).sum(-1) * alive[:, :, 0])


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("with_baseline", [False, True])
@pytest.mark.parametrize("gamma", [1.0, 0.9])
def test_gcpg_terms_match_reference(seed, with_baseline, gamma):
    lengths, mask, _, _, rewards, _, baseline = random_batch(seed)
    original_rewards, b = rewards[:, 0] * mask, (baseline[:, 0] if with_baseline else None)
    expected = reference.gcpg_terms(lengths, original_rewards, b, gamma)
    b_tensor = None if b is None else th.tensor(b)
    got = hindsight.gcpg_return_term(th.tensor(original_rewards), th.tensor(mask), b_tensor, gamma)
    np.testing.assert_allclose(got.numpy(), expected, rtol=1e-12)


@pytest.mark.parametrize("seed", range(3))
def test_loss_gradient_is_minus_terms_over_n(seed):
    lengths, mask, log_probs, original, rewards, alive, _ = random_batch(seed)
    lp = th.tensor(log_probs, requires_grad=True)
    weights = hindsight.hindsight_weights(lp, th.tensor(original), th.tensor(mask))
    terms = hindsight.hpg_return_term(weights, th.tensor(rewards), th.tensor(alive))
    loss = hindsight.policy_gradient_loss(lp, terms, th.tensor(alive))
    loss.backward()
    expected_terms = reference.hpg_terms(log_probs, original, lengths, rewards, alive, True, True, True)
    assert loss.detach().item() == pytest.approx(reference.surrogate_loss(log_probs, expected_terms, alive), rel=1e-9)
    # Weights carry no gradient: d loss / d log pi = -term / N.
    np.testing.assert_allclose(lp.grad.numpy(), -expected_terms * alive / len(lengths), rtol=1e-9, atol=1e-15)


def test_weights_are_normalised_per_goal_and_step():
    lengths, mask, log_probs, original, _, _, _ = random_batch(0, n_episodes=4, horizon=6)
    w = hindsight.hindsight_weights(th.tensor(log_probs), th.tensor(original), th.tensor(mask)).numpy()
    sums = w.sum(0)
    has_episode = mask.any(0)
    np.testing.assert_allclose(sums[:, has_episode], 1.0)
    assert np.all(w[~np.broadcast_to(mask[:, None], w.shape)] == 0)


@pytest.mark.parametrize("scale", [1000.0, -1000.0])
def test_extreme_log_ratios_stay_finite_and_normalised(scale):
    n_episodes, n_goals, horizon = 3, 2, 4
    log_probs = th.zeros(n_episodes, n_goals, horizon)
    log_probs[0] = scale  # an episode whose ratio is exp(+-1000) per step
    original = th.zeros(n_episodes, horizon)
    mask = th.ones(n_episodes, horizon, dtype=th.bool)
    w = hindsight.hindsight_weights(log_probs, original, mask)
    assert th.isfinite(w).all()
    np.testing.assert_allclose(w.sum(0).numpy(), 1.0, rtol=1e-6)
    expected_first = 1.0 if scale > 0 else 0.0
    np.testing.assert_allclose(w[0].numpy(), expected_first, atol=1e-6)


@pytest.mark.parametrize("per_decision", [True, False])
def test_overflowing_ordinary_weights_give_no_nan(per_decision):
    n_episodes, n_goals, horizon = 3, 2, 4
    log_probs = th.zeros(n_episodes, n_goals, horizon)
    log_probs[0] = 1000.0  # the ratio overflows float32 from the first action on
    mask = th.ones(n_episodes, horizon, dtype=th.bool)
    mask[0, 2:] = False  # padding after the overflowing episode
    w = hindsight.hindsight_weights(log_probs, th.zeros(n_episodes, horizon), mask, weighted=False, per_decision=per_decision)
    assert not th.isnan(w).any() and (w[0, :, 2:] == 0).all()
    assert hindsight.overflowed(w) and not hindsight.overflowed(w[1:])
    alive = mask.unsqueeze(1).expand(-1, n_goals, -1).clone()
    alive[0, :, 1] = False  # the relabelled episodes of episode 0 end after its first action
    rewards = th.zeros(n_episodes, n_goals, horizon)
    rewards[1:, :, 0] = 1.0  # rewards elsewhere: episode 0's overflowed weights meet only zero rewards
    terms = hindsight.hpg_return_term(w, rewards, alive)
    assert th.isfinite(terms).all()
    np.testing.assert_array_equal(terms[0].numpy(), 0.0)


def test_batch_without_reached_goals_gives_zero_finite_gradient():
    n_episodes, n_goals, horizon = 2, 3, 4
    lp = th.randn(n_episodes, n_goals, horizon, requires_grad=True)
    original = th.randn(n_episodes, horizon)
    mask = th.ones(n_episodes, horizon, dtype=th.bool)
    alive = th.ones(n_episodes, n_goals, horizon, dtype=th.bool)
    weights = hindsight.hindsight_weights(lp, original, mask)
    loss = hindsight.policy_gradient_loss(lp, hindsight.hpg_return_term(weights, th.zeros_like(lp), alive), alive)
    loss.backward()
    assert loss.detach().item() == 0.0
    assert th.isfinite(lp.grad).all() and float(lp.grad.abs().max()) == 0.0


def test_empty_goal_set_is_safe():
    lp = th.zeros(2, 0, 3, requires_grad=True)
    mask = th.ones(2, 3, dtype=th.bool)
    weights = hindsight.hindsight_weights(lp, th.zeros(2, 3), mask)
    terms = hindsight.hpg_return_term(weights, th.zeros(2, 0, 3), th.zeros(2, 0, 3, dtype=th.bool))
    loss = hindsight.policy_gradient_loss(lp, terms, th.zeros(2, 0, 3, dtype=th.bool))
    assert loss.detach().item() == 0.0
    assert float(hindsight.effective_sample_size(weights, mask)) == 0.0


def test_td_targets_zero_after_last_state():
    rewards = th.tensor([[0.0, 0.0, 3.0, 0.0]])
    next_values = th.tensor([[1.0, 2.0, 5.0, 7.0]])
    alive = th.tensor([[True, True, True, False]])
    np.testing.assert_allclose(hindsight.td_targets(rewards, next_values, alive).numpy(), [[1.0, 2.0, 3.0, 0.0]])


def test_effective_sample_size_bounds():
    mask = th.ones(4, 3, dtype=th.bool)
    uniform = hindsight.hindsight_weights(th.zeros(4, 2, 3), th.zeros(4, 3), mask)
    assert float(hindsight.effective_sample_size(uniform, mask)) == pytest.approx(4.0)
    peaked = th.zeros(4, 2, 3)
    peaked[0] = 50.0
    w = hindsight.hindsight_weights(peaked, th.zeros(4, 3), mask)
    assert float(hindsight.effective_sample_size(w, mask)) == pytest.approx(1.0, abs=1e-6)
