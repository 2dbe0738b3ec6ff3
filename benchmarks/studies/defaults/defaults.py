"""
What a user gets from each class's defaults: ``Algo("MultiInputPolicy", env_id, seed=s)``, trained for a fixed number
of batches, against the same call with the defaults the classes had before (``--defaults old``), evaluated greedily.

Usage (the numbers in ``README.md`` beside this file)::

    python benchmarks/studies/defaults/defaults.py --env sb3_hindsight/BitFlipping8-v0 --n-batches 1000 \\
        --seeds 5 6 7 8 9 --out benchmarks/results/defaults/bitflip8.json
    python benchmarks/studies/defaults/defaults.py --env sb3_hindsight/EmptyRoom-v0 --n-batches 2200 \\
        --seeds 5 6 7 8 9 --out benchmarks/results/defaults/emptyroom.json

Each run is scored by the mean return of 256 greedy episodes of its final policy (the evaluation env of the
thesis protocol, seeded from the run seed). Seeds 5-9 are disjoint from the searches' seeds (0-2) that chose the
defaults. The output JSON holds every run's score with the provenance of ``sb3_hindsight.common.metadata``.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch as th
from stable_baselines3.common.callbacks import BaseCallback

from sb3_hindsight import GCPG, HAC, HAHC, HPG
from sb3_hindsight.common.metadata import run_metadata, to_json
from sb3_hindsight.envs import make_goal_vec_env
from sb3_hindsight.evaluation import StopTrainingAfterNBatches, eval_seed, evaluate_greedy

#: (label, class, the arguments that name the estimator)
ESTIMATORS: list[tuple[str, type, dict[str, Any]]] = [
    ("HPG", HPG, {}),
    ("HPG+B", HPG, {"baseline": True}),
    ("GCPG", GCPG, {}),
    ("GCPG+B", GCPG, {"baseline": True}),
    ("HAC_MC", HAC, {"critic": "mc"}),
    ("HAC_B", HAC, {"critic": "td"}),
    ("HAHC_MC", HAHC, {"critic": "mc"}),
    ("HAHC_B", HAHC, {"critic": "expected_sarsa"}),
]
#: The classes' defaults before they became the searches' best settings.
OLD_DEFAULTS: dict[type, dict[str, Any]] = {
    HPG: {
        "learning_rate": 5e-4,
        "baseline_learning_rate": 5e-4,
        "batch_size": 2,
        "pursued_goal_weight": 0.0,
        "gamma": 1.0,
        "policy_kwargs": {
            "probability_floor": 0.0,
            "activation_fn": th.nn.Tanh,
            "weight_init": "truncated_normal",
            "relative_goal": False,
        },
    },
    GCPG: {"learning_rate": 5e-4, "baseline_learning_rate": 5e-4},
    HAC: {"learning_rate": 5e-4, "critic_learning_rate": 5e-4, "bootstrap_cut_short": False, "include_pursued_goals": False},
    HAHC: {"learning_rate": 5e-4, "critic_learning_rate": 5e-4, "bootstrap_cut_short": False, "include_pursued_goals": False},
}


def score(algo: type, kwargs: dict[str, Any], env_id: str, seed: int, n_batches: int) -> dict[str, float]:
    """Train one model for ``n_batches`` batches; the mean return and success rate of 256 greedy episodes."""
    model = algo("MultiInputPolicy", env_id, seed=seed, **kwargs)
    stop: BaseCallback = StopTrainingAfterNBatches(n_batches)
    start = time.perf_counter()
    model.learn(total_timesteps=2**62, callback=stop)
    returns, _, successes = evaluate_greedy(model, make_goal_vec_env(env_id, n_envs=256, seed=eval_seed(seed)))
    return {
        "mean_return": float(returns.mean()),
        "success_rate": float(successes.mean()),
        "seconds": time.perf_counter() - start,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[1])
    parser.add_argument("--env", required=True)
    parser.add_argument("--n-batches", type=int, required=True)
    parser.add_argument("--seeds", type=int, nargs="+", required=True)
    parser.add_argument("--out", required=True, help="JSON file of the results")
    args = parser.parse_args()
    th.set_num_threads(1)
    config = {"env_id": args.env, "n_batches": args.n_batches, "n_eval_episodes": 256, "old_defaults": repr(OLD_DEFAULTS)}
    provenance = json.loads(to_json(run_metadata(config)))  # the code as it starts, not as it ends
    runs = []
    for label, algo, estimator in ESTIMATORS:
        for defaults in ("old", "new"):
            kwargs = {**OLD_DEFAULTS[algo], **estimator} if defaults == "old" else dict(estimator)
            scores = [score(algo, kwargs, args.env, seed, args.n_batches) for seed in args.seeds]
            runs += [
                {"estimator": label, "defaults": defaults, "seed": s, **r} for s, r in zip(args.seeds, scores, strict=True)
            ]
            returns = [r["mean_return"] for r in scores]
            print(f"{label:8s} {defaults} defaults: greedy return {np.mean(returns):.2f} ± {np.std(returns):.2f}", flush=True)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps({**provenance, "runs": runs}, indent=2) + "\n")


if __name__ == "__main__":
    main()
