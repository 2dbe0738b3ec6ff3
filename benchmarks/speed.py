"""Speed benchmark: sb3_hindsight against SB3 A2C side by side, in one process and one run.

Not a test. Prints a table and writes ``benchmarks/results/speed/speed.json`` (and ``speed.md``) with:

1. seconds per training batch of HPG, HPG+B, GCPG, HAC, HAHC and SB3 A2C on the same env, network
   (256-256 tanh) and number of episodes per batch (A2C: ``batch_size`` envs x the episode horizon per
   update), from freshly initialised models, with the ratio to A2C;
2. the cost of one hindsight update against the number of hindsight goals (1 .. 64) and the batch size,
   with its achieved GFLOP/s against a plain torch MLP forward/backward of the same shape in the same run;
3. one greedy evaluation of 256 episodes against the numpy-vectorised floor (all 256 episodes stepped as
   arrays, one bare network forward per step);
4. wall time and peak memory of one whole definitive run (bit flipping 8, batch size 2, 2000 batches,
   101 evaluations of 256 episodes) through the CLI.

Medians over repeats. Usage: ``python benchmarks/speed.py [--quick] [--out benchmarks/results/speed]``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch as th
from stable_baselines3 import A2C
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env

import sb3_hindsight
from sb3_hindsight.common.episode_buffer import HindsightData
from sb3_hindsight.common.metadata import machine as run_machine
from sb3_hindsight.common.metadata import package_versions
from sb3_hindsight.envs import make_goal_vec_env
from sb3_hindsight.evaluation import evaluate_greedy

NET = {"net_arch": [256, 256]}
#: our algorithms' network: the thesis's, whatever a class's defaults (HPG's add the relative goal and ReLU units)
OUR_NET = {**NET, "activation_fn": th.nn.Tanh, "weight_init": "truncated_normal", "relative_goal": False}
ENVS = {
    "bit flipping 8": "sb3_hindsight/BitFlipping8-v0",
    "bit flipping 16": "sb3_hindsight/BitFlipping16-v0",
    "four rooms": "sb3_hindsight/FourRooms-v0",
}
# The original TensorFlow implementation, measured on this machine when the package was first benchmarked, batch size 2,
# seconds per batch.
ORIGINAL_SECONDS_PER_BATCH = {"bit flipping 8": 0.034, "bit flipping 16": 0.073, "four rooms": 0.118}
ORIGINAL_EVAL_SECONDS = 0.8


def algorithms() -> dict[str, tuple[type, dict[str, Any]]]:
    algos: dict[str, tuple[type, dict[str, Any]]] = {
        "HPG": (sb3_hindsight.HPG, {}),
        "HPG+B": (sb3_hindsight.HPG, {"baseline": True}),
        "GCPG": (sb3_hindsight.GCPG, {}),
    }
    if hasattr(sb3_hindsight, "HAC"):
        algos["HAC_MC"] = (sb3_hindsight.HAC, {"critic": "mc"})
    if hasattr(sb3_hindsight, "HAHC"):
        algos["HAHC_MC"] = (sb3_hindsight.HAHC, {"critic": "mc"})
        algos["HAHC_B"] = (sb3_hindsight.HAHC, {"critic": "expected_sarsa"})
    return algos


class StopAfter(BaseCallback):
    """Stop ``learn`` once ``n`` more updates are done; records the wall time of the last ``n - warmup``."""

    def __init__(self, n: int, warmup: int) -> None:
        super().__init__()
        self.n, self.warmup, self.start = n, warmup, 0.0

    def _on_rollout_start(self) -> None:
        if self.model._n_updates == self.warmup:
            self.start = time.perf_counter()

    def _on_step(self) -> bool:
        return self.model._n_updates < self.n


def seconds_per_batch(
    algo: type, kwargs: dict[str, Any], env_id: str, batch_size: int, n_batches: int, warmup: int = 3
) -> float:
    model = algo(
        "MultiInputPolicy",
        env_id,
        batch_size=batch_size,
        n_envs=batch_size,  # the same envs as A2C: the episodes of one batch run side by side
        seed=0,
        device="cpu",
        policy_kwargs=OUR_NET,
        max_active_goals=8,
        **kwargs,
    )
    stop = StopAfter(n_batches + warmup, warmup)
    model.learn(10**9, callback=stop)
    return (time.perf_counter() - stop.start) / n_batches


def a2c_seconds_per_update(env_id: str, batch_size: int, n_updates: int, warmup: int = 3) -> float:
    horizon = make_goal_vec_env(env_id).max_episode_steps
    env = make_vec_env(env_id, n_envs=batch_size, seed=0)
    model = A2C(
        "MultiInputPolicy", env, n_steps=horizon, seed=0, device="cpu", policy_kwargs={**NET, "activation_fn": th.nn.Tanh}
    )
    model.learn(warmup * horizon * batch_size)
    start = time.perf_counter()
    model.learn(n_updates * horizon * batch_size, reset_num_timesteps=False)
    return (time.perf_counter() - start) / n_updates


def median_of(repeats: int, fn, *args) -> float:
    return statistics.median(fn(*args) for _ in range(repeats))


def per_batch_table(repeats: int, quick: bool) -> list[dict[str, Any]]:
    rows = []
    for env_name, env_id in ENVS.items():
        for batch_size in (2, 16):
            n = (10 if batch_size == 16 else 40) // (4 if quick else 1)
            a2c = median_of(repeats, a2c_seconds_per_update, env_id, batch_size, max(n, 2))
            row: dict[str, Any] = {"env": env_name, "batch_size": batch_size, "A2C": a2c}
            for name, (algo, kwargs) in algorithms().items():
                row[name] = median_of(repeats, seconds_per_batch, algo, kwargs, env_id, batch_size, max(n, 2))
            rows.append(row)
            print(_format_batch_row(row), flush=True)
    return rows


def _format_batch_row(row: dict[str, Any]) -> str:
    parts = [f"{row['env']:>15} bs{row['batch_size']:<3} A2C {row['A2C'] * 1e3:7.2f} ms"]
    for key, value in row.items():
        if key not in ("env", "batch_size", "A2C"):
            parts.append(f"{key} {value * 1e3:7.2f} ms ({value / row['A2C']:.2f}x)")
    return " | ".join(parts)


def mlp_flops(rows: int, layer_sizes: list[int]) -> float:
    """Forward + backward FLOPs of an MLP on ``rows`` rows (backward = 2x forward)."""
    macs = sum(a * b for a, b in zip(layer_sizes[:-1], layer_sizes[1:], strict=True))
    return 3 * 2 * rows * macs


def time_call(fn, repeats: int) -> float:
    fn()
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - start)
    return statistics.median(samples)


def goal_scaling(quick: bool) -> list[dict[str, Any]]:
    """One HPG update on synthetic bit-flipping-8 batches with G hindsight goals, against a plain MLP."""
    env = make_goal_vec_env("sb3_hindsight/BitFlipping8-v0")
    model = sb3_hindsight.HPG("MultiInputPolicy", env, seed=0, device="cpu", policy_kwargs=OUR_NET)
    n_bits, horizon, n_actions = 8, 8, 8
    rng = np.random.default_rng(0)
    layers = [2 * n_bits, 256, 256, n_actions]
    rows_out = []
    for batch_size in (2, 16):
        for n_goals in (1, 2, 4, 8, 16, 32, 64):
            obs = rng.integers(0, 2, size=(batch_size, horizon + 1, n_bits)).astype(np.float32)
            goals = rng.integers(0, 2, size=(n_goals, n_bits)).astype(np.float32)
            data = HindsightData(
                observations={key: th.as_tensor(obs) for key in ("observation", "achieved_goal", "desired_goal")},
                actions=th.as_tensor(rng.integers(0, n_actions, size=(batch_size, horizon))),
                action_mask=th.ones(batch_size, horizon, dtype=th.bool),
                rewards=th.zeros(batch_size, horizon),
                goals=th.as_tensor(goals),
                goal_rewards=th.as_tensor(rng.integers(0, 2, size=(batch_size, n_goals, horizon)).astype(np.float32)),
                goal_alive=th.ones(batch_size, n_goals, horizon, dtype=th.bool),
                goal_bootstrap=th.zeros(batch_size, n_goals, horizon, dtype=th.bool),
            )
            repeats = 5 if quick else 15
            update = time_call(lambda data=data: model._update(data), repeats)
            rows = batch_size * (n_goals + 1) * horizon
            mlp = th.nn.Sequential(
                th.nn.Linear(layers[0], 256), th.nn.Tanh(), th.nn.Linear(256, 256), th.nn.Tanh(), th.nn.Linear(256, n_actions)
            )
            x = th.randn(rows, layers[0])

            def plain(mlp: th.nn.Module = mlp, x: th.Tensor = x) -> None:
                mlp.zero_grad()
                mlp(x).sum().backward()

            reference = time_call(plain, repeats)
            flops = mlp_flops(rows, layers)
            row = {
                "batch_size": batch_size,
                "n_goals": n_goals,
                "rows": rows,
                "update_seconds": update,
                "update_gflops": flops / update / 1e9,
                "plain_mlp_seconds": reference,
                "plain_mlp_gflops": flops / reference / 1e9,
            }
            row["throughput_ratio"] = row["update_gflops"] / row["plain_mlp_gflops"]
            rows_out.append(row)
            print(
                f"bs{batch_size:<3} goals {n_goals:3d} rows {rows:6d}: update {update * 1e3:7.2f} ms "
                f"({row['update_gflops']:5.1f} GFLOP/s) plain MLP {reference * 1e3:7.2f} ms "
                f"({row['plain_mlp_gflops']:5.1f} GFLOP/s)"
                f" ratio {row['throughput_ratio']:.2f}",
                flush=True,
            )
    return rows_out


def evaluation_speed(quick: bool) -> dict[str, Any]:
    env_id, n = "sb3_hindsight/BitFlipping8-v0", 256
    model = sb3_hindsight.HPG("MultiInputPolicy", env_id, seed=0, device="cpu", policy_kwargs=OUR_NET)
    env = make_goal_vec_env(env_id, n_envs=n, seed=1)
    ours = time_call(lambda: evaluate_greedy(model, env), 5 if quick else 20)
    actor = model.policy.actor

    def floor() -> None:
        floor_env = env
        obs = floor_env.reset()
        finished = np.zeros(n, dtype=bool)
        with th.inference_mode():
            while not finished.all():
                features = th.cat([th.as_tensor(obs["observation"]), th.as_tensor(obs["desired_goal"])], dim=-1)
                actions = actor.head(features).argmax(-1).numpy()
                obs, _, dones, _ = floor_env.step(actions)
                finished |= dones

    bare = time_call(floor, 5 if quick else 20)
    result = {"n_episodes": n, "evaluate_greedy_seconds": ours, "numpy_floor_seconds": bare, "ratio_to_floor": ours / bare}
    print(
        f"evaluation of {n} episodes: {ours * 1e3:.1f} ms, numpy floor {bare * 1e3:.1f} ms, ratio {ours / bare:.2f}",
        flush=True,
    )
    return result


def definitive_run(n_envs: int = 1) -> dict[str, Any]:
    """Wall time and peak RSS of one whole definitive run through the CLI (``n_envs`` 1: the committed config)."""
    with tempfile.TemporaryDirectory() as folder:
        command = [sys.executable, "-m", "sb3_hindsight", "train", "--algo", "hpg", "--env", "sb3_hindsight/BitFlipping8-v0"]
        command += ["--seed", "0", "-f", folder] + (["--hyperparams", f"n_envs={n_envs}"] if n_envs != 1 else [])
        start = time.perf_counter()
        # GNU time reports the peak RSS of exactly this process (RUSAGE_CHILDREN would mix in every child so far).
        completed = subprocess.run(["/usr/bin/time", "-f", "%M", *command], check=True, capture_output=True, text=True)
        wall = time.perf_counter() - start
    peak_mib = int(completed.stderr.strip().splitlines()[-1]) / 1024
    result = {
        "command": " ".join(command[1:]),
        "n_envs": n_envs,
        "wall_seconds": wall,
        "peak_rss_mib": peak_mib,
        "n_batches": 2000,
        "n_evaluations": 101,
    }
    print(
        f"definitive bit flipping 8 run (2000 batches, 101 x 256-episode evaluations, n_envs={n_envs}): {wall:.1f} s, "
        f"peak RSS {peak_mib:.0f} MiB",
        flush=True,
    )
    return result


def median_run(repeats: int, n_envs: int) -> dict[str, Any]:
    runs = sorted((definitive_run(n_envs) for _ in range(repeats)), key=lambda run: run["wall_seconds"])
    return runs[len(runs) // 2]


def machine() -> dict[str, Any]:
    """The result files' machine description, with what a timing also depends on."""
    return {
        **run_machine(),
        "cores": os.cpu_count(),
        "torch_threads": th.get_num_threads(),
        "python": platform.python_version(),
        "versions": package_versions(),
    }


def _verdict(met: bool, factor: float) -> str:
    return "met" if met else f"missed by {factor:.2f}x"


def targets(result: dict[str, Any]) -> list[str]:
    lines = []
    for row in result["per_batch"]:
        if row["batch_size"] == 2:
            ratio = row["HPG"] / row["A2C"]
            original = ORIGINAL_SECONDS_PER_BATCH[row["env"]] / row["HPG"]
            lines.append(
                f"{row['env']}: HPG/A2C = {ratio:.2f} (target <= 0.5: {_verdict(ratio <= 0.5, ratio / 0.5)}); "
                f"{original:.1f}x faster than the original implementation "
                f"(target >= 10x: {_verdict(original >= 10, 10 / original)})"
            )
    worst = min(row["throughput_ratio"] for row in result["goal_scaling"] if row["rows"] >= 1000)
    lines.append(
        f"hindsight update throughput / plain MLP (>= 1000 rows): worst {worst:.2f} "
        f"(target >= 0.5: {_verdict(worst >= 0.5, 0.5 / worst)})"
    )
    ratio = result["evaluation"]["ratio_to_floor"]
    lines.append(f"256-episode evaluation / numpy floor = {ratio:.2f} (target <= 2: {_verdict(ratio <= 2, ratio / 2)})")
    for run in result.get("definitive_runs", []):
        wall = run["wall_seconds"]
        lines.append(
            f"definitive bit flipping 8 run, n_envs={run['n_envs']}: {wall:.1f} s "
            f"(target < 10 s: {_verdict(wall < 10, wall / 10)})"
        )
    for row in result["per_batch"]:
        if row["batch_size"] == 16:
            lines.append(
                f"{row['env']} bs16: HPG/A2C = {row['HPG'] / row['A2C']:.2f}, not a target this work can meet: HPG "
                "updates on every (episode, hindsight goal, step) row, up to 8 goals per episode x 16 episodes, so its "
                "update is that many times A2C's rows, computed at the matmul throughput above"
            )
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="fewer batches and repeats (a smoke run)")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--skip-run", action="store_true", help="skip the whole definitive run")
    parser.add_argument("--out", default=str(Path(__file__).parent / "results" / "speed"))
    args = parser.parse_args()
    th.set_num_threads(1)
    result: dict[str, Any] = {"machine": machine(), "command": " ".join(sys.argv)}
    print(json.dumps(result["machine"], indent=1), flush=True)
    result["per_batch"] = per_batch_table(1 if args.quick else args.repeats, args.quick)
    result["goal_scaling"] = goal_scaling(args.quick)
    result["evaluation"] = evaluation_speed(args.quick)
    if not args.skip_run:
        result["definitive_runs"] = [median_run(args.repeats, n_envs) for n_envs in (1, 2)]
    result["targets"] = targets(result)
    print("\n".join(result["targets"]))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "speed.json").write_text(json.dumps(result, indent=1))
    print(f"wrote {out / 'speed.json'}")


if __name__ == "__main__":
    main()
