"""Property-based tests (hypothesis) over command lines and API parameters.

The property: every input either is refused -- ``ngcrack run``/``sweep`` with exit status 2
and one line ``ngcrack: error: ...`` naming the option, the dataclasses with a ``TypeError``
or ``ValueError`` naming the parameter -- or gives a result whose numbers are finite or which
is flagged (``flags``).  Never a traceback, never an unflagged non-finite number, never a solve
failure of an accepted input (exit 1, ``SolveError``): the ranges of ngcrack.validation are those
where the solve was measured to work.

Most inputs are refused before any solve.  The few that solve run on a tiny discretisation:
``ngcrack.solve`` is wrapped to take order 2 and a coarse core (the property is about the
checks, not the accuracy).  Examples are derandomised (the same inputs on every run) and
counted in the ``reliability`` tally ("inputs tried: ...").
"""

from __future__ import annotations

import dataclasses
import json
import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import ngcrack as nc
from ngcrack.analysis.checks import FLAGS, flag_code
from ngcrack.cli.main import main
from ngcrack.fem.solver import SolveError
from ngcrack.validation import RANGES

SETTINGS = dict(deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])


def _tally(reliability, name):
    reliability[name] = reliability.get(name, 0) + 1


# -- value strategies -------------------------------------------------------------------------
def _numbers_around(name):
    """Values inside, at and beyond the allowed range of ``name``, and nonsense."""
    r = RANGES[name]
    lo = r.low if r.low is not None else -1e6
    hi = r.high if r.high is not None else 1e6
    inside = st.floats(min_value=lo, max_value=hi, allow_nan=False)
    if lo > 0 and hi / lo > 100:  # a log scale
        inside = st.floats(min_value=math.log10(lo), max_value=math.log10(hi)).map(lambda e: 10 ** e)
    edges = st.sampled_from([lo, hi, lo * (1 - 1e-9) if lo else -1e-300, hi * (1 + 1e-9), 0.0,
                             -1.0, 1e300, -1e300])
    return st.one_of(inside, edges, st.sampled_from([math.nan, math.inf, -math.inf]))


def _text(value) -> str:
    return value if isinstance(value, str) else repr(value) if isinstance(value, float) else str(value)


JUNK = st.one_of(st.sampled_from(["", "abc", "1e", "0x10", "--", "1,2", "1:2:3", "None", "True",
                                  "\u00b5", "1e1000", "-", "nan", "+inf", " 5 "]),
                 st.text(max_size=6))


def _option_value(name, integer=False):
    values = _numbers_around(name)
    if integer:
        r = RANGES[name]
        values = st.one_of(st.integers(min_value=int(r.low) - 3, max_value=int(r.high) + 3),
                           st.floats(allow_nan=True, allow_infinity=True))
    return st.one_of(values.map(_text), JUNK)


RUN_OPTIONS = {
    "--Pe": _option_value("peclet"),
    "--nu": _option_value("poisson_ratio"),
    "--strain": _option_value("applied_strain"),
    "--lc": _option_value("cohesive_length"),
    "--order": _option_value("order", integer=True),
    "--tip-levels": _option_value("tip_levels", integer=True),
    "--length": _option_value("length"),
    "--maxh": _option_value("maxh"),
    "--radius": _option_value("radius"),
    "--Ke": _option_value("stress_intensity"),
    "--lc-over-lss": _option_value("lc_over_lss"),
    "--model": st.sampled_from(["strip", "tip", "disc", ""]),
    "--condition": st.sampled_from(["stress", "strain", "plane", "both"]),
    "--faces": st.sampled_from(["immersed", "not-immersed", "wet"]),
    "--zone": st.sampled_from(["permeable", "impermeable", "open"]),
    "--inverse": st.sampled_from(["auto", "umfpack", "pardiso", "sparsecholesky"]),
    "--wake": st.sampled_from(["auto", "on", "off", "maybe"]),
}
FLAGS_ONLY = ["--json", "--quiet", "--no-tip-fields", "--error-estimate", "--frobnicate", "-x"]


@st.composite
def run_argv(draw):
    argv = ["run"]
    # usually a valid --Pe so that the other options are what is tested
    if draw(st.integers(0, 9)) < 7:
        argv += ["--Pe", draw(st.sampled_from(["1", "10", "1e-3", "1e6"]))]
    for option in draw(st.lists(st.sampled_from(sorted(RUN_OPTIONS)), max_size=4)):
        if draw(st.integers(0, 19)) == 0:
            argv.append(option)  # the value missing
        else:
            argv += [option, draw(RUN_OPTIONS[option])]
    argv += draw(st.lists(st.sampled_from(FLAGS_ONLY), max_size=2, unique=True))
    if "--json" not in argv:
        argv.append("--json")
    return argv


@pytest.fixture
def tiny_solves(monkeypatch, solved):
    """``ngcrack.solve`` on a tiny discretisation (order 2, coarse core, few tip levels); counts
    the solves.  Each tiny solve is made once per run (conftest ``solved``): the command lines
    drawn repeat the same few problems (Pe = 1 at order 2: 17 times in 300)."""
    real = solved
    solves = []

    def tiny(problem, discretization=None, **kwargs):
        disc = discretization or (nc.TipDiscretization() if problem.model == "tip" else nc.Discretization())
        small = {"order": 2}
        if problem.model == "strip":
            small["maxh"] = max(disc.maxh, 0.5)
            if disc.tip_levels is not None:
                small["tip_levels"] = min(disc.tip_levels, 12)
        else:
            small["tip_levels"] = min(disc.tip_levels, 6)
        solves.append(problem)
        return real(problem, dataclasses.replace(disc, **small), **kwargs)

    monkeypatch.setattr(nc.api, "solve", tiny)
    return solves


def _check_cli_outcome(rc, out, err, argv):
    assert "Traceback" not in err, (argv, err)
    assert rc in (0, 2), (argv, rc, err)  # an accepted input must solve: exit 1 fails the test
    if rc == 2:
        assert out == "", argv
        lines = err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("ngcrack: error: "), (argv, err)
        return "refused"
    obj = json.loads(out)
    numbers = [v for k, v in obj.items() if isinstance(v, float)]
    # --json writes non-finite numbers as null: a null result must be flagged
    finite = all(math.isfinite(v) for v in numbers) and obj["J_over_Je"] is not None \
        and obj["KI_over_Ke"] is not None and obj["J_spread"] is not None
    assert finite or obj["flags"], (argv, obj)
    assert all(flag_code(f) in FLAGS for f in obj["flags"]), obj["flags"]
    if obj["flags"]:
        assert "ngcrack: warning: " in err
    return "flagged" if obj["flags"] else "solved"


@pytest.mark.integration
@settings(max_examples=300, **SETTINGS)
@given(argv=run_argv())
def test_run_command_lines(argv, capsys, tiny_solves, reliability):
    capsys.readouterr()
    rc = main(argv)
    out, err = capsys.readouterr()
    outcome = _check_cli_outcome(rc, out, err, argv)
    _tally(reliability, "inputs tried: ngcrack run command lines")
    _tally(reliability, f"inputs tried: ngcrack run command lines, {outcome}")


@st.composite
def sweep_argv(draw):
    argv = ["sweep", "--store", draw(st.sampled_from(["s.h5", "", "/nonexistent/s.h5", "."]))]
    spec = st.one_of(st.sampled_from(["1", "1,10", "1e-3:1e-2:1", "1e-3:1e6:0", "1:0.1:2",
                                      "a:b:c", "1e13", "0", "-1", "nan", "1,,2", "1e-11:1:1"]),
                     JUNK)
    if draw(st.booleans()):
        argv += ["--Pe", draw(spec)]
    for option in draw(st.lists(st.sampled_from(["--nu", "--strain", "--lc", "--lc-over-lss",
                                                 "--order", "--workers", "--faces", "--condition"]),
                                max_size=3)):
        value = {"--faces": st.sampled_from(["both", "wet"]),
                 "--condition": st.sampled_from(["both", "plane"]),
                 "--order": st.sampled_from(["0", "11", "x", "2.5"]),
                 "--workers": st.sampled_from(["0", "-1", "x"])}.get(option, spec)
        argv += [option, draw(value)]
    return argv + ["--quiet", "--json"]


@pytest.mark.integration
@settings(max_examples=150, **SETTINGS)
@given(argv=sweep_argv())
def test_sweep_command_lines(argv, capsys, tiny_solves, reliability, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    capsys.readouterr()
    rc = main(argv)
    out, err = capsys.readouterr()
    assert "Traceback" not in err, (argv, err)
    assert rc in (0, 2), (argv, rc, err)  # an accepted sweep must solve every point
    if rc == 2:
        lines = err.strip().splitlines()
        assert out == "" and len(lines) == 1 and lines[0].startswith("ngcrack: error: "), (argv, err)
        outcome = "refused"
    else:
        rows = json.loads(out)
        for row in rows:
            assert row["status"] == "ok", (argv, row)
            assert row["J_over_Je"] is not None or row["flags"], row
        outcome = "solved"
    _tally(reliability, "inputs tried: ngcrack sweep command lines")
    _tally(reliability, f"inputs tried: ngcrack sweep command lines, {outcome}")


# -- API parameters ----------------------------------------------------------------------------
ANYTHING = st.one_of(st.none(), st.booleans(), st.integers(-10, 10 ** 6),
                     st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=4),
                     st.lists(st.floats(), max_size=2), st.just(b"1"))


def _value_for(name):
    if name in RANGES:
        return st.one_of(_numbers_around(name), ANYTHING)
    return ANYTHING


def _kwargs(cls, choices):
    fields = [f.name for f in dataclasses.fields(cls)]
    strategies = {}
    for name in fields:
        if name in choices:
            strategies[name] = st.one_of(st.sampled_from(choices[name]), ANYTHING)
        elif name == "jintegral_radii":
            strategies[name] = st.one_of(st.lists(st.floats(allow_nan=True), max_size=4), ANYTHING)
        else:
            strategies[name] = _value_for(name)
    return st.fixed_dictionaries({}, optional=strategies)


API_CASES = {
    "StripProblem": (nc.StripProblem, {"condition": ["stress", "strain"],
                                       "faces": ["immersed", "not-immersed"],
                                       "zone": ["permeable", "impermeable", None]}),
    "TipProblem": (nc.TipProblem, {"condition": ["stress", "strain"], "faces": ["immersed"]}),
    "Discretization": (nc.Discretization, {"wake": ["auto", "on", "off"],
                                           "inverse": ["auto", "umfpack"], "supg": [True, False]}),
    "TipDiscretization": (nc.TipDiscretization, {"inverse": ["auto", "umfpack"],
                                                 "supg": [True, False]}),
}


@pytest.mark.unit
@pytest.mark.parametrize("case", sorted(API_CASES))
def test_api_parameters(case, reliability):
    cls, choices = API_CASES[case]

    @settings(max_examples=400, **SETTINGS)
    @given(kwargs=_kwargs(cls, choices))
    def check(kwargs):
        _tally(reliability, f"inputs tried: {case}(...)")
        try:
            obj = cls(**kwargs)
        except (TypeError, ValueError) as exc:
            message = str(exc)
            named = [k for k in kwargs if k in message] or \
                [f.name for f in dataclasses.fields(cls) if f.name in message]
            assert named, (kwargs, message)  # the message names a parameter
            assert "\n" not in message
            _tally(reliability, f"inputs tried: {case}(...), refused")
            return
        for f in dataclasses.fields(cls):  # accepted: every number finite and in its range
            value = getattr(obj, f.name)
            if isinstance(value, float):
                assert math.isfinite(value), (f.name, value)
            if f.name in RANGES and value is not None:
                r = RANGES[f.name]
                assert (r.low is None or value >= r.low) and (r.high is None or value <= r.high)
        _tally(reliability, f"inputs tried: {case}(...), accepted")

    check()


@pytest.mark.unit
@settings(max_examples=10, **SETTINGS)
@given(peclet=st.sampled_from([1e-10, 1e-6, 1e-4, 1.0, 1e4, 1e8, 1e12]),
       nu=st.sampled_from([0.0, 0.2414, 0.49, 0.4999999]),
       condition=st.sampled_from(["stress", "strain"]),
       faces=st.sampled_from(["immersed", "not-immersed"]),
       lc=st.sampled_from([None, None, 1e-5, 1.0]))
def test_api_solves_are_finite_or_flagged(peclet, nu, condition, faces, lc, reliability):
    _tally(reliability, "inputs tried: solve(StripProblem(...)) at order 1")
    try:
        problem = nc.StripProblem(peclet=peclet, poisson_ratio=nu, condition=condition,
                                  faces=faces, cohesive_length=lc)
    except ValueError as exc:  # plane strain below Pe = 1e-4
        assert "peclet" in str(exc)
        _tally(reliability, "inputs tried: solve(StripProblem(...)) at order 1, refused")
        return
    try:
        r = nc.solve(problem, nc.Discretization(order=1), keep_solution=False, snapshot=False)
    except SolveError as exc:  # an accepted problem must solve
        pytest.fail(f"valid input {problem} raised SolveError: {exc}")
    finite = all(math.isfinite(v) for v in (r.J_over_Je, r.KI_over_Ke, r.J_spread, *r.J_domains))
    assert finite or r.flags
    _tally(reliability, "inputs tried: solve(StripProblem(...)) at order 1, "
                        + ("flagged" if r.flags else "solved"))


@pytest.mark.integration
def test_tallies_match_the_stored_report(tmp_path):
    """The README quotes the tallies of the property tests above from
    benchmarks/results/reliability.json (checked by tests/test_readme_numbers.py); the
    examples are derandomised, so a run of this module must give the stored numbers.  The
    module runs in a fresh process here: in a process that ran other tests first, hypothesis
    drew other examples for the dataclass cases (measured: Discretization accepted 11 of 400
    after tests/test_tip_zone.py, 13 alone), so only a fresh run is reproducible.  When the
    code changes what is accepted, regenerate:
    ``NGCRACK_RELIABILITY_REPORT=/tmp/r.json python -m pytest -q tests/test_reliability_properties.py``
    and copy its "inputs tried" entries into the file's "default test suite" section."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parent.parent
    target = tmp_path / "tallies.json"
    env = dict(os.environ, NGCRACK_RELIABILITY_REPORT=str(target), OPENBLAS_NUM_THREADS="1")
    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                           str(Path(__file__).resolve()), "-k", "not tallies"],
                          cwd=root, env=env, capture_output=True, text=True, timeout=1800)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-2000:]
    fresh = json.loads(target.read_text())
    # the totals per producer; how many of them are accepted is measured, not asserted: with the
    # same hypothesis release, a fresh clone in CI drew other dataclass examples than this
    # machine's editable install (StripProblem accepted 4 against 8 of 400; every one of them
    # still accepted or refused naming a parameter, which the property tests assert)
    def totals(tally):
        return {k: v for k, v in tally.items() if k.startswith("inputs tried: ") and "," not in k[14:]}

    mine = totals(fresh)
    assert mine, fresh
    report = root / "benchmarks" / "results" / "reliability.json"
    stored = totals(json.loads(report.read_text())["default test suite (OPENBLAS_NUM_THREADS=1 python -m pytest -q)"])
    assert mine == stored, {k: (mine.get(k), stored.get(k)) for k in set(mine) | set(stored)
                            if mine.get(k) != stored.get(k)}
