"""Solver time of one strip solve at the default tolerance, at every Pe of the defaults grid.

    OPENBLAS_NUM_THREADS=1 python benchmarks/solve_times.py             # 40 cases, 3 repeats each
    OPENBLAS_NUM_THREADS=1 python benchmarks/solve_times.py --repeats 1

The goal of the speed issue: one strip solve at the default tolerance (``ngcrack run``'s
``--tol 1e-4``) under 0.3 s of solver time at every Pe.  For each case of benchmarks/defaults.py
(plane stress and strain, both face cases, Pe = 1e-3 ... 1e6, nu = 0.2414) this solves on
``Discretization.for_tolerance(problem, 1e-4)`` in this process, after one warm-up solve, and
records the solver time (``timings["solve_s"]``: the factorisation and the solve of the condensed
system with its residual check; the median and the largest of the repeats), the assembly time
beside it, the dofs, and the error against the converged reference of defaults.csv.  NGSolve runs
on the machine's threads, as ``ngcrack run``.

Writes benchmarks/results/solve_times.csv and solve_times_machine.json.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import statistics
import sys
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import ngcrack as nc

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from results_io import machine_info, write_rows  # noqa: E402

GOAL_S = 0.3
TOL = 1e-4


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--output", default=str(HERE / "results" / "solve_times.csv"))
    args = parser.parse_args()
    load_start = os.getloadavg()
    with open(HERE / "results" / "defaults.csv") as fh:
        cases = [(r["condition"], r["faces"], float(r["Pe"]), float(r["J_reference"])) for r in csv.DictReader(fh)]
    warm = nc.StripProblem(peclet=1.0)
    nc.solve(warm, nc.Discretization.for_tolerance(warm, TOL), snapshot=False, keep_solution=False)
    rows = []
    for condition, faces, pe, reference in cases:
        problem = nc.StripProblem(peclet=pe, faces=faces, condition=condition)
        disc = nc.Discretization.for_tolerance(problem, TOL)
        results = [nc.solve(problem, disc, snapshot=False, keep_solution=False) for _ in range(args.repeats)]
        solve = [r.timings["solve_s"] for r in results]
        row = {"condition": condition, "faces": faces, "Pe": pe, "tol": TOL, "order": disc.order, "wake": disc.wake,
               "tip_depth": disc.tip_depth, "ndof": results[0].ndof, "solve_s": statistics.median(solve),
               "solve_s_max": max(solve),
               "assemble_s": statistics.median(r.timings["assemble_s"] for r in results),
               "wall_s": statistics.median(r.timings["wall_s"] for r in results),
               "J_over_Je": results[0].J_over_Je, "J_reference": reference,
               "error": abs(results[0].J_over_Je - reference)}
        row["within_0_3_s"] = row["solve_s"] <= GOAL_S
        rows.append(row)
        print(f"{condition} {faces:12s} Pe={pe:<8g} p={disc.order} ndof={row['ndof']:6d} solve "
              f"{row['solve_s']:.3f} s (max {row['solve_s_max']:.3f}) assemble {row['assemble_s']:.3f} s "
              f"error {row['error']:.1e}", flush=True)
    out = write_rows(args.output, rows)
    info = machine_info(load_average_start=list(load_start), load_average_end=list(os.getloadavg()),
                        repeats=args.repeats, goal_s=GOAL_S)
    (out.parent / (out.stem + "_machine.json")).write_text(json.dumps(info, indent=1) + "\n")
    over = [r for r in rows if not r["within_0_3_s"]]
    print(f"{len(rows) - len(over)} of {len(rows)} under {GOAL_S} s of solver time; largest "
          f"{max(r['solve_s'] for r in rows):.3f} s; wrote {out}")


if __name__ == "__main__":
    main()
