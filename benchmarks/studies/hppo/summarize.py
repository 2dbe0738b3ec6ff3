"""
Markdown table of finished thesis-protocol runs: one row per env and label, with the number of runs and seeds, the
average performance (mean over the 101 greedy evaluations of the mean return; mean, smallest and largest over the
runs), the final evaluation's mean return and success rate, and the wall time per run.

Usage (the tables in ``README.md`` beside this file)::

    python benchmarks/studies/hppo/summarize.py benchmarks/results/hppo/search
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from pathlib import Path

import numpy as np


def table(folders: list[Path]) -> list[str]:
    """:return: the table's lines, sorted by env and label."""
    runs: dict[tuple[str, str], list[dict]] = defaultdict(list)
    for folder in folders:
        for path in sorted(folder.glob("**/summary.json")):
            summary = json.loads(path.read_text())
            runs[(summary["config"]["env_id"], str(summary["label"]))].append(summary)
    lines = [
        "| env | label | runs (seeds) | average performance (min, max) | final return | final success | minutes per run |",
        "|---|---|---|---|---|---|---|",
    ]
    for (env, label), group in sorted(runs.items()):
        perf = np.array([run["average_performance"] for run in group])
        seeds = ", ".join(str(seed) for seed in sorted(run["seed"] for run in group))
        final = np.mean([run["final_mean_return"] for run in group])
        success = np.mean([run["final_success_rate"] for run in group])
        minutes = np.mean([run["wall_time_s"] for run in group]) / 60
        lines.append(
            f"| {env.split('/')[-1]} | {label} | {len(group)} ({seeds}) "
            f"| {perf.mean():.2f} ({perf.min():.2f}, {perf.max():.2f}) | {final:.2f} | {success:.0%} | {minutes:.1f} |"
        )
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folders", nargs="+", type=Path, help="results folders")
    print("\n".join(table(parser.parse_args().folders)))


if __name__ == "__main__":
    main()
