"""
One training run: build the model of a :class:`~sb3_hindsight.experiments.config.RunConfig`, train it under the
thesis protocol and write its files; continue a run from its checkpoint (:mod:`sb3_hindsight.experiments.checkpoint`)
exactly where it stopped. :func:`run_single` trains in this process and stores the run
(:mod:`sb3_hindsight.experiments.storage`); :func:`execute_run` is the entry point of a sweep's workers
(:mod:`sb3_hindsight.experiments.scheduling`).
"""

from __future__ import annotations

import contextlib
import importlib
import io
import json
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import torch as th
import yaml
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback, CallbackList
from stable_baselines3.common.vec_env import VecEnv

from sb3_hindsight.common.files import write_atomic
from sb3_hindsight.common.metadata import run_metadata
from sb3_hindsight.envs import make_goal_vec_env
from sb3_hindsight.evaluation import BatchProgressBarCallback, GreedyEvalCallback, eval_seed
from sb3_hindsight.experiments.checkpoint import RunCheckpointCallback, read_checkpoint
from sb3_hindsight.experiments.config import ConfigError, RunConfig, model_arguments, model_hyperparams
from sb3_hindsight.experiments.storage import (
    checkpoint_path_for,
    clean_stale_temporaries,
    collect_files,
    is_finished,
    load_summary,
    replace_run,
    run_dir_for,
    temporary_run_folder,
)

#: Seconds between two checkpoints of a run in progress (shorter runs write none).
DEFAULT_CHECKPOINT_INTERVAL_S = 600.0


def get_algos() -> dict[str, type[BaseAlgorithm]]:
    """:return: ``sb3_hindsight.ALGOS`` (name to class)"""
    return dict(importlib.import_module("sb3_hindsight").ALGOS)


def _resolve_policy(policy: str) -> Any:
    if "." not in policy:
        return policy
    module, _, name = policy.rpartition(".")
    return getattr(importlib.import_module(module), name)


def build_model(config: RunConfig, env: Any, tensorboard_log: str | None = None, verbose: int = 0) -> Any:
    """
    :param config: the run's config
    :param env: the training VecEnv
    :param tensorboard_log: TensorBoard folder or ``None``
    :param verbose: SB3 verbosity
    :return: the untrained model
    :raises ConfigError: when the constructor rejects an argument value
    """
    algo_class = get_algos()[config.algo]
    kwargs = model_hyperparams(config.hyperparams, model_arguments(algo_class))
    try:
        return algo_class(
            _resolve_policy(config.policy),
            env,
            seed=config.seed,
            device=config.device,
            tensorboard_log=tensorboard_log,
            verbose=verbose,
            **kwargs,
        )
    except (ValueError, TypeError) as error:  # the constructor rejected a value: a configuration problem
        raise ConfigError(f"invalid hyperparameters for algorithm {config.algo!r}: {str(error).rstrip('.')}.") from error


def result_metadata(config: RunConfig) -> dict[str, Any]:
    """
    :param config: the run's config
    :return: provenance (config, seed, versions, git) plus label and hashes
    """
    meta = run_metadata(config.to_dict(), config.seed)
    meta.update(label=config.display_label(), setting_hash=config.setting_hash(), run_hash=config.run_hash())
    return meta


class _Start(NamedTuple):
    """Where training starts: a new model, or the model of the run's checkpoint and what the run did before it."""

    model: Any
    wall_time_s: float
    #: batches at which the run was resumed, this time included (empty for a new model)
    resumed_at: list[int]


def _start(
    config: RunConfig,
    env: VecEnv,
    evaluation: GreedyEvalCallback,
    checkpoint_path: Path | None,
    tensorboard_log: str | None,
    verbose: int,
    build: Callable[..., Any],
) -> _Start:
    """
    :return: a new model, or the model of the checkpoint at ``checkpoint_path`` when it holds one of this run (then
        ``evaluation`` continues from the checkpoint's evaluations too)
    :raises RuntimeError: when the checkpoint cannot be continued
    """
    checkpoint = read_checkpoint(checkpoint_path, config.run_hash()) if checkpoint_path is not None else None
    if checkpoint is None:
        return _Start(build(config, env, tensorboard_log=tensorboard_log, verbose=verbose), 0.0, [])
    try:
        model = get_algos()[config.algo].load(
            io.BytesIO(checkpoint["model"]), env=env, device=config.device, tensorboard_log=tensorboard_log, verbose=verbose
        )
        evaluation.set_state(checkpoint["evaluation"])
    except Exception as error:  # noqa: BLE001 - e.g. a checkpoint of an older version of an env
        raise RuntimeError(
            f"The checkpoint {checkpoint_path} cannot be continued ({type(error).__name__}: {error}); it is kept: "
            "delete it to train the run from the start."
        ) from error
    if verbose >= 1:
        print(f"{config.run_name()}: continuing from its checkpoint at batch {checkpoint['n_updates']}")
    return _Start(model, checkpoint["wall_time_s"], [*checkpoint["resumed_at"], checkpoint["n_updates"]])


def _callbacks(
    config: RunConfig,
    evaluation: GreedyEvalCallback,
    start: _Start,
    checkpoint_path: Path | None,
    checkpoint_interval_s: float | None,
    progress_position: int | None,
) -> CallbackList:
    """
    :return: the run's evaluation, then its checkpoints (when it has a checkpoint file and an interval), then its
        progress bar on line ``progress_position`` (``None``: no bar)
    """
    callbacks: list[BaseCallback] = [evaluation]
    if checkpoint_path is not None and checkpoint_interval_s is not None:
        callbacks.append(
            RunCheckpointCallback(
                checkpoint_path,
                evaluation,
                config.run_hash(),
                config.n_batches,
                checkpoint_interval_s,
                wall_time_s=start.wall_time_s,
                resumed_at=start.resumed_at,
            )
        )
    if progress_position is not None:

        def postfix() -> str:
            if not evaluation.evaluations_results:
                return ""
            return f"eval {evaluation.evaluations_results[-1].mean():.3f}"

        desc = f"{config.display_label()} s{config.seed}"
        callbacks.append(BatchProgressBarCallback(config.n_batches, desc=desc, postfix=postfix, position=progress_position))
    return CallbackList(callbacks)


def _summary(
    meta: dict[str, Any], evaluation: GreedyEvalCallback, model: Any, wall_time_s: float, resumed_at: list[int]
) -> dict[str, Any]:
    """:return: the summary of a run that trained ``model`` to the end, with the provenance ``meta``"""
    returns = np.asarray(evaluation.evaluations_results)
    return {
        **meta,
        "average_performance": float(returns.mean(axis=1).mean()),
        "final_mean_return": float(returns[-1].mean()),
        "mean_success_rate": float(np.asarray(evaluation.evaluations_successes).mean()),
        "final_success_rate": float(evaluation.evaluations_successes[-1].mean()),
        "n_evaluations": int(returns.shape[0]),
        "n_batches": int(model._n_updates),
        "num_timesteps": int(model.num_timesteps),
        "wall_time_s": wall_time_s,
        "resumed_at_batches": resumed_at,
        "finished_at": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    }


def train_into(
    config: RunConfig,
    out_dir: str | Path,
    *,
    tensorboard_log: str | None = None,
    progress: bool = False,
    progress_position: int = 0,
    verbose: int = 0,
    num_threads: int = 1,
    checkpoint_path: Path | None = None,
    checkpoint_interval_s: float | None = DEFAULT_CHECKPOINT_INTERVAL_S,
    build: Callable[..., Any] = build_model,
) -> dict[str, Any]:
    """
    Train one run and write its files into ``out_dir``; continue from ``checkpoint_path`` when it holds a
    checkpoint of this run.

    :param config: the run's config
    :param out_dir: an existing folder
    :param tensorboard_log: TensorBoard root (the run logs under ``<root>/<env slug>/<algo>_<run name>_1``)
    :param progress: show a progress bar over training batches
    :param progress_position: line of that bar (1 below a sweep's bar)
    :param verbose: SB3 verbosity (1 also prints every evaluation)
    :param num_threads: torch threads (``<= 0``: leave torch's default)
    :param checkpoint_path: the run's checkpoint file (:func:`~sb3_hindsight.experiments.storage.checkpoint_path_for`);
        ``None``: no checkpoints
    :param checkpoint_interval_s: seconds between checkpoints (``None``: write none, but still continue from one)
    :param build: what makes the new model, called as :func:`build_model` is (a study's variant of it)
    :return: the run summary (also written as ``summary.json``)
    """
    if num_threads > 0:
        th.set_num_threads(num_threads)
    out_dir = Path(out_dir)
    meta = result_metadata(config)
    tb_root = str(Path(tensorboard_log) / config.env_slug) if tensorboard_log else None
    env = make_goal_vec_env(config.env_id, n_envs=config.n_envs, seed=config.seed, env_kwargs=config.env_kwargs)
    eval_env = make_goal_vec_env(
        config.env_id, n_envs=config.n_eval_episodes, seed=eval_seed(config.seed), env_kwargs=config.env_kwargs
    )
    evaluation = GreedyEvalCallback(
        eval_env,
        eval_freq=config.eval_freq,
        n_eval_episodes=config.n_eval_episodes,
        log_path=out_dir,
        metadata=meta,
        verbose=verbose,
    )
    start = _start(config, env, evaluation, checkpoint_path, tb_root, verbose, build)
    started_at = time.time()
    start.model.learn(
        n_batches=config.n_batches,
        callback=_callbacks(
            config, evaluation, start, checkpoint_path, checkpoint_interval_s, progress_position if progress else None
        ),
        tb_log_name=f"{config.algo}_{config.run_name()}",
        reset_num_timesteps=not start.resumed_at,
    )
    wall = start.wall_time_s + time.time() - started_at
    n_updates = int(getattr(start.model, "_n_updates", 0))
    if n_updates != config.n_batches:
        raise RuntimeError(f"training stopped after {n_updates} of {config.n_batches} batches.")
    start.model.save(out_dir / "model.zip")
    with contextlib.suppress(Exception):
        start.model.logger.close()
    env.close()
    eval_env.close()
    write_atomic(out_dir / "config.yml", yaml.safe_dump(meta, sort_keys=False))
    summary = _summary(meta, evaluation, start.model, wall, start.resumed_at)
    write_atomic(out_dir / "summary.json", json.dumps(summary, indent=2, sort_keys=True, default=str))
    return summary


def execute_run(
    config: dict[str, Any],
    tensorboard_log: str | None = None,
    verbose: int = 0,
    num_threads: int = 1,
    checkpoint_path: str | None = None,
    checkpoint_interval_s: float | None = DEFAULT_CHECKPOINT_INTERVAL_S,
) -> dict[str, Any]:
    """
    Worker entry point (process pool or Ray task): train one run in a temporary folder and return its files.

    :param config: ``RunConfig.to_dict()``
    :param tensorboard_log: TensorBoard root on the worker
    :param verbose: SB3 verbosity
    :param num_threads: torch threads
    :param checkpoint_path: the run's checkpoint file on the worker's file system (a Ray node without the driver's
        file system keeps its own; a run continues from a checkpoint only on a node that has it)
    :param checkpoint_interval_s: seconds between checkpoints (``None``: none)
    :return: ``{"summary": ..., "files": {relative path: bytes}}``
    """
    run_config = RunConfig.from_dict(config)
    with tempfile.TemporaryDirectory(prefix="sb3h-run-") as tmp:
        summary = train_into(
            run_config,
            tmp,
            tensorboard_log=tensorboard_log,
            verbose=verbose,
            num_threads=num_threads,
            checkpoint_path=Path(checkpoint_path) if checkpoint_path is not None else None,
            checkpoint_interval_s=checkpoint_interval_s,
        )
        return {"summary": summary, "files": collect_files(Path(tmp))}


def run_single(
    config: RunConfig,
    log_folder: str | Path,
    *,
    tensorboard_log: str | None = None,
    progress: bool = False,
    progress_position: int = 0,
    verbose: int = 0,
    num_threads: int = 1,
    force: bool = False,
    checkpoint_interval_s: float | None = DEFAULT_CHECKPOINT_INTERVAL_S,
    build: Callable[..., Any] = build_model,
) -> tuple[Path, dict[str, Any], bool]:
    """
    Train one run in this process and store it (skipped when it already finished, unless ``force``).

    :param config: the run's config
    :param log_folder: results root
    :param tensorboard_log: TensorBoard root
    :param progress: progress bar over batches
    :param progress_position: line of that bar
    :param verbose: SB3 verbosity
    :param num_threads: torch threads
    :param force: retrain and replace a finished run (from the start, not from a checkpoint)
    :param checkpoint_interval_s: seconds between checkpoints of the run (``None``: none); it continues from its
        checkpoint either way
    :param build: what makes a new model, called as :func:`build_model` is (a study's variant of it)
    :return: ``(run folder, summary, whether it was trained now)``
    """
    run_dir = run_dir_for(config, log_folder)
    if is_finished(run_dir) and not force:
        return run_dir, load_summary(run_dir), False
    clean_stale_temporaries(log_folder)
    checkpoint = checkpoint_path_for(run_dir)
    if force:
        checkpoint.unlink(missing_ok=True)
    with temporary_run_folder(run_dir) as tmp:
        summary = train_into(
            config,
            tmp,
            tensorboard_log=tensorboard_log,
            progress=progress,
            progress_position=progress_position,
            verbose=verbose,
            num_threads=num_threads,
            checkpoint_path=checkpoint,
            checkpoint_interval_s=checkpoint_interval_s,
            build=build,
        )
        replace_run(tmp, run_dir)
    checkpoint.unlink(missing_ok=True)
    return run_dir, summary, True
