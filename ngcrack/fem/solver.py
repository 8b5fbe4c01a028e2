"""Direct solution of the (nonsymmetric) discrete systems, with checks.

Only LU-type inverses are used: ``sparsecholesky`` silently returns wrong answers on
nonsymmetric systems, and SUPG makes every system here nonsymmetric.

The BLAS threads are limited here, in one place: :func:`solve_steady` runs under
``threadpoolctl.threadpool_limits(BLAS_THREADS, "blas")``, so OpenBLAS (or MKL) threads do
not compete with NGSolve's TaskManager, whatever the environment says.
"""

from __future__ import annotations

import time
from functools import cache

import ngsolve as ngs
import numpy as np
from ngsolve.solvers import Newton
from threadpoolctl import threadpool_limits

from ..checks import check_finite
from ..errors import SolveError

__all__ = ["SolveError", "BLAS_THREADS", "choose_inverse", "solve_linear", "solve_newton", "solve_steady"]

BLAS_THREADS = 1
"""BLAS threads during a solve: NGSolve's TaskManager already uses the cores, and BLAS threads
on top of it compete with it.  Measured (``ngcrack run --Pe 1``, 2 cores, loaded machine, 3
runs each, CPU seconds of the process): 1.27-1.29 with OPENBLAS_NUM_THREADS=1, 1.53-1.90 with
OpenBLAS's default 2 threads and no limit, 1.34-1.45 with this limit alone; the solve itself
(``ngcrack.solve``, in process) takes the same CPU under the limit as with the variable."""


@cache
def _pardiso_available() -> bool:
    # a probe with free dofs (pardiso fails on an empty system even when present)
    mesh = ngs.Mesh(ngs.unit_square.GenerateMesh(maxh=0.5))
    fes = ngs.H1(mesh, order=3, dirichlet="left")
    u, v = fes.TnT()
    a = ngs.BilinearForm(ngs.grad(u) * ngs.grad(v) * ngs.dx).Assemble()
    try:
        a.mat.Inverse(fes.FreeDofs(), inverse="pardiso")
    except Exception:  # NGSolve raises a plain Exception when the type is unknown
        return False
    return True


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
    diagnostics (inverse used, relative residual of the whole system).  Raises
    :class:`SolveError` if the factorisation fails or the solution is not finite.
    """
    kind = choose_inverse(inverse)
    fes = gfu.space
    free = fes.FreeDofs()
    residual = f.vec.CreateVector()
    _residual(a, f, gfu, residual)
    rhs_norm = max(_free_norm(residual, free), 1e-300)
    try:
        inv = a.mat.Inverse(fes.FreeDofs(a.condense), inverse=kind)
    except Exception as exc:  # singular matrix, solver failure
        raise SolveError(f"direct solver {kind!r} failed (singular matrix or solver failure): {exc}",
                         {"inverse": kind, "check": "factorisation"}) from exc
    if a.condense:  # as ngsolve.solvers.BVP: the interior dofs follow from the coupling ones
        rhs = f.vec.CreateVector()
        rhs.data = f.vec
        rhs.data += a.harmonic_extension_trans * rhs
        interior = fes.FreeDofs(False) & ~fes.FreeDofs(True)
        ngs.Projector(interior, False).Project(gfu.vec)
        rhs.data -= a.mat * gfu.vec
        gfu.vec.data += inv * rhs
        gfu.vec.data += a.harmonic_extension * gfu.vec
        gfu.vec.data += a.inner_solve * rhs
    else:
        gfu.vec.data += inv * residual
    _residual(a, f, gfu, residual)
    # residual on free dofs only (Dirichlet rows carry the reaction forces)
    relative_residual = _free_norm(residual, free) / rhs_norm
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


def _residual(a, f, gfu, out) -> None:
    """out = f - A u for the whole system (a.mat is only the Schur complement when condensed)."""
    if a.condense:
        a.Apply(gfu.vec, out)
        out.data = f.vec - out
    else:
        out.data = f.vec - a.mat * gfu.vec


def _free_norm(vec, free) -> float:
    mask = np.array(free, dtype=bool)
    return float(np.linalg.norm(vec.FV().NumPy()[mask]))


def solve_newton(a: ngs.BilinearForm, gfu: ngs.GridFunction, *, inverse: str = "auto",
                 maxerr: float, maxit: int = 30, dampfactor: float = 1.0) -> dict:
    """NGSolve's Newton on the nonlinear form ``a`` from the current ``gfu`` (whose
    Dirichlet values are set), with its status checked.

    ``Newton`` prints a warning and returns status -1 when it fails; here that
    raises :class:`SolveError` with the residual history.  Returns diagnostics
    (inverse, iterations, the history of Newton's error measure).
    """
    kind = choose_inverse(inverse)
    history: list[float] = []
    try:
        with ngs.TaskManager():
            status, iterations = Newton(a, gfu, freedofs=gfu.space.FreeDofs(a.condense), inverse=kind,
                                        maxit=maxit, maxerr=maxerr, dampfactor=dampfactor, printing=False,
                                        callback=lambda it, err: history.append(float(err)))
    except Exception as exc:  # a singular linearisation (element or global)
        trail = ", ".join(f"{e:.2e}" for e in history[-8:])
        raise SolveError(f"Newton failed: the linearisation is singular or could not be factorised "
                         f"({exc}; error measure so far: {trail or 'none'})",
                         {"inverse": kind, "check": "newton_converged", "newton_history": history}) from exc
    diagnostics = {"inverse": kind, "newton_iterations": int(iterations),
                   "newton_history": history, "newton_status": int(status)}
    try:
        check_finite(gfu)
        finite, nonfinite = True, ""
    except SolveError as exc:
        finite, nonfinite = False, str(exc)
        diagnostics.update(exc.diagnostics)
    if status != 0 or not finite:
        diagnostics["check"] = "newton_converged" if finite else "fields_finite"
        trail = ", ".join(f"{e:.2e}" for e in history[-8:])
        why = f"the solution is not finite ({nonfinite})" if not finite else \
            f"no convergence in {iterations} iterations"
        raise SolveError(f"Newton failed: {why} (error measure, last iterations: {trail}; "
                         f"tolerance {maxerr:.1e})", diagnostics)
    return diagnostics


def solve_steady(a: ngs.BilinearForm, f: ngs.LinearForm, gfu: ngs.GridFunction, *,
                 inverse: str, nonlinear=None, maxerr: float | None = None,
                 maxit: int = 25) -> tuple[dict, dict]:
    """Assemble and solve a steady problem whose Dirichlet values are set in ``gfu``.

    The linear form ``a`` is solved directly; with ``nonlinear`` (a symbolic form such
    as the permeable zone's transport, added to ``a``) NGSolve's Newton continues from
    that solution (:func:`solve_newton`, tolerance ``maxerr``).  Returns the
    diagnostics and the times ``{"assemble_s", "solve_s"}``.
    """
    with threadpool_limits(limits=BLAS_THREADS, user_api="blas"):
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
    if nonlinear is not None:
        a += nonlinear
        diagnostics.update(solve_newton(a, gfu, inverse=inverse, maxerr=maxerr, maxit=maxit))
    times["solve_s"] = time.perf_counter() - t0
    return diagnostics, times
