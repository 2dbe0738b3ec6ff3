"""Rewrite every ``evaluations.npz`` under a folder with ``np.savez_compressed`` (same arrays, about 14x smaller).

Runs finished before the evaluation callback wrote compressed files keep their numbers exactly: each file is
loaded, rewritten to a temporary file, re-loaded and compared array by array before it replaces the original.
Only finished runs (their ``summary.json`` is written after the last evaluation) are touched, so a sweep may run
meanwhile.
Usage: ``python benchmarks/compress_evaluations.py [benchmarks/results]``.
"""

from __future__ import annotations

import os
import sys
import zipfile
from pathlib import Path

import numpy as np


def compress(path: Path) -> bool:
    """:return: whether ``path`` was rewritten (``False`` when it is already compressed)."""
    with zipfile.ZipFile(path) as archive:
        if all(info.compress_type == zipfile.ZIP_DEFLATED for info in archive.infolist()):
            return False
    with np.load(path, allow_pickle=False) as data:
        arrays = {key: data[key] for key in data.files}
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(tmp, "wb") as handle:
        np.savez_compressed(handle, **arrays)
    with np.load(tmp, allow_pickle=False) as check:
        if set(check.files) != set(arrays) or not all(np.array_equal(check[key], arrays[key]) for key in arrays):
            tmp.unlink()
            raise RuntimeError(f"{path}: the compressed copy differs from the original; left unchanged.")
    os.replace(tmp, path)
    return True


def main() -> None:
    root = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).parent / "results")
    paths = sorted(path for path in root.rglob("evaluations.npz") if (path.parent / "summary.json").exists())
    rewritten = sum(compress(path) for path in paths)
    print(f"{rewritten} of {len(paths)} evaluations.npz files compressed under {root}")


if __name__ == "__main__":
    main()
