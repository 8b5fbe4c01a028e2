"""Accuracy and cost of the default discretisation against a converged reference.

For each condition, face case and Peclet number: one default solve (timed) and one
reference solve (order 8, the crack-face wake layers on, strip twice as long).  The
reference settings converge: orders 8 and 10 agree to 5e-7 at Pe = 1e4 and 1e6 in
both conditions (immersed, the hardest case).  Writes benchmarks/results/defaults.csv and prints a Markdown table.

    OPENBLAS_NUM_THREADS=1 python benchmarks/defaults.py            # full grid
    OPENBLAS_NUM_THREADS=1 python benchmarks/defaults.py --quick    # three Pe
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import ngsolve

import ngcrack as nc
from results_io import write_rows  # benchmarks/ is on sys.path

REFERENCE = nc.Discretization(order=8, wake="on", length=80.0)
PECLET = [1e-3, 1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="Pe = 1e-3, 1, 1e6 only")
    parser.add_argument("--timing-only", action="store_true",
                        help="default solves only (no reference): for timing on an idle machine")
    parser.add_argument("--output", default=str(Path(__file__).parent / "results" / "defaults.csv"))
    args = parser.parse_args()
    peclets = [1e-3, 1.0, 1e6] if args.quick else PECLET
    rows = []
    for condition in ("stress", "strain"):
        for faces in ("immersed", "not-immersed"):
            for pe in peclets:
                problem = nc.StripProblem(peclet=pe, faces=faces, condition=condition)
                nc.solve(problem, snapshot=False, keep_solution=False)  # warm-up (JIT, caches)
                t0 = time.perf_counter()
                default = nc.solve(problem, snapshot=False, keep_solution=False)
                wall = time.perf_counter() - t0
                ref = default if args.timing_only else nc.solve(problem, REFERENCE, snapshot=False,
                                                                 keep_solution=False)
                row = {"condition": condition, "faces": faces, "Pe": pe,
                       "J_over_Je": default.J_over_Je, "J_reference": ref.J_over_Je,
                       "error": abs(default.J_over_Je - ref.J_over_Je),
                       "spread": default.J_spread, "ndof": default.ndof, "wall_s": wall,
                       "ndof_reference": ref.ndof}
                rows.append(row)
                print(f"{condition:6s} {faces:12s} Pe={pe:8.0e} J/Je={row['J_over_Je']:.7f} "
                      f"ref={row['J_reference']:.7f} err={row['error']:.1e} "
                      f"spread={row['spread']:.1e} ndof={row['ndof']} {wall:.2f}s", flush=True)
    write_rows(args.output, rows)
    print(f"\nmachine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"ngsolve {ngsolve.__version__}")
    print("| condition | faces | Pe | J*/J_e (default) | error vs reference | spread | ndof | wall s |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['condition']} | {r['faces']} | {r['Pe']:.0e} | {r['J_over_Je']:.6f} | "
              f"{r['error']:.1e} | {r['spread']:.0e} | {r['ndof']} | {r['wall_s']:.2f} |")


if __name__ == "__main__":
    main()
