"""The 3D sheet (ngcrack.SheetProblem, ngcrack.models.sheet): its law reduces to the plane laws,
its extruded mesh is the strip's times the layers, its J* along the front adds up to the thickness
mean, and a thin sheet is the plane-stress strip."""

from __future__ import annotations

import json

import numpy as np
import pytest

import ngcrack as nc
from ngcrack.cli.main import main
from ngcrack.fem.mesh import extrude_mesh, layer_levels
from ngcrack.models import sheet
from ngcrack.physics.jintegral import front_weight_integral
from ngcrack.physics.law import PoroelasticLaw, SolidLaw
from ngcrack.physics.limits import closed_form

NU = 0.2414


def _strain(e11, e22, e12, e33=0.0):
    return np.array([[e11, e12, 0.0], [e12, e22, 0.0], [0.0, 0.0, e33]])


# -- the law ------------------------------------------------------------------------------------
@pytest.mark.unit
@pytest.mark.parametrize("nu", [0.0, NU, 0.45])
def test_solid_law_with_sigma33_zero_is_the_plane_stress_law(nu):
    """With eps33 from (2.8) the 3D stress has sigma33 = 0 and its in-plane part and the volume
    change are those of the plane-stress law (2.9), (2.10)."""
    plane, solid = PoroelasticLaw(poisson_ratio=nu), SolidLaw(poisson_ratio=nu)
    e2 = np.array([[1.3e-3, 0.4e-3], [0.4e-3, -0.7e-3]])
    mu = 0.9e-3
    e33 = plane.eps33(e2, mu)
    e3 = _strain(e2[0, 0], e2[1, 1], e2[0, 1], e33)
    s3 = solid.stress(e3, mu, np.eye(3))
    assert s3[2, 2] == pytest.approx(0.0, abs=1e-15)
    np.testing.assert_allclose(s3[:2, :2], plane.stress(e2, mu, np.eye(2)), rtol=1e-12, atol=1e-18)
    assert solid.volumetric(e3, mu) == pytest.approx(plane.volumetric(e2, mu), rel=1e-12)
    assert solid.mobility == pytest.approx(plane.mobility, rel=1e-15)  # D*_s = 1 for both


@pytest.mark.unit
@pytest.mark.parametrize("nu", [0.0, NU, 0.45])
def test_solid_law_with_eps33_zero_is_the_plane_strain_law(nu):
    plane, solid = PoroelasticLaw(poisson_ratio=nu, condition="strain"), SolidLaw(poisson_ratio=nu)
    e2 = np.array([[1.3e-3, 0.4e-3], [0.4e-3, -0.7e-3]])
    mu = 0.9e-3
    e3 = _strain(e2[0, 0], e2[1, 1], e2[0, 1])
    np.testing.assert_allclose(solid.stress(e3, mu, np.eye(3))[:2, :2], plane.stress(e2, mu, np.eye(2)),
                               rtol=1e-12, atol=1e-18)
    assert solid.volumetric(e3, mu) == pytest.approx(plane.volumetric(e2, mu), rel=1e-12)
    # the 3D diffusivity in D*_s units, 2(1 - nu), is the plane-strain one: the matched Pe
    assert solid.mobility / plane.mobility == pytest.approx(2 * (1 - nu), rel=1e-12)


@pytest.mark.unit
def test_solid_free_energy_is_the_potential_of_stress_and_solvent():
    """d phi/d eps_ij = sigma_ij and d phi/d mu = -Omega(c - c0), by central differences."""
    law = SolidLaw(poisson_ratio=NU)
    e = np.array([[1.1, 0.3, -0.2], [0.3, -0.6, 0.5], [-0.2, 0.5, 0.4]]) * 1e-3
    mu, h = 0.8e-3, 1e-7
    sigma = law.stress(e, mu, np.eye(3))
    for i in range(3):
        for j in range(3):
            d = np.zeros((3, 3))
            d[i, j] = h
            numeric = (law.free_energy(e + d, mu) - law.free_energy(e - d, mu)) / (2 * h)
            assert numeric == pytest.approx(sigma[i, j], abs=1e-9)
    numeric = (law.free_energy(e, mu + h) - law.free_energy(e, mu - h)) / (2 * h)
    assert numeric == pytest.approx(-law.volumetric(e, mu), abs=1e-9)


# -- the mesh -----------------------------------------------------------------------------------
@pytest.mark.unit
def test_layer_levels_are_graded_toward_the_face():
    levels = layer_levels(0.5, thinnest=0.01, ratio=0.4, max_layers=12)
    thickness = np.diff(levels)
    assert levels[0] == 0.0 and levels[-1] == 0.5
    assert thickness[-1] == pytest.approx(0.01)
    assert np.all(thickness[:-1] >= thickness[1:] * (1 - 1e-12)) or thickness[0] <= 0.5 / 3 + 1e-12
    assert thickness.max() <= 0.5 / 3 + 1e-12
    np.testing.assert_allclose(thickness[-2] / thickness[-1], 1 / 0.4)
    assert len(layer_levels(0.5, thinnest=1e-6, ratio=0.4, max_layers=5)) == 6  # at most max_layers
    with pytest.raises(ValueError, match="ratio"):
        layer_levels(0.5, thinnest=0.01, ratio=0.0, max_layers=5)


@pytest.mark.unit
def test_extruded_mesh_is_the_strip_times_the_layers():
    import ngsolve as ngs

    from ngcrack.models.strip import build_mesh

    plane = build_mesh(nc.StripProblem(peclet=10.0), nc.Discretization())
    levels = np.array([0.0, 0.004, 0.007, 0.01])
    mesh = extrude_mesh(plane, levels, bottom="mid", top="face")
    assert mesh.dim == 3 and mesh.ne == plane.ne * 3 and mesh.nv == plane.nv * 4
    assert ngs.Integrate(1, mesh) == pytest.approx(ngs.Integrate(1, plane) * 0.01, rel=1e-12)
    for name in ("mid", "face"):
        assert ngs.Integrate(1, mesh, ngs.BND, definedon=mesh.Boundaries(name)) == \
            pytest.approx(ngs.Integrate(1, plane), rel=1e-12)
    for name in ("crack", "ligament", "top", "left", "right"):
        length = ngs.Integrate(1, plane, ngs.BND, definedon=plane.Boundaries(name))
        area = ngs.Integrate(1, mesh, ngs.BND, definedon=mesh.Boundaries(name))
        assert area == pytest.approx(length * 0.01, rel=1e-12), name
    # the J* arcs are interior edges of the 2D mesh: no faces in 3D
    assert ngs.Integrate(1, mesh, ngs.BND, definedon=mesh.Boundaries("arc")) == 0.0


# -- the problem and the discretisation -----------------------------------------------------------
@pytest.mark.unit
def test_sheet_problem_ranges_and_counterparts():
    p = nc.SheetProblem(peclet=100, thickness=0.02)
    assert p.t_over_lss == pytest.approx(2.0) and p.model == "sheet" and p.condition == "3d"
    assert p.plane_stress_strip() == nc.StripProblem(peclet=100.0)
    assert p.plane_strain_strip().peclet == pytest.approx(100 / (2 * (1 - NU)))
    for kwargs, match in (({"peclet": 1.0, "thickness": 0.0}, "thickness"),
                          ({"peclet": 1e6, "thickness": 0.1}, "peclet"),
                          ({"peclet": -1.0, "thickness": 0.1}, "peclet"),
                          ({"peclet": 1.0, "thickness": 0.1, "poisson_ratio": 0.5}, "poisson_ratio"),
                          ({"peclet": 1.0, "thickness": 0.1, "faces": "wet"}, "faces")):
        with pytest.raises(ValueError, match=match):
            nc.SheetProblem(**kwargs)
    with pytest.raises(ValueError, match="layer_ratio"):
        nc.SheetDiscretization(layer_ratio=0.0)
    with pytest.raises(TypeError, match="SheetDiscretization"):
        nc.solve(p, nc.Discretization())


@pytest.mark.unit
def test_memory_refusal_names_the_estimate():
    p = nc.SheetProblem(peclet=1.0, thickness=0.02)
    with pytest.raises(MemoryError, match=r"would need about .* GiB.*memory_limit_gib = 0.001"):
        nc.solve(p, nc.SheetDiscretization(order=1, memory_limit_gib=0.001))


# -- solves -----------------------------------------------------------------------------------------
THIN = nc.SheetProblem(peclet=1.0, thickness=0.02)
"""t/h = t/l_ss = 0.02: plane stress should hold to 1e-4 (the formulation's note: the mean falls
about 0.005 t/l_ss below it)."""
ORDER2 = nc.SheetDiscretization(order=2)


@pytest.mark.verification
def test_thin_sheet_is_the_plane_stress_strip(solved):
    """t/l_ss << 1, t/h << 1: the thickness mean within 1e-3 of the plane-stress strip (measured:
    1.4e-5 at order 2/3, 8e-5 at order 3/4, benchmarks/results/sheet_convergence.csv), and far from
    plane strain."""
    r = solved(THIN, ORDER2)
    strip = solved(THIN.plane_stress_strip()).J_over_Je
    strain = solved(THIN.plane_strain_strip()).J_over_Je
    assert abs(r.J_over_Je - strip) < 1e-3
    assert abs(r.J_over_Je - strain) > 10 * abs(r.J_over_Je - strip)
    assert r.J_spread < 1e-4 and not r.flags


@pytest.mark.verification
def test_local_front_values_add_up_to_the_thickness_mean(solved):
    """The hats b_k on the layer levels are a partition of unity, so sum_k J*(z_k) int b_k dx3
    over t/2 is the thickness mean: an identity of the weights and of the q b' term."""
    r = solved(THIN, ORDER2)
    front = r.front
    weights = np.array([front_weight_integral(front.layers, k) for k in range(len(front.layers))])
    assert weights.sum() == pytest.approx(front.layers[-1], rel=1e-14)
    assert float(weights @ front.J_over_Je) / front.layers[-1] == pytest.approx(r.J_over_Je, rel=2e-4)
    # J* is largest at the mid-plane and falls toward the free face (the 3D constraint)
    assert front.J_mid == front.J_over_Je.max() and front.J_surface < r.J_over_Je < front.J_mid


@pytest.mark.slow
@pytest.mark.verification
@pytest.mark.parametrize("thickness", [0.02, 1.0])
def test_slow_limit_holds_for_every_thickness(solved, thickness):
    """At Pe = 1e-3 (the range's slow end) the gel is drained everywhere: J*/J_e within 1e-3 of
    1/(2(1 - nu)) for a thin and a thick sheet (the slow limit does not depend on t; measured
    0.659170 at t/h = 1, order 2/3; slow: 92k dofs, about 30 s each)."""
    r = solved(nc.SheetProblem(peclet=1e-3, thickness=thickness), nc.SheetDiscretization(order=2))
    assert abs(r.J_over_Je - closed_form("J_slow", NU, "stress")) < 1e-3


# -- command line and files ---------------------------------------------------------------------------
SHEET_KEYS = {"J_over_Je", "J_mid_over_Je", "J_surface_over_Je", "thickness", "t_over_lss", "ndof", "wall_s"}


@pytest.mark.integration
def test_run_model_sheet_json(capsys, tmp_path):
    out_file = tmp_path / "sheet.h5"
    rc = main(["run", "--model", "sheet", "--thickness", "0.02", "--Pe", "1", "--order", "1", "--json",
               "--output", str(out_file)])
    out, err = capsys.readouterr()
    assert rc == 0, err
    obj = json.loads(out)
    assert SHEET_KEYS <= set(obj), SHEET_KEYS - set(obj)
    assert obj["model"] == "sheet" and obj["thickness"] == 0.02 and obj["t_over_lss"] == pytest.approx(0.02)
    assert obj["J_mid_over_Je"] > obj["J_over_Je"] > obj["J_surface_over_Je"] > 0
    back = nc.load_result(out_file)
    assert back.problem == THIN and back.front is not None
    assert back.front.J_mid == obj["J_mid_over_Je"] and back.J_over_Je == obj["J_over_Je"]
    np.testing.assert_array_equal(back.front.layers, sheet.sheet_levels(THIN, back.discretization))


@pytest.mark.integration
@pytest.mark.parametrize("argv, message", [
    (["--Pe", "1"], "--thickness"),
    (["--Pe", "1", "--thickness", "0.02", "--condition", "strain"], "--condition"),
    (["--Pe", "1", "--thickness", "0.02", "--lc", "1e-3"], "--lc"),
    (["--Pe", "1", "--thickness", "20"], "thickness"),
    (["--Pe", "1", "--thickness", "0.02", "--memory-limit", "0.001"], "would need about"),
])
def test_run_model_sheet_refusals(capsys, argv, message):
    rc = main(["run", "--model", "sheet", *argv, "--json"])
    out, err = capsys.readouterr()
    assert rc == 2 and out == "" and message in err, err
    assert "Traceback" not in err


@pytest.mark.integration
def test_thickness_applies_only_to_the_sheet(capsys):
    rc = main(["run", "--Pe", "1", "--thickness", "0.1"])
    assert rc == 2 and "--thickness applies only to --model sheet" in capsys.readouterr().err


@pytest.mark.integration
def test_sweep_model_sheet_stores_the_front(tmp_path, capsys):
    store = tmp_path / "sheet.h5"
    rc = main(["sweep", "--model", "sheet", "--thickness", "0.02,0.1", "--Pe", "1", "--order", "1",
               "--store", str(store), "--json", "--quiet"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    rows = json.loads(out)
    assert sorted(row["thickness"] for row in rows) == [0.02, 0.1]
    table = nc.sweep_table(store)
    np.testing.assert_array_equal(table["thickness"], [0.02, 0.1])
    points = nc.load_sweep(store, results=True)
    for row in points:
        assert row["result"].front.J_mid == row["J_mid_over_Je"]
    rc = main(["sweep", "--model", "sheet", "--Pe", "1", "--store", str(tmp_path / "x.h5")])
    assert rc == 2 and "--thickness" in capsys.readouterr().err
