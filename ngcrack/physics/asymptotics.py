"""Closed-form fields of the paper: the crack-tip asymptotics (Section 4), the elastic
K-field of the fast limit (6.1) and the 1D slow-crack model (Appendix C).

Normalisation as everywhere in ngcrack: G = Omega = 1, h = 1, D = 1, lengths by h,
so that l_ss = 1/Pe.  ``K`` is K_I / (G sqrt(h)) and ``T`` is T / G in those units
(divide by eps_inf for the paper's plots).  Polar coordinates (r, theta) around the
tip, theta = 0 straight ahead, theta = pi on the upper crack face.  Every function
is plain numpy arithmetic (array in, array out).

Two relations are derived here rather than read off the (scrambled) PDF text:

- (4.8): the constant parts of the near-tip fields are sigma_ab = T delta_a1 delta_b1
  and mu = mu_tip; the constitutive law then gives a uniform strain, hence
  Omega c1 = (1-2nu)/(2G(1+nu)) (T + 3 mu_tip/Omega) in plane stress (from (2.9),
  (2.10)) and Omega c1 = (1-2nu)/(2G) (T + 2 mu_tip/Omega) in plane strain.
  :func:`ngcrack.analysis.tipfields` checks it against the solution.
- (6.1): far from the tip (r >> l_ss) the gel is undrained, c = c0, so
  mu = -2 G Omega (eps11 + eps22) (from (2.9)) in plane stress with the
  incompressible (nu = 1/2) K-field, giving -(2/3) Omega K_e cos(theta/2)/sqrt(2 pi r);
  in plane strain eps11 + eps22 = 0 and sigma11 + sigma22 = -2 mu/Omega give
  -Omega K_e cos(theta/2)/sqrt(2 pi r).
"""

from __future__ import annotations

import math

import numpy as np

from ..validation import CONDITIONS, check_choice
from .law import e_tilde, energy_release_rate

__all__ = ["f11", "f22", "f12", "angular_functions", "e_tilde", "h1", "h2",
           "stress_field", "opening", "concentration_constant", "concentration",
           "chemical_potential", "energy_release_rate", "opening_stress_intensity", "undrained_potential_factor",
           "k_field_potential", "elastic_chemical_potential", "far_field_potential", "far_field_stress",
           "k_field_crossing", "slow_decay_length", "slow_chemical_potential", "slow_opening_stress",
           "point_force_field", "T_INTERACTION_FACTOR"]


# -- (4.1)-(4.4): the LEFM angular functions ------------------------------------------------
def f11(theta):
    """f_11(theta) = cos(theta/2) [1 - sin(theta/2) sin(3 theta/2)]  (4.2)."""
    theta = np.asarray(theta, dtype=float)
    return np.cos(theta / 2) * (1 - np.sin(theta / 2) * np.sin(1.5 * theta))


def f22(theta):
    """f_22(theta) = cos(theta/2) [1 + sin(theta/2) sin(3 theta/2)]  (4.3)."""
    theta = np.asarray(theta, dtype=float)
    return np.cos(theta / 2) * (1 + np.sin(theta / 2) * np.sin(1.5 * theta))


def f12(theta):
    """f_12(theta) = cos(theta/2) sin(theta/2) cos(3 theta/2)  (4.4)."""
    theta = np.asarray(theta, dtype=float)
    return np.cos(theta / 2) * np.sin(theta / 2) * np.cos(1.5 * theta)


def angular_functions(theta) -> dict:
    """``{"sigma11": f11, "sigma22": f22, "sigma12": f12}`` at ``theta``."""
    return {"sigma11": f11(theta), "sigma22": f22(theta), "sigma12": f12(theta)}


# -- material constants of Section 4 (E~ of (4.5), (4.9) is the law's: law.e_tilde) -------------
def h1(poisson_ratio: float, condition: str = "stress") -> float:
    """h1(nu) of (4.6): (1-2nu)/(1+nu) in plane stress, 1-2nu in plane strain."""
    check_choice("condition", condition, CONDITIONS)
    nu = poisson_ratio
    return (1 - 2 * nu) / (1 + nu) if condition == "stress" else 1 - 2 * nu


def h2(poisson_ratio: float, condition: str = "stress") -> float:
    """h2(nu) of (4.7): 1/(4(1+nu)) in plane stress, (1-nu)/2 in plane strain."""
    check_choice("condition", condition, CONDITIONS)
    nu = poisson_ratio
    return 1 / (4 * (1 + nu)) if condition == "stress" else (1 - nu) / 2


# -- Section 4: the poroelastic crack-tip fields --------------------------------------------
def stress_field(r, theta, *, K: float, T: float) -> dict:
    """sigma_ij = K f_ij(theta)/sqrt(2 pi r) + T delta_i1 delta_j1  (4.1)."""
    r = np.asarray(r, dtype=float)
    s = K / np.sqrt(2 * math.pi * r)
    f = angular_functions(theta)
    return {"sigma11": s * f["sigma11"] + T, "sigma22": s * f["sigma22"],
            "sigma12": s * f["sigma12"]}


def opening(r, *, K: float, poisson_ratio: float, condition: str = "stress"):
    """u2(r, theta = pi) = (4 K/E~) sqrt(r/(2 pi)), the upper face  (4.5).

    The opening is delta = 2 u2.
    """
    r = np.asarray(r, dtype=float)
    return 4 * K / e_tilde(poisson_ratio, condition) * np.sqrt(r / (2 * math.pi))


def opening_stress_intensity(amplitude: float, *, e_tilde: float) -> float:
    """K_I = A E~ sqrt(2 pi)/4 of the opening u2(r, pi) = A r^(1/2) + ... of the upper face, the
    inverse of :func:`opening` (4.5) (K in units of G sqrt(h) when A is in sqrt(h))."""
    return amplitude * e_tilde * math.sqrt(2 * math.pi) / 4


def concentration_constant(*, T: float, mu_tip: float, poisson_ratio: float,
                           condition: str = "stress") -> float:
    """Omega c1 of (4.6) from T and mu_tip  (4.8), derived in the module docstring.

    Plane stress (1-2nu)/(2(1+nu)) (T + 3 mu_tip); plane strain (1-2nu)/2 (T + 2 mu_tip).
    """
    check_choice("condition", condition, CONDITIONS)
    nu = poisson_ratio
    if condition == "stress":
        return (1 - 2 * nu) / (2 * (1 + nu)) * (T + 3 * mu_tip)
    return (1 - 2 * nu) / 2 * (T + 2 * mu_tip)


def concentration(r, theta, *, K: float, c1: float, poisson_ratio: float,
                  condition: str = "stress"):
    """Omega (c - c0) = h1(nu) K/(G sqrt(2 pi r)) cos(theta/2) + Omega c1  (4.6)."""
    r = np.asarray(r, dtype=float)
    theta = np.asarray(theta, dtype=float)
    return h1(poisson_ratio, condition) * K / np.sqrt(2 * math.pi * r) * np.cos(theta / 2) + c1


def chemical_potential(r, theta, *, K: float, kappa: float, mu_tip: float, peclet: float,
                       poisson_ratio: float, condition: str = "stress"):
    """mu = mu_tip - h2 Omega K/sqrt(2 pi l_ss) [cos(3 theta/2) + kappa cos(theta/2)] sqrt(r/l_ss)  (4.7).

    Immersed faces: mu_tip = 0, kappa free; not immersed: kappa = 3 (zero flux at
    theta = pi), mu_tip free.  l_ss = h/Pe.
    """
    r = np.asarray(r, dtype=float)
    theta = np.asarray(theta, dtype=float)
    l_ss = 1.0 / peclet
    amplitude = h2(poisson_ratio, condition) * K / math.sqrt(2 * math.pi * l_ss)
    return mu_tip - amplitude * (np.cos(1.5 * theta) + kappa * np.cos(theta / 2)) * np.sqrt(r / l_ss)


# -- (6.1): the elastic K-field between the tip field and the far field (Pe >> 1) -----------
def undrained_potential_factor(condition: str = "stress") -> float:
    """m of the undrained K-field's mu = -m Omega K_e cos(theta/2)/sqrt(2 pi r): 2/3 in plane
    stress (6.1), 1 in plane strain (derived, see the module docstring)."""
    check_choice("condition", condition, CONDITIONS)
    return 2.0 / 3.0 if condition == "stress" else 1.0


def k_field_potential(K_e, cos_half, root, condition: str = "stress"):
    """mu = -m Omega K_e cos(theta/2)/sqrt(2 pi r) of the undrained, incompressible K-field (6.1),
    m of :func:`undrained_potential_factor`, from ``cos_half`` = cos(theta/2) and ``root`` =
    sqrt(2 pi r) (numbers, numpy arrays or CoefficientFunctions: plain arithmetic)."""
    factor = undrained_potential_factor(condition)
    return -factor * K_e * cos_half / root


def elastic_chemical_potential(r, theta, *, K_e: float, condition: str = "stress"):
    """mu of the undrained, incompressible K-field: -(2/3) Omega K_e cos(theta/2)/sqrt(2 pi r)
    in plane stress (6.1); -Omega K_e cos(theta/2)/sqrt(2 pi r) in plane strain (derived, see
    the module docstring); :func:`k_field_potential` at (r, theta)."""
    r = np.asarray(r, dtype=float)
    theta = np.asarray(theta, dtype=float)
    return k_field_potential(K_e, np.cos(theta / 2), np.sqrt(2 * math.pi * r), condition)


# -- Section 3, footnote 4: the undrained far field of the strip -------------------------------
def far_field_potential(strain):
    """mu_inf / (G Omega) = -2 eps_s far ahead of the strip's tip: undrained (c = c0) and
    incompressible pure shear (Section 3); eps_s the strip strain, eps_inf without a cohesive
    zone, the strain of the strip in series with the zone's layer with one (footnote 4, (6.4))."""
    return -2.0 * strain


def far_field_stress(strain):
    """sigma22 / G = 4 eps_s far ahead of the strip's tip (Section 3, (6.4))."""
    return 4.0 * strain


def k_field_crossing(*, K: float, kappa: float, K_e: float, poisson_ratio: float,
                     condition: str = "stress") -> float:
    """x1/l_ss where (4.7) with mu_tip = 0 and (6.1) cross on theta = 0.

    Setting them equal gives x1/l_ss = (2/3) K_e / (h2 (1 + kappa) K) in plane stress
    (K_e/(h2 (1+kappa) K) in plane strain); with kappa = 3 and K = (2/3)(1+nu) K_e it is
    exactly 1, which is the argument of (6.2).
    """
    factor = undrained_potential_factor(condition)
    return factor * K_e / (h2(poisson_ratio, condition) * (1 + kappa) * K)


# -- Appendix C: the 1D model of the slow limit ----------------------------------------------
def slow_decay_length(*, peclet: float, poisson_ratio: float, condition: str = "stress") -> float:
    """Decay length of the 1D model, in units of h: 2(1-nu) l_ss in plane stress (C.1), where
    l_ss = D*_s/adot; in plane strain l_ss = D*/adot is already 2(1-nu) times longer
    (D*_s = D*/(2(1-nu)), Appendix C), so the decay length is l_ss itself."""
    check_choice("condition", condition, CONDITIONS)
    l_ss = 1.0 / peclet
    return 2 * (1 - poisson_ratio) * l_ss if condition == "stress" else l_ss


def slow_chemical_potential(x1, *, peclet: float, poisson_ratio: float, strain: float = 1.0,
                            condition: str = "stress"):
    """mu(x1) = mu_inf [1 - exp(-x1/(2(1-nu) l_ss))], mu_inf = -2 G Omega eps_inf, x1 > 0  (C.1)."""
    x1 = np.asarray(x1, dtype=float)
    length = slow_decay_length(peclet=peclet, poisson_ratio=poisson_ratio, condition=condition)
    return far_field_potential(strain) * (1 - np.exp(-x1 / length))


def slow_opening_stress(x1, *, peclet: float, poisson_ratio: float, strain: float = 1.0,
                        condition: str = "stress"):
    """sigma22(x1) = 4 G eps_inf [1 - (1-2nu)/(2(1-nu)) exp(-x1/(2(1-nu) l_ss))], x1 > 0  (C.2)."""
    x1 = np.asarray(x1, dtype=float)
    nu = poisson_ratio
    length = slow_decay_length(peclet=peclet, poisson_ratio=nu, condition=condition)
    return far_field_stress(strain) * (1 - (1 - 2 * nu) / (2 * (1 - nu)) * np.exp(-x1 / length))


# -- the T-stress from an interaction integral (Kfouri 1986) --------------------------------
def point_force_field(x, y, *, lam: float, e_tilde: float, force: float = 1.0) -> dict:
    """The auxiliary field of the T-stress interaction integral: a point force ``force`` (per
    unit thickness) in the x1 direction at the tip of a semi-infinite crack in a drained
    elastic plane (Flamant's radial field, Kfouri, Int. J. Fract. 30, 1986):

        sigma_rr = A cos(theta)/r, sigma_rtheta = sigma_thetatheta = 0, A = -force/pi,

    traction free on both crack faces theta = +-pi.  In Cartesian components sigma11 =
    A x1^3/r^4, sigma22 = A x1 x2^2/r^4, sigma12 = A x1^2 x2/r^4; the strains follow from the
    in-plane law sigma = 2 G eps + lam tr(eps) I (G = 1, ``lam`` of
    :meth:`ngcrack.physics.law.SmallStrainLaw.stress_coefficients`), and the rotation from the
    displacements u_r = (A/E)[cos(theta) ln r + (1-nu)/2 theta sin(theta)], u_theta =
    -(A/E)[nu sin(theta) + sin(theta) ln r + (1-nu)/2 (sin(theta) - theta cos(theta))]
    (E, nu plane stress; E' = E~, nu/(1-nu) plane strain): omega = (u2,1 - u1,2)/2 =
    -(A/E~) x2/r^2.

    Returns ``sigma11``, ``sigma22``, ``sigma12``, ``du1`` = (u1,1, u2,1) (the displacement
    gradient along x1), ``dtr1`` = d tr(eps)/dx1.  Plain arithmetic: numpy arrays or NGSolve
    CoefficientFunctions.
    """
    A = -force / math.pi
    r2 = x * x + y * y
    s11, s22, s12 = A * x ** 3 / r2 ** 2, A * x * y ** 2 / r2 ** 2, A * x ** 2 * y / r2 ** 2
    k = lam / (2 + 2 * lam)
    tr = A * x / r2  # sigma11 + sigma22
    e11, e12 = (s11 - k * tr) / 2, s12 / 2
    omega = -(A / e_tilde) * y / r2
    return {"sigma11": s11, "sigma22": s22, "sigma12": s12, "du1": (e11, e12 + omega),
            "dtr1": A / (2 + 2 * lam) * (y * y - x * x) / r2 ** 2}


T_INTERACTION_FACTOR = "M = force T / E~"
"""The interaction integral M of the crack-tip field with :func:`point_force_field` is
force T / E~ (Kfouri): the K_I term and the higher terms of (4.1) give nothing as the
contour shrinks to the tip, and neither does a uniform mu_tip (its part of the integrand
integrates to zero around the tip).  Checked in tests/test_tipfields.py on the uniform
field sigma = T e1 e1."""
