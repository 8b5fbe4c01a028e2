"""The crack-tip model with the permeable cohesive zone (Fig. 10): validation, the two J*
against each other, the fast limit and the trend of Fig. 10a, the strip of Fig. 10b, the
result file and the command line.  Numbers from benchmarks/tip_zone.py."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import ngcrack as nc
from ngcrack.cli.main import main
from ngcrack.physics.limits import fast_limit

KE = 1.095  # K_e/(G sqrt(l_c)) of the paper's strip at eps_inf = 1e-3, l_c/h = 1e-5
NU = 0.2414


def solve(lc_over_lss, **disc):
    return nc.solve(nc.TipProblem(stress_intensity=KE, poisson_ratio=NU, lc_over_lss=lc_over_lss),
                    nc.TipDiscretization(**disc), snapshot=False, keep_solution=False)


@pytest.mark.unit
def test_problem_with_a_zone():
    p = nc.TipProblem(stress_intensity=KE, lc_over_lss=10)
    assert p.cohesive and p.zone == "permeable" and p.length_unit == "l_c"
    assert p.l_c == 1.0 and p.l_ss == pytest.approx(0.1) and p.crack_speed == 10.0
    assert p.largest_length == 1.0 and p.shortest_length == pytest.approx(0.1)
    assert nc.TipProblem(lc_over_lss=1e-2).largest_length == pytest.approx(100.0)
    assert p.to_dict()["lc_over_lss"] == 10.0 and isinstance(p.lc_over_lss, float)
    plain = nc.TipProblem()
    assert not plain.cohesive and plain.zone is None and plain.length_unit == "l_ss"
    assert plain.lc_over_lss is None and plain.largest_length == plain.shortest_length == 1.0
    for bad in (0, -1, 1e-5, 2e5, 1e7, float("nan")):
        with pytest.raises(ValueError, match=r"lc_over_lss .*\[0.0001, 100000\]"):
            nc.TipProblem(lc_over_lss=bad)
    with pytest.raises(TypeError):
        nc.TipProblem(lc_over_lss="10")


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    path = tmp_path_factory.mktemp("zone") / "tipzone.h5"
    return path, ["run", "--model", "tip", "--Ke", str(KE), "--lc-over-lss", "10", "--order", "3",
                  "--radius", "100", "--json", "--quiet", "--output", str(path)]


@pytest.mark.integration
def test_cli_json_and_result_file(cli_run, capsys):
    """The zone keys in --json, the two J* agreeing, and an HDF5 round trip."""
    path, argv = cli_run
    rc = main(argv)
    out, err = capsys.readouterr()
    assert rc == 0, err
    obj = json.loads(out)
    assert obj["model"] == "tip" and obj["lc_over_lss"] == 10.0 and obj["zone"] == "permeable"
    assert obj["stress_intensity"] == KE
    for key in ("KI_over_Ke", "J_over_Je", "J_domain_over_Je", "delta_tip_norm", "newton_iterations"):
        assert obj[key] is not None, key
    assert 2 <= obj["newton_iterations"] <= 10
    # measured at order 5, R = 1e3: 0.27441; order 3, R = 100: within 1 %
    assert obj["J_over_Je"] == pytest.approx(0.2744, rel=1e-2)
    assert obj["J_domain_over_Je"] == pytest.approx(obj["J_over_Je"], rel=1e-3)
    # (5.8) with mu_tip = 0: J*/J_e = (3/2) (delta_f/(K_e sqrt(l_c)))^2 in plane stress.  Not a
    # recomputation for its own sake: J*_tip and delta_f are extrapolated to an infinite disc
    # separately, and the reported pair must still obey (5.8)
    assert obj["J_over_Je"] == pytest.approx(1.5 * obj["delta_tip_norm"] ** 2, rel=1e-9)

    back = nc.load_result(path)
    assert back.problem == nc.TipProblem(stress_intensity=KE, lc_over_lss=10.0)
    assert back.J_over_Je == obj["J_over_Je"] and back.J_domain_over_Je == obj["J_domain_over_Je"]
    assert back.delta_tip_norm == obj["delta_tip_norm"]
    assert back.newton_iterations == obj["newton_iterations"]
    ahead = back.profiles.x1 > 0
    assert np.all(np.isfinite(back.profiles.traction[ahead]))
    assert np.all(np.isnan(back.profiles.traction[~ahead]))
    # the zone opening at the tip end of the profile is delta_f
    assert back.profiles.opening[ahead][0] == pytest.approx(back.delta_tip_norm, rel=1e-3)


@pytest.mark.integration
@pytest.mark.parametrize("extra, words", [
    (["--lc-over-lss", "0"], ["--lc-over-lss", "[0.0001, 100000]"]),
    (["--lc-over-lss", "1e9"], ["--lc-over-lss", "[0.0001, 100000]"]),
    (["--Ke", "-1", "--lc-over-lss", "1"], ["--Ke"]),
    (["--lc", "1e-5"], ["--lc", "strip"]),
])
def test_cli_zone_bad_input_exit_2(extra, words, refused):
    refused(["run", "--model", "tip", *extra, "--json"], *words)


@pytest.mark.integration
@pytest.mark.parametrize("option", [["--Ke", "1"], ["--lc-over-lss", "1"]])
def test_cli_tip_options_refused_for_the_strip(option, refused):
    refused(["run", "--Pe", "10", *option, "--json"], "applies only to --model tip")


@pytest.mark.verification
@pytest.mark.slow
def test_fig10a_fast_limit_and_decrease():
    """Fig. 10a: the fast limit without a zone for l_c/l_ss << 1, falling toward 0, with
    the domain J* confirming J*_tip at every point and no flag.  Measured (order 5, the
    default TipDiscretization: face layers, J* extrapolated to an infinite disc):
    0.826771 at 1e-3 (the limit 0.827600), 0.821201 at 1e-2, 0.608558 at 1, 0.07440 at 1e2,
    0.016123 at 1e3, 0.00062138 at 1e5 (benchmarks/results/tip_zone_orders.csv: orders 3, 4, 5
    within 6e-4 up to 1e4, 4, 5 within 6e-4 at 1e5)."""
    ratios = [1e-3, 1e-2, 1.0, 1e2, 1e3, 1e5]
    results = [solve(x) for x in ratios]
    J = np.array([r.J_over_Je for r in results])
    assert abs(J[0] - fast_limit(NU, "stress")) < 2e-3
    assert np.all(np.diff(J) < 0)
    assert J[-1] < 0.03
    # the order study's order-5 values, to the 1e-3 it claims (orders 4, 5 within 5.4e-5)
    measured = [0.826771, 0.8212009, 0.6085578, 0.07439343, 0.01612255, 0.0006213823]
    assert J == pytest.approx(measured, rel=1e-3)
    for r in results:
        assert r.J_domain_over_Je == pytest.approx(r.J_over_Je, rel=1e-4)
        assert not r.flags


@pytest.mark.verification
@pytest.mark.slow
@pytest.mark.parametrize("pe", [1e4, 1e5, 1e6])
def test_fig10b_strip_and_tip_agree(pe):
    """Fig. 10b: the strip (l_c/h = 1e-5, eps_inf = 1e-3) and the tip model at
    l_c/l_ss = 1e-5 Pe, K_e/(G sqrt(l_c)) = 200 sqrt(30) eps_inf, within 2 %."""
    strip = nc.solve(nc.StripProblem(peclet=pe, cohesive_length=1e-5, applied_strain=1e-3),
                     snapshot=False, keep_solution=False)
    ke = 200 * 30 ** 0.5 * 1e-3
    tip = nc.solve(nc.TipProblem(stress_intensity=ke, lc_over_lss=1e-5 * pe),
                   snapshot=False, keep_solution=False)
    assert tip.J_over_Je == pytest.approx(strip.J_over_Je, rel=2e-2)


def _zone_mesh(lc_over_lss, **disc):
    """The disc mesh of the crack-tip model with a zone, built as solve_tip builds it."""
    from ngcrack.fem.mesh import disc_mesh
    from ngcrack.models.tip import mesh_rings

    problem = nc.TipProblem(stress_intensity=KE, poisson_ratio=NU, lc_over_lss=lc_over_lss)
    d = nc.TipDiscretization(**disc)
    rings = mesh_rings(d, shortest=problem.shortest_length / problem.largest_length,
                       jintegral_radii=d.jintegral_radii_for(problem))
    return problem, disc_mesh(radius=d.radius, rings=rings, size_ratio=d.size_ratio,
                              tip_levels=d.tip_levels, tip_factor=d.tip_factor, curve_order=1,
                              layer_levels=d.face_layer_levels(problem))


@pytest.mark.unit
@pytest.mark.parametrize("lc_over_lss", [1e2, 1e4])
def test_face_layers_resolve_the_solvent_layer_along_the_zone(lc_over_lss, disc=None):
    """Along the zone (0 < x1 < l_c) and the crack face the elements next to x2 = 0 are
    thinner than the solvent layer there, sqrt(l_ss |x1|)/4 (without the layers they are
    ~ |x1|/2 thick, and J*/J_e at l_c/l_ss = 1e3 was 14 % high)."""
    import ngsolve as ngs

    problem, mesh = _zone_mesh(lc_over_lss, **(disc or {}))
    coords = np.array(mesh.ngmesh.Coordinates())
    checked = 0
    for el in mesh.Elements(ngs.VOL):
        pts = coords[[v.nr for v in el.vertices]]
        x1 = pts[:, 0].mean()
        if pts[:, 1].min() > 1e-12 or not 0.05 < abs(x1) < 1.0:
            continue  # not next to x2 = 0 over 0.05 < |x1| < l_c
        checked += 1
        assert pts[:, 1].max() <= math.sqrt(problem.l_ss * abs(x1)) / 4, (x1, pts[:, 1].max())
    assert checked >= 4


@pytest.mark.unit
def test_large_disc_at_1e5_is_conforming():
    """At l_c/l_ss = 1e5 the disc of 1e4 l_c (1e9 l_ss) was refused as not conforming
    (hanging nodes next to the tip) until the innermost ring's vertices stopped being
    named "tip" (see test_only_the_tip_is_refined_on_a_large_disc); disc_mesh checks
    conformity of every mesh with face layers (NonconformingMeshError)."""
    _zone_mesh(1e5, radius=1e4)
    _zone_mesh(1e5, radius=1e3)


@pytest.mark.unit
def test_disc_beyond_occs_range_is_built_shrunk():
    """OCC does not triangulate a disc of 1e6 ("OCC-Triangulation could not be built"):
    disc_mesh builds it shrunk and scales the mesh and its geometry back.  The outer disc of
    the extrapolation at l_c/l_ss = 1e5 (1e6 l_c, with face layers, curved to order 3): the
    half disc's area and arc length as close as on the disc of 1e5 built as it is (measured
    5.1e-5, 2.7e-5 against 7.8e-5, 4.1e-5), the four boundaries, the tip at the origin,
    every axis point found down to 1e-6 l_ss (the profiles' nearest point)."""
    import ngsolve as ngs

    from ngcrack.fem.sampling import locate_on_axis

    def errors(mesh, radius):
        mesh.Curve(3)
        area = ngs.Integrate(1, mesh) / (math.pi * radius ** 2 / 2) - 1
        arc = ngs.Integrate(1, mesh, definedon=mesh.Boundaries("arc")) / (math.pi * radius) - 1
        return abs(area), abs(arc)

    problem, mesh = _zone_mesh(1e5, radius=1e6)
    assert set(mesh.GetBoundaries()) == {"crack", "ligament", "arc", "ring"}
    radius = 1e6
    shrunk, as_is = errors(mesh, radius), errors(_zone_mesh(1e5, radius=1e5)[1], 1e5)
    assert shrunk[0] <= as_is[0] and shrunk[1] <= as_is[1], (shrunk, as_is)
    lss = problem.l_ss / problem.l_c
    x1 = np.geomspace(1e-6 * lss, 0.5 * radius, 200)
    locate_on_axis(mesh, np.concatenate([-x1[::-1], x1]))  # RuntimeError if a point is missed
    coords = np.array(mesh.ngmesh.Coordinates())[:, :2]
    assert np.min(np.hypot(coords[:, 0], coords[:, 1])) == 0.0  # the tip vertex


@pytest.mark.unit
def test_disc_spanning_too_many_scales_is_refused():
    """Shrunk so far that the innermost ring (0.25 l_ss = 2.5e-6 l_c at l_c/l_ss = 1e5) falls below
    5e-7, OCC's rings came out 27 % off and near-tip points were lost: refused, with the
    largest radius these rings allow, and the CLI says so (a solve failure, exit 1)."""
    from ngcrack.fem.mesh import MeshRangeError

    with pytest.raises(MeshRangeError, match=r"radius at most 2\.5e\+06"):
        _zone_mesh(1e5, radius=1e8)


@pytest.mark.unit
def test_curved_rings_that_are_not_circles_are_refused():
    """disc_mesh checks after curving that the rings are circles (the integral of 1/r over them is
    pi per ring): on a sound disc it passes, and the same mesh taken for one with a ring more
    (as a ring that OCC curved into nothing would leave it) is refused."""
    from ngcrack.fem.mesh import MeshRangeError, _check_rings, disc_mesh

    mesh = disc_mesh(radius=16.0, rings=[1.0, 2.0, 4.0], size_ratio=0.5, tip_levels=2, tip_factor=0.2,
                     curve_order=3)
    _check_rings(mesh, [1.0, 2.0, 4.0])
    with pytest.raises(MeshRangeError, match="not circles"):
        _check_rings(mesh, [0.5, 1.0, 2.0, 4.0])


@pytest.mark.integration
def test_cli_refuses_a_disc_too_large_to_mesh(capsys):
    rc = main(["run", "--model", "tip", "--lc-over-lss", "1e5", "--radius", "1e8", "--json"])
    err = capsys.readouterr().err
    assert rc == 1 and "spans more than OCC meshes" in err and "choose a smaller --radius" in err


@pytest.mark.integration
def test_cli_refuses_a_zone_longer_than_the_disc_can_resolve(refused):
    """Above l_c/l_ss = 1e5 the discs the extrapolation needs (10 l_c^2/l_ss) span more than OCC
    meshes from the innermost ring (0.25 l_ss) on; at 1e6 the solve failed (axis points lost in
    rings curved wrong): refused with the range and the reason (exit 2)."""
    refused(["run", "--model", "tip", "--lc-over-lss", "2e5", "--json"], "[0.0001, 100000]", "OCC")


# J*/J_e at order 5, the default TipDiscretization (R = 1e3 and 1e4 max(l_c, l_ss),
# at l_c/l_ss = 1e4 1e4 and 1e5, extrapolated), from benchmarks/results/tip_zone_orders.csv: the references of the
# error-estimate tests (converged to better than 1e-4, see the order study there).
REFERENCE = {10.0: 0.2746626, 1e2: 0.07439343, 1e3: 0.01612255, 1e4: 0.003214506,
             1e5: 0.0006212977}  # 1e5: order 6 (order 5 is ~2e-4 off; discs 1e5, 1e6 l_c)


@pytest.mark.verification
def test_error_estimate_covers_the_true_error_cheap(solved):
    """--error-estimate with a zone (one richer solve, plus the bar of the R -> infinity
    extrapolation) bounds |J*(p) - J*(converged)| on a small disc (R = 100, 1e3) at order 3.
    Measured: error 4.5e-5, mostly the extrapolation from the small discs; the order part
    of the bar alone, 3 |J*(4) - J*(3)| = 1.4e-5, would not cover it."""
    from ngcrack.studies.convergence import estimate_error

    problem = nc.TipProblem(stress_intensity=KE, poisson_ratio=NU, lc_over_lss=10.0)
    disc = nc.TipDiscretization(order=3, radius=100.0)
    result = solved(problem, disc, snapshot=False, keep_solution=False)
    bar, _ = estimate_error(problem, disc, result)  # given the solve at disc, it does not solve it again
    error = abs(result.J_over_Je - REFERENCE[10.0])
    assert error > 0 and bar >= error, (bar, error)


@pytest.mark.verification
@pytest.mark.slow
@pytest.mark.parametrize("lc_over_lss", [1e2, 1e3, 1e4, 1e5])
def test_error_estimate_covers_the_true_error(lc_over_lss):
    """--error-estimate at order 3 on the default disc bounds |J*(3) - J*(converged)| where
    the zone's solvent layers are thinnest among the points that extrapolate from R, 10 R
    (at 1e4 the discs 1e4 and 1e5 l_c, at 1e5 1e5 and 1e6 l_c: error 2.7e-3 of J*, bar
    3 |J*(4) - J*(3)| + the extrapolation's 6.1e-3)."""
    from ngcrack.studies.convergence import estimate_error

    problem = nc.TipProblem(stress_intensity=KE, poisson_ratio=NU, lc_over_lss=lc_over_lss)
    disc = nc.TipDiscretization(order=3)
    result = nc.solve(problem, disc, snapshot=False, keep_solution=False)
    bar, _ = estimate_error(problem, disc, result)
    error = abs(result.J_over_Je - REFERENCE[lc_over_lss])
    assert error > 0 and bar >= error, (bar, error)


@pytest.mark.unit
def test_only_the_tip_is_refined_on_a_large_disc():
    """On a disc of 3e4 l_c at l_c/l_ss = 1e4 (3e8 l_ss) the innermost ring, 0.25 l_ss =
    2.5e-5 l_c, lies within 1e-9 R of the tip: disc_mesh named its vertices on x2 = 0 "tip"
    too, RefineHP graded the mesh toward them, and J*_tip came out 1 % low and the domain J*
    55 % high.  Only the tip may carry that grading: the ring vertex keeps neighbours at a
    fraction of the ring radius along x2 = 0, not at the 0.2^10 of the tip grading."""
    problem, mesh = _zone_mesh(1e4, radius=3e4)
    coords = np.array(mesh.ngmesh.Coordinates())[:, :2]
    r0 = 0.25 * problem.l_ss / problem.l_c
    axis = coords[np.abs(coords[:, 1]) < 1e-12 * r0, 0]  # the vertices on x2 = 0
    for x in (r0, -r0):
        d = np.sort(np.abs(axis - x))
        assert d[0] < 1e-6 * r0  # the ring vertex is in the mesh
        assert d[1] > 1e-2 * r0, d[1] / r0


@pytest.mark.unit
@pytest.mark.parametrize("lc_over_lss, radius, inner", [(10.0, 100.0, 100.0), (1e3, 1e3, 1e3), (1e4, 1e3, 1e4),
                                                        (1e5, 1e3, 1e5), (3e4, 1e3, 3e4), (1e4, 3e4, 3e4)])
def test_inner_disc_of_a_long_zone_is_asymptotic(lc_over_lss, radius, inner):
    """With a zone longer than R l_ss (l_c/l_ss > 1e3 at the default R = 1e3) the inner disc
    of the extrapolation is raised to l_c^2/l_ss, where J*(R) starts to fall like 1/R, or
    the largest whose outer disc (10 R) is at most 1e6 max(l_c, l_ss) and 1e11 l_ss; only
    then the bar is 0.3 of the correction (1e4: the extrapolant from R = 1e3, 1e4 l_c was
    0.6 % high, 2 times its bar then; 1e5: from 1e4, 1e5 l_c 0.2 % high, before the discs
    reached 1e6 l_c)."""
    from ngcrack.models.tip import EXTRAPOLATION_ASYMPTOTIC, asymptotic_radius, inner_radius

    problem = nc.TipProblem(stress_intensity=KE, poisson_ratio=NU, lc_over_lss=lc_over_lss)
    assert inner_radius(problem, nc.TipDiscretization(radius=radius)) == pytest.approx(inner)
    assert asymptotic_radius(problem) == max(EXTRAPOLATION_ASYMPTOTIC, lc_over_lss)
    off = nc.TipDiscretization(radius=radius, radius_extrapolation="off")
    assert inner_radius(problem, off) == radius  # no extrapolation: the disc as given
