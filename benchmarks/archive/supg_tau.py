"""The element length in the SUPG parameter tau: L/p (the formulation note) or L/p^2 (ngcrack).

``ngcrack.physics.forms.supg_tau`` takes the effective length of an order-p element of extent L along
the streamline as L/p^SUPG_POWER with SUPG_POWER = 2.  This benchmark measures that choice: for
each power and each Pe, J*/J_e at orders 4..7 of the default strip, against a reference (order 8,
wake layers, strip twice as long, with the same power), in both face cases.  The power that makes
successive orders settle (and agree with the reference) is the one to keep.

    OPENBLAS_NUM_THREADS=1 python benchmarks/archive/supg_tau.py           # Pe = 1e2, 1e4; orders 4..7
    OPENBLAS_NUM_THREADS=1 python benchmarks/archive/supg_tau.py --quick   # Pe = 1e4, immersed, orders 5..7

Writes benchmarks/archive/results/supg_tau.csv.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import ngsolve

import ngcrack as nc
import ngcrack.physics.forms as forms

sys.path.insert(0, str(Path(__file__).parent.parent))  # benchmarks/results_io.py
from results_io import write_rows

REFERENCE = dict(order=8, wake="on", length=80.0)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="Pe = 1e4, immersed, orders 5..7")
    parser.add_argument("--output", default=str(Path(__file__).parent / "results" / "supg_tau.csv"))
    args = parser.parse_args()
    peclets = [1e4] if args.quick else [1e2, 1e4]
    faces_list = ["immersed"] if args.quick else ["immersed", "not-immersed"]
    orders = [5, 6, 7] if args.quick else [4, 5, 6, 7]
    saved = forms.SUPG_POWER
    rows = []
    try:
        for power in (1, 2):
            forms.SUPG_POWER = power
            for faces in faces_list:
                for pe in peclets:
                    problem = nc.StripProblem(peclet=pe, faces=faces)
                    ref = nc.solve(problem, nc.Discretization(**REFERENCE), snapshot=False, keep_solution=False)
                    previous = None
                    for p in orders:
                        res = nc.solve(problem, nc.Discretization(order=p), snapshot=False, keep_solution=False)
                        row = {"power": power, "faces": faces, "Pe": pe, "order": p, "J_over_Je": res.J_over_Je,
                               "J_reference": ref.J_over_Je, "error": abs(res.J_over_Je - ref.J_over_Je),
                               "step": float("nan") if previous is None else abs(res.J_over_Je - previous),
                               "spread": res.J_spread, "ndof": res.ndof}
                        previous = res.J_over_Je
                        rows.append(row)
                        print(f"L/p^{power} {faces:12s} Pe={pe:7.0e} p={p} J/Je={res.J_over_Je:.8f} "
                              f"ref={ref.J_over_Je:.8f} err={row['error']:.1e} step={row['step']:.1e}", flush=True)
    finally:
        forms.SUPG_POWER = saved
    write_rows(args.output, rows)
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, ngsolve {ngsolve.__version__}")


if __name__ == "__main__":
    main()
