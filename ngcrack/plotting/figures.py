"""The figures of Yu, Landis & Huang (2020), Figs. 3-17, drawn from one sweep store.

::

    from ngcrack.plotting import figures
    figures.make_figure(6, store="figures/figures.sqlite", outdir="figures", workers=2)
    figures.make_all(store="figures/figures.sqlite", outdir="figures", workers=2)

or ``ngcrack figure 6`` / ``ngcrack figure --all`` on the command line.

Every ``figure_N(ctx)`` returns a matplotlib ``Figure`` (its own, on an Agg canvas: no global
backend is switched).  What a figure computes -- its problems, grids and rows from the sweep
store -- is :mod:`ngcrack.studies.figures`; this module only draws it.

The computed points of a figure are data: every computed series is drawn through
:func:`_draw`, which records it as a :class:`Series` (``ctx.series``), and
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
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from ..physics import asymptotics as asy
from ..physics.limits import closed_form
from ..studies import figures as figure_data
from ..studies.figures import EPS, FACES, GAMMA_SS, K_E, LC, NU, FigureContext, innermost_element
from .legends import legend_overlaps, place_legends

__all__ = ["FIGURES", "EXTRA_FIGURES", "DESCRIPTIONS", "figure_sheet", "draw_sheet_map", "FigureContext", "Series",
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
}
"""Figure number -> one line saying what it shows (``ngcrack figure --help``)."""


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


# -- drawing ------------------------------------------------------------------------------
def _draw(ctx, ax, x, y, fmt="o-", *, label=None, yerr=None, flagged=None, **kw):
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


def _finish(ax, *, xlabel=None, ylabel=None, xlog=True, ylog=False, legend=True):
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


def _limits(ax, condition="stress", *, label=True):
    ax.axhline(closed_form("J_slow", NU, condition), ls=":", color="k",
               label=r"slow limit $1/(2(1-\nu))$" if label else None)
    ax.axhline(closed_form("J_fast", NU, condition), ls="--", color="k",
               label=r"fast limit $2(1+\nu)/3$" if label else None)


def _figure(rows=1, cols=1, *, size=None):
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


# -- Figs. 3-6: no cohesive zone ----------------------------------------------------------
def figure_3(ctx):
    """Crack-tip parameters K_I, T, kappa (immersed), mu_tip (not immersed) vs Pe."""
    pe = figure_data.fig3_pe(ctx)
    fig, ax = _figure(2, 2)
    left_out: dict[int, int] = {}  # panel: points of NaN left out
    for faces in FACES:
        results = figure_data.live_results(ctx, figure_data.strip_problems(pe, faces))
        flagged = np.array([figure_data.flags_values(r.flags) for r in results])
        style = MARKERS[faces]
        ki, ki_err = figure_data.tip_column(results, "KI_norm")
        if np.all(np.isnan(ki_err)):  # K_I from J* (4.9): dK/K = dJ/(2J) where J_error exists
            j_err = np.array([math.nan if r.J_error is None else r.J_error for r in results])
            ki_err = ki * j_err / (2 * np.array([r.J_over_Je for r in results]))
        _draw(ctx, ax[0], pe, ki, style, ms=3, label=f"{faces} ($J^*$)", yerr=ki_err, flagged=flagged)
        ko, ko_err = figure_data.tip_column(results, "KI_opening_norm")
        _draw(ctx, ax[0], pe, ko, "x", ms=4, label=f"{faces} (opening)", yerr=ko_err, flagged=flagged)
        panels = [(1, "T_norm")] + [(2, "kappa")] * (faces == "immersed") + [(3, "mu_tip_norm")] * (faces != "immersed")
        for k, key in panels:
            v, e = figure_data.tip_column(results, key)
            _draw(ctx, ax[k], pe, v, style, ms=3, label=faces, yerr=e, flagged=flagged)
            left_out[k] = left_out.get(k, 0) + int(np.sum(np.isnan(v)))
    ax[0].axhline(closed_form("KI_slow", NU), ls=":", color="k", label="slow limit")
    ax[0].axhline(closed_form("KI_fast", NU), ls="--", color="k", label="fast limit")
    ax[0].axhline(K_E, ls="-.", color="grey", label=r"elastic strip (3.5), $2\sqrt{3}$")
    ax[2].axhline(3.0, ls=":", color="grey", label=r"$\kappa = 3$")
    for k, n in left_out.items():
        if n:
            ax[k].plot([], [], ls="none", label=f"unresolved: {n} left out")
    for a in ax:  # the range of Pe even where a panel has no resolved point
        a.set_xlim(min(pe) / 2, max(pe) * 2)
    _finish(ax[0], xlabel="Pe", ylabel=r"$K_I/(G\varepsilon_\infty\sqrt{h})$")
    _finish(ax[1], xlabel="Pe", ylabel=r"$T/(G\varepsilon_\infty)$")
    _finish(ax[2], xlabel="Pe", ylabel=r"$\kappa$ (immersed)")
    _finish(ax[3], xlabel="Pe", ylabel=r"$\mu_{tip}/(\Omega G\varepsilon_\infty)$ (not immersed)")
    fig.suptitle(f"Fig. 3: crack-tip parameters, {NU_TEXT} (unresolved fits left out)", fontsize=9)
    return fig


def figure_4(ctx):
    """mu ahead of the tip for Pe > 1 with the elastic K-field (6.1); rescaled by l_ss."""
    pe = figure_data.fig4_pe(ctx)
    rows = figure_data.profile_rows(ctx, pe)
    fig, ax = _figure(1, 2, size=(9.0, 3.6))
    for p, row in zip(pe, rows):
        if row.get("result") is None:
            continue
        keep, pr = figure_data.ahead(row["result"])
        x, mu = pr.x1[keep], -pr.mu[keep]
        _draw(ctx, ax[0], x, mu, "-", label=f"Pe = {p:g}")
        _draw(ctx, ax[1], x * p, mu / (K_E * math.sqrt(p)), "-", label=f"Pe = {p:g}")
    x = np.geomspace(1e-6, 1e2, 50)
    ax[0].plot(x, -asy.elastic_chemical_potential(x, 0.0, K_e=K_E), "k--", label="K-field (6.1)")
    ax[0].axhline(2.0, color="k", ls=":", label=r"$-\mu_\infty$")
    xs = np.geomspace(1e-3, 1e4, 50)
    ax[1].plot(xs, -asy.elastic_chemical_potential(xs, 0.0, K_e=1.0), "k--", label="K-field (6.1)")
    xt = np.geomspace(1e-6, 1e2, 50)  # (4.7), kappa = 3, K_I = (2/3)(1 + nu) K_e (6.2), in l_ss
    ax[1].plot(xt, -asy.chemical_potential(xt, 0.0, K=closed_form("KI_tip_model", NU), kappa=3.0, mu_tip=0.0,
                                           peclet=1.0, poisson_ratio=NU), "k:",
               label=r"tip field (4.7), $\kappa = 3$, (6.2)")
    _finish(ax[0], xlabel="$x_1/h$", ylabel=r"$-\mu/(\Omega G\varepsilon_\infty)$", ylog=True)
    _finish(ax[1], xlabel=r"$x_1/l_{ss}$", ylabel=r"$-\mu\sqrt{l_{ss}}/(\Omega K_e)$", ylog=True)
    fig.suptitle("Fig. 4: chemical potential ahead of the tip, immersed, Pe > 1 "
                 "(from the innermost tip element on)", fontsize=9)
    return fig


def figure_5(ctx):
    """mu and sigma22 ahead of the tip for Pe <= 1 against the 1D model (C.1), (C.2)."""
    pe = figure_data.fig5_pe(ctx)
    fig, ax = _figure(1, 2, size=(9.0, 3.6))
    for faces in FACES:
        rows = figure_data.profile_rows(ctx, pe, faces)
        for k, (p, row) in enumerate(zip(pe, rows)):
            if row.get("result") is None:
                continue
            keep, pr = figure_data.ahead(row["result"])
            color = f"C{k}"
            ls = "-" if faces == "immersed" else "--"
            _draw(ctx, ax[0], pr.x1[keep], -pr.mu[keep], ls, color=color, label=f"Pe = {p:g}, {faces}")
            _draw(ctx, ax[1], pr.x1[keep], pr.sigma22[keep], ls, color=color, label=f"Pe = {p:g}, {faces}")
    for k, p in enumerate(pe):
        x = np.geomspace(0.1, 40 * max(1, 1 / p), 60)
        ax[0].plot(x, -asy.slow_chemical_potential(x, peclet=p, poisson_ratio=NU), "k:", lw=1.5,
                   label="1D model (C.1)" if k == 0 else None)
        ax[1].plot(x, asy.slow_opening_stress(x, peclet=p, poisson_ratio=NU), "k:", lw=1.5,
                   label="1D model (C.2)" if k == 0 else None)
    for a in ax:
        a.axvline(1.0, color="grey", lw=0.8)
    _finish(ax[0], xlabel="$x_1/h$", ylabel=r"$-\mu/(\Omega G\varepsilon_\infty)$", ylog=True)
    ax[0].set_ylim(1e-4, 4)
    ax[1].set_ylim(1, 1e3)
    _finish(ax[1], xlabel="$x_1/h$", ylabel=r"$\sigma_{22}/(G\varepsilon_\infty)$", ylog=True)
    fig.suptitle(r"Fig. 5: ahead of the tip for Pe $\leq$ 1 (from the innermost tip element on) "
                 "and the 1D model (dotted)", fontsize=9)
    return fig


def figure_6(ctx):
    """J*/J_e vs Pe without a cohesive zone, both face cases, both limits."""
    fig, ax = _figure()
    for faces, points in figure_data.fig6_points(ctx).items():
        rows = figure_data.point_rows(ctx, points)
        _draw(ctx, ax[0], [p.peclet for p in points], figure_data.column(rows, "J_over_Je"), MARKERS[faces], ms=3,
              label=faces, yerr=figure_data.column(rows, "J_error"), flagged=figure_data.flagged_rows(rows))
    _limits(ax[0])
    _finish(ax[0], xlabel="Pe", ylabel="$J^*/J_e$")
    ax[0].set_title(f"Fig. 6: no cohesive zone, {NU_TEXT}", fontsize=9)
    return fig


# -- Figs. 7-11: the cohesive zone at eps = 1e-3, l_c/h = 1e-5 ---------------------------
def figure_7(ctx):
    """Angular distributions at r/h = 1e-3 and 1e-6 (Pe = 10, immersed, zone), with (4.1), (4.6)."""
    result = figure_data.fig7_result(ctx)
    fig, ax = _figure(1, 4, size=(15, 3.4))
    names = [("sigma11", r"$\sigma_{11}/G$"), ("sigma22", r"$\sigma_{22}/G$"), ("sigma12", r"$\sigma_{12}/G$"),
             ("c", r"$\Omega(c-c_0)$")]
    for af in result.tipfields.angular:
        scale = math.sqrt(af.r)  # r^(1/2) times the field: O(1) near the tip
        deg = np.degrees(af.theta)
        for a, (name, label) in zip(ax, names):
            _draw(ctx, a, deg, af.values[name] * scale, "-", label=f"$r/h = {af.r:g}$")
            if af.r >= 1e-4:
                a.plot(deg, af.asymptotic[name] * scale, "k--", label=f"asymptotic, $r/h = {af.r:g}$")
            _finish(a, xlabel=r"$\theta$ (deg)", ylabel=label + r"$\cdot\sqrt{r/h}/\varepsilon_\infty$", xlog=False)
    fig.suptitle(f"Fig. 7: angular fields, immersed, Pe = 10, {EPS_TEXT}, {LC_TEXT} "
                 "(stresses / G)", fontsize=9)
    return fig


def figure_8(ctx):
    """Opening, sigma22, mu along x2 = 0 with the zone (Pe = 10, immersed)."""
    row = figure_data.zone_rows(ctx, [figure_data.PE_FIGS_7_8])[0]
    fig, ax = _figure(2, 2)
    if row.get("result") is not None:
        pr = row["result"].profiles
        near = np.abs(pr.x1) <= 20 * LC
        behind, ahead = pr.x1 < 0, pr.x1 > 0
        _draw(ctx, ax[0], pr.x1[near] / LC, pr.opening[near] * EPS / LC, "-", label="numerical")
        K = math.sqrt(4 * row["J_over_Je"] * asy.e_tilde(NU))  # K_I/(G eps sqrt h) by (4.9)
        r = -pr.x1[behind]
        _draw(ctx, ax[1], r, pr.opening[behind], "-", label="numerical")
        ax[1].plot(r, 2 * asy.opening(r, K=K, poisson_ratio=NU), "k--", label=r"(4.5), $K_I$ from $J^*$")
        face = pr.x1[near & behind]
        ax[0].plot(face / LC, 2 * asy.opening(-face, K=K, poisson_ratio=NU) * EPS / LC, "k--", label="(4.5)")
        _draw(ctx, ax[2], pr.x1[ahead], pr.sigma22[ahead], "-", label="numerical")
        ax[2].plot(pr.x1[ahead], K / np.sqrt(2 * math.pi * pr.x1[ahead]), "k--", label=r"$K_I/\sqrt{2\pi r}$")
        _draw(ctx, ax[3], pr.x1[ahead], -pr.mu[ahead], "-", label="numerical")
    for a in ax[1:]:
        a.axvline(LC, color="grey", ls=":")
        a.axvline(0.1, color="grey", ls="-.")
    _finish(ax[0], xlabel="$x_1/l_c$", ylabel=r"$\delta/l_c$", xlog=False)
    _finish(ax[1], xlabel="$-x_1/h$", ylabel=r"$\delta/(h\varepsilon_\infty)$", ylog=True)
    _finish(ax[2], xlabel="$x_1/h$", ylabel=r"$\sigma_{22}/(G\varepsilon_\infty)$", ylog=True)
    _finish(ax[3], xlabel="$x_1/h$", ylabel=r"$-\mu/(\Omega G\varepsilon_\infty)$", ylog=True)
    fig.suptitle(f"Fig. 8: along $x_2 = 0$, immersed, Pe = 10, {EPS_TEXT}, {LC_TEXT} "
                 r"(dotted: $l_c$, dash-dot: $l_{ss}$)", fontsize=9)
    return fig


def figure_9(ctx):
    """J*/J_e vs Pe with the cohesive zone, both faces, and the no-zone limits."""
    pe = figure_data.fig9_pe(ctx)
    fig, ax = _figure()
    for faces in FACES:
        rows = figure_data.zone_rows(ctx, pe, faces, results=False)
        _draw(ctx, ax[0], pe, figure_data.column(rows, "J_over_Je"), MARKERS[faces], ms=3, label=faces,
              yerr=figure_data.column(rows, "J_error"), flagged=figure_data.flagged_rows(rows))
    _limits(ax[0])
    ax[0].axhline(1.0, color="grey", lw=0.8)
    _finish(ax[0], xlabel="Pe", ylabel="$J^*/J_e$")
    ax[0].set_title(f"Fig. 9: cohesive zone, {EPS_TEXT}, {LC_TEXT}", fontsize=9)
    return fig


def figure_10(ctx):
    """(a) crack-tip model J*/J_e vs l_c/l_ss; (b) with the strip of Fig. 9 up to Pe = 1e10."""
    points = figure_data.tip_zone_points(ctx)
    rows = figure_data.point_rows(ctx, points)
    x = np.array([p.lc_over_lss for p in points])
    J, J_err = figure_data.column(rows, "J_over_Je"), figure_data.column(rows, "J_error")
    flagged = figure_data.flagged_rows(rows)
    fig, ax = _figure(1, 2, size=(9.0, 3.6))
    _draw(ctx, ax[0], x, J, "o-", ms=3, label=r"crack-tip model, $K_e/(G\sqrt{l_c}) = 1.095$", yerr=J_err,
          flagged=flagged)
    ax[0].axhline(closed_form("J_fast", NU), ls="--", color="k", label="fast limit (no zone)")
    _finish(ax[0], xlabel="$l_c/l_{ss}$", ylabel="$J^*/J_e$")
    pe = figure_data.fig9_pe(ctx)
    strip = figure_data.zone_rows(ctx, pe, results=False)
    _draw(ctx, ax[1], pe, figure_data.column(strip, "J_over_Je"), "o-", ms=3, label="strip, immersed",
          yerr=figure_data.column(strip, "J_error"), flagged=figure_data.flagged_rows(strip))
    _draw(ctx, ax[1], x / LC, J, "s--", ms=3, label="crack-tip model", yerr=J_err, flagged=flagged)
    _limits(ax[1])
    _finish(ax[1], xlabel="Pe", ylabel="$J^*/J_e$")
    fig.suptitle(rf"Fig. 10: crack-tip model with a permeable zone ({LC_TEXT}: Pe = $10^5\,l_c/l_{{ss}}$)",
                 fontsize=9)
    return fig


def figure_11(ctx):
    """Opening in the zone for increasing Pe at eps = 1e-3, l_c/h = 1e-5, in the paper's
    normalisation delta/(2 h eps_inf) of (6.7) (g at the tip)."""
    pe = figure_data.fig11_pe(ctx)
    fig, ax = _figure(1, 2)
    for a, faces in zip(ax, FACES):
        for p, row in zip(pe, figure_data.zone_rows(ctx, pe, faces)):
            if row.get("result") is None:
                continue
            pr = row["result"].profiles
            near = (pr.x1 > 0) & (pr.x1 < 20 * LC)  # the zone, from the tip (delta_f) on
            _draw(ctx, a, pr.x1[near] / LC, pr.opening[near] / 2, "-", label=f"Pe = {p:g}")
        _finish(a, xlabel="$x_1/l_c$", ylabel=r"$\delta/(2h\varepsilon_\infty)$ (6.7)", xlog=False)
        a.set_ylim(bottom=0)
        a.set_title(faces, fontsize=9)
    fig.suptitle(f"Fig. 11: opening in the cohesive zone, {EPS_TEXT}, {LC_TEXT}", fontsize=9)
    return fig


# -- Figs. 12-17: strain, cohesive length, toughness, the crack-tip model ------------------
def figure_12(ctx):
    """J*/J_e vs eps_inf (immersed, l_c/h = 1e-5) at several Pe."""
    strains = figure_data.fig12_strains(ctx)
    fig, ax = _figure()
    for p in figure_data.fig12_pe(ctx):
        rows = figure_data.point_rows(ctx, [figure_data.zone_problem(p, strain=e) for e in strains])
        _draw(ctx, ax[0], strains, figure_data.column(rows, "J_over_Je"), "o-", ms=3, label=f"Pe = {p:g}",
              yerr=figure_data.column(rows, "J_error"), flagged=figure_data.flagged_rows(rows))
    _finish(ax[0], xlabel=r"$\varepsilon_\infty$", ylabel="$J^*/J_e$")
    ax[0].set_title(f"Fig. 12: immersed, {LC_TEXT}", fontsize=9)
    return fig


def figure_13(ctx):
    """J*/J_e vs l_c/h both faces, with J_a/J_e = 1/(1 + 2 l_c/h)."""
    lcs, pes, curves = figure_data.lc_rows(ctx)
    fig, ax = _figure(1, 2, size=(9.0, 3.6))
    x = np.geomspace(min(lcs), max(lcs), 60)
    for a, faces in zip(ax, FACES):
        for p in pes:
            rows = curves[faces, p]
            _draw(ctx, a, lcs, figure_data.column(rows, "J_over_Je"), "o-", ms=3, label=f"Pe = {p:g}",
                  yerr=figure_data.column(rows, "J_error"), flagged=figure_data.flagged_rows(rows))
        a.plot(x, 1 / (1 + 2 * x), "k--", label="$J_a/J_e = 1/(1+2l_c/h)$")
        _finish(a, xlabel="$l_c/h$", ylabel="$J^*/J_e$")
        a.set_title(faces, fontsize=9)
    fig.suptitle(f"Fig. 13: {EPS_TEXT}, {NU_TEXT}", fontsize=9)
    return fig


def figure_14(ctx):
    """g = delta_f/(2 h eps_inf) of (6.7) vs l_c/h, both faces."""
    lcs, pes, curves = figure_data.lc_rows(ctx)
    fig, ax = _figure(1, 2, size=(9.0, 3.6))
    for a, faces in zip(ax, FACES):
        for p in pes:
            rows = curves[faces, p]
            _draw(ctx, a, lcs, figure_data.g_column(rows), "o-", ms=3, label=f"Pe = {p:g}",
                  flagged=figure_data.flagged_rows(rows))
        _finish(a, xlabel="$l_c/h$", ylabel=r"$g = \delta_f/(2h\varepsilon_\infty)$ (6.7)", ylog=True)
        a.set_title(faces, fontsize=9)
    fig.suptitle(f"Fig. 14: crack-tip opening, {EPS_TEXT}, {NU_TEXT}", fontsize=9)
    return fig


def figure_15(ctx):
    """(a) J*_tip vs eps_inf at several Pe; (b) J_e needed for Gamma_ss = 1e-4 G h vs Pe."""
    curves = figure_data.toughness_strains(ctx)
    fig, ax = _figure(1, 2, size=(9.0, 3.6))
    for p, (strains, jtip, _, flagged, jtip_err) in curves.items():
        _draw(ctx, ax[0], strains, jtip, "o-", ms=3, label=f"Pe = {p:g}", flagged=flagged, yerr=jtip_err)
    ax[0].axhline(GAMMA_SS, color="k", ls=":", label=r"$\Gamma_{ss} = 10^{-4}Gh$")
    _finish(ax[0], xlabel=r"$\varepsilon_\infty$", ylabel="$J^*_{tip}/(Gh)$", ylog=True)
    pe = np.array(list(curves))
    e_ss = np.array([curves[p][2] for p in pe])
    e_flag = [figure_data.e_ss_flagged(curves[p][0], curves[p][2], curves[p][3]) for p in pe]
    _draw(ctx, ax[1], pe, 4 * e_ss ** 2, "o-", ms=3, label="immersed, $l_c/h = 10^{-5}$", flagged=e_flag)
    ax[1].axhline(GAMMA_SS, color="k", ls=":", label=r"$J_e = \Gamma_{ss}$")
    _finish(ax[1], xlabel="Pe", ylabel="$J_e/(Gh)$", ylog=True)
    fig.suptitle(f"Fig. 15: immersed, {LC_TEXT}", fontsize=9)
    return fig


def figure_16(ctx):
    """Opening, traction, mu in the zone and the traction-separation curves at Gamma_ss = 1e-4 G h."""
    from ..api import traction_separation

    curves = figure_data.toughness_strains(ctx)
    wanted = figure_data.fig16_pe(ctx)
    fig, ax = _figure(2, 2)
    for p in wanted:
        e_ss = curves[p][2]
        if not math.isfinite(e_ss):
            continue
        e_ss = float(f"{e_ss:.4g}")
        row = figure_data.point_rows(ctx, [figure_data.zone_problem(p, strain=e_ss)], results=True)[0]
        if row.get("result") is None:
            continue
        res = row["result"]
        pr = res.profiles
        zone = (pr.x1 > 0) & (pr.x1 < 20 * LC)
        label = rf"Pe = {p:g} ($\varepsilon_\infty$ = {e_ss:.3g})"
        _draw(ctx, ax[0], pr.x1[zone] / LC, pr.opening[zone] * e_ss / LC, "-", label=label)
        _draw(ctx, ax[1], pr.x1[zone] / LC, pr.traction[zone] * e_ss, "-", label=label)
        _draw(ctx, ax[2], pr.x1[zone] / LC, pr.mu[zone] * e_ss, "-", label=label)
        delta, sigma = traction_separation(res)
        _draw(ctx, ax[3], delta * e_ss / LC, sigma * e_ss, "-", label=label)
    d = np.linspace(0, ax[3].get_xlim()[1], 20)
    ax[3].plot(d, d, "k:", label=r"$\sigma = k\delta$")
    _finish(ax[0], xlabel="$x_1/l_c$", ylabel=r"$\delta/l_c$", xlog=False)
    _finish(ax[1], xlabel="$x_1/l_c$", ylabel=r"$\sigma_c/G$", xlog=False)
    _finish(ax[2], xlabel="$x_1/l_c$", ylabel=r"$\mu/(\Omega G)$", xlog=False)
    _finish(ax[3], xlabel=r"$\delta/l_c$", ylabel=r"$\sigma_c/G$ ($=\sigma_c/(k l_c)$)", xlog=False)
    fig.suptitle(rf"Fig. 16: the permeable zone at $\Gamma_{{ss}} = 10^{{-4}}\,Gh$, {LC_TEXT}", fontsize=9)
    return fig


def figure_17(ctx):
    """Crack-tip model K_I/K_e vs nu, plane stress and plane strain, with (6.2)."""
    nus = figure_data.fig17_nu(ctx)
    fig, ax = _figure()
    x = np.linspace(0, 0.5, 50)
    for cond, line in (("stress", 2 * (1 + x) / 3), ("strain", 1 / (2 * (1 - x)))):
        rows = figure_data.point_rows(ctx, figure_data.tip_model_problems(nus, cond))
        _draw(ctx, ax[0], nus, figure_data.column(rows, "KI_over_Ke"), "o", label=f"crack-tip model, plane {cond}",
              flagged=figure_data.flagged_rows(rows))
        ax[0].plot(x, line, "k--" if cond == "stress" else "k:",
                   label=r"$2(1+\nu)/3$ (6.2)" if cond == "stress" else r"$1/(2(1-\nu))$")
    _finish(ax[0], xlabel=r"$\nu$", ylabel="$K_I/K_e$", xlog=False)
    ax[0].set_title("Fig. 17: crack-tip model, fast limit", fontsize=9)
    return fig


def figure_sheet(ctx):
    """Beyond the paper: does plane stress hold?  (a, b) J*/J_e of the 3D sheet (thickness mean:
    solid; mid-plane: dotted) vs Pe for each t/h, beside the plane-stress strip at the same Pe and
    the plane-strain strip at the matched Pe/(2(1-nu)), immersed and not-immersed faces; (c, d)
    the fraction f of the way from plane stress to plane strain vs t/l_ss = Pe t/h."""
    return draw_sheet_map(ctx, figure_data.sheet_rows(ctx))


def draw_sheet_map(ctx, rows):
    """The figure of :func:`figure_sheet` from its rows (:func:`ngcrack.studies.figures.sheet_rows`
    or rows like them, e.g. with the far end of benchmarks/sheet_large.py)."""
    import matplotlib as mpl

    fig, ax = _figure(2, 2, size=(10.0, 7.4))
    thicknesses = sorted({r["thickness"] for r in rows})
    colours = mpl.colormaps["viridis"](np.linspace(0.0, 0.85, max(len(thicknesses), 2)))
    for i, faces in enumerate(FACES):
        mine = [r for r in rows if r["faces"] == faces]
        if not mine:
            continue
        pes = sorted({r["Pe"] for r in mine})
        strips = {r["Pe"]: r for r in mine}
        _draw(ctx, ax[i], pes, [strips[p]["J_plane_stress"] for p in pes], "k-", label="plane-stress strip")
        _draw(ctx, ax[i], pes, [strips[p]["J_plane_strain"] for p in pes], "k--",
              label=r"plane-strain strip at Pe$/(2(1-\nu))$")
        for colour, t in zip(colours, thicknesses):
            sel = sorted((r for r in mine if r["thickness"] == t), key=lambda r: r["Pe"])
            if not sel:
                continue
            x = [r["Pe"] for r in sel]
            flagged = [r["flagged"] for r in sel]
            _draw(ctx, ax[i], x, [r["J_over_Je"] for r in sel], "o-", color=colour, ms=4, label=f"$t/h = {t:g}$",
                  flagged=flagged)
            _draw(ctx, ax[i], x, [r["J_mid_over_Je"] for r in sel], "o:", color=colour, ms=2, flagged=flagged)
            _draw(ctx, ax[2 + i], [r["t_over_lss"] for r in sel], [r["f_mean"] for r in sel], "o-", color=colour,
                  ms=4, label=f"$t/h = {t:g}$", flagged=flagged)
            _draw(ctx, ax[2 + i], [r["t_over_lss"] for r in sel], [r["f_mid"] for r in sel], "o:", color=colour,
                  ms=2, flagged=flagged)
        _finish(ax[i], xlabel="Pe", ylabel="$J^*/J_e$")
        ax[i].set_title(f"({'ab'[i]}) {faces} faces, {NU_TEXT}; solid: thickness mean, dotted: mid-plane",
                        fontsize=8)
        ax[2 + i].axhline(0.0, color="k", lw=0.8)
        ax[2 + i].axhline(1.0, color="k", lw=0.8, ls="--")
        _finish(ax[2 + i], xlabel="$t/l_{ss} = $ Pe $t/h$",
                ylabel=r"$f = (J^* - J^*_\sigma)/(J^*_\varepsilon - J^*_\sigma)$")
        ax[2 + i].set_title(f"({'cd'[i]}) {faces}: 0 plane stress, 1 plane strain (interior)", fontsize=8)
    from matplotlib.ticker import NullFormatter

    for a in ax:  # a panel spanning less than a decade labels its minor ticks: they overlap
        a.xaxis.set_minor_formatter(NullFormatter())
    fig.suptitle("The 3D sheet: when is plane stress right? (beyond the paper)", fontsize=10)
    return fig


FIGURES = {n: globals()[f"figure_{n}"] for n in range(3, 18)}
"""Figure number -> function of a :class:`FigureContext` returning a matplotlib Figure."""
EXTRA_FIGURES = {"sheet": figure_sheet}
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
