"""
Train (or watch) our algorithms with rl-baselines3-zoo's own scripts.

rl-zoo has no plugin hook, so this entry point registers ``sb3_hindsight.ALGOS`` into ``rl_zoo3.ALGOS`` and
runs rl-zoo's ``train`` (or ``enjoy``) with an :class:`~rl_zoo3.exp_manager.ExperimentManager` that understands
our config files (rl-zoo's plotting scripts read the ``evaluations.npz`` files of these runs, and of
``sb3-hindsight`` runs, which use the same ``<log folder>/<algo>/<env>_<id>/`` layout)::

    pip install rl_zoo3        # or: pip install "sb3_hindsight[zoo]"
    python -m sb3_hindsight.experiments.zoo train --algo hpg --env sb3_hindsight/BitFlipping8-v0 --seed 0
    python -m sb3_hindsight.experiments.zoo train --algo hpg --env sb3_hindsight/FourRooms-v0 --variant bs16
    python -m rl_zoo3.cli all_plots -a hpg gcpg -e BitFlipping8 -f logs/ --no-display  # needs seaborn

Differences from plain rl-zoo, all about the thesis protocol:

- ``--conf-file`` defaults to ``zoo_configs/<algo>.yml``; ``--variant NAME`` selects entry ``<env id>-NAME``
  (``--hyperparams batch_size:16`` alone selects ``<env id>-bs16`` when present).
- The protocol keys of the entry (``n_batches``, ``eval_freq``, ``n_eval_episodes``) become callbacks: training
  stops after exactly ``n_batches`` batches, and :class:`~sb3_hindsight.evaluation.GreedyEvalCallback` writes
  ``evaluations.npz`` into rl-zoo's run folder (``<log folder>/<algo>/<env>_<N>/``), replacing rl-zoo's own
  ``EvalCallback``. ``--eval-freq`` and ``--eval-episodes``, when given, override ``eval_freq`` (in *training
  batches*) and ``n_eval_episodes``; so do ``--hyperparams n_batches:N eval_freq:N n_eval_episodes:N``.
- ``n_timesteps`` may be left out of an entry: it defaults to an upper bound of the steps of ``n_batches``
  batches (the budget of ``learn``; training stops at ``n_batches`` well before it, or at ``-n`` steps if that is
  smaller).
"""

from __future__ import annotations

import argparse
import sys
from collections import OrderedDict
from collections.abc import Sequence
from pprint import pprint
from typing import Any

from sb3_hindsight.experiments.config import (
    PROTOCOL_DEFAULTS,
    PROTOCOL_KEYS,
    RunConfig,
    default_config_file,
    load_config_file,
    select_entry,
)

#: rl-zoo keys that are not model arguments (left out of the run config recorded in ``evaluations.npz``).
ZOO_SPECIAL_KEYS = (
    "n_timesteps",
    "n_envs",
    "policy",
    "env_kwargs",
    "env_wrapper",
    "vec_env_wrapper",
    "callback",
    "frame_stack",
    "normalize",
    "monitor_kwargs",
)


def register_algos() -> dict[str, type]:
    """
    Insert ``sb3_hindsight.ALGOS`` into rl-zoo's algorithm table (``rl_zoo3.ALGOS``, shared by its scripts).

    :return: rl-zoo's table
    """
    import rl_zoo3.utils

    import sb3_hindsight

    rl_zoo3.utils.ALGOS.update(sb3_hindsight.ALGOS)
    return rl_zoo3.utils.ALGOS


def _episode_horizon(env_id: str, env_kwargs: dict[str, Any]) -> int:
    import gymnasium as gym

    spec = gym.spec(env_id)
    env = gym.make(env_id, **env_kwargs)
    try:
        return int(getattr(env.unwrapped, "max_episode_steps", None) or spec.max_episode_steps or 1000)
    finally:
        env.close()


def make_experiment_manager(variant: str | None = None, protocol_overrides: dict[str, Any] | None = None) -> type:
    """
    :param variant: config variant (entry ``<env id>-<variant>``)
    :param protocol_overrides: protocol keys given on the command line
    :return: an :class:`~rl_zoo3.exp_manager.ExperimentManager` subclass that applies our protocol
    """
    from rl_zoo3.exp_manager import ExperimentManager

    class HindsightExperimentManager(ExperimentManager):
        """rl-zoo's experiment manager with config variants, batch-based stopping and greedy evaluation."""

        def read_hyperparameters(self) -> tuple[dict[str, Any], dict[str, Any]]:
            if not str(self.config).endswith((".yml", ".yaml")):
                return super().read_hyperparameters()
            print(f"Loading hyperparameters from: {self.config}")
            custom = dict(self.custom_hyperparams or {})
            key, hyperparams = select_entry(
                load_config_file(self.config), self.env_name.gym_id, variant=variant, batch_size=custom.get("batch_size")
            )
            print(f"Using config entry {key!r}")
            hyperparams.update(custom)
            hyperparams.update(protocol_overrides or {})
            if "env_kwargs" in hyperparams and self.env_kwargs:
                hyperparams["env_kwargs"] = self.env_kwargs
                if self._eval_env_kwargs_args is None:
                    self.eval_env_kwargs = hyperparams["env_kwargs"]
            self._config_key = key
            saved = OrderedDict((k, hyperparams[k]) for k in sorted(hyperparams))
            print("Hyperparameters:")
            pprint(saved)
            return hyperparams, saved

        def _preprocess_hyperparams(self, hyperparams: dict[str, Any]) -> Any:
            raw = dict(hyperparams)
            self.protocol = {**PROTOCOL_DEFAULTS, **{k: hyperparams.pop(k) for k in PROTOCOL_KEYS if k in hyperparams}}
            for name in ("n_batches", "eval_freq"):
                if name not in self.protocol:
                    raise ValueError(f"{name} is not set for {self.env_name.gym_id}: add it to {self.config}.")
            if "n_timesteps" not in hyperparams:
                env_kwargs = dict(hyperparams.get("env_kwargs") or self.env_kwargs or {})
                horizon = _episode_horizon(self.env_name.gym_id, env_kwargs)
                per_batch = (int(hyperparams.get("batch_size", 1)) + int(hyperparams.get("n_envs", 1))) * horizon
                hyperparams["n_timesteps"] = int(self.protocol["n_batches"]) * per_batch
            self._run_config = RunConfig(
                algo=self.algo,
                env_id=self.env_name.gym_id,
                seed=int(self.seed),
                n_batches=int(self.protocol["n_batches"]),
                eval_freq=int(self.protocol["eval_freq"]),
                n_eval_episodes=int(self.protocol["n_eval_episodes"]),
                policy=str(raw.get("policy", "MultiInputPolicy")),
                hyperparams={k: v for k, v in raw.items() if k not in ZOO_SPECIAL_KEYS and k not in PROTOCOL_KEYS},
                env_kwargs=dict(raw.get("env_kwargs") or {}),
                n_envs=int(raw.get("n_envs", 1)),
                device=str(self.device),
                config_key=getattr(self, "_config_key", None),
            )
            return super()._preprocess_hyperparams(hyperparams)

        def create_callbacks(self) -> None:
            from sb3_hindsight.evaluation import GreedyEvalCallback, StopTrainingAfterNBatches
            from sb3_hindsight.experiments.training import result_metadata

            zoo_eval_freq, self.eval_freq = self.eval_freq, -1  # no rl-zoo EvalCallback: ours replaces it
            super().create_callbacks()
            self.eval_freq = zoo_eval_freq
            meta = result_metadata(self._run_config)
            meta["rl_zoo3"] = {"config_file": str(self.config), "save_path": str(self.save_path)}
            self.callbacks.append(
                GreedyEvalCallback(
                    self.env_name.gym_id,
                    eval_freq=int(self.protocol["eval_freq"]),
                    n_eval_episodes=int(self.protocol["n_eval_episodes"]),
                    log_path=self.save_path,
                    seed=self.seed,
                    env_kwargs=self.eval_env_kwargs,
                    metadata=meta,
                    verbose=self.verbose,
                )
            )
            self.callbacks.append(StopTrainingAfterNBatches(int(self.protocol["n_batches"]), verbose=self.verbose))

    return HindsightExperimentManager


def _flag_given(argv: Sequence[str], *names: str) -> bool:
    return any(arg == name or arg.startswith(name + "=") for arg in argv for name in names)


def main(argv: Sequence[str] | None = None) -> None:
    """
    :param argv: ``train ...`` or ``enjoy ...`` followed by rl-zoo's own arguments (default ``sys.argv[1:]``)
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] not in ("train", "enjoy"):
        print("usage: python -m sb3_hindsight.experiments.zoo {train,enjoy} [rl-zoo arguments]", file=sys.stderr)
        raise SystemExit(2)
    command, rest = argv[0], argv[1:]
    try:
        import rl_zoo3  # noqa: F401
    except ImportError:
        print("rl_zoo3 is not installed: pip install rl_zoo3 (or sb3_hindsight[zoo]).", file=sys.stderr)
        raise SystemExit(2) from None
    register_algos()
    pre = argparse.ArgumentParser(add_help=False)
    pre.add_argument("--algo", default=None)
    pre.add_argument("--variant", default=None)
    pre.add_argument("--eval-freq", type=int, default=None)
    pre.add_argument("--eval-episodes", type=int, default=None)
    known, _ = pre.parse_known_args(rest)
    rest = _strip_option(rest, "--variant")
    if command == "enjoy":
        import rl_zoo3.enjoy

        sys.argv = ["rl_zoo3-enjoy", *rest]
        rl_zoo3.enjoy.enjoy()
        return
    import rl_zoo3.train

    overrides: dict[str, Any] = {}
    if _flag_given(rest, "--eval-freq") and known.eval_freq is not None:
        overrides["eval_freq"] = known.eval_freq
    if _flag_given(rest, "--eval-episodes") and known.eval_episodes is not None:
        overrides["n_eval_episodes"] = known.eval_episodes
    if known.algo is not None and not _flag_given(rest, "-conf", "--conf-file"):
        rest += ["--conf-file", str(default_config_file(known.algo))]
    rl_zoo3.train.ExperimentManager = make_experiment_manager(known.variant, overrides)  # type: ignore[misc,assignment]
    sys.argv = ["rl_zoo3-train", *rest]
    rl_zoo3.train.train()


def _strip_option(argv: list[str], name: str) -> list[str]:
    out, skip = [], False
    for arg in argv:
        if skip:
            skip = False
        elif arg == name:
            skip = True
        elif not arg.startswith(name + "="):
            out.append(arg)
    return out


if __name__ == "__main__":
    main()
