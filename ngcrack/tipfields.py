"""Crack-tip parameters K_I, T, kappa, mu_tip from a strip solution, and field sampling.

Everything here reads the live high-order solution (``result.solution``, kept by
``ngcrack.solve(..., keep_solution=True)`` or rebuilt by
:func:`ngcrack.store.restore_solution`) and reports in the paper's normalisation:
stress / (G eps_inf), mu / (Omega G eps_inf), Omega (c - c0) / eps_inf,
K / (G eps_inf sqrt(h)), lengths / h.

The fits (Section 4 of the paper, formulas in :mod:`ngcrack.asymptotics`):

- K_I from J* by (4.9) (``result.KI_over_Ke``), and independently by a least-squares
  fit of the upper-face displacement u2(r, pi) = A r^(1/2) + B r^(3/2): (4.5) and its
  first correction (the r^1 term vanishes on the face: T and mu_tip give uniform
  strains, hence no u2 there).
- T from sigma11 - sigma22 on the angles where the singular parts cancel exactly
  (f11 = f22 at theta = 0, 2 pi/3, pi): a fit T + b r^(1/2) + c r with T common to
  the angles; by default 2 pi/3 and pi, because the ligament stress (theta = 0) is
  the least accurate part of the discrete solution (see :data:`T_ANGLES`).
- kappa (immersed faces, mu_tip = 0) and mu_tip (not immersed, kappa = 3): linear
  least squares of (4.7) on several angles per radius, with K_I from J*, then
  extrapolated to r -> 0 over the annulus (see :func:`fit_chemical_potential`).
- Omega c1 of (4.6) on the crack face, to check the link (4.8).

Each fit runs over an annulus r_min <= r <= r_max (:func:`tip_annulus`) placed
inside the asymptotic region r << L = min(h, l_ss[, l_c]) and outside the innermost,
discretisation-polluted elements; it reports its relative residual and the annulus.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from . import asymptotics as asy

__all__ = ["Fit", "TipParameters", "AngularFields", "AxisFields", "TipFields", "TIP_ANNULUS",
           "T_ANGLES", "tip_fields", "tip_annulus", "evaluate", "fit_tip_parameters", "sample_angular", "sample_axis",
           "TIP_NORMALISATION"]

TIP_ANNULUS = {"opening": (1e-2, 1e-1), "T": (1e-2, 1e-1), "c1": (1e-2, 1e-1),
               "mu": (1e-3, 1e-2)}
"""Default annuli (r_min/L, r_max/L) of each fit, L = min(h, l_ss): see
:func:`tip_annulus` and the study ``benchmarks/tip_annulus.py`` (README).  The
stress-based fits (T, c1) need r >= 1e-2 L: closer in, the discrete stresses carry
the pollution of the innermost elements (T moved by 0.1-0.3 G eps_inf between orders 5
and 7 on [1e-3, 1e-2] L).  mu converges much faster than the stresses, and the mu
fits need small r/l_ss (mu_tip at Pe = 1e5 moved from 0.39 to 0.21 between
[1e-3, 1e-2] L and [1e-2, 1e-1] L), so they use [1e-3, 1e-2] L.  These assume the
default tip refinement (innermost elements below 1e-3 L, Discretization.tip_depth)."""

ZONE_CLEARANCE = {"opening": 10.0, "T": 10.0, "c1": 10.0, "mu": 100.0}
"""With a cohesive zone each annulus starts at least this many l_c from the tip.  The
permeable zone draws solvent from the bulk and disturbs mu farther out than the
stresses: at Pe = 10, l_c/h = 1e-5, kappa fitted on [10, 100] l_c is 3.25, on
[30, 300] l_c 3.09, on [100, 1000] l_c 3.02 (2.96 without the zone), and only the last
leaves (4.7) within 0.3 % of mu at r = 100 l_c (Fig. 7; 5.6 % with the first)."""

TIP_NORMALISATION = {
    "KI": "K_I / (G eps_inf sqrt(h))",
    "T": "T / (G eps_inf)",
    "kappa": "kappa of (4.7), dimensionless",
    "mu_tip": "mu_tip / (Omega G eps_inf)",
    "c1": "Omega c1 / eps_inf, the constant of (4.6)",
}

_NUDGE = 1e-9  # angles this close to 0 or pi are moved inside the domain (relative)


@dataclass(frozen=True)
class Fit:
    """One least-squares fit: the parameter, its relative residual
    ||f - model|| / ||f|| over the ``npoints`` sampled values, and the annulus."""

    value: float
    residual: float
    r_min: float
    r_max: float
    npoints: int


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

    @property
    def kappa_value(self) -> float:
        return self.kappa.value if self.kappa is not None else 3.0

    @property
    def mu_tip_value(self) -> float:
        return self.mu_tip.value if self.mu_tip is not None else 0.0

    def summary(self) -> dict:
        """The keys added to ``ngcrack run --json``."""
        out = {
            "KI_norm": self.KI,
            "KI_opening_norm": self.KI_opening.value,
            "KI_opening_residual": self.KI_opening.residual,
            "T_norm": self.T.value,
            "T_residual": self.T.residual,
            "kappa": self.kappa.value if self.kappa is not None else None,
            "kappa_residual": self.kappa.residual if self.kappa is not None else None,
            "mu_tip_norm": self.mu_tip_value,
            "mu_tip_residual": self.mu_tip.residual if self.mu_tip is not None else None,
            "tip_annulus": [self.T.r_min, self.T.r_max],
            "mu_annulus": [(self.kappa or self.mu_tip).r_min, (self.kappa or self.mu_tip).r_max],
        }
        return out


@dataclass
class AngularFields:
    """Fields on the half circle of radius ``r`` around the tip (Fig. 7).

    ``values`` and ``asymptotic`` map sigma11, sigma22, sigma12, c, mu to arrays over
    ``theta`` (0 ahead, pi on the face); ``asymptotic`` evaluates (4.1), (4.6)-(4.8)
    with the fitted parameters.  Normalisation as :data:`ngcrack.result.FIELD_NORMALISATION`.
    """

    r: float
    theta: np.ndarray
    values: dict[str, np.ndarray]
    asymptotic: dict[str, np.ndarray]


@dataclass
class AxisFields:
    """Fields along x2 = 0 (x1 < 0 the upper crack face, x1 > 0 the ligament):
    opening delta/(h eps_inf) = 2 u2 on the face, stresses, mu, c (Figs. 4, 5, 8)."""

    x1: np.ndarray
    opening: np.ndarray
    sigma11: np.ndarray
    sigma22: np.ndarray
    mu: np.ndarray
    c: np.ndarray


# -- evaluation ---------------------------------------------------------------------------
def _live(result):
    sol = result.solution
    if not isinstance(sol, dict) or sol.get("gfu") is None or sol.get("mesh") is None:
        raise ValueError("the result carries no live solution: solve with keep_solution=True "
                         "or rebuild it with ngcrack.store.restore_solution")
    return sol


def _field_functions(sol):
    from .forms import IDENTITY, strain

    u1, u2, mu = sol["gfu"].components
    law = sol["law"]
    e = strain(u1, u2)
    sigma = law.stress(e, mu, IDENTITY)
    return {"u1": u1, "u2": u2, "mu": mu, "c": law.volumetric(e, mu),
            "sigma11": sigma[0, 0], "sigma22": sigma[1, 1], "sigma12": sigma[0, 1]}


def _locate(mesh, x, y):
    """Mesh points at (x, y).

    Netgen's point search misses a few per cent of the points in the smallest elements
    of a deep tip grading (measured at Pe = 1e7, r < 1e-8 h: 15 %, at any angle), so the
    points it misses are located here instead (:func:`_locate_by_hand`); a point on the
    crack face or the ligament that lies outside every element is moved to x2 = 1e-12 r.
    """
    x = np.asarray(x, dtype=float)
    y = np.array(y, dtype=float)
    y = np.where(y <= 0, 1e-12 * np.hypot(x, y), y)
    pts = mesh(x, y)
    missing = np.flatnonzero(pts["nr"] < 0)
    if missing.size:
        pts = _locate_by_hand(mesh, x, y, pts, missing)
    return pts


_TRIG_REF = np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]])  # NGSolve's reference vertices


def _locate_by_hand(mesh, x, y, pts, missing):
    """Fill the entries ``missing`` of the MeshPoint array ``pts`` (element number and
    reference coordinates) by searching the straight triangles and quadrilaterals near each
    point; RuntimeError for a point outside the mesh."""
    coords = np.asarray(mesh.ngmesh.Coordinates())[:, :2]
    nodes = mesh.ngmesh.Elements2D().NumPy()["nodes"].astype(np.int64) - 1  # -1: no 4th vertex
    corner = coords[np.maximum(nodes, 0)]
    corner[nodes[:, 3] < 0, 3] = corner[nodes[:, 3] < 0, 2]
    centre = corner[0, :3].mean(axis=0)  # a point Netgen finds, as the template of the others
    template = mesh(np.array([centre[0]]), np.array([centre[1]]))[0]
    if template["nr"] < 0:
        raise RuntimeError("the mesh search finds no point")
    lo, hi = corner.min(axis=1), corner.max(axis=1)
    pts = pts.copy()
    for i in missing:
        p = np.array([x[i], y[i]])
        pad = 1e-9 * max(np.hypot(*p), 1e-300)
        cands = np.flatnonzero(np.all((lo - pad <= p) & (p <= hi + pad), axis=1))
        for el in cands:
            ref = _reference_coordinates(corner[el], p, quad=nodes[el, 3] >= 0)
            if ref is not None:
                pts[i] = template
                pts[i]["x"], pts[i]["y"], pts[i]["z"] = ref[0], ref[1], 0.0
                pts[i]["nr"] = el
                break
        else:
            raise RuntimeError(f"point ({x[i]:.6g}, {y[i]:.6g}) not found in the mesh")
    return pts


def _reference_coordinates(corner, p, *, quad: bool, tol: float = 1e-9):
    """Reference coordinates of ``p`` in the straight element with vertices ``corner``
    (NGSolve's reference triangle (1,0), (0,1), (0,0), the unit square for a quad), or
    ``None`` when p lies outside."""
    if not quad:
        v = corner[:3]
        A = np.column_stack([v[0] - v[2], v[1] - v[2]])
        lam = np.linalg.solve(A, p - v[2])
        ok = lam.min() >= -tol and lam.sum() <= 1 + tol
        return lam if ok else None
    v = corner
    xi = np.array([0.5, 0.5])
    for _ in range(20):  # Newton on the bilinear map
        a, b = xi
        shape = np.array([(1 - a) * (1 - b), a * (1 - b), a * b, (1 - a) * b])
        dshape = np.array([[-(1 - b), -(1 - a)], [1 - b, -a], [b, a], [-b, 1 - a]])
        F = shape @ v - p
        J = v.T @ dshape
        step = np.linalg.solve(J, F)
        xi = xi - step
        if np.abs(step).max() < 1e-14:
            break
    ok = xi.min() >= -tol and xi.max() <= 1 + tol
    return xi if ok else None


def evaluate(result, names, r, theta) -> dict:
    """Field values (normalised by eps_inf) at polar points (r, theta) around the tip.

    ``r`` and ``theta`` broadcast; theta is clipped into [nudge, pi - nudge] so that
    points on the ligament and the crack face fall inside the mesh.
    """
    sol = _live(result)
    cfs = _field_functions(sol)
    r, theta = np.broadcast_arrays(np.asarray(r, dtype=float), np.asarray(theta, dtype=float))
    th = np.clip(theta, _NUDGE, math.pi - _NUDGE)
    pts = _locate(sol["mesh"], (r * np.cos(th)).ravel(), (r * np.sin(th)).ravel())
    eps = result.problem.applied_strain
    return {k: cfs[k](pts).ravel().reshape(r.shape) / eps for k in names}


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
def _lstsq(columns, values):
    A = np.column_stack(columns)
    coef, *_ = np.linalg.lstsq(A, values, rcond=None)
    norm = np.linalg.norm(values)
    residual = float(np.linalg.norm(values - A @ coef) / norm) if norm > 0 else 0.0
    return coef, residual


def fit_opening(result, annulus, *, n: int = 40) -> Fit:
    """K_I/(G eps sqrt h) from u2(r, pi) = A r^(1/2) + B r^(3/2), K = A E~ sqrt(2 pi)/4 (4.5)."""
    p = result.problem
    r = np.geomspace(*annulus, n)
    u2 = evaluate(result, ["u2"], r, math.pi)["u2"]
    coef, residual = _lstsq([np.sqrt(r), r ** 1.5], u2)
    K = coef[0] * asy.e_tilde(p.poisson_ratio, p.condition) * math.sqrt(2 * math.pi) / 4
    return Fit(float(K), residual, *annulus, n)


T_ANGLES = (2 * math.pi / 3, math.pi)
"""Angles of the T fit, where f11 = f22 so that the singular parts of sigma11 - sigma22
cancel exactly: theta = 0, 2 pi/3, pi.  theta = 0 (the ligament) is left out by default:
there sigma22 is the normal derivative of u2 at a Dirichlet boundary, and measured at
Pe = 10 its T moved by 0.25 G eps_inf between orders 5 and 8, against 0.02 on the
other two angles (README, "Crack-tip fields")."""


def fit_t_stress(result, annulus, *, n: int = 40, angles=T_ANGLES, zone: bool | None = None) -> Fit:
    """T/(G eps) from sigma11 - sigma22 = T + b_k r^(1/2) + c_k r on the angles theta_k,
    T common to all of them (4.1); on theta = pi this is sigma11 alone (sigma22 = 0 on
    the traction-free face).

    Outside a cohesive zone (``zone``; default: whether the problem has one) the field
    also holds the Williams terms r^-1 and r^(-3/2) that a crack without a process zone
    cannot have; they are fitted too.  Measured at Pe = 10, l_c/h = 1e-5 on
    [100, 1000] l_c: T = -0.58 (residual 4e-2) without them, -1.09 (residual 1.2e-3)
    with them, against -1.03 to -1.09 without the zone.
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
    coef, residual = _lstsq(list(A.T), np.concatenate(data))
    return Fit(float(coef[0]), residual, *annulus, A.shape[0])


def _polar_grid(annulus, n_r, n_theta):
    r = np.geomspace(*annulus, n_r)
    theta = np.linspace(0.0, math.pi, n_theta)
    return np.meshgrid(r, theta, indexing="ij")


def fit_chemical_potential(result, annulus, *, K: float, n_r: int = 16, n_theta: int = 13):
    """kappa (immersed, mu_tip = 0) or mu_tip (not immersed, kappa = 3) of (4.7).

    With A = h2 K/(sqrt(2 pi) l_ss) from K_I (J*), (4.7) is linear in the free
    parameter p: immersed mu + A sqrt(r) cos(3t/2) = -p A sqrt(r) cos(t/2); not
    immersed mu + A sqrt(r) [cos(3t/2) + 3 cos(t/2)] = p.  The o(r/l_ss) corrections
    make the angular least-squares value p(r) drift linearly in r (measured: kappa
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
    (p0, p1), _ = _lstsq([np.ones_like(radii), radii], per_radius)
    fitted = (p0 + p1 * radii)[:, None]
    model = (fitted * column if p.immersed else fitted) + (mu - rhs)
    residual = float(np.linalg.norm(mu - model) / np.linalg.norm(mu))
    return Fit(float(p0), residual, *annulus, mu.size)


def fit_concentration_constant(result, annulus, *, n: int = 40) -> Fit:
    """Omega c1/eps of (4.6) on the crack face theta = pi, where the singular part
    (proportional to cos(theta/2)) vanishes: Omega (c - c0) = c1 + b r^(1/2) + c r."""
    r = np.geomspace(*annulus, n)
    c = evaluate(result, ["c"], r, math.pi)["c"]
    coef, residual = _lstsq([np.ones_like(r), np.sqrt(r), r], c)
    return Fit(float(coef[0]), residual, *annulus, n)


def fit_tip_parameters(result, *, cohesive_length: float | None = None,
                       annulus: tuple[float, float] | None = None) -> TipParameters:
    """All crack-tip parameters of a strip result with a live solution.

    Each fit uses its annulus :func:`tip_annulus`; ``annulus`` (r_min, r_max)/h
    overrides all of them (for studies).  ``cohesive_length`` defaults to the
    problem's (``None`` without a zone).
    """
    from .materials import PoroelasticLaw

    p = result.problem
    if cohesive_length is None:
        cohesive_length = getattr(p, "cohesive_length", None)

    def ann(quantity):
        return annulus if annulus is not None else tip_annulus(p, quantity,
                                                               cohesive_length=cohesive_length)

    law = PoroelasticLaw(poisson_ratio=p.poisson_ratio, condition=p.condition)
    K = result.KI_over_Ke * law.k_elastic
    opening = fit_opening(result, ann("opening"))
    T = fit_t_stress(result, ann("T"))
    mufit = fit_chemical_potential(result, ann("mu"), K=K)
    kappa, mu_tip = (mufit, None) if p.immersed else (None, mufit)
    c1 = fit_concentration_constant(result, ann("c1"))
    c1_link = asy.concentration_constant(T=T.value, mu_tip=mu_tip.value if mu_tip else 0.0,
                                         poisson_ratio=p.poisson_ratio, condition=p.condition)
    return TipParameters(faces=p.faces, KI=K, KI_opening=opening, T=T, kappa=kappa, mu_tip=mu_tip,
                         c1=c1, c1_from_4_8=c1_link)


# -- sampling -------------------------------------------------------------------------------
ANGULAR_FIELDS = ("sigma11", "sigma22", "sigma12", "c", "mu")


def sample_angular(result, r: float, *, tip: TipParameters | None = None,
                   n_theta: int = 91) -> AngularFields:
    """sigma_ij, Omega(c - c0) and mu on the half circle of radius r (Fig. 7), with the
    asymptotic forms (4.1), (4.6), (4.7) at the fitted parameters ``tip`` (fitted here
    when ``None``)."""
    p = result.problem
    tip = tip if tip is not None else fit_tip_parameters(result)
    theta = np.linspace(0.0, math.pi, n_theta)
    values = evaluate(result, ANGULAR_FIELDS, r, theta)
    nu, cond = p.poisson_ratio, p.condition
    c1 = asy.concentration_constant(T=tip.T.value, mu_tip=tip.mu_tip_value, poisson_ratio=nu,
                                    condition=cond)
    model = asy.stress_field(r, theta, K=tip.KI, T=tip.T.value)
    model["c"] = asy.concentration(r, theta, K=tip.KI, c1=c1, poisson_ratio=nu, condition=cond)
    model["mu"] = asy.chemical_potential(r, theta, K=tip.KI, kappa=tip.kappa_value,
                                         mu_tip=tip.mu_tip_value, peclet=p.peclet,
                                         poisson_ratio=nu, condition=cond)
    model = {k: np.broadcast_to(np.asarray(v, dtype=float), theta.shape).copy() for k, v in model.items()}
    return AngularFields(r=float(r), theta=theta, values=values, asymptotic=model)


def sample_axis(result, x1) -> AxisFields:
    """Fields along x2 = 0 at the signed positions ``x1`` (see :class:`AxisFields`)."""
    x1 = np.asarray(x1, dtype=float)
    theta = np.where(x1 < 0, math.pi, 0.0)
    v = evaluate(result, ["u2", "sigma11", "sigma22", "mu", "c"], np.abs(x1), theta)
    opening = np.where(x1 < 0, 2 * v["u2"], 0.0)
    return AxisFields(x1=x1, opening=opening, sigma11=v["sigma11"], sigma22=v["sigma22"],
                      mu=v["mu"], c=v["c"])


@dataclass
class TipFields:
    """What :func:`tip_fields` returns and ``Result.tipfields`` holds (HDF5 group /tipfields)."""

    parameters: TipParameters
    angular: list[AngularFields] = field(default_factory=list)
    axis: AxisFields | None = None


def tip_fields(result, *, radii=(), axis_x1=None, cohesive_length: float | None = None) -> TipFields:
    """Fit the crack-tip parameters and sample the angular fields at ``radii`` and the
    fields along x2 = 0 at ``axis_x1`` (signed).  ``cohesive_length`` defaults to the
    problem's (``None`` without a zone)."""
    if cohesive_length is None:
        cohesive_length = getattr(result.problem, "cohesive_length", None)
    tip = fit_tip_parameters(result, cohesive_length=cohesive_length)
    angular = [sample_angular(result, float(r), tip=tip) for r in radii]
    axis = sample_axis(result, axis_x1) if axis_x1 is not None else None
    return TipFields(parameters=tip, angular=angular, axis=axis)


def as_dict(obj) -> dict:
    """A dataclass of this module as a plain dict (for JSON and HDF5)."""
    return asdict(obj)
