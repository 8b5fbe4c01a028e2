"""Netgen OCC geometry and meshes of the specimens, with refinement toward the tip.

The specimen definitions (named boundaries, default mesh settings) are TOML files in
the repository's ``geometry/`` folder, installed as the package ``ngcrack.specimens``; a source
tree on ``sys.path`` (``python -c "import ngcrack"`` from the repository root) reads them from
``geometry/`` beside the package (:func:`specimen_files`).
"""

from __future__ import annotations

import math
import tomllib
from functools import cache, lru_cache
from importlib import resources
from importlib.abc import Traversable
from pathlib import Path

import numpy as np

__all__ = ["load_specimen", "specimen_files", "stretch_map", "inverse_stretch", "strip_mesh", "disc_mesh",
           "layer_levels", "extrude_mesh", "NonconformingMeshError", "MeshRangeError"]


OCC_LARGEST_RADIUS = 5e5
"""The largest disc radius that :func:`disc_mesh` gives OCC as it is; larger ones are built
shrunk to it."""
OCC_SMALLEST_RING = 5e-7
"""The smallest ring radius :func:`disc_mesh` gives OCC (OCC's own tolerance is 1e-7): a disc
with smaller rings is refused.  Chosen from the curved rings (face layers, order 4): circles
to 1.3e-7 with the innermost ring at 6.3e-7 and 1.25e-6, 86 % short at 2.5e-7
(docs/notes/reliability.md, "OCC's smallest ring")."""
RING_TOLERANCE = 1e-4
"""Relative tolerance of the check that the curved rings are circles (:func:`_check_rings`)."""


SOURCE_SPECIMENS = Path(__file__).resolve().parents[2] / "geometry"
"""The repository's ``geometry/`` folder, beside the package folder ``ngcrack/`` in a source tree."""


def specimen_files() -> Traversable:
    """The folder of the specimen definitions: the package ``ngcrack.specimens`` where it exists
    (an installed copy, or an editable one, whose finder maps it to ``geometry/``), else the
    repository's ``geometry/`` (:data:`SOURCE_SPECIMENS`) when the package is imported from its
    source tree, where ``ngcrack/`` has no ``specimens``."""
    try:
        return resources.files("ngcrack.specimens")
    except ModuleNotFoundError:
        if SOURCE_SPECIMENS.is_dir():
            return SOURCE_SPECIMENS
        raise


@cache
def load_specimen(name: str) -> dict:
    """The specimen definition ``geometry/<name>.toml`` as a dict."""
    files = specimen_files()
    path = files / f"{name}.toml"
    if not path.is_file():
        known = sorted(p.name[:-5] for p in files.iterdir() if p.name.endswith(".toml"))
        raise ValueError(f"specimen {name!r} is not defined; known specimens: {', '.join(known)}")
    return tomllib.loads(path.read_text())


def stretch_map(xi, *, core: float, stretch: float):
    """x1(xi): identity for |xi| <= core, exponential growth with C1 continuity beyond."""
    xi = np.asarray(xi, dtype=float)
    s = np.abs(xi)
    far = core + stretch * np.expm1(np.maximum(s - core, 0.0) / stretch)
    return np.where(s <= core, xi, np.sign(xi) * far)


def inverse_stretch(x: float, *, core: float, stretch: float) -> float:
    """xi such that stretch_map(xi) = x, for x >= 0."""
    if x <= core:
        return x
    return core + stretch * math.log1p((x - core) / stretch)


def _layer_end(name: str, x: float, end: float, *, core: float, stretch: float, maxh: float,
               arcs) -> float:
    """The computational coordinate of the vertex that ends a layered segment of the faces
    (|x1| = x from the tip), checked to lie an element inside the strip's end ``end`` and
    off the J* arcs (whose own vertices are there already)."""
    x = inverse_stretch(x, core=core, stretch=stretch)
    if not x < end - maxh:
        raise ValueError(f"{name} = {x!r} must end at least one element before the strip's end")
    if any(abs(x - r) < 1e-6 for r in arcs):
        raise ValueError(f"{name} = {x!r} must not coincide with a J* arc radius {tuple(arcs)}")
    return x


def strip_mesh(*, length_left: float, length_right: float, maxh: float, tip_levels: int,
               tip_factor: float, core: float, stretch: float, arcs=(), wake: float = 0.0,
               wake_levels: int = 0, tip_maxh: float | None = None, ahead: float = 0.0,
               ahead_levels: int = 0):
    """Mesh of the upper half strip [-length_left, length_right] x [0, 1].

    Boundaries are named as in ``geometry/strip.toml``; the tip vertex is named
    ``"tip"`` and geometrically refined ``tip_levels`` times by ``tip_factor``
    (``Mesh.RefineHP``).  ``arcs`` are radii of half circles around the tip that
    the mesh follows (named ``"arc"``): the J* weights of those radii are then
    smooth inside every element.  ``wake`` > 0 refines the crack face over
    -wake < x1 < 0 geometrically toward x2 = 0 with ``wake_levels`` layers, for the
    diffusion boundary layer of thickness ~ sqrt(l_ss |x1|) that trails the tip
    along the faces.  The mesh is generated on a computational strip and its
    vertices are mapped by :func:`stretch_map`; the refinement is applied after
    the map (it only touches the unmapped core), so hp-elements stay consistent.
    ``ahead`` > 0 does the same on the ligament over 0 < x1 < ahead with
    ``ahead_levels`` layers: the solvent-permeable cohesive zone draws solvent from
    the bulk along the whole ligament, and the layer it leaves in the bulk has the
    same sqrt(l_ss x1) thickness.

    Returns an ``ngsolve.Mesh``.
    """
    import ngsolve as ngs

    xl = inverse_stretch(length_left, core=core, stretch=stretch)
    xr = inverse_stretch(length_right, core=core, stretch=stretch)
    wake_hpref = ahead_hpref = 0.0
    if wake > 0 and wake_levels > 0:  # a vertex on the crack face ends the refined segment
        wake = _layer_end("wake", wake, xl, core=core, stretch=stretch, maxh=maxh, arcs=arcs)
        wake_hpref = min(1.0, wake_levels / max(tip_levels, 1))  # RefineHP: the fraction of the levels
    else:
        wake = 0.0
    if ahead > 0 and ahead_levels > 0:  # a vertex on the ligament ends the refined segment
        ahead = _layer_end("ahead", ahead, xr, core=core, stretch=stretch, maxh=maxh, arcs=arcs)
        ahead_hpref = min(1.0, ahead_levels / max(tip_levels, 1))
    else:
        ahead = 0.0
    for radius in arcs:
        if not 0 < radius < min(core, 1.0):
            raise ValueError(f"arc radius {radius!r} must lie in (0, {min(core, 1.0):g})")
    generated = _generated_strip(xl, xr, maxh, core, stretch, tuple(arcs), wake, wake_hpref, ahead, ahead_hpref,
                                 tip_maxh)
    mesh = ngs.Mesh(generated.Copy())  # RefineHP changes the mesh: the generated one stays as it is
    if tip_levels > 0:
        mesh.RefineHP(levels=tip_levels, factor=tip_factor)
    return mesh


@lru_cache(maxsize=16)
def _generated_strip(xl, xr, maxh, core, stretch, arcs, wake, wake_hpref, ahead, ahead_hpref, tip_maxh):
    """The Netgen mesh of :func:`strip_mesh` before the tip refinement, its vertices mapped by
    :func:`stretch_map`; kept per process for the arguments it depends on (a sweep's points of
    the same ends and layers share it; the cost it saves: docs/notes/speed.md, "Mesh reuse")."""
    from netgen.occ import ArcOfCircle, Glue, OCCGeometry, Pnt, WorkPlane

    spec = load_specimen("strip")
    names = list(spec["boundaries"])  # crack, ligament, right, top, left
    outline = [(-xl, 0.0), (0.0, 0.0), (xr, 0.0), (xr, 1.0), (-xl, 1.0)]
    if wake > 0:
        outline.insert(1, (-wake, 0.0))
        names.insert(0, names[0])
    if ahead > 0:
        at = outline.index((0.0, 0.0))
        outline.insert(at + 1, (ahead, 0.0))
        names.insert(at + 1, "ligament")
    wp = WorkPlane()
    wp.MoveTo(*outline[0])
    for point, name in zip(outline[1:] + outline[:1], names):
        wp.LineTo(*point, name=name)
    face = wp.Face()
    # the arcs split the face as half circles glued onto it (cheaper than intersecting the face
    # with discs, the same elements: docs/notes/speed.md, "Mesh reuse")
    arc_edges = [ArcOfCircle(Pnt(r, 0, 0), Pnt(0, r, 0), Pnt(-r, 0, 0)) for r in arcs]
    shape = Glue([face, *arc_edges]) if arcs else face
    shape.faces.name = "gel"
    for edge in shape.edges:
        if edge.name is None:
            edge.name = "arc"
        elif wake > 0 and edge.name == "crack":
            a, b = (v.p for v in edge.vertices)
            if min(a.x, b.x) >= -wake - 1e-12:
                edge.hpref = wake_hpref
        elif ahead > 0 and edge.name == "ligament":
            a, b = (v.p for v in edge.vertices)
            if max(a.x, b.x) <= ahead + 1e-12:
                edge.hpref = ahead_hpref
    for vertex in shape.vertices:
        if abs(vertex.p.x) < 1e-12 and abs(vertex.p.y) < 1e-12:
            vertex.name = "tip"
            vertex.hpref = 1
            if tip_maxh is not None:
                vertex.maxh = tip_maxh
    ngmesh = OCCGeometry(shape, dim=2).GenerateMesh(maxh=maxh)
    coords = ngmesh.Coordinates()  # a writable view of the vertex coordinates
    coords[:, 0] = stretch_map(coords[:, 0], core=core, stretch=stretch)
    return ngmesh


def disc_mesh(*, radius: float, rings, size_ratio: float, tip_levels: int, tip_factor: float,
              curve_order: int, layer_levels: int = 0):
    """Mesh of the upper half disc r <= ``radius`` around the crack tip (``geometry/tip.toml``).

    The crack face (theta = pi) is named ``"crack"``, the ligament (theta = 0)
    ``"ligament"``, the outer half circle ``"arc"``.  ``rings`` are radii of internal
    half circles (named ``"ring"``) that the mesh follows: the geometric grading and
    the J* domains.  Every half annulus between two successive circles gets elements
    of size ``size_ratio`` times its outer radius (Netgen's local maxh of the face);
    the tip vertex (named ``"tip"``) is refined ``tip_levels`` times by ``tip_factor``
    (``Mesh.RefineHP``), and the mesh is curved to ``curve_order`` so that the arcs are
    circles to the accuracy of the elements.  ``layer_levels`` > 0 adds that many
    geometric layers toward x2 = 0 along the whole crack face and ligament (anisotropic
    elements, thinnest ``tip_factor ** layer_levels`` times the local element size), for
    the solvent layers along a cohesive zone; every face segment gets the same number,
    because RefineHP leaves hanging nodes (and unused vertices) where it changes.

    OCC cannot triangulate a face that reaches beyond about 7e5 from the origin (a half
    annulus of outer radius 7e5 meshes, 1e6 does not, "OCC-Triangulation could not
    be built", whatever its inner radius), which Netgen needs for the local mesh size, and
    it curves rings of radius near its tolerance 1e-7 wrong.  A larger disc is built and
    meshed shrunk to :data:`OCC_LARGEST_RADIUS` (:func:`occ_scale`; refused where its
    innermost ring would lie below :data:`OCC_SMALLEST_RING`, shrunk or not); then
    the mesh is scaled back and given the geometry scaled back (the same topology, so the
    same edge and face numbers) before RefineHP and the curving, which project new points on
    it.  At R = 1e6, 1e7, 1e8 (rings 0.25 * 2^k, order 4) the area and the arc length are
    those of the half disc to 1e-6, as at R = 1e5 built either way.  A disc that
    fits is built as it is.  After curving, the rings are checked to be circles
    (:func:`_check_rings`).

    Returns an ``ngsolve.Mesh``.
    """
    import ngsolve as ngs
    from netgen.occ import Glue, OCCGeometry, Pnt, WorkPlane

    rings = sorted(float(r) for r in rings)
    if rings and not (0 < rings[0] and rings[-1] < radius):
        raise ValueError(f"ring radii must lie in (0, {radius:g}), got {rings[0]:g}..{rings[-1]:g}")
    scale = occ_scale(radius, rings[0] if rings else None)
    radius, rings = radius / scale, [r / scale for r in rings]
    wp = WorkPlane().MoveTo(-radius, 0).LineTo(0, 0).LineTo(radius, 0)  # the tip is a vertex
    wp.Rotate(90)
    half = wp.Arc(radius, 180).Face()
    shape = Glue([half] + [half * WorkPlane().Circle(0, 0, r).Face() for r in rings]) if rings else half
    shape.faces.name = "gel"
    # the tolerance of the names below: below the smallest ring (whose vertices on x2 = 0
    # would otherwise be named "tip" as well once 1e-9 R exceeds it: at R/l_ss > 1e8 the
    # innermost ring, 0.25 l_ss, got the tip's hp refinement and the solve went wrong)
    tol = min(1e-9 * radius, 1e-3 * rings[0]) if rings else 1e-9 * radius

    def outer(item):
        return max(math.hypot(v.p.x, v.p.y) for v in item.vertices)

    levels = max(tip_levels, layer_levels)  # RefineHP runs as many levels as the deeper of the two
    for edge in shape.edges:
        if abs(edge.center.y) < tol:  # straight edges on x2 = 0 (an arc's centre of mass lies above)
            edge.name = "crack" if edge.center.x < 0 else "ligament"
        else:
            edge.name = "arc" if abs(outer(edge) - radius) < tol else "ring"
    for face in shape.faces:
        face.maxh = size_ratio * outer(face)
    if layer_levels > 0:
        for edge in shape.edges:
            if edge.name in ("crack", "ligament"):
                # RefineHP reads hpref as the fraction of the levels spent on this edge
                edge.hpref = layer_levels / levels
    for vertex in shape.vertices:
        if abs(vertex.p.x) < tol and abs(vertex.p.y) < tol:
            vertex.name = "tip"
            vertex.hpref = tip_levels / levels if levels > 0 else 1
    ngmesh = OCCGeometry(shape, dim=2).GenerateMesh(maxh=size_ratio * radius)
    meshed = {el.index for el in ngmesh.Elements2D()}
    if len(meshed) != len(shape.faces):  # Netgen prints "NOT ALL FACES HAVE BEEN MESHED" and goes on
        raise MeshRangeError(f"Netgen meshed {len(meshed)} of the {len(shape.faces)} half annuli of the disc "
                             f"of radius {radius * scale:g}")
    if scale != 1.0:
        ngmesh.Scale(scale)
        ngmesh.SetGeometry(OCCGeometry(shape.Scale(Pnt(0, 0, 0), scale), dim=2))
    mesh = ngs.Mesh(ngmesh)
    if levels > 0:
        mesh.RefineHP(levels=levels, factor=tip_factor)
    if layer_levels > 0:
        _check_conforming(mesh)
    if curve_order > 1:
        mesh.Curve(curve_order)
        if rings:
            _check_rings(mesh, [r * scale for r in rings])
    return mesh


def occ_scale(radius: float, innermost: float | None) -> float:
    """The factor by which :func:`disc_mesh` shrinks a disc of radius ``radius`` with its
    innermost ring at ``innermost`` for OCC: 1 where the disc lies within
    :data:`OCC_LARGEST_RADIUS`, else the factor that shrinks it to that.
    :class:`MeshRangeError` where the innermost ring, shrunk or not, would lie below
    :data:`OCC_SMALLEST_RING` (a disc is not built enlarged: RefineHP and the curving project
    on the geometry in the mesh's own units, where the ring stays as small)."""
    scale = max(1.0, radius / OCC_LARGEST_RADIUS)
    if innermost is not None and innermost / scale < OCC_SMALLEST_RING:
        largest = max(innermost / OCC_SMALLEST_RING, 1.0) * OCC_LARGEST_RADIUS
        allowed = (f"radius at most {largest:.3g} with these rings" if innermost >= OCC_SMALLEST_RING
                   else f"rings from {OCC_SMALLEST_RING:g} at any radius")
        raise MeshRangeError(f"a disc of radius {radius:g} with rings from {innermost:g} spans more than OCC "
                             f"meshes ({allowed}): OCC needs the disc within {OCC_LARGEST_RADIUS:g} and its "
                             f"rings above {OCC_SMALLEST_RING:g}, a range of "
                             f"{OCC_LARGEST_RADIUS / OCC_SMALLEST_RING:.0e}")
    return scale


def _check_rings(mesh, rings) -> None:
    """Raise :class:`MeshRangeError` unless the curved rings are the circles they stand for:
    each half circle r = r_k has the length pi r_k, so the integral of 1/r over all of them is
    pi times their number: 2e-7 off that on the meshes of the tip model that solve right;
    1.5 (the innermost ring 86 % short) on a disc whose innermost ring OCC held at 2.5e-7,
    where axis points near the tip were not found."""
    import ngsolve as ngs

    r = ngs.sqrt(ngs.x * ngs.x + ngs.y * ngs.y)
    total = ngs.Integrate(1 / r, mesh, definedon=mesh.Boundaries("ring"), order=10) / math.pi
    if not abs(total - len(rings)) < RING_TOLERANCE * len(rings):
        raise MeshRangeError(f"the curved mesh's rings are not circles (the integral of 1/r over them is "
                             f"{total:.6g} pi, not {len(rings)} pi): the disc of rings from {rings[0]:g} "
                             f"to {rings[-1]:g} spans more than OCC meshes")


def layer_levels(height: float, *, thinnest: float, ratio: float, max_layers: int,
                 thickest: float | None = None) -> np.ndarray:
    """x3 levels 0 = z_0 < ... < z_n = ``height`` of layers graded geometrically toward z = height:
    the layer at the top is ``thinnest`` thick and each one below it 1/``ratio`` times thicker, but
    none thicker than ``thickest`` (default ``height``/3), until the layers reach the bottom; the
    bottom layer takes the rest.  At most ``max_layers`` layers: the last one allowed takes the rest."""
    if not 0 < ratio <= 1:
        raise ValueError(f"ratio = {ratio!r} must lie in (0, 1]")
    if not 0 < thinnest:
        raise ValueError(f"thinnest = {thinnest!r} must be > 0")
    cap = height / 3 if thickest is None else thickest
    thickness = [min(thinnest, height)]
    while len(thickness) < max_layers - 1:
        following = min(thickness[-1] / ratio, cap)
        if sum(thickness) + following >= height * (1 - 1e-9):
            break
        thickness.append(following)
    rest = height - sum(thickness)
    if rest > 1e-9 * height:
        thickness.append(rest)
    tops = height - np.concatenate([[0.0], np.cumsum(thickness)])
    levels = np.sort(np.clip(tops, 0.0, height))
    levels[0], levels[-1] = 0.0, height
    return levels


def extrude_mesh(mesh2d, levels, *, bottom: str = "bottom", top: str = "top"):
    """The 3D mesh of the 2D ``mesh2d`` extruded along x3 over ``levels`` (z_0 < ... < z_n).

    Triangles become prisms and the quadrilaterals that RefineHP leaves near a refined vertex
    become hexahedra (straight-sided: the 2D mesh's curvature is not carried over).  The side
    faces take the names of the 2D boundary edges they come from (interior named edges, such as
    the J* arcs, are dropped); the face z = z_0 is ``bottom``, z = z_n ``top``.  One material,
    the 2D mesh's first.  Netgen cannot extrude an existing 2D mesh itself, hence the mesh is
    assembled point by point (``netgen.meshing``).

    The 3D element of 2D element ``e`` in layer ``k`` is numbered ``e * n + k`` (n layers)
    within its type block (prisms first, then hexahedra), which :func:`extruded_element_map`
    returns.  Returns an ``ngsolve.Mesh``.
    """
    import ngsolve as ngs
    from netgen.meshing import Element2D, Element3D, FaceDescriptor, MeshPoint, Pnt
    from netgen.meshing import Mesh as NetgenMesh

    levels = np.asarray(levels, dtype=float)
    if levels.ndim != 1 or levels.size < 2 or not np.all(np.diff(levels) > 0):
        raise ValueError(f"levels must increase strictly, at least two of them; got {levels!r}")
    ng2 = mesh2d.ngmesh
    xy = np.asarray(ng2.Coordinates())[:, :2]
    nv, nl = len(xy), levels.size
    elements = ng2.Elements2D().NumPy()
    nodes = elements["nodes"].astype(np.int64) - 1  # 0-based; a triangle's 4th entry is -1
    is_quad = nodes[:, 3] >= 0

    mesh = NetgenMesh(dim=3)
    points = [mesh.Add(MeshPoint(Pnt(float(x), float(y), float(z)))) for z in levels for x, y in xy]

    def point(vertex: int, layer: int):
        return points[layer * nv + vertex]

    mesh.SetMaterial(1, mesh2d.GetMaterials()[0])
    names = list(dict.fromkeys(name for name in mesh2d.GetBoundaries()))
    face_of: dict[str, int] = {}
    for name in names + [bottom, top]:
        if name not in face_of:
            index = mesh.Add(FaceDescriptor(surfnr=len(face_of) + 1, domin=1, domout=0, bc=len(face_of) + 1))
            mesh.SetBCName(index - 1, name)
            face_of[name] = index
    for quad in (False, True):  # prisms first, then hexahedra: extruded_element_map
        for element in nodes[is_quad == quad]:
            base = list(element[:4] if quad else element[:3])
            for k in range(nl - 1):
                mesh.Add(Element3D(1, [point(v, k) for v in base] + [point(v, k + 1) for v in base]))
    for element in nodes:
        base = list(element[:4] if element[3] >= 0 else element[:3])
        mesh.Add(Element2D(face_of[bottom], [point(v, 0) for v in reversed(base)]))
        mesh.Add(Element2D(face_of[top], [point(v, nl - 1) for v in base]))
    edge_count: dict[tuple[int, int], int] = {}  # an outer edge belongs to one element, an inner to two
    for element in nodes:
        base = list(element[:4] if element[3] >= 0 else element[:3])
        for a, b in zip(base, base[1:] + base[:1]):
            key = (min(a, b), max(a, b))
            edge_count[key] = edge_count.get(key, 0) + 1
    boundary_names = mesh2d.GetBoundaries()
    for segment in ng2.Elements1D().NumPy():
        a, b = (int(v) - 1 for v in segment["nodes"][:2])
        if edge_count.get((min(a, b), max(a, b))) != 1:
            continue  # an interior named edge (the J* arcs)
        name = boundary_names[segment["index"] - 1]
        for k in range(nl - 1):
            mesh.Add(Element2D(face_of[name], [point(a, k), point(b, k), point(b, k + 1), point(a, k + 1)]))
    return ngs.Mesh(mesh)


class NonconformingMeshError(ValueError):
    """The refined mesh has hanging nodes or unused vertices (RefineHP's face layers)."""


class MeshRangeError(ValueError):
    """The disc spans more length scales than OCC and Netgen mesh (see :func:`disc_mesh`)."""


def _check_conforming(mesh) -> None:
    """Raise :class:`NonconformingMeshError` when an interior edge belongs to one element
    only, or a vertex to none.  RefineHP's face layers do that where the number
    of layers changes along a face, and on discs of 1e4 max(l_c, l_ss) at l_c/l_ss = 1e5,
    where the thinnest layers next to the tip are ~1e-14 R thin; a solve on such a mesh is
    singular or its J* is wrong."""
    import ngsolve as ngs

    boundary = {e.nr for el in mesh.Elements(ngs.BND) for e in el.edges}
    count: dict[int, int] = {}  # edge number -> elements holding it
    used: set[int] = set()  # vertex numbers of the elements
    for el in mesh.Elements(ngs.VOL):
        used.update(v.nr for v in el.vertices)
        for e in el.edges:
            count[e.nr] = count.get(e.nr, 0) + 1
    hanging = sum(1 for e, c in count.items() if c == 1 and e not in boundary)
    if hanging or len(used) < mesh.nv:
        raise NonconformingMeshError(f"the refined disc mesh is not conforming ({hanging} hanging "
                                     f"edges, {mesh.nv - len(used)} unused vertices)")
