"""Where the crack-tip fits look and how sure they are: the fit windows (which annulus around
the tip the mesh resolves and the asymptotic forms hold in), the error-bar rule and the least
squares behind the fits.  Pure numbers, shared by the strip's fits
(:mod:`ngcrack.analysis.tipfits`) and the 3D sheet's K_I(x3) from the opening
(:func:`ngcrack.models.sheet.front_stress_intensity`)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["MESH_CLEARANCE", "ZONE_CLEARANCE", "ASYMPTOTIC_LIMIT", "UNRESOLVED_ABOVE", "WINDOW", "SHIFT",
           "SPREAD_FACTOR", "fit_windows_for", "window_error", "least_squares"]

MESH_CLEARANCE = {"opening": 2.0, "T": 5.0, "c1": 5.0, "mu": 2.5}
"""No fit window starts closer to the tip than this many innermost element sizes s0
(:func:`ngcrack.fem.sampling.tip_element_size`).  The stresses (T, c1) and the opening fitted within
a few s0 of the tip carry the pollution of the singular element (at Pe = 10,
order 5: T = -4.3, -1.49, -1.08, -1.03 on the decades starting at 1, 3, 9, 27 s0); mu
is continuous and converges much faster (kappa 2.948, 2.964, 2.969, 2.970)."""

ASYMPTOTIC_LIMIT = {"opening": 0.1, "T": 0.1, "c1": 0.1, "mu": 0.1}
"""No fit window ends farther from the tip than this times L = min(h, l_ss), where the
o(r/l_ss) corrections of (4.1)-(4.7) set in (mu_tip at Pe = 1e5 on an order-7 mesh
refined to 1e-5 l_ss: 0.396 on the decades starting at 2e-5-2e-4 l_ss, 0.381 at 2e-3,
0.32 at 5e-3, 0.01 at 1.6e-2 l_ss), nor farther than the size ``Discretization.tip_size``
of the elements where the geometric grading starts: beyond it the elements are larger
than r (at Pe = 1e-3, order 5, T fitted on [1e-2, 1e-1] h is -0.95 against -1.20 on a
mesh graded to 1e-5 h)."""

UNRESOLVED_ABOVE = {"opening": 1e-2, "T": 0.2, "c1": 0.1, "kappa": 0.05, "mu_tip": 0.05}
"""A fit whose error bar exceeds this is reported as unresolved (``None`` in JSON, its
name in ``tip_unresolved`` with the reason): relative for the opening's K_I, absolute in the units of
:data:`ngcrack.analysis.tipfits.TIP_NORMALISATION` otherwise."""

WINDOW = 10.0
"""Each fit runs over one decade, r_max = 10 r_min."""
SHIFT = 3.0
"""The neighbouring windows of the error bar are shifted by this factor (one grading layer
of the default tip_factor 0.3)."""

ZONE_CLEARANCE = {"opening": 10.0, "T": 10.0, "c1": 10.0, "mu": 100.0}
"""With a cohesive zone each annulus starts at least this many l_c from the tip.  The
permeable zone draws solvent from the bulk and disturbs mu farther out than the
stresses: at Pe = 10, l_c/h = 1e-5, kappa fitted on [10, 100] l_c is 3.25, on
[30, 300] l_c 3.09, on [100, 1000] l_c 3.02 (2.96 without the zone), and only the last
leaves (4.7) within 0.3 % of mu at r = 100 l_c (Fig. 7; 5.6 % with the first)."""

SPREAD_FACTOR = 2.0
"""The error bar is this times the spread over the neighbouring windows.  The fitted values
drift monotonically as the window moves away from the polluted tip elements, each step
of :data:`SHIFT` smaller than the one before by a ratio q (at Pe = 10, order 5,
windows starting at 3, 9, 27, 81 s0: q = 0.44, 0.69 for c1; 0.14, 0.10 for T): the error
left after the base window, a geometric tail, is q/(1 - q) <= 2 times the last step for
q <= 2/3.  The coverage is checked by ``benchmarks/tip_fit_errors.py`` (README)."""


def fit_windows_for(quantity: str, *, tip_element: float, length: float, tip_size: float,
                    cohesive_length: float | None = None):
    """The fit window and its neighbours for ``quantity`` (a key of :data:`MESH_CLEARANCE`):
    r_lo = :data:`MESH_CLEARANCE` s0 (``tip_element`` = s0), with a cohesive zone also >=
    :data:`ZONE_CLEARANCE` l_c; r_hi = min(:data:`ASYMPTOTIC_LIMIT` ``length``, ``tip_size``).
    Stresses and the opening take [r_hi/10, r_hi] against the decade shifted inward by
    :data:`SHIFT`, mu takes [r_lo, 10 r_lo] against the decade shifted outward.  Returns
    ``(base, others, ok)``, ``ok`` False when the region is narrower than the two windows."""
    lo = MESH_CLEARANCE[quantity] * tip_element
    if cohesive_length is not None:
        lo = max(lo, ZONE_CLEARANCE.get(quantity, 10.0) * cohesive_length)
    hi = min(ASYMPTOTIC_LIMIT[quantity] * length, tip_size)
    span = WINDOW * SHIFT
    if quantity == "mu":
        base = (lo, WINDOW * lo)
        others = [(SHIFT * lo, SHIFT * WINDOW * lo)]
    else:
        base = (hi / WINDOW, hi)
        others = [(hi / span, hi / SHIFT)]
    return base, others, hi >= span * lo * (1 - 1e-12)


def window_error(value: float, neighbours, bound: float, *, ok: bool, limit: float) -> tuple[float, bool]:
    """The error bar of a fit over the base window, ``value``, and whether it is resolved: the bar
    is :data:`SPREAD_FACTOR` times the largest difference to the fits over the neighbouring
    windows or the fit's residual bound (``least_squares``; ignored where not finite), whichever
    is larger; resolved when ``ok`` (the windows fit in the region) and the bar is finite and at
    most ``limit``."""
    spread = max((abs(v - value) for v in neighbours), default=float("inf"))
    error = max(SPREAD_FACTOR * spread, bound if math.isfinite(bound) else 0.0)
    return float(error), bool(ok and math.isfinite(error) and error <= limit)


def least_squares(columns, values, *, bound: bool = False):
    """Least squares of ``values`` on ``columns``: ``(coef, residual)``, the misfit relative to
    |values|; with ``bound`` also the misfit times the pseudo-inverse row of the first
    coefficient (how far the fitted parameter moves were the misfit a data error)."""
    A = np.column_stack(columns)
    pinv = _pseudo_inverse(A)
    coef = pinv @ values
    norm = np.linalg.norm(values)
    misfit = float(np.linalg.norm(values - A @ coef))
    residual = misfit / norm if norm > 0 else 0.0
    if not bound:
        return coef, residual
    return coef, residual, misfit * float(np.linalg.norm(pinv[0]))  # the first coefficient: the parameter


def _pseudo_inverse(A: np.ndarray) -> np.ndarray:
    """The pseudo-inverse of ``A`` from one thin SVD, singular values below max(A.shape) eps
    times the largest dropped (``np.linalg.lstsq``'s cut-off with ``rcond=None``): the least
    squares coefficients and the bound's row in one factorisation, where ``lstsq`` and ``pinv``
    made two (a fit window's columns are a few, its rows tens to hundreds)."""
    u, s, vt = np.linalg.svd(A, full_matrices=False)
    keep = s > max(A.shape) * np.finfo(float).eps * (s[0] if s.size else 0.0)
    return (vt[keep].T / s[keep]) @ u[:, keep].T
