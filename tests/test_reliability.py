"""Reliability: checks after every solve (by fault injection), the range table, API types, and
files that are not what they claim (truncated, empty, foreign, newer, not HDF5).

Each injected fault is counted in the ``reliability`` tally (printed at the end of the run).
Solves are at order 1-2 (well under a second each).
"""

from __future__ import annotations

import contextlib
import math
import re

import h5py
import numpy as np
import pytest

import ngcrack as nc
import ngcrack.models.strip as strip
from ngcrack.analysis.checks import FLAGS, flag_code, flag_codes
from ngcrack.cli.main import main
from ngcrack.fem.solver import SolveError, choose_inverse
from ngcrack.validation import RANGES

FAST = nc.Discretization(order=1)


def _count(reliability, kind):
    reliability[f"faults injected: {kind}"] = reliability.get(f"faults injected: {kind}", 0) + 1


# -- fault injection: every check raises or flags ------------------------------------------------
@pytest.mark.unit
def test_nan_boundary_datum_raises_naming_the_field(monkeypatch, reliability):
    real = strip.far_field
    monkeypatch.setattr(strip, "far_field", lambda problem: {**real(problem), "mu": math.nan})
    with pytest.raises(SolveError, match=r"NaN or Inf in the field .*mu") as info:
        nc.solve(nc.StripProblem(peclet=1.0), FAST, snapshot=False)
    assert info.value.diagnostics["check"] == "fields_finite"
    assert "mu" in info.value.diagnostics["nonfinite"]
    _count(reliability, "NaN in a field")


@pytest.mark.unit
def test_singular_matrix_raises(monkeypatch, reliability):
    # no stiffness: the displacement block of the matrix is zero, the system singular
    from ngcrack.physics.law import PlaneStressLaw

    residual = PlaneStressLaw.residual  # the diffusion term kept, the mechanics replaced by 0
    monkeypatch.setattr(PlaneStressLaw, "residual", lambda self, trial, test, adot: [
        0 * trial["u1"] * test["u1"], residual(self, trial, test, adot)[1]])
    with pytest.raises(SolveError, match="singular") as info:
        nc.solve(nc.StripProblem(peclet=1.0), FAST, snapshot=False)
    assert info.value.diagnostics["check"] in ("factorisation", "fields_finite", "linear_residual")
    _count(reliability, "singular matrix")


@pytest.mark.unit
def test_a_wrong_direct_solve_is_caught_by_the_residual(monkeypatch, reliability):
    # sparsecholesky on the nonsymmetric (SUPG, advective) condensed system returns a wrong
    # answer without an error: the residual check of solve_linear must refuse it
    import ngcrack.fem.solver as solver

    monkeypatch.setattr(solver, "choose_inverse", lambda name: "sparsecholesky")
    with pytest.raises(SolveError, match="relative residual") as info:
        nc.solve(nc.StripProblem(peclet=10.0), FAST, snapshot=False)
    assert info.value.diagnostics["check"] == "linear_residual"
    assert info.value.diagnostics["relative_residual"] > 1e-8
    _count(reliability, "wrong direct solve")


@pytest.mark.unit
def test_newton_failure_raises_with_history(monkeypatch, reliability):
    monkeypatch.setattr(strip, "NEWTON_MAXIT", 1)
    with pytest.raises(SolveError, match="Newton failed: no convergence in 1 iterations") as info:
        nc.solve(nc.StripProblem(peclet=1e4, cohesive_length=1e-5), FAST, snapshot=False)
    d = info.value.diagnostics
    assert d["check"] == "newton_converged" and d["newton_status"] != 0 and d["newton_history"]
    _count(reliability, "Newton failure")


def _scaled_j(monkeypatch, factors):
    real = strip.j_domains

    def j_domains(*args, **kwargs):
        values, mean, spread = real(*args, **kwargs)
        values = values * np.asarray(factors, dtype=float)
        mean = float(values.mean())
        return values, mean, float((values.max() - values.min()) / abs(mean))

    monkeypatch.setattr(strip, "j_domains", j_domains)


@pytest.mark.integration
@pytest.mark.parametrize("factors, code", [
    ((1.0, 1.01, 0.99), "J_path_dependence"),
    ((1.5, 1.5, 1.5), "J_above_applied"),
    ((-1.0, -1.0, -1.0), "J_negative"),
])
def test_j_faults_are_flagged_and_stored(monkeypatch, tmp_path, capsys, reliability, factors, code):
    _scaled_j(monkeypatch, factors)
    r = nc.solve(nc.StripProblem(peclet=1.0), nc.Discretization(order=2), snapshot=False)
    assert code in flag_codes(r.flags), r.flags
    back = nc.load_result(nc.save_result(tmp_path / "r.h5", r))  # in the HDF5 file
    assert back.flags == r.flags
    assert r.summary()["flag_codes"] == flag_codes(r.flags)
    report = nc.sweep([nc.StripProblem(peclet=1.0)], store=tmp_path / "s.h5",
                      discretization=nc.Discretization(order=2))
    assert report.rows[0]["status"] == "ok" and code in report.rows[0]["flag_codes"]
    table = nc.sweep_table(tmp_path / "s.h5")  # in the sweep table
    assert code in table["flag_codes"][0] and table["flags"][0] == report.rows[0]["flags"]
    _count(reliability, f"J* fault ({code})")


@pytest.mark.unit
def test_j_off_limit_is_flagged(monkeypatch, reliability):
    _scaled_j(monkeypatch, (1.01, 1.01, 1.01))
    r = nc.solve(nc.StripProblem(peclet=1e-4), nc.Discretization(order=2), snapshot=False)
    assert "J_off_limit" in flag_codes(r.flags), r.flags
    _count(reliability, "J* fault (J_off_limit)")


@pytest.mark.verification
@pytest.mark.parametrize("faces", ["immersed", "not-immersed"])
def test_j_off_the_slow_limit_by_3e_4_is_flagged(monkeypatch, faces, reliability):
    """Issue 15: the slow tolerance is 1e-4 (measured errors <= 1e-5 at Pe <= 1e-4); an error
    of the size that passed before (7.9e-4 at Pe = 1e-5, not immersed, tolerance 1e-3) is flagged."""
    from ngcrack.physics.limits import slow_limit

    factor = 1.0 + 3e-4 / slow_limit(0.2414)
    _scaled_j(monkeypatch, (factor,) * 3)
    r = nc.solve(nc.StripProblem(peclet=1e-5, faces=faces), nc.Discretization(), snapshot=False,
                 keep_solution=False)
    assert abs(r.J_over_Je - slow_limit(0.2414) - 3e-4) < 2e-5, r.J_over_Je
    assert "J_off_limit" in flag_codes(r.flags), r.flags
    _count(reliability, "J* fault (J_off_limit, 3e-4)")


@pytest.mark.unit
def test_nonfinite_j_raises(monkeypatch, reliability):
    _scaled_j(monkeypatch, (1.0, math.nan, 1.0))
    with pytest.raises(SolveError, match="J\\* is not finite"):
        nc.solve(nc.StripProblem(peclet=1.0), FAST, snapshot=False)
    _count(reliability, "J* not finite")


@pytest.mark.unit
def test_zone_tip_domain_mismatch_is_flagged(monkeypatch, reliability):
    _scaled_j(monkeypatch, (1.1, 1.1, 1.1))  # the domain J* no longer matches J*_tip
    r = nc.solve(nc.StripProblem(peclet=1e4, cohesive_length=1e-5, faces="not-immersed"),
                 nc.Discretization(order=2), snapshot=False)
    assert "J_tip_domain_mismatch" in flag_codes(r.flags), r.flags
    _count(reliability, "J* fault (J_tip_domain_mismatch)")


@pytest.mark.integration
def test_cli_prints_flags_and_json_codes(monkeypatch, capsys, reliability):
    _scaled_j(monkeypatch, (1.0, 1.01, 0.99))
    rc = main(["run", "--Pe", "1", "--order", "2", "--json", "--quiet", "--no-tip-fields"])
    out, err = capsys.readouterr()
    import json

    obj = json.loads(out)
    assert rc == 0 and obj["flag_codes"] == ["J_path_dependence"]
    assert obj["flags"][0].startswith("J_path_dependence: ")
    assert err.startswith("ngcrack: warning: J_path_dependence: ")
    _count(reliability, "J* fault via the CLI")


@pytest.mark.verification
def test_unflagged_default_solve():
    r = nc.solve(nc.StripProblem(peclet=1.0), nc.Discretization(order=3), snapshot=False)
    assert r.flags == [] and r.summary()["flag_codes"] == []


@pytest.mark.unit
def test_flag_codes():
    assert flag_code("J_above_applied: J*/J_e = 1.5 exceeds ...") == "J_above_applied"
    assert flag_code("something else") == "other"
    assert set(FLAGS) >= {"J_path_dependence", "J_above_applied", "J_tip_domain_mismatch"}


# -- no inverse that returns wrong answers on nonsymmetric systems ---------------------------------
@pytest.mark.unit
@pytest.mark.parametrize("name", ["sparsecholesky", "masterinverse", "", None, 3])
def test_only_lu_inverses(name):
    with pytest.raises((ValueError, TypeError)):
        choose_inverse(name)
    with pytest.raises((ValueError, TypeError), match="inverse"):
        nc.Discretization(inverse=name)


@pytest.mark.unit
def test_every_inverse_call_goes_through_choose_inverse():
    """Source check: each ``.Inverse(`` call in the package takes ``inverse=kind`` (a value of
    choose_inverse) or the pardiso probe, and every literal ``inverse="..."`` is an LU type."""
    from pathlib import Path

    root = Path(nc.__file__).parent
    for path in root.rglob("*.py"):
        text = path.read_text()
        for m in re.finditer(r"\.Inverse\(", text):
            depth, end = 1, m.end()
            while depth:  # the call's arguments, to the matching parenthesis
                depth += {"(": 1, ")": -1}.get(text[end], 0)
                end += 1
            args = text[m.end():end - 1]
            assert re.search(r"inverse=(kind|['\"]pardiso['\"])", args), f"{path.name}: {args}"
        for m in re.finditer(r"inverse=(['\"])(\w+)\1", text):
            assert m.group(2) in ("pardiso", "umfpack", "auto"), f"{path.name}: {m.group(0)}"


# -- ranges and types -------------------------------------------------------------------------------
@pytest.mark.unit
def test_range_messages_name_parameter_value_range_and_reason():
    with pytest.raises(ValueError) as info:
        nc.StripProblem(peclet=1e14)
    text = str(info.value)
    assert text.startswith("peclet = 100000000000000.0 is outside the allowed range [1e-10, 1e+12]")
    assert "linear solve fails" in text
    with pytest.raises(ValueError, match=r"peclet = 1e-06 .*\[0.0001, 1e\+12\] \(in plane strain"):
        nc.StripProblem(peclet=1e-6, condition="strain")
    nc.StripProblem(peclet=1e-6)  # plane stress: measured to work
    # a zone outside 1e-5 <= Pe <= 1e7 (issue 15: Newton stalls, J*_tip off), both faces
    for faces in ("immersed", "not-immersed"):
        with pytest.raises(ValueError, match=r"peclet = 1e-06 .*\[1e-05, 1e\+07\] \(with a cohesive zone"):
            nc.StripProblem(peclet=1e-6, cohesive_length=1e-5, faces=faces, zone="permeable")
    with pytest.raises(ValueError, match=r"peclet = 100000000.0 .*\[1e-05, 1e\+07\] \(with a cohesive zone"):
        nc.StripProblem(peclet=1e8, cohesive_length=1e-5)
    with pytest.raises(ValueError, match=r"J_a/J_e"):  # impermeable at 1e12: J*_tip above J_a
        nc.StripProblem(peclet=1e12, cohesive_length=1e-5, faces="not-immersed")
    # any zone below Pe = 1e-5 (J*_tip from the opening off by 2e-3 at 1e-10, impermeable)
    with pytest.raises(ValueError, match=r"peclet = 1e-06 .*\[1e-05, 1e\+07\] \(with a cohesive zone"):
        nc.StripProblem(peclet=1e-6, cohesive_length=1e-5, faces="not-immersed")
    nc.StripProblem(peclet=1e7, cohesive_length=1e-5, faces="not-immersed")
    nc.StripProblem(peclet=1e-5, cohesive_length=1e-5)


@pytest.mark.integration
@pytest.mark.parametrize("args, reason", [
    (["--Pe", "1e-5", "--condition", "strain"], "in plane strain"),
    (["--Pe", "1e-6", "--lc", "1e-5"], "with a cohesive zone"),
    (["--Pe", "1e-6", "--lc", "1e-5", "--faces", "not-immersed", "--zone", "permeable"],
     "with a cohesive zone"),
    (["--Pe", "1e-11", "--faces", "not-immersed"], "measured"),
    (["--Pe", "1e-10", "--lc", "1e-5", "--faces", "not-immersed"], "with a cohesive zone"),
    (["--Pe", "1e8", "--lc", "1e-5"], "with a cohesive zone"),
    (["--Pe", "1e12", "--lc", "1e-5", "--faces", "not-immersed"], "with a cohesive zone"),
    (["--Pe", "1e-4", "--lc", "1e-5", "--condition", "strain"], "with a cohesive zone in plane strain"),
    (["--Pe", "1e7", "--lc", "1e-5", "--condition", "strain"], "with a cohesive zone in plane strain"),
])
def test_cli_refuses_the_unsolvable_corners(args, reason, refused):
    """Issue 15: the corners that cannot be solved right are refused: exit 2, one line naming
    the option, the value, the range and the reason."""
    line = refused(["run", *args, "--json", "--quiet"], "allowed range")
    assert line.startswith("ngcrack: error: --Pe = "), line
    assert reason in line, line


@pytest.mark.unit
@pytest.mark.parametrize("cls, kwargs", [
    (nc.StripProblem, {"peclet": "10"}),
    (nc.StripProblem, {"peclet": True}),
    (nc.StripProblem, {"peclet": None}),
    (nc.StripProblem, {"peclet": 1.0, "faces": 1}),
    (nc.StripProblem, {"peclet": 1.0, "condition": None}),
    (nc.StripProblem, {"peclet": 1.0, "cohesive_length": "1e-3"}),
    (nc.Discretization, {"order": True}),
    (nc.Discretization, {"order": 2.0}),
    (nc.Discretization, {"order": np.bool_(True)}),
    (nc.Discretization, {"jintegral_radii": "0.3"}),
    (nc.Discretization, {"jintegral_radii": None}),
    (nc.Discretization, {"jintegral_radii": ("a", 0.5)}),
    (nc.Discretization, {"supg": 1}),
    (nc.TipDiscretization, {"tip_levels": 3.0}),
    (nc.TipProblem, {"stress_intensity": [1.0]}),
])
def test_wrong_types_are_type_errors(cls, kwargs):
    name = list(kwargs)[-1]  # the wrong one
    with pytest.raises(TypeError, match=name):
        cls(**kwargs)


@pytest.mark.unit
def test_numpy_scalars_are_numbers():
    p = nc.StripProblem(peclet=np.float64(10.0), poisson_ratio=np.float32(0.25))
    assert p.peclet == 10.0 and isinstance(p.peclet, float)
    assert nc.Discretization(order=np.int64(3)).order == 3


@pytest.mark.unit
def test_solve_refuses_mismatched_discretization():
    with pytest.raises(TypeError, match="TipDiscretization"):
        nc.solve(nc.TipProblem(), nc.Discretization())
    with pytest.raises(TypeError, match="snapshot"):
        nc.solve(nc.StripProblem(peclet=1.0), FAST, snapshot="no")
    with pytest.raises(TypeError, match="problem"):
        nc.solve({"peclet": 1.0})


@pytest.mark.integration
def test_sweep_api_arguments(tmp_path):
    with pytest.raises(TypeError, match="points"):
        nc.sweep(nc.StripProblem(peclet=1.0), store=tmp_path / "s.h5")
    with pytest.raises(ValueError, match="workers"):
        nc.sweep([], store=tmp_path / "s.h5", workers=0)
    with pytest.raises(ValueError, match="consolidate_every"):
        nc.sweep([], store=tmp_path / "s.h5", consolidate_every=math.nan)
    with pytest.raises(TypeError, match="retry_failed"):
        nc.sweep([], store=tmp_path / "s.h5", retry_failed="yes")
    with pytest.raises(TypeError, match="source"):
        nc.sweep_table(3)
    with pytest.raises(ValueError, match="is not a sweep parameter"):
        nc.grid(Pe=1.0, speed=2.0)
    with pytest.raises(ValueError, match="peclet"):
        nc.grid(Pe="1e13:1e15:1")


def _builders(tmp_path):
    """Per RANGES key: (parameter name in messages, a function that builds the owner with a value)."""
    out = {
        "peclet": ("peclet", lambda v: nc.StripProblem(peclet=v)),
        "peclet_plane_strain": ("peclet", lambda v: nc.StripProblem(peclet=v, condition="strain")),
        "peclet_zone": ("peclet", lambda v: nc.StripProblem(peclet=v, cohesive_length=1e-5)),
        "peclet_zone_plane_strain": ("peclet", lambda v: nc.StripProblem(peclet=v, cohesive_length=1e-5,
                                                                         condition="strain")),
        "poisson_ratio": ("poisson_ratio", lambda v: nc.StripProblem(peclet=1.0, poisson_ratio=v)),
        "applied_strain": ("applied_strain", lambda v: nc.StripProblem(peclet=1.0, applied_strain=v)),
        "cohesive_length": ("cohesive_length", lambda v: nc.StripProblem(peclet=1.0, cohesive_length=v)),
        "stress_intensity": ("stress_intensity", lambda v: nc.TipProblem(stress_intensity=v)),
        "lc_over_lss": ("lc_over_lss", lambda v: nc.TipProblem(lc_over_lss=v)),
        "radius": ("radius", lambda v: nc.TipDiscretization(radius=v)),
        "ring_ratio": ("ring_ratio", lambda v: nc.TipDiscretization(ring_ratio=v)),
        "size_ratio": ("size_ratio", lambda v: nc.TipDiscretization(size_ratio=v)),
        "workers": ("workers", lambda v: nc.sweep([], store=tmp_path / "w.h5", workers=v, progress=False)),
        "consolidate_every": ("consolidate_every",
                              lambda v: nc.sweep([], store=tmp_path / "c.h5", consolidate_every=v,
                                                 progress=False)),
    }
    for name in ("order", "maxh", "tip_levels", "tip_depth", "tip_factor", "wake_depth",
                 "displacement_offset", "length"):
        out[name] = (name, lambda v, name=name: nc.Discretization(**{name: v}))
    out["thickness"] = ("thickness", lambda v: nc.SheetProblem(peclet=1.0, thickness=v))
    out["peclet_sheet"] = ("peclet", lambda v: nc.SheetProblem(peclet=v, thickness=0.1))
    for name in ("surface_layer", "layer_ratio", "max_layers", "memory_limit_gib", "core_radius", "inner_radius",
                 "inner_from", "inner_order"):
        out[name] = (name, lambda v, name=name: nc.SheetDiscretization(**{name: v}))
    # outer_order <= order besides its range: checked at the order that admits the whole range
    out["outer_order"] = ("outer_order", lambda v: nc.SheetDiscretization(order=RANGES["order"].high,
                                                                         core_radius=1.0, outer_order=v))
    return out


def _outside(value, r, direction):
    """The nearest value beyond an edge (the edge itself when it is open)."""
    if (direction < 0 and r.low_open) or (direction > 0 and r.high_open):
        return value
    if r.integer:
        return value + direction
    return value + direction * max(abs(value), 1.0) * 1e-9


@pytest.mark.integration
def test_every_range_is_enforced_at_its_edges(tmp_path):
    """Each limit of the RANGES table is what the dataclasses (and sweep) enforce: a closed edge
    is accepted, the nearest value beyond it (the edge itself when open) is refused with a
    ValueError that names the parameter and the allowed range as the table writes it.  Fails
    if a range is written down but not enforced, enforced elsewhere with other limits, or its
    message does not say it."""
    from ngcrack.validation import range_text

    builders = _builders(tmp_path)
    assert set(builders) == set(RANGES), set(RANGES) ^ set(builders)
    checked = 0
    for key, r in RANGES.items():
        name, build = builders[key]
        allowed = range_text(r.low, r.high, r.low_open, r.high_open)
        for edge, direction in ((r.low, -1), (r.high, +1)):
            if edge is None:
                continue
            if not ((direction < 0 and r.low_open) or (direction > 0 and r.high_open)):
                build(edge)  # a closed edge is allowed
            with pytest.raises(ValueError) as info:
                build(_outside(edge, r, direction))
            message = str(info.value)
            texts = [allowed]
            if key == "peclet_plane_strain" and direction > 0:  # the same high edge as "peclet",
                p = RANGES["peclet"]                           # which is checked first
                texts.append(range_text(p.low, p.high, p.low_open, p.high_open))
            assert name in message and any(t in message for t in texts), (key, message)
            checked += 1
    assert checked >= 30, checked


# -- files that are not what they claim -----------------------------------------------------------
def _bad_files(tmp_path, good_result, good_store):
    files = {}
    files["empty"] = tmp_path / "empty.h5"
    files["empty"].write_bytes(b"")
    files["text"] = tmp_path / "text.h5"
    files["text"].write_text("J_over_Je = 0.8\n")
    files["binary"] = tmp_path / "binary.h5"
    files["binary"].write_bytes(bytes(range(256)) * 8)
    files["foreign"] = tmp_path / "foreign.h5"
    with h5py.File(files["foreign"], "w") as h5:
        h5["data"] = np.arange(3)
    files["empty-hdf5"] = tmp_path / "empty-hdf5.h5"
    h5py.File(files["empty-hdf5"], "w").close()
    for label, good in (("result", good_result), ("store", good_store)):
        data = good.read_bytes()
        files[f"truncated-{label}"] = tmp_path / f"truncated-{label}.h5"
        files[f"truncated-{label}"].write_bytes(data[: len(data) // 2])
        files[f"newer-{label}"] = tmp_path / f"newer-{label}.h5"
        files[f"newer-{label}"].write_bytes(data)
        if label == "store":  # a SQLite file (ngcrack.io.sweepstore)
            import sqlite3

            with contextlib.closing(sqlite3.connect(files["newer-store"])) as db, db:
                db.execute("UPDATE meta SET value = '99' WHERE name = 'format_version'")
            continue
        with h5py.File(files[f"newer-{label}"], "a") as h5:
            h5.attrs["format_version"] = 99
    files["directory"] = tmp_path / "adir.h5"
    files["directory"].mkdir()
    return files


@pytest.fixture(scope="module")
def good_files(tmp_path_factory):
    d = tmp_path_factory.mktemp("good")
    r = nc.solve(nc.StripProblem(peclet=1.0), FAST, keep_solution=False, snapshot=False)
    result = nc.save_result(d / "r.h5", r)
    nc.sweep([nc.StripProblem(peclet=1.0)], store=d / "s.h5", discretization=FAST)
    return result, d / "s.h5"


@pytest.mark.integration
def test_bad_files_give_a_clear_error(tmp_path, good_files, capsys, reliability, refused):
    files = _bad_files(tmp_path, *good_files)
    for kind, path in files.items():
        for reader in (nc.load_result, nc.load_sweep, nc.sweep_table):
            with pytest.raises(ValueError) as info:
                reader(path)
            assert str(path) in str(info.value), (kind, reader.__name__, info.value)
        for argv in (["figure", "6", "--quick", "--store", str(path), "--outdir", str(tmp_path / "fig")],
                     ["sweep", "--Pe", "1", "--order", "1", "--store", str(path)],
                     ["toughness", "--data", str(path), "--material", str(path)]):
            refused(argv, str(path))
        _count(reliability, "bad file")
    assert not (tmp_path / "fig").exists()  # refused before drawing or solving


@pytest.mark.integration
def test_figure_refuses_a_store_another_sweep_writes(tmp_path, refused):
    from ngcrack.io.sweepstore import SweepStore

    path = tmp_path / "figures.h5"
    with SweepStore(path):  # this process holds the writer lock
        refused(["figure", "6", "--quick", "--store", path, "--outdir", tmp_path], "is being written by another sweep")


@pytest.mark.unit
def test_lambda_beyond_the_solvable_range_takes_the_limits():
    """nu outside the tables: direct solves, but not where the strip is refused (plane strain
    below Pe = 1e-4, Pe > 1e12): there the closed-form limits, as beyond the tables."""
    from ngcrack.physics.limits import fast_limit, slow_limit
    from ngcrack.studies.toughness import lambda_no_zone

    values, sources = lambda_no_zone([1e-6, 1e13], 0.48, faces="immersed", condition="strain")
    assert list(sources) == ["limit", "limit"]
    assert values[0] == pytest.approx(slow_limit(0.48, "strain"))
    assert values[1] == pytest.approx(fast_limit(0.48, "strain"))
