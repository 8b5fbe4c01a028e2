"""Convergence in the element order, the convergence table and CLI, and the error bar J_error.

Exponential convergence in p needs a mesh that resolves everything that is not smooth:
the crack-tip singularity by geometric refinement deep enough for the highest order
(``tip_depth=1e-7``) and, for a fast crack (l_ss << h), the solvent boundary layer that
trails along the crack faces (the wake layers, ``wake="on"``).  On the default mesh
(plane stress: no wake layers, tip to 1e-3 min(h, l_ss)) J*/J_e at Pe = 1e4 stops
improving at ~1e-5 from order 5 on (measured; that is what the default is meant for:
1e-4).  The reference of each study is order 8 on the same mesh.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

import ngcrack as nc
from ngcrack.cli.main import main
from ngcrack.studies.convergence import ConvergenceTable, convergence, estimate_error, parse_int_range

RESOLVED = {"tip_depth": 1e-7}
"""A mesh on which p-convergence is exponential up to order 8 (Pe <= 1, l_ss >= h)."""
RESOLVED_FAST = {"tip_depth": 1e-7, "wake": "on"}
"""The same for a fast crack: the crack-face wake layers resolve the solvent boundary layer."""


def _order_study(pe, faces, mesh, orders=(2, 4, 6, 8), **problem):
    return convergence(nc.StripProblem(peclet=pe, faces=faces, **problem),
                       nc.Discretization(**mesh), study="order", values=list(orders))


def _assert_exponential(table: ConvergenceTable):
    """error(p) / error(p + 2) >= 10 for p = 2, 4 against the order-8 entry."""
    err = dict(zip(table.values.tolist(), table.error.tolist()))
    for p in (2, 4):
        assert err[p] >= 10 * err[p + 2], (p, err)


@pytest.mark.verification
@pytest.mark.parametrize("faces", ["immersed", "not-immersed"])
def test_exponential_in_order_pe1(faces):
    # measured (immersed): errors 1.0e-4, 8.7e-7, 2.4e-8 at p = 2, 4, 6
    table = _order_study(1.0, faces, RESOLVED)
    _assert_exponential(table)
    assert table.error[-1] == 0 and np.isnan(table.difference[0])
    assert np.all(np.diff(table.ndof) > 0)


@pytest.mark.verification
@pytest.mark.slow
@pytest.mark.parametrize("faces", ["immersed", "not-immersed"])
def test_exponential_in_order_pe1e4(faces):
    # measured: immersed 2.9e-3, 2.3e-4, 2.3e-6; not immersed 2.2e-3, 2.0e-4, ~6e-7 (p = 2, 4, 6)
    _assert_exponential(_order_study(1e4, faces, RESOLVED_FAST))


@pytest.mark.verification
@pytest.mark.slow
def test_order_convergence_with_cohesive_zone_pe1e4():
    """The nonlinear permeable zone, immersed, l_c/h = 1e-5 at Pe = 1e4: J*_tip and
    delta_f converge in order too (default mesh, which grades the tip to l_c and has
    the zone's layers).  Measured errors against order 8: 6.0e-5, 2.0e-5, 6.5e-9 at
    p = 2, 4, 6 (the displacement order p + 2 makes p = 2 already good; the rate
    shows from p = 4 on)."""
    table = _order_study(1e4, "immersed", {}, orders=(2, 4, 6, 8), cohesive_length=1e-5)
    err = dict(zip(table.values.tolist(), table.error.tolist()))
    assert err[2] > err[4] >= 100 * err[6], err
    assert np.all(np.isfinite(table.delta_tip_norm))
    d = dict(zip(table.values.tolist(), table.delta_error.tolist()))
    assert d[2] > d[4] > d[6]


@pytest.mark.integration
def test_table_files_and_plot(tmp_path):
    import h5py

    table = convergence(nc.StripProblem(peclet=1.0), nc.Discretization(order=2), study="tip",
                        values=[1, 2])
    assert table.parameter == "tip_levels" and list(table.orders) == [2, 2]
    rows = table.rows()
    assert [r["value"] for r in rows] == [1, 2] and rows[0]["difference"] is None
    text = table.to_csv(tmp_path / "t.csv").read_text().splitlines()
    assert text[0].split(",") == list(ConvergenceTable.COLUMNS) and len(text) == 3
    with h5py.File(table.to_hdf5(tmp_path / "t.h5")) as h5:
        assert h5.attrs["study"] == "tip"
        np.testing.assert_array_equal(h5["convergence/J_over_Je"][()], table.J_over_Je)
        assert json.loads(h5.attrs["problem"])["peclet"] == 1.0
    table.plot(tmp_path / "t.png")
    assert (tmp_path / "t.png").stat().st_size > 1000


@pytest.mark.verification
def test_length_study_of_the_tip_model_varies_the_radius():
    """The length study of the crack-tip model varies the radius R; the truncation error falls
    like l_ss/R: against R = 160, error(10)/error(40) = 5 for an exact 1/R law (measured 4.70 at
    order 2, 4.63 at order 3), and the 1/R extrapolation to R = inf meets the closed form
    J*/J_e = 2(1+nu)/3 of the undrained K-field far away (6.2), (B.3) (measured 2.5e-4 off)."""
    from ngcrack.physics.limits import fast_limit

    table = convergence(nc.TipProblem(), nc.TipDiscretization(order=2), study="length",
                        values=[10.0, 40.0, 160.0])
    assert table.parameter == "radius" and list(table.values) == [10.0, 40.0, 160.0]
    assert 4.0 < table.error[0] / table.error[1] < 5.5, table.error
    j40, j160 = table.J_over_Je[1], table.J_over_Je[2]
    extrapolated = j160 + (j160 - j40) / 3.0  # J(R) = J_inf - c/R
    assert extrapolated == pytest.approx(fast_limit(0.2414, "stress"), abs=1e-3)


@pytest.mark.unit
def test_parse_int_range():
    assert parse_int_range("1:8") == list(range(1, 9))
    assert parse_int_range("2,4,6") == [2, 4, 6]
    for bad in ("0:3", "x", "5:3", "1:11", ""):
        with pytest.raises(ValueError, match="--orders"):
            parse_int_range(bad)


@pytest.mark.integration
def test_cli_convergence_json(capsys, tmp_path):
    rc = main(["convergence", "--Pe", "1", "--orders", "1:2", "--json", "-q",
               "--csv", str(tmp_path / "c.csv"), "--output", str(tmp_path / "c.h5")])
    out, err = capsys.readouterr()
    assert rc == 0, err
    assert out.count("\n") == 1
    rows = json.loads(out)
    assert [r["order"] for r in rows] == [1, 2]
    for r in rows:  # each entry is the solve at that order, as the API gives it
        assert {"order", "ndof", "J_over_Je", "wall_s", "error", "difference"} <= set(r)
        direct = nc.solve(nc.StripProblem(peclet=1.0), nc.Discretization(order=r["order"]),
                          keep_solution=False, snapshot=False)
        assert r["J_over_Je"] == pytest.approx(direct.J_over_Je, rel=1e-12) and r["ndof"] == direct.ndof
    assert rows[0]["error"] == pytest.approx(abs(rows[0]["J_over_Je"] - rows[1]["J_over_Je"]), rel=1e-12)
    import csv

    import h5py

    with open(tmp_path / "c.csv", newline="") as fh:
        assert [float(r["J_over_Je"]) for r in csv.DictReader(fh)] == [r["J_over_Je"] for r in rows]
    with h5py.File(tmp_path / "c.h5") as h5:
        assert h5["convergence/J_over_Je"][()].tolist() == [r["J_over_Je"] for r in rows]


@pytest.mark.integration
def test_cli_convergence_table(capsys):
    rc = main(["convergence", "--Pe", "1", "--orders", "1,2", "-q"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    lines = out.splitlines()
    assert "ndof" in lines[0] and len(lines) == 4


@pytest.mark.integration
@pytest.mark.parametrize("argv, word", [
    (["--orders", "0:3"], "--orders"),
    (["--orders", "a"], "--orders"),
    (["--order", "3"], "--order"),
    (["--study", "tip", "--orders", "1:2"], "--orders"),
    (["--study", "length", "--values", "1"], "--length"),
    (["--study", "nope"], "--study"),
    (["--error-estimate"], "--error-estimate"),
])
def test_cli_convergence_bad_input(refused, argv, word):
    refused(["convergence", "--Pe", "1", *argv], word)


@pytest.mark.integration
def test_run_error_estimate_json_and_file(capsys, tmp_path):
    path = tmp_path / "r.h5"
    rc = main(["run", "--Pe", "1", "--order", "2", "--error-estimate", "--json", "-q",
               "--no-tip-fields", "-o", str(path)])
    out, err = capsys.readouterr()
    assert rc == 0, err
    obj = json.loads(out)
    # the bar covers the true error (converged J*/J_e at Pe = 1, immersed: 0.6993802, the
    # reference of benchmarks/results/defaults.csv), and is not vacuous: measured
    # |error| = 9.8e-5 against J_error = 2.6e-4 (ratio 0.37) at order 2
    true_error = abs(obj["J_over_Je"] - 0.6993802)
    assert true_error <= obj["J_error"] <= 10 * true_error, (true_error, obj["J_error"])
    # the CLI reports what the API computes for the same inputs
    problem, disc = nc.StripProblem(peclet=1.0), nc.Discretization(order=2)
    api = estimate_error(problem, disc, nc.solve(problem, disc, keep_solution=False, snapshot=False))[0]
    assert obj["J_error"] == pytest.approx(api, rel=1e-9)
    again = nc.load_result(path)
    assert again.J_error == pytest.approx(obj["J_error"], rel=0, abs=0)
    rc = main(["run", "--Pe", "1", "--order", "2", "--json", "-q", "--no-tip-fields"])
    out, _ = capsys.readouterr()
    assert json.loads(out)["J_error"] is None


@pytest.mark.integration
def test_sweep_error_estimate_in_table(tmp_path):
    store = tmp_path / "s.h5"
    nc.sweep(nc.grid(Pe="1"), store=store, discretization=nc.Discretization(order=2),
             error_estimate=True, progress=False)
    table = nc.sweep_table(store)
    # the same bar as one run of the same point (order 2, Pe = 1: 2.6e-4, see above)
    problem, disc = nc.StripProblem(peclet=1.0), nc.Discretization(order=2)
    direct = estimate_error(problem, disc, nc.solve(problem, disc, keep_solution=False, snapshot=False))[0]
    assert table["J_error"].shape == (1,)
    assert table["J_error"][0] == pytest.approx(direct, rel=1e-9) and direct > 1e-5


@pytest.mark.verification
def test_error_bar_covers_the_true_error():
    """J_error (3 |J*(p+1, 8 more tip levels) - J*(p)|) on the default mesh against a
    converged reference (order 6, tip to 1e-7: within 3e-8 of that of
    benchmarks/dofs_to_accuracy.py), at Pe = 1, both faces, p = 2, 5 (at p = 5 the
    error, ~1e-6, is the tip grading's, which one more order alone does not see)."""
    reference = nc.Discretization(order=6, tip_depth=1e-7)
    for faces in ("immersed", "not-immersed"):
        problem = nc.StripProblem(peclet=1.0, faces=faces)
        exact = nc.solve(problem, reference, keep_solution=False, snapshot=False).J_over_Je
        for p in (2, 5):
            r = nc.solve(problem, nc.Discretization(order=p), keep_solution=False, snapshot=False)
            bar, _ = estimate_error(problem, nc.Discretization(order=p), r)
            assert abs(r.J_over_Je - exact) <= bar, (faces, p, abs(r.J_over_Je - exact), bar)


@pytest.mark.integration
def test_table_names_the_difference_from_finest_and_the_estimate(tmp_path):
    """The ``error`` column is the difference from the finest entry (kept under its old name, the
    CSV contract), also as ``difference_from_finest``; ``error_estimate`` is J_error where the
    study computed it (NaN/empty otherwise); the plot's axis says what is plotted."""
    problem = nc.StripProblem(peclet=1.0)
    table = convergence(problem, nc.Discretization(), study="order", values=[1, 2], error_estimate=True)
    np.testing.assert_array_equal(table.difference_from_finest, table.error)
    direct = estimate_error(problem, nc.Discretization(order=1))[0]
    assert table.error_estimate[0] == pytest.approx(direct, rel=1e-9)
    rows = table.rows()
    assert rows[0]["difference_from_finest"] == rows[0]["error"] and rows[1]["error_estimate"] > 0
    ax = table.plot(tmp_path / "t.png")
    assert ax.get_ylabel() == "difference in $J^*/J_e$ and its error estimate"
    assert any("finest" in t.get_text() for t in ax.get_legend().get_texts())
    plain = convergence(problem, nc.Discretization(), study="order", values=[1, 2])
    assert np.all(np.isnan(plain.error_estimate)) and plain.rows()[0]["error_estimate"] is None
    assert plain.plot().get_ylabel() == "difference in $J^*/J_e$"
    header = plain.to_csv(tmp_path / "t.csv").read_text().splitlines()[0].split(",")
    assert {"error", "difference_from_finest", "error_estimate"} <= set(header)
