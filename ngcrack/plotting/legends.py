"""Legends that cover no data: placed inside an axes where no drawn point lies under them,
else outside, right of the axes (the paper's figures, :mod:`ngcrack.plotting.figures`).

Every axes with labelled artists gets a legend unless ``ax._ngcrack_legend`` is ``False``
(``ngcrack.plotting.drawing.finish(..., legend=False)``); :func:`place_legends` puts them once the layout
is final and :func:`legend_overlaps` counts what a legend still covers (``figNN.json``).
"""

from __future__ import annotations

import numpy as np

__all__ = ["legend_overlaps", "place_legends"]


def _drawn_points(ax, step: float = 3.0) -> np.ndarray:
    """Display coordinates of what the axes show of its lines and line collections (error
    bars): the vertices, and points every ``step`` pixels along drawn segments; only what
    lies inside the axes (the rest is clipped)."""
    from matplotlib.collections import LineCollection

    paths = []
    for line in ax.get_lines():
        if not line.get_visible():
            continue
        xy = line.get_transform().transform(np.asarray(line.get_xydata(), dtype=float))
        paths.append((xy, line.get_linestyle() not in ("None", "none", "", " ")))
    for coll in ax.collections:
        if isinstance(coll, LineCollection) and coll.get_visible():
            tr = coll.get_transform()
            for seg in coll.get_segments():
                paths.append((tr.transform(np.asarray(seg, dtype=float)), True))
    pts: list[np.ndarray] = []
    for xy, joined in paths:
        ok = np.all(np.isfinite(xy), axis=1)
        pts.append(xy[ok])
        if joined:
            for a, b, oa, ob in zip(xy[:-1], xy[1:], ok[:-1], ok[1:]):
                if oa and ob:
                    n = int(np.hypot(*(b - a)) // step)
                    if n > 0:
                        t = np.linspace(0, 1, n + 2)[1:-1, None]
                        pts.append(a + t * (b - a))
    if not pts:
        return np.zeros((0, 2))
    drawn = np.concatenate(pts)
    box = ax.get_window_extent()
    inside = ((drawn[:, 0] >= box.x0) & (drawn[:, 0] <= box.x1)
              & (drawn[:, 1] >= box.y0) & (drawn[:, 1] <= box.y1))
    return drawn[inside]


def legend_overlaps(fig, *, pad: float = 2.0) -> list[int]:
    """For each axes of ``fig``, how many drawn points (see :func:`_drawn_points`) lie
    inside its legend's box (grown by ``pad`` pixels); 0 for axes without a legend."""
    renderer = fig.canvas.get_renderer()
    out = []
    for ax in fig.axes:
        leg = ax.get_legend()
        if leg is None:
            out.append(0)
            continue
        box = leg.get_window_extent(renderer).padded(pad)
        pts = _drawn_points(ax)
        out.append(int(np.sum((pts[:, 0] >= box.x0) & (pts[:, 0] <= box.x1) &
                              (pts[:, 1] >= box.y0) & (pts[:, 1] <= box.y1))))
    return out


_INSIDE = ("best", "upper right", "upper left", "lower left", "lower right", "center right",
           "center left", "upper center", "lower center")


def _free_place(ax, renderer, fontsize):
    """The first place of :data:`_INSIDE` where the legend covers no drawn point, with the
    y range as drawn or, failing that, with head room added above the data (a third, two
    thirds, all of the range, in decades on a log axis), in one column or two; ``None``
    (limits as they were)
    when there is none."""
    bottom, top = ax.get_ylim()
    for room in (0.0, 1 / 3, 2 / 3, 1.0):
        if room:
            if ax.get_yscale() == "log" and bottom > 0:
                ax.set_ylim(bottom, top * (top / bottom) ** room)
            else:
                ax.set_ylim(bottom, top + room * (top - bottom))
        pts = _drawn_points(ax)
        for ncol in (1, 2):
            for loc in _INSIDE if not room else ("upper right", "upper left", "upper center"):
                leg = ax.legend(fontsize=fontsize, loc=loc, ncol=ncol)
                box = leg.get_window_extent(renderer).padded(2.0)
                if not np.any((pts[:, 0] >= box.x0) & (pts[:, 0] <= box.x1) &
                              (pts[:, 1] >= box.y0) & (pts[:, 1] <= box.y1)):
                    return loc
    ax.set_ylim(bottom, top)
    return None


def place_legends(fig, *, fontsize=7) -> None:
    """A legend for every axes that asked for one (``ngcrack.plotting.drawing.finish``), where it covers no
    drawn point: the first free place inside (:func:`_free_place`), else outside, right of
    the axes.
    Call after the layout (``tight_layout``); it lays the figure out again when a
    legend went outside."""
    renderer = fig.canvas.get_renderer()
    placed: dict[int, str] = {}  # id of the axes: the legend's loc, or "outside"
    for _ in range(3):  # a legend put outside shrinks the axes: check the others again
        outside = False
        for ax in fig.axes:
            if not getattr(ax, "_ngcrack_legend", True) or not ax.get_legend_handles_labels()[0] \
                    or placed.get(id(ax)) == "outside":
                continue
            loc = _free_place(ax, renderer, fontsize)
            if loc is None:
                ax.legend(fontsize=fontsize, loc="upper left", bbox_to_anchor=(1.02, 1.0),
                          borderaxespad=0.0)
                outside = True
            placed[id(ax)] = loc or "outside"
        if not outside:
            break
        fig.tight_layout()
