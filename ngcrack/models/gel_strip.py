"""Steady crack growth in a long pure-shear strip of the finite-strain gel (section 14 of the
formulation; the law :class:`ngcrack.physics.gel.GelLaw`), in the free-swollen reference.

Upper half by symmetry, h = 1, the tip (or the root of a rounded notch of radius r_n) at the
origin, the crack running in +X1 at V = Pe (D* of the condition = 1).  Boundary conditions, as the
linear strip's (:mod:`ngcrack.models.strip`):

- top X2 = 1: u2 = lam - 1 (the stretch lam = 1 + Delta/h), zero flux; u1 = 0 in plane stress,
  free (sliding grip) in plane strain;
- crack faces and notch: traction free; immersed mu = mu0 (mu_n = 0), not immersed zero flux;
- ligament: u2 = 0, zero shear traction, zero flux (symmetry);
- left end: u1 = 0, t2 = 0, mu_n = 0 (the unloaded, drained wake); right end: t2 = 0,
  mu_n = lam^-2 - 1 (the undrained pure shear, :func:`ngcrack.physics.gel.far_potential`);
  u1 = 0 in plane stress, traction free in plane strain (the far field needs F11 = 1/lam there).

Plane stress carries z = ln F33 as an L2 unknown with s33 = 0 weakly (condensed element by
element).  The load lam is stepped from 1 (:func:`ngcrack.fem.newton.continuation`, Newton with
the line search of :func:`ngcrack.fem.newton.solve_newton`); J* is the
domain integral of Bouklas et al. (2015) over several domains (:func:`ngcrack.physics.gel_forms.j_integrands`,
:func:`ngcrack.physics.jintegral.plateau_weight`),
J_e = G h (lam^2 + lam^-2 - 2).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import ngsolve as ngs
import numpy as np

from ..analysis.checks import flag
from ..errors import SolveError
from ..fem.assembly import BoundaryValues, CoupledProblem, solve_coupled
from ..fem.mesh import load_specimen
from ..fem.newton import LoadPath
from ..fem.notch_mesh import notched_strip_mesh
from ..inputs.discretization import Discretization
from ..inputs.gel import JDOMAINS, GelDiscretization
from ..inputs.strip import StripProblem
from ..physics.formulation import fields
from ..physics.gel import GelLaw, far_potential, j_elastic, slow_limit
from ..physics.gel_forms import GelFormulation
from ..physics.jintegral import plateau_weight
from ..result import GelOutcome, Result
from ..validation import check_range
from .strip import sample_profiles, solve_strip

__all__ = ["GelStripProblem", "GelDiscretization", "solve_gel_strip", "solve_gel_path", "solve_with_error",
           "solve_path_with_error", "error_parts",
           "gel_problem", "gel_discretization", "solve_gel_problem",
           "gel_strip_mesh",
           "JDOMAINS"]

NEWTON_MAXIT = 20
"""Newton iterations of one load step before the step is halved."""
MIN_STEP = 1e-5
"""The smallest load step in lam before the stepping gives up."""
WAKE = load_specimen("strip")["mesh"]["wake"]
"""The length behind the tip of the crack face's layers (the linear strip's, ``geometry/strip.toml``)."""


@dataclass(frozen=True, kw_only=True)
class GelStripProblem:
    """The gel strip: the law, the stretch lam = 1 + Delta/h, Pe = V h/D* (D*_s in plane stress,
    D* in plane strain, the linearised ones), the condition (``"stress"`` or ``"strain"``), the
    faces (``"immersed"`` or ``"not-immersed"``) and the notch radius r_n/h (0: a sharp crack; in
    [0, 0.1]).  The ranges of lam and Pe are those of :class:`~ngcrack.inputs.strip.StripProblem`
    (:data:`~ngcrack.inputs.strip.GEL_STRETCH`, :data:`~ngcrack.inputs.strip.GEL_PECLET`), whose
    problem :meth:`strip_problem` is: the problem a Result reports (the notch is how the tip was
    regularised, reported with the result's gel outcome)."""

    law: GelLaw
    stretch: float
    peclet: float
    condition: str = "stress"
    faces: str = "immersed"
    notch_radius: float = 0.0

    def __post_init__(self):
        if not isinstance(self.law, GelLaw):
            raise ValueError(f"law = {self.law!r} must be a GelLaw")
        check_range("notch_radius", self.notch_radius, low=0.0, high=0.1)
        for name in ("stretch", "peclet", "notch_radius"):
            object.__setattr__(self, name, float(getattr(self, name)))
        self.strip_problem()  # the ranges, the condition and the faces, checked once (StripProblem)

    def strip_problem(self) -> StripProblem:
        """The :class:`~ngcrack.inputs.strip.StripProblem` of this problem (a sharp crack)."""
        return StripProblem(peclet=self.peclet, law=self.law, stretch=self.stretch, condition=self.condition,
                            faces=self.faces)

    @property
    def strain(self) -> float:
        """eps_inf = lam - 1."""
        return self.stretch - 1.0

    @property
    def diffusion_length(self) -> float:
        """l_ss/h = 1/Pe."""
        return 1.0 / self.peclet


def strip_ends(problem: GelStripProblem, disc: GelDiscretization) -> tuple[float, float]:
    """(left, right) distances of the ends from the tip: length max(h, l_ss), the wake of
    not-immersed faces length h (the linear strip's drained wake)."""
    far = disc.length * max(1.0, problem.diffusion_length)
    return (disc.length if problem.faces == "not-immersed" else far), far


def gel_strip_mesh(problem: GelStripProblem, disc: GelDiscretization):
    """The mesh of the problem: a sharp tip refined geometrically (with the face layers of
    ``disc.wake`` where l_ss < h), or a notch curved to the displacement order."""
    left, right = strip_ends(problem, disc)
    rn = problem.notch_radius
    l_ss = problem.diffusion_length
    wake_levels = disc.resolved_wake_levels(l_ss) if rn == 0 else 0
    arcs = sorted({r for pair in disc.domains for r in pair})
    zone_radius, zone_maxh = disc.refined_zone if disc.refined_zone else (None, None)
    curve = disc.curve_order if disc.curve_order is not None else (disc.order + 1 if rn > 0 else 0)
    return notched_strip_mesh(length_left=left, length_right=right, maxh=disc.maxh, notch_radius=rn,
                              notch_maxh=disc.notch_maxh * rn if rn > 0 else None, arcs=arcs,
                              tip_levels=disc.resolved_tip_levels(l_ss) if rn == 0 else 0,
                              tip_factor=disc.tip_factor, tip_maxh=disc.tip_maxh, zone_radius=zone_radius,
                              zone_maxh=zone_maxh, curve_order=curve, wake=WAKE if wake_levels else 0.0,
                              wake_levels=wake_levels)


def solve_gel_strip(problem: GelStripProblem, discretization: GelDiscretization | None = None, *,
                    mesh=None, keep_solution: bool = False, linear: bool = False) -> Result:
    """Solve the gel strip by load stepping in the stretch from lam = 1: a
    :class:`~ngcrack.result.Result` of the problem's :meth:`~GelStripProblem.strip_problem` with
    J*/J_e (J_e = G h (lam^2 + lam^-2 - 2)), its domains, the profiles along the crack plane and
    the gel's :class:`~ngcrack.result.GelOutcome` (load steps, J*/J_e at each of them, slow limit;
    with ``linear`` the linear strip's J*/J_e at the same Pe, condition and faces and the gel's nu,
    :func:`ngcrack.models.strip.solve_strip` at order k + 2).  K_I is not defined at finite
    strain: ``KI_over_Ke`` is NaN.

    Raises :class:`ngcrack.errors.SolveError` naming the last converged stretch when the
    stepping stalls; its diagnostics hold ``converged``, the Result at that stretch (flagged
    ``stretch_not_reached``; ``None`` before the first converged step), so that nothing computed is
    lost.  Also when J* is not finite.
    """
    return solve_gel_path(problem, (), discretization, mesh=mesh, keep_solution=keep_solution, linear=linear)[-1]


def solve_gel_path(problem: GelStripProblem, stretches, discretization: GelDiscretization | None = None, *,
                   mesh=None, keep_solution: bool = False, linear: bool = False) -> list[Result]:
    """One load stepping to ``problem.stretch`` that lands on each of ``stretches`` below it (the
    steps never pass one): the Result at each of them, in increasing stretch, then the one at
    ``problem.stretch`` (:func:`solve_gel_strip`, which this is with no stretches).  Each is the
    Result a solve at its own stretch gives, to Newton's tolerance (the same mesh and
    discretisation); the live solution, with ``keep_solution``, is the last one's alone.  A stepping
    that stalls raises :class:`~ngcrack.errors.SolveError` as :func:`solve_gel_strip` does, with the
    Results of the stretches it reached in its diagnostics' ``at_stops``."""
    disc = discretization or GelDiscretization()
    law, lam_target = problem.law, problem.stretch
    plane_stress = problem.condition == "stress"
    timings = {}
    t_start = t0 = time.perf_counter()
    if mesh is None:
        mesh = gel_strip_mesh(problem, disc)
    timings["mesh_s"] = time.perf_counter() - t0

    formulation = GelFormulation(law, problem.condition)
    coupled = CoupledProblem(formulation=formulation, crack_speed=problem.peclet, displacement_order=disc.order + 1,
                             potential_order=disc.order, supg=disc.supg,
                             displacement_dirichlet=("left|top|right" if plane_stress else "left", "top|ligament"),
                             potential_dirichlet="left|right|crack|notch" if problem.faces == "immersed"
                             else "left|right")
    scale = float(np.sqrt(ngs.Integrate(1.0, mesh)))  # sqrt(area): the energy norm of a unit strain
    transport = math.sqrt(max(1.0, problem.peclet))  # the rounding floor of r . du grows with the Pe rows
    current: dict = {"lam": 1.0}
    path: list[tuple[float, float]] = []  # (lam, J*/J_e) of each converged load step
    stops = tuple(sorted({float(lam) for lam in stretches if float(lam) < lam_target}))
    for lam in stops:
        if lam <= 1.0:
            raise ValueError(f"stretches = {list(stretches)!r}: each must lie in (1, {lam_target:g}]")
    at_stops: list[Result] = []
    quadrature = 2 * (disc.order + 1) + 4

    def j_values(gfu, lam: float) -> np.ndarray:  # J*/J_e over the domains at the state gfu holds
        if "integrands" not in current:  # compiled once: they read the GridFunction's current values
            weights = [plateau_weight(r1, r2) for r1, r2 in disc.domains]
            current["integrands"] = [integrand.Compile() for integrand in
                                     formulation.j_integrands(fields(formulation, gfu.components), weights)]
        return np.array([2.0 * ngs.Integrate(integrand, mesh, order=quadrature) / j_elastic(lam)
                         for integrand in current["integrands"]])

    def load(gfu) -> LoadPath:
        current["gfu"] = gfu
        top, right = BoundaryValues(gfu.space, 1, "top"), BoundaryValues(gfu.space, 2, "right")

        def apply(lam: float) -> None:  # the Dirichlet data that change with lam (the others are 0)
            current["lam"] = lam
            top.set(gfu, lam - 1.0)
            right.set(gfu, far_potential(lam))

        def first_guess(lam: float) -> None:  # the homogeneous stretch u2 = eps X2 (not the jump at the top alone)
            gfu.vec[:] = 0.0
            gfu.components[1].Set((lam - 1.0) * ngs.y)

        def on_step(lam: float, report: dict) -> None:
            path.append((lam, float(np.mean(j_values(gfu, lam)))))
            if lam in stops:
                at_stops.append(result(gfu, report, lam, [], keep=False))

        return LoadPath(apply=apply, start=1.0, stop=lam_target, first_step=disc.first_step, min_step=MIN_STEP,
                        name="lambda", first_guess=first_guess, on_step=on_step, stops=stops)

    def tolerance() -> float:  # Newton stops on sqrt(|r . du|) < tol eps sqrt(A) sqrt(max(1, Pe))
        return disc.newton_tolerance * (current["lam"] - 1.0) * scale * transport

    def result(gfu, report: dict, stretch: float, flags: list[str], keep: bool = keep_solution) -> Result:
        """The Result at the state gfu holds, at the stretch ``stretch``."""
        t0 = time.perf_counter()
        values = j_values(gfu, stretch)
        if not np.all(np.isfinite(values)):
            raise SolveError(f"J* is not finite: {list(values)} (lam = {stretch:g}, Pe = {problem.peclet:g}, "
                             f"{problem.condition}, {problem.faces}, r_n = {problem.notch_radius:g})",
                             {"loads": [lam for lam, _ in path], "solution": {"mesh": mesh, "gfu": gfu}})
        mean = float(np.mean(values))
        left, right = strip_ends(problem, disc)
        profiles = sample_profiles(mesh, formulation, gfu.components, stretch - 1.0, length=right, length_left=left,
                                   nearest=1e-3 * problem.notch_radius if problem.notch_radius > 0 else 1e-6)
        timings["post_s"] = time.perf_counter() - t0
        if linear and "j_linear" not in current:  # once: it does not depend on the stretch
            t0 = time.perf_counter()
            strip = StripProblem(peclet=problem.peclet, poisson_ratio=law.nu, condition=problem.condition,
                                 faces=problem.faces)
            current["j_linear"] = solve_strip(strip, Discretization(order=disc.order + 2), keep_solution=False,
                                              snapshot=False).J_over_Je
            timings["linear_s"] = time.perf_counter() - t0
        j_linear = current.get("j_linear")
        timings["wall_s"] = time.perf_counter() - t_start
        outcome = GelOutcome(J_linear_over_Je=j_linear, slow_limit=slow_limit(law, stretch, problem.condition),
                             load_steps=report["load_steps"], factorisations=report["factorizations"],
                             loads=[step["lambda"] for step in report["load_history"]],
                             rejected=[lam for lam, _ in report["load_rejected"]], notch_radius=problem.notch_radius,
                             path_stretch=[lam for lam, _ in path], path_J_over_Je=[j for _, j in path])
        diagnostics = {k: v for k, v in report.items() if k not in ("load_history", "load_rejected")}
        diagnostics["load_rejected"] = [[lam, why] for lam, why in report["load_rejected"]]
        return Result(problem=replace(problem, stretch=stretch).strip_problem(), discretization=disc,
                      J_over_Je=mean, KI_over_Ke=float("nan"), J_domains=values,
                      jintegral_radii=disc.jintegral_radii,
                      J_spread=float((values.max() - values.min()) / abs(mean)), ndof=gfu.space.ndof,
                      timings=dict(timings), profiles=profiles, fields=None, diagnostics=diagnostics, flags=flags,
                      newton_iterations=report["newton_iterations"], gel=outcome,
                      solution={"mesh": mesh, "gfu": gfu, "formulation": formulation} if keep else None)

    try:
        gfu, report, times = solve_coupled(mesh, coupled, [], inverse=disc.inverse, newton_tolerance=tolerance,
                                           newton_maxit=NEWTON_MAXIT, load=load)
    except SolveError as exc:
        what = (f"gel strip (lam = {lam_target:g}, Pe = {problem.peclet:g}, {problem.condition}, {problem.faces}, "
                f"r_n = {problem.notch_radius:g})")
        diagnostics = dict(exc.diagnostics)
        diagnostics["converged"], diagnostics["at_stops"] = None, list(at_stops)  # what was reached
        if path and "gfu" in current:  # the last converged stretch (the stepping restored its state)
            why = flag("stretch_not_reached", f"asked for lam = {lam_target:g}: {' '.join(str(exc).split())}")
            try:
                diagnostics["converged"] = result(current["gfu"], diagnostics, path[-1][0], [why])
            except (SolveError, ValueError):
                pass
        raise SolveError(f"{what}: {exc}", diagnostics) from exc
    timings.update(times)
    return [*at_stops, result(gfu, report, lam_target, [])]


TIP_ERROR_LEVELS = 2
"""The tip levels added for the tip part of the gel's error bar (:func:`solve_with_error`)."""


def solve_with_error(problem: GelStripProblem, discretization: GelDiscretization | None = None, *,
                     linear: bool = False, keep_solution: bool = False) -> Result:
    """:func:`solve_gel_strip` at the order k of ``discretization``, with the error bar
    ``J_error`` = ``J_order_error`` + ``J_tip_error``: abs(J*_k - J*_(k-1))/J_e on the same mesh
    (an upper estimate of the order-k discretisation error where the convergence in the order is
    exponential, docs/notes/gel.md (d)) and, for a sharp tip, abs(J*_(k-1) on a mesh with
    :data:`TIP_ERROR_LEVELS` more tip levels - J*_(k-1))/J_e, the tip grading's part (a notch:
    its radius is the regularisation, 0)."""
    return solve_path_with_error(problem, (), discretization, linear=linear, keep_solution=keep_solution)[-1]


def error_parts(j_k: float, j_low: float, j_deeper: float | None) -> tuple[float, float]:
    """The two parts of the gel's error bar from J*/J_e at order k, at k - 1 and at k - 1 with
    :data:`TIP_ERROR_LEVELS` more tip levels (``None``: a notch, no tip part): (order, tip)."""
    return abs(j_k - j_low), 0.0 if j_deeper is None else abs(j_deeper - j_low)


def solve_path_with_error(problem: GelStripProblem, stretches, discretization: GelDiscretization | None = None, *,
                          linear: bool = False, keep_solution: bool = False) -> list[Result]:
    """:func:`solve_gel_path` with the error bar of :func:`solve_with_error` at each stretch (three
    load steppings through the same stretches: orders k and k - 1, and k - 1 with more tip levels)."""
    disc = discretization or GelDiscretization()
    if disc.order < 2:
        raise ValueError(f"order = {disc.order} must be at least 2 for an error estimate from order - 1")
    mesh = gel_strip_mesh(problem, disc)  # curved (a notch) to the order k + 1 geometry for all solves
    low_disc = replace(disc, order=disc.order - 1)
    lows = solve_gel_path(problem, stretches, low_disc, mesh=mesh)
    results = solve_gel_path(problem, stretches, disc, mesh=mesh, linear=linear, keep_solution=keep_solution)
    deepers: list[Result | None] = [None] * len(results)
    if problem.notch_radius == 0.0:
        deepers = list(solve_gel_path(problem, stretches,
                                      replace(low_disc, tip_levels=disc.tip_levels + TIP_ERROR_LEVELS)))
    for result, low, deeper in zip(results, lows, deepers, strict=True):
        order_error, tip_error = error_parts(result.J_over_Je, low.J_over_Je,
                                             None if deeper is None else deeper.J_over_Je)
        if deeper is not None:
            result.timings["tip_error_s"] = deeper.timings["wall_s"]
        result.timings["order_error_s"] = low.timings["wall_s"]
        assert result.gel is not None
        result.gel.J_order_error, result.gel.J_tip_error = order_error, tip_error
        result.J_error = order_error + tip_error
    return results


def gel_problem(problem: StripProblem) -> GelStripProblem:
    """The :class:`GelStripProblem` of a :class:`~ngcrack.inputs.strip.StripProblem` whose ``law`` is a
    GelLaw (a sharp crack)."""
    if problem.law is None or problem.stretch is None:
        raise ValueError("a StripProblem of the linear gel (law=None) is not a gel strip")
    return GelStripProblem(law=problem.law, stretch=problem.stretch, peclet=problem.peclet,
                           condition=problem.condition, faces=problem.faces)


def gel_discretization(discretization: Discretization | GelDiscretization | None) -> GelDiscretization:
    """The gel strip's discretisation: the defaults, a GelDiscretization as it is, or a
    :class:`~ngcrack.inputs.discretization.Discretization` whose ``order`` becomes the gel's order of
    mu (u one above; the rest of the gel's defaults)."""
    if discretization is None:
        return GelDiscretization()
    if isinstance(discretization, GelDiscretization):
        return discretization
    return GelDiscretization(order=discretization.order)


def solve_gel_problem(problem: StripProblem, discretization: Discretization | GelDiscretization | None = None, *,
                      keep_solution: bool = False, error: bool = False, linear: bool = False) -> Result:
    """Solve the finite-strain gel strip of a StripProblem (:func:`gel_problem`,
    :func:`gel_discretization`): :func:`solve_gel_strip`, or with ``error`` :func:`solve_with_error`;
    with ``linear`` also the linear strip's J*/J_e at the gel's nu."""
    p, disc = gel_problem(problem), gel_discretization(discretization)
    if error:
        return solve_with_error(p, disc, linear=linear, keep_solution=keep_solution)
    return solve_gel_strip(p, disc, keep_solution=keep_solution, linear=linear)
