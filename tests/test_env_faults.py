"""Bad data from a GoalEnv is stopped where it enters the package, in one sentence that names the env, key and step."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from gymnasium import spaces
from stable_baselines3.common.vec_env import DummyVecEnv

from sb3_hindsight import HAHC, HPG

th.set_num_threads(1)
SMALL = {"net_arch": [16]}


class FaultyGoalEnv(gym.Env):
    """A 1-D walk to a goal position (start 0, goal 3, 5 steps), with one fault injected at episode step 2."""

    def __init__(self, fault: str | None = None) -> None:
        self.fault = fault
        box = spaces.Box(-10.0, 10.0, (1,), np.float32)
        self.observation_space = spaces.Dict({"observation": box, "achieved_goal": box, "desired_goal": box})
        self.action_space = spaces.Discrete(2)

    def _obs(self) -> dict[str, np.ndarray]:
        position = np.array([self.position], dtype=np.float32)
        if self.fault == "nan_observation" and self.t == 2:
            position = np.array([np.nan], dtype=np.float32)
        return {"observation": position, "achieved_goal": position.copy(), "desired_goal": np.array([3.0], np.float32)}

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.position, self.t = 0.0, 0
        return self._obs(), {}

    def step(self, action):
        self.position += 1.0 if action == 1 else -1.0
        self.t += 1
        obs = self._obs()
        reward = float(self.compute_reward(obs["achieved_goal"][None], obs["desired_goal"][None], None)[0])
        if self.fault == "nan_reward" and self.t == 2:
            reward = float("nan")
        success = self.position == 3.0
        return obs, reward, success, self.t >= 5 and not success, {"is_success": success}

    def compute_reward(self, achieved_goal, desired_goal, info):
        reward = -(np.abs(np.asarray(achieved_goal) - np.asarray(desired_goal)).sum(-1) > 0).astype(np.float64)
        if self.fault == "scalar_reward":
            return float(reward.reshape(-1)[0])
        if self.fault == "huge_reward":
            return reward * 1e30
        return reward


def make(algo, fault):
    env = DummyVecEnv([lambda: FaultyGoalEnv(fault)])
    return algo("MultiInputPolicy", env, batch_size=2, seed=0, policy_kwargs=SMALL)


def parameters(model) -> np.ndarray:
    return th.cat([p.detach().flatten() for p in model.policy.parameters()]).numpy().copy()


@pytest.mark.parametrize("algo", [HPG, HAHC])
def test_a_clean_env_trains(algo):
    model = make(algo, None)
    model.learn(300)
    assert model._n_updates > 10


@pytest.mark.parametrize("algo", [HPG, HAHC])
@pytest.mark.parametrize(
    "fault,message",
    [
        ("nan_observation", r"a non-finite value \(nan\) in observation key 'achieved_goal' at step 2 of episode 0"),
        ("nan_reward", r"a non-finite value \(nan\) in the reward of step\(\) at step 1 of episode 0"),
        ("huge_reward", r"-1e\+30 in the rewards? of (step\(\)|compute_reward) at step \d of episode \d.*rescale the rewards"),
    ],
)
def test_bad_data_stops_training_before_the_update_in_one_sentence(algo, fault, message):
    model = make(algo, fault)
    before = parameters(model)
    with pytest.raises(ValueError, match=f"^The env FaultyGoalEnv gave {message}") as error:
        model.learn(3000)
    assert "\n" not in str(error.value)
    np.testing.assert_array_equal(before, parameters(model))  # the bad batch was never trained on


@pytest.mark.parametrize("algo", [HPG, HAHC])
def test_a_compute_reward_that_is_not_vectorised_is_refused_up_front(algo):
    model = make(algo, "scalar_reward")
    with pytest.raises(ValueError, match=r"^compute_reward of the env FaultyGoalEnv does not return one value per row"):
        model.learn(3000)
    assert model._n_updates == 0 and model.num_timesteps == 0


def test_a_saved_model_survives_a_run_stopped_by_bad_data(tmp_path):
    model = make(HPG, None).learn(200)
    model.save(tmp_path / "model.zip")
    saved = (tmp_path / "model.zip").read_bytes()
    model.set_env(DummyVecEnv([lambda: FaultyGoalEnv("nan_observation")]))
    with pytest.raises(ValueError, match="non-finite"):
        model.learn(3000, reset_num_timesteps=False)
    assert (tmp_path / "model.zip").read_bytes() == saved
    np.testing.assert_array_equal(parameters(HPG.load(tmp_path / "model.zip")), parameters(make(HPG, None).learn(200)))
