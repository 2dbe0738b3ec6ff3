"""
Reference row "what users pick today": SB3's DQN with ``HerReplayBuffer`` under the thesis protocol.

Training uses a stock SB3 ``DQN("MultiInputPolicy", ..., replay_buffer_class=HerReplayBuffer)`` with
``goal_selection_strategy="future"`` and ``n_sampled_goal=4``, on our goal env wrapped by
:class:`MinusOneRewardWrapper`: reward -1 for every action that does not reach the goal and 0 for the one that does
(the usual HER relabelling reward), with a vectorised ``compute_reward`` that HER calls on relabelled goals. The
episode still terminates on success and is truncated at the env's horizon (``max_episode_steps`` actions), exactly
as in our envs. Undiscounted, the -1/0 return of an episode is the thesis return minus ``T - 1`` (a failure counts
as ``j = T``), so the two rewards rank policies alike; DQN discounts with ``gamma`` though.

Protocol (thesis 4.2), as for our algorithms:

- budget: the thesis's ``n_batches`` training batches of ``batch_size = 2`` episodes, counted in *episodes*
  (``2 * n_batches``, since DQN's episodes vary in length); training stops at the end of the last one;
- greedy evaluation with the thesis return on the original (unwrapped) env: 256 episodes at once
  (:func:`sb3_hindsight.evaluation.evaluate_greedy` on ``make_goal_vec_env(env_id, n_envs=256,
  seed=eval_seed(seed))``, actions from ``model.predict(deterministic=True)``) before training and after every
  ``2 * eval_freq`` episodes: ``n_batches / eval_freq + 1 = 101`` points;
- average performance of a run: the mean over its evaluation points of the mean return; across seeds: mean and
  population std.

DQN settings (close to SB3's HER examples and rl-zoo's small discrete tasks): ``net_arch=[256, 256]``,
``learning_rate=1e-3``, ``batch_size=256`` transitions per gradient step, ``gamma=0.98``, one gradient step per
env step after ``learning_starts=300`` steps, hard target update every 500 env steps, a replay buffer that holds the
whole budget (``2 * n_batches * max_episode_steps`` transitions, nothing is overwritten), epsilon-greedy from 1.0 to
0.02 over the first 20% of the *episode* budget (SB3's schedule runs over ``total_timesteps``, which an episode
budget does not fix; :class:`EpisodeLinearSchedule` replaces it). SB3 >= 2.0 has no ``max_episode_length``
argument for ``HerReplayBuffer`` any more (it tracks episode boundaries itself); the env's horizon is recorded in
the config as ``max_episode_steps``.

Results go where ``sb3-hindsight report`` finds them, in the runner's layout:
``<log folder>/dqn_her/<env slug>_s<seed>_<run hash>/`` holding ``evaluations.npz`` (the
:class:`~sb3_hindsight.evaluation.GreedyEvalCallback` format: ``timesteps``, ``results``, ``ep_lengths``,
``successes``, ``batches`` = episodes / 2, ``metadata``), ``config.yml`` and ``summary.json`` (no model file). The
config's ``hyperparams`` hold only ``batch_size: 2``, the thesis batch size that the budget is counted in (the report
groups columns by it); DQN's own arguments are under ``dqn_kwargs``. Label: ``DQN+HER``.

Commands (2 CPU cores, one run at a time)::

    python benchmarks/dqn_her.py --env sb3_hindsight/BitFlipping8-v0 --seeds 0 1 2 3 4 5 6 7 8 9 --n-batches 2000 \
        --eval-freq 20 -f benchmarks/results/dqn_her    # about 1.5 minutes per seed
    python benchmarks/dqn_her.py --env sb3_hindsight/EmptyRoom-v0 --seeds 0 1 2 3 4 5 6 7 8 9 --n-batches 2200 \
        --eval-freq 22 -f benchmarks/results/dqn_her    # about 5 minutes per seed
    python benchmarks/dqn_her.py --env sb3_hindsight/BitFlipping16-v0 --seeds 0 1 2 3 --n-batches 15000 --eval-freq 150 \
        -f benchmarks/results/dqn_her    # 8.81, 8.90, 8.90, 8.88; 24-33 minutes per seed
    python benchmarks/dqn_her.py --env sb3_hindsight/FourRooms-v0 --seeds 0 1 2 3 4 --n-batches 10000 --eval-freq 100 \
        -f benchmarks/results/dqn_her    # 16.44-16.68; 33-40 minutes per seed (seeds in two processes at once)
    sb3-hindsight report benchmarks/results/dqn_her
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import shutil
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
import yaml
from stable_baselines3.common.callbacks import BaseCallback, CallbackList

from sb3_hindsight.common.metadata import run_metadata
from sb3_hindsight.envs.core import goal_success
from sb3_hindsight.evaluation import GreedyEvalCallback, eval_seed
from sb3_hindsight.experiments.config import setting_hash
from sb3_hindsight.experiments.report import count_noun
from sb3_hindsight.experiments.scheduling import print_dry_run
from sb3_hindsight.experiments.storage import is_finished

#: Algorithm folder name and report label.
ALGO = "dqn_her"
LABEL = "DQN+HER"
#: Episodes per training batch of the thesis protocol (the unit of the budget).
PROTOCOL_BATCH_SIZE = 2


class MinusOneRewardWrapper(gym.Wrapper):
    """
    Replace our goal env's reward (``T - j`` on success, 0 otherwise) by HER's usual sparse reward: -1 for every
    action that does not reach the goal, 0 for the one that does. Termination and truncation are unchanged.

    :param env: one of our goal envs (its info holds ``is_success``).
    """

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        """
        :param action: the action.
        :return: ``(obs, reward, terminated, truncated, info)`` with the -1/0 reward.
        """
        obs, _, terminated, truncated, info = self.env.step(action)
        return obs, 0.0 if info["is_success"] else -1.0, terminated, truncated, info

    def compute_reward(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: Any) -> np.ndarray:
        """
        The -1/0 reward of relabelled transitions, vectorised (SB3's ``HerReplayBuffer`` passes the batch of next
        achieved goals, the new desired goals and an array of info dicts, which this reward does not need: the
        achieved goal of a stored transition is always reached after at least one action).

        :param achieved_goal: shape ``(*batch, goal_dim)``.
        :param desired_goal: broadcastable to ``achieved_goal``.
        :param info: unused.
        :return: float32 array of shape ``batch``: 0 where the goals are equal, else -1.
        """
        return np.where(goal_success(achieved_goal, desired_goal), 0.0, -1.0).astype(np.float32)


class EpisodeBudgetCallback(BaseCallback):
    """
    Count finished training episodes and stop ``learn`` once ``n_episodes`` have finished.

    :param n_episodes: the episode budget.
    """

    def __init__(self, n_episodes: int) -> None:
        super().__init__()
        self.n_episodes = int(n_episodes)
        self.episodes_done = 0

    def _on_step(self) -> bool:
        self.episodes_done += int(np.sum(self.locals["dones"]))
        return self.episodes_done < self.n_episodes


class EpisodeLinearSchedule:
    """
    Epsilon from ``start`` to ``end`` linearly over the first ``fraction`` of the episode budget, then ``end``
    (SB3's ``LinearSchedule`` over episodes instead of ``total_timesteps``); called by DQN with its progress, ignored.

    :param budget: the callback that counts episodes.
    :param start: initial epsilon.
    :param end: final epsilon.
    :param fraction: fraction of the episode budget over which epsilon decays.
    """

    def __init__(self, budget: EpisodeBudgetCallback, start: float, end: float, fraction: float) -> None:
        self.budget = budget
        self.start, self.end, self.fraction = float(start), float(end), float(fraction)

    def __call__(self, _progress_remaining: float) -> float:
        """:return: the current epsilon."""
        progress = self.budget.episodes_done / max(1, self.budget.n_episodes)
        if self.fraction <= 0 or progress >= self.fraction:
            return self.end
        return self.start + progress / self.fraction * (self.end - self.start)


class EpisodeGreedyEvalCallback(GreedyEvalCallback):
    """
    :class:`~sb3_hindsight.evaluation.GreedyEvalCallback` with training batches counted as finished episodes
    divided by the protocol's batch size (DQN's own update counter is per env step).

    :param budget: the callback that counts episodes.
    :param episodes_per_batch: episodes per thesis training batch.
    :param kwargs: forwarded to :class:`~sb3_hindsight.evaluation.GreedyEvalCallback`.
    """

    def __init__(self, budget: EpisodeBudgetCallback, episodes_per_batch: int = PROTOCOL_BATCH_SIZE, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.budget = budget
        self.episodes_per_batch = int(episodes_per_batch)

    @property
    def n_updates(self) -> int:
        """Thesis training batches done: finished episodes // episodes per batch."""
        return self.budget.episodes_done // self.episodes_per_batch


def horizon_of(env_id: str) -> int:
    """
    :param env_id: one of our goal env ids.
    :return: its ``max_episode_steps`` (actions per episode at most).
    """
    env = gym.make(env_id)
    try:
        return int(env.unwrapped.max_episode_steps)  # type: ignore[attr-defined]
    finally:
        env.close()


def dqn_kwargs_for(n_batches: int, max_episode_steps: int) -> dict[str, Any]:
    """
    :param n_batches: thesis training batches of the budget.
    :param max_episode_steps: the env's horizon in actions.
    :return: DQN constructor arguments (plain data) besides ``policy``, ``env``, ``seed`` and the HER buffer class.
    """
    return {
        "learning_rate": 1e-3,
        "buffer_size": int(PROTOCOL_BATCH_SIZE * n_batches * max_episode_steps),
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


def make_config(env_id: str, seed: int, n_batches: int, eval_freq: int, n_eval_episodes: int) -> dict[str, Any]:
    """
    :param env_id: env id.
    :param seed: run seed.
    :param n_batches: thesis training batches (budget: ``2 * n_batches`` episodes).
    :param eval_freq: batches between evaluations.
    :param n_eval_episodes: episodes per evaluation.
    :return: the run's resolved config (plain data), in the shape the report reads.
    """
    max_episode_steps = horizon_of(env_id)
    return {
        "algo": ALGO,
        "env_id": env_id,
        "seed": int(seed),
        "n_batches": int(n_batches),
        "eval_freq": int(eval_freq),
        "n_eval_episodes": int(n_eval_episodes),
        "n_episodes": PROTOCOL_BATCH_SIZE * int(n_batches),
        "policy": "MultiInputPolicy",
        "hyperparams": {"batch_size": PROTOCOL_BATCH_SIZE},
        "dqn_kwargs": dqn_kwargs_for(n_batches, max_episode_steps),
        "replay_buffer_class": "stable_baselines3.HerReplayBuffer",
        "training_reward": "-1 per action, 0 on reaching the goal (MinusOneRewardWrapper)",
        "exploration_schedule": "linear over episodes (EpisodeLinearSchedule)",
        "max_episode_steps": max_episode_steps,
        "env_kwargs": {},
        "n_envs": 1,
        "device": "cpu",
        "label": LABEL,
    }


def run_hash(config: dict[str, Any]) -> str:
    """
    :param config: a resolved config.
    :return: 12 hex digits over the config less descriptive fields, seed included (like the runner's run hash).
    """
    data = {k: v for k, v in config.items() if k not in ("label", "config_key")}
    return hashlib.sha256(json.dumps(data, sort_keys=True, separators=(",", ":"), default=str).encode()).hexdigest()[:12]


def run_dir_for(config: dict[str, Any], log_folder: str | Path) -> Path:
    """
    :param config: a resolved config.
    :param log_folder: results root.
    :return: ``<log_folder>/dqn_her/<env slug>_s<seed>_<run hash>``.
    """
    slug = config["env_id"].replace("/", "-")
    return Path(log_folder) / ALGO / f"{slug}_s{config['seed']}_{run_hash(config)}"


def train_into(config: dict[str, Any], out_dir: Path, verbose: int = 0) -> dict[str, Any]:
    """
    Train one DQN+HER run and write ``evaluations.npz``, ``config.yml`` and ``summary.json`` into ``out_dir``.

    :param config: from :func:`make_config`.
    :param out_dir: an existing folder.
    :param verbose: 1 prints every evaluation.
    :return: the run summary.
    """
    from stable_baselines3 import DQN, HerReplayBuffer
    from stable_baselines3.common.env_util import make_vec_env

    from sb3_hindsight.envs import make_goal_vec_env

    env_id, seed = config["env_id"], config["seed"]
    meta = run_metadata(config, seed)
    meta.update(label=LABEL, setting_hash=setting_hash(config), run_hash=run_hash(config))
    env = make_vec_env(env_id, n_envs=1, seed=seed, wrapper_class=MinusOneRewardWrapper)
    eval_env = make_goal_vec_env(env_id, n_envs=config["n_eval_episodes"], seed=eval_seed(seed))
    kwargs = dict(config["dqn_kwargs"])
    model = DQN(
        config["policy"], env, replay_buffer_class=HerReplayBuffer, seed=seed, device=config["device"], verbose=0, **kwargs
    )
    budget = EpisodeBudgetCallback(config["n_episodes"])
    model.exploration_schedule = EpisodeLinearSchedule(
        budget, kwargs["exploration_initial_eps"], kwargs["exploration_final_eps"], kwargs["exploration_fraction"]
    )
    evaluation = EpisodeGreedyEvalCallback(
        budget,
        eval_env=eval_env,
        eval_freq=config["eval_freq"],
        n_eval_episodes=config["n_eval_episodes"],
        log_path=out_dir,
        metadata=meta,
        verbose=verbose,
    )
    start = time.time()
    model.learn(total_timesteps=2**62, callback=CallbackList([evaluation, budget]))
    wall = time.time() - start
    if budget.episodes_done != config["n_episodes"]:
        raise RuntimeError(f"training stopped after {budget.episodes_done} of {config['n_episodes']} episodes.")
    env.close()
    eval_env.close()
    (out_dir / "config.yml").write_text(yaml.safe_dump(meta, sort_keys=False))
    returns = np.asarray(evaluation.evaluations_results)
    successes = np.asarray(evaluation.evaluations_successes)
    summary = {
        **meta,
        "average_performance": float(returns.mean(axis=1).mean()),
        "final_mean_return": float(returns[-1].mean()),
        "mean_success_rate": float(successes.mean()),
        "final_success_rate": float(successes[-1].mean()),
        "n_evaluations": int(returns.shape[0]),
        "n_batches": budget.episodes_done // PROTOCOL_BATCH_SIZE,
        "n_episodes": budget.episodes_done,
        "num_timesteps": int(model.num_timesteps),
        "wall_time_s": wall,
        "finished_at": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    }
    (out_dir / "summary.json").write_text(json.dumps(summary, indent=2, sort_keys=True, default=str))
    return summary


def run_single(config: dict[str, Any], log_folder: str | Path, force: bool = False, verbose: int = 0) -> tuple[Path, dict]:
    """
    Train one run in a hidden temporary folder and rename it into place (a finished run is kept unless ``force``).

    :param config: from :func:`make_config`.
    :param log_folder: results root.
    :param force: retrain and replace a finished run.
    :param verbose: 1 prints every evaluation.
    :return: ``(run folder, summary)``.
    """
    run_dir = run_dir_for(config, log_folder)
    if is_finished(run_dir) and not force:
        return run_dir, json.loads((run_dir / "summary.json").read_text())
    run_dir.parent.mkdir(parents=True, exist_ok=True)
    tmp = run_dir.parent / f".tmp-{run_dir.name}-{os.getpid()}"
    tmp.mkdir()
    try:
        summary = train_into(config, tmp, verbose=verbose)
        if run_dir.exists():
            shutil.rmtree(run_dir)
        os.rename(tmp, run_dir)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    return run_dir, summary


def main(argv: Sequence[str] | None = None) -> int:
    """
    :param argv: command-line arguments (default ``sys.argv[1:]``).
    :return: exit code.
    """
    parser = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--env", required=True, help="env id, e.g. sb3_hindsight/BitFlipping8-v0")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0], help="run seeds")
    parser.add_argument("--n-batches", type=int, required=True, help="thesis training batches (budget: 2x episodes)")
    parser.add_argument("--eval-freq", type=int, required=True, help="training batches between greedy evaluations")
    parser.add_argument("--n-eval-episodes", type=int, default=256, help="greedy episodes per evaluation")
    parser.add_argument("-f", "--log-folder", default="benchmarks/results/dqn_her", help="results root")
    parser.add_argument("--threads", type=int, default=1, help="torch threads")
    parser.add_argument("--force", action="store_true", help="retrain finished runs")
    parser.add_argument("--dry-run", action="store_true", help="list the runs that are not finished and train nothing")
    parser.add_argument("-v", "--verbose", type=int, default=0, help="1: print every evaluation")
    args = parser.parse_args(argv)
    if args.n_batches % args.eval_freq:
        parser.error("--eval-freq must divide --n-batches")

    configs = [make_config(args.env, seed, args.n_batches, args.eval_freq, args.n_eval_episodes) for seed in args.seeds]
    if args.dry_run:
        print_dry_run([run_dir_for(config, args.log_folder) for config in configs], "dqn_her.py")
        return 0
    th.set_num_threads(args.threads)
    performances = []
    for seed, config in zip(args.seeds, configs, strict=True):
        run_dir, summary = run_single(config, args.log_folder, force=args.force, verbose=args.verbose)
        performances.append(summary["average_performance"])
        print(
            f"{LABEL} {args.env} seed={seed}: average performance {summary['average_performance']:.4f} over "
            f"{summary['n_evaluations']} evaluations (final {summary['final_mean_return']:.3f}, success rate "
            f"{summary['final_success_rate']:.1%}), {summary['num_timesteps']} env steps, "
            f"{summary['wall_time_s']:.0f} s -> {run_dir}",
            flush=True,
        )
    values = np.asarray(performances)
    spread = f"mean ± population std, {count_noun(len(values), 'seed')}"
    print(f"{LABEL} {args.env}: {values.mean():.4f} ± {values.std(ddof=0):.4f} ({spread})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
