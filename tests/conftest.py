"""Shared pytest set-up: the ``--runslow`` option and the import of the installed package.

Import path: ``python -m pytest`` from the repository root puts the root on
``sys.path``, so the source folder ``ngcrack/`` would shadow an installed copy.  The source
folder runs on its own (it reads the specimens from ``geometry/``:
``ngcrack.fem.mesh.specimen_files``), but after a non-editable install (as in ``.ci/run``) the
tests are meant to check the installed copy, with its ``ngcrack.specimens`` and package data.
We therefore drop the repository root from ``sys.path`` whenever ``ngcrack`` is importable
without it (a non-editable install, or an editable one, whose finder maps
``ngcrack.specimens`` to ``geometry/``).
"""

from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path

import pytest

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

ROOT = Path(__file__).resolve().parent.parent


def _is_root(entry: str) -> bool:
    try:
        return Path(entry or os.getcwd()).resolve() == ROOT
    except OSError:
        return False


def _prefer_installed_package() -> None:
    if "ngcrack" in sys.modules:
        return
    saved = list(sys.path)
    sys.path[:] = [p for p in saved if not _is_root(p)]
    if importlib.util.find_spec("ngcrack") is None:  # not installed: use the source tree
        sys.path[:] = saved


_prefer_installed_package()


def pytest_addoption(parser):
    parser.addoption("--runslow", action="store_true", default=False,
                     help="also run the tests marked slow (long verification studies)")


KINDS = ("unit", "verification", "integration")
"""The kind of every test, one each (registered, with what each means, in pyproject.toml):
``pytest -m unit`` runs the fast checks, ``-m "not integration"`` skips the CLI, files and
processes."""


def pytest_collection_modifyitems(config, items):
    wrong = [f"{item.nodeid} ({', '.join(kinds) or 'none'})" for item in items
             if len(kinds := [k for k in KINDS if item.get_closest_marker(k)]) != 1]
    if wrong:
        raise pytest.UsageError(f"every test carries exactly one of the markers {', '.join(KINDS)} "
                                "(a module's pytestmark or the test's own); these do not:\n  "
                                + "\n  ".join(wrong))
    if _worker(config) and config.workerinput.get("ngcrack_groups"):
        _by_group(items)
    if config.getoption("--runslow"):
        return
    skip = pytest.mark.skip(reason="slow study: give --runslow to run it")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)


# -- reliability figures: inputs tried, faults injected, results lost ---------------
_RELIABILITY: dict[str, int] = {}


@pytest.fixture(scope="session")
def reliability():
    """A session-wide tally ``{name: count}`` that the reliability tests add to
    (``inputs tried: ...``, ``faults injected: ...``, ``results lost``); printed at the end
    of the run and, with ``NGCRACK_RELIABILITY_REPORT=FILE``, written to FILE as JSON."""
    return _RELIABILITY


def pytest_terminal_summary(terminalreporter):
    if not _RELIABILITY or _worker(terminalreporter.config):  # the controller reports the workers' sum
        return
    terminalreporter.section("reliability: inputs tried, faults injected, results lost")
    for name in sorted(_RELIABILITY):
        terminalreporter.write_line(f"{name}: {_RELIABILITY[name]}")
    target = os.environ.get("NGCRACK_RELIABILITY_REPORT")
    if target:
        import json

        Path(target).write_text(json.dumps(dict(sorted(_RELIABILITY.items())), indent=1) + "\n")


# -- solves shared across the run ----------------------------------------------------------
_SOLVED: dict = {}
_SOLVE = []  # ngcrack.api.solve as the session started: a test's patch of it never reaches the cache


def _solved(problem, discretization=None, **options):
    import copy

    from ngcrack.inputs.discretization import Discretization
    from ngcrack.inputs.strip import StripProblem
    from ngcrack.inputs.tip import TipDiscretization, TipProblem

    if discretization is None:  # what solve takes for None (models.strip / models.tip: disc or the default)
        default = {StripProblem: Discretization, TipProblem: TipDiscretization}.get(type(problem))
        discretization = default() if default else None
    key = (problem, discretization, tuple(sorted(options.items())))
    if key not in _SOLVED:  # a solve that raises is not stored: each caller sees it raise
        _SOLVED[key] = _SOLVE[0](problem, discretization, **options)
    stored = _SOLVED[key]
    handed = copy.deepcopy(stored)  # a caller may set tipfields or flags on its copy
    handed.solution = stored.solution  # deepcopy drops it (Result.__getstate__); shared, read-only
    return handed


@pytest.fixture(scope="session")
def solved():
    """``solved(problem, discretization=None, **options)``: the Result of
    ``ngcrack.api.solve(problem, discretization, **options)``, solved once per
    (problem, discretization, options) in the session (problems and discretisations are
    frozen, hashable dataclasses) and handed out as a deep copy that shares only the live
    ``solution`` (mesh, GridFunction), which callers must not change.  It solves with
    ``ngcrack.api.solve`` as the session started (a test may patch ``api.solve`` to route its
    solves here); not for tests that patch what the solve uses (the physics, the solver, the
    checks), need a fresh solve or time one."""
    return _solved


# -- the tutorials, executed once for tests/test_tutorials.py and the docs build ------------
@pytest.fixture(scope="session")
def executed_tutorials():
    """``{name: path}`` of the tutorials executed in quick mode once for the run, by the docs
    extension's own executor (``docs/_ext/ngcrack_docs.py``, ``gen_tutorials(force=True)``: run
    now, whatever its cache holds) into ``docs/_generated/tutorials/``, stamped with its key of
    the notebook and the package, so that the docs build of tests/test_docs.py shows these
    outputs instead of executing the notebooks a second time.  Empty without the docs extra or
    when a notebook fails there: tests/test_tutorials.py then runs each notebook itself (and
    names the failing cell)."""
    import importlib.util

    path = ROOT / "docs" / "_ext" / "ngcrack_docs.py"
    if not path.exists() or any(importlib.util.find_spec(m) is None for m in ("sphinx", "docutils", "nbclient")):
        return {}
    spec = importlib.util.spec_from_file_location("ngcrack_docs", path)
    docs = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(docs)
        docs.gen_tutorials(force=True)
    except Exception:  # any failure: the tests execute the notebooks themselves, naming the cell
        return {}
    return {p.name: p for p in sorted((docs.GEN / "tutorials").glob("[0-9][0-9]_*.ipynb"))}


# -- solve counts: which (problem, discretization) pairs the run solves, by which tests --------
# With NGCRACK_SOLVE_COUNTS=FILE every solve of this process through ngcrack.api.solve (also as
# ngcrack.solve) is recorded with the test that made it, and FILE gets, at the end, each pair
# with its options and the tests that solved it, most solved first.  The variable is taken out
# of the environment, so that the pytest a test starts in a subprocess does not write FILE too.
_SOLVE_COUNTS = os.environ.pop("NGCRACK_SOLVE_COUNTS", None)
_SOLVES: list[tuple[str, str]] = []
_CURRENT_TEST = ["(collection)"]


def _counting(solve):
    import functools

    @functools.wraps(solve)
    def counted(problem, discretization=None, **options):
        _SOLVES.append((f"{problem!r} | {discretization!r} | {sorted(options.items())!r}", _CURRENT_TEST[0]))
        return solve(problem, discretization, **options)

    return counted


def pytest_sessionstart(session):
    import ngcrack
    from ngcrack import api

    if _SOLVE_COUNTS or (_worker(session.config) and session.config.workerinput.get("ngcrack_solve_counts")):
        api.solve = ngcrack.solve = _counting(api.solve)
    _SOLVE[:] = [api.solve]


@pytest.hookimpl(wrapper=True)
def pytest_runtest_protocol(item, nextitem):
    _CURRENT_TEST[0] = item.nodeid
    try:
        return (yield)
    finally:
        _CURRENT_TEST[0] = "(between tests)"


def pytest_sessionfinish(session):
    if _worker(session.config):  # a worker hands its tallies and solves to the controller (below)
        session.config.workeroutput["ngcrack_reliability"] = dict(_RELIABILITY)
        session.config.workeroutput["ngcrack_solves"] = list(_SOLVES)
        return
    if not _SOLVE_COUNTS:
        return
    import collections
    import json

    by_key = collections.defaultdict(list)
    for key, test in _SOLVES:
        by_key[key].append(test)
    rows = sorted(by_key.items(), key=lambda kv: -len(kv[1]))
    Path(_SOLVE_COUNTS).write_text(json.dumps(
        {"solves": len(_SOLVES), "distinct": len(by_key),
         "pairs": [{"count": len(tests), "key": key, "tests": tests} for key, tests in rows]}, indent=1) + "\n")


# -- two workers: pytest -n 2 (pytest-xdist) ------------------------------------------------
# The suite is mostly one core's work (UMFPACK factorises on one thread, the notebooks and the
# docs build are processes of their own), so two workers use the machine's two cores.  Tests
# are handed out by file (``--dist loadgroup`` with every test in the group of its file), so a
# file's module fixtures and shared solves stay in one worker; the files in one entry of GROUPS
# share a session fixture or solves and go to the same worker.  The groups go out the most
# costly first (COST), so that the last one to start is a short one.  Each worker keeps its own
# ``solved`` cache and reliability tally; the controller adds up the tallies and the solve
# counts of its workers (pytest_testnodedown below).
GROUPS = (
    # the notebooks run once (executed_tutorials) for both files
    ("tests/test_docs.py", "tests/test_tutorials.py"),
    # 14 strips solved by both (NGCRACK_SOLVE_COUNTS of a run with -n 2, against the serial run)
    ("tests/test_tipfields.py", "tests/test_strip.py"),
)
COST = {"tests/test_cohesive.py": 649, "tests/test_toughness.py": 504, "tests/test_docs.py": 216,
        "tests/test_figures.py": 205, "tests/test_tipfields.py": 311, "tests/test_tip_zone.py": 146,
        "tests/test_reliability_properties.py": 142, "tests/test_tip.py": 138, "tests/test_sweep.py": 117,
        "tests/test_zone_table.py": 89, "tests/test_convergence.py": 81,
        "tests/test_kill.py": 52, "tests/test_fixed_set.py": 40, "tests/test_readme_numbers.py": 39,
        "tests/test_reliability.py": 27, "tests/test_fieldplots.py": 16, "tests/test_cli.py": 15,
        "tests/test_vtk.py": 13, "tests/test_assembly.py": 13, "tests/test_sheet.py": 130}
"""Seconds of each group's tests (setup, call, teardown; a group by its first file) in a run with
``-n 2 --durations=0`` (2026-12-17, a loaded machine: 24 min in all, 2820 s of test time);
a group not named here (a few seconds at most) goes out after these, in file order."""


def _worker(config) -> bool:
    return hasattr(config, "workerinput")


def _group(path: str) -> str:
    return next((files[0] for files in GROUPS if path in files), path)


@pytest.hookimpl(tryfirst=True)
def pytest_cmdline_main(config):
    """``-n N`` without ``--dist``: hand out whole groups (xdist's default would split files)."""
    option = config.option
    if getattr(option, "numprocesses", None) and getattr(option, "dist", "no") == "no":
        option.dist = "loadgroup"
        option.loadscopereorder = False  # keep the order of COST below, not the number of tests


def _by_group(items) -> None:
    """Mark each test with its group, the costly groups first (a stable sort: the order inside
    a group stays)."""
    for item in items:
        item.add_marker(pytest.mark.xdist_group(_group(item.nodeid.split("::")[0])))
    items.sort(key=lambda item: -COST.get(_group(item.nodeid.split("::")[0]), 0.0))


def pytest_configure(config):
    if _worker(config):
        import ngsolve

        ngsolve.SetNumThreads(1)  # two workers on two cores: one thread each for NGSolve's TaskManager
        if config.workerinput.get("ngcrack_groups"):
            config.option.loadgroup = True  # a worker parses the command line, which did not say it


@pytest.hookimpl(optionalhook=True)
def pytest_configure_node(node):
    """What a worker (which parses only the command line) must know of the controller's run."""
    node.workerinput["ngcrack_solve_counts"] = bool(_SOLVE_COUNTS)
    node.workerinput["ngcrack_groups"] = node.config.option.dist == "loadgroup"


@pytest.hookimpl(optionalhook=True)
def pytest_testnodedown(node, error):
    output = getattr(node, "workeroutput", {})
    for name, count in output.get("ngcrack_reliability", {}).items():
        _RELIABILITY[name] = _RELIABILITY.get(name, 0) + count
    _SOLVES.extend(tuple(pair) for pair in output.get("ngcrack_solves", ()))


@pytest.fixture
def refused(capsys):
    """``refused(argv, *words)``: run ``ngcrack ARGV`` in this process and check that it is refused
    as every bad input is: exit status 2, nothing on stdout, no traceback or usage text, one line
    ``ngcrack: error: ...`` on stderr that contains each of ``words``.  Returns that line."""
    from ngcrack.cli.main import main

    def run(argv, *words):
        capsys.readouterr()
        rc = main([str(a) for a in argv])
        out, err = capsys.readouterr()
        assert "Traceback" not in err and "usage:" not in err, (argv, err)
        assert rc == 2, (argv, rc, err)
        assert out == "", (argv, out)
        lines = err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("ngcrack: error: "), (argv, err)
        missing = [w for w in words if w not in lines[0]]
        assert not missing, (argv, missing, lines[0])
        return lines[0]
    return run
