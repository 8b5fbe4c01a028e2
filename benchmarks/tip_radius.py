"""Crack-tip model: the error in K_I/K_e against the disc radius R (the choice of the default).

For plane stress and plane strain and nu = 0, 0.25, 0.45: one solve per radius
R/l_ss = 10 ... 1e4 at the default order, the error against the exact
K_I/K_e = E~/E~_u (2(1+nu)/3 plane stress (6.2), 1/(2(1-nu)) plane strain), the
scaled error err * R (constant if the error falls like l_ss/R), Richardson
extrapolation in R with that rate from (R, 2R), and the discretisation error at
fixed R (order 7 and a finer mesh).  Writes benchmarks/results/tip_radius.csv and
prints Markdown tables.

    OPENBLAS_NUM_THREADS=1 python benchmarks/tip_radius.py            # full study (~3 min)
    OPENBLAS_NUM_THREADS=1 python benchmarks/tip_radius.py --quick    # nu = 0 only

Measured (this machine, order 5, ring ratio 2, size ratio 0.5, 10 tip levels; error
= K_I/K_e / exact - 1; J*/J_e has twice the relative error):

| condition | nu   | R = 10    | 30        | 100       | 1e3       | 1e4       | err*R (1e3) |
|-----------|------|-----------|-----------|-----------|-----------|-----------|-------------|
| stress    | 0    | -2.32e-02 | -8.24e-03 | -2.39e-03 | -2.34e-04 | -2.7e-05  | -0.23       |
| stress    | 0.25 | -1.49e-02 | -5.31e-03 | -1.56e-03 | -1.53e-04 | -1.7e-05  | -0.15       |
| stress    | 0.45 | -3.82e-03 | -1.37e-03 | -4.10e-04 | -4.07e-05 | -4.3e-06  | -0.04       |
| strain    | 0    | -4.17e-02 | -1.41e-02 | -3.93e-03 | -3.73e-04 | -4.4e-05  | -0.37       |
| strain    | 0.25 | -3.89e-02 | -1.31e-02 | -3.66e-03 | -3.46e-04 | -3.8e-05  | -0.35       |
| strain    | 0.45 | -2.42e-02 | -8.15e-03 | -2.35e-03 | -2.26e-04 | -2.3e-05  | -0.23       |

The error falls like l_ss/R, not (l_ss/R)^(1/2): err * R is constant to 10 % from
R = 10 to 1e4.  (A first version of the geometry without a vertex at the tip, and a
variant with the K-field *traction* instead of displacements on the arc, both
measured on the way: the traction variant also falls like 1/R, with the opposite
sign and 6-8x the size, e.g. +1.9e-3 at R = 1e3, nu = 0 plane stress.)  The
default R = 1e3 leaves at most 3.7e-4 (plane strain, nu = 0) at about 17k dofs and
1-1.5 s per solve; R = 1e4 costs 27k dofs.  Richardson from (R, 2R) with rate 1
removes most of the truncation error (see the table this script prints); it is
not built into the solver because the plain default is already within 1e-3.
See the README section "Crack-tip model" for the current numbers.
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import ngcrack as nc
from ngcrack.physics.limits import fast_limit
from results_io import write_rows  # benchmarks/ is on sys.path

RADII = [10.0, 20.0, 30.0, 100.0, 200.0, 1000.0, 2000.0, 1e4]
PAIRS = [(10.0, 20.0), (100.0, 200.0), (1000.0, 2000.0)]


def run(nu, condition, **disc):
    problem = nc.TipProblem(poisson_ratio=nu, condition=condition)
    t0 = time.perf_counter()
    r = nc.solve(problem, nc.TipDiscretization(**disc), snapshot=False, keep_solution=False)
    wall = time.perf_counter() - t0
    exact = fast_limit(nu, condition)
    return {"condition": condition, "nu": nu, "radius": r.discretization.radius,
            "order": r.discretization.order, "KI_over_Ke": r.KI_over_Ke,
            "err": r.KI_over_Ke / exact - 1, "J_err": r.J_over_Je / exact - 1,
            "J_spread": r.J_spread, "ndof": r.ndof, "wall_s": wall}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="nu = 0 only")
    parser.add_argument("--output", default=str(Path(__file__).parent / "results" / "tip_radius.csv"))
    args = parser.parse_args()
    nus = [0.0] if args.quick else [0.0, 0.25, 0.45]
    run(0.25, "stress", radius=30.0)  # warm-up (JIT, caches)
    rows = []
    for condition in ("stress", "strain"):
        for nu in nus:
            for radius in RADII:
                rows.append(run(nu, condition, radius=radius))
                print(f"{condition} nu={nu} R={radius:g}: err {rows[-1]['err']:+.3e} "
                      f"ndof {rows[-1]['ndof']} {rows[-1]['wall_s']:.2f} s", flush=True)
            # discretisation error at fixed R: order 7, finer grading, more tip levels
            ref = run(nu, condition, radius=1000.0, order=7, size_ratio=0.3, tip_levels=14)
            ref["radius"] = "1000 (order 7, size 0.3, 14 levels)"
            rows.append(ref)
    out = write_rows(args.output, rows)

    print(f"\n{platform.node()}: error of K_I/K_e (order 5 unless stated)\n")
    print("| condition | nu | R/l_ss | error | error * R | J* spread | ndof | wall s |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        scaled = r["err"] * r["radius"] if isinstance(r["radius"], float) else float("nan")
        print(f"| {r['condition']} | {r['nu']:g} | {r['radius']} | {r['err']:+.2e} | {scaled:+.3f} "
              f"| {r['J_spread']:.1e} | {r['ndof']} | {r['wall_s']:.2f} |")
    print("\nRichardson extrapolation in R with rate 1: K(inf) = 2 K(2R) - K(R)\n")
    print("| condition | nu | R, 2R | error at 2R | extrapolated error |")
    print("|---|---|---|---|---|")
    for condition in ("stress", "strain"):
        for nu in nus:
            k = {r["radius"]: r["KI_over_Ke"] for r in rows
                 if r["condition"] == condition and r["nu"] == nu and r["order"] == 5}
            exact = fast_limit(nu, condition)
            for a, b in PAIRS:
                extrapolated = 2 * k[b] - k[a]
                print(f"| {condition} | {nu:g} | {a:g}, {b:g} | {k[b] / exact - 1:+.2e} "
                      f"| {extrapolated / exact - 1:+.2e} |")
    print(f"\nwrote {out}")


if __name__ == "__main__":
    main()
