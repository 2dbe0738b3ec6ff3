"""
Seconds per env step of HPPO against SB3's PPO with the same network, epochs and minibatches, in one process.

PPO sees each env step once per epoch; HPPO sees it once per goal column (``n_batch_goals`` hindsight goals and the
pursued goal), so its update does that many times PPO's network work. The table gives both with the update's share of
the wall time (collection and evaluation-free training only), and the ratio to PPO measured in the same run.

Usage (the numbers in ``README.md`` beside this file)::

    python benchmarks/studies/hppo/speed.py --out benchmarks/results/hppo/speed.json
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

import torch as th
from stable_baselines3 import PPO
from stable_baselines3.common.envs import BitFlippingEnv
from torch import nn

from sb3_hindsight import HPPO
from sb3_hindsight.common.metadata import run_metadata, to_json

N_BITS = 8
EPISODES_PER_BATCH = 20
N_EPOCHS = 4
N_MINIBATCHES = 4
NET = [256, 256]


def timed(model: Any, steps: int) -> dict[str, float]:
    """Train ``model`` for ``steps`` env steps; wall seconds in all and in ``train`` (the update)."""
    update = {"seconds": 0.0}
    train = model.train

    def timed_train() -> None:
        start = time.perf_counter()
        train()
        update["seconds"] += time.perf_counter() - start

    model.train = timed_train
    start = time.perf_counter()
    model.learn(steps)
    total = time.perf_counter() - start
    return {"seconds_per_step": total / model.num_timesteps, "update_share": update["seconds"] / total}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    th.set_num_threads(1)
    env = lambda: BitFlippingEnv(n_bits=N_BITS, continuous=False, max_steps=N_BITS)  # noqa: E731
    n_steps = EPISODES_PER_BATCH * N_BITS
    common = {"learning_rate": 3e-4, "n_epochs": N_EPOCHS, "gamma": 0.9, "gae_lambda": 0.95, "seed": 0, "device": "cpu"}
    models = {
        "SB3 PPO": PPO(
            "MultiInputPolicy",
            env(),
            n_steps=n_steps,
            batch_size=n_steps // N_MINIBATCHES,
            policy_kwargs={"net_arch": NET, "activation_fn": nn.ReLU},
            **common,
        ),
    }
    for n_goals in (4, 16):
        models[f"HPPO, {n_goals} goals per batch"] = HPPO(
            "MultiInputPolicy",
            env(),
            batch_size=EPISODES_PER_BATCH,
            n_minibatches=N_MINIBATCHES,
            n_batch_goals=n_goals,
            policy_kwargs={"net_arch": NET},
            **common,
        )
    rows = {name: timed(model, args.steps) for name, model in models.items()}
    reference = rows["SB3 PPO"]["seconds_per_step"]
    print("| algorithm | ms per env step | ratio to PPO | update's share |\n|---|---|---|---|")
    for name, row in rows.items():
        row["ratio_to_ppo"] = row["seconds_per_step"] / reference
        print(f"| {name} | {1000 * row['seconds_per_step']:.3f} | {row['ratio_to_ppo']:.2f} | {row['update_share']:.0%} |")
    settings = {"n_bits": N_BITS, "episodes_per_batch": EPISODES_PER_BATCH, "n_epochs": N_EPOCHS, "steps": args.steps}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    provenance = json.loads(to_json(run_metadata({"settings": settings, "net_arch": NET})))
    args.out.write_text(json.dumps({**provenance, "rows": rows}, indent=2) + "\n")


if __name__ == "__main__":
    main()
