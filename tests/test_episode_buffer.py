"""The goal-aware episode buffer: whole episodes from any VecEnv, hindsight goal sets and relabelling."""

import numpy as np
import pytest
import torch as th

from sb3_hindsight import HPG
from sb3_hindsight.common.episode_buffer import EpisodeBuffer, hindsight_goals, relabel, unique_rows
from sb3_hindsight.envs import make_goal_vec_env
from tests import reference

th.set_num_threads(1)


def collect(env, buffer, n_batches, rng):
    """Random-policy collection of ``n_batches`` batches; returns the batches and the env steps taken."""
    obs = env.reset()
    batches, steps = [], 0
    while len(batches) < n_batches:
        actions = rng.integers(env.action_space.n, size=env.num_envs)
        new_obs, rewards, dones, infos = env.step(actions)
        steps += env.num_envs
        buffer.add(obs, actions, rewards, dones, infos)
        obs = new_obs
        while buffer.full:
            batches.append(buffer.get())
    return batches, steps


@pytest.mark.parametrize("n_envs", [1, 3, 8])
@pytest.mark.parametrize("batch_size", [1, 2, 5])
def test_whole_episodes_no_step_lost_or_double_counted(n_envs, batch_size):
    n_bits = 4
    env = make_goal_vec_env("sb3_hindsight/BitFlipping-v0", n_envs=n_envs, seed=1, env_kwargs={"n_bits": n_bits})
    buffer = EpisodeBuffer(batch_size, env.observation_space, n_envs, initial_capacity=2)  # forces growth
    batches, steps = collect(env, buffer, 6, np.random.default_rng(0))
    stored = sum(int(b.lengths.sum()) for b in batches)
    waiting = sum(len(actions) for _, actions, _, _ in buffer._completed)
    assert stored + waiting + int(buffer._steps.sum()) == steps
    for batch in batches:
        assert batch.n_episodes == batch_size
        for i in range(batch.n_episodes):
            length = batch.lengths[i]
            states = batch.observations["observation"][i]
            goal = batch.desired_goals[i]
            assert np.all(batch.observations["desired_goal"][i] == goal)
            assert np.all(states[0] == 0)  # every stored episode starts at the reset state
            for t in range(length):  # consecutive states follow the dynamics: the final one too
                expected = states[t].copy()
                expected[batch.actions[i, t]] = 1 - expected[batch.actions[i, t]]
                np.testing.assert_array_equal(states[t + 1], expected)
            success = np.array_equal(states[length], goal)
            assert success or length == n_bits
            assert batch.terminated[i] == success  # a time limit truncates: it does not terminate
            assert batch.rewards[i, length - 1] == (n_bits + 1 - length if success else 0)
            assert not batch.action_mask[i, length:].any() and batch.action_mask[i, :length].all()


def test_episodes_running_at_batch_end_continue_into_next_batch():
    env = make_goal_vec_env("sb3_hindsight/BitFlipping-v0", n_envs=4, seed=3, env_kwargs={"n_bits": 6})
    buffer = EpisodeBuffer(2, env.observation_space, 4)
    batches, _ = collect(env, buffer, 10, np.random.default_rng(1))
    # Episodes keep their first state (all zeros) even when they straddled a batch boundary.
    for batch in batches:
        assert np.all(batch.observations["observation"][:, 0] == 0)


def test_hindsight_goal_set_excludes_reset_state_and_caps_per_episode():
    env = make_goal_vec_env("sb3_hindsight/BitFlipping-v0", n_envs=2, seed=0, env_kwargs={"n_bits": 5})
    buffer = EpisodeBuffer(3, env.observation_space, 2)
    (batch,), _ = collect(env, buffer, 1, np.random.default_rng(2))
    goals = hindsight_goals(batch, None, np.random.default_rng(0))
    expected = {tuple(batch.achieved_goals[i, t]) for i in range(3) for t in range(1, batch.lengths[i] + 1)}
    assert {tuple(g) for g in goals} == expected
    capped = hindsight_goals(batch, 2, np.random.default_rng(0))
    assert len(capped) <= 2 * 3
    assert {tuple(g) for g in capped} <= expected


@pytest.mark.parametrize("env_id", ["sb3_hindsight/BitFlipping8-v0", "sb3_hindsight/FourRooms-v0"])
def test_relabelling_matches_per_step_loop(env_id):
    env = make_goal_vec_env(env_id, n_envs=2, seed=5)
    buffer = EpisodeBuffer(4, env.observation_space, 2)
    rng = np.random.default_rng(3)
    batch = collect(env, buffer, 1, rng)[0][0]
    while not batch.terminated.any():  # an episode that reached its goal cuts the others' goals short
        batch = collect(env, buffer, 1, rng)[0][0]
    goals = hindsight_goals(batch, None, np.random.default_rng(0))
    rewards, alive, bootstrap = relabel(batch, goals, env.compute_reward, env.compute_terminated)

    def reward_fn(ag, g, info):
        return env.compute_reward(ag[None], g[None], [info])[0]

    def terminated_fn(ag, g, info):
        return env.compute_terminated(ag[None], g[None], [info])[0]

    for i in range(batch.n_episodes):
        length = batch.lengths[i]
        ended_at_own_goal = bool(batch.terminated[i]) and bool(
            terminated_fn(batch.achieved_goals[i, length], batch.desired_goals[i], {"time_step": length})
        )
        for j, goal in enumerate(goals):
            ref_rewards, ref_alive, ref_bootstrap = reference.relabel_episode(
                batch.achieved_goals[i], goal, length, reward_fn, terminated_fn, ended_at_own_goal
            )
            np.testing.assert_array_equal(rewards[i, j, :length], ref_rewards)
            np.testing.assert_array_equal(alive[i, j, :length], ref_alive)
            np.testing.assert_array_equal(bootstrap[i, j, :length], ref_bootstrap)
            assert not alive[i, j, length:].any() and not bootstrap[i, j, length:].any()
        # Relabelling with the original goal reproduces the env's own rewards and is never cut short.
        own, _, own_bootstrap = relabel(batch, batch.desired_goals[i : i + 1], env.compute_reward, env.compute_terminated)
        np.testing.assert_array_equal(own[i, 0], batch.rewards[i])
        assert not own_bootstrap[i].any()
    assert bootstrap.any() and batch.terminated.any()


@pytest.mark.parametrize("pursued_goal_weight, gamma", [(0.0, 1.0), (0.5, 1.0), (0.5, 0.8)])
def test_batched_hpg_loss_matches_loop_over_goals_and_steps(pursued_goal_weight, gamma):
    """The whole pipeline (buffer -> goals -> relabel -> one batched forward -> loss) against plain loops; with a
    pursued-goal weight, plus that weight times the number of goals times GCPG's loss of the pursued goals."""
    model = HPG(
        "MultiInputPolicy",
        make_goal_vec_env("sb3_hindsight/BitFlipping-v0", seed=6, env_kwargs={"n_bits": 3}),
        batch_size=3,
        seed=6,
        device="cpu",
        policy_kwargs={"net_arch": [16]},
        pursued_goal_weight=pursued_goal_weight,
        gamma=gamma,
    )
    model.learn(1)  # collect one batch and take one step so the policy is not uniform
    captured = {}
    prepare_batch = model.prepare_batch

    def capture_batch():
        captured["data"] = prepare_batch()
        return captured["data"]

    model.prepare_batch = capture_batch  # type: ignore[method-assign]
    model._step = lambda loss, optimizer, name: captured.setdefault(name, loss.detach().item())  # type: ignore[method-assign]
    model.learn(1, reset_num_timesteps=False)
    # Recompute the last batch's loss with loops: one policy call per (episode, goal, step).
    data = captured["data"]
    goals = data.goals.numpy()
    policy = model.policy
    n_episodes, horizon = data.actions.shape
    lengths = data.action_mask.sum(1).numpy()

    def log_prob(i, t, goal):
        obs = {key: value[i, t][None] for key, value in data.observations.items()}
        obs["desired_goal"] = th.as_tensor(goal, dtype=th.float32)[None]
        with th.no_grad():
            return float(th.log_softmax(policy.logits(obs), -1)[0, data.actions[i, t]])

    log_probs = np.zeros((n_episodes, len(goals), horizon))
    original = np.zeros((n_episodes, horizon))
    for i in range(n_episodes):
        for t in range(lengths[i]):
            original[i, t] = log_prob(i, t, data.desired_goals[i].numpy())
            for j, goal in enumerate(goals):
                log_probs[i, j, t] = log_prob(i, t, goal)
    rewards, alive = data.goal_rewards.numpy(), data.goal_alive.numpy()
    terms = reference.hpg_terms(log_probs, original, lengths, rewards, alive, True, True, True, gamma=gamma)
    expected = reference.surrogate_loss(log_probs, terms, data.goal_alive.numpy())
    assert data.rewards.sum() > 0  # a pursued goal was reached, so its term counts
    original_terms = reference.gcpg_terms(lengths, data.rewards.numpy(), gamma=gamma)
    mask = data.action_mask.numpy()
    expected += pursued_goal_weight * len(goals) * reference.surrogate_loss(original, original_terms, mask)
    assert captured["policy loss"] == pytest.approx(expected, rel=1e-5, abs=1e-7)


@pytest.mark.parametrize("shape, high", [((0, 3), 2), ((1, 4), 2), ((40, 8), 2), ((200, 2), 11), ((30, 3), 3)])
def test_unique_rows_equals_numpy_unique(shape, high):
    rows = np.random.default_rng(1).integers(0, high, shape).astype(np.float32)
    expected = np.unique(rows, axis=0)
    result = unique_rows(rows)
    assert result.shape == expected.shape
    np.testing.assert_array_equal(result, expected)
