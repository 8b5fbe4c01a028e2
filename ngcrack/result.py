"""Results: plain dataclasses of numbers and numpy arrays (picklable, HDF5-ready)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from .analysis.checks import flag_codes
from .models.registry import load, model_of

if TYPE_CHECKING:  # the annotations' types: a Result holds whichever model's problem was solved
    from .inputs.discretization import Discretization
    from .inputs.gel import GelDiscretization
    from .inputs.sheet import SheetDiscretization, SheetProblem
    from .inputs.strip import StripProblem
    from .inputs.tip import TipDiscretization, TipProblem

__all__ = ["Profiles", "FieldSnapshot", "SheetFront", "GelOutcome", "Result", "PROFILE_NORMALISATION",
           "FIELD_NORMALISATION", "TIP_PROFILE_NORMALISATION", "TIP_FIELD_NORMALISATION", "strip_summary",
           "tip_summary", "sheet_summary"]

PROFILE_NORMALISATION = {
    "x1": "x1 / h",
    "opening": "delta / (h eps_inf), delta = 2 u2 (crack opening; 0 on the ligament without a zone)",
    "sigma22": "sigma22 / (G eps_inf)",
    "mu": "mu / (Omega G eps_inf)",
    "traction": "sigma_c / (G eps_inf), cohesive traction on the ligament (NaN behind the tip)",
}

FIELD_NORMALISATION = {
    "u1": "u1 / (h eps_inf)",
    "u2": "u2 / (h eps_inf)",
    "mu": "mu / (Omega G eps_inf)",
    "c": "Omega (c - c0) / eps_inf",
    "sigma11": "sigma11 / (G eps_inf)",
    "sigma22": "sigma22 / (G eps_inf)",
    "sigma12": "sigma12 / (G eps_inf)",
}


TIP_PROFILE_NORMALISATION = {
    "x1": "x1 / l, l = l_ss (l_c with a cohesive zone)",
    "opening": "delta / (K_e sqrt(l) / G), delta = 2 u2 (crack opening; 0 on the ligament "
               "without a zone, the zone opening with one)",
    "sigma22": "sigma22 / (K_e / sqrt(l))",
    "mu": "mu / (Omega K_e / sqrt(l))",
    "traction": "sigma_c / (K_e / sqrt(l)), cohesive traction on the ligament (NaN behind the tip)",
}
"""Profiles of the crack-tip model (:class:`ngcrack.inputs.tip.TipProblem`), normalised by K_e."""

TIP_FIELD_NORMALISATION = {
    "u1": "u1 / (K_e sqrt(l) / G), l = l_ss (l_c with a cohesive zone)",
    "u2": "u2 / (K_e sqrt(l) / G)",
    "mu": "mu / (Omega K_e / sqrt(l))",
    "c": "Omega (c - c0) / (K_e / (G sqrt(l)))",
    "sigma11": "sigma11 / (K_e / sqrt(l))",
    "sigma22": "sigma22 / (K_e / sqrt(l))",
    "sigma12": "sigma12 / (K_e / sqrt(l))",
}
"""Field snapshot of the crack-tip model, normalised by K_e."""


@dataclass
class Profiles:
    """Fields along x2 = 0 (crack face for x1 < 0, ligament for x1 > 0), normalised
    as :data:`PROFILE_NORMALISATION` says."""

    x1: np.ndarray
    opening: np.ndarray
    sigma22: np.ndarray
    mu: np.ndarray
    traction: np.ndarray | None = None


@dataclass
class FieldSnapshot:
    """The solution, enough to redraw it later.

    ``points``/``triangles``/``values`` are the vertex values on the (straight)
    mesh, for matplotlib without NGSolve; ``mesh_vol`` (a Netgen mesh file) with
    ``coefficients`` and ``orders`` rebuild the exact high-order GridFunction
    (see :func:`ngcrack.io.results.restore_solution`).
    """

    points: np.ndarray
    triangles: np.ndarray
    values: dict[str, np.ndarray]
    mesh_vol: bytes = b""
    coefficients: np.ndarray = field(default_factory=lambda: np.zeros(0))
    orders: tuple[int, ...] = (0, 0)  # of the displacement and the chemical potential


BAND_UNRESOLVED_ABOVE = 0.05
"""The 3D sheet's surface band (:attr:`SheetFront.J_band`) is null (flag ``free_face_unresolved``)
without an error bar, or when its bar exceeds this times its value."""


def band_resolved(band: float, error: float) -> bool:
    """Whether the surface band is reported: a finite bar at most :data:`BAND_UNRESOLVED_ABOVE`
    times its value."""
    return bool(np.isfinite(band) and np.isfinite(error) and error <= BAND_UNRESOLVED_ABOVE * abs(band))


@dataclass
class SheetFront:
    """J* along the crack front of the 3D sheet (:class:`ngcrack.SheetProblem`).

    ``x3`` are the mesh's layer levels z_k/(t/2) from the mid-plane (0) to the free face (1),
    ``J_over_Je`` the local J*(z_k)/J_e there: the mean of J*(x3) weighted by the hat b_k(x3) on
    the two layers at z_k (:func:`ngcrack.physics.jintegral.front_weight`); ``layers`` are the
    levels z_k in units of h, ``memory_estimate_gib`` the estimate the solve was admitted with.
    The surface value is a mean over the thinnest layer, where the front meets the free face in
    a corner singularity: it depends on that layer's thickness (the interior values converge).
    With a cohesive zone ``J_over_Je`` is J*_tip(z_k)/J_e from the opening at the front (5.8),
    (5.10) (:func:`ngcrack.models.sheet.front_tip_energy`), pointwise.

    ``KI_over_Ke`` is K_I(z_k)/K_e from the crack opening at each level
    (:func:`ngcrack.models.sheet.front_stress_intensity`: (4.5) with the drained plane-strain
    E' = 2G/(1-nu) of the interior near the front, K_e of (3.5)), ``KI_error`` its error bar
    (same units), ``KI_resolved`` whether the mesh resolves it: an unresolved level has
    ``KI_over_Ke`` NaN (the free face, whose corner singularity is not the r^(1/2) field, is
    one).  Files written before K_I(x3) existed read back with these three ``None``.

    ``J_band`` is the surface band's mean J*/J_e: J*(x3) weighted linearly from 0 at
    (1 - ``band_fraction``) t/2 to 1 at the free face (:func:`ngcrack.models.sheet.surface_band_weight`),
    the defined quantity that stands for the free face, whose local value (``J_surface``) does not
    converge; ``J_band_error`` its error bar, 3 times its change to a richer solve
    (:func:`ngcrack.models.sheet.band_error`, ``ngcrack run --error-estimate``; NaN from one solve).
    The JSON gives the band only with a bar at most
    :data:`BAND_UNRESOLVED_ABOVE` of it; with a cohesive zone both are NaN.
    """

    x3: np.ndarray
    J_over_Je: np.ndarray
    layers: np.ndarray
    memory_estimate_gib: float = float("nan")
    KI_over_Ke: np.ndarray | None = None
    KI_error: np.ndarray | None = None
    KI_resolved: np.ndarray | None = None
    J_band: float = float("nan")
    J_band_error: float = float("nan")
    band_fraction: float = float("nan")

    @property
    def J_mid(self) -> float:
        """The local J*/J_e at the mid-plane."""
        return float(self.J_over_Je[0])

    @property
    def J_surface(self) -> float:
        """The local J*/J_e at the free face (a mean over the thinnest layer: see the class)."""
        return float(self.J_over_Je[-1])

    def surface_summary(self, zone: str | None) -> dict:
        """The free face's JSON keys: ``J_surface_over_Je`` (null without a cohesive zone: not
        converged; with one J*_tip at the face), ``J_surface_layer_over_Je`` and
        ``J_surface_layer_error`` (the surface band, null where unresolved or not computed) and
        ``surface_layer_fraction`` (the band's width over t/2)."""
        shown = band_resolved(self.J_band, self.J_band_error)
        return {"J_surface_over_Je": self.J_surface if zone is not None else None,
                "J_surface_layer_over_Je": float(self.J_band) if shown else None,
                "J_surface_layer_error": float(self.J_band_error) if shown else None,
                "surface_layer_fraction": float(self.band_fraction) if np.isfinite(self.band_fraction) else None}

    def KI_at(self, k: int) -> tuple[float | None, float | None]:
        """(K_I/K_e, its error bar) at level ``k``; (None, None) when unresolved or not computed,
        never a bare number."""
        if self.KI_over_Ke is None or self.KI_error is None or self.KI_resolved is None \
                or not bool(self.KI_resolved[k]):
            return None, None
        return float(self.KI_over_Ke[k]), float(self.KI_error[k])

@dataclass
class GelOutcome:
    """What the finite-strain gel strip (:mod:`ngcrack.models.gel_strip`) reports beside J*/J_e.

    ``J_linear_over_Je`` is the linear strip's J*/J_e at the gel's nu and the same Pe, condition
    and faces (``None`` when not asked for); ``slow_limit`` the exact J*/J_e of Pe -> 0 at the
    stretch, W_drained/W_undrained (:func:`ngcrack.physics.gel.slow_limit`); ``loads`` the stretches
    of the converged load steps (the last is the stretch asked for), ``rejected`` the steps that
    were halved; ``notch_radius`` r_n/h of the tip (0: the sharp, hp-graded crack); the two parts
    of the error bar ``J_error`` of the Result: ``J_order_error`` = abs(J*_k - J*_(k-1))/J_e on
    the same mesh and ``J_tip_error`` = abs(J*_(k-1) with two more tip levels - J*_(k-1))/J_e
    (``None`` when not computed); ``path_stretch`` and ``path_J_over_Je``: J*/J_e (J_e of each
    stretch) at every converged load step on the way, the last the result's own."""

    J_linear_over_Je: float | None
    slow_limit: float
    load_steps: int
    factorisations: int
    loads: list[float]
    rejected: list[float] = field(default_factory=list)
    notch_radius: float = 0.0
    J_order_error: float | None = None
    J_tip_error: float | None = None
    path_stretch: list[float] = field(default_factory=list)
    path_J_over_Je: list[float] = field(default_factory=list)

    def summary(self, tip_levels: int) -> dict:
        """The gel's keys of ``ngcrack run --json`` that are not inputs of the problem."""
        sharp = self.notch_radius == 0.0
        return {"J_linear_over_Je": self.J_linear_over_Je, "slow_limit": self.slow_limit,
                "load_steps": self.load_steps, "factorisations": self.factorisations,
                "J_order_error": self.J_order_error, "J_tip_error": self.J_tip_error,
                "path_stretch": list(self.path_stretch), "path_J_over_Je": list(self.path_J_over_Je),
                "tip": "sharp" if sharp else "notch", "notch_radius": self.notch_radius,
                "tip_levels": tip_levels if sharp else None,
                "tip_regularisation": "sharp crack, hp-graded" if sharp
                else f"notch of radius {self.notch_radius:g} h"}


@dataclass
class Result:
    """Outcome of :func:`ngcrack.solve`.

    ``J_over_Je`` is the crack-tip energy release rate J*/J_e: without a cohesive
    zone the mean of the domain integral (3.6) over the domains of radii
    ``jintegral_radii``; with one J*_tip from the tip opening (5.8), (5.10), and
    the domain integral with the zone terms of (5.7), (5.9) is ``J_domain_over_Je``
    (an independent check).  ``J_domains`` are the domain values, ``J_spread`` is
    (max - min)/|mean| over them, the path dependence.  With a cohesive zone the tip
    opening delta_f is reported twice: ``delta_tip_norm`` = delta_f/(h eps_inf) on the strip
    (delta_f/(K_e sqrt(l_c)/G) in the crack-tip model), and :attr:`g` = delta_f/(2 h eps_inf),
    the paper's g of (6.7), delta_f = 2 h eps_inf g(Pe, l_c/h, eps_inf, nu) (strip only: the
    crack-tip model has no h).  ``flags`` lists failed plausibility checks (empty when all
    passed), each ``"code: text"`` with a code of :data:`ngcrack.analysis.checks.FLAGS`; ``diagnostics``
    holds solver details.  ``J_error`` is the a-posteriori error bar of J*/J_e when one was asked
    for (:func:`ngcrack.studies.convergence.estimate_error`: 3 |J*(p+2, deeper tip grading) -
    J*(p)|/J_e), else ``None``.
    """

    problem: StripProblem | TipProblem | SheetProblem
    discretization: Discretization | TipDiscretization | SheetDiscretization | GelDiscretization
    J_over_Je: float
    KI_over_Ke: float
    J_domains: np.ndarray
    jintegral_radii: tuple[float, ...]
    J_spread: float
    ndof: int
    timings: dict[str, float]
    profiles: Profiles | None  # None for a point read back from a sweep store without its profiles
    fields: FieldSnapshot | None
    diagnostics: dict = field(default_factory=dict)
    flags: list[str] = field(default_factory=list)
    J_domain_over_Je: float | None = None
    delta_tip_norm: float | None = None
    newton_iterations: int = 0
    J_error: float | None = None  # a-posteriori bar of J*/J_e (ngcrack.studies.convergence.estimate_error)
    # ngcrack.analysis.tipfields.TipFields, when computed (a layer above: not imported here)
    tipfields: Any = None
    front: SheetFront | None = None  # the 3D sheet's J*(x3) along the front
    gel: GelOutcome | None = None  # the finite-strain gel strip's load steps, slow limit, linear J*
    solution: object = field(default=None, repr=False, compare=False)  # the live NGSolve objects

    def __getstate__(self):  # the live NGSolve objects do not travel
        state = dict(self.__dict__)
        state["solution"] = None
        return state

    @property
    def g(self) -> float | None:
        """The paper's g = delta_f/(2 h eps_inf) of (6.7), i.e. ``delta_tip_norm / 2``, on the
        strip with a cohesive zone (and the sheet's, at the mid-plane); ``None`` without a zone and
        for the crack-tip model (whose opening is normalised by K_e, not by h eps_inf)."""
        if self.delta_tip_norm is None or model_of(self.problem).scale != "applied_strain":
            return None
        return 0.5 * self.delta_tip_norm

    @property
    def wall_s(self) -> float:
        return self.timings.get("wall_s", float("nan"))

    def summary(self) -> dict:
        """Scalar results and inputs, the keys of ``ngcrack run --json``: the model, its condition
        and faces, the model's own keys (its ``summary`` in :mod:`ngcrack.models.registry`), then
        the keys of every model."""
        model = model_of(self.problem)
        out: dict[str, Any] = {"model": model.name, "condition": self.problem.condition,
               "faces": self.problem.faces}
        out.update(load(model.summary)(self))
        out.update({
            "J_over_Je": self.J_over_Je,
            "J_domain_over_Je": self.J_over_Je if self.J_domain_over_Je is None else self.J_domain_over_Je,
            "delta_tip_norm": self.delta_tip_norm,  # delta_f/(h eps_inf) (tip model: by K_e)
            "g": self.g,  # delta_f/(2 h eps_inf), the paper's (6.7)
            "newton_iterations": self.newton_iterations,
            "J_error": self.J_error,
            "KI_over_Ke": self.KI_over_Ke,
            "J_spread": self.J_spread,
            "ndof": self.ndof,
            "wall_s": self.wall_s,
            "flags": list(self.flags),
            "flag_codes": flag_codes(self.flags),  # ngcrack.analysis.checks.FLAGS
        })
        out.update({f"{k}": v for k, v in self.timings.items() if k != "wall_s"})
        if self.tipfields is not None:  # the crack-tip fits with their error bars (ngcrack.analysis.tipfields)
            out.update(self.tipfields.parameters.summary())
        return out


def strip_summary(result: Result) -> dict:
    """The strip's keys of :meth:`Result.summary`: Pe, nu, strain, order, lc, zone; with the
    finite-strain gel also law ("gel"), stretch, N_Omega, chi, mu0, lam0 and the keys of
    :meth:`GelOutcome.summary`."""
    p = cast("StripProblem", result.problem)
    out = {"Pe": p.peclet, "nu": p.poisson_ratio, "strain": p.applied_strain,
           "order": result.discretization.order, "lc": p.cohesive_length, "zone": p.zone}
    if p.law is not None:  # the finite-strain gel: its law, stretch and what its solve reports
        law = p.law
        out.update({"law": "gel", "stretch": p.stretch, "N_Omega": law.N_Omega, "chi": law.chi, "mu0": law.mu0,
                    "lam0": law.lam0})
        if result.gel is not None:  # the tip levels the mesh has (more than asked for where l_ss < h)
            disc = result.discretization
            levels = disc.resolved_tip_levels(p.diffusion_length) if hasattr(disc, "resolved_tip_levels") \
                else getattr(disc, "tip_levels", 0)
            out.update(result.gel.summary(levels))
    return out


def tip_summary(result: Result) -> dict:
    """The crack-tip model's keys of :meth:`Result.summary`: lengths in l_ss, no Pe, strain or
    zone (with a cohesive zone: l_c/l_ss and the permeable zone)."""
    p = cast("TipProblem", result.problem)
    d = cast("TipDiscretization", result.discretization)  # solve() pairs a TipProblem with no other
    out: dict[str, Any] = {"nu": p.poisson_ratio, "stress_intensity": p.stress_intensity,
                           "radius": d.radius, "order": d.order}
    if p.lc_over_lss is not None:  # with a cohesive zone: lengths in l_c
        out.update({"lc_over_lss": p.lc_over_lss, "zone": "permeable"})
    return out


def sheet_summary(result: Result) -> dict:
    """The sheet's keys of :meth:`Result.summary`: the strip's, then the thickness and the mean,
    mid-plane and surface J* and K_I of the front."""
    problem = cast("SheetProblem", result.problem)
    front = result.front
    assert front is not None
    (ki_mid, ki_mid_error), (ki_surface, ki_surface_error) = front.KI_at(0), front.KI_at(-1)
    return {"Pe": problem.peclet, "nu": problem.poisson_ratio, "strain": problem.applied_strain,
            "order": result.discretization.order, "lc": problem.cohesive_length, "zone": problem.zone,
            "thickness": problem.thickness, "t_over_lss": problem.t_over_lss,
            "orders": cast("SheetDiscretization", result.discretization).order_label(),
            "J_mid_over_Je": front.J_mid, **front.surface_summary(problem.zone),
            "KI_mid_over_Ke": ki_mid, "KI_mid_over_Ke_error": ki_mid_error,
            "KI_surface_over_Ke": ki_surface, "KI_surface_over_Ke_error": ki_surface_error,
            "layers": len(front.layers) - 1, "memory_estimate_gib": front.memory_estimate_gib}
