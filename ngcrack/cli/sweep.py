"""``ngcrack sweep``: solve a grid of problems into a sweep store, resumably
(:func:`ngcrack.studies.sweep.sweep`); one line per point, or one JSON list.

Its problem options come from the table of sweep parameters
(:data:`ngcrack.studies.grid.PARAMETERS`): a new parameter is a row there, not an option here.
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib.util
import json
import re
import sys
import time

from ..inputs.discretization import Discretization
from ..inputs.sheet import SheetDiscretization
from ..inputs.tolerance import DEFAULT_TOLERANCE, tolerance_choice
from ..io.results import check_writable
from ..io.sweepstore import StoreLockedError, SweepStore
from ..models.registry import get
from ..studies.grid import PARAMETERS, grid
from ..studies.sweep import SweepInterrupted, sweep
from .common import (
    DISCRETISATION_OPTIONS,
    PROG,
    SUBCOMMAND_HELP,
    TERMINATED,
    InputError,
    add_discretisation_options,
    add_tolerance_option,
    discretisation_kwargs,
    finite_or_none,
    logger,
    number,
    option_message,
    stdout_to_stderr,
    strip_discretization,
    unverified_tolerance,
)
from .gel_run import add_gel_law_options, gel_discretization_from, gel_ranges, gel_sweep
from .sheet import SHEET_OPTIONS, sweep_choices

__all__ = ["add_parser", "run"]


def _add_problem_options(parser: argparse.ArgumentParser) -> None:
    """Add the problem group of ``sweep`` to ``parser``: one option per sweep parameter."""
    phys = parser.add_argument_group("problem")
    phys.add_argument("--model", choices=["strip", "sheet"], default="strip",
                      help="specimen (default: %(default)s; sheet: the strip as a 3D sheet of "
                           "thickness --thickness, ngcrack.SheetProblem)")
    phys.add_argument("--condition", choices=["stress", "strain", "both"], default="stress",
                      help="plane stress, plane strain or both (default: %(default)s)")
    phys.add_argument("--faces", choices=["immersed", "not-immersed", "impermeable", "both"], default="immersed",
                      help="crack faces at mu = 0, impermeable (not-immersed; impermeable is its alias), "
                           "or both (default: %(default)s)")
    phys.add_argument("--zone", choices=["permeable", "impermeable"], default=None,
                      help="cohesive zone type, with --lc or --lc-over-lss (default: the paper's)")
    add_gel_law_options(phys)
    fields = {f.name: f for f in dataclasses.fields(get("sheet").problem_class())}
    fields.update({f.name: f for f in dataclasses.fields(get("strip").problem_class())})  # Pe: the strip's help
    for param in PARAMETERS:  # one option per sweep parameter: a new parameter is a table row
        if param.field not in fields:
            continue
        required = fields[param.field].default is dataclasses.MISSING and not param.per_lss \
            and param.field in SWEEP_REQUIRED
        given = fields[param.field].default
        default = "" if required or given is None or given is dataclasses.MISSING else f" (default: {given:g})"
        if required:  # checked in run(): not with --check
            REQUIRED_OPTIONS[f"sweep_{param.name}"] = param.option
        phys.add_argument(param.option, dest=f"sweep_{param.name}", metavar="VALUES", default=None,
                          help=f"{param.help}{' (required)' if required else default}")


REQUIRED_OPTIONS: dict[str, str] = {}
"""dest -> option of the options a sweep needs (all but ``--check``); filled by the parser."""

SWEEP_REQUIRED = ("peclet",)
"""Problem fields every sweep needs; the sheet's thickness is checked when the model is known."""

SHEET_SWEEP_OPTIONS = tuple(name for name in SHEET_OPTIONS if name in DISCRETISATION_OPTIONS)
"""Discretisation options of ``sweep`` that set a :class:`SheetDiscretization` field (the others
are the strip's): those of ``run --model sheet`` that ``sweep`` has."""


def _discretization(args):
    """The sweep's discretisation for its model from the options; InputError on bad input."""
    given = discretisation_kwargs(args)
    if gel_sweep(args):
        return gel_discretization_from(args, given)
    if args.model != "sheet":
        return Discretization(**given)
    if args.sweep_thickness is None:
        raise InputError("the following arguments are required: --thickness (for --model sheet)")
    strip_only = sorted(set(given) - set(SHEET_SWEEP_OPTIONS))
    if strip_only:
        raise InputError(f"--{strip_only[0].replace('_', '-')} does not apply to --model sheet")
    return SheetDiscretization(**given)


def _tolerance_points(points, args) -> list:
    """``(problem, Discretization)`` pairs: the tolerance table's choice for ``--tol`` at each
    point (as ``ngcrack run``), under the discretisation options given; InputError where the
    table holds nothing that tight for a point's case."""
    try:
        return [(problem, strip_discretization(args, problem)) for problem in points]
    except (ValueError, TypeError) as exc:
        raise InputError(option_message(exc)) from None


def add_parser(sub) -> argparse.ArgumentParser:
    """Register ``ngcrack sweep`` on the sub-parsers ``sub``."""
    sw = sub.add_parser(
        "sweep", help=SUBCOMMAND_HELP["sweep"],
        description="Solve every point of a parameter grid not yet in the store; each finished "
                    "point is committed at once, so a killed or interrupted sweep resumes when "
                    "run again.  Values: a list 0.1,1,10 or a log range START:STOP:N "
                    "(N points per decade, both ends included).")
    _add_problem_options(sw)
    add_tolerance_option(add_discretisation_options(sw), DEFAULT_TOLERANCE)
    out = sw.add_argument_group("execution and output")
    out.add_argument("--store", metavar="FILE.sqlite", default=None,
                     help="the sweep store, a SQLite file (ngcrack.io.sweepstore; any name, .sqlite by "
                          "convention; created if missing, in a folder that exists; resumed if present) "
                          "(required)")
    where = out.add_mutually_exclusive_group()
    where.add_argument("--workers", type=number(int), default=None, metavar="N",
                       help="solve in N local processes (default: one after the other, here)")
    where.add_argument("--scheduler", metavar="ADDRESS", default=None,
                       help="solve on the dask.distributed scheduler at ADDRESS "
                            "(needs pip install 'ngcrack[dask]')")
    out.add_argument("--json", action="store_true",
                     help="at the end print one JSON list (one object per point) on stdout")
    out.add_argument("--quiet", "-q", action="store_true",
                     help="no progress bar or messages on stderr (errors still shown)")
    check = sw.add_argument_group("checking a store")
    check.add_argument("--check", metavar="FILE.sqlite", default=None,
                       help="read every point of the store FILE and list those that cannot be read "
                            "(key and why; exit 1 if any), instead of a sweep")
    check.add_argument("--drop", action="store_true",
                       help="with --check: delete the points that cannot be read (a sweep then "
                            "solves them again); exit 0")
    out.add_argument("--error-estimate", dest="error_estimate", action="store_true",
                     help="store the error bar J_error = 3 |J*(richer) - J*|/J_e of each solved "
                          "point (one more solve at order p + 2, deeper tip grading)")
    return sw


def _sweep_points(args):
    """The problems of the grid the arguments describe; InputError on bad input."""
    options = {p.name: p.option for p in PARAMETERS}
    ranges = {p.name: getattr(args, f"sweep_{p.name}") for p in PARAMETERS
              if getattr(args, f"sweep_{p.name}", None) is not None}
    if args.zone is not None:
        ranges["zone"] = args.zone
    if gel_sweep(args):  # the law held fixed, --strain EPS as the stretch 1 + EPS
        ranges.update(gel_ranges(args, ranges))
    try:
        return grid(args.model, faces=args.faces, condition=args.condition, **ranges)
    except (ValueError, TypeError) as exc:
        message = " ".join(str(exc).split())
        message = re.sub(r"^(\w+)|(?<= and )(\w+)",
                         lambda m: options.get(m.group(0), m.group(0)), message)
        raise InputError(option_message(ValueError(message))) from None


def _sweep_row_text(row) -> str:
    state = "failed: " + str(row["error"]) if row["status"] == "failed" else \
        ("computed" if row["computed"] else "from the store")
    result = "" if row["J_over_Je"] is None else \
        f"J*/J_e = {row['J_over_Je']:.6f}  K_I/K_e = {row['KI_over_Ke']:.6f}  "
    lc = f" l_c/h = {row['lc']:g}" if row.get("lc") is not None else ""
    if row.get("law") == "gel":  # the finite-strain gel: its stretch and the linear strip's J*/J_e
        lc = f" lam = {row['stretch']:g}"
        if row["J_over_Je"] is not None:
            result = f"J*/J_e = {row['J_over_Je']:.6f}  linear {row['J_linear_over_Je']:.6f}  "
    if row.get("thickness") is not None:  # the 3D sheet
        lc = f" t/h = {row['thickness']:g}"
    return (f"{row['faces']:>12} {row['condition'] or '3d':>6} Pe = {row['Pe']:<10.4g} nu = {row['nu']:<7g} "
            f"eps = {row['strain']:<7g}{lc} p = {row['order']}  {result}{state}")


def _check(args) -> int:
    """``ngcrack sweep --check FILE [--drop]``: the points that cannot be read; the exit status."""
    from ..io.sweepstore import check_store

    try:
        found = check_store(args.check, drop=args.drop)
    except StoreLockedError as exc:
        raise InputError(str(exc)) from None
    except (ValueError, OSError) as exc:
        raise InputError(f"--check = {args.check!r}: {' '.join(str(exc).split())}") from None
    if args.json:
        print(json.dumps({"store": str(found.path), "points": found.points, "damaged": found.damaged,
                          "dropped": found.dropped}))
    else:
        for key, why in found.damaged.items():
            print(f"{key}  {why}")
    state = "dropped" if found.dropped else "cannot be read"
    logger(args)(f"{args.check}: {found.points} points, {len(found.damaged)} {state}"
                 + ("" if found.ok or args.drop else " (--drop deletes them)"))
    sys.stdout.flush()
    return 0 if found.ok else 1


def run(args) -> int:
    """``ngcrack sweep``: solve the grid into the store (``--check``: check a store); the exit
    status."""
    if args.check is not None:
        return _check(args)
    if args.drop:
        raise InputError("--drop goes with --check FILE")
    missing = [option for dest, option in REQUIRED_OPTIONS.items() if getattr(args, dest) is None]
    missing += ["--store"] if args.store is None else []
    if missing:
        raise InputError(f"the following arguments are required: {', '.join(missing)}")
    log = logger(args)
    t0 = time.perf_counter()
    with stdout_to_stderr():
        try:
            disc = _discretization(args)
            if disc.inverse != "auto":  # an unavailable pardiso is an input error, found before solving
                from ..fem.solver import choose_inverse

                choose_inverse(disc.inverse)
        except (ValueError, TypeError) as exc:
            raise InputError(option_message(exc)) from None
        points = _sweep_points(args)
        if args.model == "sheet":  # the discretisation run --model sheet chooses for --tol, point by point
            points, disc = sweep_choices(args, points, disc, discretisation_kwargs(args)), None
        elif get(args.model).tolerance_table and args.tol is not None and not gel_sweep(args):
            problems = points
            points, disc = _tolerance_points(problems, args), None  # InputError where tol is too tight
            unverified = unverified_tolerance(args, [tolerance_choice(p, args.tol).summary() for p in problems])
            if unverified:
                print(unverified, file=sys.stderr)
        if args.workers is not None and args.workers < 1:
            raise InputError(f"--workers = {args.workers} must be at least 1")
        if args.scheduler is not None:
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
            print(f"{PROG}: {'terminated' if TERMINATED else 'interrupted'}: {summary}; run the "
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
        rows = [{k: finite_or_none(v) for k, v in row.items()} for row in report.rows]
        print(json.dumps(rows, allow_nan=False))
    else:
        for row in report.rows:
            print(_sweep_row_text(row))
    sys.stdout.flush()
    if interrupted:
        return 143 if TERMINATED else 130  # SIGTERM stops like Ctrl-C
    return 0 if report.ok else 1
