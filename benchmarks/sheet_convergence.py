"""Convergence of the 3D sheet in element order and in the x3 layers, with the cost per solve.

For each case (thickness t/h, Pe, faces): orders 2, 3, 4 of mu (displacement one higher), and the
default order with coarser (thinnest layer doubled, ratio 0.3) and finer (thinnest halved, ratio
0.5) x3 layers; a run over the memory limit is kept as refused.  The reference of each case is its richest solve.
Writes benchmarks/results/sheet_convergence.csv (+ _machine.json) and the raw runs
(sheet_convergence_runs.jsonl: a rerun skips the runs already there).

    OPENBLAS_NUM_THREADS=1 python benchmarks/sheet_convergence.py
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from results_io import machine_info, write_rows  # benchmarks/ is on sys.path
from sheet_runs import run_all

RESULTS = Path(__file__).parent / "results"
CASES = [  # (t/h, Pe, faces): t/l_ss = 0.02 (thin, slow), 2 (impermeable faces), 20
    (0.02, 1.0, "immersed"), (0.2, 10.0, "not-immersed"), (1.0, 20.0, "immersed"),
]
VARIANTS = {
    "order 2/3": {"order": 2},
    "order 3/4": {"order": 3},
    "order 4/5": {"order": 4},
    "order 3/4, coarser layers": {"order": 3, "surface_layer": 0.25, "layer_ratio": 0.3},
    "order 3/4, finer layers": {"order": 3, "surface_layer": 0.0625, "layer_ratio": 0.5},
}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--memory-limit", type=float, default=16.0)
    args = parser.parse_args()
    cases = []
    for t, pe, faces in CASES:
        for name, variant in VARIANTS.items():
            options = {"thickness": t, "Pe": pe, "faces": faces, "memory_limit": args.memory_limit, **variant}
            if "tip_levels" in variant:  # the default levels + 6 (ngcrack.Discretization.resolved_tip_levels)
                import math

                smallest = min(1.0, 1 / pe)
                levels = max(1, math.ceil(math.log(1e-3 * smallest / 0.05) / math.log(0.3)))
                options["tip_levels"] = levels + 6
            cases.append((name, options))
    rows = run_all([o for _, o in cases], RESULTS / "sheet_convergence_runs.jsonl")
    table = []
    for (t, pe, faces) in CASES:
        mine = [(name, row) for (name, o), row in zip(cases, rows)
                if (o["thickness"], o["Pe"], o["faces"]) == (t, pe, faces)]
        good = [r for _, r in mine if "error" not in r]
        if not good:
            continue
        reference = max(good, key=lambda r: r["ndof"])
        for name, row in mine:
            if "error" in row:
                table.append({"thickness": t, "Pe": pe, "faces": faces, "variant": name, "error": row["error"]})
                continue
            table.append({"thickness": t, "Pe": pe, "faces": faces, "t_over_lss": row["t_over_lss"],
                          "variant": name, "layers": row["layers"], "ndof": row["ndof"],
                          "J_over_Je": row["J_over_Je"], "J_mid_over_Je": row["J_mid_over_Je"],
                          "J_surface_over_Je": row["J_surface_over_Je"], "J_spread": row["J_spread"],
                          "change_to_reference": row["J_over_Je"] - reference["J_over_Je"],
                          "mid_change_to_reference": row["J_mid_over_Je"] - reference["J_mid_over_Je"],
                          "wall_s": row["wall_s"], "solve_s": row["solve_s"], "peak_rss_gib": row["peak_rss_gib"],
                          "memory_estimate_gib": row["memory_estimate_gib"], "inverse": row["inverse"]})
    write_rows(RESULTS / "sheet_convergence.csv", table)
    (RESULTS / "sheet_convergence_machine.json").write_text(json.dumps(machine_info(), indent=1) + "\n")
    for row in table:
        print(row)


if __name__ == "__main__":
    main()
