"""
Training runs and resumable sweeps.

A run lives in ``<log folder>/<algo>/<env slug>_s<seed>_<run hash>/`` (rl-zoo's ``<algo>/<env>_<id>`` layout, so
rl-zoo's ``all_plots`` finds ``evaluations.npz``), where the run hash covers the full resolved config plus seed:
results of different configs never share a folder. A run folder holds ``model.zip``, ``config.yml``
(resolved config and provenance), ``evaluations.npz`` and ``summary.json``. It is written in a hidden temporary
folder next to it and renamed into place when the run has finished, so a folder that exists is complete. A run in
progress writes a checkpoint beside its folder every ten minutes (:mod:`sb3_hindsight.experiments.checkpoint`), and
the next sweep continues it from there exactly, so an interrupted sweep loses at most the last minutes of each run
that was in flight. Workers (local processes or Ray tasks) send the files of a finished run back to the driver,
which stores them: Ray nodes need no shared file system.
"""

from __future__ import annotations

import contextlib
import importlib
import io
import json
import multiprocessing
import os
import shutil
import signal
import socket
import tempfile
import threading
import time
import traceback
import uuid
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import yaml

from sb3_hindsight.experiments.config import ConfigError, RunConfig, model_arguments, model_hyperparams
from sb3_hindsight.experiments.metadata import run_metadata

if TYPE_CHECKING:
    from stable_baselines3.common.base_class import BaseAlgorithm

#: Files of a finished run folder.
RUN_FILES = ("model.zip", "config.yml", "evaluations.npz", "summary.json")
#: Seconds between two checkpoints of a run in progress (shorter runs write none).
DEFAULT_CHECKPOINT_INTERVAL_S = 600.0


def get_algos() -> dict[str, type[BaseAlgorithm]]:
    """:return: ``sb3_hindsight.ALGOS`` (name to class)"""
    return dict(importlib.import_module("sb3_hindsight").ALGOS)


def run_dir_for(config: RunConfig, log_folder: str | Path) -> Path:
    """
    :param config: the run's config
    :param log_folder: root of the results
    :return: the run's folder ``<log_folder>/<algo>/<env slug>_s<seed>_<run hash>``
    """
    return Path(log_folder) / config.algo / config.run_name()


def checkpoint_path_for(run_dir: Path) -> Path:
    """
    :param run_dir: a run folder
    :return: the file of the run's checkpoint while it is in progress (hidden, beside the folder)
    """
    return run_dir.parent / f".checkpoint-{run_dir.name}.pkl.gz"


def is_finished(run_dir: Path) -> bool:
    """
    :param run_dir: a run folder
    :return: whether the run finished (folders appear complete, by rename)
    """
    return (run_dir / "summary.json").is_file()


def print_dry_run(run_dirs: Sequence[Path], name: str = "sweep") -> list[Path]:
    """
    Print ``to train: <folder>`` for each run that has not finished (and, below it, the checkpoint it would continue
    from, if any), then ``<name>: dry run, N finished, M to train``.

    :param run_dirs: the folders of the runs a command would train
    :param name: the command, for the last line
    :return: the folders of the runs that have not finished
    """
    to_train = [run_dir for run_dir in run_dirs if not is_finished(run_dir)]
    for run_dir in to_train:
        print(f"to train: {run_dir}")
        checkpoint = checkpoint_path_for(run_dir)
        if checkpoint.exists():
            print(f"  continues from its checkpoint {checkpoint}")
    print(f"{name}: dry run, {len(run_dirs) - len(to_train)} finished, {len(to_train)} to train", flush=True)
    return to_train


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


def _write_text_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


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
    :param checkpoint_path: the run's checkpoint file (:func:`checkpoint_path_for`); ``None``: no checkpoints
    :param checkpoint_interval_s: seconds between checkpoints (``None``: write none, but still continue from one)
    :return: the run summary (also written as ``summary.json``)
    """
    import torch as th
    from stable_baselines3.common.callbacks import BaseCallback, CallbackList

    from sb3_hindsight.envs import make_goal_vec_env
    from sb3_hindsight.evaluation import BatchProgressBarCallback, GreedyEvalCallback, eval_seed
    from sb3_hindsight.experiments.checkpoint import RunCheckpointCallback, read_checkpoint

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
    checkpoint = read_checkpoint(checkpoint_path, config.run_hash()) if checkpoint_path is not None else None
    if checkpoint is None:
        model = build_model(config, env, tensorboard_log=tb_root, verbose=verbose)
        previous_wall, resumed_at = 0.0, []
    else:
        try:
            model = get_algos()[config.algo].load(
                io.BytesIO(checkpoint["model"]), env=env, device=config.device, tensorboard_log=tb_root, verbose=verbose
            )
            evaluation.set_state(checkpoint["evaluation"])
        except Exception as error:  # noqa: BLE001 - e.g. a checkpoint of an older version of an env
            raise RuntimeError(
                f"The checkpoint {checkpoint_path} cannot be continued ({type(error).__name__}: {error}); it is kept: "
                "delete it to train the run from the start."
            ) from error
        previous_wall, resumed_at = checkpoint["wall_time_s"], [*checkpoint["resumed_at"], checkpoint["n_updates"]]
        if verbose >= 1:
            print(f"{config.run_name()}: continuing from its checkpoint at batch {checkpoint['n_updates']}")
    callbacks: list[BaseCallback] = [evaluation]
    if checkpoint_path is not None and checkpoint_interval_s is not None:
        callbacks.append(
            RunCheckpointCallback(
                checkpoint_path,
                evaluation,
                config.run_hash(),
                config.n_batches,
                checkpoint_interval_s,
                wall_time_s=previous_wall,
                resumed_at=resumed_at,
            )
        )
    if progress:

        def postfix() -> str:
            if not evaluation.evaluations_results:
                return ""
            return f"eval {evaluation.evaluations_results[-1].mean():.3f}"

        desc = f"{config.display_label()} s{config.seed}"
        callbacks.append(BatchProgressBarCallback(config.n_batches, desc=desc, postfix=postfix, position=progress_position))
    start = time.time()
    model.learn(
        n_batches=config.n_batches,
        callback=CallbackList(callbacks),
        tb_log_name=f"{config.algo}_{config.run_name()}",
        reset_num_timesteps=checkpoint is None,
    )
    wall = previous_wall + time.time() - start
    n_updates = int(getattr(model, "_n_updates", 0))
    if n_updates != config.n_batches:
        raise RuntimeError(f"training stopped after {n_updates} of {config.n_batches} batches.")
    model.save(out_dir / "model.zip")
    with contextlib.suppress(Exception):
        model.logger.close()
    env.close()
    eval_env.close()
    _write_text_atomic(out_dir / "config.yml", yaml.safe_dump(meta, sort_keys=False))
    returns = np.asarray(evaluation.evaluations_results)
    summary = {
        **meta,
        "average_performance": float(returns.mean(axis=1).mean()),
        "final_mean_return": float(returns[-1].mean()),
        "mean_success_rate": float(np.asarray(evaluation.evaluations_successes).mean()),
        "final_success_rate": float(evaluation.evaluations_successes[-1].mean()),
        "n_evaluations": int(returns.shape[0]),
        "n_batches": n_updates,
        "num_timesteps": int(model.num_timesteps),
        "wall_time_s": wall,
        "resumed_at_batches": resumed_at,
        "finished_at": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    }
    _write_text_atomic(out_dir / "summary.json", json.dumps(summary, indent=2, sort_keys=True, default=str))
    return summary


def collect_files(folder: Path) -> dict[str, bytes]:
    """
    :param folder: a folder
    :return: ``{relative path: contents}`` of every file below it
    """
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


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


def store_run(files: dict[str, bytes], run_dir: Path) -> bool:
    """
    Store a finished run atomically: write into a hidden temporary sibling folder, then rename it to ``run_dir``.

    :param files: ``{relative path: contents}``
    :param run_dir: the run's folder
    :return: ``False`` when ``run_dir`` already held a finished run (kept; the new files are dropped)
    """
    run_dir.parent.mkdir(parents=True, exist_ok=True)
    tmp = temp_sibling(run_dir)
    tmp.mkdir()
    try:
        for rel, data in files.items():
            path = tmp / rel
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(data)
        if run_dir.exists() and not is_finished(run_dir):
            shutil.rmtree(run_dir)  # leftovers of an old layout or a hand edit: never a finished run
        try:
            os.rename(tmp, run_dir)
        except OSError:
            if is_finished(run_dir):
                return False
            raise
        return True
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)


def temp_sibling(path: Path, kind: str = "tmp") -> Path:
    """
    :param path: a run folder or a checkpoint file
    :param kind: ``"tmp"`` (being written) or ``"old"`` (being replaced)
    :return: a hidden sibling name that records which process owns it, ``.<kind>-<name>-<host>-<pid>-<random>``
        (:func:`clean_stale_temporaries` removes it once that process has died)
    """
    return path.parent / f".{kind}-{path.name}-{socket.gethostname()}-{os.getpid()}-{uuid.uuid4().hex[:8]}"


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def clean_stale_temporaries(log_folder: str | Path) -> list[Path]:
    """
    Remove the hidden temporary folders (and checkpoint files) of runs whose process died (e.g. a killed sweep) on
    this host.

    :param log_folder: results root
    :return: the folders and files removed
    """
    removed = []
    host = socket.gethostname()
    for tmp in [*Path(log_folder).glob("*/.tmp-*"), *Path(log_folder).glob("*/.old-*")]:
        parts = tmp.name.rsplit("-", 2)
        if len(parts) != 3 or not parts[0].endswith(f"-{host}") or not parts[1].isdigit() or _pid_alive(int(parts[1])):
            continue
        if tmp.is_dir():
            shutil.rmtree(tmp, ignore_errors=True)
        else:
            tmp.unlink(missing_ok=True)
        removed.append(tmp)
    return removed


def load_summary(run_dir: Path) -> dict[str, Any]:
    """
    :param run_dir: a finished run folder
    :return: its ``summary.json``
    """
    return json.loads((run_dir / "summary.json").read_text())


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
    :return: ``(run folder, summary, whether it was trained now)``
    """
    run_dir = run_dir_for(config, log_folder)
    if is_finished(run_dir) and not force:
        return run_dir, load_summary(run_dir), False
    run_dir.parent.mkdir(parents=True, exist_ok=True)
    clean_stale_temporaries(log_folder)
    checkpoint = checkpoint_path_for(run_dir)
    if force:
        checkpoint.unlink(missing_ok=True)
    tmp = temp_sibling(run_dir)
    tmp.mkdir()
    try:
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
        )
        if run_dir.exists():
            old = temp_sibling(run_dir, "old")
            os.rename(run_dir, old)
            shutil.rmtree(old, ignore_errors=True)
        os.rename(tmp, run_dir)
        checkpoint.unlink(missing_ok=True)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    return run_dir, summary, True


@dataclass
class SweepResult:
    """
    Outcome of :func:`run_sweep`.

    :param finished: ``(run folder, summary)`` of runs trained now
    :param skipped: run folders that had finished before
    :param failed: ``(config, error text)`` of runs that raised
    """

    finished: list[tuple[Path, dict[str, Any]]] = field(default_factory=list)
    skipped: list[Path] = field(default_factory=list)
    failed: list[tuple[RunConfig, str]] = field(default_factory=list)


def expand_sweep(
    base: Callable[[dict[str, Any], int], RunConfig], settings: Sequence[dict[str, Any]], seeds: Sequence[int]
) -> list[RunConfig]:
    """
    :param base: builds a run's config from ``(grid setting, seed)``
    :param settings: grid settings
    :param seeds: seeds
    :return: every setting times every seed (setting-major), duplicates removed
    """
    configs: dict[str, RunConfig] = {}
    for setting in settings:
        for seed in seeds:
            config = base(setting, seed)
            configs.setdefault(config.run_hash(), config)
    return list(configs.values())


def default_workers() -> int:
    """:return: the number of cores this process may use"""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def _progress(total: int, initial: int, enabled: bool) -> Any:
    from tqdm.auto import tqdm

    return tqdm(total=total, initial=initial, desc="runs", unit="run", disable=not enabled, dynamic_ncols=True)


def run_sweep(
    configs: Sequence[RunConfig],
    log_folder: str | Path,
    *,
    workers: int | None = None,
    backend: str = "process",
    address: str | None = None,
    tensorboard_log: str | None = None,
    progress: bool = False,
    verbose: int = 0,
    num_threads: int = 1,
    on_result: Callable[[Path, dict[str, Any]], None] | None = None,
    checkpoint_interval_s: float | None = DEFAULT_CHECKPOINT_INTERVAL_S,
) -> SweepResult:
    """
    Run every config not finished yet, in parallel, storing each run as soon as it finishes.

    :param configs: the runs (e.g. from :func:`expand_sweep`)
    :param log_folder: results root
    :param workers: parallel runs (default: the usable cores; with Ray and an address: the cluster decides)
    :param backend: ``"process"`` (a local process pool; ``workers=1`` trains in this process) or ``"ray"``
    :param address: Ray cluster address (implies ``backend="ray"``); ``None`` with Ray starts a private local Ray
    :param tensorboard_log: TensorBoard root (on the worker's file system)
    :param progress: progress bars over runs (and over batches when training in this process)
    :param verbose: SB3 verbosity
    :param num_threads: torch threads per run
    :param on_result: called with ``(run folder, summary)`` after each run is stored
    :param checkpoint_interval_s: seconds between checkpoints of each run (``None``: none); unfinished runs continue
        from their checkpoints either way
    :return: what was trained, skipped and failed
    """
    result = SweepResult()
    clean_stale_temporaries(log_folder)
    todo: list[tuple[RunConfig, Path]] = []
    for config in configs:
        run_dir = run_dir_for(config, log_folder)
        if is_finished(run_dir):
            result.skipped.append(run_dir)
        else:
            todo.append((config, run_dir))
    if address is not None:
        backend = "ray"
    workers = workers or default_workers()
    bar = _progress(len(configs), len(result.skipped), progress)

    def record(config: RunConfig, run_dir: Path, outcome: dict[str, Any] | BaseException) -> None:
        if isinstance(outcome, BaseException):
            text = "".join(traceback.format_exception_only(type(outcome), outcome)).strip()
            result.failed.append((config, text))
            bar.write(f"run {config.run_name()} ({config.display_label()}) failed: {text}")
        else:
            store_run(outcome["files"], run_dir)
            checkpoint_path_for(run_dir).unlink(missing_ok=True)
            result.finished.append((run_dir, outcome["summary"]))
            bar.set_postfix_str(f"last {outcome['summary']['average_performance']:.3f}", refresh=False)
            if on_result is not None:
                on_result(run_dir, outcome["summary"])
        bar.update(1)

    def worker_args(config: RunConfig, run_dir: Path) -> tuple[Any, ...]:
        """The arguments of :func:`execute_run` for one run."""
        checkpoint = str(checkpoint_path_for(run_dir).resolve())
        return config.to_dict(), tensorboard_log, verbose, num_threads, checkpoint, checkpoint_interval_s

    with _sigterm_as_exit(), contextlib.closing(bar):
        if not todo:
            pass
        elif backend == "ray":
            _run_ray(todo, record, workers if address is None else None, address, verbose, worker_args)
        elif backend == "process" and workers == 1:
            for config, run_dir in todo:
                try:
                    _, summary, _ = run_single(
                        config,
                        log_folder,
                        tensorboard_log=tensorboard_log,
                        progress=progress,
                        progress_position=1,
                        verbose=verbose,
                        num_threads=num_threads,
                        checkpoint_interval_s=checkpoint_interval_s,
                    )
                except Exception as error:  # noqa: BLE001 - one failed run must not stop the sweep
                    record(config, run_dir, error)
                    continue
                result.finished.append((run_dir, summary))
                bar.set_postfix_str(f"last {summary['average_performance']:.3f}", refresh=False)
                if on_result is not None:
                    on_result(run_dir, summary)
                bar.update(1)
        elif backend == "process":
            _run_pool(todo, record, workers, worker_args)
        else:
            raise ValueError(f"unknown backend {backend!r} (use 'process' or 'ray').")
    return result


@contextlib.contextmanager
def _sigterm_as_exit() -> Iterator[None]:
    """
    Let SIGTERM (``kill``, a job scheduler) end the sweep by ``SystemExit``, so that it stops its workers on the way out;
    the default action would end this process alone and leave each worker training a run nobody stores.
    Signal handlers can only be set from the main thread; elsewhere SIGTERM keeps its handler.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def exit_on_sigterm(signum: int, frame: Any) -> None:
        raise SystemExit(128 + signum)

    previous = signal.signal(signal.SIGTERM, exit_on_sigterm)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous if previous is not None else signal.SIG_DFL)


def _run_pool(
    todo: list[tuple[RunConfig, Path]],
    record: Callable[[RunConfig, Path, Any], None],
    workers: int,
    worker_args: Callable[[RunConfig, Path], tuple[Any, ...]],
) -> None:
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=min(workers, len(todo)), mp_context=context) as pool:
        futures: dict[Future, tuple[RunConfig, Path]] = {
            pool.submit(execute_run, *worker_args(config, run_dir)): (config, run_dir) for config, run_dir in todo
        }
        try:
            pending = set(futures)
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    config, run_dir = futures[future]
                    error = future.exception()
                    record(config, run_dir, error if error is not None else future.result())
        except BaseException:
            _stop_pool(pool)
            raise


def _stop_pool(pool: ProcessPoolExecutor) -> None:
    """Cancel the runs not started and end the running ones: ``shutdown`` alone would let each finish first."""
    workers = list((pool._processes or {}).values())  # no public handle on the workers before Python 3.14
    pool.shutdown(wait=False, cancel_futures=True)
    for worker in workers:
        worker.terminate()
    for worker in workers:
        worker.join()


@contextlib.contextmanager
def _ray_session(address: str | None, workers: int | None, verbose: int) -> Iterator[Any]:
    if address is None:  # a private single-node Ray: keep it on loopback, without usage reporting
        os.environ.setdefault("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")
        os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    try:
        import ray
    except ImportError as error:  # pragma: no cover - depends on the environment
        raise RuntimeError('Ray is not installed: pip install "ray[default]" (or use the default process pool).') from error
    kwargs: dict[str, Any] = {"log_to_driver": verbose > 0, "ignore_reinit_error": True}
    if address is None:  # "local": not RAY_ADDRESS's cluster, nor one that `ray start` left running on this machine
        kwargs.update(address="local", num_cpus=workers, include_dashboard=False)
    else:
        kwargs["address"] = address
    ray.init(**kwargs)
    try:
        yield ray
    finally:
        ray.shutdown()


def _run_ray(
    todo: list[tuple[RunConfig, Path]],
    record: Callable[[RunConfig, Path, Any], None],
    workers: int | None,
    address: str | None,
    verbose: int,
    worker_args: Callable[[RunConfig, Path], tuple[Any, ...]],
) -> None:
    with _ray_session(address, workers, verbose) as ray:
        task = ray.remote(num_cpus=1, max_retries=0)(execute_run)
        refs = {task.remote(*worker_args(config, run_dir)): (config, run_dir) for config, run_dir in todo}
        try:
            while refs:
                done, _ = ray.wait(list(refs), num_returns=1)
                for ref in done:
                    config, run_dir = refs.pop(ref)
                    try:
                        outcome: Any = ray.get(ref)
                    except Exception as error:  # noqa: BLE001 - reported per run
                        outcome = getattr(error, "cause", None) or error
                    record(config, run_dir, outcome)
        except BaseException:
            for ref in refs:
                with contextlib.suppress(Exception):
                    ray.cancel(ref, force=True)
            raise
