"""Cost of HPG's hindsight update on Ms. Pac-man and FetchPush on CPU: seconds per batch and peak memory.

Not a test. For each environment and the thesis's two settings (batch size 16 with at most 3 active goals per
episode, batch size 2 with 8; Table 4.2), a model is built from the shipped ``zoo_configs/hpg.yml`` entry (GCPG
from ``gcpg.yml`` as the no-hindsight reference) and trained from a fresh initialisation, one torch thread. After
warm-up batches it measures, per training batch:

- ``collect``: stepping the env until ``batch_size`` whole episodes are stored (one policy forward per step);
- ``prepare``: hindsight goal set, relabelling (numpy) and the move to tensors;
- ``update``: the hindsight policy-gradient update (one forward over every (episode, goal, step), backward,
  Adam step); ``total`` is the wall time of the whole batch;

and, on one further batch, the memory of the hindsight update:

- ``update_peak_mib``: peak of the torch CPU allocations made by the update (``torch.profiler`` with
  ``profile_memory=True``; the highest "Total Allocated" of its memory events, counted from the update's start);
- ``prepare_peak_mib``: peak of the numpy allocations of ``prepare`` (``tracemalloc``);
- ``rss_peak_growth_mib``: peak resident set size during prepare + update minus the RSS before it (Linux: the
  ``VmHWM`` high-water mark is reset through ``/proc/self/clear_refs``); the allocator reuses memory freed by the
  warm-up batches, so this is a lower bound of the update's footprint;
- ``batch_obs_mib``: bytes of the batch's stored observations (uint8 frames for Ms. Pac-man, one copy per state).

It also times one greedy evaluation on a few sub-envs, with the RSS each sub-env costs (in a fresh process), and
extrapolates it to the protocol's 240 (Ms. Pac-man) / 512 (FetchPush) episodes to project the CPU wall time of one
definitive run; and it times one env step alone (random actions, ``env_step_ms``), the part of ``collect`` that a
GPU cannot speed up.
Medians over repetitions. Writes ``benchmarks/results/large_envs/large_envs.json`` (with the machine
description) and prints a table. Timings on a shared machine: see ``machine.load_average`` in the JSON.

Usage::

    python benchmarks/studies/large_envs/large_envs.py [--repeats N] [--quick] [--no-gcpg] \\
        [--out benchmarks/results/large_envs]

Full thesis-budget runs (Table 4.2) on a GPU machine
----------------------------------------------------

The shipped entries hold the definitive budgets (40000 batches / evaluation every 400 at batch size 2, 12500 /
125 at batch size 16; 240 or 512 evaluation episodes). Every command is resumable: rerun it after an
interruption, and each unfinished run continues exactly from its last checkpoint (written every 10 minutes,
``--checkpoint-minutes``). ``--workers`` runs in parallel share the GPU; the environments step on the CPU cores, and a
Ms. Pac-man run holds 240 emulators for its evaluations (see ``eval_rss_per_env_mib`` in the JSON), so keep
``--workers`` within the cores and the memory.

1. Learning-rate search (thesis: R2 = {1, 2.5, 5, 7.5, 10} x 1e-5, 5 runs per setting, search budgets)::

    for algo in hpg gcpg; do
      sb3-hindsight sweep --algo $algo --env sb3_hindsight/MsPacmanGoal-v0 --grid learning_rate=R2 --runs 5 \\
          --n-batches 40000 --eval-freq 800 --device cuda --workers 8 -f logs/search/mspacman
      sb3-hindsight sweep --algo $algo --env sb3_hindsight/MsPacmanGoal-v0 --batch-size 16 --grid learning_rate=R2 \\
          --runs 5 --n-batches 12000 --eval-freq 120 --device cuda --workers 8 -f logs/search/mspacman
      sb3-hindsight sweep --algo $algo --env sb3_hindsight/FetchPushDiscrete-v0 --grid learning_rate=R2 --runs 5 \\
          --n-batches 40000 --eval-freq 800 --device cuda --workers 8 -f logs/search/fetchpush
      sb3-hindsight sweep --algo $algo --env sb3_hindsight/FetchPushDiscrete-v0 --batch-size 16 \\
          --grid learning_rate=R2 --runs 5 --n-batches 15000 --eval-freq 300 --device cuda --workers 8 \\
          -f logs/search/fetchpush
    done
    sb3-hindsight report logs/search/mspacman && sb3-hindsight report logs/search/fetchpush

2. Definitive runs (10 per setting, seeds disjoint from the search's) with the best learning rate ``LR`` of
   each (algorithm, env, batch size) from step 1 (the ``best settings`` table of the report)::

    sb3-hindsight sweep --algo hpg  --env sb3_hindsight/MsPacmanGoal-v0 --runs 10 --seed 100 --device cuda \\
        --workers 8 -f logs/definitive/mspacman --hyperparams learning_rate=LR
    sb3-hindsight sweep --algo hpg  --env sb3_hindsight/MsPacmanGoal-v0 --batch-size 16 --runs 10 --seed 100 \\
        --device cuda --workers 8 -f logs/definitive/mspacman --hyperparams learning_rate=LR
    sb3-hindsight sweep --algo gcpg --env sb3_hindsight/MsPacmanGoal-v0 --runs 10 --seed 100 --device cuda \\
        --workers 8 -f logs/definitive/mspacman --hyperparams learning_rate=LR
    sb3-hindsight sweep --algo gcpg --env sb3_hindsight/MsPacmanGoal-v0 --batch-size 16 --runs 10 --seed 100 \\
        --device cuda --workers 8 -f logs/definitive/mspacman --hyperparams learning_rate=LR
    sb3-hindsight sweep --algo hpg  --env sb3_hindsight/FetchPushDiscrete-v0 --runs 10 --seed 100 --device cuda \\
        --workers 8 -f logs/definitive/fetchpush --hyperparams learning_rate=LR
    sb3-hindsight sweep --algo hpg  --env sb3_hindsight/FetchPushDiscrete-v0 --batch-size 16 --runs 10 --seed 100 \\
        --device cuda --workers 8 -f logs/definitive/fetchpush --hyperparams learning_rate=LR
    sb3-hindsight sweep --algo gcpg --env sb3_hindsight/FetchPushDiscrete-v0 --runs 10 --seed 100 --device cuda \\
        --workers 8 -f logs/definitive/fetchpush --hyperparams learning_rate=LR
    sb3-hindsight sweep --algo gcpg --env sb3_hindsight/FetchPushDiscrete-v0 --batch-size 16 --runs 10 --seed 100 \\
        --device cuda --workers 8 -f logs/definitive/fetchpush --hyperparams learning_rate=LR
    sb3-hindsight report logs/definitive/mspacman && sb3-hindsight report logs/definitive/fetchpush

Reduced CPU budget
------------------

On one CPU core a definitive run takes about 2-7 hours (``projected_run_hours`` in the JSON), so the whole
protocol (5 x 5 search runs and 10 definitive runs per algorithm, env and batch size) is of the order of 1000
core-hours. The committed reduced runs (``benchmarks/results/reduced/``; 1000 of 40000 batches at batch size 2,
600 of 12500 at batch size 16, 21 evaluations of 64 / 60 episodes, 2 runs per cell, the configs' learning rate)
are a small-scale comparison of HPG and GCPG, not the thesis's numbers; they take about 4-7 minutes per run at
batch size 2 and 12-20 at 16 on one core. FetchPush at batch size 2 is the one cell whose whole training budget fits
a CPU: the same part also runs HPG and GCPG there for 40000 batches with an evaluation every 400, as the thesis,
but 64 greedy episodes per evaluation instead of 512 (two runs each, 1.3-1.8 h per run on one core;
``benchmarks/results/reduced/fetchpush-b40000/``), and HPG at both ends of R2, 1e-5 and 1e-4 (seed 0;
``benchmarks/results/search/fetchpush-b40000/``). Ms. Pac-man at batch size 2 runs the thesis's whole protocol
(101 evaluations of 240 episodes; about 2.5 h per run; ``benchmarks/results/reduced/mspacman-b40000/``), and HPG on
FetchPush at batch size 16 runs HPG for 1500 of its 12500 batches at R2's largest rate, 1e-4 (seed 0, about 40
minutes; ``benchmarks/results/search/fetchpush-bs16-b1500/``), and HPG and GCPG for 4000 at that rate (seeds
0-1, 1.3-1.9 h per run; ``benchmarks/results/reduced/fetchpush-bs16-b4000/``); HPG on Ms. Pac-man at
batch size 16 also runs at 1e-4 at the reduced budget (seeds 0-1; ``benchmarks/results/search/mspacman-bs16-lr1e-4/``),
and HPG and GCPG run there for 2000 of the 12500 batches at the configs' rate (seeds 0-1,
1.1-2.6 h per run; ``benchmarks/results/reduced/mspacman-bs16-b2000/``), HPG also without the cap on active goals
(seeds 0-1; ``benchmarks/results/search/mspacman-bs16-allgoals/``)::

    sb3-hindsight reproduce benchmarks/cells.yml --only large_envs_reduced --workers 2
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
import tracemalloc
from pathlib import Path
from typing import Any

import numpy as np
import torch as th
from stable_baselines3.common.callbacks import BaseCallback, CallbackList
from torch.profiler import ProfilerActivity, profile

import sb3_hindsight
from sb3_hindsight.common.metadata import package_versions
from sb3_hindsight.envs import make_goal_vec_env
from sb3_hindsight.evaluation import StopTrainingAfterNBatches, evaluate_greedy
from sb3_hindsight.experiments.config import model_arguments, resolve_run_config
from sb3_hindsight.experiments.training import build_model

#: the repository root (its ``zoo_configs`` and ``benchmarks/results``)
ROOT = Path(__file__).resolve().parents[3]

MIB = 2**20
ENVS = {"Ms. Pac-man": "sb3_hindsight/MsPacmanGoal-v0", "FetchPush": "sb3_hindsight/FetchPushDiscrete-v0"}
#: (batch size, max_active_goals of the thesis's Table 4.2)
SETTINGS = ((16, 3), (2, 8))
#: sub-envs of the timed evaluation (extrapolated to the protocol's episodes)
EVAL_PROBE_EPISODES = {"Ms. Pac-man": 24, "FetchPush": 32}


# ------------------------------------------------------------------------------------------------ measuring
def _proc_kib(field: str, path: str = "/proc/self/status") -> int:
    """:return: the KiB of ``field`` in a ``/proc`` file (``VmRSS`` of this process; ``MemTotal`` of ``/proc/meminfo``)"""
    with open(path) as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    raise KeyError(field)


def _reset_peak_rss() -> bool:
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")  # reset VmHWM to the current RSS
        return True
    except OSError:
        return False


def _torch_peak_bytes(prof: Any) -> int:
    """Highest 'Total Allocated' of the profiler's CPU memory events (counted from the profile's start)."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "trace.json"
        prof.export_chrome_trace(str(path))
        events = json.loads(path.read_text())["traceEvents"]
    totals = [e["args"]["Total Allocated"] for e in events if e.get("name") == "[memory]" and "args" in e]
    return max([0, *totals])


class Probe(BaseCallback):
    """Times every batch of ``learn`` (collection, prepare, update) and measures the memory of one batch."""

    def __init__(self, warmup: int, repeats: int) -> None:
        super().__init__()
        self.warmup, self.repeats = warmup, repeats
        self.rows: list[dict[str, float]] = []
        self.memory: dict[str, float] = {}
        self._row: dict[str, float] = {}
        self._batch_start = self._collect_start = 0.0

    # The batch being collected is number ``model._n_updates`` (0-based); the last one is the memory batch.
    def _phase(self) -> str:
        index = self.model._n_updates
        if index < self.warmup:
            return "warmup"
        return "time" if index < self.warmup + self.repeats else "memory"

    def _init_callback(self) -> None:
        model = self.model
        prepare, update = model.prepare_batch, model._update

        def timed_prepare():
            if self._phase() == "memory":
                self._rss_reset = _reset_peak_rss()
                self._rss_before = _proc_kib("VmRSS")
                tracemalloc.start()
                data = prepare()
                self.memory["prepare_peak_mib"] = tracemalloc.get_traced_memory()[1] / MIB
                tracemalloc.stop()
            else:
                start = time.perf_counter()
                data = prepare()
                self._row["prepare"] = time.perf_counter() - start
            self._describe(data)
            return data

        def timed_update(data):
            if self._phase() == "memory":
                with profile(activities=[ProfilerActivity.CPU], profile_memory=True) as prof:
                    stats = update(data)
                self.memory["update_peak_mib"] = _torch_peak_bytes(prof) / MIB
                if self._rss_reset:
                    self.memory["rss_peak_growth_mib"] = (_proc_kib("VmHWM") - self._rss_before) / 1024
                self.memory.update({k: self._row[k] for k in ("n_goals", "rows", "batch_obs_mib")})
            else:
                start = time.perf_counter()
                stats = update(data)
                self._row["update"] = time.perf_counter() - start
            assert np.isfinite(stats["policy_loss"])
            return stats

        model.prepare_batch, model._update = timed_prepare, timed_update

    def _describe(self, data: Any) -> None:
        n_episodes, horizon = data.actions.shape
        n_goals = int(data.goals.shape[0])
        evaluated = n_goals + 1 if self.model.hindsight else 1  # HPG also evaluates the original goal
        self._row["n_goals"] = n_goals
        self._row["rows"] = n_episodes * evaluated * horizon
        self._row["batch_obs_mib"] = sum(t.numel() * t.element_size() for t in data.observations.values()) / MIB

    def _on_rollout_start(self) -> None:
        self._batch_start = self._collect_start = time.perf_counter()

    def _on_rollout_end(self) -> None:
        self._row["collect"] = time.perf_counter() - self._collect_start

    def _on_step(self) -> bool:
        return True

    def on_batch_end(self) -> None:
        index = self.model._n_updates - 1  # the batch that has just been trained
        if self.warmup <= index < self.warmup + self.repeats:
            self.rows.append({**self._row, "total": time.perf_counter() - self._batch_start})
        self._row = {}


class EndOfBatch(BaseCallback):
    """Closes the previous batch's timing when the next collection starts (after ``train``)."""

    def __init__(self, probe: Probe) -> None:
        super().__init__()
        self.probe = probe

    def _on_rollout_start(self) -> None:
        if self.model._n_updates > 0:
            self.probe.on_batch_end()

    def _on_step(self) -> bool:
        return True


def build(algo: str, env_id: str, batch_size: int, seed: int = 0) -> tuple[Any, Any]:
    algo_class = sb3_hindsight.ALGOS[algo]
    config = resolve_run_config(
        algo,
        env_id,
        seed=seed,
        batch_size=batch_size,
        conf_file=ROOT / "zoo_configs" / f"{algo}.yml",
        allowed_args=model_arguments(algo_class),
    )
    env = make_goal_vec_env(env_id, n_envs=1, seed=seed, env_kwargs=config.env_kwargs)
    return build_model(config, env), config


def measure_batches(algo: str, env_id: str, batch_size: int, max_goals: int, warmup: int, repeats: int) -> dict[str, Any]:
    model, config = build(algo, env_id, batch_size)
    if algo == "hpg":
        assert model.max_active_goals == max_goals, (model.max_active_goals, max_goals)
    probe = Probe(warmup, repeats)
    stop = StopTrainingAfterNBatches(warmup + repeats + 1)
    # EndOfBatch first: it closes batch k before the probe opens batch k + 1.
    model.learn(total_timesteps=2**62, callback=CallbackList([EndOfBatch(probe), probe, stop]))
    assert model._n_updates == warmup + repeats + 1 and len(probe.rows) == repeats
    median = {key: statistics.median(row[key] for row in probe.rows) for key in probe.rows[0]}
    result = {
        "algo": algo.upper(),
        "batch_size": batch_size,
        "max_active_goals": model.max_active_goals,
        "learning_rate": config.hyperparams["learning_rate"],
        "repeats": repeats,
        "seconds": {key: median[key] for key in ("collect", "prepare", "update", "total")},
        "n_goals_median": median["n_goals"],
        "rows_median": median["rows"],
        "batch_obs_mib": median["batch_obs_mib"],
        "memory": probe.memory,
        "per_batch": probe.rows,
        "model": model,
        "n_batches_definitive": config.n_batches,
        "eval_freq_definitive": config.eval_freq,
        "n_eval_episodes": config.n_eval_episodes,
    }
    return result


def measure_evaluation(model: Any, env_id: str, n_episodes: int, env_kwargs: dict[str, Any]) -> dict[str, float]:
    env = make_goal_vec_env(env_id, n_envs=n_episodes, seed=12345, env_kwargs=env_kwargs)
    evaluate_greedy(model, env)  # warm-up
    times = []
    for _ in range(2):
        start = time.perf_counter()
        evaluate_greedy(model, env)
        times.append(time.perf_counter() - start)
    env.close()
    return {"episodes": n_episodes, "seconds": min(times), "rss_per_env_mib": rss_per_env(env_id, n_episodes, env_kwargs)}


_RSS_PER_ENV = """
import json, sys
from sb3_hindsight.envs import make_goal_vec_env
import numpy as np
def rss():
    return next(int(l.split()[1]) for l in open("/proc/self/status") if l.startswith("VmRSS:"))
env_id, n, kwargs = sys.argv[1], int(sys.argv[2]), json.loads(sys.argv[3])
make_goal_vec_env(env_id, n_envs=1, seed=0, env_kwargs=kwargs).reset()  # imports, ROM / model files
before = rss()
env = make_goal_vec_env(env_id, n_envs=n, seed=0, env_kwargs=kwargs)
env.reset()
for _ in range(5):
    env.step(np.array([env.action_space.sample() for _ in range(n)]))
print((rss() - before) / 1024 / n)
"""


def rss_per_env(env_id: str, n_envs: int, env_kwargs: dict[str, Any]) -> float:
    """MiB of resident memory per evaluation sub-env, measured in a fresh process (no reused heap)."""
    command = [sys.executable, "-c", _RSS_PER_ENV, env_id, str(n_envs), json.dumps(env_kwargs)]
    out = subprocess.run(command, capture_output=True, text=True, check=True, timeout=300)
    return float(out.stdout.strip().splitlines()[-1])


def measure_env_steps(env_id: str, env_kwargs: dict[str, Any], n_steps: int = 300) -> float:
    """Milliseconds per step of one sub-env with random actions (no policy): the floor of ``collect``."""
    env = make_goal_vec_env(env_id, n_envs=1, seed=0, env_kwargs=env_kwargs)
    env.reset()
    env.action_space.seed(0)
    actions = [np.array([env.action_space.sample()]) for _ in range(n_steps)]
    start = time.perf_counter()
    for action in actions:
        env.step(action)
    seconds = time.perf_counter() - start
    env.close()
    return 1e3 * seconds / n_steps


def machine() -> dict[str, Any]:
    try:
        cpu = next(line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name"))
    except (OSError, StopIteration):
        cpu = platform.processor()
    try:
        memory_gib = _proc_kib("MemTotal", "/proc/meminfo") / 2**20
    except (OSError, KeyError):
        memory_gib = None
    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "memory_gib": memory_gib,
        "torch_threads": th.get_num_threads(),
        "device": "cpu",
        "load_average": os.getloadavg(),
        "platform": platform.platform(),
        "python": platform.python_version(),
        "versions": {**package_versions(), **_extra_versions()},
    }


def _extra_versions() -> dict[str, str]:
    from importlib import metadata

    versions = {}
    for name in ("ale-py", "mujoco", "gymnasium-robotics"):
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


# ------------------------------------------------------------------------------------------------ main
def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=None, help="timed batches (default: 4 at batch size 16, 15 at 2)")
    parser.add_argument("--warmup", type=int, default=2, help="untimed batches first")
    parser.add_argument("--quick", action="store_true", help="2 timed batches per setting, no evaluation probe")
    parser.add_argument("--no-gcpg", action="store_true", help="skip the GCPG reference rows")
    parser.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "large_envs"))
    args = parser.parse_args()
    th.set_num_threads(1)
    start = time.time()
    result: dict[str, Any] = {"machine": machine(), "command": " ".join(["python", *sys.argv]), "cases": []}
    print(json.dumps({k: v for k, v in result["machine"].items() if k != "versions"}), flush=True)
    algos = ["hpg"] if args.no_gcpg else ["hpg", "gcpg"]
    header = (
        f"{'env':<12} {'algo':<5} {'bs':>3} {'maxG':>5} {'G':>5} {'rows':>7} {'collect s':>9} {'prepare ms':>10} "
        f"{'update ms':>9} {'total s':>8} {'upd peak MiB':>12} {'prep MiB':>8} {'RSS+ MiB':>8} {'obs MiB':>7}"
    )
    lines = [header]
    print(header, flush=True)
    for label, env_id in ENVS.items():
        for batch_size, max_goals in SETTINGS:
            for algo in algos:
                repeats = args.repeats or (2 if args.quick else (4 if batch_size == 16 else 15))
                if algo == "gcpg":
                    repeats = max(2, repeats // 2)
                case = measure_batches(algo, env_id, batch_size, max_goals, args.warmup, repeats)
                model = case.pop("model")
                case["env"], case["env_id"] = label, env_id
                if not args.quick and algo == "hpg" and batch_size == 2:
                    env_kwargs = resolve_run_config(algo, env_id, conf_file=ROOT / "zoo_configs" / "hpg.yml").env_kwargs
                    probe = measure_evaluation(model, env_id, EVAL_PROBE_EPISODES[label], env_kwargs)
                    result.setdefault("evaluation", {})[label] = probe
                    probe["env_step_ms"] = measure_env_steps(env_id, env_kwargs)
                    print(
                        f"  {label}: greedy evaluation of {probe['episodes']} episodes {probe['seconds']:.2f} s, "
                        f"{probe['rss_per_env_mib']:.1f} MiB RSS per sub-env; env step alone "
                        f"{probe['env_step_ms']:.2f} ms",
                        flush=True,
                    )
                result["cases"].append(case)
                s, m = case["seconds"], case["memory"]
                line = (
                    f"{label:<12} {case['algo']:<5} {batch_size:>3} {case['max_active_goals'] or '-':>5} "
                    f"{case['n_goals_median']:>5.0f} {case['rows_median']:>7.0f} {s['collect']:>9.3f} "
                    f"{1e3 * s['prepare']:>10.1f} {1e3 * s['update']:>9.1f} {s['total']:>8.3f} "
                    f"{m.get('update_peak_mib', float('nan')):>12.1f} {m.get('prepare_peak_mib', float('nan')):>8.1f} "
                    f"{m.get('rss_peak_growth_mib', float('nan')):>8.1f} {case['batch_obs_mib']:>7.2f}"
                )
                lines.append(line)
                print(line, flush=True)
    result["projected_run_hours"] = projections(result)
    for line in result["projected_run_hours"]["lines"]:
        print(line)
    result["table"] = lines
    result["wall_seconds"] = time.time() - start
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "large_envs.json").write_text(json.dumps(result, indent=1))
    print(f"wrote {out / 'large_envs.json'} ({result['wall_seconds']:.0f} s)")


def projections(result: dict[str, Any]) -> dict[str, Any]:
    """CPU wall time of one definitive run: batches x seconds per batch + evaluations x evaluation time."""
    out: dict[str, Any] = {"lines": []}
    evaluation = result.get("evaluation", {})
    for case in result["cases"]:
        if case["env"] not in evaluation:
            continue
        probe = evaluation[case["env"]]
        n_evals = case["n_batches_definitive"] // case["eval_freq_definitive"] + 1
        eval_seconds = probe["seconds"] * case["n_eval_episodes"] / probe["episodes"]
        train_hours = case["n_batches_definitive"] * case["seconds"]["total"] / 3600
        eval_hours = n_evals * eval_seconds / 3600
        key = f"{case['env']} {case['algo']} bs{case['batch_size']}"
        out[key] = {"train": train_hours, "evaluation": eval_hours, "total": train_hours + eval_hours}
        out["lines"].append(
            f"projected definitive run, {key}: {train_hours:.1f} h training ({case['n_batches_definitive']} batches) + "
            f"{eval_hours:.1f} h evaluation ({n_evals} x {case['n_eval_episodes']} episodes) on 1 CPU thread"
        )
    out["eval_rss_per_env_mib"] = {label: probe["rss_per_env_mib"] for label, probe in evaluation.items()}
    return out


if __name__ == "__main__":
    main()
