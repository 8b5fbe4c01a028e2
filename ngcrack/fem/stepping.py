"""Newton's method with a backtracking line search, and adaptive load stepping (continuation in
a load parameter with a secant predictor), for a nonlinear NGSolve ``BilinearForm`` written as a
residual of trial functions (its ``Apply`` is the residual, ``AssembleLinearization`` its Jacobian).

Static condensation is supported (``BilinearForm(..., condense=True)``): the local dofs are
eliminated element by element and recovered after each solve.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import SolveError

__all__ = ["NewtonReport", "SteppingReport", "newton", "continuation"]


@dataclass
class NewtonReport:
    """How one Newton solve went: ``converged``, the ``iterations`` (solves with a Jacobian), the
    ``factorisations`` (Jacobians assembled and factorised), the error measure sqrt(|r . du|) of each
    iteration, the line-search step lengths, and why it stopped."""

    converged: bool
    iterations: int
    factorisations: int = 0
    errors: list = field(default_factory=list)
    steps: list = field(default_factory=list)
    reason: str = ""


@dataclass
class SteppingReport:
    """How a continuation went: the converged loads, the Newton iterations of each accepted step,
    the rejected loads (halved steps) and the total Newton iterations and Jacobian factorisations
    including the rejected ones."""

    loads: list = field(default_factory=list)
    iterations: list = field(default_factory=list)
    rejected: list = field(default_factory=list)
    total_iterations: int = 0
    total_factorisations: int = 0
    wall_s: float = 0.0


def _free_norm(vec, free_index) -> float:
    values = vec.FV().NumPy()[free_index]
    return float(np.sqrt(np.dot(values, values)))


def newton(a, gfu, *, tolerance: float, maxit: int = 20, inverse: str = "umfpack", min_step: float = 1.0 / 64,
           armijo: float = 1e-4, reuse: bool = True, reuse_contraction: float = 0.1) -> NewtonReport:
    """Solve a(gfu) = 0 on the free dofs of ``gfu.space`` by Newton's method from the current
    ``gfu`` (its Dirichlet dofs hold their values).

    Each iteration solves J du = r and tries gfu - t du for t = 1, 1/2, ... down to ``min_step``
    until the Euclidean norm of the free residual falls by the factor (1 - ``armijo`` t) and is
    finite (a step that makes the law undefined, e.g. det F <= 0, gives a NaN residual and is
    shortened).  Converged when sqrt(|r . du|) < ``tolerance`` (the step is then taken).  Not
    converged (``converged=False``, gfu left at the last iterate) when no step length reduces the
    residual or after ``maxit`` iterations.  With ``reuse``, an iteration that took the full step and
    cut the error by more than 1/``reuse_contraction`` keeps its Jacobian for the next (a chord step);
    a chord step that contracts less is followed by a new Jacobian.
    """
    fes = gfu.space
    condense = bool(getattr(a, "condense", False))
    free_all = fes.FreeDofs(False)
    free_index = np.flatnonzero(np.array(free_all, dtype=bool))
    free = fes.FreeDofs(True) if condense else free_all
    r = gfu.vec.CreateVector()
    rc = gfu.vec.CreateVector()
    du = gfu.vec.CreateVector()
    x0 = gfu.vec.CreateVector()
    report = NewtonReport(converged=False, iterations=0)
    a.Apply(gfu.vec, r)
    merit = _free_norm(r, free_index)
    if not math.isfinite(merit):
        report.reason = "the residual of the initial guess is not finite"
        return report
    inv = None
    chord = False  # reuse the last Jacobian (its factorisation and condensation) for this step
    for _ in range(maxit):
        if not chord or inv is None:
            a.AssembleLinearization(gfu.vec)
            inv = a.mat.Inverse(free, inverse=inverse)
            report.factorisations += 1
        rc.data = r
        if condense:
            rc.data += a.harmonic_extension_trans * r
            du.data = inv * rc
            du.data += a.harmonic_extension * du
            du.data += a.inner_solve * r
        else:
            du.data = inv * rc
        report.iterations += 1
        err = math.sqrt(abs(float(ngs_inner(du, r))))
        report.errors.append(err)
        if not math.isfinite(err):
            report.reason = "the Newton correction is not finite (a singular Jacobian)"
            return report
        x0.data = gfu.vec
        t = 1.0
        while True:
            gfu.vec.data = x0 - t * du
            a.Apply(gfu.vec, r)
            trial = _free_norm(r, free_index)
            if math.isfinite(trial) and (trial < (1.0 - armijo * t) * merit or err < tolerance):
                break
            t *= 0.5
            if t < min_step:
                gfu.vec.data = x0
                a.Apply(gfu.vec, r)
                if chord:  # the old Jacobian's direction: retry with a new one
                    break
                report.reason = (f"the line search found no decrease of the residual ({merit:.3e}) "
                                 f"down to step {min_step:g}")
                return report
        if t < min_step:  # a chord step that failed: the next iteration assembles the Jacobian
            chord = False
            continue
        report.steps.append(t)
        merit = trial
        # a step that contracted the error well (t = 1, err fell tenfold) keeps the Jacobian for the next
        contraction = err / report.errors[-2] if len(report.errors) > 1 else 1.0
        chord = reuse and t == 1.0 and contraction < reuse_contraction
        if err < tolerance:
            report.converged = True
            report.reason = "converged"
            return report
    report.reason = (f"no convergence in {maxit} iterations (last error {report.errors[-1]:.3e}, "
                     f"tolerance {tolerance:.3e})")
    return report


def ngs_inner(a, b) -> float:
    """a . b of two NGSolve vectors."""
    return float(np.dot(a.FV().NumPy(), b.FV().NumPy()))


def continuation(a, gfu, *, set_load, start: float, target: float, first_step: float, tolerance,
                 initial_guess=None, grow: float = 1.5, shrink: float = 0.5, min_step: float = 1e-5,
                 max_steps: int = 200, newton_maxit: int = 20, inverse: str = "umfpack") -> SteppingReport:
    """Carry the solution ``gfu`` of a(gfu; load) = 0 from ``load = start`` (where ``gfu`` is the
    solution) to ``target`` in adaptive steps: each step's first guess is the secant through the
    last two converged solutions (for the first step ``initial_guess(gfu, load)``, else the last
    solution), then ``set_load(gfu, load)`` sets the Dirichlet data and :func:`newton` solves to
    ``tolerance(load)``; on success the step grows by ``grow``, on a stall it shrinks by ``shrink``
    and the step is retried from the last converged solution.

    Raises :class:`ngcrack.errors.SolveError` (naming the last converged load) when the step falls
    below ``min_step`` or after ``max_steps`` attempts.
    """
    t_start = time.perf_counter()
    report = SteppingReport()
    previous = None  # (load, vector) of the solution before the last converged one
    last_load, last = start, gfu.vec.CreateVector()
    last.data = gfu.vec
    step = min(first_step, target - start)
    attempts = 0
    while last_load < target - 1e-14 * max(1.0, abs(target)):
        attempts += 1
        if attempts > max_steps:
            raise SolveError(f"load stepping did not reach {target:g} in {max_steps} attempts; "
                             f"last converged load {last_load:.6g}", {"last_load": last_load, "report": report})
        load = min(last_load + step, target)
        if previous is not None:
            factor = (load - last_load) / (last_load - previous[0])
            gfu.vec.data = last + factor * (last - previous[1])
        elif initial_guess is not None:
            initial_guess(gfu, load)
        else:
            gfu.vec.data = last
        set_load(gfu, load)
        result = newton(a, gfu, tolerance=tolerance(load), maxit=newton_maxit, inverse=inverse)
        report.total_iterations += result.iterations
        report.total_factorisations += result.factorisations
        if result.converged:
            if previous is None:
                previous = (last_load, last.CreateVector())
            previous[1].data = last
            previous = (last_load, previous[1])
            last.data = gfu.vec
            last_load = load
            report.loads.append(load)
            report.iterations.append(result.iterations)
            step *= grow
        else:
            report.rejected.append((load, result.reason))
            gfu.vec.data = last
            step *= shrink
            if step < min_step:
                raise SolveError(f"load stepping stalled: the step fell below {min_step:g} at load {load:.6g} "
                                 f"({result.reason}); last converged load {last_load:.6g}",
                                 {"last_load": last_load, "report": report})
    report.wall_s = time.perf_counter() - t_start
    return report
