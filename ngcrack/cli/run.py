"""``ngcrack run``: solve one problem, report J*/J_e (3.6), K_I/K_e (4.9), the crack-tip fits
and the closed-form limits as text or one JSON object, and write what was asked for
(``--output`` HDF5, ``--vtk``, ``--plot``).

:func:`add_run_options` adds its options to a parser, which ``ngcrack convergence`` shares;
:func:`build_problem` turns them into a problem and its discretisation.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..inputs.strip import StripProblem
from ..models.registry import MODELS, get, load, model_of
from .common import (
    PROG,
    SUBCOMMAND_HELP,
    InputError,
    add_discretisation_options,
    add_tolerance_option,
    check_solver_and_output,
    finite_or_none,
    logger,
    number,
    option_message,
    plot_file,
    stdout_to_stderr,
    strip_discretization,
    tolerance_keys,
    unverified_tolerance,
)
from .gel_run import add_gel_options, build_gel, gel_requested, run_gel
from .summaries import sheet_text, strip_text, tip_fits_text, tip_text, tolerance_text

__all__ = ["add_parser", "add_run_options", "build_problem", "run", "TIP_KEYS", "ModelCommands",
           "STRIP_COMMANDS", "TIP_COMMANDS", "SHEET_COMMANDS", "build_strip", "build_tip", "build_sheet"]


def add_problem_options(parser: argparse.ArgumentParser) -> None:
    """Add the problem of ``run`` and ``convergence`` to ``parser``."""
    phys = parser.add_argument_group("problem")
    phys.add_argument("--model", choices=[m.name for m in MODELS.values() if m.commands], default="strip",
                      help="specimen (default: %(default)s, the long pure-shear strip; tip: the "
                           "crack-tip model of the fast limit, Appendix B, immersed faces; sheet: "
                           "the strip as a 3D sheet of thickness --thickness)")
    phys.add_argument("--condition", choices=["stress", "strain"], default="stress",
                      help="plane stress or plane strain (default: %(default)s)")
    phys.add_argument("--faces", choices=["immersed", "not-immersed", "impermeable"], default="immersed",
                      help="crack faces at mu = 0 or impermeable (not-immersed; impermeable is its alias) "
                           "(default: %(default)s)")
    phys.add_argument("--Pe", type=number(float), default=None, metavar="PE",
                      help="Peclet number adot h / D in [1e-10, 1e12], plane strain [1e-4, 1e12], "
                           "with a cohesive zone [1e-5, 1e7] (plane strain [1e-3, 1e6]) "
                           "(required for --model strip; ngcrack.validation.RANGES)")
    phys.add_argument("--nu", type=number(float), default=0.2414,
                      help="drained Poisson ratio in [0, 0.5) (default: %(default)s)")
    phys.add_argument("--lc", type=number(float), default=None, metavar="LC",
                      help="cohesive length l_c/h of a cohesive zone on the ligament, in [1e-10, 10] "
                           "(default: no zone)")
    phys.add_argument("--zone", choices=["permeable", "impermeable"], default=None,
                      help="cohesive zone type (default: permeable for immersed faces, "
                           "impermeable for not-immersed, as in the paper)")
    phys.add_argument("--strain", "--str", type=number(float), default=1e-3, metavar="EPS",  # --str: not --stretch
                      help="applied strain eps_inf = Delta/h in [1e-12, 1] (default: %(default)s)")


def add_tip_model_options(parser: argparse.ArgumentParser) -> None:
    """Add the crack-tip model's options of ``run`` and ``convergence`` to ``parser``."""
    tip = parser.add_argument_group("crack-tip model (--model tip; defaults: ngcrack.TipDiscretization)")
    tip.add_argument("--radius", type=number(float), default=None, metavar="R",
                     help="disc radius R / max(l_ss, l_c) where the elastic K-field is imposed, "
                          "in [4, 1e8]")
    tip.add_argument("--Ke", type=number(float), default=None, metavar="KE",
                     help="loading K_e/(G sqrt(l)), > 0, l = l_c with a zone, l_ss without "
                          "(default 1; the paper's Fig. 10: 1.095)")
    tip.add_argument("--lc-over-lss", dest="lc_over_lss", type=number(float), default=None,
                     metavar="X", help="permeable cohesive zone of l_c/l_ss in [1e-4, 1e6] on the "
                                       "ligament (default: no zone)")


def add_sheet_options(parser: argparse.ArgumentParser) -> None:
    """Add the 3D sheet's options of ``run`` and ``convergence`` to ``parser``."""
    sheet = parser.add_argument_group("3D sheet (--model sheet; defaults: ngcrack.SheetDiscretization)")
    sheet.add_argument("--thickness", type=number(float), default=None, metavar="T",
                       help="sheet thickness t/h in [1e-3, 10] (required for --model sheet)")
    sheet.add_argument("--surface-layer", dest="surface_layer", type=number(float), default=None,
                       metavar="F", help="thinnest x3 layer, at the free face, as a fraction of "
                                         "min(l_ss, t/2), in (0, 1] (default 0.125)")
    sheet.add_argument("--layer-ratio", dest="layer_ratio", type=number(float), default=None, metavar="R",
                       help="thickness ratio of successive x3 layers, in [0.1, 1] (default 0.4)")
    sheet.add_argument("--memory-limit", dest="memory_limit_gib", type=number(float), default=None,
                       metavar="GIB", help="refuse a solve whose memory estimate exceeds GIB (default 10)")




def add_output_options(parser: argparse.ArgumentParser) -> Any:
    """Add the output options of ``run`` that ``convergence`` shares (not ``--plot``: the study
    draws its own plot) to ``parser``; returns their group."""
    out = parser.add_argument_group("output")
    out.add_argument("--output", "-o", metavar="FILE.h5", default=None,
                     help="write the full result (HDF5, see ngcrack.io.results)")
    out.add_argument("--vtk", metavar="PATH", default=None,
                     help="write the fields to PATH.vtu for ParaView (ngcrack.export_vtk)")
    out.add_argument("--json", action="store_true",
                     help="print one JSON object on stdout and nothing else")
    out.add_argument("--quiet", "-q", action="store_true",
                     help="no progress messages on stderr (results and warnings still shown)")
    out.add_argument("--no-tip-fields", dest="tip_fields", action="store_false",
                     help="skip the crack-tip fits K_I (opening), T, kappa, mu_tip "
                          "(ngcrack.analysis.tipfields) and their own two solves (order >= 5, a richer one for "
                          "the error bars; about 1 s at Pe = 10)")
    out.add_argument("--error-estimate", dest="error_estimate", action="store_true",
                     help="add the error bar J_error = 3 |J*(richer) - J*|/J_e from one more "
                          "solve at order p + 2 with a deeper tip grading "
                          "(ngcrack.studies.convergence.estimate_error)")
    return out


def add_run_options(parser: argparse.ArgumentParser, tol_default: float | None) -> dict[str, Any]:
    """Add the options of ``run`` but ``--plot`` to ``parser``, in the order of its help (problem,
    discretisation with ``--tol`` of default ``tol_default``, crack-tip model, 3D sheet, output):
    those of ``run`` and ``convergence``, so that the two stay alike.  Returns the groups that a
    command adds to, by name (``"discretisation"``, ``"output"``)."""
    add_problem_options(parser)
    discretisation = add_discretisation_options(parser)
    add_tip_model_options(parser)
    add_sheet_options(parser)
    output = add_output_options(parser)
    add_tolerance_option(discretisation, tol_default)  # last in the usage line, as it was added
    add_gel_options(parser)
    return {"discretisation": discretisation, "output": output}


def add_parser(sub) -> argparse.ArgumentParser:
    """Register ``ngcrack run`` on the sub-parsers ``sub``."""
    parser = sub.add_parser("run", help=SUBCOMMAND_HELP["run"],
                            description="Solve one steady-state crack growth problem.")
    groups = add_run_options(parser, 1e-4)
    groups["output"].add_argument(
        "--plot", metavar="FILE.png", default=None,
        help="draw mu, c and sigma22 near the tip over (log10 r, theta) to FILE "
             "(ngcrack.plot_tip_fields; any format matplotlib writes, by its suffix)")
    return parser


@dataclass(frozen=True)
class ModelCommands:
    """What ``ngcrack run --model NAME`` does for one model of the table of models
    (:mod:`ngcrack.models.registry`, its ``commands``)."""

    build: Callable[[argparse.Namespace], tuple]
    """(args) -> (problem, discretization) from the options; InputError on bad input."""
    text: Callable[[Any, str | None], str]
    """(result, file written or None) -> the text summary."""
    progress: Callable[[Any, Any], str]
    """(problem, discretization) -> what the progress line says of them."""
    order: Callable[[Any], str] = lambda disc: str(disc.order)
    """(discretization) -> its order as the progress line says it (the sheet's: mu's and u's)."""


def _commands(name: str) -> ModelCommands:
    model = get(name)
    if model.commands is None:
        raise InputError(f"--model {name} is not on the command line")
    return load(model.commands)


def build_problem(args):
    """Problem and discretisation from the arguments; InputError on bad input."""
    return _commands(args.model).build(args)


def build_strip(args):
    """StripProblem and Discretization from the arguments (with ``--law gel`` the gel's StripProblem
    and GelDiscretization, :func:`ngcrack.cli.gel_run.build_gel`); InputError on bad input."""
    if gel_requested(args):
        return build_gel(args)
    for option, value in (("--thickness", args.thickness), ("--surface-layer", args.surface_layer),
                          ("--layer-ratio", args.layer_ratio), ("--memory-limit", args.memory_limit_gib)):
        if value is not None:
            raise InputError(f"{option} applies only to --model sheet")
    if args.Pe is None:
        raise InputError("the following arguments are required: --Pe (for --model strip)")
    for option, value in (("--radius", args.radius), ("--Ke", args.Ke),
                          ("--lc-over-lss", args.lc_over_lss)):
        if value is not None:
            raise InputError(f"{option} applies only to --model tip")
    try:
        problem = StripProblem(peclet=args.Pe, poisson_ratio=args.nu, applied_strain=args.strain,
                               condition=args.condition, faces=args.faces,
                               cohesive_length=args.lc, zone=args.zone)
        disc = strip_discretization(args, problem)
    except (ValueError, TypeError) as exc:
        raise InputError(option_message(exc)) from None
    check_solver_and_output(args, disc)
    return problem, disc


def build_sheet(args):
    """SheetProblem and SheetDiscretization from the arguments (:func:`ngcrack.cli.sheet.build_sheet`),
    the discretisation of ``--tol`` chosen where no accuracy option is given
    (:func:`ngcrack.cli.sheet.choose`); InputError on bad input."""
    from .sheet import build_sheet as sheet_arguments
    from .sheet import choose

    problem, disc, given = sheet_arguments(args)
    check_solver_and_output(args, disc)
    if getattr(args, "sheet_choice", False):  # run, not convergence
        disc = choose(args, problem, disc, given)
    return problem, disc


def build_tip(args):
    """TipProblem and TipDiscretization from the arguments; InputError on bad input."""
    from ..inputs.tip import TipDiscretization, TipProblem

    for option, value in (("--Pe", args.Pe), ("--lc", args.lc), ("--zone", args.zone),
                          ("--length", args.length), ("--maxh", args.maxh),
                          ("--wake", getattr(args, "wake", None)), ("--thickness", args.thickness),
                          ("--surface-layer", args.surface_layer), ("--layer-ratio", args.layer_ratio),
                          ("--memory-limit", args.memory_limit_gib)):
        if value is not None:
            raise InputError(f"{option} applies only to --model strip (the crack-tip model has "
                             "its zone set by --lc-over-lss and its loading by --Ke)")
    try:
        loading = {} if args.Ke is None else {"stress_intensity": args.Ke}
        problem = TipProblem(poisson_ratio=args.nu, condition=args.condition, faces=args.faces,
                             lc_over_lss=args.lc_over_lss, **loading)
        given = {"order": args.order, "tip_levels": args.tip_levels, "radius": args.radius,
                 "inverse": args.inverse}
        disc = TipDiscretization(**{k: v for k, v in given.items() if v is not None})
    except (ValueError, TypeError) as exc:
        raise InputError(option_message(exc)) from None
    check_solver_and_output(args, disc)
    return problem, disc


STRIP_COMMANDS = ModelCommands(
    build=build_strip, text=strip_text,
    progress=lambda problem, disc: f"plane {problem.condition}, {problem.faces} faces, Pe = {problem.peclet:g}")
TIP_COMMANDS = ModelCommands(
    build=build_tip, text=tip_text,
    progress=lambda problem, disc: f"plane {problem.condition}, {problem.faces} faces, R = {disc.radius:g} l_ss")
SHEET_COMMANDS = ModelCommands(
    build=build_sheet, text=sheet_text,
    progress=lambda problem, disc: f"3D, {problem.faces} faces, Pe = {problem.peclet:g}",
    order=lambda disc: disc.order_label())
"""The ``commands`` of the strip, the crack-tip model and the sheet in :mod:`ngcrack.models.registry`."""


TIP_KEYS = ("KI_norm", "KI_opening_norm", "KI_opening_residual", "T_norm", "T_residual", "kappa",
            "kappa_residual", "mu_tip_norm", "mu_tip_residual", "tip_annulus", "mu_annulus",
            "KI_norm_error", "KI_opening_norm_error", "T_norm_error", "T_method", "kappa_error",
            "mu_tip_norm_error", "c1_norm", "c1_norm_error", "c1_from_4_8_norm", "T_domains",
            "tip_unresolved", "tip_unresolved_reasons")
"""JSON keys of the crack-tip fits (:meth:`ngcrack.analysis.tipfields.TipParameters.summary`)."""


def _add_tip_fields(result, disc, log) -> dict | None:
    """Fit the crack-tip parameters into ``result.tipfields`` (where they apply: the strip), on
    their own solves (:func:`ngcrack.inputs.discretization.tip_fit_discretizations`: the fitted one,
    the run's own when it is fine enough, and a richer one for the discretisation part of the error
    bars).  Returns what they were solved with (the JSON key ``tip_discretization``), ``None``
    without fits."""
    if not model_of(result.problem).tip_fields:
        return None
    import time

    from ..analysis.tipfields import tip_fields
    from ..api import solve
    from ..errors import SolveError
    from ..inputs.discretization import tip_fit_discretizations

    t0 = time.perf_counter()
    fitted_disc, richer_disc = tip_fit_discretizations(disc)
    try:
        fitted = result if fitted_disc == disc else solve(result.problem, fitted_disc, snapshot=False)
        richer = solve(result.problem, richer_disc, snapshot=False)
        result.tipfields = tip_fields(fitted, richer=richer)
    except ValueError as exc:  # e.g. no asymptotic annulus outside a long cohesive zone
        log(f"no crack-tip fits: {exc}")
        return None
    except SolveError as exc:  # the fits' own solve; the run's J* stands
        print(f"{PROG}: warning: no crack-tip fits: their solve failed: {' '.join(str(exc).split())}",
              file=sys.stderr)
        return None
    return {"order": fitted_disc.order, "tip_depth": fitted_disc.tip_depth, "ndof": fitted.ndof,
            "richer_order": richer_disc.order, "richer_tip_depth": richer_disc.tip_depth,
            "richer_ndof": richer.ndof, "own_solve": fitted is result,
            "wall_s": time.perf_counter() - t0}


def _tip_summary(result) -> dict:
    tf = result.tipfields
    if tf is None:
        return {key: None for key in TIP_KEYS} if model_of(result.problem).tip_fields else {}
    return tf.parameters.summary()


def run(args) -> int:
    if gel_requested(args):  # the finite-strain gel strip: its own options and output (ngcrack.cli.gel_run)
        return run_gel(args)
    log = logger(args)
    with stdout_to_stderr():
        args.sheet_choice = True  # run (not convergence) chooses the sheet's discretisation for --tol
        try:
            problem, disc = build_problem(args)
        except MemoryError as exc:  # the sheet's choice: no tabulated discretisation fits
            print(f"{PROG}: error: {exc}", file=sys.stderr)
            return 2
        tol_keys = tolerance_keys(args, problem)
        from ..api import solve
        from ..fem.solver import SolveError

        commands = _commands(args.model)
        log(f"solving {args.model}, {commands.progress(problem, disc)}, order {commands.order(disc)}"
            f"{tolerance_text(tol_keys)}")
        import ngsolve

        msg_level = ngsolve.ngsglobals.msg_level
        if args.quiet:
            ngsolve.ngsglobals.msg_level = 0
        try:
            keep = args.output is not None or args.tip_fields or args.vtk is not None or args.plot is not None
            result = solve(problem, disc, keep_solution=keep, snapshot=args.output is not None)
            if args.error_estimate:
                from ..studies.convergence import estimate_error

                log("error estimate: one more solve at order p + 2 with a deeper tip grading")
                result.J_error, richer = estimate_error(problem, disc, result)
                if problem.model == "sheet" and problem.zone is None:  # the surface band's bar too
                    from ..models.sheet import band_error, free_face_flag

                    front = result.front
                    assert front is not None
                    front.J_band_error = band_error(result, richer)  # type: ignore[arg-type]
                    result.flags = [free_face_flag(front.J_band, front.J_band_error)
                                    if f.startswith("free_face_unresolved") else f for f in result.flags]
            tip_disc = None
            if args.tip_fields:
                log("crack-tip fits: their own solves (order >= 5, tip graded to 1e-4 min(h, l_ss)) and a "
                    "richer one for the error bars")
                tip_disc = _add_tip_fields(result, disc, log)
        except SolveError as exc:
            print(f"{PROG}: error: solve failed: {' '.join(str(exc).split())}", file=sys.stderr)
            return 1
        except MemoryError as exc:  # the sheet's estimate, before it solves
            print(f"{PROG}: error: {exc}", file=sys.stderr)
            return 2
        finally:
            ngsolve.ngsglobals.msg_level = msg_level
        output = None
        if args.output is not None:
            from ..io.results import save_result  # h5py and the provenance: only for --output

            try:
                output = str(save_result(args.output, result))
            except OSError as exc:
                print(f"{PROG}: error: --output = {args.output!r} could not be written: {exc}",
                      file=sys.stderr)
                return 1
            log(f"wrote {output}")
        if args.vtk is not None:
            from ..plotting.fields import export_vtk

            try:
                vtk = str(export_vtk(result, args.vtk))
            except OSError as exc:
                print(f"{PROG}: error: --vtk = {args.vtk!r} could not be written: {exc}", file=sys.stderr)
                return 1
            log(f"wrote {vtk}")
        else:
            vtk = None
        plot = None
        if args.plot is not None:
            try:
                plot = _write_plot(result, args.plot)
            except OSError as exc:
                print(f"{PROG}: error: --plot = {args.plot!r} could not be written: {exc}", file=sys.stderr)
                return 1
            log(f"wrote {plot}")
        if result.flags:
            print(f"{PROG}: warning: {'; '.join(result.flags)}", file=sys.stderr)
        unverified = unverified_tolerance(args, [tol_keys["tol_choice"]]
                                          if tol_keys and model_of(problem).tolerance_table else [])
        if unverified:
            print(unverified, file=sys.stderr)

    if args.json:
        summary = result.summary()
        summary["J_domains"] = [float(v) for v in result.J_domains]
        summary["inverse"] = result.diagnostics.get("inverse")
        summary.update(tol_keys)
        if args.tip_fields:
            summary.update(_tip_summary(result))
            if model_of(result.problem).tip_fields:
                summary["tip_discretization"] = tip_disc
        if output:
            summary["output"] = output
        if vtk is not None:
            summary["vtk"] = vtk
        if plot is not None:
            summary["plot"] = plot
        summary = {k: finite_or_none(v) for k, v in summary.items()}
        print(json.dumps(summary, allow_nan=False))
    else:
        print(commands.text(result, ", ".join(f for f in (output, vtk, plot) if f)))
        if result.J_error is not None:
            print(f"  J_error  = {result.J_error:.1e}   (3 |J*(p+2, deeper tip) - J*|/J_e, the error "
                  "bar of J*/J_e; without the domain truncation)")
        if getattr(result, "tipfields", None) is not None:
            print(tip_fits_text(result.tipfields.parameters, tip_disc))
    sys.stdout.flush()
    return 0


def _write_plot(result, path) -> str:
    """Draw the tip fields of ``result`` (ngcrack.plot_tip_fields) to ``path``; the figure is
    closed again, and matplotlib's backend is left as it is (no display is needed: the
    figure is rendered by its own canvas)."""
    import matplotlib.pyplot as plt

    from ..plotting.fields import plot_tip_fields

    written = plot_file(path)
    fig = plot_tip_fields(result)
    try:
        fig.savefig(written, dpi=150)
    finally:
        plt.close(fig)
    return str(written)
