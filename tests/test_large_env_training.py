"""Short training runs of HPG and GCPG on FetchPush and Ms. Pac-man, through ``sb3-hindsight train`` and the
shipped ``zoo_configs`` entries (thesis Table 4.2), with the internals of every update observed.

Each run trains a handful of batches with a 2-episode evaluation and checks that the updates happened, the losses
are finite, the parameters moved and the hindsight goal set is sane; for Ms. Pac-man it also checks that a batch
holds its uint8 image observations once per state (``[E, T + 1, 4, 84, 84]``, no float or per-goal copy).
"""

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import torch as th

from sb3_hindsight import GCPG, HPG
from sb3_hindsight.common.base import HindsightAlgorithm
from sb3_hindsight.common.episode_buffer import EpisodeBuffer
from sb3_hindsight.evaluation import load_evaluations
from sb3_hindsight.experiments import cli
from sb3_hindsight.experiments.config import resolve_run_config

th.set_num_threads(1)
CONFIGS = Path(__file__).resolve().parents[1] / "zoo_configs"
PACMAN = "sb3_hindsight/MsPacmanGoal-v0"
FETCH = "sb3_hindsight/FetchPushDiscrete-v0"
PACMAN_STATE_BYTES = 4 * 84 * 84


def _needs(env_id: str) -> None:
    if env_id == PACMAN:
        pytest.importorskip("ale_py")
    else:
        pytest.importorskip("mujoco")
        pytest.importorskip("gymnasium_robotics")


class Recorder:
    """Observes every update of a CLI run: the raw batch, the relabelled tensors, the stats and the parameters."""

    def __init__(self, monkeypatch: pytest.MonkeyPatch) -> None:
        self.batches: list = []
        self.data: list = []
        self.stats: list[dict[str, float]] = []
        self.before: np.ndarray | None = None
        self.after: np.ndarray | None = None
        self.model: HindsightAlgorithm | None = None
        recorder = self
        get, prepare = EpisodeBuffer.get, HindsightAlgorithm.prepare_batch

        def recording_get(buffer):
            batch = get(buffer)
            recorder.batches.append(batch)
            return batch

        def recording_prepare(model):
            if recorder.before is None:
                recorder.model, recorder.before = model, recorder.parameters(model)
            data = prepare(model)
            recorder.data.append(data)
            return data

        monkeypatch.setattr(EpisodeBuffer, "get", recording_get)
        monkeypatch.setattr(HindsightAlgorithm, "prepare_batch", recording_prepare)
        for algo in (HPG, GCPG):
            update = algo._update

            def recording_update(model, data, update=update):
                stats = update(model, data)
                recorder.stats.append(stats)
                return stats

            monkeypatch.setattr(algo, "_update", recording_update)

    @staticmethod
    def parameters(model: HindsightAlgorithm) -> np.ndarray:
        return th.cat([p.detach().flatten() for p in model.policy.parameters()]).numpy().copy()


def train(algo: str, env_id: str, tmp_path: Path, n_batches: int, batch_size: int = 2) -> Path:
    argv = [
        "train", "--algo", algo, "--env", env_id, "--seed", "0", "-conf", str(CONFIGS / f"{algo}.yml"),
        "--batch-size", str(batch_size), "--n-batches", str(n_batches), "--eval-freq", str(n_batches),
        "--eval-episodes", "2", "-f", str(tmp_path), "--num-threads", "1",
    ]  # fmt: skip
    assert cli.main(argv) == 0
    (run_dir,) = [p for p in (tmp_path / algo).iterdir() if not p.name.startswith(".")]
    return run_dir


def check_run(recorder: Recorder, run_dir: Path, algo: str, env_id: str, n_batches: int, batch_size: int) -> None:
    config = resolve_run_config(algo, env_id, batch_size=batch_size, conf_file=CONFIGS / f"{algo}.yml")
    model = recorder.model
    assert model is not None and model._n_updates == n_batches
    assert len(recorder.stats) == len(recorder.data) == len(recorder.batches) == n_batches
    assert model.batch_size == batch_size and model.learning_rate == config.hyperparams["learning_rate"]
    assert all(np.isfinite(stats["policy_loss"]) for stats in recorder.stats)
    after = recorder.after = recorder.parameters(model)  # the parameters of the saved model
    if algo == "hpg":  # hindsight goals are achieved by construction: every batch has a learning signal
        assert not np.allclose(recorder.before, after)
    else:  # GCPG learns only from episodes that reached their own goal, rare in a few random batches
        if any(bool(data.rewards.any()) for data in recorder.data):
            assert not np.allclose(recorder.before, after)
        else:
            np.testing.assert_array_equal(recorder.before, after)
        # One more update on the last batch with a reward after its first action moves the parameters.
        rewards = recorder.data[-1].rewards.clone()
        rewards[0, 0] = 1.0
        stats = model._update(dataclasses.replace(recorder.data[-1], rewards=rewards))
        assert np.isfinite(stats["policy_loss"]) and stats["policy_loss"] != 0.0
        assert not np.allclose(after, recorder.parameters(model))
    for batch, data in zip(recorder.batches, recorder.data, strict=True):
        assert batch.n_episodes == batch_size and data.action_mask.sum() == batch.lengths.sum() > 0
        n_goals = data.goals.shape[0]
        if algo == "hpg":
            assert 0 < n_goals <= batch_size * config.hyperparams["max_active_goals"]
            assert data.goal_rewards.shape == (batch_size, n_goals, batch.actions.shape[1])
            assert np.isfinite(recorder.stats[0]["effective_sample_size"])
            # Every hindsight goal was achieved after an action of some episode of the batch.
            achieved = batch.achieved_goals[:, 1:][batch.action_mask]
            assert all((achieved == goal).all(axis=-1).any() for goal in data.goals.numpy())
        else:
            assert n_goals == 0
    summary = (run_dir / "summary.json").read_text()
    assert f'"n_batches": {n_batches}' in summary
    evaluations = load_evaluations(run_dir)
    assert list(evaluations["batches"]) == [0, n_batches] and evaluations["results"].shape == (2, 2)
    assert np.isfinite(evaluations["results"]).all()


def check_images_stored_once(recorder: Recorder) -> None:
    """Ms. Pac-man: uint8 frames, one copy per state, shared (not copied) by the tensors the update reads."""
    for batch, data in zip(recorder.batches, recorder.data, strict=True):
        images = batch.observations["observation"]
        horizon = int(batch.lengths.max())
        assert horizon <= 27  # T = 28 states
        assert images.dtype == np.uint8 and images.shape == (batch.n_episodes, horizon + 1, 4, 84, 84)
        tensor = data.observations["observation"]
        assert tensor.dtype == th.uint8 and tuple(tensor.shape) == images.shape
        assert tensor.data_ptr() == images.ctypes.data  # the same memory: no float (or any) copy for the update
        stored = sum(t.numel() * t.element_size() for t in data.observations.values())
        assert stored < 1.01 * images.shape[0] * images.shape[1] * PACMAN_STATE_BYTES
    # The episode buffer keeps the frames of running and waiting episodes as uint8 too, and no other image array.
    buffer = recorder.model.rollout_buffer
    assert buffer._obs["observation"].dtype == np.uint8 and buffer._obs["observation"].shape[2:] == (4, 84, 84)
    assert all(value.ndim <= 3 for key, value in buffer._obs.items() if key != "observation")
    for observations, _, _ in buffer._completed:
        assert observations["observation"].dtype == np.uint8


@pytest.mark.parametrize("algo", ["hpg", "gcpg"])
def test_ms_pacman_training(algo, tmp_path, monkeypatch):
    _needs(PACMAN)
    recorder = Recorder(monkeypatch)
    run_dir = train(algo, PACMAN, tmp_path, n_batches=3)
    check_run(recorder, run_dir, algo, PACMAN, n_batches=3, batch_size=2)
    check_images_stored_once(recorder)
    policy = recorder.model.policy
    assert type(policy).__name__ == "CnnGoalConditionedPolicy" and policy.weight_init == "glorot"
    loaded = (HPG if algo == "hpg" else GCPG).load(run_dir / "model.zip", device="cpu")
    assert type(loaded.policy) is type(policy)
    np.testing.assert_array_equal(Recorder.parameters(loaded), recorder.after)


@pytest.mark.parametrize("algo", ["hpg", "gcpg"])
def test_fetch_push_training(algo, tmp_path, monkeypatch):
    _needs(FETCH)
    recorder = Recorder(monkeypatch)
    run_dir = train(algo, FETCH, tmp_path, n_batches=3)
    check_run(recorder, run_dir, algo, FETCH, n_batches=3, batch_size=2)
    policy = recorder.model.policy
    assert policy.net_arch == [256, 256, 256] and policy.weight_init == "glorot"
    assert recorder.batches[0].observations["observation"].shape[1:] == (recorder.batches[0].lengths.max() + 1, 29)


@pytest.mark.slow
@pytest.mark.parametrize("env_id", [PACMAN, FETCH])
def test_hpg_batch_size_16(env_id, tmp_path, monkeypatch):
    _needs(env_id)
    recorder = Recorder(monkeypatch)
    run_dir = train("hpg", env_id, tmp_path, n_batches=2, batch_size=16)
    check_run(recorder, run_dir, "hpg", env_id, n_batches=2, batch_size=16)
    assert recorder.model.max_active_goals == 3
    if env_id == PACMAN:
        check_images_stored_once(recorder)
