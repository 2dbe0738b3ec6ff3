"""Box actions: Gaussian log-probabilities under every goal against loops, finite weights, the numpy mirror, observation
normalisation, every estimator on a tiny continuous GoalEnv of the tests' own, and the errors for bad inputs."""

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from gymnasium import spaces
from stable_baselines3.common.envs import BitFlippingEnv as SB3BitFlippingEnv
from stable_baselines3.common.utils import obs_as_tensor
from stable_baselines3.common.vec_env import DummyVecEnv

from sb3_hindsight import GCPG, HAC, HAHC, HPG, HPPO
from sb3_hindsight.common import hindsight
from sb3_hindsight.common.normalization import ObservationNormalizer
from sb3_hindsight.common.policies import NumpyMlpActor
from tests.scripts import load_benchmark_script

th.set_num_threads(1)
SMALL = {"net_arch": [32, 32]}


class PointGoalEnv(gym.Env):
    """
    A point in the unit square moves by ``step_size * action`` (actions in [-1, 1]^2); it succeeds within ``radius`` of
    its goal, and start and goal are uniform. Rewards -1 / 0, as gymnasium-robotics'.
    """

    def __init__(self, horizon: int = 10, step_size: float = 0.25, radius: float = 0.2, scale: float = 1.0) -> None:
        box = spaces.Box(-scale, scale, (2,), np.float32)
        self.observation_space = spaces.Dict(observation=box, achieved_goal=box, desired_goal=box)
        self.action_space = spaces.Box(-1.0, 1.0, (2,), np.float32)
        self.horizon, self.step_size, self.radius, self.scale = horizon, step_size * scale, radius * scale, scale

    def _obs(self) -> dict[str, np.ndarray]:
        return {"observation": self.position.copy(), "achieved_goal": self.position.copy(), "desired_goal": self.goal.copy()}

    def reset(self, seed=None, options=None):
        super().reset(seed=seed)
        self.position = self.np_random.uniform(-self.scale, self.scale, 2).astype(np.float32)
        self.goal = self.np_random.uniform(-self.scale, self.scale, 2).astype(np.float32)
        self.time = 0
        return self._obs(), {}

    def compute_reward(self, achieved_goal, desired_goal, info):
        return -(np.linalg.norm(np.asarray(achieved_goal) - desired_goal, axis=-1) > self.radius).astype(np.float32)

    def step(self, action):
        assert self.action_space.contains(np.asarray(action, dtype=np.float32)), "the env is stepped with clipped actions"
        self.position = np.clip(self.position + self.step_size * action, -self.scale, self.scale).astype(np.float32)
        self.time += 1
        reward = float(self.compute_reward(self.position, self.goal, {}))
        return self._obs(), reward, reward == 0.0, self.time >= self.horizon, {"is_success": reward == 0.0}


def point_env(n_envs: int = 1, seed: int = 0, **kwargs) -> DummyVecEnv:
    env = DummyVecEnv([lambda: PointGoalEnv(**kwargs)] * n_envs)
    env.seed(seed)
    return env


def greedy_success(model, n_episodes: int = 100, seed: int = 1000, **kwargs) -> float:
    env = point_env(seed=seed, **kwargs)
    obs, successes = env.reset(), []
    while len(successes) < n_episodes:
        actions, _ = model.predict(obs, deterministic=True)
        obs, rewards, dones, _ = env.step(actions)
        if dones[0]:
            successes.append(rewards[0] == 0.0)
    return float(np.mean(successes))


def random_episodes(n_episodes=3, n_steps=4, n_goals=5, seed=0):
    rng = np.random.default_rng(seed)
    obs = {
        key: th.as_tensor(rng.uniform(-1, 1, (n_episodes, n_steps, 2)).astype(np.float32))
        for key in ("observation", "achieved_goal", "desired_goal")
    }
    goals = th.as_tensor(rng.uniform(-1, 1, (n_episodes, n_goals, 2)).astype(np.float32))
    actions = th.as_tensor(rng.normal(0, 1.5, (n_episodes, n_steps, 2)).astype(np.float32))
    return obs, goals, actions


GAUSSIANS = {
    "state_independent": {},
    "state_dependent": {"state_dependent_std": True},
    "squashed": {"squash_output": True},
}


def gaussian_policy(kind: str, **kwargs):
    model = HPG("MultiInputPolicy", point_env(), seed=0, device="cpu", policy_kwargs={**SMALL, **GAUSSIANS[kind], **kwargs})
    with th.no_grad():  # away from the initial zeros, so that every goal gives another Gaussian
        for parameter in model.policy.parameters():
            parameter.add_(0.3 * th.randn_like(parameter))
    return model.policy


# --------------------------------------------------------------------------------------------------------------
# Gaussian log-probabilities and the weights they give, against loops
# --------------------------------------------------------------------------------------------------------------
def reference_log_prob(policy, obs, goal, action) -> float:
    """``log pi(a | s, g)`` of one state, goal and action, straight from the density (and tanh's Jacobian)."""
    single = {key: value[None] for key, value in obs.items()}
    single["desired_goal"] = goal[None]
    outputs = policy.logits(single)[0].double()
    n = policy.n_actions
    if policy.state_dependent_std:
        mean, log_std = outputs[:n], outputs[n:].clamp(-20, 2)
    else:
        mean, log_std = outputs, policy.log_std.double()
    if policy.squash_output:
        squashed = action.double()
        gaussian = th.atanh(squashed.clamp(-1 + 1e-6, 1 - 1e-6))
    else:
        gaussian = action.double()
    total = 0.0
    for k in range(n):
        std = float(th.exp(log_std[k].detach()))
        z = (float(gaussian[k]) - float(mean[k])) / std
        total += -0.5 * z * z - np.log(std) - 0.5 * np.log(2 * np.pi)
        if policy.squash_output:
            total -= np.log(1 - float(squashed[k]) ** 2 + 1e-6)
    return total


@pytest.mark.parametrize("kind", list(GAUSSIANS))
def test_gaussian_log_probs_of_every_goal_match_the_density(kind):
    policy = gaussian_policy(kind)
    obs, goals, actions = random_episodes()
    if kind == "squashed":
        actions = th.tanh(actions)
    with th.no_grad():
        batched = policy.goal_log_probs(obs, goals, actions)
    for i in range(goals.shape[0]):
        for g in range(goals.shape[1]):
            for t in range(actions.shape[1]):
                state = {key: value[i, t] for key, value in obs.items()}
                expected = reference_log_prob(policy, state, goals[i, g], actions[i, t])
                assert batched[i, g, t].item() == pytest.approx(expected, rel=1e-4, abs=1e-4)


def test_gaussian_entropy_is_the_closed_form():
    policy = gaussian_policy("state_independent")
    obs, goals, actions = random_episodes()
    with th.no_grad():
        _, entropy = policy.evaluate_goal_actions(obs, goals, actions)
    expected = float((policy.log_std + 0.5 * np.log(2 * np.pi * np.e)).sum())
    np.testing.assert_allclose(entropy.numpy(), expected, rtol=1e-5)


def test_hindsight_weights_of_gaussian_log_probs_match_the_loop():
    policy = gaussian_policy("state_independent")
    obs, goals, actions = random_episodes(n_episodes=4, n_steps=5, n_goals=3)
    with th.no_grad():
        log_probs = policy.goal_log_probs(obs, goals, actions)
        original = policy.goal_log_probs(obs, obs["desired_goal"][:, :1], actions)[:, 0]
    mask = th.ones(4, 5, dtype=th.bool)
    weights = hindsight.hindsight_weights(log_probs, original, mask)
    for g in range(3):
        for t in range(5):
            ratios = [np.exp(sum(float(log_probs[i, g, k] - original[i, k]) for k in range(t + 1))) for i in range(4)]
            for i in range(4):
                assert weights[i, g, t].item() == pytest.approx(ratios[i] / sum(ratios), rel=1e-4, abs=1e-7)


def test_weights_targets_and_losses_stay_finite_at_log_ratios_of_a_thousand():
    """Gaussian densities under other goals easily differ by e^1000: nothing may overflow."""
    n_episodes, n_goals, horizon = 4, 3, 6
    generator = th.Generator().manual_seed(0)
    log_probs = (th.randn(n_episodes, n_goals, horizon, generator=generator) * 1000).requires_grad_()
    original = th.randn(n_episodes, horizon, generator=generator) * 1000
    mask = th.ones(n_episodes, horizon, dtype=th.bool)
    mask[0, 4:] = False
    alive = mask.unsqueeze(1).expand(n_episodes, n_goals, horizon)
    rewards = (th.rand(n_episodes, n_goals, horizon, generator=generator) < 0.3).float() * alive
    weights = hindsight.hindsight_weights(log_probs, original, mask)
    values = th.randn(n_episodes, n_goals, horizon + 1, generator=generator)
    deltas = hindsight.td_advantages(rewards, values, alive)
    log_rho = hindsight.log_ratio_cumsum(log_probs, original, mask)
    outputs = {
        "weights": weights,
        "whole-trajectory weights": hindsight.hindsight_weights(log_probs, original, mask, per_decision=False),
        "return term": hindsight.hpg_return_term(weights, rewards, alive, values[..., :-1], 0.9),
        "gae": hindsight.hindsight_gae(weights, deltas, alive, 0.9, 0.95),
        "vtrace": hindsight.vtrace_targets(values, deltas, log_probs - original.unsqueeze(1), alive, 0.9, 0.95),
        "value targets": hindsight.hindsight_value_targets(log_probs, original, mask, rewards),
        "per-goal ess": hindsight.goal_effective_sample_sizes(weights, mask),
        "ess": hindsight.effective_sample_size(weights, mask),
    }
    for name, value in outputs.items():
        assert bool(th.isfinite(value).all()), name
    assert bool(((weights.sum(0) - 1).abs() < 1e-5).all())
    assert hindsight.max_abs_log_ratio(log_rho, mask).item() > 1000
    for loss in (
        hindsight.policy_gradient_loss(log_probs, outputs["return term"], alive),
        hindsight.clipped_surrogate_loss(log_probs, log_probs.detach() - 1000, outputs["gae"], alive, 0.2, 0.1),
    ):
        log_probs.grad = None
        loss.backward()
        assert bool(th.isfinite(loss)) and bool(th.isfinite(log_probs.grad).all())


def test_per_goal_effective_sample_sizes():
    weights = th.zeros(4, 2, 3)
    weights[:, 0] = 0.25  # goal 0: every episode alike, ESS 4
    weights[1, 1] = 1.0  # goal 1: one episode carries it, ESS 1
    mask = th.ones(4, 3, dtype=th.bool)
    th.testing.assert_close(hindsight.goal_effective_sample_sizes(weights, mask), th.tensor([4.0, 1.0]))
    log_rho = th.zeros(4, 2, 3)
    log_rho[2, 1, 1], log_rho[3, 0, 2] = -7.0, 50.0
    mask[3, 2] = False  # a padded slot does not count
    assert hindsight.max_abs_log_ratio(log_rho, mask).item() == 7.0


# --------------------------------------------------------------------------------------------------------------
# acting: the numpy mirror, clipping, squashing
# --------------------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("kind", list(GAUSSIANS))
@pytest.mark.parametrize("normalize", [False, True])
def test_numpy_mirror_samples_what_the_torch_policy_samples(kind, normalize):
    policy = gaussian_policy(kind, normalize_observations=normalize)
    env = point_env(n_envs=6, seed=3)
    obs = env.reset()
    if normalize:
        policy.normalizer.update({key: value * 3 + 1 for key, value in obs.items()})
    sample = policy.action_sampler()
    assert isinstance(getattr(sample, "__self__", None), NumpyMlpActor)
    th.manual_seed(5)
    mirrored = sample(obs)
    th.manual_seed(5)
    with th.no_grad():
        expected = policy(obs_as_tensor(obs, policy.device)).numpy()
    np.testing.assert_allclose(mirrored, expected, rtol=1e-4, atol=1e-5)
    if kind == "squashed":
        assert np.abs(mirrored).max() <= 1.0


def test_env_steps_with_clipped_actions_and_the_buffer_keeps_them_unclipped():
    model = HPG(
        "MultiInputPolicy", point_env(), seed=0, device="cpu", policy_kwargs={**SMALL, "log_std_init": 1.5}, batch_size=8
    )
    model.learn(80)  # PointGoalEnv asserts that every action it gets is inside its space
    _, callback = model._setup_learn(80, reset_num_timesteps=False)  # one more batch, not trained on
    callback.on_training_start(locals(), globals())
    model.collect_rollouts(model.env, callback, model.rollout_buffer, 80)
    actions = model.rollout_buffer.get().actions
    assert actions.dtype == np.float32 and actions.shape[2:] == (2,)
    assert np.abs(actions).max() > 1.0  # std e^1.5: some samples lie outside the space


def test_squashed_actions_are_rescaled_to_the_bounds():
    env = DummyVecEnv([lambda: gym.wrappers.RescaleAction(PointGoalEnv(), min_action=-3.0, max_action=5.0)])
    policy = HPG("MultiInputPolicy", env, seed=0, device="cpu", policy_kwargs={**SMALL, "squash_output": True}).policy
    np.testing.assert_allclose(policy.env_actions(np.array([[-1.0, 1.0], [0.0, 0.5]])), [[-3.0, 5.0], [1.0, 3.0]])
    actions, _ = policy.predict(env.reset(), deterministic=True)
    assert (actions >= -3.0).all() and (actions <= 5.0).all()


# --------------------------------------------------------------------------------------------------------------
# observation normalisation
# --------------------------------------------------------------------------------------------------------------
def test_normalizer_statistics_are_those_of_every_real_state_and_goals_share_them():
    model = HPG("MultiInputPolicy", point_env(scale=50.0), seed=0, device="cpu", policy_kwargs=SMALL, batch_size=4)
    assert model.policy.normalizer is not None  # on by default for Box actions
    batches = []
    original_train_batch = model.prepare_batch

    def recording():
        data = original_train_batch()
        batches.append({**model._real_observations(data), "hindsight_goals": data.goals.numpy()})
        return data

    model.prepare_batch = recording
    model.learn(200)
    states = np.concatenate([batch["observation"] for batch in batches])
    goals = np.concatenate([np.concatenate([batch["achieved_goal"], batch["desired_goal"]]) for batch in batches])
    normalizer = model.policy.normalizer
    np.testing.assert_allclose(normalizer.observation_mean.numpy(), states.mean(0), rtol=1e-3)
    np.testing.assert_allclose(normalizer.observation_var.numpy(), states.var(0), rtol=1e-2)
    np.testing.assert_allclose(normalizer.goal_mean.numpy(), goals.mean(0), rtol=1e-3, atol=1e-3)
    assert set(normalizer.keys.values()) == {"observation", "goal"}
    # the relabelling saw raw goals: the hindsight goals of a batch are achieved goals as the env gave them
    hindsight_goals = np.concatenate([batch["hindsight_goals"] for batch in batches])
    assert np.isin(hindsight_goals[:, 0], states[:, 0]).all() and np.abs(hindsight_goals).max() > 10


def test_normalizer_is_saved_with_the_model_and_frozen_while_evaluating(tmp_path):
    model = HPG("MultiInputPolicy", point_env(scale=50.0), seed=0, device="cpu", policy_kwargs=SMALL, batch_size=4)
    model.learn(200)
    mean = model.policy.normalizer.observation_mean.clone()
    greedy_success(model, n_episodes=5, scale=50.0)
    th.testing.assert_close(model.policy.normalizer.observation_mean, mean)  # evaluating leaves it as it was
    model.save(tmp_path / "model.zip")
    loaded = HPG.load(tmp_path / "model.zip", device="cpu")
    for name, buffer in model.policy.normalizer.named_buffers():
        th.testing.assert_close(getattr(loaded.policy.normalizer, name), buffer)
    obs = point_env(n_envs=3, seed=7, scale=50.0).reset()
    np.testing.assert_allclose(loaded.predict(obs, deterministic=True)[0], model.predict(obs, deterministic=True)[0])
    # and training on after the load keeps the counts going
    loaded.set_env(point_env(scale=50.0))
    count = float(loaded.policy.normalizer.observation_count)
    loaded.learn(100, reset_num_timesteps=False)
    assert float(loaded.policy.normalizer.observation_count) > count


def test_normalizer_leaves_images_and_unnormalised_goals_alone():
    space = spaces.Dict(
        observation=spaces.Box(0, 255, (8, 8, 3), np.uint8),
        achieved_goal=spaces.MultiBinary(3),
        desired_goal=spaces.MultiBinary(3),
        extra=spaces.Box(-1, 1, (2,), np.float32),
    )
    assert ObservationNormalizer(space).keys == {"extra": "extra"}


# --------------------------------------------------------------------------------------------------------------
# every estimator on Box actions
# --------------------------------------------------------------------------------------------------------------
ESTIMATORS = [
    (HPG, {}),
    (HPG, {"baseline": True}),
    (GCPG, {}),
    (GCPG, {"baseline": True}),
    (HAC, {"critic": "mc"}),
    (HAC, {"critic": "td"}),
    (HAHC, {"critic": "mc"}),
    (HPPO, {}),
    (HPPO, {"baseline": False}),
]


@pytest.mark.parametrize("algo,kwargs", ESTIMATORS, ids=lambda v: getattr(v, "__name__", str(v)))
def test_every_estimator_trains_on_box_actions(algo, kwargs):
    model = algo("MultiInputPolicy", point_env(), seed=0, device="cpu", policy_kwargs=SMALL, **kwargs)
    before = [p.detach().clone() for p in model.policy.parameters()]
    model.learn(300)
    after = list(model.policy.parameters())
    assert any(not th.equal(b, a) for b, a in zip(before, after, strict=True))
    assert all(bool(th.isfinite(p).all()) for p in after)
    logged = model.logger.name_to_value
    if algo is not GCPG:
        for key in ("effective_sample_size_min_goal", "effective_sample_size_mean_goal", "max_abs_log_ratio"):
            assert np.isfinite(logged[f"train/{key}"]), key


def test_hpg_learns_a_continuous_goal_env_in_seconds():
    model = HPG("MultiInputPolicy", point_env(), seed=0, device="cpu")
    untrained = greedy_success(model)
    model.learn(12_000)
    assert untrained < 0.2 and greedy_success(model) >= 0.75


def test_one_hppo_epoch_at_the_old_policy_is_hpg_on_box_actions():
    common = dict(seed=4, device="cpu", policy_kwargs=SMALL, batch_size=6, learning_rate=0.0, gamma=0.9)
    hpg = HPG("MultiInputPolicy", point_env(seed=4), **common)
    one_step = {"n_epochs": 1, "n_minibatches": 1, "normalize_advantage": False, "max_grad_norm": None}
    hppo = HPPO("MultiInputPolicy", point_env(seed=4), baseline=False, n_batch_goals=None, **one_step, **common)
    hppo.policy.load_state_dict(hpg.policy.state_dict())
    _, callback = hpg._setup_learn(100)
    callback.on_training_start(locals(), globals())
    hpg.collect_rollouts(hpg.env, callback, hpg.rollout_buffer, 100)
    hppo._setup_learn(100)
    data = hpg.prepare_batch()
    assert data.goals.shape[0] > 1 and bool(data.goal_rewards.any())

    def gradients(model):
        model.policy.optimizer.zero_grad()
        model._update(data)
        return th.cat([p.grad.flatten() for p in model.policy.optimizer.param_groups[0]["params"]]).numpy().copy()

    expected = gradients(hpg)
    np.testing.assert_allclose(gradients(hppo), expected, rtol=1e-4, atol=1e-6 * np.abs(expected).max())


# --------------------------------------------------------------------------------------------------------------
# bad inputs
# --------------------------------------------------------------------------------------------------------------
class WithActionSpace(PointGoalEnv):
    def __init__(self, action_space: spaces.Space) -> None:
        super().__init__()
        self.action_space = action_space


@pytest.mark.parametrize(
    "action_space,message",
    [
        (spaces.Box(-np.inf, np.inf, (2,), np.float32), "bounded Box"),
        (spaces.Box(-1, 1, (2, 2), np.float32), "vectors"),
        (spaces.MultiDiscrete([3, 3]), "MultiDiscrete space has no policy"),
        (spaces.MultiBinary(2), "MultiBinary space has no policy"),
    ],
)
def test_unsupported_action_spaces_are_refused(action_space, message):
    with pytest.raises(ValueError, match=message):
        HPG("MultiInputPolicy", DummyVecEnv([lambda: WithActionSpace(action_space)]), device="cpu")


@pytest.mark.parametrize(
    "algo,kwargs,message",
    [
        (HAHC, {"critic": "expected_sarsa"}, "critic='mc'"),
        (HPPO, {"exploration_epsilon": 0.1}, "exploration_epsilon"),
        (HPG, {"policy_kwargs": {"probability_floor": 1e-12}}, "no floor"),
    ],
)
def test_options_that_need_discrete_actions_are_refused(algo, kwargs, message):
    with pytest.raises(ValueError, match=message):
        algo("MultiInputPolicy", point_env(), device="cpu", **kwargs)


def test_hpg_with_a_baseline_has_no_probability_floor_on_box_actions():
    assert HPG("MultiInputPolicy", point_env(), baseline=True, device="cpu").policy.probability_floor == 0.0


class NanAfter(PointGoalEnv):
    def step(self, action):
        obs, reward, terminated, truncated, info = super().step(action)
        if self.time == 3:
            obs["observation"][0] = np.nan
        return obs, reward, terminated, truncated, info


def test_a_nan_observation_stops_before_the_env_gets_a_nan_action():
    model = HPG(
        "MultiInputPolicy",
        DummyVecEnv([NanAfter]),
        seed=0,
        device="cpu",
        policy_kwargs={**SMALL, "normalize_observations": False},
    )
    before = [p.detach().clone() for p in model.policy.parameters()]
    with pytest.raises(RuntimeError, match="non-finite observation \\(key 'observation'\\).*parameters are unchanged"):
        model.learn(100)
    assert all(th.equal(b, a) for b, a in zip(before, model.policy.parameters(), strict=True))


def test_mismatched_goal_shapes_are_refused():
    class Mismatched(PointGoalEnv):
        def __init__(self):
            super().__init__()
            self.observation_space = spaces.Dict(
                observation=spaces.Box(-1, 1, (2,)),
                achieved_goal=spaces.Box(-1, 1, (2,)),
                desired_goal=spaces.Box(-1, 1, (3,)),
            )

    with pytest.raises(ValueError, match="same shape"):
        HPG("MultiInputPolicy", DummyVecEnv([Mismatched]), device="cpu")


def test_sb3_continuous_bit_flipping_is_accepted():
    env = DummyVecEnv([lambda: SB3BitFlippingEnv(n_bits=4, continuous=True, max_steps=4)])
    model = HPG("MultiInputPolicy", env, seed=0, device="cpu", policy_kwargs=SMALL).learn(100)
    assert model.policy.continuous and model.num_timesteps >= 100


class SinglePairTermination(PointGoalEnv):
    """``compute_terminated`` of one pair only, as gymnasium-robotics' envs define it."""

    def compute_terminated(self, achieved_goal, desired_goal, info):
        return bool(np.linalg.norm(np.asarray(achieved_goal) - desired_goal) <= self.radius)


def test_a_compute_terminated_of_single_pairs_is_called_row_by_row():
    model = HPG("MultiInputPolicy", DummyVecEnv([SinglePairTermination]), seed=0, device="cpu", policy_kwargs=SMALL)
    model.learn(200)
    rng = np.random.default_rng(0)
    achieved, desired = rng.uniform(-1, 1, (50, 2)), rng.uniform(-1, 1, (50, 2))
    desired[:10] = achieved[:10]
    expected = np.linalg.norm(achieved - desired, axis=-1) <= 0.2
    np.testing.assert_array_equal(model._compute_terminated(achieved, desired, {"time_step": np.arange(50)}), expected)


# --------------------------------------------------------------------------------------------------------------
# the benchmark's scripts (benchmarks/studies/continuous/)
# --------------------------------------------------------------------------------------------------------------
CONTINUOUS_BITS = "sb3_hindsight/SB3BitFlippingContinuous-v0"


@pytest.mark.parametrize(
    "algo,hyperparams",
    [("hpg", {}), ("hppo", {}), ("ppo", {"n_steps": 64, "batch_size": 32}), ("sac_her", {"learning_starts": 50})],
)
def test_goal_reach_trains_each_algorithm_and_records_its_settings(algo, hyperparams):
    script = load_benchmark_script("studies/continuous/goal_reach.py")
    result = script.train(algo, CONTINUOUS_BITS, {"n_bits": 4, "max_steps": 4}, hyperparams, 0, [100, 200], 3, False)
    assert set(result["success"]) == {"100", "200"}
    assert all(0.0 <= rate <= 1.0 for rate in result["success"].values())
    if algo in script.PEERS:
        assert all(result["resolved"][key] == value for key, value in hyperparams.items())
    else:  # ours are built from their zoo entry, as the CLI builds them
        assert result["resolved"]["config_key"] == CONTINUOUS_BITS
        assert "normalize_observations=True" in result["resolved"]["hyperparams"]["policy_kwargs"]


def test_goal_reach_evaluates_through_the_peers_vec_normalize():
    pytest.importorskip("gymnasium_robotics")
    script = load_benchmark_script("studies/continuous/goal_reach.py")
    model, _ = script.build("ppo", "FetchReach-v4", {}, 0, {"n_steps": 64}, 64, True)
    normalizer = model.get_vec_normalize_env()
    assert normalizer is not None
    model.learn(64)
    seen = []
    original = model.predict

    def recording(obs, **kwargs):
        seen.append(obs)
        return original(obs, **kwargs)

    model.predict = recording
    script.greedy_success_rate(model, script.evaluation_env("FetchReach-v4", {}, 1, normalizer), normalizer)
    raw, _ = script.make_env("FetchReach-v4", {}).reset(seed=1000)
    np.testing.assert_allclose(seen[0]["observation"][0], normalizer.normalize_obs(raw)["observation"])


def test_the_results_page_is_what_summarize_writes_from_the_committed_runs():
    script = load_benchmark_script("studies/continuous/summarize.py")
    assert script.PAGE.read_text() == script.page(), "run python benchmarks/studies/continuous/summarize.py --write"
