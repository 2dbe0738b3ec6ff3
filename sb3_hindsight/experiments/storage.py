"""
Where finished runs are stored.

A run lives in ``<log folder>/<algo>/<env slug>_s<seed>_<run hash>/`` (rl-zoo's ``<algo>/<env>_<id>`` layout, so
rl-zoo's ``all_plots`` finds ``evaluations.npz``), where the run hash covers the full resolved config plus seed:
results of different configs never share a folder. A run folder holds ``model.zip``, ``config.yml``
(resolved config and provenance), ``evaluations.npz`` and ``summary.json``. It is written in a hidden temporary
folder next to it and renamed into place when the run has finished, so a folder that exists is complete. A run in
progress keeps its checkpoint beside its folder (:func:`checkpoint_path_for`).
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from sb3_hindsight.common.files import is_stale_temporary, temp_sibling
from sb3_hindsight.experiments.config import RunConfig

#: Files of a finished run folder.
RUN_FILES = ("model.zip", "config.yml", "evaluations.npz", "summary.json")


def run_dir_for(config: RunConfig, log_folder: str | Path) -> Path:
    """
    :param config: the run's config
    :param log_folder: root of the results
    :return: the run's folder ``<log_folder>/<algo>/<env slug>_s<seed>_<run hash>``
    """
    return Path(log_folder) / config.algo / config.run_name()


def checkpoint_path_for(run_dir: Path) -> Path:
    """
    :param run_dir: a run folder
    :return: the file of the run's checkpoint while it is in progress (hidden, beside the folder)
    """
    return run_dir.parent / f".checkpoint-{run_dir.name}.pkl.gz"


def is_finished(run_dir: Path) -> bool:
    """
    :param run_dir: a run folder
    :return: whether the run finished (folders appear complete, by rename)
    """
    return (run_dir / "summary.json").is_file()


def load_summary(run_dir: Path) -> dict[str, Any]:
    """
    :param run_dir: a finished run folder
    :return: its ``summary.json``
    """
    return json.loads((run_dir / "summary.json").read_text())


def collect_files(folder: Path) -> dict[str, bytes]:
    """
    :param folder: a folder
    :return: ``{relative path: contents}`` of every file below it
    """
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


@contextlib.contextmanager
def temporary_run_folder(run_dir: Path) -> Iterator[Path]:
    """
    Give a new hidden sibling folder of ``run_dir`` to write the run into; remove it on the way out unless it was
    renamed into place.

    :param run_dir: a run folder
    :return: the context, which yields the new folder
    """
    run_dir.parent.mkdir(parents=True, exist_ok=True)
    tmp = temp_sibling(run_dir)
    tmp.mkdir()
    try:
        yield tmp
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)


def store_run(files: dict[str, bytes], run_dir: Path) -> bool:
    """
    Store a finished run atomically: write into a hidden temporary sibling folder, then rename it to ``run_dir``.

    :param files: ``{relative path: contents}``
    :param run_dir: the run's folder
    :return: ``False`` when ``run_dir`` already held a finished run (kept; the new files are dropped)
    """
    with temporary_run_folder(run_dir) as tmp:
        for rel, data in files.items():
            path = tmp / rel
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(data)
        if run_dir.exists() and not is_finished(run_dir):
            shutil.rmtree(run_dir)  # leftovers of an old layout or a hand edit: never a finished run
        try:
            os.rename(tmp, run_dir)
        except OSError:
            if is_finished(run_dir):
                return False
            raise
        return True


def replace_run(folder: Path, run_dir: Path) -> None:
    """
    Rename ``folder`` (from :func:`temporary_run_folder`) to ``run_dir``, replacing what ``run_dir`` held.

    :param folder: a finished run's files
    :param run_dir: the run's folder
    """
    if run_dir.exists():
        old = temp_sibling(run_dir, "old")
        os.rename(run_dir, old)
        shutil.rmtree(old, ignore_errors=True)
    os.rename(folder, run_dir)


def clean_stale_temporaries(log_folder: str | Path) -> list[Path]:
    """
    Remove the hidden temporary folders (and checkpoint files) of runs whose process died (e.g. a killed sweep) on
    this host.

    :param log_folder: results root
    :return: the folders and files removed
    """
    removed = []
    for tmp in [*Path(log_folder).glob("*/.tmp-*"), *Path(log_folder).glob("*/.old-*")]:
        if not is_stale_temporary(tmp):
            continue
        if tmp.is_dir():
            shutil.rmtree(tmp, ignore_errors=True)
        else:
            tmp.unlink(missing_ok=True)
        removed.append(tmp)
    return removed
