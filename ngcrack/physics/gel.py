"""The finite-strain gel of Hong, Zhao, Zhou & Suo (JMPS 56, 2008), as linearised by Bouklas &
Huang (Soft Matter 8, 2012) and used for cracks by Bouklas, Landis & Huang (J. Appl. Mech. 82,
2015).

Units.  The law's inputs are dimensionless: N_Omega = N Omega (polymer chains per solvent
volume), the Flory-Huggins chi and the solvent's chemical potential mu0 of the swelling bath
in units of kT.  Energies and stresses of the dry-reference functions (:meth:`GelLaw.free_energy`,
:meth:`GelLaw.nominal_stress`) are in units of kT/Omega, the chemical potential in kT.

The strip is solved in the free-swollen reference (F = lam0 Fs, Fs = I + Grad u, lengths
swollen) in the paper's normalisation: stresses and energies per swollen volume by the
linearised shear modulus G = N kT/lam0, the chemical potential by Omega G, counted from mu0,
mu_n = (mu - mu0)/(Omega G), and Omega(c - c0) = det Fs - 1.  With these the small-strain
limit is the linear gel of :mod:`ngcrack.physics.law` with the Poisson ratio :attr:`GelLaw.nu`.

Every tensor function takes 3 x 3 deformation gradients, either NGSolve CoefficientFunctions
(``ngs.CF(..., dims=(3, 3))``; :func:`plane_deformation` builds one from an in-plane 2 x 2 and
F33 = lam3) or numpy arrays of shape (..., 3, 3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import ClassVar

import numpy as np

__all__ = ["GelLaw", "BOLTZMANN", "WATER_VOLUME", "plane_deformation", "far_potential", "undrained_energy",
           "j_elastic", "drained_pure_shear", "slow_limit"]

BOLTZMANN = 1.380649e-23
"""k_B in J/K (SI, exact)."""
WATER_VOLUME = 3.0e-29
"""Omega of a water molecule in m^3 (Hong et al. 2008)."""

N_OMEGA_RANGE = (1e-6, 0.5)
CHI_RANGE = (-1.0, 2.0)
MU0_RANGE = (-5.0, 1.0)
STRETCH_RANGE = (1.0, 4.0)
_LAM_GRID = np.geomspace(1e-9, 1e5, 4001)  # lam - 1 of the scan for free-swelling roots


def _check_in(name: str, value: float, low: float, high: float) -> float:
    """``value`` as a float, or a ValueError naming ``name`` and the range [low, high]."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r} must be a number in [{low:g}, {high:g}]") from None
    if not (math.isfinite(x) and low <= x <= high):
        raise ValueError(f"{name} = {value!r} must lie in [{low:g}, {high:g}]")
    return x


def _swelling_equation(lam, n_omega, chi, mu0):
    """mu(lam I)/kT - mu0/kT of the free-swollen state (section 14):
    ln(1 - lam^-3) + lam^-3 + chi lam^-6 + N Omega (lam^-1 - lam^-3) - mu0."""
    x = lam ** -3.0
    return np.log1p(-x) + x + chi * x * x + n_omega * (1.0 / lam - x) - mu0


def _roots(fun) -> list[float]:
    """Every root of ``fun(lam)`` on lam in (1, 1e5]: a scan for sign changes, then bisection."""
    lam = 1.0 + _LAM_GRID
    with np.errstate(all="ignore"):
        values = fun(lam)
    sign = np.sign(values)
    roots = []
    for i in np.nonzero(sign[:-1] * sign[1:] < 0)[0]:
        a, b = lam[i], lam[i + 1]
        fa = fun(a)
        for _ in range(200):
            m = 0.5 * (a + b)
            fm = fun(m)
            if fm == 0.0 or b - a < 4e-16 * m:
                break
            if np.sign(fm) == np.sign(fa):
                a, fa = m, fm
            else:
                b = m
        roots.append(float(0.5 * (a + b)))
    return roots


def _single_root(fun, what: str) -> float:
    """The one root of ``fun(lam)`` on lam in (1, 1e5], or a ValueError saying there is none or several."""
    roots = _roots(fun)
    if not roots:
        raise ValueError(f"no free-swelling solution: {what} has no root for 1 < lam0 <= 1e5")
    if len(roots) > 1:
        listed = ", ".join(f"{r:.4g}" for r in roots)
        raise ValueError(f"no unique free-swelling solution: {what} has roots lam0 = {listed} "
                         "(a volume phase transition)")
    return roots[0]


def _is_cf(x) -> bool:
    import ngsolve as ngs

    return isinstance(x, ngs.CoefficientFunction)


class _Ops:
    """det, inverse transpose, F:F and log for numpy arrays (..., 3, 3) or NGSolve CFs."""

    def __init__(self, F):
        self.cf = _is_cf(F)
        if self.cf:
            import ngsolve as ngs

            self.ngs = ngs

    def det(self, F):
        return self.ngs.Det(F) if self.cf else np.linalg.det(F)

    def inv_t(self, F):
        return self.ngs.Inv(F).trans if self.cf else np.swapaxes(np.linalg.inv(F), -1, -2)

    def ddot(self, A, B):
        return self.ngs.InnerProduct(A, B) if self.cf else np.einsum("...ij,...ij->...", A, B)

    def log(self, x):
        return self.ngs.log(x) if self.cf else np.log(x)

    def sqrt(self, x):
        if self.cf:
            return self.ngs.sqrt(x)
        with np.errstate(invalid="ignore"):
            return np.sqrt(x)

    def log1p_minus(self, y):
        """ln(1 + y) - y, by its series where |y| < 1e-2 (where ln(1 + y) - y loses its digits)."""
        series = y * y * (-1 / 2 + y * (1 / 3 + y * (-1 / 4 + y * (1 / 5 + y * (-1 / 6 + y * (1 / 7 + y * (-1 / 8)))))))
        if self.cf:
            ngs = self.ngs
            return ngs.IfPos(y * y - 1e-4, ngs.log(1.0 + y) - y, series)
        y = np.asarray(y, dtype=float)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(y * y > 1e-4, np.log1p(y) - y, series)

    def scale(self, s, A):
        """s A for a scalar field s."""
        return s * A if self.cf else np.asarray(s)[..., None, None] * A


def plane_deformation(F2, lam3=1.0):
    """The 3 x 3 deformation gradient diag(F2, lam3) of a plane state: F2 the in-plane 2 x 2
    (a CF or an array (..., 2, 2)), lam3 = F33 (1 in plane strain)."""
    if _is_cf(F2):
        import ngsolve as ngs

        return ngs.CF((F2[0, 0], F2[0, 1], 0, F2[1, 0], F2[1, 1], 0, 0, 0, lam3), dims=(3, 3))
    F2 = np.asarray(F2, dtype=float)
    F = np.zeros(F2.shape[:-2] + (3, 3))
    F[..., :2, :2] = F2
    F[..., 2, 2] = lam3
    return F


@dataclass(frozen=True, kw_only=True)
class GelLaw:
    """A polymer gel of Flory-Rehner elasticity and Flory-Huggins mixing (section 14 of the
    formulation; Hong et al. 2008), free energy per dry volume, Legendre-transformed in mu:

        W^(F, mu) = (N kT/2)(F:F - 3 - 2 ln J) + (kT/Omega)[(J - 1) ln((J - 1)/J) + chi (J - 1)/J]
                    - (mu/Omega)(J - 1),       J = det F = 1 + Omega C.

    Parameters
    ----------
    N_Omega
        N Omega, in [1e-6, 0.5]: the polymer network's chain density times the solvent's
        molecular volume.
    chi
        The Flory-Huggins interaction parameter, in [-1, 2].
    mu0
        The chemical potential of the bath the gel swells in, in kT, in [-5, 1]; 0 is pure solvent.
        The gel must have exactly one free-swelling state at mu0 with 0 <= nu < 1/2.
    """

    N_Omega: float
    chi: float
    mu0: float = 0.0
    name: ClassVar[str] = "gel"
    """The law's name (``law`` of a problem's ``to_dict()``, ``--law gel``)."""

    def __post_init__(self):
        object.__setattr__(self, "N_Omega", _check_in("N_Omega", self.N_Omega, *N_OMEGA_RANGE))
        object.__setattr__(self, "chi", _check_in("chi", self.chi, *CHI_RANGE))
        object.__setattr__(self, "mu0", _check_in("mu0", self.mu0, *MU0_RANGE))
        nu = self.nu  # solves the swelling equation: raises if there is no (unique) free-swelling state
        if not 0.0 <= nu < 0.5:
            raise ValueError(f"N_Omega = {self.N_Omega:g}, chi = {self.chi:g}, mu0 = {self.mu0:g} give the "
                             f"linearised Poisson ratio nu = {nu:.6g}, outside [0, 0.5) (unstable or auxetic "
                             "swollen state)")

    # --- free swelling and linearisation (Bouklas & Huang 2012, eqs 3.7-3.17) -----------------
    @cached_property
    def lam0(self) -> float:
        """The free-swelling stretch lam0 (dry to swollen, F = lam0 I, s = 0) at mu0: the root of
        mu0/kT = ln(1 - lam0^-3) + lam0^-3 + chi lam0^-6 + N Omega (lam0^-1 - lam0^-3)."""
        n, chi, mu0 = self.N_Omega, self.chi, self.mu0
        return _single_root(lambda lam: _swelling_equation(lam, n, chi, mu0),
                            f"the swelling equation at N_Omega = {n:g}, chi = {chi:g}, mu0 = {mu0:g}")

    @property
    def G(self) -> float:
        """The linearised shear modulus of the swollen gel, G Omega/kT = N Omega/lam0 (G = N kT/lam0)."""
        return self.N_Omega / self.lam0

    @property
    def _b(self) -> float:
        lam0, n = self.lam0, self.N_Omega
        return 1.0 / (lam0 ** 2 * (lam0 ** 3 - 1.0)) + n / lam0 ** 2 - 2.0 * self.chi / lam0 ** 5

    @property
    def nu(self) -> float:
        """The linearised (drained) Poisson ratio,
        nu = 1/2 - (N Omega/2) [1/(lam0^2 (lam0^3 - 1)) + N Omega/lam0^2 - 2 chi/lam0^5]^-1."""
        return 0.5 - 0.5 * self.N_Omega / self._b

    @property
    def D_star(self) -> float:
        """The plane-strain effective diffusivity over the solvent's D (of the flux
        j = -(c D/kT) grad mu): D*/D = 2(1 - nu)(lam0^3 - 1) N Omega / ((1 - 2 nu) lam0^4)."""
        nu, lam0 = self.nu, self.lam0
        return 2.0 * (1.0 - nu) * (lam0 ** 3 - 1.0) * self.N_Omega / ((1.0 - 2.0 * nu) * lam0 ** 4)

    @property
    def D_star_s(self) -> float:
        """The plane-stress effective diffusivity over D: D*_s/D = D*/(2(1 - nu) D) (2.14)."""
        return self.D_star / (2.0 * (1.0 - self.nu))

    def mobility(self, condition: str) -> float:
        """M0 G Omega^2/D* of the condition (the linear law's mobility at the same nu, D* = 1 of
        the condition): 1 - 2nu in plane stress (2.14), (1 - 2nu)/(2(1 - nu)) in plane strain."""
        nu = self.nu
        if condition == "stress":
            return 1.0 - 2.0 * nu
        if condition == "strain":
            return (1.0 - 2.0 * nu) / (2.0 * (1.0 - nu))
        raise ValueError(f"condition = {condition!r} must be 'stress' or 'strain'")

    @classmethod
    def from_measured(cls, *, shear_modulus: float, poisson_ratio: float, molecular_volume: float = WATER_VOLUME,
                      temperature: float = 298.0, mu0: float = 0.0) -> GelLaw:
        """The gel with the measured linearised shear modulus G (Pa) and drained Poisson ratio
        nu of the swollen state at mu0 (kT), for a solvent of molecular volume Omega (m^3) at
        the temperature T (K): N Omega = (G Omega/kT) lam0 and chi from the nu relation, lam0
        the root of the swelling equation with both substituted.  Two gels can share G and nu
        (the second swells more, with a smaller, often negative chi): the one of smaller lam0 is
        returned."""
        g = _check_in("shear_modulus", shear_modulus, 1e-3, 1e12)
        nu = _check_in("poisson_ratio", poisson_ratio, 0.0, 0.4999999)
        omega = _check_in("molecular_volume", molecular_volume, 1e-31, 1e-25)
        temp = _check_in("temperature", temperature, 1.0, 1e4)
        mu0 = _check_in("mu0", mu0, *MU0_RANGE)
        g_hat = g * omega / (BOLTZMANN * temp)  # G Omega/kT

        def n_and_chi(lam):
            n = g_hat * lam
            chi = 0.5 * lam ** 5 * (1.0 / (lam ** 2 * (lam ** 3 - 1.0)) + n / lam ** 2 - n / (1.0 - 2.0 * nu))
            return n, chi

        def fun(lam):
            n, chi = n_and_chi(lam)
            return _swelling_equation(lam, n, chi, mu0)

        gels = []
        for lam0 in _roots(fun):
            n, chi = n_and_chi(lam0)
            try:
                gels.append(cls(N_Omega=n, chi=chi, mu0=mu0))
            except ValueError:  # outside the law's ranges, or not the gel's only free-swelling state
                continue
        if not gels:
            raise ValueError(f"no gel of this law has G = {g:g} Pa and nu = {nu:g} at T = {temp:g} K, "
                             f"Omega = {omega:g} m^3 (G Omega/kT = {g_hat:.4g}): no free-swelling solution")
        return min(gels, key=lambda gel: gel.lam0)

    # --- the dry-reference law, kT/Omega units --------------------------------------------------
    def free_energy(self, F, mu):
        """W^(F, mu) per dry volume in kT/Omega (the class docstring), F from the dry state
        (3 x 3), mu in kT."""
        ops = _Ops(F)
        J = ops.det(F)
        n, chi = self.N_Omega, self.chi
        return (0.5 * n * (ops.ddot(F, F) - 3.0 - 2.0 * ops.log(J))
                + (J - 1.0) * ops.log((J - 1.0) / J) + chi * (J - 1.0) / J - mu * (J - 1.0))

    def nominal_stress(self, F, mu):
        """s = dW^/dF = N kT (F - F^-T) + (kT/Omega)[ln(1 - 1/J) + 1/J + chi/J^2 - mu/kT] J F^-T,
        in kT/Omega, F from the dry state (3 x 3), mu in kT."""
        ops = _Ops(F)
        J = ops.det(F)
        Fit = ops.inv_t(F)
        p = ops.log(1.0 - 1.0 / J) + 1.0 / J + self.chi / (J * J) - mu
        return self.N_Omega * (F - Fit) + ops.scale(p * J, Fit)

    # --- the swollen reference, the strip's normalisation ---------------------------------------
    def pressure(self, d, mu_n):
        """P = (lam0 d/N Omega)[ln(1 - 1/J) + 1/J + chi/J^2 - mu/kT] with J = lam0^3 d and
        mu = mu0 + (N Omega/lam0) mu_n, written as a difference from the free-swollen state so that
        it keeps its digits at small strain: the pressure-like factor of :meth:`stress`, with d = det Fs.
        ``d`` and ``mu_n`` CFs or numpy arrays."""
        ops = _Ops(d)
        lam0, n, chi = self.lam0, self.N_Omega, self.chi
        J0 = lam0 ** 3
        J = J0 * d
        # g'(J) - g'(J0), g'(J) = ln(1 - 1/J) + 1/J + chi/J^2, the logarithm of a ratio near 1 (its
        # digits); the factor sqrt(J - 1)/sqrt(J - 1) is 1 for J > 1 and NaN below the dry volume, so
        # that a Newton iterate that inverts or over-compresses the gel is refused by the line search
        root = ops.sqrt(J - 1.0)
        ratio = (J - 1.0) * J0 / ((J0 - 1.0) * J) * (root / root)
        dg = ops.log(ratio) + (1.0 / J - 1.0 / J0) + chi * (1.0 / (J * J) - 1.0 / J0 ** 2)
        # g'(J0) - mu0 = -N Omega (lam0^-1 - lam0^-3) (the swelling equation)
        return (lam0 * d / n) * dg - d * (1.0 - lam0 ** -2) - d * mu_n

    def stress(self, Fs, mu_n):
        """The nominal stress of the swollen reference over G, dW~/dFs:
        s/G = Fs - Fs^-T/lam0^2 + P Fs^-T, P = (lam0 d/N Omega)[ln(1 - 1/J) + 1/J + chi/J^2 - mu0/kT]
        - d mu_n, d = det Fs, J = lam0^3 d; Fs (3 x 3) from the swollen state, mu_n = (mu - mu0)/(Omega G)."""
        ops = _Ops(Fs)
        d = ops.det(Fs)
        Fit = ops.inv_t(Fs)
        return Fs - Fit / self.lam0 ** 2 + ops.scale(self.pressure(d, mu_n), Fit)

    def energy(self, Fs, mu_n):
        """W~/G: the energy per swollen volume over G, zero at Fs = I, mu_n = 0,
        W~ = [W^(lam0 Fs, mu) - W^(lam0 I, mu0)]/lam0^3 + Omega G mu_n (1 - lam0^-3)/Omega, so that
        dW~/dmu_n = -(d - 1) = -Omega(c - c0) and dW~/dFs = :meth:`stress`."""
        ops = _Ops(Fs)
        lam0, n, chi = self.lam0, self.N_Omega, self.chi
        d = ops.det(Fs)
        J0 = lam0 ** 3
        J = J0 * d
        elastic = 0.5 * (ops.ddot(Fs, Fs) - 3.0) - ops.log(d) / lam0 ** 2
        # mixing: g(J) - g(J0) - mu0 (J - J0), g(J) = (J - 1) ln(1 - 1/J) + chi (1 - 1/J), written
        # without the cancellation of O(1) terms: with delta = J - J0, y = delta/(J (J0 - 1)),
        # g - g0 - g'(J0) delta = (J - 1)(ln(1 + y) - y) + delta^2/(J J0 (J0 - 1)) - chi delta^2/(J J0^2),
        # and g'(J0) - mu0 = -N Omega (1/lam0 - 1/lam0^3) (the swelling equation)
        delta = J - J0
        y = delta / (J * (J0 - 1.0))
        second = ((J - 1.0) * ops.log1p_minus(y) + delta * delta / (J * J0 * (J0 - 1.0))
                  - chi * delta * delta / (J * J0 ** 2))
        mixing = second - n * (1.0 / lam0 - 1.0 / J0) * delta
        scale = lam0 ** 2 * n  # lam0^3 G Omega/kT
        return elastic + mixing / scale - mu_n * (d - 1.0)

    def volume_change(self, Fs):
        """Omega(c - c0) = det Fs - 1, per swollen volume (molecular incompressibility)."""
        return _Ops(Fs).det(Fs) - 1.0

    def relative_mobility(self, Fs):
        """m/m0 = (det Fs - lam0^-3)/(1 - lam0^-3): the solvent content c det Fs of the
        flux J = -(D c det Fs/kT) Fs^-1 Fs^-T Grad mu relative to the swollen state."""
        x = self.lam0 ** -3
        return (_Ops(Fs).det(Fs) - x) / (1.0 - x)


# --- far fields and closed forms of the strip (lam = 1 + Delta/h) -----------------------------------
def far_potential(stretch: float) -> float:
    """mu_inf/(Omega G) = lam^-2 - 1 of the undrained pure shear ahead of the tip (J fixed at the
    swollen value, F = diag(1, lam, 1/lam)): -2 eps_inf at small strain."""
    return stretch ** -2 - 1.0


def undrained_energy(stretch: float) -> float:
    """W_undrained/G = (lam^2 + lam^-2 - 2)/2 per swollen volume (incompressible neo-Hookean pure shear)."""
    return 0.5 * (stretch ** 2 + stretch ** -2 - 2.0)


def j_elastic(stretch: float) -> float:
    """J_e/(G h) = lam^2 + lam^-2 - 2 (the undrained strip's energy per crack advance; 4 eps^2 at small strain)."""
    return stretch ** 2 + stretch ** -2 - 2.0


def drained_pure_shear(law: GelLaw, stretch: float, condition: str = "stress") -> tuple[float, float]:
    """(lateral stretch, W~/G) of the drained pure shear at mu = mu0: plane stress Fs = diag(1, lam, lam3)
    with s33 = 0, plane strain Fs = diag(lam1, lam, 1) with s11 = 0 (the same state, axes 1 and 3 swapped)."""
    lam = _check_in("stretch", stretch, *STRETCH_RANGE)
    axis = {"stress": 2, "strain": 0}.get(condition)
    if axis is None:
        raise ValueError(f"condition = {condition!r} must be 'stress' or 'strain'")

    def fs(t):
        F = np.diag([1.0, lam, 1.0])
        F[axis, axis] = t
        return F

    def s_lat(t):
        return law.stress(fs(t), 0.0)[axis, axis]

    a, b = 0.2, 1.0  # s_lat is increasing in t; at t = 1 it is >= 0 for lam >= 1
    while s_lat(a) > 0:
        a *= 0.5
    fa = s_lat(a)
    for _ in range(200):
        m = 0.5 * (a + b)
        fm = s_lat(m)
        if b - a < 1e-15:
            break
        if np.sign(fm) == np.sign(fa):
            a, fa = m, fm
        else:
            b = m
    t = 0.5 * (a + b)
    return t, float(law.energy(fs(t), 0.0))


def slow_limit(law: GelLaw, stretch: float, condition: str = "stress") -> float:
    """J*/J_e of the slow crack (Pe -> 0) at any stretch: W~_drained(lam)/W_undrained(lam), the drained
    pure shear (:func:`drained_pure_shear`) over the undrained one; 1/(2(1 - nu)) as lam -> 1 (C.3)."""
    return drained_pure_shear(law, stretch, condition)[1] / undrained_energy(stretch)
