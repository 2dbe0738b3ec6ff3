"""
Checkpoints of runs in progress: a long run that is stopped (a killed sweep, the end of a machine's lease) continues
from its last checkpoint exactly as if it had never stopped.

A checkpoint is one file beside the run's folder, ``<log folder>/<algo>/.checkpoint-<run name>.pkl.gz``
(:func:`~sb3_hindsight.experiments.storage.checkpoint_path_for`), replaced atomically. It holds the model as
:meth:`~sb3_hindsight.common.base.HindsightAlgorithm.save` writes it (with the RNG states, the training env's state
and the episodes in progress) and the evaluations so far with the evaluation env's state. Exact continuation needs
envs with ``get_state`` / ``set_state``: the package's envs have them; with other envs the run continues from
freshly reset episodes (with a warning).
"""

from __future__ import annotations

import gzip
import io
import pickle
import time
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from stable_baselines3.common.callbacks import BaseCallback

from sb3_hindsight.common.files import write_atomic
from sb3_hindsight.evaluation import GreedyEvalCallback

#: Format of the checkpoint file; a checkpoint of another format is not used.
CHECKPOINT_FORMAT = 1


def write_checkpoint(
    path: Path, model: Any, evaluation: GreedyEvalCallback, run_hash: str, wall_time_s: float, resumed_at: Sequence[int]
) -> None:
    """
    Write a checkpoint atomically (a temporary file renamed over ``path``).

    :param path: the checkpoint file
    :param model: the model, between two training batches
    :param evaluation: the run's evaluation callback
    :param run_hash: the run's config hash, checked when the checkpoint is read
    :param wall_time_s: training seconds so far
    :param resumed_at: batches at which the run was resumed before
    """
    model_file = io.BytesIO()
    model.save(model_file)
    payload = {
        "format": CHECKPOINT_FORMAT,
        "run_hash": run_hash,
        "n_updates": int(model._n_updates),
        "model": model_file.getvalue(),
        "evaluation": evaluation.get_state(),
        "wall_time_s": float(wall_time_s),
        "resumed_at": list(resumed_at),
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    # a process killed while writing leaves its temporary file to clean_stale_temporaries
    write_atomic(path, gzip.compress(pickle.dumps(payload, protocol=pickle.HIGHEST_PROTOCOL), compresslevel=1))


def read_checkpoint(path: Path, run_hash: str) -> dict[str, Any] | None:
    """
    :param path: the checkpoint file
    :param run_hash: the config hash of the run that wants to continue
    :return: the checkpoint, or ``None`` (with a warning when a file exists but cannot be used)
    """
    if not path.is_file():
        return None
    try:
        payload = pickle.loads(gzip.decompress(path.read_bytes()))
    except Exception as error:  # noqa: BLE001 - any unreadable file means: start over
        warnings.warn(f"The checkpoint {path} cannot be read ({error}); the run starts over.", stacklevel=2)
        return None
    if not isinstance(payload, dict) or payload.get("format") != CHECKPOINT_FORMAT or payload.get("run_hash") != run_hash:
        warnings.warn(f"The checkpoint {path} is of another format or run; the run starts over.", stacklevel=2)
        return None
    return payload


class RunCheckpointCallback(BaseCallback):
    """
    Write the run's checkpoint at the first batch boundary ``interval_s`` seconds after the last one (or after the
    start), after that boundary's evaluation; never after the last batch.

    :param path: the checkpoint file
    :param evaluation: the run's evaluation callback (listed before this one)
    :param run_hash: the run's config hash
    :param n_batches: the run's training batches
    :param interval_s: seconds between checkpoints
    :param wall_time_s: training seconds before this ``learn`` call (of a resumed run)
    :param resumed_at: batches at which the run was resumed, this time included
    """

    def __init__(
        self,
        path: Path,
        evaluation: GreedyEvalCallback,
        run_hash: str,
        n_batches: int,
        interval_s: float,
        wall_time_s: float = 0.0,
        resumed_at: Sequence[int] = (),
    ) -> None:
        super().__init__()
        if interval_s <= 0:
            raise ValueError(f"interval_s must be positive, got {interval_s}.")
        self.path = path
        self.evaluation = evaluation
        self.run_hash = run_hash
        self.n_batches = int(n_batches)
        self.interval_s = float(interval_s)
        self.wall_time_s = float(wall_time_s)
        self.resumed_at = list(resumed_at)
        self._start = self._last = time.monotonic()
        self._saved_at = -1

    def _on_training_start(self) -> None:
        self._start = self._last = time.monotonic()

    def _on_rollout_start(self) -> None:
        n_updates = int(self.model._n_updates)
        if n_updates >= self.n_batches or n_updates == self._saved_at or time.monotonic() - self._last < self.interval_s:
            return
        wall = self.wall_time_s + time.monotonic() - self._start
        write_checkpoint(self.path, self.model, self.evaluation, self.run_hash, wall, self.resumed_at)
        self._last = time.monotonic()
        self._saved_at = n_updates

    def _on_step(self) -> bool:
        return True
