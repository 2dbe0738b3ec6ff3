"""Write ``benchmarks/results/RESULTS.md``: our average performance beside the thesis's, cell by cell.

Reads the ``report/results.json`` that ``sb3-hindsight report`` writes in each folder under
``benchmarks/results/definitive/`` (and ``benchmarks/results/dqn_her/`` for the DQN + HER reference row), so run
the reports first (``benchmarks/reproduce.sh`` ends with them). Usage: ``python benchmarks/results_table.py``.
"""

from __future__ import annotations

import json
from pathlib import Path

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
OPTIMUM = {
    "sb3_hindsight/BitFlipping8-v0": 4.992,
    "sb3_hindsight/BitFlipping16-v0": 9.000,
    "sb3_hindsight/EmptyRoom-v0": 21.917,
    "sb3_hindsight/FourRooms-v0": 18.841,
}
# SB3 DQN + HER under the same protocol on a 2-core CPU (issue 7), for the envs we could not re-run here.
DQN_HER_KNOWN = {
    "sb3_hindsight/BitFlipping8-v0": 4.88,
    "sb3_hindsight/BitFlipping16-v0": 8.89,
    "sb3_hindsight/EmptyRoom-v0": 21.4,
    "sb3_hindsight/FourRooms-v0": 14.0,
}


def load_cells() -> dict[tuple[str, str], dict]:
    """Best setting per (env, label) of batch size 2 from every report under benchmarks/results/."""
    cells: dict[tuple[str, str], dict] = {}
    for path in sorted(RESULTS.glob("*/*/report/results.json")) + sorted(RESULTS.glob("*/report/results.json")):
        if "search" in path.parts:
            continue
        for entry in json.loads(path.read_text()):
            if not entry.get("best") or entry.get("batch_size") != 2:
                continue
            key = (entry["env_id"], entry["label"])
            if key not in cells or entry["mean"] > cells[key]["mean"]:
                cells[key] = {**entry, "report": str(path.parent.relative_to(RESULTS))}
    return cells


def table(cells: dict[tuple[str, str], dict]) -> str:
    lines = [
        "| environment | algorithm | ours (mean ± std) | runs | thesis (20 runs) | difference | settings | report |",
        "|---|---|---|---|---|---|---|---|",
    ]
    labels = ["HPG", "GCPG", "HPG+B", "GCPG+B", "HAC_MC", "HAC_B", "HAHC_MC", "HAHC_B"]
    for env_id in THESIS:
        extra = sorted(label for (env, label) in cells if env == env_id and label not in labels)
        for label in labels + extra:
            ours = cells.get((env_id, label))
            thesis = THESIS[env_id].get(label)
            thesis_text = f"{thesis[0]:.2f} ± {thesis[1]:.2f}" if thesis else "—"
            if ours is None:
                if thesis:
                    lines.append(f"| {env_id} | {label} | not run yet | 0 | {thesis_text} | | | |")
                continue
            runs = len(ours["runs"])
            marker = "" if runs >= THESIS_SEEDS else " (fewer runs)"
            difference = f"{ours['mean'] - thesis[0]:+.2f}" if thesis else ""
            hyper = ", ".join(f"{k}={v}" for k, v in sorted(ours.get("hyperparams_varied", {}).items())) or _hyper(ours)
            lines.append(
                f"| {env_id} | {label} | {ours['mean']:.2f} ± {ours['std']:.2f} | {runs}{marker} | {thesis_text} | "
                f"{difference} | {hyper} | [{ours['report']}]({ours['report']}/report.md) |"
            )
        known = DQN_HER_KNOWN[env_id]
        lines.append(f"| {env_id} | optimum | {OPTIMUM[env_id]:.2f} | | | | | |")
        lines.append(f"| {env_id} | DQN+HER (issue 7's figure) | {known:.2f} | 2-3 | | | | |")
    return "\n".join(lines)


def _hyper(entry: dict) -> str:
    hyper = entry["config"]["hyperparams"]
    keys = ("learning_rate", "baseline_learning_rate", "critic", "critic_learning_rate", "importance_weights", "policy_kwargs")
    parts = []
    for key in keys:
        if key not in hyper or (key == "baseline_learning_rate" and not hyper.get("baseline")):
            continue
        value = hyper[key]
        if key == "policy_kwargs":  # the init is what varies between our rows
            key, value = "weight_init", "default" if "'default'" in str(value) else "truncated_normal (thesis)"
        parts.append(f"{key}={value}")
    return ", ".join(parts)


def rst_table(cells: dict[tuple[str, str], dict]) -> str:
    """The same cells as a Sphinx list-table, with the learning curves of every report, for docs/guide/results.rst."""
    rows = [line.strip("|").split("|") for line in table(cells).splitlines()[2:]]
    out = [
        ".. list-table:: Our average performance (batch size 2) beside the thesis's",
        "   :header-rows: 1",
        "",
        "   * - environment",
        "     - algorithm",
        "     - ours (mean ± std)",
        "     - runs",
        "     - thesis (20 runs)",
        "     - difference",
        "     - settings",
    ]
    for row in rows:
        for i, cell in enumerate(row[:7]):
            bullet = "* -" if i == 0 else "  -"
            out.append(f"   {bullet} {cell.strip()}".rstrip())
    out.append("")
    for png in sorted(RESULTS.glob("**/report/learning_curves_*.png")):
        if "search" in png.parts:
            continue
        relative = Path("..", "..", "benchmarks", "results", png.relative_to(RESULTS))
        caption = f"   ``{png.relative_to(RESULTS).as_posix()}``"
        out += [f".. figure:: {relative.as_posix()}", "   :width: 80%", "", caption, ""]
    return "\n".join(out) + "\n"


def main() -> None:
    cells = load_cells()
    text = (RESULTS / "RESULTS.header.md").read_text() if (RESULTS / "RESULTS.header.md").exists() else ""
    out = RESULTS / "RESULTS.md"
    out.write_text(f"{text}\n## Average performance, batch size 2\n\n{table(cells)}\n")
    docs = Path(__file__).parent.parent / "docs" / "guide" / "results_ours.rst"
    docs.write_text(rst_table(cells))
    print(f"wrote {out} and {docs}")


if __name__ == "__main__":
    main()
