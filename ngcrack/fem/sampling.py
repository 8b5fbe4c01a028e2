"""Mesh-level helpers shared by the models: element extents for SUPG, point location on
the symmetry axis, and the field snapshot of a solution."""

from __future__ import annotations

import ngsolve as ngs
import numpy as np

from ..physics.forms import IDENTITY, strain
from ..result import FieldSnapshot

__all__ = ["element_extents", "locate_on_axis", "field_snapshot"]


def element_extents(mesh):
    """Piecewise-constant extents of each element along x1 (the flow) and across it (x2)."""
    coords = mesh.ngmesh.Coordinates()
    extents = np.array([np.ptp(coords[[v.nr for v in el.vertices]], axis=0)
                        for el in mesh.Elements(ngs.VOL)])
    space = ngs.L2(mesh, order=0)
    along, across = ngs.GridFunction(space), ngs.GridFunction(space)
    along.vec.FV().NumPy()[:] = extents[:, 0]
    across.vec.FV().NumPy()[:] = np.minimum(extents[:, 0], extents[:, 1])
    return along, across


def locate_on_axis(mesh, x1, *, drop_missing: bool = False):
    """Mesh points at (x1, 0).

    Points the search misses on the boundary (it does, between very small or very
    anisotropic elements) are nudged into the domain by a small fraction of |x1|.
    Still missing: ``RuntimeError``, or with ``drop_missing`` they are left out and
    ``(points, kept)`` is returned, ``kept`` the boolean mask of x1 that was found.
    """
    x1 = np.asarray(x1, dtype=float)
    y = np.zeros_like(x1)
    pts = mesh(x1, y)
    scale = np.maximum(np.abs(x1), 1e-300)
    for nudge in (1e-12, 1e-9, 1e-6, 1e-4):
        missing = pts["nr"] < 0
        if not missing.any():
            break
        y[missing] = nudge * scale[missing]
        pts = mesh(x1, y)
    kept = pts["nr"] >= 0
    if drop_missing:
        return mesh(x1[kept], y[kept]), kept
    if not kept.all():
        raise RuntimeError(f"points on the axis not found in the mesh: x1 = {x1[~kept]}")
    return pts


def field_snapshot(mesh, law, gfu, eps, orders) -> FieldSnapshot:
    """Vertex values of the fields and the exact solution vector (see FieldSnapshot)."""
    import os
    import tempfile

    U1, U2, MU = gfu.components
    e = strain(U1, U2)
    sigma = law.stress(e, MU, IDENTITY)
    cfs = {"u1": U1, "u2": U2, "mu": MU, "c": law.volumetric(e, MU),
           "sigma11": sigma[0, 0], "sigma22": sigma[1, 1], "sigma12": sigma[0, 1]}
    points = np.array(mesh.ngmesh.Coordinates())
    triangles = []
    for el in mesh.Elements(ngs.VOL):  # hp refinement leaves quads near the tip: split them
        nrs = [v.nr for v in el.vertices]
        triangles.extend([nrs[:3]] if len(nrs) == 3 else [nrs[:3], [nrs[0], nrs[2], nrs[3]]])
    triangles = np.array(triangles, dtype=np.int64)
    mp = mesh(points[:, 0], points[:, 1])
    values = {k: cf(mp).ravel() / eps for k, cf in cfs.items()}
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "mesh.vol")
        mesh.ngmesh.Save(path)
        with open(path, "rb") as fh:
            vol = fh.read()
    return FieldSnapshot(points=points, triangles=triangles, values=values, mesh_vol=vol,
                         coefficients=np.array(gfu.vec.FV().NumPy()), orders=tuple(orders))
