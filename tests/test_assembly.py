"""The one assembly of the coupled problem (ngcrack.fem.assembly): what a model gives it and
that it takes its dimension from the mesh and the law, not from a hard-coded 2."""

from __future__ import annotations

import ngsolve as ngs
import numpy as np
import pytest

from ngcrack.fem.assembly import CoupledProblem, DirichletDatum, solve_coupled, spaces
from ngcrack.physics.law import SolidLaw, plane_law


def _problem(law, **kw):
    everywhere = ".*"
    return CoupledProblem(formulation=law, crack_speed=0.0, displacement_order=2, potential_order=1,
                          displacement_dirichlet=(everywhere,) * law.dim, potential_dirichlet=everywhere,
                          supg=False, **kw)


@pytest.mark.verification
@pytest.mark.parametrize("dim", [2, 3])
def test_uniform_strain_is_reproduced_in_2d_and_3d(dim):
    """u = (e x1, 0, ...), mu = 0 on the whole boundary: the exact solution is that uniform
    strain (div sigma = 0, lap mu = 0 at adot = 0), which any order reproduces."""
    law = plane_law(0.3) if dim == 2 else SolidLaw(poisson_ratio=0.3)
    geometry = ngs.unit_square if dim == 2 else ngs.unit_cube
    mesh = ngs.Mesh(geometry.GenerateMesh(maxh=0.5))
    problem = _problem(law)
    e = 1e-3
    data = [DirichletDatum(field="u1", value=e * ngs.x, boundaries=".*")]
    gfu, diagnostics, times = solve_coupled(mesh, problem, data, inverse="umfpack")
    assert len(gfu.components) == dim + 1
    assert gfu.space.ndof == spaces(mesh, problem).ndof
    assert diagnostics["newton_iterations"] == 0 and diagnostics["relative_residual"] < 1e-10
    point = mesh(*([0.3, 0.6, 0.4][:dim]))
    assert gfu.components[0](point) == pytest.approx(e * 0.3, rel=1e-9)
    for c in gfu.components[1:]:
        assert c(point) == pytest.approx(0.0, abs=1e-12)


@pytest.mark.unit
def test_the_problem_checks_what_a_model_gives():
    law = plane_law(0.3)
    with pytest.raises(ValueError, match="one entry per displacement component"):
        CoupledProblem(formulation=law, crack_speed=1.0, displacement_order=2, potential_order=1,
                       displacement_dirichlet=("a",), potential_dirichlet="b")
    with pytest.raises(ValueError, match="zone"):
        _problem(law, zone="leaky", cohesive_length=1.0)
    with pytest.raises(ValueError, match="cohesive_length"):
        _problem(law, zone="permeable")
    mesh3 = ngs.Mesh(ngs.unit_cube.GenerateMesh(maxh=1.0))
    with pytest.raises(ValueError, match="3D mesh"):
        spaces(mesh3, _problem(law))


@pytest.mark.unit
@pytest.mark.parametrize("model", ["strip", "tip", "sheet"])
def test_element_extents_are_those_of_each_elements_vertices(model):
    """element_extents reads Netgen's element arrays: the same numbers, element by element in
    NGSolve's order, as the vertex lists of the elements (triangles and the hp refinement's quads
    of the strip and the curved tip disc, the prisms of the extruded sheet)."""
    import numpy as np

    import ngcrack as nc
    from ngcrack.fem.sampling import element_extents

    problem, disc = {"strip": (nc.StripProblem(peclet=1.0), nc.Discretization(order=1)),
                     "tip": (nc.TipProblem(), nc.TipDiscretization(order=1)),
                     "sheet": (nc.SheetProblem(peclet=1.0, thickness=0.2), nc.SheetDiscretization(order=1))}[model]
    mesh = nc.solve(problem, disc, keep_solution=True).solution["mesh"]
    coords = np.asarray(mesh.ngmesh.Coordinates())
    expected = np.array([np.ptp(coords[[v.nr for v in el.vertices]], axis=0) for el in mesh.Elements(ngs.VOL)])
    along, across = element_extents(mesh)
    assert len({len(el.vertices) for el in mesh.Elements(ngs.VOL)}) >= (1 if model == "sheet" else 2)
    np.testing.assert_array_equal(along.vec.FV().NumPy(), expected[:, 0])
    np.testing.assert_array_equal(across.vec.FV().NumPy(), expected[:, :mesh.dim].min(axis=1))
    _, in_plane = element_extents(mesh, 2)
    np.testing.assert_array_equal(in_plane.vec.FV().NumPy(), expected[:, :2].min(axis=1))


@pytest.mark.unit
def test_points_netgen_misses_are_located_by_hand_on_a_mesh_of_triangles_only():
    """A mesh of triangles only (the gel's notched strip) gives Netgen's element nodes in three
    columns; the points the search misses are found by hand there too (they crashed before)."""
    import ngsolve as ngs
    from netgen.occ import OCCGeometry, Rectangle

    from ngcrack.fem.sampling import locate_points

    mesh = ngs.Mesh(OCCGeometry(Rectangle(1, 1).Face(), dim=2).GenerateMesh(maxh=0.3))

    x, y = np.array([0.11, 0.52, 0.93, 0.37]), np.array([0.2, 0.61, 0.05, 0.88])

    class Missing:  # the mesh, whose search misses two of the points
        ngmesh = mesh.ngmesh

        def __call__(self, px, py):
            pts = mesh(px, py).copy()
            pts["nr"][np.isin(np.asarray(px), x[::2])] = -1
            return pts

    found = locate_points(Missing(), x, y)
    f = ngs.GridFunction(ngs.H1(mesh, order=1))
    f.Set(ngs.x + 2 * ngs.y)
    assert np.allclose(f(found).ravel(), x + 2 * y, atol=1e-12)
