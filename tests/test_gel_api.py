"""The finite-strain gel through the public API: nc.GelLaw, StripProblem(law=..., stretch=...) and
nc.solve dispatching it to the gel strip (ngcrack.models.strips)."""

from __future__ import annotations

import pytest

import ngcrack as nc

GEL = nc.GelLaw(N_Omega=1e-3, chi=0.2)


@pytest.mark.unit
def test_a_gel_strip_problem_takes_its_stretch():
    p = nc.StripProblem(peclet=1.0, law=GEL, stretch=1.2)
    assert p.applied_strain == pytest.approx(0.2, abs=1e-15) and p.poisson_ratio == GEL.nu
    assert p.to_dict()["stretch"] == 1.2 and p.to_dict()["law"]["chi"] == 0.2
    linear = nc.StripProblem(peclet=1.0)
    assert "law" not in linear.to_dict() and "stretch" not in linear.to_dict()  # the strip's keys as before
    assert set(linear.to_dict()) == {"model", "peclet", "poisson_ratio", "applied_strain", "condition", "faces",
                                     "cohesive_length", "zone"}
    assert hash(p) == hash(nc.StripProblem(peclet=1, law=nc.GelLaw(N_Omega=1e-3, chi=0.2), stretch=1.2))


@pytest.mark.unit
@pytest.mark.parametrize("kwargs, match", [
    ({"stretch": 1.2}, r"stretch = 1.2 is an input of the finite-strain gel only"),
    ({"law": GEL}, r"needs a stretch lam = 1 \+ Delta/h in \(1, 2\]"),
    ({"law": GEL, "stretch": 0.9}, r"stretch = 0.9 is outside the allowed range \(1, 2\]"),
    ({"law": GEL, "stretch": 1.0}, r"stretch = 1.0 is outside the allowed range \(1, 2\]"),
    ({"law": GEL, "stretch": 2.2}, r"stretch = 2.2 is outside the allowed range \(1, 2\]"),
    ({"law": GEL, "stretch": 1.8, "faces": "not-immersed"},
     r"stretch = 1.8 is outside the allowed range \(1, 1.5\] \(the finite-strain gel strip with not-immersed"),
    ({"law": GEL, "stretch": 1.2, "peclet": 1e6}, r"peclet = 1000000.0 is outside the allowed range \[0.001, 10000\]"),
    ({"law": GEL, "stretch": 1.2, "cohesive_length": 0.1}, r"no cohesive zone"),
    ({"law": GEL, "stretch": 1.2, "applied_strain": 0.5}, r"contradicts stretch"),
    ({"law": "gel", "stretch": 1.2}, r"must be None \(the linear gel\) or a GelLaw"),
])
def test_bad_gel_inputs_are_refused_by_name(kwargs, match):
    kwargs = {"peclet": 1.0, **kwargs}
    with pytest.raises(ValueError, match=match):
        nc.StripProblem(**kwargs)


@pytest.mark.unit
def test_the_other_models_refuse_a_gel_law_for_now():
    with pytest.raises(ValueError, match="not yet available for the crack-tip model"):
        nc.TipProblem(law=GEL)
    with pytest.raises(ValueError, match="not yet available for the sheet"):
        nc.SheetProblem(peclet=1.0, thickness=0.1, law=GEL)
    assert "law" not in nc.TipProblem().to_dict()


@pytest.mark.verification
def test_solve_dispatches_a_gel_problem_to_the_gel_strip():
    """nc.solve of a gel StripProblem is the gel strip's solve (the same J*/J_e to the rounding of the
    parallel assembly): lam = 1.1, Pe = 1 plane stress at order 2 gives 0.7222 (docs/notes/gel.md:
    0.722158 at order 3)."""
    from ngcrack.models.gel_strip import GelDiscretization, GelStripProblem, solve_gel_strip

    result = nc.solve(nc.StripProblem(peclet=1.0, law=GEL, stretch=1.1), nc.Discretization(order=2))
    direct = solve_gel_strip(GelStripProblem(law=GEL, stretch=1.1, peclet=1.0), GelDiscretization(order=2))
    assert result.J_over_Je == pytest.approx(direct.J_over_Je, abs=1e-11)  # parallel assembly: 2e-13 apart
    assert result.J_over_Je == pytest.approx(0.722158, abs=5e-4)
    assert result.summary()["law"] == "gel" and result.problem.stretch == 1.1 and result.gel.J_linear_over_Je > 0
    with pytest.raises(ValueError, match="solve_strip solves the linear gel"):
        from ngcrack.models.strip import solve_strip
        solve_strip(nc.StripProblem(peclet=1.0, law=GEL, stretch=1.1))


@pytest.mark.integration
def test_a_gel_result_goes_through_result_files_and_sweep_stores(tmp_path):
    """The gel strip's Result is the house's: a result file and a sweep store give back the same
    numbers, its problem (the law by name) and its discretisation (kind "gel")."""
    from ngcrack.models.gel_strip import GelDiscretization
    from ngcrack.studies.sweep import load_sweep, sweep

    problem = nc.StripProblem(peclet=1.0, law=GEL, stretch=1.1)
    disc = GelDiscretization(order=2, tip_levels=2)
    result = nc.solve(problem, disc)
    path = nc.save_result(tmp_path / "gel.h5", result)
    back = nc.load_result(path)
    assert back.problem == problem and back.discretization == disc and back.gel == result.gel
    assert back.J_over_Je == result.J_over_Je and back.summary()["J_linear_over_Je"] == result.gel.J_linear_over_Je
    report = sweep([problem, nc.StripProblem(peclet=0.1, law=GEL, stretch=1.1)], store=tmp_path / "gel.sqlite",
                   discretization=disc, error_estimate=True)
    assert report.ok
    rows = {row["Pe"]: row for row in load_sweep(tmp_path / "gel.sqlite")}
    assert rows[1.0]["law"] == "gel" and rows[1.0]["stretch"] == 1.1
    assert rows[1.0]["J_over_Je"] == pytest.approx(result.J_over_Je, abs=1e-11)
    # the bar: order 1 on the same mesh and two more tip levels at order 1
    assert rows[1.0]["J_error"] == pytest.approx(rows[1.0]["J_order_error"] + rows[1.0]["J_tip_error"])
    assert 0 < rows[1.0]["J_tip_error"] < rows[1.0]["J_order_error"]
