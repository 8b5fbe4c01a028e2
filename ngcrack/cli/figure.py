"""``ngcrack figure``: draw the paper's figures (Figs. 3-17) from a sweep store, solving the
points it lacks (:mod:`ngcrack.plotting.figures`, their points :mod:`ngcrack.studies.figures`).
"""

from __future__ import annotations

import argparse
import os
import time

from ..io.sweepstore import StoreLockedError, read_records
from ..plotting.figures import DESCRIPTIONS, EXTRA_FIGURES, FIGURES, make_all
from .common import SUBCOMMAND_HELP, InputError, logger, number, stdout_to_stderr

__all__ = ["add_parser", "run"]


def _figure_name(text: str):
    """A figure number (an integer) or the name of a figure beyond the paper."""
    return text if text in EXTRA_FIGURES else number(int)(text)


def add_parser(sub) -> argparse.ArgumentParser:
    """Register ``ngcrack figure`` on the sub-parsers ``sub``."""
    fg = sub.add_parser(
        "figure", help=SUBCOMMAND_HELP["figure"],
        description="Draw Fig. N of Yu, Landis & Huang (2020) as PNG and PDF, with its points as "
                    "figNN.json, solving the points the sweep store lacks (ngcrack.plotting.figures).  A "
                    "progress bar on stderr follows each figure's solves in a terminal; otherwise "
                    "one line per figure.",
        # one indent for every line (the numbers padded on the right), so that the list is also
        # a valid reStructuredText block for the generated CLI reference
        epilog="figures:\n\n" + "\n".join(f"  {str(n) + ':':<4}{text}" for n, text in DESCRIPTIONS.items()),
        formatter_class=argparse.RawDescriptionHelpFormatter)
    fg.add_argument("number", nargs="?", type=_figure_name, default=None, metavar="N",
                    help="figure number, 3..17, or a figure beyond the paper: "
                         f"{', '.join(EXTRA_FIGURES)} (listed below)")
    fg.add_argument("--all", action="store_true", help="every figure, 3..17")
    fg.add_argument("--store", metavar="FILE.sqlite", default=None,
                    help="the sweep store, a SQLite file (default: OUTDIR/figures.sqlite, or "
                         "figures-quick.sqlite with --quick; for the figure gel, the store benchmarks/gel_map.py "
                         "makes, gel_validity.sqlite in the results folder of the benchmarks of the source tree)")
    fg.add_argument("--outdir", metavar="DIR", default="figures",
                    help="where figNN.png and figNN.pdf go (default: %(default)s)")
    fg.add_argument("--workers", type=number(int), default=None, metavar="N",
                    help="solve missing points in N local processes")
    fg.add_argument("--quick", action="store_true",
                    help="coarse grids at order 2: a few points per curve (tests, previews)")
    fg.add_argument("--quiet", "-q", action="store_true", help="no progress messages on stderr")
    return fg


def _gel_store(given: str | None) -> str:
    """The source of the figure gel: ``--store`` (a sweep store, or a map table ``.csv``), else the
    benchmark's store where the source tree has one, else the map table shipped with ngcrack (the
    figure solves nothing: a map is a benchmark's hour)."""
    from ..studies.gel_map import default_store, map_rows, shipped_map

    if given is None:
        store = str(default_store()) if default_store().is_file() else str(shipped_map())
        option = "the default store"
    else:
        store, option = given, "--store"
    if not os.path.isfile(store):
        raise InputError(f"{option} = {store!r} is not a file: give the sweep store of benchmarks/gel_map.py "
                         "(python benchmarks/gel_map.py sweep makes it) or its table (gel_validity.csv)")
    try:
        rows = map_rows(store)
    except ValueError as exc:
        raise InputError(f"{option} = {store!r}: {' '.join(str(exc).split())}") from None
    if not any(row["status"] == "ok" for row in rows):
        raise InputError(f"{option} = {store!r} holds no solved gel point of the validity map "
                         "(python benchmarks/gel_map.py sweep)")
    return store


def run(args) -> int:
    """``ngcrack figure``: draw the figures asked for; the exit status."""
    if args.all == (args.number is not None):
        raise InputError("give a figure number N or --all (not both)")
    if args.number is not None and args.number not in FIGURES and args.number not in EXTRA_FIGURES:
        raise InputError(f"figure {args.number} is not one of {min(FIGURES)}..{max(FIGURES)} or "
                         f"{', '.join(EXTRA_FIGURES)}")
    if args.workers is not None and args.workers < 1:
        raise InputError(f"--workers = {args.workers} must be at least 1")
    if args.number == "gel":
        store = _gel_store(args.store)
    else:
        store = args.store or os.path.join(args.outdir, "figures-quick.sqlite" if args.quick else "figures.sqlite")

    log = logger(args)
    if args.number != "gel" and (os.path.exists(store) or os.path.exists(store + ".journal")):
        try:  # a store that is not one (truncated, foreign, newer) is bad input, before any solve (gel: _gel_store)
            read_records(store)
        except ValueError as exc:
            raise InputError(f"--store = {store!r}: {' '.join(str(exc).split())}") from None
    t0 = time.perf_counter()
    with stdout_to_stderr():
        numbers = list(FIGURES) if args.all else [args.number]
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
