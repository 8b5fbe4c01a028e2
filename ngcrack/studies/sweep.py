"""Parameter sweeps: many points through a ``concurrent.futures.Executor`` into one store.

::

    import ngcrack as nc
    points = nc.grid(faces="both", Pe="1e-3:1e6:4")          # 2 x 37 StripProblems
    report = nc.sweep(points, store="fig6.h5", workers=2,
                      discretization=nc.Discretization(order=4))
    table = nc.sweep_table("fig6.h5")                        # dict of numpy arrays

Points run in the calling thread (default), in a local process pool
(``workers=N``) or on a dask.distributed cluster (``scheduler="ADDRESS"``), or
through any ``Executor`` you pass.  Workers return a picklable :class:`Result`
(no live solution, no field snapshot) or a failure record; the calling process is
the only one that writes the store (:mod:`ngcrack.io.sweepstore`), one point at a
time as each finishes.  Points already in the store with the same problem and
discretisation are skipped, so a killed or interrupted sweep is resumed by
running it again.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import dataclasses
import itertools
import math
import multiprocessing
import os
import re
import signal
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..discretization import Discretization
from ..io.results import PROBLEMS
from ..io.sweepstore import (PointRecord, SweepStore, discretization_class, point_key, point_provenance,
                         read_records, sigint_deferred)

__all__ = ["PARAMETERS", "TABLE_AXES", "SweepParameter", "SweepReport", "SweepInterrupted",
           "InlineExecutor", "grid", "parse_values", "log_range", "sweep", "load_sweep",
           "sweep_table", "process_pool", "dask_executor"]


# -- parameters --------------------------------------------------------------------------
@dataclass(frozen=True)
class SweepParameter:
    """A problem parameter that a sweep can range over.

    ``name`` is the keyword of :func:`grid` and the column of :func:`sweep_table`
    and of ``ngcrack sweep --json``; ``option`` the command line option; ``field``
    the problem dataclass field it sets.  ``per_lss`` marks a length given in units
    of l_ss = h/Pe instead of h (field = value / Pe).
    """

    name: str
    option: str
    field: str
    help: str
    per_lss: bool = False


PARAMETERS = (
    SweepParameter("Pe", "--Pe", "peclet", "Peclet number adot h / D in [1e-10, 1e12] (plane strain [1e-4, 1e12])"),
    SweepParameter("strain", "--strain", "applied_strain", "applied strain eps_inf = Delta/h in [1e-12, 1]"),
    SweepParameter("nu", "--nu", "poisson_ratio", "drained Poisson ratio in [0, 0.5)"),
    SweepParameter("lc", "--lc", "cohesive_length", "cohesive length l_c/h in [1e-10, 10] (default: no zone)"),
    SweepParameter("lc_over_lss", "--lc-over-lss", "cohesive_length",
                   "cohesive length in units of l_ss, l_c/l_ss = l_c Pe / h", per_lss=True),
)
"""The parameters a sweep ranges over: a new one is one line here (the command line
and :func:`grid` take it from this table)."""

_BY_NAME = {p.name: p for p in PARAMETERS}

CHOICES = {"faces": ("immersed", "not-immersed"), "condition": ("stress", "strain")}
"""Choice parameters of :func:`grid`; ``"both"`` takes every choice."""


def log_range(start: float, stop: float, per_decade: int) -> list[float]:
    """``per_decade`` points per decade from ``start`` to ``stop``, both included.

    When the decades are not a whole number of steps the spacing is the nearest
    finer one that ends on ``stop``.  Values are rounded to 12 significant digits so
    that the same range always gives the same floats (and the same point keys).
    """
    for name, value in (("start", start), ("stop", stop)):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ValueError(f"log range {name} = {value!r} must be a finite number > 0")
    if stop < start:
        raise ValueError(f"log range stop = {stop!r} is below start = {start!r}")
    if isinstance(per_decade, bool) or not isinstance(per_decade, int) or per_decade < 1:
        raise ValueError(f"log range points per decade = {per_decade!r} must be an integer >= 1")
    lo, hi = math.log10(start), math.log10(stop)
    steps = math.ceil(round((hi - lo) * per_decade, 9))
    if steps == 0:
        return [float(start)]
    values = [10.0 ** (lo + k * (hi - lo) / steps) for k in range(steps + 1)]
    values[0], values[-1] = float(start), float(stop)
    return [float(f"{v:.12g}") for v in values]


_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


def parse_values(text: str, *, name: str = "value") -> list[float]:
    """``"1e-3:1e6:4"`` (a log range, see :func:`log_range`), ``"0.1,1,10"`` or ``"10"``.

    Raises ``ValueError`` naming ``name`` for anything else.
    """
    text = text.strip()
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3 or not all(re.fullmatch(_NUMBER, p.strip()) for p in parts[:2]) \
                or not re.fullmatch(r"\d+", parts[2].strip()):
            raise ValueError(f"{name} = {text!r}: a log range is START:STOP:POINTS_PER_DECADE, "
                             "e.g. 1e-3:1e6:4")
        try:
            return log_range(float(parts[0]), float(parts[1]), int(parts[2]))
        except ValueError as exc:
            raise ValueError(f"{name} = {text!r}: {exc}") from None
    values = []
    for part in text.split(","):
        try:
            values.append(float(part))
        except ValueError:
            raise ValueError(f"{name} = {text!r}: {part.strip()!r} is not a number (give a list "
                             "0.1,1,10 or a log range 1e-3:1e6:4)") from None
    return values


def _values(name, spec) -> list:
    if isinstance(spec, str):
        return parse_values(spec, name=name)
    if isinstance(spec, (list, tuple, np.ndarray, range)):
        return [v.item() if isinstance(v, np.generic) else v for v in spec]
    return [spec]


def grid(model: str = "strip", *, faces="immersed", condition="stress", **ranges) -> list:
    """Problems on the Cartesian product of parameter values.

    ``faces`` and ``condition`` are a choice, a list of them or ``"both"``; every
    other keyword is a name of :data:`PARAMETERS` (``Pe``, ``strain``, ``nu``,
    ``lc``, ``lc_over_lss``) with a number, a list or a string that
    :func:`parse_values` reads (``"1e-3:1e6:4"``), or a field of the problem class
    held fixed (``zone="permeable"``).  The order is faces, condition, then the
    keywords in the order given, the last varying fastest.  Raises ``ValueError``
    for unknown names or values the problem refuses.
    """
    if model not in PROBLEMS:
        raise ValueError(f"model = {model!r} is not one of {', '.join(map(repr, PROBLEMS))}")
    cls = PROBLEMS[model]
    fields = {f.name for f in dataclasses.fields(cls)}
    axes = {}
    for name, spec in (("faces", faces), ("condition", condition)):
        if name not in fields:
            if spec not in (None, CHOICES[name][0]):
                raise ValueError(f"{name} = {spec!r}: the {model} model has no {name}")
            continue
        if spec == "both":
            axes[name] = list(CHOICES[name])
        else:
            axes[name] = [spec] if isinstance(spec, str) else list(spec)
    for name, spec in ranges.items():
        param = _BY_NAME.get(name)
        if param is not None and name in fields:  # a field of this model by that name wins
            param = None
        if param is None and name not in fields:
            known = [p.name for p in PARAMETERS] + sorted(fields)
            raise ValueError(f"{name!r} is not a sweep parameter of the {model} model "
                             f"(known: {', '.join(known)})")
        if param is not None and param.field not in fields:
            raise ValueError(f"{name} sets {param.field}, which the {model} model does not have")
        axes[name] = _values(name, spec)
    mapped = {name: _BY_NAME[name] for name in axes if name in _BY_NAME and name not in fields}
    seen = {}
    for name in axes:
        target = mapped[name].field if name in mapped else name
        if target in seen:
            raise ValueError(f"{seen[target]} and {name} both set {target}: give one of them")
        seen[target] = name
    points = []
    for combo in itertools.product(*axes.values()):
        values = dict(zip(axes, combo))
        kwargs = {}
        for name, value in values.items():
            param = mapped.get(name)
            if param is None:
                kwargs[name] = value
            elif not param.per_lss:
                kwargs[param.field] = value
        for name, value in values.items():
            param = mapped.get(name)
            if param is not None and param.per_lss:
                if "peclet" not in kwargs:
                    raise ValueError(f"{name} needs Pe (l_ss = h/Pe)")
                from ..validation import check, check_range

                check("peclet", kwargs["peclet"])  # before dividing by it (Pe = 0: no traceback)
                check_range(name, value, low=0, low_open=True)
                kwargs[param.field] = value / kwargs["peclet"]
        points.append(cls(**kwargs))
    return points


# -- executors ---------------------------------------------------------------------------
class InlineExecutor(cf.Executor):
    """Runs each task at submission, in the calling thread (the default of :func:`sweep`).

    Exceptions go into the future as in any executor; ``KeyboardInterrupt`` (and other
    ``BaseException`` s that are not ``Exception`` s) propagate from ``submit``.
    """

    _max_workers = 1

    def submit(self, fn, /, *args, **kwargs):
        future = cf.Future()
        future.set_running_or_notify_cancel()
        try:
            future.set_result(fn(*args, **kwargs))
        except Exception as exc:
            future.set_exception(exc)
        return future


@contextlib.contextmanager
def _sigint_blocked(active: bool):
    """Block SIGINT and SIGTERM in this thread while our process pool may start workers: they
    inherit the blocked signals, so Ctrl-C (or SIGTERM) to the process group during their
    start-up (before :func:`_init_worker` ignores them) neither prints a KeyboardInterrupt
    traceback from a worker nor breaks the pool.  A signal meanwhile stays pending here and
    arrives when the block ends."""
    if not active or threading.current_thread() is not threading.main_thread() or \
            not hasattr(signal, "pthread_sigmask"):
        yield
        return
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def _exit_with_parent(parent: int) -> None:
    """End this worker once its parent has gone (killed with SIGKILL, say): its task
    queue never reports the end, so an idle worker would wait forever."""
    while os.getppid() == parent:
        time.sleep(1.0)
    os._exit(1)


def _init_worker(threads: int, parent: int) -> None:
    """Process pool initializer: Ctrl-C and SIGTERM are the parent's business (it stops the
    workers itself, see :func:`_shutdown`); NGSolve threads, quiet; exit with the parent."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    os.environ["OPENBLAS_NUM_THREADS"] = "1"
    threading.Thread(target=_exit_with_parent, args=(parent,), daemon=True,
                     name="ngcrack-parent-watch").start()
    import ngsolve

    ngsolve.SetNumThreads(threads)
    ngsolve.ngsglobals.msg_level = 0


def process_pool(workers: int, *, threads: int | None = None) -> cf.ProcessPoolExecutor:
    """A local process pool of ``workers`` processes (``spawn``: no fork of a threaded
    NGSolve), each with ``threads`` NGSolve threads (default: so that workers x
    threads <= os.cpu_count()).

    The workers' OpenBLAS must be single-threaded before numpy loads, which happens
    before an initializer runs: :func:`sweep` sets ``OPENBLAS_NUM_THREADS=1`` in the
    environment while its pool starts workers.  With ``spawn`` the main module of
    a script must be guarded by ``if __name__ == "__main__":``.
    """
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers = {workers!r} must be an integer >= 1")
    cpus = os.cpu_count() or 1
    threads = threads if threads is not None else max(1, cpus // workers)
    return cf.ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                                  initializer=_init_worker, initargs=(threads, os.getpid()))


def dask_executor(address: str, *, timeout: float = 10.0):
    """``(client, executor)`` for the dask.distributed scheduler at ``address``.

    Raises ``ImportError`` with the install command when dask is missing and
    ``ConnectionError`` when the scheduler cannot be reached.
    """
    try:
        from dask.distributed import Client
    except ImportError:
        raise ImportError("a dask scheduler needs dask.distributed, an optional dependency: "
                          "pip install 'ngcrack[dask]'") from None
    try:
        client = Client(address, timeout=f"{timeout}s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise ConnectionError(f"cannot connect to the dask scheduler {address!r} "
                              f"({' '.join(str(exc).split())})") from None
    return client, client.get_executor()


def _window(executor, client=None) -> int:
    """How many points to keep in flight: enough to keep every worker busy."""
    if client is not None:
        with contextlib.suppress(Exception):
            return max(2, 2 * sum(client.nthreads().values()))
    workers = getattr(executor, "_max_workers", None)
    if isinstance(executor, InlineExecutor):
        return 1
    if isinstance(workers, int) and workers > 0:
        return 2 * workers
    return 2 * (os.cpu_count() or 1)


@contextlib.contextmanager
def _environ(**values):
    saved = {k: os.environ.get(k) for k in values}
    os.environ.update(values)
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def _shutdown(executor, *, interrupted: bool) -> None:
    """Shut down an executor this module made; after Ctrl-C without waiting for running points."""
    if not interrupted:
        executor.shutdown(wait=True)
        return
    executor.shutdown(wait=False, cancel_futures=True)
    procs = getattr(executor, "_processes", None)  # a ProcessPoolExecutor's worker processes
    processes = list(procs.values()) if isinstance(procs, dict) else []
    for proc in processes:  # our own pool: its running points are abandoned
        with contextlib.suppress(Exception):
            proc.kill()  # the workers ignore SIGTERM (_init_worker)
    for proc in processes:
        with contextlib.suppress(Exception):
            proc.join(5)


# -- the task ------------------------------------------------------------------------------
def solve_point(problem, discretization, threads: int | None = None, error_estimate: bool = False) -> dict:
    """Solve one point in a worker: ``{"status": "ok", "result": Result}`` or
    ``{"status": "failed", "error": "Type: message"}``, with ``"provenance"``.

    The result has no live solution and no field snapshot, to travel light.  Any
    ``Exception`` of the solve becomes a failure record (a point must not stop a
    sweep); ``threads`` sets NGSolve's thread count first (dask tasks).
    ``error_estimate`` adds ``result.J_error`` from one more solve at order p + 1 with a
    deeper tip grading (:func:`ngcrack.studies.convergence.estimate_error`).
    """
    import ngsolve

    from ..api import solve

    if threads is not None:
        ngsolve.SetNumThreads(threads)
    level = ngsolve.ngsglobals.msg_level
    ngsolve.ngsglobals.msg_level = 0
    try:
        outcome = {"status": "ok",
                   "result": solve(problem, discretization, keep_solution=False, snapshot=False)}
        if error_estimate:
            from .convergence import estimate_error

            outcome["result"].J_error = estimate_error(problem, discretization, outcome["result"])[0]
    except Exception as exc:
        outcome = {"status": "failed", "error": f"{type(exc).__name__}: {' '.join(str(exc).split())}"}
    finally:
        ngsolve.ngsglobals.msg_level = level
    outcome["provenance"] = point_provenance()
    return outcome


def _record(future, key, problem, disc, store) -> PointRecord:
    computations = store.computations(key) + 1
    exc = future.exception()
    if exc is not None:  # the worker itself failed (died, could not unpickle, ...)
        return PointRecord(key=key, status="failed", problem=problem, discretization=disc,
                           provenance=point_provenance(), computations=computations,
                           error=f"{type(exc).__name__}: {' '.join(str(exc).split())}")
    out = future.result()
    result = out.get("result")
    if result is not None:
        result.solution = None
    return PointRecord(key=key, status=out["status"], problem=problem, discretization=disc,
                       provenance=out["provenance"], computations=computations,
                       result=result, error=out.get("error"))


# -- the sweep -----------------------------------------------------------------------------
@dataclass
class SweepReport:
    """What a sweep did.  ``rows`` has one dict per distinct point that is in the store,
    in the order given: the inputs, ``Result.summary()`` keys (``None`` for a failed
    point), ``status``, ``error``, ``key``, ``computations`` and ``computed`` (``False``:
    from the store).  ``unfinished`` points were not run (interrupted, or the executor
    broke: ``error`` says why); running the sweep again runs them."""

    store: Path
    rows: list[dict] = field(default_factory=list)
    computed: int = 0
    skipped: int = 0
    failed: int = 0
    interrupted: bool = False
    unfinished: int = 0
    error: str | None = None

    @property
    def ok(self) -> bool:
        return not self.failed and not self.interrupted and not self.unfinished


class SweepInterrupted(KeyboardInterrupt):
    """Ctrl-C during :func:`sweep`: the finished points are in the store; ``report`` says
    what was done."""

    def __init__(self, report: SweepReport):
        super().__init__(f"sweep interrupted: {report.computed} points computed and stored")
        self.report = report


def sweep(points, *, store, executor: cf.Executor | None = None,
          discretization: Discretization | None = None, workers: int | None = None,
          scheduler: str | None = None, progress: bool | None = None,
          retry_failed: bool = True, consolidate_every: float = 30.0,
          error_estimate: bool = False) -> SweepReport:
    """Solve every point not yet in ``store``; commit each as it finishes.

    Parameters
    ----------
    points
        Problem instances (:class:`ngcrack.StripProblem`, ...), e.g. from :func:`grid`.
        Repeated points are solved once.
    store
        Path of the sweep store ``FILE.h5`` (see :mod:`ngcrack.io.sweepstore`), or an
        open :class:`~ngcrack.io.sweepstore.SweepStore` (left open).
    executor
        Any ``concurrent.futures.Executor`` (left running).  Default: the points run
        one after the other in the calling thread, or in the pool/cluster below.
    discretization
        One discretisation for every point (default: that of each point's model,
        ``Discretization()`` for the strip).
    workers
        Solve in a local process pool of this many processes (:func:`process_pool`).
    scheduler
        Solve on the dask.distributed cluster at this address (:func:`dask_executor`;
        dask is optional: ``pip install 'ngcrack[dask]'``); one NGSolve thread per task.
    progress
        A tqdm progress bar on stderr; ``None``: only when stderr is a terminal.
    retry_failed
        Solve again points stored as failed (the default); finished points never are.
    consolidate_every
        Seconds between checkpoints of the store's write-ahead log into its database
        file (:class:`~ngcrack.io.sweepstore.SweepStore`); each point is durable when
        committed, whatever this is.
    error_estimate
        Give each solved point the error bar ``J_error`` (one more solve at order p + 1
        with a deeper tip grading, :func:`ngcrack.studies.convergence.estimate_error`; about 2.5x
        the cost).  Points
        already in the store are not solved again and keep what they have.

    Returns
    -------
    SweepReport
        A point whose solve raises is stored as failed
        and counted in ``report.failed``; the sweep goes on.  Ctrl-C stops it: the
        finished points stay in the store, pending ones are cancelled, the store is
        closed, and :class:`SweepInterrupted` (a ``KeyboardInterrupt``) is raised.
    """
    if discretization is not None and not hasattr(discretization, "to_dict"):
        raise TypeError(f"discretization must be a Discretization, got {type(discretization).__name__}")
    from ..validation import check, check_bool

    for name, value in (("retry_failed", retry_failed), ("error_estimate", error_estimate)):
        check_bool(name, value)
    if progress is not None:
        check_bool("progress", progress)
    if workers is not None:
        check("workers", workers)
    check("consolidate_every", consolidate_every)
    if isinstance(points, (str, bytes)) or not hasattr(points, "__iter__"):
        raise TypeError(f"points must be an iterable of problems, got {type(points).__name__}")
    if sum(x is not None for x in (executor, workers, scheduler)) > 1:
        raise ValueError("give at most one of executor, workers and scheduler")
    unique = {}
    for problem in points:
        if not hasattr(problem, "to_dict") or type(problem) not in PROBLEMS.values():
            raise TypeError(f"a sweep point must be a problem ({', '.join(c.__name__ for c in PROBLEMS.values())}), "
                            f"got {type(problem).__name__}")
        disc = discretization if discretization is not None else discretization_class(problem.model)()
        unique.setdefault(point_key(problem, disc), (problem, disc))

    own_store = not isinstance(store, SweepStore)
    st = SweepStore(store, consolidate_every=consolidate_every) if own_store else store
    report = SweepReport(store=st.path)
    computed_keys = set()
    client = None
    own_executor = executor is None
    threads = None
    try:
        todo = [(k, pd) for k, pd in unique.items()
                if st.status(k) is None or (retry_failed and st.status(k) == "failed")]
        report.skipped = len(unique) - len(todo)
        if executor is None:
            if scheduler is not None:
                client, executor = dask_executor(scheduler)
                threads = 1
            elif workers is not None:
                executor = process_pool(workers)
            else:
                executor = InlineExecutor()
        window = _window(executor, client)
        bar = _progress_bar(progress, total=len(unique), initial=report.skipped)
        pending = {}
        remaining = iter(todo)
        try:
            with _environ(OPENBLAS_NUM_THREADS="1"), bar:
                while True:
                    while len(pending) < window:
                        item = next(remaining, None)
                        if item is None:
                            break
                        key, (problem, disc) = item
                        try:
                            with _sigint_blocked(own_executor and workers is not None):
                                pending[executor.submit(solve_point, problem, disc, threads,
                                                        error_estimate)] = item
                        except cf.BrokenExecutor as exc:  # e.g. a worker process died
                            report.error = f"{type(exc).__name__}: {' '.join(str(exc).split())}"
                            remaining = iter(())
                            break
                    if not pending:
                        break
                    done, _ = cf.wait(pending, return_when=cf.FIRST_COMPLETED)
                    for future in done:
                        key, (problem, disc) = pending.pop(future)
                        _commit(st, future, key, problem, disc, report, computed_keys)
                        bar.update(1)
                        if report.failed:
                            bar.set_postfix(failed=report.failed, refresh=False)
        except KeyboardInterrupt:
            report.interrupted = True
            for future in pending:
                future.cancel()
            for future, (key, (problem, disc)) in pending.items():  # finished meanwhile
                # not a point whose worker died with the interruption (SIGTERM to the group):
                # it is not failed, only unfinished
                if future.done() and not future.cancelled() and future.exception() is None:
                    _commit(st, future, key, problem, disc, report, computed_keys)
        finally:
            if own_executor and executor is not None:
                _shutdown(executor, interrupted=report.interrupted)
            if client is not None:
                with contextlib.suppress(Exception):
                    client.close()
    finally:
        if own_store:
            st.close()
    report.rows = _report_rows(st.path, unique, computed_keys)
    report.failed = sum(row["status"] == "failed" for row in report.rows)  # with stored ones
    report.unfinished = len(unique) - len(report.rows)
    if report.interrupted:
        raise SweepInterrupted(report)
    return report


def _commit(st, future, key, problem, disc, report, computed_keys) -> None:
    record = _record(future, key, problem, disc, st)
    with sigint_deferred():  # the store and the report agree even if Ctrl-C comes now
        st.commit(record)
        computed_keys.add(key)
        report.computed += 1
        if record.status == "failed":
            report.failed += 1  # recounted from the store at the end


def _progress_bar(progress, *, total, initial):
    from tqdm import tqdm

    enabled = sys.stderr.isatty() if progress is None else bool(progress)
    return tqdm(total=total, initial=initial, file=sys.stderr, disable=not enabled,
                unit="pt", desc="sweep", dynamic_ncols=True)


def _report_rows(path, unique, computed_keys) -> list[dict]:
    records = read_records(path, profiles=False)
    rows = []
    for key in unique:
        rec = records.get(key)
        if rec is None:  # not finished (interrupted)
            continue
        row = record_row(rec)
        row["computed"] = key in computed_keys
        rows.append(row)
    return rows


# -- reading ---------------------------------------------------------------------------------
_RESULT_KEYS = ("J_over_Je", "KI_over_Ke", "J_spread", "ndof", "wall_s")


def _inputs(problem, disc) -> dict:
    """The inputs of a point by their sweep names (``Pe``, ``nu``, ...), other problem
    fields by their own names, and the order."""
    d = problem.to_dict()
    out = {"model": d.pop("model"), "condition": d.pop("condition", None),
           "faces": d.pop("faces", None)}
    for param in PARAMETERS:
        if not param.per_lss and param.field in d:
            out[param.name] = d.pop(param.field)
    for param in PARAMETERS:
        if param.per_lss and out.get(_field_name(param.field)) is not None and "Pe" in out:
            out[param.name] = out[_field_name(param.field)] * out["Pe"]
    out.update(d)
    out["order"] = disc.order
    return out


def _field_name(field_: str) -> str:
    for param in PARAMETERS:
        if param.field == field_ and not param.per_lss:
            return param.name
    return field_


def record_row(rec: PointRecord) -> dict:
    """One flat dict per stored point: inputs, results, status, provenance."""
    row = _inputs(rec.problem, rec.discretization)
    if rec.result is not None:
        row.update(rec.result.summary())
    else:
        row.update({k: None for k in _RESULT_KEYS})
        row["flags"] = []
        row["flag_codes"] = []
    row.update({"status": rec.status, "error": rec.error, "key": rec.key,
                "computations": rec.computations})
    row.update({k: v for k, v in rec.provenance.items() if k in ("ngcrack_version", "git_commit",
                                                                 "created", "host")})
    return row


def load_sweep(path, *, results: bool = False) -> list[dict]:
    """Every point of the sweep store ``path`` as a flat dict (see :func:`record_row`),
    in commit order; with ``results`` each also has ``"result"``: the
    :class:`Result` (with profiles along x2 = 0), ``None`` for a failed point.

    Reads while a sweep writes (no lock).  ``FileNotFoundError`` for a missing
    store, ``ValueError`` naming the file for one that is not a sweep store.
    """
    rows = []
    for rec in read_records(path, profiles=results).values():
        row = record_row(rec)
        if results:
            row["result"] = rec.result
        rows.append(row)
    return rows


TABLE_AXES = ("model", "faces", "condition", "zone", "order", "radius", "stress_intensity", "nu",
              "strain", "Pe", "lc", "lc_over_lss")
"""The columns :func:`sweep_table` sorts its rows by, the first varying slowest: the
choices (``faces`` and ``condition`` in the order of :data:`CHOICES`, others
alphabetically; missing values first), the order, then the numbers ascending, with Pe
and the cohesive length last, the usual abscissae of a plot.  Rows equal in all of them
keep the store's order (commit order)."""


def _table_order(row) -> tuple:
    key = []
    for name in TABLE_AXES:
        value = row.get(name)
        if value is None:
            key.append((0, 0.0, ""))
        elif isinstance(value, str):
            choices = CHOICES.get(name, ())
            key.append((2, float(choices.index(value) if value in choices else len(choices)), value))
        elif isinstance(value, (int, float)) and not isinstance(value, bool):
            key.append((1, float(value), ""))
        else:
            key.append((3, 0.0, str(value)))
    return tuple(key)


def sweep_table(source, *, sort: bool = True) -> dict[str, np.ndarray]:
    """Columns for plotting: ``{name: numpy array}`` over the points of a store path,
    or of a list of rows (:func:`load_sweep`, ``SweepReport.rows``).  Numbers are
    float arrays (NaN where missing, e.g. failed points), ``ndof``/``order`` integer
    arrays when complete, everything else object arrays.  ``J_over_Je`` is J*/J_e, the
    domain integral (3.6) (with a zone J*_tip, (5.8)/(5.10)), ``KI_over_Ke`` K_I/K_e by (4.9).

    The rows are sorted ascending along their axes (:data:`TABLE_AXES`): ``--Pe 10,0.1,1``
    gives Pe = [0.1, 1, 10], and fixing every axis but one (a mask) leaves that one
    ascending, so a curve drawn from the table does not zigzag.  ``sort=False`` keeps the
    order of the store (commit order) or of the list.
    """
    from ..validation import check_bool

    check_bool("sort", sort)
    if isinstance(source, (str, os.PathLike)):
        rows = load_sweep(source)
    elif isinstance(source, (list, tuple)) and all(isinstance(row, dict) for row in source):
        rows = list(source)
    else:
        raise TypeError(f"source must be a sweep store path or a list of rows (dicts), got "
                        f"{type(source).__name__}")
    if sort:
        rows.sort(key=_table_order)  # stable: ties keep their order
    names = []
    for row in rows:
        names.extend(k for k in row if k not in names and k != "result")
    table = {}
    for name in names:
        values = [row.get(name) for row in rows]
        numeric = [v for v in values if v is not None]
        if numeric and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in numeric):
            if len(numeric) == len(values) and all(isinstance(v, int) for v in values):
                table[name] = np.asarray(values, dtype=np.int64)
            else:
                table[name] = np.asarray([np.nan if v is None else v for v in values], dtype=float)
        else:
            arr = np.empty(len(values), dtype=object)
            arr[:] = values
            table[name] = arr
    return table
