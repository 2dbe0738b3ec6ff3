"""The committed definitive runs use seeds disjoint from the searches that selected their settings.

A definitive run whose setting a search also ran with the same seed repeats that search run (at a longer budget, it
trains on the same batches for the batches they share), so the selection would have seen part of the result it is
judged by. Settings are compared without their budget (``n_batches``, ``eval_freq``) and without their label.
"""

from __future__ import annotations

import json
from collections import defaultdict
from pathlib import Path

RESULTS = Path(__file__).resolve().parents[1] / "benchmarks" / "results"
# Not part of what a run trains on: its budget, its name in the reports, where it ran, the config entry it came from
# (its resolved hyperparameters are compared instead).
IGNORED = ("seed", "n_batches", "eval_freq", "label", "device", "config_key")


def setting_key(config: dict) -> str:
    """:return: the run's setting, budget and seed left out"""
    return json.dumps({key: value for key, value in config.items() if key not in IGNORED}, sort_keys=True)


def runs(folder: Path) -> list[tuple[Path, dict]]:
    """:return: (run folder, config) of every run under ``folder``"""
    return [(path.parent, json.loads(path.read_text())["config"]) for path in sorted(folder.glob("**/summary.json"))]


def shared_seeds(definitive: Path, search: Path) -> list[str]:
    """:return: the definitive runs (folder relative to ``definitive``) whose setting and seed a search run has"""
    searched: dict[str, set[int]] = defaultdict(set)
    for _, config in runs(search):
        searched[setting_key(config)].add(config["seed"])
    return [
        str(run_dir.relative_to(definitive))
        for run_dir, config in runs(definitive)
        if config["seed"] in searched[setting_key(config)]
    ]


def _write(root: Path, name: str, **config) -> None:
    base = {
        "algo": "hpg",
        "env_id": "sb3_hindsight/BitFlipping8-v0",
        "env_kwargs": {},
        "hyperparams": {"batch_size": 2, "learning_rate": 1e-3},
        "n_envs": 1,
        "n_eval_episodes": 256,
        "policy": "MultiInputPolicy",
        "n_batches": 2000,
        "eval_freq": 20,
        "label": None,
        "seed": 0,
    }
    (root / name).mkdir(parents=True)
    (root / name / "summary.json").write_text(json.dumps({"config": {**base, **config}}))


def test_shared_seeds_ignores_the_budget_and_the_label(tmp_path):
    search, definitive = tmp_path / "search", tmp_path / "definitive"
    _write(search, "hpg/s0", seed=0)
    _write(search, "hpg/s1", seed=1)
    _write(definitive, "hpg/s1", seed=1, n_batches=5000, eval_freq=50, label="HPG-b5000")
    _write(definitive, "hpg/s2", seed=2)
    _write(definitive, "hpg/other-rate", seed=0, hyperparams={"batch_size": 2, "learning_rate": 5e-4})
    _write(definitive, "hpg/other-batch-size", seed=0, hyperparams={"batch_size": 16, "learning_rate": 1e-3})
    assert shared_seeds(definitive, search) == ["hpg/s1"]


def test_no_definitive_run_repeats_a_search_run():
    shared = shared_seeds(RESULTS / "definitive", RESULTS / "search")
    assert not shared, f"{len(shared)} definitive runs have a search run's setting and seed:\n" + "\n".join(shared[:20])
