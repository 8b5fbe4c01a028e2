"""The 3D sheet's map over nu (ngcrack.io.sheetmap) and the discretisation that run and sweep choose
for --tol (ngcrack.models.sheet_choice) over t/l_ss = 0.1 ... 1000."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import ngcrack as nc

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


class _Base:
    """A base map f = x/(1 + x) (t/l_ss = x) at nu = 0.2414 with the bar 0.01."""

    poisson_ratio = 0.2414

    def __call__(self, faces, x, t):
        return x / (1 + x), 0.01, "map"


def _toy(shift):
    """A map over nu whose f at nu is the base's plus ``shift(nu, x)``, at t/h = 0.1 and 1 and
    t/l_ss = 1, 10, 100, nu = 0.1, 0.2414, 0.35, 0.45."""
    from ngcrack.io.sheetmap import SheetMap

    rows = tuple((nu, "immersed", t, x, x / (1 + x) + shift(nu, x))
                 for nu in (0.1, 0.2414, 0.35, 0.45) for t in (0.1, 1.0) for x in (1.0, 10.0, 100.0))
    return SheetMap(base=_Base(), rows=rows)


@pytest.mark.unit
def test_sheet_map_over_nu_is_the_base_at_its_nu_and_the_shift_at_a_computed_nu():
    table = _toy(lambda nu, x: 0.2 * (nu - 0.2414))
    assert table(("immersed"), 10.0, 0.3) == (10 / 11, 0.01, "map")
    f, error, source = table("immersed", 10.0, 0.3, 0.45)
    assert f == pytest.approx(10 / 11 + 0.2 * (0.45 - 0.2414), abs=1e-12) and error == pytest.approx(0.01)
    assert "nu = 0.45 shift" in source
    # a shift linear in nu is interpolated exactly, and its leave-one-out error is 0
    f, error, source = table("immersed", 10.0, 0.3, 0.3)
    assert f == pytest.approx(10 / 11 + 0.2 * (0.3 - 0.2414), abs=1e-12) and error == pytest.approx(0.01)
    assert "interpolated in nu between 0.2414 and 0.35" in source
    with pytest.raises(ValueError, match=r"computed for nu in \[0.1, 0.45\].*nu = 0.05"):
        table("immersed", 10.0, 0.3, 0.05)


@pytest.mark.unit
def test_sheet_map_over_nu_bar_holds_its_interpolation_error():
    """A shift quadratic in nu: interpolated linearly it is off, and the bar (leave one out) covers it."""
    def shift(nu, x):
        return 2.0 * (nu - 0.2414) ** 2 * math.log10(10 * x)

    table = _toy(shift)
    for nu in (0.15, 0.2, 0.3, 0.4):
        for x in (1.0, 5.0, 30.0):
            f, error, _ = table("immersed", x, 0.5, nu)
            exact = x / (1 + x) + shift(nu, x)
            assert abs(f - exact) <= error - 0.01, (nu, x)
    # beyond the computed shifts its last value shrinks as the base's 1 - f (f -> 1 for every nu),
    # and that value is in the bar
    f, error, _ = table("immersed", 1e4, 0.5, 0.45)
    taken = shift(0.45, 100.0) * (1 / (1 + 1e4)) / (1 / (1 + 100.0))
    assert f == pytest.approx(1e4 / (1 + 1e4) + taken, abs=1e-12)
    assert error >= 0.01 + abs(taken) - 1e-12


@pytest.mark.unit
def test_shipped_sheet_map_over_nu_covers_the_range_and_its_checks():
    """The shipped map over nu (benchmarks/sheet_nu_map.py): both face cases from 0.1 to 0.45, f at
    nu = 0.2414 the map's own, at nu = 0.3 (computed, immersed) within the bar of its interpolation
    from the others (benchmarks/results/sheet_nu_check.csv)."""
    import csv

    from ngcrack.io.sheetmap import sheet_map

    table = sheet_map()
    for faces in ("immersed", "not-immersed"):
        assert table.nu_range(faces) == (0.1, 0.45)
        for nu in (0.1, 0.3, 0.45):  # beyond the computed t/l_ss f goes to plane strain, not past it beyond its bar
            for x in (3e3, 1e5, 1e7):
                for t in (0.01, 0.1, 1.0):
                    f, error, _ = table(faces, x, t, nu)
                    assert f - error <= 1
        assert table(faces, 10.0, 0.1, 0.2414) == table.base(faces, 10.0, 0.1)
        for nu in (0.1, 0.3, 0.45):
            f, error, source = table(faces, 10.0, 0.1, nu)
            assert 0 < f < 1 and error > 0 and "shift" in source
    results = Path(__file__).resolve().parent.parent / "benchmarks" / "results" / "sheet_nu_check.csv"
    with open(results, newline="") as fh:
        loo = [r for r in csv.DictReader(fh) if r["check"].startswith("interpolation") and float(r["nu"]) == 0.3]
    assert loo and all(r["within_bar"] == "True" for r in loo)


@pytest.mark.integration
def test_toughness_uses_the_sheet_map_at_any_nu_in_its_range():
    from ngcrack.studies.toughness import Measurement, intrinsic_toughness
    from ngcrack.studies.units import Experiment, Material, Specimen

    def row(nu):
        experiment = Experiment(Material(shear_modulus=1e4, poisson_ratio=nu, diffusivity=1e-11),
                                Specimen(half_width=0.01, thickness=1e-3))
        (r,) = intrinsic_toughness(experiment, [Measurement(1e-6, 0.05)])
        return r

    at = {nu: row(nu) for nu in (0.3, 0.4, 0.05)}
    for nu in (0.3, 0.4):
        assert at[nu]["toughness_sheet"] is not None and at[nu]["toughness_sheet_error"] > 0
    assert "the nu = 0.3 shift" in at[0.3]["sheet_source"]  # computed there (immersed faces)
    assert "interpolated in nu between 0.35 and 0.45" in at[0.4]["sheet_source"]
    assert at[0.05]["toughness_sheet"] is None and "nu in [0.1, 0.45]" in at[0.05]["sheet_source"]


FIVE_LAYERS = ("core 1 + inner 4/5 + 5 layers", "core 1 + inner 4/5 + 5 layers + in-plane SUPG")
"""The thick and SUPG levers: the same dofs, SUPG's tau capped by the x3 layers or in the plane."""


@pytest.mark.unit
def test_sheet_choice_serves_what_its_measurements_hold_within_10_gib():
    """Where a measured row meets 1e-3 at the problem's Pe (3 times the larger of its error and its
    plane's in-plane error there) and was measured on a sheet no thinner, the choice is such a row
    within 10 GiB; from t/l_ss = 1e3 to 1e4 a lever on 5 layers within 8 GiB; the thin sheet at
    t/l_ss = 200 (t/h = 0.05) the SUPG lever.  Where none does (t/h = 0.01 at t/l_ss = 200, thinner than
    any lever was measured on), the default, and its refusal where it needs more than 10 GiB naming the
    thinnest sheet measured; where rows cover the sheet but none holds for the --tol asked (1e-4), the
    refusal with the estimate and the --tol the table serves there at this Pe (and that --tol is
    served); beyond the measured t/l_ss with the range the table covers."""
    from ngcrack.models.sheet_choice import SAFETY, row_error, sheet_choice, table_rows

    for t, pe, faces in ((0.2, 10.0, "immersed"), (0.1, 1e3, "not-immersed"), (1.0, 1e3, "immersed"),
                         (0.1, 1e4, "immersed"), (1.0, 1e4, "not-immersed")):
        problem = nc.SheetProblem(peclet=pe, thickness=t, faces=faces)
        choice = sheet_choice(problem, 1e-3, limit_gib=10.0)
        assert choice.source == "table" and choice.memory_gib <= 10.0
        assert SAFETY * max(abs(choice.measured_error), choice.inplane_error) <= 1e-3 * (1 + 1e-9)
        assert choice.band[0] <= problem.t_over_lss <= choice.band[1]
        row = next(r for r in table_rows() if r["variant"] == choice.variant and
                   (r["t_over_lss_low"], r["t_over_lss_high"]) == choice.band and SAFETY * row_error(r, pe) <= 1e-3)
        assert t >= row["t_over_h_low"]  # measured on a sheet no thicker than this one
        if problem.t_over_lss >= 1e3:  # fewer dofs on 5 layers, measured there: within 8 GiB
            assert choice.variant in FIVE_LAYERS and choice.memory_gib <= 8.0
    served = sheet_choice(nc.SheetProblem(peclet=4000.0, thickness=0.05), 1e-3, limit_gib=10.0)
    assert served.variant == FIVE_LAYERS[1] and served.memory_gib <= 8.0  # the thin sheet refused before
    thin = nc.SheetProblem(peclet=1e4, thickness=0.02)  # t/l_ss = 200 on the thinnest sheet measured
    here = [r for r in table_rows() if r["t_over_lss_low"] <= 200 <= r["t_over_lss_high"] and r["t_over_h_low"] <= 0.02]
    loosest = min(SAFETY * row_error(r, thin.peclet) for r in here)
    assert 1e-4 < loosest < 1e-3
    with pytest.raises(MemoryError, match=rf"hold for --tol {loosest:.2g} and looser.*at Pe = 10000.*against the "
                                          r"limit 10 GiB"):
        sheet_choice(thin, 1e-4, limit_gib=10.0)
    served = sheet_choice(thin, 1.01 * loosest, limit_gib=10.0)
    assert served.source == "table" and served.memory_gib <= 10.0
    with pytest.raises(MemoryError, match=r"t/l_ss = 200.*measured on sheets of t/h >= 0.02, not on one as thin"):
        sheet_choice(nc.SheetProblem(peclet=2e4, thickness=0.01), 1e-3, limit_gib=10.0)
    with pytest.raises(MemoryError, match=r"t/l_ss = 100000, its rows cover t/l_ss in \[0.02, 10000\]"):
        sheet_choice(nc.SheetProblem(peclet=1e4, thickness=10.0), 1e-3, limit_gib=10.0)


@pytest.mark.unit
def test_a_sheet_thinner_than_a_row_was_measured_on_is_not_served_by_it():
    """Each lever's rows hold from the thinnest sheet measured for them (t_over_h_low): at t/h = 0.05 the
    levers with SUPG's tau capped by the x3 layers scatter by 7.5e-4 at t/l_ss = 1e3 on elements of size
    h, so the thick lever, measured at t/h = 0.1 and 1, does not serve t/h = 0.05, while the SUPG lever
    (tau capped in the plane), measured down to t/h = 0.02, serves thin sheets to the end of the Pe range
    within 8 GiB; t/h = 0.01 is refused, naming the thinnest sheet measured."""
    from ngcrack.cli.sheet import sheet_choice_text
    from ngcrack.models.sheet_choice import sheet_choice, table_rows

    thick = [r for r in table_rows() if r["variant"] == "core 1 + inner 4/5 + 5 layers"]
    assert thick and min(r["t_over_h_low"] for r in thick) == 0.1
    supg = [r for r in table_rows() if r["variant"] == "core 1 + inner 4/5 + 5 layers + in-plane SUPG"]
    assert supg and min(r["t_over_h_low"] for r in supg) == 0.02
    assert all(r["settings"]["supg_cap"] == "in-plane" for r in supg)
    for t, pe in ((0.05, 4000.0), (0.05, 4e4), (0.05, 1e5), (0.02, 1e4), (0.02, 1e5), (0.02, 100.0)):
        thin = sheet_choice(nc.SheetProblem(peclet=pe, thickness=t), 1e-3, limit_gib=10.0)
        assert thin.variant == supg[0]["variant"] and thin.settings["supg_cap"] == "in-plane", (t, pe)
        assert thin.memory_gib <= 8.0, (t, pe, thin.memory_gib)
    assert "supg_cap in-plane" in sheet_choice_text(thin.summary())  # the progress line names the cap
    with pytest.raises(MemoryError, match=r"t/l_ss = 1000.*(t/h >= 0.02, not on one as thin as t/h = 0.01|--tol)"):
        sheet_choice(nc.SheetProblem(peclet=1e5, thickness=0.01), 1e-3, limit_gib=10.0)


@pytest.mark.unit
def test_sweep_takes_the_choice_of_run_point_by_point():
    """ngcrack sweep --model sheet: each point the discretisation run --model sheet chooses for
    --tol (ngcrack.cli.sheet.sweep_choices); an accuracy option given replaces the choice."""
    from argparse import Namespace

    from ngcrack.cli.sheet import sweep_choices
    from ngcrack.inputs.sheet import SheetDiscretization
    from ngcrack.models.sheet_choice import sheet_choice

    problems = [nc.SheetProblem(peclet=4000.0, thickness=0.05), nc.SheetProblem(peclet=10.0, thickness=0.2)]
    disc = SheetDiscretization()
    pairs = sweep_choices(Namespace(tol=1e-4, tol_given=False), problems, disc, {})
    for problem, chosen in pairs:
        from dataclasses import replace

        assert chosen == replace(disc, **sheet_choice(problem, 1e-3, base=disc, refuse=False).settings)
    assert pairs[1][1] != disc  # t/l_ss = 1 at Pe = 10: the inner lever, not the default
    given = SheetDiscretization(order=2)
    assert [d for _, d in sweep_choices(Namespace(tol=1e-4, tol_given=False), problems, given, {"order": 2})] \
        == [given, given]


@pytest.mark.unit
def test_the_in_plane_cap_moves_the_maps_thinnest_sheets_within_their_bars():
    """The map is solved with SUPG's tau capped by the x3 layers; at its thinnest sheets at its largest
    Pe the in-plane cap moves the default by -4.4e-4 and -4.8e-4 in J*/J_e (benchmarks/sheet_scale.py
    --part supg, rows 'default, in-plane SUPG'): in f, within the bars the map gives those points."""
    import csv

    from ngcrack.io.tables import sheet_fraction

    results = Path(__file__).resolve().parent.parent / "benchmarks" / "results"
    with open(results / "sheet_scale.csv", newline="") as fh:
        shifts = {float(r["thickness"]): float(r["error"]) for r in csv.DictReader(fh)
                  if r["variant"] == "default, in-plane SUPG" and float(r["Pe"]) == 1000.0}
    with open(results / "sheet_map.csv", newline="") as fh:
        gaps = {float(r["thickness"]): float(r["J_plane_stress"]) - float(r["J_plane_strain"])
                for r in csv.DictReader(fh) if r["faces"] == "immersed" and float(r["Pe"]) == 1000.0}
    assert set(shifts) == {0.01, 0.03}
    for t, shift in shifts.items():
        _, bar, source = sheet_fraction()("immersed", t * 1000.0, t)
        assert source == "map" and 1e-4 < abs(shift / gaps[t]) < bar, (t, shift / gaps[t], bar)
