"""Linear poroelasticity of a gel (Section 2): three formulations of one protocol.

:class:`PlaneStressLaw` (sigma33 = 0, (2.8)-(2.10), (2.14)), :class:`PlaneStrainLaw` (eps33 = 0)
and :class:`SolidLaw` (the 3D law) are the linear, small-strain
:class:`~ngcrack.physics.formulation.Formulation` s of ngcrack; :class:`SmallStrainLaw` is what
they share (the residual of (A.1), (A.2), SUPG, J* (3.6), the derived fields), written once on
four relations each of them gives: the stress sigma(eps, mu), the concentration Omega(c - c0)
(eps, mu), the free energy phi(eps, mu) and the mobility M0.

Everything is in the paper's normalisation G = 1, Omega = 1, and the effective diffusivity of
the law D = 1 (so the mobility M0 follows from nu).  The relations take strain tensors and
chemical potentials that may be NGSolve CoefficientFunctions or numpy arrays: only arithmetic is
used.  The plane far-field constants (E~ (4.9), K_e (3.5), J_e (3.4)) are functions of a plane
``condition``, for the models to ask for the ones they need.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass

import ngsolve as ngs

from ..validation import CONDITIONS, check_choice, check_range
from .forms import identity, strain, strain_gradient_x1
from .formulation import Unknown, displacement

__all__ = ["SmallStrainLaw", "PlaneStressLaw", "PlaneStrainLaw", "SolidLaw", "plane_law", "e_tilde",
           "undrained_e_tilde", "energy_release_rate", "stress_intensity", "j_elastic", "undrained_j_elastic",
           "k_elastic"]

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


def stress_intensity(J: float, *, e_tilde: float) -> float:
    """K_I = sqrt(J* E~) (4.9), the inverse of :func:`energy_release_rate` (J* < 0 gives 0)."""
    return math.sqrt(max(J, 0.0) * e_tilde)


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
class SmallStrainLaw(ABC):
    """A linear poroelastic law at small strain, G = Omega = D = 1: the
    :class:`~ngcrack.physics.formulation.Formulation` of (A.1), (A.2) on the unknowns
    u_1 ... u_dim, mu, written on the relations a subclass gives (:meth:`stress`,
    :meth:`volumetric`, :meth:`volumetric_of_trace`, :meth:`free_energy`, :attr:`mobility`).

    Parameters
    ----------
    poisson_ratio
        Drained Poisson ratio nu in [0, 0.5).
    """

    poisson_ratio: float

    def __post_init__(self):
        check_range("poisson_ratio", self.poisson_ratio, low=0, high=0.5, high_open=True)

    dim = 2
    """Number of displacement components and of rows of the strain tensor the law takes."""
    linear = True
    """The residual is linear in (u, mu): one assembly, one factorisation."""

    # -- the relations of the law --------------------------------------------------
    @property
    @abstractmethod
    def mobility(self) -> float:
        """M0 G Omega^2 / D."""

    def trace(self, eps):
        """eps_aa summed over the law's :attr:`dim` directions."""
        tr = eps[0, 0]
        for a in range(1, self.dim):
            tr = tr + eps[a, a]
        return tr

    @abstractmethod
    def volumetric_of_trace(self, tr, mu):
        """Omega (c - c0) from tr(eps) and mu; linear in (tr, mu), so it also maps their
        x1-derivatives to that of Omega c (the SUPG residual, :meth:`stabilisation`)."""

    def volumetric(self, eps, mu):
        """Omega (c - c0) of the strain and mu."""
        return self.volumetric_of_trace(self.trace(eps), mu)

    @abstractmethod
    def stress_coefficients(self) -> tuple[float, float]:
        """(lam, beta) such that sigma_ab = 2 eps_ab + lam tr(eps) delta_ab - beta mu delta_ab."""

    def stress(self, eps, mu, identity):
        """sigma / G = 2 eps + (lam tr(eps) - beta mu) I."""
        lam, beta = self.stress_coefficients()
        tr = self.trace(eps)
        return 2 * eps + (lam * tr - beta * mu) * identity

    @abstractmethod
    def free_energy(self, eps, mu):
        """phi / G of (3.7): d phi / d eps = sigma, d phi / d mu = -Omega (c - c0)."""

    # -- the formulation ------------------------------------------------------------
    def unknowns(self, *, displacement_order: int, potential_order: int,
                 dirichlet: Mapping[str, str]) -> tuple[Unknown, ...]:
        """u_1 ... u_dim (order ``displacement_order``) and mu (``potential_order``)."""
        names = [f"u{a + 1}" for a in range(self.dim)]
        return (*(Unknown(n, displacement_order, dirichlet.get(n, "")) for n in names),
                Unknown("mu", potential_order, dirichlet.get("mu", "")))

    def kinematics(self, state):
        """The small strain eps_ab (2.1)."""
        return strain(*displacement(state, self.dim))

    def residual(self, trial, test, crack_speed: float) -> list:
        """The bulk terms of (A.1), (A.2): int sigma(u, mu) : grad v dA and
        int ( adot Omega(c - c0) dw/dx1 + M0 grad mu . grad w ) dA.

        The advective term is integrated by parts onto dw/dx1 (the conservative form):
        Omega(c - c0) contains div u, which jumps between elements, so the form
        ``-adot dc/dx1 w`` is not conservative and does not converge in the
        not-immersed strip.  The boundary term adot c n1 w vanishes because n1 != 0
        only at x1 = +-a, where mu (hence w) is prescribed.
        """
        u, v = displacement(trial, self.dim), displacement(test, self.dim)
        mu, w = trial["mu"], test["mu"]
        sigma = self.stress(strain(*u), mu, identity(self.dim))
        mechanics = ngs.InnerProduct(sigma, strain(*v))
        c = self.volumetric(strain(*u), mu)
        diffusion = crack_speed * c * ngs.grad(w)[0] + self.mobility * ngs.InnerProduct(ngs.grad(mu), ngs.grad(w))
        return [mechanics, diffusion]

    def stabilisation(self, trial, test, crack_speed: float, tau):
        """sum_e int_e tau R(u, mu) (-adot dw/dx1), the second term of (A.2).

        R = -adot d(Omega c)/dx1 - M0 lap mu is the strong residual of the steady diffusion
        equation (3.1); it vanishes for the exact solution (consistent).  d(Omega c)/dx1 is
        :meth:`volumetric_of_trace` of the x1-derivatives of tr(eps) and mu.
        """
        u, mu, w = displacement(trial, self.dim), trial["mu"], test["mu"]
        adot = crack_speed
        dc = self.volumetric_of_trace(strain_gradient_x1(*u), ngs.grad(mu)[0])
        hess_mu = mu.Operator("hesse")
        laplacian = hess_mu[0, 0]
        for a in range(1, self.dim):
            laplacian = laplacian + hess_mu[a, a]
        residual = -adot * dc - self.mobility * laplacian
        return tau * residual * (-adot * ngs.grad(w)[0])

    def j_integrands(self, state, weights) -> list:
        """( sigma_ab du_a/dx1 - phi delta_1b ) dq/dx_b + q Omega (c - c0) dmu/dx1 (3.6) for each
        weight (q, grad q), on one expression of the fields."""
        u, mu = displacement(state, self.dim), state["mu"]
        eps = strain(*u)
        sigma = self.stress(eps, mu, identity(self.dim))
        phi = self.free_energy(eps, mu)
        du1 = ngs.CF(tuple(ngs.grad(c)[0] for c in u))  # du_a/dx1
        flux = sigma * du1  # sigma_ab du_a/dx1, b-vector (sigma symmetric)
        source = self.volumetric(eps, mu) * ngs.grad(mu)[0]  # Omega (c - c0) dmu/dx1
        return [ngs.InnerProduct(flux, gq) - phi * gq[0] + q * source for q, gq in weights]

    def derived_fields(self, state) -> dict:
        """u_a, mu, c = Omega (c - c0) and the stresses sigma_aa, then sigma_ab (a < b)."""
        dim = self.dim
        u, mu = displacement(state, dim), state["mu"]
        e = strain(*u)
        sigma = self.stress(e, mu, identity(dim))
        out = {f"u{a + 1}": c for a, c in enumerate(u)}
        out.update({"mu": mu, "c": self.volumetric(e, mu)})
        out.update({f"sigma{a + 1}{a + 1}": sigma[a, a] for a in range(dim)})
        out.update({f"sigma{a + 1}{b + 1}": sigma[a, b] for a in range(dim) for b in range(a + 1, dim)})
        return out

    def energy(self, state):
        """phi / G (3.7) of the fields."""
        return self.free_energy(self.kinematics(state), state["mu"])


@dataclass(frozen=True, kw_only=True)
class PlaneStressLaw(SmallStrainLaw):
    """The plane-stress gel, sigma33 = 0: Eqs. (2.8)-(2.10), (2.14)."""

    @property
    def mobility(self) -> float:
        """M0 G Omega^2 / D*_s = 1 - 2nu (2.14)."""
        return 1 - 2 * self.poisson_ratio

    @property
    def e_tilde(self) -> float:
        """E~ / G = 2(1+nu) (4.5), (4.9)."""
        return e_tilde(self.poisson_ratio, "stress")

    def volumetric_of_trace(self, tr, mu):
        """Omega (c - c0) = (1-2nu)/(1-nu) (tr(eps) + mu/2) (2.9)."""
        nu = self.poisson_ratio
        return (1 - 2 * nu) / (1 - nu) * (tr + mu / 2)

    def eps33(self, eps, mu):
        """Out-of-plane strain (2.8)."""
        nu = self.poisson_ratio
        tr = self.trace(eps)
        return -nu / (1 - nu) * tr + (1 - 2 * nu) / (1 - nu) * mu / 2

    def stress_coefficients(self):
        """(2nu/(1-nu), (1-2nu)/(1-nu)) of (2.10)."""
        nu = self.poisson_ratio
        return 2 * nu / (1 - nu), (1 - 2 * nu) / (1 - nu)

    def free_energy(self, eps, mu):
        """phi / G of (3.7) with the 3D strain (eps33 of (2.8)), written so that nu -> 1/2 stays finite."""
        nu = self.poisson_ratio
        e = self.volumetric(eps, mu)
        e33 = self.eps33(eps, mu)
        inner = eps[0, 0] ** 2 + eps[1, 1] ** 2 + 2 * eps[0, 1] * eps[1, 0] + e33 ** 2
        tr = self.trace(eps)
        vol = nu * (1 - 2 * nu) / (1 - nu) ** 2 * (tr + mu / 2) ** 2  # nu/(1-2nu) e^2
        return inner + vol - mu * e


@dataclass(frozen=True, kw_only=True)
class PlaneStrainLaw(SmallStrainLaw):
    """The plane-strain gel, eps33 = 0: Omega (c - c0) = eps11 + eps22,
    sigma_ab = 2 [eps_ab + nu/(1-2nu) tr(eps) delta_ab] - mu delta_ab."""

    @property
    def mobility(self) -> float:
        """M0 G Omega^2 / D* = (1-2nu)/(2(1-nu))."""
        nu = self.poisson_ratio
        return (1 - 2 * nu) / (2 * (1 - nu))

    @property
    def e_tilde(self) -> float:
        """E~ / G = 2/(1-nu) (4.5), (4.9)."""
        return e_tilde(self.poisson_ratio, "strain")

    def volumetric_of_trace(self, tr, mu):
        """Omega (c - c0) = tr(eps)."""
        return tr

    def eps33(self, eps, mu):
        """0."""
        return 0 * mu

    def stress_coefficients(self):
        """(2nu/(1-2nu), 1)."""
        nu = self.poisson_ratio
        return 2 * nu / (1 - 2 * nu), 1.0

    def free_energy(self, eps, mu):
        """phi / G = eps_ab eps_ab + nu/(1-2nu) tr(eps)^2 - mu tr(eps) (3.7), eps33 = 0."""
        nu = self.poisson_ratio
        e = self.volumetric(eps, mu)
        inner = eps[0, 0] ** 2 + eps[1, 1] ** 2 + 2 * eps[0, 1] * eps[1, 0]
        return inner + nu / (1 - 2 * nu) * e ** 2 - mu * e


@dataclass(frozen=True, kw_only=True)
class SolidLaw(SmallStrainLaw):
    """The 3D law of a linear poroelastic gel (Section 2 before the plane reductions), G = Omega = 1.

    sigma_ij = 2 [eps_ij + nu/(1-2nu) eps_kk delta_ij] - mu delta_ij, Omega (c - c0) = eps_kk,
    j = -M0 grad mu.  sigma33 = 0 reduces it to the plane-stress law (2.8)-(2.10), eps33 = 0 to
    plane strain (tests/test_sheet.py checks both).  The mobility is the plane-stress one,
    M0 = 1 - 2nu (2.14), so that D*_s = 1: a sheet at Pe compares with the plane-stress strip at
    the same Pe; its own 3D diffusivity is then 2(1-nu) (the plane-strain strip at the matched
    Pe/(2(1-nu))).  It has no plane modulus E~: a model of it asks for the plane quantities of
    its far field (:func:`e_tilde`, :func:`k_elastic`) by name.
    """

    dim = 3

    @property
    def mobility(self) -> float:
        """M0 G Omega^2 / D*_s = 1 - 2nu: the plane-stress normalisation (2.14)."""
        return 1 - 2 * self.poisson_ratio

    def trace(self, eps):
        """eps_kk."""
        return eps[0, 0] + eps[1, 1] + eps[2, 2]

    def volumetric_of_trace(self, tr, mu):
        """Omega (c - c0) = eps_kk (molecular incompressibility)."""
        return tr + 0 * mu

    def stress_coefficients(self):
        """(2nu/(1-2nu), 1)."""
        nu = self.poisson_ratio
        return 2 * nu / (1 - 2 * nu), 1.0

    def free_energy(self, eps, mu):
        """phi / G = eps_ij eps_ij + nu/(1-2nu) eps_kk^2 - mu eps_kk (the 3D form of (3.7))."""
        nu = self.poisson_ratio
        tr = self.trace(eps)
        inner = sum(eps[i, j] * eps[j, i] for i in range(3) for j in range(3))
        return inner + nu / (1 - 2 * nu) * tr ** 2 - mu * tr


def plane_law(poisson_ratio: float, condition: str = "stress") -> PlaneStressLaw | PlaneStrainLaw:
    """The plane law of ``condition`` (``"stress"`` or ``"strain"``, :data:`ngcrack.validation.CONDITIONS`)."""
    check_choice("condition", condition, CONDITIONS)
    cls = PlaneStressLaw if condition == "stress" else PlaneStrainLaw
    return cls(poisson_ratio=poisson_ratio)
