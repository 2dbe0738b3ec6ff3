"""The ``sb3-hindsight`` command line, config resolution, result metadata and the rl-zoo entry point."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch as th
import yaml

import sb3_hindsight
from sb3_hindsight.evaluation import load_evaluations
from sb3_hindsight.experiments import cli
from sb3_hindsight.experiments.config import (
    NAMED_RANGES,
    ConfigError,
    default_config_dir,
    grid_settings,
    learning_rate_from_config,
    load_config_file,
    model_arguments,
    parse_grid,
    parse_hyperparams,
    policy_kwargs_from_config,
    resolve_run_config,
)
from sb3_hindsight.experiments.storage import checkpoint_path_for
from sb3_hindsight.experiments.training import build_model, result_metadata, train_into

th.set_num_threads(1)

ENV = "sb3_hindsight/BitFlipping8-v0"
TINY = ["--n-batches", "4", "--eval-freq", "2", "--eval-episodes", "8", "--hyperparams", "policy_kwargs=dict(net_arch=[16])"]
SUBPROCESS_ENV = {**os.environ, "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["train", "--algo", "nope", "--env", ENV], "unknown algorithm 'nope'"),
        (["train", "--algo", "hpg", "--env", "sb3_hindsight/BitFlipping9-v0"], "unknown environment"),
        (["train", "--algo", "hpg", "--env", ENV, "--hyperparams", "lerning_rate=1e-3"], "did you mean 'learning_rate'"),
        (
            ["sweep", "--algo", "hpg", "--env", ENV, "--grid", "lerning_rate=1e-3,1e-2"],
            "unknown hyperparameter 'lerning_rate'",
        ),
        (["train", "--algo", "hpg", "--env", ENV, "--variant", "nope"], "no entry"),
        (["train", "--algo", "hpg", "--env", ENV, "--n-batches", "0"], "n_batches must be a positive integer"),
        (["train", "--algo", "hpg", "--env", ENV, *TINY, "max_active_goals=0"], "invalid hyperparameters"),
        (["train", "--algo", "hpg", "--env", ENV, *TINY, "learning_rate=cos_1e-3"], "neither a number nor rl-zoo's"),
        (["sweep", "--algo", "hpg", "--env", ENV, *TINY, "--grid", "learning_rate=lin_1e-3,lin_"], "'lin_' is neither"),
    ],
)
def test_errors_are_one_sentence_with_exit_code_2(argv, needle, capsys, tmp_path):
    assert cli.main([*argv, "-f", str(tmp_path)]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in captured.err
    assert lines[0].startswith("sb3-hindsight: error: ") and lines[0].endswith((".", "?"))
    assert not list(tmp_path.rglob("*.npz"))  # nothing trained


def test_error_exit_code_through_python_m(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "sb3_hindsight", "train", "--algo", "nope", "--env", ENV, "-f", str(tmp_path)],
        capture_output=True,
        text=True,
        env=SUBPROCESS_ENV,
        timeout=120,
    )
    assert out.returncode == 2
    choices = ", ".join(sorted(sb3_hindsight.ALGOS))
    assert out.stderr.strip().splitlines() == [f"sb3-hindsight: error: unknown algorithm 'nope'; choose one of: {choices}."]


def test_train_writes_results_with_provenance(tmp_path, capsys):
    argv = ["train", "--algo", "hpg", "--env", ENV, "--seed", "3", "-f", str(tmp_path), *TINY, "learning_rate=1e-2"]
    assert cli.main(argv) == 0
    line = capsys.readouterr().out.strip()
    assert line.count("\n") == 0 and "average performance" in line
    (run_dir,) = (tmp_path / "hpg").iterdir()
    assert run_dir.name.startswith("sb3_hindsight-BitFlipping8-v0_s3_")
    assert {p.name for p in run_dir.iterdir()} == {"model.zip", "config.yml", "evaluations.npz", "summary.json"}
    config = yaml.safe_load((run_dir / "config.yml").read_text())
    summary = json.loads((run_dir / "summary.json").read_text())
    npz_meta = load_evaluations(run_dir)["metadata"]
    for meta in (config, summary, npz_meta):
        assert meta["seed"] == 3
        assert meta["config"]["hyperparams"]["learning_rate"] == 1e-2
        assert meta["config"]["hyperparams"]["max_active_goals"] == 8  # from zoo_configs/hpg.yml
        assert meta["config"]["n_batches"] == 4 and meta["config"]["n_eval_episodes"] == 8
        assert set(meta["versions"]) == {"sb3_hindsight", "stable_baselines3", "torch", "gymnasium", "numpy"}
        assert meta["versions"]["torch"] in (th.__version__, th.__version__.split("+")[0])
        assert set(meta["git"]) == {"revision", "dirty"}
        assert meta["machine"]["torch_cpu_capability"] == th.backends.cpu.get_cpu_capability()
    data = load_evaluations(run_dir)
    assert data["results"].shape == (3, 8)
    assert summary["average_performance"] == pytest.approx(data["results"].mean(axis=1).mean())
    assert f"{summary['average_performance']:.4f}" in line
    model = sb3_hindsight.HPG.load(run_dir / "model.zip", device="cpu")
    assert model.policy is not None
    # the same run again is recognised as finished
    mtime = (run_dir / "summary.json").stat().st_mtime_ns
    assert cli.main(argv) == 0
    assert "already finished" in capsys.readouterr().out
    assert (run_dir / "summary.json").stat().st_mtime_ns == mtime


def test_hyperparameter_and_grid_parsing():
    assert parse_hyperparams(["learning_rate=1e-3", "baseline:True", "critic=td", "policy_kwargs:dict(net_arch=[64])"]) == {
        "learning_rate": 1e-3,
        "baseline": True,
        "critic": "td",
        "policy_kwargs": "dict(net_arch=[64])",
    }
    grid = parse_grid(["learning_rate=1e-2,5e-3", "net=[[64], [32, 32]]", "critic_learning_rate=R3", "b=[1, 2],[3]"])
    assert grid == {
        "learning_rate": [1e-2, 5e-3],
        "net": [[64], [32, 32]],
        "critic_learning_rate": NAMED_RANGES["R3"],
        "b": [[1, 2], [3]],
    }
    assert len(NAMED_RANGES["R1"]) == 8 and len(NAMED_RANGES["R2"]) == 5 and len(NAMED_RANGES["R3"]) == 12
    assert grid_settings({"a": [1, 2], "b": [3]}) == [{"a": 1, "b": 3}, {"a": 2, "b": 3}]
    assert grid_settings({}) == [{}]
    with pytest.raises(ConfigError):
        parse_hyperparams(["no_value"])
    kwargs = policy_kwargs_from_config("dict(net_arch=[256, 256], activation_fn=nn.Tanh)")
    assert kwargs == {"net_arch": [256, 256], "activation_fn": th.nn.Tanh}
    assert policy_kwargs_from_config({"activation_fn": "relu"})["activation_fn"] is th.nn.ReLU
    schedule = learning_rate_from_config("lin_1e-3")  # rl-zoo's linear schedule
    assert (schedule(1.0), schedule(0.25), schedule(0.0)) == (pytest.approx(1e-3), pytest.approx(2.5e-4), 0.0)
    assert learning_rate_from_config(5e-4) == 5e-4
    with pytest.raises(ConfigError, match="is a string, not a number: in yaml, write !!float 5e-4"):
        learning_rate_from_config("5e-4")  # yaml reads 5e-4 (no dot) as a string


def test_linear_learning_rate_schedule_follows_the_batches(tmp_path, capsys):
    event_accumulator = pytest.importorskip("tensorboard.backend.event_processing.event_accumulator")
    argv = ["train", "--algo", "hpg", "--env", ENV, "-f", str(tmp_path / "logs"), "-tb", str(tmp_path / "tb"), *TINY]
    assert cli.main([*argv, "learning_rate=lin_1e-3"]) == 0
    (run_dir,) = (tmp_path / "logs" / "hpg").iterdir()
    assert yaml.safe_load((run_dir / "config.yml").read_text())["config"]["hyperparams"]["learning_rate"] == "lin_1e-3"
    (tb_run,) = (tmp_path / "tb").glob("*/*")
    accumulator = event_accumulator.EventAccumulator(str(tb_run))
    accumulator.Reload()
    rates = [scalar.value for scalar in accumulator.Scalars("train/learning_rate")]  # the optimiser's, at batch k
    assert rates == pytest.approx([1e-3 * (1 - k / 4) for k in range(1, 5)])
    model = sb3_hindsight.HPG.load(run_dir / "model.zip", device="cpu")
    assert model.policy.optimizer.param_groups[0]["lr"] == 0.0


def test_runner_evaluates_as_the_stop_callback_did(tmp_path):
    # learn(n_batches=...) must evaluate the very points of the callback protocol, so committed results stay reproducible
    from stable_baselines3.common.callbacks import CallbackList

    from sb3_hindsight.envs import make_goal_vec_env
    from sb3_hindsight.evaluation import GreedyEvalCallback, StopTrainingAfterNBatches, eval_seed

    env_id = "sb3_hindsight/EmptyRoom-v0"  # a room that learns within 6 batches: results that can differ
    config = resolve_run_config(
        "hpg", env_id, n_batches=6, eval_freq=2, n_eval_episodes=8, hyperparams={"learning_rate": 1e-2}
    )
    train_into(config, tmp_path, checkpoint_path=None)
    runner = load_evaluations(tmp_path)
    model = build_model(config, make_goal_vec_env(env_id, seed=config.seed))
    evaluation = GreedyEvalCallback(
        make_goal_vec_env(env_id, n_envs=8, seed=eval_seed(config.seed)),
        eval_freq=2,
        n_eval_episodes=8,
        log_path=tmp_path / "callbacks",
        metadata=result_metadata(config),
    )
    model.learn(total_timesteps=2**62, callback=CallbackList([evaluation, StopTrainingAfterNBatches(6)]))
    callbacks = load_evaluations(tmp_path / "callbacks")
    assert list(runner["batches"]) == [0, 2, 4, 6] and len(np.unique(runner["results"])) > 1
    for key in ("timesteps", "results", "ep_lengths", "successes", "batches", "metadata"):
        np.testing.assert_array_equal(runner[key], callbacks[key], err_msg=key)


def test_config_entries_and_overrides():
    allowed = model_arguments(sb3_hindsight.HPG)
    bs2 = resolve_run_config("hpg", ENV, allowed_args=allowed)
    assert (bs2.n_batches, bs2.eval_freq, bs2.n_eval_episodes, bs2.hyperparams["batch_size"]) == (2000, 20, 256, 2)
    assert bs2.config_key == ENV
    bs16 = resolve_run_config("hpg", ENV, batch_size=16, allowed_args=allowed)
    assert (bs16.config_key, bs16.n_batches, bs16.eval_freq, bs16.hyperparams["batch_size"]) == (f"{ENV}-bs16", 1400, 14, 16)
    assert resolve_run_config("hpg", ENV, variant="bs16").config_key == f"{ENV}-bs16"
    over = resolve_run_config("hpg", ENV, hyperparams={"n_batches": 7, "learning_rate": 0.1}, eval_freq=7)
    assert (over.n_batches, over.eval_freq, over.hyperparams["learning_rate"]) == (7, 7, 0.1)
    assert over.setting_hash() != bs2.setting_hash()
    again = resolve_run_config("hpg", ENV, seed=1)
    assert again.setting_hash() == bs2.setting_hash() and again.run_hash() != bs2.run_hash()
    assert resolve_run_config("hpg", ENV, label="X").run_hash() == bs2.run_hash()  # labels do not change results


#: the thesis's algorithms, whose configs hold its batch sizes 2 and 16
THESIS_ALGOS = ("hpg", "gcpg", "hac", "hahc")


def test_shipped_zoo_configs_follow_the_thesis_protocol():
    files = sorted(default_config_dir().glob("*.yml"))
    assert {f.stem for f in files} >= {*THESIS_ALGOS, "hppo"}
    envs = [ENV, "sb3_hindsight/BitFlipping16-v0", "sb3_hindsight/EmptyRoom-v0", "sb3_hindsight/FourRooms-v0"]
    for path in files:
        entries = load_config_file(path)
        algo_class = sb3_hindsight.ALGOS.get(path.stem)
        allowed = model_arguments(algo_class) if algo_class is not None else None
        for env_id in envs:
            for batch_size in (2, 16):
                config = resolve_run_config(path.stem, env_id, batch_size=batch_size, conf_file=path, allowed_args=allowed)
                assert config.hyperparams["batch_size"] == batch_size
                assert config.n_batches == 100 * config.eval_freq  # 101 evaluation points per run
                assert config.n_eval_episodes == 256
                assert policy_kwargs_from_config(config.hyperparams["policy_kwargs"])["net_arch"] == [256, 256]
                if path.stem in ("hac", "hahc"):
                    assert {"critic", "critic_learning_rate"} <= set(config.hyperparams)
        if path.stem in THESIS_ALGOS:
            assert f"{envs[0]}-bs16" in entries


def test_hppo_config_has_the_thesis_budgets_in_episodes():
    """HPPO's batches are larger than the thesis's: its entries keep the thesis's episodes (batch size 2's budget)."""
    thesis = load_config_file(default_config_dir() / "hpg.yml")
    for env_id, entry in load_config_file(default_config_dir() / "hppo.yml").items():
        if env_id in ("common", "continuous"):  # the anchors the entries build on
            continue
        assert entry["n_batches"] * entry["batch_size"] == thesis[env_id]["n_batches"] * thesis[env_id]["batch_size"]
        if env_id.startswith("sb3_hindsight/") and "Continuous" not in env_id:  # the thesis's tasks: 101 evaluations
            assert entry["n_batches"] == 100 * entry["eval_freq"]


def test_zoo_entry_point(tmp_path):
    pytest.importorskip("rl_zoo3")
    command = [
        sys.executable, "-m", "sb3_hindsight.experiments.zoo", "train", "--algo", "hpg", "--env", ENV, "--seed", "1",
        "-f", str(tmp_path), "--eval-freq", "2", "--eval-episodes", "8", "--verbose", "0",
        "--hyperparams", "n_batches:4", "policy_kwargs:'dict(net_arch=[16])'",
    ]  # fmt: skip
    out = subprocess.run(command, capture_output=True, text=True, env=SUBPROCESS_ENV, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    (run_dir,) = (tmp_path / "hpg").iterdir()  # rl-zoo's layout: <log>/<algo>/<env>_<N>
    assert run_dir.name == "sb3_hindsight-BitFlipping8-v0_1"
    data = load_evaluations(run_dir)
    assert list(data["batches"]) == [0, 2, 4] and data["results"].shape == (3, 8)
    assert data["metadata"]["config"]["algo"] == "hpg" and data["metadata"]["seed"] == 1
    assert "versions" in data["metadata"] and "git" in data["metadata"]
    assert (run_dir / "sb3_hindsight-BitFlipping8-v0.zip").is_file()
    assert sb3_hindsight.HPG.load(run_dir / "sb3_hindsight-BitFlipping8-v0.zip", device="cpu").policy is not None
    np.testing.assert_array_equal(data["timesteps"][0], 0)


def test_git_revision_and_dirty_flag(tmp_path):
    from sb3_hindsight.common.metadata import git_revision

    if shutil.which("git") is None:
        pytest.skip("git is not installed")
    assert git_revision(str(tmp_path)) == {"revision": "unknown", "dirty": "unknown"}  # not a checkout
    git = ["git", "-c", "user.name=t", "-c", "user.email=t@t", "-C", str(tmp_path)]
    subprocess.run([*git, "init", "-q"], check=True)
    (tmp_path / "f.txt").write_text("a")
    subprocess.run([*git, "add", "f.txt"], check=True)
    subprocess.run([*git, "commit", "-q", "-m", "x"], check=True)
    head = subprocess.run([*git, "rev-parse", "HEAD"], capture_output=True, text=True, check=True).stdout.strip()
    git_revision.cache_clear()
    assert git_revision(str(tmp_path)) == {"revision": head, "dirty": False}
    (tmp_path / "f.txt").write_text("b")
    git_revision.cache_clear()
    assert git_revision(str(tmp_path)) == {"revision": head, "dirty": True}
    git_revision.cache_clear()


def test_dry_run_lists_unfinished_runs_and_trains_nothing(tmp_path, capsys):
    argv = ["sweep", "--algo", "hpg", "--env", ENV, "--runs", "2", "--workers", "1", "-f", str(tmp_path), *TINY]
    assert cli.main([*argv, "--dry-run"]) == 0
    lines = capsys.readouterr().out.splitlines()
    listed = [line.removeprefix("to train: ") for line in lines if line.startswith("to train: ")]
    assert len(listed) == 2 and not (tmp_path / "hpg").exists()
    assert cli.main([*argv, "--runs", "1"]) == 0  # train seed 0 only
    capsys.readouterr()
    assert cli.main([*argv, "--dry-run"]) == 0
    out = capsys.readouterr().out
    assert "sweep: dry run, 1 finished, 1 to train" in out and f"to train: {listed[1]}" in out
    assert "continues from its checkpoint" not in out
    checkpoint = checkpoint_path_for(Path(listed[1]))
    checkpoint.touch()  # the dry run only says that it is there; it reads nothing
    assert cli.main([*argv, "--dry-run"]) == 0
    assert f"to train: {listed[1]}\n  continues from its checkpoint {checkpoint}\n" in capsys.readouterr().out
    checkpoint.unlink()
    assert sorted(p.name for p in (tmp_path / "hpg").iterdir() if not p.name.startswith(".")) == [Path(listed[0]).name]


def test_failed_runs_do_not_stop_a_sweep(tmp_path, capsys):
    argv = ["sweep", "--algo", "hpg", "--env", ENV, "--runs", "1", "--workers", "1", "-f", str(tmp_path), *TINY]
    argv += ["--grid", "max_active_goals=0,1"]  # 0 is rejected by the algorithm: that run fails, the other trains
    assert cli.main(argv) == 1
    captured = capsys.readouterr()
    assert "2 settings x 1 seed = 2 runs" in captured.out
    assert "1 run trained, 0 skipped (finished before), 1 failed" in captured.out
    assert "(1 run)" in captured.out and "(1 runs)" not in captured.out  # the summary line of the setting that trained
    assert "max_active_goals" in captured.err
    assert len([p for p in (tmp_path / "hpg").iterdir() if not p.name.startswith(".")]) == 1
