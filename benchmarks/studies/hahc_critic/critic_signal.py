"""Where an actor-critic's actor signal comes from, over training (an analysis run, not a test).

Trains one run per setting with ``sb3-hindsight``'s runner and TensorBoard, then reads the actor-critics' logged
``train/rewarded_term`` and ``train/unrewarded_term`` (per batch, the sums of the actor's factor ``w * A`` over the
(goal, step) pairs whose relabelled reward is non-zero, and over the others, whose factor comes from the critic
alone), ``train/advantage`` and ``train/explained_variance``, and prints their means over each tenth of training
beside the run's average performance. With a frozen critic (rate 0) the unrewarded sum stays near 0.

Usage (the comparison in benchmarks/results/search/bitflip16-floor/critic_signal.md)::

    python benchmarks/studies/hahc_critic/critic_signal.py --env sb3_hindsight/BitFlipping16-v0 --seed 0 \\
        --out benchmarks/results/search/bitflip16-floor/critic_signal.md \\
        --setting "frozen: learning_rate=1e-4 critic_learning_rate=0" \\
        --setting "weighted 1e-6: learning_rate=1e-4 critic_learning_rate=1e-6" \\
        --setting "ordinary 1e-6: learning_rate=1e-4 critic_learning_rate=1e-6 weighted_critic_targets=False" \\
        --setting "weighted 1e-5: learning_rate=1e-4 critic_learning_rate=1e-5"

Every setting also gets ``--common`` (default: HAHC's Monte-Carlo critic with the probability floor, as the
``HAHC_MC-floor`` rows of the reproduction).
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import numpy as np
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from sb3_hindsight.experiments.config import parse_hyperparams, resolve_run_config
from sb3_hindsight.experiments.training import train_into

#: ``--hyperparams`` item of the ``-floor`` rows: the thesis's networks and init with the original HPG code's
#: probability floor
FLOOR_POLICY = (
    "policy_kwargs=dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal', probability_floor=1e-12)"
)
SCALARS = ("rewarded_term", "unrewarded_term", "advantage", "explained_variance")


def run_setting(algo: str, env_id: str, seed: int, items: list[str]) -> tuple[float, dict[str, np.ndarray]]:
    """Train one run; return its average performance and the logged scalars, one value per batch."""
    config = resolve_run_config(algo, env_id, seed=seed, hyperparams=parse_hyperparams(items))
    with tempfile.TemporaryDirectory() as folder:
        summary = train_into(config, folder, tensorboard_log=folder)
        (events,) = {path.parent for path in Path(folder).rglob("events.out.tfevents.*")}
        accumulator = EventAccumulator(str(events), size_guidance={"scalars": 0})
        accumulator.Reload()
        scalars = {name: np.array([event.value for event in accumulator.Scalars(f"train/{name}")]) for name in SCALARS}
    return float(summary["average_performance"]), scalars


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--algo", default="hahc")
    parser.add_argument("--env", required=True)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--common", nargs="*", default=["critic=mc", FLOOR_POLICY], help="hyperparameters of every setting")
    parser.add_argument("--setting", action="append", required=True, help='"name: key=value key=value ..."')
    parser.add_argument("--parts", type=int, default=10, help="training is split into this many equal parts")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()

    lines = [
        f"{args.algo} on {args.env}, seed {args.seed}; common hyperparameters: `{' '.join(args.common)}`.",
        f"Means over each of {args.parts} equal parts of training (one value per batch).",
        "",
    ]
    for setting in args.setting:
        name, _, items = setting.partition(":")
        performance, scalars = run_setting(args.algo, args.env, args.seed, [*args.common, *items.split()])
        lines += [f"**{name.strip()}** (`{items.strip()}`): average performance {performance:.2f}", ""]
        lines += ["| scalar | " + " | ".join(str(k + 1) for k in range(args.parts)) + " |"]
        lines += ["|---|" + "---|" * args.parts]
        for key, values in scalars.items():
            means = [np.nanmean(part) for part in np.array_split(values, args.parts)]
            lines.append(f"| {key} | " + " | ".join(f"{m:.3g}" for m in means) + " |")
        lines.append("")
        print("\n".join(lines[-(len(scalars) + 5) :]), flush=True)
    if args.out:
        args.out.write_text("\n".join(lines))


if __name__ == "__main__":
    main()
