"""HDF5 result files: :func:`save_result`, :func:`load_result`, :func:`restore_solution`.

Layout (``format = "ngcrack-result"``, ``format_version = 1``)::

    /                root attributes: format, format_version, provenance
                     (ngcrack_version, ngsolve_version, netgen_version, git_commit,
                     git_dirty, created, python_version, platform), the parameters as
                     JSON strings ``problem`` and ``discretization`` and one attribute
                     per parameter (``peclet``, ``order``, ...; ``None`` values only in
                     the JSON), ``tip_levels_resolved``
    /scalars         J_over_Je, KI_over_Ke, J_spread, ndof; subgroup ``timings``;
                     attributes ``flags`` and ``diagnostics`` (JSON); optional scalars
                     J_domain_over_Je, delta_tip_norm (delta_f/(h eps_inf); crack-tip
                     model: delta_f/(K_e sqrt(l_c)/G)), g (delta_f/(2 h eps_inf), the
                     paper's (6.7), strip only; derived from delta_tip_norm, written for
                     readers of the file, not read back), newton_iterations (cohesive
                     zone) and J_error (the error bar of ``--error-estimate``)
    /jintegral       radii, J_over_Je (one value per J* domain)
    /profiles        x1, opening, sigma22, mu (attribute ``normalisation``)
    /fields          points, triangles, one dataset per vertex value (u1, u2, mu, c,
                     sigma11, ...; attribute ``normalisation``; their names in the group
                     attribute ``values``), mesh_vol (the Netgen .vol file as opaque
                     bytes), coefficients (attribute ``numbering``), orders

    /tipfields       optional (``Result.tipfields``, :mod:`ngcrack.analysis.tipfields`): KI,
                     KI_error, c1_from_4_8, attribute T_method (``interaction`` or
                     ``fit``), one subgroup per fit (KI_opening, T, kappa or mu_tip,
                     c1) with value, residual, r_min, r_max, npoints, bound, error,
                     resolved, fitted (an unresolved fit: value NaN, error its too large
                     bar, resolved False, its flag ``<name>_unresolved`` in /scalars flags); ``angular/<i>``
                     (attribute r; theta, ``values/<name>``, ``asymptotic/<name>``);
                     ``axis`` (x1, opening, sigma11, sigma22, mu, c); attributes faces
                     and normalisation (JSON)

    /front           optional (the 3D sheet, ``Result.front``, :class:`ngcrack.result.SheetFront`):
                     x3 (z_k/(t/2), the mesh's layer levels), J_over_Je (the local J*(z_k)/J_e),
                     layers (z_k/h); KI_over_Ke, KI_error (K_I(z_k)/K_e from the opening and
                     its bar, NaN where unresolved), KI_resolved (bool; the three absent in files
                     written before K_I(x3)); attributes memory_estimate_gib and J_band,
                     J_band_error, band_fraction (the surface band; NaN: none; absent in older files)

    /gel             optional (the finite-strain gel strip, ``Result.gel``,
                     :class:`ngcrack.result.GelOutcome`): attribute outcome (JSON of its fields:
                     J_linear_over_Je, slow_limit, load_steps, factorisations, loads, rejected,
                     notch_radius, J_order_error, J_tip_error)

``/fields`` is absent when the result has no field snapshot, ``/tipfields`` when no
crack-tip fields were computed (files written before it existed load unchanged).

The coefficient vector is stored in the dof numbering of the mesh *read back* from
``mesh_vol``.  That is not the numbering of the mesh the solve used: after
``RefineHP`` the live mesh keeps the edges of the coarser levels, so its edge (and
hence dof) numbering differs from that of the same mesh re-read from a .vol file
(344 against 320 edges for a default strip).  :func:`save_result` therefore
renumbers the coefficients element by element from the live solution
(``result.solution``); without one, it stores them as given and
:func:`restore_solution` checks them against the stored vertex values.

Files are written atomically: to a temporary file in the target directory, then
``os.replace``.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from ..models.registry import get, load, model_of
from ..result import FieldSnapshot, GelOutcome, Profiles, Result, SheetFront
from .provenance import provenance

__all__ = ["FORMAT", "FORMAT_VERSION", "save_result", "load_result", "restore_solution",
           "check_folder", "check_writable", "write_result_group", "read_result_group", "open_checked",
           "jsonable", "json_dumps", "attr_str"]

FORMAT = "ngcrack-result"
FORMAT_VERSION = 1

def field_scale(problem) -> float:
    """The loading the stored fields are divided by: eps_inf (strip, sheet) or K_e (crack-tip model),
    the ``scale`` of the problem's model (:mod:`ngcrack.models.registry`)."""
    return model_of(problem).field_scale(problem)

_FIELD_RESERVED = ("points", "triangles", "mesh_vol", "coefficients", "orders")
_SCALARS = ("J_over_Je", "KI_over_Ke", "J_spread")
_OPTIONAL_SCALARS = {"J_domain_over_Je": float, "delta_tip_norm": float, "newton_iterations": int,
                     "J_error": float}


# -- helpers -------------------------------------------------------------------------
def jsonable(obj):
    """Plain Python types for json (numpy scalars and arrays, tuples)."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


def json_dumps(obj) -> str:
    """``obj`` as JSON text with sorted keys (numpy values made plain by :func:`jsonable`):
    the form of the JSON attributes of a result file and of a sweep store."""
    return json.dumps(jsonable(obj), sort_keys=True)


def attr_str(value) -> str:
    """An HDF5 string attribute as ``str`` (h5py gives ``bytes`` for some writers)."""
    return value.decode() if isinstance(value, bytes) else str(value)


# this module's own short names (other modules use the public ones above)
_jsonable, _dumps, _attr_str = jsonable, json_dumps, attr_str


def check_folder(path) -> Path:
    """The folder of ``path``; ``FileNotFoundError`` naming it when it does not exist: a file a
    user names (a result file, a sweep store, an export, a VTK file, a plot) goes into a folder
    that exists, or is refused; only ``ngcrack figure`` makes the folder it is given as
    ``--outdir`` (an output folder, ``figures`` by default)."""
    directory = Path(path).parent
    if not directory.is_dir():
        raise FileNotFoundError(f"{path}: the folder {directory} does not exist (create it "
                                "first)")
    return directory


def check_writable(path) -> Path:
    """Raise ``ValueError`` unless a result file can be written at ``path``: creates and removes a
    temporary file in its folder, the only test that also holds for root and read-only mounts."""
    path = Path(path)
    if path.is_dir():
        raise ValueError(f"{path} is a directory")
    try:
        directory = check_folder(path)
    except FileNotFoundError as exc:
        raise ValueError(str(exc)) from None
    try:
        fd, tmp = tempfile.mkstemp(dir=directory, prefix=f".{path.name}.", suffix=".check")
    except OSError as exc:
        raise ValueError(f"{path} is not writable ({exc.strerror or exc})") from None
    os.close(fd)
    os.unlink(tmp)
    return path


# -- dof renumbering -----------------------------------------------------------------
def _read_vol(mesh_vol: bytes):
    import ngsolve as ngs

    with tempfile.TemporaryDirectory(prefix="ngcrack-") as tmp:
        name = os.path.join(tmp, "mesh.vol")
        with open(name, "wb") as fh:
            fh.write(mesh_vol)
        return ngs.Mesh(name)


def _space(mesh, orders):
    import ngsolve as ngs

    pu, pm = (int(o) for o in orders)
    return ngs.H1(mesh, order=pu) * ngs.H1(mesh, order=pu) * ngs.H1(mesh, order=pm)


REFERENCE_CORNERS = {3: ((1.0, 0.0), (0.0, 1.0), (0.0, 0.0)), 4: ((0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0))}
"""The reference coordinates of the vertices of an NGSolve triangle and quadrilateral, in the order
of the element's ``vertices`` (tests/test_store.py checks them on the strip's mesh)."""


def _points_at_vertices(mesh, points):
    """Each vertex ``points[i]`` (the mesh's vertex ``i``) as a mesh point of every volume element
    around it, at the element's reference corner: ``(vertex, mesh points)``.

    Why: the snapshot's fields of gradients (c, the stresses) are discontinuous across elements,
    and its vertex values are those of the element that the point search found at the vertex; the
    search of the mesh read back may find another element around it (e.g. the tip vertex of
    a strip whose J* arcs were glued as half-circle edges, a mesh equal to 1e-9 with the same
    elements, c 39.9 in one element and 76.0 in the others).  A numbering that is right
    reproduces the stored value in one of the elements around the vertex, which is what the check
    of :func:`restore_solution` asks."""
    vertex, element, reference = [], [], []
    for el in mesh.Elements():
        for v, corner in zip(el.vertices, REFERENCE_CORNERS[len(el.vertices)]):
            if v.nr < len(points):
                vertex.append(v.nr)
                element.append(el.nr)
                reference.append(corner)
    mp = np.repeat(mesh(np.zeros(1), np.zeros(1)), len(vertex))  # the tip's mesh point, for the layout
    mp["nr"] = element
    mp["x"], mp["y"] = np.asarray(reference).T
    return np.asarray(vertex), mp


def _renumber(live_gfu, live_mesh, vol_mesh, vol_space) -> np.ndarray:
    """The live coefficient vector in the dof numbering of ``vol_space``.

    The element list (and each element's vertex order) survives the .vol round
    trip, so the local dofs of element i correspond one to one.
    """
    live_space = live_gfu.space
    if live_mesh.ne != vol_mesh.ne or live_space.ndof != vol_space.ndof:
        raise ValueError(f"the mesh read back from mesh_vol does not match the live mesh "
                         f"({vol_mesh.ne} vs {live_mesh.ne} elements, "
                         f"{vol_space.ndof} vs {live_space.ndof} dofs)")
    old = live_gfu.vec.FV().NumPy()
    new = np.full(vol_space.ndof, np.nan)
    for el_live, el_vol in zip(live_mesh.Elements(), vol_mesh.Elements()):
        new[np.asarray(vol_space.GetDofNrs(el_vol))] = old[np.asarray(live_space.GetDofNrs(el_live))]
    if np.isnan(new).any():
        raise ValueError("renumbering the coefficients left dofs without a value")
    return new


def _live(result):
    sol = result.solution
    if isinstance(sol, dict) and sol.get("gfu") is not None and sol.get("mesh") is not None:
        return sol
    return None


def _vol_coefficients(result) -> tuple[np.ndarray, str]:
    """Coefficients to store and their numbering: ``"vol"`` (renumbered from the live
    solution) or ``"as-given"`` (no live solution: ``fields.coefficients`` unchanged)."""
    f = result.fields
    live = _live(result)
    if live is None or not f.mesh_vol or len(f.coefficients) == 0:
        return np.asarray(f.coefficients, dtype=float), "as-given"
    vol_mesh = _read_vol(f.mesh_vol)
    return _renumber(live["gfu"], live["mesh"], vol_mesh, _space(vol_mesh, f.orders)), "vol"


# -- writing -------------------------------------------------------------------------
def _write(h5, result: Result, provenance_attrs: dict | None = None) -> None:
    problem, disc = result.problem, result.discretization
    h5.attrs["format"] = FORMAT
    h5.attrs["format_version"] = FORMAT_VERSION
    for key, value in (provenance() if provenance_attrs is None else provenance_attrs).items():
        h5.attrs[key] = value
    pdict, ddict = problem.to_dict(), disc.to_dict()
    h5.attrs["problem"] = _dumps(pdict)
    h5.attrs["discretization"] = _dumps(ddict)
    overlap = set(pdict) & set(ddict)
    assert not overlap, f"parameter names clash: {overlap}"
    for key, value in {**pdict, **ddict}.items():
        if value is None:
            continue
        if isinstance(value, dict):  # the gel's law: {"name": "gel", ...}, as JSON text
            value = _dumps(value)
        h5.attrs[key] = np.asarray(value) if isinstance(value, (list, tuple)) else value
    model = model_of(problem)
    if model.file_attrs is not None:  # what the discretisation resolves (the strip's tip_levels_resolved)
        for key, value in load(model.file_attrs)(problem, disc).items():
            h5.attrs[key] = value
    profile_normalisation, field_normalisation = model.normalisations()

    s = h5.create_group("scalars")
    for key in _SCALARS:
        s.create_dataset(key, data=float(getattr(result, key)))
    for key, kind in _OPTIONAL_SCALARS.items():
        if getattr(result, key, None) is not None:
            s.create_dataset(key, data=kind(getattr(result, key)))
    if result.g is not None:  # derived (Result.g); for readers of the file, not read back
        s.create_dataset("g", data=float(result.g))
    s.create_dataset("ndof", data=int(result.ndof))
    t = s.create_group("timings", track_order=True)
    for key, value in result.timings.items():
        t.create_dataset(key, data=float(value))
    s.attrs["flags"] = _dumps(list(result.flags))
    s.attrs["diagnostics"] = _dumps(result.diagnostics)

    j = h5.create_group("jintegral")
    j.create_dataset("radii", data=np.asarray(result.jintegral_radii, dtype=float))
    j.create_dataset("J_over_Je", data=np.asarray(result.J_domains, dtype=float))

    pr = h5.create_group("profiles")
    for key in (f.name for f in dataclasses.fields(Profiles)):
        if getattr(result.profiles, key) is None:
            continue
        d = pr.create_dataset(key, data=np.asarray(getattr(result.profiles, key)))
        d.attrs["normalisation"] = profile_normalisation.get(key, "")

    if getattr(result, "tipfields", None) is not None:
        _write_tipfields(h5.create_group("tipfields"), result.tipfields)
    front = getattr(result, "front", None)
    if front is not None:
        fr = h5.create_group("front")
        for key in ("x3", "J_over_Je", "layers"):
            fr.create_dataset(key, data=np.asarray(getattr(front, key), dtype=float))
        fr.attrs["memory_estimate_gib"] = float(front.memory_estimate_gib)
        for key in ("J_band", "J_band_error", "band_fraction"):  # the surface band (NaN: none)
            fr.attrs[key] = float(getattr(front, key))
        if front.KI_over_Ke is not None:  # K_I(x3) from the opening: NaN where unresolved
            for key in ("KI_over_Ke", "KI_error"):
                fr.create_dataset(key, data=np.asarray(getattr(front, key), dtype=float))
            fr.create_dataset("KI_resolved", data=np.asarray(front.KI_resolved, dtype=bool))
    if result.gel is not None:  # the finite-strain gel's outcome (GelOutcome): JSON of its fields
        h5.create_group("gel").attrs["outcome"] = _dumps(dataclasses.asdict(result.gel))
    f = result.fields
    if f is None:
        return
    g = h5.create_group("fields")
    g.create_dataset("points", data=np.asarray(f.points, dtype=float))
    g.create_dataset("triangles", data=np.asarray(f.triangles, dtype=np.int64))
    names = list(f.values)
    for key in names:
        if key in _FIELD_RESERVED:
            raise ValueError(f"field value name {key!r} clashes with a dataset of /fields")
        d = g.create_dataset(key, data=np.asarray(f.values[key]))
        d.attrs["normalisation"] = field_normalisation.get(key, "")
    g.attrs["values"] = _dumps(names)
    g.create_dataset("mesh_vol", data=np.void(bytes(f.mesh_vol)))
    coefficients, numbering = _vol_coefficients(result)
    d = g.create_dataset("coefficients", data=coefficients)
    d.attrs["numbering"] = numbering
    g.create_dataset("orders", data=np.asarray(f.orders, dtype=np.int64))


def write_result_group(group, result: Result, *, provenance_attrs: dict | None = None) -> None:
    """Write ``result`` into an open h5py file or group in the layout above.

    ``provenance_attrs`` replaces the provenance of this process (a sweep stores
    that of the worker which computed the result).  Used by :mod:`ngcrack.io.sweepstore`.
    """
    _write(group, result, provenance_attrs)


def read_result_group(group) -> Result:
    """Read a result written by :func:`write_result_group` from an open h5py group."""
    return _read(group)


_FITS = ("KI_opening", "T", "kappa", "mu_tip", "c1")


def _write_tipfields(g, tf) -> None:
    from ..analysis.tipfits import TIP_NORMALISATION

    tp = tf.parameters
    g.attrs["faces"] = tp.faces
    g.attrs["normalisation"] = _dumps(TIP_NORMALISATION)
    g.create_dataset("KI", data=float(tp.KI))
    g.create_dataset("KI_error", data=float(tp.KI_error))
    g.create_dataset("c1_from_4_8", data=float(tp.c1_from_4_8))
    g.attrs["T_method"] = tp.T_method
    for name in _FITS:
        fit = getattr(tp, name)
        if fit is None:
            continue
        sub = g.create_group(name)
        for key, value in dataclasses.asdict(fit).items():
            sub.create_dataset(key, data=value)
    for i, a in enumerate(tf.angular):
        sub = g.create_group(f"angular/{i}")
        sub.attrs["r"] = a.r
        sub.create_dataset("theta", data=np.asarray(a.theta))
        for part in ("values", "asymptotic"):
            for key, value in getattr(a, part).items():
                sub.create_dataset(f"{part}/{key}", data=np.asarray(value))
    if tf.axis is not None:
        sub = g.create_group("axis")
        for key, value in dataclasses.asdict(tf.axis).items():
            sub.create_dataset(key, data=np.asarray(value))


def _read_tipfields(g):
    from ..analysis.tipfields import AngularFields, AxisFields, TipFields
    from ..analysis.tipfits import Fit, TipParameters

    fits: dict[str, Any] = {name: (Fit(**{k: g[name][k][()].item() for k in g[name]}) if name in g else None)
                            for name in _FITS}
    extra: dict[str, Any] = {}  # written since the error bars (files before them load unchanged)
    if "KI_error" in g:
        extra["KI_error"] = float(g["KI_error"][()])
    if "T_method" in g.attrs:
        extra["T_method"] = _attr_str(g.attrs["T_method"])
    tp = TipParameters(faces=_attr_str(g.attrs["faces"]), KI=float(g["KI"][()]),
                       c1_from_4_8=float(g["c1_from_4_8"][()]), **fits, **extra)
    angular = []
    if "angular" in g:
        for key in sorted(g["angular"], key=int):
            a = g["angular"][key]
            angular.append(AngularFields(r=float(a.attrs["r"]), theta=a["theta"][()],
                                         values={k: a["values"][k][()] for k in a["values"]},
                                         asymptotic={k: a["asymptotic"][k][()] for k in a["asymptotic"]}))
    axis = AxisFields(**{k: g["axis"][k][()] for k in g["axis"]}) if "axis" in g else None
    return TipFields(parameters=tp, angular=angular, axis=axis)


def save_result(path, result: Result) -> Path:
    """Write ``result`` to the HDF5 file ``path`` atomically; returns the path.

    The live solution (``result.solution``), when present, is used to store the
    coefficients in the numbering of the stored mesh (see the module docstring);
    it is not written itself.
    """
    with hdf5_written_atomically(path) as h5:
        _write(h5, result)
    return Path(path)


@contextlib.contextmanager
def hdf5_written_atomically(path):
    """An open, new h5py.File that becomes ``path`` only when the block ends without an
    error: written to a temporary file beside it, fsynced, given the mode a new file gets
    (0o666 less the umask), renamed over ``path``; removed on any error (Ctrl-C included)."""
    import h5py

    path = Path(path)
    directory = check_folder(path)
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        with h5py.File(tmp, "w") as h5:
            yield h5
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.chmod(tmp, new_file_mode())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def new_file_mode() -> int:
    """The mode a newly created file gets here: 0o666 less the process's umask."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


# -- reading -------------------------------------------------------------------------
def _open(path):
    return open_checked(path, FORMAT, FORMAT_VERSION, "ngcrack result file")


def open_checked(path, fmt: str, max_version: int, what: str):
    """Open ``path`` read-only as an HDF5 file whose root says ``format = fmt`` and a
    ``format_version`` in [1, max_version]; ``ValueError`` naming the file otherwise
    (``what`` names the kind of file in the message)."""
    import h5py

    try:
        h5 = h5py.File(path, "r")
    except FileNotFoundError:
        raise
    except (OSError, ValueError) as exc:
        raise ValueError(f"{path}: not a readable {what} "
                         f"(truncated, damaged or not HDF5: {exc})") from None
    found = _attr_str(h5.attrs.get("format", ""))
    if found != fmt:
        h5.close()
        raise ValueError(f"{path}: not an {what} (root attribute format = {found!r}, "
                         f"expected {fmt!r})")
    version = int(h5.attrs.get("format_version", -1))
    if not 1 <= version <= max_version:
        h5.close()
        raise ValueError(f"{path}: {what} format_version {version} is not supported "
                         f"(this ngcrack reads 1 to {max_version})")
    return h5


def _read(h5) -> Result:
    pdict = json.loads(_attr_str(h5.attrs["problem"]))
    model = get(pdict.pop("model", "strip"))  # ValueError for a model not in the table
    problem = model.problem_class()(**pdict)
    disc = model.discretization_from_dict(json.loads(_attr_str(h5.attrs["discretization"])))

    s = h5["scalars"]
    scalars: dict[str, Any] = {key: float(s[key][()]) for key in _SCALARS}
    scalars.update({key: kind(s[key][()]) for key, kind in _OPTIONAL_SCALARS.items() if key in s})
    timings = {key: float(s["timings"][key][()]) for key in s["timings"]}  # creation order
    j = h5["jintegral"]
    pr = h5["profiles"]
    profiles = Profiles(**{f.name: pr[f.name][()] for f in dataclasses.fields(Profiles) if f.name in pr})

    fields = None
    if "fields" in h5:
        g = h5["fields"]
        names = json.loads(_attr_str(g.attrs["values"]))
        fields = FieldSnapshot(points=g["points"][()], triangles=g["triangles"][()],
                               values={key: g[key][()] for key in names},
                               mesh_vol=g["mesh_vol"][()].tobytes(),
                               coefficients=g["coefficients"][()],
                               orders=tuple(int(o) for o in g["orders"][()]))
    tipfields = _read_tipfields(h5["tipfields"]) if "tipfields" in h5 else None
    front = None
    if "front" in h5:
        fr = h5["front"]
        ki = {key: fr[key][()] for key in ("KI_over_Ke", "KI_error", "KI_resolved") if key in fr}
        ki.update({key: float(fr.attrs[key]) for key in ("J_band", "J_band_error", "band_fraction")
                   if key in fr.attrs})
        front = SheetFront(x3=fr["x3"][()], J_over_Je=fr["J_over_Je"][()], layers=fr["layers"][()],
                           memory_estimate_gib=float(fr.attrs["memory_estimate_gib"]), **ki)
    gel = GelOutcome(**json.loads(_attr_str(h5["gel"].attrs["outcome"]))) if "gel" in h5 else None
    return Result(front=front, gel=gel, problem=problem, discretization=disc, J_domains=j["J_over_Je"][()],
                  jintegral_radii=tuple(float(r) for r in j["radii"][()]),
                  ndof=int(s["ndof"][()]), timings=timings, profiles=profiles, fields=fields,
                  tipfields=tipfields,
                  diagnostics=json.loads(_attr_str(s.attrs["diagnostics"])),
                  flags=list(json.loads(_attr_str(s.attrs["flags"]))), **scalars)


def load_result(path) -> Result:
    """Read a file written by :func:`save_result` (``solution`` is ``None``).

    Raises ``FileNotFoundError`` for a missing file and ``ValueError`` naming the
    file for anything that is not a complete ngcrack result file.
    """
    from ..validation import check_path

    check_path("path", path)
    h5 = _open(path)
    try:
        return _read(h5)
    except (KeyError, ValueError, TypeError, OSError, json.JSONDecodeError) as exc:
        raise ValueError(f"{path}: incomplete or damaged ngcrack result file ({exc})") from None
    finally:
        h5.close()


def restore_solution(path_or_result, *, check: bool = True) -> dict:
    """Rebuild the NGSolve solution of a stored result.

    ``path_or_result`` is a result file or a :class:`Result` with a field snapshot.
    Returns ``{"mesh", "gfu", "law", "space"}`` like ``result.solution``: the mesh
    read from the stored .vol file and the GridFunction on
    H1(p+1) x H1(p+1) x H1(p) (no Dirichlet boundaries) with the stored
    coefficients.  With ``check`` the restored u1, u2, mu, c and stresses are
    compared with the stored vertex values; a mismatch (coefficients in another
    dof numbering) raises ``ValueError``.
    """
    import ngsolve as ngs

    from ..fem.sampling import derived_fields
    from ..physics.law import plane_law

    source = path_or_result
    result = path_or_result if isinstance(path_or_result, Result) else load_result(path_or_result)
    f = result.fields
    if f is None or not f.mesh_vol or len(f.coefficients) == 0:
        raise ValueError(f"{_name(source)}: no field snapshot with mesh and coefficients to restore "
                         "(solve with snapshot=True)")
    mesh = _read_vol(f.mesh_vol)
    space = _space(mesh, f.orders)
    live = _live(result)
    if live is not None:
        coefficients = _renumber(live["gfu"], live["mesh"], mesh, space)
    else:
        coefficients = np.asarray(f.coefficients, dtype=float)
    if len(coefficients) != space.ndof:
        raise ValueError(f"{_name(source)}: {len(coefficients)} stored coefficients for a space "
                         f"of {space.ndof} dofs")
    gfu = ngs.GridFunction(space)
    gfu.vec.FV().NumPy()[:] = coefficients
    law = plane_law(result.problem.poisson_ratio, result.problem.condition)
    if check:
        cfs = derived_fields(law, gfu.components)
        vertex, mp = _points_at_vertices(mesh, np.asarray(f.points))
        if len(np.unique(vertex)) < len(f.points):
            raise ValueError(f"{_name(source)}: the stored vertices are not those of the stored mesh")
        eps = field_scale(result.problem)
        for key, cf in cfs.items():
            if key not in f.values:
                continue
            stored = np.asarray(f.values[key])
            misfit = np.abs(cf(mp).ravel() / eps - stored[vertex])
            closest = np.full(len(stored), np.inf)  # per vertex, over the elements around it
            np.minimum.at(closest, vertex, misfit)  # NaN stays NaN
            scale = max(float(np.abs(stored).max()), 1.0)
            err = float(closest.max())
            if not math.isfinite(err) or err > 1e-7 * scale:
                raise ValueError(f"{_name(source)}: the restored solution does not reproduce the "
                                 f"stored vertex values of {key} (max difference {err:.2e}); "
                                 "the coefficients are not in the numbering of the stored mesh")
    return {"mesh": mesh, "gfu": gfu, "law": law, "space": space}


def _name(source) -> str:
    return "result" if isinstance(source, Result) else str(source)
