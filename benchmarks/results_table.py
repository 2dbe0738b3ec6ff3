"""Write ``benchmarks/results/RESULTS.md``: our average performance beside the thesis's, cell by cell.

Reads the ``report/results.json`` that ``sb3-hindsight report`` writes in each folder under
``benchmarks/results/definitive/`` (and ``benchmarks/results/dqn_her/`` for the DQN + HER reference row), so run
the reports first (``sb3-hindsight reproduce benchmarks/cells.yml`` ends with them). Usage:
``python benchmarks/results_table.py``. It also draws ``benchmarks/results/figures/``: per env, the summary table's
columns against training episodes, DQN + HER on the same axes.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).parent / "results"
THESIS_SEEDS = 20
# Thesis Tables 4.3-4.5 (batch size 2): mean ± std of average performance over 20 definitive runs.
THESIS = {
    "sb3_hindsight/BitFlipping8-v0": {
        "HPG": (4.60, 0.06),
        "GCPG": (1.81, 0.61),
        "HPG+B": (3.40, 0.46),
        "GCPG+B": (0.64, 0.58),
        "HAC_MC": (3.48, 0.16),
        "HAC_B": (2.90, 0.15),
        "HAHC_MC": (4.82, 0.02),
        "HAHC_B": (4.80, 0.02),
    },
    "sb3_hindsight/BitFlipping16-v0": {
        "HPG": (7.11, 0.12),
        "GCPG": (0.00, 0.00),
        "HPG+B": (5.35, 0.40),
        "GCPG+B": (0.00, 0.00),
        "HAC_MC": (3.56, 0.62),
        "HAC_B": (4.65, 0.39),
        "HAHC_MC": (8.19, 1.20),
        "HAHC_B": (2.27, 0.23),
    },
    "sb3_hindsight/EmptyRoom-v0": {
        "HPG": (20.22, 0.37),
        "GCPG": (12.54, 1.01),
        "HPG+B": (19.90, 0.29),
        "GCPG+B": (12.69, 1.16),
        "HAC_MC": (20.83, 0.16),
        "HAC_B": (20.92, 0.15),
        "HAHC_MC": (21.16, 0.11),
        "HAHC_B": (21.18, 0.07),
    },
    "sb3_hindsight/FourRooms-v0": {
        "HPG": (7.38, 0.16),
        "GCPG": (4.64, 0.57),
        "HPG+B": (7.28, 1.28),
        "GCPG+B": (4.26, 0.55),
        "HAC_MC": (8.12, 0.26),
        "HAC_B": (8.10, 0.39),
        "HAHC_MC": (8.99, 0.07),
        "HAHC_B": (9.04, 0.07),
    },
}
# Thesis Table 4.3, batch size 16 (the HPG/GCPG family; 20 runs).
THESIS_BS16 = {
    "sb3_hindsight/BitFlipping8-v0": {
        "HPG": (4.72, 0.02),
        "GCPG": (3.44, 0.30),
        "HPG+B": (4.04, 0.10),
        "GCPG+B": (3.31, 0.58),
    },
    "sb3_hindsight/BitFlipping16-v0": {
        "HPG": (7.39, 0.24),
        "GCPG": (0.00, 0.00),
        "HPG+B": (6.09, 0.29),
        "GCPG+B": (0.00, 0.00),
    },
    "sb3_hindsight/EmptyRoom-v0": {
        "HPG": (16.83, 0.84),
        "GCPG": (10.96, 1.24),
        "HPG+B": (17.12, 0.44),
        "GCPG+B": (10.68, 1.36),
    },
    "sb3_hindsight/FourRooms-v0": {"HPG": (8.75, 0.12), "GCPG": (6.12, 0.54), "HPG+B": (8.08, 0.18), "GCPG+B": (6.61, 0.49)},
}
# Thesis Table 4.3, Ms. Pac-man and FetchPush (10 runs, Table 4.2's budgets): {batch size: {label: (mean, std)}}.
THESIS_LARGE = {
    "sb3_hindsight/MsPacmanGoal-v0": {
        2: {"HPG": (6.58, 1.96), "GCPG": (5.29, 1.67)},
        16: {"HPG": (6.80, 0.64), "GCPG": (6.92, 0.58)},
    },
    "sb3_hindsight/FetchPushDiscrete-v0": {
        2: {"HPG": (6.10, 0.34), "GCPG": (3.48, 0.15)},
        16: {"HPG": (13.15, 0.40), "GCPG": (4.42, 0.28)},
    },
}
LARGE_BUDGET = {2: 40000, 16: 12500}  # thesis training batches (Table 4.2)
LARGE_EVAL_EPISODES = {"sb3_hindsight/MsPacmanGoal-v0": 240, "sb3_hindsight/FetchPushDiscrete-v0": 512}
OPTIMUM = {
    "sb3_hindsight/BitFlipping8-v0": 4.992,
    "sb3_hindsight/BitFlipping16-v0": 9.000,
    "sb3_hindsight/EmptyRoom-v0": 21.917,
    "sb3_hindsight/FourRooms-v0": 18.841,
}
# SB3 DQN + HER under the same protocol on a 2-core CPU, as first measured with settings we do not know, shown beside
# our own runs of benchmarks/dqn_her.py.
DQN_HER_KNOWN = {
    "sb3_hindsight/BitFlipping8-v0": 4.88,
    "sb3_hindsight/BitFlipping16-v0": 8.89,
    "sb3_hindsight/EmptyRoom-v0": 21.4,
    "sb3_hindsight/FourRooms-v0": 14.0,
}


Cell = tuple[str, str, int]  # (env, label, batch size)

# The one setting a table cell reports where its reports hold two or more definitive settings of it (chosen without
# looking at the definitive runs), as hyperparameters that only that setting has; load_cells fails on any other cell
# with more than one, and the table names the others in a footnote. Bit flipping 16's HPG+B-floor: the baseline rate
# its own search selected (search_bitflip16_floor at policy rate 5e-4: 1e-4, 6.22 ± 0.34 against 4.69 ± 0.02 at 1e-5,
# 2 seeds); its other setting, bit flipping 8's rates (1e-5), is what bit flipping 16 took before that search.
DESIGNATED: dict[Cell, dict] = {
    ("sb3_hindsight/BitFlipping16-v0", "HPG+B-floor", 2): {"baseline_learning_rate": 1e-4},
}
# Cells re-tuned after their definitive runs were seen: a first definitive row at other rates fell short, and a
# search run after it selected the rates the cell reports (old -> new; the commits that made them are in git log).
RETUNED: dict[Cell, str] = {
    ("sb3_hindsight/FourRooms-v0", "HPG", 2): "policy rate 1e-3 -> 1e-4",
    ("sb3_hindsight/EmptyRoom-v0", "GCPG", 2): "policy rate 5e-4 -> 1e-4",
    ("sb3_hindsight/EmptyRoom-v0", "GCPG+B", 2): "policy / baseline rate 5e-4 / 1e-3 -> 1e-4 / 1e-5",
    ("sb3_hindsight/FourRooms-v0", "GCPG", 2): "empty room's re-searched policy rate, 5e-4 -> 1e-4",
    ("sb3_hindsight/FourRooms-v0", "GCPG+B", 2): "empty room's re-searched rates, 5e-4 / 1e-3 -> 1e-4 / 1e-5",
    ("sb3_hindsight/BitFlipping16-v0", "HAC_MC-floor", 2): "policy rate 5e-4 -> 1e-4",
    ("sb3_hindsight/BitFlipping16-v0", "HAC_B-floor", 2): "critic rate 1e-5 -> 1e-4",
    ("sb3_hindsight/BitFlipping16-v0", "HAHC_MC-floor", 2): "policy / critic rate 5e-4 / 1e-7 -> 1e-4 / 1e-7",
    ("sb3_hindsight/BitFlipping16-v0", "HAHC_B-floor", 2): "policy / critic rate 1e-3 / 1e-6 -> 1e-4 / 1e-7",
    ("sb3_hindsight/BitFlipping16-v0", "HPG+B-floor", 2): "baseline rate 1e-5 -> 1e-4",
    ("sb3_hindsight/FourRooms-v0", "GCPG", 16): "policy rate 1e-3 -> 5e-4",
    ("sb3_hindsight/FourRooms-v0", "GCPG+B", 16): "policy / baseline rate 1e-3 / 1e-5 -> 5e-4 / 1e-4",
    ("sb3_hindsight/FourRooms-v0", "HPG+B-floor", 16): "policy rate 1e-3 -> 1e-4",
}
RETUNED_MARK, OTHERS_MARK = "‡", "§"


def load_entries() -> list[dict]:
    """Every setting of every report under benchmarks/results/ (searches left out), with its report's folder."""
    entries = []
    for path in sorted(RESULTS.glob("*/*/report/results.json")) + sorted(RESULTS.glob("*/report/results.json")):
        if "search" in path.parts:
            continue
        report = str(path.parent.relative_to(RESULTS))
        entries += [{**entry, "report": report} for entry in json.loads(path.read_text())]
    return entries


def cell_of(entry: dict) -> Cell:
    return entry["env_id"], entry["label"], int(entry["batch_size"])


def load_cells(entries: list[dict], designated: dict[Cell, dict] | None = None) -> dict[Cell, dict]:
    """
    Per (env, label, batch size) of the thesis tables' environments, the one setting its table cell reports.

    A cell with one setting across the reports reports it. A cell with more reports the one its ``designated``
    hyperparameters match (default: DESIGNATED) and lists the others under ``"others"``; without a designation, or
    where the designation does not match exactly one of them, it is an error: no cell is picked by its results.
    """
    designated = DESIGNATED if designated is None else designated
    candidates: dict[Cell, list[dict]] = {}
    for entry in entries:
        if entry["env_id"] in THESIS:
            candidates.setdefault(cell_of(entry), []).append(entry)
    cells = {}
    for key, found in candidates.items():
        if len(found) > 1 or key in designated:
            want = designated.get(key)
            if want is None:
                raise ValueError(f"{key}: {len(found)} definitive settings ({_settings(found)}) and none designated")
            chosen = [e for e in found if all(e["config"]["hyperparams"].get(k) == v for k, v in want.items())]
            if len(chosen) != 1:
                raise ValueError(f"{key}: {want} matches {len(chosen)} of its settings ({_settings(found)})")
            found = chosen + [e for e in found if e is not chosen[0]]
        cells[key] = {**found[0], "others": found[1:]}
    return cells


def _settings(entries: list[dict]) -> str:
    return ", ".join(f"{e['setting']} in {e['report']}" for e in entries)


def footnotes(cells: dict[Cell, dict], batch_size: int, keys: list[Cell] | None = None) -> list[str]:
    """:return: the footnotes of the marks that ``keys`` (default: every cell at ``batch_size``) carry"""
    keys = [key for key in (cells if keys is None else keys) if key in cells and key[2] == batch_size]
    retuned = [f"{ENV_NAMES[key[0]]} {key[1]} ({RETUNED[key]})" for key in keys if key in RETUNED]
    lines = []
    if retuned:
        lines.append(
            f"{RETUNED_MARK} re-tuned after its definitive runs were seen: a first definitive row at other rates fell short,"
            f" and a search run after it selected the rates shown: {'; '.join(retuned)}."
        )
    for key in keys:
        if cells[key]["others"]:
            others = "; ".join(
                f"{_hyper(e)}: {e['mean']:.2f} ± {e['std']:.2f} ({len(e['runs'])} runs)" for e in cells[key]["others"]
            )
            lines.append(
                f"{OTHERS_MARK} {ENV_NAMES[key[0]]} {key[1]} (batch size {key[2]}) reports its designated setting (see"
                f" DESIGNATED in benchmarks/results_table.py); its other definitive setting: {others}."
            )
    return lines


def marks(cells: dict[Cell, dict], key: Cell) -> str:
    """:return: the cell's footnote marks: re-tuned, other definitive settings"""
    others = key in cells and cells[key]["others"]
    return (RETUNED_MARK if key in RETUNED else "") + (OTHERS_MARK if others else "")


# Our variants of a thesis cell, compared with that cell (suffixes removed in this order): ordinary importance
# sampling for HAHC's Monte-Carlo critic targets, the original code's budget, its probability floor.
VARIANT_SUFFIXES = ("-ordinary", "-b5000", "-floor")
LABELS = ["HPG", "GCPG", "HPG+B", "GCPG+B", "HAC_MC", "HAC_B", "HAHC_MC", "HAHC_B"]
HEADER = [
    "| environment | algorithm | ours (mean ± std) | runs | thesis (mean ± std) | difference | settings | report |",
    "|---|---|---|---|---|---|---|---|",
]


def _row(
    env_id: str,
    label: str,
    ours: dict | None,
    thesis: tuple[float, float] | None,
    thesis_runs: int,
    note: str = "",
    comparable: bool = True,
) -> str:
    thesis_text = f"{thesis[0]:.2f} ± {thesis[1]:.2f}" if thesis else "—"
    if ours is None:
        return f"| {env_id} | {label} | not run | 0 | {thesis_text} | | | |"
    runs = len(ours["runs"])
    marker = "" if runs >= thesis_runs else " (fewer runs)"
    difference = f"{ours['mean'] - thesis[0]:+.2f}" if thesis and comparable else ""
    hyper = _hyper(ours)
    return (
        f"| {env_id} | {label} | {ours['mean']:.2f} ± {ours['std']:.2f}{note} | {runs}{marker} | {thesis_text} | "
        f"{difference} | {hyper} | [{ours['report']}]({ours['report']}/report.md) |"
    )


def table(cells: dict[Cell, dict], batch_size: int = 2) -> str:
    """
    Tables 4.1's environments at one batch size: every thesis cell, then our extra rows (ablations, DQN + HER), with
    the marks of ``footnotes``.
    """
    thesis_table = THESIS if batch_size == 2 else THESIS_BS16
    lines = list(HEADER)
    for env_id, thesis_cells in thesis_table.items():
        labels = [label for label in LABELS if label in thesis_cells]
        extra = sorted(label for (env, label, bs) in cells if env == env_id and bs == batch_size and label not in labels)
        for label in labels + extra:
            key = (env_id, label, batch_size)
            ours = cells.get(key)
            if ours is None and label not in thesis_cells:
                continue
            lines.append(_row(env_id, label, ours, thesis_cells.get(base_label(label)), THESIS_SEEDS, marks(cells, key)))
        lines.append(f"| {env_id} | optimum | {OPTIMUM[env_id]:.2f} | | | | | |")
        if batch_size == 2:
            lines.append(
                f"| {env_id} | DQN+HER (first measurement, settings unknown) | {DQN_HER_KNOWN[env_id]:.2f} | 2-3 | | | | |"
            )
    return "\n".join(lines)


#: rows beyond the thesis, at its budgets in episodes (at their own batch sizes): HPG's defaults and HPPO
BEYOND = ["HPG defaults", "HPPO"]


def beyond_cell(cells: dict[Cell, dict], env_id: str, label: str) -> tuple[int, dict] | None:
    """:return: the batch size and cell of a :data:`BEYOND` label on an env, or ``None`` when it has no runs there."""
    found = [(bs, cell) for (env, name, bs), cell in cells.items() if env == env_id and name == label]
    if len(found) > 1:
        raise ValueError(f"{env_id} {label}: runs at batch sizes {sorted(bs for bs, _ in found)}, one expected")
    return found[0] if found else None


def beyond_table(cells: dict[Cell, dict]) -> str:
    """The :data:`BEYOND` rows of every thesis env, beside DQN + HER at the same episodes."""
    lines = list(HEADER)
    for env_id in THESIS:
        for label in BEYOND:
            found = beyond_cell(cells, env_id, label)
            if found is not None:
                lines.append(_row(env_id, f"{label} (batch size {found[0]})", found[1], None, THESIS_SEEDS))
        dqn = cells.get((env_id, "DQN+HER", 2))
        if dqn is not None:
            lines.append(_row(env_id, "DQN+HER", dqn, None, THESIS_SEEDS))
    return "\n".join(lines)


def large_table(entries: list[dict]) -> str:
    """
    FetchPush and Ms. Pac-man: one row per budget we ran, beside the thesis's full-protocol numbers.

    A row with fewer training batches than the thesis is not comparable (no difference shown); fewer evaluation
    episodes per evaluation only make each point noisier, so those rows show the difference.
    """
    lines = list(HEADER)
    for env_id, per_batch_size in THESIS_LARGE.items():
        for batch_size, thesis_cells in per_batch_size.items():
            for label, thesis in thesis_cells.items():
                cell = (env_id, label, batch_size)
                ours = [e for e in entries if (e["env_id"], base_label(e["label"]), int(e["batch_size"])) == cell]
                ours.sort(key=lambda e: (e["config"]["n_batches"], e["config"]["n_eval_episodes"]))
                for entry in ours or [None]:
                    reduced = []
                    if entry is not None:
                        n_batches, n_episodes = entry["config"]["n_batches"], entry["config"]["n_eval_episodes"]
                        if n_batches < LARGE_BUDGET[batch_size]:
                            reduced.append(f"{n_batches} of {LARGE_BUDGET[batch_size]} batches")
                        if n_episodes < LARGE_EVAL_EPISODES[env_id]:
                            reduced.append(f"{n_episodes} of {LARGE_EVAL_EPISODES[env_id]} evaluation episodes")
                    note = f" (REDUCED: {'; '.join(reduced)})" if reduced else ""
                    comparable = entry is None or entry["config"]["n_batches"] >= LARGE_BUDGET[batch_size]
                    row_label = entry["label"] if entry is not None else label
                    lines.append(_row(f"{env_id} bs{batch_size}", row_label, entry, thesis, 10, note, comparable))
    return "\n".join(lines)


def base_label(label: str) -> str:
    """The thesis cell a label is compared with: ``HPG+B-floor`` -> ``HPG+B``."""
    for suffix in VARIANT_SUFFIXES:
        label = label.removesuffix(suffix)
    return label


def _hyper(entry: dict) -> str:
    hyper = entry["config"]["hyperparams"]
    keys = (
        "learning_rate",
        "baseline_learning_rate",
        "critic",
        "critic_learning_rate",
        "weighted_critic_targets",
        "importance_weights",
        "policy_kwargs",
    )
    parts = []
    for key in keys:
        if key not in hyper or (key == "baseline_learning_rate" and not hyper.get("baseline")):
            continue
        value = hyper[key]
        if key == "policy_kwargs":  # the init and the probability floor are what vary between our rows
            init = re.search(r"weight_init='([^']+)'", str(value))
            key, value = "weight_init", init.group(1) if init else "the policy's default"
            value += " (thesis)" if value in ("truncated_normal", "glorot") else ""
            floor = re.search(r"probability_floor=([^,)]+)", str(hyper["policy_kwargs"]))
            if floor:
                parts.append(f"probability_floor={floor.group(1)}")
        parts.append(f"{key}={value}")
    return ", ".join(parts)


def _list_table(title: str, columns: list[str], rows: list[list[str]]) -> list[str]:
    out = [f".. list-table:: {title}", "   :header-rows: 1", ""]
    for row in [columns, *rows]:
        out += [f"   {'* -' if i == 0 else '  -'} {cell.strip()}".rstrip() for i, cell in enumerate(row[: len(columns)])]
    return out + [""]


def _figure(png: Path, caption: str) -> list[str]:
    relative = Path("..", "..", "benchmarks", "results", png.relative_to(RESULTS))
    return [f".. figure:: {relative.as_posix()}", "   :width: 80%", "", f"   {caption}", ""]


def rst_table(cells: dict[Cell, dict], entries: list[dict], figures: list[Path]) -> str:
    """
    For docs/guide/results.rst: README's summary and the figures of :func:`draw_figures`, then every cell as Sphinx
    list-tables, then the learning curves of every report.
    """
    columns, rows, notes = summary(cells)
    out = _list_table("Average performance at batch size 2, ours (runs) / the thesis's", columns, rows)
    out += [line for note in notes for line in (note, "")]
    out += [line for png in figures for line in _figure(png, f"``{png.relative_to(RESULTS).as_posix()}``")]
    sections = [("Our average performance (batch size 2) beside the thesis's", table(cells, 2), footnotes(cells, 2))]
    sections.append(("Our average performance (batch size 16) beside the thesis's", table(cells, 16), footnotes(cells, 16)))
    beyond_title = "Beyond the thesis, at its budgets in episodes"
    sections.append((beyond_title, beyond_table(cells), []))
    large_title = "FetchPush and Ms. Pac-man on CPU (reduced budgets, or fewer runs) beside the thesis's"
    sections.append((large_title, large_table(entries), []))
    columns = ["environment", "algorithm", "ours (mean ± std)", "runs", "thesis (mean ± std)", "difference", "settings"]
    for title, markdown, section_notes in sections:
        out += _list_table(title, columns, [line.strip("|").split("|") for line in markdown.splitlines()[2:]])
        out += [line for note in section_notes for line in (note, "")]
    for png in sorted(RESULTS.glob("**/report/learning_curves_*.png")):
        if "search" not in png.parts:
            out += _figure(png, f"``{png.relative_to(RESULTS).as_posix()}``")
    return "\n".join(out) + "\n"


README_START, README_END = "<!-- results-table:start -->", "<!-- results-table:end -->"
ENV_NAMES = {
    "sb3_hindsight/BitFlipping8-v0": "bit flipping 8",
    "sb3_hindsight/BitFlipping16-v0": "bit flipping 16",
    "sb3_hindsight/EmptyRoom-v0": "empty room",
    "sb3_hindsight/FourRooms-v0": "four rooms",
}


def summary(cells: dict[Cell, dict]) -> tuple[list[str], list[list[str]], list[str]]:
    """
    The summary of README.md and of the docs' Results page: per env, ours (runs) over the thesis's number at batch
    size 2, the rows beyond the thesis, DQN + HER and the optimum.

    :return: ``(columns, rows, notes)``
    """
    columns = ["env", *LABELS, *BEYOND, "DQN+HER (SB3)", "optimum"]
    rows, shown = [], []
    for env_id, name in ENV_NAMES.items():
        row = [name]
        for label in LABELS:
            # the -floor row where there is one: the original code's probability floor (see the footnote)
            floored = (env_id, f"{label}-floor", 2) in cells
            key = (env_id, f"{label}-floor" if floored else label, 2)
            ours, thesis, mark = cells.get(key), THESIS[env_id][label][0], ("†" if floored else "") + marks(cells, key)
            shown.append(key)
            row.append(f"{ours['mean']:.2f}{mark} ({len(ours['runs'])}) / {thesis:.2f}" if ours else f"— / {thesis:.2f}")
        for label in BEYOND:
            found = beyond_cell(cells, env_id, label)
            row.append(f"{found[1]['mean']:.2f} ({len(found[1]['runs'])})" if found else "—")
        dqn = cells.get((env_id, "DQN+HER", 2))
        row.append(f"{dqn['mean']:.2f} ({len(dqn['runs'])})" if dqn else f"{DQN_HER_KNOWN[env_id]:.2f} (first measurement)")
        row.append(f"{OPTIMUM[env_id]:.2f}")
        rows.append(row)
    notes = [
        "† with the original HPG code's probability floor, `policy_kwargs=dict(probability_floor=1e-12)` (rows `*-floor` in"
        " RESULTS.md, beside the rows without it).",
        *footnotes(cells, 2, shown),
        f"{' and '.join(BEYOND)}: beyond the thesis, at their own batch sizes and the thesis's budgets in episodes (the same"
        " episodes as every other column); RESULTS.md lists them with their settings.",
    ]
    return columns, rows, notes


def readme_table(cells: dict[Cell, dict]) -> str:
    """:func:`summary` as markdown, for README.md."""
    columns, rows, notes = summary(cells)
    lines = ["| " + " | ".join(columns) + " |", "|---" * len(columns) + "|", *("| " + " | ".join(row) + " |" for row in rows)]
    return "\n".join(lines + [line for note in notes for line in ("", note)])


#: the summary's columns drawn in the figures: the best thesis estimator of each env, then these
FIGURE_COLUMNS = [*BEYOND, "DQN+HER"]


def figure_settings(cells: dict[Cell, dict], env_id: str) -> list[dict]:
    """:return: the cells drawn for an env: its best batch-size-2 thesis estimator (by mean), then FIGURE_COLUMNS"""
    ours = [cells[key] for key in cells if key[0] == env_id and key[2] == 2 and base_label(key[1]) in LABELS]
    chosen = [max(ours, key=lambda cell: cell["mean"])] if ours else []
    for label in FIGURE_COLUMNS:
        found = beyond_cell(cells, env_id, label) if label in BEYOND else (2, cells.get((env_id, label, 2)))
        if found is not None and found[1] is not None:
            chosen.append(found[1])
    return chosen


def draw_figures(cells: dict[Cell, dict], out: Path) -> list[Path]:
    """
    Per env, the greedy return of :func:`figure_settings` against training episodes (batches times batch size), the
    mean over runs with its 95% bootstrap band, and the optimum.

    :return: the PNGs written
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from sb3_hindsight.experiments.report import bootstrap_band, load_runs

    out.mkdir(parents=True, exist_ok=True)
    written = []
    for env_id, name in ENV_NAMES.items():
        fig = Figure(figsize=(7.0, 4.5), dpi=110)
        FigureCanvasAgg(fig)
        ax = fig.add_subplot()
        for index, cell in enumerate(figure_settings(cells, env_id)):
            runs = [run for entry in cell["runs"] for run in load_runs(RESULTS.parent.parent / entry["path"])]
            n = min(len(run.curve) for run in runs)
            episodes = runs[0].batches[:n] * int(cell["batch_size"])
            mean, low, high = bootstrap_band(np.stack([run.curve[:n] for run in runs]), n_resamples=999)
            ax.plot(
                episodes, mean, color=f"C{index}", label=f"{cell['label']} (batch size {cell['batch_size']}, {len(runs)} runs)"
            )
            ax.fill_between(episodes, low, high, color=f"C{index}", alpha=0.25, linewidth=0)
        ax.axhline(OPTIMUM[env_id], color="0.4", linestyle="--", linewidth=1, label="optimum")
        ax.set_xlabel("training episodes")
        ax.set_ylabel("average return (greedy evaluation)")
        ax.set_title(f"{name}: the best thesis estimator, the rows beyond the thesis, DQN + HER")
        ax.grid(alpha=0.3)
        ax.legend(loc="lower right", fontsize="small")
        fig.tight_layout()
        path = out / f"{name.replace(' ', '_')}.png"
        fig.savefig(path)
        written.append(path)
    return written


def update_readme(cells: dict[Cell, dict], readme: Path) -> None:
    text = readme.read_text()
    if README_START not in text or README_END not in text:
        return
    head, rest = text.split(README_START, 1)
    _, tail = rest.split(README_END, 1)
    readme.write_text(f"{head}{README_START}\n{readme_table(cells)}\n{README_END}{tail}")


def main() -> None:
    entries = load_entries()
    cells = load_cells(entries)
    text = (RESULTS / "RESULTS.header.md").read_text() if (RESULTS / "RESULTS.header.md").exists() else ""
    out = RESULTS / "RESULTS.md"
    notes = {batch_size: "".join(f"\n{note}\n" for note in footnotes(cells, batch_size)) for batch_size in (2, 16)}
    out.write_text(
        f"{text}\n## Average performance, batch size 2\n\n{table(cells, 2)}\n{notes[2]}"
        f"\n## Average performance, batch size 16 (HPG/GCPG family)\n\n{table(cells, 16)}\n{notes[16]}"
        f"\n## Beyond the thesis, at its budgets in episodes\n\n{beyond_table(cells)}\n"
        f"\n## FetchPush and Ms. Pac-man (CPU: reduced budgets, or the full budget with fewer runs; the thesis's are full)\n\n"
        f"{large_table(entries)}\n"
    )
    docs = Path(__file__).parent.parent / "docs" / "guide" / "results_ours.rst"
    docs.write_text(rst_table(cells, entries, draw_figures(cells, RESULTS / "figures")))
    readme = Path(__file__).parent.parent / "README.md"
    update_readme(cells, readme)
    print(f"wrote {out}, {docs} and the table of {readme.name}")


if __name__ == "__main__":
    main()
