"""``--tol``: the tolerance table (benchmarks/tolerance_table.py), the choice it makes for a
problem, what overrides it, and that its choices meet their tolerances against converged
references (tests/data/tolerance_references.json, copied from benchmarks/results/)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import ngcrack as nc
from ngcrack.cli.main import main
from ngcrack.inputs.tolerance import (
    DEFAULT_TOLERANCE,
    TOLERANCE_RANGE,
    tolerance_choice,
    tolerance_table,
    tolerance_table_header,
)

DATA = Path(__file__).parent / "data" / "tolerance_references.json"
TABLE_TOLERANCES = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6}


@pytest.mark.unit
def test_table_is_read_with_its_machine_and_date():
    rows = tolerance_table()
    assert rows, "ngcrack/inputs/tolerance_table.csv is empty"
    assert {r["tol"] for r in rows} <= TABLE_TOLERANCES
    for r in rows:
        assert r["model"] == "strip" and r["Pe_low"] < r["Pe_high"]
        assert 1 <= r["order"] <= 10 and r["wake"] in ("auto", "on", "off")
        assert 3 * r["error"] <= r["tol"] * (1 + 1e-2)  # the safety factor (3-digit rounding)
    machine = next(line for line in tolerance_table_header() if line.startswith("machine:"))
    info = json.loads(machine.split(":", 1)[1])
    assert {"cpu", "cpus", "date", "ngsolve", "load_average"} <= set(info)
    # the default tolerance is met in every band the table holds (the CLI's default run)
    bands = {(r["condition"], r["faces"], r["zone"], r["lc"], r["nu"], r["Pe_low"]) for r in rows}
    met = {(r["condition"], r["faces"], r["zone"], r["lc"], r["nu"], r["Pe_low"]) for r in rows
           if r["tol"] == DEFAULT_TOLERANCE}
    assert bands == met, bands - met


@pytest.mark.unit
def test_choice_and_overrides():
    problem = nc.StripProblem(peclet=1.0)
    choice = tolerance_choice(problem, 1e-4)
    assert choice.source == "table" and choice.table_tol == 1e-4
    assert choice.peclet_band[0] <= 1.0 <= choice.peclet_band[1]
    assert 3 * choice.measured_error <= 1e-4
    disc = nc.Discretization.for_tolerance(problem, 1e-4)
    assert disc.order == choice.settings["order"] and disc.wake == choice.settings["wake"]
    assert set(choice.settings) == {"order", "wake", "tip_depth", "maxh", "wake_depth"}
    assert (disc.maxh, disc.wake_depth) == (choice.settings["maxh"], choice.settings["wake_depth"])
    assert nc.Discretization.for_tolerance(problem, 1e-4, order=7).order == 7  # explicit wins
    # an explicit option replaces its own setting only: the table's mesh stays under --order
    explicit = nc.Discretization.for_tolerance(problem, 1e-4, order=7)
    assert explicit.maxh == choice.settings["maxh"]
    assert nc.Discretization.for_tolerance(problem, 1e-4, maxh=0.5).maxh == 0.5
    # a tolerance between the tabulated ones takes the next tighter one
    assert tolerance_choice(problem, 3e-4).table_tol == 1e-4
    # the API's default is not the table's
    assert nc.Discretization().order == 5
    # looser tolerances never cost more dofs
    ndofs = [tolerance_choice(problem, t).ndof for t in (1e-2, 1e-3, 1e-4)]
    assert ndofs == sorted(ndofs)


@pytest.mark.unit
@pytest.mark.parametrize("tol", [0.0, -1e-4, 1e-7, 0.1, float("nan")])
def test_tol_outside_the_table_range_is_refused(tol):
    with pytest.raises(ValueError, match=r"tol = .* allowed range \[1e-06, 0.01\]"):
        tolerance_choice(nc.StripProblem(peclet=1.0), tol)


@pytest.mark.unit
def test_cases_outside_the_table_keep_the_default():
    low, high = TOLERANCE_RANGE
    for problem in (nc.TipProblem(), nc.StripProblem(peclet=1e9), nc.StripProblem(peclet=1e-6),
                    nc.StripProblem(peclet=1.0, cohesive_length=3e-4)):  # between the measured 1e-5 and 1e-2
        choice = tolerance_choice(problem, 1e-4)
        assert choice.source == "default" and choice.settings == {} and choice.note
        assert "note" in choice.summary()
    # the zone rows apply within a decade of the l_c/h they were measured at (1e-2 and 1e-5)
    measured = {r["lc"] for r in tolerance_table() if r["zone"] != "none"}
    assert measured == {1e-2, 1e-5}
    for lc in (1e-5, 3e-6, 1e-4, 1e-2, 1e-3):
        assert tolerance_choice(nc.StripProblem(peclet=1.0, cohesive_length=lc), 1e-3).source == "table", lc
    assert "within 1 decade" in tolerance_choice(nc.StripProblem(peclet=1e6, cohesive_length=2e-4), 1e-3).note
    # a band without a row at the tightest tolerance refuses it with the range it holds
    rows = tolerance_table()
    tight = {(r["condition"], r["faces"], r["zone"], r["nu"], r["Pe_low"], r["Pe_high"]) for r in rows
             if r["tol"] == low}
    lacking = [r for r in rows if (r["condition"], r["faces"], r["zone"], r["nu"], r["Pe_low"], r["Pe_high"])
               not in tight and r["zone"] == "none"]
    if not lacking:
        pytest.skip("every band of the table meets 1e-6")
    r = lacking[0]
    pe = (r["Pe_low"] * r["Pe_high"]) ** 0.5
    problem = nc.StripProblem(peclet=pe, condition=r["condition"], faces=r["faces"], poisson_ratio=r["nu"])
    with pytest.raises(ValueError, match=r"tighter than the tolerance table holds .* allowed range \["):
        tolerance_choice(problem, low)


@pytest.mark.unit
def test_poisson_ratio_rule_between_and_outside_the_measured_nu():
    """At a measured nu its own rows; between two, per Pe band and tolerance, the costlier row of
    the two (a key one of them lacks is dropped); outside, the nearest one's rows with a note."""
    from ngcrack.inputs.tolerance import _rows_at_nu

    def row(nu, tol, ndof, order, pe=(1.0, 10.0)):
        return {"nu": nu, "Pe_low": pe[0], "Pe_high": pe[1], "tol": tol, "ndof": ndof, "order": order}
    rows = [row(0.1, 1e-4, 5000, 4), row(0.1, 1e-3, 3000, 3), row(0.1, 1e-5, 9000, 6),
            row(0.45, 1e-4, 7000, 5), row(0.45, 1e-3, 2000, 2)]
    own, nus, note = _rows_at_nu(rows, 0.45, "case")
    assert own == rows[3:] and nus == (0.45,) and not note
    between, nus, note = _rows_at_nu(rows, 0.3, "case")
    assert nus == (0.1, 0.45) and not note
    assert sorted((r["tol"], r["ndof"]) for r in between) == [(1e-4, 7000), (1e-3, 3000)]  # no 1e-5 at 0.45
    outside, nus, note = _rows_at_nu(rows, 0.05, "case")
    assert outside == rows[:3] and nus == (0.1,) and "nu = 0.05 takes the choice measured at nu = 0.1" in note


@pytest.mark.integration
def test_cli_warns_outside_the_measured_poisson_ratios(capsys):
    """A nu outside the range the table measured for the case takes the nearest one's choice,
    ``verified`` false, and the run says so on stderr."""
    nus = sorted({r["nu"] for r in tolerance_table() if r["zone"] == "none"})
    nu = 0.49 if nus[-1] < 0.49 else 0.0
    choice = tolerance_choice(nc.StripProblem(peclet=1.0, poisson_ratio=nu), 1e-3)
    assert choice.source == "table" and not choice.verified and choice.summary()["verified"] is False
    assert choice.table_nu == (nus[-1] if nu == 0.49 else nus[0],)
    assert tolerance_choice(nc.StripProblem(peclet=1.0, poisson_ratio=nus[0]), 1e-3).verified
    assert main(["run", "--Pe", "1", "--nu", str(nu), "--tol", "1e-3", "--json", "--quiet", "--no-tip-fields"]) == 0
    out, err = capsys.readouterr()
    assert "warning: --tol 0.001 is not verified here: plane stress, immersed faces, zone none: the table" in err
    assert json.loads(out)["tol_choice"]["verified"] is False


@pytest.mark.integration
def test_cli_explicit_order_wins_and_json_records_the_choice(capsys):
    rc = main(["run", "--Pe", "1", "--order", "2", "--json", "--quiet", "--no-tip-fields"])
    out, _ = capsys.readouterr()
    assert rc == 0
    obj = json.loads(out)
    assert obj["order"] == 2 and obj["tol"] == 1e-4
    assert obj["tol_choice"]["source"] == "table" and obj["tol_choice"]["order"] != 2
    assert obj["tol_overridden"] == ["--order"] and obj["tol_used"] is False
    # the table's choice is replaced, not merged: the run is Discretization(order=2)
    direct = nc.solve(nc.StripProblem(peclet=1.0), nc.Discretization(order=2), snapshot=False, keep_solution=False)
    assert obj["ndof"] == direct.ndof and obj["J_over_Je"] == pytest.approx(direct.J_over_Je, rel=1e-12)
    # --inverse does not replace it
    rc = main(["run", "--Pe", "1", "--inverse", "umfpack", "--json", "--quiet", "--no-tip-fields"])
    obj = json.loads(capsys.readouterr()[0])
    assert rc == 0 and obj["tol_used"] is True and obj["tol_overridden"] == ["--inverse"]
    assert obj["order"] == tolerance_choice(nc.StripProblem(peclet=1.0), 1e-4).settings["order"]


@pytest.mark.integration
def test_cli_default_run_takes_the_table_choice(capsys):
    rc = main(["run", "--Pe", "0.1", "--json", "--quiet", "--no-tip-fields"])
    out, _ = capsys.readouterr()
    assert rc == 0
    obj = json.loads(out)
    expected = tolerance_choice(nc.StripProblem(peclet=0.1), 1e-4)
    assert obj["order"] == expected.settings["order"] and obj["tol_overridden"] == []
    assert obj["tol_choice"] == json.loads(json.dumps(expected.summary()))


@pytest.mark.integration
def test_cli_warns_where_the_table_does_not_hold_the_case(capsys, tmp_path):
    """A case outside the table (here Pe below its bands) is solved with Discretization(),
    which nothing measured for --tol: a warning says so, even with --quiet; none where the table
    holds the case, where an accuracy option replaced the table, or with --error-estimate."""
    warning = "ngcrack: warning: --tol 0.001 is not verified here: plane stress, immersed faces, zone none: Pe = 1e-05"
    common = ["--json", "--quiet", "--no-tip-fields", "--tol", "1e-3"]
    assert main(["run", "--Pe", "1e-5", *common]) == 0
    out, err = capsys.readouterr()
    assert warning in err and json.loads(out)["tol_choice"]["source"] == "default"
    for argv in (["--Pe", "1"], ["--Pe", "1e-5", "--order", "2"], ["--Pe", "1e-5", "--error-estimate"]):
        assert main(["run", *argv, *common]) == 0
        assert "is not verified" not in capsys.readouterr()[1], argv
    assert main(["sweep", "--Pe", "1e-5:1e-2:1", "--tol", "1e-3", "--order", "1", "--quiet",
                 "--store", str(tmp_path / "s.h5")]) == 0
    assert "is not verified" not in capsys.readouterr()[1]  # --order replaces the table
    assert main(["sweep", "--Pe", "1e-5:1e-2:1", "--tol", "1e-3", "--quiet", "--store", str(tmp_path / "t.h5")]) == 0
    err = capsys.readouterr()[1]
    assert "ngcrack: warning: --tol 0.001 is not verified at 2 of 4 points (the first: plane stress" in err


@pytest.mark.integration
@pytest.mark.parametrize("tol", ["0", "1e-8"])
def test_cli_bad_tol_is_an_input_error(tol, capsys):
    assert main(["run", "--Pe", "1", "--tol", tol]) == 2
    _, err = capsys.readouterr()
    assert "--tol = " in err and "allowed range [1e-06, 0.01]" in err and len(err.strip().splitlines()) == 1


def _reference_cases():
    with open(DATA) as fh:
        return json.load(fh)["cases"]


@pytest.mark.verification
@pytest.mark.parametrize("case", _reference_cases(), ids=lambda c: c["id"])
def test_table_choice_meets_its_tolerance(case, solved):
    """The choice at 1e-4 and 1e-3 against the converged reference (order 8, wake on, length 80;
    with a zone order 7) of benchmarks/results/defaults.csv / tolerance_errors.csv, and, at a
    Poisson ratio between the measured ones (the choice: the costlier of the two around it), of
    tolerance_references_nu.csv."""
    kw = {"cohesive_length": case["lc"], "zone": case["zone"]} if case.get("zone") else {}
    problem = nc.StripProblem(peclet=case["Pe"], condition=case["condition"], faces=case["faces"],
                              poisson_ratio=case.get("nu", 0.2414), **kw)
    for tol in (1e-4, 1e-3):
        choice = tolerance_choice(problem, tol)
        assert choice.source == "table" and choice.verified
        result = solved(problem, nc.Discretization.for_tolerance(problem, tol), snapshot=False)
        error = abs(result.J_over_Je - case["J_reference"])
        assert error <= tol, (tol, choice, error)


@pytest.mark.unit
def test_zone_j_star_mismatch_beyond_tol_is_flagged():
    from ngcrack.analysis.checks import flag_codes, result_flags

    def codes(**kw):
        return flag_codes(result_flags(J_domains=[0.68, 0.68], J_star=0.6782, J_domain_mean=0.6799, spread=1e-6,
                                       **kw))
    assert "tol_unverified" in codes(zone="impermeable", tol=1e-4)
    assert "tol_unverified" not in codes(zone="impermeable", tol=1e-2)
    assert "tol_unverified" not in codes(zone="impermeable")  # no tolerance stated
    assert "tol_unverified" not in codes(zone=None, tol=1e-4)  # one J* without a zone
    assert nc.Discretization.for_tolerance(nc.StripProblem(peclet=1.0), 1e-3).tol == 1e-3
    with pytest.raises(ValueError, match="tol = 0.5 is outside the allowed range"):
        nc.Discretization(tol=0.5)


@pytest.mark.verification
def test_zone_choice_that_misses_its_tolerance_is_flagged(solved):
    """Without the circle around the tip (``tip_patch="off"``, as before it) the impermeable zone at
    Pe = 0.3, l_c/h = 1e-5 missed 1e-4 at the table's order 4 (J*_tip depends on the tip patch,
    docs/notes/accuracy.md); the result says so.  With the default circle it meets it (the
    reference: order 6 with the circle, benchmarks/results/tip_patch.csv)."""
    problem = nc.StripProblem(peclet=0.3, faces="not-immersed", zone="impermeable", cohesive_length=1e-5)
    off = solved(problem, nc.Discretization.for_tolerance(problem, 1e-4, order=4, tip_patch="off"), snapshot=False)
    assert "tol_unverified" in [f.split(":")[0] for f in off.flags]
    assert abs(off.J_over_Je - off.J_domain_over_Je) > 1e-4
    reference = 0.6798723  # tip_patch.csv, Pe = 0.3: J_reference
    assert abs(off.J_over_Je - reference) > 1e-3
    patched = solved(problem, nc.Discretization.for_tolerance(problem, 1e-4, order=4), snapshot=False)
    assert abs(patched.J_over_Je - reference) < 1e-4 and "tol_unverified" not in str(patched.flags)


@pytest.mark.verification
def test_tol_meets_its_tolerance_at_a_low_poisson_ratio():
    """``--tol 1e-4`` at nu = 0.1, Pe = 1e5, immersed faces, plane stress (where the nu = 0.2414
    choice, measured at that nu only, was taken before the table had nu) within 1e-4 of a converged value
    solved independently of the table's reference (length 320 instead of 80, orders 8 and 9, which
    must agree to 1e-5 for it to count as converged)."""
    problem = nc.StripProblem(peclet=1e5, faces="immersed", condition="stress", poisson_ratio=0.1)
    choice = tolerance_choice(problem, 1e-4)
    assert choice.source == "table" and choice.verified and 0.1 in choice.table_nu, choice

    def solve(disc):
        return nc.solve(problem, disc, snapshot=False, keep_solution=False).J_over_Je
    converged = [solve(nc.Discretization(order=p, wake="on", length=320.0)) for p in (8, 9)]
    assert abs(converged[1] - converged[0]) <= 1e-5, converged
    error = abs(solve(nc.Discretization.for_tolerance(problem, 1e-4)) - converged[1])
    assert error <= 1e-4, (choice, error)
