"""What the docs say of a benchmark's results holds for the results file in the repository
(the words are not generated, so they are checked): docs/notes/speed.md, environment.md."""

from __future__ import annotations

import csv
import json
import re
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
def test_the_speed_tables_name_their_goals():
    # speed.md: the figure goals (6 minutes, Fig. 12 one minute) and the 0.3 s of a strip solve
    figures = {r["figure"]: r for r in _rows("figure_times.csv")}
    assert float(figures["all"]["goal_s"]) == 360 and float(figures["12"]["goal_s"]) == 60
    assert int(figures["all"]["failed"]) == 0
    assert int(figures["all"]["solves"]) == sum(int(r["solves"]) for k, r in figures.items() if k != "all")
    solves = _rows("solve_times.csv")
    assert len(solves) == 40
    assert all(r["within_0_3_s"] == str(float(r["solve_s"]) <= 0.3) for r in solves)
    assert all(float(r["error"]) <= float(r["tol"]) for r in solves)  # at the accuracy asked for


@pytest.mark.unit
def test_ngcrack_meets_its_tolerance_where_the_script_is_further_off():
    # speed.md: "ngcrack meets the tolerance asked for; the script, at its order 3, is further
    # off in every case"
    rows = [r for r in _rows("vs_script.csv") if r["ngcrack_error"] and r["script_order"] == "3"]
    assert len(rows) >= 5
    for r in rows:
        assert float(r["ngcrack_error"]) <= float(r["tol"]) < float(r["script_error"]), r["case"]
    # "against the script at order 5, its cheapest order that meets 1e-3 (order 4 is 1.5e-3 off):
    # at the accuracy asked for, ngcrack's assembly and solve take less than a third of the
    # script's (the goal), its whole process less than the script's"
    (equal,) = [r for r in _rows("vs_script.csv") if r["script_order"] == "5"]
    assert float(equal["script_error"]) <= float(equal["tol"]) == 1e-3
    assert float(equal["ngcrack_error"]) <= float(equal["tol"])
    assert float(equal["ratio_solve"]) < 1 / 3 and float(equal["ratio_inprocess"]) < 1 / 3
    assert float(equal["ratio_process"]) < 1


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
def test_environment_md_mkl_table_is_the_results_file():
    # environment.md, "mkl stays optional": the table rows, the size and install time, and the
    # words "8-33 % slower as a whole process and 21-59 % slower in assembly and solve on every
    # case (on the zone ... 31-33 % and 39-49 %)" and "differ by at most 2.1e-13"
    text = (ROOT / "environment.md").read_text()
    rows = _rows("inverse.csv")
    machine = json.loads((RESULTS / "inverse_machine.json").read_text())
    for r in rows:
        plain = f"{float(r['plain_process_s']):.2f} s / {float(r['plain_solve_s']):.2f} s"
        mkl = f"{float(r['mkl_process_s']):.2f} s / {float(r['mkl_solve_s']):.2f} s"
        line = f"| {r['case']} | {r['ndof']} | {plain} | {mkl} |"
        assert line in text, line
    assert f"{machine['mkl_added_bytes'] / 2**20:.0f} MiB" in text and f"{machine['install_s']:.1f} s |" in text
    assert all(r["plain_inverse"] == "umfpack" and r["mkl_inverse"] == "pardiso" for r in rows)

    def slower(key, subset):
        values = [100 * (1 / float(r[key]) - 1) for r in subset]
        return f"{min(values):.0f}-{max(values):.0f} %"
    zone = [r for r in rows if r["lc"]]
    assert (f"{slower('speedup_process', rows)} slower as a whole process and "
            f"{slower('speedup_solve', rows)} slower in assembly and solve") in re.sub(r"\s+", " ", text)
    assert f"{slower('speedup_process', zone)} and {slower('speedup_solve', zone)})" in re.sub(r"\s+", " ", text)
    worst = max(abs(float(r["J_pardiso_minus_umfpack"])) for r in rows)
    assert f"differ by at most {worst:.1e}" in re.sub(r"\s+", " ", text)


@pytest.mark.unit
def test_the_tip_patch_claims_are_the_results_file():
    # docs/notes/accuracy.md and Discretization.tip_patch: "in the same 25 cases J*_tip is up to
    # 3.0e-3 off without the circle and at most 1.4e-5 with it (the domain J* within 6e-6 in all 50)"
    rows = _rows("tip_patch.csv")
    without = [float(r["J_tip_error"]) for r in rows if r["tip_patch"] == "none"]
    with_patch = [float(r["J_tip_error"]) for r in rows if r["tip_patch"] == "0.1"]
    assert len(without) == len(with_patch) == 25
    assert f"{max(without):.1e}" == "3.0e-03" and f"{max(with_patch):.1e}" == "1.4e-05"
    assert max(float(r["J_domain_error"]) for r in rows) < 6e-6


@pytest.mark.unit
def test_the_process_phases_say_what_speed_md_says():
    # speed.md, "Where a whole ngcrack run goes": the default case "takes as long as the script's"
    # (the medians of 31 runs; "their spread, min to max, is many times the difference");
    # "its before_ngsolve_s is larger and its ngsolve_import_s smaller"; "ngcrack_modules_s, about
    # half of it ... dataclasses"; "assembly and solve take about half of the script's"; the
    # script's exit is mostly the teardown that ngcrack skips
    (default,) = [r for r in _rows("vs_script.csv") if r["case"] == "default Pe=1"]
    assert int(default["repeats"]) == 31 and 0.98 < float(default["ratio_process"]) < 1.02
    spread = float(default["script_process_s_max"]) - float(default["script_process_s_min"])
    gap = abs(float(default["ngcrack_process_s"]) - float(default["script_process_s"]))
    assert spread > 5 * gap
    assert 0.35 < float(default["ratio_solve"]) < 0.65
    assert float(default["ngcrack_interpreter_exit_process_s"]) > float(default["ngcrack_process_s"])
    script, ngcrack = (next(r for r in _rows("process_phases.csv") if r["program"] == name)
                       for name in ("script", "ngcrack"))
    f = {k: float(v) for k, v in ngcrack.items() if k != "program"}
    assert f["before_ngsolve_s"] > float(script["before_ngsolve_s"])
    assert f["ngsolve_import_s"] < float(script["ngsolve_import_s"])
    assert f["work_s"] > float(script["work_s"]) and f["exit_s"] < float(script["exit_s"]) / 2
    assert 0.35 < f["dataclasses_s"] / f["ngcrack_modules_s"] < 0.65 and f["tip_fits_s"] > 0
    # environment.md, speed.md and ngcrack.cli.main.console: the interpreter's exit is "15-20 ms of
    # ngcrack run --Pe 1 (3-4 %) with the start-up's objects frozen", "30-50 ms for a process that
    # did not freeze them" (the script's exit_s, against ngcrack's os._exit)
    frozen = float(default["ngcrack_interpreter_exit_process_s"]) - float(default["ngcrack_process_s"])
    unfrozen = float(script["exit_s"]) - f["exit_s"]
    assert 0.015 <= frozen <= 0.020 and 0.030 <= unfrozen <= 0.050, (frozen, unfrozen)
    assert 0.03 <= frozen / float(default["ngcrack_process_s"]) <= 0.045


@pytest.mark.unit
def test_the_sheets_tip_patch_claims_are_the_results_file():
    # docs/notes/accuracy.md and SheetDiscretization.tip_patch: "order 2, both zones, 1.8e-3 off
    # without it (flagged J_tip_domain_mismatch), 1.9e-4 and 1.8e-4 with it (impermeable,
    # permeable); order 3 3.4e-4 off without it (not flagged) and 6.7e-5 with it"
    rows = {(r["zone"], int(r["order"]), r["tip_patch"]): r for r in _rows("sheet_zone_patch.csv")}
    assert len(rows) == 6 and all(float(r["Pe"]) == 0.3 and float(r["t_over_lc"]) == pytest.approx(0.2)
                                  for r in rows.values())

    def off(zone, order, patch):
        return f"{abs(float(rows[zone, order, patch]['change_to_strip'])):.1e}"
    for zone, patched in (("impermeable", "1.9e-04"), ("permeable", "1.8e-04")):
        assert off(zone, 2, "off") == "1.8e-03" and off(zone, 2, "auto") == patched
        assert rows[zone, 2, "off"]["flags"].startswith("J_tip_domain_mismatch") and not rows[zone, 2, "auto"]["flags"]
    assert off("impermeable", 3, "off") == "3.4e-04" and not rows["impermeable", 3, "off"]["flags"]
    assert off("impermeable", 3, "auto") == "6.7e-05"
