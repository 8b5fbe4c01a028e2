"""The store of a sweep: one SQLite file, one writer, no committed point lost to a kill.

The store ``FILE.h5`` (any name; the suffix is kept from the HDF5 stores of before) is a
SQLite database (``format = "ngcrack-sweep"``, ``format_version = 2``) in WAL mode::

    meta      name, value: format, format_version, created (UTC, ISO 8601)
    points    one row per point, in commit order (rowid): key, status ("ok" | "failed"),
              computations (how often the point was solved and committed), committed
              (UTC), problem, discretization and provenance (JSON: ngcrack, ngsolve and
              netgen versions, git commit, created, host, Python, platform, of the
              process that solved it), error (failed points), result (JSON: every
              field of the Result but the inputs, the profiles and the field snapshot)
              and profiles (the profile arrays, float64 little-endian, one after the
              other, in the order and with the lengths of result["profile_lengths"])

A point is committed by one SQLite transaction (``BEGIN IMMEDIATE`` ... ``COMMIT``,
``synchronous = FULL``: the write-ahead log is fsynced before ``COMMIT`` returns).  SQLite
guarantees that a kill at any moment leaves every committed transaction and no part of
an unfinished one; its WAL frames carry checksums, so a torn write is recognised and
ignored.  A commit writes the pages of one row and fsyncs the log: its cost does not grow
with the store (``benchmarks/sweep_store.py``).  The log is folded into the database file
by SQLite (every 1000 pages), by :meth:`SweepStore.consolidate` every ``consolidate_every``
seconds, and when the last connection closes, which also removes the ``FILE.h5-wal`` and
``FILE.h5-shm`` files.  Readers (:func:`read_records`) need no lock and see the store as of
their last committed point while a sweep writes (one read transaction per read).

One writer at a time: :class:`SweepStore` holds an exclusive ``flock`` on ``FILE.h5.lock``
(with its pid and host, for the message a second writer gets).  The lock file is removed
when the writer closes; it is kept only after a kill (a stale file that the next writer
takes over), and taking it checks that the file locked is still the one at that path, so
removing it does not race with a process about to lock it.

HDF5: :func:`export_hdf5` writes a store in one call to the HDF5 layout of the stores of
before (``format_version = 1``), readable with h5py::

    /                 format, format_version, created, updated (UTC, ISO 8601)
    /points           one group per point, named by its key, in commit order
    /points/KEY       attributes key, status, computations, error (failed points),
                      problem and discretization (JSON), provenance (JSON); an "ok"
                      point also holds the layout of a result file (:mod:`ngcrack.io.results`)
                      without /fields.

Such a file, and a store of before (HDF5 with its ``FILE.h5.journal``), is read by
:func:`read_records` as it is; a writer opening it converts it to SQLite first (written
beside it, checked, then renamed over it; the old journal is removed afterwards).

Points are keyed by :func:`point_key`: a hash of the problem and discretisation
parameters (the ngcrack version is provenance, not part of the key), with what a default
resolves to where that default came to change the mesh
(:func:`ngcrack.io.sweeprecord.resolved_key_settings`): a point stored before under the key it
had then is left out by :func:`read_records` and solved again by a sweep.  A point and its
encodings (row, HDF5 group, journal line) are in :mod:`ngcrack.io.sweeprecord`.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import errno
import fcntl
import json
import os
import signal
import socket
import sqlite3
import tempfile
import threading
import time
import urllib.parse
import warnings
from pathlib import Path

from .results import hdf5_written_atomically, new_file_mode, open_checked
from .sweeprecord import (
    FORMAT,
    STATUSES,
    PointRecord,
    RowDecoder,
    discretization_class,
    point_key,
    point_provenance,
    read_hdf5_record,
    record_from_journal_line,
    record_to_row,
    stored_on_an_old_mesh,
    write_hdf5_record,
)

__all__ = ["FORMAT", "FORMAT_VERSION", "HDF5_FORMAT_VERSION", "STATUSES", "PointRecord", "SweepStore",
           "StoreLockedError", "discretization_class", "export_hdf5", "point_key",
           "point_provenance", "read_records", "interrupts_deferred"]

FORMAT_VERSION = 2
"""Version of the SQLite store."""
HDF5_FORMAT_VERSION = 1
"""Version of the HDF5 layout (the stores of before, and what :func:`export_hdf5` writes)."""

_SQLITE_MAGIC = b"SQLite format 3\x00"
_HDF5_MAGIC = b"\x89HDF\r\n\x1a\n"
_SCHEMA = """
CREATE TABLE meta (name TEXT PRIMARY KEY NOT NULL, value TEXT NOT NULL);
CREATE TABLE points (
    key TEXT PRIMARY KEY NOT NULL,
    status TEXT NOT NULL CHECK (status IN ('ok', 'failed')),
    computations INTEGER NOT NULL,
    committed TEXT NOT NULL,
    problem TEXT NOT NULL,
    discretization TEXT NOT NULL,
    provenance TEXT NOT NULL,
    error TEXT,
    result TEXT,
    profiles BLOB
);
"""
_COLUMNS = ("key", "status", "computations", "committed", "problem", "discretization",
            "provenance", "error", "result", "profiles")
_INSERT = (f"INSERT OR REPLACE INTO points ({', '.join(_COLUMNS)}) "
           f"VALUES ({', '.join('?' * len(_COLUMNS))})")  # a replaced row moves to the end


class StoreLockedError(RuntimeError):
    """Another process holds the store's writer lock."""


def _now() -> str:
    return _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")


# -- the stores of before: HDF5 and its journal (read, convert, export) ---------------------
def _journal_path(path: Path) -> Path:
    return path.with_name(path.name + ".journal")


def _lock_path(path: Path) -> Path:
    return path.with_name(path.name + ".lock")


def _read_journal(path: Path) -> list[PointRecord]:
    """Complete lines of an old journal; an incomplete last line (a kill mid-write) is ignored."""
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        return []
    records = []
    for number, line in enumerate(data.split(b"\n")[:-1], 1):
        try:
            records.append(record_from_journal_line(line))
        except (ValueError, KeyError, TypeError) as exc:
            raise ValueError(f"{path}, line {number}: damaged sweep journal ({exc})") from None
    return records


def _read_hdf5(path: Path) -> dict[str, PointRecord]:
    """An HDF5 store of before (or an export) and its journal: ``{key: PointRecord}``."""
    journal = _read_journal(_journal_path(path))  # first: a writer of before folds it in
    records = {}
    if path.exists():
        h5 = open_checked(path, FORMAT, HDF5_FORMAT_VERSION, "ngcrack sweep store")
        try:
            records = {key: read_hdf5_record(group) for key, group in h5["points"].items()}
        except (KeyError, ValueError, TypeError, OSError, json.JSONDecodeError) as exc:
            raise ValueError(f"{path}: incomplete or damaged ngcrack sweep store ({exc})") from None
        finally:
            h5.close()
    for rec in journal:
        records.pop(rec.key, None)
        records[rec.key] = rec
    return records


# -- the SQLite store ---------------------------------------------------------------------
def _kind(path: Path) -> str:
    """``"sqlite"``, ``"hdf5"`` or ``"journal"`` (a store of before that has only its journal);
    ``FileNotFoundError`` or ``ValueError`` naming the file otherwise."""
    if not path.exists():
        if _journal_path(path).exists():
            return "journal"
        raise FileNotFoundError(f"{path}: no such sweep store")
    try:
        with open(path, "rb") as fh:
            head = fh.read(100)
    except OSError as exc:
        raise ValueError(f"{path}: not a readable ngcrack sweep store "
                         f"({exc.strerror or exc})") from None
    if head.startswith(_HDF5_MAGIC):
        return "hdf5"
    if not head.startswith(_SQLITE_MAGIC) or len(head) < 100:
        raise ValueError(f"{path}: not an ngcrack sweep store (neither SQLite nor HDF5"
                         f"{': an empty file' if not head else ''})")
    wal = path.with_name(path.name + "-wal")
    if not wal.exists() or wal.stat().st_size == 0:  # else pages may still be in the log
        page = int.from_bytes(head[16:18], "big")
        page = 65536 if page == 1 else page
        pages = int.from_bytes(head[28:32], "big")
        if head[24:28] == head[92:96] and path.stat().st_size < pages * page:
            raise ValueError(f"{path}: truncated ngcrack sweep store ({path.stat().st_size} "
                             f"bytes of {pages * page})")
    return "sqlite"


def _connect(path: Path, *, write: bool = False) -> sqlite3.Connection:
    """A connection to an existing SQLite store (never creates one).  A reader opens it
    read-write too, so that the last connection to close folds the log in and removes it;
    read-only when that is all it may."""
    uri = "file:" + urllib.parse.quote(str(path.absolute()))
    modes = ("rw",) if write else ("rw", "ro")
    for mode in modes:
        conn = None
        try:
            conn = sqlite3.connect(f"{uri}?mode={mode}", uri=True, timeout=60.0,
                                   isolation_level=None, check_same_thread=False)
            conn.execute("PRAGMA synchronous = FULL")
            conn.execute("PRAGMA schema_version").fetchone()  # opens the log: may it?
            return conn
        except sqlite3.DatabaseError as exc:
            if conn is not None:
                conn.close()
            if mode == modes[-1] or not isinstance(exc, sqlite3.OperationalError):
                raise ValueError(f"{path}: cannot open the sweep store ({exc})") from None
    raise AssertionError("unreachable")


def _check_meta(conn, path: Path) -> dict:
    try:
        meta = dict(conn.execute("SELECT name, value FROM meta"))
    except sqlite3.DatabaseError as exc:
        raise ValueError(f"{path}: not an ngcrack sweep store ({exc})") from None
    if meta.get("format") != FORMAT:
        raise ValueError(f"{path}: not an ngcrack sweep store (format = "
                         f"{meta.get('format')!r}, expected {FORMAT!r})")
    try:
        version = int(meta.get("format_version", -1))
    except ValueError:
        version = -1
    if not 2 <= version <= FORMAT_VERSION:
        raise ValueError(f"{path}: ngcrack sweep store format_version {meta.get('format_version')} "
                         f"is not supported (this ngcrack reads 1 to {FORMAT_VERSION})")
    return meta


def _iter_sqlite(path: Path, *, profiles: bool = True):
    conn = _connect(path)
    try:
        _check_meta(conn, path)
        columns = "key, status, computations, problem, discretization, provenance, error, result"
        columns += ", profiles" if profiles else ", NULL"
        decode = RowDecoder()
        try:  # one statement: one read transaction, a consistent snapshot
            for row in conn.execute(f"SELECT {columns} FROM points ORDER BY rowid"):
                yield decode(row)
        except sqlite3.DatabaseError as exc:
            raise ValueError(f"{path}: incomplete or damaged ngcrack sweep store ({exc})") from None
        except (KeyError, TypeError, ValueError) as exc:  # json.JSONDecodeError is a ValueError
            raise ValueError(f"{path}: damaged ngcrack sweep store "
                             f"({type(exc).__name__}: {exc})") from None
    finally:
        conn.close()


def _iter_records(path: Path, *, profiles: bool = True):
    if _kind(path) == "sqlite":
        yield from _iter_sqlite(path, profiles=profiles)
    else:
        yield from _read_hdf5(path).values()


def read_records(path, *, profiles: bool = True) -> dict[str, PointRecord]:
    """Every committed point of the store ``path``: ``{key: PointRecord}``, in commit order.

    Reads a SQLite store, an HDF5 store of before (with its journal) and an export
    (:func:`export_hdf5`).  Needs no lock and may run while a sweep writes the store.
    ``profiles=False`` skips the profile arrays of a SQLite store (``result.profiles``
    is then ``None``), which is what a table needs.  Raises ``FileNotFoundError`` when
    the store does not exist and ``ValueError`` naming the file for a file that is not
    an ngcrack sweep store.

    A point solved on a mesh that its defaults no longer make (stored under the key it had
    before, :func:`ngcrack.io.sweeprecord.stored_on_an_old_mesh`) is left out, with a
    ``UserWarning`` that counts them: a sweep over it solves it again under its key of now.
    """
    from ..validation import check_path

    check_path("path", path)
    records, old = {}, 0
    for rec in _iter_records(Path(path), profiles=profiles):
        if stored_on_an_old_mesh(rec):
            old += 1
            continue
        records[rec.key] = rec
    if old:
        warnings.warn(f"{path}: {old} point(s) were solved on a mesh that their defaults no longer make "
                      "(before the default tip patch of a cohesive zone at Pe < 1, "
                      "ngcrack.io.sweeprecord.resolved_key_settings): left out; a sweep solves them again",
                      UserWarning, stacklevel=2)
    return records


def export_hdf5(path, target) -> Path:
    """Write the store ``path`` to the HDF5 file ``target`` in the layout of the module
    docstring (``format_version = 1``, readable with h5py and by :func:`read_records`),
    atomically; returns ``target``.  May run while a sweep writes the store."""

    from ..validation import check_path

    check_path("path", path)
    check_path("target", target)
    path, target = Path(path), Path(target)
    if target.exists() and path.exists() and os.path.samefile(path, target):
        raise ValueError(f"target = {str(target)!r} is the store itself")
    created = None
    if _kind(path) == "sqlite":
        conn = _connect(path)
        try:
            created = _check_meta(conn, path).get("created")
        finally:
            conn.close()
    with hdf5_written_atomically(target) as h5:
        h5.attrs["format"] = FORMAT
        h5.attrs["format_version"] = HDF5_FORMAT_VERSION
        h5.attrs["created"] = created or _now()
        h5.attrs["updated"] = _now()
        points = h5.create_group("points", track_order=True)
        for rec in _iter_records(path):
            write_hdf5_record(points.create_group(rec.key), rec)
    return target


# -- writing -------------------------------------------------------------------------------
def _fsync_file(name) -> None:
    with open(name, "rb+") as fh:
        os.fsync(fh.fileno())


def _fsync_dir(directory: Path) -> None:
    with contextlib.suppress(OSError):
        fd = os.open(directory, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


@contextlib.contextmanager
def interrupts_deferred():
    """Hold back SIGINT (Ctrl-C) and SIGTERM while a commit runs; deliver them afterwards, to
    the handlers they had before.

    Both are held: ``ngcrack``'s SIGTERM handler (:func:`ngcrack.cli.common.on_sigterm`) stops
    through SIGINT, or, when the process was started with SIGINT ignored, by raising
    KeyboardInterrupt at once; a SIGTERM that came during a commit with only SIGINT held back
    was lost in that case (the handler saw this hold's SIGINT handler, not the ignored SIGINT,
    and the SIGINT it raised was ignored once the hold ended: a sweep ran to its end, exit 0).

    Only possible in the main thread; elsewhere the commit runs unprotected (it is
    safe against interruption anyway, this only avoids half-done bookkeeping)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught: list[int] = []

    def hold(signum, frame):
        caught.append(signum)

    previous = {signum: signal.signal(signum, hold) for signum in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
        for held in dict.fromkeys(caught):  # each once, in the order they came
            signal.raise_signal(held)


def _insert(conn, rows) -> None:
    """One transaction: every row or none (``COMMIT`` returns once the log is fsynced)."""
    conn.execute("BEGIN IMMEDIATE")
    try:
        conn.executemany(_INSERT, rows)
        conn.execute("COMMIT")
    except BaseException:
        with contextlib.suppress(sqlite3.Error):
            conn.execute("ROLLBACK")
        raise


class SweepStore:
    """The writer of a sweep store (see the module docstring for the files).

    Opening takes the writer lock (``StoreLockedError`` naming the file and the
    holder's pid when another process has it), creates a missing store and converts
    an HDF5 store of before.  Use as a context manager or call :meth:`close`.

    Parameters
    ----------
    path
        The store ``FILE.h5``; created if missing (an existing file must be a store).
    consolidate_every
        Seconds between checkpoints that fold the write-ahead log into the database
        file while points are committed (0: after every point; SQLite also folds it
        in every 1000 pages).  A point is durable as soon as :meth:`commit` returns,
        whatever this is.
    """

    def __init__(self, path, *, consolidate_every: float = 30.0):
        from ..validation import check, check_path

        check_path("path", path)
        check("consolidate_every", consolidate_every)
        self.path = Path(path)
        self.lock_path = _lock_path(self.path)
        self.consolidate_every = float(consolidate_every)
        self._lock_fd: int | None = None
        self._conn: sqlite3.Connection | None = None
        self._index: dict[str, tuple[str, int]] = {}
        self._lock()
        try:
            self._remove_stale_temporaries()
            kind = _kind(self.path) if self.path.exists() or _journal_path(self.path).exists() \
                else None
            if kind is None:
                self._create([])
            elif kind in ("hdf5", "journal"):
                self._create(list(_read_hdf5(self.path).values()))
            self._conn = _connect(self.path, write=True)
            _check_meta(self._conn, self.path)
            self._conn.execute("PRAGMA journal_mode = WAL")
            self._index = {key: (status, int(n)) for key, status, n in self._conn.execute(
                "SELECT key, status, computations FROM points ORDER BY rowid")}
            with contextlib.suppress(FileNotFoundError):  # a store of before, converted
                _journal_path(self.path).unlink()
            self._last = time.monotonic()
        except sqlite3.DatabaseError as exc:
            self._release()
            raise ValueError(f"{self.path}: incomplete or damaged ngcrack sweep store ({exc})") \
                from None
        except BaseException:
            self._release()
            raise

    # lock ------------------------------------------------------------------------
    def _lock(self) -> None:
        while True:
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
            try:  # still the file at that path? (a closing writer removes it, then unlocks)
                same = os.path.samestat(os.fstat(fd), os.stat(self.lock_path))
            except FileNotFoundError:
                same = False
            if same:
                break
            os.close(fd)
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()} {socket.gethostname()}\n".encode(), 0)
        self._lock_fd = fd

    def _release(self) -> None:
        if self._conn is not None:
            self._conn.close()  # the last connection folds the log in and removes it
            self._conn = None
        if self._lock_fd is not None:
            with contextlib.suppress(OSError):
                os.unlink(self.lock_path)  # while locked: see _lock
            os.close(self._lock_fd)  # closing the descriptor releases the flock
            self._lock_fd = None

    # files -----------------------------------------------------------------------
    def _remove_stale_temporaries(self) -> None:
        # left by a writer killed while creating or converting the store; ours, we hold the lock
        for tmp in self.path.parent.glob(f".{self.path.name}.*.sweep-tmp*"):
            with contextlib.suppress(FileNotFoundError):
                tmp.unlink()

    def _create(self, records) -> None:
        """Write a store holding ``records`` beside ``path``, check it, rename it over ``path``."""
        fd, name = tempfile.mkstemp(dir=self.path.parent, prefix=f".{self.path.name}.",
                                    suffix=".sweep-tmp")
        os.close(fd)
        tmp = Path(name)
        try:
            conn = _connect(tmp, write=True)
            try:
                conn.executescript(_SCHEMA)
                conn.executemany("INSERT INTO meta VALUES (?, ?)", [
                    ("format", FORMAT), ("format_version", str(FORMAT_VERSION)),
                    ("created", _now())])
                _insert(conn, (record_to_row(rec, _now()) for rec in records))
                keys = [k for (k,) in conn.execute("SELECT key FROM points ORDER BY rowid")]
                if keys != [rec.key for rec in records]:
                    raise ValueError(f"{self.path}: converting the store lost points")
                conn.execute("PRAGMA journal_mode = WAL")
            finally:
                conn.close()
            _fsync_file(tmp)
            os.chmod(tmp, new_file_mode())
            os.replace(tmp, self.path)
        except BaseException:
            for leftover in (tmp, *tmp.parent.glob(tmp.name + "-*")):
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(leftover)
            raise
        _fsync_dir(self.path.parent)

    def _connection(self) -> sqlite3.Connection:
        """The writer's connection; ``ValueError`` once the store is closed."""
        if self.closed or self._conn is None:
            raise ValueError(f"{self.path}: the store is closed")
        return self._conn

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
        """Make ``record`` durable: one SQLite transaction, its log fsynced.

        When this returns, the point survives a kill of this process at any moment.
        A point already in the store is replaced and moves to the end of the commit order.
        """
        conn = self._connection()
        row = record_to_row(record, _now())
        with interrupts_deferred():
            _insert(conn, [row])
            self._index.pop(record.key, None)
            self._index[record.key] = (record.status, record.computations)
        if time.monotonic() - self._last >= self.consolidate_every:
            self.consolidate()

    def consolidate(self, *, force: bool = False) -> None:
        """Fold the write-ahead log into the database file (a SQLite checkpoint; its cost
        is that of the pages written since the last one, not of the store).  ``force`` is
        kept for callers of before: a checkpoint is always run."""
        conn = self._connection()
        with interrupts_deferred():
            conn.execute("PRAGMA wal_checkpoint(PASSIVE)")
        self._last = time.monotonic()

    def close(self) -> None:
        """Close the store (the log is folded in and removed) and release the lock
        (idempotent)."""
        if self.closed:
            return
        with interrupts_deferred():
            self._release()
