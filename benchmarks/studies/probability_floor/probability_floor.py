"""Why HPG+B collapses without the original code's probability floor (an experiment, not a test).

Trains HPG+B on one env and seed twice, with the exact ``log pi`` (``probability_floor=0``, the default) and with the
original HPG code's ``log(pi + 1e-12)``, and records for every training batch, before its update:

- ``ruled_out``: the fraction of (episode, hindsight goal, action) terms whose action the goal's policy gives a
  probability below 1e-12 (exact log-probability below log 1e-12);
- ``negative``: the fraction of terms whose factor ``Psi = sum_t' w r - w b`` is negative;
- ``entropy``: the policy's mean entropy on the episodes' own goals; ``train_return``: the batch's mean return;
- ``surrogate``: the policy loss (its gradient is the estimate).

Without the floor the exact gradient of ``log pi`` does not vanish for a ruled-out action, so a negative factor
keeps pushing it down and the surrogate diverges. Prints the means over tenths of training and writes
``<out>/probability_floor_<env>.csv`` and ``.txt``.

Usage::

    python benchmarks/studies/probability_floor/probability_floor.py --env sb3_hindsight/EmptyRoom-v0 --n-batches 2200 \\
        --seed 0 --learning-rate 1e-3 --baseline-learning-rate 1e-5 --out benchmarks/results/probability_floor
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import pandas as pd
import torch as th

from sb3_hindsight import HPG
from sb3_hindsight.common import hindsight
from sb3_hindsight.common.episode_buffer import HindsightData
from sb3_hindsight.common.metadata import run_metadata, to_json
from sb3_hindsight.evaluation import StopTrainingAfterNBatches

RULED_OUT = math.log(1e-12)


class RecordingHPG(HPG):
    """HPG that records the statistics above for every batch before updating on it."""

    records: list[dict[str, float]]

    def _update(self, data: HindsightData) -> dict[str, float]:
        n_episodes, n_goals = data.actions.shape[0], data.goals.shape[0]
        goals = th.cat([data.goals.unsqueeze(0).expand(n_episodes, -1, -1), data.desired_goals.unsqueeze(1)], dim=1)
        with th.no_grad():
            logits = self.policy.actor.forward_goals(self.policy.preprocess(data.states), goals)
            exact = th.log_softmax(logits, dim=-1)
            index = data.actions.long().reshape(n_episodes, 1, -1, 1).expand(*exact.shape[:-1], 1)
            exact_taken = exact.gather(-1, index).squeeze(-1)
            used = self.policy.goal_log_probs(data.states, goals, data.actions)
            weights = hindsight.hindsight_weights(used[:, :n_goals], used[:, n_goals], data.action_mask)
            values = self.policy.critic_values(data.states, goals[:, :n_goals])[..., 0]
            factors = hindsight.hpg_return_term(weights, data.goal_rewards, data.goal_alive, values)
            alive, mask = data.goal_alive, data.action_mask
            n_alive = alive.sum().clamp(min=1)
            entropy = -(exact[:, n_goals].exp() * exact[:, n_goals]).sum(-1)
            record = {
                "ruled_out": float(((exact_taken[:, :n_goals] < RULED_OUT) & alive).sum() / n_alive),
                "negative": float(((factors < 0) & alive).sum() / n_alive),
                "entropy": float((entropy * mask).sum() / mask.sum()),
                "train_return": float(data.rewards.sum() / n_episodes),
            }
        stats = super()._update(data)
        record["surrogate"] = stats["policy_loss"]
        self.records.append(record)
        return stats


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="sb3_hindsight/EmptyRoom-v0")
    parser.add_argument("--n-batches", type=int, default=2200)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--learning-rate", type=float, default=1e-3)
    parser.add_argument("--baseline-learning-rate", type=float, default=1e-5)
    parser.add_argument("--out", default="benchmarks/results/probability_floor")
    args = parser.parse_args()
    th.set_num_threads(1)
    frames = []
    for floor in (0.0, 1e-12):
        model = RecordingHPG(
            "MultiInputPolicy",
            args.env,
            batch_size=2,
            learning_rate=args.learning_rate,
            baseline=True,
            baseline_learning_rate=args.baseline_learning_rate,
            max_active_goals=8,
            policy_kwargs=dict(net_arch=[256, 256], activation_fn=th.nn.Tanh, probability_floor=floor),
            seed=args.seed,
        )
        model.records = []
        model.learn(total_timesteps=10**9, callback=StopTrainingAfterNBatches(args.n_batches))
        frame = pd.DataFrame(model.records)
        frame.insert(0, "probability_floor", floor)
        frame.insert(1, "batch", range(1, len(frame) + 1))
        frames.append(frame)
    records = pd.concat(frames, ignore_index=True)
    tenth = (records["batch"] - 1) * 10 // args.n_batches
    summary = records.groupby(["probability_floor", tenth.rename("tenth of training")]).mean().drop(columns="batch")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    stem = out / f"probability_floor_{args.env.split('/')[-1]}"
    records.to_csv(stem.with_suffix(".csv"), index=False)
    config = {**vars(args), "algo": "hpg", "baseline": True, "batch_size": 2, "max_active_goals": 8}
    text = f"{summary.round(3).to_string()}\n\nmetadata: {to_json(run_metadata(config, args.seed))}\n"
    stem.with_suffix(".txt").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
