"""Sweeps and sweep stores: resume, kill safety, one writer, executors, Ctrl-C, the CLI, the
sorted table and the HDF5 export.

Fast: order 1 (a solve takes about 0.4 s here) and few points.  Subprocesses are
polled through the store, never timed by sleeping.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import os
import random
import re
import signal
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest

import ngcrack as nc
from ngcrack.cli.main import main
from ngcrack.fem.solver import SolveError
from ngcrack.io.sweepstore import StoreLockedError, SweepStore, export_hdf5, point_key, read_records
from ngcrack.studies.grid import grid, log_range, parse_values
from ngcrack.studies.sweep import load_sweep, sweep, sweep_table

FAST = nc.Discretization(order=1)
ENV = dict(os.environ, OPENBLAS_NUM_THREADS="1")
RESULT_KEYS = {"J_over_Je", "KI_over_Ke", "ndof", "wall_s", "model", "condition", "faces",
               "Pe", "nu", "strain", "order", "J_spread", "flags"}


DATA = os.path.join(os.path.dirname(__file__), "data")


def _beside(path) -> list[str]:
    """Files the store ``path`` left beside itself (log, lock, temporaries)."""
    return sorted(p.name for p in path.parent.iterdir() if path.name in p.name and p != path)


def _committed(path) -> int:
    try:
        return len(read_records(path))
    except FileNotFoundError:
        return 0


def _wait_until(predicate, proc, *, timeout=120.0, what="condition"):
    """Poll ``predicate`` until true; fail early if ``proc`` ends first."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return
        if proc.poll() is not None:
            out, err = proc.communicate()
            raise AssertionError(f"process ended (rc {proc.returncode}) before {what}:\n{err}")
        time.sleep(0.02)
    proc.kill()
    raise AssertionError(f"timed out waiting for {what}")


def _python(code: str, *args, cwd) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", code, *map(str, args)], cwd=cwd, env=ENV,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _cli(*args, cwd) -> subprocess.Popen:
    # SIGINT as from a terminal, even when pytest was started with it ignored (a background
    # job of a shell without job control): children inherit an ignored SIGINT
    return subprocess.Popen([sys.executable, "-m", "ngcrack.cli.main", *map(str, args)], cwd=cwd,
                            env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    """A serial sweep of 4 points (both face cases, Pe = 0.1, 10): {(faces, Pe): row}."""
    path = tmp_path_factory.mktemp("serial") / "serial.h5"
    report = sweep(grid(faces="both", Pe=[0.1, 10.0]), store=path, discretization=FAST)
    assert report.computed == 4 and report.failed == 0
    return {(r["faces"], r["Pe"]): r for r in report.rows}


def _assert_same_results(rows, serial):
    assert len(rows) == len(serial)
    for row in rows:
        ref = serial[(row["faces"], row["Pe"])]
        assert row["key"] == ref["key"]
        for key in ("J_over_Je", "KI_over_Ke", "J_spread"):
            assert row[key] == pytest.approx(ref[key], rel=1e-9, abs=1e-12), key
        assert row["ndof"] == ref["ndof"]


# -- values and grids -------------------------------------------------------------------------
@pytest.mark.unit
def test_log_range_endpoints_and_count():
    values = parse_values("1e-3:1e6:4")
    assert len(values) == 37
    assert values[0] == 1e-3 and values[-1] == 1e6
    assert values[4] == 1e-2 and values[12] == 1.0
    assert np.allclose(np.diff(np.log10(values)), 0.25)
    assert parse_values("0.1,1,10") == [0.1, 1.0, 10.0]
    assert parse_values("10") == [10.0]
    assert log_range(5.0, 5.0, 3) == [5.0]
    fine = log_range(1.0, 50.0, 4)  # 6.8 steps: the nearest finer spacing that ends on 50
    assert fine[0] == 1.0 and fine[-1] == 50.0 and len(fine) == 8


@pytest.mark.unit
@pytest.mark.parametrize("spec", ["1e-3:1e6", "1e-3:x:4", "0:1:2", "10:1:2", "1:10:0", "1,,2", "a"])
def test_bad_value_specs(spec):
    with pytest.raises(ValueError, match="Pe"):
        parse_values(spec, name="Pe")


@pytest.mark.unit
def test_grid_product_and_mapping():
    points = grid(faces="both", Pe="1:10:1", nu=[0.2, 0.3])
    assert len(points) == 2 * 2 * 2
    assert [p.faces for p in points[:4]] == ["immersed"] * 4
    assert [(p.peclet, p.poisson_ratio) for p in points[:4]] == [(1, 0.2), (1, 0.3), (10, 0.2), (10, 0.3)]
    zone = grid(Pe=[10.0, 100.0], lc_over_lss=0.5)
    assert [p.cohesive_length for p in zone] == [0.05, 0.005]
    with pytest.raises(ValueError, match="not a sweep parameter"):
        grid(Pe=1, speed=2)
    with pytest.raises(ValueError, match="both set cohesive_length"):
        grid(Pe=1, lc=1e-3, lc_over_lss=1)
    with pytest.raises(ValueError, match="poisson_ratio"):
        grid(Pe=1, nu=0.6)


@pytest.mark.unit
def test_point_key_is_stable():
    # every value explicit, so that a change of a default does not change this key; a
    # change here (the hash, or a new parameter that is not None by default) makes every
    # existing store recompute its points (last change: displacement_offset and
    # ligament_layers, with which the defaults for a cohesive zone changed)
    p = nc.StripProblem(peclet=10.0, poisson_ratio=0.2414, applied_strain=1e-3,
                        condition="stress", faces="immersed")
    d = nc.Discretization(order=2, maxh=0.5, tip_maxh=None, tip_levels=None, tip_depth=1e-3,
                          tip_factor=0.2, wake="auto", wake_depth=0.1, length=40.0,
                          jintegral_radii=(0.3, 0.5, 0.8), supg=True, inverse="auto",
                          displacement_offset=None, ligament_layers="auto")
    assert point_key(p, d) == "ed5a24062083f67cf2bfaefb"
    assert point_key(nc.StripProblem(peclet=10), d) == point_key(p, d)  # int 10 is 10.0
    assert point_key(p, dataclasses.replace(d, order=3)) != point_key(p, d)
    assert point_key(nc.StripProblem(peclet=10.0, faces="not-immersed"), d) != point_key(p, d)


@pytest.mark.unit
def test_the_key_holds_the_default_tip_patch_that_changed_the_mesh():
    """A cohesive zone at Pe < 1 gets the tip patch by default (strip since 88a00cd, sheet since
    today's plane()): its key holds the resolved radius, the same as for the patch given
    explicitly, and differs from the key it had before; elsewhere the keys stay as they were."""
    from ngcrack.io.sweeprecord import _key

    zone = nc.StripProblem(peclet=0.3, cohesive_length=1e-2)
    d = nc.Discretization(order=2)
    assert point_key(zone, d) == point_key(zone, dataclasses.replace(d, tip_patch=0.1))
    assert point_key(zone, d) != _key(zone, d, {})
    off = dataclasses.replace(d, tip_patch="off")
    assert point_key(zone, off) == _key(zone, off, {})
    for same in (nc.StripProblem(peclet=0.3), nc.StripProblem(peclet=3.0, cohesive_length=1e-2)):
        assert point_key(same, d) == _key(same, d, {})
    sheet, sd = nc.SheetProblem(peclet=0.3, thickness=0.1, cohesive_length=1e-2), nc.SheetDiscretization(order=1)
    assert point_key(sheet, sd) != _key(sheet, sd, {})
    fast_sheet = nc.SheetProblem(peclet=3.0, thickness=0.1)
    assert point_key(fast_sheet, sd) == _key(fast_sheet, sd, {})


# -- resume, failures, the table -------------------------------------------------------------
@pytest.mark.integration
def test_resume_skips_stored_points(tmp_path, serial):
    path = tmp_path / "s.h5"
    first = sweep(grid(Pe=[0.1, 10.0]), store=path, discretization=FAST)
    assert (first.computed, first.skipped) == (2, 0)
    again = sweep(grid(Pe=[0.1, 1.0, 10.0]), store=path, discretization=FAST)
    assert (again.computed, again.skipped) == (1, 2)
    assert [r["computed"] for r in again.rows] == [False, True, False]
    rows = load_sweep(path)
    assert len(rows) == 3 and all(r["computations"] == 1 for r in rows)
    # the same points with another discretisation are other points
    other = sweep(grid(Pe=[0.1]), store=path, discretization=nc.Discretization(order=2))
    rows = load_sweep(path)
    assert other.computed == 1 and len(rows) == 4
    assert [r["Pe"] for r in rows] == [0.1, 10.0, 1.0, 0.1]  # load_sweep: commit order
    table = sweep_table(path)  # one row per problem (the most dofs: order 2 at Pe = 0.1), along Pe
    assert table["Pe"].dtype == float and table["order"].tolist() == [2, 1, 1]
    assert table["Pe"].tolist() == [0.1, 1.0, 10.0] and table["discretizations"].tolist() == [2, 1, 1]
    assert sweep_table(path, sort=False)["Pe"].tolist() == [0.1, 10.0, 1.0]
    every = sweep_table(path, all_discretizations=True)  # told apart by their discretization
    assert every["Pe"].tolist() == [0.1, 0.1, 1.0, 10.0] and every["order"].tolist() == [1, 2, 1, 1]
    assert len(set(every["discretization"][:2])) == 2
    assert np.all(np.isfinite(table["J_over_Je"]))
    ref = serial[("immersed", 10.0)]
    # the reference comes from another process with another NGSolve thread count, whose
    # sums run in another order: equal to rounding, not bit for bit
    assert table["J_over_Je"][2] == pytest.approx(ref["J_over_Je"], rel=1e-12)
    assert _beside(path) == []  # no log, lock or temporary left after a clean sweep
    # provenance on every point; results come back with profiles
    row = load_sweep(path, results=True)[0]
    assert row["ngcrack_version"] == nc.__version__ and row["host"] and row["created"]
    assert len(row["result"].profiles.x1) > 100 and row["result"].fields is None
    with h5py.File(export_hdf5(path, tmp_path / "export.h5"), "r") as h5:  # the HDF5 layout
        assert h5.attrs["format"] == "ngcrack-sweep" and h5.attrs["format_version"] == 1
        assert list(h5["points"]) == [r["key"] for r in rows]  # in commit order
        g = h5["points"][row["key"]]
        assert g.attrs["status"] == "ok" and "ngsolve_version" in g.attrs and "git_commit" in g.attrs
        assert g["scalars/J_over_Je"][()] == row["J_over_Je"] and len(g["profiles/x1"]) > 100
    with pytest.raises(ValueError, match="an HDF5 file, not an ngcrack sweep store"):
        load_sweep(tmp_path / "export.h5")  # an export is for h5py, not a store


@pytest.mark.integration
def test_failed_point_is_recorded_and_retried(tmp_path, monkeypatch):
    path = tmp_path / "s.h5"
    real = nc.solve

    def flaky(problem, discretization=None, **kwargs):
        if problem.peclet == 1.0:
            raise SolveError("Newton did not converge")
        return real(problem, discretization, **kwargs)

    monkeypatch.setattr(nc.api, "solve", flaky)
    report = sweep(grid(Pe=[0.1, 1.0, 10.0]), store=path, discretization=FAST)
    assert (report.computed, report.failed) == (3, 1)
    bad = [r for r in report.rows if r["status"] == "failed"]
    assert len(bad) == 1 and bad[0]["error"] == "SolveError: Newton did not converge"
    assert bad[0]["J_over_Je"] is None and math.isnan(sweep_table(path)["J_over_Je"][1])
    monkeypatch.setattr(nc.api, "solve", real)
    again = sweep(grid(Pe=[0.1, 1.0, 10.0]), store=path, discretization=FAST)
    assert (again.computed, again.failed) == (1, 0)
    rows = {r["Pe"]: r for r in load_sweep(path)}
    assert rows[1.0]["status"] == "ok" and rows[1.0]["computations"] == 2
    assert rows[0.1]["computations"] == 1


def _synthetic(pe, *, faces="immersed", nu=0.2414, n=800, status="ok"):
    """A point as a sweep stores it, without solving (the store is what is tested)."""
    from ngcrack.io.sweepstore import PointRecord, point_provenance
    from ngcrack.result import Profiles, Result

    problem = nc.StripProblem(peclet=pe, faces=faces, poisson_ratio=nu)
    key = point_key(problem, FAST)
    if status == "failed":
        return PointRecord(key=key, status="failed", problem=problem, discretization=FAST,
                           provenance=point_provenance(), error="SolveError: x")
    x = np.linspace(-1.0, 1.0, n) * pe
    result = Result(problem=problem, discretization=FAST, J_over_Je=0.6 + 0.01 * math.log10(pe),
                    KI_over_Ke=0.8, J_domains=np.array([0.6, 0.6]), jintegral_radii=(0.3, 0.5),
                    J_spread=0.0, ndof=10, timings={"wall_s": 0.1},
                    profiles=Profiles(x1=x, opening=x ** 2, sigma22=-x, mu=x / 3), fields=None)
    return PointRecord(key=key, status="ok", problem=problem, discretization=FAST,
                       provenance=point_provenance(), result=result)


@pytest.mark.integration
def test_sweep_table_is_sorted_along_its_axes(tmp_path):
    """Issue 15: ``--Pe 10,0.1,1`` gave the table Pe = [10, 0.1, 1].  Committed in a shuffled
    order over faces x nu x Pe, the table comes back sorted (faces, nu, then Pe), every
    one-axis cut ascending; ``sort=False`` keeps the commit order."""
    path = tmp_path / "s.h5"
    points = [(faces, nu, pe) for faces in ("not-immersed", "immersed") for nu in (0.3, 0.0)
              for pe in (10.0, 0.1, 1.0)]
    random.Random(15).shuffle(points)
    with SweepStore(path) as store:
        for faces, nu, pe in points:
            store.commit(_synthetic(pe, faces=faces, nu=nu, status="failed" if pe == 1.0 and nu else "ok"))
    table = sweep_table(path)
    assert table["Pe"].tolist() == [0.1, 1.0, 10.0] * 4
    assert table["nu"].tolist() == [0.0] * 3 + [0.3] * 3 + [0.0] * 3 + [0.3] * 3
    assert table["faces"].tolist() == ["immersed"] * 6 + ["not-immersed"] * 6  # CHOICES order
    assert table["status"].tolist().count("failed") == 2 and math.isnan(table["J_over_Je"][4])
    for faces in ("immersed", "not-immersed"):
        for nu in (0.0, 0.3):
            cut = (table["faces"] == faces) & (table["nu"] == nu)
            assert np.all(np.diff(table["Pe"][cut]) > 0)
            ok = cut & (table["status"] == "ok")
            assert np.all(np.diff(table["J_over_Je"][ok]) > 0)  # J rises with Pe here: no zigzag
    unsorted = sweep_table(path, sort=False)
    assert [(f, n, p) for f, n, p in zip(unsorted["faces"], unsorted["nu"], unsorted["Pe"])] == points
    rows = load_sweep(path)  # lists of rows are sorted the same way; the rows stay as given
    assert sweep_table(rows[::-1])["key"].tolist() == table["key"].tolist()
    assert [r["Pe"] for r in rows] == [p for _, _, p in points]
    with pytest.raises(TypeError, match="sort"):
        sweep_table(path, sort="yes")


@pytest.mark.integration
def test_commit_cost_does_not_grow_with_the_store(tmp_path):
    """Pages one commit writes (SQLite's log frames, which its checkpoint copies once) at
    20 and at 1000 points: the same, 10 frames of 4 kB (benchmarks/sweep_store.py times it)."""
    from ngcrack.io import sweepstore as ss
    from ngcrack.io.sweeprecord import record_to_row

    path = tmp_path / "s.h5"
    frames = {}
    with SweepStore(path, consolidate_every=3600) as store:
        for size in (20, 1000):
            ss._insert(store._conn, [record_to_row(_synthetic(1.0 + i * 1e-3), "now")
                                     for i in range(len(store), size)])
            counts = []
            for i in range(size, size + 5):
                store._conn.execute("PRAGMA wal_checkpoint(TRUNCATE)")  # an empty log
                store.commit(_synthetic(1.0 + i * 1e-3))
                counts.append(store._conn.execute("PRAGMA wal_checkpoint(PASSIVE)").fetchone()[1])
            frames[size] = sorted(counts)[2]
    assert frames[20] >= 7  # 25.6 kB of profiles: at least 7 pages of 4 kB
    assert frames[1000] <= frames[20] + 1, frames


@pytest.mark.integration
def test_cli_failed_point_exit_1(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(nc.api, "solve", lambda *a, **k: (_ for _ in ()).throw(ValueError("bad point")))
    rc = main(["sweep", "--Pe", "1,2", "--order", "1", "--store", str(tmp_path / "s.h5"), "--json"])
    out, err = capsys.readouterr()
    assert rc == 1
    rows = json.loads(out)
    assert [r["status"] for r in rows] == ["failed", "failed"]
    assert rows[0]["error"] == "ValueError: bad point"
    assert "2 points failed" in err


# -- the command line ------------------------------------------------------------------------
@pytest.mark.integration
def test_cli_json_shape(tmp_path, capsys):
    store = str(tmp_path / "s.h5")
    rc = main(["sweep", "--Pe", "0.1,10", "--faces", "both", "--order", "1", "--store", store,
               "--json"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    assert out.endswith("\n") and out.count("\n") == 1
    rows = json.loads(out)
    assert isinstance(rows, list) and len(rows) == 4
    for row in rows:
        assert RESULT_KEYS <= set(row), RESULT_KEYS - set(row)
        assert row["computed"] is True and row["status"] == "ok" and row["order"] == 1
        direct = nc.solve(nc.StripProblem(peclet=row["Pe"], faces=row["faces"]), nc.Discretization(order=1),
                          keep_solution=False, snapshot=False)
        assert row["J_over_Je"] == pytest.approx(direct.J_over_Je, rel=1e-12)  # the same solve as the API's
    assert [(r["faces"], r["Pe"]) for r in rows] == [("immersed", 0.1), ("immersed", 10.0),
                                                     ("not-immersed", 0.1), ("not-immersed", 10.0)]
    rc = main(["sweep", "--Pe", "0.1,1,10", "--order", "1", "--store", store, "--json"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    assert [r["computed"] for r in json.loads(out)] == [False, True, False]
    assert _beside(tmp_path / "s.h5") == []  # no .journal, .lock (or log) left


@pytest.mark.integration
def test_cli_sweep_row_is_what_run_gives(tmp_path, capsys, refused):
    # --tol (default 1e-4, as run): each point on the tolerance table's choice for its case,
    # so a sweep row and `ngcrack run` of the same point are the same solve
    rc = main(["sweep", "--Pe", "1e-3,1,1e3", "--faces", "not-immersed", "--store", str(tmp_path / "s.h5"),
               "--json", "--quiet"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    rows = json.loads(out)
    orders = set()
    for row in rows:
        assert main(["run", "--Pe", repr(row["Pe"]), "--faces", "not-immersed", "--json", "--quiet"]) == 0
        single = json.loads(capsys.readouterr().out)
        assert (row["order"], row["ndof"]) == (single["order"], single["ndof"])
        assert row["J_over_Je"] == pytest.approx(single["J_over_Je"], rel=1e-12)
        orders.add(row["order"])
    assert len(orders) > 1, orders  # the table's choice differs between these cases
    # an explicit option overrides the table's choice at every point
    rc = main(["sweep", "--Pe", "1e-3,1e3", "--tol", "1e-3", "--order", "2", "--store", str(tmp_path / "t.h5"),
               "--json", "--quiet"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    assert [r["order"] for r in json.loads(out)] == [2, 2]
    # a tolerance the table does not hold for a point's case is refused naming --tol
    refused(["sweep", "--Pe", "1,1e5", "--tol", "1e-6", "--store", tmp_path / "u.h5"],
            "--tol = 1e-06 is tighter than the tolerance table holds")


@pytest.mark.unit
def test_sweep_tol_and_per_point_discretisations(tmp_path):
    problem = nc.StripProblem(peclet=1.0)
    with pytest.raises(ValueError, match="give tol or discretization, not both"):
        sweep([problem], store=tmp_path / "a.h5", tol=1e-4, discretization=nc.Discretization())
    with pytest.raises(ValueError, match=r"tol = 0.5 is outside the allowed range \[1e-06, 0.01\]"):
        sweep([problem], store=tmp_path / "a.h5", tol=0.5)
    with pytest.raises(TypeError, match="discretization must be a Discretization for a StripProblem, got Tip"):
        sweep([(problem, nc.TipDiscretization())], store=tmp_path / "a.h5")
    report = sweep([(problem, nc.Discretization(order=1)), nc.StripProblem(peclet=10.0)],
                   store=tmp_path / "b.h5", tol=1e-3)
    chosen = nc.Discretization.for_tolerance(nc.StripProblem(peclet=10.0), 1e-3)
    assert [r["order"] for r in report.rows] == [1, chosen.order]


@pytest.mark.integration
@pytest.mark.parametrize("args, message", [
    (["--Pe", "1e-3:1e6"], "--Pe = '1e-3:1e6': a log range is START:STOP:POINTS_PER_DECADE"),
    (["--Pe", "1", "--nu", "0.5"], "--nu = 0.5 is outside the allowed range [0, 0.5)"),
    (["--Pe", "1", "--workers", "0"], "--workers = 0 must be at least 1"),
    (["--Pe", "1", "--order", "0"], "--order = 0 is outside the allowed range [1, 10]"),
    (["--Pe", "1", "--faces", "wet"], "--faces: invalid choice"),
    (["--nu", "0.3"], "the following arguments are required: --Pe"),
])
def test_cli_bad_input_one_line_exit_2(tmp_path, refused, args, message):
    refused(["sweep", *args, "--store", tmp_path / "s.h5"], message)


@pytest.mark.integration
def test_cli_store_that_is_not_a_sweep_store(tmp_path, refused):
    path = tmp_path / "r.h5"
    with h5py.File(path, "w") as h5:
        h5.attrs["format"] = "ngcrack-result"
    refused(["sweep", "--Pe", "1", "--store", path], "not an ngcrack sweep store")


@pytest.mark.integration
def test_damaged_or_foreign_sqlite_file_is_refused(tmp_path):
    """A SQLite file that is not a store, or whose header is damaged: a ValueError naming the
    file from readers and writers, and nothing created beside it."""
    import sqlite3

    foreign = tmp_path / "foreign.h5"
    with contextlib.closing(sqlite3.connect(foreign)) as db, db:
        db.execute("CREATE TABLE t (x)")
    damaged = tmp_path / "damaged.h5"
    header = bytearray(b"SQLite format 3\x00" + bytes(300))
    header[16:18] = (4096).to_bytes(2, "big")
    damaged.write_bytes(bytes(header))
    for path, message in ((foreign, "not an ngcrack sweep store"),
                          (damaged, "cannot open the sweep store")):
        for reader in (read_records, load_sweep, sweep_table):
            with pytest.raises(ValueError, match=f"{re.escape(str(path))}: {message}"):
                reader(path)
        with pytest.raises(ValueError, match=re.escape(str(path))):
            SweepStore(path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["damaged.h5", "foreign.h5"]


# -- one writer --------------------------------------------------------------------------------
@pytest.mark.integration
def test_second_writer_is_refused(tmp_path):
    path = tmp_path / "s.h5"
    with SweepStore(path):
        proc = _cli("sweep", "--Pe", "1", "--order", "1", "--store", path, cwd=tmp_path)
        out, err = proc.communicate(timeout=120)
        assert proc.returncode == 2, err
        assert err.count("\n") == 1
        assert f"{path} is being written by another sweep (pid {os.getpid()}" in err
        with pytest.raises(StoreLockedError, match=f"pid {os.getpid()}"):
            SweepStore(path)
    assert read_records(path) == {}  # the refused writer wrote nothing
    with SweepStore(path):  # released on close
        pass


@pytest.mark.integration
def test_lock_file_removed_on_close_without_a_race(tmp_path, monkeypatch):
    """The lock file goes when the writer closes.  A writer that opened the lock file just
    before the previous one removed it locks a file no longer at the path: it must notice
    and lock the file that is there, or a third writer would lock that one too."""
    import fcntl

    from ngcrack.io import sweepstore as ss

    path, lock = tmp_path / "s.h5", tmp_path / "s.h5.lock"
    with SweepStore(path):
        assert lock.exists()
    assert _beside(path) == []
    real, calls = fcntl.flock, []

    def flock(fd, operation):  # the previous writer removes the file between open and flock
        calls.append(fd)
        if len(calls) == 1:
            os.unlink(lock)
        return real(fd, operation)

    monkeypatch.setattr(ss.fcntl, "flock", flock)
    with SweepStore(path) as store:
        assert len(calls) == 2  # the first lock was on a removed file: taken again
        assert os.path.samestat(os.fstat(store._lock_fd), os.stat(lock))
        monkeypatch.setattr(ss.fcntl, "flock", real)
        with pytest.raises(StoreLockedError, match=f"pid {os.getpid()}"):
            SweepStore(path)
    assert _beside(path) == []


# -- kill safety -------------------------------------------------------------------------------
_FAKE_WRITER = r"""
import sys
import numpy as np
import ngcrack as nc
from ngcrack.result import Profiles, Result
from ngcrack.io.sweepstore import PointRecord, SweepStore, point_key, point_provenance

path, start = sys.argv[1], int(sys.argv[2])
disc = nc.Discretization(order=1)
n = 2000  # records of ~150 kB
with SweepStore(path, consolidate_every=0) as store:
    for i in range(start, start + 10000):
        problem = nc.StripProblem(peclet=1.0 + i)
        x = np.linspace(0, 1, n) + i
        result = Result(problem=problem, discretization=disc, J_over_Je=0.5 + 1e-6 * i,
                        KI_over_Ke=0.7, J_domains=np.array([0.5, 0.5]), jintegral_radii=(0.3, 0.5),
                        J_spread=0.0, ndof=10, timings={"wall_s": 0.0},
                        profiles=Profiles(x1=x, opening=x, sigma22=x, mu=x), fields=None)
        key = point_key(problem, disc)
        store.commit(PointRecord(key=key, status="ok", problem=problem, discretization=disc,
                                 provenance=point_provenance(), result=result))
        print(key, flush=True)
"""


@pytest.mark.integration
def test_sigkill_at_random_moments_loses_no_committed_point(tmp_path):
    """A writer that commits and checkpoints after every point, killed at random moments:
    every point it reported committed is readable, and the next writer opens the store."""
    path = tmp_path / "s.h5"
    rng = random.Random(6)
    committed = []
    for _ in range(4):
        proc = _python(_FAKE_WRITER, path, len(committed) * 10 + 100000, cwd=tmp_path)
        reported = []
        target = rng.randint(1, 4)
        while len(reported) < target:
            line = proc.stdout.readline()
            assert line, proc.stderr.read()
            reported.append(line.strip())
        time.sleep(rng.uniform(0.0, 0.3))  # a random moment: mid-write or mid-consolidation
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        reported += [line.strip() for line in proc.stdout.read().splitlines() if line.strip()]
        committed += reported
        records = read_records(path)  # no writer: consistent and complete
        assert set(committed) <= set(records)
    with SweepStore(path) as store:  # the kill released the lock
        assert len(store) == len(read_records(path))
    assert _beside(path) == []  # the log folded in, the stale lock file removed
    assert set(committed) <= set(read_records(path))


_TRAPPED_WRITER = r"""
import os, sys, time
import numpy as np
import ngcrack as nc
import ngcrack.io.sweepstore as ss
from ngcrack.result import Profiles, Result

path, stage = sys.argv[1], sys.argv[2]
disc = nc.Discretization(order=1)


def record(i):
    problem = nc.StripProblem(peclet=1.0 + i)
    x = np.linspace(0, 1, 2000) + i
    result = Result(problem=problem, discretization=disc, J_over_Je=0.5, KI_over_Ke=0.7,
                    J_domains=np.array([0.5, 0.5]), jintegral_radii=(0.3, 0.5), J_spread=0.0,
                    ndof=10, timings={"wall_s": 0.0}, fields=None,
                    profiles=Profiles(x1=x, opening=x, sigma22=x, mu=x))
    return ss.PointRecord(key=ss.point_key(problem, disc), status="ok", problem=problem,
                          discretization=disc, provenance=ss.point_provenance(), result=result)


def trap(*args):
    print("TRAP", flush=True)
    time.sleep(120)


real_replace = os.replace
if stage == "create":  # the new store written beside its path, not yet renamed
    os.replace = lambda src, dst: trap() if str(dst) == path else real_replace(src, dst)
store = ss.SweepStore(path, consolidate_every=0 if stage == "checkpoint" else 3600)
for i in range(2):
    rec = record(i)
    store.commit(rec)
    print(rec.key, os.path.getsize(path + "-wal"), flush=True)


def trace(statement):  # SQLite calls this as it starts each statement
    if (stage == "commit" and statement == "COMMIT") or \
            (stage == "checkpoint" and statement.startswith("PRAGMA wal_checkpoint")):
        trap()


store._conn.set_trace_callback(trace)
rec = record(2)
print("THIRD", rec.key, flush=True)
store.commit(rec)
print("COMMITTED", rec.key, os.path.getsize(path + "-wal"), flush=True)
if stage == "torn":
    trap()
"""


def _trapped(path, stage, cwd):
    """Start the trapped writer, read its lines up to TRAP, SIGKILL it; its lines."""
    proc = _python(_TRAPPED_WRITER, path, stage, cwd=cwd)
    lines = []
    while not lines or lines[-1] != "TRAP":
        line = proc.stdout.readline()
        assert line, proc.stderr.read()
        lines.append(line.strip())
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    return lines


@pytest.mark.integration
@pytest.mark.parametrize("stage", ["commit", "checkpoint", "torn"])
def test_sigkill_inside_each_write_step(tmp_path, stage):
    """Killed as SQLite starts the commit of the third point, as it starts the checkpoint
    after it, and with the log torn inside the third point's frames (a kill mid-write):
    the committed points survive, the third is there exactly when its COMMIT ran whole, and
    the next writer opens the store and leaves nothing beside it."""
    path = tmp_path / "s.h5"
    lines = _trapped(path, stage, tmp_path)
    committed, third = [line.split()[0] for line in lines[:2]], lines[2].split()[1]
    if stage == "torn":  # cut the log inside the frames the third commit appended
        before, after = int(lines[1].split()[1]), int(lines[3].split()[2])
        assert after > before + 4096
        with open(f"{path}-wal", "rb+") as fh:
            fh.truncate((before + after) // 2)
    assert (tmp_path / "s.h5-wal").stat().st_size > 0 and (tmp_path / "s.h5.lock").exists()
    records = read_records(path)
    assert set(committed) <= set(records)
    assert (third in records) == (stage == "checkpoint")
    with SweepStore(path) as store:  # takes over the stale lock, recovers the log
        assert len(store) == len(records)
        store.commit(next(iter(records.values())))  # and goes on writing
    assert _beside(path) == []
    assert set(read_records(path)) == set(records)


@pytest.mark.integration
def test_sigkill_while_creating_the_store(tmp_path):
    """Killed before the new store is renamed to its path: no store, a temporary that the
    next writer removes."""
    path = tmp_path / "s.h5"
    _trapped(path, "create", tmp_path)
    assert not path.exists() and len(list(tmp_path.glob(".s.h5.*.sweep-tmp"))) == 1
    with pytest.raises(FileNotFoundError):
        read_records(path)
    with SweepStore(path) as store:
        assert len(store) == 0
    assert _beside(path) == [] and read_records(path) == {}


_SWEEP_SCRIPT = r"""
import sys
import ngcrack as nc
from ngcrack.studies.grid import grid
from ngcrack.studies.sweep import sweep

sweep(grid(Pe=[float(v) for v in sys.argv[2].split(",")]), store=sys.argv[1],
      discretization=nc.Discretization(order=1), consolidate_every=float(sys.argv[3]))
"""


def _children(pid: int) -> list[int]:
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as fh:
            return [int(c) for c in fh.read().split()]
    except OSError:
        pytest.skip("needs /proc/PID/task/PID/children (Linux) to find the worker processes")


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/status") as fh:
            return "\tZ" not in next(line for line in fh if line.startswith("State:"))
    except (OSError, StopIteration):
        return False


@pytest.mark.integration
@pytest.mark.parametrize("how", ["consolidate-each", "log-only", "pool"])
def test_killed_sweep_resumes_without_recomputing(tmp_path, how):
    """SIGKILL after 3 committed points, then the same sweep again: the full set, no point
    solved twice.  A killed pool sweep leaves no worker behind."""
    path = tmp_path / "s.h5"
    pe = [0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0]
    if how == "pool":
        proc = _cli("sweep", "--Pe", ",".join(map(str, pe)), "--order", "1", "--workers", 2,
                    "--store", path, cwd=tmp_path)
    else:
        proc = _python(_SWEEP_SCRIPT, path, ",".join(map(str, pe)),
                       0.0 if how == "consolidate-each" else 3600.0, cwd=tmp_path)
    _wait_until(lambda: _committed(path) >= 3, proc, what="3 committed points")
    workers = _children(proc.pid) if how == "pool" else []
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    if workers:
        deadline = time.monotonic() + 30
        while any(map(_alive, workers)) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not any(map(_alive, workers)), "pool workers outlived their killed parent"
    stored = load_sweep(path)
    assert 3 <= len(stored) < len(pe)
    report = sweep(grid(Pe=pe), store=path, discretization=FAST)
    assert report.skipped == len(stored) and report.computed == len(pe) - len(stored)
    assert sum(r["computed"] for r in report.rows) == len(pe) - len(stored)
    rows = load_sweep(path)
    assert sorted(r["Pe"] for r in rows) == pe
    assert all(r["computations"] == 1 and r["status"] == "ok" for r in rows)  # none solved twice


# -- Ctrl-C ------------------------------------------------------------------------------------
@pytest.mark.integration
@pytest.mark.parametrize("workers", [None, 2])
def test_sigint_stops_cleanly_exit_130(tmp_path, workers):
    path = tmp_path / "s.h5"
    extra = ["--workers", workers] if workers else []
    # 33 points (0.2 s each at order 1): the 9 of before all finished once before the signal came
    proc = _cli("sweep", "--Pe", "1e-2:1e2:8", "--order", "1", "--store", path, "--json",
                *extra, cwd=tmp_path)
    _wait_until(lambda: _committed(path) >= 2, proc, what="2 committed points")
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err
    rows = load_sweep(path)
    assert 2 <= len(rows) < 33
    assert _beside(path) == []  # closed: the log folded in, the lock removed
    printed = json.loads(out)  # the finished points, still one JSON list
    assert {r["key"] for r in printed} <= {r["key"] for r in rows}
    with SweepStore(path):  # lock released
        pass


# -- executors ---------------------------------------------------------------------------------
@pytest.mark.integration
def test_process_pool_equals_serial(tmp_path, serial):
    report = sweep(grid(faces="both", Pe=[0.1, 10.0]), store=tmp_path / "p.h5",
                   discretization=FAST, workers=2)
    assert report.computed == 4 and report.failed == 0
    _assert_same_results(report.rows, serial)


class _CrashingPool(__import__("concurrent.futures").futures.ProcessPoolExecutor):
    """A pool whose worker dies (os._exit) on the point Pe = 1, breaking the pool."""

    def submit(self, fn, problem, *args):
        if problem.peclet == 1.0:
            return super().submit(os._exit, 3)
        return super().submit(fn, problem, *args)


@pytest.mark.integration
def test_broken_pool_records_and_stops(tmp_path, serial):
    import multiprocessing

    path = tmp_path / "b.h5"
    with _CrashingPool(max_workers=1, mp_context=multiprocessing.get_context("spawn")) as pool:
        report = sweep(grid(Pe=[0.1, 1.0, 10.0, 100.0]), store=path, discretization=FAST,
                       executor=pool)
    assert not report.ok and report.failed >= 1
    crashed = [r for r in report.rows if r["Pe"] == 1.0]
    assert crashed and crashed[0]["status"] == "failed" and "BrokenProcessPool" in crashed[0]["error"]
    assert len(report.rows) + report.unfinished == 4
    again = sweep(grid(Pe=[0.1, 1.0, 10.0, 100.0]), store=path, discretization=FAST)
    assert again.ok and len(load_sweep(path)) == 4


@pytest.mark.integration
def test_dask_local_cluster_equals_serial(tmp_path, serial):
    distributed = pytest.importorskip(
        "distributed", reason="dask.distributed is not installed (pip install 'ngcrack[dask]')")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        report = sweep(grid(faces="both", Pe=[0.1, 10.0]), store=tmp_path / "d.h5",
                       discretization=FAST, scheduler=cluster.scheduler_address)
    assert report.computed == 4 and report.failed == 0
    _assert_same_results(report.rows, serial)
    assert {r["host"] for r in report.rows}  # provenance from the workers


@pytest.mark.integration
def test_scheduler_without_dask_is_one_line(tmp_path, refused, monkeypatch):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "distributed" else real(name, *a))
    refused(["sweep", "--Pe", "1", "--store", tmp_path / "s.h5", "--scheduler", "tcp://x:1"],
            "pip install 'ngcrack[dask]'")


@pytest.mark.integration
def test_zone_is_a_choice_held_fixed(tmp_path, capsys):
    # grid(zone="impermeable") and `sweep --zone impermeable` read the zone as a choice, not as
    # numbers (they were refused: "'impermeable' is not a number")
    points = grid(Pe="1,10", lc=1e-2, zone="impermeable")
    assert [(p.peclet, p.zone, p.cohesive_length) for p in points] == [(1.0, "impermeable", 1e-2),
                                                                        (10.0, "impermeable", 1e-2)]
    with pytest.raises(ValueError, match="zone = 'wet' is not one of"):
        grid(Pe=1, lc=1e-2, zone="wet")
    rc = main(["sweep", "--Pe", "1", "--lc", "1e-2", "--zone", "impermeable", "--order", "1",
               "--store", str(tmp_path / "z.h5"), "--json", "--quiet"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    (row,) = json.loads(out)
    assert row["status"] == "ok" and row["zone"] == "impermeable" and row["lc"] == 1e-2
