"""Parameter sweeps: many points through a ``concurrent.futures.Executor`` into one store.

::

    import ngcrack as nc
    points = nc.grid(faces="both", Pe="1e-3:1e6:4")          # 2 x 37 StripProblems
    if __name__ == "__main__":                               # workers=2: spawned processes
        report = nc.sweep(points, store="fig6.sqlite", workers=2,
                          discretization=nc.Discretization(order=4))
        table = nc.sweep_table(report)                       # dict of numpy arrays

Points run in the calling thread (default), in a local process pool
(``workers=N``) or on a dask.distributed cluster (``scheduler="ADDRESS"``), or
through any ``Executor`` you pass.  Workers return a picklable :class:`Result`
(no live solution, no field snapshot) or a failure record; the calling process is
the only one that writes the store (:mod:`ngcrack.io.sweepstore`), one point at a
time as each finishes.  Points already in the store with the same problem and
discretisation are skipped, so a killed or interrupted sweep is resumed by
running it again.  A point whose problem and discretisation do not pair is refused before
anything is solved or committed, with the message :func:`ngcrack.solve` gives.

The grid of points is :mod:`ngcrack.studies.grid`, the executors
:mod:`ngcrack.studies.executors`.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import hashlib
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..inputs.discretization import Discretization
from ..inputs.tolerance import check_tolerance
from ..io.results import json_dumps
from ..io.sweepstore import (
    PointRecord,
    SweepStore,
    interrupts_deferred,
    point_key,
    point_provenance,
    read_records,
)
from ..models.registry import MODELS, model_of
from .executors import (
    InlineExecutor,
    dask_executor,
    process_pool,
    shut_down,
    sigint_blocked,
    tasks_in_flight,
    unguarded_main,
)
from .grid import CHOICES, PARAMETERS

__all__ = ["TABLE_AXES", "SweepReport", "SweepInterrupted", "sweep", "solve_point", "record_row",
           "load_sweep", "sweep_table"]


# -- the task ------------------------------------------------------------------------------
def solve_point(problem, discretization, threads: int | None = None, error_estimate: bool = False) -> dict:
    """Solve one point in a worker: ``{"status": "ok", "result": Result}`` or
    ``{"status": "failed", "error": "Type: message"}``, with ``"provenance"``.

    The result has no live solution and no field snapshot, to travel light.  Any
    ``Exception`` of the solve becomes a failure record (a point must not stop a
    sweep); ``threads`` sets NGSolve's thread count first (dask tasks).
    ``error_estimate`` adds ``result.J_error`` from one more solve at order p + 2 with a
    deeper tip grading (:func:`ngcrack.studies.convergence.estimate_error`); for the finite-strain
    gel, its own bar from order p - 1 and two more tip levels
    (:func:`ngcrack.models.gel_strip.solve_with_error`).
    """
    import ngsolve

    from ..api import solve

    if threads is not None:
        ngsolve.SetNumThreads(threads)
    level = ngsolve.ngsglobals.msg_level
    ngsolve.ngsglobals.msg_level = 0
    try:
        if error_estimate and getattr(problem, "law", None) is not None:  # the gel's bar comes with its solve
            from ..models.gel_strip import solve_gel_problem

            result = solve_gel_problem(problem, discretization, error=True, linear=True)
        else:
            result = solve(problem, discretization, keep_solution=False, snapshot=False)
        if error_estimate and result.gel is None:
            from .convergence import estimate_error

            result.J_error = estimate_error(problem, discretization, result)[0]
        outcome: dict[str, object] = {"status": "ok", "result": result}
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
          error_estimate: bool = False, tol: float | None = None) -> SweepReport:
    """Solve every point not yet in ``store``; commit each as it finishes.

    Parameters
    ----------
    points
        Problem instances (:class:`ngcrack.StripProblem`, ...), e.g. from :func:`grid`, or
        ``(problem, discretization)`` pairs (a discretisation for that point alone).
        Repeated points are solved once.
    store
        Path of the sweep store ``FILE.sqlite`` (a SQLite file, any name; see
        :mod:`ngcrack.io.sweepstore`), or an open :class:`~ngcrack.io.sweepstore.SweepStore`
        (left open).  Its folder must exist.
    executor
        Any ``concurrent.futures.Executor`` (left running).  Default: the points run
        one after the other in the calling thread, or in the pool/cluster below.
    discretization
        One discretisation for every point given without its own (default: that of each
        point's model, ``Discretization()`` for the strip; with ``tol``, the table's choice).
    workers
        Solve in a local process pool of this many processes (:func:`process_pool`); in a
        script, the call must be under ``if __name__ == "__main__":`` (each process imports the
        script again), else ``RuntimeError`` says so before anything starts.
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
        Give each solved point the error bar ``J_error`` (one more solve at order p + 2
        with a deeper tip grading, :func:`ngcrack.studies.convergence.estimate_error`; about 2.5x
        the cost).  Points
        already in the store are not solved again and keep what they have.
    tol
        The accuracy asked for on J*/J_e: each strip point without its own discretisation
        gets the cheapest one known to meet it for its case
        (:meth:`ngcrack.Discretization.for_tolerance`, as ``ngcrack run --tol``); other
        models keep their default.  Not together with ``discretization``.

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
    if tol is not None:
        tol = check_tolerance(tol)
    if isinstance(points, (str, bytes)) or not hasattr(points, "__iter__"):
        raise TypeError(f"points must be an iterable of problems, got {type(points).__name__}")
    if sum(x is not None for x in (executor, workers, scheduler)) > 1:
        raise ValueError("give at most one of executor, workers and scheduler")
    if tol is not None and discretization is not None:
        raise ValueError("give tol or discretization, not both (a point's own discretisation: pass "
                         "(problem, discretization) pairs)")
    if workers is not None and executor is None:
        message = unguarded_main()
        if message is not None:
            raise RuntimeError(message)
    unique: dict[str, tuple] = {}  # key: (problem, discretization)
    for point in points:
        problem, disc = _point(point, discretization, tol)
        unique.setdefault(point_key(problem, disc), (problem, disc))

    own_store = not isinstance(store, SweepStore)
    st = SweepStore(store, consolidate_every=consolidate_every) if own_store else store
    report = SweepReport(store=st.path)
    computed_keys: set[str] = set()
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
        window = tasks_in_flight(executor, client)
        bar = _progress_bar(progress, total=len(unique), initial=report.skipped)
        pending: dict[cf.Future, tuple[str, tuple]] = {}  # future: (key, (problem, discretization))
        remaining = iter(todo)
        try:
            with bar:
                while True:
                    while len(pending) < window:
                        item = next(remaining, None)
                        if item is None:
                            break
                        key, (problem, disc) = item
                        try:
                            with sigint_blocked(own_executor and workers is not None):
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
                shut_down(executor, interrupted=report.interrupted)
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


def _point(point, discretization, tol):
    """``(problem, discretization)`` of one sweep point: its own pair, or the problem with the
    sweep's discretisation, the tolerance table's choice for ``tol`` or its model's default;
    ``TypeError`` with :func:`ngcrack.solve`'s message when the two do not pair."""
    problem, disc = point if isinstance(point, tuple) and len(point) == 2 else (point, None)
    try:
        model = model_of(problem)
    except TypeError:
        classes = ", ".join(m.problem.partition(":")[2] for m in MODELS.values())
        raise TypeError(f"a sweep point must be a problem ({classes}) "
                        f"or a (problem, discretization) pair, got {type(point).__name__}") from None
    if disc is None and discretization is not None:
        disc = discretization
    if disc is not None:
        wanted = model.discretization_class(problem)
        if type(disc) not in (wanted, model.discretization_class()):  # as ngcrack.api.solve refuses it
            raise TypeError(f"discretization must be a {wanted.__name__} for a {type(problem).__name__}, "
                            f"got {type(disc).__name__}")
        return problem, disc
    cls = model.discretization_class(problem)
    if tol is not None and model.tolerance_table and hasattr(cls, "for_tolerance"):
        return problem, cls.for_tolerance(problem, tol)
    return problem, cls()


def _commit(st, future, key, problem, disc, report, computed_keys) -> None:
    record = _record(future, key, problem, disc, st)
    with interrupts_deferred():  # the store and the report agree even if Ctrl-C or SIGTERM comes now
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
    """One flat dict per stored point: inputs, results, status, provenance; ``discretization``
    (its settings, compact JSON text without the ``None`` ones) and ``problem_key`` (a hash of
    the problem alone: the points of one problem at several discretisations share it)."""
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
    settings = {k: v for k, v in rec.discretization.to_dict().items() if v is not None}
    row["discretization"] = json_dumps(settings)
    row["problem_key"] = hashlib.sha256(json_dumps(rec.problem.to_dict()).encode()).hexdigest()[:24]
    return row


def load_sweep(path, *, results: bool = False) -> list[dict]:
    """Every point of the sweep store ``path`` (a path, or the :class:`SweepReport` of a sweep
    into it) as a flat dict (see :func:`record_row`), in commit order; with ``results`` each
    also has ``"result"``: the :class:`Result` (with profiles along x2 = 0), ``None`` for a
    failed point.

    Reads while a sweep writes (no lock).  ``FileNotFoundError`` for a missing
    store, ``ValueError`` naming the file for one that is not a sweep store; a row that cannot
    be decoded is left out with a warning (:func:`ngcrack.io.sweepstore.read_records`).
    """
    rows = []
    for rec in read_records(path, profiles=results).values():
        row = record_row(rec)
        if results:
            row["result"] = rec.result
        rows.append(row)
    return rows


TABLE_AXES = ("model", "faces", "condition", "zone", "radius", "stress_intensity", "nu",
              "strain", "thickness", "lc", "lc_over_lss", "Pe")
"""The columns :func:`sweep_table` sorts its rows by, the first varying slowest: the
choices (``faces`` and ``condition`` in the order of :data:`CHOICES`, others
alphabetically; missing values first), then the numbers ascending, with Pe last, the usual
abscissa of a plot.  The discretisation is not an axis: within each group of the other axes
the rows run along Pe whatever discretisation each point has (a ``tol`` sweep gives each point
its own).  Rows equal in all of them keep the store's order (commit order)."""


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


def _accuracy(row) -> tuple:
    """The rank of a row among the discretisations of its problem (the highest is kept): a
    finished point before a failed one, then the most degrees of freedom (a finer mesh or a
    higher order); a tie keeps the later one."""
    ndof = row.get("ndof")
    return (row.get("status") == "ok", ndof if isinstance(ndof, int) else -1)


def _one_per_problem(rows: list[dict]) -> list[dict]:
    """The most accurate row of each problem (:func:`_accuracy`), where it first came, with
    ``discretizations``: how many the rows hold of that problem.  Rows without a
    ``problem_key`` are all kept."""
    best: dict[str, int] = {}  # problem_key: the index of its best row so far
    count: dict[str, int] = {}
    first: dict[str, int] = {}
    for i, row in enumerate(rows):
        pk = row.get("problem_key")
        if pk is None:
            continue
        count[pk] = count.get(pk, 0) + 1
        first.setdefault(pk, i)
        if pk not in best or _accuracy(row) >= _accuracy(rows[best[pk]]):
            best[pk] = i
    out = []
    for i, row in enumerate(rows):
        pk = row.get("problem_key")
        if pk is None:
            out.append(row)
        elif first[pk] == i:
            out.append({**rows[best[pk]], "discretizations": count[pk]})
    return out


def sweep_table(source, *, sort: bool = True, all_discretizations: bool = False) -> dict[str, np.ndarray]:
    """Columns for plotting: ``{name: numpy array}`` over the points of a store (its path, or
    the :class:`SweepReport` of a sweep: that sweep's points), or of a list of rows
    (:func:`load_sweep`, ``SweepReport.rows``).  Numbers are float arrays (NaN where missing,
    e.g. failed points), ``ndof``/``order`` integer arrays when complete, everything else
    object arrays.  ``J_over_Je`` is J*/J_e, the domain integral (3.6) (with a zone J*_tip,
    (5.8)/(5.10)), ``KI_over_Ke`` K_I/K_e by (4.9).

    One row per problem: where the store holds a problem at several discretisations, the
    most accurate is kept (a finished point before a failed one, then the one with the most
    degrees of freedom, a tie to the later commit), with its ``discretization`` and
    ``order`` in the row and ``discretizations`` counting what the store holds of that
    problem; ``all_discretizations=True`` keeps every row (the ``discretization`` column tells
    them apart: mask by it before plotting).

    The rows are sorted ascending along their axes (:data:`TABLE_AXES`): ``--Pe 10,0.1,1``
    gives Pe = [0.1, 1, 10], and fixing every axis but Pe (a mask) leaves Pe ascending,
    so a curve drawn from the table does not zigzag.  ``sort=False`` keeps the order of the
    store (commit order) or of the list.
    """
    from ..validation import check_bool

    check_bool("sort", sort)
    check_bool("all_discretizations", all_discretizations)
    if isinstance(source, SweepReport):
        rows = list(source.rows)
    elif isinstance(source, (str, os.PathLike)):
        rows = load_sweep(source)
    elif isinstance(source, (list, tuple)) and all(isinstance(row, dict) for row in source):
        rows = list(source)
    else:
        raise TypeError(f"source must be a sweep store path, a SweepReport or a list of rows (dicts), "
                        f"got {type(source).__name__}")
    if not all_discretizations:
        rows = _one_per_problem(rows)
    if sort:
        rows.sort(key=_table_order)  # stable: ties keep their order
    names: list[str] = []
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
