"""``ngcrack tables``: regenerate the shipped Lambda tables (:mod:`ngcrack.io.tables`) by
sweeping the strip (:mod:`ngcrack.studies.tables`), resumably, into a sweep store.

Without ``--zone``: Lambda(Pe, nu) = J*/J_e (6.6) of both face cases; with ``--zone FACES``
the cohesive zone's Lambda and tip opening over (Pe, l_c/h[, eps_inf]) (5.12).
"""

from __future__ import annotations

import argparse
import sys

from ..inputs.discretization import Discretization
from ..inputs.strip import CONDITIONS, FACES
from ..io.tables import (
    NU_GRID,
    PE_GRID,
    ZONE_GRIDS,
    ZONE_POISSON_RATIO,
    LambdaTable,
    ZoneTable,
    source_data_dir,
    zone_table_name,
)
from ..studies.tables import generate, generate_zone
from .common import SUBCOMMAND_HELP

__all__ = ["DESCRIPTION", "add_parser", "run"]

DESCRIPTION = ("Generate the shipped Lambda tables: Lambda(Pe, nu) without a zone, or with --zone FACES "
               "the cohesive zone's Lambda and tip opening over (Pe, l_c/h[, eps_inf]).")


def add_parser(sub) -> argparse.ArgumentParser:
    """Register ``ngcrack tables`` on the sub-parsers ``sub``."""
    parser = sub.add_parser("tables", help=SUBCOMMAND_HELP["tables"],
                            description=DESCRIPTION)
    parser.add_argument("--condition", choices=CONDITIONS, default="stress")
    parser.add_argument("--zone", choices=FACES, default=None,
                        help="the zone table of these faces (immersed: permeable zone over Pe, l_c/h, "
                             "eps_inf; not-immersed: impermeable zone over Pe, l_c/h)")
    parser.add_argument("--store", required=True, help="sweep store (resumable)")
    parser.add_argument("--Pe", default=None, help=f"Pe values (default {PE_GRID}; with --zone "
                                                    "that of ZONE_GRIDS)")
    parser.add_argument("--nu", default=None,
                        help="Poisson ratios (default " + ",".join(f"{v:g}" for v in NU_GRID)
                             + f"; with --zone one value, default {ZONE_POISSON_RATIO:g})")
    parser.add_argument("--lc", default=None, help="with --zone: l_c/h values")
    parser.add_argument("--strain", default=None, help="with --zone immersed: eps_inf values")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--order", type=int, default=None,
                        help="element order of the solves (default: that of Discretization())")
    parser.add_argument("--from-store", action="store_true",
                        help="solve nothing: build the table from the points the store holds")
    parser.add_argument("--output", default=None,
                        help="table file (default: the shipped file in ngcrack/io/data/ of the source)")
    parser.set_defaults(tables_parser=parser)  # its error() and prog for run
    return parser


def run(args) -> int:
    """Generate the table ``args`` ask for; the parser's ``error`` (exit 2) on bad options."""
    parser = args.tables_parser
    workers = None if args.from_store else args.workers
    data = source_data_dir()
    try:
        table, out = _generate_from_args(parser, args, workers, data)
    except RuntimeError as exc:
        print(f"{parser.prog}: error: {exc}", file=sys.stderr)
        return 1
    print(f"wrote {table.save(out)} (max J* spread {table.meta['max_J_spread']:.1e})", file=sys.stderr)
    return 0


def _generate_from_args(parser, args, workers, data):
    disc = Discretization() if args.order is None else Discretization(order=args.order)
    table: LambdaTable | ZoneTable
    if args.zone is None:
        if args.lc is not None or args.strain is not None:
            parser.error("--lc and --strain need --zone")
        table = generate(condition=args.condition, store=args.store, pe=args.Pe or PE_GRID,
                         nu=[float(v) for v in (args.nu or ",".join(map(str, NU_GRID))).split(",")],
                         workers=workers, discretization=disc)
        out = args.output or data / f"lambda_{args.condition}.npz"
    else:
        spec = dict(ZONE_GRIDS[args.zone])
        for name, value in (("Pe", args.Pe), ("lc", args.lc), ("strain", args.strain)):
            if value is not None:
                if name == "strain" and args.zone == "not-immersed":
                    parser.error("--strain: the not-immersed (impermeable) zone is linear, its table "
                                 "has no strain axis")
                spec[name] = value
        nu = float(args.nu) if args.nu is not None else ZONE_POISSON_RATIO
        table = generate_zone(faces=args.zone, condition=args.condition, store=args.store,
                              grid_spec=spec, poisson_ratio=nu, workers=workers, discretization=disc)
        out = args.output or data / zone_table_name(args.zone, args.condition)
    return table, out
