"""R study of the crack-tip model with the permeable cohesive zone: J*_tip and the domain J*
on single discs of radius R (no extrapolation), K_e/(G sqrt(l_c)) = 1.095, nu = 0.2414,
plane stress, the default TipDiscretization otherwise.  Shows where J*(R) starts to fall
like 1/R (the inner disc of the extrapolation, ngcrack.models.tip.asymptotic_radius) and
the extrapolants in 1/R between successive discs.  Appends to
benchmarks/archive/results/tip_zone_radius.csv (rows there already are skipped).

    OPENBLAS_NUM_THREADS=1 nice -n 10 python benchmarks/archive/tip_zone_radius.py --ratio 1e4 --order 3 \\
        --radii 1e2,1e3,1e4,3e4,1e5
"""

from __future__ import annotations

import argparse
import csv
import time
from pathlib import Path

import ngcrack as nc
from ngcrack.models import tip

KE, NU = 1.095, 0.2414
COLUMNS = ("lc_over_lss", "order", "R", "J_tip", "J_domain", "ndof", "wall_s")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ratio", type=float, required=True)
    ap.add_argument("--order", type=int, default=3)
    ap.add_argument("--radii", default="1e2,1e3,1e4,3e4,1e5")
    ap.add_argument("--output", default=str(Path(__file__).parent / "results" / "tip_zone_radius.csv"))
    args = ap.parse_args()
    out = Path(args.output)
    done = set()
    if out.exists():
        with open(out) as fh:
            done = {(float(r["lc_over_lss"]), int(r["order"]), float(r["R"])) for r in csv.DictReader(fh)}
    new = not out.exists()
    prob = nc.TipProblem(stress_intensity=KE, poisson_ratio=NU, lc_over_lss=args.ratio)
    disc = nc.TipDiscretization(order=args.order, radius_extrapolation="off")
    with open(out, "a", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=COLUMNS)
        if new:
            w.writeheader()
        for R in (float(v) for v in args.radii.split(",")):
            if (args.ratio, args.order, R) in done:
                continue
            t = time.perf_counter()
            sol = tip._solve_disc(prob, disc, R, keep=False, snapshot=False)
            row = {"lc_over_lss": args.ratio, "order": args.order, "R": R, "J_tip": sol["J_star"],
                   "J_domain": sol["J_domain"], "ndof": sol["ndof"], "wall_s": time.perf_counter() - t}
            w.writerow(row)
            fh.flush()
            print(row, flush=True)
    with open(out) as fh:
        rows = sorted((float(r["R"]), float(r["J_tip"])) for r in csv.DictReader(fh)
                       if float(r["lc_over_lss"]) == args.ratio and int(r["order"]) == args.order)
    for (r1, j1), (r2, j2) in zip(rows, rows[1:]):
        q = r2 / r1
        print(f"R = {r1:g}, {r2:g}: extrapolant in 1/R {j2 + (j2 - j1) / (q - 1):.7g}")


if __name__ == "__main__":
    main()
