"""The drawing that every figure of :mod:`ngcrack.plotting.figures` shares: a figure on its own
Agg canvas, computed points drawn so that what is not a resolved value never looks like one
(:func:`draw`, recording each series as a :class:`Series`), the axes finished alike, the
closed-form limits of J*/J_e, and the labels of the paper's parameters."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..physics.limits import closed_form
from ..studies.figures import NU

__all__ = ["Series", "draw", "finish", "draw_limits", "new_figure", "MARKERS", "NU_TEXT", "EPS_TEXT", "LC_TEXT"]


@dataclass
class Series:
    """One drawn series of computed points (``ctx.series``, ``figNN.json``): the panel
    (index of the axes in the figure), its legend label, the points, their error bars
    (``None``: none) and which are flagged (drawn hollow, out of the line)."""

    panel: int
    label: str
    x: list
    y: list
    yerr: list | None = None
    flagged: list | None = None


def draw(ctx, ax, x, y, fmt="o-", *, label=None, yerr=None, flagged=None, **kw):
    """Draw computed points: a line through the resolved ones, error bars where ``yerr``
    is finite and positive, hollow markers (legend "flagged") for ``flagged`` ones; NaN
    values are left out.  Records the series in ``ctx.series``."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    flagged = np.zeros(len(x), dtype=bool) if flagged is None else np.asarray(flagged, dtype=bool)
    good = np.isfinite(y) & ~flagged
    # NaN where a point is left out: the line breaks there, and x still sets the limits
    (line,) = ax.plot(x, np.where(good, y, np.nan), fmt, label=label, **kw)
    err = None
    if yerr is not None:
        err = np.asarray(yerr, dtype=float)
        bar = good & np.isfinite(err) & (err > 0)
        if bar.any():
            ax.errorbar(x[bar], y[bar], yerr=err[bar], fmt="none", ecolor=line.get_color(),
                        elinewidth=0.9, capsize=2.5)
    hollow = flagged & np.isfinite(y)
    if hollow.any():
        marker = line.get_marker() if line.get_marker() not in (None, "", "None", "none") else "o"
        ax.plot(x[hollow], y[hollow], ls="none", marker=marker, mfc="none", mec=line.get_color(),
                ms=max(kw.get("ms", 4), 4) + 1)
        if id(ax) not in ctx.flag_legend:
            ctx.flag_legend.add(id(ax))
            ax.plot([], [], ls="none", marker="o", mfc="none", mec="k", label="flagged")
    panel = ax.figure.axes.index(ax)
    ctx.series.append(Series(panel=panel, label="" if label is None else str(label), x=x.tolist(), y=y.tolist(),
                             yerr=None if err is None else err.tolist(),
                             flagged=flagged.tolist()))
    return line


def finish(ax, *, xlabel=None, ylabel=None, xlog=True, ylog=False, legend=True):
    if xlabel:
        ax.set_xlabel(xlabel)
    if ylabel:
        ax.set_ylabel(ylabel)
    if xlog:
        ax.set_xscale("log")
    if ylog:
        ax.set_yscale("log")
    ax._ngcrack_legend = legend  # placed off the data by place_legends once the layout is final
    if legend and ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7)
    ax.grid(True, which="major", alpha=0.3)


def draw_limits(ax, condition="stress", *, label=True):
    ax.axhline(closed_form("J_slow", NU, condition), ls=":", color="k",
               label=r"slow limit $1/(2(1-\nu))$" if label else None)
    ax.axhline(closed_form("J_fast", NU, condition), ls="--", color="k",
               label=r"fast limit $2(1+\nu)/3$" if label else None)


def new_figure(rows=1, cols=1, *, size=None):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    # a Figure of its own on an Agg canvas, not pyplot's: no global backend switched, no
    # figure left open in a user's session
    fig = Figure(figsize=size or (4.2 * cols, 3.4 * rows))
    FigureCanvasAgg(fig)
    axes = fig.subplots(rows, cols, squeeze=False)
    return fig, axes.ravel()


MARKERS = {"immersed": "o-", "not-immersed": "s--"}
NU_TEXT = r"$\nu = 0.2414$"
EPS_TEXT = r"$\varepsilon_\infty = 10^{-3}$"
LC_TEXT = r"$l_c/h = 10^{-5}$"
