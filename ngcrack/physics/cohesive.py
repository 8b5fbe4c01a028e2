"""The cohesive zone of Section 5: its law, its solvent transport and J*_tip.

The zone lies on the ligament x2 = 0 ahead of the tip; by symmetry the model holds the
upper half, whose displacement u2 there is half the opening, delta = 2 u2.  Normalisation
G = Omega = 1 as everywhere; the zone's stiffness is k = G/l_c (5.11).  The quantities
take numbers, numpy arrays or NGSolve CoefficientFunctions (only arithmetic is used); the
integrands (to be multiplied by a ``ds`` on the ligament) take trial and test functions.
"""

from __future__ import annotations

import ngsolve as ngs

from ..validation import ZONES
from .formulation import Formulation

__all__ = ["ZONES", "stiffness", "opening", "cohesive_potential", "cohesive_traction", "zone_solvent",
           "j_tip", "traction_work", "zone_diffusion"]


def stiffness(cohesive_length: float) -> float:
    """k / (G/h) = 1/l_c, the zone's stiffness per unit area (5.11)."""
    return 1.0 / cohesive_length


def opening(u2):
    """delta = u2+ - u2- = 2 u2 of the upper half model (the symmetry x2 -> -x2)."""
    return 2 * u2


def cohesive_potential(zone: str, cohesive_length: float, delta, mu):
    """phi_c = k delta^2/2 - mu delta/Omega (5.1) of the permeable zone, k delta^2/2 of the
    impermeable one."""
    k = stiffness(cohesive_length)
    if zone == "permeable":
        return 0.5 * k * delta ** 2 - mu * delta
    return 0.5 * k * delta ** 2


def cohesive_traction(zone: str, cohesive_length: float, delta, mu):
    """sigma_c = d phi_c / d delta = k delta - mu/Omega (5.2) of the permeable zone, k delta of
    the impermeable one."""
    k = stiffness(cohesive_length)
    return k * delta - mu if zone == "permeable" else k * delta


def zone_solvent(delta):
    """zeta = delta/Omega, the solvent per area held in the (permeable) zone (5.3)."""
    return delta


def j_tip(zone: str, cohesive_length: float, delta_tip: float, mu_tip: float) -> float:
    """J*_tip = phi_c(delta_f, mu_tip): k delta_f^2/2 - delta_f mu_tip/Omega (5.8) of the
    permeable zone, k delta_f^2/2 (5.10) of the impermeable one, delta_f the opening at x1 = 0."""
    return cohesive_potential(zone, cohesive_length, delta_tip, mu_tip)


def traction_work(zone: str, cohesive_length: float, u2, mu, v2):
    """Integrand (on the ligament) of int_lig sigma_c v2 dx1, the second term of (A.1), with
    sigma_c of (5.2) at delta = 2 u2."""
    return cohesive_traction(zone, cohesive_length, opening(u2), mu) * v2


def zone_diffusion(formulation: Formulation, adot: float, u2, mu, w):
    """Integrand (on the ligament) of the third term of (A.2), the permeable zone:

        int_lig ( -adot du2/dx1 w / Omega + M0 u2 dmu/dx1 dw/dx1 ) dx1,

    from the zone balance (5.5) with zeta = delta/Omega (5.3), j1 = -M0 dmu/dx1 (5.6)
    and the symmetry j2- = -j2+ (the balance of the upper half, divided by 2); the boundary
    term at the tip vanishes for immersed faces (w = 0 there) and is zero axial flux
    otherwise.  Nonlinear: u2 dmu/dx1.
    """
    du2 = ngs.grad(u2).Trace()[0]
    dmu = ngs.grad(mu).Trace()[0]
    dw = ngs.grad(w).Trace()[0]
    return -adot * du2 * w + formulation.mobility * u2 * dmu * dw
