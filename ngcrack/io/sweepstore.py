"""The store of a sweep: one SQLite file, one writer, no committed point lost to a kill.

The store (any file name; ``FILE.sqlite`` by convention: it is a SQLite database, which h5py
cannot open) holds ``format = "ngcrack-sweep"``, ``format_version = 2``, in WAL mode::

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
seconds, and when the last connection closes, which also removes the ``FILE.sqlite-wal`` and
``FILE.sqlite-shm`` files.  Readers (:func:`read_records`) need no lock and see the store as of
their last committed point while a sweep writes (one read transaction per read).

A reader never fails a whole store on one row: a row it cannot decode (a damaged JSON text, a
problem or discretisation this ngcrack cannot build) is left out with a ``UserWarning`` naming its
key and why; :func:`check_store` (``ngcrack sweep --check FILE``) lists such rows and can drop
them.

One writer at a time: :class:`SweepStore` holds an exclusive ``flock`` on ``FILE.sqlite.lock``
(with its pid and host, for the message a second writer gets).  The lock file is removed
when the writer closes; it is kept only after a kill (a stale file that the next writer
takes over), and taking it checks that the file locked is still the one at that path, so
removing it does not race with a process about to lock it.  No writer creates a folder: a
store in a folder that does not exist is refused, naming the folder
(:func:`ngcrack.io.results.check_folder`).

HDF5: :func:`export_hdf5` writes a store in one call to an HDF5 file for h5py
(``format_version = 1``)::

    /                 format, format_version, created, updated (UTC, ISO 8601)
    /points           one group per point, named by its key, in commit order
    /points/KEY       attributes key, status, computations, error (failed points),
                      problem and discretization (JSON), provenance (JSON); an "ok"
                      point also holds the layout of a result file (:mod:`ngcrack.io.results`)
                      without /fields.

An export is not a store: the readers of this module read SQLite stores only.

Points are keyed by :func:`point_key`: a hash of the problem and discretisation
parameters (the ngcrack version is provenance, not part of the key), with what a default
resolves to where that default changes the mesh
(:func:`ngcrack.io.sweeprecord.resolved_key_settings`).  A point and its encodings (row, HDF5
group) are in :mod:`ngcrack.io.sweeprecord`.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import errno
import fcntl
import os
import signal
import socket
import sqlite3
import tempfile
import threading
import time
import urllib.parse
import warnings
from dataclasses import dataclass, field
from pathlib import Path

from .results import check_folder, hdf5_written_atomically, new_file_mode
from .sweeprecord import (
    FORMAT,
    STATUSES,
    PointRecord,
    RowDecoder,
    discretization_class,
    point_key,
    point_provenance,
    record_to_row,
    write_hdf5_record,
)

__all__ = ["FORMAT", "FORMAT_VERSION", "HDF5_FORMAT_VERSION", "STATUSES", "PointRecord", "SweepStore",
           "StoreCheck", "StoreLockedError", "check_store", "discretization_class", "export_hdf5", "point_key",
           "point_provenance", "read_records", "interrupts_deferred"]

FORMAT_VERSION = 2
"""Version of the SQLite store."""
HDF5_FORMAT_VERSION = 1
"""Version of the HDF5 layout that :func:`export_hdf5` writes."""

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


def _lock_path(path: Path) -> Path:
    return path.with_name(path.name + ".lock")


def _check_sqlite(path: Path) -> None:
    """``FileNotFoundError`` or ``ValueError`` naming the file unless ``path`` is a SQLite file
    of full length (its header's page count; the log may hold pages still)."""
    if not path.exists():
        raise FileNotFoundError(f"{path}: no such sweep store")
    try:
        with open(path, "rb") as fh:
            head = fh.read(100)
    except OSError as exc:
        raise ValueError(f"{path}: not a readable ngcrack sweep store "
                         f"({exc.strerror or exc})") from None
    if head.startswith(_HDF5_MAGIC):
        raise ValueError(f"{path}: an HDF5 file, not an ngcrack sweep store (a store is SQLite; "
                         "an HDF5 file of ngcrack.export_hdf5 is read with h5py)")
    if not head.startswith(_SQLITE_MAGIC) or len(head) < 100:
        raise ValueError(f"{path}: not an ngcrack sweep store (not SQLite"
                         f"{': an empty file' if not head else ''})")
    wal = path.with_name(path.name + "-wal")
    if not wal.exists() or wal.stat().st_size == 0:  # else pages may still be in the log
        page = int.from_bytes(head[16:18], "big")
        page = 65536 if page == 1 else page
        pages = int.from_bytes(head[28:32], "big")
        if head[24:28] == head[92:96] and path.stat().st_size < pages * page:
            raise ValueError(f"{path}: truncated ngcrack sweep store ({path.stat().st_size} "
                             f"bytes of {pages * page})")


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
    if meta.get("format_version") != str(FORMAT_VERSION):
        raise ValueError(f"{path}: ngcrack sweep store format_version {meta.get('format_version')} "
                         f"is not supported (this ngcrack reads {FORMAT_VERSION})")
    return meta


def _rows(path: Path, *, profiles: bool = True):
    """``(key, record or None, why)`` for every row of the store, in commit order: the record, or
    ``None`` and why the row cannot be decoded.  One statement: one read transaction, a
    consistent snapshot."""
    _check_sqlite(path)
    conn = _connect(path)
    try:
        _check_meta(conn, path)
        columns = "key, status, computations, problem, discretization, provenance, error, result"
        columns += ", profiles" if profiles else ", NULL"
        decode = RowDecoder()
        try:
            for row in conn.execute(f"SELECT {columns} FROM points ORDER BY rowid"):
                try:
                    yield row[0], decode(row), None
                except Exception as exc:  # this row only: the others are read
                    yield row[0], None, f"{type(exc).__name__}: {' '.join(str(exc).split())}"
        except sqlite3.DatabaseError as exc:
            raise ValueError(f"{path}: incomplete or damaged ngcrack sweep store ({exc})") from None
    finally:
        conn.close()


def _source_path(path):
    """The path of a store given as a path or as a :class:`ngcrack.studies.sweep.SweepReport`
    (its ``store``)."""
    from ..validation import check_path

    store = getattr(path, "store", None)
    if isinstance(store, Path) and hasattr(path, "rows"):  # a SweepReport
        return store
    check_path("path", path)
    return Path(path)


def _warn_unreadable(path, key, why) -> None:
    warnings.warn(f"{path}: point {key} cannot be read ({why}): left out (ngcrack sweep --check "
                  f"{path} lists such points, --drop removes them)", UserWarning, stacklevel=3)


def read_records(path, *, profiles: bool = True) -> dict[str, PointRecord]:
    """Every committed point of the store ``path``: ``{key: PointRecord}``, in commit order.

    ``path``: the store's path, or the :class:`ngcrack.SweepReport` of a sweep into it.  Needs no
    lock and may run while a sweep writes the store.  ``profiles=False`` skips the profile
    arrays (``result.profiles`` is then ``None``), which is what a table needs.  Raises
    ``FileNotFoundError`` when the store does not exist and ``ValueError`` naming the file for
    a file that is not an ngcrack sweep store.  A row that cannot be decoded is left out with a
    ``UserWarning`` naming its key and why (:func:`check_store` lists and drops such rows).
    """
    path = _source_path(path)
    records = {}
    for key, rec, why in _rows(path, profiles=profiles):
        if rec is None:
            _warn_unreadable(path, key, why)
            continue
        records[key] = rec
    return records


@dataclass
class StoreCheck:
    """What :func:`check_store` found: ``points`` rows in the store, ``damaged`` ``{key: why}``
    for the rows that cannot be decoded, and whether they were ``dropped``."""

    path: Path
    points: int = 0
    damaged: dict[str, str] = field(default_factory=dict)
    dropped: bool = False

    @property
    def ok(self) -> bool:
        """Every row of the store can be read now (none was damaged, or those were dropped)."""
        return not self.damaged or self.dropped


def check_store(path, *, drop: bool = False) -> StoreCheck:
    """Decode every row of the store ``path`` (its profiles too) and list those that cannot be
    read; with ``drop`` delete them (under the writer lock: ``StoreLockedError`` while a sweep
    writes the store), so that a sweep asking for those points solves them again."""
    from ..validation import check_bool

    check_bool("drop", drop)
    path = _source_path(path)
    report = StoreCheck(path=path)
    for key, rec, why in _rows(path):
        report.points += 1
        if rec is None:
            report.damaged[key] = str(why)
    if drop and report.damaged:
        with SweepStore(path) as store:
            store.drop(report.damaged)
        report.dropped = True
    return report


def export_hdf5(path, target) -> Path:
    """Write the store ``path`` to the HDF5 file ``target`` in the layout of the module
    docstring (``format_version = 1``, readable with h5py), atomically; returns ``target``.
    May run while a sweep writes the store; a row that cannot be decoded is left out with a
    warning (:func:`read_records`)."""
    from ..validation import check_path

    path = _source_path(path)
    check_path("target", target)
    target = Path(target)
    if target.exists() and path.exists() and os.path.samefile(path, target):
        raise ValueError(f"target = {str(target)!r} is the store itself")
    _check_sqlite(path)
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
        for key, rec, why in _rows(path):
            if rec is None:
                _warn_unreadable(path, key, why)
            else:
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
    holder's pid when another process has it) and creates a missing store (in a folder that
    exists: ``FileNotFoundError`` naming it otherwise).  Use as a context manager or call
    :meth:`close`.

    Parameters
    ----------
    path
        The store ``FILE.sqlite`` (any name); created if missing (an existing file must be a
        store).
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
        check_folder(self.path)
        self._lock()
        try:
            self._remove_stale_temporaries()
            if not self.path.exists():
                self._create()
            _check_sqlite(self.path)
            self._conn = _connect(self.path, write=True)
            _check_meta(self._conn, self.path)
            self._conn.execute("PRAGMA journal_mode = WAL")
            self._index = {key: (status, int(n)) for key, status, n in self._conn.execute(
                "SELECT key, status, computations FROM points ORDER BY rowid")}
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
        # left by a writer killed while creating the store; ours, we hold the lock
        for tmp in self.path.parent.glob(f".{self.path.name}.*.sweep-tmp*"):
            with contextlib.suppress(FileNotFoundError):
                tmp.unlink()

    def _create(self) -> None:
        """Write an empty store beside ``path``, rename it to ``path`` (a kill leaves a
        temporary file that the next writer removes, never a part of a store)."""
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

    def drop(self, keys) -> None:
        """Delete the points ``keys`` (one transaction; keys not in the store are ignored)."""
        conn = self._connection()
        keys = list(keys)
        with interrupts_deferred():
            conn.execute("BEGIN IMMEDIATE")
            try:
                conn.executemany("DELETE FROM points WHERE key = ?", [(k,) for k in keys])
                conn.execute("COMMIT")
            except BaseException:
                with contextlib.suppress(sqlite3.Error):
                    conn.execute("ROLLBACK")
                raise
            for key in keys:
                self._index.pop(key, None)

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
