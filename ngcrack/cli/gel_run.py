"""``ngcrack run --law gel``: the finite-strain gel strip (:mod:`ngcrack.models.gel_strip`) on the
command line, its options (:func:`add_gel_options`), its checks and its output (:func:`run_gel`):
J*/J_e with J_e the gel's G h (lam^2 + lam^-2 - 2), the linear strip's at the gel's nu and the same
Pe, the order - 1 error estimate, the load steps and Newton iterations.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from typing import Any

from .common import PROG, InputError, finite_or_none, logger, number, option_message, stdout_to_stderr

__all__ = ["LAWS", "GEL_DEFAULT_ORDER", "add_gel_options", "gel_requested", "build_gel", "gel_summary", "run_gel"]

LAWS = ("linear", "gel")
"""The values of ``--law``: the linear gel of Section 2, the finite-strain gel of section 14."""
GEL_DEFAULT_ORDER = 3
"""The gel strip's order of mu without ``--order`` (:class:`ngcrack.models.gel_strip.GelDiscretization`)."""
LINEAR_DEFAULTS = {"nu": 0.2414, "strain": 1e-3}
"""The linear law's options whose defaults a gel run leaves alone (given otherwise, they are refused)."""


def add_gel_options(parser: argparse.ArgumentParser) -> None:
    """Add ``--law``, ``--stretch``, ``--N-omega`` and ``--chi`` to ``parser`` (``ngcrack run``)."""
    gel = parser.add_argument_group("finite-strain gel (--law gel; the strip only)")
    gel.add_argument("--law", choices=LAWS, default="linear",
                     help="the bulk law: linear poroelasticity (default) or the finite-strain gel "
                          "(Flory-Rehner + Flory-Huggins, ngcrack.GelLaw)")
    gel.add_argument("--stretch", type=number(float), default=None, metavar="LAM",
                     help="stretch lam = 1 + Delta/h in (1, 2], (1, 1.5] with --faces not-immersed (--law gel, Pe in "
                          "[1e-3, 1e4]; --strain EPS gives lam = 1 + EPS)")
    gel.add_argument("--N-omega", dest="N_Omega", type=number(float), default=None, metavar="X",
                     help="N Omega of the gel's network (default 1e-3)")
    gel.add_argument("--chi", type=number(float), default=None, metavar="X",
                     help="Flory-Huggins chi of the gel (default 0.2)")


def gel_requested(args) -> bool:
    """Whether the command line asks for the finite-strain gel; InputError for a gel option given
    without ``--law gel``."""
    if getattr(args, "law", "linear") == "gel":
        return True
    for option, value in (("--stretch", getattr(args, "stretch", None)), ("--N-omega", getattr(args, "N_Omega", None)),
                          ("--chi", getattr(args, "chi", None))):
        if value is not None:
            raise InputError(f"{option} applies only to --law gel (the linear law takes --strain and --nu)")
    return False


def build_gel(args) -> tuple[Any, Any]:
    """The StripProblem with a GelLaw and the GelDiscretization from the options; InputError on
    bad input (the model, options of the linear law or of other models, the ranges)."""
    if args.model != "strip":
        raise InputError(f"--law gel is not yet available for --model {args.model}: the finite-strain gel "
                         "is solved in the strip only")
    if args.Pe is None:
        raise InputError("the following arguments are required: --Pe (for --law gel)")
    other = (("--lc", args.lc), ("--zone", args.zone), ("--radius", args.radius), ("--Ke", args.Ke),
             ("--lc-over-lss", args.lc_over_lss), ("--thickness", args.thickness), ("--output", args.output),
             ("--vtk", args.vtk), ("--plot", getattr(args, "plot", None)))
    for option, value in other:
        if value is not None:
            raise InputError(f"{option} does not apply to --law gel (not yet)")
    if args.nu != LINEAR_DEFAULTS["nu"]:
        raise InputError("--nu does not apply to --law gel: the gel's nu follows from --N-omega and --chi")
    stretch = args.stretch
    if args.strain != LINEAR_DEFAULTS["strain"]:
        if stretch is not None and abs(stretch - 1.0 - args.strain) > 1e-15:
            raise InputError(f"--strain {args.strain:g} and --stretch {stretch:g} disagree (lam = 1 + eps)")
        stretch = 1.0 + args.strain
    if stretch is None:
        raise InputError("the following arguments are required: --stretch LAM in (1, 2] (or --strain EPS) "
                         "for --law gel")
    from ..inputs.strip import StripProblem
    from ..models.gel_strip import GelDiscretization
    from ..physics.gel import GelLaw

    try:
        law = GelLaw(N_Omega=1e-3 if args.N_Omega is None else args.N_Omega, chi=0.2 if args.chi is None else args.chi)
        problem = StripProblem(peclet=args.Pe, law=law, stretch=stretch, condition=args.condition, faces=args.faces)
        given = {"order": GEL_DEFAULT_ORDER if args.order is None else args.order, "tip_levels": args.tip_levels,
                 "maxh": args.maxh, "length": args.length}
        disc = GelDiscretization(**{k: v for k, v in given.items() if v is not None})
    except (ValueError, TypeError) as exc:
        raise InputError(option_message(exc)) from None
    if disc.order < 2:
        raise InputError(f"--order {disc.order}: the gel's error estimate needs order >= 2 (order - 1 on the "
                         "same mesh)")
    return problem, disc


def gel_summary(result) -> dict:
    """The keys of ``ngcrack run --law gel --json``: the strip's usual ones (model, condition, faces,
    Pe, nu, strain, order, J_over_Je, J_domains, J_spread, J_error, newton_iterations, ndof, wall_s)
    and the gel's (law, stretch, N_Omega, chi, lam0, J_linear_over_Je, slow_limit, load_steps,
    factorisations, the tip: ``tip`` "sharp" or "notch", ``notch_radius``, ``tip_levels``)."""
    d = result.to_dict()
    p, disc = result.problem, result.discretization
    sharp = p.notch_radius == 0.0
    out = {"model": "strip", "condition": p.condition, "faces": p.faces, "Pe": p.peclet, "nu": d["nu"],
           "strain": p.strain, "order": disc.order, "lc": None, "zone": None}
    out.update({k: d[k] for k in ("law", "stretch", "N_Omega", "chi", "mu0", "lam0", "J_over_Je", "J_linear_over_Je",
                                  "J_domains", "J_spread", "J_error", "slow_limit", "load_steps",
                                  "newton_iterations", "factorisations", "ndof")})
    out.update({"tip": "sharp" if sharp else "notch", "notch_radius": p.notch_radius,
                "tip_levels": disc.tip_levels if sharp else None,
                "wall_s": sum(v for k, v in result.timings.items() if k.endswith("_s")), "flags": [],
                "tip_regularisation": "sharp crack, hp-graded" if sharp else f"notch of radius {p.notch_radius:g} h"})
    out.update({k: v for k, v in result.timings.items()})
    return out


def run_gel(args) -> int:
    """``ngcrack run --law gel``: solve, print the text or the JSON summary; 1 when the solve fails."""
    log = logger(args)
    with stdout_to_stderr():
        problem, disc = build_gel(args)
        from ..errors import SolveError
        from ..models.gel_strip import solve_gel_problem

        log(f"solving the finite-strain gel strip: lam = {problem.stretch:g}, Pe = {problem.peclet:g}, plane "
            f"{problem.condition}, {problem.faces} faces, N Omega = {problem.law.N_Omega:g}, "
            f"chi = {problem.law.chi:g}, "
            f"order {disc.order} (and {disc.order - 1} for J_error), the linear strip at order {disc.order + 2}")
        t0 = time.perf_counter()
        try:
            result = solve_gel_problem(problem, disc, error=True, linear=True)
        except SolveError as exc:
            print(f"{PROG}: error: solve failed: {' '.join(str(exc).split())}", file=sys.stderr)
            return 1
    summary = gel_summary(result)
    summary["wall_s"] = time.perf_counter() - t0  # the three solves (order k - 1, k and the linear strip)
    if args.json:
        print(json.dumps({k: finite_or_none(v) for k, v in summary.items()}, allow_nan=False))
    else:
        print("\n".join([
            f"ngcrack strip, finite-strain gel: lam = {summary['stretch']:g}, Pe = {summary['Pe']:g}, plane "
            f"{summary['condition']}, {summary['faces']} faces, N Omega = {summary['N_Omega']:g}, chi = "
            f"{summary['chi']:g} (lam0 = {summary['lam0']:.4f}, nu = {summary['nu']:.5f}), order {summary['order']}, "
            f"{summary['tip']} tip",
            f"  J*/J_e   = {summary['J_over_Je']:.6f} +- {summary['J_error']:.1e}   (J_e = G h (lam^2 + lam^-2 - 2); "
            f"spread over {len(summary['J_domains'])} domains {summary['J_spread']:.1e})",
            f"  linear   : {summary['J_linear_over_Je']:.6f} (the linear strip at the gel's nu), slow limit "
            f"{summary['slow_limit']:.6f} (W_drained/W_undrained)",
            f"  {summary['load_steps']} load steps, {summary['newton_iterations']} Newton iterations, "
            f"ndof {summary['ndof']}, {summary['wall_s']:.1f} s"]))
    sys.stdout.flush()
    return 0
