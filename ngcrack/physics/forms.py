"""The building blocks of the weak forms of Appendix A as NGSolve symbolic expressions.

The small strain (2.1) and its x1-derivative, the SUPG parameter tau of (A.2) and cached
constants.  The forms themselves are the formulations' (:mod:`ngcrack.physics.formulation`,
the linear laws of :mod:`ngcrack.physics.law`); none assembles anything (the assembly is
:mod:`ngcrack.fem.assembly`).  The cohesive zone's interface terms are in
:mod:`ngcrack.physics.cohesive`.
"""

from __future__ import annotations

import functools

import ngsolve as ngs

__all__ = ["as_cf", "constant", "if_pos", "identity", "IDENTITY", "strain", "strain_gradient_x1", "supg_tau"]

SUPG_POWER = 2  # effective element length L/p**SUPG_POWER in tau (see supg_tau)


def as_cf(value) -> ngs.CoefficientFunction:
    """``value`` as a CoefficientFunction: a number becomes a constant one, made once per value
    in a process (:func:`constant`)."""
    return value if isinstance(value, ngs.CoefficientFunction) else constant(float(value))


@functools.lru_cache(maxsize=256)
def constant(value: float) -> ngs.CoefficientFunction:
    """The constant CoefficientFunction ``value``, cached: a constant is immutable, so one
    object serves every expression tree (the constructor's cost: docs/notes/speed.md, "Cached
    and compiled expressions")."""
    return ngs.CF(value)


def if_pos(condition, positive, otherwise) -> ngs.CoefficientFunction:
    """``ngs.IfPos(condition, positive, otherwise)`` with numbers made constant
    CoefficientFunctions by :func:`as_cf` first (with Python numbers NGSolve converts them in
    every call)."""
    return ngs.IfPos(as_cf(condition), as_cf(positive), as_cf(otherwise))


@functools.cache
def identity(dim: int):
    """delta_ab as a dim x dim CF (one per dim, cached: a solve uses it five times)."""
    return ngs.CF(tuple(1 if a == b else 0 for a in range(dim) for b in range(dim)), dims=(dim, dim))


IDENTITY = identity(2)
"""delta_ab of the plane models."""


def strain(*u):
    """Small strain eps_ab = (u_a,b + u_b,a)/2 (2.1) of the displacement components u_1 ... u_dim
    as a dim x dim CF."""
    dim = len(u)
    g = [ngs.grad(c) for c in u]
    shear = {(a, b): 0.5 * (g[a][b] + g[b][a]) for a in range(dim) for b in range(a + 1, dim)}
    return ngs.CF(tuple(g[a][a] if a == b else shear[min(a, b), max(a, b)]
                        for a in range(dim) for b in range(dim)), dims=(dim, dim))


def strain_gradient_x1(*u):
    """d tr(eps)/dx1 = u_a,a1 (summed) from the element Hessians."""
    out = u[0].Operator("hesse")[0, 0]
    for a in range(1, len(u)):
        out = out + u[a].Operator("hesse")[a, 0]
    return out


def supg_tau(adot: float, streamline_length, smallest_length, order: int):
    """Streamline-upwind parameter (Brooks & Hughes 1982), order-aware.

    tau = h/(2 adot) (coth(Pe_e) - 1/Pe_e), Pe_e = adot h/(2 D), D = 1, with the
    effective length h = L/p^2 of an element of order p and extent L along the
    streamline (x1), as in hp-SUPG analyses (Houston, Schwab & Suli).  For small
    Pe_e the series tau = h^2/12 (1 - Pe_e^2/15) avoids cancellation.

    h = L/p^2 (``SUPG_POWER``) is chosen from benchmarks/archive/results/supg_tau.csv
    (benchmarks/archive/supg_tau.py): both L/p and L/p^2 converge, L/p^2 at a lower order
    (docs/notes/convergence.md, "SUPG's element length").

    tau is capped by the diffusive limit (l/p^2)^2/12 of the element's smallest
    extent l: on the long, thin elements of the stretched far field the streamline
    formula alone weights the transverse part of the residual (M0 d2mu/dx2^2)
    far too much (J*/J_e wrong by 2x at Pe = 1e-3).
    """
    h = streamline_length / order ** SUPG_POWER  # effective element length of an order-p element
    pe = adot * h / 2
    large = h / (2 * adot) * ((ngs.exp(2 * pe) + 1) / (ngs.exp(2 * pe) - 1) - 1 / pe)
    small = h ** 2 / 12 * (1 - pe ** 2 / 15)
    # exp overflows for pe > ~350; coth(pe) = 1 to machine precision beyond 20
    saturated = h / (2 * adot) * (1 - 1 / pe)
    tau = if_pos(pe - 20, saturated, if_pos(pe - 1e-2, large, small))
    cap = (smallest_length / order ** SUPG_POWER) ** 2 / 12
    return if_pos(tau - cap, cap, tau)
