"""The goal-conditional policy: batched goal forward, the numpy acting mirror, sampling."""

import numpy as np
import pytest
import torch as th
from gymnasium import spaces
from stable_baselines3.common.utils import obs_as_tensor

from sb3_hindsight import HPG
from sb3_hindsight.common.cnn import GoalMlpExtractor
from sb3_hindsight.common.policies import GoalConditionedPolicy, NumpyMlpActor, numpy_actor_serves
from sb3_hindsight.envs import make_goal_vec_env

th.set_num_threads(1)
BITS = "sb3_hindsight/BitFlipping-v0"


def make_policy(**kwargs) -> GoalConditionedPolicy:
    env = make_goal_vec_env(BITS, env_kwargs={"n_bits": 5})
    policy_kwargs = {"weight_init": "default", "relative_goal": False, **kwargs}  # the inputs OpaqueExtractor reads
    return HPG("MultiInputPolicy", env, seed=0, device="cpu", policy_kwargs=policy_kwargs).policy


class OpaqueExtractor(GoalMlpExtractor):
    """The same features without the goal-aware methods: the policy must fall back to one row per (state, goal)."""

    state_features = None  # type: ignore[assignment]
    combine = None  # type: ignore[assignment]

    def forward(self, observations):
        return th.cat([observations["observation"].flatten(1), observations["desired_goal"].flatten(1)], dim=1)


def random_episodes(n_episodes=3, n_steps=4, n_goals=5, n_bits=5, seed=0):
    rng = np.random.default_rng(seed)
    obs = {
        key: th.as_tensor(rng.integers(0, 2, (n_episodes, n_steps, n_bits)).astype(np.float32))
        for key in ("observation", "achieved_goal", "desired_goal")
    }
    goals = th.as_tensor(rng.integers(0, 2, (n_episodes, n_goals, n_bits)).astype(np.float32))
    actions = th.as_tensor(rng.integers(0, n_bits, (n_episodes, n_steps)))
    return obs, goals, actions


def test_goal_aware_forward_equals_per_row_forward():
    policy = make_policy()
    opaque = make_policy(features_extractor_class=OpaqueExtractor)
    opaque.load_state_dict(policy.state_dict())
    obs, goals, actions = random_episodes()
    fast = policy.goal_log_probs(obs, goals, actions)
    slow = opaque.goal_log_probs(obs, goals, actions)
    np.testing.assert_allclose(fast.detach().numpy(), slow.detach().numpy(), rtol=1e-6, atol=1e-6)
    # And both equal one call per (episode, goal, step).
    for i in range(goals.shape[0]):
        for g in range(goals.shape[1]):
            for t in range(actions.shape[1]):
                single = {key: value[i, t][None] for key, value in obs.items()}
                single["desired_goal"] = goals[i, g][None]
                expected = th.log_softmax(policy.logits(single), -1)[0, actions[i, t]]
                assert fast[i, g, t].item() == pytest.approx(expected.item(), abs=1e-6)


@pytest.mark.parametrize("lengths", [[4, 1, 3, 4, 2, 1, 4, 1], [4] * 8, [1] * 8])
def test_goal_log_probs_skips_padding_without_changing_values_or_gradients(lengths):
    policy = make_policy()
    policy.MIN_PADDED_ROWS_TO_PACK = 1  # pack whenever there is padding
    obs, goals, actions = random_episodes(n_episodes=8, n_goals=40)
    mask = th.arange(4)[None] < th.as_tensor(lengths)[:, None]

    def log_probs_and_grads(action_mask):
        policy.zero_grad()
        log_probs = policy.goal_log_probs(obs, goals, actions, action_mask) * mask[:, None]
        (log_probs * th.linspace(-1, 1, log_probs.numel()).reshape(log_probs.shape)).sum().backward()
        return log_probs.detach(), [p.grad.clone() for p in policy.actor.parameters()]

    dense, dense_grads = log_probs_and_grads(None)
    packed, packed_grads = log_probs_and_grads(mask)
    np.testing.assert_allclose(packed.numpy(), dense.numpy(), rtol=1e-6, atol=1e-6)
    for packed_grad, dense_grad in zip(packed_grads, dense_grads, strict=True):
        # float32 sums over a different number of rows: equal up to rounding relative to the gradient's scale
        np.testing.assert_allclose(packed_grad.numpy(), dense_grad.numpy(), rtol=0, atol=1e-5 * float(dense_grad.abs().max()))


def test_numpy_mirror_matches_torch_logits_and_follows_updates():
    policy = make_policy()
    env = make_goal_vec_env(BITS, n_envs=16, seed=3, env_kwargs={"n_bits": 5})
    obs = env.reset()
    mirror = NumpyMlpActor.from_network(policy.actor, 5)
    assert mirror is not None
    with th.no_grad():
        expected = policy.logits(obs_as_tensor(obs, policy.device)).numpy()
    np.testing.assert_allclose(mirror.outputs(obs), expected, rtol=1e-5, atol=1e-6)
    with th.no_grad():  # an in-place parameter change is seen by the mirror (it holds views)
        for parameter in policy.actor.parameters():
            parameter.add_(0.1)
        expected = policy.logits(obs_as_tensor(obs, policy.device)).numpy()
    np.testing.assert_allclose(mirror.outputs(obs), expected, rtol=1e-5, atol=1e-5)


@pytest.mark.parametrize("use_mirror", [True, False])
def test_sampled_actions_follow_the_softmax(use_mirror):
    policy = make_policy()
    with th.no_grad():
        policy.actor.head[-1].bias.copy_(th.tensor([1.0, 0.0, -1.0, 0.5, 2.0]))
    env = make_goal_vec_env(BITS, n_envs=1, seed=1, env_kwargs={"n_bits": 5})
    obs = env.reset()
    many = {key: np.repeat(value, 20000, axis=0) for key, value in obs.items()}
    sampler = policy.action_sampler() if use_mirror else (lambda o: policy(obs_as_tensor(o, policy.device)).numpy())
    th.manual_seed(0)
    counts = np.bincount(sampler(many), minlength=5) / 20000
    with th.no_grad():
        probs = th.softmax(policy.logits(obs_as_tensor(obs, policy.device)), -1)[0].numpy()
    np.testing.assert_allclose(counts, probs, atol=0.015)


def test_action_sampler_falls_back_to_torch_for_other_extractors():
    policy = make_policy(features_extractor_class=OpaqueExtractor)
    assert NumpyMlpActor.from_network(policy.actor, 5) is None
    env = make_goal_vec_env(BITS, n_envs=4, seed=1, env_kwargs={"n_bits": 5})
    actions = policy.action_sampler()(env.reset())
    assert actions.shape == (4,) and actions.min() >= 0 and actions.max() < 5


def test_critic_init_std_sets_the_critic_initialisation_only():
    env = make_goal_vec_env(BITS, env_kwargs={"n_bits": 5})
    policy_kwargs = {"weight_init": "truncated_normal", "critic_init_std": 1e-3}
    policy = HPG("MultiInputPolicy", env, baseline=True, seed=0, policy_kwargs=policy_kwargs).policy
    assert policy.critic is not None
    critic_weights = th.cat([p.detach().flatten() for name, p in policy.critic.named_parameters() if "weight" in name])
    actor_weights = th.cat([p.detach().flatten() for name, p in policy.actor.named_parameters() if "weight" in name])
    assert float(critic_weights.abs().max()) <= 2e-3 < float(actor_weights.abs().max()) <= 2e-2
    assert 5e-4 < float(critic_weights.std()) < 1e-3 < 5e-3 < float(actor_weights.std())


def test_probability_floor_is_the_log_of_the_floored_softmax():
    obs, goals, actions = random_episodes()
    exact, floored = make_policy(), make_policy(probability_floor=1e-2)
    floored.load_state_dict(exact.state_dict())
    with th.no_grad():
        probs = th.softmax(exact.actor.forward_goals(exact.preprocess(obs), goals), dim=-1)
        taken = probs.gather(-1, actions.reshape(3, 1, 4, 1).expand(3, goals.shape[1], 4, 1)).squeeze(-1)
        assert th.allclose(exact.goal_log_probs(obs, goals, actions), th.log(taken), atol=1e-6)
        assert th.allclose(floored.goal_log_probs(obs, goals, actions), th.log(taken + 1e-2), atol=1e-6)
        # the padded-row packing applies the same floor
        mask = th.ones_like(actions, dtype=th.bool)
        mask[0, 2:] = False
        floored.MIN_PADDED_ROWS_TO_PACK = 1
        packed = floored.goal_log_probs(obs, goals, actions, mask)
        assert th.allclose(packed[0, :, :2], th.log(taken[0, :, :2] + 1e-2), atol=1e-6)


def test_probability_floor_stops_the_gradient_of_ruled_out_actions():
    policy = make_policy(probability_floor=1e-12)
    logits = th.tensor([[30.0, 0.0, 0.0], [1.0, 0.0, 0.0]], requires_grad=True)
    policy.action_log_probs(logits)[:, 1].sum().backward()
    # pi(a=1) is ~1e-13 in the first row: the floored log-probability is flat there; the second row is unchanged
    assert float(logits.grad[0].abs().max()) < 0.2
    exact = th.log_softmax(logits.detach(), dim=-1).exp()[1]
    assert th.allclose(logits.grad[1], th.tensor([0.0, 1.0, 0.0]) - exact, atol=1e-6)


def test_probability_floor_is_checked_and_saved(tmp_path):
    with pytest.raises(ValueError, match="probability_floor"):
        make_policy(probability_floor=-1e-3)
    env = make_goal_vec_env(BITS, env_kwargs={"n_bits": 5})
    HPG("MultiInputPolicy", env, seed=0, policy_kwargs={"probability_floor": 1e-12}).save(tmp_path / "model")
    assert HPG.load(tmp_path / "model").policy.probability_floor == 1e-12


SERVED = [
    spaces.MultiBinary(4),
    spaces.Box(0, 1, (4,), np.float32),
    spaces.Box(-2, 2, (4,), np.float64),
    spaces.Box(0, 9, (4,), np.int64),
    spaces.Box(0, 255, (4,), np.uint8),
]
NOT_SERVED = [spaces.Discrete(4), spaces.MultiDiscrete([3, 3]), spaces.Box(0, 255, (3, 8, 8), np.uint8)]


@pytest.mark.parametrize("relative_goal", [False, True])
@pytest.mark.parametrize("space", SERVED, ids=str)
def test_the_numpy_actor_equals_the_torch_actor_on_every_space_it_serves(space, relative_goal):
    assert numpy_actor_serves(space)
    obs_space = spaces.Dict({key: space for key in ("observation", "achieved_goal", "desired_goal")})
    policy = GoalConditionedPolicy(obs_space, spaces.Discrete(3), lambda _: 1e-3, relative_goal=relative_goal)
    policy.action_sampler()
    assert policy._mirror is not None
    obs_space.seed(0)
    obs = {key: np.stack([obs_space[key].sample() for _ in range(8)]) for key in obs_space.spaces}
    with th.no_grad():
        expected = policy.logits(obs_as_tensor(obs, policy.device)).numpy()
    np.testing.assert_allclose(policy._mirror.outputs(obs), expected, rtol=1e-5, atol=1e-6)


@pytest.mark.parametrize("space", NOT_SERVED, ids=str)
def test_other_observation_spaces_take_the_torch_actor(space):
    assert not numpy_actor_serves(space)
