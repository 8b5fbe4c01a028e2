"""Newton's method on the full residual of a nonlinear form, and load stepping: a capability of fem.

:func:`solve_newton` iterates u -= tau J(u)^-1 r(u) on a symbolic NGSolve form (any
formulation's residual, plus the cohesive zone's interface terms), with options that keep the
permeable zone's solve fast: chord steps on a kept factorisation, a :class:`BoundaryJacobian`
(the Jacobian of a form that is linear but for boundary terms), and a backtracking line search
on the residual norm.  :func:`continuation` steps a load parameter (an applied stretch, say)
from a solved state to its target with an adaptive step (grown on success, halved on failure,
a secant predictor from the last two converged states), Newton at each step.  Both raise
:class:`ngcrack.errors.SolveError` on failure, with diagnostics: NGSolve's own
``solvers.Newton`` prints a warning and returns -1 instead.

Diagnostics keys: ``newton_iterations``, ``newton_history`` (the error measures
sqrt(|r . J^-1 r|)), ``newton_status``, ``factorizations``, ``newton_steps_reused`` (chord steps),
``line_search_backtracks``; load stepping adds ``load_steps``, ``load_step_failures``,
``load_history``, ``load_rejected`` and ``last_converged``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import ngsolve as ngs
import numpy as np

from ..errors import SolveError
from .checks import check_finite
from .solver import choose_inverse

__all__ = ["REFACTORIZE_RATIO", "MAX_REUSE", "KEEP_CONTRACTION", "BOUNDARY_JACOBIAN", "RESIDUAL_REFRESH",
           "CHORD_TOLERANCE", "DIVERGENCE", "BoundaryJacobian", "solve_newton", "LoadPath", "continuation"]

REFACTORIZE_RATIO = 0.25
"""A step on a kept factorisation whose error measure exceeds this times the previous step's
is redone on a new factorisation of the Jacobian at the same iterate: the chord iteration
contracts too slowly there.  Chosen from the costs and contraction ratios in
docs/notes/speed.md, "Newton's constants"."""
MAX_REUSE = 4
"""Steps on one factorisation at most before the Jacobian is factorised again (keeps the
steps of a slowly contracting chord iteration, 0.13 a step at Pe = 1e7, below the 10 that
tests/test_cohesive.py allows)."""
KEEP_CONTRACTION = 0.05
"""A chord iteration whose last step contracted the error measure by more than 1/this keeps its
factorisation past :data:`MAX_REUSE` steps (not with ``max_reuse = 0``).  Chosen from the
chord steps' contraction (1/60 to 1/70 at Pe = 1e6, l_c/h = 1e-5, order 2; docs/notes/speed.md,
"Newton's constants")."""
BOUNDARY_JACOBIAN = True
"""Whether :func:`ngcrack.fem.assembly.solve_steady` linearises a nonlinear boundary form alone
(:class:`BoundaryJacobian`) instead of the whole form."""
RESIDUAL_REFRESH = 1e-4
""":class:`BoundaryJacobian` recomputes the whole form's residual when Newton's error measure
has fallen by this since it last did (otherwise it updates it by the Schur complement)."""
CHORD_TOLERANCE = 1e-3
"""A chord iteration stops when its error measure is below the tolerance and, times its last
contraction ratio (about the error left after the step), below this times the tolerance: a
Newton step below the tolerance leaves an error of the order of its square, a chord step one of
the order of the tolerance.  On the fixed set's zone cases (tests/data/fixed_set.json) this
keeps J*/J_e of the crack-tip model within 1e-13 of the Newton result (6e-12 when stopping at
the tolerance alone)."""


def _pattern_keys(mat) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(rows, cols, row * n + col) of the entries of a sparse matrix, in the order of its values."""
    _, cols, indptr = mat.CSR()
    cols, indptr = np.asarray(cols, dtype=np.int64), np.asarray(indptr, dtype=np.int64)
    rows = np.repeat(np.arange(mat.height, dtype=np.int64), np.diff(indptr))
    return rows, cols, rows * mat.height + cols


class BoundaryJacobian:
    """The Jacobian A + B'(u) of a linear form ``a`` (assembled) plus a nonlinear form that
    lives on boundary elements only (the permeable zone's transport (5.5) on the ligament),
    assembled by linearising the boundary form alone and adding it to A's matrix in place.

    With static condensation ``a.mat`` is A's Schur complement on the coupling dofs; the
    boundary form touches no element-interior dof (an H1 boundary element has none of the
    cell's interior dofs), so the Schur complement of the Jacobian is ``a.mat`` + B'(u) and the
    harmonic extension and the inner solve stay A's (verified at Pe = 1e6, l_c/h = 1e-5,
    order 2: entries within 3e-16 of ``a.AssembleLinearization``, relative to the largest).

    The residual is updated the same way (:meth:`residual`): from the whole form's residual
    r_m at an iterate u_m (``a.Apply``), r(u) = r_m' + S (u - u_m)_c + B(u) - B(u_m) after one
    or more steps from u_m, with S A's Schur complement (kept apart) and r_m' = r_m condensed
    (r_m,c - A_ci A_ii^-1 r_m,i on the coupling rows, 0 on the interior ones).  Why: a step
    from u_m moves the interior dofs by the harmonic extension of the coupling ones plus
    A_ii^-1 r_m,i (the inner solve), which clears the interior residual and adds
    -A_ci A_ii^-1 r_m,i to the coupling rows; later steps, whose interior residual is 0, move
    them by the harmonic extension alone (A d is then S d_c on the coupling rows, 0 on the
    interior ones).  S u itself is not used: its rounding (the Schur complement's
    cancellation) stalls Newton's error measure near 1e-12, where the whole form's residual
    reaches 1e-16; the update adds the rounding of S (u - u_m) only, so r_m is recomputed
    whenever the error measure has fallen by :data:`RESIDUAL_REFRESH` since u_m.  Its costs
    against the whole form's: docs/notes/speed.md, "Newton's constants".

    :meth:`applies` says whether the boundary form's entries all lie in A's pattern and off the
    interior dofs; otherwise the caller linearises the whole form.
    """

    def __init__(self, a: ngs.BilinearForm, nonlinear):
        self.a = a
        self.b = ngs.BilinearForm(a.space, condense=False)
        self.b += nonlinear
        self.values = np.asarray(a.mat.CSR()[0])  # a view of a.mat's entries
        self.base = self.values.copy()  # A's (its Schur complement when condensed)
        self.linear = a.mat.CreateMatrix()
        self.linear.AsVector().data = a.mat.AsVector()
        self.u_m, self.r_m, self.b_m = (a.mat.CreateColVector() for _ in range(3))
        self.boundary, self.delta = a.mat.CreateColVector(), a.mat.CreateColVector()
        self.refreshes = 0
        self.positions: np.ndarray | None = None
        self.interior = np.zeros(a.space.ndof, dtype=bool)

    def applies(self, u) -> bool:
        """Linearise the boundary form at ``u`` once and find where its entries go in A's."""
        self.b.AssembleLinearization(u)
        rows, cols, keys = _pattern_keys(self.b.mat)
        fes = self.a.space
        interior = np.array(fes.FreeDofs(False), dtype=bool) & ~np.array(fes.FreeDofs(True), dtype=bool)
        self.interior = interior if self.a.condense else np.zeros_like(interior)
        if self.a.condense and (interior[rows].any() or interior[cols].any()):
            return False
        a_keys = _pattern_keys(self.a.mat)[2]
        positions = np.searchsorted(a_keys, keys)
        inside = positions < len(a_keys)
        if not inside.all() or not np.array_equal(a_keys[positions], keys):
            return False
        self.positions = positions
        return True

    def residual(self, u, r, *, refresh: bool) -> None:
        """r = the residual of the whole form ``a`` (the linear part and the boundary form
        already added to it) at ``u``: with ``refresh`` from ``a.Apply`` (and kept as r_m),
        else updated from the last r_m (see above)."""
        a = self.a
        if refresh:
            a.Apply(u, r)
            self.r_m.data = r
            if a.condense:  # the step from here clears the interior residual: keep it condensed
                self.r_m.data += a.harmonic_extension_trans * r
                self.r_m.FV().NumPy()[self.interior] = 0.0
            self.u_m.data = u
            self.b.Apply(u, self.b_m)
            self.refreshes += 1
            return
        self.delta.data = u - self.u_m
        self.b.Apply(u, self.boundary)
        r.data = self.r_m + self.linear * self.delta
        r.data += self.boundary - self.b_m

    def assemble(self, u) -> None:
        """Set ``a.mat`` to the Jacobian at ``u``."""
        if self.positions is None:
            raise RuntimeError("BoundaryJacobian.assemble before applies() returned True")
        self.b.AssembleLinearization(u)
        self.values[:] = self.base
        np.add.at(self.values, self.positions, np.asarray(self.b.mat.CSR()[0]))


class _Linearisation:
    """The Jacobian of ``a`` at some iterate, factorised: solves J w = r for the whole system
    (with ``a.condense``: the Schur complement of the coupling dofs factorised, the interior
    dofs by the harmonic extension and the inner solve of the same Jacobian, as
    ``ngsolve.solvers.Newton``).  The Jacobian is ``a.AssembleLinearization``, or with a
    :class:`BoundaryJacobian` its cheaper sum.  ``a.mat``, its harmonic extension and inner solve
    stay those of the last :meth:`factorise` as long as nothing else assembles ``a``."""

    def __init__(self, a, freedofs, kind: str, jacobian: BoundaryJacobian | None = None):
        self.a, self.freedofs, self.kind, self.jacobian = a, freedofs, kind, jacobian
        self.inv = None
        self.factorizations = 0
        self.uses = 0

    def factorise(self, u) -> None:
        if self.jacobian is None:
            self.a.AssembleLinearization(u)
        else:
            self.jacobian.assemble(u)
        kind = self.kind  # a value of choose_inverse (tests/test_reliability.py reads the call)
        self.inv = self.a.mat.Inverse(self.freedofs, inverse=kind)
        self.factorizations += 1
        self.uses = 0

    def solve(self, r, w) -> None:
        """w = J^-1 r; ``r`` is changed (condensed: the interior residual is moved to the
        coupling dofs), so that r . w is Newton's error measure squared."""
        a = self.a
        if a.condense:
            r.data += a.harmonic_extension_trans * r
            w.data = self.inv * r
            w.data += a.harmonic_extension * w
            w.data += a.inner_solve * r
        else:
            w.data = self.inv * r
        self.uses += 1


def solve_newton(a: ngs.BilinearForm, gfu: ngs.GridFunction, *, inverse: str = "auto",
                 maxerr: float, maxit: int = 30, dampfactor: float = 1.0,
                 ratio: float | None = None, max_reuse: int | None = None,
                 jacobian: BoundaryJacobian | None = None, line_search: bool = False) -> dict:
    """Newton's method on the nonlinear form ``a`` from the current ``gfu`` (whose Dirichlet
    values are set), keeping the factorisation of the last Jacobian while it converges fast.

    Each step solves J w = r for the residual r = A(u) of the whole form and sets u -= tau w
    (tau = min(1, step dampfactor)); its error measure is sqrt(|r . w|).  A step keeps the last
    Jacobian and its factorisation (a chord, or modified-Newton, step: only the residual is new)
    unless its error measure exceeds ``ratio`` times the previous step's, or the factorisation
    has served ``max_reuse`` steps while the last step contracted by less than
    1/:data:`KEEP_CONTRACTION` (then the Jacobian is assembled and factorised at the same
    iterate and the step redone).  ``ratio`` and ``max_reuse`` default to
    :data:`REFACTORIZE_RATIO` and :data:`MAX_REUSE` (read at the call); with ``max_reuse = 0``
    every step is a Newton step, as ``ngsolve.solvers.Newton`` takes them (the same error
    measures: tests/test_newton.py).  The Jacobian is ``a.AssembleLinearization`` or, given a
    :class:`BoundaryJacobian` (whose :meth:`~BoundaryJacobian.applies` returned True), its sum,
    and the residual is then the boundary Jacobian's update (``gfu`` must hold the interior dofs
    of a condensed linear solve, as :func:`ngcrack.fem.assembly.solve_steady` leaves them).

    With ``line_search`` (not with a :class:`BoundaryJacobian`) a step is backtracked: tau is
    halved, at most :data:`LINE_SEARCH_HALVINGS` times, until the Euclidean norm of the residual
    on the free dofs falls, |r(u - tau w)| <= (1 - 1e-4 tau) |r(u)| (Armijo); a chord step that
    finds no such tau is redone on a new factorisation, a Newton step that finds none ends the
    iteration (``reason`` "line search").  A residual that is not finite (NaN where the law is
    undefined at an integration point, such as the gel below its dry volume) counts as no
    decrease, so the step is shortened.  A step whose error measure is already below ``maxerr``
    is taken whole if its residual is finite (at the rounding level the norm need not fall).

    The iteration stops when the error measure falls below ``maxerr``.  After a Newton step the
    iterate is then converged far below ``maxerr`` (quadratically), after a chord step only to
    about the contraction ratio times it, so a chord step stops the iteration only when its
    error measure times its contraction ratio is below :data:`CHORD_TOLERANCE` times ``maxerr``
    too.  A chord iteration that stalls (at the rounding level, say) refactorises by the
    ``ratio`` test, and that Newton step stops it.  An error measure that is not finite or
    exceeds :data:`DIVERGENCE` times the first ends it as diverged.

    Why: the linearisation of the whole form (autodiff over every element, the bulk too) and
    its factorisation are most of a Newton step; a chord step is one residual and one solve
    with the kept factors (the costs: docs/notes/speed.md, "Newton's constants").

    Returns diagnostics (module docstring; ``newton_status`` 0).  Raises :class:`SolveError`
    with the history when a linearisation is singular or cannot be factorised, when ``maxit``
    steps do not converge, the iteration diverges or the line search fails (``check =
    "newton_converged"``, ``newton_status`` -1, ``reason``) and when the solution is not finite
    (``"fields_finite"``).
    """
    kind = choose_inverse(inverse)
    ratio = REFACTORIZE_RATIO if ratio is None else ratio
    max_reuse = MAX_REUSE if max_reuse is None else max_reuse
    line_search = line_search and jacobian is None
    fes = gfu.space
    lin = _Linearisation(a, fes.FreeDofs(a.condense), kind, jacobian)
    r, w = gfu.vec.CreateVector(), gfu.vec.CreateVector()
    search = _LineSearch(a, gfu) if line_search else None
    history: list[float] = []
    reused = 0
    refresh, refreshed_at = True, math.inf
    converged = False
    reason = ""
    step = 0
    try:
        with ngs.TaskManager():
            for step in range(1, maxit + 1):
                if search is not None:
                    search.residual(r)
                elif jacobian is None:
                    a.Apply(gfu.vec, r)
                else:
                    refresh = not history or history[-1] < RESIDUAL_REFRESH * refreshed_at
                    jacobian.residual(gfu.vec, r, refresh=refresh)
                fast = (max_reuse > 0 and len(history) > 1
                        and history[-1] < KEEP_CONTRACTION * history[-2])
                fresh = lin.inv is None or (lin.uses >= max_reuse + 1 and not fast)
                if fresh:
                    lin.factorise(gfu.vec)
                keep = None if fresh else r.CreateVector()
                if keep is not None:
                    keep.data = r
                lin.solve(r, w)
                err = math.sqrt(abs(ngs.InnerProduct(w, r)))
                if not fresh and history and err > ratio * history[-1]:
                    r.data = keep  # contracting too slowly: a Newton step from here instead
                    lin.factorise(gfu.vec)
                    lin.solve(r, w)
                    err = math.sqrt(abs(ngs.InnerProduct(w, r)))
                    fresh = True
                tau = min(1.0, step * dampfactor)
                if search is not None:
                    tau = search.backtrack(w, tau, converged=err < maxerr)
                    if tau == 0.0 and not fresh:  # no descent along the chord step: a Newton step
                        r.data = search.r0
                        lin.factorise(gfu.vec)
                        lin.solve(r, w)
                        err = math.sqrt(abs(ngs.InnerProduct(w, r)))
                        fresh = True
                        tau = search.backtrack(w, min(1.0, step * dampfactor), converged=err < maxerr)
                    if tau == 0.0:
                        history.append(err)
                        reason = "line search: no step along the Newton direction lowers the residual"
                        break
                reused += not fresh
                if jacobian is not None and refresh:
                    refreshed_at = err
                if search is None:
                    gfu.vec.data -= tau * w
                history.append(err)
                if not math.isfinite(err) or err > DIVERGENCE * history[0]:
                    reason = f"diverged (error measure {err:.2e}, first {history[0]:.2e})"
                    break
                contraction = err / history[-2] if len(history) > 1 else 1.0
                if err < maxerr and (fresh or err * contraction < CHORD_TOLERANCE * maxerr):
                    converged = True
                    break
    except Exception as exc:  # a singular linearisation (element or global)
        trail = ", ".join(f"{e:.2e}" for e in history[-8:])
        raise SolveError(f"Newton failed: the linearisation is singular or could not be factorised "
                         f"({exc}; error measure so far: {trail or 'none'})",
                         {"inverse": kind, "check": "newton_converged", "newton_history": history,
                          "factorizations": lin.factorizations, "reason": "factorisation"}) from exc
    diagnostics = {"inverse": kind, "newton_iterations": step, "newton_history": history,
                   "newton_status": 0 if converged else -1, "factorizations": lin.factorizations,
                   "newton_steps_reused": reused}
    if search is not None:
        diagnostics["line_search_backtracks"] = search.backtracks
    try:
        check_finite(gfu)
        finite, nonfinite = True, ""
    except SolveError as exc:
        finite, nonfinite = False, str(exc)
        diagnostics.update(exc.diagnostics)
    if not converged or not finite:
        diagnostics["check"] = "newton_converged" if finite else "fields_finite"
        trail = ", ".join(f"{e:.2e}" for e in history[-8:])
        why = f"the solution is not finite ({nonfinite})" if not finite else \
            reason or f"no convergence in {step} iterations"
        diagnostics["reason"] = why
        raise SolveError(f"Newton failed: {why} (error measure, last iterations: {trail}; "
                         f"tolerance {maxerr:.1e}; {lin.factorizations} factorisations)", diagnostics)
    return diagnostics


DIVERGENCE = 1e8
"""Newton ends as diverged when its error measure exceeds this times its first."""
LINE_SEARCH_HALVINGS = 12
"""Halvings of the step of the backtracking line search before it gives up (tau >= 2^-12)."""


class _LineSearch:
    """The backtracking line search of :func:`solve_newton`: the residual of the whole form and its
    norm on the free dofs at the current iterate (:attr:`r0`, kept) and at the trial ones."""

    def __init__(self, a: ngs.BilinearForm, gfu: ngs.GridFunction):
        self.a, self.gfu = a, gfu
        self.free = ngs.Projector(gfu.space.FreeDofs(False), True)
        self.r0, self.trial_r, self.u0 = (gfu.vec.CreateVector() for _ in range(3))
        self.norm0 = math.nan
        self.fresh = False  # whether r0 is the residual at the current iterate already
        self.backtracks = 0

    def _norm(self, vec) -> float:
        kept = vec.CreateVector()
        kept.data = self.free * vec
        return float(kept.Norm())

    def residual(self, r) -> None:
        """r = the residual at the current iterate (the last accepted trial's, when there is one)."""
        if not self.fresh:
            self.a.Apply(self.gfu.vec, self.r0)
        self.norm0 = self._norm(self.r0)
        r.data = self.r0
        self.fresh = False

    def backtrack(self, w, tau: float, converged: bool = False) -> float:
        """Move the iterate to u - tau w with the first tau of tau, tau/2, ... that lowers the
        residual norm enough (and keep that residual), or leave it and return 0.  A residual
        that is not finite is no decrease; with ``converged`` (the step's error measure is below
        the tolerance) a finite residual is enough."""
        self.u0.data = self.gfu.vec
        for _ in range(LINE_SEARCH_HALVINGS + 1):
            self.gfu.vec.data = self.u0 - tau * w
            self.a.Apply(self.gfu.vec, self.trial_r)
            norm = self._norm(self.trial_r)
            if math.isfinite(norm) and (converged or norm <= (1 - 1e-4 * tau) * self.norm0):
                self.r0.data = self.trial_r
                self.fresh = True
                return tau
            tau /= 2
            self.backtracks += 1
        self.gfu.vec.data = self.u0
        return 0.0


@dataclass(frozen=True, kw_only=True)
class LoadPath:
    """A load parameter p stepped from ``start`` (where ``gfu`` holds a solution, or the unloaded
    state) to ``stop``: ``apply(p)`` sets the load at p (the Dirichlet data on the GridFunction, a
    ``ngsolve.Parameter`` of the forms); the first step is ``first_step``, a failed step is halved
    down to ``min_step`` (default ``first_step`` / 2^10), a converged one grown by ``grow``, at
    most ``max_steps`` steps tried.  ``name`` names p in messages (e.g. ``"lambda"``).
    ``first_guess(p)``, when given, sets the predictor of a step taken before any step has
    converged (the homogeneous deformation at p, say) in place of the start's solution; ``apply``
    is called after it.  ``apply`` must change only the Dirichlet dofs
    (:class:`ngcrack.fem.assembly.BoundaryValues`), or it destroys the predictor.  ``on_step(p,
    report)``, when given, is called after each converged step with the GridFunction holding the
    solution at p and the diagnostics so far (those :func:`continuation` returns): what a caller
    records along the path.  ``stops`` are loads between start and stop that a step never passes:
    the stepping lands on each of them."""

    apply: Callable[[float], None]
    start: float
    stop: float
    first_step: float
    min_step: float | None = None
    grow: float = 1.5
    max_steps: int = 200
    name: str = "load"
    first_guess: Callable[[float], None] | None = None
    on_step: Callable[[float, dict], None] | None = None
    stops: tuple[float, ...] = ()


def continuation(newton: Callable[[], dict], gfu: ngs.GridFunction, path: LoadPath) -> dict:
    """Step ``path`` from its start to its stop, solving at each step with ``newton()`` (a call of
    :func:`solve_newton` on ``gfu``, say) from a secant predictor.

    The predictor at p_(k+1) is u_k + (p_(k+1) - p_k)/(p_k - p_(k-1)) (u_k - u_(k-1)) (u_k itself
    at the first step, or ``path.first_guess(p_1)``), then ``path.apply(p_(k+1))`` sets the load (the Dirichlet values
    override the predictor's).  A step whose Newton raises :class:`SolveError` is undone (u_k and
    p_k restored) and halved; a converged one is kept and the next step is ``grow`` times longer
    (never past ``stop``).  Raises :class:`SolveError` (``check = "load_stepping"``) naming the
    last converged p and the reason when the step falls below ``min_step`` or ``max_steps`` steps
    did not reach ``stop``.  Returns the diagnostics: ``load_steps`` (the converged steps),
    ``load_step_failures``, ``load_history`` (per converged step: p, its Newton iterations and
    factorisations), ``load_rejected`` ((p, reason) of each failed step), ``last_converged``,
    and ``newton_iterations``, ``factorizations`` summed.
    """
    direction = 1.0 if path.stop >= path.start else -1.0
    step = abs(path.first_step)
    min_step = step / 2 ** 10 if path.min_step is None else abs(path.min_step)
    done, u_done = path.start, gfu.vec.CreateVector()
    u_done.data = gfu.vec
    previous: tuple[float, ngs.BaseVector] | None = None
    history: list[dict] = []
    rejected: list[tuple[float, str]] = []
    failures, iterations, factorizations, tried = 0, 0, 0, 0
    reason = ""

    def report() -> dict:
        return {"load_steps": len(history), "load_step_failures": failures, "load_history": history,
                "load_rejected": rejected,
                "last_converged": done, "newton_iterations": iterations, "factorizations": factorizations}

    while direction * (path.stop - done) > 0:
        if tried >= path.max_steps:
            reason = f"{path.max_steps} steps did not reach {path.name} = {path.stop:.6g}"
            break
        tried += 1
        target = done + direction * min(step, direction * (path.stop - done))
        for stop in sorted(path.stops, key=lambda p: direction * p):  # the first stop past done, not overshot
            if direction * (stop - done) > 0:
                if direction * (target - stop) > 0:
                    target = stop
                break
        gfu.vec.data = u_done
        if previous is not None:
            gfu.vec.data += (target - done) / (done - previous[0]) * (u_done - previous[1])
        elif path.first_guess is not None:
            path.first_guess(target)
        path.apply(target)
        try:
            d = newton()
        except SolveError as exc:
            failures += 1
            iterations += len(exc.diagnostics.get("newton_history", ()))
            factorizations += int(exc.diagnostics.get("factorizations", 0))
            reason = str(exc)
            rejected.append((target, reason))
            gfu.vec.data = u_done
            path.apply(done)
            step /= 2
            if step < min_step:
                reason = f"the step fell below {min_step:.3g} ({reason})"
                break
            continue
        iterations += d["newton_iterations"]
        factorizations += d["factorizations"]
        history.append({path.name: target, "newton_iterations": d["newton_iterations"],
                        "factorizations": d["factorizations"]})
        if path.on_step is not None:
            path.on_step(target, report())
        kept = gfu.vec.CreateVector()
        kept.data = gfu.vec
        previous, done, u_done = (done, u_done), target, kept
        step *= path.grow
    else:
        return report()
    diagnostics = {**report(), "check": "load_stepping", "reason": reason}
    raise SolveError(f"load stepping stopped at {path.name} = {done:.6g}, the last converged step "
                     f"(target {path.stop:.6g}): {reason}", diagnostics)
