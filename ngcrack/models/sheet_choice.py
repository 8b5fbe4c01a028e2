"""The 3D sheet's discretisation for an accuracy asked for: the cheapest one verified to meet it
within the memory limit (``ngcrack run --model sheet``, as the strip's ``--tol``).

The table ``ngcrack/models/sheet_choice_table.csv`` (written by ``benchmarks/sheet_choice.py --table``)
holds, for bands of t/l_ss, the discretisations verified at both ends of the band against a
reference, with the larger |J*/J_e - reference| of the thickness mean; a row holds for ``tol``
when :data:`SAFETY` times that error is at most ``tol``.  Among the rows that hold for the
problem's t/l_ss and ``tol``, the choice is the one of fewest estimated dofs for this problem
(:func:`ngcrack.models.sheet.sheet_ndof`) whose memory estimate
(:func:`ngcrack.models.sheet.memory_estimate`) fits the limit; where no row holds, the default
``SheetDiscretization()``; a refusal (``MemoryError``, the estimates and what to change) only
where neither fits.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass, field
from importlib import resources

__all__ = ["SHEET_TOLERANCE", "SAFETY", "SheetChoice", "sheet_choice", "table_rows", "CHOICE_KNOBS"]

SHEET_TOLERANCE = 1e-3
"""The accuracy asked for on the thickness mean J*/J_e by default."""
SAFETY = 3.0
"""A row holds for ``tol`` when this times its error against the reference is at most ``tol``."""
CHOICE_KNOBS = ("order", "maxh", "tip_maxh", "surface_layer", "layer_ratio", "max_layers", "core_radius",
                "outer_order")
"""The SheetDiscretization fields a row of the table sets (empty: the default's)."""
TABLE = "sheet_choice_table.csv"


def table_rows() -> tuple[dict, ...]:
    """The table's rows: variant, t_over_lss_low, t_over_lss_high, error, ndof and
    memory_factor (the peak memory found over :func:`ngcrack.models.sheet.memory_estimate`; at
    the band's ends, the larger of each) and the settings of :data:`CHOICE_KNOBS` (only those it
    sets)."""
    text = resources.files(__package__).joinpath(TABLE).read_text()
    rows = []
    for row in csv.DictReader(io.StringIO("".join(line for line in text.splitlines(True) if not line.startswith("#")))):
        settings = {}
        for knob in CHOICE_KNOBS:
            if row.get(knob, "") != "":
                value = float(row[knob])
                settings[knob] = int(value) if knob in ("order", "max_layers", "outer_order") else value
        rows.append({"variant": row["variant"], "t_over_lss_low": float(row["t_over_lss_low"]),
                     "t_over_lss_high": float(row["t_over_lss_high"]), "error": float(row["error"]),
                     "ndof": int(row["ndof"]), "memory_factor": float(row["memory_factor"]),
                     "settings": settings})
    return tuple(rows)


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
    ndof: int | None = None
    memory_gib: float | None = None
    note: str = ""

    def summary(self) -> dict:
        """The JSON object ``tol_choice`` of ``ngcrack run --model sheet --json``."""
        out: dict = {"source": self.source, "variant": self.variant, **self.settings,
                     "ndof": self.ndof, "memory_estimate_gib": self.memory_gib}
        if self.source == "table":
            out.update({"t_over_lss_band": list(self.band or ()), "measured_error": self.measured_error})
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
    holding = [r for r in table_rows() if r["t_over_lss_low"] * (1 - 1e-9) <= x <= r["t_over_lss_high"] * (1 + 1e-9)
               and SAFETY * abs(r["error"]) <= tol * (1 + 1e-9)]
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
            here = [r for r in rows if r["t_over_lss_low"] * (1 - 1e-9) <= x <= r["t_over_lss_high"] * (1 + 1e-9)]
            if here:
                best = min(here, key=lambda r: abs(r["error"]))
                what += (f"; there the table's rows hold for --tol {SAFETY * abs(best['error']):.2g} and looser "
                         f"({best['variant']!r})")
        else:
            what = f"{row['variant']!r}: the cheapest discretisation verified for tol = {tol:g} at t/l_ss = {x:g}"
        raise MemoryError(
            f"the sheet solve would need about {gib:.1f} GiB ({ndof} dofs at order {order_label(disc)}, "
            f"{what}{'; ' + others if others else ''}) against the limit {limit:.3g} GiB "
            f"(memory_limit_gib = {base.memory_limit_gib:g}, available {available_gib():.1f} GiB): raise the "
            "limit (--memory-limit) on a machine that has the memory, loosen --tol, lower Pe, or give the "
            "discretisation yourself (--order, --maxh, --surface-layer, --layer-ratio)")
    row, disc, ndof, gib = min(fits, key=lambda t: t[2])
    if row is None:
        why = (f"t/l_ss = {x:g} is outside the bands the sheet choice table holds for tol = {tol:g}" if not holding
               else "")
        return SheetChoice(tol=tol, source="default", ndof=ndof, memory_gib=gib,
                           note=f"{why}: the default discretisation" if why else "the default discretisation")
    return SheetChoice(tol=tol, source="table", settings=dict(row["settings"]), variant=row["variant"],
                       band=(row["t_over_lss_low"], row["t_over_lss_high"]), measured_error=row["error"],
                       ndof=ndof, memory_gib=gib)


