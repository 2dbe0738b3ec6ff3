"""Tiny sweeps end to end: sweep then report, resume after a kill, and the same sweep on a loopback Ray cluster."""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest
import torch as th

from sb3_hindsight.evaluation import load_evaluations
from sb3_hindsight.experiments.report import write_report

th.set_num_threads(1)

ENV = "sb3_hindsight/BitFlipping8-v0"
RUN_FILES = {"model.zip", "config.yml", "evaluations.npz", "summary.json"}
SUBPROCESS_ENV = {**os.environ, "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "PYTHONUNBUFFERED": "1"}


def sweep_command(log_folder: Path, *extra: str, seeds: int = 2, n_batches: int = 4) -> list[str]:
    return [
        sys.executable, "-m", "sb3_hindsight", "sweep", "--algo", "hpg", "--env", ENV,
        "--grid", "learning_rate=1e-2,1e-3", "--runs", str(seeds),
        "--n-batches", str(n_batches), "--eval-freq", "2", "--eval-episodes", "8",
        "--hyperparams", "policy_kwargs=dict(net_arch=[16])", "-f", str(log_folder), *extra,
    ]  # fmt: skip


def run(command: list[str], timeout: float = 240, env: dict | None = None) -> subprocess.CompletedProcess:
    out = subprocess.run(command, capture_output=True, text=True, env=env or SUBPROCESS_ENV, timeout=timeout)
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-4000:]
    return out


def run_dirs(log_folder: Path) -> list[Path]:
    return sorted(p for p in (log_folder / "hpg").iterdir() if not p.name.startswith("."))


def fingerprint(run_dir: Path) -> dict[str, str]:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in run_dir.iterdir()}


def check_report(log_folder: Path, command_line: bool = True) -> None:
    """The report's table equals the numbers recomputed from evaluations.npz, by mean minus std over settings."""
    if command_line:
        run([sys.executable, "-m", "sb3_hindsight", "report", str(log_folder), "--n-resamples", "199"])
    else:
        write_report(log_folder, n_resamples=199)
    out = log_folder / "report"
    text = (out / "report.md").read_text()
    per_setting: dict[float, list[float]] = {}
    for run_dir in run_dirs(log_folder):
        data = load_evaluations(run_dir)
        assert data["results"].shape == (3, 8)  # before training, after 2 and after 4 batches
        lr = data["metadata"]["config"]["hyperparams"]["learning_rate"]
        per_setting.setdefault(lr, []).append(data["results"].mean(axis=1).mean())
    assert sorted(per_setting) == [1e-3, 1e-2] and all(len(v) == 2 for v in per_setting.values())
    best = max(per_setting.values(), key=lambda v: (np.mean(v) - np.std(v), np.mean(v)))
    (row,) = [line for line in text.splitlines() if line.startswith("| HPG |")]
    assert row == f"| HPG | {np.mean(best):.2f} ± {np.std(best):.2f} |"
    for png in ("learning_curves_BitFlipping8-v0_bs2.png", "sensitivity_BitFlipping8-v0_bs2.png"):
        assert (out / png).read_bytes()[:4] == b"\x89PNG" and f"({png})" in text


def test_sweep_then_report(tmp_path):
    log_folder = tmp_path / "logs"
    out = run(sweep_command(log_folder, "--workers", "2"))
    assert "2 settings x 2 seeds = 4 runs" in out.stdout
    assert "4 runs trained, 0 skipped" in out.stdout
    dirs = run_dirs(log_folder)
    assert len(dirs) == 4 and all({p.name for p in d.iterdir()} == RUN_FILES for d in dirs)
    assert len({re.sub(r"_s\d+_", "_", d.name) for d in dirs}) == 4  # every run folder keyed by its own hash
    check_report(log_folder)
    again = run(sweep_command(log_folder, "--workers", "2"))
    assert "0 runs trained, 4 skipped" in again.stdout


def test_resume_after_kill(tmp_path):
    log_folder = tmp_path / "logs"
    command = sweep_command(log_folder, "--workers", "1", seeds=3, n_batches=30)
    process = subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, env=SUBPROCESS_ENV, start_new_session=True
    )
    try:
        deadline = time.time() + 120
        while time.time() < deadline and not ((log_folder / "hpg").is_dir() and run_dirs(log_folder)):
            assert process.poll() is None, "the sweep ended before it could be interrupted"
            time.sleep(0.05)
        os.killpg(process.pid, signal.SIGKILL)  # the process group this test started
    finally:
        process.wait(timeout=30)
        process.stdout.close()
    before = {d.name: fingerprint(d) for d in run_dirs(log_folder)}
    assert 1 <= len(before) < 6, "the kill should land mid-sweep"
    assert all(set(files) == RUN_FILES for files in before.values())  # finished runs are complete
    out = run(command)
    trained = 6 - len(before)
    assert f"{trained} run{'' if trained == 1 else 's'} trained, {len(before)} skipped" in out.stdout
    after = {d.name: fingerprint(d) for d in run_dirs(log_folder)}
    assert len(after) == 6 and all(set(files) == RUN_FILES for files in after.values())
    assert {name: after[name] for name in before} == before  # finished runs were not re-run or touched
    assert not any(p.name.startswith(".") for p in (log_folder / "hpg").iterdir())  # the killed run's temp is gone


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def stop_process_group(pgid: int, grace: float = 5.0) -> None:
    """SIGTERM the process group this test started, then SIGKILL what is left after ``grace`` seconds."""
    for sig, wait in ((signal.SIGTERM, grace), (signal.SIGKILL, 5.0)):
        try:
            os.killpg(pgid, sig)
        except ProcessLookupError:
            return
        deadline = time.time() + wait
        while time.time() < deadline:
            try:
                os.killpg(pgid, 0)
            except ProcessLookupError:
                return
            time.sleep(0.1)


def test_sweep_on_private_local_ray(tmp_path):
    pytest.importorskip("ray")
    # Ray's default token authentication (the private Ray makes its token under HOME), and a RAY_ADDRESS where no
    # cluster runs: the private Ray must not try to join it
    env = {key: value for key, value in SUBPROCESS_ENV.items() if key != "RAY_AUTH_MODE"}
    env.update(HOME=str(tmp_path), RAY_ADDRESS="127.0.0.1:1")
    log_folder = tmp_path / "logs"
    out = run(sweep_command(log_folder, "--backend", "ray", "--workers", "2", seeds=1), timeout=300, env=env)
    assert "2 runs trained, 0 skipped" in out.stdout
    assert len(run_dirs(log_folder)) == 2


def test_sweep_on_ray_cluster(tmp_path):
    pytest.importorskip("ray")
    ray_cli = [sys.executable, "-m", "ray.scripts.scripts"]  # the ray command of this interpreter (which PATH may lack)
    port = free_port()
    temp_dir = tempfile.mkdtemp(prefix="ray-", dir="/tmp")  # short: Ray's unix sockets live below it
    # a private head on loopback: no auth token, no usage stats, every address 127.0.0.1
    env = {
        **SUBPROCESS_ENV,
        "RAY_AUTH_MODE": "disabled",
        "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0",
        "RAY_USAGE_STATS_ENABLED": "0",
    }
    head = subprocess.Popen(
        [
            *ray_cli, "start", "--head", f"--port={port}", "--node-ip-address=127.0.0.1", "--num-cpus=2",
            "--include-dashboard=false", "--disable-usage-stats", f"--temp-dir={temp_dir}",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=env,
        start_new_session=True,  # its daemons stay in this process group, which teardown stops
    )  # fmt: skip
    try:
        assert head.wait(timeout=60) == 0, "ray start failed"
        log_folder = tmp_path / "logs"
        out = run(sweep_command(log_folder, "--address", f"127.0.0.1:{port}"), timeout=90, env=env)
        assert "4 runs trained, 0 skipped" in out.stdout
        assert len(run_dirs(log_folder)) == 4
        check_report(log_folder, command_line=False)
    finally:
        # the Ray processes started above, by their process group; never other Ray instances of the machine
        stop_process_group(head.pid)
        shutil.rmtree(temp_dir, ignore_errors=True)
