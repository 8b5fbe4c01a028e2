"""What the subcommands of the command line share: the parser class (one-line errors, exit 2),
number arguments, the discretisation options, the messages that name an
option, the redirection of stdout while a solve runs (so that ``--json`` prints only the
object), the SIGTERM state (a terminated sweep exits 143, an interrupted one 130) and the
console script's start-up without garbage collection."""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import re
import sys
from pathlib import Path
from typing import Any

from ..models.registry import model_of

__all__ = ["PROG", "SUBCOMMAND_HELP", "InputError", "Parser", "values_joined", "number", "OPTION_NAMES",
           "option_message",
           "finite_or_none", "DISCRETISATION_OPTIONS", "add_discretisation_options", "discretisation_kwargs",
           "add_tolerance_option", "table_used", "strip_discretization", "tolerance_keys", "unverified_tolerance",
           "check_writable_option", "check_solver_and_output", "check_vtk_and_plot", "plot_file",
           "logger", "stdout_to_stderr", "TERMINATED", "on_sigterm"]

PROG = "ngcrack"

SUBCOMMAND_HELP = {
    "run": "solve one problem and report J*/J_e, K_I/K_e",
    "sweep": "solve a grid of problems into a sweep store (resumable)",
    "convergence": "J*/J_e against the element order, tip refinement or domain size (ngcrack.studies.convergence)",
    "figure": "draw a figure of the paper (Figs. 3-17) from a sweep store",
    "tables": "regenerate the shipped Lambda tables (ngcrack.io.tables)",
    "toughness": "intrinsic toughness Gamma_ss from pure-shear measurements (6.6)-(6.8)",
    "predict": "applied strain and J_e needed for steady growth at given speeds (Fig. 15b)",
}
"""The one-line help of each subcommand, in the order of ``ngcrack --help``: each module's
parser takes its line from here."""


class InputError(Exception):
    """Bad command line input: reported as one line, exit status 2."""


NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$", re.IGNORECASE)
"""What counts as a negative number, not an option, after an option that takes a value:
``-1``, ``-.5``, ``-1e-3``, ``-inf``, ``-nan``."""


def values_joined(argv) -> list[str]:
    """``argv`` with each negative number (:data:`NEGATIVE_NUMBER`) that follows an option
    joined to it: ``--strain -1e-3`` -> ``--strain=-1e-3``, which argparse reads as the
    option's value (also abbreviated, ``--str=-1e-3``); nothing after ``--`` changes."""
    argv = list(argv)
    out: list[str] = []
    i = 0
    while i < len(argv):
        token = argv[i]
        if token == "--":
            out.extend(argv[i:])
            break
        following = argv[i + 1] if i + 1 < len(argv) else None
        if len(token) > 1 and token.startswith("-") and "=" not in token and not NEGATIVE_NUMBER.match(token) \
                and following is not None and NEGATIVE_NUMBER.match(following):
            out.append(f"{token}={following}")
            i += 2
            continue
        out.append(token)
        i += 1
    return out


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors (no usage block), exit status 2.

    Values such as ``-1e-3`` or ``-inf`` after an option count as its value
    (:func:`values_joined`; argparse alone takes them for options), so that
    ``--strain -1e-3`` reports the range, not a syntax error.
    """

    def parse_known_args(self, args=None, namespace=None):
        argv = sys.argv[1:] if args is None else args
        return super().parse_known_args(values_joined(argv), namespace)

    def error(self, message):
        raise InputError(" ".join(message.split()))


def number(kind):
    """An argparse ``type`` that converts to ``kind`` (int or float) with a one-line message."""
    def convert(text):
        try:
            return kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{text!r} is not {'an integer' if kind is int else 'a number'}") from None
    convert.__name__ = kind.__name__
    return convert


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
    "tol": "--tol",
}
"""Parameter names of the dataclasses -> the command line options that set them."""


def option_message(exc: Exception) -> str:
    """A dataclass validation message with the parameter name replaced by its option."""
    message = str(exc)
    match = re.match(r"(\w+)", message)
    if match and match.group(1) in OPTION_NAMES:
        message = OPTION_NAMES[match.group(1)] + message[match.end():]
    return message


def finite_or_none(value):
    """``None`` for a NaN or infinite float (JSON has neither), the value otherwise."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


DISCRETISATION_OPTIONS = ("order", "tip_levels", "length", "maxh", "inverse", "wake", "ligament_layers",
                          "displacement_offset")
"""Discretization fields that ``run`` and ``sweep`` set from the command line."""
ACCURACY_OPTIONS = tuple(name for name in DISCRETISATION_OPTIONS if name != "inverse")
"""The discretisation options that set its accuracy (all but the solver): given any, ``--tol``'s
table choice is not used (the discretisation is ``Discretization()`` with the options given), so
that ``--order 5`` is the documented order-5 discretisation whatever mesh the table would have
chosen."""


def table_used(given: dict) -> bool:
    """Whether ``--tol``'s table choice applies under the discretisation options ``given``
    (:func:`discretisation_kwargs`): none of :data:`ACCURACY_OPTIONS` among them."""
    return not any(name in given for name in ACCURACY_OPTIONS)


def add_discretisation_options(parser: argparse.ArgumentParser) -> Any:
    """Add the discretisation options, shared by ``run`` (and so ``convergence``) and ``sweep``,
    to ``parser`` as one group, and return the group (``--tol`` joins it,
    :func:`add_tolerance_option`).

    The options are added to the command's parser, not taken from parent parsers: each
    ArgumentParser costs argparse's gettext look-ups of its titles (docs/notes/speed.md,
    "BLAS threads and the start-up")."""
    num = parser.add_argument_group("discretisation (defaults: ngcrack.Discretization)")
    num.add_argument("--order", type=number(int), default=None,
                     help="polynomial order p of mu, 1..10; displacements p + 1 (p + 2 with a "
                          "cohesive zone, see --displacement-offset)")
    num.add_argument("--tip-levels", type=number(int), default=None, metavar="N",
                     help="geometric refinement levels at the tip (default: from the problem)")
    num.add_argument("--length", type=number(float), default=None, metavar="L",
                     help="strip ends at L max(h, l_ss) from the tip (behind impermeable faces "
                          "without a permeable zone: L h)")
    num.add_argument("--maxh", type=number(float), default=None, metavar="H",
                     help="element size in the core, in units of h")
    num.add_argument("--inverse", choices=["auto", "umfpack", "pardiso"], default=None,
                     help="direct solver (default: auto = pardiso if available, else umfpack)")
    num.add_argument("--wake", choices=["auto", "on", "off"], default=None,
                     help="geometric layers along the crack faces for a fast crack (default: "
                          "auto = on in plane strain only)")
    num.add_argument("--ligament-layers", dest="ligament_layers", choices=["auto", "on", "off"], default=None,
                     help="the same layers along the ligament (default: auto = on for the "
                          "solvent-permeable cohesive zone when l_ss < h)")
    num.add_argument("--displacement-offset", dest="displacement_offset", type=number(int), default=None,
                     metavar="K", help="displacement order = p + K, K = 1 or 2 (default: 1, 2 with a cohesive zone)")
    return num


def discretisation_kwargs(args) -> dict:
    """The discretisation options given on the command line (``None``: the default)."""
    return {k: getattr(args, k) for k in DISCRETISATION_OPTIONS if getattr(args, k) is not None}


def add_tolerance_option(num, default: float | None) -> None:
    """Add ``--tol`` to the discretisation group ``num`` (:func:`add_discretisation_options`).
    ``run`` takes ``default`` 1e-4 (its default discretisation is the table's choice at 1e-4);
    ``convergence`` takes ``None`` (its base stays ``Discretization()`` unless ``--tol`` is
    given)."""
    from ..inputs.tolerance import TOLERANCE_RANGE

    low, high = TOLERANCE_RANGE
    text = f"default: {default:g}" if default is not None else "default: none, ngcrack.Discretization()"
    num.add_argument("--tol", type=number(float), default=default, metavar="TOL", action=_GivenTolerance,
                     help=f"accuracy asked for on J*/J_e, in [{low:g}, {high:g}] ({text}): the cheapest "
                          "discretisation measured to meet it for the case, from the table of "
                          "benchmarks/tolerance_table.py (ngcrack.inputs.tolerance.tolerance_choice); "
                          "--order, --maxh, --wake and the other options above that set the accuracy "
                          "replace its choice (then ngcrack.Discretization() with them), --inverse "
                          "does not "
                          "(--model strip; --model sheet: on its thickness mean, default 1e-3, from "
                          "ngcrack/models/sheet_choice_table.csv within --memory-limit, ngcrack.models.sheet_choice; "
                          "the crack-tip model keeps its default)")


class _GivenTolerance(argparse.Action):
    """Store ``--tol`` and record that it was given (``tol_given``): the sheet's default accuracy
    differs from the strip's."""

    def __call__(self, parser, namespace, values, option_string=None):
        setattr(namespace, self.dest, values)
        namespace.tol_given = True


def strip_discretization(args, problem):
    """The strip's Discretization from the options: the tolerance table's choice for
    ``args.tol`` (if any, :func:`ngcrack.inputs.tolerance.tolerance_choice`, with ``tol`` for its
    check) and the explicit discretisation options, or, when one of :data:`ACCURACY_OPTIONS` is
    given, ``Discretization()`` with the options alone; ``ValueError`` on bad input."""
    from ..inputs.discretization import Discretization
    from ..inputs.tolerance import tolerance_choice

    given = discretisation_kwargs(args)
    tol = getattr(args, "tol", None)
    if tol is None or not table_used(given):
        return Discretization(**given)
    return Discretization(**{**tolerance_choice(problem, tol).settings, "tol": tol, **given})


def tolerance_keys(args, problem) -> dict:
    """The JSON keys of ``--tol``: ``tol``, ``tol_choice`` (what the table chose, or why it
    did not: :meth:`ngcrack.inputs.tolerance.ToleranceChoice.summary`), ``tol_overridden``
    (the explicit options that take precedence over it) and ``tol_used`` (false when one of
    them is in :data:`ACCURACY_OPTIONS`: the table's choice is then not used at all); none
    without ``--tol``."""
    from ..inputs.tolerance import tolerance_choice

    tol = getattr(args, "tol", None)
    if getattr(args, "sheet_tol_keys", None) is not None:
        return args.sheet_tol_keys  # what the sheet's choice did (ngcrack.cli.sheet.choose)
    if tol is None:
        return {}
    try:
        choice = tolerance_choice(problem, tol)
    except ValueError as exc:
        raise InputError(option_message(exc)) from None
    given = discretisation_kwargs(args) if model_of(problem).tolerance_table else {}
    return {"tol": tol, "tol_choice": choice.summary(),
            "tol_overridden": [OPTION_NAMES.get(k, "--" + k.replace("_", "-")) for k in given],
            "tol_used": table_used(given)}


def unverified_tolerance(args, choices) -> str | None:
    """The warning when ``--tol``'s table applies but did not hold some of the strip points whose
    ``choices`` (:meth:`ngcrack.inputs.tolerance.ToleranceChoice.summary`, the ``tol_choice`` of
    :func:`tolerance_keys`) are given: they get ``Discretization()``, verified on the defaults
    grid, not for ``--tol``, or the choice of the nearest tabulated Poisson ratio (``verified``
    false); else ``None``, also with ``--error-estimate``, which gives the error bar."""
    tol = getattr(args, "tol", None)
    if tol is None or getattr(args, "error_estimate", False) or not table_used(discretisation_kwargs(args)):
        return None
    notes = [c["note"] for c in choices if c["source"] == "default" or c.get("verified") is False]
    if not notes:
        return None
    where = (f"here: {notes[0]}" if len(choices) == 1
             else f"at {len(notes)} of {len(choices)} points (the first: {notes[0]})")
    return f"{PROG}: warning: --tol {tol:g} is not verified {where}; --error-estimate adds an error bar to J*/J_e"


def check_writable_option(option: str, given, path=None) -> None:
    """``InputError`` naming ``option`` (given as ``given``) unless ``path`` (default:
    ``given``) can be written (:func:`ngcrack.io.results.check_writable`; no folders are
    created)."""
    from ..io.results import check_writable

    try:
        check_writable(given if path is None else path)
    except ValueError as exc:
        raise InputError(f"{option} = {given!r} cannot be written: {exc}") from None

def check_solver_and_output(args, disc) -> None:
    """Resolve ``disc.inverse`` now, outside any TaskManager (an unavailable pardiso is an input
    error, and the cached availability probe is far slower inside NGSolve's TaskManager), and
    check ``--output``, ``--vtk`` and ``--plot`` (:func:`check_vtk_and_plot`) before a solve."""
    from ..fem.solver import choose_inverse

    try:
        choose_inverse(disc.inverse)
    except ValueError as exc:
        raise InputError(option_message(exc)) from None
    if getattr(args, "output", None) is not None:
        check_writable_option("--output", args.output)
    check_vtk_and_plot(args)


def check_vtk_and_plot(args) -> None:
    """``InputError`` naming ``--vtk`` or ``--plot`` when the file it names cannot be written (its
    folder must exist: no folders are created) or, for ``--plot``, has a suffix matplotlib does
    not write (:func:`plot_file`)."""
    if getattr(args, "vtk", None) is not None:  # like --output: no folders are created
        stem = Path(args.vtk)
        stem = stem.with_suffix("") if stem.suffix == ".vtu" else stem
        check_writable_option("--vtk", args.vtk, stem.with_name(stem.name + ".vtu"))
    if getattr(args, "plot", None) is not None:
        try:
            written = plot_file(args.plot)
        except ValueError as exc:
            raise InputError(f"--plot = {args.plot!r}: {exc}") from None
        check_writable_option("--plot", args.plot, written)


def plot_file(path) -> Path:
    """The file that ``--plot path`` writes: ``path``, or ``path`` with matplotlib's default
    suffix (``savefig.format``, ``.png``) when it has none, as ``Figure.savefig`` does;
    ``ValueError`` for a suffix that matplotlib does not write."""
    import matplotlib
    from matplotlib.backend_bases import FigureCanvasBase

    path = Path(path)
    kinds = FigureCanvasBase.get_supported_filetypes()
    if not path.suffix:
        return path.with_name(path.name + "." + matplotlib.rcParams["savefig.format"])
    if path.suffix[1:].lower() not in kinds:
        raise ValueError(f"matplotlib writes {', '.join(sorted(kinds))}, not {path.suffix!r}")
    return path


def logger(args):
    """``log(message)``: one line ``ngcrack: message`` on stderr, unless ``args.quiet``."""
    def log(message):
        if not args.quiet:
            print(f"{PROG}: {message}", file=sys.stderr, flush=True)
    return log


@contextlib.contextmanager
def stdout_to_stderr():
    """Send everything written to stdout, by Python or by C++ (fd 1), to stderr."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        with contextlib.redirect_stdout(sys.stderr):
            yield
    finally:
        try:
            sys.stderr.flush()
        finally:
            os.dup2(saved, 1)
            os.close(saved)


TERMINATED: list[int] = []  # the signal numbers
"""Set when SIGTERM arrived: it stops like Ctrl-C (finished sweep points saved), exit 143."""


def on_sigterm(signum, frame):
    """The SIGTERM handler of :func:`ngcrack.cli.main.main`: stop like Ctrl-C."""
    import signal

    TERMINATED.append(signum)
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:  # started with SIGINT ignored (&, nohup)
        raise KeyboardInterrupt  # a commit holds SIGTERM back (ngcrack.io.sweepstore.interrupts_deferred)
    signal.raise_signal(signal.SIGINT)  # through the Ctrl-C path (deferred inside a commit)
