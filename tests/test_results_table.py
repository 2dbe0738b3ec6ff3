"""benchmarks/results_table.py: each table cell reports one named setting, never the best of several; marks."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from tests.scripts import load_benchmark_script

ROOT = Path(__file__).resolve().parents[1]
BF16, FOUR, EMPTY = "sb3_hindsight/BitFlipping16-v0", "sb3_hindsight/FourRooms-v0", "sb3_hindsight/EmptyRoom-v0"


@pytest.fixture(scope="module")
def rt():
    return load_benchmark_script("results_table.py")


def entry(env_id: str, label: str, mean: float, batch_size: int = 2, setting: str = "s0", **hyperparams) -> dict:
    return {
        "env_id": env_id,
        "label": label,
        "batch_size": batch_size,
        "setting": setting,
        "mean": mean,
        "std": 0.1,
        "runs": [{"seed": seed} for seed in range(10)],
        "config": {"hyperparams": {"batch_size": batch_size, "learning_rate": 1e-3, **hyperparams}},
        "report": "definitive/x",
    }


def every_readme_cell(rt) -> list[dict]:
    return [entry(env_id, label, 1.0) for env_id in rt.ENV_NAMES for label in rt.LABELS]


def readme_cell(table: str, env_name: str, label: str, labels: list[str]) -> str:
    row = next(line for line in table.splitlines() if line.startswith(f"| {env_name} |"))
    return row.strip("|").split("|")[1 + labels.index(label)].strip()


def test_two_settings_of_a_cell_without_a_designation_are_an_error(rt):
    entries = [entry(FOUR, "HPG", 7.6, setting="a"), entry(FOUR, "HPG", 6.4, setting="b", learning_rate=1e-4)]
    with pytest.raises(ValueError, match="2 definitive settings"):
        rt.load_cells(entries, designated={})


def test_the_designated_setting_is_reported_even_where_the_other_scores_higher(rt):
    key = (BF16, "HPG+B-floor", 2)
    designated = entry(*key[:2], 4.55, setting="low", baseline=True, baseline_learning_rate=1e-5)
    other = entry(*key[:2], 6.56, setting="high", baseline=True, baseline_learning_rate=1e-4)
    cells = rt.load_cells([other, designated], designated={key: {"baseline_learning_rate": 1e-5}})
    assert cells[key]["setting"] == "low"
    assert [e["setting"] for e in cells[key]["others"]] == ["high"]
    assert rt.OTHERS_MARK in rt.marks(cells, key)
    notes = "\n".join(rt.footnotes(cells, 2))
    assert "6.56 ± 0.10 (10 runs)" in notes and "baseline_learning_rate=0.0001" in notes
    assert f"| 4.55 ± 0.10{rt.RETUNED_MARK}{rt.OTHERS_MARK} |" in rt.table(cells, 2)


def test_a_designation_must_match_exactly_one_setting(rt):
    key = (BF16, "HPG+B-floor", 2)
    entries = [entry(*key[:2], 4.55, baseline_learning_rate=1e-5), entry(*key[:2], 6.56, baseline_learning_rate=1e-4)]
    with pytest.raises(ValueError, match="matches 0"):
        rt.load_cells(entries, designated={key: {"baseline_learning_rate": 1e-3}})
    with pytest.raises(ValueError, match="matches 2"):
        rt.load_cells(entries, designated={key: {"learning_rate": 1e-3}})


def test_retuned_cells_are_marked_and_explained(rt):
    cells = rt.load_cells(every_readme_cell(rt), designated={})
    table = rt.readme_table(cells)
    assert rt.RETUNED_MARK in readme_cell(table, "four rooms", "HPG", rt.LABELS)
    assert rt.RETUNED_MARK in readme_cell(table, "empty room", "GCPG+B", rt.LABELS)
    assert rt.RETUNED_MARK not in readme_cell(table, "four rooms", "HAHC_MC", rt.LABELS)
    assert rt.RETUNED_MARK not in readme_cell(table, "bit flipping 8", "HPG", rt.LABELS)
    assert "four rooms HPG (policy rate 1e-3 -> 1e-4)" in table
    # the marks of a -floor cell are that row's: shown where the README takes the -floor row
    cells = rt.load_cells(every_readme_cell(rt) + [entry(BF16, "HAC_MC-floor", 4.34)], designated={})
    assert readme_cell(rt.readme_table(cells), "bit flipping 16", "HAC_MC", rt.LABELS).startswith(f"4.34†{rt.RETUNED_MARK}")
    assert rt.RETUNED_MARK not in readme_cell(rt.readme_table(cells), "bit flipping 16", "HAC_B", rt.LABELS)
    assert f"{rt.RETUNED_MARK} re-tuned" in "\n".join(rt.footnotes(cells, 2))


def test_every_retuned_or_designated_cell_is_a_table_cell(rt):
    for env_id, label, batch_size in [*rt.RETUNED, *rt.DESIGNATED]:
        assert env_id in rt.ENV_NAMES and batch_size in (2, 16)
        assert rt.base_label(label) in rt.LABELS


def test_the_committed_reports_give_each_cell_one_setting(rt):
    cells = rt.load_cells(rt.load_entries())
    bf16_floor = cells[(BF16, "HPG+B-floor", 2)]
    assert bf16_floor["config"]["hyperparams"]["baseline_learning_rate"] == 1e-4
    assert [e["config"]["hyperparams"]["baseline_learning_rate"] for e in bf16_floor["others"]] == [1e-5]
    assert all(not cell["others"] for key, cell in cells.items() if key not in rt.DESIGNATED)
    assert (EMPTY, "GCPG", 2) in cells


def test_readme_table_is_the_generated_one(rt):
    readme = (ROOT / "README.md").read_text()
    block = re.search(re.escape(rt.README_START) + r"\n(.*)\n" + re.escape(rt.README_END), readme, re.DOTALL)
    assert block, "README.md has no results-table block"
    assert block.group(1) == rt.readme_table(rt.load_cells(rt.load_entries())), "run python benchmarks/results_table.py"


def test_results_page_opens_with_the_summary_and_the_figures(rt):
    generated = (ROOT / "docs" / "guide" / "results_ours.rst").read_text()
    columns, rows, _ = rt.summary(rt.load_cells(rt.load_entries()))
    head = generated.split(".. list-table::")[1]
    assert head.startswith(" Average performance at batch size 2") and all(f"- {row[0]}" in head for row in rows)
    figures = re.findall(r"^\.\. figure:: \S+/results/figures/(\S+)\.png$", head, re.M)
    assert figures == [name.replace(" ", "_") for name in rt.ENV_NAMES.values()]
    for name in figures:
        assert (rt.RESULTS / "figures" / f"{name}.png").is_file()


def test_each_figure_draws_the_best_thesis_estimator_beside_dqn_her(rt):
    cells = rt.load_cells(rt.load_entries())
    for env_id in rt.ENV_NAMES:
        drawn = rt.figure_settings(cells, env_id)
        labels = [cell["label"] for cell in drawn]
        assert labels[-1] == "DQN+HER" and set(rt.BEYOND) <= set(labels)
        thesis = [
            c for (env, label, bs), c in cells.items() if env == env_id and bs == 2 and rt.base_label(label) in rt.LABELS
        ]
        assert drawn[0]["mean"] == max(c["mean"] for c in thesis)


def _prose_numbers(text: str) -> list[str]:
    """Every number with two decimals (the tables' precision) in a text."""
    return re.findall(r"(?<![\w.])\d+\.\d{2}(?![\w.])", text)


def test_prose_quotes_only_numbers_of_the_data(rt):
    known = {f"{v:.2f}" for entry in rt.load_entries() for v in (entry["mean"], entry["std"])}
    for table in (rt.THESIS, rt.THESIS_BS16):
        known |= {f"{x:.2f}" for env in table.values() for cell in env.values() for x in cell}
    known |= {f"{x:.2f}" for env in rt.THESIS_LARGE.values() for bs in env.values() for cell in bs.values() for x in cell}
    known |= {f"{v:.2f}" for v in rt.OPTIMUM.values()}
    readme = (ROOT / "README.md").read_text()
    head, rest = readme.split(rt.README_START)
    prose = {"README.md": head + rest.split(rt.README_END)[1], "results.rst": (ROOT / "docs/guide/results.rst").read_text()}
    # the sections numbers (eq. 2.43) are not results
    unknown = {
        name: [n for n in _prose_numbers(re.sub(r"eq\. \d+\.\d+", "", text)) if n not in known] for name, text in prose.items()
    }
    assert unknown == {"README.md": [], "results.rst": []}, "a number quoted in prose is in no report: quote the data"
