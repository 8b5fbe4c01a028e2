"""Cost of the sweep store: one commit, and reading the table back, at 10 ... 10^4 points.

    OPENBLAS_NUM_THREADS=1 nice -n 10 python benchmarks/sweep_store.py [--sizes 10,100,1000,10000]
        [--dir /tmp/sweep_store_bench] [--only sqlite,hdf5-journal,per-point-files]

Writes benchmarks/results/sweep_store.csv and benchmarks/results/sweep_store_machine.json.

Points are synthetic (the solve is not what is measured): one order-1 strip result,
solved once, copied with a new Pe per point, so every point has the size of a real one
(profiles of 800 values x 4, 25.6 kB).  At each size N the store first holds N - K points
(filled in bulk), then K = 20 points (10 at N = 10) are committed one by one and timed;
the store then holds N.  Three implementations:

``sqlite``
    ``ngcrack.io.sweepstore`` now: one SQLite transaction per point (WAL, synchronous FULL).
    ``commit`` is the whole durable commit; ``consolidate`` one WAL checkpoint after the K
    commits (run every 30 s by default, and by SQLite every 1000 pages).
``hdf5-journal``
    the store of before (``git show 1ef34f7:ngcrack/sweepstore.py``): ``commit`` is the
    fsynced journal line (what a kill must not lose); ``consolidate`` the fold into the
    HDF5 file, a whole-file copy, paid every 30 s and at every close.
``per-point-files``
    a prototype: one small HDF5 file per point in a folder, written to a temporary file,
    fsynced, renamed, folder fsynced; the table reads every file.

``close_s`` and ``open_s`` close the writer and open it again (what every sweep pays once:
the store of before folds its journal in at close, and reads its index at open).
``read_table_s`` is ``ngcrack.sweep_table`` of the whole store (the old store read with its
own ``read_records``), warm page cache; ``store_mb`` the size of the store's files (SQLite:
the database file, without its log, which is reused and removed at close).
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib.util
import json
import os
import shutil
import sqlite3
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import h5py

import ngcrack as nc
from ngcrack.io import sweeprecord
from ngcrack.io import sweepstore as new
from ngcrack.studies.sweep import record_row, sweep_table

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results_io import machine_info, write_rows

OLD_COMMIT = "1ef34f7"
K = 20
DISC = nc.Discretization(order=1)


def _old_module():
    text = subprocess.run(["git", "show", f"{OLD_COMMIT}:ngcrack/sweepstore.py"], check=True,
                          capture_output=True, text=True,
                          cwd=Path(__file__).resolve().parent.parent).stdout
    path = Path(tempfile.mkdtemp()) / "sweepstore_old.py"
    path.write_text(text)
    spec = importlib.util.spec_from_file_location("ngcrack._sweepstore_old", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


class Points:
    """Records of the size of a real point, one per index."""

    def __init__(self, module):
        self.module = module
        self.template = nc.solve(nc.StripProblem(peclet=1.0), DISC, keep_solution=False,
                                 snapshot=False)
        self.provenance = new.point_provenance()

    def __call__(self, i):
        problem = nc.StripProblem(peclet=1.0 + i * 1e-3)
        result = dataclasses.replace(self.template, problem=problem)
        return self.module.PointRecord(key=self.module.point_key(problem, DISC), status="ok",
                                       problem=problem, discretization=DISC,
                                       provenance=self.provenance, result=result)


def _size_mb(paths) -> float:
    return sum(p.stat().st_size for p in paths if p.exists()) / 1e6


# -- the three stores: open, fill in bulk, commit one, consolidate, read the table, close ----
class SQLiteStore:
    name = "sqlite"

    def __init__(self, directory):
        self.path = directory / "s.h5"
        self.store = new.SweepStore(self.path, consolidate_every=1e9)
        self.points = Points(new)

    def fill(self, start, stop):  # transactions of 200 points: the log stays small, as in a sweep
        for first in range(start, stop, 200):
            rows = [sweeprecord.record_to_row(self.points(i), "now")
                    for i in range(first, min(first + 200, stop))]
            new._insert(self.store._conn, rows)

    def commit(self, i):
        self.store.commit(self.points(i))

    def consolidate(self):
        self.store.consolidate()

    def table(self):
        return sweep_table(self.path)

    def size_mb(self):  # the database file; its log (s.h5-wal) is reused, and removed at close
        return _size_mb([self.path])

    def close(self):
        self.store.close()

    def reopen(self):
        self.store = new.SweepStore(self.path, consolidate_every=1e9)


class OldStore:
    name = "hdf5-journal"

    def __init__(self, directory):
        self.old = _old_module()
        self.path = directory / "s.h5"
        self.store = self.old.SweepStore(self.path, consolidate_every=1e9)
        self.points = Points(self.old)

    def fill(self, start, stop):
        for i in range(start, stop):
            rec = self.points(i)
            self.store._pending[rec.key] = rec
            self.store._index[rec.key] = (rec.status, rec.computations)
        self.store.consolidate()

    def commit(self, i):
        self.store.commit(self.points(i))  # the journal line, fsynced

    def consolidate(self):
        self.store.consolidate()  # the K journal lines into a copy of the whole file

    def table(self):
        return sweep_table([record_row(r) for r in self.old.read_records(self.path).values()])

    def size_mb(self):
        return _size_mb([self.path, self.path.with_name("s.h5.journal")])

    def close(self):
        self.store.close()

    def reopen(self):
        self.store = self.old.SweepStore(self.path, consolidate_every=1e9)


class PerPointFiles:
    name = "per-point-files"

    def __init__(self, directory):
        self.dir = directory / "s.d"
        self.dir.mkdir()
        self.points = Points(new)

    def _write(self, rec, *, durable):
        tmp = self.dir / f".{rec.key}.tmp"
        with h5py.File(tmp, "w") as h5:
            sweeprecord.write_hdf5_record(h5, rec)
        if durable:
            new._fsync_file(tmp)
        os.replace(tmp, self.dir / f"{rec.key}.h5")
        if durable:
            new._fsync_dir(self.dir)

    def fill(self, start, stop):
        for i in range(start, stop):
            self._write(self.points(i), durable=False)

    def commit(self, i):
        self._write(self.points(i), durable=True)

    def consolidate(self):
        pass

    def table(self):
        rows = []
        for path in sorted(self.dir.glob("*.h5")):
            with h5py.File(path, "r") as h5:
                rows.append(record_row(sweeprecord.read_hdf5_record(h5)))
        return sweep_table(rows)

    def size_mb(self):
        return _size_mb(list(self.dir.iterdir()))

    def close(self):
        pass

    def reopen(self):
        self.index = {p.stem for p in self.dir.glob("*.h5")}  # what a writer must know


IMPLEMENTATIONS = {cls.name: cls for cls in (SQLiteStore, OldStore, PerPointFiles)}


def measure(cls, directory, sizes):
    directory.mkdir(parents=True)
    store = cls(directory)
    rows, n = [], 0
    try:
        for size in sizes:
            timed = min(K, size - n)
            store.fill(n, size - timed)
            times = []
            for i in range(size - timed, size):
                t = time.perf_counter()
                store.commit(i)
                times.append(time.perf_counter() - t)
            t = time.perf_counter()
            store.consolidate()
            consolidate = time.perf_counter() - t
            t = time.perf_counter()
            table = store.table()
            read = time.perf_counter() - t
            assert len(table["Pe"]) == size, (cls.name, size, len(table["Pe"]))
            t = time.perf_counter()
            store.close()
            close = time.perf_counter() - t
            t = time.perf_counter()
            store.reopen()
            reopen = time.perf_counter() - t
            n = size
            row = {"implementation": cls.name, "points": size,
                   "commit_ms_median": 1e3 * statistics.median(times),
                   "commit_ms_mean": 1e3 * statistics.fmean(times),
                   "commit_ms_max": 1e3 * max(times),
                   "consolidate_ms": 1e3 * consolidate, "read_table_s": read,
                   "close_s": close, "open_s": reopen,
                   "store_mb": store.size_mb()}
            print(", ".join(f"{k} = {v:.4g}" if isinstance(v, float) else f"{k} = {v}"
                            for k, v in row.items()), flush=True)
            rows.append(row)
    finally:
        store.close()
    if isinstance(store, SQLiteStore):  # one call to the HDF5 layout, at the largest size
        t = time.perf_counter()
        new.export_hdf5(store.path, directory / "export.h5")
        rows[-1]["export_hdf5_s"] = time.perf_counter() - t
        print(f"export_hdf5 of {n} points: {rows[-1]['export_hdf5_s']:.1f} s", flush=True)
    return rows


def machine() -> dict:
    fs = subprocess.run(["df", "-T", tempfile.gettempdir()], capture_output=True, text=True).stdout
    return machine_info(sqlite=sqlite3.sqlite_version, h5py=h5py.__version__, hdf5=h5py.version.hdf5_version,
                        filesystem=fs.splitlines()[-1].split()[1] if fs else "unknown",
                        old_implementation=f"git {OLD_COMMIT}:ngcrack/sweepstore.py")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--sizes", default="10,100,1000,10000")
    parser.add_argument("--dir", default=os.path.join(tempfile.gettempdir(), "sweep_store_bench"))
    parser.add_argument("--only", default=",".join(IMPLEMENTATIONS))
    parser.add_argument("--output", default=str(Path(__file__).resolve().parent / "results"
                                                / "sweep_store.csv"))
    args = parser.parse_args(argv)
    sizes = [int(s) for s in args.sizes.split(",")]
    if sizes != sorted(set(sizes)) or sizes[0] < 1:
        parser.error("--sizes must be positive and ascend")
    base = Path(args.dir)
    shutil.rmtree(base, ignore_errors=True)
    rows = []
    try:
        for name in args.only.split(","):
            rows += measure(IMPLEMENTATIONS[name], base / name, sizes)
            shutil.rmtree(base / name, ignore_errors=True)
    finally:
        shutil.rmtree(base, ignore_errors=True)
    keys = list(dict.fromkeys(k for row in rows for k in row))
    out = write_rows(args.output, [{k: row.get(k, "") for k in keys} for row in rows])
    info = Path(args.output).with_name(Path(args.output).stem + "_machine.json")
    info.write_text(json.dumps(machine(), indent=1) + "\n")
    print(f"wrote {out} and {info}")


if __name__ == "__main__":
    main()
