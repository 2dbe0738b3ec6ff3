"""Rebuild the reachable-cell table of the Ms. Pac-man goal env (``sb3_hindsight.envs.ms_pacman.REACHABLE_CELLS``).

Runs the breadth-first search of :func:`sb3_hindsight.envs.ms_pacman.find_reachable_cells` at the 2-frame
granularity (every player position, ~1 s) and at the env's 13-frame steps (~25 s), checks that both give the
same cells, prints the table in the form committed in ``ms_pacman.py`` and says whether it equals the committed
one, plus the fewest env steps needed to reach every cell.

Usage: ``python benchmarks/studies/ms_pacman_cells/build_ms_pacman_cells.py [--fast]`` (``--fast``: skip the 13-frame search).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from sb3_hindsight.envs.ms_pacman import FRAME_SKIP, INITIAL_CELL, REACHABLE_CELLS, find_reachable_cells


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fast", action="store_true", help="skip the (slower) search at the env's 13-frame steps")
    args = parser.parse_args()

    start = time.perf_counter()
    fine, _ = find_reachable_cells(frames_per_action=2)
    print(f"2-frame search: {int(fine.sum())} cells in {time.perf_counter() - start:.1f} s")
    if not args.fast:
        start = time.perf_counter()
        coarse, steps = find_reachable_cells(frames_per_action=FRAME_SKIP)
        print(f"{FRAME_SKIP}-frame search: {int(coarse.sum())} cells in {time.perf_counter() - start:.1f} s")
        print(f"same cells at both granularities: {bool(np.array_equal(fine, coarse))}")
        print(f"fewest env steps to reach a cell: max {int(steps.max())} (initial cell {INITIAL_CELL})")
        print(np.array2string(steps, max_line_width=200))
    print("_REACHABLE_ROWS = (")
    for row in fine:
        print('    "' + "".join("1" if cell else "0" for cell in row) + '",')
    print(")")
    print(f"equals the committed REACHABLE_CELLS: {bool(np.array_equal(fine, REACHABLE_CELLS))}")


if __name__ == "__main__":
    main()
