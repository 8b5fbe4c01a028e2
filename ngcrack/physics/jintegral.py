"""The modified J-integral J* (3.6) as a domain integral on CoefficientFunctions.

With a weight q (q = 1 at the tip, q = 0 on and outside the contour C), (3.6) becomes

    J* = int_A ( sigma_ab du_a/dx1 - phi delta_1b ) dq/dx_b dA + int_A q Omega(c - c0) dmu/dx1 dA,

over the upper half model, doubled by symmetry.  The crack face (traction free) and
the ligament (u2 = 0, sigma12 = 0) contribute no boundary terms.  q must be smooth:
a weight whose gradient jumps inside elements costs accuracy (about 1e-3
path dependence for a piecewise-linear q, 1e-6 for q = (1 - r^2/r1^2)^4).
"""

from __future__ import annotations

import math

import ngsolve as ngs
import numpy as np

from .cohesive import cohesive_potential, j_tip, opening, zone_solvent
from .forms import constant, if_pos
from .formulation import Formulation

__all__ = ["weight", "plateau_profile", "plateau_weight", "front_weight", "front_weight_integral", "j_integrand",
           "j_domain", "j_domain_values", "j_domain_table", "j_domains", "zone_j_terms", "tip_energy", "j_star"]


def weight(radius: float, *, dim: int = 2, along=None):
    """q = (1 - r^2/r1^2)^4 inside r < r1 (r in the x1-x2 plane), 0 outside (C3 across r = r1),
    and grad q as a ``dim``-vector.

    On a 3D mesh (``dim`` = 3) the weight is q(x1, x2) b(x3) with ``along`` = (b, db/dx3) of
    :func:`front_weight` (``None``: b = 1, the thickness mean): the domain integral then gives
    int J*(x3) b(x3) dx3 along the front, the q,3 = q b' term included.
    """
    s = 1 - (ngs.x ** 2 + ngs.y ** 2) / radius ** 2
    q = if_pos(s, s ** 4, 0)
    dq = if_pos(s, -8 * s ** 3 / radius ** 2, 0)
    if dim == 2:
        return q, ngs.CF((dq * ngs.x, dq * ngs.y))
    b, db = along if along is not None else (1.0, 0.0)
    return q * b, ngs.CF((dq * ngs.x * b, dq * ngs.y * b, q * db))


def plateau_profile(r, r1: float, r2: float):
    """A J* weight q(r) flat at the tip: 1 for r <= r1, 0 for r >= r2, the C3 smoothstep
    1 - (35 t^4 - 84 t^5 + 70 t^6 - 20 t^7), t = (r - r1)/(r2 - r1), between; returns (q, dq/dr)."""
    t = (r - r1) / (r2 - r1)
    inside = if_pos(t, if_pos(1.0 - t, 1.0, 0.0), 0.0)
    poly = 1.0 - t ** 4 * (35.0 + t * (-84.0 + t * (70.0 - 20.0 * t)))
    dpoly = -t ** 3 * (140.0 + t * (-420.0 + t * (420.0 - 140.0 * t))) / (r2 - r1)
    below = if_pos(t, 0.0, 1.0)
    return below + inside * poly, inside * dpoly


def plateau_weight(r1: float, r2: float):
    """(q, grad q) of :func:`plateau_profile` about the origin: q = 1 over the whole disc r <= r1,
    as a rounded notch needs (its traction-free surface has N1 != 0, and its W~ N1 term counts
    only where q = 1), where :func:`weight` falls from the tip on."""
    x, y = ngs.x, ngs.y
    r = ngs.sqrt(x * x + y * y + 1e-300)
    q, dq = plateau_profile(r, r1, r2)
    return q, ngs.CF((dq * x / r, dq * y / r))


def front_weight(levels, k: int):
    """The hat b_k(x3) of the mesh's x3 ``levels`` z_0 < ... < z_n (1 at z_k, linear to 0 at
    z_(k-1) and z_(k+1), 0 beyond) and db/dx3: the weight along the crack front of a local
    J*(z_k) of a 3D model (:func:`weight`).  Its kinks lie on the element faces of an extruded
    mesh with these levels, so the weight is smooth inside every element (a kink inside an
    element costs accuracy, as for q)."""
    z = ngs.z
    b: ngs.CoefficientFunction = constant(0.0)
    db: ngs.CoefficientFunction = constant(0.0)
    if k > 0:
        lo, at = levels[k - 1], levels[k]
        inside = if_pos(z - lo, if_pos(at - z, 1.0, 0.0), 0.0)
        b, db = b + inside * (z - lo) / (at - lo), db + inside / (at - lo)
    if k < len(levels) - 1:
        at, hi = levels[k], levels[k + 1]
        inside = if_pos(z - at, if_pos(hi - z, 1.0, 0.0), 0.0)
        b, db = b + inside * (hi - z) / (hi - at), db - inside / (hi - at)
    return b, db


def front_weight_integral(levels, k: int) -> float:
    """int b_k dx3 of :func:`front_weight` over the levels: half the two layers at z_k."""
    lo = levels[max(k - 1, 0)]
    hi = levels[min(k + 1, len(levels) - 1)]
    return 0.5 * float(hi - lo)


def j_integrand(formulation: Formulation, state, q, gq):
    """Domain integrand of J* on the half model (before doubling); q and its gradient gq
    (:meth:`~ngcrack.physics.formulation.Formulation.j_integrands` of one weight)."""
    return formulation.j_integrands(state, [(q, gq)])[0]


def j_domain(formulation: Formulation, mesh, state, radius: float, *, order: int, along=None):
    """J* / G over the full crack (twice the half-model integral) with q of radius ``radius``
    (on a 3D mesh: int J*(x3) b(x3) dx3 over the mesh's thickness, ``along`` = b of
    :func:`weight`)."""
    return float(j_domain_values(formulation, mesh, state, (radius,), order=order, along=along)[0])


def j_domain_values(formulation: Formulation, mesh, state, radii, *, order: int, along=None) -> np.ndarray:
    """:func:`j_domain` at each radius of ``radii``, in one pass over the mesh
    (:func:`j_domain_table` with one weight along x3)."""
    return j_domain_table(formulation, mesh, state, radii, [along], order=order)[0]


def j_domain_table(formulation: Formulation, mesh, state, radii, alongs, *, order: int) -> np.ndarray:
    """:func:`j_domain` for each weight along x3 of ``alongs`` (rows; ``None``: b = 1) and each
    radius of ``radii`` (columns), in one pass over the mesh: the integrands as the components of
    one compiled CF, whose strain, stress and free energy are shared (one Integrate instead of one
    a weight)."""
    weights = [weight(r, dim=formulation.dim, along=along) for along in alongs for r in radii]
    # compiled, not the interpreted tree (docs/notes/speed.md, "Cached and compiled expressions")
    values = 2.0 * _integrate_components(formulation.j_integrands(state, weights), mesh, order=order)
    return values.reshape(len(alongs), len(radii))


def _integrate_components(integrands, mesh, *, order: int, **kwargs) -> np.ndarray:
    """The integrals of the scalar CFs ``integrands`` (``kwargs``: Integrate's region)."""
    integrand = integrands[0] if len(integrands) == 1 else ngs.CF(tuple(integrands))
    value = ngs.Integrate(integrand.Compile(), mesh, order=order, **kwargs)
    return np.atleast_1d(np.asarray(value, dtype=float))


def zone_j_terms(zone, cohesive_length, mesh, u2, mu, radii, *, order) -> np.ndarray:
    """Cohesive-zone terms of the domain J* (5.7), (5.9) with the weight q of the bulk terms,
    at each radius of ``radii`` (one pass over the ligament).

    The contour terms at the zone crossing x_c, phi_c(x_c) + int_0^x_c zeta dmu/dx1 dx1
    (permeable) or phi_c(x_c) (impermeable), averaged over x_c with the weight -dq/dx1,
    become int_lig ( -phi_c dq/dx1 + q zeta dmu/dx1 ) dx1, phi_c = k delta^2/2 - mu delta/Omega
    (5.1) (impermeable: k delta^2/2), zeta = delta/Omega (5.3).
    """
    delta = opening(u2)
    potential = cohesive_potential(zone, cohesive_length, delta, mu)
    transport = zone_solvent(delta) * ngs.grad(mu).Trace()[0] if zone == "permeable" else None
    integrands = []
    for radius in radii:
        q, gq = weight(radius)
        integrands.append(-potential * gq[0] if transport is None else -potential * gq[0] + q * transport)
    return _integrate_components(integrands, mesh, order=order, VOL_or_BND=ngs.BND,
                                 definedon=mesh.Boundaries("ligament"))


def j_domains(formulation: Formulation, mesh, state, radii, *, order: int, zone=None,
              cohesive_length=None):
    """J* / G on each domain of radius in ``radii`` (bulk terms, plus the zone terms of
    (5.7)/(5.9) with a cohesive zone), their mean and their spread (max - min)/|mean|."""
    u2, mu = state["u2"], state["mu"]  # u2: the opening's component, normal to the crack plane x2 = 0
    with ngs.TaskManager():
        values = j_domain_values(formulation, mesh, state, radii, order=order)
        if zone:
            values = values + zone_j_terms(zone, cohesive_length, mesh, u2, mu, radii, order=order)
    mean = float(values.mean())
    spread = float((values.max() - values.min()) / abs(mean)) if mean != 0 else math.inf
    return values, mean, spread


def tip_energy(zone: str, cohesive_length: float, state, point) -> tuple[float, float, float]:
    """(J*_tip, delta_f, mu_tip) at the mesh point ``point`` of the crack front (x1 = x2 = 0):
    J*_tip = phi_c(delta_f, mu_tip) (5.8), (5.10) from the opening delta_f = 2 u2 there."""
    delta, mu = opening(state["u2"](point)), state["mu"](point)
    return j_tip(zone, cohesive_length, delta, mu), delta, mu


def j_star(domain_mean: float, *, zone: str | None, cohesive_length: float | None, state=None,
           point=None) -> tuple[float, float | None, float | None]:
    """J* / G of a model, (J*, delta_f, mu_tip): the domain mean (3.6) without a cohesive zone
    (delta_f, mu_tip ``None``), J*_tip from the opening at ``point`` with one (:func:`tip_energy`),
    the domain J* with the zone terms then being its check."""
    if zone is None:
        return domain_mean, None, None
    if cohesive_length is None:
        raise ValueError(f"zone = {zone!r} without a cohesive_length")
    return tip_energy(zone, cohesive_length, state, point)
