"""Greedy return on bit flipping by the goal's distance from the start, over training (an analysis run, not a test).

Bit flipping's start is all zeros, so a goal with ``d`` ones needs ``d`` flips (the all-zero goal needs two) and the
greedy policy's return on it is ``k + 1 - d`` or 0. Every ``--probe-every`` batches this script rolls the greedy
policy out on all ``2^k`` goals at once (the env is deterministic, so this is the exact expected greedy return, not
a sample) and prints the mean return and success rate per distance. It also takes the greedy action of every (state,
goal) pair of the optimal paths from the start (the state's ones are a strict subset of the goal's; ``k <= 10``: the
pairs are enumerated) and prints, per distance, the share of pairs whose action flips one of the missing bits: the
greedy policy reaches a goal ``d`` flips away in ``d`` flips exactly when it is right on the ``d`` pairs of its
path. With ``--critic`` it also asks the critic (HAC, HAHC_MC: a state-value critic of state, goal and time step)
for the one-step advantage ``r + V(s', g, t + 1) - V(s, g, t)`` of every action at every pair, at the time step the
optimal path reaches the state, and prints per distance the share of pairs whose best advantage is a right action's:
where it is not, the critic's advantages favour an action that leads away from the goal. The probe draws no random
numbers, so on one machine a run is the same run as the sweep's with its config and seed; with ``--compare`` the
script checks that its ``results`` array equals the committed run's of the same hash and, where the committed run
was made on another CPU, says at how many evaluations they differ.

What it shows: an actor whose advantage is the one-step ``r + V(s') - V(s)`` with a critic near zero (HAC and HAHC
at the small critic rates of ``bitflip8_b5000``) is credited only for the action that reaches a relabelled goal, so
its greedy policy for goals two or more flips away is whatever the network generalises from one flip away; HPG's
per-decision return credits every action before the goal. With ``--critic``: the critics of those runs (1e-5, 1e-6)
rank the actions two or more flips from a goal as a goal-blind critic would, and faster ones (1e-4, 1e-3) rank them
backwards, HAC's too (RESULTS.md, "What the learned critics rank").

Usage (benchmarks/results/definitive/bitflip8-b5000/greedy_by_distance.md, 50 runs of about a minute)::

    python benchmarks/studies/greedy_by_distance/greedy_by_distance.py --seeds 0 1 2 3 4 5 6 7 8 9 \\
        --compare benchmarks/results/definitive/bitflip8-b5000 \\
        --out benchmarks/results/definitive/bitflip8-b5000/greedy_by_distance.md \\
        --setting "HPG-b5000: hpg learning_rate=1e-3" \\
        --setting "HAC_MC-frozen-critic-b5000: hac critic=mc learning_rate=1e-3 critic_learning_rate=0" \\
        --setting "HAC_MC-critic1e-6-b5000: hac critic=mc learning_rate=1e-3 critic_learning_rate=1e-6" \\
        --setting "HAC_MC-b5000: hac critic=mc learning_rate=5e-4 critic_learning_rate=1e-5" \\
        --setting "HAHC_MC-b5000: hahc critic=mc learning_rate=1e-3 critic_learning_rate=1e-7"

and the critic's advantages (benchmarks/results/definitive/bitflip8-b5000/critic_by_distance.md)::

    python benchmarks/studies/greedy_by_distance/greedy_by_distance.py --critic --seeds 0 1 2 \\
        --compare benchmarks/results/definitive/bitflip8-b5000 \\
        --out benchmarks/results/definitive/bitflip8-b5000/critic_by_distance.md \\
        --setting "HAC_MC-frozen-critic-b5000: hac critic=mc learning_rate=1e-3 critic_learning_rate=0" \\
        --setting "HAC_MC-critic1e-6-b5000: hac critic=mc learning_rate=1e-3 critic_learning_rate=1e-6" \\
        --setting "HAC_MC-b5000: hac critic=mc learning_rate=5e-4 critic_learning_rate=1e-5"
"""

from __future__ import annotations

import argparse
from itertools import product
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3.common.callbacks import BaseCallback, CallbackList

from sb3_hindsight.envs import make_goal_vec_env
from sb3_hindsight.evaluation import GreedyEvalCallback, eval_seed
from sb3_hindsight.experiments.config import RunConfig, parse_hyperparams, resolve_run_config
from sb3_hindsight.experiments.storage import run_dir_for
from sb3_hindsight.experiments.training import build_model


def critic_state_values(policy: Any, states: np.ndarray, goals: np.ndarray, time_steps: np.ndarray) -> np.ndarray:
    """
    ``V(s, g, t)`` of a state-value critic for each row, ``t`` the 1-based time step the critic sees.

    :param policy: a goal-conditioned policy with a critic (``policy.critic.forward_goals``).
    :param states: ``[N, k]``; the state is also the achieved goal.
    :param goals: ``[N, k]``.
    :param time_steps: ``[N]`` ints.
    :return: ``[N]``.
    """
    values = np.empty(len(states), dtype=np.float32)
    for time_step in np.unique(time_steps):
        rows = time_steps == time_step
        state, goal = th.as_tensor(states[rows]).unsqueeze(1), th.as_tensor(goals[rows]).unsqueeze(1)  # [n, 1, k]
        obs = {"observation": state, "achieved_goal": state, "desired_goal": goal}
        with th.no_grad():
            out = policy.critic.forward_goals(
                policy.preprocess(obs), goal, th.tensor([float(time_step) * policy.time_scale], dtype=th.float32)
            )  # [n, 1, 1, n_outputs]
        if out.shape[-1] != 1:
            raise ValueError(f"--critic needs a state-value critic (HAC, HAHC_MC); this one has {out.shape[-1]} outputs.")
        values[rows] = out[:, 0, 0, 0].numpy()
    return values


def goal_distances(goals: np.ndarray) -> np.ndarray:
    """Flips from the all-zero start to each goal: its number of ones, and 2 for the all-zero goal."""
    ones = goals.sum(axis=1).astype(int)
    return np.where(ones == 0, 2, ones)


class GreedyByDistanceProbe(BaseCallback):
    """
    Every ``probe_every`` batches (and at the start and the end), the model's greedy return on every goal of a
    bit-flipping env and whether its greedy action is right on every (state, goal) pair of the optimal paths.

    :param env_id: a bit-flipping env id, ``k <= 10`` bits.
    :param probe_every: batches between two probes.
    :param critic: also record, per pair, whether the critic's best one-step advantage is a right action's.
    """

    #: the pairs are enumerated: 3^k - 2^k of them
    max_bits = 10

    def __init__(self, env_id: str, probe_every: int, critic: bool = False) -> None:
        super().__init__()
        self.env_id = env_id
        self.probe_every = probe_every
        self.critic = critic
        self.batches: list[int] = []
        self.returns: list[np.ndarray] = []
        self.correct: list[np.ndarray] = []
        self.critic_right: list[np.ndarray] = []

    def _init_callback(self) -> None:
        n_bits = gym.make(self.env_id).unwrapped.n_bits
        if n_bits > self.max_bits:
            raise ValueError(f"{self.env_id} has {n_bits} bits; the probe enumerates 3^k pairs, so k <= {self.max_bits}.")
        self.goals = np.array(list(product([0.0, 1.0], repeat=n_bits)), dtype=np.float32)
        self.envs = [gym.make(self.env_id).unwrapped for _ in self.goals]
        # the (state, goal) pairs of the optimal paths from the start: the goal has a one wherever the state has one
        states, goals = np.repeat(self.goals, len(self.goals), axis=0), np.tile(self.goals, (len(self.goals), 1))
        on_path = (states <= goals).all(axis=1) & (states != goals).any(axis=1)
        self.pair_states, self.pair_goals = states[on_path], goals[on_path]
        self.pair_distances = (self.pair_states != self.pair_goals).sum(axis=1)
        if self.critic and getattr(self.model.policy, "critic", None) is None:
            raise ValueError("--critic needs a model with a critic (HAC or HAHC).")
        self._probe()

    def _on_rollout_start(self) -> None:
        n_updates = self.model._n_updates  # batches trained so far
        if n_updates % self.probe_every == 0 and n_updates != self.batches[-1]:
            self._probe()

    def _on_training_end(self) -> None:
        if self.batches[-1] != self.model._n_updates:
            self._probe()

    def _on_step(self) -> bool:
        return True

    def _probe(self) -> None:
        observations = []
        for env, goal in zip(self.envs, self.goals, strict=True):
            env.reset()
            env.goal = goal.copy()  # the probe sets each goal; reset's draw from the env's own generator is discarded
            observations.append(env._get_obs())
        returns = np.zeros(len(self.goals))
        running = np.ones(len(self.goals), dtype=bool)
        while running.any():
            batch = {key: np.stack([obs[key] for obs in observations]) for key in observations[0]}
            actions, _ = self.model.predict(batch, deterministic=True)
            for i in np.flatnonzero(running):
                observations[i], reward, terminated, truncated, _ = self.envs[i].step(int(actions[i]))
                returns[i] += reward
                running[i] = not (terminated or truncated)
        pairs = {"observation": self.pair_states, "achieved_goal": self.pair_states, "desired_goal": self.pair_goals}
        actions, _ = self.model.predict(pairs, deterministic=True)
        rows = np.arange(len(actions))
        self.batches.append(int(self.model._n_updates))
        self.returns.append(returns)
        self.correct.append(self.pair_states[rows, actions] != self.pair_goals[rows, actions])
        if self.critic:
            self.critic_right.append(self._critic_ranks_a_right_action_first())

    def _critic_ranks_a_right_action_first(self) -> np.ndarray:
        """
        ``[pairs]``: whether the best of the critic's ``r + V(s', g, t + 1) - V(s, g, t)`` over the actions is a
        right action's (strictly above every wrong action's). A state with ``j`` ones is ``s_j`` of its optimal path,
        so the critic sees time step ``j + 1`` and the action is the episode's ``(j + 1)``-th.
        """
        states, goals, env = self.pair_states, self.pair_goals, self.envs[0]
        n_pairs, n_bits = states.shape
        next_states = np.abs(states[:, None, :] - np.eye(n_bits, dtype=np.float32))  # [pairs, actions, k]
        pair_goals = np.repeat(goals[:, None, :], n_bits, axis=1)
        actions_taken = np.repeat(states.sum(axis=1).astype(int)[:, None] + 1, n_bits, axis=1)
        info = {"time_step": actions_taken}
        rewards = env.compute_reward(next_states, pair_goals, info)
        ended = env.compute_terminated(next_states, pair_goals, info) | env.compute_truncated(next_states, pair_goals, info)
        flat = (next_states.reshape(-1, n_bits), pair_goals.reshape(-1, n_bits), actions_taken.reshape(-1) + 1)
        next_values = critic_state_values(self.model.policy, *flat).reshape(n_pairs, n_bits)
        values = critic_state_values(self.model.policy, states, goals, actions_taken[:, 0])
        advantages = rewards + np.where(ended, 0.0, next_values) - values[:, None]
        right = (goals > 0.5) & (states < 0.5)
        return np.where(right, advantages, -np.inf).max(axis=1) > np.where(right, -np.inf, advantages).max(axis=1)


def train_with_probe(config: RunConfig, probe: GreedyByDistanceProbe) -> np.ndarray:
    """
    Train the run of ``config`` as the runner does (its envs, model and evaluation, in the same order), with ``probe``
    beside the evaluation; nothing is stored (the runner takes no callbacks of its own, so this one-off trains the
    run itself).

    :return: the evaluations' returns, ``[evaluations, episodes]`` (``results`` of the run's ``evaluations.npz``)
    """
    th.set_num_threads(1)
    env = make_goal_vec_env(config.env_id, n_envs=config.n_envs, seed=config.seed, env_kwargs=config.env_kwargs)
    eval_env = make_goal_vec_env(
        config.env_id, n_envs=config.n_eval_episodes, seed=eval_seed(config.seed), env_kwargs=config.env_kwargs
    )
    evaluation = GreedyEvalCallback(eval_env, eval_freq=config.eval_freq, n_eval_episodes=config.n_eval_episodes)
    model = build_model(config, env)
    model.learn(n_batches=config.n_batches, callback=CallbackList([evaluation, probe]))
    env.close()
    eval_env.close()
    return np.asarray(evaluation.evaluations_results)


def distance_tables(probe: GreedyByDistanceProbe, n_rows: int) -> list[str]:
    """
    Markdown tables at ``n_rows`` evenly spread probes: the greedy return / success rate per goal distance from the
    start, the share of the optimal paths' (state, goal) pairs per distance whose greedy action is right and, for a
    probe with ``critic``, the share whose best critic advantage is a right action's.
    """
    goal_distance = goal_distances(probe.goals)
    goal_columns, pair_columns = np.unique(goal_distance), np.unique(probe.pair_distances)
    returns_lines = [
        "| batch | mean | " + " | ".join(f"d={d} (n={int((goal_distance == d).sum())})" for d in goal_columns) + " |",
        "|---|---|" + "---|" * len(goal_columns),
    ]
    pair_header = [
        "| batch | all | " + " | ".join(f"d={d}" for d in pair_columns) + " |",
        "|---|---|" + "---|" * len(pair_columns),
    ]
    correct_lines, critic_lines = list(pair_header), list(pair_header)
    for index in np.unique(np.linspace(0, len(probe.batches) - 1, n_rows).round().astype(int)):
        returns, batch = probe.returns[index], probe.batches[index]
        cells = [
            f"{returns[goal_distance == d].mean():.2f} / {(returns[goal_distance == d] > 0).mean():.0%}" for d in goal_columns
        ]
        returns_lines.append(f"| {batch} | {returns.mean():.2f} | " + " | ".join(cells) + " |")
        for lines, shares in ((correct_lines, probe.correct), (critic_lines, probe.critic_right)):
            if shares:
                cells = [f"{shares[index][probe.pair_distances == d].mean():.1%}" for d in pair_columns]
                lines.append(f"| {batch} | {shares[index].mean():.1%} | " + " | ".join(cells) + " |")
    tables = [
        "Greedy return / goals reached, from the start, per goal distance:",
        "",
        *returns_lines,
        "",
        "Greedy action right (flips a bit the goal has and the state lacks), per (state, goal) distance:",
        "",
        *correct_lines,
    ]
    if probe.critic_right:
        tables += [
            "",
            "The critic's best one-step advantage is a right action's, per (state, goal) distance:",
            "",
            *critic_lines,
        ]
    return tables


def summary_table(
    probes: dict[str, list[GreedyByDistanceProbe]], windows: list[tuple[int, int]], shares: str = "correct"
) -> list[str]:
    """
    Markdown rows: per setting and batch window, the seeds' mean of a per-pair share (the probes' ``correct``, or
    ``critic_right``) per distance.
    """
    first = next(iter(probes.values()))[0]
    columns = np.unique(first.pair_distances)
    lines = [
        "| setting | batches | mean return | all | " + " | ".join(f"d={d}" for d in columns) + " |",
        "|---|---|---|---|" + "---|" * len(columns),
    ]
    for label, runs in probes.items():
        for low, high in windows:
            chosen = [[i for i, batch in enumerate(run.batches) if low <= batch <= high] for run in runs]
            returns = np.mean([np.mean([run.returns[i].mean() for i in idx]) for run, idx in zip(runs, chosen, strict=True)])
            share = np.array(
                [np.mean([getattr(run, shares)[i] for i in idx], axis=0) for run, idx in zip(runs, chosen, strict=True)]
            )  # [seeds, pairs]
            cells = [f"{share[:, first.pair_distances == d].mean():.1%}" for d in columns]
            lines.append(f"| {label} | {low}-{high} | {returns:.2f} | {share.mean():.1%} | " + " | ".join(cells) + " |")
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--env", default="sb3_hindsight/BitFlipping8-v0")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0])
    parser.add_argument("--n-batches", type=int, default=5000)
    parser.add_argument("--eval-freq", type=int, default=50)
    parser.add_argument("--probe-every", type=int, default=100, help="batches between two probes")
    parser.add_argument("--rows", type=int, default=11, help="probes shown per table")
    parser.add_argument("--setting", action="append", required=True, help='"label: algo key=value key=value ..."')
    parser.add_argument("--compare", type=Path, help="results folder whose runs of the same hash these must equal")
    parser.add_argument(
        "--windows", nargs="+", default=["500-1500", "3750-5000"], help="batch windows of the summary (first-last)"
    )
    parser.add_argument("--critic", action="store_true", help="also probe the critic's one-step advantages")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()

    windows = [tuple(int(batch) for batch in window.split("-")) for window in args.windows]
    lines = []
    probes: dict[str, list[GreedyByDistanceProbe]] = {}
    for setting in args.setting:
        label, _, items = setting.partition(":")
        label = label.strip()
        algo, *hyperparams = items.split()
        probes[label] = []
        for seed in args.seeds:
            config = resolve_run_config(
                algo,
                args.env,
                seed=seed,
                hyperparams=parse_hyperparams(hyperparams),
                n_batches=args.n_batches,
                eval_freq=args.eval_freq,
                label=label,
            )
            probe = GreedyByDistanceProbe(args.env, args.probe_every, critic=args.critic)
            probes[label].append(probe)
            results = train_with_probe(config, probe)
            note = ""
            committed = run_dir_for(config, args.compare) / "evaluations.npz" if args.compare else None
            if committed is not None and committed.exists():
                committed_results = np.load(committed)["results"]
                differ = np.flatnonzero((committed_results != results).any(axis=1))
                note = f"; repeats `{committed.parent.name}` bit for bit"
                if len(differ):  # the committed run was made on a CPU whose kernels round differently
                    note = (
                        f"; differs from `{committed.parent.name}` at {len(differ)} of {len(results)} evaluations, the "
                        f"first {differ[0]} (average performance {committed_results.mean():.3f} there)"
                    )
            block = [
                f"**{label}**, seed {seed} (`{algo} {' '.join(hyperparams)}`): average performance "
                f"{results.mean(axis=1).mean():.3f}{note}",
                "",
                *distance_tables(probe, args.rows),
                "",
            ]
            lines += block
            print("\n".join(block), flush=True)
    header = [
        f"{args.env}, {args.n_batches} batches, seeds {' '.join(map(str, args.seeds))}: the greedy policy per distance d",
        f"to the goal, every {args.probe_every} batches, over all goals and the optimal paths' (state, goal) pairs at once.",
        "Written by `benchmarks/studies/greedy_by_distance/greedy_by_distance.py` (its README has the commands).",
        "",
        "Share of right greedy actions per (state, goal) distance, mean over the seeds and the probes of each window:",
        "",
        *summary_table(probes, windows),
        "",
    ]
    if args.critic:
        header += [
            "Share of pairs whose best one-step critic advantage `r + V(s', g, t + 1) - V(s, g, t)` is a right action's,",
            "mean over the seeds and the probes of each window:",
            "",
            *summary_table(probes, windows, shares="critic_right"),
            "",
        ]
    print("\n".join(header), flush=True)
    if args.out:
        args.out.write_text("\n".join(header + lines))


if __name__ == "__main__":
    main()
