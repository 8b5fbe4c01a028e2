"""Command line interface: ``ngcrack run ...``, ``ngcrack sweep ...``, ``ngcrack
convergence ...`` and ``ngcrack figure ...`` (also ``python -m ngcrack.cli ...``): the top
parser and the dispatch; each subcommand is a module of this package (``run``, ``sweep``,
``convergence``, ``figure``, ``tables``, ``toughness``), their shared parts :mod:`.common`.

Exit status: 0 success, 1 the solve failed (:class:`ngcrack.errors.SolveError`) or the
result file could not be written (``sweep``: a point failed), 2 bad input (one line on
stderr naming the option), 130 interrupted (Ctrl-C), 141 stdout closed before the output was
written (``ngcrack sweep ... | head``: quietly, as a program that SIGPIPE ends; a sweep's
store is complete by then), 143 terminated (SIGTERM, which stops like Ctrl-C: a sweep saves its
finished points first).
"""

import argparse
import contextlib
import os
import sys
import threading
from importlib import import_module
from types import ModuleType
from typing import NoReturn

from ..version import __version__
from .common import PROG, TERMINATED, InputError, Parser, on_sigterm
from .run import TIP_KEYS  # the JSON keys of the crack-tip fits, importable from here too

__all__ = ["main", "console", "build_parser", "command_module", "InputError", "TIP_KEYS"]

COMMANDS = {"run": "run", "sweep": "sweep", "convergence": "convergence", "figure": "figure",
            "tables": "tables", "toughness": "toughness", "predict": "toughness"}
"""Subcommand -> the module of this package that registers its parser (``add_parser``;
``toughness.add_parsers`` registers toughness and predict, Section 6.3 in physical units) and
runs it (``run``, returning the exit status), in the order of ``ngcrack --help``.  A module is
imported when its command is given: ``ngcrack run`` loads no sweep store, process pool, figure
or table code."""


def command_module(command: str) -> ModuleType:
    """The module of ``ngcrack command`` (:data:`COMMANDS`)."""
    return import_module(f".{COMMANDS[command]}", __package__)


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The parser of the ``ngcrack`` command line, one sub-parser per subcommand, each
    registered by its module (also read by sphinx-argparse for the CLI reference).

    ``command``: only that subcommand's parser (``toughness`` and ``predict`` come together):
    all that ``ngcrack command ...`` parses, and what its ``--help`` and its errors print;
    ``None``: every parser, as ``ngcrack --help`` lists them."""
    parser = Parser(prog=PROG, description="Steady-state crack growth in poroelastic gels "
                    "(Yu, Landis & Huang, Mech. Mater. 143, 2020) on NGSolve.")
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=Parser)
    for name, module in COMMANDS.items():
        if name in sub.choices or (command is not None and module != COMMANDS[command]):
            continue  # predict: registered with toughness
        home = command_module(name)
        home.add_parsers(sub) if hasattr(home, "add_parsers") else home.add_parser(sub)
    return parser


def given_command(argv: list[str]) -> str | None:
    """The subcommand named in ``argv`` (its first word that is not an option: the top parser's
    options, --help and --version, take no value), ``None`` if that is not a subcommand."""
    word = next((a for a in argv if not a.startswith("-")), None)
    return word if word in COMMANDS else None


def main(argv=None) -> int:
    """Run the ``ngcrack`` command line ``argv`` (default: ``sys.argv[1:]``); returns the exit
    status.  The console script is :func:`console`."""
    import signal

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
        argv = sys.argv[1:] if argv is None else list(argv)
        parser = build_parser(given_command(argv))
        args = parser.parse_args(argv)
        if args.command not in COMMANDS:
            raise InputError(f"unknown command {args.command!r}")
        module = command_module(args.command)
        return module.run(args)
    except InputError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{PROG}: {'terminated' if TERMINATED else 'interrupted'}", file=sys.stderr)
        return 143 if TERMINATED else 130
    except SystemExit as exc:  # --help, --version
        return exc.code if isinstance(exc.code, int) else 0
    except BrokenPipeError:  # the reader of stdout has gone (a pipe into head)
        return BROKEN_PIPE


BROKEN_PIPE = 141
"""The exit status when stdout closed before the output was written: 128 + SIGPIPE, what a shell
reports for a program that the signal ends."""


def console() -> NoReturn:
    """The ``ngcrack`` console script and ``python -m ngcrack.cli``: :func:`main`, then the
    process ends with its status.  A reader of stdout that went away after :func:`main` returned
    (``ngcrack sweep ... | head``) ends it with 141 (128 + SIGPIPE) and no traceback.  After a
    sweep interrupted on a process pool whose manager thread is left waiting on a killed worker's
    result (:func:`ngcrack.studies.executors.pool_left_stuck`: the store is closed by then), the
    process ends at once, without the interpreter's exit, which would join that thread for ever."""
    status = main()
    try:
        sys.stdout.flush()
    except BrokenPipeError:  # the reader went after main returned
        status = BROKEN_PIPE
    if status == BROKEN_PIPE:  # what is left in stdout's buffer goes nowhere, without a second error
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    executors = sys.modules.get("ngcrack.studies.executors")  # loaded if a sweep ran
    if executors is not None and executors.pool_left_stuck():
        with contextlib.suppress(Exception):
            sys.stderr.flush()
        os._exit(status)
    sys.exit(status)


if __name__ == "__main__":
    console()
