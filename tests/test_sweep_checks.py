"""The sweep store against bad calls and bad rows (issue 33): an unpaired point is refused before
anything is committed, a row that cannot be decoded is left out with a warning (and listed and
dropped by ``--check``), tables along Pe with one row per problem, a report where a store goes,
an unguarded script with workers, folders that do not exist, the faces alias, the closed forms'
rule for nu.

Fast: synthetic points (no solve) unless a test says otherwise.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import sqlite3
import subprocess
import sys

import numpy as np
import pytest

import ngcrack as nc
from ngcrack.cli.main import main
from ngcrack.io.sweepstore import PointRecord, SweepStore, check_store, point_key, point_provenance, read_records
from ngcrack.result import Profiles, Result
from ngcrack.studies.sweep import load_sweep, sweep, sweep_table

FAST = nc.Discretization(order=1)
ENV = dict(os.environ, OPENBLAS_NUM_THREADS="1")


def synthetic(pe, disc=FAST, *, ndof=10, faces="immersed"):
    """A point as a sweep stores it, without solving."""
    problem = nc.StripProblem(peclet=pe, faces=faces)
    x = np.linspace(-1.0, 1.0, 5)
    result = Result(problem=problem, discretization=disc, J_over_Je=0.6 + 0.01 * math.log10(pe),
                    KI_over_Ke=0.8, J_domains=np.array([0.6, 0.6]), jintegral_radii=(0.3, 0.5),
                    J_spread=0.0, ndof=ndof, timings={"wall_s": 0.1},
                    profiles=Profiles(x1=x, opening=x, sigma22=x, mu=x), fields=None)
    return PointRecord(key=point_key(problem, disc), status="ok", problem=problem, discretization=disc,
                       provenance=point_provenance(), result=result)


def _spoil(path, key, column="discretization", value='{"length": 1, "no_such_field": 2}') -> None:
    """Write ``value`` into one column of one row, as another version or a damaged disk might."""
    with contextlib.closing(sqlite3.connect(path)) as db, db:
        db.execute(f"UPDATE points SET {column} = ? WHERE key = ?", (value, key))


# -- a bad call commits nothing ------------------------------------------------------------------
@pytest.mark.integration
def test_an_unpaired_point_is_refused_before_anything_is_committed(tmp_path):
    """Issue 33: a tip grid with the strip's Discretization was committed and made the store
    unreadable.  It is refused first, with the message solve gives, and the store is unchanged."""
    path = tmp_path / "s.sqlite"
    with SweepStore(path) as store:
        store.commit(synthetic(1.0))
    tip = nc.grid("tip", lc_over_lss=[10])
    with pytest.raises(TypeError) as by_solve:
        nc.solve(tip[0], nc.Discretization())
    for points, kwargs in ((tip, {"discretization": nc.Discretization()}),
                           ([(tip[0], nc.Discretization())], {})):
        with pytest.raises(TypeError) as by_sweep:
            sweep(points, store=path, **kwargs)
        assert str(by_sweep.value) == str(by_solve.value)
    assert list(read_records(path)) == [synthetic(1.0).key]


# -- a bad row fails only itself -----------------------------------------------------------------
@pytest.mark.integration
def test_a_row_that_cannot_be_decoded_is_left_out_with_a_warning(tmp_path, capsys):
    path = tmp_path / "s.sqlite"
    good, bad = synthetic(1.0), synthetic(10.0)
    with SweepStore(path) as store:
        store.commit(good)
        store.commit(bad)
    _spoil(path, bad.key)
    for reader in (read_records, load_sweep, sweep_table):
        with pytest.warns(UserWarning, match=f"point {bad.key} cannot be read \\(TypeError: .*no_such_field"):
            got = reader(path)
        assert len(got["Pe"] if isinstance(got, dict) and "Pe" in got else got) == 1
    with pytest.warns(UserWarning, match=bad.key):
        assert sweep_table(path)["Pe"].tolist() == [1.0]
    found = check_store(path)
    assert (found.points, list(found.damaged), found.ok) == (2, [bad.key], False)
    # the command line lists it, exit 1; --drop deletes it, exit 0; then the store is sound
    assert main(["sweep", "--check", str(path), "--json"]) == 1
    out, err = capsys.readouterr()
    assert json.loads(out)["damaged"] == found.damaged and "1 cannot be read (--drop deletes them)" in err
    assert main(["sweep", "--check", str(path), "--drop", "--quiet"]) == 0
    out, err = capsys.readouterr()
    assert out.startswith(bad.key) and err == ""
    assert check_store(path).damaged == {} and list(read_records(path)) == [good.key]
    assert main(["sweep", "--check", str(path)]) == 0
    assert main(["sweep", "--drop", "--Pe", "1", "--store", str(path)]) == 2
    assert "--drop goes with --check" in capsys.readouterr().err


@pytest.mark.integration
@pytest.mark.parametrize("column, value", [("result", "{not json"), ("problem", '{"model": "cube"}'),
                                           ("profiles", b"\x00" * 3), ("provenance", "[1, 2")])
def test_every_kind_of_damaged_row_is_one_warning(tmp_path, column, value):
    path = tmp_path / "s.sqlite"
    recs = [synthetic(pe) for pe in (0.1, 1.0, 10.0)]
    with SweepStore(path) as store:
        for rec in recs:
            store.commit(rec)
    _spoil(path, recs[1].key, column, value)
    with pytest.warns(UserWarning, match=recs[1].key):
        assert list(read_records(path)) == [recs[0].key, recs[2].key]
    assert list(check_store(path).damaged) == [recs[1].key]


@pytest.mark.integration
def test_cli_check_of_what_is_not_a_store_is_one_line(tmp_path, capsys):
    for path in (tmp_path / "missing.sqlite", tmp_path):
        assert main(["sweep", "--check", str(path)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and f"--check = {str(path)!r}" in err


# -- tables in the order people plot -------------------------------------------------------------
@pytest.mark.integration
def test_a_table_runs_along_pe_whatever_each_point_s_discretisation(tmp_path):
    """Issue 33: a --tol sweep gives each Pe its own order; rows sorted by order before Pe came
    back as Pe = 0.01, 0.1, 0.001, 1, ...  They run along Pe now."""
    path = tmp_path / "s.sqlite"
    pes = [10.0 ** k for k in range(-3, 7)]
    with SweepStore(path) as store:
        for i, pe in enumerate(reversed(pes)):
            store.commit(synthetic(pe, nc.Discretization(order=1 + i % 3)))
    table = sweep_table(path)
    assert table["Pe"].tolist() == pes and len(set(table["order"])) == 3
    assert np.all(np.diff(table["J_over_Je"]) > 0)


@pytest.mark.integration
def test_one_row_per_problem_the_one_with_the_most_dofs(tmp_path):
    path = tmp_path / "s.sqlite"
    fine, coarse = nc.Discretization(order=3), nc.Discretization(order=2)
    with SweepStore(path) as store:
        store.commit(synthetic(1.0, fine, ndof=300))
        store.commit(synthetic(1.0, coarse, ndof=100))  # later, but fewer dofs
        store.commit(synthetic(3.0, coarse, ndof=100))
        store.commit(PointRecord(key=point_key(nc.StripProblem(peclet=3.0), fine), status="failed",
                                 problem=nc.StripProblem(peclet=3.0), discretization=fine,
                                 provenance=point_provenance(), error="SolveError: x"))
    table = sweep_table(path)
    assert table["Pe"].tolist() == [1.0, 3.0]
    assert table["order"].tolist() == [3, 2]  # the most dofs; a finished point before a failed one
    assert table["discretizations"].tolist() == [2, 2]
    assert [json.loads(d)["order"] for d in table["discretization"]] == [3, 2]
    every = sweep_table(path, all_discretizations=True)
    assert every["Pe"].tolist() == [1.0, 1.0, 3.0, 3.0] and "discretizations" not in every
    with pytest.raises(TypeError, match="all_discretizations"):
        sweep_table(path, all_discretizations=1)


@pytest.mark.integration
def test_a_report_goes_where_a_store_goes(tmp_path, monkeypatch):
    """The README's nc.sweep_table(nc.sweep(...)) raised TypeError: ... got SweepReport."""
    monkeypatch.setattr("ngcrack.api.solve", lambda problem, disc, **kw: synthetic(problem.peclet, disc).result)
    path = tmp_path / "s.sqlite"
    with SweepStore(path) as store:
        store.commit(synthetic(0.5))  # in the store, not in the report
    report = sweep(nc.grid(Pe=[10.0, 1.0]), store=path, discretization=FAST)
    assert sweep_table(report)["Pe"].tolist() == [1.0, 10.0]
    assert [r["Pe"] for r in load_sweep(report)] == [0.5, 10.0, 1.0]
    assert list(read_records(report)) == list(read_records(path))
    with pytest.raises(TypeError, match="SweepReport"):
        sweep_table(3)


# -- an unguarded script with workers ------------------------------------------------------------
_SCRIPT = """import ngcrack as nc
{indent}nc.sweep(nc.grid(Pe=[1.0]), store="s.sqlite", workers=2, discretization=nc.Discretization(order=1))
"""


@pytest.mark.integration
def test_workers_in_an_unguarded_script_are_refused_in_one_line(tmp_path):
    """Issue 33: every point failed with BrokenProcessPool and the children printed
    StoreLockedError tracebacks.  Now one line says what to add, before any process starts."""
    script = tmp_path / "run_sweep.py"
    script.write_text(_SCRIPT.format(indent=""))
    proc = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=ENV, capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 1
    last = proc.stderr.strip().splitlines()[-1]
    assert last == ("RuntimeError: run_sweep.py, line 2: worker processes (spawn) import run_sweep.py "
                    "again and would run this line again; put the sweep under "
                    "'if __name__ == \"__main__\":' in run_sweep.py"), proc.stderr
    assert "StoreLockedError" not in proc.stderr and "BrokenProcessPool" not in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run_sweep.py"]  # no store either


@pytest.mark.unit
@pytest.mark.parametrize("code, refused", [
    ("print(unguarded_main())", True),
    ("if __name__ == '__main__':\n    print(unguarded_main())", False),
    ("def go():\n    print(unguarded_main())\nif '__main__' == __name__:\n    go()", False),
    ("def go():\n    print(unguarded_main())\ngo()", True),
])
def test_the_guard_is_read_from_the_running_statement(tmp_path, code, refused):
    script = tmp_path / "s.py"
    script.write_text(f"from ngcrack.studies.executors import unguarded_main\n{code}\n")
    out = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=ENV, capture_output=True,
                         text=True, timeout=60, check=True).stdout
    assert (out.strip() != "None") == refused, out
    out = subprocess.run([sys.executable, "-c", script.read_text()], cwd=tmp_path, env=ENV,
                         capture_output=True, text=True, timeout=60, check=True).stdout
    assert out.strip() == "None"  # python -c: nothing for spawn to import again


# -- folders that do not exist -------------------------------------------------------------------
@pytest.mark.integration
def test_no_writer_creates_a_folder(tmp_path, capsys):
    missing = tmp_path / "no" / "such"
    result = synthetic(1.0).result
    with pytest.raises(FileNotFoundError, match=f"the folder {missing} does not exist"):
        sweep([nc.StripProblem(peclet=1.0)], store=missing / "s.sqlite")
    with pytest.raises(FileNotFoundError, match=f"the folder {missing} does not exist"):
        nc.save_result(missing / "r.h5", result)
    path = tmp_path / "s.sqlite"
    with SweepStore(path) as store:
        store.commit(synthetic(1.0))
    with pytest.raises(FileNotFoundError, match=f"the folder {missing} does not exist"):
        nc.export_hdf5(path, missing / "e.h5")
    assert main(["sweep", "--Pe", "1", "--store", str(missing / "s.sqlite")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"the folder {missing} does not exist" in err
    assert not (tmp_path / "no").exists()


@pytest.mark.integration
def test_export_vtk_creates_no_folder(tmp_path):
    result = nc.solve(nc.StripProblem(peclet=1.0), FAST)
    missing = tmp_path / "no"
    with pytest.raises(FileNotFoundError, match=f"the folder {missing} does not exist"):
        nc.export_vtk(result, missing / "f.vtu")
    assert not missing.exists()


# -- one rule for nu, one name for the faces -----------------------------------------------------
@pytest.mark.unit
@pytest.mark.parametrize("quantity", ["J_slow", "J_fast", "KI_slow", "KI_fast", "KI_tip_model"])
def test_closed_forms_refuse_what_the_problem_refuses(quantity):
    with pytest.raises(ValueError) as by_problem:
        nc.StripProblem(peclet=1.0, poisson_ratio=0.5)
    for nu in (0.5, -0.1):
        with pytest.raises(ValueError, match="poisson_ratio"):
            nc.closed_form(quantity, nu)
    with pytest.raises(ValueError) as by_limit:
        nc.closed_form(quantity, 0.5)
    assert str(by_limit.value) == str(by_problem.value)
    with pytest.raises(ValueError, match="condition"):
        nc.closed_form(quantity, 0.3, "plane")
    assert nc.closed_form("J_slow", 0.0) == 0.5


@pytest.mark.unit
def test_impermeable_faces_are_the_not_immersed_ones():
    assert nc.StripProblem(peclet=1.0, faces="impermeable") == nc.StripProblem(peclet=1.0, faces="not-immersed")
    assert nc.SheetProblem(peclet=1.0, thickness=0.1, faces="impermeable").faces == "not-immersed"
    assert [p.faces for p in nc.grid(faces=["immersed", "impermeable"], Pe=[1.0])] == ["immersed", "not-immersed"]
    with pytest.raises(ValueError, match="not available in the crack-tip model"):
        nc.TipProblem(faces="impermeable")
    with pytest.raises(ValueError, match="faces"):
        nc.StripProblem(peclet=1.0, faces="wet")


@pytest.mark.integration
def test_impermeable_faces_on_the_command_line(tmp_path, capsys, monkeypatch):
    assert main(["run", "--Pe", "1", "--faces", "impermeable", "--order", "1", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["faces"] == "not-immersed"
    monkeypatch.setattr("ngcrack.api.solve", lambda problem, disc, **kw: synthetic(problem.peclet, disc).result)
    path = tmp_path / "s.sqlite"
    assert main(["sweep", "--Pe", "1", "--faces", "impermeable", "--order", "1", "--store", str(path),
                 "--json", "--quiet"]) == 0
    assert [row["faces"] for row in json.loads(capsys.readouterr().out)] == ["not-immersed"]


@pytest.mark.unit
def test_a_pool_left_waiting_on_a_killed_workers_result_is_recorded():
    """After Ctrl-C our pool's workers are killed; one killed while it wrote its result leaves the
    pool's manager thread waiting for the rest of the message for ever, and the interpreter's exit
    would join it (the command line then ends the process at once: ngcrack.cli.main.console).
    shut_down records such a thread while it lives; a pool whose manager ends is not recorded."""
    import threading

    from ngcrack.studies.executors import WorkerPool, pool_left_stuck, shut_down

    release = threading.Event()

    class Pool(WorkerPool):  # a pool's shape without processes: its manager thread given
        def __init__(self, manager):
            self._executor_manager_thread = manager

        def shutdown(self, wait=True, *, cancel_futures=False):
            self._executor_manager_thread = None  # as ProcessPoolExecutor.shutdown does

        def processes(self):
            return []

    ending = threading.Thread(target=lambda: None)
    ending.start()
    shut_down(Pool(ending), interrupted=True)
    assert not pool_left_stuck()
    waiting = threading.Thread(target=release.wait, daemon=True)
    waiting.start()
    shut_down(Pool(waiting), interrupted=True)
    assert pool_left_stuck()
    release.set()
    waiting.join(5)
    assert not pool_left_stuck()
