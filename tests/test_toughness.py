"""Section 6.3 in physical units: units, the shipped Lambda tables, ``ngcrack toughness`` and
``ngcrack predict`` (round trips through the forward model), and their bad-input errors."""

from __future__ import annotations

import json
import math
from importlib import resources

import numpy as np
import pytest

import ngcrack as nc
from ngcrack.cli.main import main
from ngcrack.io.tables import ACCURACY as ACCURACIES
from ngcrack.io.tables import lambda_table, zone_table
from ngcrack.studies.toughness import Measurement, ToughnessTable, intrinsic_toughness, predict
from ngcrack.studies.units import Experiment, Material, Specimen, load_material, parse_quantity

ACCURACY = ACCURACIES["stress"]
G, NU, D, H = 1e4, 0.2414, 1e-11, 1e-2  # the README's gel: 10 kPa, 1e-11 m^2/s, h = 10 mm
GEL = f"""shear_modulus = "10 kPa"
poisson_ratio = {NU}
diffusivity = "1e-11 m^2/s"
half_width = "10 mm"
"""


def _experiment(condition="stress"):
    return Experiment(Material(shear_modulus=G, poisson_ratio=NU, diffusivity=D), Specimen(half_width=H),
                      condition)


def _direct(peclet, faces="immersed", **kw):
    return nc.solve(nc.StripProblem(peclet=peclet, poisson_ratio=kw.pop("nu", NU), faces=faces, **kw),
                    keep_solution=False, snapshot=False)


@pytest.fixture(scope="module")
def gel(tmp_path_factory):
    path = tmp_path_factory.mktemp("gel") / "gel.toml"
    path.write_text(GEL)
    return path


# -- units ---------------------------------------------------------------------------------
@pytest.mark.unit
def test_parse_quantity_units():
    assert parse_quantity("10 kPa", "pressure") == pytest.approx(1e4)
    assert parse_quantity("1e-11 m^2/s", "diffusivity") == pytest.approx(1e-11)
    assert parse_quantity("3 mm^2/s", "diffusivity") == pytest.approx(3e-6)
    assert parse_quantity("10 mm", "length") == pytest.approx(1e-2)
    assert parse_quantity("0.5 um", "length") == pytest.approx(5e-7)
    assert parse_quantity("2 mm/s", "speed") == pytest.approx(2e-3)
    assert parse_quantity("5 J/m^2", "energy_per_area") == 5.0
    assert parse_quantity(2.5, "pressure") == 2.5  # a bare number is SI
    assert parse_quantity("5 %", "dimensionless") == pytest.approx(0.05)
    with pytest.raises(ValueError, match="shear_modulus.*unit 'kpa' is not a unit of pressure"):
        parse_quantity("10 kpa", "pressure", name="shear_modulus")
    with pytest.raises(ValueError, match="half_width.*not a number with a unit"):
        parse_quantity("ten mm", "length", name="half_width")


@pytest.mark.integration
def test_load_material_and_conversions(gel, tmp_path):
    material, specimen = load_material(gel)
    assert (material.shear_modulus, material.poisson_ratio, specimen.half_width) == (G, NU, H)
    e = Experiment(material, specimen)
    assert e.peclet(1e-6) == pytest.approx(1e3)  # Pe = adot h / D
    assert e.diffusion_length(1e-6) == pytest.approx(1e-5)  # l_ss = D / adot
    assert e.applied_J(0.05) == pytest.approx(4 * G * 0.05 ** 2 * H)  # J_e = 4 G eps^2 h
    assert e.strain_for(e.applied_J(0.05)) == pytest.approx(0.05)
    bad = tmp_path / "bad.toml"
    bad.write_text(GEL.replace("10 mm", "10 furlongs"))
    with pytest.raises(ValueError, match="half_width.*'furlongs'"):
        load_material(bad)
    bad.write_text(GEL.replace("shear_modulus", "shear"))
    with pytest.raises(ValueError, match="unknown key 'shear'"):
        load_material(bad)


@pytest.mark.unit
def test_diffusivity_from_mobility():
    m = Material(shear_modulus=G, poisson_ratio=0.25, mobility=2e10, molecular_volume=1e-28)
    base = G * 2e10 * 1e-56
    assert m.effective_diffusivity("stress") == pytest.approx(base / 0.5)  # (2.14)
    assert m.effective_diffusivity("strain") == pytest.approx(2 * 0.75 / 0.5 * base)
    with pytest.raises(ValueError, match="diffusivity"):
        Material(shear_modulus=G, poisson_ratio=0.25)


# -- tables ----------------------------------------------------------------------------------
@pytest.mark.integration
def test_table_ships_as_package_data():
    assert resources.files("ngcrack.io.data").joinpath("lambda_stress.npz").is_file()
    t = lambda_table("stress")
    assert t.pe_range == (1e-3, 1e7) and set(t.values) == {"immersed", "not-immersed"}
    assert max(np.nanmax(s) for s in t.spread.values()) < 1e-4
    # beyond the grid the closed-form limits hold, and the grid ends agree with them
    assert float(t("immersed", 1e-5, 0.3)) == pytest.approx(1 / (2 * 0.7))
    assert float(t("not-immersed", 1e9, 0.3)) == pytest.approx(2 * 1.3 / 3)
    assert float(t("immersed", 1e-3, 0.3)) == pytest.approx(1 / (2 * 0.7), rel=2e-4)
    strain = lambda_table("strain")  # plane strain: both limits 1/(2(1-nu))
    assert resources.files("ngcrack.io.data").joinpath("lambda_strain.npz").is_file()
    assert float(strain("not-immersed", 1e-3, 0.3)) == pytest.approx(1 / 1.4, rel=2e-4)
    assert float(strain("immersed", 1e7, 0.3)) == pytest.approx(1 / 1.4, rel=5e-4)  # 2.4e-4 off


@pytest.mark.verification
@pytest.mark.parametrize("faces, peclet, nu", [("immersed", 10 ** 2.875, 0.2), ("not-immersed", 10 ** 0.125, 0.3)])
def test_table_accuracy_off_grid(faces, peclet, nu):
    """Interpolated against a direct solve at a point between the grid nodes in Pe and nu."""
    direct = _direct(peclet, faces, nu=nu).J_over_Je
    assert float(lambda_table("stress")(faces, peclet, nu)) == pytest.approx(direct, rel=ACCURACY)


# -- round trips -----------------------------------------------------------------------------
SPEEDS = (2.3e-6, 7.7e-5, 4.1e-3)  # m/s: Pe = 2.3e3, 7.7e4, 4.1e6, all off the grid


@pytest.fixture(scope="module")
def direct_lambda():
    e = _experiment()
    return [_direct(e.peclet(v)).J_over_Je for v in SPEEDS]


def _measurements(path, speeds, strains, openings=None):
    lines = ["crack_speed,applied_strain" + (",tip_opening" if openings else "")]
    for i, (v, s) in enumerate(zip(speeds, strains)):
        lines.append(f"{v!r},{s!r}" + (f",{openings[i]!r}" if openings else ""))
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.integration
@pytest.mark.parametrize("gamma", [lambda v: 2.0, lambda v: 0.5 * (v / 1e-6) ** 0.15],
                         ids=["constant", "speed-dependent"])
def test_round_trip_without_zone(gamma, direct_lambda, gel, tmp_path, capsys):
    """Strains from the forward model for a known Gamma_ss(adot) give Gamma_ss back within 1 %."""
    e = _experiment()
    strains = [e.strain_for(gamma(v) / lam) for v, lam in zip(SPEEDS, direct_lambda)]
    data = _measurements(tmp_path / "m.csv", SPEEDS, strains)
    out_csv, plot = tmp_path / "out.csv", tmp_path / "out.png"
    rc = main(["toughness", "--data", str(data), "--material", str(gel), "--json",
               "--output", str(out_csv), "--plot", str(plot)])
    out, err = capsys.readouterr()
    assert rc == 0, err
    rows = json.loads(out)
    assert len(rows) == 3 and {"peclet", "Lambda", "J_e", "toughness"} <= set(rows[0])
    for row, v, lam in zip(rows, SPEEDS, direct_lambda):
        assert row["peclet"] == pytest.approx(v * H / D)
        assert row["Lambda"] == pytest.approx(lam, rel=ACCURACY)  # the table's Lambda, the direct solve's
        assert row["toughness"] == pytest.approx(gamma(v), rel=1e-2)
        assert row["toughness"] == pytest.approx(gamma(v), rel=ACCURACY)
        assert row["J_e"] > row["toughness"]  # poroelastic toughening
    assert out_csv.read_text().startswith("crack_speed,applied_strain") and plot.stat().st_size > 1000
    # and back: predict gives the strains the measurements used
    table = ToughnessTable(SPEEDS, [gamma(v) for v in SPEEDS])
    for row, strain in zip(predict(e, table, SPEEDS), strains):
        assert row["applied_strain"] == pytest.approx(strain, rel=ACCURACY)


@pytest.mark.verification
def test_round_trip_with_zone_outside_the_tables():
    """(6.7), (6.8) by direct solves (Pe = 10 lies below the zone table): an opening from
    the forward model with a permeable zone gives back l_c/h and Gamma_ss = k delta_f^2/2
    within 1 %."""
    e = _experiment()
    speed, strain, lc = 1e-8, 1e-3, 1e-2  # Pe = 10
    forward = nc.solve(nc.StripProblem(peclet=e.peclet(speed), applied_strain=strain, cohesive_length=lc),
                       keep_solution=False, snapshot=False)
    gamma = forward.J_over_Je * e.applied_J(strain)
    opening = forward.delta_tip_norm * H * strain
    (row,) = intrinsic_toughness(e, [Measurement(speed, strain, opening)])
    assert row["source"] == "solve (6.7)"
    assert row["lc_over_h"] == pytest.approx(lc, rel=1e-2)
    assert row["toughness"] == pytest.approx(gamma, rel=1e-2)
    assert row["toughness"] < row["J_e"] * row["Lambda_no_zone"] * 1.2


LC = 2e-5  # l_c/h of the zone round trips: l_c = 0.2 um in the 10 mm strip, between table nodes


@pytest.fixture(scope="module")
def zone_gel(tmp_path_factory):
    path = tmp_path_factory.mktemp("zone_gel") / "gel.toml"
    path.write_text(GEL + 'cohesive_length = "0.2 um"\n')
    return path


@pytest.mark.integration
@pytest.mark.parametrize("faces", ["immersed", "not-immersed"])
@pytest.mark.parametrize("gamma", [lambda v: 0.8, lambda v: 0.4 * (v / 1e-6) ** 0.1],
                         ids=["constant", "speed-dependent"])
def test_round_trip_with_zone(faces, gamma, gel, zone_gel, tmp_path, capsys):
    """Section 6.3 with the cohesive zone, through the zone tables: for a known Gamma_ss(adot)
    ``predict`` gives the strains; the forward model (direct solves) at those strains gives
    J*_tip and delta_f; ``toughness`` gives Gamma_ss back within 1 % from the strains (material
    with l_c) and from the openings (l_c/h by (6.7), Gamma_ss by (6.8))."""
    from ngcrack.io.tables import ZONE_ACCURACY

    acc = ZONE_ACCURACY[faces]
    e = Experiment(Material(shear_modulus=G, poisson_ratio=NU, diffusivity=D, cohesive_length=LC * H),
                   Specimen(half_width=H))
    predicted = predict(e, ToughnessTable(SPEEDS, [gamma(v) for v in SPEEDS]), SPEEDS, faces=faces)
    assert [r["source"] for r in predicted] == ["table"] * 3
    strains = [r["applied_strain"] for r in predicted]
    forward = [_direct(e.peclet(v), faces, applied_strain=s, cohesive_length=LC) for v, s in zip(SPEEDS, strains)]
    truth = [f.J_over_Je * e.applied_J(s) for f, s in zip(forward, strains)]  # J*_tip = Gamma_ss
    for t, v in zip(truth, SPEEDS):  # predict's strains hold J*_tip at Gamma_ss to the table's accuracy
        assert t == pytest.approx(gamma(v), rel=acc)
    for r, f in zip(predicted, forward):  # g of (6.7), from the table, against the direct solves
        assert r["g"] == pytest.approx(f.g, rel=acc)
    openings = [f.delta_tip_norm * H * s for f, s in zip(forward, strains)]
    # from openings the table's error in g is amplified by 1/(d ln g/d ln l_c) (l_c from (6.7),
    # Gamma_ss = G delta_f^2/(2 l_c)); the slope, from the table, is 0.5 for small zones
    table = zone_table(faces)
    slopes = [np.log(table(e.peclet(v), s, LC * 1.01)[1] / table(e.peclet(v), s, LC / 1.01)[1])
              / np.log(1.01 ** 2) for v, s in zip(SPEEDS, strains)]
    for material, data, tols in (
            (zone_gel, _measurements(tmp_path / "m.csv", SPEEDS, strains), [acc] * 3),
            (gel, _measurements(tmp_path / "o.csv", SPEEDS, strains, openings),
             [acc * (1 + 1 / k) for k in slopes])):
        rc = main(["toughness", "--data", str(data), "--material", str(material), "--faces", faces,
                   "--json"])
        out, err = capsys.readouterr()
        assert rc == 0, err
        rows = json.loads(out)
        for row, t, tol, f in zip(rows, truth, tols, forward):
            # g = delta_f/(2 h eps_inf) (6.7): measured (from the openings) or the table's
            assert row["g"] == pytest.approx(f.g, rel=1e-6 if material is gel else acc)
            assert row["source"] in ("table", "table (6.7)")
            assert row["toughness"] == pytest.approx(t, rel=1e-2)
            assert row["toughness"] == pytest.approx(t, rel=tol)
            assert row["lc_over_h"] == pytest.approx(LC, rel=tol)


@pytest.mark.unit
def test_predict_stability():
    """Constant Gamma_ss: not immersed J* grows with speed (unstable, Fig. 6); immersed it
    falls past its peak (stable); a toughness rising fast enough with speed stabilises."""
    e = _experiment()
    unstable = predict(e, ToughnessTable(constant=1.0), [1e-9], faces="not-immersed")[0]
    assert unstable["stability"] == "unstable" and unstable["dlnJ_dlnv"] > 0
    stable = predict(e, ToughnessTable(constant=1.0), [1e-6], faces="immersed")[0]  # Pe = 1e3
    assert stable["stability"] == "stable" and stable["dlnJ_dlnv"] < 0
    rising = ToughnessTable([1e-10, 1e-8], [1.0, 2.0])
    assert predict(e, rising, [1e-9], faces="not-immersed")[0]["stability"] == "stable"
    row = predict(e, ToughnessTable(constant=1.0), [1e-9])[0]
    assert row["J_e"] == pytest.approx(1.0 / row["Lambda"])
    assert row["applied_strain"] == pytest.approx(math.sqrt(row["J_e"] / (4 * G * H)))


@pytest.mark.integration
def test_predict_cli(gel, capsys):
    rc = main(["predict", "--toughness", "2 J/m^2", "--material", str(gel),
               "--speeds", "0.001 mm/s,1 mm/s,10 mm/s", "--json"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    rows = json.loads(out)
    assert [r["peclet"] for r in rows] == pytest.approx([1e3, 1e6, 1e7])
    for r in rows:  # J_e = Gamma_ss / Lambda with Lambda of a direct solve, eps = sqrt(J_e/(4 G h))
        lam = _direct(r["peclet"]).J_over_Je
        assert r["toughness"] == 2.0 and r["g"] is None
        assert r["J_e"] == pytest.approx(2.0 / lam, rel=ACCURACY)
        assert r["applied_strain"] == pytest.approx(math.sqrt(2.0 / lam / (4 * G * H)), rel=ACCURACY)


# -- bad input -------------------------------------------------------------------------------
@pytest.mark.integration
@pytest.mark.parametrize("content, message", [
    ("speed,applied_strain\n1e-6,0.01\n", "missing column 'crack_speed'"),
    ("crack_speed,applied_strain\n1e-6,0.01\n-1e-6,0.01\n", "row 2 (line 3), column crack_speed"),
    ("crack_speed,applied_strain\n1e-6,0.2\n", "row 1 (line 2), column applied_strain: 0.2 exceeds 0.1"),
    ("crack_speed,applied_strain\n1 mm/hour,0.01\n", "row 1 (line 2), column crack_speed.*'mm/hour'"),
    ("crack_speed,applied_strain\n1e-6,\n", "row 1 (line 2), column applied_strain: empty"),
    ("crack_speed,applied_strain,tip_opening\n1e-6,0.01,-3 um\n", "column tip_opening"),
])
def test_toughness_bad_input(content, message, gel, tmp_path, refused):
    data = tmp_path / "m.csv"
    data.write_text(content)
    line = refused(["toughness", "--data", data, "--material", gel])
    assert __import__("re").search(message.replace("(", r"\(").replace(")", r"\)"), line), line


@pytest.mark.integration
def test_bad_material_and_toughness(gel, tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(GEL.replace('"10 kPa"', '"10 kPascal"'))
    data = _measurements(tmp_path / "m.csv", [1e-6], [0.01])
    assert main(["toughness", "--data", str(data), "--material", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "shear_modulus" in err and "kPascal" in err and err.count("\n") == 1
    assert main(["predict", "--toughness", "2 J/cm^2", "--material", str(gel), "--speeds", "1e-6"]) == 2
    assert "--toughness" in capsys.readouterr().err
    assert main(["predict", "--toughness", "2", "--material", str(gel), "--speeds", "1e-6,-1"]) == 2
    assert "--speeds item 2" in capsys.readouterr().err
    assert main(["toughness", "--data", str(tmp_path / "missing.csv"), "--material", str(gel)]) == 2
    assert "cannot be read" in capsys.readouterr().err


@pytest.mark.verification
@pytest.mark.slow
def test_predict_with_zone_round_trip():
    """With the material's cohesive length, predict iterates eps_inf until J*_tip = Gamma_ss:
    the strain of a forward solve comes back (Fig. 15a, b)."""
    speed, strain, lc = 1e-8, 1e-3, 1e-2  # Pe = 10
    e = Experiment(Material(shear_modulus=G, poisson_ratio=NU, diffusivity=D, cohesive_length=lc * H),
                   Specimen(half_width=H))
    forward = nc.solve(nc.StripProblem(peclet=e.peclet(speed), applied_strain=strain, cohesive_length=lc),
                       keep_solution=False, snapshot=False)
    gamma = forward.J_over_Je * e.applied_J(strain)
    (row,) = predict(e, ToughnessTable(constant=gamma), [speed])
    assert row["applied_strain"] == pytest.approx(strain, rel=1e-3)
    assert row["g"] == pytest.approx(forward.g, rel=1e-3)
    # constant Gamma_ss: stable iff J* falls with speed at this strain; the slope from two
    # solves of our own, a factor 2 in speed apart, decides (Lambda rises with Pe here)
    lam = [nc.solve(nc.StripProblem(peclet=e.peclet(v), applied_strain=row["applied_strain"],
                                    cohesive_length=lc), keep_solution=False, snapshot=False).J_over_Je
           for v in (speed / 2 ** 0.5, speed * 2 ** 0.5)]
    slope = math.log(lam[1] / lam[0]) / math.log(2.0)
    assert row["dlnJ_dlnv"] == pytest.approx(slope, rel=0.1)
    assert row["stability"] == ("unstable" if slope > 1e-3 else "stable" if slope < -1e-3 else "neutral")
