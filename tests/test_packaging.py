"""The package as pip builds it: the wheel ships the config files, and the command it installs finds them."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from sb3_hindsight.experiments.config import default_config_dir

ROOT = Path(__file__).resolve().parents[1]
#: no PYTHONPATH (it would import this checkout) and no package index (everything is local)
PIP_ENV = {
    **{key: value for key, value in os.environ.items() if key != "PYTHONPATH"},
    "PIP_NO_INDEX": "1",
    "PIP_DISABLE_PIP_VERSION_CHECK": "1",
    "OMP_NUM_THREADS": "1",
}


def test_listed_packages_are_the_found_ones_and_the_configs():
    tomllib = pytest.importorskip("tomllib")
    setuptools = pytest.importorskip("setuptools")
    settings = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    found = setuptools.find_packages(str(ROOT), include=["sb3_hindsight", "sb3_hindsight.*"])
    assert sorted(settings["packages"]) == sorted([*found, "sb3_hindsight.zoo_configs"])
    assert settings["package-dir"] == {"sb3_hindsight.zoo_configs": "zoo_configs"}


def test_a_checkout_uses_its_own_configs():
    assert default_config_dir() == ROOT / "zoo_configs"


def run(command: list[str | Path], cwd: Path | None = None) -> str:
    out = subprocess.run(list(map(str, command)), cwd=cwd, env=PIP_ENV, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-3000:]
    return out.stdout


@pytest.mark.slow
def test_installed_wheel_runs_the_readme_command_from_any_folder(tmp_path):
    source = tmp_path / "source"  # a copy: the build writes build/ and *.egg-info into its source folder
    source.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, source / name)
    for name in ("sb3_hindsight", "zoo_configs"):
        shutil.copytree(ROOT / name, source / name, ignore=shutil.ignore_patterns("__pycache__"))
    run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-w", tmp_path / "dist", source])
    (wheel,) = (tmp_path / "dist").glob("sb3_hindsight-*.whl")
    with zipfile.ZipFile(wheel) as archive:
        shipped = {name for name in archive.namelist() if name.startswith("sb3_hindsight/zoo_configs/")}
    assert shipped == {f"sb3_hindsight/zoo_configs/{path.name}" for path in (ROOT / "zoo_configs").glob("*.yml")}

    # torch and the other dependencies come from this interpreter's site-packages; pip runs from there too
    venv = tmp_path / "venv"
    run([sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", venv])
    run([venv / "bin" / "python", "-m", "pip", "install", "--no-deps", "--force-reinstall", wheel])
    empty = tmp_path / "empty"
    empty.mkdir()
    imported = run([venv / "bin" / "python", "-c", "import sb3_hindsight; print(sb3_hindsight.__file__)"], cwd=empty)
    assert Path(imported.strip()).is_relative_to(venv)  # the wheel's package, not an editable install's
    train = ["train", "--algo", "hpg", "--env", "sb3_hindsight/BitFlipping8-v0", "--seed", "0"]  # README's first command
    run([venv / "bin" / "sb3-hindsight", *train, "--n-batches", "2", "--eval-freq", "1", "--eval-episodes", "4"], cwd=empty)
    (run_dir,) = (empty / "logs" / "hpg").iterdir()
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["n_batches"] == 2 and summary["config"]["config_key"] == "sb3_hindsight/BitFlipping8-v0"
