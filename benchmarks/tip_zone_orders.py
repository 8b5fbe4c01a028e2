"""Order study of the crack-tip model with the permeable cohesive zone over Fig. 10a's range.

K_e/(G sqrt(l_c)) = 1.095, nu = 0.2414, plane stress, immersed faces, the default
TipDiscretization (face layers, the zone opening on the arc, J* extrapolated from R and
10 R to an infinite disc) at orders 3, 4, 5 (and 6 with --orders): J*_tip/J_e, the domain
J*, the extrapolation's correction and error bar, ndof and time per point.  Appends one row
per solve to benchmarks/results/tip_zone_orders.csv (a row per (l_c/l_ss, order) that is
there already is skipped, so a stopped run resumes).

    OPENBLAS_NUM_THREADS=1 nice -n 10 python benchmarks/tip_zone_orders.py
    OPENBLAS_NUM_THREADS=1 python benchmarks/tip_zone_orders.py --ratios 1e3,1e5 --orders 6
"""

from __future__ import annotations

import argparse
import csv
import time
from pathlib import Path

import ngcrack as nc
from ngcrack.analysis.checks import flag_codes

KE, NU = 1.095, 0.2414
RATIOS = (1e-3, 1e-2, 1e-1, 1.0, 10.0, 1e2, 1e3, 1e4, 1e5)
COLUMNS = ("lc_over_lss", "order", "J_over_Je", "J_domain_over_Je", "J_spread", "delta_tip_norm",
           "J_R", "J_10R", "R_inner", "R_outer", "extrapolation_correction", "extrapolation_error",
           "flag_codes", "ndof", "wall_s")


def solve(x, order):
    t = time.perf_counter()
    r = nc.solve(nc.TipProblem(stress_intensity=KE, poisson_ratio=NU, lc_over_lss=x),
                 nc.TipDiscretization(order=order), snapshot=False, keep_solution=False)
    e = r.diagnostics["radius_extrapolation"]
    return {"lc_over_lss": x, "order": order, "J_over_Je": r.J_over_Je,
            "J_domain_over_Je": r.J_domain_over_Je, "J_spread": r.J_spread,
            "delta_tip_norm": r.delta_tip_norm, "J_R": e["J_over_Je"][0], "J_10R": e["J_over_Je"][1],
            "R_inner": e["radii"][0], "R_outer": e["radii"][1],
            "extrapolation_correction": e["correction"], "extrapolation_error": e["error"],
            "flag_codes": " ".join(flag_codes(r.flags)), "ndof": r.ndof,
            "wall_s": time.perf_counter() - t}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ratios", default=",".join(f"{x:g}" for x in RATIOS))
    parser.add_argument("--orders", default="3,4,5")
    parser.add_argument("--output", default=str(Path(__file__).parent / "results" / "tip_zone_orders.csv"))
    args = parser.parse_args()
    out = Path(args.output)
    done = set()
    if out.exists():
        with open(out) as fh:
            done = {(float(r["lc_over_lss"]), int(r["order"])) for r in csv.DictReader(fh)}
    new = not out.exists()
    with open(out, "a", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=COLUMNS)
        if new:
            w.writeheader()
        for x in (float(v) for v in args.ratios.split(",")):
            for p in (int(v) for v in args.orders.split(",")):
                if (x, p) in done:
                    continue
                row = solve(x, p)
                w.writerow(row)
                fh.flush()
                print(f"{x:g} p={p}: J*/J_e = {row['J_over_Je']:.7g} (domain {row['J_domain_over_Je']:.7g}, "
                      f"R: {row['J_R']:.7g}, 10R: {row['J_10R']:.7g}, bar {row['extrapolation_error']:.1e}) "
                      f"{row['flag_codes']} ndof {row['ndof']} {row['wall_s']:.0f} s", flush=True)


if __name__ == "__main__":
    main()
