"""Command line interface: ``ngcrack run ...``, ``ngcrack sweep ...``, ``ngcrack
convergence ...`` and ``ngcrack figure ...`` (also ``python -m ngcrack.cli ...``): the top
parser and the dispatch; each subcommand is a module of this package (``run``, ``sweep``,
``convergence``, ``figure``, ``tables``, ``toughness``), their shared parts :mod:`.common`.

Exit status: 0 success, 1 the solve failed (:class:`ngcrack.errors.SolveError`) or the
result file could not be written (``sweep``: a point failed), 2 bad input (one line on
stderr naming the option), 130 interrupted (Ctrl-C), 143 terminated (SIGTERM, which stops
like Ctrl-C: a sweep saves its finished points first).
"""

import argparse
import sys

from ..version import __version__
from . import convergence, figure, run, sweep, tables, toughness
from .common import PROG, TERMINATED, InputError, Parser, on_sigterm
from .run import TIP_KEYS  # the JSON keys of the crack-tip fits, as before the split

__all__ = ["main", "build_parser", "InputError", "TIP_KEYS"]

COMMANDS = {"run": run.run, "sweep": sweep.run, "convergence": convergence.run, "figure": figure.run,
            "tables": tables.run, "toughness": toughness.run, "predict": toughness.run}
"""Subcommand -> the function of its module that runs it (returns the exit status)."""


def build_parser() -> argparse.ArgumentParser:
    """The parser of the ``ngcrack`` command line, one sub-parser per subcommand, each
    registered by its module (also read by sphinx-argparse for the CLI reference)."""
    parser = Parser(prog=PROG, description="Steady-state crack growth in poroelastic gels "
                    "(Yu, Landis & Huang, Mech. Mater. 143, 2020) on NGSolve.")
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=Parser)
    run.add_parser(sub)
    sweep.add_parser(sub)
    convergence.add_parser(sub)
    figure.add_parser(sub)
    tables.add_parser(sub)
    toughness.add_parsers(sub)  # toughness, predict (Section 6.3, physical units)
    return parser


def main(argv=None) -> int:
    """Entry point of the ``ngcrack`` console script; returns the exit status."""
    import signal
    import threading

    TERMINATED.clear()
    own = threading.current_thread() is threading.main_thread() and \
        signal.getsignal(signal.SIGTERM) is signal.SIG_DFL
    if own:
        signal.signal(signal.SIGTERM, on_sigterm)
    try:
        return _main(argv)
    finally:
        if own:
            signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _main(argv) -> int:
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        if args.command not in COMMANDS:
            raise InputError(f"unknown command {args.command!r}")
        return COMMANDS[args.command](args)
    except InputError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{PROG}: {'terminated' if TERMINATED else 'interrupted'}", file=sys.stderr)
        return 143 if TERMINATED else 130
    except SystemExit as exc:  # --help, --version
        return exc.code if isinstance(exc.code, int) else 0


if __name__ == "__main__":
    sys.exit(main())
