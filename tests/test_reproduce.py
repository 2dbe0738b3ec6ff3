"""The committed commands of ``benchmarks/reproduce.sh`` must find the committed results, so that re-running them
resumes (trains nothing) and a reviewer's re-run of a cell uses exactly the configs the tables were made from."""

from __future__ import annotations

import os
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_every_committed_sweep_finds_its_runs():
    # ~150 sweeps, one process each (a few minutes); DRY_RUN skips the analysis scripts and the reports
    out = subprocess.run(
        ["bash", "benchmarks/reproduce.sh"],
        cwd=ROOT,
        env={**os.environ, "DRY_RUN": "1", "OMP_NUM_THREADS": "1"},
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    counts = [tuple(map(int, m)) for m in re.findall(r"^sweep: dry run, (\d+) finished, (\d+) to train$", out, re.MULTILINE)]
    assert len(counts) > 100 and sum(finished for finished, _ in counts) > 1000
    to_train = [line for line in out.splitlines() if line.startswith("to train: ")]
    assert not to_train, f"{len(to_train)} runs of the committed commands are not in benchmarks/results:\n" + "\n".join(
        to_train[:20]
    )
