"""ngcrack.plot_tip_fields: contours of mu, c, sigma22 near the tip (log-r and Cartesian),
with the J* domains drawn, from a live solution or a result file."""

import math

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

import ngcrack as nc
from ngcrack.physics import asymptotics
from ngcrack.plotting.fields import sample_cartesian, sample_polar


@pytest.fixture(scope="module")
def result():
    return nc.solve(nc.StripProblem(peclet=10.0), nc.Discretization(order=3))


@pytest.mark.unit
def test_polar_samples_are_finite_and_physical(result):
    data = sample_polar(result, ("mu", "c", "sigma22"), n_r=30, n_theta=13)
    assert data["r"][0] == pytest.approx(1e-3 * 0.1)  # the tip refinement depth, l_ss = 0.1 h
    assert data["mu"].shape == (13, 30)
    for name in ("mu", "c", "sigma22"):
        assert np.all(np.isfinite(data[name])), name
    # immersed faces: mu = 0 on the crack face (theta = pi), below 0 ahead of the tip
    np.testing.assert_allclose(data["mu"][-1], 0.0, atol=1e-6)
    assert np.all(data["mu"][0] < 0)
    # near the tip sigma22 on the ligament follows the K-field K_I/sqrt(2 pi r) (4.1), K_I from J*
    K = result.KI_over_Ke * 2 * math.sqrt(3)
    r = data["r"]
    near = (r > 3e-4) & (r < 3e-3)
    ratio = data["sigma22"][0, near] * np.sqrt(2 * math.pi * r[near]) / (K * asymptotics.f22(0.0))
    np.testing.assert_allclose(ratio, 1.0, atol=0.1)


@pytest.mark.unit
def test_cartesian_samples_are_symmetric(result):
    data = sample_cartesian(result, ("mu", "u2"), r_max=0.5, n=20)  # even n: no row on x2 = 0
    assert np.all(np.isfinite(data["mu"]))
    np.testing.assert_allclose(data["mu"], data["mu"][::-1], atol=1e-12)  # even in x2
    np.testing.assert_allclose(data["u2"], -data["u2"][::-1], atol=1e-12)  # odd in x2


@pytest.mark.integration
@pytest.mark.parametrize("log_r", [True, False])
def test_plot_tip_fields_draws_fields_and_j_domains(result, log_r, tmp_path):
    fig = nc.plot_tip_fields(result, log_r=log_r, mesh=not log_r, n=40)
    axes = [ax for ax in fig.axes if ax.get_label() != "<colorbar>"]
    assert len(axes) == 3
    assert "J* domains" in fig._suptitle.get_text()
    for ax in axes:
        # one dashed line (log r) or circle (x1, x2) per J* domain
        dashed = [line for line in ax.get_lines() if line.get_linestyle() == "--"]
        assert len(dashed) == len(result.jintegral_radii)
    fig.savefig(tmp_path / "f.png")
    assert (tmp_path / "f.png").stat().st_size > 10000


@pytest.mark.integration
@pytest.mark.parametrize("log_r", [True, False])
def test_plot_tip_fields_for_print(result, log_r):
    """The figure fits a page (6.5 in wide), names the fields in words, marks l_ss = D/adot (dotted,
    at 1/Pe = 0.1 h here), puts contour levels and colour-bar ticks at round values, and with a
    material draws lengths in mm and stresses in Pa."""
    from ngcrack.plotting.fields import FIELD_WORDS
    from ngcrack.studies.units import Experiment, Material, Specimen

    fig = nc.plot_tip_fields(result, log_r=log_r, n=30)
    assert fig.get_size_inches()[0] == pytest.approx(6.5)
    axes = [ax for ax in fig.axes if ax.get_label() != "<colorbar>"]
    assert [ax.get_title() for ax in axes] == [FIELD_WORDS[n] for n in ("mu", "c", "sigma22")]
    for ax in axes:
        dotted = [line for line in ax.get_lines() if line.get_linestyle() == ":"]
        assert len(dotted) == 1 and dotted[0].get_color() == "tab:red"
        x = dotted[0].get_xdata()
        if log_r:
            assert x[0] == pytest.approx(1 / result.problem.peclet)
        else:
            assert max(x) == pytest.approx(1 / result.problem.peclet)
        levels = ax.collections[0].levels if hasattr(ax.collections[0], "levels") else None
        if levels is not None:  # round steps: 1, 2, 2.5 or 5 times a power of ten
            step = float(np.diff(levels).mean())
            mantissa = step / 10 ** math.floor(math.log10(step))
            assert min(abs(mantissa - m) for m in (1, 2, 2.5, 5, 10)) < 1e-6, levels
    assert "l_{ss}" in fig._suptitle.get_text() and "$" not in "".join(ax.get_title() for ax in axes)
    gel = Experiment(Material(shear_modulus=2e4, poisson_ratio=0.2414, diffusivity=1e-10),
                     Specimen(half_width=5e-3))
    physical = nc.plot_tip_fields(result, log_r=log_r, n=30, material=gel)
    first = [ax for ax in physical.axes if ax.get_label() != "<colorbar>"][0]
    assert "(mm)" in first.get_xlabel()
    assert "crack speed 200 nm/s" in physical._suptitle.get_text()  # adot = Pe D/h = 10 * 1e-10/5e-3
    bars = [ax for ax in physical.axes if ax.get_label() == "<colorbar>"]
    assert any("Pa)" in ax.get_xlabel() for ax in bars)


@pytest.mark.integration
def test_plot_from_result_file(result, tmp_path):
    nc.save_result(tmp_path / "r.h5", result)
    again = nc.load_result(tmp_path / "r.h5")
    a = sample_polar(again, ("sigma22",), n_r=8, n_theta=5)
    b = sample_polar(result, ("sigma22",), n_r=8, n_theta=5)
    np.testing.assert_allclose(a["sigma22"], b["sigma22"], rtol=1e-9, atol=1e-9)


@pytest.mark.unit
def test_no_solution_is_an_error(result):
    import dataclasses

    bare = dataclasses.replace(result, solution=None, fields=None)
    with pytest.raises(ValueError, match="neither a live solution"):
        sample_polar(bare, ("mu",))


@pytest.mark.integration
def test_crack_tip_model_fields_and_vtk(tmp_path):
    """The crack-tip model (Appendix B): lengths in l_ss, fields by K_e; sigma22 near the
    tip follows K_I f22/sqrt(2 pi r) with K_I/K_e from J* (4.9)."""
    from ngcrack.plotting.fields import export_vtk
    from test_vtk import read_vtu

    res = nc.solve(nc.TipProblem(), nc.TipDiscretization(order=2, radius=50.0))
    data = sample_polar(res, ("mu", "sigma22"), r_min=1e-2, r_max=0.1, n_r=5, n_theta=3)
    assert np.all(np.isfinite(data["mu"])) and np.all(np.isfinite(data["sigma22"]))
    ratio = data["sigma22"][0] * np.sqrt(2 * math.pi * data["r"]) / res.KI_over_Ke
    np.testing.assert_allclose(ratio, 1.0, atol=0.1)
    fig = nc.plot_tip_fields(res, n=20)
    assert "l_{ss}" in fig.axes[0].get_xlabel()
    fields = read_vtu(export_vtk(res, tmp_path / "tip"))
    assert set(fields) >= {"u", "mu", "sigma22", "J_density"}
    assert np.all(np.isfinite(fields["mu"]))


@pytest.mark.integration
def test_cli_run_plot_writes_the_tip_fields(tmp_path, capsys):
    """``ngcrack run --plot FILE.png`` draws the tip fields of the solution it printed: a PNG of
    the size plot_tip_fields makes (6.5 in by 3.1 in at 150 dpi), named in the JSON as ``plot``."""
    import json

    from ngcrack.cli.main import main

    target = tmp_path / "tip.png"
    assert main(["run", "--Pe", "10", "--order", "2", "--plot", str(target), "--json", "--quiet",
                 "--no-tip-fields"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["plot"] == str(target)
    header = target.read_bytes()[:24]
    assert header[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = int.from_bytes(header[16:20], "big"), int.from_bytes(header[20:24], "big")
    assert (width, height) == (round(6.5 * 150), round(3.1 * 150))


@pytest.mark.integration
def test_cli_run_plot_into_a_missing_folder_is_refused(tmp_path, capsys):
    from ngcrack.cli.main import main

    target = tmp_path / "no" / "tip.png"
    assert main(["run", "--Pe", "10", "--order", "1", "--plot", str(target), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "--plot" in err and "does not exist" in err and not target.parent.exists()
