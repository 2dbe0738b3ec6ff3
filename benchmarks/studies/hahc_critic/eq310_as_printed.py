"""HAHC's Monte-Carlo critic with eq. 3.10 as the thesis prints it (an experiment, not a package option).

The package's HAHC_MC (:func:`sb3_hindsight.common.hindsight.hindsight_value_targets`) normalises each reward's ratio
over the episodes and gives every episode its own target. Eq. 3.10 as printed is one estimate per (goal, time step),
shared by the episodes, whose denominator sums the ratios over the remaining steps as well as over the episodes::

    target[g, u] = sum_i sum_{j >= u} r[i, g, j] rho[i, g, u, j]  /  sum_i sum_{j >= u} rho[i, g, u, j]

with ``rho[i, g, u, j] = prod_{m=u+1}^{j} pi(a_m|s_m,g) / pi(a_m|s_m,g_i)`` and both sums over the steps of the
relabelled episodes (an episode counts from the step ``u`` it reaches). On-policy it is the batch's return from
``u`` divided by its number of remaining steps. This script trains that variant with the runner's protocol into a
results folder (resumable; label ``HAHC_MC-floor-as-printed``), so ``sb3-hindsight report`` shows it beside the
package's rows. The runner builds its models from ``sb3_hindsight.ALGOS``: the script registers its subclass there
under a name of its own, ``hahc_as_printed`` (the committed runs' ``algo``), and replaces nothing of the package.

Usage (the runs in benchmarks/results/search/bitflip16-floor)::

    python benchmarks/studies/hahc_critic/eq310_as_printed.py -f benchmarks/results/search/bitflip16-floor --seeds 0 1 \\
        --critic-rates 1e-4 1e-5 1e-6
"""

from __future__ import annotations

import argparse
from typing import Any

import torch as th

import sb3_hindsight
from sb3_hindsight import HAHC
from sb3_hindsight.common import hindsight
from sb3_hindsight.common.episode_buffer import HindsightData
from sb3_hindsight.experiments.config import default_config_file, parse_hyperparams, resolve_run_config
from sb3_hindsight.experiments.scheduling import print_dry_run
from sb3_hindsight.experiments.storage import run_dir_for
from sb3_hindsight.experiments.training import run_single

#: its name in ``sb3_hindsight.ALGOS``
ALGO = "hahc_as_printed"
#: ``--hyperparams`` item of the ``-floor`` rows: the thesis's networks and init with the original HPG code's
#: probability floor (the runs' setting)
FLOOR_POLICY = (
    "policy_kwargs=dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal', probability_floor=1e-12)"
)


def printed_eq310_targets(
    log_probs: th.Tensor, original_log_probs: th.Tensor, action_mask: th.Tensor, rewards: th.Tensor, alive: th.Tensor
) -> th.Tensor:
    """
    Eq. 3.10 as printed, batched: ``[E, G, T]`` targets, the same for every episode alive at ``(g, u)``.

    :param log_probs: ``[E, G, T]`` log-probabilities under the goals.
    :param original_log_probs: ``[E, T]`` under the episodes' own goals.
    :param action_mask: ``[E, T]`` real actions.
    :param rewards: ``[E, G, T]`` relabelled rewards (non-negative).
    :param alive: ``[E, G, T]`` steps of the relabelled episodes.
    """
    horizon = log_probs.shape[-1]
    log_rho_cum = hindsight.log_ratio_cumsum(log_probs, original_log_probs, action_mask)
    log_rho = log_rho_cum.unsqueeze(2) - log_rho_cum.unsqueeze(3)  # [E, G, U, J]: prod over a_{u+1} .. a_j
    later = th.ones(horizon, horizon, dtype=th.bool, device=log_probs.device).triu()
    counted = later & alive.unsqueeze(2) & alive.unsqueeze(3)
    log_rho = log_rho.masked_fill(~counted, float("-inf"))
    log_denominator = th.logsumexp(log_rho, dim=(0, 3))  # [G, U], sums over episodes and remaining steps
    log_numerator = th.logsumexp(log_rho + th.log(rewards.clamp(min=0.0)).unsqueeze(2), dim=(0, 3))
    shared = th.nan_to_num(th.exp(log_numerator - log_denominator), nan=0.0)
    return (shared.unsqueeze(0) * alive).detach()


class PrintedEq310HAHC(HAHC):
    """HAHC with the Monte-Carlo critic regressed on :func:`printed_eq310_targets` (it overrides ``HAHC._critic_loss``)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        if not callable(getattr(HAHC, "_critic_loss", None)):  # else this class would train the package's critic
            raise TypeError("HAHC has no _critic_loss any more: PrintedEq310HAHC must override its new critic hook.")
        super().__init__(*args, **kwargs)

    def _critic_loss(
        self,
        data: HindsightData,
        critic_out: th.Tensor,
        rewards: th.Tensor,
        alive: th.Tensor,
        bootstrap: th.Tensor | None,
        log_probs: th.Tensor,
        probs: th.Tensor | None,
    ) -> tuple[th.Tensor, th.Tensor, th.Tensor]:
        assert self.critic == "mc", "eq. 3.10 is the Monte-Carlo critic's"
        assert bootstrap is None, "eq. 3.10 as printed has no bootstrap: run it with bootstrap_cut_short=False"
        targets = printed_eq310_targets(log_probs, log_probs[:, -1], data.action_mask, rewards, alive)
        return critic_out[:, :, :-1, 0], targets, alive


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("-f", "--folder", required=True, help="results folder")
    parser.add_argument("--env", default="sb3_hindsight/BitFlipping16-v0")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    parser.add_argument("--critic-rates", type=float, nargs="+", default=[1e-4, 1e-5, 1e-6])
    parser.add_argument("--learning-rate", type=float, default=1e-4)
    parser.add_argument("--dry-run", action="store_true", help="list the runs that are not finished and train nothing")
    args = parser.parse_args()

    sb3_hindsight.ALGOS[ALGO] = PrintedEq310HAHC  # a name of its own in the registry the runner builds models from
    configs = []
    for critic_rate in args.critic_rates:
        for seed in args.seeds:
            hyperparams = parse_hyperparams(["critic=mc", FLOOR_POLICY, f"learning_rate={args.learning_rate}"])
            hyperparams["critic_learning_rate"] = critic_rate
            config = resolve_run_config(
                ALGO,
                args.env,
                seed=seed,
                conf_file=default_config_file("hahc"),
                hyperparams=hyperparams,
                label="HAHC_MC-floor-as-printed",
            )
            configs.append((critic_rate, config))
    if args.dry_run:
        print_dry_run([run_dir_for(config, args.folder) for _, config in configs], "eq310_as_printed.py")
        return
    for critic_rate, config in configs:
        run_dir, summary, trained = run_single(config, args.folder)
        note = "" if trained else " (finished before)"
        print(f"critic {critic_rate:g} seed {config.seed}: {summary['average_performance']:.3f}{note} -> {run_dir}")


if __name__ == "__main__":
    main()
