"""The long pure-shear strip of Section 3 (Fig. 1), with or without the cohesive zone of
Section 5 on the ligament.

Boundary conditions on the upper half (formulation of Section 6):

- top x2 = h: u2 = h eps_inf, u1 = 0 (plane stress), zero flux;
- crack face: traction free; immersed mu = 0, not immersed zero flux;
- ligament without a zone: u2 = 0, sigma12 = 0, zero flux (symmetry); with a zone:
  sigma12 = 0, the cohesive traction sigma_c (5.2) and, for the permeable zone, the
  solvent exchange with the zone (5.5) -- the interface terms of (A.1), (A.2);
- ends x1 = -a, +a: u1 = 0, t2 = 0; mu(-a) = 0, mu(+a) = mu_inf = -2 G Omega eps_s, with
  eps_s = eps_inf, or the strip strain of the cohesive layer in series (footnote 4).
  The right end lies at a = length max(h, l_ss); the left end too, except behind
  impermeable faces without a permeable zone, where it lies length h behind the tip
  (:func:`drained_wake`: the long wake of a slow crack is too badly conditioned).

Plane strain (footnote 3): the undrained, incompressible far field needs
eps11 = -eps_inf, which u1 = 0 on the top and the right end forbids.  ngcrack relaxes
x1 there: the top grip slides (sigma12 = 0), the right end is traction free, and
u1 = 0 only at the left end (the unloaded wake) removes the rigid translation.  Far
ahead this gives eps11 = -eps22 = -eps_inf, c = c0, sigma11 = 0, sigma22 = 4 G eps_inf
and the same mu_inf = -2 G Omega eps_inf as in plane stress.
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

import numpy as np

from ..analysis.checks import result_flags
from ..fem.assembly import CoupledProblem, DirichletDatum, solve_coupled
from ..fem.mesh import load_specimen, strip_mesh
from ..fem.sampling import axis_profiles, field_snapshot
from ..inputs.discretization import Discretization
from ..inputs.strip import StripProblem
from ..physics.asymptotics import far_field_potential, far_field_stress
from ..physics.formulation import Formulation
from ..physics.formulation import fields as named_fields
from ..physics.jintegral import j_domains, j_star
from ..physics.law import e_tilde, j_elastic, k_elastic, plane_law, stress_intensity
from ..result import Profiles, Result

if TYPE_CHECKING:  # the sheet extrudes the strip's mesh (models.sheet); a strip run does not build its classes
    from ..inputs.sheet import SheetProblem

__all__ = ["solve_strip", "far_field", "traction_separation", "strip_ends", "drained_wake", "mesh_arguments",
           "build_mesh", "coupled_problem"]


def far_field(problem: StripProblem) -> dict:
    """Undrained far field ahead of the tip, normalised by eps_inf (Section 6), with the
    cohesive layer in series when there is one (footnote 4, (6.4))."""
    s = problem.strip_strain
    return {"mu": far_field_potential(s), "sigma22": far_field_stress(s), "strain": s}


def drained_wake(problem: StripProblem | SheetProblem) -> bool:
    """Whether the infinite strip's wake holds mu = 0, c = c0 to within e^(-pi |x1|/h) a few h
    behind the tip, so that the strip's left end (mu = 0) can lie ``length`` h behind the tip
    instead of ``length`` max(h, l_ss).

    True for impermeable crack faces without a solvent-permeable zone: the total solvent flux
    through a cross-section, -Pe int Omega(c - c0) dx2 - M0 int dmu/dx1 dx2, is the same at every
    x1 (zero flux on the top, the faces and the ligament); far ahead it is 0 (undrained, c =
    c0), so far behind c = c0, and the wake is unloaded (a rigid translation by the grip), so
    mu = 0 there.  Behind a slow crack the only slowly varying mode of the wake,
    exp(-x1/(2(1-nu) l_ss)), grows toward the left end, i.e. it is a layer at the end that the
    infinite solution (already 0 there) does not excite.  The long wake is ill-conditioned: at
    Pe = 1e-6 a wake of 40 l_ss = 4e7 h is meshed with elements ~1e7 h long and 0.5 h high; the
    level of mu in the wake is then carried to the tip only by the axial coupling of those
    elements, 1e-14 of their transverse coupling, i.e. below the rounding of the assembled matrix
    (J*/J_e = 0.6471 against 0.659109, and 0.9519 at 1e-8; the residual check passes).  With the
    short wake (benchmarks/edge_study.py, nu = 0 ... 0.45): within 7.4e-7 of the slow limit for
    1e-6 <= Pe <= 1e-5, 2.8e-6 at 1e-8, 1.2e-5 at 1e-10 (there the ahead, 4e11 h long, is the
    same kind of ill-conditioned).
    Immersed faces hold mu = 0 on the whole face, which pins the long wake (verified); a
    permeable zone with impermeable faces leaves solvent in the wake (c != c0), so both keep it.
    """
    return problem.faces == "not-immersed" and problem.zone != "permeable"


def strip_ends(problem: StripProblem | SheetProblem, disc: Discretization) -> tuple[float, float]:
    """Distances (left, right) of the strip's ends from the tip, in units of h: ``length``
    max(h, l_ss) ahead, the same behind except for a drained wake (:func:`drained_wake`),
    which ends ``length`` h behind the tip."""
    far = disc.length * max(1.0, problem.diffusion_length)
    return (disc.length if drained_wake(problem) else far), far


def _arcs(disc: Discretization, diffusion_length: float, zone: str | None) -> tuple[float, ...]:
    """The radii of the circles around the tip that the mesh follows: the J* radii and the tip
    patch (:meth:`ngcrack.Discretization.resolved_tip_patch`)."""
    patch = disc.resolved_tip_patch(diffusion_length, zone)
    return tuple(sorted({*disc.jintegral_radii, *([patch] if patch is not None else [])}))


def mesh_arguments(problem: StripProblem | SheetProblem, disc: Discretization) -> dict:
    """The arguments of :func:`ngcrack.fem.mesh.strip_mesh` for ``problem``: all its mesh
    depends on (two points with the same arguments have the same mesh)."""
    spec = load_specimen("strip")["mesh"]
    left, right = strip_ends(problem, disc)
    wake_levels = disc.resolved_wake_levels(problem.diffusion_length, problem.condition, problem.zone)
    ahead_levels = disc.resolved_ligament_levels(problem.diffusion_length, problem.zone)
    tip_levels = max(disc.resolved_tip_levels(problem.smallest_length), wake_levels, ahead_levels)
    return dict(length_left=left, length_right=right, maxh=disc.maxh, tip_levels=tip_levels,
                tip_factor=disc.tip_factor, core=spec["core"], stretch=spec["stretch"],
                arcs=_arcs(disc, problem.diffusion_length, problem.zone),
                wake=spec["wake"] if wake_levels else 0.0,
                wake_levels=wake_levels, tip_maxh=disc.tip_maxh,
                ahead=spec["ahead"] if ahead_levels else 0.0, ahead_levels=ahead_levels)


def build_mesh(problem: StripProblem | SheetProblem, disc: Discretization):
    """The strip's 2D mesh (also the in-plane mesh the 3D sheet extrudes)."""
    return strip_mesh(**mesh_arguments(problem, disc))


def coupled_problem(problem: StripProblem, disc: Discretization,
                    formulation: Formulation | None = None) -> CoupledProblem:
    """What the assembly needs: the formulation (default: the plane law of the problem's
    condition), the orders and the Dirichlet boundaries (see the module docstring), the cohesive
    zone on the ligament if any."""
    zone = problem.zone
    return CoupledProblem(
        formulation=formulation or plane_law(problem.poisson_ratio, problem.condition), crack_speed=problem.peclet,
        displacement_order=disc.order + disc.resolved_displacement_offset(zone), potential_order=disc.order,
        displacement_dirichlet=("left|top|right" if problem.condition == "stress" else "left",
                                "top|ligament" if zone is None else "top"),
        potential_dirichlet="left|right|crack" if problem.immersed else "left|right",
        supg=disc.supg, zone=zone, cohesive_length=problem.cohesive_length)


def solve_strip(problem: StripProblem, discretization: Discretization | None = None,
                *, keep_solution: bool = True, snapshot: bool = True) -> Result:
    """Solve the strip and post-process J*, K_I, profiles (see :func:`ngcrack.solve`); the linear
    law only (a GelLaw's strip is :func:`ngcrack.models.gel_strip.solve_gel_problem`)."""
    if problem.law is not None:
        raise ValueError(f"law = {problem.law!r}: solve_strip solves the linear gel; solve the finite-strain "
                         "gel with ngcrack.solve (ngcrack.models.gel_strip)")
    disc = discretization or Discretization()
    timings = {}
    t_start = t0 = time.perf_counter()

    mesh = build_mesh(problem, disc)
    timings["mesh_s"] = time.perf_counter() - t0

    coupled = coupled_problem(problem, disc)
    law, zone, lc = coupled.formulation, problem.zone, problem.cohesive_length
    p, pu = coupled.potential_order, coupled.displacement_order
    eps = problem.applied_strain
    far = far_field(problem)
    dirichlet = [DirichletDatum(field="u2", value=eps, boundaries="top"),
                 DirichletDatum(field="mu", value=far["mu"] * eps, boundaries="right")]
    gfu, diagnostics, times = solve_coupled(mesh, coupled, dirichlet, inverse=disc.inverse,
                                            newton_tolerance=NEWTON_TOLERANCE * eps, newton_maxit=NEWTON_MAXIT)
    timings.update(times)

    t0 = time.perf_counter()
    state = named_fields(law, gfu.components)
    J_e = j_elastic(eps)  # (3.4), G = h = 1
    J, J_domain_mean, spread = j_domains(law, mesh, state, disc.jintegral_radii,
                                         order=2 * pu + 4, zone=zone, cohesive_length=lc)
    J_star, delta_tip, _ = j_star(J_domain_mean, zone=zone, cohesive_length=lc, state=state,
                                  point=mesh(0.0, 0.0) if zone else None)  # (5.8), (5.10) with a zone
    J, J_domain_mean, J_star = J / J_e, J_domain_mean / J_e, J_star / J_e
    # (4.9): K = sqrt(J* E~) with the drained E~ of the plane condition, K_e of (3.5)
    KI_over_Ke = stress_intensity(J_star * j_elastic(1.0), e_tilde=e_tilde(problem.poisson_ratio, problem.condition)) \
        / k_elastic(problem.condition)
    left, right = strip_ends(problem, disc)
    profiles = sample_profiles(mesh, law, gfu.components, eps, length=right, length_left=left, zone=zone,
                               cohesive_length=lc, nearest=min(1e-8, 1e-3 * problem.smallest_length))
    fields = field_snapshot(mesh, law, gfu, eps, (pu, p)) if snapshot else None
    timings["post_s"] = time.perf_counter() - t0
    timings["wall_s"] = time.perf_counter() - t_start

    flags = result_flags(J_domains=J, J_star=J_star, J_domain_mean=J_domain_mean, spread=spread,
                         zone=zone, problem=problem, tol=disc.tol)  # ngcrack.analysis.checks: SolveError if not finite

    return Result(problem=problem, discretization=disc, J_over_Je=J_star, KI_over_Ke=KI_over_Ke,
                  J_domains=J, jintegral_radii=disc.jintegral_radii, J_spread=spread,
                  ndof=gfu.space.ndof, timings=timings, profiles=profiles, fields=fields,
                  diagnostics=diagnostics, flags=flags,
                  J_domain_over_Je=J_domain_mean,
                  delta_tip_norm=None if delta_tip is None else delta_tip / eps,
                  newton_iterations=diagnostics["newton_iterations"],
                  solution={"mesh": mesh, "gfu": gfu, "law": law} if keep_solution else None)


NEWTON_TOLERANCE = 1e-8
"""Newton stops when its error measure sqrt(|r . du|) falls below this times eps_inf
(dimensionless).  At Pe = 1e6, l_c/h = 1e-5, eps_inf = 1e-3, order 5, one more iteration,
which 1e-10 asked for, changes J*/J_e by less than 1e-12 (the Newton and chord histories:
docs/notes/convergence.md, "Newton's tolerance"; benchmarks/results/newton_reuse.csv)."""
NEWTON_MAXIT = 25
"""Newton steps (Newton and chord) before the solve counts as failed (2-6 Newton
steps are needed for 1e-2 <= Pe <= 1e7, 1e-4 <= eps_inf <= 1e-2; with the chord steps 2-10,
tests/test_cohesive.py)."""


def sample_profiles(mesh, law, components, eps, *, length, length_left=None, zone=None,
                    cohesive_length=None, nearest=1e-8) -> Profiles:
    """Opening, sigma22, mu (and the cohesive traction) along x2 = 0, log-spaced toward
    the tip on both sides, from ``nearest`` to ``length`` ahead (``length_left`` behind,
    default ``length``), 400 points on each side (:func:`ngcrack.fem.sampling.axis_profiles`)."""
    r = np.geomspace(nearest, length * (1 - 1e-9), 400)
    rl = r if length_left is None else np.geomspace(min(nearest, 1e-3 * length_left),
                                                    length_left * (1 - 1e-9), 400)
    return axis_profiles(mesh, law, components, np.concatenate([-rl[::-1], r]), scale=eps, zone=zone,
                         cohesive_length=cohesive_length)


def traction_separation(result: Result):
    """The rate-dependent traction-separation relation of the zone (Fig. 16d).

    Returns ``(delta, sigma_c)`` along the zone x1 > 0, ordered from the tip:
    delta/(h eps_inf) and sigma_c/(G eps_inf), from the result's profiles.
    """
    profiles = result.profiles
    if profiles is None:  # a point read back from a sweep store without its profiles
        raise ValueError("the result has no profiles (read from a sweep store without them)")
    if profiles.traction is None:
        raise ValueError("the result has no cohesive zone (cohesive_length is None)")
    ahead = profiles.x1 > 0
    return profiles.opening[ahead], profiles.traction[ahead]
