"""The text summaries of ``ngcrack run``: one per model (:func:`strip_text`, :func:`tip_text`,
:func:`sheet_text`, each ``(result, file written or None) -> str``), the crack-tip fits' lines
(:func:`tip_fits_text`) and what ``--tol`` chose, for the progress line (:func:`tolerance_text`).
"""

from __future__ import annotations

import math

from ..physics.law import k_elastic
from ..physics.limits import closed_form

__all__ = ["strip_text", "tip_text", "sheet_text", "tip_fits_text", "tolerance_text"]


def _cost_line(result) -> str:
    """The last line of every text summary: ndof and the wall time with its parts."""
    parts = ", ".join(f"{k[:-2]} {v:.2f}" for k, v in result.timings.items() if k != "wall_s")
    return f"  ndof {result.ndof}, wall time {result.wall_s:.2f} s ({parts})"


def _joined(lines: list[str], output) -> str:
    """The summary's lines, with the file written, if any."""
    return "\n".join(lines + ([f"  written  : {output}"] if output else []))


def strip_text(result, output) -> str:
    """The text summary of a strip result."""
    p, d = result.problem, result.discretization
    k_e = k_elastic(p.condition)
    slow = closed_form("J_slow", p.poisson_ratio, p.condition)
    fast = closed_form("J_fast", p.poisson_ratio, p.condition)
    k_slow = closed_form("KI_slow", p.poisson_ratio, p.condition) / k_e
    k_fast = closed_form("KI_fast", p.poisson_ratio, p.condition) / k_e
    lines = [
        f"ngcrack {p.model}: plane {p.condition}, {p.faces} faces, Pe = {p.peclet:g}, "
        f"nu = {p.poisson_ratio:g}, eps_inf = {p.applied_strain:g}, order {d.order}",
        f"  J*/J_e   = {result.J_over_Je:.6f}   (path dependence: spread over {len(result.J_domains)} domains "
        f"{result.J_spread:.1e}, not an error bar)",
        f"  K_I/K_e  = {result.KI_over_Ke:.6f}",
    ]
    if result.delta_tip_norm is not None:
        lines += [
            f"  zone     : {p.zone}, l_c/h = {p.cohesive_length:g}; delta_f/(h eps_inf) = "
            f"{result.delta_tip_norm:.6f} (g = delta_f/(2 h eps_inf) = {result.g:.6f}, (6.7)); "
            f"J* from the tip opening, domain J*/J_e = "
            f"{result.J_domain_over_Je:.6f}; Newton iterations {result.newton_iterations}",
        ]
    lines += [
        f"  limits   : J*/J_e slow {slow:.6f}, fast {fast:.6f};  "
        f"K_I/K_e slow {k_slow:.6f}, fast {k_fast:.6f}  (closed form)",
        _cost_line(result),
    ]
    return _joined(lines, output)


def tip_text(result, output) -> str:
    """The text summary of a crack-tip model result."""
    p, d = result.problem, result.discretization
    if p.cohesive:
        return _tip_zone_text(result, output)
    exact = closed_form("KI_tip_model", p.poisson_ratio, p.condition)
    lines = [
        f"ngcrack tip: plane {p.condition}, immersed faces, nu = {p.poisson_ratio:g}, "
        f"R = {d.radius:g} l_ss, order {d.order}",
        f"  J*/J_e   = {result.J_over_Je:.6f}   (path dependence: spread over {len(result.J_domains)} domains "
        f"{result.J_spread:.1e}; J_e = K_e^2/E~ undrained)",
        f"  K_I/K_e  = {result.KI_over_Ke:.6f}   (closed form {exact:.6f}, (6.2), (B.3))",
        _cost_line(result),
    ]
    return _joined(lines, output)


def _tip_zone_text(result, output) -> str:
    p, d = result.problem, result.discretization
    lines = [
        f"ngcrack tip: plane {p.condition}, immersed faces, permeable zone, l_c/l_ss = "
        f"{p.lc_over_lss:g}, K_e/(G sqrt(l_c)) = {p.stress_intensity:g}, nu = {p.poisson_ratio:g}, "
        f"R = {d.radius:g} max(l_c, l_ss), order {d.order}",
        f"  J*/J_e   = {result.J_over_Je:.6f}   (from the tip opening (5.8); domain J*/J_e = "
        f"{result.J_domain_over_Je:.6f}, path dependence {result.J_spread:.1e}; J_e = K_e^2/E~ undrained)",
        f"  K_I/K_e  = {result.KI_over_Ke:.6f};  delta_f/(K_e sqrt(l_c)/G) = "
        f"{result.delta_tip_norm:.6f};  Newton iterations {result.newton_iterations}",
        _cost_line(result),
    ]
    return _joined(lines, output)


def _sheet_value(value: float | None, error: float | None) -> str:
    return "unresolved" if value is None else f"{value:.5f} +- {error:.1e}"


def sheet_text(result, output) -> str:
    """The text summary of a sheet result (its lines: :func:`ngcrack.cli.sheet.text_lines`)."""
    from .sheet import text_lines

    return _joined(text_lines(result, _cost_line(result)), output)


def _with_bar(fit, fmt: str) -> str:
    """``value +- error`` of a crack-tip fit, or ``unresolved``: never a bare number."""
    if not fit.resolved:
        return "unresolved"
    bar = f" +- {fit.error:.1e}" if math.isfinite(fit.error) else " (no error bar)"
    return f"{fit.value:{fmt}}{bar}"


def tip_fits_text(tp, solved: dict | None = None) -> str:
    """The crack-tip lines of the text summary: each parameter ``value +- error`` or
    ``unresolved``, what the fits were solved with, and, once, why a parameter is unresolved."""
    free = (f"kappa = {_with_bar(tp.kappa, '.4f')}" if tp.kappa is not None
            else f"mu_tip/(Omega G eps_inf) = {_with_bar(tp.mu_tip, '+.4f')}")
    KI_bar = f" +- {tp.KI_error:.1e}" if math.isfinite(tp.KI_error) else " (no error bar)"
    lines = [f"  tip      : K_I/(G eps_inf sqrt h) = {tp.KI:.5f}{KI_bar} (J*), "
             f"{_with_bar(tp.KI_opening, '.5f')} (opening); T/(G eps_inf) = {_with_bar(tp.T, '+.4f')} "
             f"({'interaction integral' if tp.T_method == 'interaction' else 'fit'}); {free}; "
             f"Omega c1/eps_inf = {_with_bar(tp.c1, '+.4f')}"]
    if solved is not None:
        lines.append(f"             (fitted on order {solved['order']}, tip graded to {solved['tip_depth']:g} "
                     f"min(h, l_ss), {solved['ndof']} dofs; error bars: the fit's and 3x the change to order "
                     f"{solved['richer_order']}, {solved['richer_tip_depth']:g}; {solved['wall_s']:.2f} s)")
    for name, reason in tp.unresolved_reasons().items():
        lines.append(f"  unresolved: {name}: {reason}")
    return "\n".join(lines)


def tolerance_text(keys: dict) -> str:
    """What ``--tol`` chose, for the progress line."""
    if not keys:
        return ""
    c = keys["tol_choice"]
    if "variant" in c:  # the sheet's choice (ngcrack.models.sheet_choice)
        from .sheet import sheet_choice_text

        return f" (--tol {keys['tol']:g} on the thickness mean: {sheet_choice_text(c)})"
    if c["source"] != "table":
        return f" (--tol {keys['tol']:g}: {c['note']})"
    over = f"; {', '.join(keys['tol_overridden'])} given" if keys["tol_overridden"] else ""
    if not keys["tol_used"]:
        return f" (--tol {keys['tol']:g}: the table's choice not used{over})"
    mesh = "".join(f", {knob} {c[knob]:g}" for knob in ("maxh", "wake_depth") if knob in c)
    return (f" (--tol {keys['tol']:g}: the table's order {c['order']}, wake {c['wake']}, tip_depth "
            f"{c['tip_depth']:g}{mesh} for Pe in [{c['Pe_band'][0]:g}, {c['Pe_band'][1]:g}], measured error "
            f"{c['measured_error']:.1e} at {c['table_tol']:g}{over})")
