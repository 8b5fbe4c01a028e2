"""The tolerance table: the cheapest discretisation verified to meet an accuracy on J*/J_e.

``benchmarks/tolerance_table.py`` measures, for each case of the strip (condition, faces, zone,
l_c/h) and band of Pe, the error of J*/J_e (3.6), or J*_tip (5.8) with a zone, of a ladder of
discretisations against a converged reference, and writes the table
``ngcrack/inputs/tolerance_table.csv``; :func:`tolerance_choice` reads it and picks, for one
problem and accuracy, the cheapest row whose tabulated error times 3 is within the accuracy
(:meth:`ngcrack.inputs.discretization.Discretization.for_tolerance` builds the discretisation).
"""

from __future__ import annotations

import csv
import functools
import math
from dataclasses import dataclass, field
from importlib import resources

from ..models.registry import model_of
from ..validation import check_range

__all__ = ["DEFAULT_TOLERANCE", "TABLE_KNOBS", "TOLERANCE_RANGE", "TOLERANCE_TABLE", "ToleranceChoice",
           "ZONE_LC_DECADES",
           "check_tolerance", "tolerance_choice", "tolerance_table", "tolerance_table_header"]

TOLERANCE_RANGE = (1e-6, 1e-2)
"""The accuracies on J*/J_e that ``benchmarks/tolerance_table.py`` measures (1e-2 ... 1e-6)."""

DEFAULT_TOLERANCE = 1e-4
"""``ngcrack run --tol``'s default: the accuracy the defaults are verified for."""

TOLERANCE_TABLE = "tolerance_table.csv"
"""The table's file in the package, written by ``benchmarks/tolerance_table.py``."""

ZONE_LC_DECADES = 1.0
"""A zone row tabulated at l_c/h = l applies to cohesive lengths within this many decades of l
(the table measures l = 1e-2 and the paper's 1e-5: l_c/h in [1e-3, 1e-1] and [1e-6, 1e-4]);
elsewhere a zone problem keeps ``Discretization()``."""

TABLE_NU = 0.2414
"""The Poisson ratio of a row of a table without the column nu."""

_FLOATS = ("Pe_low", "Pe_high", "tol", "tip_depth", "error", "maxh", "wake_depth")
TABLE_KNOBS = ("wake", "tip_depth", "maxh", "wake_depth")
"""The Discretization fields a row of the table sets besides the order."""


@functools.lru_cache(maxsize=1)
def _table_text() -> str:
    return resources.files(__package__).joinpath(TOLERANCE_TABLE).read_text()


def tolerance_table() -> list[dict]:
    """The rows of the tolerance table: model, condition, faces, zone ("none"), lc, the Pe
    band [Pe_low, Pe_high], tol, the chosen order and :data:`TABLE_KNOBS` (wake, tip_depth,
    maxh, wake_depth), the error found (the larger at the band's two ends), ndof and the
    Poisson ratio nu it was found at."""
    return [dict(row) for row in _table_rows()]


def _table_rows() -> tuple[dict, ...]:
    """Every row of the table, parsed (:func:`_case_rows` of all its cases, in the table's order)."""
    return tuple(row for case in _table_lines()[1] for row in _case_rows(*case))


@functools.lru_cache(maxsize=1)
def _table_lines() -> tuple[list[str], dict[tuple[str, ...], list[str]]]:
    """The table's column names, and its data lines, unparsed, by case (model, condition, faces,
    zone)."""
    lines = [line for line in _table_text().splitlines() if line and not line.startswith("#")]
    by_case: dict[tuple[str, ...], list[str]] = {}
    for line in lines[1:]:
        by_case.setdefault(tuple(line.split(",", 4)[:4]), []).append(line)
    return lines[0].split(","), by_case


@functools.cache
def _case_rows(model: str, condition: str, faces: str, zone: str) -> tuple[dict, ...]:
    """The rows of one case, parsed once a process (a sweep asks at every point; parsing the
    whole table would cost 2 ms of a 0.45 s ``ngcrack run``)."""
    header, by_case = _table_lines()
    rows = []
    for values in csv.reader(by_case.get((model, condition, faces, zone), [])):
        row: dict = dict(zip(header, values, strict=True))
        for key in _FLOATS:
            row[key] = float(row[key])
        row["order"], row["ndof"] = int(row["order"]), int(row["ndof"])
        row["lc"] = float(row["lc"]) if row["lc"] else None
        row["nu"] = float(row["nu"]) if row.get("nu") else TABLE_NU
        rows.append(row)
    return tuple(rows)


def tolerance_table_header() -> list[str]:
    """The table's comment lines: how it was made, the machine and the date."""
    return [line[1:].strip() for line in _table_text().splitlines() if line.startswith("#")]


@dataclass(frozen=True, kw_only=True)
class ToleranceChoice:
    """What the tolerance table chose for one problem.

    Parameters
    ----------
    tol
        The accuracy asked for on J*/J_e.
    source
        ``"table"``, or ``"default"`` where the case is not in the table (then ``settings`` is
        empty: ``Discretization()``; ``note`` says why).
    settings
        The Discretization fields the table sets (order and :data:`TABLE_KNOBS`).
    table_tol
        The tabulated tolerance used: the loosest one at most ``tol``.
    peclet_band
        The tabulated Pe band [Pe_low, Pe_high] holding the problem's Pe.
    measured_error
        The larger |J*/J_e - reference| of the choice at the band's two ends; the table requires
        3 times it to be at most ``table_tol``.
    ndof
        The larger of its dofs at the band's two ends.
    table_nu
        The tabulated Poisson ratios whose rows made the choice: the problem's, the two around it
        (the costlier row of the two), or the nearest one outside the tabulated range.
    verified
        False where the problem's nu lies outside the range tabulated for its case (``note`` says
        so): the nearest tabulated nu's choice, not verified at this nu.
    """

    tol: float
    source: str
    settings: dict = field(default_factory=dict)
    table_tol: float | None = None
    peclet_band: tuple[float, float] | None = None
    measured_error: float | None = None
    ndof: int | None = None
    table_nu: tuple[float, ...] = ()
    verified: bool = True
    note: str = ""

    def summary(self) -> dict:
        """The JSON object ``tol_choice`` of ``ngcrack run --json``."""
        out: dict = {"source": self.source, **self.settings}
        if self.source == "table":
            out.update({"table_tol": self.table_tol, "Pe_band": list(self.peclet_band or ()),
                        "measured_error": self.measured_error, "ndof": self.ndof, "table_nu": list(self.table_nu)})
            if not self.verified:
                out["verified"] = False
        if self.note:
            out["note"] = self.note
        return out


def check_tolerance(tol) -> float:
    """``tol`` as a float, or ``ValueError`` naming :data:`TOLERANCE_RANGE` (the accuracies the
    table measures)."""
    low, high = TOLERANCE_RANGE
    check_range("tol", tol, low=low, high=high,
                why="the accuracies on J*/J_e that benchmarks/tolerance_table.py measures")
    return float(tol)


def _rows_at_nu(rows: list[dict], nu: float, case: str) -> tuple[list[dict], tuple[float, ...], str]:
    """The rows of one case for the Poisson ratio ``nu``, the tabulated nu they come from, and a
    note where they are not verified there.  At a tabulated nu its rows; between two tabulated nu,
    for each Pe band and tolerance both hold, the costlier (more dofs, then higher order) of the
    two rows; outside the tabulated range the nearest nu's rows, with the note."""
    tabulated = sorted({r["nu"] for r in rows})
    at = {m: [r for r in rows if r["nu"] == m] for m in tabulated}
    exact = [m for m in tabulated if math.isclose(m, nu, rel_tol=0.0, abs_tol=1e-9)]
    if exact:
        return at[exact[0]], (exact[0],), ""
    if tabulated[0] < nu < tabulated[-1]:
        low = max(m for m in tabulated if m < nu)
        high = min(m for m in tabulated if m > nu)
        by_key = [{(r["Pe_low"], r["Pe_high"], r["tol"]): r for r in at[m]} for m in (low, high)]
        both = [key for key in by_key[0] if key in by_key[1]]
        return ([max(by_key[0][k], by_key[1][k], key=lambda r: (r["ndof"], r["order"])) for k in both],
                (low, high), "")
    nearest = min(tabulated, key=lambda m: abs(m - nu))
    where = f"nu = {tabulated[0]:g}" if len(tabulated) == 1 else f"nu in [{tabulated[0]:g}, {tabulated[-1]:g}]"
    return at[nearest], (nearest,), (f"{case}: the table is measured at {where}; nu = {nu:g} takes the "
                                     f"choice measured at nu = {nearest:g}")


def tolerance_choice(problem, tol: float = DEFAULT_TOLERANCE) -> ToleranceChoice:
    """The cheapest discretisation verified (``benchmarks/tolerance_table.py``) to meet ``tol``
    on J*/J_e (3.6), or J*_tip (5.8) with a zone, for ``problem``, with a safety factor 3 at the
    two tabulated Pe decades around its Pe.

    ``ValueError`` for ``tol`` outside :data:`TOLERANCE_RANGE`, or tighter than what the table
    holds for the problem's case (the message gives the allowed range).  Cases the table does not
    hold (the crack-tip model, Pe outside the tabulated decades, a zone in plane strain or with
    l_c/h farther than :data:`ZONE_LC_DECADES` from a tabulated one) get ``source = "default"``:
    ``Discretization()``.  The Poisson ratio: :func:`_rows_at_nu` (between two tabulated nu the
    costlier of their choices; outside the tabulated range the nearest one's, ``verified`` false)."""
    tol = check_tolerance(tol)

    def default(why: str) -> ToleranceChoice:
        return ToleranceChoice(tol=tol, source="default", note=f"{why}: the default discretisation")

    model = model_of(problem)
    if not model.tolerance_table:
        return default(f"the {model.name} model is not in the tolerance table")
    zone = problem.zone or "none"
    rows = list(_case_rows("strip", problem.condition, problem.faces, zone))
    if zone != "none" and rows:
        lengths = sorted({r["lc"] for r in rows})
        distance = {lc: abs(math.log10(problem.cohesive_length / lc)) for lc in lengths}
        nearest = min(lengths, key=distance.__getitem__)
        if distance[nearest] > ZONE_LC_DECADES * (1 + 1e-9):
            return default(f"the {zone} zone rows are measured at l_c/h = "
                           f"{', '.join(f'{lc:g}' for lc in lengths)} and applied within "
                           f"{ZONE_LC_DECADES:g} decade of each; l_c/h = {problem.cohesive_length:g}")
        rows = [r for r in rows if r["lc"] == nearest]
    case = f"plane {problem.condition}, {problem.faces} faces, zone {zone}"
    if not rows:
        return default(f"{case} is not in the tolerance table")
    rows, table_nu, unverified = _rows_at_nu(rows, problem.poisson_ratio, case)
    pe = problem.peclet
    band = [r for r in rows if r["Pe_low"] <= pe <= r["Pe_high"]]
    if not band:
        bands = sorted({(r["Pe_low"], r["Pe_high"]) for r in rows})
        return default(f"{case}: Pe = {pe:g} is outside the Pe bands the table holds "
                       f"({', '.join(f'[{a:g}, {b:g}]' for a, b in bands)})")
    fits = [r for r in band if r["tol"] <= tol * (1 + 1e-9)]
    if not fits:
        tightest = min(r["tol"] for r in band)
        raise ValueError(f"tol = {tol!r} is tighter than the tolerance table holds for {case}, "
                         f"Pe = {pe:g}: allowed range [{tightest:g}, {TOLERANCE_RANGE[1]:g}]")
    loosest = max(r["tol"] for r in fits)
    r = min((r for r in fits if r["tol"] == loosest), key=lambda r: (r["ndof"], r["order"]))
    settings = {"order": r["order"], **{knob: r[knob] for knob in TABLE_KNOBS}}
    return ToleranceChoice(tol=tol, source="table", settings=settings, table_tol=loosest,
                           peclet_band=(r["Pe_low"], r["Pe_high"]), measured_error=r["error"],
                           ndof=r["ndof"], table_nu=table_nu, verified=not unverified, note=unverified)
