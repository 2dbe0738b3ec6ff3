"""Does a numerical detail of the original HPG code change HPG on bit flipping 8? (an experiment, not a test)

The original TensorFlow code adds 1e-12 to every per-decision importance ratio before normalising over the
episodes, and adds 1e-12 to every action probability before taking its log. The package follows the thesis
(exact masked softmax, exact log-softmax). This script trains HPG through the CLI with either detail patched in
and prints each run's average performance, for comparison with the same seeds of the committed definitive runs
(``benchmarks/results/definitive/bitflip8``). Results go under ``--out`` (default: a folder in /tmp).

Usage::

    python benchmarks/original_code_details.py --detail ratio_epsilon --seeds 0 1 2 3
    python benchmarks/original_code_details.py --detail both --seeds 0 1 2 3
"""

from __future__ import annotations

import argparse
import math
import tempfile

import torch as th

import sb3_hindsight.common.hindsight as hindsight
from sb3_hindsight.common.policies import GoalConditionedPolicy
from sb3_hindsight.experiments.cli import main as cli

EPSILON = 1e-12


def normalized_weights_with_epsilon(log_rho: th.Tensor, action_mask: th.Tensor) -> th.Tensor:
    """``(rho + eps) / sum_j (rho_j + eps)`` over the episodes, padded slots holding ``rho = 0`` (the original)."""
    masked = log_rho.masked_fill(~action_mask.unsqueeze(1).expand_as(log_rho), float("-inf"))
    return th.softmax(th.logaddexp(masked, th.full_like(masked, math.log(EPSILON))), dim=0)


def goal_log_probs_with_floor(self, obs, goals, actions, action_mask=None):  # noqa: ANN001, ANN201
    """``log(pi + eps)`` of the taken actions, every (episode, goal, step) (the original's probability floor)."""
    log_probs = th.log(th.softmax(self.actor.forward_goals(self.preprocess(obs), goals), dim=-1) + EPSILON)
    index = actions.long().reshape(actions.shape[0], 1, actions.shape[1], 1).expand(*log_probs.shape[:-1], 1)
    return log_probs.gather(-1, index).squeeze(-1)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--detail", choices=["ratio_epsilon", "probability_floor", "both"], required=True)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3])
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    if args.detail in ("ratio_epsilon", "both"):
        hindsight.normalized_weights = normalized_weights_with_epsilon
    if args.detail in ("probability_floor", "both"):
        GoalConditionedPolicy.goal_log_probs = goal_log_probs_with_floor  # type: ignore[method-assign]
    out = args.out or tempfile.mkdtemp(prefix=f"hpg-{args.detail}-")
    for seed in args.seeds:
        cli(["train", "--algo", "hpg", "--env", "sb3_hindsight/BitFlipping8-v0", "--seed", str(seed), "-f", out])


if __name__ == "__main__":
    main()
