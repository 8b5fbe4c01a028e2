"""Weak forms of Appendix A as NGSolve symbolic expressions.

Unknowns on the upper half model: displacement (u1, u2) and chemical potential mu,
test functions (v1, v2) and w.  Normalisation G = Omega = D = 1, adot = Pe for the
strip.  Each function returns an integrand (to be multiplied by ``dx``) or a
symbolic form; none assembles anything.
"""

from __future__ import annotations

import ngsolve as ngs

from .law import PoroelasticLaw

__all__ = ["strain", "strain_gradient_x1", "bulk_mechanics", "diffusion_galerkin", "cohesive_traction", "zone_diffusion",
           "supg_tau", "supg_stabilisation"]

IDENTITY = ngs.CF((1, 0, 0, 1), dims=(2, 2))
SUPG_POWER = 2  # effective element length L/p**SUPG_POWER in tau (see supg_tau)


def strain(u1, u2):
    """Small strain eps_ab (2.1) of the in-plane displacement as a 2x2 CF."""
    g1, g2 = ngs.grad(u1), ngs.grad(u2)
    e12 = 0.5 * (g1[1] + g2[0])
    return ngs.CF((g1[0], e12, e12, g2[1]), dims=(2, 2))


def strain_gradient_x1(u1, u2):
    """d(eps11 + eps22)/dx1 = u1,11 + u2,21 from the element Hessians."""
    return u1.Operator("hesse")[0, 0] + u2.Operator("hesse")[1, 0]


def bulk_mechanics(law: PoroelasticLaw, u, mu, v):
    """Integrand of int_A sigma(u, mu) : grad v dA, the first term of (A.1).

    ``u`` and ``v`` are pairs (u1, u2) of scalar trial/test functions.
    """
    sigma = law.stress(strain(*u), mu, IDENTITY)
    return ngs.InnerProduct(sigma, strain(*v))


def diffusion_galerkin(law: PoroelasticLaw, adot: float, u, mu, w):
    """Integrand of int_A ( adot Omega(c - c0) dw/dx1 + M0 grad mu . grad w ) dA, first term of (A.2).

    The advective term is integrated by parts onto dw/dx1 (the conservative form):
    Omega(c - c0) contains div u, which jumps between elements, so the form
    ``-adot dc/dx1 w`` is not conservative and does not converge in the
    not-immersed strip.  The boundary term adot c n1 w vanishes because n1 != 0
    only at x1 = +-a, where mu (hence w) is prescribed.
    """
    c = law.volumetric(strain(*u), mu)
    return adot * c * ngs.grad(w)[0] + law.mobility * ngs.InnerProduct(ngs.grad(mu), ngs.grad(w))


def supg_tau(adot: float, streamline_length, smallest_length, order: int):
    """Streamline-upwind parameter (Brooks & Hughes 1982), order-aware.

    tau = h/(2 adot) (coth(Pe_e) - 1/Pe_e), Pe_e = adot h/(2 D), D = 1, with the
    effective length h = L/p^2 of an element of order p and extent L along the
    streamline (x1), as in hp-SUPG analyses (Houston, Schwab & Suli).  For small
    Pe_e the series tau = h^2/12 (1 - Pe_e^2/15) avoids cancellation.

    Measured (benchmarks/supg_tau.py, results/supg_tau.csv: the default strip at
    orders 4-7 against order 8 on a strip twice as long, Pe = 1e2 and 1e4, both
    faces): with h = L/p, the formulation note's choice, the error at order 4 is
    0.9-2.9e-4 and at order 5 2-7e-5; with h = L/p^2 it is 3-4e-5 at order 4 and
    0.03-1.2e-5 at order 5, and successive orders 5 -> 6 -> 7 move J*/J_e by at
    most 7e-6 (L/p: up to 8e-5).  Both converge; L/p^2 gets there at a lower order.

    tau is capped by the diffusive limit (l/p^2)^2/12 of the element's smallest
    extent l: on the long, thin elements of the stretched far field the streamline
    formula alone weights the transverse part of the residual (M0 d2mu/dx2^2)
    far too much (measured: J*/J_e wrong by 2x at Pe = 1e-3).
    """
    h = streamline_length / order ** SUPG_POWER  # effective element length of an order-p element
    pe = adot * h / 2
    large = h / (2 * adot) * ((ngs.exp(2 * pe) + 1) / (ngs.exp(2 * pe) - 1) - 1 / pe)
    small = h ** 2 / 12 * (1 - pe ** 2 / 15)
    # exp overflows for pe > ~350; coth(pe) = 1 to machine precision beyond 20
    saturated = h / (2 * adot) * (1 - 1 / pe)
    tau = ngs.IfPos(pe - 20, saturated, ngs.IfPos(pe - 1e-2, large, small))
    cap = (smallest_length / order ** SUPG_POWER) ** 2 / 12
    return ngs.IfPos(tau - cap, cap, tau)


def supg_stabilisation(law: PoroelasticLaw, adot: float, u, mu, w, tau):
    """Integrand of sum_e int_e tau R(u, mu) (-adot dw/dx1), the second term of (A.2).

    R = -adot d(Omega c)/dx1 - M0 lap mu is the strong residual of the steady
    diffusion equation (3.1); it vanishes for the exact solution (consistent).
    """
    nu = law.poisson_ratio
    dtr = strain_gradient_x1(*u)
    hess_mu = mu.Operator("hesse")
    dmu = ngs.grad(mu)[0]
    if law.plane_stress:
        dc = (1 - 2 * nu) / (1 - nu) * (dtr + dmu / 2)
    else:
        dc = dtr
    residual = -adot * dc - law.mobility * (hess_mu[0, 0] + hess_mu[1, 1])
    return tau * residual * (-adot * ngs.grad(w)[0])


def cohesive_traction(zone: str, cohesive_length: float, u2, mu, v2):
    """Integrand (on the ligament) of int_lig sigma_c v2 dx1, the second term of (A.1).

    sigma_c = k delta - mu/Omega (5.2) for the permeable zone, k delta for the
    impermeable one, with delta = 2 u2 and k = G/l_c (5.11), G = Omega = 1.
    """
    k = 1.0 / cohesive_length
    sigma_c = 2 * k * u2 - mu if zone == "permeable" else 2 * k * u2
    return sigma_c * v2


def zone_diffusion(law: PoroelasticLaw, adot: float, u2, mu, w):
    """Integrand (on the ligament) of the third term of (A.2), the permeable zone:

        int_lig ( -adot du2/dx1 w / Omega + M0 u2 dmu/dx1 dw/dx1 ) dx1,

    from the zone balance (5.5) with zeta = delta/Omega (5.3), j1 = -M0 dmu/dx1 (5.6)
    and the symmetry j2- = -j2+; the boundary term at the tip vanishes for immersed
    faces (w = 0 there) and is zero axial flux otherwise.  Nonlinear: u2 dmu/dx1.
    """
    du2 = ngs.grad(u2).Trace()[0]
    dmu = ngs.grad(mu).Trace()[0]
    dw = ngs.grad(w).Trace()[0]
    return -adot * du2 * w + law.mobility * u2 * dmu * dw
