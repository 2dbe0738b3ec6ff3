"""
Greedy successes out of 100 on SB3's own ``BitFlippingEnv`` (random start, the fixed goal of all ones, -1/0 rewards, a
time limit of ``n_bits`` steps), after training one of our algorithms on it for a number of env steps.

Usage (the numbers in ``README.md`` beside this file)::

    python benchmarks/studies/random_starts/sb3_bit_flipping.py --algo hpg --seeds 11 12 13 --steps 20000 \\
        --hyperparams "dict(batch_size=4, policy_kwargs=dict(relative_goal=True))" --out results.jsonl

Each line of ``--out`` is one run: its settings, seed, successes and seconds, with the provenance of
``sb3_hindsight.experiments.metadata``. The 100 evaluation episodes start from the env's reset with seeds 1000-1099.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

import torch as th
from stable_baselines3.common.envs import BitFlippingEnv
from stable_baselines3.common.vec_env import DummyVecEnv
from torch import nn

from sb3_hindsight import ALGOS
from sb3_hindsight.experiments.metadata import run_metadata, to_json


def greedy_successes(model: Any, n_bits: int, n_episodes: int = 100, first_seed: int = 1000) -> int:
    """Episodes of ``BitFlippingEnv(n_bits)`` that the greedy policy ends at the goal, one env per episode seed."""
    env = BitFlippingEnv(n_bits=n_bits, max_steps=n_bits)
    successes = 0
    for episode in range(n_episodes):
        obs, _ = env.reset(seed=first_seed + episode)
        for _ in range(n_bits):
            action, _ = model.predict(obs, deterministic=True)
            obs, _, terminated, truncated, _ = env.step(int(action))
            if terminated or truncated:
                successes += int(terminated)
                break
    return successes


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[1])
    parser.add_argument("--algo", required=True, choices=sorted(ALGOS))
    parser.add_argument("--seeds", type=int, nargs="+", required=True)
    parser.add_argument("--steps", type=int, default=20_000, help="env steps of training")
    parser.add_argument("--n-bits", type=int, default=8)
    parser.add_argument("--hyperparams", default="dict()", help="constructor arguments, a dict(...) expression")
    parser.add_argument("--out", required=True, help="JSON-lines file the runs are appended to")
    args = parser.parse_args()
    th.set_num_threads(1)
    hyperparams = eval(args.hyperparams, {"dict": dict, "nn": nn, "th": th})  # noqa: S307 - rl-zoo's convention
    config = {"algo": args.algo, "n_bits": args.n_bits, "steps": args.steps, "hyperparams": args.hyperparams}
    provenance = json.loads(to_json(run_metadata(config)))  # the code as it starts, not as it ends
    for seed in args.seeds:
        env = DummyVecEnv([lambda: BitFlippingEnv(n_bits=args.n_bits, max_steps=args.n_bits)])
        start = time.perf_counter()
        model = ALGOS[args.algo]("MultiInputPolicy", env, seed=seed, **hyperparams).learn(args.steps)
        successes = greedy_successes(model, args.n_bits)
        record = {**provenance, "seed": seed, "successes": successes}
        record["seconds"] = time.perf_counter() - start
        print(f"{args.algo} {args.hyperparams} seed {seed}: {successes} / 100 ({record['seconds']:.0f} s)", flush=True)
        with Path(args.out).open("a") as out:
            out.write(json.dumps(record) + "\n")


if __name__ == "__main__":
    main()
