"""Linear poroelasticity of a gel under plane stress or plane strain (Section 2).

Everything is in the paper's normalisation G = 1, Omega = 1, and the effective
diffusivity of the chosen condition D = 1 (so the mobility M0 follows from nu).
The functions take strain tensors and chemical potentials that may be NGSolve
CoefficientFunctions or numpy arrays: only arithmetic is used.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..validation import CONDITIONS, check_choice, check_range

__all__ = ["Law", "PoroelasticLaw", "SolidLaw", "e_tilde", "undrained_e_tilde", "energy_release_rate", "j_elastic",
           "undrained_j_elastic", "k_elastic"]

UNDRAINED_POISSON_RATIO = 0.5
"""nu of the undrained gel: incompressible, solvent locked in (Section 4, Appendix B)."""


def e_tilde(poisson_ratio: float, condition: str = "stress") -> float:
    """E~ / G of (4.5), (4.9): 2(1+nu) in plane stress, 2/(1-nu) in plane strain."""
    check_choice("condition", condition, CONDITIONS)
    nu = poisson_ratio
    return 2 * (1 + nu) if condition == "stress" else 2 / (1 - nu)


def undrained_e_tilde(condition: str = "stress") -> float:
    """E~ / G of the undrained (nu = 1/2) gel, :func:`e_tilde` at nu = 1/2: 3 in plane
    stress, 4 in plane strain (the crack-tip model's J_e = K_e^2 / E~_u, Appendix B)."""
    return e_tilde(UNDRAINED_POISSON_RATIO, condition)


def energy_release_rate(K: float, *, poisson_ratio: float, condition: str = "stress") -> float:
    """J* / G = K_I^2 / E~  (4.9) (with K in units of G sqrt(h))."""
    return K ** 2 / e_tilde(poisson_ratio, condition)


def j_elastic(strain: float) -> float:
    """J_e / (G h) = 4 eps_inf^2 of the strip  (3.4)."""
    return 4.0 * strain ** 2


def undrained_j_elastic(stress_intensity: float, condition: str = "stress") -> float:
    """J_e / G = K_e^2 / E~_u of the crack-tip model (Appendix B): (4.9) with the undrained
    E~_u of :func:`undrained_e_tilde`, since the K-field on the arc is undrained."""
    return energy_release_rate(stress_intensity, poisson_ratio=UNDRAINED_POISSON_RATIO, condition=condition)


def k_elastic(condition: str = "stress") -> float:
    """K_e / (G eps_inf sqrt(h)) of the incompressible strip: sqrt(J_e E~_u) = 2 sqrt(3) in plane
    stress (3.5), 4 in plane strain."""
    check_choice("condition", condition, CONDITIONS)
    return 2 * math.sqrt(3) if condition == "stress" else 4.0


@dataclass(frozen=True, kw_only=True)
class PoroelasticLaw:
    """Constitutive law of a linear poroelastic gel, G = Omega = D = 1.

    Parameters
    ----------
    poisson_ratio
        Drained Poisson ratio nu in [0, 0.5).
    condition
        ``"stress"``: sigma33 = 0, Eqs. (2.8)-(2.10), (2.14).
        ``"strain"``: eps33 = 0.
    """

    poisson_ratio: float
    condition: str = "stress"

    def __post_init__(self):
        check_range("poisson_ratio", self.poisson_ratio, low=0, high=0.5, high_open=True)
        check_choice("condition", self.condition, CONDITIONS)

    @property
    def plane_stress(self) -> bool:
        return self.condition == "stress"

    # -- material constants ------------------------------------------------------
    @property
    def mobility(self) -> float:
        """M0 G Omega^2 / D: (1-2nu) in plane stress (2.14), (1-2nu)/(2(1-nu)) in plane strain."""
        nu = self.poisson_ratio
        return (1 - 2 * nu) if self.plane_stress else (1 - 2 * nu) / (2 * (1 - nu))

    @property
    def dim(self) -> int:
        """Number of displacement components and of rows of the strain tensor the law takes:
        2 for both plane conditions (the in-plane eps_ab, a, b = 1, 2)."""
        return 2

    @property
    def e_tilde(self) -> float:
        """E~ / G of (4.5), (4.9): :func:`e_tilde` of this law."""
        return e_tilde(self.poisson_ratio, self.condition)

    @property
    def k_elastic(self) -> float:
        """K_e / (G eps_inf sqrt(h)) of the incompressible strip, :func:`k_elastic` (3.5)."""
        return k_elastic(self.condition)

    def stress_intensity(self, J: float) -> float:
        """K_I = sqrt(J* E~) (4.9), the inverse of :func:`energy_release_rate` (J* < 0 gives 0)."""
        return math.sqrt(max(J, 0.0) * self.e_tilde)

    # -- constitutive relations --------------------------------------------------
    def trace(self, eps):
        """eps_aa summed over the law's :attr:`dim` in-plane directions."""
        tr = eps[0, 0]
        for a in range(1, self.dim):
            tr = tr + eps[a, a]
        return tr

    def volumetric_of_trace(self, tr, mu):
        """Omega (c - c0) from tr(eps) and mu: (2.9) in plane stress, tr(eps) in plane strain.

        Linear in (tr, mu), so it also maps their gradients to the gradient of Omega c
        (the SUPG residual, :func:`ngcrack.physics.forms.supg_stabilisation`).
        """
        nu = self.poisson_ratio
        if self.plane_stress:
            return (1 - 2 * nu) / (1 - nu) * (tr + mu / 2)
        return tr

    def volumetric(self, eps, mu):
        """Omega (c - c0): (2.9) in plane stress, eps11 + eps22 in plane strain."""
        return self.volumetric_of_trace(self.trace(eps), mu)

    def eps33(self, eps, mu):
        """Out-of-plane strain: (2.8) in plane stress, 0 in plane strain."""
        nu = self.poisson_ratio
        if not self.plane_stress:
            return 0 * mu
        tr = self.trace(eps)
        return -nu / (1 - nu) * tr + (1 - 2 * nu) / (1 - nu) * mu / 2

    def stress_coefficients(self):
        """(lam, beta) such that sigma_ab = 2 eps_ab + lam tr(eps) delta_ab - beta mu delta_ab."""
        nu = self.poisson_ratio
        if self.plane_stress:
            return 2 * nu / (1 - nu), (1 - 2 * nu) / (1 - nu)  # (2.10)
        return 2 * nu / (1 - 2 * nu), 1.0

    def stress(self, eps, mu, identity):
        """In-plane stress sigma_ab / G, (2.10) or its plane-strain form."""
        lam, beta = self.stress_coefficients()
        tr = self.trace(eps)
        return 2 * eps + (lam * tr - beta * mu) * identity

    def free_energy(self, eps, mu):
        """phi / G of (3.7) with the 3D strain, as a function of (eps_ab, mu).

        d phi / d eps_ab = sigma_ab and d phi / d mu = -Omega (c - c0).
        Written so that nu -> 1/2 stays finite in plane stress.
        """
        nu = self.poisson_ratio
        e = self.volumetric(eps, mu)
        e33 = self.eps33(eps, mu)
        inner = eps[0, 0] ** 2 + eps[1, 1] ** 2 + 2 * eps[0, 1] * eps[1, 0] + e33 ** 2
        if self.plane_stress:
            tr = self.trace(eps)
            vol = nu * (1 - 2 * nu) / (1 - nu) ** 2 * (tr + mu / 2) ** 2  # nu/(1-2nu) e^2
        else:
            vol = nu / (1 - 2 * nu) * e ** 2
        return inner + vol - mu * e


@dataclass(frozen=True, kw_only=True)
class SolidLaw:
    """The 3D law of a linear poroelastic gel (Section 2 before the plane reductions), G = Omega = 1.

    sigma_ij = 2 [eps_ij + nu/(1-2nu) eps_kk delta_ij] - mu delta_ij, Omega (c - c0) = eps_kk,
    j = -M0 grad mu.  sigma33 = 0 reduces it to the plane-stress law (2.8)-(2.10), eps33 = 0 to
    plane strain (tests/test_sheet.py checks both).  The mobility is the plane-stress one,
    M0 = 1 - 2nu (2.14), so that D*_s = 1: a sheet at Pe compares with the plane-stress strip at
    the same Pe; its own 3D diffusivity is then 2(1-nu) (the plane-strain strip at the matched
    Pe/(2(1-nu))).  Same interface as :class:`PoroelasticLaw` (what the forms and J* use), with
    :attr:`dim` = 3.
    """

    poisson_ratio: float

    def __post_init__(self):
        check_range("poisson_ratio", self.poisson_ratio, low=0, high=0.5, high_open=True)

    condition = "3d"
    plane_stress = False
    dim = 3

    @property
    def mobility(self) -> float:
        """M0 G Omega^2 / D*_s = 1 - 2nu: the plane-stress normalisation (2.14)."""
        return 1 - 2 * self.poisson_ratio

    @property
    def e_tilde(self) -> float:
        """E~ / G of the plane-stress far field, 2(1+nu) (4.9): the sheet's J_e and K_e are the
        plane-stress strip's."""
        return e_tilde(self.poisson_ratio, "stress")

    def stress_intensity(self, J: float) -> float:
        """K_I = sqrt(J* E~) (4.9) with the plane-stress E~ (as the strip's K_I/K_e)."""
        return math.sqrt(max(J, 0.0) * self.e_tilde)

    def trace(self, eps):
        """eps_kk."""
        return eps[0, 0] + eps[1, 1] + eps[2, 2]

    def volumetric_of_trace(self, tr, mu):
        """Omega (c - c0) = eps_kk (molecular incompressibility); linear, as the plane law's."""
        return tr + 0 * mu

    def volumetric(self, eps, mu):
        """Omega (c - c0) = eps_kk."""
        return self.volumetric_of_trace(self.trace(eps), mu)

    def stress_coefficients(self):
        """(lam, beta) with sigma_ij = 2 eps_ij + lam eps_kk delta_ij - beta mu delta_ij."""
        nu = self.poisson_ratio
        return 2 * nu / (1 - 2 * nu), 1.0

    def stress(self, eps, mu, identity):
        """sigma_ij / G."""
        lam, beta = self.stress_coefficients()
        return 2 * eps + (lam * self.trace(eps) - beta * mu) * identity

    def free_energy(self, eps, mu):
        """phi / G = eps_ij eps_ij + nu/(1-2nu) eps_kk^2 - mu eps_kk (the 3D form of (3.7)):
        d phi / d eps_ij = sigma_ij, d phi / d mu = -Omega (c - c0)."""
        nu = self.poisson_ratio
        tr = self.trace(eps)
        inner = sum(eps[i, j] * eps[j, i] for i in range(3) for j in range(3))
        return inner + nu / (1 - 2 * nu) * tr ** 2 - mu * tr


Law = PoroelasticLaw | SolidLaw
"""A constitutive law the forms and J* take: the plane laws (dim 2) or the 3D one (dim 3)."""
