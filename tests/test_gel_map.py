"""The validity map of the finite-strain gel (ngcrack.studies.gel_map, ngcrack figure gel): the
criterion's interpolation, the pairing of gel and linear points, the toughness, the figure."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ngcrack.physics.gel import GelLaw, j_elastic
from ngcrack.studies import gel_map


# -- the criterion ------------------------------------------------------------------------------
@pytest.mark.unit
def test_strain_at_is_exact_for_a_linear_deviation():
    eps = [0.01, 0.02, 0.05, 0.1, 0.2]
    hit = gel_map.strain_at(eps, [0.3 * e for e in eps], 0.01)
    assert hit["strain"] == pytest.approx(0.01 / 0.3, rel=1e-12)
    assert (hit["below"], hit["above"]) == (0.02, 0.05)
    assert hit["interp_error"] == pytest.approx(0.0, abs=1e-12)


@pytest.mark.unit
def test_strain_at_quadratic_bounds_its_interpolation_error():
    eps = np.array([0.02, 0.05, 0.1, 0.2, 0.3])
    dev = 0.2 * eps + 0.5 * eps ** 2  # crosses 5 % at the root of 0.5 e^2 + 0.2 e - 0.05
    exact = (-0.2 + math.sqrt(0.04 + 0.1)) / 1.0
    hit = gel_map.strain_at(eps, dev, 0.05)
    assert hit["below"] == 0.1 and hit["above"] == 0.2
    assert abs(hit["strain"] - exact) > 1e-3  # the chord is off ...
    assert hit["interp_error"] == pytest.approx(abs(hit["strain"] - exact), rel=1e-9)  # ... by what is said


@pytest.mark.unit
def test_strain_at_below_the_grid_above_it_nan_and_sign():
    below = gel_map.strain_at([0.05, 0.1], [0.02, 0.04], 0.01)  # from the origin: dev(0) = 0
    assert below["strain"] == pytest.approx(0.025) and below["below"] == 0.0
    never = gel_map.strain_at([0.05, 0.1, 0.5], [0.001, 0.002, 0.004], 0.01)
    assert math.isnan(never["strain"]) and never["below"] == 0.5
    negative = gel_map.strain_at([0.05, 0.1, 0.2], [-0.005, float("nan"), -0.02], 0.01)
    assert negative["strain"] == pytest.approx(0.05 + 0.005 / 0.015 * 0.15)  # abs; NaN skipped


# -- rows of a store: gel points beside their linear strips --------------------------------------
LAW = GelLaw(N_Omega=gel_map.PAPER_GEL[0], chi=gel_map.PAPER_GEL[1])


def _stored(pe, eps, j, *, status="ok", condition="stress", faces="immersed"):
    """A row as ngcrack.studies.sweep.record_row gives it for a gel point (None: a linear strip)."""
    if eps is None:
        return {"model": "strip", "condition": condition, "faces": faces, "Pe": pe, "nu": LAW.nu, "strain": 1e-3,
                "status": "ok", "J_over_Je": j, "ndof": 100, "order": 5}
    law = {"name": "gel", "N_Omega": LAW.N_Omega, "chi": LAW.chi, "mu0": 0.0}
    row = {"model": "strip", "condition": condition, "faces": faces, "Pe": pe, "nu": LAW.nu, "strain": eps,
           "stretch": 1 + eps, "law": law, "status": status, "order": 3, "ndof": 50}
    if status == "ok":
        row.update(law="gel", N_Omega=LAW.N_Omega, chi=LAW.chi, J_over_Je=j, J_error=1e-5, J_spread=2e-5)
    else:
        row.update(J_over_Je=None, error="SolveError: stalled")
    return row


@pytest.mark.unit
def test_map_rows_pair_each_gel_point_with_its_linear_strip():
    eps = [0.02, 0.05, 0.1, 0.2]
    lin = {1.0: 0.70, 10.0: 0.80}
    b = {1.0: 0.25, 10.0: 0.05}  # J_gel - J_lin = b eps
    stored = [_stored(pe, None, lin[pe]) for pe in lin]
    stored += [_stored(pe, e, lin[pe] + b[pe] * e) for pe in lin for e in eps]
    stored.append(_stored(1.0, 0.3, None, status="failed"))
    rows = gel_map.map_rows(stored)
    assert len(rows) == 9 and [r["Pe"] for r in rows] == [1.0] * 5 + [10.0] * 4
    one = rows[1]
    assert one["J_linear_over_Je"] == 0.70 and one["deviation"] == pytest.approx(0.25 * 0.05 / 0.70)
    assert one["slope"] == pytest.approx(0.25)  # the small-strain b of docs/notes/gel.md
    assert one["Je_over_Gh"] == pytest.approx(j_elastic(1.05))
    assert one["inversion_error"] == pytest.approx(0.70 * 4 * 0.05 ** 2 / ((0.70 + 0.25 * 0.05) * j_elastic(1.05)) - 1)
    scale = gel_map.paper_scale()
    assert one["Gamma_paper_J_per_m2"] == pytest.approx(one["J_gel_over_Je"] * j_elastic(1.05) * scale["Gh_J_per_m2"])
    failed = rows[4]
    assert failed["status"] == "failed" and math.isnan(failed["deviation"]) and "stalled" in failed["error"]
    assert set(gel_map.MAP_COLUMNS) <= set(one)

    crit = {(r["Pe"], r["level"]): r for r in gel_map.criterion_rows(rows)}
    assert crit[1.0, 0.01]["strain"] == pytest.approx(0.01 * 0.70 / 0.25)  # linear in eps: exact
    assert crit[1.0, 0.01]["points"] == 4
    assert crit[1.0, 0.05]["strain"] == pytest.approx(0.05 * 0.70 / 0.25)
    assert math.isnan(crit[10.0, 0.05]["strain"]) and crit[10.0, 0.05]["below"] == 0.2
    e = crit[1.0, 0.01]["strain"]
    assert crit[1.0, 0.01]["Gamma_over_Gh"] == pytest.approx((0.70 + 0.25 * e) * j_elastic(1 + e), rel=1e-3)


@pytest.mark.unit
def test_toughness_rows_find_the_strain_of_the_papers_bound():
    eps = [0.02, 0.05, 0.1, 0.2]
    stored = [_stored(1.0, None, 0.70)] + [_stored(1.0, e, 0.70 + 0.25 * e) for e in eps]
    rows = gel_map.map_rows(stored)
    scale = {"G_Pa": 1e4, "h_m": 0.01, "Gh_J_per_m2": 100.0}
    (row,) = gel_map.toughness_rows(rows, toughness=10.0, scale=scale)
    # Gamma/(G h) = (0.70 + 0.25 e) (lam^2 + lam^-2 - 2) = 0.1: e near 0.18
    e = row["strain"]
    assert 0.1 < e < 0.2
    assert (0.70 + 0.25 * e) * j_elastic(1 + e) == pytest.approx(0.1, rel=5e-3)  # log-log interpolation
    assert row["deviation"] == pytest.approx(0.25 * e / 0.70, rel=1e-2)


@pytest.mark.unit
def test_paper_scale_is_the_laws_modulus():
    scale = gel_map.paper_scale()
    back = GelLaw.from_measured(shear_modulus=scale["G_Pa"], poisson_ratio=LAW.nu)
    assert back.N_Omega == pytest.approx(LAW.N_Omega, rel=1e-6) and back.chi == pytest.approx(LAW.chi, rel=1e-6)
    assert scale["Gh_J_per_m2"] == pytest.approx(scale["G_Pa"] * gel_map.PAPER_HALF_WIDTH)


@pytest.mark.unit
def test_map_points_put_the_papers_gel_in_plane_stress_first():
    points = gel_map.map_points(gels=gel_map.GELS[:2], peclet=(1.0, 10.0), strains=(0.02, 0.1), coarse=None)
    assert len(points) == 2 * 2 * 2 * (2 + 4)
    first = [p for p, _ in points[:6]]
    assert [p.law is None for p in first] == [True, True, False, False, False, False]
    assert all(p.condition == "stress" and p.faces == "immersed" for p in first)
    assert first[2].law.chi == 0.2 and first[2].stretch == pytest.approx(1.02)
    assert first[0].poisson_ratio == pytest.approx(LAW.nu) and points[0][1].order == gel_map.GEL_ORDER + 2
    assert points[2][1].order == gel_map.GEL_ORDER and points[2][1].kind == "gel"
    blocks = list(dict.fromkeys((p.law.chi, p.condition, p.faces) for p, _ in points if p.law is not None))
    assert blocks == [(0.2, "stress", "immersed"), (0.4, "stress", "immersed"), (0.2, "stress", "not-immersed"),
                      (0.2, "strain", "immersed"), (0.2, "strain", "not-immersed"), (0.4, "stress", "not-immersed"),
                      (0.4, "strain", "immersed"), (0.4, "strain", "not-immersed")]
    coarse = gel_map.map_points(gels=gel_map.GELS[:2], peclet=(1.0, 10.0), strains=(0.02, 0.1),
                                coarse=((1.0,), (0.02,)))
    assert sorted(map(repr, coarse)) == sorted(map(repr, points))  # the same points, in another order

    def fine(p):  # a point of the second gel off the coarse grid
        return (p.poisson_ratio > 0.245 and p.peclet == 10.0) or (p.law is not None and p.law.chi == 0.4
                                                                  and p.stretch != pytest.approx(1.02))

    assert [fine(p) for p, _ in coarse] == [False] * (len(coarse) - 16) + [True] * 16  # 4 per case, last


# -- a real store: a few cheap points (order 1) through ngcrack.sweep ---------------------------------
@pytest.fixture(scope="module")
def store(tmp_path_factory):
    """The paper's gel, plane stress, immersed, Pe = 1, eps_inf = 0.02 and 0.1 at order 1 (3 s),
    with its linear strip, in a sweep store."""
    import ngcrack as nc

    path = tmp_path_factory.mktemp("gelmap") / "map.sqlite"
    points = gel_map.map_points(gels=gel_map.GELS[:1], peclet=(1.0,), strains=(0.02, 0.1), conditions=("stress",),
                                faces=("immersed",), order=1)
    report = nc.sweep(points, store=path)
    assert report.ok and report.computed == 3
    return path


@pytest.mark.integration
def test_map_of_a_store(store):
    from ngcrack.studies.sweep import load_sweep

    rows = gel_map.map_rows(store)
    assert [r["strain"] for r in rows] == pytest.approx([0.02, 0.1]) and all(r["status"] == "ok" for r in rows)
    carried = {round(r["stretch"] - 1, 9): r["J_linear_over_Je"] for r in load_sweep(store) if r.get("law")}
    for r in rows:  # the store's linear point is the linear strip the gel solve compared with (order + 2)
        assert r["J_linear_over_Je"] == pytest.approx(carried[round(r["strain"], 9)], rel=1e-12)
        assert r["linear_order"] == 3 and r["order"] == 1
    # order 1 is 6e-3 above order 3 in J*/J_e (docs/notes/gel.md (d)): the deviation is still that of
    # the map (order 3: +0.69 % at 0.02, +3.25 % at 0.1), so 1 % is crossed between the two
    (one,) = [c for c in gel_map.criterion_rows(rows) if c["level"] == 0.01]
    assert (one["below"], one["above"]) == pytest.approx((0.02, 0.1)) and 0.02 < one["strain"] < 0.1


@pytest.mark.integration
def test_cli_figure_gel_writes_the_png(store, tmp_path, capsys):
    from ngcrack.cli.main import main

    assert main(["figure", "gel", "--store", str(store), "--outdir", str(tmp_path)]) == 0
    png = tmp_path / "fig_gel.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000
    data = __import__("json").loads((tmp_path / "fig_gel.json").read_text())
    assert any(s["label"].endswith("1 %") for s in data["series"])


@pytest.mark.integration
def test_cli_figure_gel_bad_store_is_one_line(tmp_path, capsys):
    from ngcrack.cli.main import main

    missing = tmp_path / "none.sqlite"
    assert main(["figure", "gel", "--store", str(missing), "--outdir", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("ngcrack: error: --store") and str(missing) in err and err.count("\n") == 1
    foreign = tmp_path / "foreign.sqlite"
    foreign.write_text("not a store")
    assert main(["figure", "gel", "--store", str(foreign), "--outdir", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "foreign.sqlite" in err and err.count("\n") == 1
    assert not (tmp_path / "fig_gel.png").exists()


@pytest.mark.unit
def test_the_shipped_map_table_is_the_benchmarks_and_reads_back_as_the_rows():
    """ngcrack figure gel without a store draws the table shipped in ngcrack/io/data, a copy of
    benchmarks/results/gel_validity.csv (benchmarks/gel_map.py tables writes both), read back as
    the rows the figure draws (numbers, the gel's label, its statuses)."""
    from pathlib import Path

    from ngcrack.studies.gel_map import MAP_COLUMNS, map_rows, shipped_map

    results = Path(__file__).resolve().parent.parent / "benchmarks" / "results" / "gel_validity.csv"
    assert shipped_map().read_bytes() == results.read_bytes()
    rows = map_rows(shipped_map())
    assert len(rows) >= 600 and set(MAP_COLUMNS) <= set(rows[0])
    ok = [r for r in rows if r["status"] == "ok"]
    assert len(ok) == len(rows) and all(isinstance(r["deviation"], float) for r in ok)
    assert rows[0]["gel"].startswith("N_Omega=0.001, chi=0.2")


@pytest.mark.unit
def test_the_readme_states_the_criterion_of_the_benchmarks_map():
    """The README's strains for slow cracks (the paper's gel, Pe <= 0.1, the smallest over the
    plane conditions and face cases) are those of benchmarks/results/gel_validity_criterion.csv."""
    import csv
    import re
    from pathlib import Path

    root = Path(__file__).resolve().parent.parent
    rows = list(csv.DictReader((root / "benchmarks" / "results" / "gel_validity_criterion.csv").open()))
    slow = [r for r in rows if r["gel"].startswith("N_Omega=0.001, chi=0.2") and float(r["Pe"]) <= 0.1
            and r["strain"] not in ("", "nan")]
    one, five = (min(float(r["strain"]) for r in slow if float(r["level"]) == level) for level in (0.01, 0.05))
    text = " ".join((root / "README.md").read_text().split())
    stated = re.search(r"for slow cracks \(Pe <= 0\.1\) within 1 % below an applied strain of ([\d.]+) and "
                       r"within 5 % below ([\d.]+);", text)
    assert stated is not None
    assert float(stated.group(1)) == float(f"{one:.2g}") and float(stated.group(2)) == float(f"{five:.2g}")
