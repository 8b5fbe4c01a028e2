"""The ``ngcrack`` command line: clean JSON on stdout, one-line errors, exit status."""

from __future__ import annotations

import ast
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

import ngcrack
from ngcrack.cli.main import main
from ngcrack.fem.solver import SolveError

pytestmark = pytest.mark.integration

FAST = ["--order", "2"]
REQUIRED_KEYS = {"J_over_Je", "KI_over_Ke", "ndof", "wall_s", "model", "condition", "faces",
                 "Pe", "nu", "strain", "order", "J_spread", "flags"}


def _one_json_object(text: str) -> dict:
    assert text.endswith("\n") and text.count("\n") == 1, f"expected one line, got {text!r}"
    obj = json.loads(text)
    assert isinstance(obj, dict)
    return obj


def _check_summary(obj: dict, problem=None, **inputs):
    """The keys, their types, the inputs echoed, and (given the ``problem``) the numbers of the
    API's solve of the same problem at the same order (``FAST``)."""
    assert REQUIRED_KEYS <= set(obj), REQUIRED_KEYS - set(obj)
    for key in ("J_over_Je", "KI_over_Ke", "wall_s", "J_spread"):
        assert isinstance(obj[key], float) and math.isfinite(obj[key]), (key, obj[key])
    assert isinstance(obj["ndof"], int) and obj["ndof"] > 0
    for key, value in inputs.items():
        assert obj[key] == value, (key, obj[key], value)
    if problem is not None:
        direct = ngcrack.solve(problem, ngcrack.Discretization(order=2), keep_solution=False,
                               snapshot=False)
        for key in ("J_over_Je", "KI_over_Ke", "J_spread"):
            assert obj[key] == pytest.approx(getattr(direct, key), rel=1e-10), key
        assert obj["ndof"] == direct.ndof


def test_run_json_in_process(capsys):
    rc = main(["run", "--Pe", "10", "--faces", "not-immersed", "--json", *FAST])
    out, err = capsys.readouterr()
    assert rc == 0, err
    obj = _one_json_object(out)
    _check_summary(obj, ngcrack.StripProblem(peclet=10.0, faces="not-immersed"), model="strip",
                   condition="stress", faces="not-immersed", Pe=10.0, nu=0.2414, strain=1e-3, order=2)
    assert "output" not in obj
    assert "Traceback" not in err


def test_run_json_subprocess_stdout_is_clean(tmp_path):
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    proc = subprocess.run([sys.executable, "-m", "ngcrack.cli.main", "run", "--Pe", "1",
                           "--condition", "strain", "--nu", "0.3", "--json", *FAST],
                          cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    obj = _one_json_object(proc.stdout)
    _check_summary(obj, ngcrack.StripProblem(peclet=1.0, condition="strain", poisson_ratio=0.3),
                   condition="strain", faces="immersed", Pe=1.0, nu=0.3, order=2)


def test_console_ends_the_process_with_its_outputs_complete(tmp_path):
    """The console script (ngcrack.cli.main.console) ends with stdout, stderr and the HDF5 file
    complete, and the status is main's, for a solve and for bad input."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    out = tmp_path / "run.h5"
    proc = subprocess.run([sys.executable, "-m", "ngcrack.cli", "run", "--Pe", "1", "--json", *FAST,
                           "--output", str(out)], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0, proc.stderr
    obj = _one_json_object(proc.stdout)
    loaded = ngcrack.load_result(out)
    assert loaded.J_over_Je == obj["J_over_Je"] and obj["output"] == str(out)
    bad = subprocess.run([sys.executable, "-m", "ngcrack.cli", "run", "--Pe", "-1"], env=env,
                         capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and bad.stdout == "" and "--Pe" in bad.stderr


def test_a_closed_stdout_ends_quietly_with_141(tmp_path):
    """``ngcrack sweep ... | head``: the reader of stdout gone before the rows are printed, the
    command ends with 141 (128 + SIGPIPE) and no traceback; the store is complete."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    store = tmp_path / "s.h5"
    proc = subprocess.Popen([sys.executable, "-m", "ngcrack.cli", "sweep", "--Pe", "1e-2:1e2:3", *FAST,
                             "--store", str(store)], cwd=tmp_path, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    assert proc.stdout is not None
    proc.stdout.close()  # before the sweep's first row: every write to stdout fails
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 141, err
    assert "Traceback" not in err and "BrokenPipe" not in err, err
    assert len(ngcrack.sweep_table(store)["J_over_Je"]) == 13


def test_cpp_output_on_fd1_goes_to_stderr(capfd, monkeypatch):
    """NGSolve prints from C++ straight to file descriptor 1: it must not reach stdout."""
    real_solve = ngcrack.solve

    def chatty_solve(*args, **kwargs):
        os.write(1, b"chatter from C++\n")
        print("chatter from Python")
        return real_solve(*args, **kwargs)

    monkeypatch.setattr(ngcrack.api, "solve", chatty_solve)
    rc = main(["run", "--Pe", "3", "--json", "--quiet", *FAST])
    out, err = capfd.readouterr()
    assert rc == 0, err
    _one_json_object(out)
    assert "chatter from C++" in err and "chatter from Python" in err


def test_run_text_summary(capsys):
    rc = main(["run", "--Pe", "10", *FAST])
    out, err = capsys.readouterr()
    assert rc == 0, err
    assert "J*/J_e" in out and "K_I/K_e" in out and "ndof" in out and "slow" in out
    assert 3 <= len(out.strip().splitlines()) <= 8
    # the numbers printed: the solve's J*/J_e and the closed-form limits (C.3), (6.2)
    direct = ngcrack.solve(ngcrack.StripProblem(peclet=10.0), ngcrack.Discretization(order=2),
                           keep_solution=False, snapshot=False)
    assert f"J*/J_e   = {direct.J_over_Je:.6f}" in out, out
    assert f"J*/J_e slow {1 / (2 * (1 - 0.2414)):.6f}, fast {2 * (1 + 0.2414) / 3:.6f}" in out, out


def test_output_file_is_loadable(tmp_path, capsys):
    target = tmp_path / "run.h5"
    rc = main(["run", "--Pe", "2", "--json", "--output", str(target), *FAST])
    out, err = capsys.readouterr()
    assert rc == 0, err
    obj = _one_json_object(out)
    assert obj["output"] == str(target)
    result = ngcrack.load_result(target)
    assert result.J_over_Je == obj["J_over_Je"]
    assert result.ndof == obj["ndof"]
    assert result.problem == ngcrack.StripProblem(peclet=2.0)
    assert result.discretization.order == 2
    assert result.fields is not None and len(result.fields.coefficients) == result.ndof
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.h5"]


BAD_INPUTS = [
    (["--nu", "0.5"], "--nu", "[0, 0.5)"),
    (["--nu", "-0.01"], "--nu", "[0, 0.5)"),
    (["--Pe", "0"], "--Pe", "[1e-10, 1e+12]"),
    (["--Pe", "-1"], "--Pe", "[1e-10, 1e+12]"),
    (["--Pe", "nan"], "--Pe", "[1e-10, 1e+12]"),
    (["--Pe", "inf"], "--Pe", "[1e-10, 1e+12]"),
    (["--Pe", "-inf"], "--Pe", "[1e-10, 1e+12]"),
    (["--Pe", "1e14"], "--Pe", "linear solve fails"),
    (["--Pe", "abc"], "--Pe", "not a number"),
    (["--strain", "0"], "--strain", "[1e-12, 1]"),
    (["--strain", "-1e-3"], "--strain", "[1e-12, 1]"),
    (["--strain", "2"], "--strain", "small-strain"),
    (["--lc", "0"], "--lc", "[1e-10, 10]"),
    (["--lc", "100"], "--lc", "longer than the strip is wide"),
    (["--order", "0"], "--order", "[1, 10]"),
    (["--order", "11"], "--order", "[1, 10]"),
    (["--order", "2.5"], "--order", "not an integer"),
    (["--maxh", "0"], "--maxh", "(0, 1]"),
    (["--length", "1"], "--length", "[2, 10000]"),
    (["--tip-levels", "-1"], "--tip-levels", "[0, 40]"),
    (["--frobnicate"], "--frobnicate", "unrecognized"),
    (["--faces", "wet"], "--faces", "'immersed', 'not-immersed'"),
    (["--condition", "plane"], "--condition", "'stress', 'strain'"),
    (["--model", "disk"], "--model", "'strip'"),
    (["--inverse", "sparsecholesky"], "--inverse", "'umfpack'"),
    (["--output", "/nonexistent-dir/run.h5"], "--output", "does not exist"),
]


@pytest.mark.parametrize("extra, option, allowed", BAD_INPUTS,
                         ids=[" ".join(b[0]) for b in BAD_INPUTS])
def test_bad_input_exit_2_one_line(extra, option, allowed, refused):
    refused(["run", "--Pe", "1", *extra, "--json"], option, allowed)


def test_negative_numbers_are_values_not_options(capsys):
    """Why ngcrack.cli.common.Parser joins a negative number to the option before it
    (``values_joined``): plain argparse takes ``-inf`` (and, before Python 3.12.8, ``-1e-3``)
    after an option for another option; ours reads them as values, also after an abbreviated
    option, so that the range check names the option."""
    import argparse

    from ngcrack.cli.common import InputError, Parser

    plain = argparse.ArgumentParser(exit_on_error=False)
    plain.add_argument("--Pe", type=float)
    with pytest.raises((argparse.ArgumentError, SystemExit)):
        plain.parse_args(["--Pe", "-inf"])
    capsys.readouterr()
    ours = Parser()
    ours.add_argument("--Pe", type=float)
    ours.add_argument("--strain", type=float)
    assert ours.parse_args(["--Pe", "-inf"]).Pe == -math.inf
    assert ours.parse_args(["--Pe", "-1e-3"]).Pe == -1e-3
    assert ours.parse_args(["--Pe", "-.5"]).Pe == -0.5
    assert ours.parse_args(["--str", "-1e-3"]).strain == -1e-3  # abbreviated, as argparse allows
    with pytest.raises(InputError, match="expected one argument"):
        ours.parse_args(["--Pe", "-x"])
    assert ours.parse_args(["--Pe=-2", "--strain", "-inf"]).strain == -math.inf
    assert vars(ours.parse_known_args(["--", "--Pe", "-1"])[0]) == {"Pe": None, "strain": None}
    assert main(["run", "--Pe", "1", "--str", "-1e-3"]) == 2
    err = capsys.readouterr().err
    assert "--strain" in err and "[1e-12, 1]" in err


def test_import_ngcrack_loads_no_matplotlib_and_no_ngsolve():
    """The facade names plot_tip_fields and export_vtk without loading matplotlib (a figure
    loads it when drawn), and builds no NGSolve until a solve."""
    code = ("import sys, ngcrack; ngcrack.plot_tip_fields; "
            "print(sorted(m for m in ('matplotlib', 'ngsolve') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env={**os.environ, "OPENBLAS_NUM_THREADS": "1"}).stdout
    assert out.strip() == "[]"


def test_a_strip_run_loads_only_the_strips_modules(tmp_path):
    """``ngcrack run`` of the strip loads no sweep store, process pool, HDF5 writer or figure code,
    and neither the other models' inputs (ngcrack.inputs.sheet, ngcrack.inputs.tip) nor their
    solvers: building what a command does not use costs every process its time."""
    code = ("import io, contextlib, sys; from ngcrack.cli.main import main\n"
            "with contextlib.redirect_stdout(io.StringIO()): assert main(['run', '--Pe', '1', '--order', '1', "
            "'--quiet']) == 0\n"
            "print(sorted(m for m in sys.modules if m.startswith('ngcrack')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env={**os.environ, "OPENBLAS_NUM_THREADS": "1"}, cwd=tmp_path).stdout
    loaded = set(ast.literal_eval(out))
    unused = {"ngcrack.inputs.sheet", "ngcrack.inputs.tip", "ngcrack.models.sheet", "ngcrack.models.tip",
              "ngcrack.io.sweepstore", "ngcrack.io.results", "ngcrack.studies.sweep", "ngcrack.plotting.figures",
              "ngcrack.plotting.fields"}
    assert "ngcrack.models.strip" in loaded and not loaded & unused, sorted(loaded & unused)


def test_output_is_a_directory(tmp_path, capsys):
    assert main(["run", "--Pe", "1", "--output", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--output" in err and "directory" in err


def test_missing_pe_and_command(capsys):
    assert main(["run"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--Pe" in err
    assert main([]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_help_exit_0(capsys):
    assert main(["run", "--help"]) == 0
    assert "--Pe" in capsys.readouterr().out


def test_solve_error_exit_1(monkeypatch, capsys):
    def failing(*args, **kwargs):
        raise SolveError("direct solver 'umfpack' failed:\nsingular matrix")

    monkeypatch.setattr(ngcrack.api, "solve", failing)
    rc = main(["run", "--Pe", "1", "--json", *FAST])
    out, err = capsys.readouterr()
    assert rc == 1 and out == ""
    lines = err.strip().splitlines()
    assert lines[-1] == "ngcrack: error: solve failed: direct solver 'umfpack' failed: singular matrix"
    assert "Traceback" not in err


def test_flags_give_a_warning(monkeypatch, capsys):
    real_solve = ngcrack.solve

    def flagged(*args, **kwargs):
        result = real_solve(*args, **kwargs)
        result.flags.append("J* path dependence 1e-2 exceeds 1e-3")
        return result

    monkeypatch.setattr(ngcrack.api, "solve", flagged)
    # without the tip fits, whose *_unresolved flags order 2 would add (tests/test_tipfields.py)
    rc = main(["run", "--Pe", "1", "--json", "--quiet", "--no-tip-fields", *FAST])
    out, err = capsys.readouterr()
    assert rc == 0
    assert json.loads(out)["flags"] == ["J* path dependence 1e-2 exceeds 1e-3"]
    assert err.strip() == "ngcrack: warning: J* path dependence 1e-2 exceeds 1e-3"


def test_run_plot_reports_the_file_it_wrote(tmp_path, capsys):
    """``--plot FILE`` without a suffix writes FILE.png (matplotlib's default format) and says so, in
    the progress line, the JSON key ``plot`` and the text summary's ``written`` line, as ``--vtk``
    and ``--output`` do; a suffix matplotlib cannot write is an input error before the solve."""
    stem = tmp_path / "tip"
    rc = main(["run", "--Pe", "10", "--plot", str(stem), "--json", "--no-tip-fields", *FAST])
    out, err = capsys.readouterr()
    assert rc == 0, err
    written = str(stem) + ".png"
    assert Path(written).stat().st_size > 1000 and not stem.exists()
    assert json.loads(out)["plot"] == written and f"wrote {written}" in err
    rc = main(["run", "--Pe", "10", "--plot", str(tmp_path / "t.png"), "--vtk", str(tmp_path / "f"),
               "--no-tip-fields", "-q", *FAST])
    out, _ = capsys.readouterr()
    assert rc == 0 and f"written  : {tmp_path / 'f.vtu'}, {tmp_path / 't.png'}" in out, out
    assert main(["run", "--Pe", "10", "--plot", str(tmp_path / "t.nope"), *FAST]) == 2
    assert "--plot" in capsys.readouterr().err
