"""Closed-form limits of the model (formulation of Sections 6.1, Appendices B and C).

Declared as data with their origin, so that tests and figures use one source.
"""

from __future__ import annotations

from ..validation import check, check_choice
from .law import e_tilde, j_elastic, stress_intensity

__all__ = ["slow_limit", "fast_limit", "closed_form"]


def _check_inputs(poisson_ratio, condition) -> None:
    """The rule of :class:`ngcrack.StripProblem`: nu in [0, 0.5) (``ValueError`` saying why 0.5
    is refused), condition ``"stress"`` or ``"strain"``."""
    check("poisson_ratio", poisson_ratio)
    check_choice("condition", condition, ("stress", "strain"))


def slow_limit(poisson_ratio: float, condition: str = "stress") -> float:
    """J*/J_e for Pe << 1: 1/(2(1-nu)), both conditions, both face cases (C.3); nu in [0, 0.5)."""
    _check_inputs(poisson_ratio, condition)
    return 1.0 / (2.0 * (1.0 - poisson_ratio))


def fast_limit(poisson_ratio: float, condition: str = "stress") -> float:
    """J*/J_e for Pe >> 1 without a cohesive zone: 2(1+nu)/3 in plane stress (6.2), (B.3);
    1/(2(1-nu)) in plane strain (the ratio of drained to undrained E~); nu in [0, 0.5)."""
    _check_inputs(poisson_ratio, condition)
    if condition == "stress":
        return 2.0 * (1.0 + poisson_ratio) / 3.0
    return 1.0 / (2.0 * (1.0 - poisson_ratio))


def closed_form(quantity: str, poisson_ratio: float = 0.2414, condition: str = "stress") -> float:
    """A named closed-form value: ``"J_slow"``, ``"J_fast"``, ``"KI_slow"``, ``"KI_fast"``
    (K_I / (G eps_inf sqrt h), (C.4) and Section 6.1) or ``"KI_tip_model"`` (K_I/K_e, (6.2)).
    ``poisson_ratio`` in [0, 0.5) and ``condition`` as in :class:`ngcrack.StripProblem`
    (``ValueError`` otherwise, with its message)."""
    _check_inputs(poisson_ratio, condition)
    nu = poisson_ratio
    E = e_tilde(nu, condition)
    J_e = j_elastic(1.0)  # J_e / (G eps_inf^2 h), (3.4)
    table = {
        "J_slow": slow_limit(nu, condition),
        "J_fast": fast_limit(nu, condition),
        # K_I = sqrt(J* E~) (4.9) with J* = (J*/J_e) J_e
        "KI_slow": stress_intensity(J_e * slow_limit(nu, condition), e_tilde=E),
        "KI_fast": stress_intensity(J_e * fast_limit(nu, condition), e_tilde=E),
        "KI_tip_model": fast_limit(nu, condition),
    }
    if quantity not in table:
        raise ValueError(f"quantity = {quantity!r} is not one of {', '.join(map(repr, table))}")
    return table[quantity]
