"""``ngcrack run --law gel``: the finite-strain gel strip on the command line (ngcrack.cli.gel_run)."""

from __future__ import annotations

import json

import pytest

from ngcrack.cli.main import main
from ngcrack.physics.gel import GelLaw, slow_limit

pytestmark = pytest.mark.integration

GEL_KEYS = {"law", "stretch", "N_Omega", "chi", "lam0", "nu", "J_over_Je", "J_linear_over_Je", "J_spread", "J_error",
            "load_steps", "newton_iterations", "tip", "notch_radius", "tip_levels", "tip_regularisation"}
USUAL_KEYS = {"model", "condition", "faces", "Pe", "strain", "order", "J_domains", "ndof", "wall_s"}


def test_a_gel_run_reports_its_keys_between_the_slow_and_linear_bounds(capsys):
    """lam = 1.2, Pe = 1, plane stress, immersed, sharp tip, order 2 (1 for J_error, the linear strip
    at 4): J*/J_e = 0.74205 lies above the linear strip's 0.69942 and the exact slow limit 0.71143
    (W_drained/W_undrained) and below 1 (the undrained strip)."""
    assert main(["run", "--law", "gel", "--stretch", "1.2", "--Pe", "1", "--order", "2", "--json", "-q"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert GEL_KEYS | USUAL_KEYS <= set(out)
    assert out["law"] == "gel" and out["stretch"] == 1.2 and out["strain"] == pytest.approx(0.2, abs=1e-15)
    law = GelLaw(N_Omega=1e-3, chi=0.2)
    assert out["nu"] == law.nu and out["lam0"] == law.lam0 and out["tip"] == "sharp" and out["notch_radius"] == 0.0
    J = out["J_over_Je"]
    assert max(out["J_linear_over_Je"], slow_limit(law, 1.2, "stress")) < J < 1.0
    assert J == pytest.approx(0.742047, abs=2e-3)  # docs/notes/gel.md: lam = 1.1 ... 1.3 at order 3
    assert out["J_linear_over_Je"] == pytest.approx(0.699422, abs=1e-4)
    assert 0 < out["J_error"] < 1e-2 and out["J_spread"] < 1e-3
    assert out["load_steps"] >= 1 and out["newton_iterations"] >= out["load_steps"]


@pytest.mark.parametrize("argv, message", [
    (["--law", "gel", "--stretch", "0.9", "--Pe", "1"], "stretch = 0.9 is outside the allowed range (1, 2]"),
    (["--law", "gel", "--stretch", "2.1", "--Pe", "1"], "stretch = 2.1 is outside the allowed range (1, 2]"),
    (["--law", "gel", "--stretch", "1.8", "--Pe", "1", "--faces", "not-immersed"],
     "stretch = 1.8 is outside the allowed range (1, 1.5]"),
    (["--law", "gel", "--model", "tip", "--stretch", "1.2"], "--law gel is not yet available for --model tip"),
    (["--law", "gel", "--model", "sheet", "--stretch", "1.2", "--Pe", "1"], "not yet available for --model sheet"),
    (["--stretch", "1.2", "--Pe", "1"], "--stretch applies only to --law gel"),
    (["--law", "gel", "--Pe", "1"], "required: --stretch"),
    (["--law", "gel", "--stretch", "1.2", "--Pe", "1e5"],
     "--Pe = 100000.0 is outside the allowed range [0.001, 10000]"),
    (["--law", "gel", "--stretch", "1.2", "--Pe", "1", "--lc", "0.1"], "--lc does not apply to --law gel"),
    # the options of the sheet, the zone and the linear strip's accuracy are refused, not ignored
    (["--law", "gel", "--stretch", "1.2", "--Pe", "1", "--surface-layer", "0.5"],
     "--surface-layer does not apply to --law gel"),
    (["--law", "gel", "--stretch", "1.2", "--Pe", "1", "--memory-limit", "4"], "--memory-limit does not apply"),
    (["--law", "gel", "--stretch", "1.2", "--Pe", "1", "--wake", "on"], "--wake does not apply to --law gel"),
    (["--law", "gel", "--stretch", "1.2", "--Pe", "1", "--tol", "1e-3"], "--tol does not apply to --law gel"),
    (["--law", "gel", "--stretch", "1.2", "--Pe", "1", "--displacement-offset", "2"],
     "--displacement-offset does not apply to --law gel"),
    (["--law", "gel", "--stretch", "1.2", "--Pe", "1", "--inverse", "nope"], "--inverse"),
])
def test_bad_gel_input_is_one_line_and_exit_2(argv, message, capsys):
    assert main(["run", *argv, "--json"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and lines[0].startswith("ngcrack: error:")


def test_strain_gives_the_stretch():
    """--strain EPS stays the gel's lam - 1."""
    import argparse

    from ngcrack.cli.gel_run import build_gel
    from ngcrack.cli.main import build_parser

    args = build_parser("run").parse_args(["run", "--law", "gel", "--strain", "0.3", "--Pe", "1"])
    problem, disc = build_gel(args)
    assert problem.stretch == 1.3 and disc.order == 3 and isinstance(args, argparse.Namespace)
    args = build_parser("run").parse_args(["run", "--law", "gel", "--strain", "0.3", "--Pe", "1", "--inverse", "auto"])
    assert build_gel(args)[1].inverse == "auto"  # taken, not dropped (the gel's default is umfpack)


def test_a_gel_run_writes_its_result_and_a_stalled_one_its_last_converged_stretch(tmp_path, monkeypatch, capsys):
    """--output writes the gel's Result (HDF5, its outcome in /gel); when the stepping stalls (here made
    to: the far field's potential is NaN beyond lam = 1.3) the result at the last converged stretch is
    written, flagged stretch_not_reached, and the exit status is 1."""
    import math

    import ngcrack
    import ngcrack.models.gel_strip as gel_strip

    path = tmp_path / "gel.h5"
    argv = ["run", "--law", "gel", "--stretch", "1.5", "--Pe", "1", "--order", "2", "--tip-levels", "2", "-q",
            "--output", str(path)]
    assert main(argv[:4] + ["1.2"] + argv[5:]) == 0
    written = ngcrack.load_result(path)
    assert written.problem.stretch == 1.2 and written.gel.path_stretch[-1] == 1.2 and written.J_error > 0
    real = gel_strip.far_potential
    monkeypatch.setattr(gel_strip, "far_potential", lambda lam: real(lam) if lam <= 1.3 else math.nan)
    monkeypatch.setattr(gel_strip, "MIN_STEP", 0.05)
    path.unlink()
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert "load stepping stopped at lambda = 1.25" in err and "wrote the last converged stretch, lam = 1.25" in err
    stalled = ngcrack.load_result(path)
    assert stalled.problem.stretch == 1.25 and stalled.flags[0].startswith("stretch_not_reached: asked for lam = 1.5")
    assert stalled.gel.path_stretch == [1.25] and stalled.gel.path_J_over_Je == [stalled.J_over_Je]


def test_a_gel_sweep_stores_its_points_and_refuses_the_linear_options(tmp_path, capsys):
    store = str(tmp_path / "gel.sqlite")
    assert main(["sweep", "--law", "gel", "--strain", "0.1", "--Pe", "1,10", "--order", "2", "--tip-levels", "2",
                 "--store", store, "--json", "-q"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [row["Pe"] for row in rows] == [1.0, 10.0] and all(row["law"] == "gel" for row in rows)
    assert rows[0]["stretch"] == 1.1 and rows[0]["J_over_Je"] > rows[0]["J_linear_over_Je"]
    for argv, message in ((["--nu", "0.3"], "--nu does not apply to --law gel"),
                          (["--lc", "0.1"], "--lc does not apply to --law gel"),
                          (["--stretch", "1.1"], "not both")):
        assert main(["sweep", "--law", "gel", "--strain", "0.1", "--Pe", "1", "--store", store, *argv]) == 2
        assert message in capsys.readouterr().err
    assert main(["sweep", "--chi", "0.3", "--Pe", "1", "--store", store]) == 2
    assert "--chi applies only to --law gel" in capsys.readouterr().err


def test_a_gel_convergence_study_runs_in_the_order(capsys):
    assert main(["convergence", "--law", "gel", "--stretch", "1.1", "--Pe", "1", "--orders", "1,2",
                 "--tip-levels", "2", "--json", "-q"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [row["order"] for row in rows] == [1, 2] and rows[0]["KI_over_Ke"] is None
    assert abs(rows[0]["J_over_Je"] - rows[1]["J_over_Je"]) < 5e-3  # order 1 is 1.3e-3 off at lam = 1.1
