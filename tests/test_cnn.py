"""The goal-aware extractors: thesis CNN layout and init, and image features reused across goals."""

import math

import numpy as np
import pytest
import torch as th
from gymnasium import spaces
from stable_baselines3.common.preprocessing import is_image_space, preprocess_obs
from torch import nn

from sb3_hindsight.common.cnn import GoalCnnExtractor, GoalMlpExtractor

th.set_num_threads(1)


def image_space(goal_dim: int = 2) -> spaces.Dict:
    goal = spaces.Box(0.0, 20.0, shape=(goal_dim,), dtype=np.float32)
    return spaces.Dict(
        {"observation": spaces.Box(0, 255, shape=(4, 84, 84), dtype=np.uint8), "achieved_goal": goal, "desired_goal": goal}
    )


def vector_space(state_dim: int = 29, goal_dim: int = 3) -> spaces.Dict:
    goal = spaces.Box(-np.inf, np.inf, shape=(goal_dim,), dtype=np.float32)
    return spaces.Dict(
        {
            "observation": spaces.Box(-np.inf, np.inf, shape=(state_dim,), dtype=np.float32),
            "achieved_goal": goal,
            "desired_goal": goal,
        }
    )


@pytest.fixture(scope="module")
def cnn() -> GoalCnnExtractor:
    th.manual_seed(0)
    return GoalCnnExtractor(image_space()).eval()


def test_cnn_layout(cnn):
    assert cnn.features_dim == 256
    assert cnn.n_flatten == 64 * 7 * 7
    convs = [m for m in cnn.cnn if isinstance(m, nn.Conv2d)]
    assert [(c.out_channels, c.kernel_size, c.stride) for c in convs] == [
        (32, (8, 8), (4, 4)),
        (64, (4, 4), (2, 2)),
        (64, (3, 3), (1, 1)),
    ]
    assert sum(isinstance(m, nn.Tanh) for m in cnn.cnn) == 3
    # three dense layers of 256 tanh units: joint (state + goal -> 256), then two more
    assert cnn.joint.in_features == cnn.n_flatten + 2 and cnn.joint.out_features == 256
    linears = [m for m in cnn.dense if isinstance(m, nn.Linear)]
    assert [(m.in_features, m.out_features) for m in linears] == [(256, 256), (256, 256)]
    assert sum(isinstance(m, nn.Tanh) for m in cnn.dense) == 2


def test_cnn_glorot_init_zero_bias(cnn):
    for module in cnn.modules():
        if isinstance(module, (nn.Conv2d, nn.Linear)):
            assert th.count_nonzero(module.bias) == 0
            fan_in, fan_out = nn.init._calculate_fan_in_and_fan_out(module.weight)
            bound = math.sqrt(6.0 / (fan_in + fan_out))
            assert module.weight.abs().max() <= bound + 1e-6
            assert abs(module.weight.std().item() - bound / math.sqrt(3)) < 0.1 * bound


def test_cnn_forward_shapes_and_uint8(cnn):
    rng = np.random.default_rng(0)
    images = th.as_tensor(rng.integers(0, 256, size=(3, 4, 84, 84), dtype=np.uint8))
    goals = th.as_tensor(rng.uniform(0, 13, size=(3, 2)).astype(np.float32))
    with th.no_grad():
        out = cnn({"observation": images.float() / 255.0, "desired_goal": goals, "achieved_goal": goals})
        assert out.shape == (3, 256)
        assert out.abs().max() < 1.0  # tanh output
        # a raw uint8 image is normalised by /255 inside
        th.testing.assert_close(cnn.state_features(images), cnn.state_features(images.float() / 255.0))
        # achieved_goal is ignored
        out2 = cnn({"observation": images.float() / 255.0, "desired_goal": goals, "achieved_goal": goals + 1})
    th.testing.assert_close(out, out2)


def test_cnn_with_sb3_preprocessing():
    space = image_space()
    assert is_image_space(space["observation"])  # channel-first uint8 (4, 84, 84): SB3 divides by 255
    obs = {key: th.as_tensor(sub.sample()[None]) for key, sub in space.spaces.items()}
    pre = preprocess_obs(obs, space, normalize_images=True)
    assert pre["observation"].dtype == th.float32 and pre["observation"].max() <= 1.0
    extractor = GoalCnnExtractor(space)
    with th.no_grad():
        th.testing.assert_close(
            extractor(pre), extractor.combine(extractor.state_features(obs["observation"]), pre["desired_goal"])
        )


def test_cnn_combine_over_goals_equals_naive_forward(cnn):
    """Conv features computed once per state, broadcast over goals == a full forward per (episode, goal)."""
    rng = np.random.default_rng(1)
    n_episodes, n_goals, n_steps = 2, 3, 5
    images = th.as_tensor(rng.uniform(size=(n_episodes, n_steps, 4, 84, 84)).astype(np.float32))
    goals = th.as_tensor(rng.integers(0, 14, size=(n_episodes, n_goals, 2)).astype(np.float32))

    calls: list[int] = []
    hook = cnn.cnn.register_forward_hook(lambda module, inputs, output: calls.append(inputs[0].shape[0]))
    try:
        with th.no_grad():
            state_features = cnn.state_features(images.flatten(0, 1)).reshape(n_episodes, 1, n_steps, -1)
            fast = cnn.combine(state_features, goals.unsqueeze(2))  # [E,1,T,F] with [E,G,1,D] -> [E,G,T,256]
    finally:
        hook.remove()
    assert fast.shape == (n_episodes, n_goals, n_steps, 256)
    assert calls == [n_episodes * n_steps]  # one conv pass over the states, none per goal

    with th.no_grad():
        for e in range(n_episodes):
            for g in range(n_goals):
                goal = goals[e, g].expand(n_steps, 2)
                naive = cnn({"observation": images[e], "desired_goal": goal, "achieved_goal": goal})
                # and the plain "concatenate, then dense layers" formulation
                joined = th.cat([cnn.state_features(images[e]), goal], dim=-1)
                concat = cnn.dense(th.tanh(cnn.joint(joined)))
                th.testing.assert_close(fast[e, g], naive, atol=1e-5, rtol=1e-5)
                th.testing.assert_close(fast[e, g], concat, atol=1e-5, rtol=1e-5)


def test_cnn_combine_broadcasts_goal_grid(cnn):
    rng = np.random.default_rng(2)
    with th.no_grad():
        features = cnn.state_features(th.as_tensor(rng.uniform(size=(2, 1, 3, 4, 84, 84)).astype(np.float32)))
        assert features.shape == (2, 1, 3, cnn.n_flatten)
        goals = th.as_tensor(rng.uniform(size=(1, 4, 1, 2)).astype(np.float32))
        out = cnn.combine(features, goals)
        assert out.shape == (2, 4, 3, 256)
        th.testing.assert_close(out[1, 2, 0], cnn.combine(features[1, 0, 0], goals[0, 2, 0]))


def test_cnn_gradients_flow():
    extractor = GoalCnnExtractor(image_space())
    images = th.rand(2, 4, 84, 84)
    goals = th.rand(2, 2)
    extractor({"observation": images, "desired_goal": goals, "achieved_goal": goals}).sum().backward()
    for name, parameter in extractor.named_parameters():
        assert parameter.grad is not None and th.isfinite(parameter.grad).all(), name


def test_mlp_extractor():
    space = vector_space()
    extractor = GoalMlpExtractor(space)
    assert extractor.features_dim == 29 + 3
    assert not list(extractor.parameters())  # no layers: the policy's MLP follows
    rng = np.random.default_rng(3)
    states = th.as_tensor(rng.normal(size=(4, 29)).astype(np.float32))
    goals = th.as_tensor(rng.normal(size=(4, 3)).astype(np.float32))
    out = extractor({"observation": states, "desired_goal": goals, "achieved_goal": goals * 0})
    th.testing.assert_close(out, th.cat([states, goals], dim=1))
    # broadcasting: [E,1,T,F] with [E,G,1,D] -> [E,G,T,F+D]
    features = extractor.state_features(states.reshape(2, 1, 2, 29))
    many = th.as_tensor(rng.normal(size=(2, 5, 1, 3)).astype(np.float32))
    joined = extractor.combine(features, many)
    assert joined.shape == (2, 5, 2, 32)
    th.testing.assert_close(joined[1, 3, 0], th.cat([states[2], many[1, 3, 0]]))


def test_mlp_extractor_flattens_multi_dim_states():
    goal = spaces.Box(0.0, 1.0, shape=(2,), dtype=np.float32)
    space = spaces.Dict(
        {"observation": spaces.Box(0.0, 1.0, shape=(3, 2), dtype=np.float32), "achieved_goal": goal, "desired_goal": goal}
    )
    extractor = GoalMlpExtractor(space)
    states = th.rand(5, 3, 2)
    assert extractor.state_features(states).shape == (5, 6)
    assert extractor.state_features(states.reshape(1, 5, 3, 2)).shape == (1, 5, 6)
