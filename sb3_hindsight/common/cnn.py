"""Goal-aware features extractors: the state part runs once per state and is reused across goals.

Both extractors split the (state, goal) input of a policy or value network in two:

- ``state_features(observation)``: everything that depends on the state only (the conv stack for images,
  a flatten for vectors), computed once per state;
- ``combine(state_features, desired_goal, achieved_goal)``: joins the goal, broadcasting over leading dimensions,
  so one call evaluates every state under every goal (e.g. ``[E, 1, T, F]`` with ``[E, G, 1, D]`` gives
  ``[E, G, T, out]``).

``forward(obs)`` is ``combine(state_features(obs["observation"]), obs["desired_goal"], obs["achieved_goal"])``.
By default the networks' input is (state, goal) and the ``achieved_goal`` is ignored; with ``relative_goal=True``
the goal part is :func:`goal_inputs`, the goal beside its difference from the state's achieved goal and that
difference's magnitude (the goal and achieved goal of a GoalEnv share a space). Extractors receive observations
preprocessed by SB3 (uint8 images already divided by 255); a raw uint8 image is divided by 255 here.
"""

from __future__ import annotations

import torch as th
import torch.nn.functional as F
from gymnasium import spaces
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from torch import nn


def _flat_dim(space: spaces.Space) -> int:
    return int(spaces.flatdim(space))


def _join_shapes(state_features: th.Tensor, desired_goal: th.Tensor) -> tuple[int, ...]:
    state_batch, goal_batch = tuple(state_features.shape[:-1]), tuple(desired_goal.shape[:-1])
    if state_batch == goal_batch:
        return state_batch
    # Broadcasting by hand: torch.broadcast_shapes is pure Python and costs ~0.1 ms, once per update.
    n_dims = max(len(state_batch), len(goal_batch))
    state_batch = (1,) * (n_dims - len(state_batch)) + state_batch
    goal_batch = (1,) * (n_dims - len(goal_batch)) + goal_batch
    if any(a != b and 1 not in (a, b) for a, b in zip(state_batch, goal_batch, strict=True)):
        raise ValueError(f"State batch shape {state_batch} and goal batch shape {goal_batch} do not broadcast.")
    return tuple(max(a, b) for a, b in zip(state_batch, goal_batch, strict=True))


def goal_inputs(desired_goal: th.Tensor, achieved_goal: th.Tensor | None, raw_goal: bool = True) -> th.Tensor:
    """
    The goal part of a network's input: ``desired_goal`` alone, or with ``achieved_goal`` the concatenation
    ``[g, g - ag, |g - ag|]`` (broadcasting their leading dimensions), without ``g`` when ``raw_goal`` is false.

    :param desired_goal: ``[*batch_g, D]`` flat (preprocessed) goals.
    :param achieved_goal: ``[*batch_a, D]`` flat (preprocessed) achieved goals of the states, or ``None``.
    :param raw_goal: keep ``g`` itself beside the relative parts.
    :return: ``[*batch_g, D]``, or ``[*broadcast(batch_g, batch_a), 3 D]`` (``2 D`` without the raw goal).
    """
    if achieved_goal is None:
        return desired_goal
    desired_goal, achieved_goal = th.broadcast_tensors(desired_goal, achieved_goal.to(desired_goal.dtype))
    difference = desired_goal - achieved_goal
    return th.cat([desired_goal, difference, difference.abs()] if raw_goal else [difference, difference.abs()], dim=-1)


def goal_input_dim(goal_dim: int, relative_goal: bool, raw_goal: bool = True) -> int:
    """
    :param goal_dim: flat size ``D`` of a goal.
    :param relative_goal: the input holds ``g - ag`` and ``|g - ag|``.
    :param raw_goal: the input holds ``g``.
    :return: the size of :func:`goal_inputs`' output.
    """
    if not (relative_goal or raw_goal):
        raise ValueError("raw_goal=False needs relative_goal=True: the networks would not see the goal at all.")
    return goal_dim * (int(raw_goal) + 2 * int(relative_goal))


class GoalMlpExtractor(BaseFeaturesExtractor):
    """
    ``concat(flatten(observation), goal part)`` for vector envs (no layers: the policy's MLP follows); the goal part is
    the goal, or with ``relative_goal`` :func:`goal_inputs`.

    :param observation_space: GoalEnv ``spaces.Dict`` observation space.
    :param relative_goal: add ``g - achieved_goal`` and its magnitude to the input.
    :param raw_goal: keep the goal itself in the input (``False`` needs ``relative_goal``).
    """

    def __init__(self, observation_space: spaces.Dict, relative_goal: bool = False, raw_goal: bool = True) -> None:
        state_dim = _flat_dim(observation_space["observation"])
        goal_dim = _flat_dim(observation_space["desired_goal"])
        super().__init__(observation_space, features_dim=state_dim + goal_input_dim(goal_dim, relative_goal, raw_goal))
        self.state_dim, self.goal_dim = state_dim, goal_dim
        self.relative_goal, self.raw_goal = relative_goal, raw_goal
        state_space = observation_space["observation"]
        # SB3's preprocessing one-hot encodes discrete observations into one trailing dimension
        one_hot = isinstance(state_space, (spaces.Discrete, spaces.MultiDiscrete))
        self._state_ndim = 1 if one_hot else len(state_space.shape or ())

    def state_features(self, observation: th.Tensor) -> th.Tensor:
        """
        :param observation: ``[*batch, *observation_shape]``.
        :return: ``[*batch, state_dim]`` float.
        """
        batch_shape = observation.shape[: observation.dim() - self._state_ndim]
        return observation.reshape(*batch_shape, self.state_dim).float()

    def combine(self, state_features: th.Tensor, desired_goal: th.Tensor, achieved_goal: th.Tensor | None = None) -> th.Tensor:
        """
        :param state_features: ``[*batch_s, state_dim]``.
        :param desired_goal: ``[*batch_g, goal_dim]``, ``batch_g`` broadcastable with ``batch_s``.
        :param achieved_goal: ``[*batch_s, goal_dim]`` the states' achieved goals (read with ``relative_goal``).
        :return: ``[*broadcast(batch_s, batch_g), features_dim]``.
        """
        achieved = achieved_goal if self.relative_goal else None
        goal = goal_inputs(desired_goal.to(state_features.dtype), achieved, self.raw_goal)
        shape = _join_shapes(state_features, goal)
        return th.cat([state_features.expand(*shape, -1), goal.expand(*shape, -1)], dim=-1)

    def forward(self, observations: dict[str, th.Tensor]) -> th.Tensor:
        """
        :param observations: preprocessed observation dict, batch ``[N]``.
        :return: ``[N, features_dim]``.
        """
        # One concatenation of 2-D inputs (the acting hot path: one call per env step).
        state = observations["observation"].flatten(1)
        goal = observations["desired_goal"].flatten(1).to(state.dtype)
        if self.relative_goal:
            goal = goal_inputs(goal, observations["achieved_goal"].flatten(1), self.raw_goal)
        return th.cat([state, goal], dim=1).float()


class GoalCnnExtractor(BaseFeaturesExtractor):
    """
    The thesis CNN (4.2.3, Ms. Pac-man): conv 32@8x8/4, 64@4x4/2, 64@3x3/1 on the image; its flattened output
    joined with the goal goes through three dense layers of ``features_dim`` (256) units. Tanh everywhere;
    Glorot (variance scaling, fan-avg, uniform) weights and zero biases, as the original code.

    The first dense layer is applied to (state, goal) as ``W_s s + W_g g + b`` (the same affine map as on the
    concatenation, with ``W = [W_s | W_g]``), so the large state part is multiplied once per state rather than
    once per (state, goal) pair.

    :param observation_space: GoalEnv ``spaces.Dict`` whose ``observation`` is a channel-first image Box.
    :param features_dim: width of the three dense layers (the extractor's output size).
    :param relative_goal: join :func:`goal_inputs` (the goal, its difference from the achieved goal and that
        difference's magnitude) instead of the goal alone.
    :param raw_goal: keep the goal itself in the joined input (``False`` needs ``relative_goal``).
    """

    def __init__(
        self, observation_space: spaces.Dict, features_dim: int = 256, relative_goal: bool = False, raw_goal: bool = True
    ) -> None:
        super().__init__(observation_space, features_dim)
        image_shape = observation_space["observation"].shape or ()
        if len(image_shape) != 3:
            raise ValueError(f"GoalCnnExtractor needs a channel-first image observation, got shape {image_shape}")
        self.image_shape = tuple(int(d) for d in image_shape)
        self.cnn = nn.Sequential(
            nn.Conv2d(self.image_shape[0], 32, kernel_size=8, stride=4),
            nn.Tanh(),
            nn.Conv2d(32, 64, kernel_size=4, stride=2),
            nn.Tanh(),
            nn.Conv2d(64, 64, kernel_size=3, stride=1),
            nn.Tanh(),
            nn.Flatten(),
        )
        with th.no_grad():
            self.n_flatten = int(self.cnn(th.zeros(1, *self.image_shape)).shape[1])
        self.goal_dim = _flat_dim(observation_space["desired_goal"])
        self.relative_goal, self.raw_goal = relative_goal, raw_goal
        self.joint = nn.Linear(self.n_flatten + goal_input_dim(self.goal_dim, relative_goal, raw_goal), features_dim)
        self.dense = nn.Sequential(
            nn.Linear(features_dim, features_dim), nn.Tanh(), nn.Linear(features_dim, features_dim), nn.Tanh()
        )
        for module in self.modules():
            if isinstance(module, (nn.Conv2d, nn.Linear)):
                nn.init.xavier_uniform_(module.weight)
                if module.bias is not None:
                    nn.init.zeros_(module.bias)

    def state_features(self, observation: th.Tensor) -> th.Tensor:
        """
        Flattened output of the last conv layer.

        :param observation: ``[*batch, C, H, W]`` images, float in ``[0, 1]`` (uint8 is divided by 255).
        :return: ``[*batch, n_flatten]``.
        """
        if observation.dtype == th.uint8:
            observation = observation.float() / 255.0
        batch_shape = observation.shape[:-3]
        features = self.cnn(observation.reshape(-1, *self.image_shape).float())
        return features.reshape(*batch_shape, self.n_flatten)

    def combine(self, state_features: th.Tensor, desired_goal: th.Tensor, achieved_goal: th.Tensor | None = None) -> th.Tensor:
        """
        Join the goal with the conv features and apply the three dense layers.

        :param state_features: ``[*batch_s, n_flatten]`` from :meth:`state_features`.
        :param desired_goal: ``[*batch_g, goal_dim]``, ``batch_g`` broadcastable with ``batch_s``.
        :param achieved_goal: ``[*batch_s, goal_dim]`` the states' achieved goals (read with ``relative_goal``).
        :return: ``[*broadcast(batch_s, batch_g), features_dim]``.
        """
        weight = self.joint.weight
        state_part = F.linear(state_features, weight[:, : self.n_flatten], self.joint.bias)
        achieved = achieved_goal if self.relative_goal else None
        goal = goal_inputs(desired_goal.to(state_part.dtype), achieved, self.raw_goal)
        goal_part = F.linear(goal, weight[:, self.n_flatten :])
        return self.dense(th.tanh(state_part + goal_part))

    def forward(self, observations: dict[str, th.Tensor]) -> th.Tensor:
        """
        :param observations: preprocessed observation dict, batch ``[N]``.
        :return: ``[N, features_dim]``.
        """
        state_features = self.state_features(observations["observation"])
        return self.combine(state_features, observations["desired_goal"].flatten(1), observations["achieved_goal"].flatten(1))
