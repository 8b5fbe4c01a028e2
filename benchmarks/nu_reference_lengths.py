"""The converged J*/J_e of the strip at nu = 0.1, Pe = 1e5, immersed faces, plane stress (the
case of ``--tol`` at a low Poisson ratio in tests/test_tolerance.py): orders 8-10 with the
crack-face wake layers at strip lengths 40-640 max(h, l_ss), a converged value independent of
the tolerance table's reference (order 8, length 80).  Writes
benchmarks/results/nu_reference_lengths.csv.

    OPENBLAS_NUM_THREADS=1 python benchmarks/nu_reference_lengths.py     # minutes
"""

from __future__ import annotations

import os
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import ngcrack as nc
from results_io import write_rows  # benchmarks/ is on sys.path

RUNS = [(8, 40.0), (8, 80.0), (9, 80.0), (10, 80.0), (8, 160.0), (9, 160.0), (10, 160.0),
        (8, 320.0), (9, 320.0), (10, 320.0), (8, 640.0)]
"""(order, length) of each solve."""


def main():
    problem = nc.StripProblem(peclet=1e5, faces="immersed", condition="stress", poisson_ratio=0.1)
    rows = []
    for order, length in RUNS:
        r = nc.solve(problem, nc.Discretization(order=order, wake="on", length=length), snapshot=False,
                     keep_solution=False)
        rows.append({"nu": 0.1, "Pe": 1e5, "faces": "immersed", "condition": "stress", "order": order,
                     "length": length, "wake": "on", "ndof": r.ndof, "J_over_Je": r.J_over_Je,
                     "J_spread": r.J_spread, "wall_s": r.wall_s})
        print(f"order {order} length {length:g}: ndof {r.ndof} J*/J_e {r.J_over_Je:.8f}", flush=True)
    write_rows(Path(__file__).parent / "results" / "nu_reference_lengths.csv", rows)


if __name__ == "__main__":
    main()
