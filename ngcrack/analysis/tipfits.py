"""Crack-tip parameters K_I, T, kappa, mu_tip from a strip solution: the fits of Section 4.

Everything here reads the live high-order solution (``result.solution``, kept by
``ngcrack.solve(..., keep_solution=True)`` or rebuilt by
:func:`ngcrack.io.results.restore_solution`) and reports in the paper's normalisation:
stress / (G eps_inf), mu / (Omega G eps_inf), Omega (c - c0) / eps_inf,
K / (G eps_inf sqrt(h)), lengths / h.

The fits (Section 4 of the paper, formulas in :mod:`ngcrack.physics.asymptotics`):

- K_I from J* by (4.9) (``result.KI_over_Ke``), and independently by a least-squares
  fit of the upper-face displacement u2(r, pi) = A r^(1/2) + B r^(3/2): (4.5) and its
  first correction (the r^1 term vanishes on the face: T and mu_tip give uniform
  strains, hence no u2 there).
- T from the interaction integral with Kfouri's point-force field (:func:`t_interaction`),
  path independent, with the error bar from small domains near the tip
  (:func:`fit_t_interaction`); with a cohesive zone (whose tip field is not (4.1)) from
  sigma11 - sigma22 on the angles where the singular parts cancel exactly (f11 = f22 at
  theta = 0, 2 pi/3, pi): a fit T + b r^(1/2) + c r with T common to the angles; by default
  2 pi/3 and pi, because the ligament stress (theta = 0) is the least accurate part of the
  discrete solution (see :data:`T_ANGLES`).
- kappa (immersed faces, mu_tip = 0) and mu_tip (not immersed, kappa = 3): linear
  least squares of (4.7) on several angles per radius, with K_I from J*, then
  extrapolated to r -> 0 over the annulus (see :func:`fit_chemical_potential`).
- Omega c1 of (4.6) on the crack face, to check the link (4.8).

Each fit runs over a window r_min <= r <= r_max (:func:`fit_windows`) chosen from what the
mesh resolves (a few innermost element sizes out, :data:`MESH_CLEARANCE`) and inside the
asymptotic region r << L = min(h, l_ss) (:data:`ASYMPTOTIC_LIMIT`), and outside a cohesive
zone; it reports its relative residual, the window and an error bar (:func:`error_bar`:
the spread over the neighbouring window, or the residual bound), to which a richer solve adds
the discretisation part (:func:`with_discretization_error`: 3 times the change of the parameter
to it).  A parameter the mesh does not resolve is marked (``Fit.resolved`` False, value NaN, its
reason in :meth:`TipParameters.unresolved_reasons`).  ``ngcrack run`` fits on the solves of
:func:`ngcrack.inputs.discretization.tip_fit_discretizations`.  The coverage of the error bars is checked
by ``benchmarks/tip_fit_errors.py`` (fit part alone) and ``benchmarks/estimate_coverage.py``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..fem.sampling import tip_element_size
from ..physics import asymptotics as asy
from ..physics.tipwindows import (
    ASYMPTOTIC_LIMIT,
    MESH_CLEARANCE,
    SHIFT,
    SPREAD_FACTOR,
    UNRESOLVED_ABOVE,
    WINDOW,
    ZONE_CLEARANCE,
    fit_windows_for,
    least_squares,
    window_error,
)
from .evaluation import evaluate, live_solution

__all__ = ["Fit", "TipParameters", "TIP_FITS", "TIP_ANNULUS", "ZONE_CLEARANCE", "TIP_NORMALISATION",
           "MESH_CLEARANCE", "ASYMPTOTIC_LIMIT", "UNRESOLVED_ABOVE", "WINDOW", "SHIFT", "SPREAD_FACTOR",
           "T_ANGLES", "T_SMALL_DOMAINS", "T_DOMAIN_CLEARANCE", "tip_annulus", "fit_opening", "fit_t_stress",
           "t_interaction", "fit_t_interaction", "fit_chemical_potential", "fit_concentration_constant",
           "innermost_element_size", "fit_windows", "error_bar", "fit_tip_parameters", "DISCRETIZATION_SAFETY",
           "with_discretization_error", "unresolved_reason"]

TIP_ANNULUS = {"opening": (1e-2, 1e-1), "T": (1e-2, 1e-1), "c1": (1e-2, 1e-1),
               "mu": (1e-3, 1e-2)}
"""Annuli (r_min/L, r_max/L) of each fit, L = min(h, l_ss), of :func:`tip_annulus`, for
studies with a fixed annulus (``benchmarks/tip_annulus.py``); :func:`fit_tip_parameters`
chooses its windows from the mesh instead (:func:`fit_windows`).  With them: the
stress-based fits (T, c1) need r >= 1e-2 L: closer in, the discrete stresses carry
the pollution of the innermost elements (T moved by 0.1-0.3 G eps_inf between orders 5
and 7 on [1e-3, 1e-2] L).  mu converges much faster than the stresses, and the mu
fits need small r/l_ss (mu_tip at Pe = 1e5 moved from 0.39 to 0.21 between
[1e-3, 1e-2] L and [1e-2, 1e-1] L), so they use [1e-3, 1e-2] L.  These assume the
default tip refinement (innermost elements below 1e-3 L, Discretization.tip_depth)."""

TIP_NORMALISATION = {
    "KI": "K_I / (G eps_inf sqrt(h))",
    "T": "T / (G eps_inf)",
    "kappa": "kappa of (4.7), dimensionless",
    "mu_tip": "mu_tip / (Omega G eps_inf)",
    "c1": "Omega c1 / eps_inf, the constant of (4.6)",
}


@dataclass(frozen=True)
class Fit:
    """One least-squares fit: the parameter, its relative residual
    ||f - model|| / ||f|| over the ``npoints`` sampled values, and the annulus.

    ``error`` is the error bar of ``value`` (:func:`error_bar`: the spread over the
    neighbouring annuli and the residual bound, whichever is larger; NaN when not
    estimated); ``resolved`` is False when the mesh and the asymptotic region leave no
    annulus for the fit or the error bar exceeds :data:`UNRESOLVED_ABOVE`: then
    ``value`` is NaN and ``fitted`` keeps the least-squares number (for studies only).
    ``bound`` is ||f - model|| times the norm of the row of the pseudo-inverse that
    gives the parameter: how far the parameter moves if the misfit were data error.

    ``error`` = ``fit_error`` + ``discretization_error``: the fit's own bar (windows and
    residual, :func:`error_bar`) and :data:`DISCRETIZATION_SAFETY` times the change of the
    parameter to a richer solve (:func:`fit_tip_parameters` with ``richer``; NaN without one).
    ``limit`` is the largest bar that counts as resolved (absolute), ``window_ok`` False when
    the mesh and the asymptotic region leave no fit window.
    """

    value: float
    residual: float
    r_min: float
    r_max: float
    npoints: int
    bound: float = float("nan")
    error: float = float("nan")
    resolved: bool = True
    fitted: float = float("nan")
    fit_error: float = float("nan")
    discretization_error: float = float("nan")
    limit: float = float("nan")
    window_ok: bool = True


@dataclass
class TipParameters:
    """K_I, T, kappa, mu_tip of (4.1)-(4.7), normalised as :data:`TIP_NORMALISATION`.

    ``KI`` is from J* (4.9); ``KI_opening`` the independent fit of (4.5).
    ``kappa`` is fitted for immersed faces (3 is imposed otherwise); ``mu_tip`` for
    not-immersed faces (0 otherwise).  ``c1`` is the constant of (4.6) fitted on
    the crack face, to compare with (4.8) (``c1_from_4_8``).
    """

    faces: str
    KI: float
    KI_opening: Fit
    T: Fit
    kappa: Fit | None
    mu_tip: Fit | None
    c1: Fit
    c1_from_4_8: float
    KI_error: float = float("nan")
    T_method: str = "fit"

    @property
    def kappa_value(self) -> float:
        return self.kappa.value if self.kappa is not None else 3.0

    @property
    def mu_tip_value(self) -> float:
        return self.mu_tip.value if self.mu_tip is not None else 0.0

    def _mu_fit(self) -> tuple[str, Fit]:
        """The fitted one of kappa (immersed faces) and mu_tip (not immersed) with its name:
        :func:`fit_tip_parameters` sets exactly one of them."""
        if self.kappa is not None:
            return "kappa", self.kappa
        if self.mu_tip is None:
            raise ValueError("TipParameters without a kappa or a mu_tip fit")
        return "mu_tip", self.mu_tip

    def fits(self) -> dict[str, Fit]:
        """The fitted parameters by their JSON names (:data:`TIP_FITS`), without the
        imposed one (kappa = 3 not immersed, mu_tip = 0 immersed)."""
        out = {"KI_opening": self.KI_opening, "T": self.T, "c1": self.c1}
        name, fit = self._mu_fit()
        out[name] = fit
        return out

    def unresolved(self) -> list[str]:
        """Names (keys of :data:`TIP_FITS`) of the fits reported as unresolved."""
        return [name for name, fit in self.fits().items() if not fit.resolved]

    def unresolved_reasons(self) -> dict[str, str]:
        """Why each fit of :meth:`unresolved` is: no fit window, or its error bar above the limit
        (:data:`ngcrack.physics.tipwindows.UNRESOLVED_ABOVE`), with the least-squares number."""
        return {name: unresolved_reason(fit) for name, fit in self.fits().items() if not fit.resolved}

    def summary(self) -> dict:
        """The keys added to ``ngcrack run --json`` (and to ``Result.summary()`` when the
        result carries tip fields).  An unresolved parameter and its error bar are
        ``None``; the error bars are NaN (``None`` in JSON) where none was estimated."""

        def value(fit):
            return fit.value if fit.resolved else None

        def error(fit):
            return fit.error if fit.resolved else None

        _, mu_fit = self._mu_fit()
        out = {
            "KI_norm": self.KI,
            "KI_norm_error": self.KI_error,
            "KI_opening_norm": value(self.KI_opening),
            "KI_opening_norm_error": error(self.KI_opening),
            "KI_opening_residual": self.KI_opening.residual,
            "T_norm": value(self.T),
            "T_norm_error": error(self.T),
            "T_residual": self.T.residual,
            "T_method": self.T_method,
            "kappa": value(self.kappa) if self.kappa is not None else None,
            "kappa_error": error(self.kappa) if self.kappa is not None else None,
            "kappa_residual": self.kappa.residual if self.kappa is not None else None,
            "mu_tip_norm": value(self.mu_tip) if self.mu_tip is not None else 0.0,
            "mu_tip_norm_error": error(self.mu_tip) if self.mu_tip is not None else 0.0,
            "mu_tip_residual": self.mu_tip.residual if self.mu_tip is not None else None,
            "c1_norm": value(self.c1),
            "c1_norm_error": error(self.c1),
            "c1_from_4_8_norm": self.c1_from_4_8 if math.isfinite(self.c1_from_4_8) else None,
            "tip_annulus": [self.KI_opening.r_min, self.KI_opening.r_max],
            "T_domains": [self.T.r_min, self.T.r_max],
            "mu_annulus": [mu_fit.r_min, mu_fit.r_max],
            "tip_unresolved": self.unresolved(),
            "tip_unresolved_reasons": self.unresolved_reasons(),
        }
        return out


def unresolved_reason(fit: Fit) -> str:
    """One sentence on why ``fit`` is unresolved (see :meth:`TipParameters.unresolved_reasons`)."""
    where = f"r in [{fit.r_min:.2g}, {fit.r_max:.2g}] h"
    if not fit.window_ok or fit.npoints == 0:
        return (f"no fit window: the mesh's innermost elements and the asymptotic region r <= 0.1 min(h, l_ss) "
                f"(or a cohesive zone) leave no room for the window {where} and its neighbour")
    if not math.isfinite(fit.error):
        return f"no error bar ({fit.fitted:.4g} from {where})"
    parts = f"fit {fit.fit_error:.2g}" + (f" + discretisation {fit.discretization_error:.2g}"
                                           if math.isfinite(fit.discretization_error) else "")
    return (f"error bar {fit.error:.2g} ({parts}) exceeds {fit.limit:.2g} "
            f"({fit.fitted:.4g} from {where})")


TIP_FITS = {"KI_opening": "KI_opening_norm", "T": "T_norm", "kappa": "kappa",
            "mu_tip": "mu_tip_norm", "c1": "c1_norm"}
"""The fitted crack-tip parameters and their JSON keys; each has ``<key>_error`` (the
error bar, ``kappa_error`` for kappa) and, when unresolved, ``None`` with its name in
``tip_unresolved`` and its reason in ``tip_unresolved_reasons``."""


# -- annulus --------------------------------------------------------------------------------
def tip_annulus(problem, quantity: str = "opening", *, cohesive_length: float | None = None,
                bounds: tuple[float, float] | None = None) -> tuple[float, float]:
    """(r_min, r_max) / h of the fit of ``quantity`` (a key of :data:`TIP_ANNULUS`):
    ``bounds`` (default ``TIP_ANNULUS[quantity]``) times L = min(h, l_ss).

    The asymptotic forms hold for r << min(h, l_ss) up to o(r/l_ss), and outside a
    cohesive zone, r >> l_c: with a cohesive length r_min >= ``ZONE_CLEARANCE`` l_c
    (10 l_c, 100 l_c for mu) is enforced; when that passes r_max, the annulus becomes
    the decade above r_min, up to 0.1 L.
    """
    if bounds is None:
        if quantity not in TIP_ANNULUS:
            raise ValueError(f"quantity = {quantity!r} is not one of {', '.join(map(repr, TIP_ANNULUS))}")
        bounds = TIP_ANNULUS[quantity]
    L = min(1.0, problem.diffusion_length)
    lo, hi = bounds[0] * L, bounds[1] * L
    if cohesive_length is not None:
        if not cohesive_length > 0:
            raise ValueError(f"cohesive_length = {cohesive_length!r} must be > 0")
        clearance = ZONE_CLEARANCE.get(quantity, 10.0)
        lo = max(lo, clearance * cohesive_length)
        if lo >= hi:  # a decade beyond the clearance, while the asymptotic forms still hold
            hi = min(10.0 * lo, 0.1 * L)
        if not lo < hi:
            raise ValueError(f"no annulus for {quantity} between {clearance:g} l_c = "
                             f"{clearance * cohesive_length:g} and {bounds[1]:g} min(h, l_ss) = {hi:g}")
    return lo, hi


# -- fits -----------------------------------------------------------------------------------
def fit_opening(result, annulus: tuple[float, float], *, n: int = 40) -> Fit:
    """K_I/(G eps sqrt h) from u2(r, pi) = A r^(1/2) + B r^(3/2), K = A E~ sqrt(2 pi)/4 (4.5)."""
    p = result.problem
    r = np.geomspace(*annulus, n)
    u2 = evaluate(result, ["u2"], r, math.pi)["u2"]
    coef, residual, bound = least_squares([np.sqrt(r), r ** 1.5], u2, bound=True)
    factor = asy.opening_stress_intensity(1.0, e_tilde=asy.e_tilde(p.poisson_ratio, p.condition))
    return Fit(float(coef[0] * factor), residual, *annulus, n, bound=bound * factor)


T_ANGLES = (2 * math.pi / 3, math.pi)
"""Angles of the T fit, where f11 = f22 so that the singular parts of sigma11 - sigma22
cancel exactly: theta = 0, 2 pi/3, pi.  theta = 0 (the ligament) is left out by default:
there sigma22 is the normal derivative of u2 at a Dirichlet boundary, and at
Pe = 10 its T moved by 0.25 G eps_inf between orders 5 and 8, against 0.02 on the
other two angles (README, "Crack-tip fields")."""


def fit_t_stress(result, annulus: tuple[float, float], *, n: int = 40, angles=T_ANGLES,
                 zone: bool | None = None) -> Fit:
    """T/(G eps) from sigma11 - sigma22 = T + b_k r^(1/2) + c_k r on the angles theta_k,
    T common to all of them (4.1); on theta = pi this is sigma11 alone (sigma22 = 0 on
    the traction-free face).

    Outside a cohesive zone (``zone``; default: whether the problem has one) the field
    also holds the Williams terms r^-1 and r^(-3/2) that a crack without a process zone
    cannot have; they are fitted too (at Pe = 10, l_c/h = 1e-5 on
    [100, 1000] l_c: T = -0.58 (residual 4e-2) without them, -1.09 (residual 1.2e-3)
    with them, against -1.03 to -1.09 without the zone).
    """
    if zone is None:
        zone = getattr(result.problem, "cohesive_length", None) is not None
    r = np.geomspace(*annulus, n)
    columns = [np.sqrt(r), r] + ([1.0 / r, r ** -1.5] if zone else [])
    m = len(columns)
    blocks, data = [], []
    for k, theta in enumerate(angles):
        v = evaluate(result, ["sigma11", "sigma22"], r, theta)
        data.append(v["sigma11"] - v["sigma22"])
        nuisance = np.zeros((n, m * len(angles)))
        for j, column in enumerate(columns):
            nuisance[:, m * k + j] = column
        blocks.append(np.column_stack([np.ones_like(r), nuisance]))
    A = np.vstack(blocks)
    coef, residual, bound = least_squares(list(A.T), np.concatenate(data), bound=True)
    return Fit(float(coef[0]), residual, *annulus, A.shape[0], bound=bound)


def t_interaction(result, radii) -> np.ndarray:
    """T/(G eps_inf) from the interaction integral of the solution with the point-force
    field of :func:`ngcrack.physics.asymptotics.point_force_field` (Kfouri), over the domains of
    the J* weights q = (1 - r^2/r1^2)^4 of radii ``radii`` / h (one value per radius).

    The law sigma = C eps - beta mu I is the drained elastic one with mu in the role of a
    temperature, so with P_b = sigma_ab u'_a,1 + sigma'_ab u_a,1 - sigma'_ac eps_ac delta_1b
    (primes: the auxiliary field, sigma' = C eps') div P = -beta mu dtr(eps')/dx1, and

        M = int_A P_b dq/dx_b dA - int_A q beta (mu - mu(0)) dtr(eps')/dx1 dA  = T / E~,

    over the upper half, doubled (the faces are traction free for both fields, and on the
    ligament sigma12 = u2 = sigma'12 = sigma'22 = u'2 = 0).  mu(0), the tip value, can be
    taken out because dtr(eps')/dx1 ~ cos(2 theta)/r^2 integrates to zero over each half
    circle; what is left is integrable (~ r^-1/2).  No cohesive zone: there the tip field
    is not (4.1).
    """
    import ngsolve as ngs

    from ..physics.forms import IDENTITY, strain
    from ..physics.jintegral import weight

    sol = live_solution(result)
    law, mesh = sol["law"], sol["mesh"]
    u1, u2, mu = sol["gfu"].components
    lam, beta = law.stress_coefficients()
    aux = asy.point_force_field(ngs.x, ngs.y, lam=lam, e_tilde=law.e_tilde)
    eps = strain(u1, u2)
    sigma = law.stress(eps, mu, IDENTITY)
    du1 = ngs.CF((ngs.grad(u1)[0], ngs.grad(u2)[0]))
    s11, s22, s12 = aux["sigma11"], aux["sigma22"], aux["sigma12"]
    sigma_aux = ngs.CF((s11, s12, s12, s22), dims=(2, 2))
    flux = sigma * ngs.CF(aux["du1"]) + sigma_aux * du1
    energy = s11 * eps[0, 0] + s22 * eps[1, 1] + 2 * s12 * eps[0, 1]
    mu0 = mu(mesh(0.0, 0.0))
    order = 2 * sol["gfu"].components[0].space.globalorder + 4
    integrands = []
    for radius in radii:
        q, gq = weight(float(radius))
        integrands.append(ngs.InnerProduct(flux, gq) - energy * gq[0] - q * beta * (mu - mu0) * aux["dtr1"])
    # one Integrate of the compiled vector of the integrands: the solution and the auxiliary field
    # evaluated once a point for all the domains (the same values as one Integrate per domain, to
    # 3e-16; docs/notes/speed.md, "One Integrate for all J* domains")
    with ngs.TaskManager():
        values = ngs.Integrate(ngs.CF(tuple(integrands)).Compile(), mesh, order=order) if integrands else []
    return 2.0 * np.atleast_1d(np.asarray(values, dtype=float)) * law.e_tilde / result.problem.applied_strain


T_SMALL_DOMAINS = (3.0, 1.0, 0.3, 0.1, 0.03)
"""Radii r1 / L (L = min(h, l_ss)) of the small domains whose spread gives the error bar of
T from the interaction integral, those between :data:`T_DOMAIN_CLEARANCE` s0 and half the
smallest J* radius.  The large J* domains agree to 1e-5 even where T is off by 1 (the
error sits in mu near the tip, r ~ l_ss, inside all of them); the small ones move through
that region (Pe = 1e5, immersed, T on r1 = 3, 1, 0.3, 0.1, 0.03 l_ss: order 5
-1.119 to -1.404 (0.5 h: -1.120), order 7 graded to 1e-5 l_ss -0.979 to -1.025 (-1.006),
order 8 graded to 1e-6 l_ss -1.002 to -1.016 (-1.000))."""
T_DOMAIN_CLEARANCE = 30.0
"""No small domain is narrower than this many innermost element sizes s0."""


def fit_t_interaction(result, *, tip_element: float | None = None) -> Fit:
    """T/(G eps) from :func:`t_interaction`: the mean over the J* domains
    (``result.jintegral_radii``; ``residual`` is their spread (max - min)/|mean|), and the
    values on the small domains of :data:`T_SMALL_DOMAINS` for the error bar
    (:func:`error_bar`; unresolved with fewer than two small domains).  ``r_min``, ``r_max``
    are the smallest and largest domain radii, ``npoints`` the number of domains."""
    p = result.problem
    s0 = innermost_element_size(result) if tip_element is None else tip_element
    L = min(1.0, p.diffusion_length)
    big = tuple(result.jintegral_radii)
    small = [f * L for f in T_SMALL_DOMAINS if T_DOMAIN_CLEARANCE * s0 <= f * L <= 0.5 * min(big)]
    values = t_interaction(result, big + tuple(small))
    T_big, T_small = values[:len(big)], values[len(big):]
    mean = float(T_big.mean())
    spread = float((T_big.max() - T_big.min()) / abs(mean)) if mean != 0 else math.inf
    radii = big + tuple(small)
    base = Fit(mean, spread, float(min(radii)), float(max(radii)), len(radii))
    others = [Fit(float(v), spread, r, r, 1) for v, r in zip(T_small, small)]
    return error_bar([base] + others, ok=len(small) >= 2, threshold=UNRESOLVED_ABOVE["T"])


def _polar_grid(annulus: tuple[float, float], n_r: int, n_theta: int):
    r = np.geomspace(*annulus, n_r)
    theta = np.linspace(0.0, math.pi, n_theta)
    return np.meshgrid(r, theta, indexing="ij")


def fit_chemical_potential(result, annulus: tuple[float, float], *, K: float, n_r: int = 16, n_theta: int = 13):
    """kappa (immersed, mu_tip = 0) or mu_tip (not immersed, kappa = 3) of (4.7).

    With A = h2 K/(sqrt(2 pi) l_ss) from K_I (J*), (4.7) is linear in the free
    parameter p: immersed mu + A sqrt(r) cos(3t/2) = -p A sqrt(r) cos(t/2); not
    immersed mu + A sqrt(r) [cos(3t/2) + 3 cos(t/2)] = p.  The o(r/l_ss) corrections
    make the angular least-squares value p(r) drift linearly in r (kappa
    moves by 0.18 between r = 5e-3 l_ss and 0.15 l_ss at Pe = 10), so p(r) is fitted on
    each radius and then extrapolated, p(r) = p0 + p1 r, to r -> 0.  The residual is
    ||mu - (4.7) with p(r)|| / ||mu|| over the annulus.
    """
    p = result.problem
    r, theta = _polar_grid(annulus, n_r, n_theta)
    mu = evaluate(result, ["mu"], r, theta)["mu"]
    A = asy.h2(p.poisson_ratio, p.condition) * K / (math.sqrt(2 * math.pi) * p.diffusion_length)
    sq = np.sqrt(r)
    if p.immersed:
        column, rhs = -A * sq * np.cos(theta / 2), mu + A * sq * np.cos(1.5 * theta)
    else:
        column, rhs = np.ones_like(r), mu + A * sq * (np.cos(1.5 * theta) + 3 * np.cos(theta / 2))
    per_radius = (column * rhs).sum(axis=1) / (column * column).sum(axis=1)
    radii = r[:, 0]
    (p0, p1), _, bound = least_squares([np.ones_like(radii), radii], per_radius, bound=True)
    fitted = (p0 + p1 * radii)[:, None]
    model = (fitted * column if p.immersed else fitted) + (mu - rhs)
    residual = float(np.linalg.norm(mu - model) / np.linalg.norm(mu))
    return Fit(float(p0), residual, *annulus, mu.size, bound=bound)


def fit_concentration_constant(result, annulus: tuple[float, float], *, n: int = 40) -> Fit:
    """Omega c1/eps of (4.6) on the crack face theta = pi, where the singular part
    (proportional to cos(theta/2)) vanishes: Omega (c - c0) = c1 + b r^(1/2) + c r."""
    r = np.geomspace(*annulus, n)
    c = evaluate(result, ["c"], r, math.pi)["c"]
    coef, residual, bound = least_squares([np.ones_like(r), np.sqrt(r), r], c, bound=True)
    return Fit(float(coef[0]), residual, *annulus, n, bound=bound)


def innermost_element_size(result) -> float:
    """s0 / h: the distance from the tip to its nearest mesh vertex, the size of the
    innermost elements of the geometric tip grading (about tip_size * tip_factor^levels)."""
    return tip_element_size(live_solution(result)["mesh"])


def fit_windows(result, quantity: str, *, cohesive_length: float | None = None,
                tip_element: float | None = None):
    """The fit window and its neighbours for ``quantity`` (a key of :data:`TIP_ANNULUS`),
    chosen from what the mesh resolves and where the asymptotic forms hold.

    The allowed region is r_lo <= r <= r_hi with r_lo = :data:`MESH_CLEARANCE` s0 (s0 =
    :func:`innermost_element_size`), with a cohesive zone also >= :data:`ZONE_CLEARANCE`
    l_c, and r_hi = min(:data:`ASYMPTOTIC_LIMIT` L, ``tip_size``), L = min(h, l_ss).  The
    stress and opening fits take the outermost decade [r_hi/10, r_hi] (the pollution of the
    tip elements decays outward) and compare it with the decade shifted inward by
    :data:`SHIFT`; the mu fits take the innermost decade [r_lo, 10 r_lo] (they need small
    r/l_ss) and compare with the decade shifted outward.

    Returns ``(base, others, ok)``: ``ok`` is False when the region is too narrow for the
    base window and one neighbour (then the parameter is unresolved and ``base`` is the
    window the fit would take).
    """
    p = result.problem
    if cohesive_length is None:
        cohesive_length = getattr(p, "cohesive_length", None)
    s0 = innermost_element_size(result) if tip_element is None else tip_element
    L = min(1.0, p.diffusion_length)
    tip_size = getattr(result.discretization, "tip_size", 1.0)
    return fit_windows_for(quantity, tip_element=s0, length=L, tip_size=tip_size, cohesive_length=cohesive_length)


def error_bar(fits, *, ok: bool, threshold: float, relative: bool = False) -> Fit:
    """The first of ``fits`` (the base window) with its error bar: :data:`SPREAD_FACTOR`
    times the largest difference to the others (the spread over the neighbouring windows)
    or its residual bound (:class:`Fit`), whichever is larger; unresolved (``value`` NaN)
    when ``ok`` is False or the bar exceeds ``threshold`` (relative to |value| with
    ``relative``)."""
    base = fits[0]
    limit = threshold * abs(base.value) if relative else threshold
    error, resolved = window_error(base.value, [f.value for f in fits[1:]], base.bound, ok=ok, limit=limit)
    return replace(base, value=base.value if resolved else float("nan"), error=error,
                   resolved=resolved, fitted=base.value, fit_error=error, limit=limit, window_ok=ok)


DISCRETIZATION_SAFETY = 3.0
"""The discretisation part of a fit's error bar is this times the change of the fitted parameter
from the fitted solve to the richer one (:func:`with_discretization_error`), as for J_error
(:data:`ngcrack.studies.convergence.ESTIMATE_SAFETY`): the richer solve's own error is at most a
fraction of the change under the convergence in order and tip grading, and 3 covers a ratio up to
2/3 between the two errors."""


def with_discretization_error(fit: Fit, richer: Fit) -> Fit:
    """``fit`` with the discretisation part of its error bar: :data:`DISCRETIZATION_SAFETY` times
    |fit - richer| (the least-squares numbers of the same parameter fitted on the richer solve, on
    that solve's own windows), added to the fit's own bar; resolved again against ``fit.limit``.
    Infinite when the richer solve has no number (then unresolved)."""
    if not fit.window_ok or not math.isfinite(fit.fitted):
        return fit
    change = abs(fit.fitted - richer.fitted) if math.isfinite(richer.fitted) else math.inf
    part = DISCRETIZATION_SAFETY * change
    own = fit.fit_error if math.isfinite(fit.fit_error) else fit.error
    error = float(own + part)
    resolved = bool(math.isfinite(error) and error <= fit.limit)
    return replace(fit, value=fit.fitted if resolved else float("nan"), error=error, resolved=resolved,
                   fit_error=own, discretization_error=float(part))


def fit_tip_parameters(result, *, cohesive_length: float | None = None,
                       annulus: tuple[float, float] | None = None, richer=None) -> TipParameters:
    """All crack-tip parameters of a strip result with a live solution, with error bars.

    Each fit uses the windows of :func:`fit_windows` and :func:`error_bar`; ``annulus``
    (r_min, r_max)/h overrides all of them (for studies: then no error bar, and every fit
    counts as resolved).  ``cohesive_length`` defaults to the problem's (``None`` without a
    zone).  ``richer``, a result of the same problem on a richer discretisation with its live
    solution (:func:`ngcrack.inputs.discretization.tip_fit_discretizations`), adds the discretisation
    part to every bar (:func:`with_discretization_error`); without it a bar holds the fit's
    windows and residual alone, not the error of the solution it fits.
    """
    own = _fit_parameters(result, cohesive_length, annulus)
    if richer is None or annulus is not None:
        return own
    other = _fit_parameters(richer, cohesive_length, None)
    fits = {name: with_discretization_error(fit, other.fits()[name]) for name, fit in own.fits().items()}
    ki_change = DISCRETIZATION_SAFETY * abs(own.KI - other.KI)
    return replace(own, KI_opening=fits["KI_opening"], T=fits["T"], c1=fits["c1"],
                   kappa=fits.get("kappa"), mu_tip=fits.get("mu_tip"),
                   KI_error=max((v for v in (_ki_error(result, own.KI, fits["KI_opening"]), ki_change)
                                 if math.isfinite(v)), default=float("nan")))


def _fit_parameters(result, cohesive_length, annulus) -> TipParameters:
    """:func:`fit_tip_parameters` of one solve."""
    from ..physics.law import k_elastic

    p = result.problem
    if cohesive_length is None:
        cohesive_length = getattr(p, "cohesive_length", None)
    K = result.KI_over_Ke * k_elastic(p.condition)
    mu_name = "kappa" if p.immersed else "mu_tip"
    fitters = {"opening": fit_opening, "T": fit_t_stress, "c1": fit_concentration_constant,
               "mu": lambda res, ann: fit_chemical_potential(res, ann, K=K)}
    fits = {}
    s0 = innermost_element_size(result) if annulus is None else None
    interaction = annulus is None and cohesive_length is None
    if interaction:  # T from the interaction integral, not the pointwise fit
        fits["T"] = fit_t_interaction(result, tip_element=s0)
        del fitters["T"]
    for quantity, fitter in fitters.items():
        if annulus is not None:
            f = fitter(result, annulus)
            fits[quantity] = replace(f, fitted=f.value)
            continue
        base, others, ok = fit_windows(result, quantity, cohesive_length=cohesive_length,
                                       tip_element=s0)
        name = mu_name if quantity == "mu" else quantity
        try:
            windows = [fitter(result, w) for w in [base] + others]
        except RuntimeError:
            if ok:
                raise
            # no window between the mesh (or the zone) and the asymptotic region, and this one
            # even leaves the strip (a zone of l_c ~ h puts the mu window at 100 l_c): unresolved
            fits[quantity] = Fit(value=float("nan"), residual=float("nan"), r_min=base[0], r_max=base[1],
                                 npoints=0, resolved=False, window_ok=False)
            continue
        fits[quantity] = error_bar(windows, ok=ok, threshold=UNRESOLVED_ABOVE[name],
                                   relative=quantity == "opening")
    mufit = fits["mu"]
    kappa, mu_tip = (mufit, None) if p.immersed else (None, mufit)
    T = fits["T"]
    c1_link = asy.concentration_constant(T=T.value, mu_tip=mu_tip.value if mu_tip else 0.0,
                                         poisson_ratio=p.poisson_ratio, condition=p.condition)
    return TipParameters(faces=p.faces, KI=K, KI_opening=fits["opening"], T=T, kappa=kappa,
                         mu_tip=mu_tip, c1=fits["c1"], c1_from_4_8=c1_link,
                         KI_error=_ki_error(result, K, fits["opening"]),
                         T_method="interaction" if interaction else "fit")


def _ki_error(result, K: float, opening: Fit) -> float:
    """Error bar of K_I from J* (4.9): the difference to the independent K_I of the opening
    fit (with that fit's own bar), or K J_error/(2 J*) when ``--error-estimate`` gave one,
    whichever is larger; NaN when neither is known."""
    parts = []
    if opening.resolved and math.isfinite(opening.error):
        parts.append(abs(opening.value - K) + opening.error)
    J, J_error = result.J_over_Je, getattr(result, "J_error", None)
    if J_error is not None and J > 0:
        parts.append(K * J_error / (2 * J))
    return float(max(parts)) if parts else float("nan")
