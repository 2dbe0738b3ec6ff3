"""HPG-floor on four rooms with torch's generator in another state when training starts (an experiment).

HPG+B-floor's baseline network is initialised from torch's generator after the actor, so a run with a baseline
starts from the same policy as HPG's run of the same seed but samples its actions from a later part of the
generator's stream. With the baseline frozen at b = 0 the update is exactly HPG's
(``tests/test_hpg.py::test_frozen_zero_baseline_trains_like_no_baseline``), yet on seeds 3-13 those runs locked onto
one action far more often than HPG's (benchmarks/results/search/fourrooms-takeoff). This script trains HPG-floor,
without any baseline code, from the same initial policy with the generator set, after the model is built, to

- ``critic-state``: the state that building the HPG+B-floor model of the same seed leaves, or
- ``reseeded``: ``torch.manual_seed(10000 + seed)``, a fresh stream,

one results folder per mode (label ``HPG-floor-<mode>``), so that ``sb3-hindsight report`` shows them.

Usage (the runs in benchmarks/results/search/fourrooms-takeoff/generator-state)::

    python benchmarks/studies/four_rooms_takeoff/generator_state.py \\
        -f benchmarks/results/search/fourrooms-takeoff/generator-state --modes critic-state --seeds 14 15 16 18
    python benchmarks/studies/four_rooms_takeoff/generator_state.py \\
        -f benchmarks/results/search/fourrooms-takeoff/generator-state --modes reseeded --seeds $(seq 14 37)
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
#: probability floor (the runs' setting, as in ``constant_baseline.py``)
FLOOR_POLICY = (
    "policy_kwargs=dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal', probability_floor=1e-12)"
)


def generator_state_builder(mode: str, learning_rate: float) -> Callable[..., Any]:
    """:return: ``build_model``, with torch's generator left in the state that ``mode`` names"""
    with_baseline = parse_hyperparams(["baseline=True", FLOOR_POLICY, f"learning_rate={learning_rate}"])
    with_baseline["baseline_learning_rate"] = 0.0

    def build(config: RunConfig, env: Any, **kwargs: Any) -> Any:
        if mode == "critic-state":
            build_model(resolve_run_config("hpg", config.env_id, seed=config.seed, hyperparams=with_baseline), env)
            state = th.get_rng_state()
        model = build_model(config, env, **kwargs)
        if mode == "critic-state":
            th.set_rng_state(state)
        else:
            th.manual_seed(10_000 + config.seed)
        return model

    return build


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("-f", "--folder", required=True, type=Path, help="results folder (one subfolder per mode)")
    parser.add_argument("--env", default="sb3_hindsight/FourRooms-v0")
    parser.add_argument("--modes", nargs="+", choices=["critic-state", "reseeded"], default=["critic-state", "reseeded"])
    parser.add_argument("--seeds", type=int, nargs="+", default=list(range(14, 26)))
    parser.add_argument("--learning-rate", type=float, default=1e-3)
    parser.add_argument("--dry-run", action="store_true", help="list the runs that are not finished and train nothing")
    args = parser.parse_args()

    hyperparams = parse_hyperparams([FLOOR_POLICY, f"learning_rate={args.learning_rate}"])
    runs = [
        (mode, resolve_run_config("hpg", args.env, seed=seed, hyperparams=hyperparams, label=f"HPG-floor-{mode}"))
        for mode in args.modes
        for seed in args.seeds
    ]
    if args.dry_run:
        print_dry_run([run_dir_for(config, args.folder / mode) for mode, config in runs], "generator_state.py")
        return
    for mode, config in runs:
        run_dir, summary, trained = run_single(
            config, args.folder / mode, checkpoint_interval_s=None, build=generator_state_builder(mode, args.learning_rate)
        )
        note = "" if trained else " (finished before)"
        print(f"{config.label} seed {config.seed}: {summary['average_performance']:.3f}{note} -> {run_dir}", flush=True)


if __name__ == "__main__":
    main()
