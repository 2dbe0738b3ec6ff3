"""
Where on four rooms the greedy policy fails: success by where the goal lies from the start (same room, an adjacent
room, a far room, a door), for every finished run with a saved model under the given folders, as a markdown table
of each label's mean over its runs.

Usage (the numbers in ``README.md`` beside this file)::

    python benchmarks/studies/goal_groups/goal_groups.py benchmarks/results/hpg_defaults --out groups.json
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from pathlib import Path

import numpy as np
import torch as th

from sb3_hindsight import ALGOS
from sb3_hindsight.common.metadata import run_metadata, to_json
from sb3_hindsight.envs.grid_world import GOAL_GROUPS
from sb3_hindsight.evaluation import success_by_goal_group

ENV_ID = "sb3_hindsight/FourRooms-v0"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folders", nargs="+", type=Path, help="results folders of finished runs")
    parser.add_argument("--episodes", type=int, default=2000, help="greedy episodes per run")
    parser.add_argument("--out", type=Path, required=True, help="JSON file of every run's breakdown")
    args = parser.parse_args()
    th.set_num_threads(1)
    provenance = json.loads(to_json(run_metadata({"env_id": ENV_ID, "episodes": args.episodes})))
    runs = []
    for folder in args.folders:
        for summary_path in sorted(folder.glob("**/summary.json")):
            config = json.loads(summary_path.read_text())["config"]
            model_path = summary_path.parent / "model.zip"
            if config["env_id"] != ENV_ID or not model_path.exists():
                continue
            model = ALGOS[config["algo"]].load(model_path, device="cpu")
            groups = success_by_goal_group(model, ENV_ID, args.episodes, seed=10_000 + config["seed"])
            runs.append({"run": str(summary_path.parent), "label": config.get("label"), "seed": config["seed"], **groups})
            print(summary_path.parent.name, config.get("label"), {g: round(v["success_rate"], 2) for g, v in groups.items()})
    args.out.write_text(json.dumps({**provenance, "runs": runs}, indent=2) + "\n")
    by_label = defaultdict(list)
    for run in runs:
        by_label[str(run["label"])].append(run)
    print("| label | runs | " + " | ".join(GOAL_GROUPS) + " |\n|---|---|" + "---|" * len(GOAL_GROUPS))
    for label, group_runs in sorted(by_label.items()):
        rates = [np.mean([run[g]["success_rate"] for run in group_runs]) for g in GOAL_GROUPS]
        print(f"| {label} | {len(group_runs)} | " + " | ".join(f"{rate:.2f}" for rate in rates) + " |")


if __name__ == "__main__":
    main()
