"""
Resumable sweeps: every run of a sweep that has not finished, on a local process pool, in this process or on Ray.

Workers (local processes or Ray tasks) train a run with :func:`~sb3_hindsight.experiments.training.execute_run`
and send its files back to the driver, which stores them (:func:`~sb3_hindsight.experiments.storage.store_run`):
Ray nodes need no shared file system. A run in progress writes a checkpoint beside its folder every ten minutes,
and the next sweep continues it from there exactly, so an interrupted sweep loses at most the last minutes of each
run that was in flight.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import threading
import traceback
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from sb3_hindsight.experiments.config import RunConfig
from sb3_hindsight.experiments.storage import checkpoint_path_for, clean_stale_temporaries, is_finished, run_dir_for, store_run
from sb3_hindsight.experiments.training import DEFAULT_CHECKPOINT_INTERVAL_S, execute_run, run_single

# ``(config, run folder)`` of each run to train
_Todo = list[tuple[RunConfig, Path]]
# takes ``(config, run folder, a worker's outcome)``: the result of ``execute_run`` or the exception it raised
_Record = Callable[[RunConfig, Path, Any], None]
# gives the arguments of ``execute_run`` for ``(config, run folder)``
_WorkerArgs = Callable[[RunConfig, Path], tuple[Any, ...]]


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


@dataclass
class _Recorder:
    """Records each run's outcome in the sweep's result and progress bar, and passes each finished run to ``on_result``."""

    result: SweepResult
    bar: Any
    on_result: Callable[[Path, dict[str, Any]], None] | None

    def finished(self, run_dir: Path, summary: dict[str, Any]) -> None:
        """A run that is stored in ``run_dir``."""
        self.result.finished.append((run_dir, summary))
        self.bar.set_postfix_str(f"last {summary['average_performance']:.3f}", refresh=False)
        if self.on_result is not None:
            self.on_result(run_dir, summary)
        self.bar.update(1)

    def failed(self, config: RunConfig, error: BaseException) -> None:
        """A run that raised ``error``."""
        text = "".join(traceback.format_exception_only(type(error), error)).strip()
        self.result.failed.append((config, text))
        self.bar.write(f"run {config.run_name()} ({config.display_label()}) failed: {text}")
        self.bar.update(1)

    def outcome(self, config: RunConfig, run_dir: Path, outcome: dict[str, Any] | BaseException) -> None:
        """A worker's outcome: store the files of a finished run (and drop its checkpoint), or record the failure."""
        if isinstance(outcome, BaseException):
            self.failed(config, outcome)
            return
        store_run(outcome["files"], run_dir)
        checkpoint_path_for(run_dir).unlink(missing_ok=True)
        self.finished(run_dir, outcome["summary"])


@dataclass(frozen=True)
class _Training:
    """How a sweep trains each of its runs (:func:`run_sweep`'s arguments of the same names)."""

    log_folder: str | Path
    tensorboard_log: str | None
    progress: bool
    verbose: int
    num_threads: int
    checkpoint_interval_s: float | None

    def worker_args(self, config: RunConfig, run_dir: Path) -> tuple[Any, ...]:
        """:return: the arguments of :func:`~sb3_hindsight.experiments.training.execute_run` for one run"""
        checkpoint = str(checkpoint_path_for(run_dir).resolve())
        return config.to_dict(), self.tensorboard_log, self.verbose, self.num_threads, checkpoint, self.checkpoint_interval_s

    def run_here(self, config: RunConfig) -> dict[str, Any]:
        """
        Train and store one run in this process (its progress bar below the sweep's).

        :param config: the run's config
        :return: its summary
        """
        _, summary, _ = run_single(
            config,
            self.log_folder,
            tensorboard_log=self.tensorboard_log,
            progress=self.progress,
            progress_position=1,
            verbose=self.verbose,
            num_threads=self.num_threads,
            checkpoint_interval_s=self.checkpoint_interval_s,
        )
        return summary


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
    todo: _Todo = []
    for config in configs:
        run_dir = run_dir_for(config, log_folder)
        if is_finished(run_dir):
            result.skipped.append(run_dir)
        else:
            todo.append((config, run_dir))
    if address is not None:
        backend = "ray"
    workers = workers or default_workers()
    training = _Training(log_folder, tensorboard_log, progress, verbose, num_threads, checkpoint_interval_s)
    bar = _progress(len(configs), len(result.skipped), progress)
    record = _Recorder(result, bar, on_result)
    with _sigterm_as_exit(), contextlib.closing(bar):
        if not todo:
            pass
        elif backend == "ray":
            _run_ray(todo, record.outcome, workers if address is None else None, address, verbose, training.worker_args)
        elif backend == "process" and workers == 1:
            _run_here(todo, record, training.run_here)
        elif backend == "process":
            _run_pool(todo, record.outcome, workers, training.worker_args)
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


def _run_here(todo: _Todo, record: _Recorder, train: Callable[[RunConfig], dict[str, Any]]) -> None:
    """Train the runs one after the other in this process with ``train``, which stores each and returns its summary."""
    for config, run_dir in todo:
        try:
            summary = train(config)
        except Exception as error:  # noqa: BLE001 - one failed run must not stop the sweep
            record.failed(config, error)
            continue
        record.finished(run_dir, summary)


def _run_pool(todo: _Todo, record: _Record, workers: int, worker_args: _WorkerArgs) -> None:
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
    todo: _Todo, record: _Record, workers: int | None, address: str | None, verbose: int, worker_args: _WorkerArgs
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
