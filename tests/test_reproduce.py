"""The committed commands of ``benchmarks/reproduce.sh`` must find the committed results, so that re-running them
resumes (trains nothing) and a reviewer's re-run of a cell uses exactly the configs the tables were made from."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: the script's ``python`` and ``sb3-hindsight`` are this interpreter's, even in a virtual environment never activated
SCRIPT_PATH = os.pathsep.join([str(Path(sys.executable).parent), os.environ.get("PATH", "")])


@pytest.mark.slow
def test_every_committed_sweep_finds_its_runs():
    # ~150 sweeps and 9 analysis-script commands, one process each (a few minutes); DRY_RUN skips the reports
    out = subprocess.run(
        ["bash", "benchmarks/reproduce.sh"],
        cwd=ROOT,
        env={**os.environ, "PATH": SCRIPT_PATH, "DRY_RUN": "1", "OMP_NUM_THREADS": "1"},
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    counts = [tuple(map(int, m)) for m in re.findall(r"^sweep: dry run, (\d+) finished, (\d+) to train$", out, re.MULTILINE)]
    assert len(counts) > 100 and sum(finished for finished, _ in counts) > 1000
    scripts = re.findall(r"^(\w+\.py): dry run, \d+ finished, \d+ to train$", out, re.MULTILINE)
    assert sorted(set(scripts)) == ["constant_baseline.py", "dqn_her.py", "eq310_as_printed.py", "generator_state.py"]
    to_train = [line for line in out.splitlines() if line.startswith("to train: ")]
    assert not to_train, f"{len(to_train)} runs of the committed commands are not in benchmarks/results:\n" + "\n".join(
        to_train[:20]
    )


@pytest.mark.parametrize(
    "argv",
    [
        ["dqn_her.py", "--env", "sb3_hindsight/BitFlipping8-v0", "--seeds", "0", "1", "--n-batches", "20", "--eval-freq=10"],
        ["constant_baseline.py", "--values", "0", "0.01", "--seeds", "3"],
        ["generator_state.py", "--seeds", "14"],
        ["eq310_as_printed.py", "--seeds", "0", "--critic-rates", "1e-5", "1e-6"],
    ],
    ids=lambda argv: argv[0],
)
def test_analysis_script_dry_run_lists_its_runs_and_trains_nothing(argv, tmp_path):
    script, *args = argv
    out = subprocess.run(
        [sys.executable, f"benchmarks/{script}", *args, "-f", str(tmp_path / "results"), "--dry-run"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    to_train = [Path(line.removeprefix("to train: ")) for line in out.splitlines() if line.startswith("to train: ")]
    assert len(to_train) == 2 and len(set(to_train)) == 2
    assert all(path.is_relative_to(tmp_path / "results") for path in to_train)
    assert out.splitlines()[-1] == f"{script}: dry run, 0 finished, 2 to train"
    assert not (tmp_path / "results").exists()
