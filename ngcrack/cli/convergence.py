"""``ngcrack convergence``: J*/J_e against the element order, the tip refinement or the domain
size (:func:`ngcrack.studies.convergence.convergence`), as a table, CSV, HDF5 or a plot.
"""

from __future__ import annotations

import argparse
import json
import sys

from ..models.registry import get
from ..studies.convergence import convergence, parse_int_range, study_discretizations
from ..studies.grid import parse_values
from .common import (
    PROG,
    SUBCOMMAND_HELP,
    InputError,
    check_writable_option,
    logger,
    option_message,
    stdout_to_stderr,
)
from .run import add_run_options, build_problem

__all__ = ["add_parser", "run"]


def add_parser(sub) -> argparse.ArgumentParser:
    """Register ``ngcrack convergence``: the options of ``run`` (:func:`add_run_options`, so the
    two stay alike; not its ``--plot``) and those of the study."""
    conv = sub.add_parser(
        "convergence", help=SUBCOMMAND_HELP["convergence"],
        description="Solve one problem (the options of run) for each element order (--study "
                    "order), tip refinement depth (tip) or strip length / disc radius (length) "
                    "and report ndof, wall time, J*/J_e, the successive differences and the "
                    "error against the finest entry.")
    add_run_options(conv, None)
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
    return conv


def _convergence_values(args, problem):
    varied = {"order": ("--order", args.order), "tip": ("--tip-levels", args.tip_levels),
              "length": ("--radius", args.radius) if get(args.model).study_length == "radius"
              else ("--length", args.length)}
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
    return parse_values(args.values, name="--values")


def run(args) -> int:
    """``ngcrack convergence``: run the study and print its table; the exit status."""
    log = logger(args)
    with stdout_to_stderr():
        if getattr(args, "error_estimate", False):
            raise InputError("--error-estimate applies to run and sweep (a study has its own errors)")
        if getattr(args, "vtk", None) is not None:
            raise InputError("--vtk applies to run (one solution), not to a study")
        problem, disc = build_problem(args)
        try:
            values = _convergence_values(args, problem)
        except ValueError as exc:
            raise InputError(" ".join(str(exc).split())) from None
        try:  # check every value before the first solve
            study_discretizations(problem, disc, args.study, values or ())
        except (ValueError, TypeError) as exc:
            raise InputError(option_message(exc)) from None
        for option, path in (("--csv", args.csv), ("--plot", args.plot)):
            if path is not None:
                check_writable_option(option, path)
        import ngsolve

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
            raise InputError(option_message(exc)) from None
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
              f"{'difference':>10} {'vs finest':>9} {'K_I/K_e':>10}" +
              (f" {'delta_f':>10}" if any(r["delta_tip_norm"] is not None for r in rows) else ""))
        for r in rows:
            diff = "" if r["difference"] is None else f"{r['difference']:.1e}"
            first = "" if name == "order" else f"{r['value']:>10g} "
            line = (f"{'':2}{first}{r['order']:>5d} {r['ndof']:>7d} {r['wall_s']:>7.2f} "
                    f"{r['J_over_Je']:>14.10f} {diff:>10} {r['error']:>9.1e} "
                    + ("         -" if r["KI_over_Ke"] is None else f"{r['KI_over_Ke']:>10.7f}"))  # the gel: no K_I
            if r["delta_tip_norm"] is not None:
                line += f" {r['delta_tip_norm']:>10.7f}"
            print(line)
        print(f"  (difference: from the previous entry; vs finest: |J* - J*(finest)|/J_e, the CSV's error "
              f"column, from the last entry, {name} = {rows[-1]['value']:g}: not an error estimate)")
    sys.stdout.flush()
    return 0
