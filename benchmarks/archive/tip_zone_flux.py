"""Experiment: the energy flux through circles r >> l_c of the tip model with a long zone.

For r >> l_c the far field is the undrained K-field with the zone a thin elastic layer,
so the energy flux through the circle r of the exact (infinite-disc) solution is
F(r) = J_e - l_c K_e^2 (1 - m)/(4 pi r) (plane stress m = 2/3, plane strain 1).  The
K-field imposed on the arc r = R rescales the inner solution by (1 + eps): then
J*_tip = (1 + 2 eps) J*_true and F_comp = (1 + 2 eps) F_true, so
J*_flux = J*_tip F_true/F_comp removes the O(1/R) error of the disc truncation.
Prints J*_tip, F_comp(r)/F_true(r) on annuli and the flux-normalised J* per disc.

    OPENBLAS_NUM_THREADS=1 nice -n 10 python benchmarks/archive/tip_zone_flux.py --ratio 1e4 --order 3 --radii 1e2,1e3
"""

from __future__ import annotations

import argparse
import json
import math
import time

import ngsolve as ngs

import ngcrack as nc
from ngcrack.models import tip
from ngcrack.physics.jintegral import j_integrand
from ngcrack.physics.law import undrained_j_elastic

KE, NU = 1.095, 0.2414


def annulus_flux(law, mesh, u, mu, a, b, order):
    """Weighted mean of the (full-crack) energy flux through circles a < r < b."""
    r = ngs.sqrt(ngs.x ** 2 + ngs.y ** 2)
    t = (r - a) / (b - a)
    inside = ngs.IfPos(r - a, ngs.IfPos(b - r, 1.0, 0.0), 0.0)
    dq = -140 * t ** 3 * (1 - t) ** 3 / (b - a) * inside
    gq = ngs.CF((dq * ngs.x / r, dq * ngs.y / r))
    zero = ngs.CF(0.0)
    with ngs.TaskManager():
        state = {"u1": u[0], "u2": u[1], "mu": mu}
        return 2.0 * ngs.Integrate(j_integrand(law, state, zero, gq), mesh, order=order)


def weighted_true(a, b, je, lc, ke, mfac, n=2000):
    """The same weight on F_true(r) = J_e - l_c K^2 (1 - m)/(4 pi r)."""
    total = wsum = 0.0
    for i in range(n):
        t = (i + 0.5) / n
        r = a + t * (b - a)
        w = 140 * t ** 3 * (1 - t) ** 3
        total += w * (je - lc * ke ** 2 * (1 - mfac) / (4 * math.pi * r))
        wsum += w
    return total / wsum


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ratio", type=float, default=1e4)
    ap.add_argument("--order", type=int, default=3)
    ap.add_argument("--radii", default="1e2,1e3")
    ap.add_argument("--output", default=None)
    args = ap.parse_args()
    prob = nc.TipProblem(stress_intensity=KE, poisson_ratio=NU, lc_over_lss=args.ratio)
    disc = nc.TipDiscretization(order=args.order, radius_extrapolation="off")
    rows = []
    for R in (float(v) for v in args.radii.split(",")):
        t0 = time.perf_counter()
        sol = tip._solve_disc(prob, disc, R, keep=True, snapshot=False)
        mesh, gfu, law = sol["mesh"], sol["gfu"], sol["law"]
        s = prob.largest_length
        ke = prob.stress_intensity / math.sqrt(s)
        lc = prob.l_c / s
        mfac = 2.0 / 3.0 if prob.condition == "stress" else 1.0
        je = undrained_j_elastic(ke, prob.condition)
        U1, U2, MU = gfu.components
        intorder = 2 * (disc.order + disc.resolved_displacement_offset(prob.zone)) + 4
        annuli = []
        for a_frac, b_frac in ((0.01, 0.03), (0.03, 0.1), (0.1, 0.3), (0.3, 0.7), (0.5, 0.95)):
            a, b = a_frac * R, b_frac * R
            fc = annulus_flux(law, mesh, (U1, U2), MU, a, b, intorder)
            ft = weighted_true(a, b, je, lc, ke, mfac)
            annuli.append({"a": a, "b": b, "F_comp": fc / je, "F_true": ft / je, "ratio": fc / ft})
        jstar = sol["J_star"]
        corr = {f"{x['a']:g}-{x['b']:g}": jstar / x["ratio"] for x in annuli}
        row = {"ratio": args.ratio, "order": args.order, "R": R, "J_tip": jstar, "J_domain": sol["J_domain"],
               "annuli": annuli, "J_flux": corr, "ndof": sol["ndof"], "wall_s": time.perf_counter() - t0}
        rows.append(row)
        print(json.dumps(row), flush=True)
    if args.output:
        with open(args.output, "a") as fh:
            for row in rows:
                fh.write(json.dumps(row) + "\n")


if __name__ == "__main__":
    main()
