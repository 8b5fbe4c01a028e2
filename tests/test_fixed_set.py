"""The fixed set: a restructuring of the code must leave J*/J_e identical (to roundoff: 1e-11 relative).

The values in ``tests/data/fixed_set.json`` were recorded by ``benchmarks/fixed_set.py --write``
at the commit named in the file; each case is solved again here at the same, fully written-out
discretisation.  A change of the physics or the discretisation on purpose re-records them (and
says why in its commit); any other change of a value is a regression.

The tolerance is roundoff across machines, not accuracy: the same commit (db63342) gave the
cohesive strip at Pe = 1e3, l_c/h = 1e-4, not-immersed, 1.06e-12 (relative) away from its recorded
value on another machine of this kind (2026-12-24), every other case within 1e-12; 1e-11 holds that
with room and still catches any change of the numerics (a changed discretisation moves J* by far more).
"""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

pytestmark = pytest.mark.verification

ROOT = Path(__file__).resolve().parent.parent
RECORDED = json.loads((ROOT / "tests" / "data" / "fixed_set.json").read_text())


def _generator():
    spec = importlib.util.spec_from_file_location("fixed_set", ROOT / "benchmarks" / "fixed_set.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


GENERATOR = _generator()
RELATIVE = 1e-11
"""How far a value may move: the roundoff between machines (the module's text)."""


def test_the_recorded_cases_are_the_generators_cases():
    recorded = [(row["model"], row["problem"], row["discretization"]) for row in RECORDED["cases"]]
    assert recorded == [(m, p, d) for m, p, d in GENERATOR.CASES]


@pytest.mark.parametrize("row", RECORDED["cases"], ids=[row["id"] for row in RECORDED["cases"]])
def test_fixed_set_value_is_unchanged(row):
    result = GENERATOR.solve_case(row["model"], row["problem"], row["discretization"])
    assert result.ndof == row["ndof"]
    assert result.J_over_Je == pytest.approx(row["J_over_Je"], rel=RELATIVE, abs=0)
    if row["J_domain_over_Je"] is None:  # the crack-tip model without a zone has J* from domains only
        assert result.J_domain_over_Je is None
    else:
        assert result.J_domain_over_Je == pytest.approx(row["J_domain_over_Je"], rel=RELATIVE, abs=0)
