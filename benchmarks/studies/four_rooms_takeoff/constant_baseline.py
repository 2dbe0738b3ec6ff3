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
baseline. What decides is the state of torch's generator when training starts (``generator_state.py`` beside this
file).

Usage (the runs in benchmarks/results/search/fourrooms-takeoff/constant-baseline)::

    python benchmarks/studies/four_rooms_takeoff/constant_baseline.py \\
        -f benchmarks/results/search/fourrooms-takeoff/constant-baseline --values 0 --seeds $(seq 3 37)
    python benchmarks/studies/four_rooms_takeoff/constant_baseline.py \\
        -f benchmarks/results/search/fourrooms-takeoff/constant-baseline --values -0.015 0.015 --seeds 3 4
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path
from typing import Any

import torch as th

from sb3_hindsight.experiments.config import RunConfig, parse_hyperparams, resolve_run_config
from sb3_hindsight.experiments.scheduling import print_dry_run
from sb3_hindsight.experiments.storage import run_dir_for
from sb3_hindsight.experiments.training import build_model, run_single

#: ``--hyperparams`` item of the ``-floor`` rows: the thesis's networks and init with the original HPG code's
#: probability floor (the runs' setting; ``generator_state.py`` states it too)
FLOOR_POLICY = (
    "policy_kwargs=dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal', probability_floor=1e-12)"
)


def constant_baseline_builder(value: float) -> Callable[..., Any]:
    """:return: ``build_model``, with the baseline ``b(s, g, t) = value`` everywhere in the models it builds"""

    def build(config: RunConfig, env: Any, **kwargs: Any) -> Any:
        model = build_model(config, env, **kwargs)
        output_layer = model.policy.critic.head[-1]
        with th.no_grad():
            output_layer.weight.zero_()
            output_layer.bias.fill_(value)
        return model

    return build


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
    runs = [
        (value, resolve_run_config("hpg", args.env, seed=seed, hyperparams=hyperparams, label=f"HPG+B-floor-b{value:+g}"))
        for value in args.values
        for seed in args.seeds
    ]
    if args.dry_run:
        run_dirs = [run_dir_for(config, args.folder / f"b{value:+g}") for value, config in runs]
        print_dry_run(run_dirs, "constant_baseline.py")
        return
    for value, config in runs:
        run_dir, summary, trained = run_single(
            config, args.folder / f"b{value:+g}", checkpoint_interval_s=None, build=constant_baseline_builder(value)
        )
        note = "" if trained else " (finished before)"
        print(f"{config.label} seed {config.seed}: {summary['average_performance']:.3f}{note} -> {run_dir}", flush=True)


if __name__ == "__main__":
    main()
