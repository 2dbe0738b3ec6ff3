"""HPPO: its tensor functions against loops, its limits (HPG, HAC, PPO), clipping, the stored batch, the SB3 surface."""

import numpy as np
import pytest
import torch as th
from stable_baselines3.common.envs import BitFlippingEnv as SB3BitFlippingEnv

from sb3_hindsight import ALGOS, HPG, HPPO
from sb3_hindsight.common import hindsight
from sb3_hindsight.envs import make_goal_vec_env
from tests import reference
from tests.test_actor_critic import optional, random_batch, random_bootstrap, t

th.set_num_threads(1)
BITS8 = "sb3_hindsight/BitFlipping8-v0"
SMALL = {"net_arch": [32, 32]}
#: HPPO reduced to one plain gradient step per batch
ONE_STEP = {"n_epochs": 1, "n_minibatches": 1, "normalize_advantage": False, "max_grad_norm": None, "ent_coef": 0.0}


def parameters(model) -> np.ndarray:
    return th.cat([p.detach().flatten() for p in model.policy.parameters()]).numpy().copy()


# --------------------------------------------------------------------------------------------------------------
# tensor functions against the loop references
# --------------------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("cut_short", [False, True])
@pytest.mark.parametrize("gamma,gae_lambda", [(1.0, 1.0), (0.9, 0.95), (0.8, 0.0)])
def test_hindsight_gae_and_vtrace_match_reference(seed, cut_short, gamma, gae_lambda):
    lengths, mask, log_probs, original, rewards, alive, values, _, _ = random_batch(seed)
    bootstrap = random_bootstrap(seed, lengths, alive) if cut_short else None
    weights = hindsight.hindsight_weights(t(log_probs), t(original), t(mask))
    deltas = hindsight.td_advantages(t(rewards), t(values), t(alive), optional(bootstrap), gamma)
    got = hindsight.hindsight_gae(weights, deltas, t(alive), gamma, gae_lambda).numpy()
    expected = reference.hindsight_gae_terms(
        log_probs, original, lengths, rewards, alive, values, bootstrap, gamma, gae_lambda
    )
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-12)
    step_log_ratios = t(log_probs - original[:, None])
    got = hindsight.vtrace_targets(t(values), deltas, step_log_ratios, t(alive), gamma, gae_lambda).numpy()
    expected = reference.vtrace_targets(log_probs, original, lengths, rewards, alive, values, bootstrap, gamma, gae_lambda)
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("seed", range(3))
def test_hindsight_gae_limits_are_hac_and_hpg(seed):
    lengths, mask, log_probs, original, rewards, alive, values, _, _ = random_batch(seed)
    weights = hindsight.hindsight_weights(t(log_probs), t(original), t(mask))
    deltas = hindsight.td_advantages(t(rewards), t(values), t(alive))
    hac = hindsight.hac_advantage_term(weights, deltas, t(alive))
    th.testing.assert_close(hindsight.hindsight_gae(weights, deltas, t(alive), 1.0, 0.0), hac)
    no_values = hindsight.td_advantages(t(rewards), th.zeros_like(t(values)), t(alive), gamma=0.9)
    hpg = hindsight.hpg_return_term(weights, t(rewards), t(alive), gamma=0.9)
    th.testing.assert_close(hindsight.hindsight_gae(weights, no_values, t(alive), 0.9, 1.0), hpg)


@pytest.mark.parametrize("seed", range(3))
def test_on_policy_vtrace_is_ppo_lambda_return(seed):
    """Every ratio 1: the targets are GAE's advantages plus V, the lambda-return that PPO regresses on."""
    lengths, mask, _, _, rewards, alive, values, _, _ = random_batch(seed)
    deltas = hindsight.td_advantages(t(rewards), t(values), t(alive), gamma=0.9)
    ones = t(alive).to(deltas.dtype)
    gae = hindsight.hindsight_gae(ones, deltas, t(alive), 0.9, 0.95)
    targets = hindsight.vtrace_targets(t(values), deltas, th.zeros_like(deltas), t(alive), 0.9, 0.95)
    th.testing.assert_close(targets, (gae + t(values)[..., :-1]) * t(alive))


def test_vtrace_targets_stay_finite_at_huge_log_ratios():
    lengths, mask, log_probs, original, rewards, alive, values, _, _ = random_batch(0)
    deltas = hindsight.td_advantages(t(rewards), t(values), t(alive))
    for log_ratio in (1000.0, -1000.0):
        targets = hindsight.vtrace_targets(t(values), deltas, th.full_like(deltas, log_ratio), t(alive))
        assert th.isfinite(targets).all()


def test_clipping_stops_the_gradient_past_the_trust_region():
    """A row whose ratio is past 1 + eps with a positive advantage (or below 1 - eps with a negative one) gives no
    gradient; inside the region, or moving back toward it, the gradient is r * A."""
    old = th.zeros(4, dtype=th.float64)
    log_probs = th.tensor([0.5, -0.5, 0.5, -0.5], dtype=th.float64, requires_grad=True)  # r = 1.65, 0.61, 1.65, 0.61
    advantages = th.tensor([1.0, -1.0, -1.0, 1.0], dtype=th.float64)
    mask = th.ones(4, dtype=th.bool)
    hindsight.clipped_surrogate_loss(log_probs, old, advantages, mask, 0.2, 1.0).backward()
    ratio = log_probs.detach().exp()
    expected = th.stack([th.tensor(0.0), th.tensor(0.0), ratio[2], -ratio[3]]).to(th.float64)
    th.testing.assert_close(log_probs.grad, expected)


def test_surrogate_stays_finite_where_an_old_probability_underflowed():
    old = th.tensor([-150.0, -150.0, 0.0])
    log_probs = th.tensor([-1.0, -1.0, -150.0], requires_grad=True)
    advantages = th.tensor([-1.0, 1.0, -1.0])
    loss = hindsight.clipped_surrogate_loss(log_probs, old, advantages, th.ones(3, dtype=th.bool), 0.2, 1.0)
    loss.backward()
    assert th.isfinite(loss) and th.isfinite(log_probs.grad).all()


def test_surrogate_gradient_at_the_old_policy_is_the_policy_gradient():
    log_probs = th.randn(3, 2, 5, dtype=th.float64, requires_grad=True)
    advantages = th.randn(3, 2, 5, dtype=th.float64)
    mask = th.rand(3, 2, 5) < 0.7
    hindsight.clipped_surrogate_loss(log_probs, log_probs.detach(), advantages, mask, 0.2, 1 / 3).backward()
    surrogate_grad = log_probs.grad.clone()
    log_probs.grad = None
    hindsight.policy_gradient_loss(log_probs, advantages, mask).backward()
    th.testing.assert_close(surrogate_grad, log_probs.grad)


# --------------------------------------------------------------------------------------------------------------
# the algorithm on real batches
# --------------------------------------------------------------------------------------------------------------
def batch_of(model, n_steps=400):
    """Collect one batch with ``model`` and relabel it, without training."""
    _, callback = model._setup_learn(n_steps)
    callback.on_training_start(locals(), globals())
    model.collect_rollouts(model.env, callback, model.rollout_buffer, n_steps)
    return model.prepare_batch()


def gradients(model) -> np.ndarray:
    return th.cat([p.grad.flatten() for p in model.policy.actor.parameters()]).numpy().copy()


@pytest.mark.parametrize("pursued_goal_weight,gamma", [(0.0, 1.0), (1.0, 0.9)])
def test_one_epoch_at_the_old_policy_is_hpg(pursued_goal_weight, gamma):
    """One epoch of one minibatch at theta_old, without baseline, normalisation or clipping: HPG's gradient."""
    common = dict(seed=4, device="cpu", policy_kwargs=SMALL, batch_size=6, learning_rate=0.0, gamma=gamma)
    common["pursued_goal_weight"] = pursued_goal_weight
    env = make_goal_vec_env("sb3_hindsight/BitFlipping-v0", seed=4, env_kwargs={"n_bits": 3})
    hpg = HPG("MultiInputPolicy", env, **common)
    hppo = HPPO("MultiInputPolicy", env, baseline=False, **ONE_STEP, **common)
    hppo.policy.actor.load_state_dict(hpg.policy.actor.state_dict())
    data = batch_of(hpg)
    # hindsight goals and episodes that reach their own goals: both terms of the gradient are there
    assert data.goals.shape[0] > 1 and bool(data.goal_rewards.any()) and bool(data.rewards.any())
    hpg._update(data)
    hppo._update(data)
    np.testing.assert_allclose(gradients(hppo), gradients(hpg), rtol=1e-5, atol=1e-8)
    assert np.abs(gradients(hpg)).max() > 0


def test_one_epoch_with_lambda_zero_takes_hac_advantages():
    """With a value and lambda 0 the advantages are HAC's ``w * delta`` under every hindsight goal."""
    model = HPPO("MultiInputPolicy", BITS8, seed=1, device="cpu", policy_kwargs=SMALL, gae_lambda=0.0, gamma=0.9, **ONE_STEP)
    data = batch_of(model)
    rollout = model.rollout_tensors(data)
    n_goals = data.goals.shape[0]
    values = model.policy.critic_values(data.observations, rollout["goals"][:, :n_goals])[..., 0].detach()
    deltas = hindsight.td_advantages(data.goal_rewards, values, data.goal_alive, data.goal_bootstrap, 0.9)
    expected = hindsight.hac_advantage_term(rollout["weights"][:, :n_goals], deltas, data.goal_alive)
    th.testing.assert_close(rollout["advantages"][:, :n_goals], expected)


def test_stored_log_probs_equal_the_minibatch_forward():
    """The stored ``log pi_old`` of every (episode, goal) row equals what a minibatch recomputes before any step."""
    model = HPPO("MultiInputPolicy", BITS8, seed=2, device="cpu", policy_kwargs=SMALL, batch_size=5)
    data = batch_of(model)
    rollout = model.rollout_tensors(data)
    n_episodes, n_columns = rollout["alive"].shape[:2]
    rows = th.randperm(n_episodes * n_columns)
    episodes, columns = rows // n_columns, rows % n_columns
    with th.no_grad():
        log_probs, entropy = model.row_log_probs(data, rollout["goals"], episodes, columns)
    mask = rollout["alive"][episodes, columns]
    th.testing.assert_close(log_probs[mask], rollout["old_log_probs"][episodes, columns][mask], rtol=1e-5, atol=1e-6)
    assert bool((entropy[mask] > 0).all()) and bool((entropy[mask] <= np.log(8) + 1e-5).all())


def test_learns_sb3_bit_flipping_8():
    env = SB3BitFlippingEnv(n_bits=8, continuous=False, max_steps=8)
    model = HPPO("MultiInputPolicy", env, seed=5, device="cpu").learn(6000)
    test_env = SB3BitFlippingEnv(n_bits=8, continuous=False, max_steps=8)
    successes = 0
    for episode in range(50):
        obs, _ = test_env.reset(seed=1000 + episode)
        for _ in range(8):
            obs, _, terminated, truncated, _ = test_env.step(model.predict(obs, deterministic=True)[0])
            if terminated or truncated:
                successes += terminated
                break
    assert successes >= 40


def test_target_kl_stops_the_epochs():
    model = HPPO("MultiInputPolicy", BITS8, seed=0, device="cpu", policy_kwargs=SMALL, n_epochs=50, target_kl=1e-4)
    model.learn(400)
    data = batch_of(model)
    stats = model._update(data)
    assert stats["n_epochs"] < 50
    model.target_kl = None
    assert model._update(data)["n_epochs"] == 50


def test_logs_trust_region_statistics(tmp_path):
    model = HPPO("MultiInputPolicy", BITS8, seed=0, device="cpu", policy_kwargs=SMALL, tensorboard_log=str(tmp_path))
    stats = model._update(batch_of(model))
    assert {"policy_loss", "value_loss", "entropy", "approx_kl", "clip_fraction", "n_epochs"} <= set(stats)
    assert {"effective_sample_size", "explained_variance"} <= set(stats)
    assert stats["n_epochs"] == model.n_epochs and 0 <= stats["clip_fraction"] <= 1


@pytest.mark.parametrize(
    "kwargs",
    [
        {},
        {"baseline": False},
        {"goal_selection": "rare", "n_batch_goals": 3},
        {"value_replay": 2},
        {"exploration_epsilon": 0.3},
    ],
)
def test_resumed_training_repeats_uninterrupted_run(kwargs, tmp_path):
    def make():
        return HPPO("MultiInputPolicy", BITS8, seed=3, device="cpu", policy_kwargs=SMALL, batch_size=4, **kwargs)

    uninterrupted = make().learn(150)
    uninterrupted.learn(150, reset_num_timesteps=False)
    first = make().learn(150)
    first.save(tmp_path / "mid.zip")
    resumed = HPPO.load(tmp_path / "mid.zip", env=make_goal_vec_env(BITS8, seed=3), device="cpu")
    assert resumed.n_epochs == first.n_epochs and resumed.clip_range == first.clip_range
    resumed.learn(150, reset_num_timesteps=False)
    assert resumed.num_timesteps == uninterrupted.num_timesteps
    np.testing.assert_array_equal(parameters(resumed), parameters(uninterrupted))


@pytest.mark.parametrize(
    "kwargs,message",
    [
        ({"n_epochs": 0}, "n_epochs"),
        ({"n_minibatches": 1.5}, "n_minibatches"),
        ({"clip_range": 0.0}, "clip_range"),
        ({"target_kl": -1.0}, "target_kl"),
        ({"gae_lambda": 1.5}, "gae_lambda"),
        ({"gamma": 0.0}, "gamma"),
        ({"max_grad_norm": 0.0}, "max_grad_norm"),
        ({"ent_coef": float("nan")}, "ent_coef"),
        ({"pursued_goal_weight": -1.0}, "pursued_goal_weight"),
        ({"n_batch_goals": 0}, "n_batch_goals"),
        ({"goal_selection": "rarest"}, "goal_selection"),
        ({"value_replay": -1}, "value_replay"),
        ({"value_replay": 2, "baseline": False}, "baseline=True"),
        ({"exploration_epsilon": 1.0}, "exploration_epsilon"),
        ({"exploration_epsilon": -0.1}, "exploration_epsilon"),
    ],
)
def test_bad_settings_are_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        HPPO("MultiInputPolicy", BITS8, **kwargs)


def test_value_replay_targets_of_an_unchanged_policy_are_the_batch_own():
    """A stored batch replayed by the policy and value that collected it gets the targets it had as the current batch."""
    model = HPPO(
        "MultiInputPolicy", BITS8, seed=6, device="cpu", policy_kwargs=SMALL, learning_rate=0.0, critic_learning_rate=0.0
    )
    model.value_replay = 1
    data = batch_of(model)
    rollout = model.rollout_tensors(data)
    model._update(data)
    ((stored, behaviour),) = model._value_replay
    assert stored is data
    n_goals = data.goals.shape[0]
    th.testing.assert_close(behaviour, rollout["old_log_probs"][:, n_goals])
    with th.no_grad():
        log_probs = model.policy.goal_log_probs(data.states, rollout["goals"], data.actions, data.action_mask)
        values = model.policy.critic_values(data.observations, rollout["goals"])[..., 0]
        _, targets = model._deltas_and_targets(data, values, log_probs, behaviour)
    th.testing.assert_close(targets, rollout["targets"])
    assert "replay_value_loss" in model._update(batch_of(model))


def test_registered_as_an_algorithm():
    assert ALGOS["hppo"] is HPPO


# --------------------------------------------------------------------------------------------------------------
# epsilon-exploration: a behaviour policy other than the policy, corrected by the weights
# --------------------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("epsilon", [0.0, 0.1, 0.9])
def test_epsilon_mixture_log_probs_match_the_mixture(epsilon):
    log_probs = th.log_softmax(th.randn(5, 7, generator=th.Generator().manual_seed(0), dtype=th.float64), -1)
    got = hindsight.epsilon_mixture_log_probs(log_probs, epsilon, 7)
    expected = [[np.log((1 - epsilon) * np.exp(float(lp)) + epsilon / 7) for lp in row] for row in log_probs]
    np.testing.assert_allclose(got.numpy(), expected, rtol=1e-12)
    if epsilon == 0.0:
        assert th.equal(got, log_probs)


def test_exploring_behaviour_samples_the_mixture():
    model = HPPO("MultiInputPolicy", BITS8, seed=0, device="cpu", policy_kwargs=SMALL, exploration_epsilon=0.4)
    with th.no_grad():
        model.policy.actor.head[-1].bias.copy_(th.tensor([4.0, 0, 0, 0, 0, 0, 0, -4.0]))
    obs = model.env.reset()
    many = {key: np.repeat(value[:1], 40000, axis=0) for key, value in obs.items()}
    counts = np.bincount(model._behaviour_sampler()(many), minlength=8) / 40000
    with th.no_grad():
        probs = th.softmax(model.policy.logits({k: th.as_tensor(v[:1]) for k, v in obs.items()}), -1)[0].numpy()
    np.testing.assert_allclose(counts, 0.6 * probs + 0.4 / 8, atol=0.01)


def test_exploring_weights_are_ratios_against_the_behaviour():
    """Each (episode, goal, step) weight from the equations: per-decision ratios of pi_old(g) over mu, the hindsight
    goals' normalised over the episodes, the pursued goals' not (times the pursued share)."""
    epsilon = 0.3
    model = HPPO("MultiInputPolicy", BITS8, seed=5, device="cpu", policy_kwargs=SMALL, exploration_epsilon=epsilon)
    data = batch_of(model)
    rollout = model.rollout_tensors(data)
    n_goals, (n_episodes, n_columns, n_steps) = data.goals.shape[0], rollout["alive"].shape
    old, mask = rollout["old_log_probs"].double().numpy(), data.action_mask.numpy()
    mu = np.log((1 - epsilon) * np.exp(old[:, n_goals]) + epsilon / 8)
    expected = np.zeros((n_episodes, n_columns, n_steps))
    for g in range(n_columns):
        for t_ in range(n_steps):
            rho = [
                np.exp(sum(old[i, g, k] - mu[i, k] for k in range(t_ + 1))) if mask[i, t_] else 0.0 for i in range(n_episodes)
            ]
            for i in range(n_episodes):
                if g < n_goals:
                    expected[i, g, t_] = rho[i] / sum(rho) if sum(rho) > 0 else 0.0
                else:
                    expected[i, g, t_] = model.pursued_goal_weight * max(n_goals, 1) * rho[i]
    np.testing.assert_allclose(rollout["weights"].numpy(), expected, rtol=1e-4, atol=1e-7)
    th.testing.assert_close(
        rollout["behaviour"], hindsight.epsilon_mixture_log_probs(rollout["old_log_probs"][:, n_goals], epsilon, 8)
    )
    assert float(rollout["weights"][:, n_goals:].max()) > 1.0  # the pursued goals are off-policy now
