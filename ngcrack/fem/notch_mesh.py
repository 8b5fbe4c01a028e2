"""The upper half of the long strip with a sharp crack or a rounded notch at its tip, meshed with
Netgen OCC, for the finite-strain gel (:mod:`ngcrack.models.gel_strip`).

Boundaries: ``crack`` (the face: x2 = 0, x1 < 0 for a sharp crack; x2 = r_n, x1 < -r_n for a
notch), ``notch`` (the quarter circle of radius r_n about (-r_n, 0) from the face to the
ligament: a slot of width 2 r_n with a round end, its root at the origin), ``ligament``
(x2 = 0, x1 > 0), ``right``, ``top`` (x2 = 1), ``left``; the half circles of the J* domains about
the origin are followed by the mesh (``arc``).  The mesh is made on a short strip and its vertices
are mapped in x1 by :func:`ngcrack.fem.mesh.stretch_map` (identity in the core, exponential
beyond), as the linear strip's; a notched mesh is curved first and mapped after (the map moves
only straight edges, whose curved nodes are offsets from the straight ones).
"""

from __future__ import annotations

import math

from .mesh import inverse_stretch, stretch_map

__all__ = ["notched_strip_mesh"]


def notched_strip_mesh(*, length_left: float, length_right: float, maxh: float, notch_radius: float,
                       notch_maxh: float | None = None, arcs=(), tip_levels: int = 0, tip_factor: float = 0.2,
                       tip_maxh: float | None = None, zone_radius: float | None = None,
                       zone_maxh: float | None = None, curve_order: int = 0, core: float = 2.0,
                       stretch: float = 2.0, grading: float = 0.3, wake: float = 0.0, wake_levels: int = 0):
    """Mesh of the upper half strip [-length_left, length_right] x [0, 1] with the crack tip at the origin.

    ``notch_radius`` r_n = 0: a sharp crack whose tip vertex is refined ``tip_levels`` times by
    ``tip_factor`` (``Mesh.RefineHP``), from elements of ``tip_maxh`` there.  r_n > 0: a rounded
    notch with elements of ``notch_maxh`` along its arc (default r_n/4), graded by Netgen
    (``grading``), curved to ``curve_order``.  ``zone_radius`` with ``zone_maxh``: elements of at most
    that size inside the half circle of that radius about the origin (the large-deformation zone).
    ``arcs``: radii of half circles about the origin the mesh follows (the J* domains), each above
    r_n sqrt(2) and below min(core, 1).  Returns an ``ngsolve.Mesh``.
    """
    import ngsolve as ngs
    from netgen.occ import ArcOfCircle, Glue, OCCGeometry, Pnt, WorkPlane

    rn = float(notch_radius)
    if rn < 0 or rn >= 0.25:
        raise ValueError(f"notch_radius = {notch_radius!r} must lie in [0, 0.25)")
    circles = sorted({float(r) for r in arcs} | ({float(zone_radius)} if zone_radius else set()))
    for r in circles:
        if not (max(2.0 * rn, 0.0) < r < min(core, 1.0)):
            raise ValueError(f"arc radius {r!r} must lie in ({2 * rn:g}, {min(core, 1.0):g})")
    xl = inverse_stretch(length_left, core=core, stretch=stretch)
    xr = inverse_stretch(length_right, core=core, stretch=stretch)
    layered = wake > 0 and wake_levels > 0
    if layered:
        if rn > 0:
            raise ValueError(f"wake = {wake!r}: the face layers are made for a sharp tip only (notch_radius = 0)")
        if not (wake < min(core, xl - maxh)) or any(abs(wake - r) < 1e-6 for r in circles):
            raise ValueError(f"wake = {wake!r} must end inside the core ({core:g}), an element before the "
                             f"strip's end and off the J* arcs {tuple(circles)}")
    levels = max(tip_levels, wake_levels if layered else 0)
    wp = WorkPlane()
    if rn > 0:
        wp.MoveTo(-xl, rn).LineTo(-rn, rn, name="crack")
        wp.Arc(rn, -90, name="notch")  # clockwise quarter circle about (-rn, 0) to the origin
    elif layered:  # a vertex on the crack face ends the layered segment
        wp.MoveTo(-xl, 0.0).LineTo(-wake, 0.0, name="crack").LineTo(0.0, 0.0, name="crack")
    else:
        wp.MoveTo(-xl, 0.0).LineTo(0.0, 0.0, name="crack")
    wp.LineTo(xr, 0.0, name="ligament").LineTo(xr, 1.0, name="right").LineTo(-xl, 1.0, name="top")
    wp.LineTo(-xl, rn, name="left")
    face = wp.Face()
    edges = []
    for r in circles:
        end = -math.sqrt(r * r - rn * rn)
        edges.append(ArcOfCircle(Pnt(r, 0, 0), Pnt(0, r, 0), Pnt(end, rn, 0)))
    shape = Glue([face, *edges]) if edges else face
    shape.faces.name = "gel"
    for edge in shape.edges:
        if edge.name is None:
            edge.name = "arc"
        elif edge.name == "notch":
            edge.maxh = notch_maxh if notch_maxh is not None else rn / 4.0
        elif layered and edge.name == "crack" and min(v.p.x for v in edge.vertices) >= -wake - 1e-12:
            edge.hpref = wake_levels / levels  # RefineHP: the fraction of the levels spent on this edge
    if zone_radius and zone_maxh:
        for f in shape.faces:
            outer = max(math.hypot(v.p.x, v.p.y) for v in f.vertices)
            if outer <= zone_radius * (1 + 1e-9):
                f.maxh = zone_maxh
    for vertex in shape.vertices:
        if abs(vertex.p.x) < 1e-12 and abs(vertex.p.y) < 1e-12:
            vertex.name = "tip"
            if rn == 0:
                vertex.hpref = 1
                if tip_maxh is not None:
                    vertex.maxh = tip_maxh
    ngmesh = OCCGeometry(shape, dim=2).GenerateMesh(maxh=maxh, grading=grading)
    mesh = ngs.Mesh(ngmesh)
    if rn == 0 and levels > 0:
        mesh.RefineHP(levels=levels, factor=tip_factor)
    if curve_order > 1:
        mesh.Curve(curve_order)
    coords = mesh.ngmesh.Coordinates()  # a writable view of the vertex coordinates
    coords[:, 0] = stretch_map(coords[:, 0], core=core, stretch=stretch)
    return mesh
