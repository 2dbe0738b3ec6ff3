"""How much a setting's greedy return swings after it has learned (an analysis of finished runs, not a test).

For every setting of the given results folders (env and batch size filtered), prints its average performance and,
per run, averaged over the setting's runs:

- ``learned_at``: the first evaluation whose mean greedy return reaches ``--learned`` (the run's learning point);
- ``swing``: the fraction of evaluations from that point on whose return is below ``--drop`` times the best return
  the run has reached so far (a stable learner stays near its best; an unstable one keeps falling back).

A run that never reaches ``--learned`` counts from its first evaluation. Writes the table to ``--out`` too.

Usage::

    python benchmarks/studies/curve_swings/curve_swings.py benchmarks/results/definitive/fourrooms \\
        benchmarks/results/search/fourrooms-bs16 --env sb3_hindsight/FourRooms-v0 --batch-size 16 --learned 8 \\
        --out benchmarks/results/curve_swings/fourrooms_bs16.md
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from sb3_hindsight.experiments.report import group_settings, load_runs


def learned_at_and_swing(curve: np.ndarray, learned: float, drop: float) -> tuple[int, float]:
    """
    :param curve: mean greedy return at each evaluation point
    :param learned: return that marks the learning point
    :param drop: a point counts as fallen back below ``drop`` times the best return so far
    :return: the learning point's index and the fraction of points from it on that have fallen back
    """
    reached = np.flatnonzero(curve >= learned)
    start = int(reached[0]) if reached.size else 0
    best_so_far = np.maximum.accumulate(curve)
    return start, float((curve[start:] < drop * best_so_far[start:]).mean())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("folders", nargs="+", help="results folders (as sb3-hindsight report reads them)")
    parser.add_argument("--env", required=True, help="environment id")
    parser.add_argument("--batch-size", type=int, required=True)
    parser.add_argument("--learned", type=float, required=True, help="return that marks the learning point")
    parser.add_argument("--drop", type=float, default=0.7, help="fallen back: below this fraction of the best so far")
    parser.add_argument("--out", type=Path, default=None, help="also write the table here (markdown)")
    args = parser.parse_args()

    lines = [
        f"`python benchmarks/studies/curve_swings/curve_swings.py {' '.join(args.folders)} --env {args.env} "
        f"--batch-size {args.batch_size} --learned {args.learned} --drop {args.drop}`",
        "",
        "| folder | algorithm | learning rates | runs | average performance | learned at (evaluation) | swing |",
        "|---|---|---|---|---|---|---|",
    ]
    for folder in args.folders:
        runs = [r for r in load_runs(folder) if r.env_id == args.env and r.batch_size == args.batch_size]
        for setting in group_settings(runs):
            stats = np.array([learned_at_and_swing(r.curve, args.learned, args.drop) for r in setting.runs])
            hyperparams = setting.config.get("hyperparams", {})
            # a baseline's rate only where the setting has a baseline (the zoo configs set it either way)
            rates = ", ".join(
                f"{k}={v}"
                for k, v in sorted(hyperparams.items())
                if k.endswith("learning_rate") and (k != "baseline_learning_rate" or hyperparams.get("baseline"))
            )
            lines.append(
                f"| {folder} | {setting.label} | {rates} | {len(setting.runs)} | {setting.mean:.2f} ± {setting.std:.2f} | "
                f"{stats[:, 0].mean():.1f} | {stats[:, 1].mean():.2f} |"
            )
    table = "\n".join(lines) + "\n"
    print(table, end="")
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(table)


if __name__ == "__main__":
    main()
