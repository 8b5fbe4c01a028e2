"""Direct solution of the (nonsymmetric) discrete systems, with checks.

Only LU-type inverses are used: ``sparsecholesky`` silently returns wrong answers on
nonsymmetric systems, and SUPG makes every system here nonsymmetric.

The BLAS threads are limited here, in one place: :func:`solve_steady` runs under
``threadpoolctl.threadpool_limits(BLAS_THREADS, "blas")``, so OpenBLAS (or MKL) threads do
not compete with NGSolve's TaskManager, whatever the environment says (unless the environment
already limits them to one: :func:`blas_limited_by_environment`).
"""

from __future__ import annotations

import contextlib
import math
import os
import time
from functools import cache

import ngsolve as ngs
import numpy as np

from ..errors import SolveError
from .checks import check_finite

__all__ = ["SolveError", "BLAS_THREADS", "BoundaryJacobian", "blas_limited_by_environment", "choose_inverse",
           "solve_linear", "solve_with", "solve_newton", "solve_steady"]

BLAS_THREADS = 1
"""BLAS threads during a solve: NGSolve's TaskManager already uses the cores, and BLAS threads
on top of it compete with it.  Measured (``ngcrack run --Pe 1``, 2 cores, loaded machine, 3
runs each, CPU seconds of the process): 1.27-1.29 with OPENBLAS_NUM_THREADS=1, 1.53-1.90 with
OpenBLAS's default 2 threads and no limit, 1.34-1.45 with this limit alone; the solve itself
(``ngcrack.solve``, in process) takes the same CPU under the limit as with the variable."""


def blas_limited_by_environment() -> bool:
    """Whether the environment already runs the BLAS on one thread: ``OPENBLAS_NUM_THREADS`` (or
    ``OMP_NUM_THREADS``) is 1, and so is ``MKL_NUM_THREADS`` (or ``OMP_NUM_THREADS``) when mkl is
    present.  Then :func:`solve_steady` does not start threadpoolctl, whose scan of the loaded
    libraries cost 9 ms of the 0.11 s of ``ngcrack run --Pe 1`` after its imports (cProfile).  The
    variables are read by the BLAS when it loads: one set later in a process that already loaded
    it is believed here without being in force (a slower solve, not a different one)."""
    env = os.environ
    omp = env.get("OMP_NUM_THREADS") == "1"
    if not (env.get("OPENBLAS_NUM_THREADS") == "1" or omp):
        return False
    return not _pardiso_available() or env.get("MKL_NUM_THREADS") == "1" or omp


@cache
def _pardiso_available() -> bool:
    """Whether NGSolve's pardiso works here: it factorises and solves diag(1, 2) (a probe with
    free dofs: pardiso fails on an empty system even when present).  A matrix built from
    COO costs 0.4 ms without mkl; the probe on an assembled H1 form it replaced cost 4.6 ms of
    every process."""
    matrix = ngs.la.SparseMatrixd.CreateFromCOO([0, 1], [0, 1], [1.0, 2.0], 2, 2)
    try:
        inverse = matrix.Inverse(inverse="pardiso")
    except Exception:  # NGSolve raises a plain Exception when the type is unknown or mkl is missing
        return False
    rhs, x = matrix.CreateColVector(), matrix.CreateColVector()
    rhs[:] = 1.0
    x.data = inverse * rhs
    return bool(np.allclose(x.FV().NumPy(), [1.0, 0.5]))


def choose_inverse(name: str = "auto") -> str:
    """Resolve ``auto`` to ``pardiso`` when NGSolve has it, else ``umfpack``."""
    if name == "auto":
        return "pardiso" if _pardiso_available() else "umfpack"
    if name == "pardiso" and not _pardiso_available():
        raise ValueError("inverse = 'pardiso' is not available: install mkl (pip install mkl) "
                         "or choose 'umfpack'")
    if name not in ("umfpack", "pardiso"):
        raise ValueError(f"inverse = {name!r} is not one of 'auto', 'umfpack', 'pardiso'")
    return name


def solve_linear(a: ngs.BilinearForm, f: ngs.LinearForm, gfu: ngs.GridFunction, *,
                 inverse: str = "auto") -> dict:
    """Solve a(u, v) = f(v) for ``gfu`` whose Dirichlet values are already set.

    With ``a.condense`` the element-interior dofs are eliminated element by element
    (static condensation) and only the coupling dofs go to the direct solver.  Returns
    diagnostics (inverse used, ``relative_residual`` of the system the direct solver saw).
    Raises :class:`SolveError` if the factorisation fails, the solution is not finite or
    that residual exceeds 1e-8.

    The residual is the check of the direct solve: with condensation, of the condensed
    (Schur complement) system S x = g on the free coupling dofs, |g - S x| / |g| (one sparse
    product with the assembled S; the interior dofs then follow from element-local solves,
    exact up to rounding, and a NaN there is caught by the finiteness check); without it,
    of the whole system.  (The whole system's residual after a condensed solve needs the form
    applied element by element, twice: 14 % of the strip solves of the Fig. 6 grid at
    ``--tol 1e-4``, measured with cProfile.)
    """
    kind = choose_inverse(inverse)
    fes = gfu.space
    try:
        inv = a.mat.Inverse(fes.FreeDofs(a.condense), inverse=kind)
    except Exception as exc:  # singular matrix, solver failure
        raise SolveError(f"direct solver {kind!r} failed (singular matrix or solver failure): {exc}",
                         {"inverse": kind, "check": "factorisation"}) from exc
    free = ngs.Projector(fes.FreeDofs(a.condense), True)
    rhs, step = solve_with(a, f, gfu, inv)
    residual = rhs.CreateVector()
    residual.data = rhs - a.mat * step
    relative_residual = _free_norm(residual, free) / max(_free_norm(rhs, free), 1e-300)
    diagnostics: dict[str, object] = {"inverse": kind, "condensed": bool(a.condense),
                                      "relative_residual": relative_residual}
    try:
        check_finite(gfu)
    except SolveError as exc:
        diagnostics.update(exc.diagnostics)
        raise SolveError(f"the solution contains NaN or Inf (singular or ill-posed system): {exc}",
                         diagnostics) from None
    if not relative_residual <= 1e-8:  # NaN too
        diagnostics["check"] = "linear_residual"
        raise SolveError(f"linear solve left a relative residual of {relative_residual:.2e} "
                         "(> 1e-8): the system is singular or badly conditioned", diagnostics)
    return diagnostics


def solve_with(a: ngs.BilinearForm, f: ngs.LinearForm, gfu: ngs.GridFunction, inv):
    """Solve a(u, v) = f(v) for ``gfu`` (Dirichlet values set) with ``inv``, an inverse of
    ``a.mat`` on the free dofs (a factorisation, or an iterative solver).  With ``a.condense``
    (as ``ngsolve.solvers.BVP``) ``inv`` solves the condensed system of the coupling dofs and
    the interior dofs follow element by element.  Returns ``(rhs, step)``: the right-hand side
    ``inv`` was given and its answer, for the residual check of :func:`solve_linear`."""
    fes = gfu.space
    rhs = f.vec.CreateVector()
    rhs.data = f.vec
    if a.condense:
        rhs.data += a.harmonic_extension_trans * rhs
        interior = fes.FreeDofs(False) & ~fes.FreeDofs(True)
        ngs.Projector(interior, False).Project(gfu.vec)
    rhs.data -= a.mat * gfu.vec
    step = rhs.CreateVector()
    step.data = inv * rhs
    gfu.vec.data += step
    if a.condense:
        gfu.vec.data += a.harmonic_extension * gfu.vec
        gfu.vec.data += a.inner_solve * rhs
    return rhs, step


def _free_norm(vec, free: ngs.Projector) -> float:
    """The Euclidean norm of ``vec`` on the dofs the projector ``free`` keeps."""
    kept = vec.CreateVector()
    kept.data = free * vec
    return float(kept.Norm())


REFACTORIZE_RATIO = 0.25
"""A step on a kept factorisation whose error measure exceeds this times the previous step's
is redone on a new factorisation of the Jacobian at the same iterate: the chord iteration
contracts too slowly there.  Measured at Pe = 1e6, l_c/h = 1e-5, order 2 (17.4k dofs, loaded
machine): a factorisation 0.35-0.44 s, a chord step (residual update and solve) 0.14-0.15 s;
the chord steps from the second Newton iterate on contract by 1/60 each."""
MAX_REUSE = 4
"""Steps on one factorisation at most before the Jacobian is factorised again (keeps the
steps of a slowly contracting chord iteration, 0.13 a step at Pe = 1e7, below the 10 that
tests/test_cohesive.py allows)."""
KEEP_CONTRACTION = 0.05
"""A chord iteration whose last step contracted the error measure by more than 1/this keeps its
factorisation past :data:`MAX_REUSE` steps (not with ``max_reuse = 0``).  Measured at Pe = 1e6,
l_c/h = 1e-5, order 2 on the default mesh (17.4k dofs): the chord steps from the second
Newton iterate on contract by 1/60 to 1/70, and the fourth factorisation, which MAX_REUSE
forced at 2e-9, was 0.13 s of a 0.85 s solve."""
BOUNDARY_JACOBIAN = True
"""Whether :func:`solve_steady` linearises a nonlinear boundary form alone
(:class:`BoundaryJacobian`) instead of the whole form."""
RESIDUAL_REFRESH = 1e-4
""":class:`BoundaryJacobian` recomputes the whole form's residual when Newton's error measure
has fallen by this since it last did (otherwise it updates it by the Schur complement)."""
CHORD_TOLERANCE = 1e-3
"""A chord iteration stops when its error measure is below the tolerance and, times its last
contraction ratio (about the error left after the step), below this times the tolerance: a
Newton step below the tolerance leaves an error of the order of its square, a chord step one of
the order of the tolerance.  Measured on the fixed set's zone cases (tests/data/fixed_set.json):
stopping at the tolerance alone moved J*/J_e of the crack-tip model by 6e-12; with this, by
less than 1e-13."""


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
    harmonic extension and the inner solve stay A's.  Measured at Pe = 1e6, l_c/h = 1e-5,
    order 2: entries within 3e-16 of ``a.AssembleLinearization`` (relative to the largest), the
    harmonic extension and the inner solve within 8e-16.

    The residual is updated the same way (:meth:`residual`): from the whole form's residual
    r_m at an iterate u_m (``a.Apply``), r(u) = r_m' + S (u - u_m)_c + B(u) - B(u_m) after one
    or more steps from u_m, with S A's Schur complement (kept apart) and r_m' = r_m condensed
    (r_m,c - A_ci A_ii^-1 r_m,i on the coupling rows, 0 on the interior ones).  Why: a step
    from u_m moves the interior dofs by the harmonic extension of the coupling ones plus
    A_ii^-1 r_m,i (the inner solve), which clears the interior residual and adds
    -A_ci A_ii^-1 r_m,i to the coupling rows; later steps, whose interior residual is 0, move
    them by the harmonic extension alone (A d is then S d_c on the coupling rows, 0 on the
    interior ones).  S u itself is not used: its rounding (the Schur complement's
    cancellation) left Newton's error measure at 1e-12 where the whole form's residual reaches
    1e-16, and moved J*/J_e by 3e-10 (Pe = 1e6, l_c/h = 1e-5, order 2); the update adds the
    rounding of S (u - u_m) only, so r_m is recomputed whenever the error measure has fallen
    by :data:`RESIDUAL_REFRESH` since u_m.  Measured on a loaded machine, Pe = 1e6, l_c/h =
    1e-5: the whole form's linearisation 2.8-3.2 s and residual 0.25-0.56 s at order 5 (58.6k
    dofs), its residual 0.3 s at order 2 (17.4k dofs), where this Jacobian took 0.04-0.05 s
    and the residual update 0.07-0.08 s.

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
                 jacobian: BoundaryJacobian | None = None) -> dict:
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
    of a condensed linear solve, as :func:`solve_steady` leaves them).

    The iteration stops when the error measure falls below ``maxerr``.  After a Newton step the
    iterate is then converged far below ``maxerr`` (quadratically), after a chord step only to
    about the contraction ratio times it, so a chord step stops the iteration only when its
    error measure times its contraction ratio is below :data:`CHORD_TOLERANCE` times ``maxerr``
    too.  A chord iteration that stalls (at the rounding level, say) refactorises by the
    ``ratio`` test, and that Newton step stops it.

    Why: the linearisation of the whole form (autodiff over every element, the bulk too) and
    its factorisation are most of a Newton step; a chord step is one residual and one solve
    with the kept factors.  Measured at Pe = 1e6, l_c/h = 1e-5, order 5 (58.6k dofs, 18.5k
    coupling dofs; loaded machine): linearisation 2.8-3.2 s, factorisation 0.9-1.2 s, residual
    0.25-0.56 s, solve 0.09-0.15 s per step.

    Returns diagnostics: inverse, ``newton_iterations`` (the steps), ``newton_history`` (their
    error measures), ``newton_status`` (0), ``factorizations`` (the Jacobians factorised) and
    ``newton_steps_reused`` (the chord steps).  Raises :class:`SolveError` with the history when
    a linearisation is singular or cannot be factorised, when ``maxit`` steps do not converge
    (``check = "newton_converged"``, ``newton_status`` -1) and when the solution is not finite
    (``"fields_finite"``): NGSolve's own ``Newton`` prints a warning and returns -1 instead.
    """
    kind = choose_inverse(inverse)
    ratio = REFACTORIZE_RATIO if ratio is None else ratio
    max_reuse = MAX_REUSE if max_reuse is None else max_reuse
    fes = gfu.space
    lin = _Linearisation(a, fes.FreeDofs(a.condense), kind, jacobian)
    r, w = gfu.vec.CreateVector(), gfu.vec.CreateVector()
    history: list[float] = []
    reused = 0
    refresh, refreshed_at = True, math.inf
    converged = False
    step = 0
    try:
        with ngs.TaskManager():
            for step in range(1, maxit + 1):
                if jacobian is None:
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
                reused += not fresh
                if jacobian is not None and refresh:
                    refreshed_at = err
                gfu.vec.data -= min(1.0, step * dampfactor) * w
                history.append(err)
                contraction = err / history[-2] if len(history) > 1 else 1.0
                if err < maxerr and (fresh or err * contraction < CHORD_TOLERANCE * maxerr):
                    converged = True
                    break
    except Exception as exc:  # a singular linearisation (element or global)
        trail = ", ".join(f"{e:.2e}" for e in history[-8:])
        raise SolveError(f"Newton failed: the linearisation is singular or could not be factorised "
                         f"({exc}; error measure so far: {trail or 'none'})",
                         {"inverse": kind, "check": "newton_converged", "newton_history": history,
                          "factorizations": lin.factorizations}) from exc
    diagnostics = {"inverse": kind, "newton_iterations": step, "newton_history": history,
                   "newton_status": 0 if converged else -1, "factorizations": lin.factorizations,
                   "newton_steps_reused": reused}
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
            f"no convergence in {step} iterations"
        raise SolveError(f"Newton failed: {why} (error measure, last iterations: {trail}; "
                         f"tolerance {maxerr:.1e}; {lin.factorizations} factorisations)", diagnostics)
    return diagnostics


def solve_steady(a: ngs.BilinearForm, f: ngs.LinearForm, gfu: ngs.GridFunction, *,
                 inverse: str, nonlinear=None, maxerr: float | None = None,
                 maxit: int = 25) -> tuple[dict, dict]:
    """Assemble and solve a steady problem whose Dirichlet values are set in ``gfu``.

    The linear form ``a`` is solved directly; with ``nonlinear`` (a symbolic form such
    as the permeable zone's transport, added to ``a``) Newton continues from that solution
    (:func:`solve_newton`, tolerance ``maxerr``, on the :class:`BoundaryJacobian` when the
    form lives on boundary elements and :data:`BOUNDARY_JACOBIAN` is set); like
    ``ngsolve.solvers.Newton`` it solves A(u) = 0, i.e. ``f`` must be 0 there (all loading
    here is Dirichlet).  Returns the
    diagnostics (``factorizations`` counts the linear solve's and Newton's) and the times
    ``{"assemble_s", "solve_s"}``.
    """
    if blas_limited_by_environment():
        limits: contextlib.AbstractContextManager = contextlib.nullcontext()
    else:
        from threadpoolctl import threadpool_limits  # 2.6 ms of import, 9 ms of scanning

        limits = threadpool_limits(limits=BLAS_THREADS, user_api="blas")
    with limits:
        return _solve_steady(a, f, gfu, inverse=inverse, nonlinear=nonlinear, maxerr=maxerr, maxit=maxit)


def _solve_steady(a, f, gfu, *, inverse, nonlinear, maxerr, maxit):
    t0 = time.perf_counter()
    try:
        with ngs.TaskManager():
            a.Assemble()
            f.Assemble()
    except Exception as exc:  # static condensation inverts each element's interior block
        raise SolveError(f"assembly failed (singular element matrix or bad coefficients): {exc}",
                         {"check": "factorisation"}) from exc
    times = {"assemble_s": time.perf_counter() - t0}
    t0 = time.perf_counter()
    with ngs.TaskManager():
        diagnostics = solve_linear(a, f, gfu, inverse=inverse)
    diagnostics["newton_iterations"] = 0
    diagnostics["factorizations"] = 1
    if nonlinear is not None:
        with ngs.TaskManager():
            jacobian = BoundaryJacobian(a, nonlinear) if BOUNDARY_JACOBIAN else None
            if jacobian is not None and not jacobian.applies(gfu.vec):
                jacobian = None
        a += nonlinear
        newton = solve_newton(a, gfu, inverse=inverse, maxerr=maxerr, maxit=maxit, jacobian=jacobian)
        newton["boundary_jacobian"] = jacobian is not None
        newton["factorizations"] += diagnostics["factorizations"]
        diagnostics.update(newton)
    times["solve_s"] = time.perf_counter() - t0
    return diagnostics, times
