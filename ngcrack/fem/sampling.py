"""Mesh-level helpers shared by the models: element extents for SUPG, point location (on
the symmetry axis and anywhere), the derived fields of a solution, its profiles along the crack
plane and its snapshot."""

from __future__ import annotations

import math

import ngsolve as ngs
import numpy as np

from ..physics.cohesive import cohesive_traction, opening
from ..physics.formulation import Formulation, fields
from ..result import FieldSnapshot, Profiles

__all__ = ["element_extents", "tip_element_size", "locate_on_axis", "locate_points", "derived_fields",
           "axis_profiles", "field_snapshot"]


def tip_element_size(mesh) -> float:
    """s0: the in-plane distance from the crack tip (x1 = x2 = 0) to its nearest mesh vertex, the
    size of the innermost elements of the geometric tip grading (2D and extruded 3D meshes)."""
    xy = np.asarray(mesh.ngmesh.Coordinates())[:, :2]
    d = np.hypot(xy[:, 0], xy[:, 1])
    return float(d[d > 0].min())


def element_extents(mesh, directions: int | None = None) -> tuple[ngs.GridFunction, ngs.GridFunction]:
    """Piecewise-constant extents of each element along x1 (the flow) and its smallest
    extent over the first ``directions`` directions (default every one: x1, x2, and x3 on a 3D
    mesh; 2: in the plane alone)."""
    extents = np.ptp(_element_corners(mesh), axis=1)
    space = ngs.L2(mesh, order=0)
    along, across = ngs.GridFunction(space), ngs.GridFunction(space)
    along.vec.FV().NumPy()[:] = extents[:, 0]
    across.vec.FV().NumPy()[:] = extents[:, :directions or mesh.dim].min(axis=1)
    return along, across


def _element_corners(mesh) -> np.ndarray:
    """The vertex coordinates of each volume element, (elements, vertices, 3), in NGSolve's
    element order (Netgen's, whose element arrays list vertex numbers from 1, 0 past an element's
    last vertex: those slots repeat its first), read as arrays (the same extents as the elements'
    vertex lists one by one)."""
    ngmesh = mesh.ngmesh
    nodes = (ngmesh.Elements3D() if mesh.dim == 3 else ngmesh.Elements2D()).NumPy()["nodes"]
    nodes = np.where(nodes > 0, nodes, nodes[:, :1]) - 1
    return np.asarray(ngmesh.Coordinates())[nodes]


def locate_on_axis(mesh, x1, *, drop_missing: bool = False, x3: float = 0.0):
    """Mesh points at (x1, 0) (on a 3D mesh at (x1, 0, ``x3``)).

    Points the search misses on the boundary (it does, between very small or very
    anisotropic elements) are nudged into the domain by a small fraction of |x1|.
    Still missing: ``RuntimeError``, or with ``drop_missing`` they are left out and
    ``(points, kept)`` is returned, ``kept`` the boolean mask of x1 that was found.
    """
    x1 = np.asarray(x1, dtype=float)
    y = np.zeros_like(x1)
    z = np.full_like(x1, x3)

    def find(x, y, z):
        return mesh(x, y, z) if mesh.dim == 3 else mesh(x, y)

    pts = find(x1, y, z)
    scale = np.maximum(np.abs(x1), 1e-300)
    for nudge in (1e-12, 1e-9, 1e-6, 1e-4):
        missing = pts["nr"] < 0
        if not missing.any():
            break
        y[missing] = nudge * scale[missing]
        pts = find(x1, y, z)
    kept = pts["nr"] >= 0
    if drop_missing:
        return find(x1[kept], y[kept], z[kept]), kept
    if not kept.all():
        raise RuntimeError(f"points on the axis not found in the mesh: x1 = {x1[~kept]}")
    return pts


def locate_points(mesh, x, y):
    """Mesh points at (x, y).

    Netgen's point search misses a few per cent of the points in the smallest elements
    of a deep tip grading (at Pe = 1e7, r < 1e-8 h: 15 %, at any angle), so the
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
    if nodes.shape[1] == 3:  # a mesh of triangles only: Netgen gives three columns
        nodes = np.hstack([nodes, np.full((len(nodes), 1), -1, dtype=np.int64)])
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


def derived_fields(formulation: Formulation, components) -> dict:
    """The fields of a solution as CoefficientFunctions: the formulation's derived fields
    (:meth:`~ngcrack.physics.formulation.Formulation.derived_fields`: ``u1`` ... ``u<dim>``,
    ``mu``, ``c`` = Omega (c - c0), the stresses ``sigma11``, ``sigma22``, ..., then ``sigma12``,
    ``sigma13``, ``sigma23``) of the product space's ``components`` (a GridFunction's)."""
    return formulation.derived_fields(fields(formulation, components))


def axis_profiles(mesh, formulation: Formulation, components, x1, *, scale: float, zone: str | None = None,
                  cohesive_length: float | None = None, closed_ahead: bool = False, x3: float = 0.0,
                  drop_missing: bool = True, length_scale: float = 1.0) -> Profiles:
    """Opening delta = 2 u2, sigma22 and mu (and with a cohesive ``zone`` its traction sigma_c
    (5.2), NaN behind the tip) along the crack plane x2 = 0 at the points ``x1`` (in the plane
    x3 = ``x3`` of a 3D mesh), divided by ``scale`` (eps_inf of the strip, K_e of the tip model).

    ``closed_ahead``: the opening is 0 ahead of the tip (no zone: u2 = 0 is prescribed there).
    Points the axis search misses are dropped (``drop_missing``; otherwise RuntimeError).  The
    mesh may be in another unit L = ``length_scale`` l of the profiles' l (the tip model): x1 is
    converted to l, the opening (a length times K/G) by sqrt(L/l), the stresses and mu by
    sqrt(l/L)."""
    x1 = np.asarray(x1, dtype=float)
    if drop_missing:
        pts, kept = locate_on_axis(mesh, x1, drop_missing=True, x3=x3)
        x1 = x1[kept]
    else:
        pts = locate_on_axis(mesh, x1, x3=x3)
    cfs = derived_fields(formulation, components)
    u2v, muv = cfs["u2"](pts).ravel(), cfs["mu"](pts).ravel()
    delta = opening(u2v)  # the crack opening behind the tip, the zone opening ahead
    if closed_ahead:
        delta = np.where(x1 < 0, delta, 0.0)
    traction = None
    if zone is not None:
        if cohesive_length is None:
            raise ValueError(f"zone = {zone!r} without a cohesive_length")
        traction = np.where(x1 > 0, cohesive_traction(zone, cohesive_length, delta, muv), np.nan) / scale
    root = math.sqrt(length_scale)
    return Profiles(x1=x1 * length_scale, opening=delta / scale * root,
                    sigma22=cfs["sigma22"](pts).ravel() / scale / root, mu=muv / scale / root,
                    traction=None if traction is None else traction / root)


def field_snapshot(mesh, formulation: Formulation, gfu, eps, orders) -> FieldSnapshot:
    """Vertex values of the fields and the exact solution vector (see FieldSnapshot)."""
    import os
    import tempfile

    cfs = derived_fields(formulation, gfu.components)
    points = np.array(mesh.ngmesh.Coordinates())
    corners: list[list[int]] = []  # vertex numbers of each triangle
    for el in mesh.Elements(ngs.VOL):  # hp refinement leaves quads near the tip: split them
        nrs = [v.nr for v in el.vertices]
        corners.extend([nrs[:3]] if len(nrs) == 3 else [nrs[:3], [nrs[0], nrs[2], nrs[3]]])
    triangles = np.array(corners, dtype=np.int64)
    mp = mesh(points[:, 0], points[:, 1])
    values = {k: cf(mp).ravel() / eps for k, cf in cfs.items()}
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "mesh.vol")
        mesh.ngmesh.Save(path)
        with open(path, "rb") as fh:
            vol = fh.read()
    return FieldSnapshot(points=points, triangles=triangles, values=values, mesh_vol=vol,
                         coefficients=np.array(gfu.vec.FV().NumPy()), orders=tuple(orders))
