"""``ngcrack toughness`` and ``ngcrack predict``: Section 6.3 in physical units.

Kept apart from :mod:`ngcrack.cli`, which only registers the two sub-commands
(:func:`add_parsers`) and dispatches to :func:`run`.  Bad input (files, columns, units,
ranges) is one line ``ngcrack: error: ...`` on stderr naming the row and the column, exit
status 2.
"""

from __future__ import annotations

import csv
import json
import math
import sys
import warnings
from pathlib import Path
from typing import Any

from .common import PROG, SUBCOMMAND_HELP, InputError, stdout_to_stderr

GEL_ORDER = 3
"""The finite-strain strip's order without ``--order`` (:data:`ngcrack.studies.gel_theory.DEFAULT_ORDER`,
not imported here: the parser is built without the numerical packages)."""

__all__ = ["add_parsers", "run", "read_measurements", "read_toughness", "parse_speeds"]

MEASUREMENT_COLUMNS = {"crack_speed": "speed", "applied_strain": "dimensionless",
                       "tip_opening": "length", "speed_error": "speed", "strain_error": "dimensionless",
                       "tip_opening_error": "length"}
"""Columns of a measurements file and the unit kind of each (a bare number is SI); all but
``crack_speed`` and ``applied_strain`` are optional (the ``*_error`` columns: standard
uncertainties, one standard deviation)."""

REQUIRED_COLUMNS = ("crack_speed", "applied_strain")

TOUGHNESS_COLUMNS = ("crack_speed", "toughness")

CSV_COLUMNS = ("crack_speed", "applied_strain", "tip_opening", "peclet", "diffusion_length",
               "Lambda", "Lambda_no_zone", "J_e", "toughness", "lc_over_h", "cohesive_length",
               "source", "g", "toughness_error", "toughness_error_table", "toughness_error_measurement",
               "speed_error", "strain_error", "tip_opening_error")
"""Columns of ``toughness --output``; ``g`` = delta_f/(2 h eps_inf), the paper's (6.7) (empty
without a cohesive zone); the error bars of Gamma_ss (J/m^2, :data:`ngcrack.studies.toughness.ERROR_KEYS`):
the total, Lambda's accuracy, the measurement's (empty without error columns); and the experiment's
errors as read (SI, empty where not given)."""
PREDICT_COLUMNS = ("crack_speed", "peclet", "toughness", "Lambda", "applied_strain", "J_e",
                   "dlnJ_dlnv", "dlnGamma_dlnv", "stability", "source", "g")
"""Columns of ``predict --output`` (``g``: the tip opening of the steady state, with a zone)."""


class _Bad(Exception):
    """Bad input: one line per problem, exit status 2 (turned into the CLI's InputError)."""

    def __init__(self, *problems):
        self.problems = [" ".join(str(p).split()) for p in problems]
        super().__init__("\n".join(self.problems))


H_HELP = "h = half_width: HALF the height between the clamps (the strip is 2h high; J_e = 4 G eps^2 h)"
D_HELP = ("D: diffusivity_3d = the measured 3D (cooperative) D* of a swelling or relaxation test, "
          "converted to D*_s = D*/(2(1-nu)) in plane stress; or diffusivity = the D of --condition "
          "itself (D*_s in plane stress, D* in plane strain)")


GEL_HELP = ("A material file with law = \"gel\" names the finite-strain gel: each row is then solved with the "
            "gel strip (J_e = G h (lam^2 + lam^-2 - 2), lam = 1 + strain; Pe in the gel's linearised D of the "
            "condition), the linear theory's answer beside it with the ratio of the two.")


def add_parsers(sub) -> None:
    """Register ``toughness`` and ``predict`` on the CLI's sub-parsers."""
    for name, desc in (
            ("toughness",
             "Per measured steady state (crack speed, applied strain, optional crack-tip opening) "
             "the Peclet number, Lambda = J*/J_e, J_e = 4 G eps^2 h and the intrinsic toughness "
             "Gamma_ss = J_e Lambda (Section 6.3), in SI units, with its error bar (Lambda's "
             "accuracy and, from optional error columns, the measurement's). " + H_HELP + ". "
             + D_HELP + ". " + GEL_HELP),
            ("predict",
             "For an intrinsic toughness Gamma_ss (a constant or a table against crack speed), the "
             "applied strain and J_e for steady growth at each speed, and whether it is stable "
             "(d J*/d ln v at fixed strain below d Gamma_ss/d ln v). " + H_HELP + ". " + GEL_HELP)):
        p = sub.add_parser(name, help=SUBCOMMAND_HELP[name], description=desc)
        if name == "toughness":
            p.add_argument("--data", required=True, metavar="FILE.csv",
                           help="measurements: columns crack_speed (m/s), applied_strain, optional "
                                "tip_opening (m) and standard uncertainties speed_error, strain_error, "
                                "tip_opening_error; a cell may carry a unit, e.g. '0.1 mm/s', '6 mm/min', "
                                "'50 um/s', '3 um'")
        else:
            p.add_argument("--toughness", required=True, metavar="VALUE|FILE.csv",
                           help="Gamma_ss: a value ('5 J/m^2'; a number is J/m^2) or a CSV with "
                                "columns crack_speed, toughness")
            p.add_argument("--speeds", required=True, metavar="SPEEDS",
                           help="crack speeds: a list '1e-6,1e-5' or '0.01 mm/s,1 mm/s' (a number "
                                "is m/s) or a log range START:STOP:N in m/s")
        p.add_argument("--material", required=True, metavar="GEL.toml",
                       help="material and specimen: keys shear_modulus, poisson_ratio, diffusivity_3d "
                            "(or diffusivity), half_width (h, HALF the height between the clamps), "
                            "optional cohesive_length, thickness; law = \"gel\" with N_Omega and chi (or "
                            "shear_modulus, poisson_ratio and molecular_volume) names the finite-strain gel, "
                            "each row then solved with its strip beside the linear theory; see "
                            "ngcrack.studies.units")
        p.add_argument("--order", type=int, default=None, metavar="K",
                       help="law = \"gel\" only: the finite-strain strip's order of mu, >= 2 (its error "
                            f"bar from order K - 1; default {GEL_ORDER})")
        p.add_argument("--faces", choices=["immersed", "not-immersed"], default="immersed",
                       help="crack faces at mu = 0 or impermeable (default: %(default)s)")
        p.add_argument("--condition", choices=["stress", "strain"], default="stress",
                       help="plane stress (thin sheets, the paper's case) or plane strain; the "
                            "diffusivity is that of this condition (default: %(default)s)")
        p.add_argument("--no-table", action="store_true",
                       help="with a cohesive zone: solve every row with the strip model instead of "
                            "reading the shipped zone tables (minutes instead of seconds; the "
                            "tables' stated accuracy is ngcrack.io.tables.ZONE_ACCURACY)")
        p.add_argument("--output", "-o", metavar="OUT.csv", default=None, help="write a CSV table")
        p.add_argument("--plot", metavar="OUT.png", default=None,
                       help="plot Gamma_ss and J_e against the crack speed")
        p.add_argument("--json", action="store_true",
                       help="print one JSON list (one object per row) on stdout and nothing else")


def _cell(value: str, kind: str, where: str) -> float:
    from ..studies.units import parse_quantity

    try:
        return parse_quantity(_number_or_text(value), kind, name=where)
    except (ValueError, TypeError) as exc:
        raise _Bad(str(exc)) from None


def _number_or_text(text: str):
    try:
        return float(text)
    except ValueError:
        return text


def _read_csv(path, required, optional=()):
    path = Path(path)
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            rows = [r for r in csv.reader(fh) if any(c.strip() for c in r)]
    except (OSError, UnicodeDecodeError) as exc:
        raise _Bad(f"{path}: cannot be read: {exc}") from None
    if not rows:
        raise _Bad(f"{path}: empty file (need a header with columns {', '.join(required)})")
    header = [c.strip() for c in rows[0]]
    missing = [c for c in required if c not in header]
    if missing:
        raise _Bad(f"{path}: missing column {missing[0]!r} (header: {', '.join(header)}; need "
                   f"{', '.join(required)}{', optional ' + ', '.join(optional) if optional else ''})")
    unknown = [c for c in header if c and c not in required and c not in optional]
    if unknown and optional:
        warnings.warn(f"{path}: column {', '.join(map(repr, unknown))} ignored (known: "
                      f"{', '.join((*required, *optional))})", _unit_warning(), stacklevel=3)
    if len(rows) < 2:
        raise _Bad(f"{path}: no data rows")
    out, bad = [], []
    for n, r in enumerate(rows[1:], start=1):
        if len(r) > len(header):
            bad.append(f"{path} row {n} (line {n + 1}): {len(r)} cells, the header has {len(header)}")
            continue
        out.append((n, {k: (r[i].strip() if i < len(r) else "") for i, k in enumerate(header)}))
    if bad and not optional:
        raise _Bad(*bad)
    return path, out, bad


def _row(path, n) -> str:
    return f"{path} row {n} (line {n + 1})"


def read_measurements(path, *, theory=None):
    """``(path, [(row number, Measurement)])`` from a measurements CSV.  ``_Bad`` lists every bad
    row and column at once: cells that do not parse and values out of range (and, with
    ``theory``, beyond its strain range).  A bare number implausible for a gel
    (:func:`ngcrack.studies.units.plausibility`) gives one warning per column."""
    from ..studies.toughness import Measurement, check_measurement
    from ..studies.units import plausibility

    path, rows, bad = _read_csv(path, REQUIRED_COLUMNS, tuple(c for c in MEASUREMENT_COLUMNS
                                                            if c not in REQUIRED_COLUMNS))
    out = []
    implausible: dict[str, list[tuple[int, str]]] = {}
    for n, r in rows:
        values: dict[str, Any] = {}  # the fields of a Measurement: floats, the optional ones may be None
        problems = []
        for column, kind in MEASUREMENT_COLUMNS.items():
            text = r.get(column, "")
            where = f"{_row(path, n)}, column {column}"
            if text == "":
                if column in REQUIRED_COLUMNS:
                    problems.append(f"{where}: empty")
                values[column] = None
                continue
            try:
                values[column] = _cell(text, kind, where)
            except _Bad as exc:
                problems.extend(exc.problems)
                continue
            if column in ("crack_speed", "tip_opening") and isinstance(_number_or_text(text), float):
                plausible = "small_length" if column == "tip_opening" else kind
                warning = plausibility(values[column], plausible, name=column, raw=float(text))
                if warning is not None:
                    implausible.setdefault(column, []).append((n, warning))
        if not problems:
            m = Measurement(**values)
            problems = check_measurement(m, _row(path, n), theory)
            if not problems:
                out.append((n, m))
        bad.extend(problems)
    for hits in implausible.values():
        n, text = hits[0]
        more = f" (and {len(hits) - 1} more rows)" if len(hits) > 1 else ""
        warnings.warn(f"{_row(path, n)}{more}: {text}", _unit_warning(), stacklevel=2)
    if bad:
        raise _Bad(*bad)
    return path, out


def _unit_warning():
    from ..studies.units import UnitWarning

    return UnitWarning


def read_toughness(text: str):
    """A :class:`ngcrack.studies.toughness.ToughnessTable` from a value or a CSV path."""
    from ..studies.toughness import ToughnessTable
    from ..studies.units import parse_quantity

    try:
        value = parse_quantity(_number_or_text(text), "energy_per_area", name="--toughness")
    except ValueError as exc:
        if not Path(text).is_file():
            raise _Bad(f"{exc}; nor is it a file") from None
        value = None
    if value is not None:
        try:
            return ToughnessTable(constant=value)
        except ValueError as exc:
            raise _Bad(f"--toughness: {exc}") from None
    path, rows, _ = _read_csv(text, TOUGHNESS_COLUMNS)
    speeds, values, bad = [], [], []
    for n, r in rows:
        where = f"{path} row {n} (line {n + 1}), column "
        try:
            s = _cell(r["crack_speed"], "speed", where + "crack_speed")
            if not (math.isfinite(s) and s > 0):
                raise _Bad(f"{where}crack_speed: {s!r} must be a finite speed > 0 (m/s)")
        except _Bad as exc:
            bad.extend(exc.problems)
        try:
            g = _cell(r["toughness"], "energy_per_area", where + "toughness")
            if not (math.isfinite(g) and g > 0):
                raise _Bad(f"{where}toughness: {g!r} must be > 0 (J/m^2)")
        except _Bad as exc:
            bad.extend(exc.problems)
        if bad:
            continue
        speeds.append(s)
        values.append(g)
    if bad:
        raise _Bad(*bad)
    return ToughnessTable(speeds, values)


def parse_speeds(text: str) -> list[float]:
    """``--speeds``: a log range START:STOP:N (m/s) or a comma list of speeds with units."""
    from ..studies.grid import parse_values

    if ":" in text:
        try:
            return parse_values(text, name="--speeds")
        except ValueError as exc:
            raise _Bad(str(exc)) from None
    speeds = [_cell(part.strip(), "speed", f"--speeds item {i}")
              for i, part in enumerate(text.split(","), start=1)]
    for i, s in enumerate(speeds, start=1):
        if not (math.isfinite(s) and s > 0):
            raise _Bad(f"--speeds item {i}: {s!r} must be a finite speed > 0 (m/s)")
    return speeds


def _experiment(args):
    from ..studies.units import Experiment, load_material

    try:
        material, specimen = load_material(args.material)
    except OSError as exc:
        raise _Bad(f"--material = {args.material!r} cannot be read: {exc.strerror or exc}") from None
    except ValueError as exc:
        raise _Bad(str(exc)) from None
    return Experiment(material, specimen, args.condition)


def _check_output(args):
    for option, value in (("--output", args.output), ("--plot", args.plot)):
        if value is not None and not Path(value).resolve().parent.is_dir():
            raise _Bad(f"{option} = {value!r}: the directory does not exist")


def _write_csv(path, rows, columns):
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(columns)
        for r in rows:
            w.writerow(["" if r.get(c) is None else (f"{r[c]:.8g}" if isinstance(r[c], float) else r[c])
                        for c in columns])


def _plot_toughness(path, rows, experiment, faces, *, predict=False, speed_unit="mm/s"):
    from ..plotting.style import DPI
    from ..plotting.toughness import plot_toughness

    plot_toughness(rows, experiment, faces=faces, predict=predict, speed_unit=speed_unit).savefig(path, dpi=DPI)


def _speed_unit(cells) -> str:
    """The unit the speeds were written in, when all of them name the same one (mm/s otherwise)."""
    from ..studies.units import UNITS

    units = {c.split()[-1].replace("\u03bc", "\u00b5") for c in cells if isinstance(_number_or_text(c), str)
             and c.split()}
    if len(units) == 1 and all(isinstance(_number_or_text(c), str) for c in cells):
        (unit,) = units
        if unit in UNITS["speed"]:
            return unit
    return "mm/s"


def _clean(row):
    return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in row.items()}


def run(args) -> int:
    """Run ``toughness`` or ``predict``; raises ``InputError`` (exit 2) on bad input, one line
    per bad row and column; a value implausible for a gel is a warning on stderr."""
    from ..studies.units import UnitWarning

    try:
        with stdout_to_stderr(), warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", UnitWarning)
            try:
                rows, experiment, theory = _compute(args)
            finally:
                for w in caught:
                    if issubclass(w.category, UnitWarning):
                        print(f"{PROG}: warning: {w.message}", file=sys.stderr)
                    else:
                        warnings.showwarning(w.message, w.category, w.filename, w.lineno)
    except _Bad as exc:
        # InputError prints the first line after "ngcrack: error: "; every further bad row gets its own
        raise InputError(f"\n{PROG}: error: ".join(exc.problems)) from None
    except RuntimeError as exc:  # ngcrack.errors.SolveError: a strip solve of the gel failed
        from ..errors import SolveError

        if not isinstance(exc, SolveError):
            raise
        print(f"{PROG}: error: solve failed: {' '.join(str(exc).split())}", file=sys.stderr)
        return 1
    if args.json:
        print(json.dumps([_clean(r) for r in rows], allow_nan=False))
    else:
        print(_text(args, rows, experiment) if theory is None else _gel_text(args, rows, experiment, theory))
    sys.stdout.flush()
    return 0


def _compute(args):
    from ..studies.toughness import intrinsic_toughness, predict

    experiment = _experiment(args)
    _check_output(args)
    if experiment.material.law is not None:
        return _compute_gel(args, experiment)
    if args.order is not None:
        raise _Bad(f"--order {args.order}: the order of the finite-strain gel strip, for a material file with "
                   "law = \"gel\" (the linear theory reads its tables)")
    columns: tuple[str, ...]
    if args.command == "toughness":
        from ..studies.theory import LinearTheory

        theory = LinearTheory(poisson_ratio=experiment.material.poisson_ratio, faces=args.faces,
                              condition=experiment.condition, use_table=not args.no_table)
        path, data = read_measurements(args.data, theory=theory)
        try:
            rows = intrinsic_toughness(experiment, [m for _, m in data], faces=args.faces,
                                       rows=[_row(path, n) for n, _ in data], theory=theory)
        except ValueError as exc:
            raise _Bad(*str(exc).split("\n")) from None
        columns = CSV_COLUMNS
        if experiment.specimen.thickness is not None:  # the 3D sheet's toughness beside it
            from ..studies.toughness import SHEET_KEYS

            columns = CSV_COLUMNS + SHEET_KEYS
    else:
        table = read_toughness(args.toughness)
        speeds = parse_speeds(args.speeds)
        try:
            rows = predict(experiment, table, speeds, faces=args.faces, use_table=not args.no_table)
        except ValueError as exc:
            raise _Bad(str(exc)) from None
        columns = PREDICT_COLUMNS
        for r in rows:
            if "warning" in r:
                print(f"ngcrack: warning: {r['crack_speed']:g} m/s: {r['warning']}", file=sys.stderr)
    _outputs(args, rows, columns, experiment)
    return rows, experiment, None


def _compute_gel(args, experiment):
    """``_compute`` for a material file that names the finite-strain gel: :class:`GelTheory` rows
    with the linear theory's beside them."""
    from ..studies.gel_theory import LINEAR_KEYS, PREDICT_LINEAR_KEYS, GelTheory, gel_predict, gel_toughness

    order = GEL_ORDER if args.order is None else args.order
    try:
        theory = GelTheory(experiment.material.law, faces=args.faces, condition=experiment.condition, order=order)
    except ValueError as exc:
        raise _Bad(f"--order {order}: {exc}") from None
    if args.command == "toughness":
        path, data = read_measurements(args.data)  # the theory's ranges are checked with the Pe of every row
        try:
            rows = gel_toughness(experiment, [m for _, m in data], theory, rows=[_row(path, n) for n, _ in data],
                                 use_table=not args.no_table)
        except ValueError as exc:
            raise _Bad(*str(exc).split("\n")) from None
        columns: tuple[str, ...] = CSV_COLUMNS + LINEAR_KEYS
    else:
        table = read_toughness(args.toughness)
        speeds = parse_speeds(args.speeds)
        try:
            rows = gel_predict(experiment, table, speeds, theory, use_table=not args.no_table)
        except ValueError as exc:
            raise _Bad(str(exc)) from None
        columns = PREDICT_COLUMNS + PREDICT_LINEAR_KEYS
    _outputs(args, rows, columns, experiment)
    return rows, experiment, theory


def _outputs(args, rows, columns, experiment) -> None:
    if args.output:
        _write_csv(args.output, rows, columns)
    if args.plot:
        if args.command == "toughness":
            cells = [r.get("crack_speed", "") for _, r in _read_csv(args.data, REQUIRED_COLUMNS)[1]]
        else:
            cells = [] if ":" in args.speeds else [c.strip() for c in args.speeds.split(",")]
        _plot_toughness(args.plot, rows, experiment, args.faces, predict=args.command == "predict",
                        speed_unit=_speed_unit(cells))


def _text(args, rows, experiment) -> str:
    m = experiment.material
    head = (f"ngcrack {args.command}: {args.faces} faces, plane {experiment.condition}, "
            f"G = {m.shear_modulus:g} Pa, nu = {m.poisson_ratio:g}, D = {experiment.D:g} m^2/s, "
            f"h = {experiment.h:g} m")
    lines = [head]
    if args.command == "toughness":
        lines.append(f"  {'speed m/s':>11} {'strain':>9} {'Pe':>10} {'Lambda':>8} {'J_e J/m^2':>11} "
                     f"{'Gamma_ss J/m^2':>14} {'+-':>8} {'l_c/h':>9}  source")
        for r in rows:
            lc = "" if r["lc_over_h"] is None else f"{r['lc_over_h']:.3g}"
            lines.append(f"  {r['crack_speed']:11.4g} {r['applied_strain']:9.4g} {r['peclet']:10.4g} "
                         f"{r['Lambda']:8.5f} {r['J_e']:11.5g} {r['toughness']:14.5g} "
                         f"{r['toughness_error']:8.2g} {lc:>9}  {r['source']}")
        with_errors = any(r["toughness_error_measurement"] is not None for r in rows)
        lines.append("  +-: Lambda's accuracy" + (
            " and the measurement's errors, in quadrature (toughness_error_table, toughness_error_measurement "
            "in --json)" if with_errors else " (add columns speed_error, strain_error for the measurement's)"))
        if experiment.specimen.thickness is not None:
            lines.append(f"  the 3D sheet, t = {experiment.specimen.thickness:g} m (plane stress holds while "
                         "t/l_ss is small; Gamma_3D from the measured sheet map):")
            lines.append(f"  {'speed m/s':>11} {'t/l_ss':>10} {'f':>7} {'Lambda_3D':>9} {'Gamma_3D J/m^2':>14} "
                         f"{'+-':>9}  {'Gamma_3D/Gamma':>8}  source")
            for r in rows:
                if r["toughness_sheet"] is None:
                    lines.append(f"  {r['crack_speed']:11.4g} {r['t_over_lss']:10.4g}  {r['sheet_source']}")
                    continue
                lines.append(f"  {r['crack_speed']:11.4g} {r['t_over_lss']:10.4g} {r['sheet_fraction']:7.3f} "
                             f"{r['Lambda_sheet']:9.5f} {r['toughness_sheet']:14.5g} "
                             f"{r['toughness_sheet_error']:9.2g}  {r['toughness_sheet'] / r['toughness']:8.4f}  "
                             f"{r['sheet_source']}")
    else:
        lines.append(f"  {'speed m/s':>11} {'Pe':>10} {'Gamma J/m^2':>11} {'Lambda':>8} {'strain':>9} "
                     f"{'J_e J/m^2':>11} {'dlnJ/dlnv':>10}  stability")
        for r in rows:
            lines.append(f"  {r['crack_speed']:11.4g} {r['peclet']:10.4g} {r['toughness']:11.5g} "
                         f"{r['Lambda']:8.5f} {r['applied_strain']:9.4g} {r['J_e']:11.5g} "
                         f"{r['dlnJ_dlnv']:10.2e}  {r['stability']}")
    for option in ("output", "plot"):
        if getattr(args, option):
            lines.append(f"  written  : {getattr(args, option)}")
    return "\n".join(lines)


def _gel_text(args, rows, experiment, theory) -> str:
    """The text of ``toughness``/``predict`` with the finite-strain gel: both theories per row."""
    from ..studies.theory import MAX_STRAIN as LINEAR_MAX_STRAIN

    m = experiment.material
    lines = [f"ngcrack {args.command}: {args.faces} faces, plane {experiment.condition}, G = {m.shear_modulus:g} Pa, "
             f"nu = {m.poisson_ratio:.5f}, D = {experiment.D:g} m^2/s, h = {experiment.h:g} m",
             f"  {theory.describe()}"]
    if args.command == "toughness":
        lines.append(f"  {'speed m/s':>11} {'strain':>7} {'Pe':>9} {'Lambda':>8} {'J_e J/m^2':>10} "
                     f"{'Gamma_ss J/m^2':>14} {'+-':>8} {'linear':>10} {'+-':>8} {'gel/linear':>10} {'+-':>7}")
        for r in rows:
            head = (f"  {r['crack_speed']:11.4g} {r['applied_strain']:7.4g} {r['peclet']:9.4g} {r['Lambda']:8.5f} "
                    f"{r['J_e']:10.5g} {r['toughness']:14.5g} {r['toughness_error']:8.2g}")
            if r["toughness_linear"] is None:
                lines.append(f"{head}  linear {r['linear_source']}")
            else:
                lines.append(f"{head} {r['toughness_linear']:10.5g} {r['toughness_linear_error']:8.2g} "
                             f"{r['toughness_ratio']:10.5f} {r['toughness_ratio_error']:7.1g}")
        with_errors = any(r["toughness_error_measurement"] is not None for r in rows)
        lines.append("  +-: Lambda's accuracy (the gel: order K against K - 1; the linear theory: its table's)"
                     + (" and the measurement's errors, in quadrature" if with_errors else ""))
        lines.append("  linear: Gamma_ss of the linear poroelastic theory at the gel's nu, J_e = 4 G eps^2 h")
    else:
        lines.append(f"  {'speed m/s':>11} {'Pe':>9} {'Gamma J/m^2':>11} {'Lambda':>8} {'strain':>9} {'+-':>8} "
                     f"{'J_e J/m^2':>10} {'linear':>9} {'gel/linear':>10} {'dlnJ/dlnv':>10}  stability")
        for r in rows:
            linear = (f"{'beyond':>9} {'the linear':>10}" if r["applied_strain_linear"] is None else
                      f"{r['applied_strain_linear']:9.4g} {r['strain_ratio']:10.5f}")
            lines.append(f"  {r['crack_speed']:11.4g} {r['peclet']:9.4g} {r['toughness']:11.5g} {r['Lambda']:8.5f} "
                         f"{r['applied_strain']:9.5g} {r['applied_strain_error']:8.2g} {r['J_e']:10.5g} "
                         f"{linear} {r['dlnJ_dlnv']:10.2e}  {r['stability']}")
        lines.append("  strain +-: Lambda's accuracy (order K against K - 1); linear: the linear theory's strain "
                     f"(beyond: above its {LINEAR_MAX_STRAIN:g}; linear_source in --json)")
    lines.append(f"  {theory.solves} solves of the gel strip, {theory.cpu_s:.1f} s CPU")
    for option in ("output", "plot"):
        if getattr(args, option):
            lines.append(f"  written  : {getattr(args, option)}")
    return "\n".join(lines)
