"""Verification studies of the finite-strain gel strip (ngcrack.models.gel_strip), written to
benchmarks/results/gel_<study>.csv (one row per solve) and printed:

- small:  lam = 1 + eps against the linear strip at the same Pe and the gel's nu (sharp tip; ``--pe``
          the Pe, default 1, 10; the fast cracks: ``--pe 1e2,1e3,1e4 --order 5 --tag _fast``);
- fast:   lam = 1.3 at Pe = 1e2, 1e3, 1e4 over the order on one mesh (plane stress immersed, plane
          strain not immersed);
- large:  lam = 2 at a few Pe (plane stress and strain, immersed), orders k - 1 and k;
- extreme: Pe = 1e6 at lam = 1 + 1e-4 and 1.3 (plane stress, immersed), orders k - 1 and k;
- slow:   Pe = 1e-3 at lam = 1.2, 1.5 against the exact slow limit (notched, strip of 40 l_ss);
- notch:  plane stress at Pe = 1, 10 and lam = 1.3, 1.5 over the notch radius r_n;
- order:  J*/J_e over the order at lam = 1.3, Pe = 1, plane stress, r_n = 0.02;
- time:   the benchmark of the lam = 1.3, Pe = 10 plane-stress solve (sharp tip) to 1e-3, timed side by side
          with the linear strip's default solve at the same Pe (interleaved repeats): gel_time.csv and
          gel_time_machine.json;
- sharp:  the sharp tip over the tip refinement and the stretch, plane stress and strain;
- map:    J*_gel/J*_linear at lam = 1.1, 1.3, 1.5, Pe = 1, 10 for three gels (plane stress, immersed).

Usage: python benchmarks/gel_strip_study.py STUDY [--order K] [--pe PE,PE] [--tag TAG] [--repeats N]
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import sys
import time
from pathlib import Path

import ngcrack
from ngcrack.errors import SolveError
from ngcrack.models.gel_strip import GelDiscretization, GelStripProblem, gel_strip_mesh, solve_gel_strip
from ngcrack.physics.gel import GelLaw

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results_io import machine_info

RESULTS = Path(__file__).resolve().parent / "results"
GEL = GelLaw(N_Omega=1e-3, chi=0.2)
FIELDS = ["study", "condition", "faces", "peclet", "stretch", "notch_radius", "order", "tip_levels", "maxh",
          "J_over_Je",
          "J_spread", "J_linear_over_Je", "slow_limit", "load_steps", "newton_iterations", "ndof", "wall_s", "cpu_s",
          "factorisations", "tip_levels_resolved", "wake_levels", "error", "command"]


TIME_FIELDS = ["first_step", "J_reference", "J_error", "linear_ndof", "repeats", "linear_wall_s", "linear_cpu_s",
               "ratio_wall", "ratio_cpu", "wall_s_all", "linear_wall_s_all"]


def _row(study, problem, disc, result=None, linear=None, wall=None, error="", cpu=None):
    row = dict(study=study, condition=problem.condition, faces=problem.faces, peclet=problem.peclet,
               stretch=problem.stretch, notch_radius=problem.notch_radius, order=disc.order, maxh=disc.maxh,
               tip_levels=disc.tip_levels if problem.notch_radius == 0 else "",
               J_linear_over_Je=linear, wall_s=wall, cpu_s=cpu, error=error)
    if problem.notch_radius == 0:
        row.update(tip_levels_resolved=disc.resolved_tip_levels(problem.diffusion_length),
                   wake_levels=disc.resolved_wake_levels(problem.diffusion_length))
    if result is not None:
        gel = result.gel  # J_spread: (max - min)/|mean| over the domains (absolute before 2026-12-24)
        row.update(J_over_Je=result.J_over_Je, J_spread=result.J_spread, slow_limit=gel.slow_limit,
                   load_steps=gel.load_steps, newton_iterations=result.newton_iterations, ndof=result.ndof,
                   factorisations=gel.factorisations)
    return row


def _solve(study, problem, disc, linear=None, mesh=None):
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        result = solve_gel_strip(problem, disc, mesh=mesh)
    except SolveError as exc:
        return _row(study, problem, disc, wall=time.perf_counter() - t0, error=str(exc).split(": ")[-1],
                    cpu=time.process_time() - c0)
    return _row(study, problem, disc, result, linear, time.perf_counter() - t0, cpu=time.process_time() - c0)


def _linear(problem, order):
    strip = ngcrack.StripProblem(peclet=problem.peclet, poisson_ratio=GEL.nu, condition=problem.condition,
                                 faces=problem.faces)
    return ngcrack.solve(strip, ngcrack.Discretization(order=order)).J_over_Je


def _peclets(args, default):
    return default if args.pe is None else tuple(float(v) for v in args.pe.split(","))


def study_small(args):
    for condition in (("stress", "strain") if args.condition is None else (args.condition,)):
        for faces in (("immersed", "not-immersed") if args.faces is None else (args.faces,)):
            for pe in _peclets(args, (1.0, 10.0)):
                linear = None
                for eps in (1e-4, 2e-4, 4e-4) if args.eps is None else tuple(float(v) for v in args.eps.split(",")):
                    p = GelStripProblem(law=GEL, stretch=1 + eps, peclet=pe, condition=condition, faces=faces,
                                        notch_radius=0.0)
                    linear = _linear(p, args.order + 2) if linear is None else linear
                    disc = GelDiscretization(order=args.order, tip_levels=8)
                    yield _solve("small", p, disc, linear)


def _orders(study, p, orders, linear=None):
    """The problem at each order on one mesh (the mesh of the highest)."""
    mesh = gel_strip_mesh(p, GelDiscretization(order=max(orders)))
    for k in orders:
        yield _solve(study, p, GelDiscretization(order=k), linear, mesh=mesh)


def study_fast(args):
    for condition, faces in (("stress", "immersed"), ("strain", "not-immersed")):
        if args.condition not in (None, condition):
            continue
        for pe in _peclets(args, (1e2, 1e3, 1e4)):
            p = GelStripProblem(law=GEL, stretch=1.3, peclet=pe, condition=condition, faces=faces)
            yield from _orders("fast", p, (2, 3, 4, 5), _linear(p, 7))


def study_large(args):
    for condition in ("stress", "strain"):
        for pe in _peclets(args, (1.0, 1e2, 1e3)):
            p = GelStripProblem(law=GEL, stretch=2.0, peclet=pe, condition=condition)
            yield from _orders("large", p, (args.order - 1, args.order), _linear(p, 7))


def study_extreme(args):
    for lam in (1.0001, 1.3):
        for pe in _peclets(args, (1e6,)):
            p = GelStripProblem(law=GEL, stretch=lam, peclet=pe, condition="stress")
            yield from _orders("extreme", p, (args.order - 1, args.order), _linear(p, 7))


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


TIME_CASES = ((2, 0.25), (2, 0.3), (3, 0.25))
"""(order, first load step) of the timed gel solves (sharp tip, the default mesh)."""


def _timed(solve):
    t0, c0 = time.perf_counter(), time.process_time()
    out = solve()
    return out, time.perf_counter() - t0, time.process_time() - c0


def study_time(args):
    """lam = 1.3, Pe = 10, plane stress, immersed, sharp tip: the gel solve at each of TIME_CASES and
    the linear strip's default solve (ngcrack.solve, Discretization()) at the same Pe, interleaved
    ``--repeats`` times; the error is against the gel at order 5 (not timed)."""
    p = GelStripProblem(law=GEL, stretch=1.3, peclet=10.0, condition="stress")
    reference = solve_gel_strip(p, GelDiscretization(order=5)).J_over_Je
    strip = ngcrack.StripProblem(peclet=p.peclet, poisson_ratio=GEL.nu, condition=p.condition)
    start = machine_info()
    for k, first in TIME_CASES:
        disc = GelDiscretization(order=k, first_step=first)
        gel, lin = [], []
        for _ in range(args.repeats):
            gel.append(_timed(lambda disc=disc: solve_gel_strip(p, disc)))
            lin.append(_timed(lambda: ngcrack.solve(strip, ngcrack.Discretization())))
        result = gel[0][0]
        g_wall, g_cpu = min(w for _, w, _ in gel), min(c for _, _, c in gel)
        l_wall, l_cpu = min(w for _, w, _ in lin), min(c for _, _, c in lin)
        yield {"study": "time", "condition": p.condition, "faces": p.faces, "peclet": p.peclet, "stretch": p.stretch,
               "notch_radius": 0.0, "order": k, "first_step": first, "J_over_Je": result.J_over_Je,
               "J_reference": reference, "J_error": abs(result.J_over_Je - reference),
               "J_linear_over_Je": lin[0][0].J_over_Je, "load_steps": result.gel.load_steps,
               "newton_iterations": result.newton_iterations, "factorisations": result.gel.factorisations,
               "ndof": result.ndof, "linear_ndof": lin[0][0].ndof, "repeats": args.repeats,
               "wall_s": g_wall, "cpu_s": g_cpu, "linear_wall_s": l_wall, "linear_cpu_s": l_cpu,
               "ratio_wall": g_wall / l_wall, "ratio_cpu": g_cpu / l_cpu,
               "wall_s_all": " ".join(f"{w:.2f}" for _, w, _ in gel),
               "linear_wall_s_all": " ".join(f"{w:.2f}" for _, w, _ in lin)}
    machine = RESULTS / "gel_time_machine.json"
    machine.write_text(json.dumps(machine_info(load_average_start=start["load_average"],
                                               load_average_end=list(os.getloadavg()),
                                               command="python benchmarks/gel_strip_study.py time"), indent=1) + "\n")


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
    parser.add_argument("study", choices=["small", "slow", "notch", "order", "time", "sharp", "map", "fast",
                                          "large", "extreme"])
    parser.add_argument("--order", type=int, default=3)
    parser.add_argument("--pe", default=None, help="comma-separated Pe (small, fast, large, extreme)")
    parser.add_argument("--repeats", type=int, default=3, help="interleaved repeats (time)")
    parser.add_argument("--eps", default=None, help="comma-separated lam - 1 (small; default 1e-4,2e-4,4e-4)")
    parser.add_argument("--condition", default=None, help="one condition only (small, fast)")
    parser.add_argument("--faces", default=None, help="one face case only (small)")
    parser.add_argument("--tag", default="")
    args = parser.parse_args(argv)
    RESULTS.mkdir(exist_ok=True)
    out = RESULTS / f"gel_{args.study}{args.tag}.csv"
    fields = FIELDS + (TIME_FIELDS if args.study == "time" else [])
    with open(out, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        writer.writeheader()
        command = "python benchmarks/gel_strip_study.py " + " ".join(argv if argv is not None else sys.argv[1:])
        for row in globals()[f"study_{args.study}"](args):
            writer.writerow({**row, "command": command})
            f.flush()
            print({k: v for k, v in row.items() if v not in (None, "")}, flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
