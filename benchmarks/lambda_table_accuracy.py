"""Accuracy of the shipped Lambda(Pe, nu) tables: interpolation against direct solves off the grid.

    OPENBLAS_NUM_THREADS=1 python benchmarks/lambda_table_accuracy.py [--condition stress] [--store FILE.h5]

Off-grid points: the midpoints in log10 Pe of every interval of the table's Pe grid, at
nu = 0.2414 (on the nu grid: only the Pe interpolation), and at nu = 0.05, 0.2, 0.3, 0.4
(between nu nodes) at every fourth midpoint, both face cases.  Prints the largest and the
median relative error per face case and nu, and the worst point.
"""

from __future__ import annotations

import argparse

import numpy as np

import ngcrack as nc
from ngcrack.io.tables import lambda_table


def main(argv=None):
    parser = argparse.ArgumentParser()
    parser.add_argument("--condition", default="stress")
    parser.add_argument("--store", default="/tmp/lambda_offgrid.h5")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--quick", action="store_true",
                        help="fewer points: every second midpoint at nu = 0.2414, every fourth at "
                             "nu = 0.05, 0.3 (80 solves)")
    args = parser.parse_args(argv)
    table = lambda_table(args.condition)
    lp = np.log10(table.peclet)
    mids = 10 ** (0.5 * (lp[1:] + lp[:-1]))
    between = [0.05, 0.3] if args.quick else [0.05, 0.2, 0.3, 0.4]
    points = nc.grid(faces="both", condition=args.condition, nu=[0.2414],
                     Pe=[float(f"{m:.12g}") for m in (mids[::2] if args.quick else mids)])
    points += nc.grid(faces="both", condition=args.condition, nu=between,
                      Pe=[float(f"{m:.12g}") for m in mids[1::4]])
    report = nc.sweep(points, store=args.store, workers=args.workers)
    worst = {}
    errors = {}
    for row in report.rows:
        if row["status"] != "ok":
            continue
        interp = float(table(row["faces"], row["Pe"], row["nu"]))
        err = abs(interp / row["J_over_Je"] - 1)
        errors.setdefault((row["faces"], row["nu"]), []).append(err)
        if err > worst.get("err", -1):
            worst = {"err": err, "row": (row["faces"], row["nu"], row["Pe"], row["J_over_Je"], interp)}
    print(f"plane {args.condition}: |interpolated / direct - 1| at off-grid points")
    print(f"{'faces':>13} {'nu':>7} {'n':>3} {'max':>9} {'median':>9}")
    for (faces, nu), e in sorted(errors.items()):
        print(f"{faces:>13} {nu:7.4g} {len(e):3d} {max(e):9.2e} {np.median(e):9.2e}")
    print("worst:", worst)


if __name__ == "__main__":
    main()
