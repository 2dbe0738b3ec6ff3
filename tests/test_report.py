"""The report: average performance, best settings, bootstrap bands and plots, on synthetic evaluations.npz files."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
import torch as th

th.set_num_threads(1)

scipy_stats = pytest.importorskip("scipy.stats")
pytest.importorskip("matplotlib")

from sb3_hindsight.evaluation import load_evaluations  # noqa: E402
from sb3_hindsight.experiments import report  # noqa: E402
from sb3_hindsight.experiments.config import RunConfig  # noqa: E402

ENV = "sb3_hindsight/BitFlipping8-v0"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def write_run(
    root: Path, config: RunConfig, curve: np.ndarray, n_episodes: int = 4, rng: np.random.Generator | None = None
) -> Path:
    """An evaluations.npz like GreedyEvalCallback's, with per-point episode returns averaging to ``curve``."""
    rng = rng or np.random.default_rng(0)
    noise = rng.normal(size=(len(curve), n_episodes))
    noise -= noise.mean(axis=1, keepdims=True)
    returns = curve[:, None] + noise
    run_dir = root / config.algo / config.run_name()
    run_dir.mkdir(parents=True)
    meta = {"config": config.to_dict(), "seed": config.seed, "label": config.display_label()}
    np.savez(
        run_dir / "evaluations.npz",
        timesteps=np.arange(len(curve)) * 10,
        results=returns,
        ep_lengths=np.full(returns.shape, 3),
        successes=returns > 0,
        batches=np.arange(len(curve)) * config.eval_freq,
        metadata=np.asarray(json.dumps(meta)),
    )
    return run_dir


def config(algo: str, lr: float, seed: int, batch_size: int = 2, **hyperparams) -> RunConfig:
    return RunConfig(
        algo=algo,
        env_id=ENV,
        seed=seed,
        n_batches=10,
        eval_freq=2,
        n_eval_episodes=4,
        hyperparams={"batch_size": batch_size, "learning_rate": lr, **hyperparams},
    )


@pytest.fixture
def synthetic(tmp_path: Path) -> tuple[Path, dict]:
    """HPG: two settings, the one with the higher mean is the less stable; GCPG: one setting; HPG+B: one setting."""
    rng = np.random.default_rng(1)
    root = tmp_path / "logs"
    expected: dict = {}
    levels = {  # (algo, lr, extra) -> per-seed levels
        ("hpg", 1e-3, ()): [4.0, 4.2, 3.8],  # mean 4.0, std 0.163 -> score 3.84 (best by mean - std)
        ("hpg", 1e-2, ()): [5.0, 3.0, 4.6],  # mean 4.2, std 0.864 -> score 3.34 (best by mean alone)
        ("gcpg", 1e-3, ()): [1.0, 2.0, 1.5],
        ("hpg", 5e-4, (("baseline", True),)): [3.0, 3.5, 3.2],
    }
    for (algo, lr, extra), per_seed in levels.items():
        for seed, level in enumerate(per_seed):
            curve = level + rng.normal(scale=0.3, size=6)
            cfg = config(algo, lr, seed, **dict(extra))
            write_run(root, cfg, curve, rng=rng)
            expected.setdefault((cfg.display_label(), cfg.setting_hash()), []).append(curve.mean())
    # a temporary folder of a run in flight must be ignored
    hidden = root / "hpg" / ".tmp-in-flight"
    hidden.mkdir(parents=True)
    np.savez(hidden / "evaluations.npz", timesteps=[0], results=np.full((1, 4), 100.0), ep_lengths=np.ones((1, 4)))
    return root, expected


def parse_table(markdown: str) -> dict[str, list[str]]:
    section = markdown.split("## Average performance", 1)[1].split("## ", 1)[0]
    rows = [line for line in section.splitlines() if line.startswith("|") and not line.startswith("|---")]
    table = {}
    for row in rows[1:]:
        cells = [c.strip() for c in row.strip("|").split("|")]
        table[cells[0]] = cells[1:]
    return table


def test_average_performance_and_grouping(synthetic):
    root, expected = synthetic
    runs = report.load_runs(root)
    assert len(runs) == 12  # the hidden folder is skipped
    settings = report.group_settings(runs)
    assert len(settings) == 4
    for s in settings:
        values = np.array(expected[(s.label, s.setting)])
        assert s.mean == pytest.approx(values.mean())
        assert s.std == pytest.approx(values.std(ddof=0))  # population std
        for run in s.runs:  # average performance: mean over evaluation points of the mean return
            data = load_evaluations(run.path)
            assert run.average_performance == pytest.approx(data["results"].mean(axis=1).mean())


def test_best_setting_ranked_by_mean_minus_std(synthetic):
    root, _ = synthetic
    settings = report.group_settings(report.load_runs(root))
    best = report.best_settings(settings)
    hpg = best[(ENV, 2, "HPG")]
    assert hpg.config["hyperparams"]["learning_rate"] == 1e-3
    hpg_settings = [s for s in settings if s.label == "HPG"]
    assert max(hpg_settings, key=lambda s: s.mean).config["hyperparams"]["learning_rate"] == 1e-2
    assert set(best) == {(ENV, 2, "HPG"), (ENV, 2, "GCPG"), (ENV, 2, "HPG+B")}


def test_bootstrap_band_matches_scipy():
    rng = np.random.default_rng(3)
    curves = rng.normal(size=(6, 9)).cumsum(axis=1)
    mean, low, high = report.bootstrap_band(curves, n_resamples=999, seed=7)
    reference = scipy_stats.bootstrap(
        (curves,), np.mean, axis=0, confidence_level=0.95, n_resamples=999, method="percentile", rng=np.random.default_rng(7)
    )
    np.testing.assert_allclose(mean, curves.mean(axis=0))
    np.testing.assert_allclose(low, reference.confidence_interval.low)
    np.testing.assert_allclose(high, reference.confidence_interval.high)
    # point by point, an independent scipy bootstrap of each column agrees up to resampling noise
    for j in range(curves.shape[1]):
        column = scipy_stats.bootstrap((curves[:, j],), np.mean, n_resamples=4999, method="percentile", rng=1)
        spread = curves[:, j].std()
        assert abs(column.confidence_interval.low - low[j]) < 0.15 * spread
        assert abs(column.confidence_interval.high - high[j]) < 0.15 * spread
    assert np.all(low <= mean + 1e-12) and np.all(mean <= high + 1e-12)
    # BCa through the same function
    _, low_bca, high_bca = report.bootstrap_band(curves, n_resamples=999, method="BCa", seed=7)
    reference_bca = scipy_stats.bootstrap(
        (curves,), np.mean, axis=0, n_resamples=999, method="BCa", rng=np.random.default_rng(7)
    )
    np.testing.assert_allclose(low_bca, reference_bca.confidence_interval.low)
    np.testing.assert_allclose(high_bca, reference_bca.confidence_interval.high)


def test_bootstrap_band_degenerate_cases():
    one = np.array([[1.0, 2.0, 3.0]])
    mean, low, high = report.bootstrap_band(one)
    np.testing.assert_array_equal(low, mean)
    np.testing.assert_array_equal(high, mean)
    constant = np.zeros((5, 4))  # e.g. GCPG on 16 bits: every run scores 0
    for method in ("percentile", "BCa"):
        mean, low, high = report.bootstrap_band(constant, n_resamples=99, method=method)
        np.testing.assert_array_equal(low, 0.0)
        np.testing.assert_array_equal(high, 0.0)


def test_write_report(synthetic, tmp_path):
    root, expected = synthetic
    out = tmp_path / "out"
    path = report.write_report(root, out, n_resamples=199)
    assert path == out / "report.md"
    text = path.read_text()
    table = parse_table(text)
    assert list(table)[:3] == ["HPG", "GCPG", "HPG+B"]  # the thesis's row order
    settings = report.group_settings(report.load_runs(root))
    best = report.best_settings(settings)
    for label in ("HPG", "GCPG", "HPG+B"):
        values = np.array(expected[(label, best[(ENV, 2, label)].setting)])
        assert table[label][0].strip("*") == f"{values.mean():.2f} ± {values.std():.2f}"
    assert table["HPG"][0].startswith("**")  # best mean of the column in bold
    assert table["optimum"] == ["4.99"]
    for image in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text):
        assert (out / image).read_bytes()[:8] == PNG_MAGIC
    assert {p.name for p in out.glob("*.png")} == {
        "learning_curves_BitFlipping8-v0_bs2.png",
        "sensitivity_BitFlipping8-v0_bs2.png",
    }
    records = json.loads((out / "results.json").read_text())
    assert len(records) == 4 and sum(r["best"] for r in records) == 3


def test_report_columns_per_batch_size_and_foreign_files(tmp_path):
    root = tmp_path / "logs"
    for seed in range(2):
        write_run(root, config("hpg", 1e-3, seed, batch_size=2), np.full(3, 1.0 + seed))
        write_run(root, config("hpg", 1e-3, seed, batch_size=16), np.full(3, 2.0 + seed))
    # an rl-zoo / SB3 EvalCallback file without metadata: grouped by its path
    foreign = root / "ppo" / "CartPole-v1_1"
    foreign.mkdir(parents=True)
    np.savez(foreign / "evaluations.npz", timesteps=[0, 10], results=np.ones((2, 5)), ep_lengths=np.ones((2, 5)))
    report.write_report(root, n_resamples=99)
    table = parse_table((root / "report" / "report.md").read_text())
    assert table["HPG"][:2] == ["1.50 ± 0.50", "2.50 ± 0.50"]
    assert table["PPO"][-1] == "1.00 ± 0.00"
    assert (root / "report" / "learning_curves_BitFlipping8-v0_bs16.png").is_file()


def test_report_of_empty_folder(tmp_path):
    with pytest.raises(FileNotFoundError):
        report.write_report(tmp_path)
