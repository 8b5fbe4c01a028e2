"""Newton with factorisation reuse (ngcrack.fem.newton.solve_newton, BoundaryJacobian): the same
discrete solution as Newton on the whole form, with fewer factorisations, and a failure that
still raises."""

from __future__ import annotations

import ngsolve as ngs
import numpy as np
import pytest
from ngsolve.solvers import Newton

import ngcrack as nc
from ngcrack.errors import SolveError
from ngcrack.fem import newton, solver
from ngcrack.fem.assembly import (
    CoupledProblem,
    DirichletDatum,
    bilinear_form,
    set_dirichlet,
    solve_coupled,
    spaces,
    trial_and_test,
    zone_transport,
)
from ngcrack.physics.law import plane_law

EPS = 1e-3


def _square_zone(order=2):
    """A permeable zone on the bottom of the unit square (the ligament), the top pulled by EPS:
    a small problem with the strip's nonlinearity (5.5)."""
    mesh = ngs.Mesh(ngs.unit_square.GenerateMesh(maxh=0.25))
    problem = CoupledProblem(formulation=plane_law(0.3), crack_speed=30.0,
                             displacement_order=order + 1, potential_order=order,
                             displacement_dirichlet=("left|right|top", "top"), potential_dirichlet="left|right",
                             zone="permeable", cohesive_length=1e-2, interface="bottom")
    data = [DirichletDatum(field="u2", value=EPS, boundaries="top"),
            DirichletDatum(field="mu", value=-2 * EPS, boundaries="right")]
    return mesh, problem, data


def _forms(mesh, problem, data):
    fes = spaces(mesh, problem)
    functions = trial_and_test(fes, problem)
    gfu = ngs.GridFunction(fes)
    set_dirichlet(gfu, data, problem)
    return bilinear_form(mesh, fes, problem, functions), zone_transport(mesh, problem, functions), gfu


def _linear_start(a, gfu):
    f = ngs.LinearForm(gfu.space)
    with ngs.TaskManager():
        a.Assemble()
        f.Assemble()
        solver.solve_linear(a, f, gfu, inverse="umfpack")


@pytest.mark.unit
def test_boundary_jacobian_is_the_linearisation_of_the_whole_form():
    mesh, problem, data = _square_zone()
    a, nonlinear, gfu = _forms(mesh, problem, data)
    _linear_start(a, gfu)
    gfu.components[1].Set(EPS * (1 + ngs.x * ngs.y))  # an iterate with an opening and a gradient of mu
    gfu.components[2].Set(-EPS * ngs.x ** 2)
    whole, nonlinear_whole, _ = _forms(mesh, problem, data)
    whole += nonlinear_whole
    with ngs.TaskManager():
        whole.AssembleLinearization(gfu.vec)
        jacobian = newton.BoundaryJacobian(a, nonlinear)
        assert jacobian.applies(gfu.vec)
        jacobian.assemble(gfu.vec)
    expected = np.asarray(whole.mat.CSR()[0])
    got = np.asarray(a.mat.CSR()[0])
    assert got.shape == expected.shape
    assert np.max(np.abs(got - expected)) <= 1e-13 * np.max(np.abs(expected))
    x = gfu.vec.CreateVector()
    x.SetRandom()
    for op in ("harmonic_extension", "inner_solve"):
        y, z = x.CreateVector(), x.CreateVector()
        y.data = getattr(a, op) * x
        z.data = getattr(whole, op) * x
        assert ngs.Norm(y - z) <= 1e-13 * ngs.Norm(z)


@pytest.mark.unit
def test_without_reuse_the_steps_are_ngsolves_newton():
    mesh, problem, data = _square_zone()
    histories = []
    for ours in (True, False):
        a, nonlinear, gfu = _forms(mesh, problem, data)
        _linear_start(a, gfu)
        a += nonlinear
        if ours:
            histories.append(newton.solve_newton(a, gfu, inverse="umfpack", maxerr=1e-13, max_reuse=0)
                             ["newton_history"])
        else:
            histories.append([])
            with ngs.TaskManager():
                status, _ = Newton(a, gfu, freedofs=gfu.space.FreeDofs(True), inverse="umfpack", maxerr=1e-13,
                                   printing=False, callback=lambda it, err: histories[-1].append(err))
            assert status == 0
    assert len(histories[0]) == len(histories[1]) >= 2
    assert histories[0] == pytest.approx(histories[1], rel=1e-9, abs=1e-15)


@pytest.mark.verification
def test_reuse_gives_newtons_solution_with_fewer_factorisations():
    mesh, problem, data = _square_zone()
    solutions, diagnostics = [], []
    for max_reuse, boundary in ((0, False), (None, False), (None, True)):
        a, nonlinear, gfu = _forms(mesh, problem, data)
        _linear_start(a, gfu)
        jacobian = None
        if boundary:
            jacobian = newton.BoundaryJacobian(a, nonlinear)
            assert jacobian.applies(gfu.vec)
        a += nonlinear
        diagnostics.append(newton.solve_newton(a, gfu, inverse="umfpack", maxerr=1e-8 * EPS,
                                               max_reuse=max_reuse, jacobian=jacobian))
        solutions.append(gfu.vec.FV().NumPy().copy())
    scale = np.max(np.abs(solutions[0]))
    for other in solutions[1:]:
        assert np.max(np.abs(other - solutions[0])) <= 1e-10 * scale
    assert diagnostics[1]["factorizations"] < diagnostics[0]["factorizations"]
    assert diagnostics[1]["newton_steps_reused"] >= 1
    assert diagnostics[0]["factorizations"] == diagnostics[0]["newton_iterations"]


@pytest.mark.verification
def test_the_strip_zone_j_is_newtons_with_fewer_factorisations(monkeypatch):
    """The strip's zone at Pe = 1e6, l_c/h = 1e-5 (order 1): J*/J_e of the chord steps on the
    boundary Jacobian is Newton's on the whole form to 1e-9, in fewer factorisations."""
    problem = nc.StripProblem(peclet=1e6, cohesive_length=1e-5)
    disc = nc.Discretization(order=1)
    after = nc.solve(problem, disc, snapshot=False, keep_solution=False)
    monkeypatch.setattr(newton, "MAX_REUSE", 0)
    monkeypatch.setattr(newton, "BOUNDARY_JACOBIAN", False)
    before = nc.solve(problem, disc, snapshot=False, keep_solution=False)
    assert after.J_over_Je == pytest.approx(before.J_over_Je, rel=1e-9, abs=0)
    assert after.diagnostics["boundary_jacobian"] and not before.diagnostics["boundary_jacobian"]
    assert after.diagnostics["factorizations"] < before.diagnostics["factorizations"]
    assert before.diagnostics["factorizations"] == before.newton_iterations + 1  # the linear solve's too


@pytest.mark.unit
def test_a_stalling_chord_step_refactorises():
    """ratio = 0: no chord step is accepted, each is redone on a new factorisation."""
    mesh, problem, data = _square_zone()
    a, nonlinear, gfu = _forms(mesh, problem, data)
    _linear_start(a, gfu)
    a += nonlinear
    d = newton.solve_newton(a, gfu, inverse="umfpack", maxerr=1e-8 * EPS, ratio=0.0)
    assert d["newton_steps_reused"] == 0 and d["factorizations"] == d["newton_iterations"]


@pytest.mark.unit
def test_newton_that_does_not_converge_raises_with_its_history():
    mesh, problem, data = _square_zone()
    a, nonlinear, gfu = _forms(mesh, problem, data)
    _linear_start(a, gfu)
    a += nonlinear
    with pytest.raises(SolveError, match=r"Newton failed: no convergence in 3 iterations .*factorisations") as info:
        newton.solve_newton(a, gfu, inverse="umfpack", maxerr=1e-40, maxit=3)
    d = info.value.diagnostics
    assert d["check"] == "newton_converged" and d["newton_status"] == -1
    assert len(d["newton_history"]) == 3 and d["factorizations"] >= 1


@pytest.mark.unit
def test_a_linear_solve_is_one_factorisation():
    mesh, problem, data = _square_zone()
    linear = CoupledProblem(**{**problem.__dict__, "zone": "impermeable"})
    _, diagnostics, _ = solve_coupled(mesh, linear, data, inverse="umfpack")
    assert diagnostics["factorizations"] == 1 and diagnostics["newton_iterations"] == 0


@pytest.mark.unit
def test_the_updated_residual_is_the_whole_forms():
    """After a Newton step (interior dofs the harmonic extension of the coupling ones) the
    boundary Jacobian's residual update matches ``a.Apply`` of the whole form (to the rounding
    of the residual the step started from)."""
    mesh, problem, data = _square_zone()
    a, nonlinear, gfu = _forms(mesh, problem, data)
    _linear_start(a, gfu)
    with ngs.TaskManager():
        jacobian = newton.BoundaryJacobian(a, nonlinear)
        assert jacobian.applies(gfu.vec)
    a += nonlinear
    newton.solve_newton(a, gfu, inverse="umfpack", maxerr=1e30, maxit=1, jacobian=jacobian)  # one step
    jacobian.residual(gfu.vec, r := gfu.vec.CreateVector(), refresh=False)
    expected = gfu.vec.CreateVector()
    a.Apply(gfu.vec, expected)
    free = np.array(gfu.space.FreeDofs(False), dtype=bool)
    got, want = r.FV().NumPy()[free], expected.FV().NumPy()[free]
    before = np.max(np.abs(jacobian.r_m.FV().NumPy()[free]))  # the residual the step started from
    assert np.max(np.abs(want)) < 1e-3 * before  # the step did something
    assert np.max(np.abs(got - want)) <= 1e-12 * before


@pytest.mark.unit
def test_blas_limiter_is_skipped_only_when_the_environment_limits_the_blas(monkeypatch):
    from ngcrack.fem import solver

    for name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        monkeypatch.delenv(name, raising=False)
    assert not solver.blas_limited_by_environment()
    monkeypatch.setenv("OPENBLAS_NUM_THREADS", "2")
    assert not solver.blas_limited_by_environment()
    monkeypatch.setenv("OPENBLAS_NUM_THREADS", "1")
    monkeypatch.setattr(solver, "_pardiso_available", lambda: False)
    assert solver.blas_limited_by_environment()
    monkeypatch.setattr(solver, "_pardiso_available", lambda: True)  # mkl loaded: its variable counts too
    assert not solver.blas_limited_by_environment()
    monkeypatch.setenv("MKL_NUM_THREADS", "1")
    assert solver.blas_limited_by_environment()


# -- the Newton capability of fem.newton on other residuals: line search, load stepping ---------
def _atan_problem(start: float):
    """r(u) = int ( 1e-3 grad u . grad v + atan(u) v ) dx on the unit square, no Dirichlet
    boundary: the root u = 0, which full Newton steps from |u| >= 1.4 overshoot (the scalar
    Newton map of atan diverges there)."""
    mesh = ngs.Mesh(ngs.unit_square.GenerateMesh(maxh=0.3))
    fes = ngs.H1(mesh, order=1)
    u, v = fes.TnT()
    a = ngs.BilinearForm(fes)
    a += (1e-3 * ngs.grad(u) * ngs.grad(v) + ngs.atan(u) * v) * ngs.dx
    gfu = ngs.GridFunction(fes)
    gfu.Set(start)
    return a, gfu


@pytest.mark.unit
def test_the_line_search_carries_newton_where_full_steps_diverge():
    a, gfu = _atan_problem(2.0)
    with pytest.raises(SolveError, match="Newton failed: diverged|no convergence") as info:
        newton.solve_newton(a, gfu, inverse="umfpack", maxerr=1e-10, maxit=30, max_reuse=0)
    assert info.value.diagnostics["check"] in ("newton_converged", "fields_finite")
    a, gfu = _atan_problem(2.0)
    d = newton.solve_newton(a, gfu, inverse="umfpack", maxerr=1e-10, maxit=30, max_reuse=0, line_search=True)
    assert d["line_search_backtracks"] >= 1 and d["newton_status"] == 0
    assert np.max(np.abs(gfu.vec.FV().NumPy())) < 1e-8


@pytest.mark.unit
def test_the_line_search_shortens_a_step_whose_residual_is_nan():
    """r(u) = int ln(u/2) v dx from u = 10: the full Newton step goes to u = 10 - 10 ln 5 < 0, where
    the residual is NaN (as the gel's below its dry volume); the line search halves it and Newton
    converges to u = 2.  Without the line search the NaN iterate ends Newton."""
    mesh = ngs.Mesh(ngs.unit_square.GenerateMesh(maxh=0.4))
    fes = ngs.H1(mesh, order=1)
    u, v = fes.TnT()
    a = ngs.BilinearForm(fes)
    a += ngs.log(u / 2.0) * v * ngs.dx
    gfu = ngs.GridFunction(fes)
    gfu.Set(10.0)
    with pytest.raises(SolveError, match="Newton failed"):
        newton.solve_newton(a, gfu, inverse="umfpack", maxerr=1e-10, maxit=10, max_reuse=0)
    gfu.Set(10.0)
    d = newton.solve_newton(a, gfu, inverse="umfpack", maxerr=1e-10, maxit=20, line_search=True)
    assert d["line_search_backtracks"] >= 1 and d["newton_status"] == 0
    assert np.max(np.abs(gfu.vec.FV().NumPy() - 2.0)) < 1e-9


def _stretch_problem():
    """r(u) = int (1 + u^2) grad u . grad v dx on the unit square, u = p on the left, 0 on the right:
    the 1D solution u(x) with (u + u^3/3) linear in x, from p to 0."""
    mesh = ngs.Mesh(ngs.unit_square.GenerateMesh(maxh=0.25))
    fes = ngs.H1(mesh, order=6, dirichlet="left|right")
    u, v = fes.TnT()
    a = ngs.BilinearForm(fes)
    a += (1 + u * u) * ngs.grad(u) * ngs.grad(v) * ngs.dx
    gfu = ngs.GridFunction(fes)

    def apply(p: float) -> None:
        gfu.Set(p, definedon=mesh.Boundaries("left"))
    return mesh, a, gfu, apply


@pytest.mark.verification
def test_load_stepping_reaches_the_load_with_growing_steps():
    """At x = 1/2, u + u^3/3 = (p + p^3/3)/2: p = 3 reached in growing steps from 0."""
    mesh, a, gfu, apply = _stretch_problem()
    path = newton.LoadPath(apply=apply, start=0.0, stop=3.0, first_step=0.25, name="p")
    d = newton.continuation(lambda: newton.solve_newton(a, gfu, inverse="umfpack", maxerr=1e-11,
                                                        line_search=True), gfu, path)
    assert d["last_converged"] == 3.0 and d["load_step_failures"] == 0
    assert d["load_steps"] == len(d["load_history"]) < 12  # 0.25 * 1.5^k: 6 steps reach 3
    assert d["newton_iterations"] == sum(s["newton_iterations"] for s in d["load_history"])
    value = gfu(mesh(0.5, 0.5))
    assert value + value ** 3 / 3 == pytest.approx((3.0 + 9.0) / 2, rel=1e-6)


@pytest.mark.unit
def test_load_stepping_that_cannot_go_on_names_the_last_converged_step():
    """Newton limited to 2 iterations a step: the steps shrink until they fall below min_step,
    and the error names the last converged p and the reason."""
    mesh, a, gfu, apply = _stretch_problem()
    path = newton.LoadPath(apply=apply, start=0.0, stop=50.0, first_step=1.0, min_step=0.05, name="p")
    with pytest.raises(SolveError, match=r"load stepping stopped at p = [0-9.]+, the last converged step") as info:
        newton.continuation(lambda: newton.solve_newton(a, gfu, inverse="umfpack", maxerr=1e-11, maxit=2,
                                                        line_search=True), gfu, path)
    d = info.value.diagnostics
    assert d["check"] == "load_stepping" and "fell below" in d["reason"] and "Newton failed" in d["reason"]
    assert d["load_step_failures"] >= 1 and d["last_converged"] < 50.0
    assert f"p = {d['last_converged']:.6g}" in str(info.value)
    done = d["last_converged"]  # gfu holds the last converged solution, at its load
    assert gfu(mesh(0.0, 0.5)) == pytest.approx(done, rel=1e-12)


@pytest.mark.verification
def test_a_formulation_that_calls_itself_nonlinear_is_solved_by_newton_to_the_linear_solution():
    """The assembly's nonlinear path (no linear solve: Newton with a line search from the model's
    first guess, along a load path) on a linear law marked nonlinear gives the linear solution."""
    from dataclasses import dataclass

    from ngcrack.physics.law import PlaneStrainLaw

    @dataclass(frozen=True, kw_only=True)
    class MarkedNonlinear(PlaneStrainLaw):
        linear = False

    mesh, problem, data = _square_zone()
    linear = CoupledProblem(**{**problem.__dict__, "zone": None, "formulation": plane_law(0.3, "strain")})
    nonlinear = CoupledProblem(**{**linear.__dict__, "formulation": MarkedNonlinear(poisson_ratio=0.3)})
    expected, d_linear, _ = solve_coupled(mesh, linear, data, inverse="umfpack")
    assert d_linear["newton_iterations"] == 0

    def load(gfu):
        def apply(p):
            set_dirichlet(gfu, [DirichletDatum(field=d.field, value=p * d.value, boundaries=d.boundaries)
                                for d in data], nonlinear)
        return newton.LoadPath(apply=apply, start=0.0, stop=1.0, first_step=0.5, name="load")
    got, d, _ = solve_coupled(mesh, nonlinear, data, inverse="umfpack", newton_tolerance=1e-10 * EPS, load=load)
    assert d["load_steps"] >= 2 and d["newton_iterations"] >= 2
    a, b = expected.vec.FV().NumPy(), got.vec.FV().NumPy()
    assert np.max(np.abs(a - b)) <= 1e-9 * np.max(np.abs(a))
