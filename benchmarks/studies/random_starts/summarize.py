"""
Markdown tables of ``sb3_bit_flipping.py`` results: one row per setting, greedy successes out of 100 per seed at each
evaluated step count, their mean, and how many seeds reach 95.

Usage::

    python benchmarks/studies/random_starts/summarize.py benchmarks/results/random_starts/sb3_8.jsonl
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from pathlib import Path


def rows(paths: list[str]) -> list[str]:
    """:return: the table's lines, settings in the order they first appear."""
    runs: dict[tuple, dict[int, dict[str, int]]] = defaultdict(dict)
    for path in paths:
        for line in Path(path).read_text().splitlines():
            record = json.loads(line)
            config = record["config"]
            key = (config["algo"], config["env"], config["env_kwargs"], config["n_bits"], config["hyperparams"])
            runs[key][record["seed"]] = record["successes"]
    lines = [
        "| algorithm | env | bits | settings | seeds | env steps: successes per seed (mean; seeds >= 95) |",
        "|---|---|---|---|---|---|",
    ]
    for (algo, env, env_kwargs, n_bits, hyperparams), by_seed in runs.items():
        seeds = sorted(by_seed)
        steps = sorted({int(s) for successes in by_seed.values() for s in successes})
        cells = []
        for step in steps:
            values = [by_seed[seed][str(step)] for seed in seeds if str(step) in by_seed[seed]]
            reached = sum(v >= 95 for v in values)
            cells.append(f"{step // 1000}k: {', '.join(map(str, values))} ({sum(values) / len(values):.0f}; {reached})")
        env_name = env if env_kwargs == "dict()" else f"{env} {env_kwargs}"
        seed_range = f"{seeds[0]}-{seeds[-1]}" if seeds == list(range(seeds[0], seeds[-1] + 1)) else ", ".join(map(str, seeds))
        lines.append(f"| {algo} | {env_name} | {n_bits} | `{hyperparams}` | {seed_range} | {'<br>'.join(cells)} |")
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[1])
    parser.add_argument("results", nargs="+", help="JSON-lines files of sb3_bit_flipping.py")
    print("\n".join(rows(parser.parse_args().results)))


if __name__ == "__main__":
    main()
