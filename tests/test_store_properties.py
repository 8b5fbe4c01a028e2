"""A property of the sweep store (hypothesis): whatever sequence of valid and invalid sweep calls,
SIGKILLed sweeps, rows spoilt by another writer and ``check_store(drop=True)`` runs against one
store, with readers reading while the killed sweeps write, every committed good point stays
readable with its value, and only the spoilt rows are left out (each with a warning naming it).

The solve is a fake that returns a small Result at once (the store is what is tested), so an
example takes a fraction of a second; a killed sweep runs in a forked child that SIGKILLs itself
in the middle of its k-th solve.  Examples are derandomised.
"""

from __future__ import annotations

import contextlib
import math
import os
import signal
import sqlite3
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import ngcrack as nc
from ngcrack.errors import SolveError
from ngcrack.io.sweepstore import check_store, point_key, read_records
from ngcrack.result import Profiles, Result
from ngcrack.studies.sweep import load_sweep, sweep, sweep_table

pytestmark = pytest.mark.integration

PES = (0.01, 0.1, 1.0, 10.0, 100.0)
DISCS = (nc.Discretization(order=1), nc.Discretization(order=2))
CONTROL: dict = {"fail": set(), "kill_at": None, "calls": 0}
"""What the fake solve does: fail at these Pe, SIGKILL its process at the kill_at-th call."""


def value(pe: float, order: int) -> float:
    """The fake J*/J_e of a point."""
    return 0.6 + 0.01 * math.log10(pe) + 1e-3 * order


def fake_solve(problem, disc, **kwargs) -> Result:
    CONTROL["calls"] += 1
    if CONTROL["kill_at"] is not None and CONTROL["calls"] >= CONTROL["kill_at"]:
        os.kill(os.getpid(), signal.SIGKILL)
    if problem.peclet in CONTROL["fail"]:
        raise SolveError("fake failure")
    x = np.linspace(-1.0, 1.0, 4)
    return Result(problem=problem, discretization=disc, J_over_Je=value(problem.peclet, disc.order),
                  KI_over_Ke=0.8, J_domains=np.array([0.6]), jintegral_radii=(0.3,), J_spread=0.0,
                  ndof=10 * disc.order, timings={"wall_s": 0.0},
                  profiles=Profiles(x1=x, opening=x, sigma22=x, mu=x), fields=None)


class Model:
    """What the store must hold: ``points`` {key: (status, J or None)}, ``spoilt`` {key: the
    status of the row before it was spoilt (a failed row is solved again by a sweep)}."""

    def __init__(self):
        self.points: dict[str, tuple[str, float | None]] = {}
        self.spoilt: dict[str, str] = {}

    def solved(self, pe, disc, failed: bool) -> None:
        key = point_key(nc.StripProblem(peclet=pe), disc)
        self.spoilt.pop(key, None)
        self.points[key] = ("failed", None) if failed else ("ok", value(pe, disc.order))


def check_readable(path: Path, model: Model, *, at_least: bool = False) -> None:
    """Every good point of the model reads with its value, the spoilt ones are left out with a
    warning each; ``at_least``: a snapshot taken while a sweep writes (more points may come)."""
    if not path.exists():
        assert not model.points
        return
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        records = read_records(path, profiles=True)
        rows = load_sweep(path)
        table = sweep_table(path, all_discretizations=True)
    left_out = {key for key in model.spoilt if any(key in str(w.message) for w in caught)}
    assert left_out == set(model.spoilt)
    assert not set(model.spoilt) & set(records)
    for key, (status, j) in model.points.items():
        assert key in records, key
        if at_least and status == "failed":
            continue  # a sweep writing now may solve it again
        assert records[key].status == status
        if j is not None:
            assert records[key].result.J_over_Je == j and len(records[key].result.profiles.x1) == 4
    if not at_least:  # no sweep writes: the three reads saw the same store
        assert set(records) == set(model.points)
        assert len(rows) == len(records) == len(table.get("key", ()))


STEPS = st.lists(st.one_of(
    st.tuples(st.just("sweep"), st.lists(st.sampled_from(PES), min_size=1, max_size=4),
              st.sampled_from([0, 1]), st.sets(st.sampled_from(PES), max_size=2)),
    st.tuples(st.just("bad"), st.sampled_from(["unpaired", "not-a-problem", "wrong-type", "tol-and-disc"])),
    st.tuples(st.just("kill"), st.lists(st.sampled_from(PES), min_size=1, max_size=5, unique=True),
              st.sampled_from([0, 1]), st.integers(1, 4)),
    st.tuples(st.just("spoil"), st.integers(0, 20)),
    st.tuples(st.just("drop"),),
), min_size=1, max_size=6)


def todo(pes, disc, model: Model) -> list[float]:
    """The points a sweep solves, in order: each once, not those stored as ok (a spoilt row
    keeps its status: an ok one is solved again only after a drop), failed ones again."""
    out = []
    for pe in dict.fromkeys(pes):
        key = point_key(nc.StripProblem(peclet=pe), disc)
        status = model.spoilt.get(key) or model.points.get(key, ("failed",))[0]
        if status == "failed":
            out.append(pe)
    return out


def run_step(step, path: Path, model: Model) -> None:
    kind = step[0]
    if kind == "sweep":
        _, pes, d, fail = step
        CONTROL.update(fail=set(fail), kill_at=None, calls=0)
        sweep([nc.StripProblem(peclet=pe) for pe in pes], store=path, discretization=DISCS[d], progress=False)
        for pe in todo(pes, DISCS[d], model):
            model.solved(pe, DISCS[d], pe in fail)
    elif kind == "bad":
        before = set(read_records(path)) if path.exists() else set()
        with pytest.raises((TypeError, ValueError)):
            if step[1] == "unpaired":
                sweep([nc.StripProblem(peclet=1.0), nc.TipProblem()], store=path, discretization=DISCS[0])
            elif step[1] == "not-a-problem":
                sweep([nc.StripProblem(peclet=1.0), "Pe=1"], store=path)
            elif step[1] == "wrong-type":
                sweep([nc.StripProblem(peclet=1.0)], store=path, discretization={"order": 1})
            else:
                sweep([nc.StripProblem(peclet=1.0)], store=path, discretization=DISCS[0], tol=1e-4)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            assert (set(read_records(path)) if path.exists() else set()) == before
    elif kind == "kill":
        _, pes, d, k = step
        disc = DISCS[d]
        pid = os.fork()
        if pid == 0:  # the child: a sweep that SIGKILLs itself in its k-th solve
            code = 0
            try:
                CONTROL.update(fail=set(), kill_at=k, calls=0)
                warnings.simplefilter("ignore")
                sweep([nc.StripProblem(peclet=pe) for pe in pes], store=path, discretization=disc, progress=False)
            except BaseException as exc:
                (path.parent / "child-error").write_text(f"{type(exc).__name__}: {exc}")
                code = 1
            finally:
                os._exit(code)
        while True:  # read while the child writes
            done, status = os.waitpid(pid, os.WNOHANG)
            check_readable(path, model, at_least=True)
            if done:
                break
            time.sleep(0.005)
        assert os.waitstatus_to_exitcode(status) in (0, -signal.SIGKILL), \
            (path.parent / "child-error").read_text()
        for pe in todo(pes, disc, model)[:k - 1]:  # solved and committed before the k-th solve
            model.solved(pe, disc, False)
    elif kind == "spoil":
        good = sorted(model.points)
        if not good:
            return
        key = good[step[1] % len(good)]
        with contextlib.closing(sqlite3.connect(path)) as db, db:  # as another version might write it
            db.execute("UPDATE points SET discretization = ? WHERE key = ?", ('{"no_such_field": 1}', key))
        model.spoilt[key] = model.points.pop(key)[0]
    elif kind == "drop":
        if not path.exists():
            return
        found = check_store(path, drop=True)
        assert set(found.damaged) == set(model.spoilt) and found.ok
        model.spoilt.clear()


@pytest.mark.skipif(not hasattr(os, "fork"), reason="the killed sweeps run in a forked child")
@settings(max_examples=20, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(steps=STEPS)
def test_every_committed_good_point_stays_readable(monkeypatch, steps):
    monkeypatch.setattr("ngcrack.api.solve", fake_solve)
    with tempfile.TemporaryDirectory(prefix="ngcrack-store-") as tmp:
        path = Path(tmp) / "s.sqlite"
        model = Model()
        for step in steps:
            run_step(step, path, model)
            check_readable(path, model)
