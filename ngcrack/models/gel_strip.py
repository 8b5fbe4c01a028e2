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
from dataclasses import asdict, dataclass, field, replace

import ngsolve as ngs
import numpy as np

from ..errors import SolveError
from ..fem.assembly import BoundaryValues, CoupledProblem, solve_coupled
from ..fem.mesh import load_specimen
from ..fem.newton import LoadPath
from ..fem.notch_mesh import notched_strip_mesh
from ..inputs.discretization import Discretization
from ..inputs.strip import StripProblem
from ..physics.formulation import fields
from ..physics.gel import GelLaw, far_potential, j_elastic, slow_limit
from ..physics.gel_forms import GelFormulation
from ..physics.jintegral import plateau_weight
from ..validation import CONDITIONS, FACES, check_choice
from .strip import solve_strip

__all__ = ["GelStripProblem", "GelDiscretization", "GelStripResult", "solve_gel_strip", "solve_with_error",
           "gel_problem", "gel_discretization", "solve_gel_problem",
           "gel_strip_mesh",
           "JDOMAINS"]

NEWTON_MAXIT = 20
"""Newton iterations of one load step before the step is halved."""
MIN_STEP = 1e-5
"""The smallest load step in lam before the stepping gives up."""
TIP_LEVELS_MAX = 8
"""The most tip levels ``tip_depth`` asks for: with 9 (tip elements of 5e-8 h) plane-stress Newton did
not converge at Pe = 1e4, lam = 1 + 1e-4 (8 levels: 14 iterations; docs/notes/gel.md, "Fast cracks")."""
WAKE = load_specimen("strip")["mesh"]["wake"]
"""The length behind the tip of the crack face's layers (the linear strip's, ``geometry/strip.toml``)."""
JDOMAINS = ((0.1, 0.4), (0.2, 0.8), (0.1, 0.2), (0.4, 0.8), (0.2, 0.4))
"""(r1, r2) of the J* weights (q = 1 inside r1, 0 outside r2), in units of h."""


@dataclass(frozen=True, kw_only=True)
class GelStripProblem:
    """The gel strip: the law, the stretch lam = 1 + Delta/h (1 < lam <= 2), Pe = V h/D* (D*_s in
    plane stress, D* in plane strain, the linearised ones), the condition (``"stress"`` or
    ``"strain"``), the faces (``"immersed"`` or ``"not-immersed"``) and the notch radius r_n/h
    (0: a sharp crack; in [0, 0.1])."""

    law: GelLaw
    stretch: float
    peclet: float
    condition: str = "stress"
    faces: str = "immersed"
    notch_radius: float = 0.0

    def __post_init__(self):
        if not isinstance(self.law, GelLaw):
            raise ValueError(f"law = {self.law!r} must be a GelLaw")
        for name, low, high in (("stretch", 1.0, 2.0), ("peclet", 1e-6, 1e6), ("notch_radius", 0.0, 0.1)):
            value = float(getattr(self, name))
            if not (low <= value <= high) or (name == "stretch" and value == 1.0):
                raise ValueError(f"{name} = {getattr(self, name)!r} must lie in "
                                 f"{'(' if name == 'stretch' else '['}{low:g}, {high:g}]")
            object.__setattr__(self, name, value)
        check_choice("condition", self.condition, CONDITIONS)
        check_choice("faces", self.faces, FACES)

    @property
    def strain(self) -> float:
        """eps_inf = lam - 1."""
        return self.stretch - 1.0

    @property
    def diffusion_length(self) -> float:
        """l_ss/h = 1/Pe."""
        return 1.0 / self.peclet


@dataclass(frozen=True, kw_only=True)
class GelDiscretization:
    """How the gel strip is discretised: ``order`` k of mu (u has k + 1, z = ln F33 has k, L2), ``maxh`` in the
    core, ``notch_maxh`` (over r_n) at the notch, ``tip_levels``/``tip_factor``/``tip_maxh`` of a sharp tip (at
    least ``tip_levels`` levels; where l_ss < h as many as bring the tip elements below ``tip_depth`` l_ss, as
    on the linear strip, to at most :data:`TIP_LEVELS_MAX`; ``tip_depth`` None: ``tip_levels`` exactly),
    ``supg`` (the SUPG term of the solvent balance, as on the linear strip), ``wake`` (``"auto"``: where l_ss <
    h, geometric layers along the crack face of a sharp tip over the linear strip's wake length, down to
    ``wake_depth`` l_ss, at most :data:`TIP_LEVELS_MAX` of them, since the tip gets as many levels; ``"off"``:
    none), ``zone`` = (radius, maxh) of a refined half disc at the tip (or None), ``length`` (the ends at length
    max(h, l_ss); the wake of not-immersed faces at length h), the J* ``domains``, the first load step, the
    Newton tolerance (Newton stops when sqrt(|r . du|) falls below it times eps_inf sqrt(A) sqrt(max(1, Pe)), A
    the strip's area: the energy norm of the strain eps_inf over the strip; the solvent rows carry Pe, and the
    rounding floor of the measure grows as sqrt(Pe), docs/notes/gel.md) and the direct solver."""

    order: int = 3
    maxh: float = 0.5
    notch_maxh: float = 0.25
    tip_levels: int = 4
    tip_factor: float = 0.2
    tip_maxh: float | None = 0.1
    tip_depth: float | None = 1e-3
    supg: bool = True
    wake: str = "auto"
    wake_depth: float = 0.1
    zone: tuple | None = None
    length: float = 40.0
    domains: tuple = JDOMAINS
    first_step: float = 0.25
    newton_tolerance: float = 1e-8
    inverse: str = "umfpack"
    curve_order: int | None = None

    def __post_init__(self):
        if not (1 <= int(self.order) <= 8):
            raise ValueError(f"order = {self.order!r} must lie in [1, 8]")
        check_choice("wake", self.wake, ("auto", "off"))

    @property
    def tip_size(self) -> float:
        """The element size at the tip vertex before the geometric refinement."""
        return self.maxh if self.tip_maxh is None else self.tip_maxh

    def _levels_to(self, target: float) -> int:
        return max(1, math.ceil(math.log(target / self.tip_size) / math.log(self.tip_factor)))

    def resolved_tip_levels(self, diffusion_length: float) -> int:
        """The sharp tip's refinement levels: ``tip_levels``, or more where l_ss < h (``tip_depth``),
        but not more than :data:`TIP_LEVELS_MAX` (unless ``tip_levels`` asks for them)."""
        if self.tip_depth is None or diffusion_length >= 1.0:
            return self.tip_levels
        wanted = min(self._levels_to(self.tip_depth * diffusion_length), TIP_LEVELS_MAX)
        return max(self.tip_levels, wanted)

    def resolved_wake_levels(self, diffusion_length: float) -> int:
        """The layers along the crack face (``wake``): none where l_ss >= h; at most
        :data:`TIP_LEVELS_MAX` (the tip vertex is refined as often as the deepest layer)."""
        if self.wake == "off" or diffusion_length >= 1.0:
            return 0
        return min(self._levels_to(self.wake_depth * diffusion_length), TIP_LEVELS_MAX)


@dataclass
class GelStripResult:
    """J*/J_e of the gel strip (J_e = G h (lam^2 + lam^-2 - 2)), its J* domains and their spread,
    the slow limit of the stretch, the load steps and Newton iterations, dofs and timings."""

    problem: GelStripProblem
    discretization: GelDiscretization
    J_over_Je: float
    J_domains: list
    J_spread: float
    slow_limit: float
    load_steps: int
    newton_iterations: int
    factorisations: int
    loads: list
    ndof: int
    timings: dict = field(default_factory=dict)
    rejected: list = field(default_factory=list)
    J_linear_over_Je: float | None = None
    J_error: float | None = None
    solution: dict | None = None

    def to_dict(self) -> dict:
        """The keys a gel run reports (law, stretch, N_Omega, chi, lam0, nu, J_over_Je, J_spread,
        load_steps, newton_iterations, notch_radius) and the rest as plain numbers."""
        p, law = self.problem, self.problem.law
        return {"law": "gel", "stretch": p.stretch, "peclet": p.peclet, "condition": p.condition,
                "faces": p.faces, "N_Omega": law.N_Omega, "chi": law.chi, "mu0": law.mu0, "lam0": law.lam0,
                "nu": law.nu, "notch_radius": p.notch_radius, "J_over_Je": self.J_over_Je,
                "J_domains": list(self.J_domains), "J_spread": self.J_spread, "slow_limit": self.slow_limit,
                "J_linear_over_Je": self.J_linear_over_Je, "J_error": self.J_error,
                "load_steps": self.load_steps, "newton_iterations": self.newton_iterations,
                "factorisations": self.factorisations, "ndof": self.ndof,
                "timings": dict(self.timings), "discretization": asdict(self.discretization)}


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
    zone_radius, zone_maxh = disc.zone if disc.zone else (None, None)
    curve = disc.curve_order if disc.curve_order is not None else (disc.order + 1 if rn > 0 else 0)
    return notched_strip_mesh(length_left=left, length_right=right, maxh=disc.maxh, notch_radius=rn,
                              notch_maxh=disc.notch_maxh * rn if rn > 0 else None, arcs=arcs,
                              tip_levels=disc.resolved_tip_levels(l_ss) if rn == 0 else 0,
                              tip_factor=disc.tip_factor, tip_maxh=disc.tip_maxh, zone_radius=zone_radius,
                              zone_maxh=zone_maxh, curve_order=curve, wake=WAKE if wake_levels else 0.0,
                              wake_levels=wake_levels)


def solve_gel_strip(problem: GelStripProblem, discretization: GelDiscretization | None = None, *,
                    mesh=None, keep_solution: bool = False, linear: bool = False) -> GelStripResult:
    """Solve the gel strip by load stepping in the stretch from lam = 1 and return J*/J_e;
    with ``linear``, also the linear strip's J*/J_e at the same Pe, condition and faces and the
    gel's nu (:func:`ngcrack.models.strip.solve_strip`, order k + 2).

    Raises :class:`ngcrack.errors.SolveError` naming the last converged stretch when the
    stepping stalls, or when J* is not finite.
    """
    disc = discretization or GelDiscretization()
    law, lam_target = problem.law, problem.stretch
    plane_stress = problem.condition == "stress"
    timings = {}
    t0 = time.perf_counter()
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
    current = {"lam": 1.0}

    def load(gfu) -> LoadPath:
        top, right = BoundaryValues(gfu.space, 1, "top"), BoundaryValues(gfu.space, 2, "right")

        def apply(lam: float) -> None:  # the Dirichlet data that change with lam (the others are 0)
            current["lam"] = lam
            top.set(gfu, lam - 1.0)
            right.set(gfu, far_potential(lam))

        def first_guess(lam: float) -> None:  # the homogeneous stretch u2 = eps X2 (not the jump at the top alone)
            gfu.vec[:] = 0.0
            gfu.components[1].Set((lam - 1.0) * ngs.y)

        return LoadPath(apply=apply, start=1.0, stop=lam_target, first_step=disc.first_step, min_step=MIN_STEP,
                        name="lambda", first_guess=first_guess)

    def tolerance() -> float:  # Newton stops on sqrt(|r . du|) < tol eps sqrt(A) sqrt(max(1, Pe))
        return disc.newton_tolerance * (current["lam"] - 1.0) * scale * transport

    try:
        gfu, report, times = solve_coupled(mesh, coupled, [], inverse=disc.inverse, newton_tolerance=tolerance,
                                           newton_maxit=NEWTON_MAXIT, load=load)
    except SolveError as exc:
        raise SolveError(f"gel strip (lam = {lam_target:g}, Pe = {problem.peclet:g}, {problem.condition}, "
                         f"{problem.faces}, r_n = {problem.notch_radius:g}): {exc}", exc.diagnostics) from exc
    fes = gfu.space
    loads = [step["lambda"] for step in report["load_history"]]
    timings.update(times)
    t0 = time.perf_counter()
    post = fields(formulation, gfu.components)
    Je = j_elastic(lam_target)
    order = 2 * (disc.order + 1) + 4
    integrands = formulation.j_integrands(post, [plateau_weight(r1, r2) for r1, r2 in disc.domains])
    values = [2.0 * ngs.Integrate(integrand.Compile(), mesh, order=order) / Je for integrand in integrands]
    if not all(np.isfinite(values)):
        raise SolveError(f"J* is not finite: {values} (lam = {lam_target:g}, Pe = {problem.peclet:g}, "
                         f"{problem.condition}, {problem.faces}, r_n = {problem.notch_radius:g})",
                         {"loads": loads, "solution": {"mesh": mesh, "gfu": gfu}})
    timings["post_s"] = time.perf_counter() - t0
    j_linear = None
    if linear:
        t0 = time.perf_counter()
        strip = StripProblem(peclet=problem.peclet, poisson_ratio=law.nu, condition=problem.condition,
                             faces=problem.faces)
        j_linear = solve_strip(strip, Discretization(order=disc.order + 2), keep_solution=False,
                               snapshot=False).J_over_Je
        timings["linear_s"] = time.perf_counter() - t0
    return GelStripResult(problem=problem, discretization=disc, J_over_Je=float(np.mean(values)),
                          J_linear_over_Je=j_linear,
                          J_domains=values, J_spread=float(np.max(values) - np.min(values)),
                          slow_limit=slow_limit(law, lam_target, problem.condition),
                          load_steps=report["load_steps"], newton_iterations=report["newton_iterations"],
                          factorisations=report["factorizations"],
                          loads=loads, ndof=fes.ndof, timings=timings, rejected=report["load_rejected"],
                          solution={"mesh": mesh, "gfu": gfu} if keep_solution else None)


def solve_with_error(problem: GelStripProblem, discretization: GelDiscretization | None = None, *,
                     linear: bool = False) -> GelStripResult:
    """:func:`solve_gel_strip` at the order k of ``discretization`` and at k - 1 on the same mesh: the
    result of order k with ``J_error`` = |J*_k - J*_(k-1)|/J_e, an upper estimate of the order-k
    discretisation error where the convergence in the order is exponential (docs/notes/gel.md (d))."""
    disc = discretization or GelDiscretization()
    if disc.order < 2:
        raise ValueError(f"order = {disc.order} must be at least 2 for an error estimate from order - 1")
    mesh = gel_strip_mesh(problem, disc)  # curved (a notch) to the order k + 1 geometry for both solves
    low = solve_gel_strip(problem, replace(disc, order=disc.order - 1), mesh=mesh)
    result = solve_gel_strip(problem, disc, mesh=mesh, linear=linear)
    result.J_error = abs(result.J_over_Je - low.J_over_Je)
    return result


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
                      keep_solution: bool = False, error: bool = False, linear: bool = False) -> GelStripResult:
    """Solve the finite-strain gel strip of a StripProblem (:func:`gel_problem`,
    :func:`gel_discretization`): :func:`solve_gel_strip`, or with ``error`` :func:`solve_with_error`;
    with ``linear`` also the linear strip's J*/J_e at the gel's nu."""
    p, disc = gel_problem(problem), gel_discretization(discretization)
    if error:
        return solve_with_error(p, disc, linear=linear)
    return solve_gel_strip(p, disc, keep_solution=keep_solution, linear=linear)
