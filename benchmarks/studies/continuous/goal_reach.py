"""
Greedy success on continuous-action GoalEnvs (gymnasium-robotics' Fetch and PointMaze tasks, SB3's continuous
``BitFlippingEnv``) at given numbers of env steps of training, for the package's algorithms and two SB3 peers: PPO
without hindsight and SAC + HER.

Usage (the numbers in ``README.md`` beside this file)::

    python benchmarks/studies/continuous/goal_reach.py --algo hpg --env FetchReach-v4 --seeds 0 1 2 3 4 \\
        --eval-at 5000 10000 20000 --out runs.jsonl
    python benchmarks/studies/continuous/goal_reach.py --algo ppo --env FetchReach-v4 --seeds 0 --eval-at 20000 50000 \\
        --out runs.jsonl
    python benchmarks/studies/continuous/goal_reach.py --algo sac_her --env PointMaze_UMaze-v3 --seeds 0 \\
        --eval-at 20000 --out runs.jsonl

SB3's continuous ``BitFlippingEnv`` is ``sb3_hindsight/SB3BitFlippingContinuous-v0`` (``--env-kwargs
"dict(n_bits=16, max_steps=16)"`` for more bits).

Our algorithms are built as the CLI builds them, from ``zoo_configs/<algo>.yml``'s entry for the env, which
``--hyperparams`` overrides (its protocol keys play no part: the budget is ``--eval-at``'s last step count).
``ppo`` is SB3's PPO with its defaults (``MultiInputPolicy``, no hindsight); ``sac_her`` is SB3's SAC with
``HerReplayBuffer`` and rl-baselines3-zoo's FetchReach settings (``future``, 4 sampled goals, gamma 0.95, learning
rate 1e-3, batch 256, net [64, 64]).

Each line of ``--out`` is one run: its settings, seed, the greedy success rate at each ``--eval-at`` step count and
seconds, with the provenance of ``sb3_hindsight.common.metadata``. The ``--n-eval`` evaluation episodes start from the
env's reset with seeds 1000, 1001, ...; an episode succeeds when its last step's info says so (``is_success``, or
PointMaze's ``success``). An on-policy algorithm is evaluated at the end of the first batch that reaches each step
count; evaluation time is not counted in ``seconds``.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import torch as th
from gymnasium import spaces
from stable_baselines3 import PPO, SAC, HerReplayBuffer
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv, VecNormalize, sync_envs_normalization
from torch import nn

from sb3_hindsight import ALGOS
from sb3_hindsight.common.metadata import run_metadata, to_json
from sb3_hindsight.envs import make_goal_vec_env
from sb3_hindsight.envs.registration import register_third_party
from sb3_hindsight.evaluation import evaluate_greedy
from sb3_hindsight.experiments.config import resolve_run_config
from sb3_hindsight.experiments.training import build_model

PEERS = ("ppo", "sac_her")

#: rl-baselines3-zoo's ``her.yml`` settings for FetchReach (SAC)
SAC_HER_KWARGS: dict[str, Any] = {
    "learning_rate": 1e-3,
    "batch_size": 256,
    "gamma": 0.95,
    "buffer_size": 1_000_000,
    "learning_starts": 1000,
    "policy_kwargs": {"net_arch": [64, 64]},
    "replay_buffer_kwargs": {"n_sampled_goal": 4, "goal_selection_strategy": "future"},
}


def make_env(env_id: str, env_kwargs: dict[str, Any]) -> gym.Env:
    """:return: the env of a gymnasium id, wrapped in SB3's ``Monitor``."""
    register_third_party(env_id)
    return Monitor(gym.make(env_id, **env_kwargs))


def evaluation_env(
    env_id: str, env_kwargs: dict[str, Any], n_episodes: int, normalizer: VecNormalize | None = None, first_seed: int = 1000
) -> VecEnv:
    """
    One sub-env per greedy episode, sub-env ``i`` reset with seed ``first_seed + i``, behind a frozen copy of the
    training env's ``VecNormalize`` when there is one (its statistics are synced before each evaluation).
    """
    env: VecEnv = DummyVecEnv([lambda: make_env(env_id, env_kwargs)] * n_episodes)
    env.seed(first_seed)
    if normalizer is not None:
        env = VecNormalize(env, training=False, norm_obs=True, norm_reward=False, norm_obs_keys=normalizer.norm_obs_keys)
    return env


def greedy_success_rate(model: BaseAlgorithm, env: VecEnv, normalizer: VecNormalize | None = None) -> float:
    """The share of the evaluation env's greedy episodes (:func:`~sb3_hindsight.evaluation.evaluate_greedy`, one per
    sub-env) whose last step succeeds."""
    if normalizer is not None:
        sync_envs_normalization(normalizer, env)
    return float(evaluate_greedy(model, env)[2].mean())


class SuccessAt(BaseCallback):
    """
    Greedy success rates once training has taken each of ``steps`` env steps, checked at the start of every rollout
    (after the previous update) and by :meth:`evaluate_due` after ``learn``; the evaluations' time is kept apart.

    :param env: evaluation env, from :func:`evaluation_env`.
    :param steps: env step counts.
    :param normalizer: the training env's ``VecNormalize``, whose current statistics the evaluation's observations get.
    """

    def __init__(self, env: VecEnv, steps: list[int], normalizer: VecNormalize | None = None) -> None:
        super().__init__()
        self.env, self.steps, self.normalizer = env, sorted(steps), normalizer
        self.success: dict[int, float] = {}
        self.eval_seconds = 0.0

    def evaluate_due(self) -> None:
        due = [s for s in self.steps if s not in self.success and self.num_timesteps >= s]
        if due:
            start = time.perf_counter()
            rate = greedy_success_rate(self.model, self.env, self.normalizer)
            self.success.update({s: rate for s in due})
            self.eval_seconds += time.perf_counter() - start
            print(f"  {self.num_timesteps} steps: greedy success {rate:.2f}", flush=True)

    def _on_rollout_start(self) -> None:
        self.evaluate_due()

    def _on_step(self) -> bool:
        return True


def build(
    algo: str, env_id: str, env_kwargs: dict, seed: int, hyperparams: dict[str, Any], budget: int, normalize: bool = False
) -> tuple[BaseAlgorithm, dict[str, Any]]:
    """
    The untrained model and its resolved settings: ours as the CLI builds it from its ``zoo_configs`` entry
    (``hyperparams`` override it), the peers from their settings above, with SB3's ``VecNormalize`` of the
    observations when ``normalize``.
    """
    if algo in PEERS:
        env: VecEnv = DummyVecEnv([lambda: make_env(env_id, env_kwargs)])
        env.seed(seed)
        if normalize:
            keys = [key for key, space in env.observation_space.spaces.items() if isinstance(space, spaces.Box)]
            env = VecNormalize(env, norm_obs=True, norm_reward=False, norm_obs_keys=keys)
        if algo == "ppo":
            return PPO("MultiInputPolicy", env, seed=seed, device="cpu", **hyperparams), hyperparams
        kwargs = {**SAC_HER_KWARGS, "buffer_size": max(budget, 1000), **hyperparams}
        sac = SAC("MultiInputPolicy", env, replay_buffer_class=HerReplayBuffer, seed=seed, device="cpu", **kwargs)
        return sac, kwargs
    config = resolve_run_config(algo, env_id, seed=seed, hyperparams={"env_kwargs": env_kwargs, **hyperparams})
    env = make_goal_vec_env(env_id, n_envs=config.n_envs, seed=seed, env_kwargs=config.env_kwargs)
    return build_model(config, env), config.to_dict()


def train(
    algo: str, env_id: str, env_kwargs: dict, hyperparams: dict, seed: int, steps: list[int], n_eval: int, normalize: bool
) -> dict:
    """:return: ``{"success": {steps: rate}, "seconds": training seconds, "resolved": settings}`` of one run."""
    model, resolved = build(algo, env_id, env_kwargs, seed, hyperparams, max(steps), normalize)
    normalizer = model.get_vec_normalize_env()
    callback = SuccessAt(evaluation_env(env_id, env_kwargs, n_eval, normalizer), steps, normalizer)
    start = time.perf_counter()
    model.learn(max(steps), callback=callback)
    callback.evaluate_due()
    seconds = time.perf_counter() - start - callback.eval_seconds
    return {"success": {str(s): callback.success[s] for s in steps}, "seconds": seconds, "resolved": resolved}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[1])
    parser.add_argument("--algo", required=True, choices=sorted([*ALGOS, *PEERS]))
    parser.add_argument("--env", required=True, help="a gymnasium id")
    parser.add_argument("--seeds", type=int, nargs="+", required=True)
    parser.add_argument("--eval-at", type=int, nargs="+", default=[20_000], help="env step counts to evaluate at")
    parser.add_argument("--n-eval", type=int, default=100, help="greedy episodes per evaluation")
    parser.add_argument("--env-kwargs", default="dict()", help="options of the env, a dict(...) expression")
    parser.add_argument("--hyperparams", default="dict()", help="constructor arguments, a dict(...) expression")
    parser.add_argument("--normalize", action="store_true", help="the SB3 peers: VecNormalize of the observations")
    parser.add_argument("--out", required=True, help="JSON-lines file the runs are appended to")
    args = parser.parse_args()
    th.set_num_threads(1)
    names = {"dict": dict, "nn": nn, "th": th}
    env_kwargs = eval(args.env_kwargs, names)  # noqa: S307 - rl-zoo's convention
    hyperparams = eval(args.hyperparams, names)  # noqa: S307
    config = {
        "algo": args.algo,
        "env": args.env,
        "env_kwargs": args.env_kwargs,
        "eval_at": args.eval_at,
        "n_eval": args.n_eval,
        "hyperparams": to_json(hyperparams),
        "normalize": args.normalize,
    }
    provenance = json.loads(to_json(run_metadata(config)))  # the code as it starts, not as it ends
    for seed in args.seeds:
        if args.normalize and args.algo not in PEERS:
            parser.error("--normalize is for the SB3 peers; ours normalise through policy_kwargs' normalize_observations.")
        result = train(args.algo, args.env, env_kwargs, hyperparams, seed, args.eval_at, args.n_eval, args.normalize)
        record = {**provenance, "seed": seed, **result}
        print(f"{args.algo} {args.env} seed {seed}: {result['success']} ({result['seconds']:.0f} s)")
        with Path(args.out).open("a") as out:
            out.write(to_json(record) + "\n")  # policy_kwargs may hold classes (nn.ReLU): written as their repr
        sys.stdout.flush()


if __name__ == "__main__":
    main()
