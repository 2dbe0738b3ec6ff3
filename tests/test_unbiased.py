"""Statistical test: on a tiny MDP, the unweighted HPG estimator's mean equals the exact policy gradient.

The MDP: two bits, start 00, two flips per episode (no early termination, so relabelled episodes are never
cut short by the original goal), reward 1 whenever the state equals the goal. Goals are uniform over the
four bit strings. The exact expected return is an enumeration over goals and action pairs, so its gradient
comes from autograd. HPG sums the hindsight goals with weight 1, so its mean is ``sum_g grad eta_g =
4 * grad J``.
"""

import itertools

import gymnasium as gym
import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.vec_env import DummyVecEnv

from sb3_hindsight import HPG

th.set_num_threads(1)
N_BITS, N_ACTIONS_PER_EPISODE = 2, 2
GOALS = [np.array(bits, dtype=np.float32) for bits in itertools.product([0, 1], repeat=N_BITS)]


class TwoBitsNoTermination(gym.Env):
    def __init__(self):
        box = spaces.Box(0, 1, (N_BITS,), np.float32)
        self.observation_space = spaces.Dict({"observation": box, "achieved_goal": box, "desired_goal": box})
        self.action_space = spaces.Discrete(N_BITS)

    def _obs(self):
        return {"observation": self.state.copy(), "achieved_goal": self.state.copy(), "desired_goal": self.goal.copy()}

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.state = np.zeros(N_BITS, dtype=np.float32)
        self.goal = GOALS[self.np_random.integers(len(GOALS))]
        self.t = 0
        return self._obs(), {}

    def step(self, action):
        self.state[action] = 1 - self.state[action]
        self.t += 1
        reward = float(self.compute_reward(self.state, self.goal, {}))
        return self._obs(), reward, False, self.t >= N_ACTIONS_PER_EPISODE, {}

    def compute_reward(self, achieved_goal, desired_goal, info):
        return np.all(achieved_goal == desired_goal, axis=-1).astype(np.float32)

    def compute_terminated(self, achieved_goal, desired_goal, info):
        return np.zeros(np.shape(achieved_goal)[:-1], dtype=bool)


def exact_gradient(policy) -> th.Tensor:
    """grad of J = sum_g 1/4 sum_{a0, a1} pi(a0|s0,g) pi(a1|s1,g) [1(s1 = g) + 1(s2 = g)]."""
    policy.zero_grad()
    objective = th.zeros(())
    for goal in GOALS:
        s0 = np.zeros(N_BITS, dtype=np.float32)
        for a0 in range(N_BITS):
            s1 = s0.copy()
            s1[a0] = 1 - s1[a0]
            for a1 in range(N_BITS):
                s2 = s1.copy()
                s2[a1] = 1 - s2[a1]
                reward = float(np.array_equal(s1, goal)) + float(np.array_equal(s2, goal))
                p0 = th.softmax(policy.logits(_obs(s0, goal)), -1)[0, a0]
                p1 = th.softmax(policy.logits(_obs(s1, goal)), -1)[0, a1]
                objective = objective + p0 * p1 * reward / len(GOALS)
    objective.backward()
    grad = th.cat([p.grad.flatten() for p in policy.actor.parameters()]).clone()
    policy.zero_grad()
    return grad


def _obs(state, goal):
    return {
        "observation": th.as_tensor(state)[None],
        "achieved_goal": th.as_tensor(state)[None],
        "desired_goal": th.as_tensor(goal)[None],
    }


def gradient_samples(n_batches: int, seed: int, **kwargs) -> tuple[np.ndarray, np.ndarray]:
    model = HPG(
        "MultiInputPolicy",
        DummyVecEnv([TwoBitsNoTermination]),
        batch_size=2,
        seed=seed,
        device="cpu",
        policy_kwargs={"net_arch": [4], "weight_init": "default"},
        pursued_goal_weight=0.0,  # eq. 3.6 alone, undiscounted
        gamma=1.0,
        **kwargs,
    )
    samples = []

    def record(loss, optimizer, name):  # the gradient of one batch, without changing the policy
        optimizer.zero_grad()
        loss.backward()
        samples.append(th.cat([p.grad.flatten() for p in model.policy.actor.parameters()]).numpy().copy())
        return float(loss.detach())

    model._step = record  # type: ignore[method-assign]
    model.learn(n_batches * 2 * N_ACTIONS_PER_EPISODE)
    return np.array(samples[:n_batches]), -exact_gradient(model.policy).numpy()  # the loss is minus the objective


def z_scores(samples: np.ndarray, expected: np.ndarray) -> np.ndarray:
    standard_error = samples.std(0, ddof=1) / np.sqrt(len(samples))
    return (samples.mean(0) - expected) / np.maximum(standard_error, 1e-12)


def test_unweighted_hpg_is_unbiased():
    samples, loss_gradient = gradient_samples(4000, seed=0, weighted=False)
    expected = len(GOALS) * loss_gradient
    assert np.abs(expected).max() > 1e-3  # the gradient is not trivially zero
    z = z_scores(samples, expected)
    assert np.abs(z).max() < 4.5, z


def test_statistical_test_detects_a_biased_estimator():
    """The same test rejects an estimator that is known to be biased: hindsight without importance weights."""
    samples, loss_gradient = gradient_samples(4000, seed=0, importance_weights=False)
    z = z_scores(samples, len(GOALS) * loss_gradient)
    assert np.abs(z).max() > 6.0, z
