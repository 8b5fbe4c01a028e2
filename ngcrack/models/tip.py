"""The crack-tip model of the fast limit (Appendix B, Section 6.2), with or without a
cohesive zone (Fig. 10).

The upper half disc r <= R around the tip.  Without a zone lengths are in units of
l_ss = D/adot (so the crack speed is adot = D/l_ss = 1 in the forms of
:mod:`ngcrack.physics.forms`); with one in units of l_c = G/k (k = 1, adot = l_c/l_ss).
R is ``TipDiscretization.radius`` times max(l_ss, l_c).  Boundary conditions
(``geometry/tip.toml``):

- arc r = R: the incompressible elastic K-field (B.1), (B.2),
  u1 = K_e/(2G) sqrt(r/(2 pi)) cos(theta/2) [alpha - 1 + 2 sin^2(theta/2)],
  u2 = K_e/(2G) sqrt(r/(2 pi)) sin(theta/2) [alpha + 1 - 2 cos^2(theta/2)],
  alpha = 5/3 in plane stress ((3 - nu)/(1 + nu) at nu = 1/2), 3 - 4 (1/2) = 1 in plane
  strain, and the chemical potential of the undrained gel (6.1),
  mu = -(2 Omega/3) K_e cos(theta/2)/sqrt(2 pi r) in plane stress,
  mu = -Omega K_e cos(theta/2)/sqrt(2 pi r) in plane strain;
- crack face theta = pi: traction free, mu = 0 (immersed);
- ligament theta = 0: u2 = 0, sigma12 = 0, zero flux (symmetry); with a cohesive zone
  instead the permeable zone of Section 5, the same ligament terms of (A.1), (A.2) as the
  strip (:func:`ngcrack.physics.cohesive.traction_work`, :func:`ngcrack.physics.cohesive.zone_diffusion`),
  solved by Newton from the solution without the zone's (nonlinear) diffusion.  J*/J_e is
  then J*_tip from the tip opening (5.8), and the domain J* with the zone terms
  (:func:`ngcrack.physics.jintegral.zone_j_terms`) is the independent check.

Derivation of the two mu (checked by ``tests/test_tip.py`` with
:meth:`~ngcrack.physics.law.SmallStrainLaw.volumetric` and
:meth:`~ngcrack.physics.law.SmallStrainLaw.stress` on the K-field):
far from the tip the gel is undrained, c = c0.  In plane stress (2.9) then gives
mu = -2 G Omega (eps11 + eps22), and the incompressible plane-stress K-field has
eps11 + eps22 = (sigma11 + sigma22)/(6G) = K_e cos(theta/2)/(3G sqrt(2 pi r)).  In plane
strain c = c0 means eps11 + eps22 = 0 (the alpha = 1 field is isochoric), so
sigma_ab = 2G eps_ab - mu/Omega delta_ab and mu = -Omega (sigma11 + sigma22)/2, minus the
mean in-plane stress, with sigma11 + sigma22 = 2 K_e cos(theta/2)/sqrt(2 pi r).  Both
also satisfy the diffusion equation exactly (c = c0 and mu harmonic) and mu = 0 on the
crack faces.

The K-field is exact only as R/l_ss -> infinity; at finite R it leaves an error in
K_I that falls like l_ss/R (benchmarks/tip_radius.py), which sets the default radius.
With a cohesive zone the error in J*/J_e is ~ 0.1-0.4 l_c/R, large against J*/J_e itself
for l_c/l_ss >> 1, so J* is extrapolated from the discs R and 10 R
(``TipDiscretization.radius_extrapolation``; R at least l_c^2/l_ss, :func:`inner_radius`); the
mesh has geometric layers along the whole crack face and zone for the solvent layers there
(``face_layers``), and the zone's far-field opening is added to the arc data
(:func:`zone_opening_correction`).  Order study over Fig. 10a's range: benchmarks/tip_zone_orders.py.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence

import ngsolve as ngs
import numpy as np

from ..analysis.checks import flag, result_flags
from ..errors import SolveError
from ..fem.assembly import CoupledProblem, DirichletDatum, solve_coupled
from ..fem.mesh import MeshRangeError, NonconformingMeshError, disc_mesh, load_specimen
from ..fem.sampling import axis_profiles, field_snapshot
from ..inputs.discretization import Discretization
from ..inputs.tip import TipDiscretization, TipProblem
from ..physics.asymptotics import k_field_potential, undrained_potential_factor
from ..physics.cohesive import j_tip
from ..physics.forms import if_pos
from ..physics.formulation import fields as named_fields
from ..physics.jintegral import j_domains, j_star
from ..physics.law import plane_law, stress_intensity, undrained_j_elastic
from ..result import Profiles, Result

__all__ = ["solve_tip", "k_field", "mesh_rings", "asymptotic_radius", "inner_radius"]

NEWTON_TOLERANCE = 1e-10
"""Newton (with a cohesive zone) stops when its error measure sqrt(|r . du|) falls below
this times K_e sqrt(R) (the scale of the energy of the K-field in the disc)."""
NEWTON_MAXIT = 25
EXTRAPOLATION_SAFETY = 0.3
"""Error bar of the extrapolation R -> infinity over its correction, from (R, 10 R) with
R >= 1e3 max(l_c, l_ss).  At l_c/l_ss = 1e3, order 4, the extrapolant from R = 1e3,
1e4 is 3.5e-6 off that from 1e4, 1e5 (0.1 of its correction 3.6e-5); 0.3 leaves a margin
of 3."""
EXTRAPOLATION_ASYMPTOTIC = 1e3
"""Inner disc radius / max(l_c, l_ss) from which on EXTRAPOLATION_SAFETY applies, and at
least l_c/l_ss (:func:`asymptotic_radius`)."""
EXTRAPOLATION_SMALL = 2.0
"""The same for a smaller inner disc (a user's --radius, or R/10 and R when the disc of 10 R
cannot be meshed): the extrapolant from R = 1e2, 1e3 is 1.35e-4 off that from 1e3,
1e4 at l_c/l_ss = 1e3 (0.58 of its correction 2.3e-4) and 4.7e-5 off at l_c/l_ss = 10, order
3 (1.0 of its correction)."""
OUTER_RATIOS = (1.0, 3.0, 10.0, 5.0, 0.5, 0.3)
"""The outer disc of the extrapolation is extrapolation_ratio times one of these times R, the
first that is conforming and at most MAX_RADIUS (at the default R = 1e3: 1e4, 3e4, 1e5, ...)."""
MAX_RADIUS = 1e6
"""The largest disc radius / max(l_c, l_ss) tried.  OCC does not mesh 1e6 as it is;
:func:`ngcrack.fem.mesh.disc_mesh` builds it shrunk, which its innermost ring (0.25 l_ss)
allows up to about 1e6 l_c at l_c/l_ss = 1e5."""
MAX_SCALE = 1e11
"""The largest disc radius / l_ss tried for the outer disc.  At order 5 J*_tip and the domain
J* agree to 6e-6 at l_c/l_ss = 1e4, R = 1e5 l_c (1e9 l_ss) and to 1.2e-5 at 1e5, 1e5 l_c
(1e10 l_ss) (benchmarks/archive/results/tip_zone_radius.csv; docs/notes/convergence.md,
"The crack-tip model's discs")."""
RADIUS_TOLERANCE = 1e-3
"""Largest relative error bar of the extrapolation R -> infinity that passes unflagged."""


def asymptotic_radius(problem: TipProblem) -> float:
    """The smallest inner disc radius / max(l_c, l_ss) of the extrapolation R -> infinity
    with the bar EXTRAPOLATION_SAFETY: EXTRAPOLATION_ASYMPTOTIC, and at least l_c/l_ss
    (R >= l_c^2/l_ss, where the solvent layer along the zone, sqrt(l_ss r) thick, outgrows
    l_c).  At order 3, R = 1e2 ... 1e5 l_c, the differences J*(R) - J*(10 R) fall by
    6.4, 8.9 per decade at l_c/l_ss = 1e3 from R = 1e2, by 4.8 at 1e4 from 1e2 and 9 from
    1e3 (1e3 -> 1e4 -> 3e4), 1/R only beyond ~ l_c^2/l_ss; at 1e5 the fall from 1e3 to
    1e5 l_c is slower than 1/R throughout (the extrapolant from R = 1e3, 1e4 l_c is ~5 %
    above that from 3e4, 1e5)."""
    ratio = problem.lc_over_lss if problem.zone else None
    return max(EXTRAPOLATION_ASYMPTOTIC, ratio) if ratio and ratio > 1 else EXTRAPOLATION_ASYMPTOTIC


def _largest_radius(problem: TipProblem) -> float:
    """The largest disc radius / max(l_c, l_ss) tried: MAX_RADIUS, at most MAX_SCALE l_ss."""
    return min(MAX_RADIUS, MAX_SCALE * problem.l_ss / problem.largest_length)


def inner_radius(problem: TipProblem, disc: TipDiscretization) -> float:
    """The inner disc of the extrapolation R -> infinity / max(l_c, l_ss): ``disc.radius``,
    raised for a zone longer than that (l_c/l_ss > R) to l_c/l_ss (R = l_c^2/l_ss, see
    :func:`asymptotic_radius`) or the largest whose outer disc (``extrapolation_ratio`` R)
    is at most :func:`_largest_radius`: at the default R = 1e3, 1e4 l_c at l_c/l_ss = 1e4
    (outer 1e5 l_c) and 1e5 l_c at 1e5 (outer 1e6 l_c = 1e11 l_ss)."""
    radius = disc.radius
    ratio = disc.resolved_extrapolation_ratio(problem)
    lc_over_lss = problem.lc_over_lss  # not None exactly with a zone (TipProblem.zone)
    if ratio and lc_over_lss is not None and lc_over_lss > radius:
        radius = max(radius, min(lc_over_lss, _largest_radius(problem) / ratio))
    return radius


def k_field(condition: str, stress_intensity: float) -> dict:
    """The incompressible elastic K-field (B.1), (B.2), (6.1) as CoefficientFunctions of (x, y).

    Returns ``{"u1", "u2", "mu"}`` with G = Omega = 1.  Half angles from
    cos(theta/2) = sqrt((r + x1)/(2r)), sin(theta/2) = sqrt((r - x1)/(2r)) (upper half
    plane), which stay exact on the crack face, where atan2 would flip to -pi for
    x2 = -0.
    """
    x, y = ngs.x, ngs.y
    r = ngs.sqrt(x * x + y * y)
    c = ngs.sqrt(if_pos(r + x, (r + x) / (2 * r), 0))
    s = ngs.sqrt(if_pos(r - x, (r - x) / (2 * r), 0))
    alpha = 5.0 / 3.0 if condition == "stress" else 1.0
    amplitude = stress_intensity / 2 * ngs.sqrt(r / (2 * math.pi))
    return {"u1": amplitude * c * (alpha - 1 + 2 * s * s),
            "u2": amplitude * s * (alpha + 1 - 2 * c * c),
            "mu": k_field_potential(stress_intensity, c, ngs.sqrt(2 * math.pi * r), condition)}  # (6.1)


def zone_opening_correction(condition: str, stress_intensity: float, cohesive_length: float,
                            radius: float):
    """The zone's half opening at the arc, spread over the arc: (delta_R/2) cos^2(theta/2).

    Far from the tip (r >> l_c, l_ss) the zone is a thin elastic layer in the undrained
    K-field: sigma_c = k delta - mu = sigma22, so k delta = sigma22 + mu =
    (1 - m) K_e/sqrt(2 pi r) on theta = 0, m = 2/3 in plane stress, 1 in plane strain
    ((6.1)).  The bare K-field has u2 = 0 there, so imposing it on the arc clamps the zone
    at r = R; the mismatch is a corner singularity that pollutes the whole solution and
    makes J*_tip converge only algebraically in the element order.  Adding this term to
    u2 on the arc makes the data match the zone's opening at the corner (to O(l_c/R)).
    """
    m = undrained_potential_factor(condition)
    delta_r = cohesive_length * (1 - m) * stress_intensity / math.sqrt(2 * math.pi * radius)
    x, y = ngs.x, ngs.y
    r = ngs.sqrt(x * x + y * y)
    return 0.5 * delta_r * (r + x) / (2 * r)


def mesh_rings(disc: TipDiscretization, *, shortest: float = 1.0,
               jintegral_radii: Sequence[float] | None = None, radius: float | None = None) -> list[float]:
    """Radii of the half circles of the mesh: the geometric grading and the J* domains.

    In units of max(l_ss, l_c): the grading starts at ``innermost_ring * shortest``
    (``shortest`` = min(l_ss, l_c) / max(l_ss, l_c)) and ends below ``radius``
    (default ``disc.radius``).
    """
    r0 = load_specimen("tip")["mesh"]["innermost_ring"] * shortest
    radius = disc.radius if radius is None else radius
    rings = []
    r = r0
    while r < radius / disc.ring_ratio ** 0.5:  # no sliver annulus just inside R
        rings.append(r)
        r *= disc.ring_ratio
    jradii = disc.jintegral_radii if jintegral_radii is None else jintegral_radii
    if jradii is None:  # unreachable: TipDiscretization.__post_init__ replaced None by the default radii
        raise ValueError("disc.jintegral_radii is None")
    # a grading circle within 20 % of a J* circle would leave a sliver annulus: drop it
    rings = [r for r in rings if all(abs(math.log(r / j)) > math.log(1.2) for j in jradii)]
    merged: list[float] = []
    for r in sorted(rings + list(jradii)):  # drop circles closer than 1 % to a neighbour
        if not merged or r > 1.01 * merged[-1]:
            merged.append(r)
    return merged


def solve_tip(problem: TipProblem, discretization: TipDiscretization | None = None,
              *, keep_solution: bool = True, snapshot: bool = True) -> Result:
    """Solve the crack-tip model and post-process J*, K_I, profiles (see :func:`ngcrack.solve`).

    ``J_over_Je`` is J*/J_e with J_e = K_e^2/E~_u, E~_u the undrained E~
    (:func:`ngcrack.physics.law.undrained_j_elastic`), and ``KI_over_Ke`` = sqrt(J* E~)/K_e by (4.9) with
    the drained E~.  Exact without a zone: both are E~/E~_u, 2(1 + nu)/3 in plane
    stress (6.2), (B.3) and 1/(2(1 - nu)) in plane strain.  With a cohesive zone J* is
    J*_tip = k delta_f^2/2 - delta_f mu_tip/Omega (5.8) from the tip opening delta_f,
    ``J_domain_over_Je`` the domain J* with the zone terms, ``delta_tip_norm`` is
    delta_f / (K_e sqrt(l_c) / G).
    """
    if isinstance(discretization, Discretization):
        raise TypeError("the crack-tip model takes a TipDiscretization (lengths in l_ss, a disc "
                        "radius); a Discretization describes the strip")
    disc = discretization or TipDiscretization()
    if disc.radius_extrapolation == "on" and problem.zone is None:
        raise ValueError("radius_extrapolation = 'on' needs a cohesive zone (lc_over_lss): without one "
                         "there is no tip opening delta_f to extrapolate; use 'auto' or 'off'")
    t_start = time.perf_counter()
    radius = disc.radius
    ratio = disc.resolved_extrapolation_ratio(problem)
    inner = sol = None
    largest = _largest_radius(problem)
    if ratio:
        radius = inner_radius(problem, disc)
    if ratio:  # the same problem on a larger disc, for R -> infinity below
        # The outer disc is ratio R, or where RefineHP's face layers leave hanging nodes
        # the first conforming one of OUTER_RATIOS, at most MAX_SCALE l_ss.  (The hanging
        # nodes seen at l_c/l_ss = 1e4, R = 2e4, 5e4, 1e5 l_c came with a vertex naming fault
        # of disc_mesh: docs/notes/convergence.md, "The crack-tip model's discs".)
        for q in OUTER_RATIOS:
            outer = ratio * q * radius
            if not (1 < ratio * q and outer <= largest * (1 + 1e-9)):
                continue
            try:
                sol = _solve_disc(problem, disc, outer, keep=keep_solution, snapshot=snapshot)
                break
            except (NonconformingMeshError, MeshRangeError):
                continue
    try:
        if sol is not None:
            inner = _solve_disc(problem, disc, radius, keep=False, snapshot=False)
        else:  # no conforming larger disc: R/ratio and R, a rougher extrapolation
            sol = _solve_disc(problem, disc, radius, keep=keep_solution, snapshot=snapshot)
            if ratio:
                inner = _solve_disc(problem, disc, radius / ratio, keep=False, snapshot=False)
    except NonconformingMeshError as exc:
        raise SolveError(f"{exc}: choose another --radius", {"check": "mesh_conforming"}) from exc
    except MeshRangeError as exc:
        raise SolveError(f"{exc}: choose a smaller --radius", {"check": "mesh_range"}) from exc
    timings = sol["timings"]
    J, J_domain_mean, J_star, delta_tip = sol["J"], sol["J_domain"], sol["J_star"], sol["delta_tip"]
    diagnostics = sol["diagnostics"]
    ndof = sol["ndof"]
    law = sol["law"]
    if inner is not None:
        # The K-field on the arc is the leading term of the far field only: the zone makes
        # the tip region look like a K-field about a shifted origin, whose r^(-1/2) term
        # the arc data leave out, an error in J*/J_e ~ 0.4 l_c/R (at l_c/l_ss =
        # 1e3: 2.1e-3, 3.3e-4, 3.7e-5 between R = 1e2, 1e3, 1e4, 1e5 max(l_c, l_ss)), far
        # more than 1e-3 of J*/J_e at l_c/l_ss >= 1e2.  Richardson in 1/R removes it.
        assert problem.zone is not None  # "on" without a zone is refused at the top of solve_tip
        q = sol["radius"] / inner["radius"]

        def extrapolate(outer, near):
            return outer + (outer - near) / (q - 1)
        J_radius: dict[str, list[float] | float] = {
            "radii": [inner["radius"], sol["radius"]], "J_over_Je": [inner["J_star"], J_star],
            "J_domain_over_Je": [inner["J_domain"], J_domain_mean],
            "delta_tip": [inner["delta_tip"], delta_tip]}
        J = extrapolate(J, inner["J"])
        J_domain_mean = float(np.mean(J))
        delta_tip = extrapolate(delta_tip, inner["delta_tip"])
        # J*_tip (5.8) at the extrapolated opening (mu_tip of the outer disc: 0, immersed faces)
        J_star_outer = J_star
        J_star = j_tip(problem.zone, sol["cohesive_length"], delta_tip, sol["mu_tip"]) / sol["J_e"]
        correction = J_star - J_star_outer
        J_radius["correction"] = correction
        # the bar: a fraction of the correction once the inner disc is asymptotic
        asymptotic = inner["radius"] >= asymptotic_radius(problem) * (1 - 1e-9)
        J_radius["error"] = (EXTRAPOLATION_SAFETY if asymptotic else EXTRAPOLATION_SMALL) * abs(correction)
        diagnostics = dict(diagnostics, radius_extrapolation=J_radius)
        for key in ("mesh_s", "assemble_s", "solve_s", "post_s"):
            timings[key] += inner["timings"][key]
        ndof = sol["ndof"] + inner["ndof"]
    spread = float((J.max() - J.min()) / abs(J_domain_mean)) if J_domain_mean != 0 else math.inf
    K_e = problem.stress_intensity
    J_e = undrained_j_elastic(K_e, problem.condition)
    KI_over_Ke = stress_intensity(J_star * J_e, e_tilde=law.e_tilde) / K_e  # (4.9): K = sqrt(J* E~)
    timings["wall_s"] = time.perf_counter() - t_start
    zone = problem.zone
    jradii = sol["jradii"]
    profiles, fields = sol["profiles"], sol["fields"]
    mesh, gfu = sol["mesh"], sol["gfu"]
    s = problem.largest_length

    flags = result_flags(J_domains=J, J_star=J_star, J_domain_mean=J_domain_mean, spread=spread,
                         zone=zone or None)  # ngcrack.analysis.checks: SolveError if J* is not finite
    extrapolation = diagnostics.get("radius_extrapolation")
    if extrapolation and extrapolation["error"] > RADIUS_TOLERANCE * abs(J_star):
        flags.append(flag("J_radius_unresolved",
                          f"the disc truncation leaves J*/J_e = {J_star:.6g} +- {extrapolation['error']:.1e} "
                          f"(extrapolated from R = {extrapolation['radii'][0]:g} and "
                          f"{extrapolation['radii'][1]:g} max(l_c, l_ss))"))

    return Result(problem=problem, discretization=disc, J_over_Je=J_star, KI_over_Ke=KI_over_Ke,
                  J_domains=J, jintegral_radii=jradii, J_spread=spread,
                  ndof=ndof, timings=timings, profiles=profiles, fields=fields,
                  diagnostics=diagnostics, flags=flags,
                  J_domain_over_Je=J_domain_mean if zone else None,
                  delta_tip_norm=None if delta_tip is None else delta_tip / K_e * s,
                  newton_iterations=diagnostics["newton_iterations"],
                  solution={"mesh": mesh, "gfu": gfu, "law": law} if keep_solution else None)


def _solve_disc(problem: TipProblem, disc: TipDiscretization, radius: float, *, keep: bool,
                snapshot: bool) -> dict:
    """One solve on the disc of radius ``radius`` (units of max(l_ss, l_c)): J*, the
    domain J*, delta_f, profiles, the field snapshot (with ``snapshot``)."""
    timings = {}
    t0 = time.perf_counter()
    p = disc.order
    # The solve runs in units of L = max(l_ss, l_c) (s = L in the model's unit), so that
    # R = disc.radius stays in the range that disc_mesh can give OCC (it shrinks discs
    # beyond 5e5).  Primed quantities are in units of L; the results are converted back to
    # the model's unit.
    s = problem.largest_length
    shortest = problem.shortest_length / s
    pu = p + disc.resolved_displacement_offset(problem.zone)  # the displacement order
    jradii = disc.jintegral_radii_for(problem)
    rings = mesh_rings(disc, shortest=shortest, jintegral_radii=jradii, radius=radius)
    layer_levels = disc.face_layer_levels(problem)
    mesh = disc_mesh(radius=radius, rings=rings, size_ratio=disc.size_ratio, tip_levels=disc.tip_levels,
                     tip_factor=disc.tip_factor, curve_order=pu, layer_levels=layer_levels)
    timings["mesh_s"] = time.perf_counter() - t0
    law = plane_law(problem.poisson_ratio, problem.condition)
    zone = problem.zone or None
    lc = None if problem.l_c is None else problem.l_c / s  # l_c'
    coupled = CoupledProblem(
        formulation=law, crack_speed=problem.crack_speed * s,  # adot / (D / L) = L / l_ss
        displacement_order=pu, potential_order=p,
        displacement_dirichlet=("arc", "arc" if zone else "arc|ligament"), potential_dirichlet="arc|crack",
        supg=disc.supg, zone=zone, cohesive_length=lc)
    K_e = problem.stress_intensity / math.sqrt(s)  # K_e / (G sqrt(L))
    far = k_field(problem.condition, K_e)
    if zone:  # the zone's opening at the corner of arc and ligament (see the function)
        if lc is None:  # unreachable: TipProblem.l_c is set exactly with a zone
            raise ValueError(f"zone = {zone!r} without l_c")
        far["u2"] = far["u2"] + zone_opening_correction(problem.condition, K_e, lc, radius)
    dirichlet = [DirichletDatum(field=key, value=far[key], boundaries="arc") for key in ("u1", "u2", "mu")]
    gfu, diagnostics, times = solve_coupled(mesh, coupled, dirichlet, inverse=disc.inverse,
                                            newton_tolerance=NEWTON_TOLERANCE * K_e * math.sqrt(radius),
                                            newton_maxit=NEWTON_MAXIT)
    timings.update(times)

    t0 = time.perf_counter()
    state = named_fields(law, gfu.components)
    J_e = undrained_j_elastic(K_e, problem.condition)
    J, J_domain_mean, spread = j_domains(law, mesh, state, jradii,
                                         order=2 * pu + 4, zone=zone, cohesive_length=lc)
    # (5.8) with a zone, from the opening at the tip (mu_tip = 0 on immersed faces)
    J_star, delta_tip, mu_tip = j_star(J_domain_mean, zone=zone, cohesive_length=lc, state=state,
                                       point=mesh(0.0, 0.0) if zone else None)
    J, J_domain_mean, J_star = J / J_e, J_domain_mean / J_e, J_star / J_e
    profiles = sample_profiles(mesh, law, gfu.components, K_e, radius=radius,
                               nearest=1e-6 * shortest, zone=zone, cohesive_length=lc, length_scale=s)
    fields = None
    if snapshot:
        # Netgen crashes reading back the .vol file of a curved, hp-refined mesh: the
        # snapshot (its mesh file and vertex values) is taken on the straight-sided mesh,
        # then the live mesh is curved again.
        mesh.Curve(1)
        fields = field_snapshot(mesh, law, gfu, K_e, (pu, p))
        mesh.Curve(pu)
        if s != 1.0:  # to the model's unit (the mesh file and coefficients stay in L)
            fields.points = fields.points * s
            for key in fields.values:
                fields.values[key] = fields.values[key] * (math.sqrt(s) if key in ("u1", "u2")
                                                           else 1 / math.sqrt(s))
    timings["post_s"] = time.perf_counter() - t0

    return {"J": J, "J_domain": J_domain_mean, "J_star": J_star, "delta_tip": delta_tip, "mu_tip": mu_tip,
            "J_e": J_e, "cohesive_length": lc, "radius": radius, "spread": spread, "ndof": gfu.space.ndof,
            "timings": timings, "profiles": profiles,
            "fields": fields, "diagnostics": diagnostics, "law": law, "jradii": jradii,
            "mesh": mesh if keep else None, "gfu": gfu if keep else None}


def sample_profiles(mesh, law, components, stress_intensity, *, radius, nearest=1e-6, zone=None,
                    cohesive_length=None, length_scale=1.0) -> Profiles:
    """Opening, sigma22 and mu (and the cohesive traction with a zone) along x2 = 0,
    log-spaced toward the tip on both sides, from ``nearest`` to ``radius``
    (:func:`ngcrack.fem.sampling.axis_profiles`).

    Normalised by K_e (lengths in the model's unit l, l_ss or l_c, G = Omega = 1):
    x1 / l, opening delta / (K_e sqrt(l) / G), sigma22 / (K_e / sqrt(l)),
    mu / (Omega K_e / sqrt(l)), sigma_c / (K_e / sqrt(l)) (NaN behind the tip).  The
    mesh may be in another unit L = ``length_scale`` l (``stress_intensity`` then is
    K_e / (G sqrt(L))); the profiles are converted to l.
    """
    r = np.geomspace(nearest, radius * (1 - 1e-9), 300)
    return axis_profiles(mesh, law, components, np.concatenate([-r[::-1], r]), scale=stress_intensity,
                         zone=zone, cohesive_length=cohesive_length, closed_ahead=zone is None,
                         drop_missing=False, length_scale=length_scale)
