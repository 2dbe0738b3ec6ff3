"""HPG+B with its baseline frozen at a constant (an experiment, not a package option).

With ``baseline_learning_rate=0`` the baseline keeps its initial output, which is within +-0.015 of zero; on four rooms
at batch size 2 that frozen baseline still leaves 5 of 11 seeds stuck on a policy that takes one action everywhere,
where HPG takes off on all 11 (benchmarks/results/search/fourrooms-takeoff). The baseline's only effect on the
actor is the term ``-w[i,g,t] * b(s_t, g, t)`` added to each action's return. Before the first rewards it is the
whole signal: a negative ``b`` raises the log-probability of every action taken, a positive ``b`` lowers it. This
script replaces the initial baseline by a constant ``b`` (the output layer's weights set to 0, its bias to ``b``),
keeps it frozen, and trains with the runner's protocol, one results folder per constant (``b<value>``, label
``HPG+B-floor-b<value>``), so that ``sb3-hindsight report`` shows them beside the other rows.

The answer: at b = 0, where the update is exactly HPG's, the runs lock onto one action as often as with the frozen
baseline. What decides is the state of torch's generator when training starts (``benchmarks/generator_state.py``).

Usage (the runs in benchmarks/results/search/fourrooms-takeoff/constant-baseline)::

    python benchmarks/constant_baseline.py -f benchmarks/results/search/fourrooms-takeoff/constant-baseline \\
        --values -0.015 0.015 --seeds 3 4 5 6 7 8 9 10 11 12 13
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import torch as th

from sb3_hindsight.experiments import runner
from sb3_hindsight.experiments.config import parse_hyperparams, resolve_run_config

from floor_policy import FLOOR_POLICY  # benchmarks/ is on sys.path when a script runs from it


def constant_baseline_builder(value: float, build_model: Any = runner.build_model) -> Any:
    """``runner.build_model`` whose models start with the baseline ``b(s, g, t) = value`` everywhere."""

    def build(*args: Any, **kwargs: Any) -> Any:
        model = build_model(*args, **kwargs)
        output_layer = model.policy.critic.head[-1]
        with th.no_grad():
            output_layer.weight.zero_()
            output_layer.bias.fill_(value)
        return model

    return build


def train_variants(
    folder: Path,
    env_id: str,
    seeds: list[int],
    hyperparams: dict,
    variants: list[tuple[str, str, Any]],
    dry_run: str | None = None,
) -> None:
    """
    Train HPG with ``hyperparams`` on every seed for each ``(subfolder, label, build_model)`` variant, printing results.

    :param folder: results folder; each variant writes into ``folder / subfolder``
    :param env_id: environment id
    :param seeds: run seeds
    :param hyperparams: the runs' hyperparameters
    :param variants: ``(subfolder, label, replacement for runner.build_model)``
    :param dry_run: train nothing and list the runs that have not finished, under this script name
    """
    if dry_run:
        configs = [
            (subfolder, resolve_run_config("hpg", env_id, seed=seed, hyperparams=hyperparams, label=label))
            for subfolder, label, _ in variants
            for seed in seeds
        ]
        runner.print_dry_run([runner.run_dir_for(config, folder / subfolder) for subfolder, config in configs], dry_run)
        return
    for subfolder, label, build_model in variants:
        runner.build_model = build_model
        for seed in seeds:
            config = resolve_run_config("hpg", env_id, seed=seed, hyperparams=hyperparams, label=label)
            run_dir, summary, trained = runner.run_single(config, folder / subfolder)
            note = "" if trained else " (finished before)"
            print(f"{label} seed {seed}: {summary['average_performance']:.3f}{note} -> {run_dir}", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("-f", "--folder", required=True, type=Path, help="results folder (one subfolder per value)")
    parser.add_argument("--env", default="sb3_hindsight/FourRooms-v0")
    parser.add_argument("--values", type=float, nargs="+", default=[-0.015, 0.015])
    parser.add_argument("--seeds", type=int, nargs="+", default=list(range(3, 14)))
    parser.add_argument("--learning-rate", type=float, default=1e-3)
    parser.add_argument("--dry-run", action="store_true", help="list the runs that are not finished and train nothing")
    args = parser.parse_args()

    hyperparams = parse_hyperparams(["baseline=True", FLOOR_POLICY, f"learning_rate={args.learning_rate}"])
    hyperparams["baseline_learning_rate"] = 0.0  # frozen: Adam at rate 0 leaves the constant unchanged
    variants = [(f"b{value:+g}", f"HPG+B-floor-b{value:+g}", constant_baseline_builder(value)) for value in args.values]
    train_variants(args.folder, args.env, args.seeds, hyperparams, variants, "constant_baseline.py" if args.dry_run else None)


if __name__ == "__main__":
    main()
