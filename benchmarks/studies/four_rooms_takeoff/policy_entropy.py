"""How deterministic each trained policy of a results folder is (an analysis of finished runs, not a test).

Loads the ``model.zip`` of every run under the given folders (the sweep writes it; the committed result folders
leave it out, and a sweep skips finished runs, so run the sweep commands into a new folder first), evaluates the
policy on a fixed set of probe states (random-walk episodes of the env, each with its own desired goal) and prints,
per run, its average performance, the mean entropy of the action distribution, the mean probability of the most
likely action and the share of probe states on which each action is the greedy one. A policy that has collapsed
onto one action everywhere shows an entropy of 0 and one share of 1. Writes the table to ``--out`` too.

Usage::

    python benchmarks/studies/four_rooms_takeoff/policy_entropy.py benchmarks/results/search/fourrooms-takeoff \\
        --env sb3_hindsight/FourRooms-v0 --out benchmarks/results/search/fourrooms-takeoff/policy_entropy.md
"""

from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th

from sb3_hindsight import ALGOS  # importing the package registers the envs
from sb3_hindsight.experiments.report import load_runs


def probe_states(env_id: str, n_episodes: int, seed: int) -> dict[str, th.Tensor]:
    """Observations of ``n_episodes`` uniformly random episodes, stacked per key."""
    env = gym.make(env_id)
    rng = np.random.default_rng(seed)
    states = []
    for episode in range(n_episodes):
        obs, _ = env.reset(seed=seed + episode)
        done = False
        while not done:
            states.append(obs)
            obs, _, terminated, truncated, _ = env.step(int(rng.integers(env.action_space.n)))
            done = terminated or truncated
    env.close()
    return {key: th.as_tensor(np.stack([s[key] for s in states])).float() for key in states[0]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("folders", nargs="+", type=Path)
    parser.add_argument("--env", required=True, help="env id of the runs to read")
    parser.add_argument("--episodes", type=int, default=20, help="random-walk episodes that give the probe states")
    parser.add_argument("--seed", type=int, default=1000)
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()

    states = probe_states(args.env, args.episodes, args.seed)
    lines = [
        f"Policies of {', '.join(str(f) for f in args.folders)} on {len(next(iter(states.values())))} probe states "
        f"({args.episodes} random-walk episodes of {args.env}, seed {args.seed}).",
        "",
        "| label | seed | average performance | entropy | max probability | greedy-action shares |",
        "|---|---|---|---|---|---|",
    ]
    rows = []
    for run in (run for folder in args.folders for run in load_runs(folder) if run.env_id == args.env):
        model_path = run.path / "model.zip"
        if not model_path.exists():
            continue
        model = ALGOS[run.config["algo"]].load(model_path, device="cpu")
        with th.no_grad():
            probs = th.softmax(model.policy.logits(states), dim=-1)
        entropy = -(probs * th.log(probs.clamp_min(1e-30))).sum(-1).mean()
        shares = np.bincount(probs.argmax(-1).numpy(), minlength=probs.shape[-1]) / probs.shape[0]
        rows.append((run.label, run.seed, run.average_performance, entropy, probs, shares))
    for label, seed, performance, entropy, probs, shares in sorted(rows, key=lambda r: (r[0], r[1])):
        lines.append(
            f"| {label} | {seed} | {performance:.2f} | {float(entropy):.3f} | {float(probs.max(-1).values.mean()):.3f} | "
            f"{', '.join(f'{s:.2f}' for s in shares)} |"
        )
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        args.out.write_text(text)


if __name__ == "__main__":
    main()
