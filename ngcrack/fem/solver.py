"""Direct solution of the (nonsymmetric) discrete systems, with checks.

Only LU-type inverses are used: ``sparsecholesky`` silently returns wrong answers on
nonsymmetric systems, and SUPG makes every system here nonsymmetric.

The BLAS threads are limited here, in one place: a solve runs under :func:`blas_limits`,
``threadpoolctl.threadpool_limits(BLAS_THREADS, "blas")``, so OpenBLAS (or MKL) threads do
not compete with NGSolve's TaskManager, whatever the environment says (unless the environment
already limits them to one: :func:`blas_limited_by_environment`).
"""

from __future__ import annotations

import contextlib
import os
from functools import cache

import ngsolve as ngs
import numpy as np

from ..errors import SolveError
from .checks import check_finite

__all__ = ["SolveError", "BLAS_THREADS", "blas_limited_by_environment", "blas_limits", "choose_inverse",
           "solve_linear", "solve_with", "free_norm"]

BLAS_THREADS = 1
"""BLAS threads during a solve: NGSolve's TaskManager already uses the cores, and BLAS threads
on top of it compete with it (the CPU time of ``ngcrack run`` with and without the limit:
docs/notes/speed.md, "BLAS threads")."""


def blas_limited_by_environment() -> bool:
    """Whether the environment already runs the BLAS on one thread: ``OPENBLAS_NUM_THREADS`` (or
    ``OMP_NUM_THREADS``) is 1, and so is ``MKL_NUM_THREADS`` (or ``OMP_NUM_THREADS``) when mkl is
    present.  Then :func:`blas_limits` does not start threadpoolctl, whose scan of the loaded
    libraries is not needed then (docs/notes/speed.md, "BLAS threads").  The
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
    free dofs: pardiso fails on an empty system even when present), a matrix built from COO
    (no mesh, no form)."""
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
    applied element by element, twice: its cost is in docs/notes/speed.md, "Cached and compiled
    expressions".)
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
    relative_residual = free_norm(residual, free) / max(free_norm(rhs, free), 1e-300)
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


def free_norm(vec, free: ngs.Projector) -> float:
    """The Euclidean norm of ``vec`` on the dofs the projector ``free`` keeps."""
    kept = vec.CreateVector()
    kept.data = free * vec
    return float(kept.Norm())


def blas_limits() -> contextlib.AbstractContextManager:
    """The context of a solve: the BLAS held to :data:`BLAS_THREADS` threads by threadpoolctl,
    or nothing when the environment already limits them (:func:`blas_limited_by_environment`)."""
    if blas_limited_by_environment():
        return contextlib.nullcontext()
    from threadpoolctl import threadpool_limits  # imported only here: it scans the loaded libraries

    return threadpool_limits(limits=BLAS_THREADS, user_api="blas")
