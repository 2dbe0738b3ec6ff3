"""Running normalisation of a GoalEnv's observations and goals, as the networks see them."""

from __future__ import annotations

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.preprocessing import is_image_space
from stable_baselines3.common.running_mean_std import RunningMeanStd
from torch import nn

#: the keys whose values are goals: they share one set of statistics, so a goal and an achieved goal stay comparable
GOAL_KEYS = ("achieved_goal", "desired_goal")
GOAL_GROUP = "goal"


def normalized_keys(observation_space: spaces.Dict) -> dict[str, str]:
    """
    The observation keys that are normalised, each with the group whose statistics it uses: every non-image Box key,
    the two goal keys sharing the group ``"goal"`` (a goal is normalised only when both goal keys are such Boxes).

    :param observation_space: the Dict observation space.
    :return: ``{key: group}``.
    """
    boxes = {
        key: key
        for key, space in observation_space.spaces.items()
        if isinstance(space, spaces.Box) and not is_image_space(space, check_channels=False)
    }
    if all(key in boxes for key in GOAL_KEYS):
        boxes.update({key: GOAL_GROUP for key in GOAL_KEYS})
    else:
        for key in GOAL_KEYS:
            boxes.pop(key, None)
    return boxes


class ObservationNormalizer(nn.Module):
    """
    Running mean and variance of the observation and the goals (SB3's :class:`RunningMeanStd`, as ``VecNormalize``),
    held as buffers so that they are saved in the policy's state dict and move with it between devices.

    The networks see ``clip((x - mean) / sqrt(var + epsilon), -clip_obs, clip_obs)``; ``compute_reward`` and the
    relabelling always see the raw values. The statistics change only through :meth:`update`, which the algorithms
    call after each training step on the batch it trained on (so a batch's log-probabilities are those it was
    collected with), never while evaluating.

    :param observation_space: the Dict observation space.
    :param clip_obs: bound of the normalised values.
    :param epsilon: added to the variance.
    """

    def __init__(self, observation_space: spaces.Dict, clip_obs: float = 10.0, epsilon: float = 1e-8) -> None:
        super().__init__()
        self.keys = normalized_keys(observation_space)
        self.clip_obs = clip_obs
        self.epsilon = epsilon
        for key, group in self.keys.items():
            if not hasattr(self, f"{group}_mean"):
                shape = tuple(observation_space[key].shape or ())
                self.register_buffer(f"{group}_mean", th.zeros(shape, dtype=th.float64))
                self.register_buffer(f"{group}_var", th.ones(shape, dtype=th.float64))
                self.register_buffer(f"{group}_count", th.tensor(1e-4, dtype=th.float64))  # RunningMeanStd's prior count

    @property
    def groups(self) -> list[str]:
        return sorted(set(self.keys.values()))

    def statistics(self, group: str) -> tuple[th.Tensor, th.Tensor]:
        """The float32 mean and standard deviation ``sqrt(var + epsilon)`` of a group."""
        mean, var = getattr(self, f"{group}_mean"), getattr(self, f"{group}_var")
        return mean.float(), th.sqrt(var + self.epsilon).float()

    def update(self, rows: dict[str, np.ndarray]) -> None:
        """
        Add observations to the statistics.

        :param rows: ``{key: [N, *shape]}`` raw values (keys that are not normalised are ignored).
        """
        for group in self.groups:
            mean, var, count = (getattr(self, f"{group}_{name}") for name in ("mean", "var", "count"))
            values = [rows[key] for key, g in self.keys.items() if g == group and key in rows]
            if not values:
                continue
            stacked = np.concatenate([np.asarray(v, dtype=np.float64).reshape(-1, *mean.shape) for v in values])
            running = RunningMeanStd(shape=tuple(mean.shape))
            running.mean, running.var, running.count = mean.cpu().numpy(), var.cpu().numpy(), float(count)
            running.update(stacked)
            mean.copy_(th.as_tensor(running.mean))
            var.copy_(th.as_tensor(running.var))
            count.fill_(running.count)

    def normalize(self, key: str, value: th.Tensor) -> th.Tensor:
        """
        :param key: the observation key ``value`` belongs to.
        :param value: ``[*batch, *shape]`` preprocessed float values.
        :return: the same shape, normalised (unchanged for a key that is not normalised).
        """
        group = self.keys.get(key)
        if group is None:
            return value
        mean, std = self.statistics(group)
        return ((value - mean) / std).clamp(-self.clip_obs, self.clip_obs)

    def numpy_statistics(self) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """``{key: (mean, std)}`` as float32 arrays, for the numpy actor."""
        statistics = {}
        for key, group in self.keys.items():
            mean, std = self.statistics(group)
            statistics[key] = (mean.cpu().numpy(), std.cpu().numpy())
        return statistics
