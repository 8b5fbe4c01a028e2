"""The store of a sweep: one HDF5 file, one writer, no finished point lost to a kill.

Three files per store ``FILE.h5``:

``FILE.h5``
    The consolidated store, HDF5 (``format = "ngcrack-sweep"``, ``format_version = 1``)::

        /                 format, format_version, created, updated (UTC, ISO 8601)
        /points           one group per point, named by its key, in commit order
        /points/KEY       attributes key, status ("ok" | "failed"), computations (how
                          often the point was solved and committed), error (failed
                          points), problem and discretization (JSON), provenance (JSON:
                          ngcrack, ngsolve and netgen versions, git commit, created,
                          host, Python, platform, of the process that solved it);
                          an "ok" point also holds the layout of a result file
                          (:mod:`ngcrack.store`) without /fields.

    It is only ever replaced whole: written to a temporary file beside it, fsynced,
    then ``os.replace``-d.  A reader therefore always sees a complete file.
``FILE.h5.journal``
    Points committed since the last consolidation, one JSON object per line.  A
    point is committed by appending its line with a single ``write`` and an
    ``fsync``; a kill during the write leaves at most an incomplete last line,
    which readers ignore and the next writer cuts off.
``FILE.h5.lock``
    The writer's lock (``fcntl.flock``, exclusive, non-blocking) and its pid.  It is
    left in place: removing a lock file races with a process about to lock it.

A writer (:class:`SweepStore`) consolidates the journal into ``FILE.h5`` when it
opens the store, every ``consolidate_every`` seconds and when it closes, then
replaces the journal by an empty one.  A kill between the two steps leaves
points in both; a point carries its own ``computations`` count, so folding it in
again is idempotent.  :func:`read_records` reads the journal *before* the HDF5
file and lets the journal win, which gives every committed point whatever the
writer does meanwhile.

Points are keyed by :func:`point_key`: a hash of the problem and discretisation
parameters (the ngcrack version is provenance, not part of the key).
"""

from __future__ import annotations

import contextlib
import dataclasses
import datetime as _dt
import errno
import fcntl
import hashlib
import json
import os
import shutil
import signal
import socket
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .provenance import provenance
from .result import Profiles, Result
from .store import (DISCRETIZATIONS, PROBLEMS, _attr_str, _dumps, _jsonable, open_checked,
                    read_result_group, write_result_group)

__all__ = ["FORMAT", "FORMAT_VERSION", "PointRecord", "SweepStore", "StoreLockedError",
           "discretization_class", "point_key", "point_provenance", "read_records"]

FORMAT = "ngcrack-sweep"
FORMAT_VERSION = 1
STATUSES = ("ok", "failed")


class StoreLockedError(RuntimeError):
    """Another process holds the store's writer lock."""


def point_key(problem, discretization) -> str:
    """Stable key of a point: a SHA-256 of its problem and discretisation parameters.

    Parameters that are ``None`` (a feature switched off: no cohesive zone, tip
    levels chosen from the problem) are left out, so that adding such a parameter
    to a dataclass does not change the keys of the points already stored.
    Floats enter through ``repr``, which is exact.
    """
    def present(d):
        return {k: v for k, v in d.items() if v is not None}

    text = _dumps({"problem": present(problem.to_dict()),
                   "discretization": present(discretization.to_dict())})
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def point_provenance() -> dict[str, str]:
    """Provenance of a point, taken in the process that solves it: that of a result
    file (:func:`ngcrack.provenance.provenance`) and the host name."""
    return {**provenance(), "host": socket.gethostname()}


@dataclass
class PointRecord:
    """One point of a sweep as stored: its inputs, a result or an error, provenance."""

    key: str
    status: str
    problem: object
    discretization: object
    provenance: dict = field(default_factory=dict)
    computations: int = 1
    result: Result | None = None
    error: str | None = None

    def __post_init__(self):
        if self.status not in STATUSES:
            raise ValueError(f"status = {self.status!r} is not one of {STATUSES}")
        if (self.status == "ok") != (self.result is not None):
            raise ValueError("an 'ok' point has a result and a 'failed' one has none")


# -- records <-> JSON (journal) and HDF5 (store) ------------------------------------------
def discretization_class(model: str):
    """The discretisation dataclass of a model (``Discretization`` for the strip,
    ``TipDiscretization`` for the crack-tip model), from :data:`ngcrack.store.DISCRETIZATIONS`."""
    if model not in DISCRETIZATIONS:
        raise ValueError(f"unknown model {model!r}")
    return DISCRETIZATIONS[model]


def _problem_from_dict(d: dict):
    d = dict(d)
    model = d.pop("model", "strip")
    if model not in PROBLEMS:
        raise ValueError(f"unknown model {model!r}")
    return PROBLEMS[model](**d)


_NOT_IN_JOURNAL = ("problem", "discretization", "fields", "solution")


def _result_to_dict(r: Result) -> dict:
    """Every field of a :class:`Result` but the inputs, the snapshot and the live solution
    (sweeps keep no field snapshots); generic, so new result fields are journalled too."""
    out = {f.name: getattr(r, f.name) for f in dataclasses.fields(Result)
           if f.name not in _NOT_IN_JOURNAL}
    out["profiles"] = {f.name: getattr(r.profiles, f.name) for f in dataclasses.fields(Profiles)}
    return out


def _result_from_dict(d: dict, problem, disc) -> Result:
    names = {f.name for f in dataclasses.fields(Result)} - set(_NOT_IN_JOURNAL)
    kwargs = {k: v for k, v in d.items() if k in names}
    kwargs["J_domains"] = np.asarray(d["J_domains"], dtype=float)
    kwargs["jintegral_radii"] = tuple(float(r) for r in d["jintegral_radii"])
    kwargs["timings"] = {k: float(v) for k, v in d["timings"].items()}
    kwargs["profiles"] = Profiles(**{k: None if v is None else np.asarray(v, dtype=float)
                                     for k, v in d["profiles"].items()})
    return Result(problem=problem, discretization=disc, fields=None, **kwargs)


def _record_to_line(rec: PointRecord) -> bytes:
    obj = {"format": FORMAT, "key": rec.key, "status": rec.status,
           "problem": rec.problem.to_dict(), "discretization": rec.discretization.to_dict(),
           "provenance": rec.provenance, "computations": rec.computations, "error": rec.error,
           "result": None if rec.result is None else _result_to_dict(rec.result)}
    # json writes NaN/Infinity (not strict JSON, read back by json.loads): a journal is internal
    text = json.dumps(_jsonable(obj), sort_keys=True, separators=(",", ":"))
    if "\n" in text:  # json.dumps escapes newlines in strings; this guards the line format
        raise ValueError("a journal line must not contain a newline")
    return (text + "\n").encode()


def _record_from_line(line: bytes) -> PointRecord:
    obj = json.loads(line)
    if obj.get("format") != FORMAT:
        raise ValueError(f"not an ngcrack sweep journal line (format = {obj.get('format')!r})")
    problem = _problem_from_dict(obj["problem"])
    disc = discretization_class(problem.model)(**obj["discretization"])
    result = None if obj["result"] is None else _result_from_dict(obj["result"], problem, disc)
    return PointRecord(key=obj["key"], status=obj["status"], problem=problem,
                       discretization=disc, provenance=obj["provenance"],
                       computations=int(obj["computations"]), result=result, error=obj["error"])


def _write_record(group, rec: PointRecord) -> None:
    if rec.result is not None:
        write_result_group(group, rec.result, provenance_attrs=rec.provenance)
    else:
        for key, value in rec.provenance.items():
            group.attrs[key] = value
        group.attrs["problem"] = _dumps(rec.problem.to_dict())
        group.attrs["discretization"] = _dumps(rec.discretization.to_dict())
    group.attrs["key"] = rec.key
    group.attrs["status"] = rec.status
    group.attrs["computations"] = rec.computations
    group.attrs["provenance"] = _dumps(rec.provenance)
    if rec.error is not None:
        group.attrs["error"] = rec.error


def _read_record(group) -> PointRecord:
    status = _attr_str(group.attrs["status"])
    error = _attr_str(group.attrs["error"]) if "error" in group.attrs else None
    common = {"key": _attr_str(group.attrs["key"]), "status": status, "error": error,
              "computations": int(group.attrs["computations"]),
              "provenance": json.loads(_attr_str(group.attrs["provenance"]))}
    if status == "ok":
        result = read_result_group(group)
        return PointRecord(problem=result.problem, discretization=result.discretization,
                           result=result, **common)
    problem = _problem_from_dict(json.loads(_attr_str(group.attrs["problem"])))
    disc = discretization_class(problem.model)(**json.loads(_attr_str(group.attrs["discretization"])))
    return PointRecord(problem=problem, discretization=disc, **common)


# -- reading ---------------------------------------------------------------------------
def _journal_path(path: Path) -> Path:
    return path.with_name(path.name + ".journal")


def _lock_path(path: Path) -> Path:
    return path.with_name(path.name + ".lock")


def _read_journal(path: Path) -> list[PointRecord]:
    """Complete lines of the journal; an incomplete last line (a kill mid-write) is ignored."""
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        return []
    lines = data.split(b"\n")[:-1]  # the piece after the last newline is incomplete or empty
    records = []
    for number, line in enumerate(lines, 1):
        try:
            records.append(_record_from_line(line))
        except (ValueError, KeyError, TypeError) as exc:
            raise ValueError(f"{path}, line {number}: damaged sweep journal ({exc})") from None
    return records


def _open_h5(path: Path):
    return open_checked(path, FORMAT, FORMAT_VERSION, "ngcrack sweep store")


def _read_h5(path: Path, *, index_only: bool = False) -> dict:
    """``{key: PointRecord}`` (or ``{key: (status, computations)}`` with ``index_only``)."""
    try:
        h5 = _open_h5(path)
    except FileNotFoundError:
        return {}
    try:
        out = {}
        for key, group in h5["points"].items():
            if index_only:
                out[key] = (_attr_str(group.attrs["status"]), int(group.attrs["computations"]))
            else:
                out[key] = _read_record(group)
        return out
    except (KeyError, ValueError, TypeError, OSError, json.JSONDecodeError) as exc:
        raise ValueError(f"{path}: incomplete or damaged ngcrack sweep store ({exc})") from None
    finally:
        h5.close()


def read_records(path) -> dict[str, PointRecord]:
    """Every committed point of the store ``path``: ``{key: PointRecord}``, in commit order.

    Needs no lock and may run while a sweep writes the store.  Raises
    ``FileNotFoundError`` when neither the store nor its journal exists and
    ``ValueError`` naming the file for a file that is not an ngcrack sweep store.
    """
    from .validation import check_path

    check_path("path", path)
    path = Path(path)
    journal = _read_journal(_journal_path(path))  # first: see the module docstring
    if not path.exists() and not _journal_path(path).exists():
        raise FileNotFoundError(f"{path}: no such sweep store")
    records = _read_h5(path)
    for rec in journal:
        records.pop(rec.key, None)
        records[rec.key] = rec
    return records


# -- writing ---------------------------------------------------------------------------
def _fsync_dir(directory: Path) -> None:
    with contextlib.suppress(OSError):
        fd = os.open(directory, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _now() -> str:
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


@contextlib.contextmanager
def _sigint_deferred():
    """Hold back SIGINT (Ctrl-C) while a commit runs; raise it afterwards.

    Only possible in the main thread; elsewhere the commit runs unprotected (it is
    safe against interruption anyway, this only avoids half-done bookkeeping)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: caught.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        if caught:
            signal.raise_signal(signal.SIGINT)


class SweepStore:
    """The writer of a sweep store (see the module docstring for the files).

    Opening takes the writer lock (``StoreLockedError`` naming the file and the
    holder's pid when another process has it), cuts off an incomplete last journal
    line and folds the journal into the HDF5 file.  Use as a context manager or
    call :meth:`close`.

    Parameters
    ----------
    path
        The store ``FILE.h5``; created on the first consolidation if missing.
    consolidate_every
        Seconds between consolidations of the journal into the HDF5 file while
        points are committed (0: after every point).  A point is durable as soon
        as :meth:`commit` returns, whatever this is.
    """

    def __init__(self, path, *, consolidate_every: float = 30.0):
        from .validation import check, check_path

        check_path("path", path)
        check("consolidate_every", consolidate_every)
        self.path = Path(path)
        self.journal_path = _journal_path(self.path)
        self.lock_path = _lock_path(self.path)
        self.consolidate_every = float(consolidate_every)
        self._lock_fd = None
        self._journal_fd = None
        self._pending: dict[str, PointRecord] = {}
        self._index: dict[str, tuple[str, int]] = {}
        self._lock()
        try:
            self._remove_stale_temporaries()
            self._index = _read_h5(self.path, index_only=True)
            self._repair_journal()
            for rec in _read_journal(self.journal_path):
                self._pending[rec.key] = rec
                self._index[rec.key] = (rec.status, rec.computations)
            self._open_journal()
            self._last = time.monotonic()
            if self._pending or not self.path.exists():
                self.consolidate(force=True)
        except BaseException:
            self._release()
            raise

    # lock ------------------------------------------------------------------------
    def _lock(self) -> None:
        fd = os.open(self.lock_path, os.O_RDWR | os.O_CREAT, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            if exc.errno not in (errno.EAGAIN, errno.EACCES, errno.EWOULDBLOCK):
                os.close(fd)
                raise
            holder = os.pread(fd, 200, 0).decode(errors="replace").split()
            os.close(fd)
            pid = holder[0] if holder else "unknown"
            host = f" on {holder[1]}" if len(holder) > 1 else ""
            raise StoreLockedError(
                f"{self.path} is being written by another sweep (pid {pid}{host}, lock "
                f"{self.lock_path}); wait for it to finish or stop it") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()} {socket.gethostname()}\n".encode(), 0)
        self._lock_fd = fd

    def _release(self) -> None:
        if self._journal_fd is not None:
            os.close(self._journal_fd)
            self._journal_fd = None
        if self._lock_fd is not None:
            with contextlib.suppress(OSError):
                os.ftruncate(self._lock_fd, 0)
            os.close(self._lock_fd)  # closing the descriptor releases the flock
            self._lock_fd = None

    # files -----------------------------------------------------------------------
    def _temporary(self, suffix: str) -> str:
        fd, tmp = tempfile.mkstemp(dir=self.path.parent, prefix=f".{self.path.name}.",
                                   suffix=suffix)
        os.close(fd)
        return tmp

    def _remove_stale_temporaries(self) -> None:
        # left by a writer killed mid-consolidation; ours to remove, we hold the lock
        for suffix in (".sweep-tmp", ".journal-tmp"):
            for tmp in self.path.parent.glob(f".{self.path.name}.*{suffix}"):
                with contextlib.suppress(FileNotFoundError):
                    tmp.unlink()

    def _repair_journal(self) -> None:
        """Cut an incomplete last line (a writer killed mid-append)."""
        try:
            data = self.journal_path.read_bytes()
        except FileNotFoundError:
            return
        if data and not data.endswith(b"\n"):
            with open(self.journal_path, "rb+") as fh:
                fh.truncate(data.rfind(b"\n") + 1)
                os.fsync(fh.fileno())

    def _open_journal(self) -> None:
        self._journal_fd = os.open(self.journal_path, os.O_WRONLY | os.O_APPEND | os.O_CREAT,
                                   0o666 & ~_umask())

    # API -------------------------------------------------------------------------
    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    @property
    def closed(self) -> bool:
        return self._lock_fd is None

    def __contains__(self, key) -> bool:
        return key in self._index

    def __len__(self) -> int:
        return len(self._index)

    def status(self, key: str) -> str | None:
        """``"ok"``, ``"failed"`` or ``None`` (not in the store)."""
        entry = self._index.get(key)
        return None if entry is None else entry[0]

    def computations(self, key: str) -> int:
        """How often the point ``key`` was solved and committed (0: never)."""
        entry = self._index.get(key)
        return 0 if entry is None else entry[1]

    def commit(self, record: PointRecord) -> None:
        """Make ``record`` durable: one journal line, written and fsynced.

        When this returns, the point survives a kill of this process at any moment.
        """
        if self.closed:
            raise ValueError(f"{self.path}: the store is closed")
        line = _record_to_line(record)
        with _sigint_deferred():
            written = os.write(self._journal_fd, line)
            if written != len(line):  # a short write to a regular file: disk full
                raise OSError(f"{self.journal_path}: short write ({written} of {len(line)} bytes)")
            os.fsync(self._journal_fd)
            self._pending[record.key] = record
            self._index[record.key] = (record.status, record.computations)
        if time.monotonic() - self._last >= self.consolidate_every:
            self.consolidate()

    def consolidate(self, *, force: bool = False) -> None:
        """Fold the journal into the HDF5 file (atomically replaced), then empty it."""
        import h5py

        if self.closed:
            raise ValueError(f"{self.path}: the store is closed")
        if not self._pending and not force:
            return
        with _sigint_deferred():
            tmp = self._temporary(".sweep-tmp")
            try:
                if self.path.exists():
                    _open_h5(self.path).close()  # refuse to build on a file that is not a store
                    shutil.copyfile(self.path, tmp)
                    mode = "r+"
                else:
                    mode = "w"
                with h5py.File(tmp, mode) as h5:
                    if mode == "w":
                        h5.attrs["format"] = FORMAT
                        h5.attrs["format_version"] = FORMAT_VERSION
                        h5.attrs["created"] = _now()
                        h5.create_group("points", track_order=True)
                    h5.attrs["updated"] = _now()
                    points = h5["points"]
                    for rec in self._pending.values():
                        if rec.key in points:
                            del points[rec.key]
                        _write_record(points.create_group(rec.key), rec)
                with open(tmp, "rb+") as fh:
                    os.fsync(fh.fileno())
                os.chmod(tmp, 0o666 & ~_umask())
                os.replace(tmp, self.path)
            except BaseException:
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(tmp)
                raise
            _fsync_dir(self.path.parent)
            # the HDF5 file now holds every pending point: start an empty journal
            empty = self._temporary(".journal-tmp")
            os.chmod(empty, 0o666 & ~_umask())
            os.replace(empty, self.journal_path)
            os.close(self._journal_fd)
            self._open_journal()
            _fsync_dir(self.path.parent)
            self._pending.clear()
            self._last = time.monotonic()

    def close(self) -> None:
        """Consolidate and release the lock (idempotent)."""
        if self.closed:
            return
        try:
            self.consolidate()
        finally:
            self._release()
