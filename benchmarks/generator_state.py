"""HPG-floor on four rooms with torch's generator in another state when training starts (an experiment).

HPG+B-floor's baseline network is initialised from torch's generator after the actor, so a run with a baseline
starts from the same policy as HPG's run of the same seed but samples its actions from a later part of the
generator's stream. With the baseline frozen at b = 0 the update is exactly HPG's
(``tests/test_hpg.py::test_frozen_zero_baseline_trains_like_no_baseline``), yet on seeds 3-13 those runs locked onto
one action far more often than HPG's (benchmarks/results/search/fourrooms-takeoff). This script trains HPG-floor, without any
baseline code, from the same initial policy with the generator set, after the model is built, to

- ``critic-state``: the state that building the HPG+B-floor model of the same seed leaves, or
- ``reseeded``: ``torch.manual_seed(10000 + seed)``, a fresh stream,

one results folder per mode (label ``HPG-floor-<mode>``), so that ``sb3-hindsight report`` shows them.

Usage (the runs in benchmarks/results/search/fourrooms-takeoff/generator-state)::

    python benchmarks/generator_state.py -f benchmarks/results/search/fourrooms-takeoff/generator-state \\
        --modes critic-state --seeds 14 15 16 18
    python benchmarks/generator_state.py -f benchmarks/results/search/fourrooms-takeoff/generator-state \\
        --modes reseeded --seeds $(seq 14 37)
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import torch as th

from sb3_hindsight.experiments import runner
from sb3_hindsight.experiments.config import parse_hyperparams, resolve_run_config

from constant_baseline import train_variants  # benchmarks/ is on sys.path when a script runs from it
from floor_policy import FLOOR_POLICY


def generator_state_builder(mode: str, learning_rate: float, build_model: Any = runner.build_model) -> Any:
    """``runner.build_model`` whose models start training from the generator state that ``mode`` names."""
    with_baseline = parse_hyperparams(["baseline=True", FLOOR_POLICY, f"learning_rate={learning_rate}"])
    with_baseline["baseline_learning_rate"] = 0.0

    def build(config: Any, env: Any, *args: Any, **kwargs: Any) -> Any:
        if mode == "critic-state":
            build_model(resolve_run_config("hpg", config.env_id, seed=config.seed, hyperparams=with_baseline), env)
            state = th.get_rng_state()
        model = build_model(config, env, *args, **kwargs)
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
    variants = [(mode, f"HPG-floor-{mode}", generator_state_builder(mode, args.learning_rate)) for mode in args.modes]
    train_variants(args.folder, args.env, args.seeds, hyperparams, variants, "generator_state.py" if args.dry_run else None)


if __name__ == "__main__":
    main()
