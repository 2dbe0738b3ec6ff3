"""
Experiment configuration: rl-zoo style yaml files, command-line overrides and the resolved run config.

Config files (``zoo_configs/<algo>.yml``) follow rl-baselines3-zoo's format: a mapping from env id to the
hyperparameters of that env. Each entry holds

- model constructor arguments (``policy``, ``batch_size``, ``learning_rate``, ``policy_kwargs``, ...; as in rl-zoo,
  ``learning_rate: lin_<value>`` decreases linearly from ``<value>`` to 0 over the run's batches), and
- the protocol keys :data:`PROTOCOL_KEYS` (``n_batches``, ``eval_freq``, ``n_eval_episodes``), which are not
  model arguments: ``sb3-hindsight`` and ``python -m sb3_hindsight.experiments.zoo`` turn them into callbacks.

Variants of an entry live under a second key ``"<env id>-<variant>"``; the shipped files use ``-bs16`` for the
thesis's batch-size-16 settings. :func:`select_entry` picks ``--variant NAME`` if given, else ``<env id>-bs<N>``
when ``--batch-size N`` is given and such a key exists, else ``<env id>``, else ``default``.
"""

from __future__ import annotations

import ast
import copy
import difflib
import hashlib
import importlib.resources
import inspect
import itertools
import json
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import yaml

#: Entry keys that are protocol settings, not model constructor arguments.
PROTOCOL_KEYS = ("n_batches", "eval_freq", "n_eval_episodes")
#: rl-zoo keys that configure the training env rather than the model.
ENV_KEYS = ("env_kwargs", "n_envs")
#: rl-zoo keys accepted in a config file but ignored by ``sb3-hindsight`` (training length is ``n_batches``).
IGNORED_ZOO_KEYS = ("n_timesteps",)
#: Model constructor arguments set by the runner itself, never by a config.
RESERVED_ARGS = ("self", "env", "n_envs", "seed", "device", "tensorboard_log", "verbose", "_init_setup_model")
#: Defaults of the protocol keys (thesis 4.2: 256 episodes per evaluation).
PROTOCOL_DEFAULTS: dict[str, Any] = {"n_eval_episodes": 256}
#: Named learning-rate ranges of the thesis (4.2.3 and 4.5), usable as grid values: ``learning_rate=R1``.
NAMED_RANGES: dict[str, list[float]] = {
    "R1": [a * 10.0**-k for k in (2, 3, 4, 5) for a in (1, 5)],
    "R2": [b * 1e-5 for b in (1, 2.5, 5, 7.5, 10)],
    "R3": [a * 10.0**-k for k in (2, 3, 4, 5, 6, 7) for a in (1, 5)],
}


class ConfigError(ValueError):
    """A configuration problem, reported to the user in one sentence (exit code 2 on the command line)."""


def default_config_dir() -> Path:
    """
    :return: the top-level ``zoo_configs`` folder of the source checkout the package runs from (an editable install),
        else the copy installed inside the package (``sb3_hindsight/zoo_configs``)
    """
    checkout = Path(__file__).resolve().parents[2]
    if (checkout / "pyproject.toml").is_file() and (checkout / "zoo_configs").is_dir():
        return checkout / "zoo_configs"
    return Path(str(importlib.resources.files("sb3_hindsight") / "zoo_configs"))


def default_config_file(algo: str) -> Path:
    """
    :param algo: algorithm name (``hpg``, ...)
    :return: ``<default_config_dir()>/<algo>.yml``
    """
    return default_config_dir() / f"{algo}.yml"


def load_config_file(path: str | Path) -> dict[str, Any]:
    """
    :param path: an rl-zoo style yaml file
    :return: its mapping from entry key (env id or variant key) to hyperparameters
    """
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"config file {path} does not exist.")
    with path.open() as f:
        data = yaml.safe_load(f) or {}
    if not isinstance(data, dict):
        raise ConfigError(f"config file {path} must map env ids to hyperparameters.")
    return data


def select_entry(
    entries: Mapping[str, Any], env_id: str, variant: str | None = None, batch_size: int | None = None
) -> tuple[str, dict[str, Any]]:
    """
    Pick the config entry of a run (see the module docstring for the rule).

    :param entries: the loaded config file
    :param env_id: the env id
    :param variant: an explicit variant: entry ``"<env_id>-<variant>"``
    :param batch_size: the requested batch size: prefers entry ``"<env_id>-bs<batch_size>"`` when present
    :return: ``(key, a deep copy of the entry)``
    """
    if variant:
        key = f"{env_id}-{variant}"
        if key not in entries:
            raise ConfigError(f"the config has no entry {key!r} for variant {variant!r}.")
    elif batch_size is not None and f"{env_id}-bs{batch_size}" in entries:
        key = f"{env_id}-bs{batch_size}"
    elif env_id in entries:
        key = env_id
    elif "default" in entries:
        key = "default"
    else:
        raise ConfigError(f"the config has no entry for env {env_id!r} (and no 'default' entry).")
    entry = entries[key] or {}
    if not isinstance(entry, dict):
        raise ConfigError(f"config entry {key!r} must be a mapping of hyperparameters.")
    return key, copy.deepcopy(entry)


def parse_value(text: str) -> Any:
    """
    Parse a command-line value like rl-zoo does, but safely: a Python literal, else the raw string.

    :param text: e.g. ``"5e-4"``, ``"True"``, ``"[256, 256]"``, ``"td"``, ``"dict(net_arch=[64])"``
    :return: the literal's value, or ``text`` itself (strings such as ``policy_kwargs`` are evaluated later)
    """
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        return text


def _split_assignment(item: str) -> tuple[str, str]:
    for sep in ("=", ":"):
        if sep in item:
            key, value = item.split(sep, 1)
            if key.strip().isidentifier():
                return key.strip(), value
    raise ConfigError(f"cannot parse {item!r}: write NAME=VALUE (or rl-zoo's NAME:VALUE).")


def parse_hyperparams(items: Iterable[str] | None) -> dict[str, Any]:
    """
    :param items: ``NAME=VALUE`` (or rl-zoo's ``NAME:VALUE``) strings
    :return: ``{NAME: parsed VALUE}``
    """
    return {key: parse_value(value) for key, value in map(_split_assignment, items or ())}


def _split_top_level(text: str) -> list[str]:
    """Split on commas that are not inside brackets or quotes."""
    parts: list[str] = []
    current: list[str] = []
    depth, quote = 0, ""
    for char in text:
        if quote:
            quote = "" if char == quote else quote
        elif char in "'\"":
            quote = char
        elif char in "([{":
            depth += 1
        elif char in ")]}":
            depth -= 1
        elif char == "," and depth == 0:
            parts.append("".join(current))
            current = []
            continue
        current.append(char)
    parts.append("".join(current))
    return [p.strip() for p in parts if p.strip()]


def parse_grid(items: Iterable[str] | None) -> dict[str, list[Any]]:
    """
    :param items: ``NAME=V1,V2,...`` strings; a value list may also be a Python list literal or a named range
        of :data:`NAMED_RANGES` (``learning_rate=R1``)
    :return: ``{NAME: [values]}`` in the given order
    """
    grid: dict[str, list[Any]] = {}
    for item in items or ():
        key, text = _split_assignment(item)
        text = text.strip()
        if text in NAMED_RANGES:
            values: list[Any] = list(NAMED_RANGES[text])
        else:
            parsed = parse_value(text)
            values = list(parsed) if isinstance(parsed, list) else [parse_value(v) for v in _split_top_level(text)]
        if not values:
            raise ConfigError(f"grid parameter {key!r} has no values.")
        grid[key] = values
    return grid


def grid_settings(grid: Mapping[str, Sequence[Any]]) -> list[dict[str, Any]]:
    """
    :param grid: ``{name: values}``
    :return: the cartesian product as a list of ``{name: value}`` (one empty setting for an empty grid)
    """
    keys = list(grid)
    return [dict(zip(keys, values, strict=True)) for values in itertools.product(*(grid[k] for k in keys))]


def model_arguments(algo_class: type) -> set[str] | None:
    """
    :param algo_class: an algorithm class
    :return: the names a config may set (constructor arguments less :data:`RESERVED_ARGS`), or ``None`` when the
        constructor takes ``**kwargs`` (anything goes)
    """
    names: set[str] = set()
    for cls in algo_class.__mro__:
        init = cls.__dict__.get("__init__")
        if init is None:
            continue
        params = inspect.signature(init).parameters.values()
        names |= {p.name for p in params if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)}
        if not any(p.kind == p.VAR_KEYWORD for p in params):
            break
    else:
        return None
    return names - set(RESERVED_ARGS)


#: What a config means by leaving out one of these hyperparameters: the values the class defaults had when the first
#: runs were committed, frozen. A run's model gets them, never the class defaults (which can improve), and a config
#: that states one at this value describes the same run, so it is left out of the run's hashes.
IMPLICIT_HYPERPARAMS: dict[str, Any] = {
    "weighted": True,
    "per_decision": True,
    "importance_weights": True,
    "reward_offset": "auto",
    "critic_steps": 1,
    "correct_first_action": False,
    "weighted_critic_targets": True,
    "bootstrap_cut_short": False,
    "include_pursued_goals": False,
    "pursued_goal_weight": 0.0,
    "gamma": 1.0,
    "value_replay": 0,
    "exploration_epsilon": 0.0,
}
#: The same for the policy's keyword arguments (``policy_kwargs``).
IMPLICIT_POLICY_KWARGS: dict[str, Any] = {
    "init_std": 0.01,
    "critic_init_std": None,
    "time_scale": 1.0,
    "relative_goal": False,
    "raw_goal": True,
    "probability_floor": 0.0,
    "log_std_init": 0.0,
    "state_dependent_std": False,
    "squash_output": False,
    "normalize_observations": False,
}
#: What a config means by leaving out the policy's units and init: the policy's own defaults, which the configs were
#: written against, not those of an algorithm class (HPG's are ReLU and PyTorch's init). Unlike the values above, a
#: config states them in its identity when it states them at all, as it always did.
CONFIG_NETWORK_DEFAULTS: dict[str, Any] = {"activation_fn": "tanh", "weight_init": "truncated_normal"}


def _without_implicit_keywords(policy_kwargs: str) -> str:
    """
    A ``"dict(...)"`` string less its keywords that hold their :data:`IMPLICIT_POLICY_KWARGS` value, the others kept
    as written (unchanged when there is none, or when the string is not such a call).
    """
    try:
        call = ast.parse(policy_kwargs, mode="eval").body
    except SyntaxError:
        return policy_kwargs
    if not (isinstance(call, ast.Call) and isinstance(call.func, ast.Name) and call.func.id == "dict") or call.args:
        return policy_kwargs

    def implicit(keyword: ast.keyword) -> bool:
        if keyword.arg not in IMPLICIT_POLICY_KWARGS:
            return False
        try:
            return ast.literal_eval(keyword.value) == IMPLICIT_POLICY_KWARGS[keyword.arg]
        except ValueError:
            return False

    if not any(implicit(keyword) for keyword in call.keywords):
        return policy_kwargs
    kept = [ast.get_source_segment(policy_kwargs, keyword) for keyword in call.keywords if not implicit(keyword)]
    return f"dict({', '.join(str(segment) for segment in kept)})"


def identity_hyperparams(hyperparams: Mapping[str, Any]) -> dict[str, Any]:
    """
    The hyperparameters that identify a run: ``hyperparams`` less the values of :data:`IMPLICIT_HYPERPARAMS` and
    :data:`IMPLICIT_POLICY_KWARGS`.

    :param hyperparams: a config's model arguments
    :return: a new mapping
    """
    identity = {k: v for k, v in hyperparams.items() if not (k in IMPLICIT_HYPERPARAMS and v == IMPLICIT_HYPERPARAMS[k])}
    if isinstance(identity.get("policy_kwargs"), str):
        identity["policy_kwargs"] = _without_implicit_keywords(identity["policy_kwargs"])
    return identity


def model_hyperparams(hyperparams: Mapping[str, Any], allowed_args: set[str] | None) -> dict[str, Any]:
    """
    The keyword arguments a config gives its model: the stated hyperparameters, the :data:`IMPLICIT_HYPERPARAMS`
    that the algorithm takes and the config leaves out, ``policy_kwargs`` evaluated (:func:`policy_kwargs_from_config`)
    with the :data:`IMPLICIT_POLICY_KWARGS` and :data:`CONFIG_NETWORK_DEFAULTS` it leaves out, and ``learning_rate`` as
    :func:`learning_rate_from_config`.

    :param hyperparams: a config's model arguments
    :param allowed_args: the algorithm's argument names (:func:`model_arguments`); ``None``: it takes any
    :return: keyword arguments for the algorithm's constructor
    """
    implicit = {k: v for k, v in IMPLICIT_HYPERPARAMS.items() if allowed_args is None or k in allowed_args}
    kwargs = {**implicit, **copy.deepcopy(dict(hyperparams))}
    stated = policy_kwargs_from_config(kwargs.get("policy_kwargs")) or {}
    kwargs["policy_kwargs"] = policy_kwargs_from_config({**IMPLICIT_POLICY_KWARGS, **CONFIG_NETWORK_DEFAULTS, **stated})
    if "learning_rate" in kwargs:
        kwargs["learning_rate"] = learning_rate_from_config(kwargs["learning_rate"])
    return kwargs


def _canonical(data: Any) -> str:
    return json.dumps(data, sort_keys=True, separators=(",", ":"), default=str)


@dataclass
class RunConfig:
    """
    Everything that determines one training run (plus descriptive ``label`` and ``config_key``).

    :param algo: algorithm name, a key of ``sb3_hindsight.ALGOS``
    :param env_id: gymnasium env id
    :param seed: run seed (training env ``seed``; evaluation env derived with ``evaluation.eval_seed``)
    :param n_batches: training batches (updates)
    :param eval_freq: training batches between evaluations
    :param n_eval_episodes: episodes per evaluation
    :param policy: policy name or class path
    :param hyperparams: further model constructor arguments (plain data; ``policy_kwargs`` and ``learning_rate`` may be
        strings)
    :param env_kwargs: keyword arguments of the env constructor
    :param n_envs: training sub-envs (rl-zoo's ``n_envs``)
    :param device: torch device
    :param label: display name in reports (default from :func:`default_label`); not part of the hash
    :param config_key: the config entry it came from; not part of the hash
    """

    algo: str
    env_id: str
    seed: int
    n_batches: int
    eval_freq: int
    n_eval_episodes: int = 256
    policy: str = "MultiInputPolicy"
    hyperparams: dict[str, Any] = field(default_factory=dict)
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    n_envs: int = 1
    device: str = "cpu"
    label: str | None = None
    config_key: str | None = None

    #: fields that do not change results and so are left out of the hashes
    DESCRIPTIVE = ("label", "config_key")

    def to_dict(self) -> dict[str, Any]:
        """:return: plain data (yaml/JSON-serialisable)"""
        return asdict(self)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> RunConfig:
        """
        :param data: output of :meth:`to_dict`
        :return: the config
        """
        return cls(**{k: copy.deepcopy(v) for k, v in data.items() if k in cls.__dataclass_fields__})

    def setting(self) -> dict[str, Any]:
        """
        :return: what identifies the runs of one setting: the config without the seed and descriptive fields, its
            hyperparameters as :func:`identity_hyperparams`
        """
        data = self.to_dict()
        for key in ("seed", *self.DESCRIPTIVE):
            data.pop(key)
        data["hyperparams"] = identity_hyperparams(data["hyperparams"])
        return data

    def setting_hash(self) -> str:
        """:return: 12 hex digits identifying the setting (config less seed)"""
        return setting_hash(self.to_dict())

    def run_hash(self) -> str:
        """:return: 12 hex digits identifying the run (the setting plus seed)"""
        data = self.setting()
        data["seed"] = self.seed
        return hashlib.sha256(_canonical(data).encode()).hexdigest()[:12]

    @property
    def env_slug(self) -> str:
        """The env id as a folder name (rl-zoo's convention: ``/`` becomes ``-``)."""
        return self.env_id.replace("/", "-")

    def run_name(self) -> str:
        """:return: the run folder name ``<env slug>_s<seed>_<run hash>`` (rl-zoo's ``<env>_<id>`` pattern)"""
        return f"{self.env_slug}_s{self.seed}_{self.run_hash()}"

    def display_label(self) -> str:
        """:return: ``label`` or :func:`default_label`"""
        return self.label or default_label(self.algo, self.hyperparams)


def setting_hash(config: Mapping[str, Any]) -> str:
    """
    :param config: a resolved config (``RunConfig.to_dict()``) or any plain mapping (e.g. rl-zoo hyperparams)
    :return: 12 hex digits over the config less ``seed`` and descriptive fields (hyperparameters as
        :func:`identity_hyperparams`)
    """
    data = {k: v for k, v in config.items() if k not in ("seed", *RunConfig.DESCRIPTIVE)}
    if isinstance(data.get("hyperparams"), Mapping):
        data["hyperparams"] = identity_hyperparams(data["hyperparams"])
    return hashlib.sha256(_canonical(data).encode()).hexdigest()[:12]


def default_label(algo: str, hyperparams: Mapping[str, Any]) -> str:
    """
    The thesis's estimator name: ``HPG``, ``HPG+B`` (``baseline=True``), ``HAC_MC`` / ``HAC_B``, ``HAHC_MC`` /
    ``HAHC_B`` (critic ``mc`` / bootstrapped ``td`` or ``expected_sarsa``).

    :param algo: algorithm name
    :param hyperparams: its model arguments
    :return: display label
    """
    label = algo.upper()
    if hyperparams.get("baseline"):
        label += "+B"
    critic = hyperparams.get("critic")
    if critic:
        label += "_MC" if str(critic).lower() == "mc" else "_B"
    return label


def resolve_run_config(
    algo: str,
    env_id: str,
    *,
    seed: int = 0,
    conf_file: str | Path | None = None,
    variant: str | None = None,
    hyperparams: Mapping[str, Any] | None = None,
    n_batches: int | None = None,
    batch_size: int | None = None,
    eval_freq: int | None = None,
    n_eval_episodes: int | None = None,
    device: str = "cpu",
    label: str | None = None,
    allowed_args: set[str] | None = None,
) -> RunConfig:
    """
    Resolve one run's config: config file entry < ``hyperparams`` overrides < explicit arguments.

    :param algo: algorithm name
    :param env_id: env id
    :param seed: run seed
    :param conf_file: yaml file (default ``zoo_configs/<algo>.yml``)
    :param variant: config variant (entry ``<env_id>-<variant>``)
    :param hyperparams: overrides (model arguments, protocol keys, ``env_kwargs`` or ``policy``)
    :param n_batches: overrides ``n_batches``
    :param batch_size: overrides ``batch_size`` (and selects a ``-bs<N>`` entry when there is one)
    :param eval_freq: overrides ``eval_freq``
    :param n_eval_episodes: overrides ``n_eval_episodes``
    :param device: torch device
    :param label: report label
    :param allowed_args: model argument names (from :func:`model_arguments`); unknown names raise
        :class:`ConfigError`; ``None`` skips the check
    :return: the resolved config
    """
    entries = load_config_file(conf_file or default_config_file(algo))
    key, entry = select_entry(entries, env_id, variant=variant, batch_size=batch_size)
    entry.update(copy.deepcopy(dict(hyperparams or {})))
    for name, value in (
        ("n_batches", n_batches),
        ("batch_size", batch_size),
        ("eval_freq", eval_freq),
        ("n_eval_episodes", n_eval_episodes),
    ):
        if value is not None:
            entry[name] = value
    protocol = {**PROTOCOL_DEFAULTS, **{k: entry.pop(k) for k in PROTOCOL_KEYS if k in entry}}
    for name in ("n_batches", "eval_freq"):
        if name not in protocol:
            raise ConfigError(f"{name} is not set: add it to config entry {key!r} or pass --{name.replace('_', '-')}.")
        if not isinstance(protocol[name], int) or protocol[name] < 1:
            raise ConfigError(f"{name} must be a positive integer, got {protocol[name]!r}.")
    env_kwargs = entry.pop("env_kwargs", None) or {}
    n_envs = entry.pop("n_envs", 1)
    policy = entry.pop("policy", "MultiInputPolicy")
    for name in IGNORED_ZOO_KEYS:
        entry.pop(name, None)
    learning_rate_from_config(entry.get("learning_rate"))  # a bad schedule name fails here, before any training
    if allowed_args is not None:
        unknown = sorted(set(entry) - allowed_args)
        if unknown:
            valid = sorted(allowed_args | set(PROTOCOL_KEYS) | {"env_kwargs", "n_envs"})
            close = difflib.get_close_matches(unknown[0], valid, n=1)
            hint = f"did you mean {close[0]!r}?" if close else f"valid names: {', '.join(valid)}."
            raise ConfigError(f"unknown hyperparameter {unknown[0]!r} for algorithm {algo!r}; {hint}")
    return RunConfig(
        algo=algo,
        env_id=env_id,
        seed=int(seed),
        n_batches=int(protocol["n_batches"]),
        eval_freq=int(protocol["eval_freq"]),
        n_eval_episodes=int(protocol["n_eval_episodes"]),
        policy=policy,
        hyperparams=entry,
        env_kwargs=dict(env_kwargs),
        n_envs=int(n_envs),
        device=device,
        label=label,
        config_key=key,
    )


def learning_rate_from_config(value: Any) -> Any:
    """
    Turn a config's ``learning_rate`` into the constructor argument, as rl-zoo does: the string ``"lin_<value>"`` is a
    schedule that decreases linearly from ``<value>`` at the start of training to 0 after the last batch.

    :param value: a number, a schedule or a ``"lin_<value>"`` string
    :return: ``value``, or the linear schedule
    :raises ConfigError: for any other string
    """
    if not isinstance(value, str):
        return value
    kind, _, initial = value.partition("_")
    try:
        start = float(initial) if kind == "lin" else None
    except ValueError:
        start = None
    if start is None:
        try:
            float(value)
        except ValueError:
            message = f"learning_rate {value!r} is neither a number nor rl-zoo's schedule 'lin_<initial value>'."
            raise ConfigError(message) from None
        raise ConfigError(f"learning_rate {value!r} is a string, not a number: in yaml, write !!float {value}.")
    from stable_baselines3.common.utils import LinearSchedule

    return LinearSchedule(start, 0.0, 1.0)


def policy_kwargs_from_config(value: Any) -> dict[str, Any] | None:
    """
    Turn a config's ``policy_kwargs`` into constructor arguments, as rl-zoo does: a string such as
    ``"dict(net_arch=[256, 256], activation_fn=nn.Tanh)"`` is evaluated with ``nn`` / ``th`` in scope; in a
    mapping, a string ``activation_fn`` (``"nn.Tanh"`` or ``"tanh"``) is resolved likewise.

    :param value: string, mapping or ``None``
    :return: keyword arguments for the policy
    """
    import torch as th
    from torch import nn

    if value is None:
        return None
    if isinstance(value, str):
        value = eval(value, {"nn": nn, "th": th, "torch": th, "dict": dict})  # noqa: S307 - rl-zoo's own convention
    if not isinstance(value, Mapping):
        raise ConfigError(f"policy_kwargs must be a mapping or a dict(...) string, got {value!r}.")
    kwargs = dict(value)
    activation = kwargs.get("activation_fn")
    if isinstance(activation, str):
        name = activation.removeprefix("nn.").removeprefix("th.nn.")
        lookup = {cls.lower(): cls for cls in dir(nn)}
        if name.lower() not in lookup:
            raise ConfigError(f"unknown activation_fn {activation!r}.")
        kwargs["activation_fn"] = getattr(nn, lookup[name.lower()])
    return kwargs
