"""Shared pytest set-up: the ``--runslow`` option and the import of the installed package.

Import path: ``python -m pytest`` from the repository root puts the root on
``sys.path``, so the source folder ``ngcrack/`` would shadow an installed copy.  The
source folder lacks ``ngcrack.specimens`` (the installed package maps ``geometry/``
there), so after a non-editable install (as in ``.ci/run``) the tests must import the
installed copy.  We therefore drop the repository root from ``sys.path`` whenever
``ngcrack`` is importable without it (a non-editable install, or an editable one, whose
finder maps ``ngcrack.specimens`` to ``geometry/``).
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
    if not _RELIABILITY:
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

    from ngcrack.discretization import Discretization, TipDiscretization
    from ngcrack.problems import StripProblem, TipProblem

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

    if _SOLVE_COUNTS:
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
