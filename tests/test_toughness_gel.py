"""``ngcrack toughness`` / ``predict`` with a material file that names the finite-strain gel
(``law = "gel"``): the material file, the rows the gel strip takes and refuses, the three-row
pure-shear example above the linear theory's strain, agreement with the linear theory at small
strain, the slow limit, and predict's round trip."""

from __future__ import annotations

import json
import math

import pytest

from ngcrack.cli.main import main
from ngcrack.inputs.strip import GEL_PECLET, GEL_STRETCH
from ngcrack.physics.gel import BOLTZMANN, GelLaw, j_elastic, slow_limit
from ngcrack.studies.gel_theory import GelTheory, gel_predict, gel_toughness
from ngcrack.studies.theory import MAX_STRAIN
from ngcrack.studies.toughness import Measurement, ToughnessTable
from ngcrack.studies.units import Experiment, load_material

ORDER = 2  # the cheap order of these tests (its error bar from order 1)
G, D3, H = 42.7e3, 1e-9, 1e-3
GEL = f"""law = "gel"
N_Omega = 1e-3
chi = 0.2
shear_modulus = "{G / 1e3} kPa"
diffusivity_3d = "{D3} m^2/s"
half_width = "{H * 1e3} mm"
"""
MEASURED = """law = "gel"
shear_modulus = "42.7 kPa"
poisson_ratio = 0.2414
molecular_volume = 3.0e-29
temperature = "298 K"
diffusivity_3d = "1e-9 m^2/s"
half_width = "1 mm"
"""


@pytest.fixture
def gel(tmp_path):
    path = tmp_path / "gel.toml"
    path.write_text(GEL)
    return path


def _experiment(path):
    return Experiment(*load_material(path))


def _csv(path, text):
    path.write_text(text)
    return path


# -- the material file -----------------------------------------------------------------------
@pytest.mark.unit
def test_gel_named_both_ways(gel, tmp_path):
    """N_Omega and chi give the law and its nu; G, nu and Omega give the gel of that G and nu
    (here the same gel: G = N kT/lam0 = 42.7 kPa for water at 298 K); Pe takes D*_s = D*/(2(1 - nu))."""
    material, specimen = load_material(gel)
    law = material.law
    assert (law.N_Omega, law.chi, law.mu0) == (1e-3, 0.2, 0.0)
    assert material.poisson_ratio == law.nu and specimen.half_width == H
    assert Experiment(material, specimen).D == pytest.approx(D3 / (2 * (1 - law.nu)), rel=1e-12)
    assert Experiment(material, specimen, "strain").D == pytest.approx(D3, rel=1e-12)
    other, _ = load_material(_csv(tmp_path / "measured.toml", MEASURED))
    assert other.law.nu == pytest.approx(0.2414, abs=1e-9) and other.shear_modulus == G
    assert other.law.G * BOLTZMANN * 298 / 3.0e-29 == pytest.approx(G, rel=1e-9)  # G = N kT/lam0 in Pa
    assert other.law.N_Omega == pytest.approx(1e-3, rel=0.01) and other.law.chi == pytest.approx(0.2, abs=0.01)


@pytest.mark.integration
@pytest.mark.parametrize("change, words", [
    (('law = "gel"', 'law = "gell"'), ("law = 'gell'", "'linear', 'gel'")),
    (('law = "gel"\n', ""), ("N_Omega is a key of the finite-strain gel", 'law = "gel"')),
    (("chi = 0.2\n", ""), ("missing key 'chi'",)),
    (("chi = 0.2\n", "chi = 0.2\nmu0 = 0.5\n"), ("no free-swelling solution", "mu0 = 0.5")),
    (("chi = 0.2\n", "chi = 3\n"), ("chi", "[-1, 2]")),
    (("chi = 0.2\n", "chi = 0.2\npoisson_ratio = 0.3\n"), ("poisson_ratio = 0.3 contradicts", "0.24144")),
    (("chi = 0.2\n", "chi = 0.2\ntemperature = \"300 K\"\n"), ("temperature applies",)),
    (("chi = 0.2\n", "chi = 0.2\ncohesive_length = \"1 um\"\n"), ("cohesive_length", "no cohesive zone")),
    (("chi = 0.2\n", "chi = 0.2\nthickness = \"1 mm\"\n"), ("thickness", "linear theory only")),
    (("chi = 0.2\n", "chi = 0.2\ntemperature = \"300 C\"\n"), ("temperature", "'C'")),
])
def test_bad_gel_material(change, words, gel, tmp_path, refused):
    bad = _csv(tmp_path / "bad.toml", GEL.replace(*change))
    data = _csv(tmp_path / "m.csv", "crack_speed,applied_strain\n1 um/s,0.12\n")
    refused(["toughness", "--data", data, "--material", bad], str(bad), *words)
    refused(["predict", "--toughness", "1", "--speeds", "1 um/s", "--material", bad], str(bad), *words)


@pytest.mark.integration
@pytest.mark.parametrize("change, words", [
    (("molecular_volume = 3.0e-29\n", ""), ("missing key 'molecular_volume'",)),
    (("poisson_ratio = 0.2414", "poisson_ratio = 0.24"), ("no gel of this law", "no free-swelling solution")),
])
def test_bad_measured_gel(change, words, tmp_path, refused):
    bad = _csv(tmp_path / "bad.toml", MEASURED.replace(*change))
    data = _csv(tmp_path / "m.csv", "crack_speed,applied_strain\n1 um/s,0.12\n")
    refused(["toughness", "--data", data, "--material", bad], str(bad), *words)


# -- the rows the gel strip takes ------------------------------------------------------------
@pytest.mark.integration
def test_rows_outside_the_gel_range(gel, tmp_path, refused, capsys):
    """Every row outside the strip's range (read where StripProblem checks it) is named with the
    range, before any solve; a tip opening has no zone to fit; --order is the gel's."""
    (lam_low, lam_high), (pe_low, pe_high) = GEL_STRETCH, GEL_PECLET
    experiment = _experiment(gel)
    fast = experiment.speed(2 * pe_high)
    too_far = (lam_high - 1.0) * 1.2
    data = _csv(tmp_path / "m.csv", f"crack_speed,applied_strain\n{fast},0.12\n1 um/s,{too_far}\n")
    assert main(["toughness", "--data", str(data), "--material", str(gel)]) == 2
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 2 and all(x.startswith("ngcrack: error: ") for x in lines)
    assert "row 1 (line 2), column crack_speed" in lines[0] and "m/s for this gel and strip" in lines[0]
    assert f"Pe = adot h/D = {2 * pe_high:.4g} is outside the finite-strain gel strip's range " \
           f"[{pe_low:g}, {pe_high:g}]" in lines[0]
    assert "row 2 (line 3), column applied_strain" in lines[1]
    assert (f"{too_far:g} is outside the finite-strain gel strip's range: strains in ({lam_low - 1:g}, "
            f"{lam_high - 1:g}]") in lines[1]
    opening = _csv(tmp_path / "o.csv", "crack_speed,applied_strain,tip_opening\n1 um/s,0.12,3 um\n")
    refused(["toughness", "--data", opening, "--material", gel], "column tip_opening", "no cohesive zone")
    refused(["toughness", "--data", data, "--material", gel, "--order", "1"], "--order 1", "[2, 8]")
    refused(["predict", "--toughness", "1", "--speeds", str(fast), "--material", gel], "speed 1",
            f"[{pe_low:g}, {pe_high:g}]")


@pytest.mark.integration
def test_linear_material_points_to_the_gel_law(tmp_path, refused):
    """The motivating case with a linear material file: the linear theory takes the first row only,
    and says the gel law takes the others."""
    linear = _csv(tmp_path / "linear.toml", GEL.replace('law = "gel"\nN_Omega = 1e-3\nchi = 0.2\n',
                                                        "poisson_ratio = 0.2414\n"))
    data = _csv(tmp_path / "m.csv", "crack_speed,applied_strain\n1 um/s,0.12\n")
    refused(["toughness", "--data", data, "--material", linear], "0.12 exceeds 0.1",
            f"the finite-strain gel law takes strains up to {GEL_STRETCH[1] - 1:g}", 'law = "gel"')
    refused(["toughness", "--data", data, "--material", linear, "--order", "3"], "--order 3", 'law = "gel"')


# -- the inversion ---------------------------------------------------------------------------
@pytest.mark.integration
def test_three_rows_above_the_linear_strain(gel, tmp_path, capsys):
    """Pure-shear rows at strains 0.10, 0.12 and 0.15 all invert with the gel law: Gamma_ss =
    J*/J_e G h (lam^2 + lam^-2 - 2); the first also with the linear theory (J_e = 4 G eps^2 h), with
    the ratio; the other two carry the linear theory's reason instead."""
    data = _csv(tmp_path / "m.csv", "crack_speed,applied_strain\n0.5 um/s,0.10\n1 um/s,0.12\n2 um/s,0.15\n")
    out_csv = tmp_path / "out.csv"
    rc = main(["toughness", "--data", str(data), "--material", str(gel), "--order", str(ORDER), "--json",
               "--output", str(out_csv)])
    out, err = capsys.readouterr()
    assert rc == 0, err
    rows = json.loads(out)
    experiment = _experiment(gel)
    assert [r["applied_strain"] for r in rows] == [0.10, 0.12, 0.15]
    for r in rows:
        lam = 1.0 + r["applied_strain"]
        assert r["stretch"] == lam and r["peclet"] == pytest.approx(experiment.peclet(r["crack_speed"]))
        assert r["J_e"] == pytest.approx(G * H * j_elastic(lam), rel=1e-12)
        assert r["toughness"] == pytest.approx(r["J_e"] * r["Lambda"], rel=1e-12)
        assert 0 < r["toughness_error"] < 0.01 * r["toughness"] and r["source"] == f"gel solve (order {ORDER})"
    first, *above = rows
    assert first["J_e_linear"] == pytest.approx(4 * G * 0.01 * H, rel=1e-12)
    assert first["toughness_linear"] == pytest.approx(first["J_e_linear"] * first["Lambda_linear"], rel=1e-12)
    assert first["toughness_ratio"] == pytest.approx(first["toughness"] / first["toughness_linear"], rel=1e-12)
    assert first["linear_source"] == "table" and first["toughness_ratio_error"] > 0
    for r in above:
        assert r["toughness_linear"] is None and r["toughness_ratio"] is None
        assert f"the strain {r['applied_strain']:g} exceeds {MAX_STRAIN:g}" in r["linear_source"]
    header, *lines = out_csv.read_text().splitlines()
    assert {"toughness", "toughness_linear", "toughness_ratio", "toughness_ratio_error", "linear_source"} <= \
        set(header.split(",")) and len(lines) == 3


@pytest.mark.integration
def test_speed_error_at_the_end_of_the_range(gel):
    """A row at the top of the strip's Pe range with a speed error: the slope d ln Gamma/d ln adot
    is taken one-sided, inside the range (one solve below it, none above)."""
    experiment = _experiment(gel)
    theory = GelTheory(experiment.material.law, order=ORDER)
    speed = experiment.speed(GEL_PECLET[1]) * (1 - 1e-9)
    m = Measurement(crack_speed=speed, applied_strain=0.2, speed_error=0.05 * speed)
    (row,) = gel_toughness(experiment, [m], theory)
    # order 2 at the row and one Pe below it, order 1 and order 1 with two more tip levels for the bar
    assert theory.solves == 4 and 0 < row["toughness_error_measurement"] < 0.05 * row["toughness"]
    assert all(pe <= GEL_PECLET[1] for pe, _, _, _ in theory.points)


@pytest.mark.verification
def test_small_strain_agrees_with_the_linear_theory(gel):
    """At eps_inf = 1e-3 the gel's Gamma_ss and the linear theory's agree within their error bars
    (they differ by O(eps_inf): J_e by -eps_inf, Lambda by about +0.35 eps_inf at Pe ~ 1)."""
    experiment = _experiment(gel)
    theory = GelTheory(experiment.material.law, order=ORDER)
    (row,) = gel_toughness(experiment, [Measurement(crack_speed=1e-6, applied_strain=1e-3)], theory)
    assert abs(row["toughness"] - row["toughness_linear"]) <= math.hypot(row["toughness_error"],
                                                                        row["toughness_linear_error"])
    assert abs(row["toughness_ratio"] - 1.0) <= row["toughness_ratio_error"]
    assert theory.solves == 3  # order 2 and order 1, and order 1 with two more tip levels (the bar), each once


@pytest.mark.verification
def test_small_strain_agrees_at_order_3(gel):
    """At the default order (bars about 2e-4) the two theories agree within the bars at eps_inf =
    1e-4; at 1e-3 their O(eps_inf) difference, about -0.7 eps_inf, is already three bars
    (docs/notes/toughness.md, benchmarks/results/gel_toughness_small.csv)."""
    experiment = _experiment(gel)
    theory = GelTheory(experiment.material.law, order=3)
    (row,) = gel_toughness(experiment, [Measurement(crack_speed=1e-6, applied_strain=1e-4)], theory)
    assert abs(row["toughness_ratio"] - 1.0) <= row["toughness_ratio_error"]
    assert row["toughness_ratio_error"] < 5e-4


@pytest.mark.verification
@pytest.mark.slow
def test_slow_rows_reach_the_exact_slow_limit(gel):
    """At the strip's smallest Pe, Lambda is the closed-form drained/undrained energy ratio of the
    stretch (exact for any lam), so Gamma_ss = J_e W_drained/W_undrained within the error bar."""
    experiment = _experiment(gel)
    law = experiment.material.law
    theory = GelTheory(law, order=ORDER)
    speed = experiment.speed(GEL_PECLET[0]) * (1 + 1e-9)  # the end of the range, inside it after rounding
    (row,) = gel_toughness(experiment, [Measurement(crack_speed=speed, applied_strain=0.15)], theory)
    exact = row["J_e"] * slow_limit(law, 1.15)
    assert abs(row["toughness"] - exact) <= row["toughness_error"], (row["toughness"], exact)


@pytest.mark.verification
@pytest.mark.slow
def test_predict_gives_the_strain_back(gel):
    """predict with the toughness a row inverted to gives the row's strain back within its error
    bar; the linear theory's strain beside it (its own, below 0.1) is smaller by O(eps)."""
    experiment = _experiment(gel)
    theory = GelTheory(experiment.material.law, order=ORDER)
    m = Measurement(crack_speed=1e-6, applied_strain=0.09)
    (row,) = gel_toughness(experiment, [m], theory)
    (pred,) = gel_predict(experiment, ToughnessTable(constant=row["toughness"]), [m.crack_speed], theory)
    assert abs(pred["applied_strain"] - 0.09) <= pred["applied_strain_error"] + 1e-6 * 0.09
    assert pred["applied_strain_error"] < 0.01 * 0.09
    assert pred["J_e"] == pytest.approx(row["J_e"], rel=2 * pred["J_e_error"] / pred["J_e"])
    assert pred["stability"] in ("stable", "unstable", "neutral") and pred["strain_ratio"] > 1.0
    assert pred["applied_strain_linear"] == pytest.approx(
        math.sqrt(row["toughness"] / (4 * G * H * row["Lambda_linear"])), rel=1e-3)


@pytest.mark.unit
def test_gel_theory_interface():
    law = GelLaw(N_Omega=1e-3, chi=0.2)
    theory = GelTheory(law, order=ORDER)
    assert theory.max_strain == GEL_STRETCH[1] - 1.0 and theory.peclet_range == GEL_PECLET
    assert theory.check(GEL_STRETCH[1] - 1.0) is None and "outside" in theory.check(GEL_STRETCH[1] - 0.99)
    assert theory.check_peclet(GEL_PECLET[0]) is None and theory.check_peclet(GEL_PECLET[1] * 1.01) is not None
    with pytest.raises(ValueError, match="no cohesive zone"):
        theory.zone(1.0, 0.1, 1e-3)
    with pytest.raises(ValueError, match="order"):
        GelTheory(law, order=1)


@pytest.mark.unit
def test_the_guide_states_the_ratio_of_the_two_J_e():
    """docs/guide/toughness.md: the gel's J_e is 0.911 of the linear one at eps_inf = 0.10."""
    from pathlib import Path

    guide = (Path(__file__).parents[1] / "docs" / "guide" / "toughness.md").read_text()
    stated = f"{j_elastic(1.10) / (4 * 0.10 ** 2):.3f} at $\\varepsilon_\\infty$ = 0.10"
    assert stated in guide.replace("\n", " "), stated
