"""HPG and GCPG through the Stable-Baselines3 surface: learn, predict, callbacks, save/load, seeding, bad input."""

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from gymnasium import spaces
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.envs import BitFlippingEnv as SB3BitFlippingEnv
from stable_baselines3.common.vec_env import DummyVecEnv

from sb3_hindsight import GCPG, HAHC, HPG
from sb3_hindsight.envs import make_goal_vec_env

th.set_num_threads(1)
BITS8 = "sb3_hindsight/BitFlipping8-v0"
SMALL = {"net_arch": [32, 32]}

ALGO_SETTINGS = [
    (HPG, {}),
    (HPG, {"baseline": True}),
    (HPG, {"weighted": False}),
    (HPG, {"per_decision": False}),
    (HPG, {"importance_weights": False}),
    (HPG, {"max_active_goals": 2}),
    (GCPG, {}),
    (GCPG, {"baseline": True}),
]


def parameters(model) -> np.ndarray:
    return th.cat([p.detach().flatten() for p in model.policy.parameters()]).numpy().copy()


@pytest.mark.parametrize("algo,kwargs", ALGO_SETTINGS)
def test_learn_predict_and_log(algo, kwargs, tmp_path):
    # 4 bits: even without hindsight, random episodes reach their goals often enough to move the policy.
    env = make_goal_vec_env("sb3_hindsight/BitFlipping-v0", seed=0, env_kwargs={"n_bits": 4})
    model = algo("MultiInputPolicy", env, seed=0, device="cpu", policy_kwargs=SMALL, tensorboard_log=str(tmp_path), **kwargs)
    before = parameters(model)
    model.learn(200)
    assert model._n_updates > 0
    assert not np.allclose(before, parameters(model))
    env = make_goal_vec_env("sb3_hindsight/BitFlipping-v0", n_envs=4, seed=1, env_kwargs={"n_bits": 4})
    actions, _ = model.predict(env.reset(), deterministic=True)
    assert actions.shape == (4,) and env.action_space.contains(int(actions[0]))
    # The greedy action is the policy's most probable one.
    obs = env.reset()
    with th.no_grad():
        logits = model.policy.logits(model.policy.obs_to_tensor(obs)[0])
    np.testing.assert_array_equal(model.predict(obs, deterministic=True)[0], logits.argmax(-1).numpy())
    assert any(path.name.startswith("events") for path in tmp_path.rglob("*"))


def test_logged_diagnostics():
    model = HPG("MultiInputPolicy", BITS8, seed=0, device="cpu", policy_kwargs=SMALL, baseline=True)
    model.learn(100)
    logged = model.logger.name_to_value
    # The last dump cleared the values; run one more update and read the recorded ones before the dump.
    model.train = _record_then(model.train, logged := {})  # type: ignore[method-assign]
    model.learn(20, reset_num_timesteps=False)
    for key in ("train/policy_loss", "train/baseline_loss", "train/n_goals", "train/effective_sample_size"):
        assert key in logged, key


def _record_then(train, store):
    def wrapped():
        train()
        store.update(train.__self__.logger.name_to_value)

    return wrapped


@pytest.mark.parametrize("n_envs", [1, 3])
def test_n_envs_and_callbacks(n_envs):
    class Counter(BaseCallback):
        def __init__(self):
            super().__init__()
            self.rollouts = self.steps = 0

        def _on_rollout_end(self):
            self.rollouts += 1

        def _on_step(self):
            self.steps += 1
            return True

    counter = Counter()
    model = HPG("MultiInputPolicy", BITS8, n_envs=n_envs, batch_size=4, seed=0, device="cpu", policy_kwargs=SMALL)
    model.learn(300, callback=counter)
    assert counter.rollouts == model._n_updates > 0
    assert counter.steps * n_envs == model.num_timesteps
    assert model.num_timesteps >= 300


def test_callback_can_stop_training():
    class StopAfterTwoBatches(BaseCallback):
        def _on_step(self):
            return self.model._n_updates < 2

    model = HPG("MultiInputPolicy", BITS8, seed=0, device="cpu", policy_kwargs=SMALL)
    model.learn(10_000, callback=StopAfterTwoBatches())
    assert model._n_updates == 2


class LearningRates(BaseCallback):
    """Records the policy optimiser's learning rate after each batch (the first entry: before the first batch)."""

    def __init__(self):
        super().__init__()
        self.after: dict[int, float] = {}

    def _record(self):
        self.after[self.model._n_updates] = self.model.policy.optimizer.param_groups[0]["lr"]

    def _on_rollout_start(self):
        self._record()

    def _on_training_end(self):
        self._record()

    def _on_step(self):
        return True


def test_learn_n_batches_stops_there_and_schedules_follow_the_batches(tmp_path):
    def make():
        return HPG("MultiInputPolicy", BITS8, seed=0, device="cpu", policy_kwargs=SMALL, learning_rate=lambda p: 1e-3 * p)

    class SaveAfterTwoBatches(BaseCallback):
        def _on_rollout_start(self):
            if self.model._n_updates == 2:
                self.model.save(tmp_path / "mid.zip")

        def _on_step(self):
            return True

    rates = LearningRates()
    model = make().learn(n_batches=5, callback=[rates, SaveAfterTwoBatches()])
    assert model._n_updates == 5
    assert list(rates.after) == [0, 1, 2, 3, 4, 5]
    for k in range(1, 6):
        assert rates.after[k] == pytest.approx(1e-3 * (1 - k / 5))
    # n_batches counts the batches of a loaded model too: a resumed run ends at the same batch, on the same schedule
    resumed = HPG.load(tmp_path / "mid.zip", env=make_goal_vec_env(BITS8, seed=0), device="cpu")
    resumed_rates = LearningRates()
    resumed.learn(n_batches=5, callback=resumed_rates, reset_num_timesteps=False)
    assert resumed._n_updates == 5 and resumed.num_timesteps == model.num_timesteps
    assert resumed_rates.after == {k: rates.after[k] for k in (2, 3, 4, 5)}
    np.testing.assert_array_equal(parameters(resumed), parameters(model))
    assert resumed.learn(n_batches=5)._n_updates == 5  # the budget is spent: no further batch


def test_learn_n_batches_progress_bar_counts_batches(capsys):
    HPG("MultiInputPolicy", BITS8, seed=0, device="cpu", policy_kwargs=SMALL).learn(n_batches=3, progress_bar=True)
    assert "3/3" in capsys.readouterr().err


def test_learn_needs_a_budget():
    model = HPG("MultiInputPolicy", BITS8, seed=0, device="cpu", policy_kwargs=SMALL)
    with pytest.raises(ValueError, match="total_timesteps or n_batches"):
        model.learn()
    with pytest.raises(ValueError, match="non-negative"):
        model.learn(n_batches=-1)


@pytest.mark.parametrize("algo,kwargs", [(HPG, {}), (HPG, {"baseline": True}), (GCPG, {"baseline": True})])
def test_same_seed_same_learning(algo, kwargs):
    runs = [algo("MultiInputPolicy", BITS8, seed=7, device="cpu", policy_kwargs=SMALL, **kwargs).learn(300) for _ in range(2)]
    np.testing.assert_array_equal(parameters(runs[0]), parameters(runs[1]))
    other = algo("MultiInputPolicy", BITS8, seed=8, device="cpu", policy_kwargs=SMALL, **kwargs).learn(300)
    assert not np.allclose(parameters(runs[0]), parameters(other))


@pytest.mark.parametrize("algo", [HPG, GCPG])
def test_frozen_zero_baseline_trains_like_no_baseline(algo):
    # b = 0 adds nothing to any return: from the same policy and the same torch generator state the +B variant must
    # take the very same actions and steps (its baseline network only shifts the generator at construction).
    def actor_after_training(**kwargs) -> np.ndarray:
        model = algo("MultiInputPolicy", BITS8, seed=3, device="cpu", policy_kwargs=SMALL, **kwargs)
        if kwargs:
            with th.no_grad():
                model.policy.critic.head[-1].weight.zero_()
                model.policy.critic.head[-1].bias.zero_()
        th.manual_seed(11)
        model.learn(400)
        return th.cat([p.detach().flatten() for p in model.policy.actor.parameters()]).numpy()

    no_baseline = actor_after_training()
    np.testing.assert_array_equal(no_baseline, actor_after_training(baseline=True, baseline_learning_rate=0.0))
    # and the test can fail: a baseline that learns changes the actor's steps
    assert not np.array_equal(no_baseline, actor_after_training(baseline=True, baseline_learning_rate=1e-2))


@pytest.mark.parametrize("kwargs", [{}, {"baseline": True}])
def test_save_load_round_trip(kwargs, tmp_path):
    model = HPG("MultiInputPolicy", BITS8, seed=0, device="cpu", policy_kwargs=SMALL, **kwargs).learn(200)
    model.save(tmp_path / "model.zip")
    loaded = HPG.load(tmp_path / "model.zip", device="cpu")
    np.testing.assert_array_equal(parameters(model), parameters(loaded))
    assert loaded.baseline == model.baseline and loaded.batch_size == model.batch_size
    obs = make_goal_vec_env(BITS8, n_envs=8, seed=3).reset()
    np.testing.assert_array_equal(model.predict(obs, deterministic=True)[0], loaded.predict(obs, deterministic=True)[0])
    if kwargs:
        assert loaded.policy.critic_optimizer.state_dict()["state"]  # the baseline's Adam moments survive


@pytest.mark.parametrize("kwargs,n_envs", [({}, 1), ({"baseline": True}, 1), ({}, 3)])
def test_resumed_training_repeats_uninterrupted_run(kwargs, n_envs, tmp_path):
    def make():
        return HPG("MultiInputPolicy", BITS8, n_envs=n_envs, seed=3, device="cpu", policy_kwargs=SMALL, **kwargs)

    uninterrupted = make().learn(150)
    uninterrupted.learn(150, reset_num_timesteps=False)

    first = make().learn(150)
    first.save(tmp_path / "mid.zip")
    resumed = HPG.load(tmp_path / "mid.zip", env=make_goal_vec_env(BITS8, n_envs=n_envs, seed=3), device="cpu")
    resumed.learn(150, reset_num_timesteps=False)
    assert resumed.num_timesteps == uninterrupted.num_timesteps
    np.testing.assert_array_equal(parameters(resumed), parameters(uninterrupted))


def test_sb3_bit_flipping_env_with_minus_one_rewards():
    """A third-party GoalEnv (-1/0 rewards, no compute_terminated): the failure reward is shifted to 0."""
    env = DummyVecEnv([lambda: SB3BitFlippingEnv(n_bits=4, continuous=False, max_steps=4)])
    model = HPG("MultiInputPolicy", env, seed=0, device="cpu", policy_kwargs=SMALL)
    model.learn(100)
    assert model._reward_offset_value == 1.0
    assert model._n_updates > 0


class NoComputeReward(gym.Env):
    def __init__(self, goal_shape=(2,)):
        box = spaces.Box(0, 1, (2,), np.float32)
        self.observation_space = spaces.Dict(
            {"observation": box, "achieved_goal": box, "desired_goal": spaces.Box(0, 1, goal_shape, np.float32)}
        )
        self.action_space = spaces.Discrete(2)

    def reset(self, *, seed=None, options=None):
        return self.observation_space.sample(), {}

    def step(self, action):
        return self.observation_space.sample(), 0.0, False, False, {}


class WithComputeReward(NoComputeReward):
    def compute_reward(self, achieved_goal, desired_goal, info):
        return np.zeros(np.shape(achieved_goal)[:-1])


def test_bad_input_errors():
    with pytest.raises(ValueError, match="Dict observation space"):
        HPG("MultiInputPolicy", "CartPole-v1", device="cpu")
    with pytest.raises(ValueError, match="compute_reward"):
        HPG("MultiInputPolicy", DummyVecEnv([NoComputeReward]), device="cpu")
    with pytest.raises(ValueError, match="same shape"):
        HPG("MultiInputPolicy", DummyVecEnv([lambda: WithComputeReward(goal_shape=(3,))]), device="cpu")
    with pytest.raises(ValueError, match="max_active_goals"):
        HPG("MultiInputPolicy", BITS8, max_active_goals=0, device="cpu")
    with pytest.raises(ValueError, match="batch_size"):
        HPG("MultiInputPolicy", BITS8, batch_size=0, device="cpu")


def test_nan_loss_is_refused_and_parameters_unchanged():
    model = HPG("MultiInputPolicy", BITS8, seed=0, device="cpu", policy_kwargs=SMALL).learn(50)
    before = parameters(model)
    prepare_batch = model.prepare_batch

    def poisoned():
        data = prepare_batch()
        data.goal_rewards[:] = float("nan")
        return data

    model.prepare_batch = poisoned  # type: ignore[method-assign]
    with pytest.raises(RuntimeError, match="policy loss is nan"):
        model.learn(50, reset_num_timesteps=False)
    np.testing.assert_array_equal(before, parameters(model))


@pytest.mark.parametrize("algo,kwargs", [(HPG, {"weighted": False}), (HAHC, {"weighted_critic_targets": False})])
def test_overflowing_ordinary_importance_sampling_is_named_and_parameters_unchanged(algo, kwargs):
    model = algo("MultiInputPolicy", BITS8, seed=0, device="cpu", batch_size=16, policy_kwargs=SMALL, **kwargs)
    _, callback = model._setup_learn(10**6)
    model.collect_rollouts(model.env, callback, model.rollout_buffer, 1)
    with th.no_grad():  # then saturated, near-deterministic policies: ratios across goals of the batch's actions ~exp(1e3)
        for layer in model.policy.actor.head[::2]:
            layer.weight.mul_(1e4)
    before = parameters(model)
    with pytest.raises(RuntimeError, match=r"overflowed at training batch 1: .*parameters are unchanged; use weighted"):
        model.train()
    np.testing.assert_array_equal(before, parameters(model))


def test_progress_bar(capsys):
    model = HPG("MultiInputPolicy", BITS8, seed=0, device="cpu", policy_kwargs=SMALL)
    model.learn(100, progress_bar=True)
    assert model.num_timesteps >= 100


@pytest.mark.parametrize("alias", ["MlpPolicy", "MultiInputPolicy"])
def test_policy_alias_strings_work_with_goal_envs(alias):
    model = HPG(alias, BITS8, seed=0, device="cpu", policy_kwargs=SMALL)
    assert type(model.policy).__name__ == "GoalConditionedPolicy"
