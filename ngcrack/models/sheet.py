"""The pure-shear strip as a 3D sheet of thickness t: when is plane stress right?

The strip of :mod:`ngcrack.models.strip`, extruded through its thickness and solved with the 3D
law (:class:`ngcrack.physics.law.SolidLaw`) on the same assembly
(:func:`ngcrack.fem.assembly.solve_coupled`), on the quarter -a <= x1 <= a, 0 <= x2 <= h,
0 <= x3 <= t/2 (mode-I symmetry x2 = 0, mid-plane x3 = 0):

- top x2 = h: u1 = 0, u2 = h eps_inf, zero t3 and flux (the grip of the strip);
- mid-plane x3 = 0: u3 = 0, zero flux (symmetry);
- sheet face x3 = t/2: traction free and sealed (zero flux, the 2D model's assumption);
- crack face: traction free, mu = 0 (immersed) or zero flux; ligament: u2 = 0, no shear,
  zero flux; with a cohesive zone (``SheetProblem(cohesive_length=..., zone=...)``, as the
  strip's) the ligament plane is the interface
  of the zone's traction (5.2), far ahead mu = -2 eps_s with the strip strain of the layer in
  series (6.4), and J* is the thickness mean of J*_tip(z_k) from the opening (5.8), (5.10)
  (:func:`front_tip_energy`), the domain integral with the zone terms its check (found with
  both zones: benchmarks/results/sheet_zone.csv);
- ends x1 = -a, +a: u1 = 0, t2 = t3 = 0, mu(-a) = 0, mu(+a) = -2 G Omega eps_inf: with free
  faces the undrained far field is the plane-stress one for every t, so J_e = 4 G eps_inf^2 h.

The mesh is the strip's 2D mesh (geometric tip grading) extruded into prisms over x3 layers
graded toward the free face (:func:`ngcrack.fem.mesh.extrude_mesh`), where the front meets the
free surface.  J* is the domain integral (3.6) with q(x1, x2): over the quarter, doubled (x2
symmetry) and divided by t/2 it is the thickness mean; with q(x1, x2) b(x3)
(:func:`ngcrack.physics.jintegral.front_weight`) it is a local value J*(s), the mean of J*(x3)
weighted by the hat b on the two mesh layers at s (s on a layer level).

K_I(x3) from the opening (:func:`front_stress_intensity`): at each layer level z_k the upper
crack face's u2(r, z_k) behind the front is fitted to A r^(1/2) + B r^(3/2), as the strip's
``KI_opening_norm`` (4.5), K_I = A E' sqrt(2 pi)/4.  The modulus: the strip uses the drained E~
of its plane condition because its window lies at r << l_ss (drained).  Within a distance of
about the half-thickness of the front the sheet's interior is held in plane strain (the
out-of-plane contraction is constrained by the surrounding material), so the sheet's window is
also kept below t/2 and E' = 2G/(1-nu), the drained plane-strain E~ of (4.9): then
K_I(z_k)^2/E' is the local J*(z_k).  Checked against :func:`front_profile` (order 3/4,
Pe = 10, mid-plane: 8.7e-4 below J*(0) at t/h = 0.02, 1.1e-3 at t/h = 0.3, every resolved level
within its bar; the plane-stress E~ would put them 6 % below; docs/guide/sheet.md).  At the free
face the front meets the surface in a corner singularity whose exponent is not 1/2: there the
fit does not converge between windows and the level comes out unresolved.
"""

from __future__ import annotations

import time
from dataclasses import replace

import ngsolve as ngs
import numpy as np

from ..analysis.checks import flag, result_flags
from ..fem.assembly import CoupledProblem, DirichletDatum, solve_coupled, spaces
from ..fem.mesh import extrude_mesh, layer_levels
from ..fem.sampling import axis_profiles, locate_on_axis, tip_element_size
from ..inputs.sheet import SheetDiscretization, SheetProblem
from ..physics import tipwindows
from ..physics.asymptotics import far_field_potential, opening_stress_intensity
from ..physics.cohesive import opening
from ..physics.forms import if_pos
from ..physics.formulation import fields
from ..physics.jintegral import front_weight, front_weight_integral, j_domain_table, j_domains, tip_energy
from ..physics.law import SolidLaw, e_tilde, j_elastic, k_elastic, stress_intensity
from ..result import BAND_UNRESOLVED_ABOVE, Profiles, Result, SheetFront, band_resolved
from . import strip

__all__ = ["solve_sheet", "sheet_levels", "build_mesh", "coupled_problem", "memory_estimate",
           "front_profile", "front_stress_intensity", "MEMORY_EXPONENT", "KI_THICKNESS_LIMIT",
           "front_tip_energy", "SURFACE_BAND", "order_label", "surface_band_weight", "front_table",
           "surface_band", "free_face_flag", "band_error", "BAND_SAFETY", "sheet_ndof", "available_gib",
           "outer_elements", "inner_elements"]

MEMORY_AT_45K_DOFS_GIB = 1.0
MEMORY_EXPONENT = 1.35
MEMORY_SAFETY = 1.15
"""Peak memory of a sheet solve (benchmarks/results/sheet_convergence.csv, umfpack,
peak resident set of the process): 1.0 GiB at 45k dofs (order 2/3), 3.1 GiB at 106k (3/4),
6.8 GiB at 189k (3/5): about ndof^1.35 (the factor's fill grows faster than ndof); the estimate
is that power law times a safety factor."""


SURFACE_BAND = 0.1
"""The surface band of the free face: x3 in [(1 - SURFACE_BAND) t/2, t/2], the outer tenth of the
half-thickness (:func:`surface_band_weight`)."""


def order_label(disc: SheetDiscretization) -> str:
    """The sheet's orders in the one notation of its messages, JSON and docs: ``"3/4 (mu/u)"``,
    the order of mu (``--order``) / the order of the displacement."""
    return disc.order_label()


def sheet_levels(problem: SheetProblem, disc: SheetDiscretization) -> np.ndarray:
    """x3 levels of the layers over the half-thickness t/2: the thinnest,
    ``surface_layer`` min(l_ss, t/2), at the free face, growing by 1/``layer_ratio``
    toward the mid-plane; the interior level nearest the surface band's inner edge
    (1 - :data:`SURFACE_BAND`) t/2 is moved onto it (a level is inserted there if there is no
    interior level), so that the band's weight has its kink on element faces."""
    half = 0.5 * problem.thickness
    levels = layer_levels(half, thinnest=disc.surface_layer * min(problem.diffusion_length, half),
                          ratio=disc.layer_ratio, max_layers=disc.max_layers)
    edge = (1 - SURFACE_BAND) * half
    if len(levels) < 3:
        return np.sort(np.append(levels, edge))
    nearest = 1 + int(np.argmin(np.abs(levels[1:-1] - edge)))
    levels[nearest] = edge
    return levels


def surface_band_weight(half: float):
    """The weight b(x3) of the surface band and db/dx3: 0 below z_a = (1 - :data:`SURFACE_BAND`)
    t/2, (x3 - z_a)/(t/2 - z_a) above it (1 at the free face); int b dx3 = SURFACE_BAND t/4.
    With q(x1, x2) b(x3) the domain integral (3.6) divided by int b dx3 is the band's mean J*,
    J*(x3) weighted linearly over the outer tenth of the half-thickness."""
    lo = (1 - SURFACE_BAND) * half
    inside = if_pos(ngs.z - lo, 1.0, 0.0)
    return inside * (ngs.z - lo) / (half - lo), inside / (half - lo)


def build_mesh(problem: SheetProblem, disc: SheetDiscretization):
    """The extruded mesh: the strip's 2D mesh of ``disc.plane()`` over :func:`sheet_levels`,
    boundaries ``mid`` (x3 = 0) and ``face`` (x3 = t/2) besides the strip's; with a cohesive zone
    the in-plane mesh has the strip's wake and ligament layers for it."""
    plane_disc = disc.plane()
    if problem.zone is not None:
        plane_disc = replace(plane_disc, wake="auto", ligament_layers="auto")
    plane = strip.build_mesh(problem, plane_disc)
    return extrude_mesh(plane, sheet_levels(problem, disc), bottom="mid", top="face")


def outer_elements(mesh, radius: float) -> frozenset[int]:
    """The volume elements of ``mesh`` wholly outside the distance ``radius`` of the front (every
    vertex at sqrt(x1^2 + x2^2) >= radius): where :attr:`SheetDiscretization.core_radius` lowers
    the orders."""
    return inner_elements(mesh, radius, np.inf)


def inner_elements(mesh, low: float, high: float) -> frozenset[int]:
    """The volume elements of ``mesh`` whose nearest vertex lies at a distance in [low, high) from
    the front (the line x1 = x2 = 0): where :attr:`SheetDiscretization.inner_radius` raises the
    orders (with ``high`` infinite, :func:`outer_elements`)."""
    xy = np.asarray(mesh.ngmesh.Coordinates())[:, :2]
    r = np.hypot(xy[:, 0], xy[:, 1])
    return frozenset(el.nr for el in mesh.Elements(ngs.VOL) if low <= min(r[v.nr] for v in el.vertices) < high)


def coupled_problem(problem: SheetProblem, disc: SheetDiscretization, mesh=None) -> CoupledProblem:
    """What the assembly needs: the 3D law, the orders and the Dirichlet boundaries; with a
    cohesive zone the ligament plane is the interface (u2 free there, the zone's traction (5.2)
    on it: the assembly's interface terms do not depend on the dimension).  With
    ``disc.core_radius`` the orders are lowered outside the core (:func:`outer_elements` of
    ``mesh``, which it then needs)."""
    zone = problem.zone
    outer: frozenset[int] = frozenset()
    inner: frozenset[int] = frozenset()
    if (disc.core_radius is not None or disc.inner_radius is not None) and mesh is None:
        raise ValueError("coupled_problem needs the mesh with a core_radius or an inner_radius (their elements)")
    if disc.core_radius is not None:
        outer = outer_elements(mesh, disc.core_radius)
    if disc.inner_radius is not None and disc.inner_order > disc.order:
        inner = inner_elements(mesh, disc.inner_from * problem.diffusion_length, disc.inner_radius)
    inner_orders = (disc.inner_order + disc.displacement_offset, disc.inner_order)
    return CoupledProblem(
        formulation=SolidLaw(poisson_ratio=problem.poisson_ratio), crack_speed=problem.peclet,
        displacement_order=disc.order + disc.displacement_offset, potential_order=disc.order,
        displacement_dirichlet=("left|top|right", "top|ligament" if zone is None else "top", "mid"),
        potential_dirichlet="left|right|crack" if problem.immersed else "left|right",
        supg=disc.supg, supg_cap=disc.supg_cap, zone=zone, cohesive_length=problem.cohesive_length,
        outer_elements=outer,
        outer_orders=(disc.outer_order + disc.displacement_offset, disc.outer_order) if outer else None,
        inner_elements=inner, inner_orders=inner_orders if inner else None)


def sheet_ndof(problem: SheetProblem, disc: SheetDiscretization) -> int:
    """The dofs of the sheet's solve (before condensation), from its mesh and spaces, without
    assembling anything: the input of :func:`memory_estimate`."""
    mesh = build_mesh(problem, disc)
    return int(spaces(mesh, coupled_problem(problem, disc, mesh)).ndof)


def available_gib() -> float:
    """The machine's available memory in GiB (see :func:`_available_gib`)."""
    return _available_gib()


def _available_gib() -> float:
    """The machine's available memory in GiB: what it can give a process without swapping
    (psutil's ``virtual_memory().available``, MemAvailable on Linux: the free pages and the
    page cache it can drop)."""
    import psutil

    return psutil.virtual_memory().available / 2 ** 30


def memory_estimate(ndof: int) -> float:
    """Estimated peak memory of a sheet solve in GiB from its ndof (before condensation): the
    power law :data:`MEMORY_EXPONENT` times :data:`MEMORY_SAFETY` (the factor of the
    condensed matrix dominates; it has ~300 nonzeros a row at order 2/3 (mu/u))."""
    return MEMORY_SAFETY * MEMORY_AT_45K_DOFS_GIB * (ndof / 45e3) ** MEMORY_EXPONENT


def _check_memory(ndof: int, disc: SheetDiscretization) -> float:
    need = memory_estimate(ndof)
    limit = min(disc.memory_limit_gib, _available_gib())
    if need > limit:
        raise MemoryError(
            f"the sheet solve would need about {need:.1f} GiB ({ndof} dofs at order "
            f"{order_label(disc)}) against the limit {limit:.3g} GiB "
            f"(memory_limit_gib = {disc.memory_limit_gib:g}, available {_available_gib():.1f} GiB): "
            "lower the order or Pe, thicken the sheet's thinnest layer (surface_layer) or raise the limit")
    return need


def front_profile(law, mesh, state, radii, levels, *, order: int):
    """The local J*/G at each x3 level z_k of the mesh: the domain integral with q(x1, x2) b_k(x3)
    (:func:`~ngcrack.physics.jintegral.front_weight`, the hat on the two layers at z_k), averaged
    over the J* radii and divided by int b_k dx3; every level and radius in one pass over the mesh
    (:func:`~ngcrack.physics.jintegral.j_domain_table`)."""
    return front_table(law, mesh, state, radii, levels, order=order)[0]


def front_table(law, mesh, state, radii, levels, *, order: int) -> tuple[np.ndarray, np.ndarray]:
    """(:func:`front_profile`, the surface band's mean J*/G on each J* radius): the band of
    :func:`surface_band_weight` (its kink on the level (1 - SURFACE_BAND) t/2 of
    :func:`sheet_levels`), in the same pass over the mesh."""
    half = float(levels[-1])
    alongs = [front_weight(levels, k) for k in range(len(levels))] + [surface_band_weight(half)]
    with ngs.TaskManager():
        table = j_domain_table(law, mesh, state, radii, alongs, order=order)
    local = table[:-1].mean(axis=1) / np.array([front_weight_integral(levels, k) for k in range(len(levels))])
    return local, table[-1] / (0.5 * SURFACE_BAND * half)


BAND_SAFETY = 3.0
"""The surface band's bar: this times its change to the richer solve of ``--error-estimate``
(:func:`band_error`), as ``J_error`` of the thickness mean."""


def surface_band(values: np.ndarray) -> float:
    """The surface band's mean J* from its values on the J* radii (their mean).  Their range is no
    error bar: it is far below the band's change between orders (see docs/guide/sheet.md)."""
    return float(np.mean(np.asarray(values, dtype=float)))


def band_error(result: Result, richer: Result) -> float:
    """The surface band's error bar: :data:`BAND_SAFETY` |band(richer) - band(result)|; NaN
    without both bands."""
    a = result.front.J_band if result.front is not None else float("nan")
    b = richer.front.J_band if richer.front is not None else float("nan")
    return BAND_SAFETY * abs(b - a)



KI_THICKNESS_LIMIT = 1.0
"""The K_I(x3) windows are the strip's opening windows (:func:`ngcrack.physics.tipwindows.fit_windows_for`)
ending also at most this times t/2 from the front: the region where the interior is held in plane
strain (at t/h = 0.02, Pe = 10, order 3/4: the mid-plane K_I^2/E' on [0.1, 1] t/2 is
9e-4 below J*(0), on [0.03, 0.3] t/2 2.3e-3 below it, the tip elements' pollution growing inward;
the plane-stress E~ would put it 6 % below)."""


def _opening_fit(mesh, u2, window: tuple[float, float], x3: float, *, n: int = 40) -> tuple[float, float]:
    """(A, bound) of u2(r, pi) = A r^(1/2) + B r^(3/2) on the crack face at x3 over ``window``
    (:func:`ngcrack.physics.tipwindows.least_squares`, as the strip's opening fit)."""
    r = np.geomspace(window[0], window[1], n)
    pts, kept = locate_on_axis(mesh, -r, drop_missing=True, x3=x3)
    r, values = r[kept], u2(pts).ravel()
    if r.size < 4:
        return float("nan"), float("inf")
    coef, _, bound = tipwindows.least_squares([np.sqrt(r), r ** 1.5], values, bound=True)
    return float(coef[0]), bound


def front_stress_intensity(mesh, u2, levels, *, problem: SheetProblem, disc: SheetDiscretization,
                           tip_element: float):
    """K_I(z_k)/K_e at each layer level from the opening (see the module docstring), with its
    error bar and whether it is resolved.

    The window is the strip's (:func:`ngcrack.physics.tipwindows.fit_windows_for` for the opening)
    with r_hi also below :data:`KI_THICKNESS_LIMIT` t/2: r_lo = ``tipwindows.MESH_CLEARANCE["opening"]``
    s0 (``tip_element`` = s0), r_hi = min(``tipwindows.ASYMPTOTIC_LIMIT["opening"]`` min(h, l_ss),
    tip_size, t/2); the base window is [r_hi/10, r_hi], its neighbour shifted inward by 3.  K_I =
    A E' sqrt(2 pi)/4 (4.5) with E' = 2G/(1-nu) (drained plane strain); K_e = 2 sqrt(3) G
    eps_inf sqrt(h) (3.5, the sheet's plane-stress far field, as ``Result.KI_over_Ke``).  The
    bar is ``tipwindows.SPREAD_FACTOR`` times the change to the neighbour or the residual bound,
    whichever is larger; a level is unresolved (value NaN, ``resolved`` False) when the
    region is narrower than the two windows or the bar exceeds
    ``tipwindows.UNRESOLVED_ABOVE["opening"]`` times the value.  ``u2`` is the displacement
    component; returns ``(K, error, resolved)``.
    """
    half = 0.5 * problem.thickness
    base, others, ok = tipwindows.fit_windows_for("opening", tip_element=tip_element,
                                                  length=min(1.0, problem.diffusion_length),
                                                  tip_size=min(disc.plane().tip_size, KI_THICKNESS_LIMIT * half),
                                                  cohesive_length=problem.cohesive_length)
    windows = [base, *others]
    factor = opening_stress_intensity(1.0, e_tilde=e_tilde(problem.poisson_ratio, "strain")) \
        / (problem.applied_strain * k_elastic("stress"))
    K, error, resolved = [], [], []
    for z in levels:
        x3 = min(float(z), half * (1 - 1e-9))  # the free face's points just inside the mesh
        (a, bound), (a_in, _) = (_opening_fit(mesh, u2, w, x3) for w in windows)
        bar, good = tipwindows.window_error(a, [a_in], bound, ok=ok,
                                            limit=tipwindows.UNRESOLVED_ABOVE["opening"] * abs(a))
        K.append(a * factor if good else float("nan"))
        error.append(bar * abs(factor))
        resolved.append(good)
    return np.array(K), np.array(error), np.array(resolved, dtype=bool)


def front_tip_energy(mesh, state, levels, *, problem: SheetProblem) -> np.ndarray:
    """J*_tip(z_k)/J_e at each layer level with a cohesive zone: phi_c(delta_f, mu_tip), k delta_f^2/2
    (5.10) of the impermeable zone, k delta_f^2/2 - delta_f mu_tip/Omega (5.8) of the permeable one,
    from the opening delta_f at the front (x1 = 0, x2 = 0, x3 = z_k), as the strip's J*_tip."""
    half = 0.5 * problem.thickness
    zone, lc = problem.zone, problem.cohesive_length
    if zone is None or lc is None:
        raise ValueError("front_tip_energy needs a problem with a cohesive zone")
    values = [tip_energy(zone, lc, state, mesh(0.0, 0.0, min(float(z), half * (1 - 1e-9))))[0] for z in levels]
    return np.array(values) / j_elastic(problem.applied_strain)


def free_face_flag(band: float, band_error: float) -> str:
    """The flag of the free face (without a cohesive zone): its local J* is not a converged
    quantity (the corner singularity), so it is null; what is given instead, the surface band's
    mean with its bar (``--error-estimate``), or why the band is null too."""
    what = f"the mean over the outer {SURFACE_BAND:.0%} of the half-thickness"
    if band_resolved(band, band_error):
        where = f"given instead: {what}, {band:.4f} +- {band_error:.1e} (J_surface_layer_over_Je)"
    elif not np.isfinite(band_error):
        where = f"{what} is null too: one solve gives it no error bar (--error-estimate does)"
    else:
        where = (f"{what} is unresolved too ({band:.4f}, bar {band_error:.1e} above "
                 f"{BAND_UNRESOLVED_ABOVE:.0%} of it)")
    return flag("free_face_unresolved", "the local J* at the free face is not converged (the corner "
                f"singularity where the front meets the face): null; {where}")


def sample_profiles(mesh, law, components, eps, *, length: float, length_left: float, nearest: float = 1e-6,
                    x3: float = 0.0) -> Profiles:
    """Opening, sigma22 and mu along x2 = 0 in the plane x3 = ``x3`` (the mid-plane by default),
    400 log-spaced points on each side of the front, as the strip's profiles
    (:func:`ngcrack.fem.sampling.axis_profiles`)."""
    r = np.geomspace(nearest, length * (1 - 1e-9), 400)
    rl = np.geomspace(min(nearest, 1e-3 * length_left), length_left * (1 - 1e-9), 400)
    return axis_profiles(mesh, law, components, np.concatenate([-rl[::-1], r]), scale=eps, x3=x3)


def solve_sheet(problem: SheetProblem, discretization: SheetDiscretization | None = None,
                *, keep_solution: bool = True, snapshot: bool = True) -> Result:
    """Solve the sheet; J*/J_e is the thickness mean, ``result.front`` holds the local J*(x3)
    (see :func:`ngcrack.solve`).  Raises ``MemoryError`` (before solving) when the estimate
    exceeds ``memory_limit_gib`` or the machine's available memory."""
    disc = discretization or SheetDiscretization()
    timings = {}
    t_start = t0 = time.perf_counter()
    mesh = build_mesh(problem, disc)
    timings["mesh_s"] = time.perf_counter() - t0

    coupled = coupled_problem(problem, disc, mesh)
    law = coupled.formulation
    admitted: dict[str, float] = {}

    def admit(ndof: int) -> None:  # before the assembly: the memory estimate refuses or admits
        admitted["gib"] = _check_memory(ndof, disc)
    eps = problem.applied_strain
    dirichlet = [DirichletDatum(field="u2", value=eps, boundaries="top"),  # far ahead: the cohesive
                 DirichletDatum(field="mu", value=far_field_potential(problem.strip_strain) * eps,  # (6.4)
                                boundaries="right")]
    gfu, diagnostics, times = solve_coupled(mesh, coupled, dirichlet, inverse=disc.inverse, admit=admit,
                                            newton_tolerance=strip.NEWTON_TOLERANCE * eps,
                                            newton_maxit=strip.NEWTON_MAXIT)
    memory, ndof = admitted["gib"], gfu.space.ndof
    timings.update(times)

    t0 = time.perf_counter()
    state = fields(law, gfu.components)
    half = 0.5 * problem.thickness
    J_e = j_elastic(eps)  # (3.4): the plane-stress far field for every t
    order = 2 * max([coupled.displacement_order, *(coupled.inner_orders or ())[:1]]) + 2  # exact on the highest tier
    zone, lc = problem.zone, problem.cohesive_length
    J, J_mean, spread = j_domains(law, mesh, state, disc.jintegral_radii, order=order, zone=zone,
                                  cohesive_length=lc)
    J, J_mean = J / (half * J_e), J_mean / (half * J_e)  # the thickness mean of J*(x3)
    levels = sheet_levels(problem, disc)
    J_star, delta_tip = J_mean, None
    band = float("nan")
    if zone is None:
        local, band_radii = front_table(law, mesh, state, disc.jintegral_radii, levels, order=order)
        local = local / J_e
        band = surface_band(band_radii / J_e)
    else:  # J*_tip(z_k) from the opening; its thickness mean with the hats' weights (their partition of unity)
        local = front_tip_energy(mesh, state, levels, problem=problem)
        weights = np.array([front_weight_integral(levels, k) for k in range(len(levels))])
        J_star = float(weights @ local) / half
        delta_tip = opening(state["u2"](mesh(0.0, 0.0, 0.0))) / eps  # at the mid-plane
    KI, KI_error, KI_resolved = front_stress_intensity(mesh, state["u2"], levels, problem=problem, disc=disc,
                                                       tip_element=tip_element_size(mesh))
    left, right = strip.strip_ends(problem, disc.plane())
    profiles = sample_profiles(mesh, law, gfu.components, eps, length=right, length_left=left,
                               nearest=min(1e-6, 1e-3 * problem.smallest_length))
    timings["post_s"] = time.perf_counter() - t0
    timings["wall_s"] = time.perf_counter() - t_start

    flags = result_flags(J_domains=J, J_star=J_star, J_domain_mean=J_mean, spread=spread, zone=zone,
                         problem=problem)
    if zone is None:
        flags.append(free_face_flag(band, float("nan")))
    front = SheetFront(x3=levels / half, J_over_Je=local, layers=levels, memory_estimate_gib=memory,
                       KI_over_Ke=KI, KI_error=KI_error, KI_resolved=KI_resolved,
                       J_band=band, band_fraction=SURFACE_BAND)
    diagnostics = {**diagnostics, "memory_estimate_gib": memory}
    return Result(problem=problem, discretization=disc, J_over_Je=J_star,
                  # (4.9) with the plane-stress far field's E~ and K_e (3.5), as the strip's
                  KI_over_Ke=stress_intensity(J_star * j_elastic(1.0), e_tilde=e_tilde(problem.poisson_ratio, "stress"))
                  / k_elastic("stress"),
                  J_domains=J, jintegral_radii=disc.jintegral_radii, J_spread=spread, ndof=ndof,
                  timings=timings, profiles=profiles, fields=None, diagnostics=diagnostics, flags=flags,
                  J_domain_over_Je=None if zone is None else J_mean, delta_tip_norm=delta_tip,
                  newton_iterations=diagnostics.get("newton_iterations", 0),
                  front=front, solution={"mesh": mesh, "gfu": gfu, "law": law} if keep_solution else None)
