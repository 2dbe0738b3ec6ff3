"""Does the original HPG code's ratio epsilon change HPG or HPG+B? (an experiment, not a test)

The original TensorFlow code adds 1e-12 to every per-decision importance ratio before normalising over the
episodes, and adds 1e-12 to every action probability before taking its log. The package computes the exact
masked softmax by default, and has the probability floor as an option (``policy_kwargs`` ``probability_floor``,
see :class:`~sb3_hindsight.common.policies.GoalConditionedPolicy`). This script patches the ratio epsilon in,
trains HPG through the CLI and prints each run's average performance, for comparison with the same seeds of the
committed definitive runs (``benchmarks/results/definitive/<env>``). Arguments after ``--`` go to
``sb3-hindsight train`` unchanged (the hyperparameters of the definitive run to compare with, or the floor). Results
go under ``--out`` (default: a folder in /tmp).

Usage::

    python benchmarks/original_code_details.py --seeds 0 1 2 3
    python benchmarks/original_code_details.py --seeds 0 1 2 3 --env sb3_hindsight/EmptyRoom-v0 -- \\
        --hyperparams baseline=True learning_rate=1e-3 baseline_learning_rate=1e-5
"""

from __future__ import annotations

import argparse
import math
import tempfile

import torch as th

import sb3_hindsight.common.hindsight as hindsight
from sb3_hindsight.experiments.cli import main as cli

EPSILON = 1e-12


def normalized_weights_with_epsilon(log_rho: th.Tensor, action_mask: th.Tensor) -> th.Tensor:
    """``(rho + eps) / sum_j (rho_j + eps)`` over the episodes, padded slots holding ``rho = 0`` (the original)."""
    masked = log_rho.masked_fill(~action_mask.unsqueeze(1).expand_as(log_rho), float("-inf"))
    return th.softmax(th.logaddexp(masked, th.full_like(masked, math.log(EPSILON))), dim=0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3])
    parser.add_argument("--env", default="sb3_hindsight/BitFlipping8-v0")
    parser.add_argument("--out", default=None)
    parser.add_argument("train_args", nargs="*", help="after --: more arguments of sb3-hindsight train")
    args = parser.parse_args()
    hindsight.normalized_weights = normalized_weights_with_epsilon
    out = args.out or tempfile.mkdtemp(prefix="hpg-ratio-epsilon-")
    for seed in args.seeds:
        cli(["train", "--algo", "hpg", "--env", args.env, "--seed", str(seed), "-f", out, *args.train_args])


if __name__ == "__main__":
    main()
