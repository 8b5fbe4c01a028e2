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
