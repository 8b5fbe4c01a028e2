"""The table of models (ngcrack.models.registry): each entry loads what it names, and a new model
is one module plus one entry.  The toy model below (a problem, a discretisation and a solve in
this file; the solve is the strip's under another name) is registered and goes through
``nc.solve``, ``save_result`` / ``load_result`` and a sweep without any other change."""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
import pytest

import ngcrack as nc
from ngcrack.models import registry

pytestmark = pytest.mark.integration


@dataclass(frozen=True, kw_only=True)
class ToyProblem:
    """The strip's loading under another model's name."""

    peclet: float
    poisson_ratio: float = 0.2414
    applied_strain: float = 1e-3
    condition: str = "stress"
    faces: str = "immersed"

    model = "toy"

    def to_dict(self) -> dict:
        return {"model": self.model, **asdict(self)}

    def strip(self):
        return nc.StripProblem(peclet=self.peclet, poisson_ratio=self.poisson_ratio,
                               applied_strain=self.applied_strain, condition=self.condition, faces=self.faces)


@dataclass(frozen=True, kw_only=True)
class ToyDiscretization:
    order: int = 2

    def to_dict(self) -> dict:
        return asdict(self)

    def strip(self):
        return nc.Discretization(order=self.order)


def solve_toy(problem, discretization=None, *, keep_solution=True, snapshot=True):
    from ngcrack.models.strip import solve_strip

    disc = discretization or ToyDiscretization()
    result = solve_strip(problem.strip(), disc.strip(), keep_solution=keep_solution, snapshot=snapshot)
    result.problem, result.discretization = problem, disc
    return result


def toy_summary(result) -> dict:
    return {"Pe": result.problem.peclet, "nu": result.problem.poisson_ratio, "order": result.discretization.order}


@pytest.fixture
def toy():
    model = registry.register(registry.Model(
        name="toy", problem=f"{__name__}:ToyProblem", discretization=f"{__name__}:ToyDiscretization",
        solve=f"{__name__}:solve_toy", summary=f"{__name__}:toy_summary"))
    try:
        yield model
    finally:
        registry.MODELS.pop("toy")


def test_every_entry_loads_what_it_names():
    assert registry.names()[:3] == ("strip", "tip", "sheet")
    for name, model in registry.MODELS.items():
        assert model.problem_class().model == name
        for path in (model.solve, model.summary, model.profile_normalisation, model.field_normalisation,
                     *(p for p in (model.file_attrs, model.commands, model.richer) if p is not None)):
            assert registry.load(path) is not None, path
        assert callable(model.solve_function()) and isinstance(model.discretization_class()(), object)


def test_the_table_refuses_what_is_not_in_it():
    with pytest.raises(ValueError, match="unknown model 'nonesuch'"):
        registry.get("nonesuch")
    with pytest.raises(TypeError, match="problem must be a StripProblem, a TipProblem or a SheetProblem"):
        registry.model_of(object())
    with pytest.raises(ValueError, match="already registered"):
        registry.register(registry.MODELS["strip"])
    assert registry.model_of(nc.StripProblem(peclet=1.0)).name == "strip"
    assert registry.model_of(nc.TipProblem()).name == "tip"


def test_a_new_model_is_one_module_and_one_entry(toy, tmp_path):
    problem = ToyProblem(peclet=1.0)
    result = nc.solve(problem, ToyDiscretization(order=2))
    strip = nc.solve(problem.strip(), nc.Discretization(order=2))
    assert result.problem is problem and result.J_over_Je == pytest.approx(strip.J_over_Je, rel=1e-12)
    assert result.summary()["model"] == "toy" and result.summary()["Pe"] == 1.0
    with pytest.raises(TypeError, match="ToyDiscretization"):
        nc.solve(problem, nc.Discretization())

    loaded = nc.load_result(nc.save_result(tmp_path / "toy.h5", result))
    assert loaded.problem == problem and loaded.discretization == ToyDiscretization(order=2)
    assert loaded.J_over_Je == result.J_over_Je
    np.testing.assert_array_equal(loaded.J_domains, result.J_domains)

    store = tmp_path / "toy-sweep.h5"
    points = [ToyProblem(peclet=1.0), ToyProblem(peclet=10.0)]
    report = nc.sweep(points, store=store, progress=False)
    assert report.failed == 0
    rows = {row["Pe"]: row for row in nc.load_sweep(store)}
    assert sorted(rows) == [1.0, 10.0] and {row["model"] for row in rows.values()} == {"toy"}
    assert rows[1.0]["J_over_Je"] == pytest.approx(strip.J_over_Je, rel=1e-12)  # the default order is 2 too
    again = nc.sweep(points, store=store, progress=False)  # the stored points are found again by key
    assert again.computed == 0
