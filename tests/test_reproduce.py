"""The reproduction driver (``sb3-hindsight reproduce``) and its cells file ``benchmarks/cells.yml``: the committed cells
must find the committed results, so that re-running them resumes (trains nothing) and a reviewer's re-run of a cell
uses exactly the configs the tables were made from."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from sb3_hindsight.experiments.cli import main
from sb3_hindsight.experiments.config import ConfigError
from sb3_hindsight.experiments.reproduce import Cell, load_cells, report_folders, run_cells, select_parts

ROOT = Path(__file__).resolve().parents[1]
CELLS = ROOT / "benchmarks" / "cells.yml"
#: small arguments for each analysis script of the cells file: two runs each
SCRIPT_ARGS = {
    "dqn_her.py": ["--env", "sb3_hindsight/BitFlipping8-v0", "--seeds", "0", "1", "--n-batches", "20", "--eval-freq=10"],
    "constant_baseline.py": ["--values", "0", "0.01", "--seeds", "3"],
    "generator_state.py": ["--seeds", "14"],
    "eq310_as_printed.py": ["--seeds", "0", "--critic-rates", "1e-5", "1e-6"],
}


def write_cells(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "cells.yml"
    path.write_text(text)
    return path


@pytest.mark.slow
def test_every_committed_cell_finds_its_runs(monkeypatch, capfd):
    # ~220 sweeps in this process and 9 analysis-script commands in their own (a minute)
    monkeypatch.chdir(ROOT)
    assert main(["reproduce", str(CELLS), "--dry-run"]) == 0
    out = capfd.readouterr().out
    counts = [tuple(map(int, m)) for m in re.findall(r"^sweep: dry run, (\d+) finished, (\d+) to train$", out, re.MULTILINE)]
    assert len(counts) > 200 and sum(finished for finished, _ in counts) > 1900
    scripts = re.findall(r"^(\w+\.py): dry run, \d+ finished, \d+ to train$", out, re.MULTILINE)
    assert sorted(set(scripts)) == sorted(SCRIPT_ARGS)
    to_train = [line for line in out.splitlines() if line.startswith("to train: ")]
    assert not to_train, f"{len(to_train)} runs of the committed cells are not in benchmarks/results:\n" + "\n".join(
        to_train[:20]
    )


def test_committed_cells_are_valid_sweeps(monkeypatch, capsys):
    monkeypatch.chdir(ROOT)
    assert main(["reproduce", str(CELLS), "--list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == len(load_cells(CELLS)) > 200
    assert all(re.match(r"^\w+\[\d+\]: (sb3-hindsight sweep|python benchmarks/\S+\.py) ", line) for line in lines)


def test_cells_file_names_each_analysis_script_tested_here():
    scripts = {Path(cell.script).name for cell in load_cells(CELLS) if cell.script is not None}
    assert scripts == set(SCRIPT_ARGS)


@pytest.mark.parametrize("script", sorted(SCRIPT_ARGS))
def test_analysis_script_dry_run_lists_its_runs_and_trains_nothing(script, tmp_path):
    path = next(cell.script for cell in load_cells(CELLS) if cell.script is not None and Path(cell.script).name == script)
    out = subprocess.run(
        [sys.executable, path, *SCRIPT_ARGS[script], "-f", str(tmp_path / "results"), "--dry-run"],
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


def test_part_defaults_and_sweep_arguments(tmp_path):
    path = write_cells(
        tmp_path,
        """
parts:
  one:
    defaults: {env: sb3_hindsight/BitFlipping8-v0, folder: out, runs: 3}
    cells:
      - {algo: hpg, seed: 3, hyperparams: {baseline: true, max_active_goals: null, learning_rate: 1e-3}}
      - {algo: gcpg, runs: 2, label: GCPG-x, grid: {learning_rate: [5e-3, 1e-3], baseline_learning_rate: R1}}
""",
    )
    first, second = load_cells(path)
    assert first.sweep_argv() == [
        "sweep", "--algo", "hpg", "--env", "sb3_hindsight/BitFlipping8-v0", "--log-folder", "out", "--seed", "3",
        "--runs", "3", "--hyperparams", "baseline=True", "max_active_goals=None", "learning_rate=1e-3",
    ]  # fmt: skip
    assert second.sweep_argv()[-3:] == ["--grid", "learning_rate=5e-3,1e-3", "baseline_learning_rate=R1"]
    assert "--runs" in second.sweep_argv() and second.sweep_argv()[second.sweep_argv().index("--runs") + 1] == "2"
    assert second.name() == "one[1]"


@pytest.mark.parametrize(
    "text, message",
    [
        ("[1, 2]", "needs a mapping 'parts'"),
        ("parts: {a: [1]}", "must be a mapping with 'cells'"),
        ("parts: {a: {cells: [1]}}", "must be a mapping of sweep options"),
        ("parts: {a: {cells: [{algo: hpg, env: x, folder: f, learning_rate: 1}]}}", "unknown keys ['learning_rate']"),
        ("parts: {a: {cells: [{algo: hpg, folder: f}]}}", "a[0] lacks env"),
        ("parts: {a: {cells: [{algo: hpg, env: x, folder: f, grid: [1]}]}}", "grid must be a mapping"),
        ("parts: {a: {cells: [{script: nowhere.py}]}}", "does not exist"),
        ("parts: {a: {cells: [{script: nowhere.py, algo: hpg}]}}", "a script cell takes only"),
        ("parts: {a: {cells: [{: x", "not valid YAML"),
    ],
)
def test_malformed_cells_are_refused_in_one_sentence(tmp_path, text, message):
    with pytest.raises(ConfigError, match=re.escape(message)):
        load_cells(write_cells(tmp_path, text))


def test_unknown_part_and_missing_file(tmp_path):
    cells = load_cells(write_cells(tmp_path, "parts: {bitflip8: {cells: [{algo: hpg, env: x, folder: f}]}}"))
    with pytest.raises(ConfigError, match="no part 'bitflip' in the cells file; did you mean 'bitflip8'"):
        select_parts(cells, ["bitflip"])
    assert select_parts(cells, ["bitflip8"]) == cells
    with pytest.raises(ConfigError, match="does not exist"):
        load_cells(tmp_path / "missing.yml")


def test_an_invalid_sweep_is_refused_before_anything_runs(tmp_path, capsys):
    path = write_cells(
        tmp_path,
        f"""
parts:
  ok: {{cells: [{{algo: hpg, env: sb3_hindsight/BitFlipping8-v0, folder: {tmp_path / "out"}, n_batches: 1}}]}}
  bad: {{cells: [{{algo: nope, env: sb3_hindsight/BitFlipping8-v0, folder: {tmp_path / "out"}}}]}}
""",
    )
    assert main(["reproduce", str(path)]) == 2
    assert "unknown algorithm 'nope'" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_report_folders_skip_nested_ones():
    cells = [Cell("p", i, {"folder": folder}) for i, folder in enumerate(["a/b", "a", "a/b/c", "d", "a"])]
    assert report_folders(cells) == ["a", "d"]


def test_a_failed_cell_does_not_stop_the_others(capsys):
    calls = []

    def cli(argv):
        calls.append(list(argv))
        return 1 if "bad" in argv else 0

    cells = [
        Cell("p", 0, {"algo": "hpg", "env": "e", "folder": "bad"}),
        Cell("p", 1, {"algo": "hpg", "env": "e", "folder": "f"}),
    ]
    assert run_cells(cells, cli, dry_run=True, sweep_flags=["--workers", "2"]) == 1
    assert [call[-3:] for call in calls] == [["--workers", "2", "--dry-run"]] * 2
    assert "reproduce: failed: p[0]" in capsys.readouterr().err


def test_reproduce_trains_resumes_and_reports(tmp_path, capsys):
    out = tmp_path / "results"
    path = write_cells(
        tmp_path,
        f"""
parts:
  tiny:
    defaults: {{env: sb3_hindsight/BitFlipping8-v0, folder: {out}, n_batches: 2, eval_freq: 1, eval_episodes: 2}}
    cells:
      - {{algo: hpg, runs: 2, hyperparams: {{learning_rate: 1e-3}}}}
""",
    )
    assert main(["reproduce", str(path), "--dry-run"]) == 0
    assert capsys.readouterr().out.count("to train: ") == 2 and not out.exists()
    assert main(["reproduce", str(path), "--workers", "1"]) == 0
    assert len(list(out.glob("**/summary.json"))) == 2 and (out / "report").is_dir()
    capsys.readouterr()
    assert main(["reproduce", str(path), "--dry-run"]) == 0
    assert "sweep: dry run, 2 finished, 0 to train" in capsys.readouterr().out
