"""Checkpoints of runs in progress: a run stopped mid-way (between any two batches, mid-episode) and continued from
its checkpoint gives the same evaluations and the same final model as the run that never stopped, on every kind of
env the package ships (numpy VecEnv, MuJoCo, ALE), in process and through a killed ``sb3-hindsight sweep``."""

from __future__ import annotations

import gzip
import json
import os
import pickle
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import torch as th

from sb3_hindsight.common.files import temp_sibling
from sb3_hindsight.envs import make_goal_vec_env
from sb3_hindsight.evaluation import load_evaluations
from sb3_hindsight.experiments import checkpoint as checkpoint_module
from sb3_hindsight.experiments.config import parse_hyperparams, resolve_run_config
from sb3_hindsight.experiments.storage import checkpoint_path_for, clean_stale_temporaries, run_dir_for
from sb3_hindsight.experiments.training import train_into

th.set_num_threads(1)
SUBPROCESS_ENV = {**os.environ, "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "PYTHONUNBUFFERED": "1"}
FETCH = "sb3_hindsight/FetchPushDiscrete-v0"
PACMAN = "sb3_hindsight/MsPacmanGoal-v0"


class Interrupted(Exception):
    """Stands for the process being killed right after a checkpoint was written."""


def tensors(tree: object, prefix: str = "") -> dict[str, np.ndarray]:
    """Every tensor in nested state dicts (the networks' and the optimizers' moments), by its path."""
    if th.is_tensor(tree):
        return {prefix: tree.numpy()}
    if isinstance(tree, dict):
        return {path: value for key, child in tree.items() for path, value in tensors(child, f"{prefix}.{key}").items()}
    return {}


def parameters(run_dir: Path) -> dict[str, np.ndarray]:
    from stable_baselines3.common.save_util import load_from_zip_file

    _, params, _ = load_from_zip_file(run_dir / "model.zip")
    return tensors(params)


def assert_same_run(reference: Path, resumed: Path) -> None:
    expected, got = load_evaluations(reference), load_evaluations(resumed)
    for key in ("results", "ep_lengths", "successes", "batches", "timesteps"):
        np.testing.assert_array_equal(got[key], expected[key], err_msg=key)
    expected_params, got_params = parameters(reference), parameters(resumed)
    assert expected_params.keys() == got_params.keys()
    for name, value in expected_params.items():
        np.testing.assert_array_equal(got_params[name], value, err_msg=name)


CASES = {
    "bitflip-hpg": ("hpg", "sb3_hindsight/BitFlipping8-v0", parse_hyperparams(["policy_kwargs=dict(net_arch=[16])"])),
    "fourrooms-hahc": ("hahc", "sb3_hindsight/FourRooms-v0", {"critic": "expected_sarsa", "critic_learning_rate": 1e-3}),
    "fetchpush-hpg": ("hpg", FETCH, {}),
    "mspacman-hpg": ("hpg", PACMAN, {}),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_interrupted_run_continues_exactly_from_its_checkpoint(case, tmp_path, monkeypatch):
    algo, env_id, hyperparams = CASES[case]
    if env_id == FETCH:
        pytest.importorskip("gymnasium_robotics")
    if env_id == PACMAN:
        pytest.importorskip("ale_py")
    config = resolve_run_config(
        algo, env_id, hyperparams=hyperparams, batch_size=2, n_batches=6, eval_freq=2, n_eval_episodes=3
    )
    reference, resumed = tmp_path / "reference", tmp_path / "resumed"
    reference.mkdir()
    resumed.mkdir()
    train_into(config, reference)
    checkpoint = tmp_path / ".checkpoint.pkl.gz"
    write = checkpoint_module.write_checkpoint
    written: list[int] = []

    def write_then_stop(path, model, *args, **kwargs):
        write(path, model, *args, **kwargs)
        written.append(model._n_updates)
        if model._n_updates == 3:  # between two evaluation points, usually mid-episode
            raise Interrupted

    monkeypatch.setattr(checkpoint_module, "write_checkpoint", write_then_stop)
    with pytest.raises(Interrupted):
        train_into(config, resumed, checkpoint_path=checkpoint, checkpoint_interval_s=1e-9)
    assert written == [0, 1, 2, 3] and checkpoint.is_file()
    assert list(load_evaluations(resumed)["batches"]) == [0, 2]  # what the stopped run had evaluated
    summary = train_into(config, resumed, checkpoint_path=checkpoint, checkpoint_interval_s=None)
    assert summary["resumed_at_batches"] == [3] and summary["n_batches"] == 6
    assert_same_run(reference, resumed)


def test_a_checkpoint_of_another_run_or_a_damaged_one_is_not_used(tmp_path):
    config = resolve_run_config("hpg", "sb3_hindsight/BitFlipping8-v0", n_batches=2, eval_freq=1, n_eval_episodes=2)
    checkpoint = tmp_path / "checkpoint.pkl.gz"
    checkpoint.write_bytes(b"not a checkpoint")
    with pytest.warns(UserWarning, match="cannot be read"):
        assert checkpoint_module.read_checkpoint(checkpoint, config.run_hash()) is None
    from sb3_hindsight import HPG
    from sb3_hindsight.evaluation import GreedyEvalCallback

    env = make_goal_vec_env(config.env_id, n_envs=1, seed=0)
    model = HPG("MultiInputPolicy", env, seed=0)
    evaluation = GreedyEvalCallback(make_goal_vec_env(config.env_id, n_envs=2, seed=1), eval_freq=1, n_eval_episodes=2)
    checkpoint_module.write_checkpoint(checkpoint, model, evaluation, "another-run", 0.0, [])
    with pytest.warns(UserWarning, match="another format or run"):
        assert checkpoint_module.read_checkpoint(checkpoint, config.run_hash()) is None
    assert checkpoint_module.read_checkpoint(checkpoint, "another-run")["n_updates"] == 0
    # One that reads but cannot be restored (an evaluation env state for another number of sub-envs) stops the run
    # with a clear error, and is kept.
    checkpoint_module.write_checkpoint(checkpoint, model, evaluation, config.run_hash(), 0.0, [])
    payload = checkpoint_module.read_checkpoint(checkpoint, config.run_hash())
    payload["evaluation"]["env"]["num_envs"] = 99
    checkpoint.write_bytes(gzip.compress(pickle.dumps(payload)))
    saved = checkpoint.read_bytes()
    (tmp_path / "out").mkdir()
    with pytest.raises(RuntimeError, match="cannot be continued .*it is kept: delete it"):
        train_into(config, tmp_path / "out", checkpoint_path=checkpoint)
    assert checkpoint.read_bytes() == saved


def test_a_checkpoint_left_half_written_by_a_dead_process_is_cleaned_up(tmp_path, monkeypatch):
    checkpoint = tmp_path / "hpg" / ".checkpoint-run.pkl.gz"
    checkpoint.parent.mkdir()
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    monkeypatch.setattr(os, "getpid", lambda: dead.pid)
    half_written = temp_sibling(checkpoint)
    monkeypatch.undo()
    half_written.write_bytes(b"half")
    ours = temp_sibling(checkpoint)  # this process is alive: its file is being written
    ours.write_bytes(b"in progress")
    checkpoint.write_bytes(b"complete")
    assert clean_stale_temporaries(tmp_path) == [half_written]
    assert sorted(p.name for p in checkpoint.parent.iterdir()) == sorted([checkpoint.name, ours.name])


def sweep_command(log_folder: Path, checkpoint_minutes: str, workers: str = "1", n_batches: str = "300") -> list[str]:
    return [
        sys.executable, "-m", "sb3_hindsight", "sweep", "--algo", "hpg", "--env", "sb3_hindsight/BitFlipping8-v0",
        "--runs", "1", "--n-batches", n_batches, "--eval-freq", "20", "--eval-episodes", "4", "--workers", workers,
        "--hyperparams", "policy_kwargs=dict(net_arch=[16])", "-f", str(log_folder),
        "--checkpoint-minutes", checkpoint_minutes,
    ]  # fmt: skip


@pytest.mark.parametrize("workers", ["1", "2"])  # in the sweep's process, and in a process pool's worker
def test_killed_sweep_continues_its_run_from_the_checkpoint(workers, tmp_path):
    reference, killed = tmp_path / "reference", tmp_path / "killed"
    subprocess.run(sweep_command(reference, "0"), check=True, capture_output=True, env=SUBPROCESS_ENV, timeout=300)
    config = resolve_run_config(
        "hpg", "sb3_hindsight/BitFlipping8-v0", hyperparams=parse_hyperparams(["policy_kwargs=dict(net_arch=[16])"]),
        n_batches=300, eval_freq=20, n_eval_episodes=4,
    )  # fmt: skip
    run_dir = run_dir_for(config, killed)
    assert run_dir_for(config, reference).is_dir() and not checkpoint_path_for(run_dir_for(config, reference)).exists()
    checkpoint = checkpoint_path_for(run_dir)
    command = sweep_command(killed, "0.0005", workers)  # a checkpoint every 30 ms
    process = subprocess.Popen(
        command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=SUBPROCESS_ENV, start_new_session=True
    )
    try:
        deadline = time.time() + 120
        while time.time() < deadline and not checkpoint.is_file():
            assert process.poll() is None, "the sweep ended before it could be interrupted"
            time.sleep(0.01)
        time.sleep(0.3)
        os.killpg(process.pid, signal.SIGKILL)  # the process group this test started
    finally:
        process.wait(timeout=30)
    assert checkpoint.is_file() and not run_dir.exists(), "the kill should land mid-run"
    out = subprocess.run(command, check=True, capture_output=True, text=True, env=SUBPROCESS_ENV, timeout=300)
    assert "1 run trained, 0 skipped" in out.stdout and "(continued from its checkpoint at batch " in out.stdout
    assert not checkpoint.exists()  # removed once the run was stored
    assert not any(p.name.startswith(".") for p in run_dir.parent.iterdir())
    resumed_at = json.loads((run_dir / "summary.json").read_text())["resumed_at_batches"]
    assert len(resumed_at) == 1 and 0 < resumed_at[0] < 300
    assert_same_run(run_dir_for(config, reference), run_dir)


def live_processes_in_group(pgid: int) -> list[int]:
    """The pids of a process group's processes that are not zombies (from Linux's /proc)."""
    pids = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            state, _, group = stat.read_text().rsplit(")", 1)[1].split()[:3]
        except (OSError, IndexError):  # the process ended while we looked
            continue
        if int(group) == pgid and state != "Z":
            pids.append(int(stat.parent.name))
    return pids


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_terminated_sweep_stops_its_workers(tmp_path):
    """SIGTERM to the sweep alone (what ``kill`` and job schedulers send) ends its pool's workers too: left running, a
    worker would go on training for nobody, and a restarted sweep would train the same run beside it."""
    command = sweep_command(tmp_path, "0.0005", workers="2", n_batches="100000")  # a run that cannot finish here
    process = subprocess.Popen(
        command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=SUBPROCESS_ENV, start_new_session=True
    )
    try:
        deadline = time.time() + 120
        while time.time() < deadline and not list(tmp_path.glob("hpg/.checkpoint-*")):
            assert process.poll() is None, "the sweep ended before it could be stopped"
            time.sleep(0.05)
        assert len(live_processes_in_group(process.pid)) >= 2, "the run should train in a worker process"
        os.kill(process.pid, signal.SIGTERM)
        assert process.wait(timeout=60) != 0
        deadline = time.time() + 30
        while time.time() < deadline and live_processes_in_group(process.pid):
            time.sleep(0.1)
        assert live_processes_in_group(process.pid) == [], "the sweep's workers outlived it"
    finally:
        if live_processes_in_group(process.pid):
            os.killpg(process.pid, signal.SIGKILL)
        process.wait(timeout=30)
