"""The scripts of ``benchmarks/``, imported as modules for the tests of their functions."""

import importlib.util
from pathlib import Path
from types import ModuleType

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


def load_benchmark_script(path: str) -> ModuleType:
    """
    :param path: the script's path under ``benchmarks/``, e.g. ``results_table.py`` or
        ``studies/episode_ends/episode_ends.py`` (the ``.py`` may be left out)
    :return: the script as a module (its ``main`` not run)
    """
    file = BENCHMARKS / (path if path.endswith(".py") else f"{path}.py")
    spec = importlib.util.spec_from_file_location(file.stem, file)
    assert spec is not None and spec.loader is not None and file.is_file(), f"no script {file.relative_to(BENCHMARKS.parent)}"
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
