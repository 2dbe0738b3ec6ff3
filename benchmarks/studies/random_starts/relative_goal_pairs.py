"""
The relative-goal input on the thesis's tasks: each run of ``benchmarks/results/relative_goal`` (HPG with the shipped
config and ``relative_goal=True``) beside the definitive run of the same env, seed, batch size and rates with the raw
input only (the unlabelled HPG cell), as a markdown table of average performance.

Usage::

    python benchmarks/studies/random_starts/relative_goal_pairs.py
"""

from __future__ import annotations

import json
from pathlib import Path

RESULTS = Path(__file__).resolve().parents[2] / "results"
MATCHED = ("batch_size", "learning_rate", "max_active_goals", "baseline")


def summaries(folder: Path) -> list[dict]:
    """:return: every run summary under ``folder``"""
    return [
        json.loads(path.read_text())
        for path in sorted(folder.glob("*/hpg/*/summary.json")) + sorted(folder.glob("hpg/*/summary.json"))
    ]


def key(summary: dict) -> tuple:
    config = summary["config"]
    return (
        config["env_id"],
        config["seed"],
        *(bool(config["hyperparams"].get(k)) if k == "baseline" else config["hyperparams"].get(k) for k in MATCHED),
    )


def main() -> None:
    thesis = {key(s): s for s in summaries(RESULTS / "definitive") if s["config"].get("label") is None}
    print("| env | seed | raw input | relative goal | difference |\n|---|---|---|---|---|")
    for run in summaries(RESULTS / "relative_goal"):
        raw = thesis.get(key(run))
        ours = run["average_performance"]
        if raw is None:
            print(f"| {run['config']['env_id']} | {run['config']['seed']} | (no definitive run) | {ours:.2f} | |")
            continue
        base = raw["average_performance"]
        print(f"| {run['config']['env_id']} | {run['config']['seed']} | {base:.2f} | {ours:.2f} | {ours - base:+.2f} |")


if __name__ == "__main__":
    main()
