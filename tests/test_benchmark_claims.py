"""What the docs say of a benchmark's accuracy holds for the results file in the repository:
docs/notes/speed.md, accuracy.md, environment.md.  Only claims that a rerun of the benchmark could
break: accuracies and counts, never a timing of the machine, a column against a column derived
from it, or the docs' words."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"


def _rows(name: str) -> list[dict]:
    with open(RESULTS / name) as fh:
        return list(csv.DictReader(fh))


@pytest.mark.unit
def test_continuation_in_the_strain_is_never_the_better_start():
    # speed.md: "The scaled neighbour is never the better start: it takes as many Newton steps
    # and factorisations or more"
    rows = [r for r in _rows("sweep_continuation.csv") if r["part"] == "continuation" and r["warm_newton"]]
    assert len(rows) >= 10
    for r in rows:
        assert int(r["warm_newton"]) >= int(r["cold_newton"]), r
        assert int(r["warm_factorizations"]) >= int(r["cold_factorizations"]), r
        assert float(r["J_difference"]) < 1e-12  # the same solution either way
    assert sum(int(r["warm_newton"]) for r in rows) > sum(int(r["cold_newton"]) for r in rows)


@pytest.mark.unit
def test_the_timed_solves_meet_the_tolerance_asked_for():
    # speed.md: the solve times are those of solves at the accuracy asked for (the times themselves
    # are the machine's, not checked here)
    solves = _rows("solve_times.csv")
    assert len(solves) == 40
    assert all(float(r["error"]) <= float(r["tol"]) for r in solves)


@pytest.mark.unit
def test_ngcrack_meets_its_tolerance_where_the_script_is_further_off():
    # speed.md: "ngcrack meets the tolerance asked for; the script, at its order 3, is further
    # off in every case"; at order 5 both meet 1e-3 (the comparison at equal accuracy)
    rows = [r for r in _rows("vs_script.csv") if r["ngcrack_error"] and r["script_order"] == "3"]
    assert len(rows) >= 5
    for r in rows:
        assert float(r["ngcrack_error"]) <= float(r["tol"]) < float(r["script_error"]), r["case"]
    (equal,) = [r for r in _rows("vs_script.csv") if r["script_order"] == "5"]
    assert float(equal["script_error"]) <= float(equal["tol"]) == 1e-3
    assert float(equal["ngcrack_error"]) <= float(equal["tol"])


@pytest.mark.unit
def test_the_sheets_zone_rows_say_what_the_guide_says():
    # docs/guide/sheet.md: the impermeable zone's thin limit within 1e-3; the permeable zone: order
    # 2/3 is 1.6e-3 off, 3/4 and 4/5 agree within 2e-4, at t/l_c = 0.2 within 1e-3 of the strip at
    # 3/4, and at t/l_c = 2 the converged sheet lies 1.4e-3 below the strip
    rows = _rows("sheet_zone.csv")
    imp = [r for r in rows if r["zone"] == "impermeable"]
    per = {(float(r["thickness"]), int(r["order"])): r for r in rows if r["zone"] == "permeable"}
    assert len(imp) >= 3 and all(abs(float(r["change_to_strip"])) < 1e-3 for r in imp)

    def J(t, order):
        return float(per[t, order]["J_tip_mean"])
    assert abs(J(0.02, 2) - J(0.02, 4)) == pytest.approx(1.6e-3, abs=1e-4)
    assert abs(J(0.02, 3) - J(0.02, 4)) < 2e-4
    assert abs(float(per[0.002, 3]["change_to_strip"])) < 1e-3
    assert float(per[0.02, 4]["change_to_strip"]) == pytest.approx(-1.4e-3, abs=1e-4)
    assert not per[0.02, 4]["flags"] and not per[0.002, 3]["flags"]


@pytest.mark.unit
def test_pardiso_and_umfpack_give_the_same_result():
    # environment.md, "mkl stays optional": auto picks pardiso with mkl and umfpack without, and
    # the two J*/J_e "differ by at most 2.1e-13" (round-off: checked against 1e-12)
    rows = _rows("inverse.csv")
    assert rows and all(r["plain_inverse"] == "umfpack" and r["mkl_inverse"] == "pardiso" for r in rows)
    assert max(abs(float(r["J_pardiso_minus_umfpack"])) for r in rows) < 1e-12


@pytest.mark.unit
def test_the_tip_patch_is_what_makes_j_tip_accurate():
    # docs/notes/accuracy.md and Discretization.tip_patch: in the same 25 cases J*_tip is up to
    # 3.0e-3 off without the circle and at most 1.4e-5 with it, the domain J* within 6e-6 in all 50
    rows = _rows("tip_patch.csv")
    without = [float(r["J_tip_error"]) for r in rows if r["tip_patch"] == "none"]
    with_patch = [float(r["J_tip_error"]) for r in rows if r["tip_patch"] == "0.1"]
    assert len(without) == len(with_patch) == 25
    assert max(without) > 1e-3 and max(with_patch) < 2e-5
    assert max(float(r["J_domain_error"]) for r in rows) < 6e-6


@pytest.mark.unit
def test_the_sheets_tip_patch_is_what_makes_j_tip_accurate():
    # docs/notes/accuracy.md and SheetDiscretization.tip_patch: order 2, both zones, 1.8e-3 off
    # without it (flagged J_tip_domain_mismatch), about 2e-4 with it; order 3 3.4e-4 off without it
    # (not flagged) and 6.7e-5 with it
    rows = {(r["zone"], int(r["order"]), r["tip_patch"]): r for r in _rows("sheet_zone_patch.csv")}
    assert len(rows) == 6 and all(float(r["Pe"]) == 0.3 and float(r["t_over_lc"]) == pytest.approx(0.2)
                                  for r in rows.values())

    def off(zone, order, patch):
        return abs(float(rows[zone, order, patch]["change_to_strip"]))
    for zone in ("impermeable", "permeable"):
        assert off(zone, 2, "off") > 1e-3 and off(zone, 2, "auto") < 2.5e-4
        assert rows[zone, 2, "off"]["flags"].startswith("J_tip_domain_mismatch") and not rows[zone, 2, "auto"]["flags"]
    assert off("impermeable", 3, "auto") < 1e-4 < off("impermeable", 3, "off") < 1e-3
    assert not rows["impermeable", 3, "off"]["flags"]


@pytest.mark.unit
def test_the_gel_tutorials_stored_values_are_the_results_files():
    # tutorials/07_finite_strain_gel.ipynb: J_STORED is the sharp tip's J*/J_e at Pe = 1, lam = 1.3
    # (order 3, 4 tip levels) of gel_sharp.csv, B_SMALL the small-strain slope of gel_small.csv
    # (Pe = 1, plane stress, immersed: the fit gel - linear = a + b eps)
    import json
    import re

    import numpy as np

    nb = json.loads((ROOT / "tutorials" / "07_finite_strain_gel.ipynb").read_text())
    code = "\n".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "code")
    stored = float(re.search(r"^J_STORED = ([\d.]+)", code, re.M)[1])
    slope = float(re.search(r"^B_SMALL = ([\d.]+)", code, re.M)[1])
    (sharp,) = [r for r in _rows("gel_sharp.csv") if (r["condition"], r["faces"], r["peclet"], r["stretch"],
                                                       r["order"], r["tip_levels"])
                == ("stress", "immersed", "1.0", "1.3", "3", "4")]
    assert stored == pytest.approx(float(sharp["J_over_Je"]), abs=1e-7)
    small = [r for r in _rows("gel_small.csv") if (r["condition"], r["faces"], r["peclet"])
             == ("stress", "immersed", "1.0")]
    eps = [float(r["stretch"]) - 1 for r in small]
    d = [float(r["J_over_Je"]) - float(r["J_linear_over_Je"]) for r in small]
    assert slope == pytest.approx(np.polyfit(eps, d, 1)[0], abs=5e-4)
