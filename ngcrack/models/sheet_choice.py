"""The 3D sheet's discretisation for an accuracy asked for: the cheapest one verified to meet it
within the memory limit (``ngcrack run --model sheet``, as the strip's ``--tol``).

The table ``ngcrack/models/sheet_choice_table.csv`` (written by ``benchmarks/sheet_choice.py --table``)
holds, for bands of t/l_ss, the discretisations verified at both ends of the band against a
reference, with the larger |J*/J_e - reference| of the thickness mean plus the reference's own
in-plane error; a row holds for ``tol`` when :data:`SAFETY` times its error at the problem's Pe
(:func:`row_error`: the table's error, or the in-plane error of the row's plane at that Pe where it
is larger) is at most ``tol``.  The in-plane error grows with Pe whatever t/l_ss (the fields pass
from drained to undrained within r ~ l_ss of the front), so a row's error at its points' Pe is not
its error at another Pe: ``ngcrack/models/sheet_inplane_table.csv`` (written by
``benchmarks/sheet_inplane.py``) holds the in-plane error of each plane by Pe, from the sheet's 2D
proxies (the plane-stress and plane-strain strips on the sheet's in-plane mesh and orders, against
a converged reference).  Among the rows that hold for the
problem's t/l_ss and ``tol``, the choice is the one of fewest estimated dofs for this problem
(:func:`ngcrack.models.sheet.sheet_ndof`) whose memory estimate
(:func:`ngcrack.models.sheet.memory_estimate`) fits the limit (of equal dofs, the one of smaller
error); where no row holds, the default
``SheetDiscretization()``; a refusal (``MemoryError``, the estimates and what to change) only
where neither fits.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass, field
from functools import cache
from importlib import resources

__all__ = ["SHEET_TOLERANCE", "SAFETY", "SheetChoice", "sheet_choice", "table_rows", "CHOICE_KNOBS", "inplane_error",
           "inplane_peclets", "row_plane", "row_error"]

SHEET_TOLERANCE = 1e-3
"""The accuracy asked for on the thickness mean J*/J_e by default."""
SAFETY = 3.0
"""A row holds for ``tol`` when this times its error against the reference is at most ``tol``."""
CHOICE_KNOBS = ("order", "maxh", "tip_maxh", "tip_depth", "tip_patch", "surface_layer", "layer_ratio", "max_layers",
                "core_radius", "outer_order", "inner_radius", "inner_from", "inner_order", "supg_cap")
"""The SheetDiscretization fields a row of the table sets (empty: the default's)."""
_INTEGER_KNOBS = ("order", "max_layers", "outer_order", "inner_order")
_TEXT_KNOBS = ("supg_cap",)
TABLE = "sheet_choice_table.csv"
INPLANE_TABLE = "sheet_inplane_table.csv"


def table_rows() -> tuple[dict, ...]:
    """The table's rows: variant, t_over_lss_low, t_over_lss_high, error, ndof and
    memory_factor (the peak memory found over :func:`ngcrack.models.sheet.memory_estimate`; at
    the band's ends, the larger of each), t_over_h_low (the thinnest sheet checked at its ends, 0
    where not given: a row holds for t/h at least that, since elements of a given size are more
    thicknesses across in a thinner sheet) and the settings of :data:`CHOICE_KNOBS` (only those it
    sets)."""
    text = resources.files(__package__).joinpath(TABLE).read_text()
    rows = []
    for row in csv.DictReader(io.StringIO("".join(line for line in text.splitlines(True) if not line.startswith("#")))):
        settings = {}
        for knob in CHOICE_KNOBS:
            if row.get(knob, "") != "":
                if knob in _TEXT_KNOBS:
                    settings[knob] = row[knob]
                    continue
                value = float(row[knob])
                settings[knob] = int(value) if knob in _INTEGER_KNOBS else value
        rows.append({"variant": row["variant"], "t_over_lss_low": float(row["t_over_lss_low"]),
                     "t_over_lss_high": float(row["t_over_lss_high"]), "error": float(row["error"]),
                     "t_over_h_low": float(row.get("t_over_h_low") or 0.0),
                     "ndof": int(row["ndof"]), "memory_factor": float(row["memory_factor"]),
                     "settings": settings})
    return tuple(rows)


@cache
def _inplane_rows() -> tuple[dict, ...]:
    """The rows of ``sheet_inplane_table.csv``, read once."""
    text = resources.files(__package__).joinpath(INPLANE_TABLE).read_text()
    lines = "".join(line for line in text.splitlines(True) if not line.startswith("#"))
    return tuple({"plane": r["plane"], "Pe": float(r["Pe"]), "error": float(r["error"]), "worst": float(r["worst"])}
                 for r in csv.DictReader(io.StringIO(lines)))


def inplane_peclets() -> tuple[float, ...]:
    """The Pe at which ``sheet_inplane_table.csv`` holds the in-plane errors, ascending."""
    return tuple(sorted({r["Pe"] for r in _inplane_rows()}))


def row_plane(settings: dict) -> str:
    """The in-plane discretisation of a row's settings, as ``sheet_inplane_table.csv`` names it:
    ``inner lever`` (an inner tier from l_ss, maxh 1, tip_maxh 0.1), ``thick lever`` (the tier from
    0.1 l_ss), ``fine lever`` (the tier from 0.1 l_ss, maxh 0.5),
    ``sheet order 2`` (order 2/3 on the default's mesh), ``sheet coarse plane`` (maxh 1, tip_maxh
    0.1), ``sheet default`` (the default's in-plane mesh), or ``other`` (any other: the larger of the
    default's and the coarse plane's errors).  ``supg_cap`` is not a setting of the plane: on a 2D
    proxy both caps are the same."""
    if settings.get("inner_radius") is not None:
        levers = {(1.0, 0.1, 1.0): "inner lever", (1.0, 0.1, 0.1): "thick lever", (0.5, 0.1, 0.1): "fine lever"}
        key = (settings.get("maxh", 0.5), settings.get("tip_maxh", 0.05), settings.get("inner_from", 1.0))
        return levers.get(key, "other")
    if settings.get("order", 3) == 2:
        return "sheet order 2" if "maxh" not in settings and "tip_maxh" not in settings else "other"
    plane = (settings.get("maxh", 0.5), settings.get("tip_maxh", 0.05))
    return {(0.5, 0.05): "sheet default", (1.0, 0.1): "sheet coarse plane"}.get(plane, "other")


def inplane_error(plane: str, peclet: float, *, worst: bool = False) -> float:
    """The in-plane error of the sheet's ``plane`` (:func:`row_plane`) at ``peclet``: the larger of
    its values at the two tabulated Pe around it in ``sheet_inplane_table.csv`` (each the larger of
    the plane-stress and plane-strain proxies; on the plane's own mesh, or with ``worst`` over its
    neighbouring meshes too); beyond the tabulated Pe, the nearest.  For ``other``, the larger of
    ``sheet default`` and ``sheet coarse plane``."""
    if plane == "other":
        return max(inplane_error("sheet default", peclet, worst=worst),
                   inplane_error("sheet coarse plane", peclet, worst=worst))
    rows = [r for r in _inplane_rows() if r["plane"] == plane]
    if not rows:
        known = sorted({r["plane"] for r in _inplane_rows()})
        raise ValueError(f"plane = {plane!r}: not in {INPLANE_TABLE} ({known})")
    tabulated = sorted({r["Pe"] for r in rows})
    below = max([p for p in tabulated if p <= peclet * (1 + 1e-9)], default=tabulated[0])
    above = min([p for p in tabulated if p >= peclet * (1 - 1e-9)], default=tabulated[-1])
    return max(r["worst" if worst else "error"] for r in rows if r["Pe"] in (below, above))


def row_error(row: dict, peclet: float) -> float:
    """A row's error at a problem's Pe: its table error, or the in-plane error of its plane at that
    Pe (:func:`inplane_error`) where that is larger."""
    return max(abs(row["error"]), inplane_error(row_plane(row["settings"]), peclet))


def _in_band(row: dict, problem) -> bool:
    """Whether ``problem``'s t/l_ss lies within ``row``'s band."""
    return row["t_over_lss_low"] * (1 - 1e-9) <= problem.t_over_lss <= row["t_over_lss_high"] * (1 + 1e-9)


def _covers(row: dict, problem) -> bool:
    """Whether ``row`` covers ``problem``: its t/l_ss within the row's band, its t/h no less than the
    thinnest sheet the row was checked on."""
    return _in_band(row, problem) and problem.thickness >= row["t_over_h_low"] * (1 - 1e-9)


@dataclass(frozen=True)
class SheetChoice:
    """What :func:`sheet_choice` chose: ``source`` ``"table"`` (``variant``, ``settings``, the
    band, the error found) or ``"default"`` (no row holds: ``SheetDiscretization()``), the
    estimated ``ndof`` and ``memory_gib`` for the problem, and ``note``."""

    tol: float
    source: str
    settings: dict = field(default_factory=dict)
    variant: str = "default"
    band: tuple[float, float] | None = None
    measured_error: float | None = None
    inplane_error: float | None = None
    ndof: int | None = None
    memory_gib: float | None = None
    note: str = ""

    def summary(self) -> dict:
        """The JSON object ``tol_choice`` of ``ngcrack run --model sheet --json``."""
        out: dict = {"source": self.source, "variant": self.variant, **self.settings,
                     "ndof": self.ndof, "memory_estimate_gib": self.memory_gib}
        if self.source == "table":
            out.update({"t_over_lss_band": list(self.band or ()), "measured_error": self.measured_error,
                        "inplane_error": self.inplane_error})
        if self.note:
            out["note"] = self.note
        return out


def sheet_choice(problem, tol: float = SHEET_TOLERANCE, *, base=None, limit_gib: float | None = None,
                 refuse: bool = True) -> SheetChoice:
    """The cheapest verified discretisation of the sheet ``problem`` meeting ``tol`` on the
    thickness mean within the memory limit (``base``: the SheetDiscretization whose other fields
    are kept, default ``SheetDiscretization()``; ``limit_gib``: default the smaller of its
    ``memory_limit_gib`` and the machine's available memory).  ``MemoryError`` where no
    candidate fits, with the estimates and what to change; with ``refuse`` False the candidate of
    least memory instead (its solve then refuses itself: a sweep stores the point as failed)."""
    from dataclasses import replace

    from ..inputs.sheet import SheetDiscretization
    from .sheet import available_gib, memory_estimate, order_label, sheet_ndof

    base = base or SheetDiscretization()
    limit = min(base.memory_limit_gib, available_gib()) if limit_gib is None else limit_gib
    x = problem.t_over_lss
    holding = [r for r in table_rows()
               if _covers(r, problem) and SAFETY * row_error(r, problem.peclet) <= tol * (1 + 1e-9)]
    candidates: list[tuple[dict | None, SheetDiscretization]] = [(r, replace(base, **r["settings"])) for r in holding]
    candidates = candidates or [(None, base)]
    tried = []
    for row, disc in candidates:
        ndof = sheet_ndof(problem, disc)
        factor = 1.0 if row is None else max(1.0, row["memory_factor"])
        tried.append((row, disc, ndof, factor * memory_estimate(ndof)))
    fits = [t for t in tried if t[3] <= limit]
    if not fits and not refuse:
        fits = [min(tried, key=lambda t: t[3])]
    if not fits:
        row, disc, ndof, gib = min(tried, key=lambda t: t[3])
        others = "; ".join(f"{'default' if r is None else r['variant']}: {n} dofs, about {m:.1f} GiB"
                           for r, d, n, m in tried if r is not row)
        rows = table_rows()
        if row is None:
            what = (f"the default: the choice table has no row for tol = {tol:g} at t/l_ss = {x:g}, its rows cover "
                    f"t/l_ss in [{min(r['t_over_lss_low'] for r in rows):g}, "
                    f"{max(r['t_over_lss_high'] for r in rows):g}]")
            here = [r for r in rows if _covers(r, problem)]
            band = [r for r in rows if _in_band(r, problem)]
            if here:
                best = min(here, key=lambda r: row_error(r, problem.peclet))
                what += (f"; there the table's rows hold for --tol {SAFETY * row_error(best, problem.peclet):.2g} "
                         f"and looser ({best['variant']!r} at Pe = {problem.peclet:g})")
            elif band:
                what += (f"; there its rows were measured on sheets of t/h >= "
                         f"{min(r['t_over_h_low'] for r in band):g}, not on one as thin as t/h = "
                         f"{problem.thickness:g}")
        else:
            what = f"{row['variant']!r}: the cheapest discretisation verified for tol = {tol:g} at t/l_ss = {x:g}"
        raise MemoryError(
            f"the sheet solve would need about {gib:.1f} GiB ({ndof} dofs at order {order_label(disc)}, "
            f"{what}{'; ' + others if others else ''}) against the limit {limit:.3g} GiB "
            f"(memory_limit_gib = {base.memory_limit_gib:g}, available {available_gib():.1f} GiB): raise the "
            "limit (--memory-limit) on a machine that has the memory, loosen --tol, lower Pe, or give the "
            "discretisation yourself (--order, --maxh, --surface-layer, --layer-ratio)")
    row, disc, ndof, gib = min(fits, key=lambda t: (t[2], 0.0 if t[0] is None else row_error(t[0], problem.peclet)))
    if row is None:
        why = (f"t/l_ss = {x:g} is outside the bands the sheet choice table holds for tol = {tol:g}" if not holding
               else "")
        return SheetChoice(tol=tol, source="default", ndof=ndof, memory_gib=gib,
                           note=f"{why}: the default discretisation" if why else "the default discretisation")
    return SheetChoice(tol=tol, source="table", settings=dict(row["settings"]), variant=row["variant"],
                       band=(row["t_over_lss_low"], row["t_over_lss_high"]), measured_error=row["error"],
                       inplane_error=inplane_error(row_plane(row["settings"]), problem.peclet),
                       ndof=ndof, memory_gib=gib)


