"""
Where the hindsight weights of four rooms' goals go: for a trained HPPO model, one large batch collected by its
policy, and for every (episode, hindsight goal) pair, where the goal lies from the episode's start (same room,
adjacent room, far room, door), whether the episode reached it, and the share of the goal's weight (summed over
steps and normalised over the batch's episodes, as the update uses it) that the episode carries.

Usage::

    python benchmarks/studies/hppo/far_goal_weights.py MODEL.zip [MODEL.zip ...] --episodes 400 \
        --out benchmarks/results/hppo/far_goal_weights.json
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import torch as th

from sb3_hindsight import HPPO
from sb3_hindsight.common.metadata import run_metadata, to_json
from sb3_hindsight.envs import make_goal_vec_env
from sb3_hindsight.envs.grid_world import GOAL_GROUPS, four_rooms_layout, goal_groups

ENV_ID = "sb3_hindsight/FourRooms-v0"


def flat_cells(layout, coords: np.ndarray) -> np.ndarray:
    """:return: the flat cell index of each ``(row, col)`` row of ``coords``"""
    return np.array([layout.cell_index(int(row), int(col)) for row, col in np.rint(coords)], dtype=np.int64)


def weight_shares(model_path: Path, episodes: int, seed: int) -> dict[str, dict[str, float]]:
    """:return: per goal group: pairs, the share reached, and the share of the goals' weight (all / reaching pairs)"""
    env = make_goal_vec_env(ENV_ID, n_envs=1, seed=seed)
    # every achieved goal of the batch, and one batch of ``episodes`` episodes
    model = HPPO.load(model_path, env=env, device="cpu", custom_objects={"batch_size": episodes, "n_batch_goals": None})
    th.manual_seed(seed)
    _, callback = model._setup_learn(10**9)
    callback.on_training_start(locals(), globals())
    model.collect_rollouts(model.env, callback, model.rollout_buffer, 0)
    data = model.prepare_batch()
    rollout = model.rollout_tensors(data)
    n_goals = data.goals.shape[0]
    layout = four_rooms_layout()
    starts = flat_cells(layout, data.observations["achieved_goal"][:, 0].numpy())
    goals = flat_cells(layout, data.goals.numpy())
    weights = rollout["weights"][:, :n_goals].sum(-1).numpy()  # [E, G]
    shares = weights / np.maximum(weights.sum(0, keepdims=True), 1e-300)  # each goal's weight over the episodes
    reached = data.goal_rewards.numpy().any(-1) if data.goal_rewards.numel() else np.zeros_like(weights, dtype=bool)
    groups = goal_groups(layout, np.repeat(starts, n_goals), np.tile(goals, len(starts))).reshape(len(starts), n_goals)
    out = {}
    for group in GOAL_GROUPS:
        pairs = groups == group
        out[group] = {
            "pairs": int(pairs.sum()),
            "reached": float(reached[pairs].mean()) if pairs.any() else 0.0,
            "weight_share": float(shares[pairs].sum() / n_goals),
            "weight_share_of_reaching_pairs": float(shares[pairs & reached].sum() / n_goals),
        }
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("models", nargs="+", type=Path, help="model.zip files of HPPO runs on four rooms")
    parser.add_argument("--episodes", type=int, default=400, help="episodes of the batch")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    results = {str(path): weight_shares(path, args.episodes, args.seed) for path in args.models}
    print("| model | goal group | pairs | reached | weight share | of which reaching pairs |")
    print("|---|---|---|---|---|---|")
    for path, groups in results.items():
        for group, row in groups.items():
            print(
                f"| {Path(path).parent.name} | {group} | {row['pairs']} | {row['reached']:.3f} | {row['weight_share']:.3f} "
                f"| {row['weight_share_of_reaching_pairs']:.3f} |"
            )
    meta = run_metadata({"env_id": ENV_ID, "episodes": args.episodes}, args.seed)
    args.out.write_text(to_json({**meta, "models": results}))


if __name__ == "__main__":
    main()
