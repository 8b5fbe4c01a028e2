"""Crack-tip model with the permeable cohesive zone: the data of Fig. 10a/b and the radius study.

Fig. 10a: J*/J_e against l_c/l_ss at K_e/(G sqrt(l_c)) = 1.095, nu = 0.2414, plane stress,
immersed faces.  Fig. 10b: the strip (l_c/h = 1e-5, eps_inf = 1e-3) against the tip model
mapped by l_c/l_ss = 1e-5 Pe.  Radius study: R = 100 (extrapolated from 100 and 1e3) against the default
R = 1e3 (from 1e3 and 1e4) max(l_c, l_ss), and the mesh (size ratio 0.5, the default,
against 0.25).  Writes benchmarks/results/tip_zone.csv.

    OPENBLAS_NUM_THREADS=1 python benchmarks/tip_zone.py            # everything (~20 min)
    OPENBLAS_NUM_THREADS=1 python benchmarks/tip_zone.py --quick    # Fig. 10a only

The tip model's discretisation with a zone changed (face layers along the whole zone and crack
face, the zone's opening on the arc, J* extrapolated from R and 10 R to an infinite disc:
see TipDiscretization); the numbers it measured before (J*/J_e = 0.018813 at l_c/l_ss = 1e3,
0.005966 at 1e4, 0.002528 at 1e5, moving with the order) were wrong by 17 %, 84 % and 3x, and
benchmarks/results/tip_zone.csv, written by them, was removed.  The converged values and
their order study are in benchmarks/tip_zone_orders.py (results/tip_zone_orders.csv); run this
script again to rewrite tip_zone.csv with the Fig. 10b strip points and the radius and mesh
variants.
"""

from __future__ import annotations

import argparse
import csv
import time
from pathlib import Path

import ngcrack as nc

KE, NU = 1.095, 0.2414


def tip(x, **disc):
    t = time.perf_counter()
    r = nc.solve(nc.TipProblem(stress_intensity=KE, poisson_ratio=NU, lc_over_lss=x),
                 nc.TipDiscretization(**disc), snapshot=False, keep_solution=False)
    return {"model": "tip", "lc_over_lss": x, "Pe": 1e5 * x, **{k: v for k, v in disc.items()},
            "J_over_Je": r.J_over_Je, "J_domain_over_Je": r.J_domain_over_Je, "J_spread": r.J_spread,
            "delta_tip_norm": r.delta_tip_norm, "newton_iterations": r.newton_iterations,
            "ndof": r.ndof, "wall_s": time.perf_counter() - t}


def strip(pe):
    r = nc.solve(nc.StripProblem(peclet=pe, cohesive_length=1e-5, applied_strain=1e-3),
                 snapshot=False, keep_solution=False)
    return {"model": "strip", "lc_over_lss": 1e-5 * pe, "Pe": pe, "J_over_Je": r.J_over_Je,
            "J_domain_over_Je": r.J_domain_over_Je, "J_spread": r.J_spread,
            "delta_tip_norm": r.delta_tip_norm, "newton_iterations": r.newton_iterations,
            "ndof": r.ndof, "wall_s": r.wall_s}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="Fig. 10a only")
    args = parser.parse_args()
    rows = [tip(x) for x in (1e-3, 1e-2, 1e-1, 1.0, 10.0, 1e2, 1e3, 1e4, 1e5)]
    if not args.quick:
        rows += [strip(pe) for pe in (1e4, 1e5, 1e6)]
        rows += [tip(x, radius=100.0) for x in (1e-3, 1e2)]
        rows += [tip(x, size_ratio=0.25) for x in (1e-3, 1.0, 1e2)]
    keys = sorted({k for r in rows for k in r})
    out = Path(__file__).parent / "results" / "tip_zone.csv"
    out.parent.mkdir(exist_ok=True)
    with open(out, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    print("| model | l_c/l_ss | Pe | radius | size | J*/J_e | domain J*/J_e | spread | Newton |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['model']} | {r['lc_over_lss']:g} | {r['Pe']:g} | {r.get('radius', '')} | "
              f"{r.get('size_ratio', '')} | {r['J_over_Je']:.6f} | {r['J_domain_over_Je']:.6f} | "
              f"{r['J_spread']:.1e} | {r['newton_iterations']} |")


if __name__ == "__main__":
    main()
