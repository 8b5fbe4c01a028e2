"""The crack-tip model of the fast limit (Appendix B): the K-field boundary data, K_I/K_e
against the closed forms, convergence in element order, path independence, the
result file and the command line.  Tolerances from benchmarks/tip_radius.py."""

from __future__ import annotations

import json
import math

import ngsolve as ngs
import numpy as np
import pytest

import ngcrack as nc
from ngcrack.cli.main import main
from ngcrack.models.tip import k_field
from ngcrack.physics.forms import IDENTITY
from ngcrack.physics.jintegral import j_domain
from ngcrack.physics.law import plane_law, undrained_e_tilde
from ngcrack.physics.limits import fast_limit

NUS = [round(0.05 * i, 2) for i in range(10)]  # 0, 0.05, ..., 0.45


def solve(nu=0.2414, condition="stress", **disc):
    return nc.solve(nc.TipProblem(poisson_ratio=nu, condition=condition),
                    nc.TipDiscretization(**disc), snapshot=False)


# -- the boundary data on the arc: (B.1), (B.2), (6.1) --------------------------------------------
@pytest.fixture(scope="module")
def upper_half_plane():
    from netgen.occ import OCCGeometry, WorkPlane

    shape = WorkPlane().MoveTo(-2, 0.01).Rectangle(4, 2).Face()
    return ngs.Mesh(OCCGeometry(shape, dim=2).GenerateMesh(maxh=0.5))


@pytest.mark.unit
@pytest.mark.parametrize("condition", ["stress", "strain"])
@pytest.mark.parametrize("nu", [0.0, 0.3, 0.45])
def test_k_field_is_undrained_with_the_elastic_k_stresses(upper_half_plane, condition, nu):
    """With the drained law of any nu, the K-field and its mu give c = c0 (undrained) and
    the incompressible elastic K-field stresses; mu = 0 on the crack face."""
    mesh = upper_half_plane
    law = plane_law(nu, condition)
    K = 1.7
    far = k_field(condition, K)
    u1, u2 = far["u1"], far["u2"]
    e12 = 0.5 * (u1.Diff(ngs.y) + u2.Diff(ngs.x))
    eps = ngs.CF((u1.Diff(ngs.x), e12, e12, u2.Diff(ngs.y)), dims=(2, 2))
    sigma = law.stress(eps, far["mu"], IDENTITY)
    for r, theta in [(0.3, 0.2), (1.0, 1.3), (1.5, 2.5), (0.8, 3.1)]:
        x, y = r * math.cos(theta), r * math.sin(theta)
        pt = mesh(x, y)
        amp = K / math.sqrt(2 * math.pi * r)
        c, s, s3, c3 = (math.cos(theta / 2), math.sin(theta / 2), math.sin(1.5 * theta),
                        math.cos(1.5 * theta))
        assert law.volumetric(eps, far["mu"])(pt) == pytest.approx(0.0, abs=1e-12)
        assert sigma[0, 0](pt) == pytest.approx(amp * c * (1 - s * s3), rel=1e-10)
        assert sigma[1, 1](pt) == pytest.approx(amp * c * (1 + s * s3), rel=1e-10)
        assert sigma[0, 1](pt) == pytest.approx(amp * c * s * c3, rel=1e-10)
    theta = math.atan2(0.01, -1.0)  # next to the crack face: mu -> 0 like cos(theta/2)
    factor = 2 / 3 if condition == "stress" else 1.0
    expected = -factor * K * math.cos(theta / 2) / math.sqrt(2 * math.pi * math.hypot(1.0, 0.01))
    assert far["mu"](mesh(-1.0, 0.01)) == pytest.approx(expected, rel=1e-10)


@pytest.mark.unit
def test_undrained_e_tilde():
    for condition in ("stress", "strain"):  # E~ of the drained law at nu -> 1/2
        law = plane_law(0.4999999, condition)
        assert undrained_e_tilde(condition) == pytest.approx(law.e_tilde, rel=1e-6)


# -- K_I/K_e against the closed forms ---------------------------------------------------------------
@pytest.mark.verification
@pytest.mark.parametrize("condition", ["stress", "strain"])
@pytest.mark.parametrize("nu", NUS)
def test_ki_over_ke_closed_form(nu, condition):
    """K_I/K_e = 2(1+nu)/3 (plane stress, (6.2), (B.3)) or 1/(2(1-nu)) (plane strain)
    within 1e-3 at the default discretisation (measured: at most 3.7e-4, plane strain
    nu = 0, the disc truncation at R = 1e3 l_ss); J*/J_e equals the same ratio."""
    r = solve(nu, condition)
    exact = fast_limit(nu, condition)
    assert abs(r.KI_over_Ke / exact - 1) < 1e-3, r.KI_over_Ke
    assert abs(r.J_over_Je / exact - 1) < 2e-3, r.J_over_Je
    assert len(r.J_domains) >= 2 and r.J_spread < 1e-6, r.J_domains
    assert not r.flags


@pytest.mark.verification
def test_radius_error_falls_like_one_over_r():
    """The truncation error of the disc falls like l_ss/R (benchmarks/tip_radius.py):
    tenfold R, tenfold smaller error; Richardson in R then removes most of it."""
    exact = fast_limit(0.0, "strain")
    e = {R: solve(0.0, "strain", radius=R).KI_over_Ke / exact - 1 for R in (30.0, 60.0, 300.0)}
    assert e[30.0] < 0 and e[300.0] < 0
    assert 8 < e[30.0] / e[300.0] < 12, e
    assert abs((2 * (1 + e[60.0]) - (1 + e[30.0])) - 1) < 0.1 * abs(e[60.0]), e


# -- convergence in element order, path independence -------------------------------------------
@pytest.mark.verification
@pytest.mark.parametrize("condition", ["stress", "strain"])
def test_exponential_convergence_in_order(condition):
    """Orders 1..6 at R = 100: successive K_I/K_e differ by < 1e-6 at the end
    (measured 1e-9 and 3e-8) after 1e-3 at the start."""
    values = [solve(condition=condition, order=p, radius=100.0).KI_over_Ke for p in range(1, 7)]
    steps = np.abs(np.diff(values))
    assert steps[-1] < 1e-6, steps
    assert steps[0] > 100 * steps[-1], steps


@pytest.mark.verification
def test_path_independence_over_many_domains():
    """J* over domains from 0.05 to 30 l_ss agrees to 1e-6 (measured 3e-8).  Domains that
    reach R/2 do not: at R = 200 a domain of 90 l_ss is off by 2.6e-3 (the solvent layer
    along the crack face, sqrt(l_ss r) thick, is not resolved by the far-field elements)."""
    r = solve(0.3, "stress", radius=200.0, jintegral_radii=(0.05, 0.5, 4.0, 30.0))
    assert r.J_spread < 1e-6, r.J_domains


# -- problem, discretisation, result --------------------------------------------------------------
@pytest.mark.unit
def test_problem_validation():
    with pytest.raises(ValueError, match="immersed"):
        nc.TipProblem(faces="not-immersed")
    with pytest.raises(ValueError, match="stress_intensity"):
        nc.TipProblem(stress_intensity=0.0)
    with pytest.raises(ValueError, match="poisson_ratio"):
        nc.TipProblem(poisson_ratio=0.5)
    with pytest.raises(ValueError, match="condition"):
        nc.TipProblem(condition="plane")
    with pytest.raises(ValueError, match="jintegral_radii"):
        nc.TipDiscretization(radius=100.0, jintegral_radii=(1.0, 60.0))
    with pytest.raises(ValueError, match="radius"):
        nc.TipDiscretization(radius=1.0)
    with pytest.raises(TypeError, match="TipDiscretization"):
        nc.solve(nc.TipProblem(), nc.Discretization())
    # before any solve (it crashed after both discs' solves, on the missing tip opening)
    with pytest.raises(ValueError, match="radius_extrapolation = 'on' needs a cohesive zone"):
        nc.solve(nc.TipProblem(), nc.TipDiscretization(radius_extrapolation="on"))
    assert nc.TipProblem(poisson_ratio=0) == nc.TipProblem(poisson_ratio=0.0)


@pytest.mark.verification
def test_linear_in_stress_intensity_and_profiles():
    a = nc.solve(nc.TipProblem(stress_intensity=1.0), nc.TipDiscretization(order=3, radius=100.0),
                 snapshot=False)
    b = nc.solve(nc.TipProblem(stress_intensity=3.0), nc.TipDiscretization(order=3, radius=100.0),
                 snapshot=False)
    assert b.KI_over_Ke == pytest.approx(a.KI_over_Ke, rel=1e-9)
    np.testing.assert_allclose(b.profiles.mu, a.profiles.mu, rtol=1e-7, atol=1e-12)
    p = a.profiles
    # the far field on the ligament is the K-field: mu = -(2/3) K_e/sqrt(2 pi r) at r = 0.9 R
    i = np.argmin(np.abs(p.x1 - 90.0))
    assert p.mu[i] == pytest.approx(-2 / 3 / math.sqrt(2 * math.pi * p.x1[i]), rel=2e-2)
    assert np.all(p.opening[p.x1 > 0] == 0) and np.all(p.opening[p.x1 < -1e-3] > 0)
    assert np.all(np.abs(p.mu[p.x1 < -1e-3]) < 1e-6)  # immersed faces (points nudged inside)


@pytest.mark.integration
def test_result_file_round_trip(tmp_path):
    from ngcrack.io.results import restore_solution

    r = nc.solve(nc.TipProblem(poisson_ratio=0.3, condition="strain", stress_intensity=2.0),
                 nc.TipDiscretization(order=3, radius=100.0))
    path = tmp_path / "tip.h5"
    nc.save_result(path, r)
    back = nc.load_result(path)
    assert back.problem == r.problem and back.discretization == r.discretization
    assert back.summary() == r.summary()
    np.testing.assert_array_equal(back.profiles.mu, r.profiles.mu)
    sol = restore_solution(path)  # checks the vertex values against the stored ones
    assert sol["space"].ndof == r.ndof
    # the live solution is still the curved one after the snapshot
    mesh, gfu, law = (r.solution[k] for k in ("mesh", "gfu", "law"))
    u1, u2, mu = gfu.components
    J = j_domain(law, mesh, {"u1": u1, "u2": u2, "mu": mu}, 2.0, order=12) / (4.0 / 4.0)
    assert J == pytest.approx(r.J_domains[1], rel=1e-10)


@pytest.mark.integration
def test_cli_tip_json(capsys):
    rc = main(["run", "--model", "tip", "--condition", "strain", "--nu", "0.3", "--radius", "100",
               "--order", "3", "--json", "--quiet"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    obj = json.loads(out)
    assert obj["model"] == "tip" and obj["condition"] == "strain" and obj["nu"] == 0.3
    assert obj["radius"] == 100.0 and obj["order"] == 3
    for key in ("KI_over_Ke", "J_over_Je", "ndof", "wall_s", "J_spread"):
        assert key in obj
    assert obj["KI_over_Ke"] == pytest.approx(fast_limit(0.3, "strain"), rel=5e-3)


@pytest.mark.integration
@pytest.mark.parametrize("extra, words", [
    (["--faces", "not-immersed"], ["--faces", "immersed"]),
    (["--Pe", "1"], ["--Pe", "strip"]),
    (["--radius", "2"], ["--radius", "[4, 1e+08]"]),
    (["--nu", "0.5"], ["--nu", "[0, 0.5)"]),
])
def test_cli_tip_bad_input_exit_2(extra, words, refused):
    refused(["run", "--model", "tip", *extra, "--json"], *words)
