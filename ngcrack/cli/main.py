"""Command line interface: ``ngcrack run ...``, ``ngcrack sweep ...``, ``ngcrack
convergence ...`` and ``ngcrack figure ...`` (also ``python -m ngcrack.cli ...``).

Exit status: 0 success, 1 the solve failed (:class:`ngcrack.errors.SolveError`) or the
result file could not be written (``sweep``: a point failed), 2 bad input (one line on
stderr naming the option), 130 interrupted (Ctrl-C), 143 terminated (SIGTERM, which stops
like Ctrl-C: a sweep saves its finished points first).
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy/ngsolve load OpenBLAS

import argparse  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import re  # noqa: E402
import sys  # noqa: E402

__all__ = ["main", "build_parser"]

from .common import InputError, stdout_to_stderr  # noqa: E402  (InputError: re-exported)

PROG = "ngcrack"

OPTION_NAMES = {
    "peclet": "--Pe",
    "poisson_ratio": "--nu",
    "applied_strain": "--strain",
    "condition": "--condition",
    "faces": "--faces",
    "order": "--order",
    "maxh": "--maxh",
    "tip_levels": "--tip-levels",
    "length": "--length",
    "inverse": "--inverse",
    "wake": "--wake",
    "ligament_layers": "--ligament-layers",
    "displacement_offset": "--displacement-offset",
    "radius": "--radius",
    "cohesive_length": "--lc",
    "zone": "--zone",
    "stress_intensity": "--Ke",
    "lc_over_lss": "--lc-over-lss",
}
"""Parameter names of the dataclasses -> the command line options that set them."""


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (no usage block), exit status 2.

    Values such as ``-1e-3`` or ``-inf`` count as negative numbers (argparse alone takes
    them for options), so that ``--strain -1e-3`` reports the range, not a syntax error.
    """

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(
            r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$", re.IGNORECASE)

    def error(self, message):
        raise InputError(" ".join(message.split()))


def _number(kind):
    def convert(text):
        try:
            return kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{text!r} is not {'an integer' if kind is int else 'a number'}") from None
    convert.__name__ = kind.__name__
    return convert


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog=PROG, description="Steady-state crack growth in poroelastic gels "
                     "(Yu, Landis & Huang, Mech. Mater. 143, 2020) on NGSolve.")
    from ..version import __version__

    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND",
                                parser_class=_Parser)
    run = sub.add_parser("run", help="solve one problem and report J*/J_e, K_I/K_e",
                         description="Solve one steady-state crack growth problem.")
    phys = run.add_argument_group("problem")
    phys.add_argument("--model", choices=["strip", "tip"], default="strip",
                      help="specimen (default: %(default)s, the long pure-shear strip; tip: the "
                           "crack-tip model of the fast limit, Appendix B, immersed faces)")
    phys.add_argument("--condition", choices=["stress", "strain"], default="stress",
                      help="plane stress or plane strain (default: %(default)s)")
    phys.add_argument("--faces", choices=["immersed", "not-immersed"], default="immersed",
                      help="crack faces at mu = 0 or impermeable (default: %(default)s)")
    phys.add_argument("--Pe", type=_number(float), default=None, metavar="PE",
                      help="Peclet number adot h / D in [1e-10, 1e12], plane strain [1e-4, 1e12], "
                           "with a cohesive zone [1e-5, 1e7] (plane strain [1e-3, 1e6]) "
                           "(required for --model strip; ngcrack.validation.RANGES)")
    phys.add_argument("--nu", type=_number(float), default=0.2414,
                      help="drained Poisson ratio in [0, 0.5) (default: %(default)s)")
    phys.add_argument("--lc", type=_number(float), default=None, metavar="LC",
                      help="cohesive length l_c/h of a cohesive zone on the ligament, in [1e-10, 10] "
                           "(default: no zone)")
    phys.add_argument("--zone", choices=["permeable", "impermeable"], default=None,
                      help="cohesive zone type (default: permeable for immersed faces, "
                           "impermeable for not-immersed, as in the paper)")
    phys.add_argument("--strain", type=_number(float), default=1e-3, metavar="EPS",
                      help="applied strain eps_inf = Delta/h in [1e-12, 1] (default: %(default)s)")
    _add_discretisation_options(run)
    tip = run.add_argument_group("crack-tip model (--model tip; defaults: ngcrack.TipDiscretization)")
    tip.add_argument("--radius", type=_number(float), default=None, metavar="R",
                     help="disc radius R / max(l_ss, l_c) where the elastic K-field is imposed, "
                          "in [4, 1e8]")
    tip.add_argument("--Ke", type=_number(float), default=None, metavar="KE",
                     help="loading K_e/(G sqrt(l)), > 0, l = l_c with a zone, l_ss without "
                          "(default 1; the paper's Fig. 10: 1.095)")
    tip.add_argument("--lc-over-lss", dest="lc_over_lss", type=_number(float), default=None,
                     metavar="X", help="permeable cohesive zone of l_c/l_ss in [1e-4, 1e6] on the "
                                       "ligament (default: no zone)")
    out = run.add_argument_group("output")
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
                          "(ngcrack.analysis.tipfields; they cost about 1 %% of a solve)")
    out.add_argument("--error-estimate", dest="error_estimate", action="store_true",
                     help="add the error bar J_error = 3 |J*(richer) - J*|/J_e from one more "
                          "solve at order p + 1 with a deeper tip grading "
                          "(ngcrack.studies.convergence.estimate_error)")
    _add_sweep_parser(sub)
    _add_convergence_parser(sub, run)
    # after convergence copied run's options: its own --plot draws the study, not the fields
    out.add_argument("--plot", metavar="FILE.png", default=None,
                     help="draw mu, c and sigma22 near the tip over (log10 r, theta) to FILE "
                          "(ngcrack.plot_tip_fields; any format matplotlib writes, by its suffix)")
    _add_figure_parser(sub)
    from .tables import add_parser as _add_tables_parser

    _add_tables_parser(sub)
    from .toughness import add_parsers as _add_toughness_parsers

    _add_toughness_parsers(sub)  # toughness, predict (Section 6.3, physical units)
    return parser


DISCRETISATION_OPTIONS = ("order", "tip_levels", "length", "maxh", "inverse", "wake", "ligament_layers",
                          "displacement_offset")
"""Discretization fields that ``run`` and ``sweep`` set from the command line."""


def _add_discretisation_options(parser) -> None:
    """The discretisation options, shared by ``run`` and ``sweep``."""
    num = parser.add_argument_group("discretisation (defaults: ngcrack.Discretization)")
    num.add_argument("--order", type=_number(int), default=None,
                     help="polynomial order p of mu, 1..10; displacements p + 1 (p + 2 with a "
                          "cohesive zone, see --displacement-offset)")
    num.add_argument("--tip-levels", type=_number(int), default=None, metavar="N",
                     help="geometric refinement levels at the tip (default: from the problem)")
    num.add_argument("--length", type=_number(float), default=None, metavar="L",
                     help="strip ends at L max(h, l_ss) from the tip (behind impermeable faces "
                          "without a permeable zone: L h)")
    num.add_argument("--maxh", type=_number(float), default=None, metavar="H",
                     help="element size in the core, in units of h")
    num.add_argument("--inverse", choices=["auto", "umfpack", "pardiso"], default=None,
                     help="direct solver (default: auto = pardiso if available, else umfpack)")
    num.add_argument("--wake", choices=["auto", "on", "off"], default=None,
                     help="geometric layers along the crack faces for a fast crack (default: "
                          "auto = on in plane strain only)")
    num.add_argument("--ligament-layers", dest="ligament_layers", choices=["auto", "on", "off"], default=None,
                     help="the same layers along the ligament (default: auto = on for the "
                          "solvent-permeable cohesive zone when l_ss < h)")
    num.add_argument("--displacement-offset", dest="displacement_offset", type=_number(int), default=None,
                     metavar="K", help="displacement order = p + K, K = 1 or 2 (default: 1, 2 with a cohesive zone)")


def _discretisation_kwargs(args) -> dict:
    """The discretisation options given on the command line (``None``: the default)."""
    return {k: getattr(args, k) for k in DISCRETISATION_OPTIONS if getattr(args, k) is not None}


def _option_message(exc: Exception) -> str:
    """A dataclass validation message with the parameter name replaced by its option."""
    message = str(exc)
    match = re.match(r"(\w+)", message)
    if match and match.group(1) in OPTION_NAMES:
        message = OPTION_NAMES[match.group(1)] + message[match.end():]
    return message


def _finite_or_none(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _build(args):
    """Problem and discretisation from the arguments; InputError on bad input."""
    if args.model == "tip":
        return _build_tip(args)
    if args.Pe is None:
        raise InputError("the following arguments are required: --Pe (for --model strip)")
    for option, value in (("--radius", args.radius), ("--Ke", args.Ke),
                          ("--lc-over-lss", args.lc_over_lss)):
        if value is not None:
            raise InputError(f"{option} applies only to --model tip")
    from ..discretization import Discretization
    from ..problems import StripProblem

    try:
        problem = StripProblem(peclet=args.Pe, poisson_ratio=args.nu, applied_strain=args.strain,
                               condition=args.condition, faces=args.faces,
                               cohesive_length=args.lc, zone=args.zone)
        disc = Discretization(**_discretisation_kwargs(args))
    except (ValueError, TypeError) as exc:
        raise InputError(_option_message(exc)) from None
    _check_solver_and_output(args, disc)
    return problem, disc


def _check_solver_and_output(args, disc) -> None:
    """Resolve the solver now, outside any TaskManager (an unavailable pardiso is an input
    error, and the cached availability probe meshes a unit square, which takes about 1 s
    inside NGSolve's TaskManager and 5 ms outside it), and check the output path."""
    from ..fem.solver import choose_inverse

    try:
        choose_inverse(disc.inverse)
    except ValueError as exc:
        raise InputError(_option_message(exc)) from None
    if args.output is not None:
        from ..io.results import check_writable

        try:
            check_writable(args.output)
        except ValueError as exc:
            raise InputError(f"--output = {args.output!r} cannot be written: {exc}") from None
    if getattr(args, "vtk", None) is not None:  # like --output: no folders are created
        from pathlib import Path

        from ..io.results import check_writable

        stem = Path(args.vtk)
        stem = stem.with_suffix("") if stem.suffix == ".vtu" else stem
        try:
            check_writable(stem.with_name(stem.name + ".vtu"))
        except ValueError as exc:
            raise InputError(f"--vtk = {args.vtk!r} cannot be written: {exc}") from None
    if getattr(args, "plot", None) is not None:
        from ..io.results import check_writable

        try:
            check_writable(args.plot)
        except ValueError as exc:
            raise InputError(f"--plot = {args.plot!r} cannot be written: {exc}") from None


def _build_tip(args):
    """TipProblem and TipDiscretization from the arguments; InputError on bad input."""
    from ..discretization import TipDiscretization
    from ..problems import TipProblem

    for option, value in (("--Pe", args.Pe), ("--lc", args.lc), ("--zone", args.zone),
                          ("--length", args.length), ("--maxh", args.maxh),
                          ("--wake", getattr(args, "wake", None))):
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
        raise InputError(_option_message(exc)) from None
    _check_solver_and_output(args, disc)
    return problem, disc


def _tip_text_summary(result, output) -> str:
    from ..physics.limits import closed_form

    p, d = result.problem, result.discretization
    exact = closed_form("KI_tip_model", p.poisson_ratio, p.condition)
    parts = ", ".join(f"{k[:-2]} {v:.2f}" for k, v in result.timings.items() if k != "wall_s")
    if p.cohesive:
        return _tip_zone_text_summary(result, output)
    lines = [
        f"ngcrack tip: plane {p.condition}, immersed faces, nu = {p.poisson_ratio:g}, "
        f"R = {d.radius:g} l_ss, order {d.order}",
        f"  J*/J_e   = {result.J_over_Je:.6f}   (spread over {len(result.J_domains)} domains "
        f"{result.J_spread:.1e}; J_e = K_e^2/E~ undrained)",
        f"  K_I/K_e  = {result.KI_over_Ke:.6f}   (closed form {exact:.6f}, (6.2), (B.3))",
        f"  ndof {result.ndof}, wall time {result.wall_s:.2f} s ({parts})",
    ]
    if output:
        lines.append(f"  written  : {output}")
    return "\n".join(lines)


def _tip_zone_text_summary(result, output) -> str:
    p, d = result.problem, result.discretization
    parts = ", ".join(f"{k[:-2]} {v:.2f}" for k, v in result.timings.items() if k != "wall_s")
    lines = [
        f"ngcrack tip: plane {p.condition}, immersed faces, permeable zone, l_c/l_ss = "
        f"{p.lc_over_lss:g}, K_e/(G sqrt(l_c)) = {p.stress_intensity:g}, nu = {p.poisson_ratio:g}, "
        f"R = {d.radius:g} max(l_c, l_ss), order {d.order}",
        f"  J*/J_e   = {result.J_over_Je:.6f}   (from the tip opening (5.8); domain J*/J_e = "
        f"{result.J_domain_over_Je:.6f}, spread {result.J_spread:.1e}; J_e = K_e^2/E~ undrained)",
        f"  K_I/K_e  = {result.KI_over_Ke:.6f};  delta_f/(K_e sqrt(l_c)/G) = "
        f"{result.delta_tip_norm:.6f};  Newton iterations {result.newton_iterations}",
        f"  ndof {result.ndof}, wall time {result.wall_s:.2f} s ({parts})",
    ]
    if output:
        lines.append(f"  written  : {output}")
    return "\n".join(lines)


def _text_summary(result, output) -> str:
    from ..physics.limits import closed_form
    from ..physics.law import PoroelasticLaw

    if result.problem.model == "tip":
        return _tip_text_summary(result, output)
    p, d = result.problem, result.discretization
    law = PoroelasticLaw(poisson_ratio=p.poisson_ratio, condition=p.condition)
    slow = closed_form("J_slow", p.poisson_ratio, p.condition)
    fast = closed_form("J_fast", p.poisson_ratio, p.condition)
    k_slow = closed_form("KI_slow", p.poisson_ratio, p.condition) / law.k_elastic
    k_fast = closed_form("KI_fast", p.poisson_ratio, p.condition) / law.k_elastic
    t = result.timings
    parts = ", ".join(f"{k[:-2]} {v:.2f}" for k, v in t.items() if k != "wall_s")
    lines = [
        f"ngcrack {p.model}: plane {p.condition}, {p.faces} faces, Pe = {p.peclet:g}, "
        f"nu = {p.poisson_ratio:g}, eps_inf = {p.applied_strain:g}, order {d.order}",
        f"  J*/J_e   = {result.J_over_Je:.6f}   (spread over {len(result.J_domains)} domains "
        f"{result.J_spread:.1e})",
        f"  K_I/K_e  = {result.KI_over_Ke:.6f}",
    ]
    if result.delta_tip_norm is not None:
        lines += [
            f"  zone     : {p.zone}, l_c/h = {p.cohesive_length:g}; delta_f/(h eps_inf) = "
            f"{result.delta_tip_norm:.6f} (g = delta_f/(2 h eps_inf) = {result.g:.6f}, (6.7)); "
            f"J* from the tip opening, domain J*/J_e = "
            f"{result.J_domain_over_Je:.6f}; Newton iterations {result.newton_iterations}",
        ]
    lines += [
        f"  limits   : J*/J_e slow {slow:.6f}, fast {fast:.6f};  "
        f"K_I/K_e slow {k_slow:.6f}, fast {k_fast:.6f}  (closed form)",
        f"  ndof {result.ndof}, wall time {result.wall_s:.2f} s ({parts})",
    ]
    if output:
        lines.append(f"  written  : {output}")
    return "\n".join(lines)


TIP_KEYS = ("KI_norm", "KI_opening_norm", "KI_opening_residual", "T_norm", "T_residual", "kappa",
            "kappa_residual", "mu_tip_norm", "mu_tip_residual", "tip_annulus", "mu_annulus",
            "KI_norm_error", "KI_opening_norm_error", "T_norm_error", "T_method", "kappa_error",
            "mu_tip_norm_error", "c1_norm", "c1_norm_error", "c1_from_4_8_norm", "T_domains",
            "tip_unresolved")
"""JSON keys of the crack-tip fits (:meth:`ngcrack.analysis.tipfields.TipParameters.summary`)."""


def _add_tip_fields(result, log) -> None:
    """Fit the crack-tip parameters into ``result.tipfields`` (strip model only)."""
    if getattr(result.problem, "model", None) != "strip":
        return
    from ..analysis.tipfields import tip_fields

    try:
        result.tipfields = tip_fields(result)
    except ValueError as exc:  # e.g. no asymptotic annulus outside a long cohesive zone
        log(f"no crack-tip fits: {exc}")


def _tip_summary(result) -> dict:
    tf = getattr(result, "tipfields", None)
    if tf is None:
        return {key: None for key in TIP_KEYS} if result.problem.model == "strip" else {}
    return tf.parameters.summary()


def _with_bar(fit, fmt: str) -> str:
    """``value +- error`` of a crack-tip fit, or ``unresolved``: never a bare number."""
    if not fit.resolved:
        return "unresolved"
    bar = f" +- {fit.error:.1e}" if math.isfinite(fit.error) else " (no error bar)"
    return f"{fit.value:{fmt}}{bar}"


def _tip_text(tp) -> str:
    free = (f"kappa = {_with_bar(tp.kappa, '.4f')}" if tp.kappa is not None
            else f"mu_tip/(Omega G eps_inf) = {_with_bar(tp.mu_tip, '+.4f')}")
    KI_bar = f" +- {tp.KI_error:.1e}" if math.isfinite(tp.KI_error) else " (no error bar)"
    return (f"  tip      : K_I/(G eps_inf sqrt h) = {tp.KI:.5f}{KI_bar} (J*), "
            f"{_with_bar(tp.KI_opening, '.5f')} (opening); T/(G eps_inf) = {_with_bar(tp.T, '+.4f')} "
            f"({'interaction integral' if tp.T_method == 'interaction' else 'fit'}); {free}; "
            f"Omega c1/eps_inf = {_with_bar(tp.c1, '+.4f')}")


def _run(args) -> int:
    def log(message):
        if not args.quiet:
            print(f"{PROG}: {message}", file=sys.stderr, flush=True)

    with stdout_to_stderr():
        problem, disc = _build(args)
        from ..api import solve
        from ..fem.solver import SolveError

        log(f"solving {args.model}, plane {problem.condition}, {problem.faces} faces, "
            f"{f'R = {disc.radius:g} l_ss' if problem.model == 'tip' else f'Pe = {problem.peclet:g}'}, "
            f"order {disc.order}")
        import ngsolve

        msg_level = ngsolve.ngsglobals.msg_level
        if args.quiet:
            ngsolve.ngsglobals.msg_level = 0
        try:
            keep = args.output is not None or args.tip_fields or args.vtk is not None or args.plot is not None
            result = solve(problem, disc, keep_solution=keep, snapshot=args.output is not None)
            if args.error_estimate:
                from ..studies.convergence import estimate_error

                log("error estimate: one more solve at order p + 1 with a deeper tip grading")
                result.J_error = estimate_error(problem, disc, result)[0]
            if args.tip_fields:
                _add_tip_fields(result, log)
        except SolveError as exc:
            print(f"{PROG}: error: solve failed: {' '.join(str(exc).split())}", file=sys.stderr)
            return 1
        finally:
            ngsolve.ngsglobals.msg_level = msg_level
        output = None
        if args.output is not None:
            from ..io.results import save_result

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

    if args.json:
        summary = result.summary()
        summary["J_domains"] = [float(v) for v in result.J_domains]
        summary["inverse"] = result.diagnostics.get("inverse")
        if args.tip_fields:
            summary.update(_tip_summary(result))
        if output:
            summary["output"] = output
        if args.vtk is not None:
            summary["vtk"] = vtk
        if plot is not None:
            summary["plot"] = plot
        summary = {k: _finite_or_none(v) for k, v in summary.items()}
        print(json.dumps(summary, allow_nan=False))
    else:
        print(_text_summary(result, output))
        if result.J_error is not None:
            print(f"  J_error  = {result.J_error:.1e}   (3 |J*(p+1, deeper tip) - J*|/J_e, the error "
                  "bar of J*/J_e; without the domain truncation)")
        if getattr(result, "tipfields", None) is not None:
            print(_tip_text(result.tipfields.parameters))
    sys.stdout.flush()
    return 0


def _write_plot(result, path) -> str:
    """Draw the tip fields of ``result`` (ngcrack.plot_tip_fields) to ``path``; the figure is
    closed again, and matplotlib's backend is left as it is (no display is needed: the
    figure is rendered by its own canvas)."""
    import matplotlib.pyplot as plt

    from ..plotting.fields import plot_tip_fields

    fig = plot_tip_fields(result)
    try:
        fig.savefig(path, dpi=150)
    finally:
        plt.close(fig)
    return str(path)


# -- ngcrack sweep ---------------------------------------------------------------------
def _add_sweep_parser(sub) -> None:
    import dataclasses

    from ..io.results import PROBLEMS
    from ..studies.grid import PARAMETERS

    sw = sub.add_parser(
        "sweep", help="solve a grid of problems into a sweep store (resumable)",
        description="Solve every point of a parameter grid not yet in the store; each finished "
                    "point is committed at once, so a killed or interrupted sweep resumes when "
                    "run again.  Values: a list 0.1,1,10 or a log range START:STOP:N "
                    "(N points per decade, both ends included).")
    phys = sw.add_argument_group("problem")
    phys.add_argument("--model", choices=["strip"], default="strip",
                      help="specimen (default: %(default)s)")
    phys.add_argument("--condition", choices=["stress", "strain", "both"], default="stress",
                      help="plane stress, plane strain or both (default: %(default)s)")
    phys.add_argument("--faces", choices=["immersed", "not-immersed", "both"], default="immersed",
                      help="crack faces at mu = 0, impermeable, or both (default: %(default)s)")
    phys.add_argument("--zone", choices=["permeable", "impermeable"], default=None,
                      help="cohesive zone type, with --lc or --lc-over-lss (default: the paper's)")
    fields = {f.name: f for f in dataclasses.fields(PROBLEMS["strip"])}
    for param in PARAMETERS:  # one option per sweep parameter: a new parameter is a table row
        if param.field not in fields:
            continue
        required = fields[param.field].default is dataclasses.MISSING and not param.per_lss
        default = "" if required or fields[param.field].default is None \
            else f" (default: {fields[param.field].default:g})"
        phys.add_argument(param.option, dest=f"sweep_{param.name}", metavar="VALUES",
                          required=required, default=None,
                          help=f"{param.help}{' (required)' if required else default}")
    _add_discretisation_options(sw)
    out = sw.add_argument_group("execution and output")
    out.add_argument("--store", metavar="FILE.h5", required=True,
                     help="the sweep store (SQLite, ngcrack.io.sweepstore; created if missing, resumed if "
                          "present; an HDF5 store of before is converted)")
    where = out.add_mutually_exclusive_group()
    where.add_argument("--workers", type=_number(int), default=None, metavar="N",
                       help="solve in N local processes (default: one after the other, here)")
    where.add_argument("--scheduler", metavar="ADDRESS", default=None,
                       help="solve on the dask.distributed scheduler at ADDRESS "
                            "(needs pip install 'ngcrack[dask]')")
    out.add_argument("--json", action="store_true",
                     help="at the end print one JSON list (one object per point) on stdout")
    out.add_argument("--quiet", "-q", action="store_true",
                     help="no progress bar or messages on stderr (errors still shown)")
    out.add_argument("--error-estimate", dest="error_estimate", action="store_true",
                     help="store the error bar J_error = 3 |J*(richer) - J*|/J_e of each solved "
                          "point (one more solve at order p + 1, deeper tip grading)")


def _sweep_points(args):
    """The problems of the grid the arguments describe; InputError on bad input."""
    from ..studies.grid import PARAMETERS, grid

    options = {p.name: p.option for p in PARAMETERS}
    ranges = {p.name: getattr(args, f"sweep_{p.name}") for p in PARAMETERS
              if getattr(args, f"sweep_{p.name}", None) is not None}
    if args.zone is not None:
        ranges["zone"] = args.zone
    try:
        return grid(args.model, faces=args.faces, condition=args.condition, **ranges)
    except (ValueError, TypeError) as exc:
        message = " ".join(str(exc).split())
        message = re.sub(r"^(\w+)|(?<= and )(\w+)",
                         lambda m: options.get(m.group(0), m.group(0)), message)
        raise InputError(_option_message(ValueError(message))) from None


def _sweep_row_text(row) -> str:
    state = "failed: " + str(row["error"]) if row["status"] == "failed" else \
        ("computed" if row["computed"] else "from the store")
    result = "" if row["J_over_Je"] is None else \
        f"J*/J_e = {row['J_over_Je']:.6f}  K_I/K_e = {row['KI_over_Ke']:.6f}  "
    lc = f" l_c/h = {row['lc']:g}" if row.get("lc") is not None else ""
    return (f"{row['faces']:>12} {row['condition']:>6} Pe = {row['Pe']:<10.4g} nu = {row['nu']:<7g} "
            f"eps = {row['strain']:<7g}{lc} p = {row['order']}  {result}{state}")


def _sweep(args) -> int:
    import time

    from ..discretization import Discretization
    from ..fem.solver import choose_inverse
    from ..io.results import check_writable
    from ..studies.sweep import SweepInterrupted, sweep
    from ..io.sweepstore import StoreLockedError, SweepStore

    def log(message):
        if not args.quiet:
            print(f"{PROG}: {message}", file=sys.stderr, flush=True)

    t0 = time.perf_counter()
    with stdout_to_stderr():
        try:
            disc = Discretization(**_discretisation_kwargs(args))
            choose_inverse(disc.inverse)
        except (ValueError, TypeError) as exc:
            raise InputError(_option_message(exc)) from None
        points = _sweep_points(args)
        if args.workers is not None and args.workers < 1:
            raise InputError(f"--workers = {args.workers} must be at least 1")
        if args.scheduler is not None:
            import importlib.util

            if importlib.util.find_spec("distributed") is None:
                raise InputError("--scheduler needs dask.distributed, an optional dependency: "
                                 "pip install 'ngcrack[dask]'")
        try:
            check_writable(args.store)
            store = SweepStore(args.store)
        except StoreLockedError as exc:
            raise InputError(str(exc)) from None
        except (ValueError, OSError) as exc:
            raise InputError(f"--store = {args.store!r}: {' '.join(str(exc).split())}") from None
        log(f"sweep of {len(points)} points into {args.store}"
            + (f" on {args.workers} workers" if args.workers else "")
            + (f" on the dask scheduler {args.scheduler}" if args.scheduler else ""))
        interrupted = False
        try:
            report = sweep(points, store=store, discretization=disc, workers=args.workers,
                           scheduler=args.scheduler, progress=False if args.quiet else None,
                           error_estimate=args.error_estimate)
        except SweepInterrupted as exc:
            report, interrupted = exc.report, True
        except ConnectionError as exc:
            raise InputError(f"--scheduler = {args.scheduler!r}: {exc}") from None
        finally:
            store.close()
        elapsed = time.perf_counter() - t0
        summary = (f"{len(report.rows)} of {len(points)} points in {args.store}: "
                   f"{report.computed} computed, {report.skipped} from the store, "
                   f"{report.failed} failed ({elapsed:.1f} s)")
        if interrupted:
            print(f"{PROG}: {'terminated' if _TERMINATED else 'interrupted'}: {summary}; run the "
                  "same command again to resume", file=sys.stderr)
        else:
            log(summary)
        if report.failed and not interrupted:
            print(f"{PROG}: warning: {report.failed} points failed (status \"failed\" in the store)",
                  file=sys.stderr)
        if report.error is not None:
            print(f"{PROG}: error: the sweep stopped: {report.error}; {report.unfinished} points "
                  "not run (run the same command again to resume)", file=sys.stderr)

    if args.json:
        rows = [{k: _finite_or_none(v) for k, v in row.items()} for row in report.rows]
        print(json.dumps(rows, allow_nan=False))
    else:
        for row in report.rows:
            print(_sweep_row_text(row))
    sys.stdout.flush()
    if interrupted:
        return 143 if _TERMINATED else 130  # SIGTERM stops like Ctrl-C
    return 0 if report.ok else 1


# -- ngcrack convergence -------------------------------------------------------------------
def _add_convergence_parser(sub, run) -> None:
    """``ngcrack convergence``: the options of ``run`` (copied from its parser, so the two
    stay alike) and those of the study."""
    conv = sub.add_parser(
        "convergence", add_help=False, help="J*/J_e against the element order, tip refinement "
                                            "or domain size (ngcrack.studies.convergence)",
        description="Solve one problem (the options of run) for each element order (--study "
                    "order), tip refinement depth (tip) or strip length / disc radius (length) "
                    "and report ndof, wall time, J*/J_e, the successive differences and the "
                    "error against the finest entry.")
    conv._add_container_actions(run)  # what argparse's parents= does: run's groups and options
    study = conv.add_argument_group("study")
    study.add_argument("--study", choices=["order", "tip", "length"], default="order",
                       help="what varies: the element order (default), tip_levels, or the strip "
                            "--length / tip --radius")
    study.add_argument("--orders", default=None, metavar="A:B",
                       help="orders of the order study, a range a:b or a list (default 1:8)")
    study.add_argument("--values", default=None, metavar="LIST",
                       help="values of the tip or length study, a list (tip: a range a:b too; "
                            "default: ngcrack.studies.convergence.default_values)")
    study.add_argument("--csv", metavar="FILE", default=None, help="write the table as CSV")
    study.add_argument("--plot", metavar="FILE.png", default=None,
                       help="plot the error against ndof (matplotlib)")


def _convergence_values(args, problem):
    from ..studies.convergence import parse_int_range

    varied = {"order": ("--order", args.order), "tip": ("--tip-levels", args.tip_levels),
              "length": ("--radius", args.radius) if args.model == "tip" else ("--length", args.length)}
    option, given = varied[args.study]
    if given is not None:
        raise InputError(f"{option} is what --study {args.study} varies: give "
                         f"{'--orders' if args.study == 'order' else '--values'} instead")
    if args.study == "order":
        if args.values is not None:
            raise InputError("--values applies to --study tip and length; give --orders")
        return parse_int_range(args.orders or "1:8")
    if args.orders is not None:
        raise InputError(f"--orders applies to --study order; give --values for --study {args.study}")
    if args.values is None:
        return None
    if args.study == "tip":
        return parse_int_range(args.values, name="--values", low=0, high=40)
    from ..studies.grid import parse_values

    return parse_values(args.values, name="--values")


def _convergence(args) -> int:
    def log(message):
        if not args.quiet:
            print(f"{PROG}: {message}", file=sys.stderr, flush=True)

    with stdout_to_stderr():
        if getattr(args, "error_estimate", False):
            raise InputError("--error-estimate applies to run and sweep (a study has its own errors)")
        if getattr(args, "vtk", None) is not None:
            raise InputError("--vtk applies to run (one solution), not to a study")
        problem, disc = _build(args)
        try:
            values = _convergence_values(args, problem)
        except ValueError as exc:
            raise InputError(" ".join(str(exc).split())) from None
        from ..studies.convergence import study_discretizations

        try:  # check every value before the first solve
            study_discretizations(problem, disc, args.study, values or ())
        except (ValueError, TypeError) as exc:
            raise InputError(_option_message(exc)) from None
        for option, path in (("--csv", args.csv), ("--plot", args.plot)):
            if path is not None:
                from ..io.results import check_writable

                try:
                    check_writable(path)
                except ValueError as exc:
                    raise InputError(f"{option} = {path!r} cannot be written: {exc}") from None
        import ngsolve

        from ..studies.convergence import convergence
        from ..fem.solver import SolveError

        msg_level = ngsolve.ngsglobals.msg_level
        if args.quiet:
            ngsolve.ngsglobals.msg_level = 0
        try:
            log(f"convergence study ({args.study}) of {args.model}: {values or 'default values'}")
            table = convergence(problem, disc, study=args.study, values=values,
                                progress=lambda row: log("  " + ", ".join(
                                    f"{k} = {v:.8g}" if isinstance(v, float) else f"{k} = {v}"
                                    for k, v in row.items())))
        except ValueError as exc:
            raise InputError(_option_message(exc)) from None
        except SolveError as exc:
            print(f"{PROG}: error: solve failed: {' '.join(str(exc).split())}", file=sys.stderr)
            return 1
        finally:
            ngsolve.ngsglobals.msg_level = msg_level
        try:
            if args.csv:
                log(f"wrote {table.to_csv(args.csv)}")
            if args.output:
                log(f"wrote {table.to_hdf5(args.output)}")
            if args.plot:
                table.plot(args.plot)
                log(f"wrote {args.plot}")
        except OSError as exc:
            print(f"{PROG}: error: could not write: {exc}", file=sys.stderr)
            return 1

    rows = table.rows()
    if args.json:
        for row in rows:
            if table.parameter != "order":
                row[table.parameter] = row["value"]
        print(json.dumps(rows, allow_nan=False))
    else:
        name = table.parameter
        first = "" if name == "order" else f"{name:>10} "
        print(f"{'':2}{first}{'order':>5} {'ndof':>7} {'wall s':>7} {'J*/J_e':>14} "
              f"{'difference':>10} {'error':>9} {'K_I/K_e':>10}" +
              (f" {'delta_f':>10}" if any(r["delta_tip_norm"] is not None for r in rows) else ""))
        for r in rows:
            diff = "" if r["difference"] is None else f"{r['difference']:.1e}"
            first = "" if name == "order" else f"{r['value']:>10g} "
            line = (f"{'':2}{first}{r['order']:>5d} {r['ndof']:>7d} {r['wall_s']:>7.2f} "
                    f"{r['J_over_Je']:>14.10f} {diff:>10} {r['error']:>9.1e} {r['KI_over_Ke']:>10.7f}")
            if r["delta_tip_norm"] is not None:
                line += f" {r['delta_tip_norm']:>10.7f}"
            print(line)
        print(f"  (error: against the last entry, {name} = {rows[-1]['value']:g})")
    sys.stdout.flush()
    return 0


# -- ngcrack figure --------------------------------------------------------------------
def _add_figure_parser(sub) -> None:
    from ..plotting.figures import DESCRIPTIONS

    fg = sub.add_parser(
        "figure", help="draw a figure of the paper (Figs. 3-17) from a sweep store",
        description="Draw Fig. N of Yu, Landis & Huang (2020) as PNG and PDF, with its points as "
                    "figNN.json, solving the points the sweep store lacks (ngcrack.plotting.figures).  A "
                    "progress bar on stderr follows each figure's solves in a terminal; otherwise "
                    "one line per figure.",
        # one indent for every line (the numbers padded on the right), so that the list is also
        # a valid reStructuredText block for the generated CLI reference
        epilog="figures:\n\n" + "\n".join(f"  {str(n) + ':':<4}{text}" for n, text in DESCRIPTIONS.items()),
        formatter_class=argparse.RawDescriptionHelpFormatter)
    fg.add_argument("number", nargs="?", type=_number(int), default=None, metavar="N",
                    help="figure number, 3..17 (listed below)")
    fg.add_argument("--all", action="store_true", help="every figure, 3..17")
    fg.add_argument("--store", metavar="FILE.h5", default=None,
                    help="the sweep store (default: OUTDIR/figures.h5, or figures-quick.h5 with --quick)")
    fg.add_argument("--outdir", metavar="DIR", default="figures",
                    help="where figNN.png and figNN.pdf go (default: %(default)s)")
    fg.add_argument("--workers", type=_number(int), default=None, metavar="N",
                    help="solve missing points in N local processes")
    fg.add_argument("--quick", action="store_true",
                    help="coarse grids at order 2: a few points per curve (tests, previews)")
    fg.add_argument("--quiet", "-q", action="store_true", help="no progress messages on stderr")


def _figure(args) -> int:
    import time

    from ..plotting.figures import FIGURES, make_all

    if args.all == (args.number is not None):
        raise InputError("give a figure number N or --all (not both)")
    if args.number is not None and args.number not in FIGURES:
        raise InputError(f"figure {args.number} is not one of {min(FIGURES)}..{max(FIGURES)}")
    if args.workers is not None and args.workers < 1:
        raise InputError(f"--workers = {args.workers} must be at least 1")
    store = args.store or os.path.join(args.outdir, "figures-quick.h5" if args.quick else "figures.h5")

    def log(message):
        if not args.quiet:
            print(f"{PROG}: {message}", file=sys.stderr, flush=True)

    if os.path.exists(store) or os.path.exists(store + ".journal"):
        from ..io.sweepstore import read_records

        try:  # a store that is not one (truncated, foreign, newer) is bad input, before any solve
            read_records(store)
        except ValueError as exc:
            raise InputError(f"--store = {store!r}: {' '.join(str(exc).split())}") from None
    t0 = time.perf_counter()
    with stdout_to_stderr():
        numbers = list(FIGURES) if args.all else [args.number]
        from ..io.sweepstore import StoreLockedError

        try:
            out = make_all(store=store, outdir=args.outdir, workers=args.workers, quick=args.quick,
                           numbers=numbers, log=log, progress=False if args.quiet else None)
        except StoreLockedError as exc:
            raise InputError(str(exc)) from None
    for paths in out.values():
        for path in paths:
            print(path)
    log(f"{len(out)} figures in {time.perf_counter() - t0:.1f} s (store {store})")
    return 0


_TERMINATED = []
"""Set when SIGTERM arrived: it stops like Ctrl-C (finished sweep points saved), exit 143."""


def _on_sigterm(signum, frame):
    import signal

    _TERMINATED.append(signum)
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:  # started with SIGINT ignored (&, nohup)
        raise KeyboardInterrupt  # commits are safe against it (ngcrack.io.sweepstore.sigint_deferred)
    signal.raise_signal(signal.SIGINT)  # through the Ctrl-C path (deferred inside a commit)


def main(argv=None) -> int:
    """Entry point of the ``ngcrack`` console script; returns the exit status."""
    import signal
    import threading

    _TERMINATED.clear()
    own = threading.current_thread() is threading.main_thread() and \
        signal.getsignal(signal.SIGTERM) is signal.SIG_DFL
    if own:
        signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        return _main(argv)
    finally:
        if own:
            signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _main(argv) -> int:
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        if args.command == "run":
            return _run(args)
        if args.command == "sweep":
            return _sweep(args)
        if args.command == "figure":
            return _figure(args)
        if args.command == "convergence":
            return _convergence(args)
        if args.command == "tables":
            from .tables import run as _run_tables

            return _run_tables(args)
        if args.command in ("toughness", "predict"):
            from .toughness import run as _run_toughness

            return _run_toughness(args)
        raise InputError(f"unknown command {args.command!r}")
    except InputError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{PROG}: {'terminated' if _TERMINATED else 'interrupted'}", file=sys.stderr)
        return 143 if _TERMINATED else 130
    except SystemExit as exc:  # --help, --version
        return exc.code if isinstance(exc.code, int) else 0


if __name__ == "__main__":
    sys.exit(main())
