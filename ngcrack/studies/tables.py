"""Making the shipped Lambda tables of :mod:`ngcrack.io.tables`: sweeps of the strip model.

:func:`generate` sweeps the strip without a cohesive zone over Pe x nu x both face cases
(Lambda(Pe, nu) = J*/J_e, Section 6.3, (6.6)); :func:`generate_zone` sweeps it with the
paper's cohesive zone of one face case over (Pe, l_c/h[, eps_inf]) (Lambda = J*_tip/J_e and
delta_f/(h eps_inf) = 2 g, (5.12), (6.7)).  Both are resumable (the sweep store keeps
finished points) and return the table, which ``ngcrack tables`` saves.
"""

from __future__ import annotations

import numpy as np

from ..inputs.discretization import Discretization
from ..inputs.strip import FACES
from ..io.provenance import provenance
from ..io.tables import NU_GRID, PE_GRID, ZONE_AXES, ZONE_GRIDS, ZONE_POISSON_RATIO, ZONE_STRAIN, LambdaTable, ZoneTable
from ..validation import check_choice
from ..version import __version__
from .grid import grid, parse_values
from .sweep import load_sweep, sweep

__all__ = ["generate", "generate_zone"]


def generate(*, condition: str, store, pe=PE_GRID, nu=NU_GRID, workers: int = 2,
             discretization=None, progress=None) -> LambdaTable:
    """Sweep the strip over ``pe`` x ``nu`` x both face cases into ``store`` and return the
    table (resumable: the store keeps finished points).  ``workers=None`` solves nothing and
    builds the table from the points the store holds (all of ``pe`` x ``nu`` must be there)."""
    disc = discretization or Discretization()
    pes = parse_values(pe, name="Pe") if isinstance(pe, str) else [float(v) for v in pe]
    nus = [float(v) for v in nu]
    rows = {}
    # the paper's nu first, then the ends of the range: an interrupted generation leaves the
    # most useful points in the store
    if workers is not None:  # workers=None: build from what the store holds, solve nothing
        for n in sorted(nus, key=lambda v: (v != 0.2414, -abs(v - 0.2414))):
            points = grid(faces="both", condition=condition, nu=[n], Pe=pes)
            sweep(points, store=store, discretization=disc, workers=workers, progress=progress)
    for r in load_sweep(store):
        if r["status"] == "ok" and r["condition"] == condition and r.get("lc") is None \
                and r["order"] == disc.order:
            rows[(r["faces"], r["nu"], r["Pe"])] = r
    values, spread = {}, {}
    for faces in FACES:
        v = np.full((len(nus), len(pes)), np.nan)
        s = np.full_like(v, np.nan)
        for i, n in enumerate(nus):
            for j, p in enumerate(pes):
                row = rows.get((faces, n, p))
                if row is not None:
                    v[i, j], s[i, j] = row["J_over_Je"], row["J_spread"]
        if np.isnan(v).any():
            raise RuntimeError(f"{int(np.isnan(v).sum())} points of the {faces} table failed or are "
                               f"missing; run again to retry them")
        values[faces], spread[faces] = v, s
    meta = {"discretization": disc.to_dict(), "pe_grid": pe if isinstance(pe, str) else pes,
            "ngcrack_version": __version__, "provenance": provenance(),
            "max_J_spread": float(max(np.nanmax(s) for s in spread.values()))}
    return LambdaTable(pes, nus, values, condition=condition, meta=meta, spread=spread)


def generate_zone(*, faces: str, condition: str = "stress", store, grid_spec: dict | None = None,
                  poisson_ratio: float = ZONE_POISSON_RATIO, workers: int | None = 2,
                  discretization=None, progress=None) -> ZoneTable:
    """Sweep the strip with the default cohesive zone of ``faces`` over ``grid_spec``
    (default :data:`ngcrack.io.tables.ZONE_GRIDS`) into ``store`` and return the zone table (resumable;
    ``workers=None`` solves nothing and builds the table from the store)."""
    check_choice("faces", faces, FACES)
    spec = dict(grid_spec or ZONE_GRIDS[faces])
    disc = discretization or Discretization()
    axes = {name: parse_values(spec[name], name=name) if isinstance(spec[name], str)
            else [float(v) for v in spec[name]] for name in ZONE_AXES if name in spec}
    strains = axes.get("strain", [ZONE_STRAIN])
    if workers is not None:
        points = grid(faces=faces, condition=condition, nu=[poisson_ratio], strain=strains,
                      Pe=axes["Pe"], lc=axes["lc"])
        sweep(points, store=store, discretization=disc, workers=workers, progress=progress)
    rows = {}
    for r in load_sweep(store):
        if (r["status"] == "ok" and r["condition"] == condition and r["faces"] == faces
                and r["nu"] == poisson_ratio and r.get("lc") is not None and r["order"] == disc.order):
            rows[(r["Pe"], r["lc"], r["strain"])] = r
    shape = tuple(len(a) for a in axes.values())
    values = {k: np.full(shape, np.nan) for k in ("J_over_Je", "delta_tip_norm", "J_spread")}
    for index in np.ndindex(*shape):
        at = {name: axes[name][i] for name, i in zip(axes, index)}
        row = rows.get((at["Pe"], at["lc"], at.get("strain", ZONE_STRAIN)))
        if row is not None:
            for k in values:
                values[k][index] = row[k]
    missing = int(np.isnan(values["J_over_Je"]).sum())
    if missing:
        raise RuntimeError(f"{missing} points of the {faces} zone table failed or are missing; "
                           "run again to retry them")
    meta = {"discretization": disc.to_dict(), "grid": spec, "ngcrack_version": __version__,
            "provenance": provenance(), "max_J_spread": float(np.nanmax(values["J_spread"]))}
    return ZoneTable(axes, values, faces=faces, condition=condition, poisson_ratio=poisson_ratio,
                     meta=meta)

