"""
The ``sb3-hindsight`` command (also ``python -m sb3_hindsight``): ``train``, ``sweep`` and ``report``.

Flags are named like rl-baselines3-zoo's ``train.py``. Examples::

    sb3-hindsight train --algo hpg --env sb3_hindsight/BitFlipping8-v0 --seed 0 -P
    sb3-hindsight sweep --algo hpg --env sb3_hindsight/BitFlipping8-v0 --grid learning_rate=R1 --runs 10
    sb3-hindsight report logs/

Configuration problems (unknown algorithm, environment or hyperparameter name, bad values) are reported in one
sentence on stderr with exit code 2.
"""

from __future__ import annotations

import argparse
import difflib
import importlib
import shlex
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from sb3_hindsight.envs.registration import register_third_party
from sb3_hindsight.experiments.config import (
    ConfigError,
    RunConfig,
    grid_settings,
    model_arguments,
    parse_grid,
    parse_hyperparams,
    resolve_run_config,
)
from sb3_hindsight.experiments.training import DEFAULT_CHECKPOINT_INTERVAL_S, get_algos

PROG = "sb3-hindsight"


def _add_run_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--algo", required=True, help="algorithm: a key of sb3_hindsight.ALGOS (hpg, gcpg, hac, hahc, hppo)")
    parser.add_argument("--env", required=True, help="environment id, e.g. sb3_hindsight/FourRooms-v0")
    parser.add_argument(
        "-conf", "--conf-file", default=None, help="rl-zoo style yaml of hyperparameters (default: zoo_configs/<algo>.yml)"
    )
    parser.add_argument(
        "--variant",
        default=None,
        help="use config entry '<env>-<VARIANT>' (default: '<env>-bs<N>' with --batch-size N when present, else '<env>')",
    )
    parser.add_argument("--seed", type=int, default=0, help="run seed (a sweep uses SEED, SEED+1, ...; default 0)")
    parser.add_argument("--n-batches", type=int, default=None, help="training batches (overrides the config)")
    parser.add_argument("--batch-size", type=int, default=None, help="episodes per training batch (overrides the config)")
    parser.add_argument("--eval-freq", type=int, default=None, help="training batches between evaluations")
    parser.add_argument("--eval-episodes", type=int, default=None, help="greedy episodes per evaluation (default 256)")
    parser.add_argument(
        "-params",
        "--hyperparams",
        nargs="+",
        default=None,
        metavar="NAME=VALUE",
        help="override hyperparameters; values are Python literals (rl-zoo's NAME:VALUE works too)",
    )
    parser.add_argument("-f", "--log-folder", default="logs", help="results root (default: logs)")
    parser.add_argument("-tb", "--tensorboard-log", default="", help="TensorBoard log folder (default: none)")
    parser.add_argument("--device", default="cpu", help="torch device (default: cpu)")
    parser.add_argument("--num-threads", type=int, default=1, help="torch threads per run (default 1; <= 0: torch's default)")
    parser.add_argument(
        "--checkpoint-minutes",
        type=float,
        default=DEFAULT_CHECKPOINT_INTERVAL_S / 60,
        help="minutes between checkpoints of a run in progress, from which an unfinished run continues exactly "
        "(default 10; 0: none)",
    )
    parser.add_argument("--label", default=None, help="name of the algorithm in reports (default: e.g. HPG, HPG+B, HAC_MC)")
    parser.add_argument("--gym-packages", nargs="+", default=[], help="extra modules to import to register environments")
    parser.add_argument("--verbose", type=int, default=0, help="SB3 verbosity (1 prints logs and every evaluation)")
    parser.add_argument("-P", "--progress", action="store_true", help="show progress bars")


def build_parser() -> argparse.ArgumentParser:
    """:return: the argument parser of ``sb3-hindsight``"""
    parser = argparse.ArgumentParser(prog=PROG, description="Hindsight policy gradient experiments (thesis protocol).")
    commands = parser.add_subparsers(dest="command", required=True)

    train = commands.add_parser("train", help="train one run: model, config, evaluations.npz and summary")
    _add_run_arguments(train)
    train.add_argument("--force", action="store_true", help="retrain even if this exact run has finished before")

    sweep = commands.add_parser("sweep", help="every grid setting times every seed, in parallel, resumable")
    _add_run_arguments(sweep)
    sweep.add_argument(
        "--grid",
        nargs="+",
        default=None,
        metavar="NAME=V1,V2",
        help="values to search per hyperparameter (a list, or a thesis range R1, R2, R3)",
    )
    sweep.add_argument("--runs", type=int, default=10, help="seeds per setting (default 10)")
    sweep.add_argument("--workers", type=int, default=None, help="parallel runs (default: the usable cores)")
    sweep.add_argument("--address", default=None, help="address of a running Ray cluster (e.g. 10.0.0.1:6379 or auto)")
    sweep.add_argument(
        "--backend",
        choices=("process", "ray"),
        default=None,
        help="local process pool (default) or Ray (a local Ray without --address)",
    )
    sweep.add_argument("--dry-run", action="store_true", help="list the runs that are not finished yet and train nothing")

    reproduce = commands.add_parser("reproduce", help="run the sweeps of a cells file (benchmarks/cells.yml), resumable")
    reproduce.add_argument("cells", help="cells file: sweeps grouped in named parts")
    reproduce.add_argument("--only", nargs="+", default=None, metavar="PART", help="run these parts only (default: all)")
    reproduce.add_argument("--list", action="store_true", help="list the parts and their cells, and run nothing")
    reproduce.add_argument("--dry-run", action="store_true", help="list the runs that are not finished yet and train nothing")
    reproduce.add_argument("--workers", type=int, default=None, help="parallel runs per sweep (default: the usable cores)")
    reproduce.add_argument("--backend", choices=("process", "ray"), default=None, help="as for sweep")
    reproduce.add_argument("--address", default=None, help="address of a running Ray cluster, as for sweep")
    reproduce.add_argument("--no-reports", action="store_true", help="skip the reports of the cells' folders after the runs")

    report = commands.add_parser("report", help="tables and plots in the thesis's format from a results folder")
    report.add_argument("log_folder", help="results root (searched recursively for evaluations.npz)")
    report.add_argument("--out", default=None, help="output folder (default: LOG_FOLDER/report)")
    report.add_argument("--n-resamples", type=int, default=9999, help="bootstrap resamples (default 9999)")
    report.add_argument("--confidence-level", type=float, default=0.95, help="confidence level of the bands")
    report.add_argument(
        "--bootstrap-method", default="percentile", choices=("percentile", "basic", "BCa"), help="scipy bootstrap method"
    )
    return parser


def _check_env(env_id: str, gym_packages: Sequence[str]) -> None:
    import gymnasium as gym

    for module in gym_packages:
        try:
            importlib.import_module(module)
        except ImportError as error:
            raise ConfigError(f"cannot import gym package {module!r}: {error}.") from error
    register_third_party(env_id)
    if env_id in gym.registry:
        return
    close = difflib.get_close_matches(env_id, list(gym.registry), n=1)
    hint = f"; did you mean {close[0]!r}?" if close else "."
    raise ConfigError(f"unknown environment {env_id!r}{hint}")


def _validated(args: argparse.Namespace) -> tuple[type, set[str] | None]:
    algos = get_algos()
    if args.algo not in algos:
        raise ConfigError(f"unknown algorithm {args.algo!r}; choose one of: {', '.join(sorted(algos))}.")
    _check_env(args.env, args.gym_packages)
    algo_class = algos[args.algo]
    return algo_class, model_arguments(algo_class)


def _resolve(args: argparse.Namespace, seed: int, overrides: dict[str, Any], allowed: set[str] | None) -> RunConfig:
    return resolve_run_config(
        args.algo,
        args.env,
        seed=seed,
        conf_file=args.conf_file,
        variant=args.variant,
        hyperparams=overrides,
        n_batches=args.n_batches,
        batch_size=args.batch_size,
        eval_freq=args.eval_freq,
        n_eval_episodes=args.eval_episodes,
        device=args.device,
        label=args.label,
        allowed_args=allowed,
    )


def _summary_line(run_dir: Path, summary: dict[str, Any], trained: bool = True) -> str:
    config = summary["config"]
    status = "" if trained else " (already finished; --force retrains)"
    if trained and summary.get("resumed_at_batches"):
        status = f" (continued from its checkpoint at batch {', '.join(map(str, summary['resumed_at_batches']))})"
    return (
        f"{summary.get('label', config['algo'])} {config['env_id']} seed={config['seed']}: average performance "
        f"{summary['average_performance']:.4f} over {summary['n_evaluations']} evaluations (final "
        f"{summary['final_mean_return']:.3f}, success rate {summary['final_success_rate']:.1%}) -> {run_dir}{status}"
    )


def _checkpoint_interval_s(args: argparse.Namespace) -> float | None:
    if args.checkpoint_minutes < 0:
        raise ConfigError(f"--checkpoint-minutes must be 0 (no checkpoints) or positive, got {args.checkpoint_minutes}.")
    return args.checkpoint_minutes * 60 if args.checkpoint_minutes > 0 else None


def cmd_train(args: argparse.Namespace) -> int:
    """:param args: parsed ``train`` arguments
    :return: exit code"""
    from sb3_hindsight.experiments.training import run_single

    _, allowed = _validated(args)
    config = _resolve(args, args.seed, parse_hyperparams(args.hyperparams), allowed)
    run_dir, summary, trained = run_single(
        config,
        args.log_folder,
        tensorboard_log=args.tensorboard_log or None,
        progress=args.progress,
        verbose=args.verbose,
        num_threads=args.num_threads,
        force=args.force,
        checkpoint_interval_s=_checkpoint_interval_s(args),
    )
    print(_summary_line(run_dir, summary, trained))
    return 0


def cmd_sweep(args: argparse.Namespace) -> int:
    """:param args: parsed ``sweep`` arguments
    :return: exit code"""
    import numpy as np
    from tqdm.auto import tqdm

    from sb3_hindsight.experiments.report import count_noun
    from sb3_hindsight.experiments.scheduling import expand_sweep, print_dry_run, run_sweep
    from sb3_hindsight.experiments.storage import is_finished, load_summary, run_dir_for

    _, allowed = _validated(args)
    if args.runs < 1:
        raise ConfigError(f"--runs must be at least 1, got {args.runs}.")
    overrides = parse_hyperparams(args.hyperparams)
    grid = parse_grid(args.grid)
    settings = grid_settings(grid)
    seeds = [args.seed + i for i in range(args.runs)]
    configs = expand_sweep(lambda setting, seed: _resolve(args, seed, {**overrides, **setting}, allowed), settings, seeds)
    print(
        f"sweep: {count_noun(len(settings), 'setting')} x {count_noun(len(seeds), 'seed')} = "
        f"{count_noun(len(configs), 'run')} in {args.log_folder}",
        flush=True,
    )
    if args.dry_run:
        print_dry_run([run_dir_for(config, args.log_folder) for config in configs])
        return 0
    result = run_sweep(
        configs,
        args.log_folder,
        workers=args.workers,
        backend=args.backend or ("ray" if args.address else "process"),
        address=args.address,
        tensorboard_log=args.tensorboard_log or None,
        progress=args.progress,
        verbose=args.verbose,
        num_threads=args.num_threads,
        checkpoint_interval_s=_checkpoint_interval_s(args),
        on_result=lambda run_dir, summary: tqdm.write(_summary_line(run_dir, summary), file=sys.stdout),
    )
    print(
        f"sweep: {count_noun(len(result.finished), 'run')} trained, {len(result.skipped)} skipped (finished before), "
        f"{len(result.failed)} failed",
        flush=True,
    )
    by_setting: dict[str, list[float]] = {}
    labels: dict[str, str] = {}
    for config in configs:
        run_dir = run_dir_for(config, args.log_folder)
        if is_finished(run_dir):
            by_setting.setdefault(config.setting_hash(), []).append(load_summary(run_dir)["average_performance"])
            params = ", ".join(f"{k}={v}" for k, v in sorted(config.hyperparams.items()) if k in grid)
            labels[config.setting_hash()] = f"{config.display_label()} {params}".strip()
    for key, values in sorted(by_setting.items(), key=lambda kv: -(np.mean(kv[1]) - np.std(kv[1]))):
        print(f"  {labels[key]} [{key}]: {np.mean(values):.4f} ± {np.std(values):.4f} ({count_noun(len(values), 'run')})")
    for config, error in result.failed:
        print(f"failed: {config.run_name()}: {error}", file=sys.stderr)
    return 1 if result.failed else 0


def cmd_reproduce(args: argparse.Namespace) -> int:
    """:param args: parsed ``reproduce`` arguments
    :return: exit code"""
    from sb3_hindsight.experiments.reproduce import load_cells, run_cells, select_parts

    cells = select_parts(load_cells(args.cells), args.only)
    parser = build_parser()
    for cell in cells:
        if cell.script is None:
            try:
                _validated(parser.parse_args(cell.sweep_argv()))
            except SystemExit as error:  # argparse has printed why
                raise ConfigError(f"cell {cell.name()} is not a valid sweep: {shlex.join(cell.sweep_argv())}") from error
    if args.list:
        for cell in cells:
            command = [PROG, *cell.sweep_argv()] if cell.script is None else ["python", *cell.script_command(False)[1:]]
            print(f"{cell.name()}: {shlex.join(command)}")
        return 0
    flags = [
        *(["--workers", str(args.workers)] if args.workers else []),
        *(["--backend", args.backend] if args.backend else []),
    ]
    flags += ["--address", args.address] if args.address else []
    return run_cells(cells, main, dry_run=args.dry_run, sweep_flags=flags, reports=not args.no_reports)


def cmd_report(args: argparse.Namespace) -> int:
    """:param args: parsed ``report`` arguments
    :return: exit code"""
    from sb3_hindsight.experiments.report import write_report

    if not Path(args.log_folder).is_dir():
        raise ConfigError(f"log folder {args.log_folder!r} does not exist.")
    try:
        path = write_report(
            args.log_folder,
            args.out,
            n_resamples=args.n_resamples,
            confidence_level=args.confidence_level,
            method=args.bootstrap_method,
        )
    except FileNotFoundError as error:
        raise ConfigError(str(error)) from error
    print(f"report: {path}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """
    :param argv: arguments (default ``sys.argv[1:]``)
    :return: exit code (0 success, 1 failed runs, 2 usage or configuration error, 130 interrupted)
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return {"train": cmd_train, "sweep": cmd_sweep, "reproduce": cmd_reproduce, "report": cmd_report}[args.command](args)
    except ConfigError as error:
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted; finished runs are stored, rerun the same command to resume.", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
