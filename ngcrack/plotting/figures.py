"""The figures of Yu, Landis & Huang (2020), Figs. 3-17, drawn from one sweep store.

::

    from ngcrack.plotting import figures
    figures.make_figure(6, store="figures/figures.sqlite", outdir="figures", workers=2)
    figures.make_all(store="figures/figures.sqlite", outdir="figures", workers=2)

or ``ngcrack figure 6`` / ``ngcrack figure --all`` on the command line.

Every ``figure_N(ctx)`` returns a matplotlib ``Figure`` (its own, on an Agg canvas: no global
backend is switched).  What a figure computes -- its problems, grids and rows from the sweep
store -- is :mod:`ngcrack.studies.figures`; the figures are drawn by :mod:`ngcrack.plotting.figures_strip`
(Figs. 3-11), :mod:`ngcrack.plotting.figures_scans` (Figs. 12-17 and the sheet) and
:mod:`ngcrack.plotting.figures_gel` (the finite-strain gel's validity map), with the shared
drawing of :mod:`ngcrack.plotting.drawing`; this module holds the table of figures and writes them.

The computed points of a figure are data: every computed series is drawn through
:func:`ngcrack.plotting.drawing.draw`, which records it as a :class:`Series` (``ctx.series``), and
:func:`make_figure` writes them with the figure as ``figNN.json`` (keys ``figure``,
``title``, ``solved``, ``failed``, ``legend_overlaps``, ``series``: ``panel``, ``label``,
``x``, ``y``, ``yerr``, ``flagged``; NaN as ``null``).  Drawn so that what is not a
resolved value never looks like one:

- a point whose result carries plausibility flags (``flags``) is drawn hollow, with a
  legend entry "flagged", and is left out of its line;
- an error bar is drawn where the row has one (``J_error`` for J*/J_e; for the crack-tip
  parameters of Fig. 3 ``KI_norm_error``, ``T_norm_error``, ``kappa_error``,
  ``mu_tip_norm_error``); a crack-tip parameter that is unresolved
  (:func:`ngcrack.studies.figures.tip_point`) is left out;
- profiles along x2 = 0 stop at the innermost tip element
  (:func:`ngcrack.studies.figures.innermost_element`), inside which the mesh does not
  resolve the singular fields;
- no legend covers data: :func:`ngcrack.plotting.legends.place_legends` tries the places
  inside each panel and puts the legend outside when none is free
  (:func:`ngcrack.plotting.legends.legend_overlaps` checks it).

``progress`` shows a tqdm bar on stderr over each figure's solves (``None``: when stderr is
a terminal).
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict
from pathlib import Path

import numpy as np

from ..studies.figures import FigureContext, innermost_element
from .drawing import Series
from .figures_gel import figure_gel
from .figures_scans import (
    draw_sheet_map,
    figure_12,
    figure_13,
    figure_14,
    figure_15,
    figure_16,
    figure_17,
    figure_sheet,
)
from .figures_strip import (
    figure_3,
    figure_4,
    figure_5,
    figure_6,
    figure_7,
    figure_8,
    figure_9,
    figure_10,
    figure_11,
)
from .legends import legend_overlaps, place_legends

__all__ = ["FIGURES", "EXTRA_FIGURES", "DESCRIPTIONS", "figure_sheet", "draw_sheet_map", "figure_gel",
           "FigureContext", "Series",
           "make_figure", "make_all",
           "innermost_element", "place_legends", "legend_overlaps"] + \
          [f"figure_{n}" for n in range(3, 18)]


DESCRIPTIONS = {
    3: "K_I, T, kappa, mu_tip vs Pe, no cohesive zone (Fig. 3)",
    4: "mu ahead of the tip for Pe > 1 with the K-field (6.1), also in l_ss (Fig. 4)",
    5: "mu and sigma22 ahead of the tip for Pe <= 1 against the 1D model (C.1), (C.2) (Fig. 5)",
    6: "J*/J_e vs Pe without a cohesive zone, both faces, with the limits (Fig. 6)",
    7: "angular fields at r/h = 1e-3, 1e-6 with a cohesive zone, Pe = 10 (Fig. 7)",
    8: "opening, sigma22, mu along x2 = 0 with a cohesive zone, Pe = 10 (Fig. 8)",
    9: "J*/J_e vs Pe with a cohesive zone, both faces (Fig. 9)",
    10: "crack-tip model J*/J_e vs l_c/l_ss, and against the strip (Fig. 10)",
    11: "opening in the cohesive zone for increasing Pe, both faces (Fig. 11)",
    12: "J*/J_e vs eps_inf with a cohesive zone at Pe = 1e2, 1e4, 1e6 (Fig. 12)",
    13: "J*/J_e vs l_c/h, both faces, with J_a/J_e (Fig. 13)",
    14: "crack-tip opening g = delta_f/(2 h eps_inf) (6.7) vs l_c/h, both faces (Fig. 14)",
    15: "J*_tip vs eps_inf and the J_e needed for Gamma_ss = 1e-4 G h vs Pe (Fig. 15)",
    16: "the zone at Gamma_ss = 1e-4 G h: opening, traction, mu, traction-separation (Fig. 16)",
    17: "crack-tip model K_I/K_e vs nu, plane stress and strain, fast limit (Fig. 17)",
    "sheet": "beyond the paper: the 3D sheet's J*/J_e vs Pe for t/h = 0.01 ... 1 beside the plane-stress "
             "and plane-strain strips, and the way to plane strain vs t/l_ss (not in --all: hours)",
    "gel": "beyond the paper: the finite-strain gel's J*/J*_linear - 1 over Pe and eps_inf, three gels, "
           "the strains within 1 % and 5 % (reads the store of benchmarks/gel_map.py; solves nothing)",
}
"""Figure number -> one line saying what it shows (``ngcrack figure --help``)."""


FIGURES = {3: figure_3, 4: figure_4, 5: figure_5, 6: figure_6, 7: figure_7, 8: figure_8, 9: figure_9, 10: figure_10,
           11: figure_11, 12: figure_12, 13: figure_13, 14: figure_14, 15: figure_15, 16: figure_16, 17: figure_17}
"""Figure number -> function of a :class:`FigureContext` returning a matplotlib Figure."""
EXTRA_FIGURES = {"sheet": figure_sheet, "gel": figure_gel}
"""Figures beyond the paper, by name (``ngcrack figure sheet``); not in ``--all``."""


def _jsonable(values):
    """Numbers for JSON: NaN and infinities as ``None``."""
    if values is None:
        return None
    return [None if not math.isfinite(v) else v for v in values]


def _limits_without_data(fig, series) -> None:
    """Limits for the axes of a panel that has no finite point (every solve of it failed,
    or every value was left out), which matplotlib cannot put on a log scale: x over the
    panel's drawn x values, y (1, 10) on a log scale."""
    for k, ax in enumerate(fig.axes):
        lim = ax.dataLim
        if not np.all(np.isfinite(lim.intervalx)):
            xs = np.array([v for s in series if s.panel == k for v in s.x], dtype=float)
            xs = xs[np.isfinite(xs) & ((xs > 0) if ax.get_xscale() == "log" else True)]
            if xs.size:
                lo, hi = xs.min(), xs.max()
                ax.set_xlim(*((lo / 2, hi * 2) if ax.get_xscale() == "log" else (lo - 0.5, hi + 0.5)))
            elif ax.get_xscale() == "log":
                ax.set_xlim(1, 10)
        if not np.all(np.isfinite(lim.intervaly)) and ax.get_yscale() == "log":
            ax.set_ylim(1, 10)


# -- a figure to its files -------------------------------------------------------------
def make_figure(number: int, *, store, outdir=".", workers: int | None = None, quick: bool = False,
                ctx: FigureContext | None = None, progress: bool | None = None) -> list[Path]:
    """Draw Fig. ``number`` (3-17) into ``outdir/figNN.png`` and ``.pdf``; returns the paths.

    Writes the drawn points as ``outdir/figNN.json`` too (see the module docstring); they
    stay in ``ctx.series`` until the next figure.  ``progress``: a progress bar over the
    figure's solves on stderr (``None``: when stderr is a terminal; ignored with ``ctx``).
    """
    draw = FIGURES.get(number) if isinstance(number, int) else EXTRA_FIGURES.get(number)
    if draw is None:
        raise ValueError(f"figure {number!r} is not one of {min(FIGURES)}..{max(FIGURES)} or "
                         f"{', '.join(map(repr, EXTRA_FIGURES))}")
    own = ctx is None
    ctx = ctx or FigureContext(store=store, workers=workers, quick=quick, progress=progress)
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    try:
        ctx.begin(number)
        fig = draw(ctx)
        ctx.end()
        _limits_without_data(fig, ctx.series)
        fig.tight_layout()
        place_legends(fig)
        overlaps = legend_overlaps(fig)
        stem = f"fig{number:02d}" if isinstance(number, int) else f"fig_{number}"
        paths = [outdir / f"{stem}.{ext}" for ext in ("png", "pdf")]
        for path in paths:
            fig.savefig(path, dpi=130)
        title = fig.get_suptitle() or "; ".join(a.get_title() for a in fig.axes if a.get_title())
        data = {"figure": number, "title": title, "quick": ctx.quick, "solved": ctx.solved,
                "failed": ctx.failed, "legend_overlaps": overlaps,
                "series": [{**asdict(s), "x": _jsonable(s.x), "y": _jsonable(s.y),
                            "yerr": _jsonable(s.yerr)} for s in ctx.series]}
        (outdir / f"{stem}.json").write_text(json.dumps(data, indent=1) + "\n")
    finally:
        ctx.end()
        if own:
            ctx.close()
    return paths


def make_all(*, store, outdir=".", workers: int | None = None, quick: bool = False,
             numbers=None, log=None, progress: bool | None = None) -> dict[int, list[Path]]:
    """Every figure (or ``numbers``) with one process pool; returns {number: paths}.
    ``log`` gets one line per figure (its solves, failures and time)."""
    import time

    ctx = FigureContext(store=store, workers=workers, quick=quick, progress=progress)
    out = {}
    try:
        for n in numbers or FIGURES:
            t0 = time.perf_counter()
            out[n] = make_figure(n, store=store, outdir=outdir, ctx=ctx)
            if log:
                failed = f", {ctx.failed} failed" if ctx.failed else ""
                log(f"figure {n}: {ctx.solved} solves{failed}, {time.perf_counter() - t0:.1f} s -> {out[n][0]}")
    finally:
        ctx.close()
    return out
