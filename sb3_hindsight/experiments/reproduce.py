"""
The reproduction as data: a cells file of sweeps, grouped in named parts, run by one driver.

A cells file (``benchmarks/cells.yml``) is YAML::

    parts:
      bitflip8:
        defaults: {env: sb3_hindsight/BitFlipping8-v0, folder: benchmarks/results/definitive/bitflip8, runs: 20}
        cells:
          - {algo: hpg, hyperparams: {learning_rate: 1e-3}}
          - {algo: hpg, seed: 3, hyperparams: {baseline: true}, grid: {baseline_learning_rate: [1e-4, 1e-5]}}
          - {script: benchmarks/dqn_her.py, args: "--env sb3_hindsight/BitFlipping8-v0 --seeds 0 1"}

Each cell is one ``sb3-hindsight sweep`` whose options are the cell's keys (:data:`SWEEP_OPTIONS`), or, with
``script``, one analysis script that trains runs of its own and takes ``--dry-run``. A part's ``defaults`` apply to
each of its cells. Every sweep skips its finished runs, so running the file again resumes it, and a dry run lists
the runs still to train (``to train: <folder>``).
"""

from __future__ import annotations

import difflib
import shlex
import subprocess
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from sb3_hindsight.experiments.config import ConfigError

#: cell keys that are ``sweep`` options, and their flags
SWEEP_OPTIONS = {
    "algo": "--algo",
    "env": "--env",
    "folder": "--log-folder",
    "label": "--label",
    "seed": "--seed",
    "runs": "--runs",
    "batch_size": "--batch-size",
    "n_batches": "--n-batches",
    "eval_freq": "--eval-freq",
    "eval_episodes": "--eval-episodes",
    "variant": "--variant",
    "conf_file": "--conf-file",
}
#: cell keys of a sweep that hold several values
SWEEP_LISTS = ("hyperparams", "grid")
#: keys of a script cell; its ``folder`` is passed as ``-f``
SCRIPT_KEYS = ("script", "folder", "args")
REQUIRED = ("algo", "env", "folder")


@dataclass(frozen=True)
class Cell:
    """One command of a cells file: a sweep (``script`` is ``None``) or an analysis script."""

    part: str
    index: int
    options: dict[str, Any]

    @property
    def script(self) -> str | None:
        return self.options.get("script")

    @property
    def folder(self) -> str | None:
        return self.options.get("folder")

    def name(self) -> str:
        return f"{self.part}[{self.index}]"

    def sweep_argv(self) -> list[str]:
        """:return: the ``sb3-hindsight sweep`` arguments of this cell"""
        argv = ["sweep"]
        for key, flag in SWEEP_OPTIONS.items():
            if key in self.options:
                argv += [flag, str(self.options[key])]
        if self.options.get("hyperparams"):
            argv += ["--hyperparams", *(f"{name}={_literal(value)}" for name, value in self.options["hyperparams"].items())]
        if self.options.get("grid"):
            argv += ["--grid", *(f"{name}={_grid_values(values)}" for name, values in self.options["grid"].items())]
        return argv

    def script_command(self, dry_run: bool) -> list[str]:
        """:return: the analysis script's command line, with this interpreter"""
        assert self.script is not None
        command = [sys.executable, self.script, *shlex.split(str(self.options.get("args", "")))]
        return command + (["-f", str(self.folder)] if self.folder else []) + (["--dry-run"] if dry_run else [])


def _literal(value: Any) -> str:
    """A YAML value as the Python literal ``--hyperparams`` reads (YAML's ``true`` / ``null`` are Python's)."""
    return repr(value) if isinstance(value, (bool, type(None))) else str(value)


def _grid_values(values: Any) -> str:
    return ",".join(map(_literal, values)) if isinstance(values, list) else str(values)


def load_cells(path: str | Path) -> list[Cell]:
    """
    :param path: a cells file
    :return: its cells in file order, each with its part's defaults applied
    :raises ConfigError: when the file or one of its cells is malformed (before anything runs)
    """
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"cells file {str(path)!r} does not exist.")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as error:
        raise ConfigError(f"cells file {str(path)!r} is not valid YAML: {error}") from error
    if not isinstance(data, dict) or not isinstance(data.get("parts"), dict) or not data["parts"]:
        raise ConfigError(f"cells file {str(path)!r} needs a mapping 'parts' of part names to their cells.")
    cells = []
    for part, body in data["parts"].items():
        if not isinstance(body, dict) or not isinstance(body.get("cells"), list) or set(body) - {"defaults", "cells"}:
            raise ConfigError(
                f"part {part!r} of {str(path)!r} must be a mapping with 'cells' (a list) and optional 'defaults'."
            )
        defaults = body.get("defaults") or {}
        for index, options in enumerate(body["cells"]):
            if not isinstance(options, dict):
                raise ConfigError(f"cell {part}[{index}] of {str(path)!r} must be a mapping of sweep options.")
            cells.append(_checked(Cell(str(part), index, {**defaults, **options})))
    return cells


def _checked(cell: Cell) -> Cell:
    options = cell.options
    if cell.script is not None:
        unknown = set(options) - set(SCRIPT_KEYS)
        if unknown:
            raise ConfigError(f"script cell {cell.name()} has keys {sorted(unknown)}; a script cell takes only {SCRIPT_KEYS}.")
        if not Path(cell.script).is_file():
            raise ConfigError(f"script cell {cell.name()} names {cell.script!r}, which does not exist.")
        return cell
    known = set(SWEEP_OPTIONS) | set(SWEEP_LISTS)
    unknown = set(options) - known
    if unknown:
        raise ConfigError(f"cell {cell.name()} has unknown keys {sorted(unknown)}; use those of: {', '.join(sorted(known))}.")
    missing = [key for key in REQUIRED if key not in options]
    if missing:
        raise ConfigError(f"cell {cell.name()} lacks {', '.join(missing)}.")
    for key in SWEEP_LISTS:
        if not isinstance(options.get(key) or {}, dict):
            raise ConfigError(f"cell {cell.name()}'s {key} must be a mapping of names to values.")
    return cell


def select_parts(cells: Sequence[Cell], only: Sequence[str] | None) -> list[Cell]:
    """
    :param cells: the cells of a file
    :param only: part names to keep (``None``: all)
    :return: the cells of those parts, in file order
    :raises ConfigError: on a part name the file does not have
    """
    if not only:
        return list(cells)
    parts = list(dict.fromkeys(cell.part for cell in cells))
    for name in only:
        if name not in parts:
            close = difflib.get_close_matches(name, parts, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else f"; the parts are: {', '.join(parts)}."
            raise ConfigError(f"no part {name!r} in the cells file{hint}")
    return [cell for cell in cells if cell.part in only]


def report_folders(cells: Sequence[Cell]) -> list[str]:
    """:return: the cells' result folders, without those inside another one (a report reads its folder recursively)"""
    folders = sorted({str(Path(cell.folder)) for cell in cells if cell.folder is not None})
    return [f for f in folders if not any(Path(f).is_relative_to(other) and f != other for other in folders)]


def run_cells(
    cells: Sequence[Cell],
    cli: Callable[[Sequence[str]], int],
    dry_run: bool = False,
    sweep_flags: Sequence[str] = (),
    reports: bool = True,
) -> int:
    """
    Run every cell in order (a failed cell does not stop the others), then write the reports of their folders.

    :param cells: the cells to run
    :param cli: ``sb3-hindsight``'s ``main``, which runs each sweep's arguments
    :param dry_run: list the runs still to train and train nothing (no reports)
    :param sweep_flags: extra ``sweep`` flags for every sweep (e.g. ``--workers 2``)
    :param reports: write the reports of the cells' folders after a run
    :return: 0, or 1 when a cell failed
    """
    failed = []
    for cell in cells:
        print(f"reproduce: {cell.name()}", flush=True)
        if cell.script is None:
            code = cli([*cell.sweep_argv(), *sweep_flags, *(["--dry-run"] if dry_run else [])])
        else:
            code = subprocess.run(cell.script_command(dry_run), check=False).returncode
        if code != 0:
            failed.append(cell.name())
    if reports and not dry_run:
        for folder in report_folders(cells):
            if Path(folder).is_dir() and cli(["report", folder]) != 0:
                failed.append(f"report {folder}")
    if failed:
        print(f"reproduce: failed: {', '.join(failed)}", file=sys.stderr)
    return 1 if failed else 0
