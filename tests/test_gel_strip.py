"""The finite-strain gel strip (ngcrack.models.gel_strip): small strain against the linear strip,
the exact slow limit, a finite stretch in plane stress with the rounded notch, and the load
stepping's error.  The tolerances come from benchmarks/gel_strip_study.py (docs/notes/gel.md)."""

from __future__ import annotations

import pytest

import ngcrack
from ngcrack.errors import SolveError
from ngcrack.fem.assembly import BoundaryValues
from ngcrack.fem.newton import LoadPath, continuation, solve_newton
from ngcrack.models.gel_strip import GelDiscretization, GelStripProblem, solve_gel_strip, solve_with_error
from ngcrack.physics.gel import GelLaw, slow_limit

GEL = GelLaw(N_Omega=1e-3, chi=0.2)


@pytest.mark.verification
def test_small_strain_is_the_linear_strip():
    """lam = 1 + 1e-4, Pe = 1, plane strain, order 3: within 1e-4 of the linear strip at the gel's nu
    (measured 1.8e-5; order 2 is 1.5e-4 off; the deviation is about +0.2 eps, the rest discretisation)."""
    p = GelStripProblem(law=GEL, stretch=1.0001, peclet=1.0, condition="strain", notch_radius=0.0)
    gel = solve_with_error(p, GelDiscretization(order=3))
    linear = ngcrack.solve(ngcrack.StripProblem(peclet=1.0, poisson_ratio=GEL.nu, condition="strain"),
                           ngcrack.Discretization(order=4))
    assert abs(gel.J_over_Je - linear.J_over_Je) < 1e-4
    assert gel.J_spread < 1e-4
    assert gel.gel.load_steps == 1
    assert 1e-6 < gel.J_error < 5e-4  # |order 3 - order 2|: measured 1.3e-4
    assert gel.summary()["J_error"] == gel.J_error == gel.gel.J_order_error + gel.gel.J_tip_error


@pytest.mark.unit
def test_the_problem_is_validated():
    with pytest.raises(ValueError, match="stretch"):
        GelStripProblem(law=GEL, stretch=1.0, peclet=1.0)
    with pytest.raises(ValueError, match="notch_radius"):
        GelStripProblem(law=GEL, stretch=1.1, peclet=1.0, notch_radius=0.5)
    with pytest.raises(ValueError, match="condition"):
        GelStripProblem(law=GEL, stretch=1.1, peclet=1.0, condition="plane")
    with pytest.raises(ValueError, match="law"):
        GelStripProblem(law=None, stretch=1.1, peclet=1.0)


@pytest.mark.unit
def test_a_stalled_stepping_names_the_last_converged_load():
    """A toy nonlinear problem (-div((1 + u^2) grad u) = 0, u = load x on the boundary) through the
    house's Newton and load stepping, as the gel strip drives them (a first guess, the Dirichlet data
    dof by dof): it reaches the load; with one Newton iteration allowed the step halves until it is
    refused, and the error names the last converged load."""
    ngs = pytest.importorskip("ngsolve")
    mesh = ngs.Mesh(ngs.unit_square.GenerateMesh(maxh=0.3))
    fes = ngs.H1(mesh, order=2, dirichlet="left|right")
    u, v = fes.TnT()
    a = ngs.BilinearForm(fes)
    a += (1 + u * u) * ngs.grad(u) * ngs.grad(v) * ngs.dx
    gfu = ngs.GridFunction(fes)
    guesses = []

    def apply(load):
        gfu.Set(load * ngs.x, definedon=mesh.Boundaries("left|right"))

    def first_guess(load):
        guesses.append(load)
        gfu.Set(load * ngs.x)

    seen = []
    path = LoadPath(apply=apply, start=0.0, stop=2.0, first_step=0.5, name="load", first_guess=first_guess,
                    stops=(0.3, 1.7), on_step=lambda load, so_far: seen.append((load, so_far["load_steps"])))
    report = continuation(lambda: solve_newton(a, gfu, inverse="umfpack", maxerr=1e-10, maxit=20,
                                               line_search=True), gfu, path)
    assert report["last_converged"] == 2.0 and report["newton_iterations"] > 0
    assert guesses == [0.3]  # the first step lands on the first stop
    loads = [load for load, _ in seen]
    assert 0.3 in loads and 1.7 in loads and loads[-1] == 2.0 and loads == sorted(loads)
    assert [n for _, n in seen] == list(range(1, len(seen) + 1))
    gfu.vec[:] = 0.0
    path = LoadPath(apply=apply, start=0.0, stop=2.0, first_step=1.0, min_step=0.2, name="load")
    with pytest.raises(SolveError, match="stopped at load = 0, the last converged"):
        continuation(lambda: solve_newton(a, gfu, inverse="umfpack", maxerr=1e-14, maxit=1, line_search=True),
                     gfu, path)


@pytest.mark.unit
def test_boundary_values_leave_the_other_dofs_alone():
    """GridFunction.Set(..., definedon=Boundaries) zeroes the component's other dofs (the reason for
    BoundaryValues); BoundaryValues changes only the dofs on the boundary."""
    ngs = pytest.importorskip("ngsolve")
    import numpy as np
    mesh = ngs.Mesh(ngs.unit_square.GenerateMesh(maxh=0.3))
    fes = ngs.FESpace([ngs.H1(mesh, order=2, dirichlet="top"), ngs.H1(mesh, order=2, dirichlet="right")])
    gfu = ngs.GridFunction(fes)
    gfu.components[0].Set(1.0 + ngs.x)
    gfu.components[1].Set(2.0 + ngs.y)
    before = gfu.vec.FV().NumPy().copy()
    right = BoundaryValues(fes, 1, "right")
    right.set(gfu, 7.0)
    after = gfu.vec.FV().NumPy()
    changed = np.flatnonzero(after != before)
    assert len(changed) > 0 and set(changed) <= set(right.dofs)
    assert abs(gfu.components[1](mesh(1.0, 0.5)) - 7.0) < 1e-12
    assert abs(gfu.components[1](mesh(0.5, 0.5)) - 2.5) < 1e-12
    assert abs(gfu.components[0](mesh(0.5, 0.5)) - 1.5) < 1e-12
    probe = ngs.GridFunction(fes)
    probe.vec.data = gfu.vec
    probe.components[1].Set(7.0, definedon=mesh.Boundaries("right"))
    assert abs(probe.components[1](mesh(0.5, 0.5))) < 1e-12  # what Set does


@pytest.mark.slow
@pytest.mark.verification
@pytest.mark.parametrize("condition", ["stress", "strain"])
def test_the_slow_limit_is_exact_at_a_finite_stretch(condition):
    """Pe = 1e-3 (strip of 40 l_ss), lam = 1.2, notch 0.02 h: J*/J_e = W_drained/W_undrained within 1e-3."""
    p = GelStripProblem(law=GEL, stretch=1.2, peclet=1e-3, condition=condition, notch_radius=0.02)
    result = solve_gel_strip(p, GelDiscretization(order=2))
    assert result.J_over_Je == pytest.approx(slow_limit(GEL, 1.2, condition), abs=1e-3)


@pytest.mark.slow
@pytest.mark.verification
def test_plane_stress_reaches_lam_1_3_at_pe_1_with_the_notch():
    """lam = 1.3, Pe = 1, plane stress, r_n = 0.02 h, order 2: the stepping gets there, the domains agree
    to 1e-3 and J*/J_e lies about 9 % above the linear strip's."""
    p = GelStripProblem(law=GEL, stretch=1.3, peclet=1.0, condition="stress", notch_radius=0.02)
    result = solve_gel_strip(p, GelDiscretization(order=2))
    assert result.J_spread < 1e-3
    assert result.J_over_Je == pytest.approx(0.7603, abs=2e-3)  # benchmarks/results/gel_notch.csv


@pytest.mark.slow
@pytest.mark.verification
def test_the_sharp_tip_is_the_limit_of_the_notch_at_lam_1_3():
    """Plane stress, Pe = 1, lam = 1.3, sharp tip with 4 hp levels, order 3: J*/J_e = 0.75970 (the same
    to 3e-7 with 6 and 8 levels), below every notch radius's value and within 1e-3 of r_n = 0.02 h
    (benchmarks/results/gel_sharp.csv, gel_notch_k3.csv)."""
    p = GelStripProblem(law=GEL, stretch=1.3, peclet=1.0, condition="stress", notch_radius=0.0)
    result = solve_gel_strip(p, GelDiscretization(order=3, tip_levels=4))
    assert result.J_over_Je == pytest.approx(0.75970, abs=1e-4)
    assert result.J_spread < 1e-4


@pytest.mark.unit
def test_the_gel_is_a_formulation():
    """GelFormulation implements the protocol: z = ln F33 only in plane stress (L2), a nonlinear
    residual that vanishes in the swollen state (u = 0, mu_n = 0, z = 0) and not under a stretch,
    and the derived fields the samplers read."""
    ngs = pytest.importorskip("ngsolve")
    from ngcrack.fem.assembly import CoupledProblem, bilinear_form, spaces, trial_and_test
    from ngcrack.physics.formulation import Formulation, fields
    from ngcrack.physics.gel_forms import GelFormulation

    stress, strain = GelFormulation(GEL, "stress"), GelFormulation(GEL, "strain")
    assert isinstance(stress, Formulation) and not stress.linear and stress.dim == 2
    names = [u.name for u in stress.unknowns(displacement_order=3, potential_order=2, dirichlet={"u2": "top"})]
    assert names == ["u1", "u2", "mu", "z"]
    assert stress.unknowns(displacement_order=3, potential_order=2, dirichlet={})[3].space == "L2"
    assert [u.name for u in strain.unknowns(displacement_order=3, potential_order=2, dirichlet={})] == \
        ["u1", "u2", "mu"]
    mesh = ngs.Mesh(ngs.unit_square.GenerateMesh(maxh=0.4))
    problem = CoupledProblem(formulation=stress, crack_speed=1.0, displacement_order=2, potential_order=1,
                             displacement_dirichlet=("", ""), potential_dirichlet="", supg=False)
    fes = spaces(mesh, problem)
    a = bilinear_form(mesh, fes, problem, trial_and_test(fes, problem))
    gfu = ngs.GridFunction(fes)
    r = gfu.vec.CreateVector()
    a.Apply(gfu.vec, r)
    assert r.Norm() < 1e-12
    gfu.components[1].Set(0.1 * ngs.y)
    a.Apply(gfu.vec, r)
    assert r.Norm() > 1e-3
    derived = stress.derived_fields(fields(stress, gfu.components))
    assert {"u1", "u2", "mu", "c", "sigma11", "sigma22", "sigma12", "lam3"} <= set(derived)
    assert abs(ngs.Integrate(derived["c"], mesh) - (ngs.Integrate(stress.state(
        fields(stress, gfu.components)).d, mesh) - 1.0)) < 1e-12


@pytest.mark.verification
@pytest.mark.parametrize("kwargs, order, before", [
    ({"stretch": 1.0001, "condition": "strain"}, 2, 0.6870176832153516),
    ({"stretch": 1.2, "condition": "stress"}, 2, 0.7420473048650088),
])
def test_the_house_newton_gives_the_numbers_of_the_gel_stepping(kwargs, order, before):
    """J*/J_e through fem.newton and fem.assembly as with the gel's own stepping (fem/stepping.py, removed;
    the values it gave): measured 2.4e-11 at lam = 1.0001 and 8e-15 at lam = 1.2 (the chord
    steps of the two Newtons differ; both stop far below the tolerance).  Without SUPG, as those
    values were computed (SUPG, now the default, moves them by 9e-7 and 4e-7 at Pe = 1, order 2)."""
    p = GelStripProblem(law=GEL, peclet=1.0, **kwargs)
    result = solve_gel_strip(p, GelDiscretization(order=order, supg=False))
    assert result.J_over_Je == pytest.approx(before, abs=1e-9)


@pytest.mark.verification
def test_a_load_path_through_stretches_gives_the_direct_solves():
    """One load stepping to lam = 1.2 that lands on 1.05 and 1.1: the Results there are those of
    solves at 1.05 and 1.1 of their own (measured 1e-13 apart at order 2; Newton's tolerance is
    1e-8 eps sqrt(A)), with the linear strip solved once for all three."""
    from ngcrack.models.gel_strip import solve_gel_path

    disc = GelDiscretization(order=1, tip_levels=2)
    path = solve_gel_path(GelStripProblem(law=GEL, stretch=1.2, peclet=1.0), [1.1, 1.05], disc, linear=True)
    assert [r.problem.stretch for r in path] == [1.05, 1.1, 1.2]
    assert len({r.gel.J_linear_over_Je for r in path}) == 1
    for r in path[:2]:
        direct = solve_gel_strip(GelStripProblem(law=GEL, stretch=r.problem.stretch, peclet=1.0), disc)
        assert r.J_over_Je == pytest.approx(direct.J_over_Je, abs=1e-9)
        assert r.gel.loads[-1] == r.problem.stretch


@pytest.mark.verification
def test_a_stalled_load_path_keeps_the_stretches_it_reached(monkeypatch):
    """A path through 1.05 and 1.2 to 1.5 that stalls beyond 1.3 (made to: the far field's potential
    is NaN there) raises, and its diagnostics hold the Results at 1.05 and 1.2."""
    import math

    import ngcrack.models.gel_strip as gel_strip
    from ngcrack.models.gel_strip import solve_gel_path

    real = gel_strip.far_potential
    monkeypatch.setattr(gel_strip, "far_potential", lambda lam: real(lam) if lam <= 1.3 else math.nan)
    monkeypatch.setattr(gel_strip, "MIN_STEP", 0.05)
    with pytest.raises(SolveError) as info:
        solve_gel_path(GelStripProblem(law=GEL, stretch=1.5, peclet=1.0), [1.05, 1.2],
                       GelDiscretization(order=1, tip_levels=2))
    reached = info.value.diagnostics["at_stops"]
    assert [r.problem.stretch for r in reached] == [1.05, 1.2] and all(r.J_over_Je > 0.69 for r in reached)
