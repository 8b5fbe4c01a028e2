"""The 3D sheet (ngcrack.SheetProblem, ngcrack.models.sheet): its law reduces to the plane laws,
its extruded mesh is the strip's times the layers, its J* along the front adds up to the thickness
mean, and a thin sheet is the plane-stress strip."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import ngcrack as nc
from ngcrack.cli.main import main
from ngcrack.fem.mesh import extrude_mesh, layer_levels
from ngcrack.models import sheet
from ngcrack.physics.jintegral import front_weight_integral
from ngcrack.physics.law import SolidLaw, plane_law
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
    plane, solid = plane_law(nu), SolidLaw(poisson_ratio=nu)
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
    plane, solid = plane_law(nu, "strain"), SolidLaw(poisson_ratio=nu)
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
def test_the_sheets_tip_patch_is_the_strips():
    """SheetDiscretization.tip_patch reaches the extruded strip mesh (it was ignored: the sheet's
    plane() switched the patch off): by default the circle of TIP_PATCH h for a zone where
    l_ss > h, none without a zone or at Pe >= 1, none with "off", a given radius as given."""
    from ngcrack.inputs.discretization import TIP_PATCH
    from ngcrack.models.strip import mesh_arguments

    def arcs(problem, **kwargs):
        return mesh_arguments(problem, nc.SheetDiscretization(**kwargs).plane())["arcs"]

    slow_zone = nc.SheetProblem(peclet=0.3, thickness=0.002, cohesive_length=1e-2, zone="impermeable")
    radii = nc.SheetDiscretization().jintegral_radii
    assert arcs(slow_zone) == (TIP_PATCH, *radii)
    assert arcs(slow_zone, tip_patch="off") == radii
    assert arcs(slow_zone, tip_patch=0.2) == (0.2, *radii)
    assert arcs(nc.SheetProblem(peclet=0.3, thickness=0.002)) == radii
    assert arcs(nc.SheetProblem(peclet=10.0, thickness=0.002, cohesive_length=1e-2, zone="impermeable")) == radii
    with pytest.raises(ValueError, match="tip_patch"):
        nc.SheetDiscretization(tip_patch=0.5)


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
    r = solved(THIN, ORDER2, keep_solution=False, snapshot=False)  # as estimate_error solves it: shared
    strip = solved(THIN.plane_stress_strip()).J_over_Je
    strain = solved(THIN.plane_strain_strip()).J_over_Je
    assert abs(r.J_over_Je - strip) < 1e-3
    assert abs(r.J_over_Je - strain) > 10 * abs(r.J_over_Je - strip)
    assert r.J_spread < 1e-4 and [f.split(":")[0] for f in r.flags] == ["free_face_unresolved"]


@pytest.mark.verification
def test_local_front_values_add_up_to_the_thickness_mean(solved):
    """The hats b_k on the layer levels are a partition of unity, so sum_k J*(z_k) int b_k dx3
    over t/2 is the thickness mean: an identity of the weights and of the q b' term."""
    r = solved(THIN, ORDER2, keep_solution=False, snapshot=False)  # as estimate_error solves it: shared
    front = r.front
    weights = np.array([front_weight_integral(front.layers, k) for k in range(len(front.layers))])
    assert weights.sum() == pytest.approx(front.layers[-1], rel=1e-14)
    assert float(weights @ front.J_over_Je) / front.layers[-1] == pytest.approx(r.J_over_Je, rel=2e-4)
    # J* is largest at the mid-plane and falls toward the free face (the 3D constraint)
    assert front.J_mid == front.J_over_Je.max() and front.J_surface < r.J_over_Je < front.J_mid


THIN10 = nc.SheetProblem(peclet=10.0, thickness=0.02)
"""t/h = 0.02, t/l_ss = 0.2: the K_I(x3) window [0.1, 1] t/2 lies 24-240 innermost elements from
the front (at Pe = 1 the default grading stops at 4.7e-4 h: no window below t/2, unresolved)."""


@pytest.mark.unit
def test_sheet_opening_fit_settings_are_the_strips():
    """K_I(x3) is fitted as the strip's KI_opening_norm: the same clearance, asymptotic limit,
    windows, bar and unresolved threshold.  Both read them from ngcrack.physics.tipwindows (the
    sheet keeps no copy; the strip's fits use the same objects)."""
    from ngcrack.analysis import tipfits
    from ngcrack.physics import tipwindows

    assert sheet.tipwindows is tipwindows and tipfits.fit_windows_for is tipwindows.fit_windows_for
    for name in ("MESH_CLEARANCE", "ASYMPTOTIC_LIMIT", "UNRESOLVED_ABOVE", "ZONE_CLEARANCE", "WINDOW", "SHIFT",
                 "SPREAD_FACTOR"):
        assert getattr(tipfits, name) is getattr(tipwindows, name), name
    assert not [n for n in dir(sheet) if n.startswith("KI_") and n != "KI_THICKNESS_LIMIT"]  # no copies


@pytest.mark.verification
def test_front_stress_intensity_from_the_opening_is_the_local_J(solved):
    """K_I(z_k) from the opening with the drained plane-strain E' = 2/(1-nu) of the interior
    near the front: K_I^2/E' is the local J*(z_k) (measured at order 2/3: 4.2e-3, 3.1e-3, 1.7e-3
    at z/(t/2) = 0, 0.23, 0.56; 9e-4 at the mid-plane at order 3/4), each level with its bar;
    the free face (the corner singularity) is unresolved: NaN, None in JSON, never a number."""
    from ngcrack.physics.law import e_tilde, k_elastic

    r = solved(THIN10, ORDER2, keep_solution=False, snapshot=False)
    front = r.front
    interior = front.x3 < 0.6
    assert front.KI_resolved[interior].all() and not front.KI_resolved[-1]
    assert np.isnan(front.KI_over_Ke[~front.KI_resolved]).all()
    assert front.KI_at(-1) == (None, None) and r.summary()["KI_surface_over_Ke"] is None
    K = front.KI_over_Ke[interior] * k_elastic("stress")  # K_I / (G eps sqrt h)
    assert (front.KI_error[interior] / front.KI_over_Ke[interior] < 1e-2).all()
    local = K ** 2 / e_tilde(NU, "strain") / 4.0  # J*/J_e, J_e = 4 G eps^2 h (3.4)
    np.testing.assert_allclose(local, front.J_over_Je[interior], rtol=5e-3)
    # with the plane-stress E~ it would be 6 % off: the interior is locally plane strain
    assert abs(K[0] ** 2 / e_tilde(NU, "stress") / 4.0 / front.J_mid - 1) > 5e-2
    summary = r.summary()
    assert summary["KI_mid_over_Ke"] == front.KI_over_Ke[0]
    assert summary["KI_mid_over_Ke_error"] == front.KI_error[0]


@pytest.mark.verification
def test_thin_sheet_KI_is_uniform_and_the_plane_stress_strips(solved):
    """A thin sheet's K_I(x3) is uniform over the interior (within 1 %; measured 0.3 % between
    the mid-plane and z = 0.56 t/2) and it is the plane-stress strip's K from the opening, once
    both carry the same energy: K_I(x3) sqrt(E~_stress/E'_strain) (the plane-stress K of the same
    J*) against the strip's KI_opening_norm, apart only by the mid-plane's excess of J*(0) over the
    mean (the 3D constraint, 2.3 % in J*, 1.1 % in K: measured 1.1 %, within the bars)."""
    from ngcrack.analysis.tipfits import fit_tip_parameters
    from ngcrack.physics.law import e_tilde, k_elastic

    r = solved(THIN10, ORDER2, keep_solution=False, snapshot=False)
    front = r.front
    interior = front.x3 < 0.6
    K = front.KI_over_Ke[interior]
    assert K.max() / K.min() - 1 < 1e-2
    strip = fit_tip_parameters(solved(THIN10.plane_stress_strip())).KI_opening
    assert strip.resolved
    equivalent = K[0] * k_elastic("stress") * np.sqrt(e_tilde(NU, "stress") / e_tilde(NU, "strain"))
    excess = np.sqrt(front.J_mid / r.J_over_Je)  # the mid-plane's constraint, from the local J*
    bar = strip.error + front.KI_error[0] * k_elastic("stress")
    assert abs(equivalent / excess - strip.value) < 2 * bar + 2e-3 * strip.value


@pytest.mark.verification
def test_impermeable_zone_on_a_thin_sheet_is_the_plane_stress_strips(solved):
    """The impermeable zone (5.10) on the ligament plane of a thin sheet (t/h = 0.02, Pe = 10,
    l_c/h = 1e-2): the thickness mean of J*_tip(z_k) from the opening is the plane-stress strip's
    J*_tip with the same zone within 1e-3 (measured 9.7e-5 at order 2/3, 5.2e-4 at 3/4:
    benchmarks/results/sheet_zone.csv) and the domain integral with the zone terms agrees with it;
    J*_tip falls from the mid-plane to the face; K_I(x3) needs r >= 10 l_c > t/2: unresolved."""
    zoned = nc.SheetProblem(peclet=10.0, thickness=0.02, cohesive_length=1e-2, zone="impermeable")
    assert zoned.plane_stress_strip() == nc.StripProblem(peclet=10.0, cohesive_length=1e-2, zone="impermeable")
    r = solved(zoned, ORDER2, keep_solution=False, snapshot=False)
    strip = solved(nc.StripProblem(peclet=10.0, cohesive_length=1e-2, zone="impermeable"),
                   keep_solution=False, snapshot=False)
    assert abs(r.J_over_Je - strip.J_over_Je) < 1e-3
    assert r.J_domain_over_Je == pytest.approx(r.J_over_Je, rel=1e-3) and not r.flags
    assert r.front.J_mid > r.J_over_Je > r.front.J_surface
    assert r.delta_tip_norm is not None and r.delta_tip_norm > 0
    assert not r.front.KI_resolved.any()


@pytest.mark.integration
@pytest.mark.parametrize("zone, faces", [("impermeable", "not-immersed"), ("permeable", "immersed")])
def test_run_model_sheet_with_a_zone(capsys, zone, faces):
    # the CLI takes the zone on the sheet; the opening's keys as the strip's (order 1/2 here: the
    # thin limit within 1e-3 at the default 3/4 is benchmarks/results/sheet_zone.csv's)
    rc = main(["run", "--model", "sheet", "--thickness", "0.02", "--Pe", "10", "--lc", "1e-2", "--zone",
               zone, "--faces", faces, "--order", "1", "--json", "--quiet"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    obj = json.loads(out)
    assert obj["zone"] == zone and obj["lc"] == 1e-2
    assert (obj["newton_iterations"] > 0) == (zone == "permeable")  # the permeable zone is nonlinear
    assert obj["g"] == pytest.approx(obj["delta_tip_norm"] / 2, rel=1e-15) and obj["g"] > 0
    assert obj["J_mid_over_Je"] > obj["J_over_Je"] > obj["J_surface_over_Je"]
    strip = nc.solve(nc.StripProblem(peclet=10.0, cohesive_length=1e-2, zone=zone, faces=faces),
                     keep_solution=False, snapshot=False)
    assert abs(obj["J_over_Je"] - strip.J_over_Je) < 1e-2  # order 1/2


THIN_REFERENCE = 0.6992951
"""J*/J_e of THIN at order 4/5 (benchmarks/results/sheet_convergence.csv; order 3/4 is 8e-6 from it)."""


@pytest.mark.verification
def test_error_estimate_covers_the_true_error(solved, monkeypatch):
    """``--error-estimate`` on the sheet: one more order; its bar (3x the change) covers the error
    of order 1/2 against the order-4/5 reference."""
    import ngcrack.api
    from ngcrack.studies.convergence import estimate_error

    monkeypatch.setattr(ngcrack.api, "solve", solved)  # the order-2 solve is shared with the tests above
    order1 = nc.SheetDiscretization(order=1)
    result = solved(THIN, order1)
    bar, other = estimate_error(THIN, order1, result)
    assert other.discretization.order == 2
    assert abs(result.J_over_Je - THIN_REFERENCE) <= bar < 1e-2


@pytest.mark.verification
@pytest.mark.parametrize("thickness", [0.02, 1.0])
def test_slow_limit_holds_for_every_thickness(solved, thickness):
    """At Pe = 1e-3 (the range's slow end) the gel is drained everywhere: J*/J_e within 1e-3 of
    1/(2(1 - nu)) for a thin and a thick sheet (the slow limit does not depend on t; measured
    0.659170 at t/h = 1, order 2/3; 92k dofs, about 10 s each on the idle machine)."""
    r = solved(nc.SheetProblem(peclet=1e-3, thickness=thickness), nc.SheetDiscretization(order=2))
    assert abs(r.J_over_Je - closed_form("J_slow", NU, "stress")) < 1e-3


# -- command line and files ---------------------------------------------------------------------------
SHEET_KEYS = {"J_over_Je", "J_mid_over_Je", "J_surface_over_Je", "thickness", "t_over_lss", "ndof", "wall_s",
              "KI_mid_over_Ke", "KI_mid_over_Ke_error", "KI_surface_over_Ke", "KI_surface_over_Ke_error"}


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
    # the free face: the local value is not converged (null, flagged); the surface band has no bar
    # from one solve: null too, never a bare number
    assert obj["J_surface_over_Je"] is None and "free_face_unresolved" in obj["flag_codes"]
    assert obj["J_surface_layer_over_Je"] is None and obj["J_surface_layer_error"] is None
    assert obj["surface_layer_fraction"] == sheet.SURFACE_BAND
    back = nc.load_result(out_file)
    assert obj["J_mid_over_Je"] > obj["J_over_Je"] > back.front.J_band > 0 and np.isnan(back.front.J_band_error)
    assert back.problem == THIN and back.front is not None
    assert back.front.J_mid == obj["J_mid_over_Je"] and back.J_over_Je == obj["J_over_Je"]
    np.testing.assert_array_equal(back.front.layers, sheet.sheet_levels(THIN, back.discretization))
    # K_I(x3) in /front, NaN where unresolved; JSON None with its error None, never a bare number
    np.testing.assert_array_equal(back.front.KI_resolved, np.isfinite(back.front.KI_over_Ke))
    assert back.front.KI_error.shape == back.front.layers.shape
    for where in ("mid", "surface"):
        assert (obj[f"KI_{where}_over_Ke"] is None) == (obj[f"KI_{where}_over_Ke_error"] is None)


@pytest.mark.integration
@pytest.mark.parametrize("argv, message", [
    (["--Pe", "1"], "--thickness"),
    (["--Pe", "1", "--thickness", "0.02", "--condition", "strain"], "--condition"),
    (["--Pe", "1", "--thickness", "0.02", "--zone", "impermeable"], "needs a cohesive_length"),
    (["--Pe", "1e6", "--thickness", "0.02", "--lc", "1e-3"], "--Pe = 1000000.0 is outside the allowed range"),
    (["--Pe", "1", "--thickness", "20"], "thickness"),
    (["--Pe", "1", "--thickness", "0.02", "--memory-limit", "0.001"], "would need about"),
])
def test_run_model_sheet_refusals(refused, argv, message):
    refused(["run", "--model", "sheet", *argv, "--json", "--quiet"], message)


@pytest.mark.unit
def test_surface_band_has_its_kink_on_a_level():
    """The surface band's inner edge (1 - SURFACE_BAND) t/2 is a layer level (the weight is smooth
    inside every element), its weight integrates to SURFACE_BAND t/4, and the thickness mean and
    the other levels are the layering of layer_levels otherwise."""
    for problem in (THIN, nc.SheetProblem(peclet=4000.0, thickness=0.05)):
        half = problem.thickness / 2
        levels = sheet.sheet_levels(problem, nc.SheetDiscretization())
        assert np.isclose(levels, (1 - sheet.SURFACE_BAND) * half, rtol=1e-14, atol=0).sum() == 1
        assert np.all(np.diff(levels) > 0) and levels[0] == 0 and levels[-1] == half
    assert sheet.surface_band(np.array([0.60, 0.61, 0.605])) == pytest.approx(0.605)
    from ngcrack.result import band_resolved

    assert band_resolved(0.6, 0.029) and not band_resolved(0.6, 0.031)
    assert not band_resolved(0.6, float("nan"))


@pytest.mark.integration
def test_run_model_sheet_error_estimate_gives_the_surface_band_its_bar(capsys):
    """--error-estimate: the surface band (the mean over the outer 10 % of t/2) with 3 times its
    change to the richer solve as its bar (order 1/2 here: 0.6066 against 0.6092 at order 2/3 and
    0.6131 at 3/4, measured; the bar covers the order-3/4 value); the free face's local J* stays
    null."""
    rc = main(["run", "--model", "sheet", "--thickness", "0.02", "--Pe", "1", "--order", "1", "--error-estimate",
               "--json", "--quiet", "--no-tip-fields"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    obj = json.loads(out)
    band, bar = obj["J_surface_layer_over_Je"], obj["J_surface_layer_error"]
    assert obj["J_surface_over_Je"] is None and band is not None and 0 < bar < 5e-2 * band
    assert abs(band - 0.6131) < bar  # order 3/4, tests' measurement (docs/guide/sheet.md)
    assert "given instead" in " ".join(obj["flags"])


@pytest.mark.integration
def test_run_model_sheet_records_the_options_given(capsys):
    """--order given: the choice for --tol is not used and the JSON says so (tol_overridden,
    tol_used, tol_choice); the orders in one notation, mu/u, in the progress line and the refusal."""
    rc = main(["run", "--model", "sheet", "--thickness", "0.02", "--Pe", "1", "--order", "1", "--surface-layer",
               "0.25", "--json", "--no-tip-fields"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    obj = json.loads(out)
    assert obj["tol_overridden"] == ["--order", "--surface-layer"] and obj["tol_used"] is False
    assert obj["tol_choice"]["source"] == "given" and "--order" in obj["tol_choice"]["note"]
    assert obj["tol"] == 1e-3  # the sheet's default accuracy
    assert "order 1/2 (mu/u)" in err and obj["orders"] == "1/2 (mu/u)"
    rc = main(["run", "--model", "sheet", "--thickness", "0.02", "--Pe", "1", "--order", "1", "--memory-limit",
               "0.001", "--json", "--quiet"])
    assert rc == 2 and "order 1/2 (mu/u)" in capsys.readouterr().err


@pytest.mark.unit
def test_sheet_choice_is_the_cheapest_measured_one_that_fits():
    """Where the table holds the case, the choice is a measured row meeting tol with its safety
    factor, of fewest dofs; where no row holds, the default; a refusal where nothing fits."""
    from ngcrack.models.sheet_choice import SAFETY, row_error, sheet_choice, table_rows

    thick = nc.SheetProblem(peclet=1e4, thickness=1.0)  # t/l_ss = 1e4: the default needs 11.4 GiB
    choice = sheet_choice(thick, 1e-3, limit_gib=10.0)
    assert choice.source == "table" and choice.memory_gib <= 10.0
    assert SAFETY * max(abs(choice.measured_error), choice.inplane_error) <= 1e-3
    assert choice.band[0] <= 1e4 <= choice.band[1]
    holding = [r for r in table_rows() if r["t_over_lss_low"] <= 1e4 <= r["t_over_lss_high"]
               and SAFETY * row_error(r, thick.peclet) <= 1e-3]
    assert choice.variant in {r["variant"] for r in holding}
    assert {"measured_error", "inplane_error"} <= set(choice.summary())
    outside = sheet_choice(nc.SheetProblem(peclet=1e5, thickness=1.0), 1e-3, limit_gib=1e9)  # t/l_ss = 1e5
    assert outside.source == "default" and "outside the bands" in outside.note
    with pytest.raises(MemoryError, match=r"would need about .* GiB .* against the limit 0.001 GiB"):
        sheet_choice(thick, 1e-3, limit_gib=1e-3)


@pytest.mark.unit
def test_sheet_choice_holds_a_row_only_where_its_plane_is_accurate_at_the_problems_pe():
    """The in-plane error grows with Pe whatever t/l_ss: a row holds at a Pe only where its plane's
    in-plane error there (the 2D proxies, sheet_inplane_table.csv) is within tol / SAFETY too, so the
    same t/l_ss can be served at a low Pe and not at a high one."""
    from ngcrack.models.sheet_choice import inplane_error, row_error, row_plane, table_rows

    assert row_plane({}) == "sheet default" and row_plane({"maxh": 1.0, "tip_maxh": 0.1}) == "sheet coarse plane"
    assert row_plane({"order": 2}) == "sheet order 2"
    assert row_plane({"inner_radius": 0.1, "maxh": 1.0, "tip_maxh": 0.1}) == "inner lever"
    assert row_plane({"inner_radius": 0.1, "maxh": 1.0, "tip_maxh": 0.1, "inner_from": 0.1}) == "thick lever"
    assert row_plane({"inner_radius": 0.1, "maxh": 0.5, "tip_maxh": 0.1, "inner_from": 0.1}) == "fine lever"
    assert row_plane({"inner_radius": 0.1, "maxh": 1.0}) == "other"  # a plane no proxy measured
    assert row_plane({"maxh": 1.0}) == "other"
    assert inplane_error("other", 1e3) == max(inplane_error("sheet default", 1e3),
                                              inplane_error("sheet coarse plane", 1e3))
    assert inplane_error("sheet default", 1e4) > 3 * inplane_error("sheet default", 1.0)
    assert inplane_error("sheet default", 30.0) == max(inplane_error("sheet default", 10.0),
                                                       inplane_error("sheet default", 100.0))
    assert inplane_error("sheet default", 1e7) == inplane_error("sheet default", 1e5)  # beyond: the nearest
    row = next(r for r in table_rows() if r["settings"] == {} or r["variant"] == "5 layers")
    assert row_error(row, 1e5) >= inplane_error(row_plane(row["settings"]), 1e5)
    assert row_error(row, 1e5) >= abs(row["error"])
    with pytest.raises(ValueError, match="plane = 'nowhere'"):
        inplane_error("nowhere", 1.0)


@pytest.mark.integration
def test_thickness_applies_only_to_the_sheet(refused):
    refused(["run", "--Pe", "1", "--thickness", "0.1"], "--thickness applies only to --model sheet")


@pytest.mark.integration
def test_sweep_model_sheet_stores_the_front(tmp_path, capsys, refused):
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
    refused(["sweep", "--model", "sheet", "--Pe", "1", "--store", tmp_path / "x.h5"], "--thickness")


@pytest.mark.integration
def test_sheet_sweep_on_a_dask_cluster_equals_the_direct_solve(tmp_path, solved):
    """3D sweeps are where users outgrow one machine: the dask path takes sheets too."""
    distributed = pytest.importorskip(
        "distributed", reason="dask.distributed is not installed (pip install 'ngcrack[dask]')")
    order1 = nc.SheetDiscretization(order=1)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        report = nc.sweep(nc.grid("sheet", thickness=0.02, Pe=1.0), store=tmp_path / "d.h5",
                          discretization=order1, scheduler=cluster.scheduler_address)
    assert report.computed == 1 and report.failed == 0
    direct = solved(THIN, order1)
    (row,) = report.rows
    assert row["J_over_Je"] == pytest.approx(direct.J_over_Je, rel=1e-12)
    assert row["J_mid_over_Je"] == pytest.approx(direct.front.J_mid, rel=1e-12)


# -- toughness with a sheet thickness -----------------------------------------------------------------
EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


@pytest.mark.unit
def test_sheet_map_ships_and_interpolates():
    """The shipped map (benchmarks/sheet_map.py -> ngcrack/io/data/sheet_map.csv, with its far end
    benchmarks/sheet_scale.py -> ngcrack/io/data/sheet_scale.csv): f grows with t/l_ss from plane
    stress (0) toward plane strain (1), below it at t/l_ss = 1e4 by more than its bar (0.981 and
    0.994 at t/h = 0.1, bars 0.0012: 1 - f ~ (t/l_ss)^-1/2), held beyond with 1 within its bar, and
    every value carries its source."""
    from ngcrack.io.tables import sheet_fraction

    table = sheet_fraction()
    for faces in ("immersed", "not-immersed"):
        small, _, source = table(faces, 1e-3, 0.1)
        assert abs(small) < 0.05 and "plane stress" in source
        values = [table(faces, x, 0.1)[0] for x in (1.0, 10.0, 100.0, 1e3, 1e4)]
        assert values[0] < values[1] < values[2] < values[3] < values[4]
        assert values[4] < 1.0 and 1.0 - values[4] < 0.03
        assert 0 < table(faces, 1e4, 0.1)[1] < 1.0 - values[4]  # the far end's own bar does not reach 1
        far, error, source = table(faces, 1e6, 0.1)
        assert "held" in source and far == values[4] and abs(far - 1) <= error < 0.1
        assert table(faces, 10.0, 0.1)[2] == "map"
        # at a measured point the table returns the measurement
        for fc, t, x, f in table.rows:
            if fc == faces:
                assert table(faces, x, t)[0] == pytest.approx(f, abs=1e-12)


@pytest.mark.integration
def test_toughness_with_a_thickness(tmp_path):
    from ngcrack.studies.toughness import SHEET_KEYS, Measurement, intrinsic_toughness
    from ngcrack.studies.units import Experiment, Material, Specimen, load_material

    material, specimen = load_material(EXAMPLES / "gel_sheet.toml")
    assert specimen.thickness == pytest.approx(1e-3)
    experiment = Experiment(material, specimen)
    rows = intrinsic_toughness(experiment, [Measurement(1e-11, 0.05), Measurement(1e-5, 0.05)])
    for row in rows:
        assert set(SHEET_KEYS) <= set(row)
        lo, hi = sorted((row["Lambda"], row["Lambda_sheet"]))
        assert row["toughness_sheet"] == pytest.approx(row["J_e"] * row["Lambda_sheet"])
        assert row["toughness_sheet_error"] >= 0
    slow, fast = rows
    assert slow["t_over_lss"] < 1e-2 and abs(slow["toughness_sheet"] / slow["toughness"] - 1) < 1e-2
    assert fast["t_over_lss"] > 100 and fast["toughness_sheet"] < fast["toughness"]  # toward plane strain
    other = Experiment(Material(shear_modulus=1e4, poisson_ratio=0.05, diffusivity=1e-11),
                       Specimen(half_width=0.01, thickness=1e-3))
    (marked,) = intrinsic_toughness(other, [Measurement(1e-6, 0.05)])
    assert marked["toughness_sheet"] is None and "computed for nu in [0.1, 0.45]" in marked["sheet_source"]
    with pytest.raises(ValueError, match="thickness"):
        Specimen(half_width=0.01, thickness=0.0)


@pytest.mark.integration
def test_toughness_cli_adds_the_sheet_columns(tmp_path, capsys):
    out = tmp_path / "gamma.csv"
    rc = main(["toughness", "--data", str(EXAMPLES / "measurements.csv"), "--material",
               str(EXAMPLES / "gel_sheet.toml"), "--output", str(out)])
    text, err = capsys.readouterr()
    assert rc == 0, err
    assert "the 3D sheet, t = 0.001 m" in text and "Gamma_3D" in text
    header = out.read_text().splitlines()[0].split(",")
    assert {"t_over_lss", "Lambda_sheet", "toughness_sheet", "toughness_sheet_error", "sheet_source"} <= set(header)
