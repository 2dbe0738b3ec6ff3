"""
Greedy successes out of 100 on random-start bit flipping, at given numbers of env steps of training: SB3's own
``BitFlippingEnv`` (random start, the fixed goal of all ones, -1/0 rewards, a time limit of ``n_bits`` steps) or any
registered bit flipping id with its options (``sb3_hindsight/BitFlipping-v0`` with ``start="uniform"``).

Usage (the numbers in ``README.md`` beside this file)::

    python benchmarks/studies/random_starts/sb3_bit_flipping.py --algo hpg --seeds 11 12 13 --eval-at 20000 \\
        --hyperparams "dict(batch_size=4, policy_kwargs=dict(relative_goal=True))" --out results.jsonl
    python benchmarks/studies/random_starts/sb3_bit_flipping.py --algo dqn_her --seeds 0 --eval-at 20000 --out r.jsonl
    python benchmarks/studies/random_starts/sb3_bit_flipping.py --algo hpg --seeds 0 --eval-at 20000 \\
        --env sb3_hindsight/BitFlipping-v0 --env-kwargs "dict(start='uniform')" --out r.jsonl

``dqn_her`` is SB3's ``DQN`` with ``HerReplayBuffer`` and the settings of ``benchmarks/dqn_her.py`` (``future``, 4
sampled goals, [256, 256], a buffer that holds every step), its epsilon decaying over the first 20% of the steps
(SB3's own schedule), trained on the -1/0 reward (our envs through the same wrapper, :class:`MinusOneRewardWrapper`).

Each line of ``--out`` is one run: its settings, seed, successes at each ``--eval-at`` step count and seconds, with
the provenance of ``sb3_hindsight.common.metadata``. The 100 evaluation episodes start from the env's reset with
seeds 1000-1099; an on-policy algorithm is evaluated at the end of the first batch that reaches each step count.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3 import DQN, HerReplayBuffer
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.envs import BitFlippingEnv
from stable_baselines3.common.vec_env import DummyVecEnv
from torch import nn

from sb3_hindsight import ALGOS
from sb3_hindsight.common.metadata import run_metadata, to_json
from sb3_hindsight.envs.core import goal_success

#: ``--env`` value for SB3's own ``BitFlippingEnv``.
SB3_ENV = "sb3"


class MinusOneRewardWrapper(gym.Wrapper):
    """
    HER's -1/0 reward on one of our goal envs (0 for the action that reaches the goal), as the wrapper of
    ``benchmarks/dqn_her.py`` (``tests/test_random_starts.py`` checks that they agree).
    """

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        obs, _, terminated, truncated, info = self.env.step(action)
        return obs, 0.0 if info["is_success"] else -1.0, terminated, truncated, info

    def compute_reward(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: Any) -> np.ndarray:
        return np.where(goal_success(achieved_goal, desired_goal), 0.0, -1.0).astype(np.float32)


def dqn_kwargs_for(n_batches: int, max_episode_steps: int) -> dict[str, Any]:
    """
    :return: DQN's arguments of ``benchmarks/dqn_her.py`` for a budget of ``n_batches`` batches of 2 episodes (its
        buffer holds every step; ``tests/test_random_starts.py`` checks that they agree)
    """
    return {
        "learning_rate": 1e-3,
        "buffer_size": int(2 * n_batches * max_episode_steps),
        "learning_starts": 300,
        "batch_size": 256,
        "gamma": 0.98,
        "train_freq": 1,
        "gradient_steps": 1,
        "target_update_interval": 500,
        "exploration_fraction": 0.2,
        "exploration_initial_eps": 1.0,
        "exploration_final_eps": 0.02,
        "policy_kwargs": {"net_arch": [256, 256]},
        "replay_buffer_kwargs": {"n_sampled_goal": 4, "goal_selection_strategy": "future"},
    }


def make_env(env_id: str, n_bits: int, env_kwargs: dict[str, Any], minus_one_reward: bool = False) -> gym.Env:
    """
    :param env_id: ``"sb3"`` or a registered id of bit flipping.
    :param n_bits: number of bits (and time limit).
    :param env_kwargs: further options of the env (of SB3's: ``discrete_obs_space=True``, for example).
    :param minus_one_reward: wrap a registered id in the -1/0 reward (SB3's env has it already).
    :return: the env.
    """
    if env_id == SB3_ENV:
        return BitFlippingEnv(n_bits=n_bits, max_steps=n_bits, **env_kwargs)
    env = gym.make(env_id, n_bits=n_bits, **env_kwargs)
    return MinusOneRewardWrapper(env) if minus_one_reward else env


def greedy_successes(model: BaseAlgorithm, env: gym.Env, n_episodes: int = 100, first_seed: int = 1000) -> int:
    """Episodes that the greedy policy ends at the goal, one reset seed per episode."""
    successes = 0
    for episode in range(n_episodes):
        obs, _ = env.reset(seed=first_seed + episode)
        while True:
            action, _ = model.predict(obs, deterministic=True)
            obs, _, terminated, truncated, info = env.step(int(action))
            if terminated or truncated:
                successes += int(info.get("is_success", terminated))
                break
    return successes


class SuccessesAt(BaseCallback):
    """
    Greedy successes once training has taken each of ``steps`` env steps, checked at the start of every rollout,
    which follows the previous update (SB3's DQN starts one rollout per ``train_freq`` steps), and by
    :meth:`evaluate_due` after ``learn``.

    :param env: evaluation env.
    :param steps: env step counts.
    """

    def __init__(self, env: gym.Env, steps: list[int]) -> None:
        super().__init__()
        self.env, self.steps = env, sorted(steps)
        self.successes: dict[int, int] = {}

    def evaluate_due(self) -> None:
        """Evaluate once for every step count reached and not yet evaluated."""
        due = [s for s in self.steps if s not in self.successes and self.num_timesteps >= s]
        if due:
            count = greedy_successes(self.model, self.env)
            self.successes.update({s: count for s in due})

    def _on_rollout_start(self) -> None:
        self.evaluate_due()

    def _on_step(self) -> bool:
        return True


def train(
    algo: str,
    env_id: str,
    n_bits: int,
    env_kwargs: dict,
    hyperparams: dict,
    seed: int,
    steps: list[int],
    policy: str = "MultiInputPolicy",
) -> dict:
    """:return: ``{steps: greedy successes}`` of one run."""
    budget = max(steps)
    if algo == "dqn_her":
        env = DummyVecEnv([lambda: make_env(env_id, n_bits, env_kwargs, minus_one_reward=True)])
        kwargs = {**dqn_kwargs_for(math.ceil(budget / (2 * n_bits)), n_bits), **hyperparams}
        model: BaseAlgorithm = DQN("MultiInputPolicy", env, replay_buffer_class=HerReplayBuffer, seed=seed, **kwargs)
    else:
        env = DummyVecEnv([lambda: make_env(env_id, n_bits, env_kwargs)])
        model = ALGOS[algo](policy, env, seed=seed, **hyperparams)
    callback = SuccessesAt(make_env(env_id, n_bits, env_kwargs), steps)
    model.learn(budget, callback=callback)
    callback.evaluate_due()
    return {str(s): callback.successes[s] for s in steps}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[1])
    parser.add_argument("--algo", required=True, choices=sorted([*ALGOS, "dqn_her"]))
    parser.add_argument("--seeds", type=int, nargs="+", required=True)
    parser.add_argument("--eval-at", type=int, nargs="+", default=[20_000], help="env step counts to evaluate at")
    parser.add_argument("--n-bits", type=int, default=8)
    parser.add_argument("--env", default=SB3_ENV, help=f"{SB3_ENV!r} (SB3's BitFlippingEnv) or a registered id")
    parser.add_argument("--env-kwargs", default="dict()", help="options of the env, a dict(...) expression")
    parser.add_argument("--hyperparams", default="dict()", help="constructor arguments, a dict(...) expression")
    parser.add_argument("--policy", default="MultiInputPolicy", help="our algorithms' policy (CnnPolicy for images)")
    parser.add_argument("--out", required=True, help="JSON-lines file the runs are appended to")
    args = parser.parse_args()
    th.set_num_threads(1)
    names = {"dict": dict, "nn": nn, "th": th}
    hyperparams = eval(args.hyperparams, names)  # noqa: S307 - rl-zoo's convention
    env_kwargs = eval(args.env_kwargs, names)  # noqa: S307
    config = {
        "algo": args.algo,
        "env": args.env,
        "env_kwargs": args.env_kwargs,
        "n_bits": args.n_bits,
        "eval_at": args.eval_at,
        "hyperparams": args.hyperparams,
        **({"policy": args.policy} if args.policy != "MultiInputPolicy" else {}),
    }
    provenance = json.loads(to_json(run_metadata(config)))  # the code as it starts, not as it ends
    for seed in args.seeds:
        start = time.perf_counter()
        successes = train(args.algo, args.env, args.n_bits, env_kwargs, hyperparams, seed, args.eval_at, args.policy)
        record = {**provenance, "seed": seed, "successes": successes, "seconds": time.perf_counter() - start}
        print(
            f"{args.algo} {args.env} {args.env_kwargs} {args.hyperparams} seed {seed}: {successes} ({record['seconds']:.0f} s)"
        )
        with Path(args.out).open("a") as out:
            out.write(json.dumps(record) + "\n")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
