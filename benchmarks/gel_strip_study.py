"""Verification studies of the finite-strain gel strip (ngcrack.models.gel_strip), written to
benchmarks/results/gel_<study>.csv (one row per solve) and printed:

- small:  lam = 1 + eps against the linear strip at the same Pe and the gel's nu (sharp tip);
- slow:   Pe = 1e-3 at lam = 1.2, 1.5 against the exact slow limit (notched, strip of 40 l_ss);
- notch:  plane stress at Pe = 1, 10 and lam = 1.3, 1.5 over the notch radius r_n;
- order:  J*/J_e over the order at lam = 1.3, Pe = 1, plane stress, r_n = 0.02;
- time:   the lam = 1.3, Pe = 10 plane-stress solve (notch 0.02 h and sharp) and the linear one at the same Pe;
- sharp:  the sharp tip over the tip refinement and the stretch, plane stress and strain;
- map:    J*_gel/J*_linear at lam = 1.1, 1.3, 1.5, Pe = 1, 10 for three gels (plane stress, immersed).

Usage: python benchmarks/gel_strip_study.py STUDY [--order K] [--quick]
"""

from __future__ import annotations

import argparse
import csv
import sys
import time
from pathlib import Path

import ngcrack
from ngcrack.errors import SolveError
from ngcrack.models.gel_strip import GelDiscretization, GelStripProblem, solve_gel_strip
from ngcrack.physics.gel import GelLaw

RESULTS = Path(__file__).resolve().parent / "results"
GEL = GelLaw(N_Omega=1e-3, chi=0.2)
FIELDS = ["study", "condition", "faces", "peclet", "stretch", "notch_radius", "order", "tip_levels", "maxh",
          "J_over_Je",
          "J_spread", "J_linear_over_Je", "slow_limit", "load_steps", "newton_iterations", "ndof", "wall_s", "cpu_s",
          "factorisations", "error"]


def _row(study, problem, disc, result=None, linear=None, wall=None, error="", cpu=None):
    row = dict(study=study, condition=problem.condition, faces=problem.faces, peclet=problem.peclet,
               stretch=problem.stretch, notch_radius=problem.notch_radius, order=disc.order, maxh=disc.maxh,
               tip_levels=disc.tip_levels if problem.notch_radius == 0 else "",
               J_linear_over_Je=linear, wall_s=wall, cpu_s=cpu, error=error)
    if result is not None:
        gel = result.gel  # J_spread: (max - min)/|mean| over the domains (absolute before 2026-12-24)
        row.update(J_over_Je=result.J_over_Je, J_spread=result.J_spread, slow_limit=gel.slow_limit,
                   load_steps=gel.load_steps, newton_iterations=result.newton_iterations, ndof=result.ndof,
                   factorisations=gel.factorisations)
    return row


def _solve(study, problem, disc, linear=None):
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        result = solve_gel_strip(problem, disc)
    except SolveError as exc:
        return _row(study, problem, disc, wall=time.perf_counter() - t0, error=str(exc).split(": ")[-1],
                    cpu=time.process_time() - c0)
    return _row(study, problem, disc, result, linear, time.perf_counter() - t0, cpu=time.process_time() - c0)


def _linear(problem, order):
    strip = ngcrack.StripProblem(peclet=problem.peclet, poisson_ratio=GEL.nu, condition=problem.condition,
                                 faces=problem.faces)
    return ngcrack.solve(strip, ngcrack.Discretization(order=order)).J_over_Je


def study_small(args):
    for condition in ("stress", "strain"):
        for faces in ("immersed", "not-immersed"):
            for pe in (1.0, 10.0):
                for eps in (1e-4, 2e-4, 4e-4):
                    p = GelStripProblem(law=GEL, stretch=1 + eps, peclet=pe, condition=condition, faces=faces,
                                        notch_radius=0.0)
                    disc = GelDiscretization(order=args.order, tip_levels=8)
                    yield _solve("small", p, disc, _linear(p, args.order + 2))


def study_slow(args):
    for condition in ("stress", "strain"):
        for lam in (1.2, 1.5):
            p = GelStripProblem(law=GEL, stretch=lam, peclet=1e-3, condition=condition, notch_radius=0.02)
            yield _solve("slow", p, GelDiscretization(order=args.order))


def study_notch(args):
    for pe in (1.0, 10.0):
        for lam in (1.3, 1.5):
            for rn in (0.04, 0.02, 0.01, 0.005):
                p = GelStripProblem(law=GEL, stretch=lam, peclet=pe, condition="stress", notch_radius=rn)
                yield _solve("notch", p, GelDiscretization(order=args.order))


def study_order(args):
    for k in (1, 2, 3, 4, 5):
        p = GelStripProblem(law=GEL, stretch=1.3, peclet=1.0, condition="stress", notch_radius=0.02)
        yield _solve("order", p, GelDiscretization(order=k))  # (a notch: no tip levels)


def study_time(args):
    for rn, k, first in ((0.02, 2, 0.05), (0.02, 2, 0.3), (0.02, 3, 0.05), (0.02, 3, 0.3), (0.0, 2, 0.05),
                         (0.0, 2, 0.3), (0.0, 3, 0.05)):
        p = GelStripProblem(law=GEL, stretch=1.3, peclet=10.0, condition="stress", notch_radius=rn)
        t0, c0 = time.perf_counter(), time.process_time()
        linear = _linear(p, k + 2)
        t_linear, c_linear = time.perf_counter() - t0, time.process_time() - c0
        row = _solve("time", p, GelDiscretization(order=k, first_step=first), linear)
        row["error"] = (f"first step {first}; linear solve (order {k + 2}) {t_linear:.2f} s wall, "
                        f"{c_linear:.2f} s cpu")
        yield row


def study_sharp(args):
    cases = ((1.0, "stress", "immersed", 1.3, 4), (1.0, "stress", "immersed", 1.3, 6),
             (1.0, "stress", "immersed", 1.3, 8), (1.0, "stress", "immersed", 1.5, 4),
             (10.0, "stress", "immersed", 1.3, 4), (10.0, "stress", "immersed", 1.5, 4),
             (1.0, "strain", "immersed", 1.5, 4), (1.0, "stress", "not-immersed", 1.5, 4))
    for pe, condition, faces, lam, levels in cases:
        p = GelStripProblem(law=GEL, stretch=lam, peclet=pe, condition=condition, faces=faces, notch_radius=0.0)
        yield _solve("sharp", p, GelDiscretization(order=args.order, tip_levels=levels))


def study_map(args):
    """A first cut of the validity map: three gels, plane stress, immersed, sharp tip."""
    for n_omega, chi in ((1e-3, 0.2), (1e-3, 0.4), (1e-2, 0.4)):
        law = GelLaw(N_Omega=n_omega, chi=chi)
        for pe in (1.0, 10.0):
            linear = None
            for lam in (1.1, 1.3, 1.5):
                p = GelStripProblem(law=law, stretch=lam, peclet=pe, condition="stress", notch_radius=0.0)
                if linear is None:
                    strip = ngcrack.StripProblem(peclet=pe, poisson_ratio=law.nu, condition="stress")
                    linear = ngcrack.solve(strip, ngcrack.Discretization(order=args.order + 2)).J_over_Je
                row = _solve("map", p, GelDiscretization(order=args.order), linear)
                row["error"] = row["error"] or f"N_Omega = {n_omega:g}, chi = {chi:g}, nu = {law.nu:.5f}"
                yield row


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study", choices=["small", "slow", "notch", "order", "time", "sharp", "map"])
    parser.add_argument("--order", type=int, default=3)
    parser.add_argument("--tag", default="")
    args = parser.parse_args(argv)
    RESULTS.mkdir(exist_ok=True)
    out = RESULTS / f"gel_{args.study}{args.tag}.csv"
    with open(out, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=FIELDS)
        writer.writeheader()
        for row in globals()[f"study_{args.study}"](args):
            writer.writerow(row)
            f.flush()
            print({k: v for k, v in row.items() if v not in (None, "")}, flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
