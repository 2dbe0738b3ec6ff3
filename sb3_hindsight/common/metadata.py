"""Provenance recorded in every result file: package versions, the git revision of the code and the machine."""

from __future__ import annotations

import contextlib
import functools
import importlib.metadata
import json
import platform
import subprocess
from pathlib import Path
from typing import Any

#: Distributions whose versions every result file records.
RECORDED_PACKAGES = ("sb3_hindsight", "stable_baselines3", "torch", "gymnasium", "numpy")


def _version(distribution: str) -> str:
    """
    :param distribution: distribution (pip) name
    :return: its installed version, or ``"unknown"``
    """
    try:
        return importlib.metadata.version(distribution)
    except importlib.metadata.PackageNotFoundError:
        try:
            module = __import__(distribution)
            return str(getattr(module, "__version__", "unknown"))
        except ImportError:
            return "unknown"


@functools.lru_cache(maxsize=1)
def package_versions() -> dict[str, str]:
    """
    :return: ``{distribution: version}`` for :data:`RECORDED_PACKAGES`
    """
    return {name: _version(name) for name in RECORDED_PACKAGES}


def _git(*args: str, cwd: Path) -> str | None:
    try:
        out = subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=True, timeout=10, check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() if out.returncode == 0 else None


@functools.lru_cache(maxsize=4)
def git_revision(path: str | None = None) -> dict[str, Any]:
    """
    The git revision of the checkout that holds the ``sb3_hindsight`` source (or ``path``).

    :param path: a folder inside the checkout; default: the folder of this package
    :return: ``{"revision": sha or "unknown", "dirty": bool or "unknown"}``; dirty means tracked files differ from
        ``HEAD``
    """
    cwd = Path(path) if path is not None else Path(__file__).resolve().parent
    revision = _git("rev-parse", "HEAD", cwd=cwd)
    if not revision:
        return {"revision": "unknown", "dirty": "unknown"}
    status = _git("status", "--porcelain", "--untracked-files=no", cwd=cwd)
    return {"revision": revision, "dirty": "unknown" if status is None else bool(status)}


@functools.lru_cache(maxsize=1)
def machine() -> dict[str, str]:
    """
    The machine a run was trained on. Runs of one seed repeat bit for bit on machines whose torch dispatches to the
    same CPU kernels; on others the last bits of a result can differ, which can flip a near-tied greedy action.

    :return: ``{"cpu": model name, "torch_cpu_capability": e.g. "AVX2", "platform": OS and architecture}``
    """
    import torch as th

    cpu = platform.processor() or "unknown"
    with contextlib.suppress(OSError):
        names = [
            line.split(":", 1)[1].strip()
            for line in Path("/proc/cpuinfo").read_text().splitlines()
            if line.startswith("model name")
        ]
        cpu = names[0] if names else cpu
    return {"cpu": cpu, "torch_cpu_capability": th.backends.cpu.get_cpu_capability(), "platform": platform.platform()}


def run_metadata(config: dict[str, Any] | None = None, seed: int | None = None) -> dict[str, Any]:
    """
    :param config: the run's resolved configuration (plain data)
    :param seed: the run's seed
    :return: the provenance block written into every result file of a run
    """
    return {
        "config": config,
        "seed": seed,
        "versions": dict(package_versions()),
        "git": dict(git_revision()),
        "machine": dict(machine()),
    }


def to_json(data: Any) -> str:
    """
    :param data: plain data (numpy scalars are converted)
    :return: JSON text
    """
    return json.dumps(data, sort_keys=True, default=_json_default)


def _json_default(obj: Any) -> Any:
    if hasattr(obj, "item"):
        return obj.item()
    if hasattr(obj, "tolist"):
        return obj.tolist()
    if isinstance(obj, Path):
        return str(obj)
    return repr(obj)
