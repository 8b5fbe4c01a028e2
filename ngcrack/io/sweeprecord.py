"""A point of a sweep as a store keeps it: :class:`PointRecord`, its key and provenance, and
its encodings (a row of the SQLite store, a group of the HDF5 export).  The store itself is
:mod:`ngcrack.io.sweepstore`."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import socket
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..models.registry import get, model_of
from ..result import GelOutcome, Profiles, Result, SheetFront
from .provenance import provenance
from .results import attr_str, json_dumps, jsonable, read_result_group, write_result_group

if TYPE_CHECKING:  # the models' classes, loaded by the table of models when a record needs one
    from ..inputs.discretization import Discretization
    from ..inputs.gel import GelDiscretization
    from ..inputs.sheet import SheetDiscretization, SheetProblem
    from ..inputs.strip import StripProblem
    from ..inputs.tip import TipDiscretization, TipProblem

__all__ = ["FORMAT", "STATUSES", "PointRecord", "RowDecoder", "discretization_class",
           "point_key", "resolved_key_settings", "point_provenance", "problem_from_dict",
           "read_hdf5_record", "record_to_row", "result_from_row", "write_hdf5_record"]

FORMAT = "ngcrack-sweep"
"""The ``format`` of a sweep store, in SQLite (its ``meta`` table) and in HDF5 (root attribute)."""
STATUSES = ("ok", "failed")


def point_key(problem, discretization) -> str:
    """Stable key of a point: a SHA-256 of its problem and discretisation parameters.

    Parameters that are ``None`` (a feature switched off: no cohesive zone, tip
    levels chosen from the problem) are left out, so that adding such a parameter
    to a dataclass does not change the keys of the points already stored.
    Floats enter through ``repr``, which is exact.
    """
    return _key(problem, discretization, resolved_key_settings(problem, discretization))


def _key(problem, discretization, resolved: dict) -> str:
    def present(d):
        return {k: v for k, v in d.items() if v is not None}

    settings = present(discretization.to_dict()) | resolved
    text = json_dumps({"problem": present(problem.to_dict()), "discretization": settings})
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def resolved_key_settings(problem, discretization) -> dict:
    """What a discretisation's defaults resolve to, where a default came to change the mesh after
    points were stored under keys without it: part of the key, so that a point on the new mesh
    has a key of its own.  Each entry is the value an explicit setting of the same mesh gives, so
    the two share the key:

    - ``tip_patch``: the default circle of ``TIP_PATCH`` h around the tip with a cohesive zone
      where l_ss > h (Pe < 1), for the strip and the sheet; points stored on the mesh without
      it, whose J*_tip was up to 3e-3 off at order 2 (benchmarks/tip_patch.py, sheet_zone.py
      --part patch), keep their own keys (docs/notes/sweeps.md, "The tip patch in the key")."""
    if not model_of(problem).key_tip_patch or getattr(discretization, "tip_patch", None) is not None \
            or getattr(problem, "law", None) is not None:  # the gel strip has no tip patch
        return {}
    plane = discretization.plane()  # the 2D strip mesh's settings (the strip's: its own)
    radius = plane.resolved_tip_patch(problem.diffusion_length, problem.zone)
    return {} if radius is None else {"tip_patch": radius}


def point_provenance() -> dict[str, str]:
    """Provenance of a point, taken in the process that solves it: that of a result
    file (:func:`ngcrack.io.provenance.provenance`) and the host name."""
    return {**provenance(), "host": socket.gethostname()}


@dataclass
class PointRecord:
    """One point of a sweep as stored: its inputs, a result or an error, provenance."""

    key: str
    status: str
    problem: StripProblem | TipProblem | SheetProblem
    discretization: Discretization | TipDiscretization | SheetDiscretization | GelDiscretization
    provenance: dict = field(default_factory=dict)
    computations: int = 1
    result: Result | None = None
    error: str | None = None

    def __post_init__(self):
        if self.status not in STATUSES:
            raise ValueError(f"status = {self.status!r} is not one of {STATUSES}")
        if (self.status == "ok") != (self.result is not None):
            raise ValueError("an 'ok' point has a result and a 'failed' one has none")


def discretization_class(model: str):
    """The discretisation dataclass of a model (``Discretization`` for the strip,
    ``TipDiscretization`` for the crack-tip model, ...), from the table of models
    (:mod:`ngcrack.models.registry`); ``ValueError`` for a model not in it."""
    return get(model).discretization_class()


def problem_from_dict(d: dict):
    """The problem of ``problem.to_dict()``."""
    d = dict(d)
    return get(d.pop("model", "strip")).problem_class()(**d)


# -- rows of the SQLite store -----------------------------------------------------------
_NOT_IN_ROW = ("problem", "discretization", "fields", "solution", "profiles", "tipfields")
_PROFILES = tuple(f.name for f in dataclasses.fields(Profiles))


def record_to_row(rec: PointRecord, committed: str) -> tuple:
    """The row of ``rec`` in the columns of the SQLite store (:mod:`ngcrack.io.sweepstore`)."""
    result = blob = None
    if rec.result is not None:
        r = rec.result
        if getattr(r, "tipfields", None) is not None:
            raise ValueError(f"point {rec.key}: a sweep store keeps no crack-tip fields "
                             "(Result.tipfields); save the result with ngcrack.save_result")
        fields = {f.name: getattr(r, f.name) for f in dataclasses.fields(Result)
                  if f.name not in _NOT_IN_ROW}  # generic: new result fields are stored too
        if r.front is not None:  # the 3D sheet's J*(x3): a dict of numbers and lists
            fields["front"] = dataclasses.asdict(r.front)
        if r.gel is not None:  # the finite-strain gel's outcome: numbers and lists
            fields["gel"] = dataclasses.asdict(r.gel)
        given = {name: getattr(r.profiles, name) for name in _PROFILES}
        arrays = {k: None if v is None else np.ascontiguousarray(v, dtype="<f8").ravel()
                  for k, v in given.items()}
        # [name, length] pairs in the order of the blob (JSON objects get their keys sorted)
        fields["profile_lengths"] = [[k, None if v is None else len(v)] for k, v in arrays.items()]
        # json writes NaN/Infinity (not strict JSON, read back by json.loads): the row is internal
        result = json.dumps(jsonable(fields), sort_keys=True, separators=(",", ":"))
        blob = b"".join(v.tobytes() for v in arrays.values() if v is not None)
    return (rec.key, rec.status, int(rec.computations), committed, json_dumps(rec.problem.to_dict()),
            json_dumps(rec.discretization.to_dict()), json_dumps(rec.provenance), rec.error,
            result, blob)


def result_from_row(d: dict, blob, problem, disc) -> Result:
    """The :class:`Result` of a row's ``result`` (JSON, decoded) and ``profiles`` (bytes or
    ``None``: then ``result.profiles`` is ``None``)."""
    names = {f.name for f in dataclasses.fields(Result)} - set(_NOT_IN_ROW)
    kwargs = {k: v for k, v in d.items() if k in names}
    kwargs["J_domains"] = np.asarray(d["J_domains"], dtype=float)
    kwargs["jintegral_radii"] = tuple(float(r) for r in d["jintegral_radii"])
    kwargs["timings"] = {k: float(v) for k, v in d["timings"].items()}
    if kwargs.get("front") is not None:
        front = kwargs["front"]
        kwargs["front"] = SheetFront(x3=np.asarray(front["x3"], dtype=float),
                                     J_over_Je=np.asarray(front["J_over_Je"], dtype=float),
                                     layers=np.asarray(front["layers"], dtype=float),
                                     memory_estimate_gib=float(front["memory_estimate_gib"]))
    if kwargs.get("gel") is not None:
        kwargs["gel"] = GelOutcome(**kwargs["gel"])
    profiles = None
    if blob is not None:
        data = np.frombuffer(blob, dtype="<f8")
        arrays: dict[str, Any] = {}
        start = 0
        for name, n in d["profile_lengths"]:
            if n is not None:
                arrays[name], start = data[start:start + n].astype(float), start + n
            else:
                arrays[name] = None
        if start != len(data):
            raise ValueError(f"{len(data)} profile values for {start}")
        profiles = Profiles(**arrays)
    return Result(problem=problem, discretization=disc, fields=None, profiles=profiles, **kwargs)


class RowDecoder:
    """Rows to records; problems and discretisations (frozen) are built once per text."""

    def __init__(self):
        self._problems, self._discs = {}, {}

    def _problem(self, text):
        if text not in self._problems:
            self._problems[text] = problem_from_dict(json.loads(text))
        return self._problems[text]

    def _disc(self, model, text):
        if (model, text) not in self._discs:
            self._discs[model, text] = get(model).discretization_from_dict(json.loads(text))
        return self._discs[model, text]

    def __call__(self, row) -> PointRecord:
        key, status, computations, problem, disc, prov, error, result, blob = row
        problem = self._problem(problem)
        disc = self._disc(problem.model, disc)
        res = None if result is None else result_from_row(json.loads(result), blob, problem, disc)
        return PointRecord(key=key, status=status, problem=problem, discretization=disc,
                           provenance=json.loads(prov), computations=int(computations),
                           result=res, error=error)


# -- the HDF5 layout of an export ------------------------------------------------------
def write_hdf5_record(group, rec: PointRecord) -> None:
    """``rec`` into the h5py group ``/points/KEY`` of the HDF5 layout (:mod:`ngcrack.io.sweepstore`)."""
    if rec.result is not None:
        write_result_group(group, rec.result, provenance_attrs=rec.provenance)
    else:
        for key, value in rec.provenance.items():
            group.attrs[key] = value
        group.attrs["problem"] = json_dumps(rec.problem.to_dict())
        group.attrs["discretization"] = json_dumps(rec.discretization.to_dict())
    group.attrs["key"] = rec.key
    group.attrs["status"] = rec.status
    group.attrs["computations"] = rec.computations
    group.attrs["provenance"] = json_dumps(rec.provenance)
    if rec.error is not None:
        group.attrs["error"] = rec.error


def read_hdf5_record(group) -> PointRecord:
    """The record of an h5py group written by :func:`write_hdf5_record` (an export; the stores'
    readers read SQLite only)."""
    status = attr_str(group.attrs["status"])
    error = attr_str(group.attrs["error"]) if "error" in group.attrs else None
    common = {"key": attr_str(group.attrs["key"]), "status": status, "error": error,
              "computations": int(group.attrs["computations"]),
              "provenance": json.loads(attr_str(group.attrs["provenance"]))}
    if status == "ok":
        result = read_result_group(group)
        return PointRecord(problem=result.problem, discretization=result.discretization,
                           result=result, **common)
    problem = problem_from_dict(json.loads(attr_str(group.attrs["problem"])))
    disc = get(problem.model).discretization_from_dict(json.loads(attr_str(group.attrs["discretization"])))
    return PointRecord(problem=problem, discretization=disc, **common)
