"""The 3D sheet's core (SheetDiscretization(core_radius=..., outer_order=...)): the full orders
near the front, lower ones beyond (benchmarks/sheet_scale.py, docs/guide/sheet.md, "Real
sheets")."""

from __future__ import annotations

import ngsolve as ngs
import numpy as np
import pytest

import ngcrack as nc
from ngcrack.fem.assembly import spaces
from ngcrack.models import sheet

THIN = nc.SheetProblem(peclet=1.0, thickness=0.02)
ORDER2 = nc.SheetDiscretization(order=2)
CORE2 = nc.SheetDiscretization(order=2, core_radius=1.0, outer_order=1)


@pytest.mark.unit
@pytest.mark.parametrize("options, message", [
    ({"core_radius": 0.5}, r"core_radius = 0.5 must exceed the largest J\* radius 0.8"),
    ({"core_radius": 0.0}, r"core_radius"),
    ({"order": 2, "outer_order": 3}, r"outer_order = 3 must lie in \[1, order = 2\]"),
    ({"outer_order": 0}, r"outer_order"),
    ({"core_radius": 1.0, "inner_radius": 2.0}, r"inner_radius = 2.0 must not exceed core_radius = 1.0"),
    ({"inner_radius": 0.1, "inner_order": 2}, r"inner_order = 2 must be at least order = 3"),
    ({"inner_from": -1.0}, r"inner_from = -1.0 is outside the allowed range"),
    ({"inner_radius": 0.0}, r"inner_radius = 0.0 is outside the allowed range"),
    ({"supg_cap": "layers"}, r"supg_cap = 'layers' is not one of 'element', 'in-plane'"),
])
def test_core_and_inner_settings_are_checked(options, message):
    with pytest.raises(ValueError, match=message):
        nc.SheetDiscretization(**options)


@pytest.mark.unit
def test_the_in_plane_cap_keeps_supg_on_a_thin_sheet_whose_layers_cap_it_to_nothing():
    """SUPG's tau is capped by its diffusive limit (l/p^2)^2/12: with ``supg_cap="element"`` l is
    the element's smallest extent, on the sheet its x3 layer, so that on a thin sheet at a high Pe
    tau falls below 1 % of its streamline value h/(2 Pe) on most elements; with ``"in-plane"`` l
    is the smallest extent in x1, x2 and tau keeps most of its streamline value on most of them.
    On the strip (2D) the two are the same."""
    from ngcrack.fem.sampling import element_extents
    from ngcrack.physics.forms import supg_tau

    problem = nc.SheetProblem(peclet=1e4, thickness=0.05)
    mesh = sheet.build_mesh(problem, nc.SheetDiscretization(order=2, maxh=1.0, tip_maxh=0.1))
    streamline = supg_tau(problem.peclet, *element_extents(mesh, 2), 2)  # the cap by x1, x2
    capped = supg_tau(problem.peclet, *element_extents(mesh), 2)
    along = element_extents(mesh)[0]
    space = ngs.L2(mesh, order=0)
    values = {}
    for name, tau in (("in-plane", streamline), ("element", capped), ("free", along / 4 / (2 * problem.peclet))):
        gf = ngs.GridFunction(space)
        gf.Set(tau)
        values[name] = gf.vec.FV().NumPy().copy()
    free = values["free"]  # tau's streamline value, saturated: h / (2 Pe), h = L / p^2
    assert np.mean(values["element"] < 1e-2 * free) > 0.75  # below 1 % of it on 80 % of the elements
    assert np.mean(values["in-plane"] > 0.5 * free) > 0.7  # over half of it on 78 %
    strip_mesh = sheet.strip.build_mesh(problem, nc.SheetDiscretization(order=2).plane())
    np.testing.assert_array_equal(element_extents(strip_mesh)[1].vec.FV().NumPy(),
                                  element_extents(strip_mesh, 2)[1].vec.FV().NumPy())


@pytest.mark.unit
def test_outer_elements_lie_wholly_beyond_the_core():
    """The outer elements are those whose every vertex is at least core_radius from the front; the
    spaces lose dofs there only, and a core larger than the strip changes nothing."""
    mesh = sheet.build_mesh(THIN, ORDER2)
    outer = sheet.outer_elements(mesh, 1.0)
    xy = np.asarray(mesh.ngmesh.Coordinates())[:, :2]
    r = np.hypot(xy[:, 0], xy[:, 1])
    for el in mesh.Elements(ngs.VOL):
        assert (el.nr in outer) == bool(min(r[v.nr] for v in el.vertices) >= 1.0)
    assert 0 < len(outer) < mesh.ne
    full = spaces(mesh, sheet.coupled_problem(THIN, ORDER2, mesh))
    lowered = spaces(mesh, sheet.coupled_problem(THIN, CORE2, mesh))
    assert lowered.ndof < full.ndof
    everywhere = nc.SheetDiscretization(order=2, core_radius=1e3, outer_order=1)
    assert spaces(mesh, sheet.coupled_problem(THIN, everywhere, mesh)).ndof == full.ndof
    assert sheet.sheet_ndof(THIN, CORE2) == lowered.ndof


@pytest.mark.unit
def test_lowered_spaces_are_conforming_and_keep_the_core_order():
    """A polynomial of the core's order is interpolated exactly on the core's elements (set there
    alone: Set averages element-wise projections, and an outer element's cannot hold it), one of the
    outer order everywhere: the faces and edges shared with the core keep its order, and the
    lowered space is still one H1 space (no jump across the core's boundary)."""
    mesh = sheet.build_mesh(THIN, ORDER2)
    fes = spaces(mesh, sheet.coupled_problem(THIN, CORE2, mesh))
    u = ngs.GridFunction(fes)
    mu = u.components[3]  # mu: order 2 in the core, 1 beyond it
    outer = sheet.outer_elements(mesh, 1.0)
    core = ngs.BitArray(mesh.ne)
    core.Clear()
    for el in mesh.Elements(ngs.VOL):
        if el.nr not in outer:
            core.Set(el.nr)
    quadratic = ngs.x * ngs.y + 0.3 * ngs.z ** 2
    mu.Set(quadratic, definedonelements=core)
    error = ngs.Integrate((mu - quadratic) ** 2 * ngs.dx(definedonelements=core), mesh)
    assert error < 1e-20
    linear = 1 + 0.2 * ngs.x - 0.4 * ngs.y + 3 * ngs.z
    mu.Set(linear)
    assert ngs.Integrate((mu - linear) ** 2, mesh) < 1e-20


@pytest.mark.verification
def test_core_keeps_the_thin_sheet_at_the_full_order(solved):
    """With the full order 2/3 only within r = 1 of the front and 1/2 beyond, the thin sheet's
    thickness mean moves by 1.5e-4 (measured: +1.51e-4).  Here l_ss = h, so the diffusion zone
    reaches beyond the core: the worst case of the lever, which is meant for l_ss << 1 (at
    t/l_ss = 1e3, Pe = 1e3, order 3/4 with 1/2 beyond r = 1: -4.7e-5 against the all-3D solve,
    benchmarks/results/sheet_scale.csv).  Still within the default accuracy 1e-3, and still the
    plane-stress strip's within 1e-3."""
    full = solved(THIN, ORDER2, keep_solution=False, snapshot=False)
    core = solved(THIN, CORE2, keep_solution=False, snapshot=False)
    assert core.ndof < 0.8 * full.ndof
    assert abs(core.J_over_Je - full.J_over_Je) < 3e-4
    assert abs(core.J_over_Je - solved(THIN.plane_stress_strip()).J_over_Je) < 1e-3
    assert "beyond r = 1" in core.discretization.order_label()


@pytest.mark.unit
@pytest.mark.parametrize("dim", [2, 3])
def test_element_orders_lower_and_raise_every_node(dim):
    """set_element_orders in 2D and 3D: every element lowered gives the lower order's space
    exactly (the element's own node too: in 2D the element is a face), every element raised the
    higher one's, and a tier on part of the mesh lies between them."""
    from netgen.geom2d import unit_square
    from netgen.occ import Box, OCCGeometry

    from ngcrack.fem.assembly import set_element_orders

    mesh = ngs.Mesh(unit_square.GenerateMesh(maxh=0.2) if dim == 2
                    else OCCGeometry(Box((0, 0, 0), (1, 1, 1))).GenerateMesh(maxh=0.4))
    everything = frozenset(range(mesh.ne))
    for tiers, default, expected in [([(everything, 2)], 4, 2), ([(everything, 4)], 2, 4)]:
        fes = ngs.H1(mesh, order=4)
        set_element_orders(mesh, fes, tiers, default=default)
        assert fes.ndof == ngs.H1(mesh, order=expected).ndof
    fes = ngs.H1(mesh, order=4)
    set_element_orders(mesh, fes, [(frozenset(range(mesh.ne // 2)), 4)], default=2)
    assert ngs.H1(mesh, order=2).ndof < fes.ndof < ngs.H1(mesh, order=4).ndof


@pytest.mark.unit
def test_inner_tier_raises_the_orders_between_its_radii():
    """The inner tier (inner_radius, inner_from, inner_order) raises the orders on the elements
    whose nearest vertex lies between inner_from l_ss and inner_radius h, and only there: a
    polynomial of the inner order is interpolated exactly on them."""
    fast = nc.SheetProblem(peclet=1e3, thickness=0.1)
    base = nc.SheetDiscretization(order=2, core_radius=1.0, outer_order=1)
    inner = nc.SheetDiscretization(order=2, core_radius=1.0, outer_order=1, inner_radius=0.1, inner_order=3)
    mesh = sheet.build_mesh(fast, base)
    chosen = sheet.inner_elements(mesh, fast.diffusion_length, 0.1)
    xy = np.asarray(mesh.ngmesh.Coordinates())[:, :2]
    r = np.hypot(xy[:, 0], xy[:, 1])
    for el in mesh.Elements(ngs.VOL):
        nearest = min(r[v.nr] for v in el.vertices)
        assert (el.nr in chosen) == bool(fast.diffusion_length <= nearest < 0.1)
    assert 0 < len(chosen) < mesh.ne
    coupled = sheet.coupled_problem(fast, inner, mesh)
    assert coupled.inner_elements == chosen and coupled.inner_orders == (4, 3)
    fes = spaces(mesh, coupled)
    assert fes.ndof > spaces(mesh, sheet.coupled_problem(fast, base, mesh)).ndof
    mu = ngs.GridFunction(fes).components[3]
    marked = ngs.BitArray(mesh.ne)
    marked.Clear()
    for nr in chosen:
        marked.Set(nr)
    cubic = ngs.x ** 2 * ngs.y + 0.3 * ngs.z ** 3
    mu.Set(cubic, definedonelements=marked)
    assert ngs.Integrate((mu - cubic) ** 2 * ngs.dx(definedonelements=marked), mesh) < 1e-20
    assert "4/5" not in inner.order_label() and "3/4 for r from 1 l_ss to 0.1" in inner.order_label()
    slow = nc.SheetProblem(peclet=10.0, thickness=0.1)  # l_ss = 0.1 h: the tier [l_ss, 0.1 h) is empty
    empty = sheet.coupled_problem(slow, inner, sheet.build_mesh(slow, inner))
    assert empty.inner_elements == frozenset() and empty.inner_orders is None


@pytest.mark.integration
def test_a_sheet_with_an_inner_tier_solves_through_the_house():
    """The inner tier end to end: the solve takes the raised orders (more dofs, the label says so,
    the domain integrals exact on the highest tier) and moves the thickness mean by what the raised
    orders change, here 1.4e-4 (measured: +1.37e-4 at Pe = 1e3, t/h = 0.01, order 2/3 with 3/4 from
    l_ss to 0.1 h), not by an assembly error."""
    fast = nc.SheetProblem(peclet=1e3, thickness=0.01)
    base = nc.SheetDiscretization(order=2, tip_depth=1e-2, max_layers=4)
    raised = nc.SheetDiscretization(order=2, tip_depth=1e-2, max_layers=4, inner_radius=0.1, inner_order=3)
    a = sheet.solve_sheet(fast, base, keep_solution=False)
    b = sheet.solve_sheet(fast, raised, keep_solution=False)
    assert b.ndof > a.ndof and "3/4 for r from 1 l_ss to 0.1" in b.discretization.order_label()
    assert 0 < abs(b.J_over_Je - a.J_over_Je) < 3e-4
    assert b.J_spread < 1e-4
