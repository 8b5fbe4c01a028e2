"""Toughness from real data: units people use, plausibility warnings for bare SI numbers, the
measured 3D diffusivity, every bad row at once, and the error bars of Gamma_ss (checked against a
Monte Carlo estimate), on the shipped polyacrylamide example (examples/paam_*)."""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path

import numpy as np
import pytest

from ngcrack.cli.main import main
from ngcrack.cli.toughness import read_measurements
from ngcrack.io.tables import ACCURACY
from ngcrack.studies.theory import LinearTheory
from ngcrack.studies.toughness import BadRows, Measurement, intrinsic_toughness, invert_row
from ngcrack.studies.units import (
    Experiment,
    Material,
    Specimen,
    UnitWarning,
    load_material,
    parse_quantity,
    plausibility,
)

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
G, NU, H = 2e4, 0.2414, 5e-3


def _gel(**kw):
    return Experiment(Material(shear_modulus=G, poisson_ratio=NU, **(kw or {"diffusivity": 1.3e-10})),
                      Specimen(half_width=H))


# -- units and plausibility ----------------------------------------------------------------------
@pytest.mark.unit
@pytest.mark.parametrize("text, si", [("6 mm/min", 1e-4), ("50 um/s", 5e-5), ("50 µm/s", 5e-5),
                                      ("50 μm/s", 5e-5), ("3 mm/h", 3e-3 / 3600), ("1.2 m/min", 0.02)])
def test_speed_units(text, si):
    assert parse_quantity(text, "speed") == pytest.approx(si, rel=1e-12)


@pytest.mark.unit
@pytest.mark.parametrize("value, kind, hint", [
    (5.0, "speed", "mm/s"),            # 5 m/s: a tearing gel runs at mm/s
    (2e-5, "diffusivity", "mm^2/s"),   # 2e-5 m^2/s: 2e-5 mm^2/s = 2e-11 m^2/s is a gel's
    (20.0, "diffusivity", "um^2/s"),
    (0.5, "pressure", "kPa"),          # 0.5 Pa: 0.5 kPa is a soft gel
    (5e8, "pressure", None),           # 500 MPa: no unit makes it a gel's
    (5.0, "length", "mm"),             # h = 5 m: 5 mm
    (3.9, "small_length", "um"),       # a tip opening of 3.9 m: 3.9 um
])
def test_plausibility_names_the_likely_unit(value, kind, hint):
    text = plausibility(value, kind, name="x")
    assert text is not None and "implausible for a gel" in text and "bare number is SI" in text
    if hint is None:
        assert "check its unit" in text
    else:
        assert f"'{value:g} {hint}'" in text, text


@pytest.mark.unit
@pytest.mark.parametrize("value, kind", [(0.05, "speed"), (1e-6, "speed"), (1e-10, "diffusivity"),
                                         (2e4, "pressure"), (5e-3, "length"), (1e-7, "small_length"),
                                         (4e-6, "small_length")])
def test_plausible_values_pass(value, kind):
    assert plausibility(value, kind) is None


@pytest.mark.integration
def test_material_file_warns_for_bare_implausible_numbers(tmp_path):
    path = tmp_path / "gel.toml"
    path.write_text("shear_modulus = 0.5\npoisson_ratio = 0.2414\ndiffusivity_3d = 2e-10\nhalf_width = 5\n")
    with pytest.warns(UnitWarning) as caught:
        load_material(path)
    texts = [str(w.message) for w in caught]
    assert any("shear_modulus" in t and "'0.5 kPa'" in t for t in texts), texts
    assert any("half_width" in t and "'5 mm'" in t for t in texts), texts
    assert not any("diffusivity_3d" in t for t in texts)  # 2e-10 m^2/s is a gel's
    path.write_text('shear_modulus = "20 Pa"\npoisson_ratio = 0.2414\ndiffusivity = 2e-10\nhalf_width = "5 mm"\n')
    with warnings.catch_warnings():
        warnings.simplefilter("error", UnitWarning)
        load_material(path)  # a number with a unit is taken as written: no warning


@pytest.mark.integration
def test_cli_warns_for_a_bare_speed_in_the_wrong_unit(tmp_path, capsys):
    data = tmp_path / "m.csv"
    data.write_text("crack_speed,applied_strain\n6,0.06\n6,0.07\n")
    assert main(["toughness", "--data", str(data), "--material", str(EXAMPLES / "paam_sheet.toml"), "--json"]) == 0
    captured = capsys.readouterr()
    json.loads(captured.out)
    (line,) = captured.err.splitlines()
    assert line.startswith("ngcrack: warning: ") and "row 1 (line 2) (and 1 more rows)" in line
    assert "crack_speed = 6 is read as 6 m/s" in line and "'6 mm/s'" in line


# -- h and D -------------------------------------------------------------------------------------
@pytest.mark.unit
def test_measured_3d_diffusivity_is_converted():
    """diffusivity_3d is D*; plane stress takes D*_s = D*/(2(1-nu)) (2.14 and its plane-strain form),
    the same D*_s the mobility gives."""
    d3 = 2e-10
    gel = Material(shear_modulus=G, poisson_ratio=NU, diffusivity_3d=d3)
    assert gel.effective_diffusivity("stress") == pytest.approx(d3 / (2 * (1 - NU)), rel=1e-14)
    assert gel.effective_diffusivity("strain") == d3
    base = d3 * (1 - 2 * NU) / (2 * (1 - NU))  # G M0 Omega^2 of the same gel
    by_mobility = Material(shear_modulus=G, poisson_ratio=NU, mobility=base / G, molecular_volume=1.0)
    for condition in ("stress", "strain"):
        assert by_mobility.effective_diffusivity(condition) == pytest.approx(
            gel.effective_diffusivity(condition), rel=1e-14)
    with pytest.raises(ValueError, match="not diffusivity and diffusivity_3d"):
        Material(shear_modulus=G, poisson_ratio=NU, diffusivity=1e-10, diffusivity_3d=d3)


@pytest.mark.integration
def test_h_is_named_as_half_the_clamp_height(tmp_path, capsys):
    path = tmp_path / "gel.toml"
    path.write_text('shear_modulus = "20 kPa"\npoisson_ratio = 0.2414\ndiffusivity_3d = "2e-10 m^2/s"\n')
    with pytest.raises(ValueError, match="half the height between the clamps"):
        load_material(path)
    path.write_text(path.read_text() + 'half_width = "-5 mm"\n')
    with pytest.raises(ValueError, match="half the height between the clamps"):
        load_material(path)
    assert main(["toughness", "--help"]) == 0
    assert "HALF the height between the clamps" in " ".join(capsys.readouterr().out.split())
    assert "half the height between the clamps" in (EXAMPLES / "paam_sheet.toml").read_text().replace(
        "HALF", "half")


# -- every bad row at once -----------------------------------------------------------------------
@pytest.mark.integration
def test_every_bad_row_is_reported(tmp_path, capsys):
    data = tmp_path / "m.csv"
    data.write_text("crack_speed,applied_strain,strain_error\n"
                    "6 mm/min,0.06,0.002\n"      # good
                    "6 furlongs/s,0.06,\n"       # unit
                    "6 mm/min,0.15,\n"           # beyond the linear theory
                    "6 mm/min,,\n"               # empty
                    "6 mm/min,0.07,-0.001\n"     # negative error
                    "0 mm/min,0.07,\n")          # zero speed
    assert main(["toughness", "--data", str(data), "--material", str(EXAMPLES / "paam_sheet.toml")]) == 2
    out, err = capsys.readouterr()
    lines = err.splitlines()
    assert out == "" and len(lines) == 5 and all(x.startswith("ngcrack: error: ") for x in lines)
    for n, what in ((2, "crack_speed"), (3, "applied_strain: 0.15 exceeds 0.1"),
                    (4, "applied_strain: empty"), (5, "strain_error"), (6, "crack_speed")):
        assert any(f"row {n} (line {n + 1}), column {what}" in x for x in lines), (n, lines)
    assert "the finite-strain gel law takes strains up to" in err and "law = \"gel\"" in err


@pytest.mark.unit
def test_bad_rows_in_python_are_all_listed():
    ms = [Measurement(1e-4, 0.06), Measurement(-1e-4, 0.06), Measurement(1e-4, 0.2), Measurement(1e-4, 0.05)]
    with pytest.raises(BadRows) as info:
        intrinsic_toughness(_gel(), ms)
    assert len(info.value.problems) == 2
    assert info.value.problems[0].startswith("row 2, column crack_speed")
    assert "row 3, column applied_strain" in info.value.problems[1] and "finite-strain" in info.value.problems[1]


# -- error bars ----------------------------------------------------------------------------------
@pytest.mark.verification
def test_error_propagation_matches_monte_carlo():
    """sigma_Gamma of the first-order propagation through Gamma = J_e(eps) Lambda(Pe(adot)) against
    the spread of Gamma over 4000 draws of (adot, eps) from their normal errors: equal to the
    sampling error of a standard deviation (1/sqrt(2N) = 1.1 %) plus the curvature of Gamma in eps
    ((sigma/eps)^2 = 1e-3), well inside 4 %; again at Pe = 2, where Lambda rises fastest and the
    speed's 10 % error dominates (5 %: the curvature of ln Lambda in ln Pe adds ~1e-2 there); and
    against the closed form 2 sigma_eps/eps for the strain alone (Lambda does not depend on eps)."""
    experiment = _gel()
    theory = LinearTheory(poisson_ratio=NU)
    m = Measurement(crack_speed=3e-5, applied_strain=0.06, speed_error=0.6e-5, strain_error=0.002)
    (row,) = intrinsic_toughness(experiment, [m])
    rng = np.random.default_rng(1)
    speeds = rng.normal(m.crack_speed, m.speed_error, 4000)
    strains = rng.normal(m.applied_strain, m.strain_error, 4000)
    pe = experiment.peclet(speeds)
    gammas = 4 * G * strains ** 2 * H * theory.no_zone(pe)[0]
    assert row["toughness_error_measurement"] == pytest.approx(np.std(gammas), rel=0.04)
    (strain_only,) = intrinsic_toughness(experiment, [Measurement(3e-5, 0.06, strain_error=0.002)])
    assert strain_only["toughness_error_measurement"] / strain_only["toughness"] == pytest.approx(
        2 * 0.002 / 0.06, rel=1e-4)
    # the speed alone: d ln Lambda/d ln Pe of the table times sigma_v/v
    (speed_only,) = intrinsic_toughness(experiment, [Measurement(3e-5, 0.06, speed_error=0.6e-5)])
    pe0 = experiment.peclet(3e-5)
    lam = theory.no_zone(np.array([pe0 * 0.999, pe0 * 1.001]))[0]
    slope = math.log(lam[1] / lam[0]) / math.log(1.001 / 0.999)
    assert speed_only["toughness_error_measurement"] / speed_only["toughness"] == pytest.approx(
        abs(slope) * 0.2, rel=1e-3)
    # where Lambda rises fastest (Pe = 2, immersed faces), the speed's error alone against Monte Carlo
    slow = Measurement(crack_speed=experiment.speed(2.0), applied_strain=0.06,
                       speed_error=0.1 * experiment.speed(2.0), strain_error=1e-5)
    (row_slow,) = intrinsic_toughness(experiment, [slow])
    speeds = rng.normal(slow.crack_speed, slow.speed_error, 4000)
    strains = rng.normal(slow.applied_strain, slow.strain_error, 4000)
    gammas = 4 * G * strains ** 2 * H * theory.no_zone(experiment.peclet(speeds))[0]
    assert row_slow["toughness_error_measurement"] > 10 * row_slow["toughness"] * 2 * 1e-5 / 0.06  # the speed's part
    assert row_slow["toughness_error_measurement"] == pytest.approx(np.std(gammas), rel=0.05)
    # the table's accuracy, in quadrature
    assert row["toughness_error_table"] == pytest.approx(ACCURACY["stress"] * row["toughness"], rel=1e-12)
    assert row["toughness_error"] == pytest.approx(math.hypot(row["toughness_error_table"],
                                                              row["toughness_error_measurement"]), rel=1e-12)


@pytest.mark.verification
def test_error_propagation_with_a_tip_opening_matches_finite_differences():
    """With an opening, Gamma = G delta_f^2/(2 l_c) with l_c from (6.7): the propagated error of the
    opening against Gamma's change over +-1 % of the opening by invert_row itself, and the
    table's part a / (d ln g/d ln l_c) with d ln g/d ln l_c near the small-zone 1/2."""
    from ngcrack.io.tables import ZONE_ACCURACY

    experiment = Experiment(Material(shear_modulus=1e4, poisson_ratio=NU, diffusivity=1e-11),
                            Specimen(half_width=1e-2))
    theory = LinearTheory(poisson_ratio=NU)
    m = Measurement(crack_speed=1e-5, applied_strain=0.04937, tip_opening=3.986e-6, tip_opening_error=0.1e-6)
    (row,) = intrinsic_toughness(experiment, [m])
    assert row["source"] == "table (6.7)"
    up = invert_row(theory, experiment, Measurement(1e-5, 0.04937, tip_opening=3.986e-6 * 1.01))["toughness"]
    down = invert_row(theory, experiment, Measurement(1e-5, 0.04937, tip_opening=3.986e-6 / 1.01))["toughness"]
    slope = math.log(up / down) / (2 * math.log(1.01))
    # Gamma hardly depends on the opening (l_c grows about as delta_f^2): a small slope, of either sign
    assert row["toughness_error_measurement"] == pytest.approx(row["toughness"] * abs(slope) * 0.1 / 3.986,
                                                               rel=1e-3)
    relative = row["toughness_error_table"] / row["toughness"]
    assert 1.5 * ZONE_ACCURACY["immersed"] < relative < 3 * ZONE_ACCURACY["immersed"]


@pytest.mark.integration
def test_paam_example_gives_the_toughness_back_within_its_error_bars(capsys):
    """examples/paam_pure_shear.csv (made by examples/make_measurements.py from Gamma_ss = 2 J/m^2
    (v / 10 mm/min)^0.1, strains moved by -1 to +1 of their strain_error): every row's Gamma_ss
    lies within 2.2 error bars of the toughness it was made from (the largest offset, 1.0 sigma_eps,
    moves Gamma by 2 sigma_eps/eps, a little more than the bar's own share of it plus 4 digits of
    rounding), and the speed in mm/min, the measured 3D D* and h = 5 mm are read as written."""
    args = ["toughness", "--data", str(EXAMPLES / "paam_pure_shear.csv"), "--material",
            str(EXAMPLES / "paam_sheet.toml"), "--json"]
    assert main(args) == 0
    rows = json.loads(capsys.readouterr().out)
    assert len(rows) == 6 and {r["source"] for r in rows} == {"table"}
    D = 2e-10 / (2 * (1 - NU))
    for r in rows:
        speed = r["crack_speed"]
        assert min(abs(speed - v * 1e-3 / 60) for v in (1, 10, 100)) < 1e-15
        assert r["peclet"] == pytest.approx(speed * H / D, rel=1e-12)
        true = 2.0 * (speed / (10e-3 / 60)) ** 0.1
        assert abs(r["toughness"] - true) < 2.2 * r["toughness_error"], r
        assert r["toughness_error_measurement"] > 10 * r["toughness_error_table"]
        assert r["speed_error"] == pytest.approx(0.05 * speed, rel=1e-9) and r["strain_error"] == 0.002
        assert r["toughness_sheet"] is not None  # nu = 0.2414: the 3D sheet's columns too


@pytest.mark.integration
def test_every_bad_row_of_a_toughness_table_is_reported(tmp_path, capsys):
    table = tmp_path / "gamma.csv"
    table.write_text("crack_speed,toughness\n-1,2\n1 mm/s,3\n2 mm/s,-1 J/m^2\n3 mm/s,2 J/furlong\n")
    assert main(["predict", "--toughness", str(table), "--material", str(EXAMPLES / "paam_sheet.toml"),
                 "--speeds", "1e-5"]) == 2
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 3 and all(x.startswith("ngcrack: error: ") for x in lines)
    assert [f"row {n} (line {n + 1})" in x for n, x in zip((1, 3, 4), lines)] == [True] * 3


@pytest.mark.integration
def test_toughness_plot_for_print(tmp_path, capsys):
    """``toughness --plot``: 6.5 in wide at 200 dpi, speeds in the unit the file uses (mm/min),
    error bars on Gamma_ss and J_e, the 3D sheet's series, titles in words."""
    import matplotlib

    matplotlib.use("Agg")
    from ngcrack.plotting.toughness import plot_toughness

    target = tmp_path / "gamma.png"
    assert main(["toughness", "--data", str(EXAMPLES / "paam_pure_shear.csv"), "--material",
                 str(EXAMPLES / "paam_sheet.toml"), "--plot", str(target)]) == 0
    capsys.readouterr()
    header = target.read_bytes()[:24]
    assert int.from_bytes(header[16:20], "big") == round(6.5 * 200)
    experiment = Experiment(*load_material(EXAMPLES / "paam_sheet.toml"))
    _, data = read_measurements(EXAMPLES / "paam_pure_shear.csv")
    rows = intrinsic_toughness(experiment, [m for _, m in data])
    fig = plot_toughness(rows, experiment, faces="immersed", speed_unit="mm/min")
    (ax,) = [a for a in fig.axes if a.get_xlabel()]
    assert ax.get_xlabel() == "crack speed (mm/min)"
    xs = sorted({round(float(x), 9) for line in ax.get_lines() for x in line.get_xdata() if line.get_marker() == "o"})
    assert xs == [1.0, 10.0, 100.0]
    bars = [c for c in ax.collections if c.get_segments()]  # the error bars: vertical and horizontal
    assert len(bars) >= 4
    assert "Intrinsic toughness from pure-shear tests" in fig._suptitle.get_text()
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert len(labels) == 3 and any("3D sheet" in t for t in labels)
    with pytest.raises(ValueError, match="not a unit of speed"):
        plot_toughness(rows, experiment, faces="immersed", speed_unit="furlong/s")
