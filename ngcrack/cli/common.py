"""What the subcommands of the command line share: the parser class (one-line errors, exit 2),
number arguments, the discretisation options, the messages that name an
option, the redirection of stdout while a solve runs (so that ``--json`` prints only the
object), the SIGTERM state (a terminated sweep exits 143, an interrupted one 130) and the
console script's start-up without garbage collection."""

from __future__ import annotations

import argparse
import contextlib
import gc
import math
import os
import re
import sys
from typing import Any

__all__ = ["PROG", "SUBCOMMAND_HELP", "InputError", "Parser", "number", "OPTION_NAMES", "option_message",
           "finite_or_none", "DISCRETISATION_OPTIONS", "add_discretisation_options", "discretisation_kwargs",
           "add_tolerance_option", "table_used", "strip_discretization", "tolerance_keys", "unverified_tolerance",
           "check_writable_option",
           "logger", "stdout_to_stderr", "TERMINATED", "on_sigterm", "begin_startup", "end_startup"]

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


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors (no usage block), exit status 2.

    Values such as ``-1e-3`` or ``-inf`` count as negative numbers (argparse alone takes
    them for options), so that ``--strain -1e-3`` reports the range, not a syntax error.
    """

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        # The one private attribute of argparse used here: argparse (3.11 to 3.13) has no
        # public way to say what a negative number is; it takes ``-\d+`` and ``-\d*.\d+`` only,
        # so ``--strain -1e-3`` and ``--Pe -inf`` were "expected one argument".  Rewriting argv
        # before parsing would have to redo argparse's own reading of options (abbreviations
        # such as ``--str -1e-3``, flags, positionals); ``--strain=-1e-3`` works without this.
        # tests/test_cli.py checks both that plain argparse refuses ``-inf`` and that ours reads it.
        self._negative_number_matcher = NEGATIVE_NUMBER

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
    ArgumentParser costs argparse's gettext look-ups of its titles (0.2 ms each, on the disk),
    and ``run`` had ten (measured: its parser 8 ms of a 0.45 s process, then 3 ms)."""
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
    from ..discretization import TOLERANCE_RANGE

    low, high = TOLERANCE_RANGE
    text = f"default: {default:g}" if default is not None else "default: none, ngcrack.Discretization()"
    num.add_argument("--tol", type=number(float), default=default, metavar="TOL",
                     help=f"accuracy asked for on J*/J_e, in [{low:g}, {high:g}] ({text}): the cheapest "
                          "discretisation measured to meet it for the case, from the table of "
                          "benchmarks/tolerance_table.py (ngcrack.discretization.tolerance_choice); "
                          "--order, --maxh, --wake and the other options above that set the accuracy "
                          "replace its choice (then ngcrack.Discretization() with them), --inverse "
                          "does not "
                          "(--model strip; the crack-tip model keeps its default)")


def strip_discretization(args, problem):
    """The strip's Discretization from the options: the tolerance table's choice for
    ``args.tol`` (if any, :func:`ngcrack.discretization.tolerance_choice`, with ``tol`` for its
    check) and the explicit discretisation options, or, when one of :data:`ACCURACY_OPTIONS` is
    given, ``Discretization()`` with the options alone; ``ValueError`` on bad input."""
    from ..discretization import Discretization, tolerance_choice

    given = discretisation_kwargs(args)
    tol = getattr(args, "tol", None)
    if tol is None or not table_used(given):
        return Discretization(**given)
    return Discretization(**{**tolerance_choice(problem, tol).settings, "tol": tol, **given})


def tolerance_keys(args, problem) -> dict:
    """The JSON keys of ``--tol``: ``tol``, ``tol_choice`` (what the table chose, or why it
    did not: :meth:`ngcrack.discretization.ToleranceChoice.summary`), ``tol_overridden``
    (the explicit options that take precedence over it) and ``tol_used`` (false when one of
    them is in :data:`ACCURACY_OPTIONS`: the table's choice is then not used at all); none
    without ``--tol``."""
    from ..discretization import tolerance_choice

    tol = getattr(args, "tol", None)
    if tol is None:
        return {}
    try:
        choice = tolerance_choice(problem, tol)
    except ValueError as exc:
        raise InputError(option_message(exc)) from None
    given = discretisation_kwargs(args) if problem.model == "strip" else {}
    return {"tol": tol, "tol_choice": choice.summary(),
            "tol_overridden": [OPTION_NAMES.get(k, "--" + k.replace("_", "-")) for k in given],
            "tol_used": table_used(given)}


def unverified_tolerance(args, choices) -> str | None:
    """The warning when ``--tol``'s table applies but did not hold some of the strip points whose
    ``choices`` (:meth:`ngcrack.discretization.ToleranceChoice.summary`, the ``tol_choice`` of
    :func:`tolerance_keys`) are given: they get ``Discretization()``, measured for the defaults
    grid, not for ``--tol``, or the choice of the nearest measured Poisson ratio (``verified``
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


_STARTUP: list[bool] = []
"""Holds True while :func:`begin_startup`'s window is open."""


def begin_startup() -> None:
    """Switch the cyclic garbage collector off for the start-up of the console script
    (:func:`ngcrack.cli.main.console`), until :func:`end_startup`.

    Why: the imports of a command (NumPy, Netgen, NGSolve, the ngcrack modules) build about
    50k objects that live as long as the process, and the collector, run every 700
    allocations, went through them 61 times: 7-10 ms of the 0.44 s of ``ngcrack run --Pe 1``,
    where its solve and post-processing triggered no collection (measured with
    ``gc.callbacks``; docs/notes/speed.md).  A collection after the imports found 620
    unreachable objects: what the window keeps of garbage.  A no-op when the collector is off
    already (the caller's choice stays)."""
    if gc.isenabled():
        gc.disable()
        _STARTUP.append(True)


def end_startup() -> None:
    """Close :func:`begin_startup`'s window: the objects built so far go to the collector's
    permanent generation (``gc.freeze``: never traversed again, as the objects of a module are
    never freed) and the collector runs as usual from here.  Called once the command has
    imported what it works with (``run``: after its import of ngsolve; every other command
    before it starts, :func:`ngcrack.cli.main.main`); a no-op outside the window, so that
    :func:`ngcrack.cli.main.main` called from Python leaves the collector alone."""
    if _STARTUP:
        _STARTUP.clear()
        gc.freeze()
        gc.enable()
