"""benchmarks/studies/episode_ends/episode_ends.py: each variant is paired by seed with the thesis's rule at its own rates
only."""

from pathlib import Path

import numpy as np
import pytest

from sb3_hindsight.experiments.report import Run
from tests.scripts import load_benchmark_script


@pytest.fixture(scope="module")
def script():
    return load_benchmark_script("studies/episode_ends/episode_ends.py")


def _run(label: str, seed: int, score: float, critic_lr: float = 1e-5, **options: bool) -> Run:
    hyperparams = {"critic": "mc", "learning_rate": 5e-4, "critic_learning_rate": critic_lr, "batch_size": 2, **options}
    return Run(
        path=Path(f"{label}/{seed}"),
        config={"algo": "hac", "env_id": "E", "hyperparams": hyperparams},
        seed=seed,
        label=label,
        env_id="E",
        batch_size=2,
        setting="x",
        batches=np.arange(2),
        returns=np.full((2, 3), score),
        successes=np.zeros((0, 0)),
    )


def test_variants_pair_with_the_rule_at_the_same_rates_and_seeds(script):
    rules = [
        _run("HAC_MC", 0, 1.0),
        _run("HAC_MC", 1, 2.0),
        _run("HAC_MC", 2, 9.0, critic_lr=1e-6),  # another rate: not the variant's rule
        _run("HAC_MC", 3, 9.0, bootstrap_cut_short=True),  # not the thesis's rule
    ]
    ends = [
        _run("HAC_MC-bootstrap", 0, 1.5, bootstrap_cut_short=True),
        _run("HAC_MC-bootstrap", 1, 1.5, bootstrap_cut_short=True),
        _run("HAC_MC-bootstrap", 2, 1.5, bootstrap_cut_short=True),
        _run("HAC_MC-bootstrap", 3, 1.5, bootstrap_cut_short=True),
        _run("HAC_MC-pursued", 0, 1.0, include_pursued_goals=True),
    ]
    rows = {(r["row"], r["variant"]): r for r in script.paired_rows(ends, rules)}
    assert sorted(rows) == [("HAC_MC", "bootstrap"), ("HAC_MC", "pursued")]
    bootstrap = rows["HAC_MC", "bootstrap"]
    assert bootstrap["seeds"] == [0, 1] and bootstrap["unpaired"] == [2, 3]
    np.testing.assert_allclose(bootstrap["rule"], [1.0, 2.0])
    np.testing.assert_allclose(bootstrap["variant_scores"] - bootstrap["rule"], [0.5, -0.5])
    assert rows["HAC_MC", "pursued"]["seeds"] == [0]


def test_a_variant_at_two_rates_is_refused(script):
    ends = [
        _run("HAC_MC-bootstrap", 0, 1.0, bootstrap_cut_short=True),
        _run("HAC_MC-bootstrap", 1, 1.0, critic_lr=1e-6, bootstrap_cut_short=True),
    ]
    with pytest.raises(ValueError, match="several rates"):
        script.paired_rows(ends, [])
