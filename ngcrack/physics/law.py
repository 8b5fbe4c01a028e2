"""Linear poroelasticity of a gel under plane stress or plane strain (Section 2).

Everything is in the paper's normalisation G = 1, Omega = 1, and the effective
diffusivity of the chosen condition D = 1 (so the mobility M0 follows from nu).
The functions take strain tensors and chemical potentials that may be NGSolve
CoefficientFunctions or numpy arrays: only arithmetic is used.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..problems import CONDITIONS, check_choice, check_range

__all__ = ["PoroelasticLaw"]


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
    def e_tilde(self) -> float:
        """E~ / G of (4.5), (4.9): 2(1+nu) plane stress, 2/(1-nu) plane strain."""
        nu = self.poisson_ratio
        return 2 * (1 + nu) if self.plane_stress else 2 / (1 - nu)

    @property
    def k_elastic(self) -> float:
        """K_e / (G eps_inf sqrt(h)) of the incompressible strip: 2 sqrt(3) (3.5) or 4 (plane strain)."""
        return 2 * math.sqrt(3) if self.plane_stress else 4.0

    # -- constitutive relations --------------------------------------------------
    def volumetric(self, eps, mu):
        """Omega (c - c0): (2.9) in plane stress, eps11 + eps22 in plane strain."""
        nu = self.poisson_ratio
        tr = eps[0, 0] + eps[1, 1]
        if self.plane_stress:
            return (1 - 2 * nu) / (1 - nu) * (tr + mu / 2)
        return tr

    def eps33(self, eps, mu):
        """Out-of-plane strain: (2.8) in plane stress, 0 in plane strain."""
        nu = self.poisson_ratio
        if not self.plane_stress:
            return 0 * mu
        tr = eps[0, 0] + eps[1, 1]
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
        tr = eps[0, 0] + eps[1, 1]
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
            tr = eps[0, 0] + eps[1, 1]
            vol = nu * (1 - 2 * nu) / (1 - nu) ** 2 * (tr + mu / 2) ** 2  # nu/(1-2nu) e^2
        else:
            vol = nu / (1 - 2 * nu) * e ** 2
        return inner + vol - mu * e
