"""Goal-conditional policies and critics that evaluate many goals per state in one batched forward."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, ClassVar

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.distributions import DiagGaussianDistribution, SquashedDiagGaussianDistribution
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.preprocessing import is_image_space, preprocess_obs
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor, create_mlp
from stable_baselines3.common.type_aliases import PyTorchObs, Schedule
from stable_baselines3.common.utils import obs_as_tensor
from torch import nn

from sb3_hindsight.common.cnn import GoalCnnExtractor, GoalMlpExtractor, goal_input_dim
from sb3_hindsight.common.hindsight import taken_action_values
from sb3_hindsight.common.normalization import ObservationNormalizer

GOAL_KEY = "desired_goal"
STATE_KEY = "observation"
ACHIEVED_KEY = "achieved_goal"
#: bounds of a state-dependent log std (as SB3's SAC)
LOG_STD_MIN, LOG_STD_MAX = -20.0, 2.0


def check_action_space(action_space: spaces.Space, algorithm: str) -> None:
    """
    Raise a one-sentence error for an action space the goal-conditional policies do not serve: they serve Discrete
    (softmax) and bounded Box (diagonal Gaussian) spaces.

    :param action_space: the env's action space.
    :param algorithm: the algorithm's name, for the message.
    """
    if isinstance(action_space, spaces.Discrete):
        return
    if isinstance(action_space, spaces.Box):
        if not (np.isfinite(action_space.low).all() and np.isfinite(action_space.high).all()):
            raise ValueError(
                f"{algorithm} needs a bounded Box action space, got {action_space}: its Gaussian policy clips (or squashes) "
                "actions to the bounds and its std is on their scale; bound the actions (e.g. gymnasium's RescaleAction)."
            )
        if len(action_space.shape) != 1:
            raise ValueError(
                f"{algorithm} needs a Box action space of vectors, got shape {action_space.shape}: flatten the actions "
                "(e.g. gymnasium's FlattenObservation applied to actions through a wrapper)."
            )
        return
    raise ValueError(
        f"{algorithm} serves Discrete and bounded Box action spaces, got {action_space}: a {type(action_space).__name__} "
        "space has no policy here yet; flatten it into a Discrete space (one action per combination) or a Box."
    )


def init_weights(module: nn.Module, weight_init: str, init_std: float) -> None:
    """
    Initialise every linear and convolutional layer of ``module`` as the thesis does (biases 0).

    :param module: the module whose layers are initialised in place.
    :param weight_init: ``"truncated_normal"`` (normal with ``init_std``, redrawn beyond two std),
        ``"glorot"`` (variance scaling) or ``"default"`` (leave PyTorch's initialisation).
    :param init_std: standard deviation of the truncated normal.
    """
    if weight_init == "default":
        return
    if weight_init not in ("truncated_normal", "glorot"):
        raise ValueError(f"Unknown weight_init {weight_init!r}: use 'truncated_normal', 'glorot' or 'default'.")
    for layer in module.modules():
        if isinstance(layer, (nn.Linear, nn.Conv2d)):
            if weight_init == "truncated_normal":
                nn.init.trunc_normal_(layer.weight, std=init_std, a=-2 * init_std, b=2 * init_std)
            else:
                nn.init.xavier_uniform_(layer.weight)
            if layer.bias is not None:
                nn.init.zeros_(layer.bias)


class GoalConditionedNetwork(nn.Module):
    """
    A features extractor followed by an MLP head, evaluated for many goals per state at once.

    With a goal-aware extractor (one that has ``state_features`` and ``combine``) the state part -- a CNN
    for images -- runs once per state and is reused across goals; any other SB3 extractor gets the full
    observation dict with the goal replaced, one row per (episode, goal, step).

    :param features_extractor: the SB3 features extractor.
    :param n_outputs: size of the head's output (actions for logits or Q-values, 1 for a value).
    :param net_arch: hidden layer sizes of the head.
    :param activation_fn: activation of the hidden layers.
    :param time_input: append the (scaled) time step to the features (value and Q networks).
    """

    def __init__(
        self,
        features_extractor: BaseFeaturesExtractor,
        n_outputs: int,
        net_arch: list[int],
        activation_fn: type[nn.Module],
        time_input: bool = False,
    ) -> None:
        super().__init__()
        self.features_extractor = features_extractor
        self.time_input = time_input
        input_dim = features_extractor.features_dim + int(time_input)
        self.head = nn.Sequential(*create_mlp(input_dim, n_outputs, net_arch, activation_fn))

    @property
    def goal_aware(self) -> bool:
        extractor = self.features_extractor
        return callable(getattr(extractor, "state_features", None)) and callable(getattr(extractor, "combine", None))

    def forward(self, obs: dict[str, th.Tensor], time_steps: th.Tensor | None = None) -> th.Tensor:
        """
        :param obs: preprocessed observation dict with a leading batch shape.
        :param time_steps: scaled time step per row (when ``time_input``).
        :return: head output ``[..., n_outputs]``.
        """
        features = self.features_extractor(obs)
        return self._head(features, time_steps)

    def act(self, obs: dict[str, th.Tensor]) -> th.Tensor:
        """
        Inference-only forward for acting (one row per env): the same function as :meth:`forward`, calling the
        layers' ``forward`` directly to skip the module-call overhead that dominates single-row inputs.

        :param obs: preprocessed observation dict with a leading batch dimension.
        :return: head output ``[N, n_outputs]``.
        """
        x = self.features_extractor.forward(obs)
        for layer in self.head:
            x = layer.forward(x)
        return x

    def _head(self, features: th.Tensor, time_steps: th.Tensor | None) -> th.Tensor:
        if self.time_input:
            assert time_steps is not None, "This network takes the time step as input."
            time_steps = time_steps.to(features.dtype).expand(features.shape[:-1]).unsqueeze(-1)
            features = th.cat([features, time_steps], dim=-1)
        return self.head(features)

    def forward_goals(self, obs: dict[str, th.Tensor], goals: th.Tensor, time_steps: th.Tensor | None = None) -> th.Tensor:
        """
        Evaluate every state of every episode under every goal of that episode.

        :param obs: preprocessed observation dict, each value ``[E, T, ...]``.
        :param goals: ``[E, G, ...]`` preprocessed goals per episode (the original goal may be one of them), each
            shaped as the preprocessed ``desired_goal``.
        :param time_steps: ``[T]`` scaled time steps of the states (when ``time_input``).
        :return: ``[E, G, T, n_outputs]``.
        """
        n_episodes, n_steps = obs[STATE_KEY].shape[:2]
        n_goals = goals.shape[1]
        if self.goal_aware:
            state = obs[STATE_KEY].flatten(0, 1)
            state_features = self.features_extractor.state_features(state)  # type: ignore[operator]
            state_features = state_features.reshape(n_episodes, 1, n_steps, -1)
            flat_goals = goals.reshape(n_episodes, n_goals, 1, -1)
            achieved = obs[ACHIEVED_KEY].reshape(n_episodes, 1, n_steps, -1)
            features = self.features_extractor.combine(state_features, flat_goals, achieved)  # type: ignore[operator]
            features = features.expand(n_episodes, n_goals, n_steps, features.shape[-1])
        else:
            expanded = {}
            for key, value in obs.items():
                value = value.unsqueeze(1).expand(n_episodes, n_goals, *value.shape[1:])
                if key == GOAL_KEY:
                    value = goals.unsqueeze(2).expand(n_episodes, n_goals, n_steps, *goals.shape[2:])
                expanded[key] = value.reshape(n_episodes * n_goals * n_steps, *value.shape[3:])
            features = self.features_extractor(expanded).reshape(n_episodes, n_goals, n_steps, -1)
        if time_steps is not None:
            time_steps = time_steps.reshape(1, 1, n_steps)
        return self._head(features, time_steps)


def numpy_actor_serves(space: spaces.Space) -> bool:
    """
    Whether :class:`NumpyMlpActor` sees an observation space as the torch actor does. It reads raw arrays as float32,
    which is all SB3's preprocessing does to MultiBinary spaces and to Boxes other than images (it scales those, and
    one-hot encodes discrete spaces); ``tests/test_policies.py`` checks each kind it serves against the torch actor.
    """
    return isinstance(space, spaces.MultiBinary) or (
        isinstance(space, spaces.Box) and not is_image_space(space, check_channels=False)
    )


class NumpyMlpActor:
    """
    A numpy mirror of an MLP actor, for sampling actions on the CPU one env step at a time.

    For a single row, torch's per-op dispatch costs several times the arithmetic. The arrays are views of the very
    parameters the optimiser updates in place, so the mirror always computes the policy's current logits; the
    uniform draws come from torch's generator, so seeding and saved RNG states behave as for the torch path.

    A Gaussian policy's draws are ``mean + std * randn`` from torch's generator too, as the torch path draws them.

    :param layers: ``("linear", weight, bias)`` and ``("activation", function, None)`` steps of the head.
    :param n_actions: number of actions (Discrete) or the action vector's size (Box).
    :param relative_goal: the input holds the goal's difference from the achieved goal and its magnitude too.
    :param raw_goal: the input holds the raw goal.
    :param gaussian: ``None`` for a softmax policy; for a Gaussian, ``"state_independent"`` or ``"state_dependent"``.
    :param log_std: the state-independent log std (a view of the parameter).
    :param squash: a tanh-squashed Gaussian.
    """

    ACTIVATIONS: ClassVar[dict[type[nn.Module], Callable[[np.ndarray], np.ndarray]]] = {
        nn.Tanh: lambda x: np.tanh(x, out=x),
        nn.ReLU: lambda x: np.maximum(x, 0, out=x),
    }

    def __init__(
        self,
        layers: list[tuple[str, Any, Any]],
        n_actions: int,
        relative_goal: bool = False,
        raw_goal: bool = True,
        gaussian: str | None = None,
        log_std: np.ndarray | None = None,
        squash: bool = False,
    ) -> None:
        self.layers = layers
        self.n_actions = n_actions
        self.relative_goal, self.raw_goal = relative_goal, raw_goal
        self.gaussian, self.log_std, self.squash = gaussian, log_std, squash
        #: ``{key: (mean, std)}`` of the policy's observation normaliser, set before each batch is collected
        self.normalization: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        self.clip_obs = np.inf

    @classmethod
    def from_network(cls, network: GoalConditionedNetwork, n_actions: int, **kwargs: Any) -> NumpyMlpActor | None:
        """
        The mirror of ``network``, or ``None`` when it is not a CPU MLP over a :class:`GoalMlpExtractor`.

        :param network: the actor.
        :param n_actions: as the constructor's.
        :param kwargs: the constructor's Gaussian options.
        """
        if type(network.features_extractor) is not GoalMlpExtractor:
            return None
        layers: list[tuple[str, Any, Any]] = []
        for layer in network.head:
            if isinstance(layer, nn.Linear) and layer.weight.device.type == "cpu" and layer.weight.dtype == th.float32:
                bias = None if layer.bias is None else layer.bias.detach().numpy()
                layers.append(("linear", layer.weight.detach().numpy().T, bias))
            elif type(layer) in cls.ACTIVATIONS:
                layers.append(("activation", cls.ACTIVATIONS[type(layer)], None))
            else:
                return None
        extractor = network.features_extractor
        return cls(layers, n_actions, extractor.relative_goal, extractor.raw_goal, **kwargs)

    def outputs(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        """The actor's outputs (logits, or Gaussian parameters) of raw numpy observations of a VecEnv, ``[n_envs, n]``."""
        obs = {
            key: (
                np.clip(
                    (value.astype(np.float32) - self.normalization[key][0]) / self.normalization[key][1],
                    -self.clip_obs,
                    self.clip_obs,
                )
                if key in self.normalization
                else value
            )
            for key, value in obs.items()
        }
        n_rows = len(obs[GOAL_KEY])
        goal = obs[GOAL_KEY].reshape(n_rows, -1)
        parts = [obs[STATE_KEY].reshape(n_rows, -1)] + ([goal] if self.raw_goal else [])
        if self.relative_goal:
            difference = goal.astype(np.float32) - obs[ACHIEVED_KEY].reshape(n_rows, -1)
            parts += [difference, np.abs(difference)]
        x = np.concatenate(parts, axis=1, dtype=np.float32)
        for kind, first, second in self.layers:
            if kind == "linear":
                x = x @ first
                if second is not None:
                    x += second
            else:
                x = first(x)
        return x

    def sample(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        """Sample one action per row of ``obs`` (inverse CDF for a softmax, ``mean + std * randn`` for a Gaussian)."""
        if self.gaussian is not None:
            mean = self.outputs(obs)
            if self.gaussian == "state_dependent":
                mean, log_std = np.split(mean, 2, axis=1)
                log_std = np.clip(log_std, LOG_STD_MIN, LOG_STD_MAX)
            else:
                assert self.log_std is not None
                log_std = self.log_std
            actions = mean + np.exp(log_std) * th.randn(mean.shape).numpy()
            return np.tanh(actions) if self.squash else actions
        logits = self.outputs(obs)
        cumulative = np.exp(logits - logits.max(axis=1, keepdims=True)).cumsum(axis=1)
        uniform = th.rand(len(logits), 1).numpy() * cumulative[:, -1:]
        return np.minimum((cumulative < uniform).sum(axis=1), self.n_actions - 1)


class GoalConditionedPolicy(BasePolicy):
    """
    Goal-conditional policy ``pi(a | s, g)`` with an optional goal-conditional critic of ``(state, goal, time step)``:
    a softmax over a Discrete action space, a diagonal Gaussian (SB3's distributions) over a bounded Box one.

    A Gaussian's actions are kept as sampled, unclipped, for the log-probabilities, and clipped to the space only for
    the env step (:meth:`env_actions`), as SB3's PPO does; a squashed Gaussian samples ``tanh`` of a Gaussian, rescaled
    to the bounds for the env step, with the log-probability's tanh correction (SB3's
    :class:`~stable_baselines3.common.distributions.SquashedDiagGaussianDistribution`).

    The critic is either a state-value network (``critic="value"``, one output) or an action-value network
    (``critic="q"``, one output per action). It has its own features extractor and its own Adam optimiser
    (``critic_optimizer``) with ``critic_learning_rate``.

    :param observation_space: Dict observation space (GoalEnv convention).
    :param action_space: Discrete or bounded Box action space.
    :param lr_schedule: learning-rate schedule of the policy.
    :param net_arch: hidden layers of the policy head (default ``[256, 256]``).
    :param activation_fn: activation of the hidden layers (default tanh).
    :param weight_init: ``"truncated_normal"`` (thesis, grid and bit flipping), ``"glorot"`` (FetchPush,
        Ms. Pac-man) or ``"default"``.
    :param init_std: std of the truncated normal initialisation.
    :param critic_init_std: std of the critic's truncated normal initialisation (default: ``init_std``, as the
        thesis says; the original HPG code initialises its value baseline with 0.001).
    :param features_extractor_class: extractor of (state, goal); a goal-aware one is reused across goals.
    :param features_extractor_kwargs: its keyword arguments.
    :param normalize_images: divide uint8 images by 255 before the extractor.
    :param optimizer_class: optimiser of the policy and the critic.
    :param optimizer_kwargs: its keyword arguments.
    :param critic: ``None``, ``"value"`` or ``"q"``.
    :param critic_net_arch: hidden layers of the critic head (default: the policy's).
    :param critic_learning_rate: learning rate of the critic's optimiser.
    :param time_scale: the critic sees the 1-based time step times ``time_scale`` (1: raw, as the original
        code; ``1 / horizon``: normalised).
    :param relative_goal: the actor and the critic see, beside the raw state and goal, the goal's elementwise
        difference from the state's achieved goal and that difference's magnitude (for the package's MLP and CNN
        extractors; a GoalEnv's goal and achieved goal share a space, so this holds for any of them).
    :param raw_goal: keep the raw goal in the networks' input; ``False`` (with ``relative_goal``) drops it, which
        loses nothing when the achieved goal is a function of the state, and keeps a goal that no achieved goal
        resembles (SB3's ``BitFlippingEnv`` with 16 bits pursues all ones) from being an input the network never saw.
    :param probability_floor: the updates use ``log(pi(a|s,g) + probability_floor)`` (0: the exact ``log pi``
        of the thesis's equations). The original HPG code adds 1e-12: an action a goal's policy already rules out
        then gets no gradient, where the exact ``log pi`` keeps pushing it down whenever its return term is
        negative. With a baseline or a critic that matters (see :doc:`/guide/results`); acting is unaffected. Softmax
        policies only (a density has no floor).
    :param log_std_init: initial log std of a Gaussian policy.
    :param state_dependent_std: the actor outputs the log std beside the mean (clipped to [-20, 2]); ``False``: one
        learned log std per action dimension, as SB3's PPO.
    :param squash_output: a tanh-squashed Gaussian (Box actions only).
    :param normalize_observations: the networks see the observation and the goals normalised by running statistics
        (:class:`~sb3_hindsight.common.normalization.ObservationNormalizer`), saved with the policy.
    :param use_sde: unused (SB3 compatibility).
    """

    #: goal_log_probs skips padded rows when at least this many would be computed: below that, the indexing
    #: costs more than the rows it saves (measured: a 2-episode batch gains nothing, 16 episodes up to 1.9x).
    MIN_PADDED_ROWS_TO_PACK = 256

    def __init__(
        self,
        observation_space: spaces.Dict,
        action_space: spaces.Discrete,
        lr_schedule: Schedule,
        net_arch: list[int] | None = None,
        activation_fn: type[nn.Module] = nn.Tanh,
        weight_init: str = "truncated_normal",
        init_std: float = 0.01,
        critic_init_std: float | None = None,
        features_extractor_class: type[BaseFeaturesExtractor] = GoalMlpExtractor,
        features_extractor_kwargs: dict[str, Any] | None = None,
        normalize_images: bool = True,
        optimizer_class: type[th.optim.Optimizer] = th.optim.Adam,
        optimizer_kwargs: dict[str, Any] | None = None,
        critic: str | None = None,
        critic_net_arch: list[int] | None = None,
        critic_learning_rate: float = 1e-3,
        time_scale: float = 1.0,
        relative_goal: bool = False,
        raw_goal: bool = True,
        probability_floor: float = 0.0,
        log_std_init: float = 0.0,
        state_dependent_std: bool = False,
        squash_output: bool = False,
        normalize_observations: bool = False,
        use_sde: bool = False,
    ) -> None:
        check_action_space(action_space, "GoalConditionedPolicy")
        continuous = isinstance(action_space, spaces.Box)
        if not continuous and (squash_output or state_dependent_std):
            raise ValueError("squash_output and state_dependent_std are options of Gaussian policies, for Box action spaces.")
        if continuous and probability_floor > 0:
            raise ValueError(
                f"probability_floor={probability_floor} applies to softmax policies: a Gaussian's density has no floor."
            )
        extractor_kwargs = dict(features_extractor_kwargs or {})
        if relative_goal or not raw_goal:
            if features_extractor_class not in (GoalMlpExtractor, GoalCnnExtractor):
                option = "relative_goal" if relative_goal else "raw_goal=False"
                raise ValueError(
                    f"{option} needs the package's GoalMlpExtractor or GoalCnnExtractor, got {features_extractor_class}."
                )
            goal_input_dim(1, relative_goal, raw_goal)  # refuses a network that would not see the goal
            extractor_kwargs.update(relative_goal=relative_goal, raw_goal=raw_goal)
        super().__init__(
            observation_space,
            action_space,
            features_extractor_class,
            extractor_kwargs,
            optimizer_class=optimizer_class,
            optimizer_kwargs=optimizer_kwargs,
            normalize_images=normalize_images,
            squash_output=squash_output,
        )
        if critic not in (None, "value", "q"):
            raise ValueError(f"Unknown critic {critic!r}: use None, 'value' or 'q'.")
        if critic == "q" and continuous:
            raise ValueError(
                "An action-value critic Q(s, a, g) with one output per action needs a Discrete action space, got a Box one."
            )
        if not 0.0 <= probability_floor < 1.0:
            raise ValueError(f"probability_floor must be in [0, 1), got {probability_floor}.")
        self.net_arch = [256, 256] if net_arch is None else list(net_arch)
        self.critic_net_arch = self.net_arch if critic_net_arch is None else list(critic_net_arch)
        self.activation_fn = activation_fn
        self.weight_init = weight_init
        self.init_std = init_std
        self.critic_init_std = critic_init_std
        self.critic_kind = critic
        self.critic_learning_rate = critic_learning_rate
        self.time_scale = time_scale
        self.relative_goal = relative_goal
        self.raw_goal = raw_goal
        self.probability_floor = probability_floor
        # preprocess_obs only casts float Boxes to float: skip it for them (it runs once per env step).
        self._float_boxes_only = all(
            isinstance(space, spaces.Box) and space.dtype == np.float32 for space in observation_space.spaces.values()
        )
        self._float_cast_only = all(numpy_actor_serves(space) for space in observation_space.spaces.values())
        self.log_std_init = log_std_init
        self.state_dependent_std = state_dependent_std
        self.normalize_observations = normalize_observations
        self.normalizer = ObservationNormalizer(observation_space) if normalize_observations else None
        #: SB3's distribution of a Gaussian policy (a softmax policy's log-probabilities are its own, floor included)
        self.action_dist: DiagGaussianDistribution | None = None
        if continuous:
            n_actions = int(action_space.shape[0])  # type: ignore[index]
            distribution = SquashedDiagGaussianDistribution if squash_output else DiagGaussianDistribution
            self.action_dist = distribution(n_actions)
            n_outputs = 2 * n_actions if state_dependent_std else n_actions
        else:
            n_actions = n_outputs = int(action_space.n)  # type: ignore[attr-defined]
        #: actions of a Discrete space, dimensions of a Box one
        self.n_actions = n_actions

        self.actor = GoalConditionedNetwork(self.make_features_extractor(), n_outputs, self.net_arch, activation_fn)
        init_weights(self.actor, weight_init, init_std)
        actor_parameters = list(self.actor.parameters())
        self.log_std: nn.Parameter | None = None
        if continuous and not state_dependent_std:
            self.log_std = nn.Parameter(th.full((n_actions,), float(log_std_init)))
            actor_parameters.append(self.log_std)
        if optimizer_kwargs is None and optimizer_class is th.optim.Adam:
            self.optimizer_kwargs = {"fused": True}  # same Adam, one kernel: ~3x faster steps for these small nets
        # Ignored as in SB3: optimizer_class is any torch optimizer, and Optimizer itself takes no lr.
        self.optimizer = self.optimizer_class(  # type: ignore[call-arg]
            actor_parameters, lr=lr_schedule(1), **self.optimizer_kwargs
        )

        self.critic: GoalConditionedNetwork | None = None
        self.critic_optimizer: th.optim.Optimizer | None = None
        if critic is not None:
            n_outputs = 1 if critic == "value" else n_actions
            self.critic = GoalConditionedNetwork(
                self.make_features_extractor(), n_outputs, self.critic_net_arch, activation_fn, time_input=True
            )
            init_weights(self.critic, weight_init, init_std if critic_init_std is None else critic_init_std)
            self.critic_optimizer = self.optimizer_class(  # type: ignore[call-arg]
                self.critic.parameters(), lr=critic_learning_rate, **self.optimizer_kwargs
            )

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(
            net_arch=self.net_arch,
            activation_fn=self.activation_fn,
            weight_init=self.weight_init,
            init_std=self.init_std,
            critic_init_std=self.critic_init_std,
            features_extractor_class=self.features_extractor_class,
            features_extractor_kwargs=self.features_extractor_kwargs,
            critic=self.critic_kind,
            critic_net_arch=self.critic_net_arch,
            critic_learning_rate=self.critic_learning_rate,
            time_scale=self.time_scale,
            relative_goal=self.relative_goal,
            raw_goal=self.raw_goal,
            probability_floor=self.probability_floor,
            log_std_init=self.log_std_init,
            state_dependent_std=self.state_dependent_std,
            squash_output=self.squash_output,
            normalize_observations=self.normalize_observations,
        )
        data["features_extractor_kwargs"] = {
            k: v for k, v in self.features_extractor_kwargs.items() if k not in ("relative_goal", "raw_goal")
        }
        return data

    def preprocess(self, obs: PyTorchObs) -> dict[str, th.Tensor]:
        """
        Normalise images and one-hot discrete parts, as SB3 extractors expect (float Boxes pass unchanged), then apply
        the running normalisation of the observation and the goals when the policy has it.

        :param obs: raw observation dict, each value ``[*batch, *space shape]`` (any number of batch dimensions).
        :return: each value ``[*batch, *preprocessed shape]``, normalised when the policy normalises observations.
        """
        assert isinstance(obs, dict) and isinstance(self.observation_space, spaces.Dict)
        if not self._float_boxes_only:
            obs = {key: self._preprocess_space(value, self.observation_space[key]) for key, value in obs.items()}
        if self.normalizer is not None:
            obs = {key: self.normalizer.normalize(key, value) for key, value in obs.items()}
        return obs  # type: ignore[return-value]

    def _preprocess_space(self, value: th.Tensor, space: spaces.Space) -> th.Tensor:
        # SB3's preprocess_obs takes one batch dimension (MultiDiscrete even needs exactly [batch, n]).
        shape = space.shape or ()
        batch_shape = value.shape[: value.dim() - len(shape)]
        flat = preprocess_obs(value.reshape(-1, *shape), space, normalize_images=self.normalize_images)
        return flat.reshape(*batch_shape, *flat.shape[1:])  # type: ignore[union-attr]

    def preprocess_goals(self, goals: th.Tensor) -> th.Tensor:
        """
        Goals as the networks see a ``desired_goal``: preprocessed like it (one-hot, images scaled).

        :param goals: ``[*batch, *goal shape]`` raw goals.
        :return: ``[*batch, *preprocessed goal shape]``.
        """
        assert isinstance(self.observation_space, spaces.Dict)
        if not self._float_boxes_only:
            goals = self._preprocess_space(goals, self.observation_space[GOAL_KEY])
        if self.normalizer is not None:
            goals = self.normalizer.normalize(GOAL_KEY, goals)
        return goals

    def goal_logits(self, obs: dict[str, th.Tensor], goals: th.Tensor) -> th.Tensor:
        """
        The actor's outputs for every state of every episode under every goal of that episode: action logits of a
        softmax policy, the means (then the log stds, when they depend on the state) of a Gaussian.

        :param obs: raw observation dict, each value ``[E, T, ...]``.
        :param goals: ``[E, G, *goal shape]`` raw goals.
        :return: ``[E, G, T, n_outputs]``.
        """
        return self.actor.forward_goals(self.preprocess(obs), self.preprocess_goals(goals))

    def logits(self, obs: PyTorchObs) -> th.Tensor:
        """The actor's outputs (as :meth:`goal_logits`) of raw observations with a leading batch dimension."""
        return self.actor(self.preprocess(obs))

    @property
    def continuous(self) -> bool:
        """A Gaussian policy over a Box action space."""
        return isinstance(self.action_space, spaces.Box)

    def gaussian_parameters(self, outputs: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        """
        The mean and log std of a Gaussian policy from the actor's outputs.

        :param outputs: ``[..., n_outputs]``.
        :return: mean and log std, each ``[..., action dim]``.
        """
        if self.log_std is None:
            mean, log_std = outputs.chunk(2, dim=-1)
            return mean, log_std.clamp(LOG_STD_MIN, LOG_STD_MAX)
        return outputs, self.log_std.expand_as(outputs)

    def output_log_probs(self, outputs: th.Tensor, actions: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        """
        ``log pi(a_t | s_t, g)`` as the updates use them, and the entropy of ``pi(. | s_t, g)``, from the actor's outputs.

        :param outputs: ``[E, G, T, n_outputs]``.
        :param actions: ``[E, T, *action shape]`` as sampled.
        :return: ``[E, G, T]`` log-probabilities (with the probability floor of a softmax) and entropies (exact; for a
            squashed Gaussian, which has none in closed form, ``-log pi`` of the action taken, as SB3's PPO estimates it).
        """
        if self.action_dist is None:
            exact = th.log_softmax(outputs, dim=-1)
            entropy = -(exact.exp() * exact).sum(-1)
            return taken_action_values(self.action_log_probs(outputs), actions), entropy
        mean, log_std = self.gaussian_parameters(outputs)
        rows = mean.shape[:-1]
        flat = mean.reshape(-1, self.n_actions), log_std.reshape(-1, self.n_actions)
        distribution = self.action_dist.proba_distribution(*flat)
        taken = actions.unsqueeze(1).expand(mean.shape).reshape(-1, self.n_actions)
        log_probs = distribution.log_prob(taken).reshape(rows)
        closed_form = distribution.entropy()
        return log_probs, (-log_probs if closed_form is None else closed_form.reshape(rows))

    def env_actions(self, actions: np.ndarray) -> np.ndarray:
        """
        The actions the env is stepped with: a Gaussian's clipped to the space (rescaled from [-1, 1] when squashed).

        :param actions: ``[n_envs, *action shape]`` as sampled.
        :return: the same shape.
        """
        if not self.continuous:
            return actions
        if self.squash_output:
            return self.unscale_action(actions)
        assert isinstance(self.action_space, spaces.Box)
        return np.clip(actions, self.action_space.low, self.action_space.high)

    def forward(self, obs: PyTorchObs, deterministic: bool = False) -> th.Tensor:
        """Sample (or take the most probable) action for each observation of the batch (no gradient)."""
        logits = self.actor.act(self.preprocess(obs))
        if self.continuous:
            mean, log_std = self.gaussian_parameters(logits)
            # the numpy mirror draws the same randn from the same generator
            actions = mean if deterministic else mean + log_std.exp() * th.randn(mean.shape, device=mean.device)
            return th.tanh(actions) if self.squash_output else actions
        if deterministic:
            return logits.argmax(dim=-1)
        # Inverse-CDF sampling: the distribution of Categorical(logits).sample(), several times cheaper per call.
        cumulative = th.softmax(logits, dim=-1).cumsum(dim=-1)
        uniform = th.rand(cumulative.shape[:-1] + (1,), device=cumulative.device, dtype=cumulative.dtype)
        return (cumulative < uniform).sum(dim=-1).clamp_(max=logits.shape[-1] - 1)

    def _predict(self, observation: PyTorchObs, deterministic: bool = False) -> th.Tensor:
        return self(observation, deterministic)

    def set_training_mode(self, mode: bool) -> None:
        """
        Put the policy in training or evaluation mode; nothing to do when it already is in that mode.

        :param mode: ``True`` for training.
        """
        # Called around every batch; nn.Module.train walks every submodule, which costs more than the mode is
        # worth here (these networks behave the same in both modes).
        if mode != self.training:
            super().set_training_mode(mode)

    def action_sampler(self) -> Callable[[dict[str, np.ndarray]], np.ndarray]:
        """
        A function from raw VecEnv observations to sampled actions, for collecting one batch: the numpy mirror of
        the actor when it is a CPU MLP (:class:`NumpyMlpActor`), else this policy's torch forward.
        """
        # The mirror holds views of the parameters: rebuild it only when the parameters were replaced.
        parameters = [*self.actor.parameters(), *([] if self.log_std is None else [self.log_std])]
        key = tuple(parameter.data_ptr() for parameter in parameters)
        if getattr(self, "_mirror_key", None) != key:
            # Spaces that SB3 preprocesses beyond a float cast (one-hot, scaled images) take the torch path.
            gaussian: dict[str, Any] = {}
            if self.continuous:
                kind = "state_independent" if self.log_std is not None else "state_dependent"
                log_std = None if self.log_std is None else self.log_std.detach().numpy()
                gaussian = dict(gaussian=kind, log_std=log_std, squash=self.squash_output)
            serves = self._float_cast_only and self.device.type == "cpu"
            self._mirror = NumpyMlpActor.from_network(self.actor, self.n_actions, **gaussian) if serves else None
            self._mirror_key = key
        if self._mirror is not None and self.device.type == "cpu":
            if self.normalizer is not None:  # the statistics change between batches, not during one
                self._mirror.normalization = self.normalizer.numpy_statistics()
                self._mirror.clip_obs = self.normalizer.clip_obs
            return self._mirror.sample  # numpy arithmetic: the modules' train/eval mode plays no part
        self.set_training_mode(False)

        def sample(obs: dict[str, np.ndarray]) -> np.ndarray:
            with th.inference_mode():
                return self(obs_as_tensor(obs, self.device)).cpu().numpy()  # type: ignore[arg-type]

        return sample

    def action_log_probs(self, logits: th.Tensor) -> th.Tensor:
        """
        Log-probabilities of every action as the updates use them: ``log(softmax(logits) + probability_floor)``.

        :param logits: ``[..., n_actions]``.
        :return: ``[..., n_actions]``.
        """
        log_probs = th.log_softmax(logits, dim=-1)
        if self.probability_floor > 0.0:
            log_probs = th.logaddexp(log_probs, log_probs.new_tensor(math.log(self.probability_floor)))
        return log_probs

    def goal_log_probs(
        self, obs: dict[str, th.Tensor], goals: th.Tensor, actions: th.Tensor, action_mask: th.Tensor | None = None
    ) -> th.Tensor:
        """
        ``log pi(a_t | s_t, g)`` for every episode, goal and step in one forward.

        :param obs: raw observation dict, each value ``[E, T, ...]`` (the states before each action).
        :param goals: ``[E, G, *goal shape]`` raw goals.
        :param actions: ``[E, T, *action shape]`` action indices or vectors.
        :param action_mask: ``[E, T]`` real actions: when given and the padding after shorter episodes is large,
            only the real rows go through the network; padded slots are then 0 (they are masked out downstream).
        :return: ``[E, G, T]``.
        """
        n_padded_rows = 0 if action_mask is None else int((~action_mask).sum()) * goals.shape[1]
        if action_mask is None or n_padded_rows < self.MIN_PADDED_ROWS_TO_PACK:
            return self.output_log_probs(self.goal_logits(obs, goals), actions)[0]
        # Each real (episode, step) becomes a one-step "episode" with its episode's goals: [R, 1, ...] states.
        episode_idx, step_idx = action_mask.nonzero(as_tuple=True)
        rows = {key: value[episode_idx, step_idx].unsqueeze(1) for key, value in obs.items()}
        row_log_probs = self.goal_log_probs(rows, goals[episode_idx], actions[episode_idx, step_idx].unsqueeze(1))
        out = row_log_probs.new_zeros(actions.shape[0], goals.shape[1], actions.shape[1])
        out[episode_idx, :, step_idx] = row_log_probs[..., 0]
        return out

    def evaluate_goal_actions(
        self, obs: dict[str, th.Tensor], goals: th.Tensor, actions: th.Tensor
    ) -> tuple[th.Tensor, th.Tensor]:
        """
        ``log pi(a_t | s_t, g)`` and the entropy of ``pi(. | s_t, g)`` for every episode, goal and step, from one forward.

        :param obs: raw observation dict, each value ``[E, T, ...]``.
        :param goals: ``[E, G, *goal shape]`` raw goals.
        :param actions: ``[E, T, *action shape]``.
        :return: log-probabilities and entropies ``[E, G, T]``, as :meth:`output_log_probs`.
        """
        return self.output_log_probs(self.goal_logits(obs, goals), actions)

    def goal_action_probs(self, obs: dict[str, th.Tensor], goals: th.Tensor) -> th.Tensor:
        """
        ``pi(. | s_t, g)`` for every episode, goal and step.

        :param obs: raw observation dict, each value ``[E, T, ...]``.
        :param goals: ``[E, G, D]``.
        :return: ``[E, G, T, n_actions]``.
        """
        return th.softmax(self.goal_logits(obs, goals), dim=-1)

    def critic_values(self, obs: dict[str, th.Tensor], goals: th.Tensor) -> th.Tensor:
        """
        Critic outputs for every episode, goal and state; state ``s_t`` (0-based) sees time step ``t + 1``.

        :param obs: raw observation dict, each value ``[E, T, ...]``.
        :param goals: ``[E, G, D]``.
        :return: ``[E, G, T, n_outputs]``.
        """
        assert self.critic is not None, "This policy has no critic."
        n_steps = obs[STATE_KEY].shape[1]
        time_steps = th.arange(1, n_steps + 1, device=self.device, dtype=th.float32) * self.time_scale
        return self.critic.forward_goals(self.preprocess(obs), self.preprocess_goals(goals), time_steps)


class CnnGoalConditionedPolicy(GoalConditionedPolicy):
    """:class:`GoalConditionedPolicy` with the thesis CNN (goal joined after the conv layers) and Glorot init."""

    def __init__(
        self,
        observation_space: spaces.Dict,
        action_space: spaces.Discrete,
        lr_schedule: Schedule,
        net_arch: list[int] | None = None,
        weight_init: str = "glorot",
        features_extractor_class: type[BaseFeaturesExtractor] = GoalCnnExtractor,
        **kwargs: Any,
    ) -> None:
        super().__init__(
            observation_space,
            action_space,
            lr_schedule,
            net_arch=[] if net_arch is None else net_arch,
            weight_init=weight_init,
            features_extractor_class=features_extractor_class,
            **kwargs,
        )


MlpPolicy = GoalConditionedPolicy
MultiInputPolicy = GoalConditionedPolicy
CnnPolicy = CnnGoalConditionedPolicy
