"""``ngcrack run --law gel``: the finite-strain gel strip (:mod:`ngcrack.models.gel_strip`) on the
command line, its options (:func:`add_gel_options`), its checks and its output (:func:`run_gel`):
J*/J_e with J_e the gel's G h (lam^2 + lam^-2 - 2), the linear strip's at the gel's nu and the same
Pe, the order - 1 error estimate, the load steps and Newton iterations; ``--vtk`` and ``--plot`` write
the deformed configuration (:func:`write_gel_files`).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from typing import Any

from .common import (
    PROG,
    InputError,
    check_solver_and_output,
    finite_or_none,
    logger,
    number,
    option_message,
    plot_file,
    stdout_to_stderr,
)

__all__ = ["LAWS", "GEL_DEFAULT_ORDER", "GEL_DEFAULTS", "add_gel_law_options", "add_gel_options", "gel_requested",
           "gel_law", "gel_sweep", "gel_ranges", "gel_discretization_from", "build_gel", "gel_summary",
           "write_gel_files", "run_gel"]

LAWS = ("linear", "gel")
"""The values of ``--law``: the linear gel of Section 2, the finite-strain gel of section 14."""
GEL_DEFAULT_ORDER = 3
"""The gel strip's order of mu without ``--order`` (:class:`ngcrack.models.gel_strip.GelDiscretization`)."""
GEL_DEFAULTS = {"N_Omega": 1e-3, "chi": 0.2}
"""The gel of ``--law gel`` without ``--N-omega`` and ``--chi``: the paper's gel (nu = 0.2414)."""
LINEAR_DEFAULTS = {"nu": 0.2414, "strain": 1e-3}
"""The linear law's options whose defaults a gel run leaves alone (given otherwise, they are refused)."""


def add_gel_law_options(group) -> None:
    """Add ``--law``, ``--N-omega`` and ``--chi`` to the argument group ``group`` (``run`` and ``sweep``)."""
    group.add_argument("--law", choices=LAWS, default="linear",
                       help="the bulk law: linear poroelasticity (default) or the finite-strain gel "
                            "(Flory-Rehner + Flory-Huggins, ngcrack.GelLaw; the strip only)")
    group.add_argument("--N-omega", dest="N_Omega", type=number(float), default=None, metavar="X",
                       help=f"N Omega of the gel's network (--law gel; default {GEL_DEFAULTS['N_Omega']:g})")
    group.add_argument("--chi", type=number(float), default=None, metavar="X",
                       help=f"Flory-Huggins chi of the gel (--law gel; default {GEL_DEFAULTS['chi']:g})")


def add_gel_options(parser: argparse.ArgumentParser) -> None:
    """Add ``--law``, ``--stretch``, ``--N-omega`` and ``--chi`` to ``parser`` (``ngcrack run``)."""
    from ..inputs.strip import GEL_PECLET, GEL_STRETCH, GEL_STRETCH_NOT_IMMERSED

    gel = parser.add_argument_group("finite-strain gel (--law gel; the strip only)")
    add_gel_law_options(gel)
    gel.add_argument("--stretch", type=number(float), default=None, metavar="LAM",
                     help=f"stretch lam = 1 + Delta/h in ({GEL_STRETCH[0]:g}, {GEL_STRETCH[1]:g}], "
                          f"({GEL_STRETCH[0]:g}, {GEL_STRETCH_NOT_IMMERSED:g}] with --faces not-immersed (--law gel, "
                          f"Pe in [{GEL_PECLET[0]:g}, {GEL_PECLET[1]:g}]; --strain EPS gives lam = 1 + EPS)")


def gel_law(args):
    """The GelLaw of ``--N-omega`` and ``--chi``; InputError naming the input it refuses."""
    from ..physics.gel import GelLaw

    try:
        return GelLaw(N_Omega=GEL_DEFAULTS["N_Omega"] if args.N_Omega is None else args.N_Omega,
                      chi=GEL_DEFAULTS["chi"] if args.chi is None else args.chi)
    except (ValueError, TypeError) as exc:
        raise InputError(option_message(exc)) from None


def gel_sweep(args) -> bool:
    """Whether ``ngcrack sweep`` runs the finite-strain gel; InputError for ``--N-omega``, ``--chi``
    or ``--stretch`` without ``--law gel``, or the gel with another model or a cohesive zone."""
    if args.law != "gel":
        for option, value in (("--N-omega", args.N_Omega), ("--chi", args.chi), ("--stretch", args.sweep_stretch)):
            if value is not None:
                raise InputError(f"{option} applies only to --law gel (the linear law takes --strain and --nu)")
        return False
    if args.model != "strip":
        raise InputError(f"--law gel is not yet available for --model {args.model}: the finite-strain gel "
                         "is solved in the strip only")
    for option, value in (("--nu", args.sweep_nu), ("--lc", args.sweep_lc), ("--lc-over-lss", args.sweep_lc_over_lss),
                          ("--zone", args.zone)):
        if value is not None:
            raise InputError(f"{option} does not apply to --law gel" + (": the gel's nu follows from --N-omega and "
                                                                        "--chi" if option == "--nu" else " (not yet)"))
    if (args.sweep_stretch is None) == (args.sweep_strain is None):
        raise InputError("--law gel needs --stretch VALUES or --strain VALUES (lam = 1 + eps), not both")
    return True


def gel_ranges(args, ranges: dict) -> dict:
    """The sweep ranges of the gel: the law held fixed and ``--strain`` EPS as the stretch 1 + EPS."""
    out = {"law": gel_law(args)}
    if "strain" in ranges:
        from ..studies.grid import parse_values

        try:
            out["stretch"] = [1.0 + eps for eps in parse_values(ranges.pop("strain"), name="--strain")]
        except ValueError as exc:
            raise InputError(option_message(exc)) from None
    return out


def gel_discretization_from(args, given: dict):
    """The GelDiscretization of the sweep's discretisation options (order default
    :data:`GEL_DEFAULT_ORDER`; ``order``, ``tip_levels``, ``maxh``, ``length``, ``inverse``);
    InputError for the others."""
    from ..inputs.gel import GelDiscretization

    taken = ("order", "tip_levels", "maxh", "length", "inverse")
    other = sorted(set(given) - set(taken))
    if other:
        raise InputError(f"--{other[0].replace('_', '-')} does not apply to --law gel")
    try:
        return GelDiscretization(**{"order": GEL_DEFAULT_ORDER, **given})
    except (ValueError, TypeError) as exc:
        raise InputError(option_message(exc)) from None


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
             ("--lc-over-lss", args.lc_over_lss), ("--thickness", args.thickness),
             ("--surface-layer", args.surface_layer), ("--layer-ratio", args.layer_ratio),
             ("--memory-limit", args.memory_limit_gib), ("--wake", args.wake),
             ("--ligament-layers", args.ligament_layers))
    for option, value in other:
        if value is not None:
            raise InputError(f"{option} does not apply to --law gel (not yet)")
    if args.displacement_offset is not None:
        raise InputError("--displacement-offset does not apply to --law gel: its displacement is of --order + 1")
    if getattr(args, "tol_given", False):
        raise InputError("--tol does not apply to --law gel: give --order (its error bar is the change to order - 1)")
    if args.nu != LINEAR_DEFAULTS["nu"]:
        raise InputError("--nu does not apply to --law gel: the gel's nu follows from --N-omega and --chi")
    stretch = args.stretch
    if args.strain != LINEAR_DEFAULTS["strain"]:
        if stretch is not None and abs(stretch - 1.0 - args.strain) > 1e-15:
            raise InputError(f"--strain {args.strain:g} and --stretch {stretch:g} disagree (lam = 1 + eps)")
        stretch = 1.0 + args.strain
    from ..inputs.strip import GEL_STRETCH, StripProblem

    if stretch is None:
        raise InputError(f"the following arguments are required: --stretch LAM in ({GEL_STRETCH[0]:g}, "
                         f"{GEL_STRETCH[1]:g}] (or --strain EPS) for --law gel")

    law = gel_law(args)
    try:
        problem = StripProblem(peclet=args.Pe, law=law, stretch=stretch, condition=args.condition, faces=args.faces)
    except (ValueError, TypeError) as exc:
        raise InputError(option_message(exc)) from None
    given = {"order": args.order, "tip_levels": args.tip_levels, "maxh": args.maxh, "length": args.length,
             "inverse": args.inverse}
    disc = gel_discretization_from(args, {k: v for k, v in given.items() if v is not None})
    if disc.order < 2:
        raise InputError(f"--order {disc.order}: the gel's error estimate needs order >= 2 (order - 1 on the "
                         "same mesh)")
    check_solver_and_output(args, disc)  # before the mesh: pardiso, --output, --vtk, --plot
    return problem, disc


def gel_summary(result) -> dict:
    """The keys of ``ngcrack run --law gel --json``: the strip's usual ones (model, condition, faces,
    Pe, nu, strain, order, J_over_Je, J_domains, J_spread, J_error, newton_iterations, ndof, wall_s)
    and the gel's (law, stretch, N_Omega, chi, lam0, J_linear_over_Je, slow_limit, load_steps,
    factorisations, the two parts of J_error, the tip: ``tip`` "sharp" or "notch",
    ``notch_radius``, ``tip_levels``, ``tip_regularisation``): :meth:`ngcrack.result.Result.summary`
    with the J* domains."""
    out = result.summary()
    out["J_domains"] = [float(v) for v in result.J_domains]
    return out


def write_gel_files(result, args, log) -> dict:
    """Write ``--vtk`` (the fields on the deformed mesh, :func:`ngcrack.plotting.gel_fields.export_gel_vtk`)
    and ``--plot`` (the opened tip, :func:`ngcrack.plotting.gel_fields.plot_gel_tip`) of a result that
    kept its solution; returns ``{"vtk": path, "plot": path}`` of those written.  ``OSError`` naming
    the option when a file cannot be written."""
    written = {}
    if args.vtk is not None:
        from ..plotting.gel_fields import export_gel_vtk

        try:
            written["vtk"] = str(export_gel_vtk(result, args.vtk))
        except OSError as exc:
            raise OSError(f"--vtk = {args.vtk!r} could not be written: {exc}") from None
        log(f"wrote {written['vtk']}")
    if getattr(args, "plot", None) is not None:
        import matplotlib.pyplot as plt

        from ..plotting.gel_fields import plot_gel_tip
        from ..plotting.style import DPI

        path = plot_file(args.plot)
        fig = plot_gel_tip(result)
        try:
            fig.savefig(path, dpi=DPI)
        except OSError as exc:
            raise OSError(f"--plot = {args.plot!r} could not be written: {exc}") from None
        finally:
            plt.close(fig)
        written["plot"] = str(path)
        log(f"wrote {written['plot']}")
    return written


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
        keep = args.vtk is not None or getattr(args, "plot", None) is not None
        try:
            result = solve_gel_problem(problem, disc, error=True, linear=True, keep_solution=keep)
        except SolveError as exc:
            print(f"{PROG}: error: solve failed: {' '.join(str(exc).split())}", file=sys.stderr)
            converged = exc.diagnostics.get("converged")
            if args.output is not None and converged is not None:  # nothing computed is lost
                from ..io.results import save_result

                save_result(args.output, converged)
                print(f"{PROG}: wrote the last converged stretch, lam = {converged.problem.stretch:g} "
                      f"(J*/J_e = {converged.J_over_Je:.6f}, flag stretch_not_reached; J*/J_e at each converged "
                      f"step in /gel), to {args.output}", file=sys.stderr)
            return 1
        wall = time.perf_counter() - t0  # the solves (order k, the error bar's and the linear strip)
        written = {}
        if args.output is not None:
            from ..io.results import save_result

            written["output"] = str(save_result(args.output, result))
            log(f"wrote {written['output']}")
        try:
            written |= write_gel_files(result, args, log)
        except OSError as exc:
            print(f"{PROG}: error: {' '.join(str(exc).split())}", file=sys.stderr)
            return 1
    summary = gel_summary(result)
    summary["wall_s"] = wall
    summary.update(written)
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
            f"ndof {summary['ndof']}, {summary['wall_s']:.1f} s"]
            + ([f"  written  : {', '.join(written.values())}"] if written else [])))
    sys.stdout.flush()
    return 0
