"""Verification of the long-strip model against closed forms, in element order and
over J* domains.  Tolerances come from the measured studies in benchmarks/ (README)."""

from __future__ import annotations

import numpy as np
import pytest

import ngcrack as nc
from ngcrack.physics.forms import IDENTITY, strain
from ngcrack.physics.law import k_elastic
from ngcrack.physics.limits import fast_limit, slow_limit

NU = 0.2414


@pytest.fixture
def solve(solved):
    """The strip at nu = 0.2414, solved once per run (conftest ``solved``): test_tipfields and
    test_cohesive solve the same problems."""
    def solve(pe, faces="immersed", condition="stress", **disc):
        problem = nc.StripProblem(peclet=pe, faces=faces, condition=condition, poisson_ratio=NU)
        return solved(problem, nc.Discretization(**disc), snapshot=False)

    return solve


# -- closed forms (formulation Section 10) ------------------------------------------------------
# (condition, faces, Pe, limit, tolerance): tolerances as stated for the defaults; the measured
# errors at the default discretisation are 3e-5 (slow) and below 5e-4 (fast), see README.
CLOSED_FORMS = [
    ("stress", "immersed", 1e-3, "slow", 2e-4),        # (C.3)
    ("stress", "not-immersed", 1e-3, "slow", 2e-4),    # (C.3)
    ("stress", "immersed", 1e5, "fast", 1e-3),         # (6.2), (B.3)
    ("stress", "not-immersed", 1e5, "fast", 1e-3),
    ("strain", "immersed", 1e-3, "slow", 1e-3),        # slow limit is the same in plane strain
    ("strain", "not-immersed", 1e-3, "slow", 1e-3),
    ("strain", "immersed", 1e6, "fast", 1e-3),         # plane strain fast limit 1/(2(1-nu))
    ("strain", "not-immersed", 1e6, "fast", 1e-3),
]


@pytest.mark.verification
@pytest.mark.parametrize("condition, faces, pe, limit, tol", CLOSED_FORMS)
def test_closed_form_limits(condition, faces, pe, limit, tol, solve):
    r = solve(pe, faces, condition)
    expected = (slow_limit if limit == "slow" else fast_limit)(NU, condition)
    assert abs(r.J_over_Je - expected) < tol, (r.J_over_Je, expected)
    assert not r.flags


@pytest.mark.unit
def test_limit_values_at_paper_nu():
    # formulation Section 10: slow 0.65911, fast 0.82760 at nu = 0.2414
    assert slow_limit(NU) == pytest.approx(0.65911, abs=5e-6)
    assert fast_limit(NU) == pytest.approx(0.82760, abs=5e-6)


# -- convergence in element order ---------------------------------------------------------------
@pytest.mark.verification
@pytest.mark.parametrize("faces", ["immersed", "not-immersed"])
def test_exponential_convergence_in_order_at_pe_1(faces, solve):
    """Orders 1..6 at Pe = 1: successive J*/J_e differ by at most 1e-6 from order 5 on."""
    values = [solve(1.0, faces, order=p).J_over_Je for p in range(1, 7)]
    steps = np.abs(np.diff(values))
    assert steps[-1] <= 1e-6, steps          # |J6 - J5|
    assert steps[1] > 10 * steps[-1], steps  # the error does fall by orders of magnitude


# -- path independence -------------------------------------------------------------------------
@pytest.mark.verification
@pytest.mark.parametrize("pe", [1e-2, 1.0, 1e2, 1e4])
@pytest.mark.parametrize("faces", ["immersed", "not-immersed"])
def test_path_independence(pe, faces, solve):
    r = solve(pe, faces)
    assert len(r.J_domains) >= 2
    assert r.J_spread <= 1e-5, r.J_domains


# -- Fig. 6 --------------------------------------------------------------------------------------
@pytest.mark.verification
def test_fig6_shape(solve):
    """Immersed rises above the fast limit near Pe = 100 and returns to it; not immersed
    rises monotonically from the slow to the fast limit (Section 6.1)."""
    peclets = [1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3, 1e4, 1e5]
    imm = np.array([solve(pe, "immersed").J_over_Je for pe in peclets])
    notimm = np.array([solve(pe, "not-immersed").J_over_Je for pe in peclets])
    fast = fast_limit(NU)
    assert imm[peclets.index(1e2)] > fast + 5e-3
    assert int(np.argmax(imm)) in (peclets.index(1e1), peclets.index(1e2), peclets.index(1e3))
    assert abs(imm[-1] - fast) < 2e-3
    # monotone up to the default discretisation error (1e-4, README): above Pe = 1e3 the
    # not-immersed curve is within 1e-4 of the fast limit and flat
    assert np.all(np.diff(notimm) > -1e-4), notimm
    assert np.all(np.diff(notimm[:5]) > 1e-4), notimm
    assert notimm[0] == pytest.approx(slow_limit(NU), abs=2e-3)
    assert notimm[-1] == pytest.approx(fast, abs=2e-3)


# -- the result and its profiles ----------------------------------------------------------------
@pytest.mark.verification
def test_profiles_reach_the_far_fields(solve):
    r = solve(10.0, "immersed")
    p = r.profiles
    ahead = p.x1 > 20
    behind = p.x1 < -30
    # undrained far field ahead: mu = -2 G Omega eps, sigma22 = 4 G eps (Section 6)
    assert np.allclose(p.mu[ahead], -2.0, atol=1e-6)
    assert np.allclose(p.sigma22[ahead], 4.0, atol=1e-6)
    # unloaded wake: each face displaced by h eps, opening 2 h eps (still relaxing: 2e-5 at 30 h)
    assert np.allclose(p.opening[behind], 2.0, atol=1e-4)
    assert np.allclose(p.opening[p.x1 > 0], 0.0, atol=1e-9)  # u2 = 0 on the ligament


@pytest.mark.verification
@pytest.mark.parametrize("pe, faces", [(1.0, "immersed"), (10.0, "immersed"), (1.0, "not-immersed")])
def test_ki_from_j_agrees_with_ki_from_the_opening(pe, faces, solve):
    """K_I/K_e comes from J* by (4.9), K_I = sqrt(J* E~) with the undrained E~ of the tip; the
    crack opening near the tip, fitted to (4.5) (u2 = A r^1/2 + B r^3/2, ngcrack.analysis.tipfields),
    gives K_I independently of J*.  Measured (default discretisation): relative differences
    5.0e-4, 1.9e-4 (immersed, Pe = 1, 10) and 4.9e-4 (not immersed, Pe = 1); a wrong modulus
    in (4.9) (e.g. plane strain's E~ in plane stress) is off by 3 %."""
    from ngcrack.analysis.tipfields import fit_tip_parameters

    r = solve(pe, faces)
    ki_from_j = r.KI_over_Ke * k_elastic("stress")  # K_I/(G eps_inf sqrt h)
    ki_opening = fit_tip_parameters(r).KI_opening.value
    assert ki_from_j == pytest.approx(ki_opening, rel=1e-3)


@pytest.mark.unit
def test_result_pickles_without_live_objects():
    import pickle

    r = nc.solve(nc.StripProblem(peclet=1.0), nc.Discretization(order=2))
    assert r.solution is not None
    back = pickle.loads(pickle.dumps(r))
    assert back.solution is None
    assert back.J_over_Je == r.J_over_Je
    np.testing.assert_array_equal(back.profiles.mu, r.profiles.mu)


@pytest.mark.verification
def test_plane_strain_far_field_is_undrained_and_sigma11_free():
    r = nc.solve(nc.StripProblem(peclet=1.0, condition="strain"), nc.Discretization(order=3))
    mesh, gfu, law = (r.solution[k] for k in ("mesh", "gfu", "law"))
    u1, u2, mu = gfu.components
    eps = strain(u1, u2)
    sigma = law.stress(eps, mu, IDENTITY)
    x = 0.9 * r.discretization.length
    point = mesh(x, 0.5)
    assert law.volumetric(eps, mu)(point) / 1e-3 == pytest.approx(0.0, abs=1e-6)
    assert sigma[0, 0](point) / 1e-3 == pytest.approx(0.0, abs=1e-6)
    assert eps[0, 0](point) / 1e-3 == pytest.approx(-1.0, abs=1e-6)


@pytest.mark.verification
@pytest.mark.slow
@pytest.mark.parametrize("faces", ["immersed", "not-immersed"])
def test_domain_length_converged(faces, solve):
    """Doubling the strip changes J*/J_e by less than 1e-6 at Pe = 1 and 1e-2."""
    for pe in (1.0, 1e-2):
        a = solve(pe, faces).J_over_Je
        b = solve(pe, faces, length=80.0).J_over_Je
        assert abs(a - b) < 1e-6, (pe, a, b)


# -- the slow not-immersed corner (issue 15) ----------------------------------------------------
# Measured (benchmarks/edge_study.py, default discretisation): |J*/J_e - 1/(2(1-nu))| <= 7.4e-7
# for 1e-6 <= Pe <= 1e-5, nu = 0 ... 0.45, and at 1e-8 1.6e-7 (nu = 0.45) ... 2.8e-6 (nu = 0);
# the true value lies within 1e-6 of the slow limit there (its O(Pe) departure is 0.06 Pe).  Before the wake
# was shortened (ngcrack.models.strip.drained_wake) these were 7.9e-4 (Pe = 1e-5), 1.2e-2 (1e-6) and 0.29 (1e-8)
# off, unflagged below 1e-3.
SLOW_CORNER_TOLERANCE = 2e-6


@pytest.mark.verification
@pytest.mark.parametrize("pe, nu", [(1e-5, 0.0), (1e-6, 0.2414), (1e-8, 0.45), (5e-6, 0.45)])
def test_not_immersed_slow_corner_is_the_slow_limit(pe, nu):
    problem = nc.StripProblem(peclet=pe, faces="not-immersed", poisson_ratio=nu)
    r = nc.solve(problem, nc.Discretization(), snapshot=False, keep_solution=False)
    assert abs(r.J_over_Je - slow_limit(nu)) < SLOW_CORNER_TOLERANCE, (r.J_over_Je, slow_limit(nu))
    assert abs(r.J_domain_over_Je - slow_limit(nu)) < SLOW_CORNER_TOLERANCE
    KI_slow = nc.closed_form("KI_slow", nu) / k_elastic("stress")  # (C.4) over K_e (3.5)
    assert r.KI_over_Ke == pytest.approx(KI_slow, abs=2 * SLOW_CORNER_TOLERANCE)
    assert not r.flags


@pytest.mark.verification
def test_not_immersed_slow_corner_does_not_move_with_the_discretisation(solve):
    """The issue's reproduction: at Pe = 1e-6, --length 20/80 gave 0.6527/0.6621 and --order 3
    0.414 (slow limit 0.659109); now the strip length and the order move J*/J_e by < 2e-6
    (measured: length 20 and 80 within 7e-7, order 3 within 5.4e-6, order 7 within 1e-7)."""
    base = solve(1e-6, "not-immersed").J_over_Je
    assert abs(solve(1e-6, "not-immersed", length=80.0).J_over_Je - base) < SLOW_CORNER_TOLERANCE


@pytest.mark.unit
def test_wake_is_short_only_where_it_is_drained():
    """The left end lies length * h behind the tip for impermeable faces (no permeable zone),
    length * max(h, l_ss) otherwise; the right end always length * max(h, l_ss) ahead."""
    from ngcrack.models.strip import strip_ends

    d = nc.Discretization()
    assert strip_ends(nc.StripProblem(peclet=1e-6, faces="not-immersed"), d) == pytest.approx((40.0, 4e7), rel=1e-12)
    assert strip_ends(nc.StripProblem(peclet=1e-5, faces="not-immersed", cohesive_length=1e-5), d) \
        == pytest.approx((40.0, 4e6), rel=1e-12)  # the paper's pairing: impermeable zone
    assert strip_ends(nc.StripProblem(peclet=1e-5, faces="not-immersed", cohesive_length=1e-5,
                                      zone="permeable"), d) == pytest.approx((4e6, 4e6), rel=1e-12)
    assert strip_ends(nc.StripProblem(peclet=1e-6), d) == pytest.approx((4e7, 4e7), rel=1e-12)
    assert strip_ends(nc.StripProblem(peclet=10.0, faces="not-immersed"), d) == (40.0, 40.0)


@pytest.mark.unit
def test_the_generated_mesh_is_shared_and_never_refined_in_place():
    # points of the same ends share the generated strip mesh; each solve refines a copy, so a
    # deeper tip grading in between leaves the next solve of the first point as it was
    from ngcrack.fem import mesh as meshes

    disc = nc.Discretization(order=1)
    first, deeper = nc.StripProblem(peclet=10.0), nc.StripProblem(peclet=1e4)  # same ends (Pe >= 1)
    meshes._generated_strip.cache_clear()
    fresh = nc.solve(first, disc, snapshot=False, keep_solution=False)
    deep = nc.solve(deeper, disc, snapshot=False, keep_solution=False)
    again = nc.solve(first, disc, snapshot=False, keep_solution=False)
    assert deep.ndof > fresh.ndof  # more tip levels on the shared mesh
    info = meshes._generated_strip.cache_info()
    assert info.misses == 1 and info.hits == 2, info
    assert again.ndof == fresh.ndof
    assert again.J_over_Je == pytest.approx(fresh.J_over_Je, rel=1e-13)  # threads: rounding only
