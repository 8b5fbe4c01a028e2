"""The toughness figure of ``ngcrack toughness --plot`` and ``ngcrack predict --plot``.

Gamma_ss (6.6) and the apparent toughness J_e = 4 G eps_inf^2 h (3.4; the finite-strain gel's
G h (lam^2 + lam^-2 - 2), with the linear theory's Gamma_ss beside its own) against the crack speed
(in ``speed_unit``, mm/s by default; the Peclet number Pe = adot h / D on the top axis), in
J/m^2, with the error bars the rows carry (``toughness_error``: Lambda's accuracy and the measurement's; J_e's from
``strain_error``, 2 J_e sigma_eps/eps_inf; the speed's from ``speed_error``) and, for a sheet
of given thickness, the 3D sheet's Gamma_3D.  A figure :data:`ngcrack.plotting.style.PAGE_WIDTH`
inches wide.
"""

from __future__ import annotations

import math

from .style import PAGE_WIDTH, RC, quantity, round_log_axis

__all__ = ["plot_toughness"]


def _bars(values):
    """Error bars for matplotlib: ``None`` when no value has one."""
    bars = [0.0 if e is None else float(e) for e in values]
    return bars if any(bars) else None


def plot_toughness(rows, experiment, *, faces: str, predict: bool = False, speed_unit: str = "mm/s"):
    """The figure of ``rows`` (of :func:`ngcrack.studies.toughness.intrinsic_toughness`, or of
    :func:`ngcrack.studies.toughness.predict` with ``predict=True``) for ``experiment``, crack speeds
    in ``speed_unit`` (a speed of :data:`ngcrack.studies.units.UNITS`); returns a matplotlib
    ``Figure`` (not attached to pyplot)."""
    from ..studies.units import UNITS

    if speed_unit not in UNITS["speed"]:
        raise ValueError(f"speed_unit = {speed_unit!r} is not a unit of speed (known: {', '.join(UNITS['speed'])})")
    import matplotlib
    from matplotlib.figure import Figure  # outside pyplot: no backend is switched

    with matplotlib.rc_context(RC):
        fig = Figure(figsize=(PAGE_WIDTH, 3.9), layout="constrained")
        ax = fig.add_subplot()
        speed_mm = 1.0 / UNITS["speed"][speed_unit]  # m/s to the unit drawn
        ordered = sorted(rows, key=lambda r: r["crack_speed"])
        v = [r["crack_speed"] * speed_mm for r in ordered]
        xerr = _bars([None if r.get("speed_error") is None else r["speed_error"] * speed_mm for r in ordered])
        applied = [r["J_e"] for r in ordered]
        applied_err = _bars([None if r.get("strain_error") is None else
                             2 * r["J_e"] * r["strain_error"] / r["applied_strain"] for r in ordered])
        gamma = [r["toughness"] for r in ordered]
        gel = experiment.material.law is not None  # the finite-strain gel: its J_e, the linear theory beside it
        formula = r"G h(\lambda^2 + \lambda^{-2} - 2)" if gel else r"4G\varepsilon_\infty^2 h"
        ax.errorbar(v, applied, yerr=applied_err, xerr=xerr, fmt="s", mfc="white", color="0.35", ls="none",
                    capsize=2, elinewidth=0.8,
                    label=f"apparent toughness $J_e = {formula}$" + (" needed" if predict else ""))
        ax.errorbar(v, gamma, yerr=None if predict else _bars([r.get("toughness_error") for r in ordered]),
                    xerr=xerr, fmt="o-" if predict else "o", color="C0", capsize=2, elinewidth=0.8,
                    label=(r"intrinsic toughness $\Gamma_{ss}$ (given)" if predict else
                           r"intrinsic toughness $\Gamma_{ss} = J_e\Lambda$" + f" (plane {experiment.condition}"
                           + (", finite-strain gel)" if gel else ")")))
        linear = [r for r in ordered if r.get("toughness_linear") is not None]
        if linear and not predict:
            ax.errorbar([r["crack_speed"] * speed_mm for r in linear], [r["toughness_linear"] for r in linear],
                        yerr=_bars([r.get("toughness_linear_error") for r in linear]), fmt="D", mfc="white",
                        color="C2", ls="none", capsize=2, elinewidth=0.8,
                        label=r"$\Gamma_{ss}$ of the linear theory ($J_e = 4G\varepsilon_\infty^2 h$)")
        sheet = [r for r in ordered if r.get("toughness_sheet") is not None]
        if sheet:
            t = experiment.specimen.thickness
            ax.errorbar([r["crack_speed"] * speed_mm for r in sheet], [r["toughness_sheet"] for r in sheet],
                        yerr=_bars([r.get("toughness_sheet_error") for r in sheet]), fmt="^", color="C3",
                        ls="none", capsize=2, elinewidth=0.8,
                        label=rf"intrinsic toughness, 3D sheet of $t$ = {quantity(t, 'm')}")
        ax.set_xscale("log")
        ax.set_yscale("log")
        values = applied + gamma + [r["toughness_sheet"] for r in sheet] + [r["toughness_linear"] for r in linear]
        lo, hi = min(values), max(values)
        span = math.log10(hi / lo) if hi > lo else 0.0
        pad = 10 ** max(0.08, 0.12 * span)
        ax.set_ylim(lo / pad, hi * pad)
        round_log_axis(ax.yaxis, lo / pad, hi * pad)
        vlo, vhi = min(v), max(v)
        vpad = 10 ** max(0.15, 0.08 * math.log10(vhi / vlo) if vhi > vlo else 0.15)
        ax.set_xlim(vlo / vpad, vhi * vpad)
        round_log_axis(ax.xaxis, vlo / vpad, vhi * vpad)
        ax.set_xlabel(f"crack speed ({speed_unit})")
        ax.set_ylabel(r"energy per unit crack area (J/m$^2$)")
        ax.grid(True, which="major", lw=0.4, color="0.85")

        def peclet(s):  # the unit drawn to Pe = adot h/D (3.3), on the arrays matplotlib passes
            return s / speed_mm * experiment.h / experiment.D

        def speed(pe):
            return pe * experiment.D / experiment.h * speed_mm

        top = ax.secondary_xaxis("top", functions=(peclet, speed))
        round_log_axis(top.xaxis, peclet(vlo / vpad), peclet(vhi * vpad), powers=True)
        top.set_xlabel(r"Péclet number Pe = $\dot a h/D$")
        m = experiment.material
        what = "Applied energy release rate needed for steady crack growth" if predict else \
            "Intrinsic toughness from pure-shear tests"
        fig.suptitle(f"{what}\n"
                     f"gel: G = {quantity(m.shear_modulus, 'Pa')}, ν = {m.poisson_ratio:g}, "
                     f"D = {experiment.D:.3g} m²/s (plane {experiment.condition})\n"
                     f"strip: h = {quantity(experiment.h, 'm')} (half the clamp distance), "
                     f"{faces.replace('-', ' ')} crack faces", fontsize=8)
        fig.legend(loc="outside lower center", ncols=2, frameon=False)
    return fig
