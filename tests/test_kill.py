"""Kill ``ngcrack run --output`` and ``ngcrack sweep --store`` at random moments with
SIGKILL, SIGTERM and SIGINT (seeded random delays), then read everything back.

``run``: the result file is replaced atomically, so after any kill it holds either the
previous result or the new one, complete; a run that exited 0 wrote its result.
``sweep``: every point a reader saw committed before the signal is still there, the store
opens, and running the sweep again finishes it without solving a committed point twice.
SIGINT goes to the whole process group, as a terminal sends Ctrl-C; SIGINT and SIGTERM stop a
sweep cleanly (exit 130 / 143, no traceback, no file left beside the store: its SQLite log
folded in, its lock file removed).

Signals are sent once ``main`` runs (a run has printed its first line, a sweep holds its
store): during Python's own start-up (importing ngcrack, before ``main``) a signal gets
Python's default behaviour (a KeyboardInterrupt traceback, death by SIGTERM), and nothing
has been written yet.

Counts go to the ``reliability`` tally: faults injected (kills by signal) and results lost
(must stay 0).  A few trials here (about a minute on 2 busy cores); ``--runslow`` runs more.
"""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import time

import h5py
import pytest

import ngcrack as nc
from ngcrack.io.sweepstore import SweepStore, export_hdf5, read_records
from ngcrack.studies.grid import grid
from ngcrack.studies.sweep import load_sweep, sweep

pytestmark = pytest.mark.integration

ENV = dict(os.environ, OPENBLAS_NUM_THREADS="1")
SIGNALS = (signal.SIGKILL, signal.SIGTERM, signal.SIGINT)
PE = [0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0]


def _tally(reliability, name, n=1):
    reliability[name] = reliability.get(name, 0) + n


def _default_sigint():
    # a shell without job control starts background commands with SIGINT ignored, and
    # children inherit that: give the child Ctrl-C as a terminal would
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _ignore_sigint():
    # the scenario of nohup / `&` without job control: SIGINT ignored, SIGTERM at its default.  SIGTERM
    # is reset explicitly: a test runner whose own SIGTERM is ignored (an earlier test of the same
    # session can leave it so) would hand SIG_IGN down, and ngcrack rightly keeps an inherited ignore
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _start(*args, cwd, preexec=_default_sigint):
    # a session of its own: the signal can go to the whole group, as from a terminal
    return subprocess.Popen([sys.executable, "-m", "ngcrack.cli.main", *map(str, args)], cwd=cwd,
                            env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, preexec_fn=preexec)


def _signal_group(proc, sig):
    try:
        os.killpg(proc.pid, sig)
    except ProcessLookupError:  # finished meanwhile
        pass


def _lock_holder(lock) -> int | None:
    try:
        return int(lock.read_text().split()[0])
    except (OSError, IndexError, ValueError):
        return None


def _beside(path) -> list[str]:
    """Files the store ``path`` left beside itself (log, lock, temporaries)."""
    return sorted(p.name for p in path.parent.iterdir() if path.name in p.name and p != path)


def _committed_keys(path) -> set:
    try:
        return set(read_records(path))
    except (FileNotFoundError, ValueError):  # ValueError: not created yet
        return set()


# -- ngcrack run --output ------------------------------------------------------------------------
def _run_trials(tmp_path, reliability, trials, seed):
    rng = random.Random(seed)
    target = tmp_path / "run.h5"
    first = _start("run", "--Pe", 1.0, "--order", 1, "--no-tip-fields", "--quiet", "--output",
                   target, cwd=tmp_path)
    _, err = first.communicate(timeout=300)
    assert first.returncode == 0, err
    previous = nc.load_result(target).problem.peclet
    lost = stopped = 0
    for trial in range(trials):
        sig = SIGNALS[trial % len(SIGNALS)]
        pe = 2.0 + trial
        proc = _start("run", "--Pe", pe, "--order", 3, "--no-tip-fields", "--output", target,
                      cwd=tmp_path)
        started = proc.stderr.readline()  # main() runs: past Python's start-up (see below)
        assert started.startswith("ngcrack: solving"), started + proc.stderr.read()
        # mesh, solve (about 1 s), write: a random moment (the first trial at once, so that at
        # least one signal surely arrives before the run ends)
        time.sleep(rng.uniform(0.0, 1.5) if trial else 0.0)
        _signal_group(proc, sig)
        _, err = proc.communicate(timeout=120)
        _tally(reliability, f"faults injected: kill ngcrack run ({signal.Signals(sig).name})")
        if proc.returncode != 0:
            _tally(reliability, "kills that stopped a run before it finished")
            stopped += 1
        assert "Traceback" not in err, err
        try:
            back = nc.load_result(target)
        except (ValueError, OSError):
            back = None
        expected = {previous, pe} if proc.returncode != 0 else {pe}
        if back is None or back.problem.peclet not in expected:
            lost += 1
            print(f"lost: trial {trial}, {signal.Signals(sig).name}, rc {proc.returncode}, "
                  f"found {None if back is None else back.problem.peclet}, expected {expected}")
            continue
        assert back.fields is not None and len(back.fields.coefficients) == back.ndof
        if proc.returncode == 0:
            assert back.problem.peclet == pe
        else:
            assert proc.returncode in (-signal.SIGKILL, 130, 143, -signal.SIGTERM, -signal.SIGINT), \
                (proc.returncode, err)
        previous = back.problem.peclet
        # a kill inside save_result may leave its temporary file; never a second result file
        assert {p.name for p in tmp_path.iterdir() if not p.name.endswith(".tmp")} == {"run.h5"}
    _tally(reliability, "results lost", lost)
    assert lost == 0
    assert stopped, "no signal arrived before a run finished: the trials tested nothing"


_TRAPPED_SAVE = r"""
import signal, sys, time
import ngcrack as nc
import ngcrack.io.results as st

r = nc.solve(nc.StripProblem(peclet=2.0), nc.Discretization(order=1))
real = st._write


def trapped(h5, result, provenance_attrs=None):  # the new file half written, then stopped
    real(h5, result, provenance_attrs)
    h5.flush()
    print("TRAP", flush=True)
    time.sleep(120)


st._write = trapped
nc.save_result(sys.argv[1], r)
"""


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT])
def test_kill_inside_save_result_keeps_the_old_file(tmp_path, reliability, sig):
    """Deterministic: the signal arrives while the new result is being written."""
    target = tmp_path / "run.h5"
    nc.save_result(target, nc.solve(nc.StripProblem(peclet=1.0), nc.Discretization(order=1)))
    proc = subprocess.Popen([sys.executable, "-c", _TRAPPED_SAVE, str(target)], cwd=tmp_path,
                            env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=_default_sigint)
    assert proc.stdout.readline().strip() == "TRAP", proc.stderr.read()
    temporaries = list(tmp_path.glob(".run.h5.*.tmp"))
    assert len(temporaries) == 1 and temporaries[0].stat().st_size > 0  # really mid-write
    proc.send_signal(sig)
    proc.communicate(timeout=60)
    _tally(reliability, f"faults injected: kill inside save_result ({signal.Signals(sig).name})")
    back = nc.load_result(target)
    lost = int(back.problem.peclet != 1.0)
    _tally(reliability, "results lost", lost)
    assert not lost
    left = list(tmp_path.glob(".run.h5.*.tmp"))
    assert left == (temporaries if sig == signal.SIGKILL else [])  # SIGINT cleans up


def test_kill_run_at_random_moments(tmp_path, reliability):
    _run_trials(tmp_path, reliability, trials=3, seed=10)


@pytest.mark.slow
def test_kill_run_at_random_moments_many(tmp_path, reliability):
    _run_trials(tmp_path, reliability, trials=15, seed=11)


# -- ngcrack sweep --store ----------------------------------------------------------------------
def _sweep_trials(tmp_path, reliability, trials, seed, workers=None):
    rng = random.Random(seed)
    path = tmp_path / "s.h5"
    extra = ["--workers", workers] if workers else []
    seen_before = set()
    lost = stopped = 0
    for trial in range(trials):
        sig = SIGNALS[trial % len(SIGNALS)]
        proc = _start("sweep", "--Pe", ",".join(map(str, PE)), "--faces", "both", "--order", 1,
                      "--quiet", "--store", path, *extra, cwd=tmp_path)
        while _lock_holder(tmp_path / "s.h5.lock") != proc.pid and proc.poll() is None:
            time.sleep(0.02)  # until main() runs and holds the store
        # a random moment; the first trial right after its first new commit, so that at least
        # one signal surely arrives mid-sweep (14 points of about 0.4 s)
        deadline = time.monotonic() + (rng.uniform(0.0, 3.0) if trial else 600.0)
        seen = set(seen_before)
        while time.monotonic() < deadline and proc.poll() is None:
            seen |= _committed_keys(path)  # what a reader saw committed before the signal
            if not trial and len(seen) > len(seen_before):
                break
            time.sleep(0.05)
        _signal_group(proc, sig)
        _, err = proc.communicate(timeout=120)
        _tally(reliability, f"faults injected: kill ngcrack sweep ({signal.Signals(sig).name}"
                            f"{', pool' if workers else ''})")
        assert "Traceback" not in err, err
        # A signal that lands after main() returned, while the interpreter exits, finds Python's
        # handlers reset to the default (CPython's finalisation does that), so the process dies
        # of it, silently (a shell shows 128 + sig, as for 130 and 143): then the sweep had
        # finished, every point committed and the store closed (checked below).
        at_exit = sig != signal.SIGKILL and proc.returncode == -sig and not err.strip()
        if proc.returncode != 0 and not at_exit:
            _tally(reliability, "kills that stopped a sweep before it finished")
            stopped += 1
        if proc.returncode != -signal.SIGKILL:  # 0: it finished before the signal
            if not at_exit:
                assert proc.returncode in (0, 130 if sig == signal.SIGINT else 143), (proc.returncode, err)
            assert _beside(path) == []  # a clean stop folds the log in and removes the lock
        records = read_records(path)  # no writer now: consistent and complete
        if at_exit:
            assert len(records) == 2 * len(PE), (proc.returncode, len(records))
        lost += len(seen - set(records))
        with h5py.File(export_hdf5(path, tmp_path / "export.h5"), "r") as h5:
            assert h5.attrs["format"] == "ngcrack-sweep" and len(h5["points"]) == len(records)
        for rec in records.values():
            assert rec.status == "ok" and rec.computations == 1, rec  # nothing solved twice
        seen_before = set(records)
        if len(records) == 2 * len(PE):  # finished: start again from an empty store
            for p in tmp_path.glob("s.h5*"):
                p.unlink()
            seen_before = set()
    # the last store resumes to the full set
    report = sweep(grid(faces="both", Pe=PE), store=path, discretization=nc.Discretization(order=1))
    assert report.skipped == len(seen_before) and len(report.rows) == 2 * len(PE)
    assert all(r["computations"] == 1 for r in load_sweep(path))
    with SweepStore(path):  # the lock is free
        pass
    assert _beside(path) == []
    _tally(reliability, "results lost", lost)
    assert lost == 0
    assert stopped, "no signal arrived before a sweep finished: the trials tested nothing"


def test_kill_sweep_at_random_moments(tmp_path, reliability):
    _sweep_trials(tmp_path, reliability, trials=3, seed=20)


def test_ctrl_c_to_the_process_group_of_a_pool_sweep(tmp_path, reliability):
    """SIGINT to the group reaches the workers too (they ignore it); the sweep exits 130."""
    path = tmp_path / "s.h5"
    proc = _start("sweep", "--Pe", ",".join(map(str, PE)), "--order", 1, "--workers", 2,
                  "--store", path, cwd=tmp_path)
    deadline = time.monotonic() + 180
    seen = set()
    while len(seen) < 2 and time.monotonic() < deadline and proc.poll() is None:
        seen |= _committed_keys(path)
        time.sleep(0.05)
    assert len(seen) >= 2, proc.communicate()[1]
    _signal_group(proc, signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    _tally(reliability, "faults injected: kill ngcrack sweep (SIGINT to the group, pool)")
    assert proc.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err and "KeyboardInterrupt" not in err, err
    records = read_records(path)
    _tally(reliability, "results lost", len(seen - set(records)))
    assert seen <= set(records)
    assert _beside(path) == []


def test_sigterm_with_sigint_ignored_stops_a_sweep_cleanly(tmp_path, reliability):
    """Started with SIGINT ignored (``nohup``, ``&`` without job control): SIGTERM still stops
    the sweep after saving what finished, exit 143."""
    path = tmp_path / "s.h5"
    # 31 points (about 2 s of solves after the first two), so that the signal arrives mid-sweep:
    # the 7 points of PE finished in 0.5 s on an idle machine, before the signal
    proc = _start("sweep", "--Pe", "1e-3:1e3:5", "--order", 1, "--store", path,
                  cwd=tmp_path, preexec=_ignore_sigint)
    seen = set()
    deadline = time.monotonic() + 180
    while len(seen) < 2 and time.monotonic() < deadline and proc.poll() is None:
        seen |= _committed_keys(path)
        time.sleep(0.05)
    assert len(seen) >= 2, proc.communicate()[1]
    assert proc.poll() is None, "the sweep finished before the signal: make it longer"
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    _tally(reliability, "faults injected: kill ngcrack sweep (SIGTERM, SIGINT ignored)")
    assert proc.returncode == 143 and "terminated" in err and "Traceback" not in err, err
    records = read_records(path)
    _tally(reliability, "results lost", len(seen - set(records)))
    assert seen <= set(records) and _beside(path) == []


@pytest.mark.slow
def test_kill_sweep_at_random_moments_many(tmp_path, reliability):
    _sweep_trials(tmp_path, reliability, trials=12, seed=21)


@pytest.mark.slow
def test_kill_pool_sweep_at_random_moments_many(tmp_path, reliability):
    _sweep_trials(tmp_path, reliability, trials=6, seed=22, workers=2)


@pytest.mark.parametrize("sigint", ["ignored", "default"])
def test_sigterm_during_a_commit_is_delivered_after_it(sigint):
    """A SIGTERM that comes while a store commit holds interrupts back stops the sweep once the
    commit is done, whether SIGINT was ignored at the start (nohup, &) or not.  With only SIGINT
    held, the SIGTERM handler raised a SIGINT that the hold took, and that was then ignored: the
    sweep ran to its end with exit 0 (seen once in test_sigterm_with_sigint_ignored_stops_a_sweep_cleanly
    on a loaded machine)."""
    from ngcrack.cli.common import TERMINATED, on_sigterm
    from ngcrack.io.sweepstore import interrupts_deferred

    previous = signal.signal(signal.SIGINT, signal.SIG_IGN if sigint == "ignored" else signal.default_int_handler)
    previous_term = signal.signal(signal.SIGTERM, on_sigterm)
    TERMINATED.clear()
    committed = False
    try:
        with pytest.raises(KeyboardInterrupt):
            with interrupts_deferred():
                signal.raise_signal(signal.SIGTERM)
                committed = True  # the commit runs to its end first
        assert committed and TERMINATED == [signal.SIGTERM]
        assert signal.getsignal(signal.SIGTERM) is on_sigterm  # the handlers are back
    finally:
        signal.signal(signal.SIGINT, previous)
        signal.signal(signal.SIGTERM, previous_term)
        TERMINATED.clear()
