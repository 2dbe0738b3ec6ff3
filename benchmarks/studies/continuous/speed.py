"""
Seconds per env step of HPG on FetchReach against SB3's PPO with the same policy network, measured in one run.

Both train ``--steps`` env steps on ``FetchReach-v4``, ``--repeats`` times, alternating, one thread each. HPG is built
from its ``zoo_configs/hpg.yml`` entry (a [256, 256] ReLU policy, no critic); PPO gets the same policy network
(``net_arch=dict(pi=[256, 256], vf=[256, 256])``, ReLU) and its other defaults (so it also trains a value network of
that size, which HPG does not have). The ratio is the medians'. Usage::

    python benchmarks/studies/continuous/speed.py --steps 20000 --repeats 3 --out speed.json
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

import torch as th
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import DummyVecEnv
from torch import nn

from sb3_hindsight.common.metadata import run_metadata, to_json
from sb3_hindsight.envs import make_goal_vec_env
from sb3_hindsight.envs.registration import register_third_party
from sb3_hindsight.experiments.config import resolve_run_config
from sb3_hindsight.experiments.training import build_model

ENV_ID = "FetchReach-v4"
PPO_POLICY = {"net_arch": {"pi": [256, 256], "vf": [256, 256]}, "activation_fn": nn.ReLU}


def seconds_hpg(steps: int, seed: int) -> float:
    config = resolve_run_config("hpg", ENV_ID, seed=seed)
    model = build_model(config, make_goal_vec_env(ENV_ID, seed=seed))
    start = time.perf_counter()
    model.learn(steps)
    return time.perf_counter() - start


def seconds_ppo(steps: int, seed: int) -> float:
    import gymnasium as gym

    register_third_party(ENV_ID)
    env = DummyVecEnv([lambda: gym.make(ENV_ID)])
    model = PPO("MultiInputPolicy", env, seed=seed, device="cpu", policy_kwargs=PPO_POLICY)
    start = time.perf_counter()
    model.learn(steps)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[1])
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--out", required=True, help="JSON file of the result")
    args = parser.parse_args()
    th.set_num_threads(1)
    config = {"env": ENV_ID, "steps": args.steps, "repeats": args.repeats, "ppo_policy_kwargs": repr(PPO_POLICY)}
    provenance = json.loads(to_json(run_metadata(config)))
    times: dict[str, list[float]] = {"hpg": [], "ppo": []}
    for repeat in range(args.repeats):
        times["hpg"].append(seconds_hpg(args.steps, repeat))
        times["ppo"].append(seconds_ppo(args.steps, repeat))
        print(f"repeat {repeat}: HPG {times['hpg'][-1]:.1f} s, PPO {times['ppo'][-1]:.1f} s", flush=True)
    per_step = {name: statistics.median(values) / args.steps for name, values in times.items()}
    result = {
        **provenance,
        "seconds": times,
        "seconds_per_step": per_step,
        "hpg_over_ppo": per_step["hpg"] / per_step["ppo"],
    }
    print(
        f"seconds per env step: HPG {per_step['hpg']:.2e}, PPO {per_step['ppo']:.2e}; HPG / PPO {result['hpg_over_ppo']:.2f}"
    )
    Path(args.out).write_text(json.dumps(result, indent=1) + "\n")


if __name__ == "__main__":
    main()
