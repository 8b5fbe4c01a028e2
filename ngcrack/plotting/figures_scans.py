"""The paper's Figs. 12-17 (scans of the applied strain, the cohesive length and the toughness,
the crack-tip model's K_I against nu) and the 3D sheet's figure beyond the paper, each a function
of a :class:`~ngcrack.studies.figures.FigureContext` returning a matplotlib Figure; the points
come from :mod:`ngcrack.studies.figures`, the drawing from :mod:`ngcrack.plotting.drawing`."""

from __future__ import annotations

import math

import numpy as np

from ..physics.limits import fast_limit
from ..studies import figures as figure_data
from ..studies.figures import FACES, GAMMA_SS, LC
from .drawing import EPS_TEXT, LC_TEXT, NU_TEXT, draw, finish, new_figure

__all__ = ["figure_12", "figure_13", "figure_14", "figure_15", "figure_16", "figure_17", "figure_sheet",
           "draw_sheet_map"]


# -- Figs. 12-17: strain, cohesive length, toughness, the crack-tip model ------------------
def figure_12(ctx):
    """J*/J_e vs eps_inf (immersed, l_c/h = 1e-5) at several Pe."""
    strains = figure_data.fig12_strains(ctx)
    fig, ax = new_figure()
    for p in figure_data.fig12_pe(ctx):
        rows = figure_data.point_rows(ctx, [figure_data.zone_problem(p, strain=e) for e in strains])
        draw(ctx, ax[0], strains, figure_data.column(rows, "J_over_Je"), "o-", ms=3, label=f"Pe = {p:g}",
              yerr=figure_data.column(rows, "J_error"), flagged=figure_data.flagged_rows(rows))
    finish(ax[0], xlabel=r"$\varepsilon_\infty$", ylabel="$J^*/J_e$")
    ax[0].set_title(f"Fig. 12: immersed, {LC_TEXT}", fontsize=9)
    return fig


def figure_13(ctx):
    """J*/J_e vs l_c/h both faces, with J_a/J_e = 1/(1 + 2 l_c/h)."""
    lcs, pes, curves = figure_data.lc_rows(ctx)
    fig, ax = new_figure(1, 2, size=(9.0, 3.6))
    x = np.geomspace(min(lcs), max(lcs), 60)
    for a, faces in zip(ax, FACES):
        for p in pes:
            rows = curves[faces, p]
            draw(ctx, a, lcs, figure_data.column(rows, "J_over_Je"), "o-", ms=3, label=f"Pe = {p:g}",
                  yerr=figure_data.column(rows, "J_error"), flagged=figure_data.flagged_rows(rows))
        a.plot(x, 1 / (1 + 2 * x), "k--", label="$J_a/J_e = 1/(1+2l_c/h)$")
        finish(a, xlabel="$l_c/h$", ylabel="$J^*/J_e$")
        a.set_title(faces, fontsize=9)
    fig.suptitle(f"Fig. 13: {EPS_TEXT}, {NU_TEXT}", fontsize=9)
    return fig


def figure_14(ctx):
    """g = delta_f/(2 h eps_inf) of (6.7) vs l_c/h, both faces."""
    lcs, pes, curves = figure_data.lc_rows(ctx)
    fig, ax = new_figure(1, 2, size=(9.0, 3.6))
    for a, faces in zip(ax, FACES):
        for p in pes:
            rows = curves[faces, p]
            draw(ctx, a, lcs, figure_data.g_column(rows), "o-", ms=3, label=f"Pe = {p:g}",
                  flagged=figure_data.flagged_rows(rows))
        finish(a, xlabel="$l_c/h$", ylabel=r"$g = \delta_f/(2h\varepsilon_\infty)$ (6.7)", ylog=True)
        a.set_title(faces, fontsize=9)
    fig.suptitle(f"Fig. 14: crack-tip opening, {EPS_TEXT}, {NU_TEXT}", fontsize=9)
    return fig


def figure_15(ctx):
    """(a) J*_tip vs eps_inf at several Pe; (b) J_e needed for Gamma_ss = 1e-4 G h vs Pe."""
    curves = figure_data.toughness_strains(ctx)
    fig, ax = new_figure(1, 2, size=(9.0, 3.6))
    for p, (strains, jtip, _, flagged, jtip_err) in curves.items():
        draw(ctx, ax[0], strains, jtip, "o-", ms=3, label=f"Pe = {p:g}", flagged=flagged, yerr=jtip_err)
    ax[0].axhline(GAMMA_SS, color="k", ls=":", label=r"$\Gamma_{ss} = 10^{-4}Gh$")
    finish(ax[0], xlabel=r"$\varepsilon_\infty$", ylabel="$J^*_{tip}/(Gh)$", ylog=True)
    pe = np.array(list(curves))
    e_ss = np.array([curves[p][2] for p in pe])
    e_flag = [figure_data.e_ss_flagged(curves[p][0], curves[p][2], curves[p][3]) for p in pe]
    draw(ctx, ax[1], pe, 4 * e_ss ** 2, "o-", ms=3, label="immersed, $l_c/h = 10^{-5}$", flagged=e_flag)
    ax[1].axhline(GAMMA_SS, color="k", ls=":", label=r"$J_e = \Gamma_{ss}$")
    finish(ax[1], xlabel="Pe", ylabel="$J_e/(Gh)$", ylog=True)
    fig.suptitle(f"Fig. 15: immersed, {LC_TEXT}", fontsize=9)
    return fig


def figure_16(ctx):
    """Opening, traction, mu in the zone and the traction-separation curves at Gamma_ss = 1e-4 G h."""
    from ..api import traction_separation

    curves = figure_data.toughness_strains(ctx)
    wanted = figure_data.fig16_pe(ctx)
    fig, ax = new_figure(2, 2)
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
        draw(ctx, ax[0], pr.x1[zone] / LC, pr.opening[zone] * e_ss / LC, "-", label=label)
        draw(ctx, ax[1], pr.x1[zone] / LC, pr.traction[zone] * e_ss, "-", label=label)
        draw(ctx, ax[2], pr.x1[zone] / LC, pr.mu[zone] * e_ss, "-", label=label)
        delta, sigma = traction_separation(res)
        draw(ctx, ax[3], delta * e_ss / LC, sigma * e_ss, "-", label=label)
    d = np.linspace(0, ax[3].get_xlim()[1], 20)
    ax[3].plot(d, d, "k:", label=r"$\sigma = k\delta$")
    finish(ax[0], xlabel="$x_1/l_c$", ylabel=r"$\delta/l_c$", xlog=False)
    finish(ax[1], xlabel="$x_1/l_c$", ylabel=r"$\sigma_c/G$", xlog=False)
    finish(ax[2], xlabel="$x_1/l_c$", ylabel=r"$\mu/(\Omega G)$", xlog=False)
    finish(ax[3], xlabel=r"$\delta/l_c$", ylabel=r"$\sigma_c/G$ ($=\sigma_c/(k l_c)$)", xlog=False)
    fig.suptitle(rf"Fig. 16: the permeable zone at $\Gamma_{{ss}} = 10^{{-4}}\,Gh$, {LC_TEXT}", fontsize=9)
    return fig


def figure_17(ctx):
    """Crack-tip model K_I/K_e vs nu, plane stress and plane strain, with (6.2)."""
    nus = figure_data.fig17_nu(ctx)
    fig, ax = new_figure()
    x = np.linspace(0, 0.5, 51)[:-1]  # nu < 1/2
    for cond, line in ((c, np.array([fast_limit(float(v), c) for v in x])) for c in ("stress", "strain")):  # (6.2)
        rows = figure_data.point_rows(ctx, figure_data.tip_model_problems(nus, cond))
        draw(ctx, ax[0], nus, figure_data.column(rows, "KI_over_Ke"), "o", label=f"crack-tip model, plane {cond}",
              flagged=figure_data.flagged_rows(rows))
        ax[0].plot(x, line, "k--" if cond == "stress" else "k:",
                   label=r"$2(1+\nu)/3$ (6.2)" if cond == "stress" else r"$1/(2(1-\nu))$")
    finish(ax[0], xlabel=r"$\nu$", ylabel="$K_I/K_e$", xlog=False)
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

    fig, ax = new_figure(2, 2, size=(10.0, 7.4))
    thicknesses = sorted({r["thickness"] for r in rows})
    colours = mpl.colormaps["viridis"](np.linspace(0.0, 0.85, max(len(thicknesses), 2)))
    for i, faces in enumerate(FACES):
        mine = [r for r in rows if r["faces"] == faces]
        if not mine:
            continue
        pes = sorted({r["Pe"] for r in mine})
        strips = {r["Pe"]: r for r in mine}
        draw(ctx, ax[i], pes, [strips[p]["J_plane_stress"] for p in pes], "k-", label="plane-stress strip")
        draw(ctx, ax[i], pes, [strips[p]["J_plane_strain"] for p in pes], "k--",
              label=r"plane-strain strip at Pe$/(2(1-\nu))$")
        for colour, t in zip(colours, thicknesses):
            sel = sorted((r for r in mine if r["thickness"] == t), key=lambda r: r["Pe"])
            if not sel:
                continue
            x = [r["Pe"] for r in sel]
            flagged = [r["flagged"] for r in sel]
            draw(ctx, ax[i], x, [r["J_over_Je"] for r in sel], "o-", color=colour, ms=4, label=f"$t/h = {t:g}$",
                  flagged=flagged)
            draw(ctx, ax[i], x, [r["J_mid_over_Je"] for r in sel], "o:", color=colour, ms=2, flagged=flagged)
            draw(ctx, ax[2 + i], [r["t_over_lss"] for r in sel], [r["f_mean"] for r in sel], "o-", color=colour,
                  ms=4, label=f"$t/h = {t:g}$", flagged=flagged)
            draw(ctx, ax[2 + i], [r["t_over_lss"] for r in sel], [r["f_mid"] for r in sel], "o:", color=colour,
                  ms=2, flagged=flagged)
        finish(ax[i], xlabel="Pe", ylabel="$J^*/J_e$")
        ax[i].set_title(f"({'ab'[i]}) {faces} faces, {NU_TEXT}; solid: thickness mean, dotted: mid-plane",
                        fontsize=8)
        ax[2 + i].axhline(0.0, color="k", lw=0.8)
        ax[2 + i].axhline(1.0, color="k", lw=0.8, ls="--")
        finish(ax[2 + i], xlabel="$t/l_{ss} = $ Pe $t/h$",
                ylabel=r"$f = (J^* - J^*_\sigma)/(J^*_\varepsilon - J^*_\sigma)$")
        ax[2 + i].set_title(f"({'cd'[i]}) {faces}: 0 plane stress, 1 plane strain (interior)", fontsize=8)
    from matplotlib.ticker import NullFormatter

    for a in ax:  # a panel spanning less than a decade labels its minor ticks: they overlap
        a.xaxis.set_minor_formatter(NullFormatter())
    fig.suptitle("The 3D sheet: when is plane stress right? (beyond the paper)", fontsize=10)
    return fig
