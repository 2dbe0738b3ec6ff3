"""Does the original HPG code's ratio epsilon change HPG or HPG+B? (an experiment, not a test)

The original TensorFlow code adds 1e-12 to every per-decision importance ratio before normalising over the
episodes, and adds 1e-12 to every action probability before taking its log. The package computes the exact
masked softmax by default, and has the probability floor as an option (``policy_kwargs`` ``probability_floor``,
see :class:`~sb3_hindsight.common.policies.GoalConditionedPolicy`). This script trains :class:`RatioEpsilonHPG`, HPG
with the ratio epsilon (registered in ``sb3_hindsight.ALGOS`` under a name of its own, ``hpg_ratio_epsilon``, so that
the runner trains it under the thesis protocol from ``zoo_configs/hpg.yml``), and prints each run's average
performance, for comparison with the same seeds of the committed definitive runs
(``benchmarks/results/definitive/<env>``). ``--hyperparams`` are those of the definitive run to compare with (or the
floor). Results go under ``--out`` (default: a folder in /tmp), label ``HPG-ratio-epsilon`` (``HPG+B-ratio-epsilon``).

Usage::

    python benchmarks/studies/probability_floor/original_code_details.py --seeds 0 1 2 3
    python benchmarks/studies/probability_floor/original_code_details.py --seeds 0 1 2 3 --env sb3_hindsight/EmptyRoom-v0 \\
        --hyperparams baseline=True learning_rate=1e-3 baseline_learning_rate=1e-5
"""

from __future__ import annotations

import argparse
import math
import tempfile

import torch as th

import sb3_hindsight
from sb3_hindsight import HPG
from sb3_hindsight.common import hindsight
from sb3_hindsight.common.episode_buffer import HindsightData
from sb3_hindsight.experiments.config import default_config_file, default_label, parse_hyperparams, resolve_run_config
from sb3_hindsight.experiments.training import run_single

EPSILON = 1e-12
#: its name in ``sb3_hindsight.ALGOS``
ALGO = "hpg_ratio_epsilon"


def normalized_weights_with_epsilon(log_rho: th.Tensor, action_mask: th.Tensor) -> th.Tensor:
    """``(rho + eps) / sum_j (rho_j + eps)`` over the episodes, padded slots holding ``rho = 0`` (the original)."""
    masked = log_rho.masked_fill(~action_mask.unsqueeze(1).expand_as(log_rho), float("-inf"))
    return th.softmax(th.logaddexp(masked, th.full_like(masked, math.log(EPSILON))), dim=0)


class RatioEpsilonHPG(HPG):
    """
    HPG's update (eq. 3.6, with the baseline of eq. 3.4-3.5 if any) with the weights of
    :func:`normalized_weights_with_epsilon`: the weighted per-decision estimator of the thesis's settings only.
    """

    def _update(self, data: HindsightData) -> dict[str, float]:
        if not (self.weighted and self.per_decision and self.importance_weights) or self.pursued_goal_weight > 0:
            raise ValueError("the ratio epsilon is for the weighted per-decision estimator without the pursued goals' term.")
        n_goals = data.goals.shape[0]
        goals = data.goals_per_episode()
        all_log_probs = self.policy.goal_log_probs(data.states, goals, data.actions, data.action_mask)
        log_probs = all_log_probs[:, :n_goals]
        log_rho = hindsight.log_ratio_cumsum(log_probs, all_log_probs[:, n_goals], data.action_mask)
        weights = normalized_weights_with_epsilon(log_rho, data.action_mask)
        stats, values = {}, None
        if self.baseline:
            with th.no_grad():
                values = self.policy.critic_values(data.states, goals[:, :n_goals])[..., 0]
            stats["baseline_loss"] = self._fit_baseline(data)
        returns = hindsight.hpg_return_term(weights, data.goal_rewards, data.goal_alive, values, self.gamma)
        loss = hindsight.policy_gradient_loss(log_probs, returns, data.goal_alive)
        stats["policy_loss"] = self._step(loss, self.policy.optimizer, "policy loss")
        return stats


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3])
    parser.add_argument("--env", default="sb3_hindsight/BitFlipping8-v0")
    parser.add_argument("--hyperparams", nargs="*", default=[], help="overrides of zoo_configs/hpg.yml, KEY=VALUE")
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    sb3_hindsight.ALGOS[ALGO] = RatioEpsilonHPG  # a name of its own in the registry the runner builds models from
    hyperparams = parse_hyperparams(args.hyperparams)
    label = f"{default_label('hpg', hyperparams)}-ratio-epsilon"
    out = args.out or tempfile.mkdtemp(prefix="hpg-ratio-epsilon-")
    for seed in args.seeds:
        config = resolve_run_config(
            ALGO, args.env, seed=seed, conf_file=default_config_file("hpg"), hyperparams=hyperparams, label=label
        )
        run_dir, summary, _ = run_single(config, out)
        print(f"{label} seed {seed}: {summary['average_performance']:.3f} -> {run_dir}", flush=True)


if __name__ == "__main__":
    main()
