"""
Other HPG settings on the thesis's tasks: each run of a results folder beside the definitive run of the same env and
seed with the shipped config's own settings (its default entry, batch size 2, no label; with a baseline the
``HPG+B-floor`` cell), as a markdown table of average performance with the mean over each label's pairs per env.

Usage::

    python benchmarks/studies/random_starts/thesis_pairs.py benchmarks/results/relative_goal
    python benchmarks/studies/random_starts/thesis_pairs.py benchmarks/results/hpg_defaults
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).resolve().parents[2] / "results"


def summaries(folder: Path) -> list[dict]:
    """:return: every HPG run summary under ``folder``"""
    return [json.loads(path.read_text()) for path in sorted(folder.glob("**/hpg/*/summary.json"))]


def key(summary: dict) -> tuple:
    config = summary["config"]
    return config["env_id"], config["seed"], bool(config["hyperparams"].get("baseline"))


def thesis_runs() -> dict[tuple, dict]:
    """The definitive runs of each shipped config's default entry, by (env, seed, baseline)."""
    runs = {}
    for summary in summaries(RESULTS / "definitive"):
        config = summary["config"]
        baseline = bool(config["hyperparams"].get("baseline"))
        if config["config_key"] == config["env_id"] and config.get("label") == ("HPG+B-floor" if baseline else None):
            runs[key(summary)] = summary
    return runs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folder", type=Path, help="results folder of the runs to pair")
    args = parser.parse_args()
    thesis = thesis_runs()
    differences: dict[tuple, list[tuple[float, float]]] = defaultdict(list)
    print("| label | env | baseline | seed | thesis settings | these settings | difference |\n|---|---|---|---|---|---|---|")
    for run in sorted(summaries(args.folder), key=lambda run: (str(run["config"].get("label")), *key(run))):
        label, (env, seed, baseline) = run["config"].get("label"), key(run)
        ours = run["average_performance"]
        raw = thesis.get(key(run))
        if raw is None:
            print(f"| {label} | {env} | {baseline} | {seed} | (no definitive run) | {ours:.2f} | |")
            continue
        base = raw["average_performance"]
        differences[str(label), env, baseline].append((base, ours))
        print(f"| {label} | {env} | {baseline} | {seed} | {base:.2f} | {ours:.2f} | {ours - base:+.2f} |")
    print(
        "\n| label | env | baseline | pairs | thesis settings | these settings | difference (min, max) |\n"
        "|---|---|---|---|---|---|---|"
    )
    for (label, env, baseline), pairs in sorted(differences.items()):
        base, ours = np.array(pairs).T
        diff = ours - base
        print(
            f"| {label} | {env} | {baseline} | {len(pairs)} | {base.mean():.2f} | {ours.mean():.2f} | "
            f"{diff.mean():+.2f} ({diff.min():+.2f}, {diff.max():+.2f}) |"
        )


if __name__ == "__main__":
    main()
