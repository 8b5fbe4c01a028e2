"""Beyond the paper: the validity map of the linear theory for the finite-strain gel
(``ngcrack figure gel``), drawn from the rows of :func:`ngcrack.studies.gel_map.map_rows`.

Four panels (plane stress / plane strain by immersed / not-immersed faces) over Pe and eps_inf:
filled contours of abs(J*_gel/J*_linear - 1) for the paper's gel, the strain below which the
linear theory is within 1 % (solid) and 5 % (dashed) for each gel of the map, and, for the paper's
gel of the paper's size (G h of :func:`ngcrack.studies.gel_map.paper_scale`), the strain at which a
gel of intrinsic toughness 10 J/m^2 grows its crack (the paper's bound), with the applied J_e in
J/m^2 on the right axis.  The figure reads the store only: it solves nothing.
"""

from __future__ import annotations

import math
from functools import partial

import numpy as np

from ..studies import gel_map
from .drawing import finish
from .style import RC, round_log_axis

__all__ = ["figure_gel", "draw_gel_map", "GEL_COLOURS", "DEVIATION_LEVELS"]

GEL_COLOURS = ("black", "tab:blue", "tab:red")
"""The line colours of the gels of :data:`ngcrack.studies.gel_map.GELS`, in their order."""
DEVIATION_LEVELS = (0.0, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5)
"""The bands of the filled contours of abs(J*_gel/J*_linear - 1)."""


def figure_gel(ctx):
    """The validity map from the sweep store ``ctx.store`` (benchmarks/gel_map.py makes it)."""
    return draw_gel_map(gel_map.map_rows(ctx.store), ctx=ctx)


def _limits(values) -> tuple[float, float]:
    """(low, high) of a log axis over ``values``: their range, or a decade about a single one."""
    low, high = min(values), max(values)
    return (low, high) if high > low else (low / 3.0, high * 3.0)


def _je_of_strain(strain, scale: float = 1.0):
    """J_e = scale (lam^2 + lam^-2 - 2) of arrays (:func:`ngcrack.physics.gel.j_elastic`; scale: G h)."""
    lam = 1.0 + np.asarray(strain, dtype=float)
    return scale * (lam ** 2 + lam ** -2 - 2.0)


def _strain_of_je(je, scale: float = 1.0):
    """eps_inf of J_e = scale (lam^2 + lam^-2 - 2) = scale (lam - 1/lam)^2 (the inverse of
    :func:`_je_of_strain`)."""
    s = np.sqrt(np.maximum(np.asarray(je, dtype=float) / scale, 0.0))
    return (s + np.sqrt(s * s + 4.0)) / 2.0 - 1.0


def _record(ctx, ax, label, x, y):
    """Keep a drawn series in ``ctx.series`` (figNN.json), as :func:`ngcrack.plotting.drawing.draw` does."""
    if ctx is None:
        return
    from .drawing import Series

    ctx.series.append(Series(panel=ax.figure.axes.index(ax), label=label, x=[float(v) for v in x],
                             y=[float(v) for v in y]))


def draw_gel_map(rows: list[dict], *, ctx=None, scale: dict | None = None):
    """The figure of :func:`figure_gel` from map rows (:func:`ngcrack.studies.gel_map.map_rows`)."""
    import matplotlib
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    scale = scale or gel_map.paper_scale()
    criterion = gel_map.criterion_rows(rows, scale=scale)
    toughness = gel_map.toughness_rows(rows, scale=scale)
    paper = gel_map.gel_label(*gel_map.PAPER_GEL)
    gels = [g for g in (gel_map.gel_label(*g) for g in gel_map.GELS) if any(r["gel"] == g for r in rows)]
    gels += sorted({r["gel"] for r in rows} - set(gels))
    pes = sorted({r["Pe"] for r in rows}) or list(gel_map.PECLET)
    strains = sorted({r["strain"] for r in rows}) or list(gel_map.STRAINS)
    # every panel spans the whole map (a panel the store has no points of yet says so)
    x_range = _limits(pes + [min(gel_map.PECLET), max(gel_map.PECLET)])
    y_range = _limits(strains + [min(gel_map.STRAINS), max(gel_map.STRAINS)])
    with matplotlib.rc_context(RC):
        fig = Figure(figsize=(6.5, 7.4))
        FigureCanvasAgg(fig)
        grid = fig.add_gridspec(4, 2, height_ratios=(1.0, 1.0, 0.05, 0.13))
        panels = [fig.add_subplot(grid[i, j]) for i in range(2) for j in range(2)]
        colours = matplotlib.colormaps["YlOrBr"](np.linspace(0.08, 0.75, len(DEVIATION_LEVELS) - 1))
        cmap = ListedColormap(colours).with_extremes(over=matplotlib.colormaps["YlOrBr"](0.9))
        norm = BoundaryNorm(DEVIATION_LEVELS, cmap.N)
        filled = None
        for k, ax in enumerate(panels):
            condition, faces = gel_map.CONDITIONS[k // 2], gel_map.FACES[k % 2]
            mine = [r for r in rows if r["condition"] == condition and r["faces"] == faces]
            ax.update_datalim([(x_range[0], y_range[0]), (x_range[1], y_range[1])])
            if not any(math.isfinite(r["deviation"]) for r in mine):
                ax.text(0.5, 0.5, "no solved points in the store", transform=ax.transAxes, ha="center",
                        va="center", fontsize=8, color="0.4")
            ours = {(r["Pe"], r["strain"]): r["deviation"] for r in mine if r["gel"] == paper}
            if ours:
                z = np.array([[abs(ours.get((p, e), math.nan)) for p in pes] for e in strains])
                if np.isfinite(z).sum() >= 4 and len(pes) >= 2:
                    filled = ax.contourf(pes, strains, np.ma.masked_invalid(z), levels=DEVIATION_LEVELS,
                                         cmap=cmap, norm=norm, extend="max")
                missing = [(p, e) for p in pes for e in strains if not math.isfinite(ours.get((p, e), math.nan))]
                if missing:
                    ax.plot(*zip(*missing), ls="none", marker="x", ms=4, color="0.35", mew=0.8)
                solved = [(p, e) for (p, e), v in ours.items() if math.isfinite(v)]
                ax.plot(*zip(*solved), ls="none", marker=".", ms=1.5, color="0.45")
            for gel, colour in zip(gels, GEL_COLOURS + ("tab:green", "tab:purple")):
                for level, style in zip(gel_map.LEVELS, ("-", "--")):
                    line = sorted((r for r in criterion if r["gel"] == gel and r["condition"] == condition
                                   and r["faces"] == faces and r["level"] == level), key=lambda r: r["Pe"])
                    x = [r["Pe"] for r in line]
                    y = [r["strain"] for r in line]
                    ax.plot(x, y, style, color=colour, lw=1.3 if gel == paper else 1.0, marker="o", ms=2.5)
                    # within the level to the largest strain solved: an arrow up from there
                    above = [(r["Pe"], r["below"]) for r in line if not math.isfinite(r["strain"])]
                    if above:
                        ax.plot(*zip(*above), ls="none", marker="^", ms=4, color=colour, mfc="none")
                    _record(ctx, ax, f"{gel} {100 * level:g} %", x, y)
            line = sorted((r for r in toughness if r["gel"] == paper and r["condition"] == condition
                           and r["faces"] == faces), key=lambda r: r["Pe"])
            ax.plot([r["Pe"] for r in line], [r["strain"] for r in line], ":", color="tab:green", lw=1.6)
            _record(ctx, ax, f"Gamma = {gel_map.PAPER_TOUGHNESS:g} J/m^2", [r["Pe"] for r in line],
                    [r["strain"] for r in line])
            finish(ax, xlabel="Pe", ylabel=r"applied strain $\varepsilon_\infty$", ylog=True,
                   legend=False)  # one legend for the four panels, below them
            ax.set_xlim(*x_range)
            ax.set_ylim(*y_range)
            round_log_axis(ax.xaxis, *x_range)
            round_log_axis(ax.yaxis, *y_range)
            ax.set_title(f"({'abcd'[k]}) plane {condition}, {faces} faces", fontsize=8.5)
            if k % 2 == 1:  # J_e of the paper's gel and specimen at the strain of the left axis
                gh = float(scale["Gh_J_per_m2"])
                right = ax.secondary_yaxis("right", functions=(partial(_je_of_strain, scale=gh),
                                                               partial(_strain_of_je, scale=gh)))
                right.set_ylabel(r"$J_e$ (J/m$^2$) at $G\,h$ = " + f"{gh:.0f} J/m$^2$", fontsize=7.5)
        bottom = fig.add_subplot(grid[3, :])
        bottom.axis("off")
        if filled is not None:  # the colour bar, a thin strip in the middle below the panels
            cax = fig.add_subplot(grid[2, :].subgridspec(1, 3, width_ratios=(0.17, 0.66, 0.17))[0, 1])
            bar = fig.colorbar(filled, cax=cax, orientation="horizontal")
            bar.set_ticks(DEVIATION_LEVELS)
            bar.set_ticklabels([f"{100 * v:g} %" for v in DEVIATION_LEVELS])
            bar.ax.tick_params(labelsize=7)
            cax.set_title(r"filled: $|J^*_\mathrm{gel}/J^*_\mathrm{lin} - 1|$, " + _gel_text(paper), fontsize=7.5)
        handles = [Line2D([], [], color=c, lw=1.2, label=_gel_text(g))
                   for g, c in zip(gels, GEL_COLOURS + ("tab:green", "tab:purple"))]
        handles += [Line2D([], [], color="0.3", ls="-", label="within 1 %"),
                    Line2D([], [], color="0.3", ls="--", label="within 5 %"),
                    Line2D([], [], color="tab:green", ls=":", lw=1.6,
                           label=rf"$\Gamma$ = {gel_map.PAPER_TOUGHNESS:g} J/m$^2$ (" + _gel_text(paper) + ")"),
                    Line2D([], [], color="0.3", ls="none", marker="^", mfc="none",
                           label="within the level to the largest strain"),
                    Line2D([], [], color="0.35", ls="none", marker="x", ms=4,
                           label="no value (" + _gel_text(paper) + "): failed or not solved")]
        bottom.legend(handles=handles, loc="center", ncol=3, fontsize=7, frameon=False, columnspacing=1.2)
        fig.suptitle("Where the linear theory holds: the finite-strain gel against the linear strip",
                     fontsize=9.5)
    return fig


def _gel_text(label: str) -> str:
    """'N_Omega=0.001, chi=0.2' as mathtext."""
    parts = dict(part.split("=") for part in label.split(", "))
    return rf"$N\Omega$ = {parts['N_Omega']}, $\chi$ = {parts['chi']}"
