"""Crack-tip model with the permeable cohesive zone: the data of Fig. 10a/b and the radius study.

Fig. 10a: J*/J_e against l_c/l_ss at K_e/(G sqrt(l_c)) = 1.095, nu = 0.2414, plane stress,
immersed faces.  Fig. 10b: the strip (l_c/h = 1e-5, eps_inf = 1e-3) against the tip model
mapped by l_c/l_ss = 1e-5 Pe.  Radius study: R = 100 and 1e3 max(l_c, l_ss), and the mesh
(size ratio 0.5, the default, against 0.25).  Writes benchmarks/results/tip_zone.csv.

    OPENBLAS_NUM_THREADS=1 python benchmarks/tip_zone.py            # everything (~20 min)
    OPENBLAS_NUM_THREADS=1 python benchmarks/tip_zone.py --quick    # Fig. 10a only

Measured (this machine, loaded, order 5, R = 1e3 max(l_c, l_ss), 10 tip levels; the fast
limit without a zone is 2(1+nu)/3 = 0.827600; J* domains (0.5, 2, 8) max(l_c, l_ss), and
(1/64, 1/16, 1/4) l_c for l_c/l_ss > 1, with no grading circle within 20 % of them):

| l_c/l_ss | J*/J_e (5.8) | domain J*/J_e | spread  | Newton |
|----------|--------------|---------------|---------|--------|
| 1e-3     | 0.826505     | 0.826505      | 1.8e-09 | 3      |
| 1e-2     | 0.820923     | 0.820923      | 8.8e-11 | 3      |
| 1e-1     | 0.783309     | 0.783309      | 1.1e-10 | 4      |
| 1        | 0.607506     | 0.607506      | 3.1e-09 | 4      |
| 10       | 0.274400     | 0.274400      | 3.5e-11 | 5      |
| 1e2      | 0.075098     | 0.075098      | 2.3e-09 | 6      |
| 1e3      | 0.018813     | 0.018813      | 9.7e-07 | 6      |
| 1e4      | 0.005966     | 0.005966      | 7.4e-06 | 6      |
| 1e5      | 0.002528     | 0.002526      | 1.1e-03 | 6      |

For l_c/l_ss >= 1e2 the two J* agree but move with the order: 1e2: 0.07577, 0.07510,
0.07478 at p = 4, 5, 6; 1e3: 0.0200, 0.0188, 0.0180, 0.0175 at p = 4..7 (the zone's
solvent layers, of thickness ~ sqrt(l_ss x1) along the zone, converge only
algebraically): about 0.5 % and 6 % discretisation error at order 5.  Before the J*
domains shrank, at 1e3 the domain J* failed (spread 4.3) because (0.5, 2, 8) l_c crossed
those layers.

Fig. 10b (strip at the default Discretization; tip as above):

| Pe   | l_c/l_ss | strip J*/J_e | tip J*/J_e | tip/strip - 1 |
|------|----------|--------------|------------|---------------|
| 1e4  | 0.1      | 0.785097     | 0.783309   | -0.23 %       |
| 1e5  | 1        | 0.609294     | 0.607506   | -0.29 %       |
| 1e6  | 10       | 0.275207     | 0.274400   | -0.29 %       |

Radius (measured before the J* domains with a zone changed): at l_c/l_ss = 1e-3, R = 100
gives 0.822869 against 0.825718 at R = 1e3 (a change of 2.8e-3, falling like 1/R as
without a zone, so about 3e-4 remains at R = 1e3); at l_c/l_ss = 1e2, 0.074517 against
0.075086 (7.6e-3 relative).  At l_c/l_ss >= 1e2 the mesh, not R, dominates: size ratio
0.25 moves J*/J_e by 0.44 % at 1e2.  1e5 (Pe = 1e10) agrees to 1.1e-3 between the two J*
and is flagged for path dependence (spread 1.1e-3 > 1e-3).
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
