"""The zone tables of ngcrack.io.tables: Lambda(Pe, eps_inf, l_c/h) and the tip opening
delta_f/(h eps_inf) (= 2 g of (6.7); ``g`` below is that stored opening) with the paper's cohesive zone,
their interpolation and inversion, their generation through the sweep engine (ngcrack.studies.tables), and
the shipped tables against direct solves off the grid."""

from __future__ import annotations

from importlib import resources

import numpy as np
import pytest

import ngcrack as nc
from ngcrack.cli.main import main as cli_main
from ngcrack.io.tables import ZONE_ACCURACY, ZONE_GRIDS, ZONE_POISSON_RATIO, ZoneTable, zone_table
from ngcrack.studies.grid import parse_values
from ngcrack.studies.tables import generate_zone


def _synthetic(faces="immersed"):
    """A table of ln Lambda, ln g that are cubic polynomials in the log coordinates (which a
    tensor cubic spline reproduces exactly), with g increasing in l_c."""
    axes = {"Pe": np.logspace(2, 5, 7), "lc": np.logspace(-6, -3, 7)}
    if faces == "immersed":
        axes["strain"] = np.logspace(-4, -1, 4)
    grids = np.meshgrid(*(np.log10(a) for a in axes.values()), indexing="ij")
    x, y = grids[0], grids[1]
    z = grids[2] if len(grids) > 2 else 0.0
    ln_lam = -0.1 * (x - 3) ** 2 + 0.02 * (x - 3) ** 3 - 0.3 * (y + 4) + 0.05 * z * x
    ln_g = 0.5 * np.log(10) * y + 0.01 * x ** 2 - 0.02 * z ** 3
    return ZoneTable(axes, {"J_over_Je": np.exp(ln_lam), "delta_tip_norm": np.exp(ln_g)},
                     faces=faces, condition="stress", poisson_ratio=0.2414)


def _exact(pe, lc, strain=None):
    x, y, z = np.log10(pe), np.log10(lc), (np.log10(strain) if strain is not None else 0.0)
    return (np.exp(-0.1 * (x - 3) ** 2 + 0.02 * (x - 3) ** 3 - 0.3 * (y + 4) + 0.05 * z * x),
            np.exp(0.5 * np.log(10) * y + 0.01 * x ** 2 - 0.02 * z ** 3))


@pytest.mark.integration
def test_interpolation_is_exact_for_cubics_and_survives_save_load(tmp_path):
    table = _synthetic()
    loaded = ZoneTable.load(table.save(tmp_path / "z.npz"))
    for t in (table, loaded):
        for pe, lc, eps in [(123.0, 3.3e-6, 2e-4), (4.4e4, 7e-4, 0.05), (1e2, 1e-6, 1e-4), (1e5, 1e-3, 0.1)]:
            lam, g = t(pe, eps, lc)
            assert (lam, g) == pytest.approx(_exact(pe, lc, eps), rel=1e-10)
    assert loaded.faces == "immersed" and loaded.describe() == table.describe()


@pytest.mark.unit
def test_linear_table_ignores_the_strain():
    table = _synthetic("not-immersed")
    assert table.linear
    assert table(500.0, 1e-4, 2e-5) == table(500.0, 0.09, 2e-5)
    assert table(500.0, 0.09, 2e-5) == pytest.approx(_exact(500.0, 2e-5), rel=1e-10)
    assert table.covers(500.0, 0.5, 2e-5, 0.2414)  # any strain


@pytest.mark.unit
def test_covers_and_refuses_outside():
    table = _synthetic()
    assert table.covers(1e3, 1e-3, 1e-5, 0.2414)
    for pe, eps, lc, nu in [(50.0, 1e-3, 1e-5, 0.2414), (1e3, 0.2, 1e-5, 0.2414),
                            (1e3, 1e-3, 1e-2, 0.2414), (1e3, 1e-3, 1e-5, 0.3)]:
        assert not table.covers(pe, eps, lc, nu)
    with pytest.raises(ValueError, match=r"outside the immersed zone table \(Pe in \[100, 100000\]"):
        table(50.0, 1e-3, 1e-5)


@pytest.mark.unit
def test_cohesive_length_inverts_the_opening():
    table = _synthetic()
    for lc in (1.3e-6, 2e-5, 8.5e-4):
        g = _exact(3e3, lc, 0.02)[1]
        assert table.cohesive_length(3e3, 0.02, g) == pytest.approx(lc, rel=1e-9)
    g_lo, g_hi = table.opening_range(3e3, 0.02)
    assert table.cohesive_length(3e3, 0.02, g_lo * 0.9) is None
    assert table.cohesive_length(3e3, 0.02, g_hi * 1.1) is None


@pytest.mark.unit
def test_bad_table_values_are_refused():
    axes = {"Pe": np.logspace(2, 3, 4), "lc": np.logspace(-6, -5, 4)}
    good = np.ones((4, 4))
    bad = good.copy()
    bad[1, 2] = np.nan
    with pytest.raises(ValueError, match="J_over_Je"):
        ZoneTable(axes, {"J_over_Je": bad, "delta_tip_norm": good}, faces="not-immersed",
                  condition="stress", poisson_ratio=0.2414)


@pytest.mark.integration
def test_generate_from_a_sweep_and_the_command(tmp_path, capsys):
    """The sweep engine fills a (small, order 2) zone table; the command rebuilds it from the
    store without solving; each node is the direct solve's value."""
    store = tmp_path / "zone.h5"
    spec = {"Pe": "1e2:1e3:3", "lc": "1e-4:1e-3:3"}
    disc = nc.Discretization(order=2)
    table = generate_zone(faces="not-immersed", store=store, grid_spec=spec, discretization=disc,
                          workers=1)
    assert table.linear and table.values["J_over_Je"].shape == (4, 4)
    pe, lc = float(table.axes["Pe"][1]), float(table.axes["lc"][2])
    direct = nc.solve(nc.StripProblem(peclet=pe, cohesive_length=lc, faces="not-immersed",
                                      applied_strain=1e-3), disc, keep_solution=False, snapshot=False)
    assert table(pe, 0.05, lc) == pytest.approx((direct.J_over_Je, direct.delta_tip_norm), rel=1e-12)
    out = tmp_path / "t.npz"
    # ngcrack tables builds the same table from the store; the default order 5 is not in it
    args = ["tables", "--zone", "not-immersed", "--store", str(store), "--from-store", "--Pe", spec["Pe"],
            "--lc", spec["lc"], "--output", str(out)]
    assert cli_main(args) == 1
    assert "16 points of the not-immersed zone table failed or are missing" in capsys.readouterr().err
    assert cli_main(args + ["--order", "2"]) == 0
    rebuilt = ZoneTable.load(out)
    assert np.array_equal(rebuilt.values["J_over_Je"], table.values["J_over_Je"])
    again = tmp_path / "again.npz"
    assert cli_main(args[:-1] + [str(again), "--order", "2"]) == 0
    assert np.array_equal(ZoneTable.load(again).values["J_over_Je"], table.values["J_over_Je"])
    capsys.readouterr()
    # the linear zone's table has no strain axis: bad input, exit 2
    assert cli_main(["tables", "--zone", "not-immersed", "--store", str(store), "--strain", "1e-3:1e-2:2"]) == 2
    assert "no strain axis" in capsys.readouterr().err


# -- the shipped tables ---------------------------------------------------------------------
@pytest.mark.integration
@pytest.mark.parametrize("faces", ["immersed", "not-immersed"])
def test_zone_tables_ship_as_package_data(faces):
    name = f"lambda_zone_stress_{faces.replace('-', '_')}.npz"
    assert resources.files("ngcrack.io.data").joinpath(name).is_file()
    table = zone_table(faces)
    assert table.poisson_ratio == ZONE_POISSON_RATIO and table.faces == faces
    assert table.linear == (faces == "not-immersed")
    for name, spec in ZONE_GRIDS[faces].items():
        assert len(table.axes[name]) == len(parse_values(spec))
    assert table.meta["discretization"]["order"] == nc.Discretization().order
    with pytest.raises(FileNotFoundError, match="plane strain"):
        zone_table(faces, "strain")


@pytest.mark.verification
def test_impermeable_zone_does_not_depend_on_the_strain():
    """Why the not-immersed table has no strain axis: the impermeable zone is linear."""
    runs = [nc.solve(nc.StripProblem(peclet=3e4, cohesive_length=3e-5, faces="not-immersed",
                                     applied_strain=eps), keep_solution=False, snapshot=False)
            for eps in (1e-4, 0.08)]
    assert runs[0].J_over_Je == pytest.approx(runs[1].J_over_Je, rel=1e-9)
    assert runs[0].delta_tip_norm == pytest.approx(runs[1].delta_tip_norm, rel=1e-9)


@pytest.mark.verification
@pytest.mark.parametrize("faces, pe, lc, eps", [
    ("immersed", 2.1e3, 2.2e-5, 0.043),      # the README gel's range, between every node
    ("not-immersed", 4.6e5, 6.8e-4, 0.02),
])
def test_shipped_zone_table_against_a_direct_solve(faces, pe, lc, eps):
    direct = nc.solve(nc.StripProblem(peclet=pe, cohesive_length=lc, faces=faces, applied_strain=eps),
                      keep_solution=False, snapshot=False)
    lam, opening = zone_table(faces)(pe, eps, lc)
    assert lam == pytest.approx(direct.J_over_Je, rel=ZONE_ACCURACY[faces])
    assert opening == pytest.approx(direct.delta_tip_norm, rel=ZONE_ACCURACY[faces])
    assert opening / 2 == pytest.approx(direct.g, rel=ZONE_ACCURACY[faces])  # the paper's g (6.7)
