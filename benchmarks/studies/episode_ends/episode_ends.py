"""The actor-critics' rules at episode ends against the thesis's, seed by seed (an analysis of finished runs, not a test).

The runs of part ``episode_ends`` of the reproduction (``benchmarks/cells.yml``) are labelled ``<row>-<variant>``:
``-bootstrap`` (``bootstrap_cut_short=True``), ``-pursued`` (``include_pursued_goals=True``) or both. Each is paired
with the runs of the thesis's rule (label ``<row>``, both options off) at the same rates, env, batch size and seed,
found in the other folders (definitive or search). For every variant it prints the paired seeds' mean ± population
std of both and the mean ± std of the per-seed difference, and how many seeds the variant wins.

Usage::

    python benchmarks/studies/episode_ends/episode_ends.py benchmarks/results/episode_ends/bitflipping8 \\
        benchmarks/results/definitive/bitflip8 --env sb3_hindsight/BitFlipping8-v0 \\
        --out benchmarks/results/episode_ends/bitflipping8/paired.md
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np

from sb3_hindsight.experiments.report import Run, load_runs

ROWS = ("HAC_MC", "HAC_B", "HAHC_MC", "HAHC_B")
VARIANTS = {"bootstrap": (True, False), "pursued": (False, True), "bootstrap-pursued": (True, True)}
RATE_KEYS = ("critic", "learning_rate", "critic_learning_rate", "batch_size")


def _rates(run: Run) -> tuple[Any, ...]:
    hyperparams = run.config.get("hyperparams") or {}
    return tuple(hyperparams.get(key) for key in RATE_KEYS)


def _options(run: Run) -> tuple[bool, bool]:
    hyperparams = run.config.get("hyperparams") or {}
    return bool(hyperparams.get("bootstrap_cut_short", False)), bool(hyperparams.get("include_pursued_goals", False))


def _by_seed(runs: list[Run]) -> dict[int, float]:
    return {int(run.seed): float(run.returns.mean()) for run in runs}


def paired_rows(ends: list[Run], rules: list[Run]) -> list[dict[str, Any]]:
    """
    :param ends: runs of the variants (labels ``<row>-<variant>``)
    :param rules: runs that may hold the thesis's rule (label ``<row>``, both options off)
    :return: one dict per (row, variant) with runs: ``row``, ``variant``, ``seeds`` (paired), ``rule`` and ``variant_scores``
        (average performance per paired seed), ``unpaired`` (the variant's seeds without a rule run)
    """
    out = []
    for row in ROWS:
        for variant, options in VARIANTS.items():
            runs = [r for r in ends if r.label == f"{row}-{variant}" and _options(r) == options]
            if not runs:
                continue
            rates = {_rates(r) for r in runs}
            if len(rates) != 1:
                raise ValueError(f"{row}-{variant} has runs at several rates: {sorted(map(str, rates))}")
            rule = _by_seed([r for r in rules if r.label == row and _options(r) == (False, False) and _rates(r) in rates])
            scores = _by_seed(runs)
            seeds = sorted(set(scores) & set(rule))
            out.append(
                {
                    "row": row,
                    "variant": variant,
                    "rates": dict(zip(RATE_KEYS, rates.pop(), strict=True)),
                    "seeds": seeds,
                    "rule": np.array([rule[s] for s in seeds]),
                    "variant_scores": np.array([scores[s] for s in seeds]),
                    "unpaired": sorted(set(scores) - set(rule)),
                }
            )
    return out


def _seed_list(seeds: list[int]) -> str:
    if len(seeds) > 1 and seeds == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}-{seeds[-1]}"
    return ", ".join(map(str, seeds))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("ends", help="results folder of the variants")
    parser.add_argument("rules", nargs="+", help="results folders holding the thesis's rule at the same seeds")
    parser.add_argument("--env", required=True, help="environment id")
    parser.add_argument("--out", type=Path, default=None, help="also write the table here (markdown)")
    args = parser.parse_args()

    ends = [r for r in load_runs(args.ends) if r.env_id == args.env]
    rules = [r for folder in args.rules for r in load_runs(folder) if r.env_id == args.env]
    lines = [
        f"`python benchmarks/studies/episode_ends/episode_ends.py {args.ends} {' '.join(args.rules)} --env {args.env}`",
        "",
        "Average performance, paired by seed with the thesis's rule at the same rates; difference = variant − rule.",
        "",
        "| row | variant | rates | seeds | thesis's rule | variant | difference | variant wins |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in paired_rows(ends, rules):
        rates = f"{r['rates']['learning_rate']:g} / {r['rates']['critic_learning_rate']:g}"
        if not r["seeds"]:
            lines.append(f"| {r['row']} | {r['variant']} | {rates} | none paired | | | | |")
            continue
        rule, variant = r["rule"], r["variant_scores"]
        diff = variant - rule
        seeds = _seed_list(r["seeds"]) + (f" (unpaired {_seed_list(r['unpaired'])} left out)" if r["unpaired"] else "")
        lines.append(
            f"| {r['row']} | {r['variant']} | {rates} | {seeds} | {rule.mean():.2f} ± {rule.std():.2f} "
            f"| {variant.mean():.2f} ± {variant.std():.2f} | {diff.mean():+.2f} ± {diff.std():.2f} "
            f"| {int((diff > 0).sum())} of {len(diff)} |"
        )
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out is not None:
        args.out.write_text(text)


if __name__ == "__main__":
    main()
