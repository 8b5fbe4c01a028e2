"""The paper's Figs. 3-11 (the strip without a cohesive zone, then with one at eps_inf = 1e-3,
l_c/h = 1e-5, and the crack-tip model against it), each a function of a
:class:`~ngcrack.studies.figures.FigureContext` returning a matplotlib Figure; the points come
from :mod:`ngcrack.studies.figures`, the drawing from :mod:`ngcrack.plotting.drawing`."""

from __future__ import annotations

import math

import numpy as np

from ..physics import asymptotics as asy
from ..physics.limits import closed_form
from ..studies import figures as figure_data
from ..studies.figures import EPS, FACES, K_E, LC, NU
from .drawing import EPS_TEXT, LC_TEXT, MARKERS, NU_TEXT, draw, draw_limits, finish, new_figure

__all__ = ["figure_3", "figure_4", "figure_5", "figure_6", "figure_7", "figure_8", "figure_9", "figure_10", "figure_11"]


# -- Figs. 3-6: no cohesive zone ----------------------------------------------------------
def figure_3(ctx):
    """Crack-tip parameters K_I, T, kappa (immersed), mu_tip (not immersed) vs Pe."""
    pe = figure_data.fig3_pe(ctx)
    fig, ax = new_figure(2, 2)
    left_out: dict[int, int] = {}  # panel: points of NaN left out
    for faces in FACES:
        results = figure_data.live_results(ctx, figure_data.strip_problems(pe, faces))
        flagged = np.array([figure_data.flags_values(r.flags) for r in results])
        style = MARKERS[faces]
        ki, ki_err = figure_data.tip_column(results, "KI_norm")
        if np.all(np.isnan(ki_err)):  # K_I from J* (4.9): dK/K = dJ/(2J) where J_error exists
            j_err = np.array([math.nan if r.J_error is None else r.J_error for r in results])
            ki_err = ki * j_err / (2 * np.array([r.J_over_Je for r in results]))
        draw(ctx, ax[0], pe, ki, style, ms=3, label=f"{faces} ($J^*$)", yerr=ki_err, flagged=flagged)
        ko, ko_err = figure_data.tip_column(results, "KI_opening_norm")
        draw(ctx, ax[0], pe, ko, "x", ms=4, label=f"{faces} (opening)", yerr=ko_err, flagged=flagged)
        panels = [(1, "T_norm")] + [(2, "kappa")] * (faces == "immersed") + [(3, "mu_tip_norm")] * (faces != "immersed")
        for k, key in panels:
            v, e = figure_data.tip_column(results, key)
            draw(ctx, ax[k], pe, v, style, ms=3, label=faces, yerr=e, flagged=flagged)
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
    finish(ax[0], xlabel="Pe", ylabel=r"$K_I/(G\varepsilon_\infty\sqrt{h})$")
    finish(ax[1], xlabel="Pe", ylabel=r"$T/(G\varepsilon_\infty)$")
    finish(ax[2], xlabel="Pe", ylabel=r"$\kappa$ (immersed)")
    finish(ax[3], xlabel="Pe", ylabel=r"$\mu_{tip}/(\Omega G\varepsilon_\infty)$ (not immersed)")
    fig.suptitle(f"Fig. 3: crack-tip parameters, {NU_TEXT} (unresolved fits left out)", fontsize=9)
    return fig


def figure_4(ctx):
    """mu ahead of the tip for Pe > 1 with the elastic K-field (6.1); rescaled by l_ss."""
    pe = figure_data.fig4_pe(ctx)
    rows = figure_data.profile_rows(ctx, pe)
    fig, ax = new_figure(1, 2, size=(9.0, 3.6))
    for p, row in zip(pe, rows):
        if row.get("result") is None:
            continue
        keep, pr = figure_data.ahead(row["result"])
        x, mu = pr.x1[keep], -pr.mu[keep]
        draw(ctx, ax[0], x, mu, "-", label=f"Pe = {p:g}")
        draw(ctx, ax[1], x * p, mu / (K_E * math.sqrt(p)), "-", label=f"Pe = {p:g}")
    x = np.geomspace(1e-6, 1e2, 50)
    ax[0].plot(x, -asy.elastic_chemical_potential(x, 0.0, K_e=K_E), "k--", label="K-field (6.1)")
    ax[0].axhline(2.0, color="k", ls=":", label=r"$-\mu_\infty$")
    xs = np.geomspace(1e-3, 1e4, 50)
    ax[1].plot(xs, -asy.elastic_chemical_potential(xs, 0.0, K_e=1.0), "k--", label="K-field (6.1)")
    xt = np.geomspace(1e-6, 1e2, 50)  # (4.7), kappa = 3, K_I = (2/3)(1 + nu) K_e (6.2), in l_ss
    ax[1].plot(xt, -asy.chemical_potential(xt, 0.0, K=closed_form("KI_tip_model", NU), kappa=3.0, mu_tip=0.0,
                                           peclet=1.0, poisson_ratio=NU), "k:",
               label=r"tip field (4.7), $\kappa = 3$, (6.2)")
    finish(ax[0], xlabel="$x_1/h$", ylabel=r"$-\mu/(\Omega G\varepsilon_\infty)$", ylog=True)
    finish(ax[1], xlabel=r"$x_1/l_{ss}$", ylabel=r"$-\mu\sqrt{l_{ss}}/(\Omega K_e)$", ylog=True)
    fig.suptitle("Fig. 4: chemical potential ahead of the tip, immersed, Pe > 1 "
                 "(from the innermost tip element on)", fontsize=9)
    return fig


def figure_5(ctx):
    """mu and sigma22 ahead of the tip for Pe <= 1 against the 1D model (C.1), (C.2)."""
    pe = figure_data.fig5_pe(ctx)
    fig, ax = new_figure(1, 2, size=(9.0, 3.6))
    for faces in FACES:
        rows = figure_data.profile_rows(ctx, pe, faces)
        for k, (p, row) in enumerate(zip(pe, rows)):
            if row.get("result") is None:
                continue
            keep, pr = figure_data.ahead(row["result"])
            color = f"C{k}"
            ls = "-" if faces == "immersed" else "--"
            draw(ctx, ax[0], pr.x1[keep], -pr.mu[keep], ls, color=color, label=f"Pe = {p:g}, {faces}")
            draw(ctx, ax[1], pr.x1[keep], pr.sigma22[keep], ls, color=color, label=f"Pe = {p:g}, {faces}")
    for k, p in enumerate(pe):
        x = np.geomspace(0.1, 40 * max(1, 1 / p), 60)
        ax[0].plot(x, -asy.slow_chemical_potential(x, peclet=p, poisson_ratio=NU), "k:", lw=1.5,
                   label="1D model (C.1)" if k == 0 else None)
        ax[1].plot(x, asy.slow_opening_stress(x, peclet=p, poisson_ratio=NU), "k:", lw=1.5,
                   label="1D model (C.2)" if k == 0 else None)
    for a in ax:
        a.axvline(1.0, color="grey", lw=0.8)
    finish(ax[0], xlabel="$x_1/h$", ylabel=r"$-\mu/(\Omega G\varepsilon_\infty)$", ylog=True)
    ax[0].set_ylim(1e-4, 4)
    ax[1].set_ylim(1, 1e3)
    finish(ax[1], xlabel="$x_1/h$", ylabel=r"$\sigma_{22}/(G\varepsilon_\infty)$", ylog=True)
    fig.suptitle(r"Fig. 5: ahead of the tip for Pe $\leq$ 1 (from the innermost tip element on) "
                 "and the 1D model (dotted)", fontsize=9)
    return fig


def figure_6(ctx):
    """J*/J_e vs Pe without a cohesive zone, both face cases, both limits."""
    fig, ax = new_figure()
    for faces, points in figure_data.fig6_points(ctx).items():
        rows = figure_data.point_rows(ctx, points)
        draw(ctx, ax[0], [p.peclet for p in points], figure_data.column(rows, "J_over_Je"), MARKERS[faces], ms=3,
              label=faces, yerr=figure_data.column(rows, "J_error"), flagged=figure_data.flagged_rows(rows))
    draw_limits(ax[0])
    finish(ax[0], xlabel="Pe", ylabel="$J^*/J_e$")
    ax[0].set_title(f"Fig. 6: no cohesive zone, {NU_TEXT}", fontsize=9)
    return fig


# -- Figs. 7-11: the cohesive zone at eps = 1e-3, l_c/h = 1e-5 ---------------------------
def figure_7(ctx):
    """Angular distributions at r/h = 1e-3 and 1e-6 (Pe = 10, immersed, zone), with (4.1), (4.6)."""
    result = figure_data.fig7_result(ctx)
    fig, ax = new_figure(1, 4, size=(15, 3.4))
    names = [("sigma11", r"$\sigma_{11}/G$"), ("sigma22", r"$\sigma_{22}/G$"), ("sigma12", r"$\sigma_{12}/G$"),
             ("c", r"$\Omega(c-c_0)$")]
    for af in result.tipfields.angular:
        scale = math.sqrt(af.r)  # r^(1/2) times the field: O(1) near the tip
        deg = np.degrees(af.theta)
        for a, (name, label) in zip(ax, names):
            draw(ctx, a, deg, af.values[name] * scale, "-", label=f"$r/h = {af.r:g}$")
            if af.r >= 1e-4:
                a.plot(deg, af.asymptotic[name] * scale, "k--", label=f"asymptotic, $r/h = {af.r:g}$")
            finish(a, xlabel=r"$\theta$ (deg)", ylabel=label + r"$\cdot\sqrt{r/h}/\varepsilon_\infty$", xlog=False)
    fig.suptitle(f"Fig. 7: angular fields, immersed, Pe = 10, {EPS_TEXT}, {LC_TEXT} "
                 "(stresses / G)", fontsize=9)
    return fig


def figure_8(ctx):
    """Opening, sigma22, mu along x2 = 0 with the zone (Pe = 10, immersed)."""
    row = figure_data.zone_rows(ctx, [figure_data.PE_FIGS_7_8])[0]
    fig, ax = new_figure(2, 2)
    if row.get("result") is not None:
        pr = row["result"].profiles
        near = np.abs(pr.x1) <= 20 * LC
        behind, ahead = pr.x1 < 0, pr.x1 > 0
        draw(ctx, ax[0], pr.x1[near] / LC, pr.opening[near] * EPS / LC, "-", label="numerical")
        K = math.sqrt(4 * row["J_over_Je"] * asy.e_tilde(NU))  # K_I/(G eps sqrt h) by (4.9)
        r = -pr.x1[behind]
        draw(ctx, ax[1], r, pr.opening[behind], "-", label="numerical")
        ax[1].plot(r, 2 * asy.opening(r, K=K, poisson_ratio=NU), "k--", label=r"(4.5), $K_I$ from $J^*$")
        face = pr.x1[near & behind]
        ax[0].plot(face / LC, 2 * asy.opening(-face, K=K, poisson_ratio=NU) * EPS / LC, "k--", label="(4.5)")
        draw(ctx, ax[2], pr.x1[ahead], pr.sigma22[ahead], "-", label="numerical")
        ax[2].plot(pr.x1[ahead], K / np.sqrt(2 * math.pi * pr.x1[ahead]), "k--", label=r"$K_I/\sqrt{2\pi r}$")
        draw(ctx, ax[3], pr.x1[ahead], -pr.mu[ahead], "-", label="numerical")
    for a in ax[1:]:
        a.axvline(LC, color="grey", ls=":")
        a.axvline(0.1, color="grey", ls="-.")
    finish(ax[0], xlabel="$x_1/l_c$", ylabel=r"$\delta/l_c$", xlog=False)
    finish(ax[1], xlabel="$-x_1/h$", ylabel=r"$\delta/(h\varepsilon_\infty)$", ylog=True)
    finish(ax[2], xlabel="$x_1/h$", ylabel=r"$\sigma_{22}/(G\varepsilon_\infty)$", ylog=True)
    finish(ax[3], xlabel="$x_1/h$", ylabel=r"$-\mu/(\Omega G\varepsilon_\infty)$", ylog=True)
    fig.suptitle(f"Fig. 8: along $x_2 = 0$, immersed, Pe = 10, {EPS_TEXT}, {LC_TEXT} "
                 r"(dotted: $l_c$, dash-dot: $l_{ss}$)", fontsize=9)
    return fig


def figure_9(ctx):
    """J*/J_e vs Pe with the cohesive zone, both faces, and the no-zone limits."""
    pe = figure_data.fig9_pe(ctx)
    fig, ax = new_figure()
    for faces in FACES:
        rows = figure_data.zone_rows(ctx, pe, faces, results=False)
        draw(ctx, ax[0], pe, figure_data.column(rows, "J_over_Je"), MARKERS[faces], ms=3, label=faces,
              yerr=figure_data.column(rows, "J_error"), flagged=figure_data.flagged_rows(rows))
    draw_limits(ax[0])
    ax[0].axhline(1.0, color="grey", lw=0.8)
    finish(ax[0], xlabel="Pe", ylabel="$J^*/J_e$")
    ax[0].set_title(f"Fig. 9: cohesive zone, {EPS_TEXT}, {LC_TEXT}", fontsize=9)
    return fig


def figure_10(ctx):
    """(a) crack-tip model J*/J_e vs l_c/l_ss; (b) with the strip of Fig. 9 up to Pe = 1e10."""
    points = figure_data.tip_zone_points(ctx)
    rows = figure_data.point_rows(ctx, points)
    x = np.array([p.lc_over_lss for p in points])
    J, J_err = figure_data.column(rows, "J_over_Je"), figure_data.column(rows, "J_error")
    flagged = figure_data.flagged_rows(rows)
    fig, ax = new_figure(1, 2, size=(9.0, 3.6))
    draw(ctx, ax[0], x, J, "o-", ms=3, label=r"crack-tip model, $K_e/(G\sqrt{l_c}) = 1.095$", yerr=J_err,
          flagged=flagged)
    ax[0].axhline(closed_form("J_fast", NU), ls="--", color="k", label="fast limit (no zone)")
    finish(ax[0], xlabel="$l_c/l_{ss}$", ylabel="$J^*/J_e$")
    pe = figure_data.fig9_pe(ctx)
    strip = figure_data.zone_rows(ctx, pe, results=False)
    draw(ctx, ax[1], pe, figure_data.column(strip, "J_over_Je"), "o-", ms=3, label="strip, immersed",
          yerr=figure_data.column(strip, "J_error"), flagged=figure_data.flagged_rows(strip))
    draw(ctx, ax[1], x / LC, J, "s--", ms=3, label="crack-tip model", yerr=J_err, flagged=flagged)
    draw_limits(ax[1])
    finish(ax[1], xlabel="Pe", ylabel="$J^*/J_e$")
    fig.suptitle(rf"Fig. 10: crack-tip model with a permeable zone ({LC_TEXT}: Pe = $10^5\,l_c/l_{{ss}}$)",
                 fontsize=9)
    return fig


def figure_11(ctx):
    """Opening in the zone for increasing Pe at eps = 1e-3, l_c/h = 1e-5, in the paper's
    normalisation delta/(2 h eps_inf) of (6.7) (g at the tip)."""
    pe = figure_data.fig11_pe(ctx)
    fig, ax = new_figure(1, 2)
    for a, faces in zip(ax, FACES):
        for p, row in zip(pe, figure_data.zone_rows(ctx, pe, faces)):
            if row.get("result") is None:
                continue
            pr = row["result"].profiles
            near = (pr.x1 > 0) & (pr.x1 < 20 * LC)  # the zone, from the tip (delta_f) on
            draw(ctx, a, pr.x1[near] / LC, pr.opening[near] / 2, "-", label=f"Pe = {p:g}")
        finish(a, xlabel="$x_1/l_c$", ylabel=r"$\delta/(2h\varepsilon_\infty)$ (6.7)", xlog=False)
        a.set_ylim(bottom=0)
        a.set_title(faces, fontsize=9)
    fig.suptitle(f"Fig. 11: opening in the cohesive zone, {EPS_TEXT}, {LC_TEXT}", fontsize=9)
    return fig
