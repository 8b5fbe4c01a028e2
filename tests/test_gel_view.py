"""The finite-strain gel strip deformed (ngcrack.plotting.gel_fields): the VTK file of its fields on the
deformed mesh (read back with the small reader of test_vtk), the picture of the opened tip, and
``ngcrack run --law gel --vtk/--plot``."""

from __future__ import annotations

import json

import numpy as np
import pytest

import ngcrack as nc
from ngcrack.cli.main import main
from ngcrack.fem.sampling import locate_points
from ngcrack.models.gel_strip import GelDiscretization, GelStripProblem, solve_gel_strip
from ngcrack.physics.gel import GelLaw
from ngcrack.plotting.gel_fields import GEL_VTK_FIELDS, export_gel_vtk, plot_gel_tip, sample_gel_tip
from test_vtk import read_vtu

pytestmark = pytest.mark.integration

LAM = 1.3
CHEAP = ["--order", "2", "--tip-levels", "2"]


@pytest.fixture(scope="module")
def gel():
    """lam = 1.3, Pe = 1, plane stress, immersed, sharp tip: order 2, two tip levels (1 s of CPU)."""
    problem = GelStripProblem(law=GelLaw(N_Omega=1e-3, chi=0.2), stretch=LAM, peclet=1.0)
    return solve_gel_strip(problem, GelDiscretization(order=2, tip_levels=2), keep_solution=True)


@pytest.fixture(scope="module")
def files(gel, tmp_path_factory):
    """The VTK file on the deformed mesh and the same fields on the reference mesh."""
    folder = tmp_path_factory.mktemp("gelvtk")
    return (read_vtu(export_gel_vtk(gel, folder / "deformed")),
            read_vtu(export_gel_vtk(gel, folder / "reference.vtu", deformed=False)))


def test_the_file_holds_the_named_fields_on_the_points_moved_by_u(gel, files):
    """The points are X + u(X): X the reference file's points, u the solution evaluated there (to
    roundoff: u is continuous, so the element the point is found in does not matter)."""
    deformed, reference = files
    for name in GEL_VTK_FIELDS:
        assert name in deformed, name
    X, x, u = reference["Points"], deformed["Points"], deformed["u"]
    assert u.shape == (len(x), 3) and np.all(u[:, 2] == 0.0) and np.all(x[:, 2] == 0.0)
    np.testing.assert_array_equal(u, reference["u"])
    mesh, gfu = gel.solution["mesh"], gel.solution["gfu"]
    pts = locate_points(mesh, X[:, 0], X[:, 1])
    for a in range(2):
        np.testing.assert_allclose(x[:, a] - X[:, a], np.asarray(gfu.components[a](pts)).ravel(), rtol=0, atol=1e-10)
    top = np.isclose(X[:, 1], 1.0)
    np.testing.assert_allclose(x[top, 1], LAM, atol=1e-12)  # the grip: x2 = lam h
    face = (X[:, 0] < -1e-2) & (X[:, 0] > -0.5) & np.isclose(X[:, 1], 0.0)
    assert face.sum() > 5 and np.all(x[face, 1] > 0.01)  # the crack faces have opened


def test_the_fields_are_the_material_values(files):
    """On the deformed mesh NGSolve differentiates in x; the file's values equal the reference
    mesh's at the same material points (measured 8e-13 relative); the ends are the closed-form far
    fields: ahead the undrained pure shear (det Fs = 1, mu_n = lam^-2 - 1, lam3 = 1/lam,
    sigma22 = lam^2 - lam^-2, sigma11 = 1 - lam^-2, W~ = (lam^2 + lam^-2 - 2)/2), behind the
    unloaded drained gel (all zero, lam3 = 1)."""
    deformed, reference = files
    for name in GEL_VTK_FIELDS[1:]:
        a, b = deformed[name], reference[name]
        finite = np.isfinite(b)
        assert finite.mean() > 0.999, name
        np.testing.assert_allclose(a[finite], b[finite], rtol=1e-9, atol=1e-9, err_msg=name)
    X = reference["Points"]
    right, left = np.isclose(X[:, 0], X[:, 0].max()), np.isclose(X[:, 0], X[:, 0].min())
    far = {"mu": LAM ** -2 - 1, "c": 0.0, "lam3": 1 / LAM, "sigma11": 1 - LAM ** -2, "sigma22": LAM ** 2 - LAM ** -2,
           "sigma12": 0.0, "energy": 0.5 * (LAM ** 2 + LAM ** -2 - 2)}
    for name, value in far.items():
        np.testing.assert_allclose(deformed[name][right], value, atol=1e-8, err_msg=name)
        np.testing.assert_allclose(deformed[name][left], 1.0 if name == "lam3" else 0.0, atol=1e-8, err_msg=name)


def test_export_vtk_sends_a_gel_result_to_the_gel_writer(gel, tmp_path):
    with pytest.raises(FileNotFoundError, match="the folder .*sub does not exist"):
        nc.export_vtk(gel, tmp_path / "sub" / "gel")
    fields = read_vtu(nc.export_vtk(gel, tmp_path / "gel"))
    assert set(GEL_VTK_FIELDS) <= set(fields)


def test_the_tip_picture(gel, tmp_path):
    """The sampled faces open behind the tip (x2 = u2 > 0, growing away from the tip), the picture
    has one panel per field titled in words and is written as a PNG."""
    data = sample_gel_tip(gel, ("c", "sigma22"), window=0.5, n=41)
    np.testing.assert_allclose(data["x1"], data["X1"] + sample_gel_tip(gel, ("u1",), n=41)["u1"], atol=1e-14)
    behind = data["face_X1"] < -1e-3
    assert np.all(data["face_x2"][behind] > 0) and np.all(np.diff(data["face_x2"]) <= 1e-12)
    fig = plot_gel_tip(gel, n=41)
    titles = [ax.get_title() for ax in fig.axes if ax.get_title()]
    assert titles == ["solvent concentration change", "true opening stress"]
    assert "stretch" in fig.get_suptitle() and "Pe = 1" in fig.get_suptitle() and "plane stress" in fig.get_suptitle()
    fig.savefig(tmp_path / "tip.png", dpi=60)
    assert (tmp_path / "tip.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError, match="window = 2"):
        plot_gel_tip(gel, window=2.0)
    with pytest.raises(ValueError, match="unknown field 'T'"):
        plot_gel_tip(gel, ("T",))
    with pytest.raises(ValueError, match="plot_gel_tip"):
        nc.plot_tip_fields(gel)


def test_the_tip_picture_with_a_material(gel):
    from ngcrack.studies.units import Experiment, Material, Specimen

    material = Experiment(Material(shear_modulus=2e4, poisson_ratio=0.2414, diffusivity=1e-10),
                          Specimen(half_width=5e-3))
    fig = plot_gel_tip(gel, ("sigma22",), n=31, material=material)
    labels = [ax.get_xlabel() for ax in fig.axes]
    assert "$x_1$ (mm)" in labels and "kPa" in " ".join(ax.get_xlabel() for ax in fig.axes)


def test_a_result_without_its_solution_is_refused(gel):
    problem = GelStripProblem(law=GelLaw(N_Omega=1e-3, chi=0.2), stretch=LAM, peclet=1.0)
    bare = type("Bare", (), {"problem": problem, "solution": None})()
    with pytest.raises(ValueError, match="keep_solution=True"):
        plot_gel_tip(bare)


def test_cli_run_law_gel_writes_vtk_and_plot(tmp_path, capsys):
    """lam = 1.1 (one load step: the run makes four solves, the error bar's and the linear strip's)."""
    vtk, png = tmp_path / "gel", tmp_path / "tip.png"
    assert main(["run", "--law", "gel", "--stretch", "1.1", "--Pe", "1", *CHEAP, "--vtk", str(vtk),
                 "--plot", str(png), "--json", "-q"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["vtk"] == str(vtk) + ".vtu" and out["plot"] == str(png)
    assert set(GEL_VTK_FIELDS) <= set(read_vtu(tmp_path / "gel.vtu"))
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("option, name", [("--vtk", "x"), ("--plot", "x.png")])
def test_cli_gel_refuses_a_missing_folder(option, name, tmp_path, refused):
    """One line, exit 2, before the solve, naming the option and the folder; no folder is made."""
    missing = tmp_path / "no" / "such"
    refused(["run", "--law", "gel", "--stretch", "1.3", "--Pe", "1", *CHEAP, option, missing / name, "-q"],
            option, str(missing), "does not exist")
    assert not (tmp_path / "no").exists()


def test_a_notched_tip(tmp_path):
    """With a rounded notch (r_n = 0.02 h) the grid follows the notch's face: every material point of
    the picture lies in the mesh (found), the face is drawn where the notch is (X2 = r_n behind,
    the round end down to the root), and the file is written."""
    from ngcrack.plotting.gel_fields import face_height

    problem = GelStripProblem(law=GelLaw(N_Omega=1e-3, chi=0.2), stretch=LAM, peclet=1.0, notch_radius=0.02)
    notched = solve_gel_strip(problem, GelDiscretization(order=2), keep_solution=True)
    data = sample_gel_tip(notched, ("c",), n=41, material_lines=0.1)
    assert np.all(np.isfinite(data["x1"])) and np.all(np.isfinite(data["c"]))
    assert len(data["face_X1"]) == 401  # every face point found
    np.testing.assert_allclose(data["face_X2"], face_height(data["face_X1"], 0.02))
    assert data["face_X2"][0] == 0.02 and data["face_X2"][-1] == 0.0
    assert all(np.all(np.isfinite(x1)) for x1, _ in data["lines"]) and len(data["lines"]) > 10
    fields = read_vtu(export_gel_vtk(notched, tmp_path / "notch"))
    assert set(GEL_VTK_FIELDS) <= set(fields)
