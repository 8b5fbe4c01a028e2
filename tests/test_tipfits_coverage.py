"""Error bars that cover the error and crack-tip fits resolved where the paper discusses
them: the bars of J_error and of the crack-tip parameters against converged reference
solves, and kappa, T, mu_tip resolved by the fits' own discretisations over Section 6.1's range.
Measured: benchmarks/estimate_coverage.py (results/estimate_coverage.csv) and
benchmarks/results/tip_fit_grid.txt."""

from __future__ import annotations

import math
from functools import cache

import pytest

import ngcrack as nc
from ngcrack.analysis import tipfits as tfit
from ngcrack.inputs.discretization import tip_fit_discretizations
from ngcrack.studies.convergence import ESTIMATE_SAFETY, estimate_error, richer_discretization

SECTION_6_1 = [0.05, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1e3]
"""Pe of Section 6.1's discussion of kappa, T and mu_tip (Fig. 3): 0.05 ... 1e3."""


def _solve(problem, disc):
    return nc.solve(problem, disc, snapshot=False)


@cache
def run_fits(pe: float, faces: str) -> tfit.TipParameters:
    """The crack-tip parameters as ``ngcrack run`` fits them: on the fits' own solves of the run's
    discretisation (``--tol`` 1e-4)."""
    problem = nc.StripProblem(peclet=pe, faces=faces)
    fitted, richer = tip_fit_discretizations(nc.Discretization.for_tolerance(problem, 1e-4))
    return tfit.fit_tip_parameters(_solve(problem, fitted), richer=_solve(problem, richer))


@cache
def reference_fits(pe: float, faces: str) -> tfit.TipParameters:
    """Order 8 graded to 1e-6 min(h, l_ss)."""
    problem = nc.StripProblem(peclet=pe, faces=faces)
    return tfit.fit_tip_parameters(_solve(problem, nc.Discretization(order=8, tip_depth=1e-6)))


def _check_resolved(pe, faces, *, against_reference: bool):
    tip = run_fits(pe, faces)
    names = ["T", "kappa" if faces == "immersed" else "mu_tip"]
    for name in names:
        fit = tip.fits()[name]
        assert fit.resolved and fit.error <= fit.limit, (pe, faces, name, fit)
        if against_reference:
            ref = reference_fits(pe, faces).fits()[name]
            assert abs(fit.value - ref.fitted) <= fit.error, (pe, faces, name, fit.value, ref.fitted, fit.error)


@pytest.mark.verification
@pytest.mark.parametrize("faces", ["immersed", "not-immersed"])
@pytest.mark.parametrize("pe", [0.05, 10.0, 1e3])
def test_run_resolves_kappa_t_mu_tip_where_section_6_1_discusses_them(pe, faces):
    _check_resolved(pe, faces, against_reference=False)


@pytest.mark.verification
@pytest.mark.slow
@pytest.mark.parametrize("faces", ["immersed", "not-immersed"])
@pytest.mark.parametrize("pe", SECTION_6_1)
def test_run_resolves_kappa_t_mu_tip_over_section_6_1_and_covers_a_reference(pe, faces):
    """Measured (benchmarks/results/tip_fit_grid.txt): the bars cover order 8 graded to 1e-6 by
    2.6x (mu_tip) to 3.8x (kappa) and more for T."""
    _check_resolved(pe, faces, against_reference=True)


# -- the order study at Pe = 100, not immersed ----------------------------------------
PROBLEM = nc.StripProblem(peclet=100.0, faces="not-immersed")


@cache
def converged():
    """Order 8, tip graded to 1e-7, the wake layers on (46k dofs)."""
    result = _solve(PROBLEM, nc.Discretization(order=8, tip_depth=1e-7, wake="on"))
    return result, tfit.fit_tip_parameters(result)


def _check_order(p):
    """J_error and each crack-tip bar (with the discretisation part from the same richer solve)
    cover the error against the converged solve at order p."""
    exact, exact_tip = converged()
    disc = nc.Discretization(order=p)
    result = _solve(PROBLEM, disc)
    bar, _ = estimate_error(PROBLEM, disc, result)
    error = abs(result.J_over_Je - exact.J_over_Je)
    assert error <= bar, (p, error, bar)
    richer = _solve(PROBLEM, richer_discretization(PROBLEM, disc))
    assert bar == pytest.approx(ESTIMATE_SAFETY * abs(richer.J_over_Je - result.J_over_Je), rel=1e-9)
    tip = tfit.fit_tip_parameters(result, richer=richer)
    for name, fit in tip.fits().items():
        if math.isfinite(fit.fitted) and math.isfinite(fit.error):
            assert abs(fit.fitted - exact_tip.fits()[name].fitted) <= fit.error, (p, name, fit)
    assert abs(tip.KI - exact_tip.KI) <= tip.KI_error
    return error, bar, tip


@pytest.mark.verification
@pytest.mark.parametrize("p", [2, 3])
def test_error_bars_cover_the_error_at_low_orders(p):
    """p = 2 is where J_error from order p + 1 missed (1.61e-4 against 1.66e-4) and mu_tip read
    0.2399 +- 1.4e-3 against 0.2629; measured now J_error / error = 2.5 (p = 2), 2.7 (p = 3), and
    mu_tip's bar 6.9e-2 (unresolved) at p = 2, 1.2e-2 at p = 3 against errors 2.3e-2, 3.8e-3."""
    error, bar, tip = _check_order(p)
    assert bar <= 5 * error  # a margin, not a vacuous bar
    if p == 3:
        assert tip.mu_tip.resolved


@pytest.mark.verification
@pytest.mark.slow
@pytest.mark.parametrize("p", [1, 4, 5, 6, 7, 8])
def test_error_bars_cover_the_error_over_the_order_study(p):
    """The rest of the study, p = 1 ... 8 (benchmarks/estimate_coverage.py: J_error / error 2.5 -
    3.3 at p = 1 ... 7)."""
    _check_order(p)


@pytest.mark.unit
def test_discretisation_part_adds_to_the_bar_and_can_unresolve():
    base = tfit.error_bar([tfit.Fit(1.0, 1e-3, 1e-3, 1e-2, 10), tfit.Fit(1.01, 0, 0, 0, 1)], ok=True,
                          threshold=0.1)
    assert base.fit_error == pytest.approx(0.02) and base.limit == 0.1
    near = tfit.with_discretization_error(base, tfit.Fit(0, 0, 0, 0, 1, fitted=1.005))
    assert near.resolved and near.error == pytest.approx(0.02 + tfit.DISCRETIZATION_SAFETY * 0.005)
    assert near.discretization_error == pytest.approx(0.015)
    far = tfit.with_discretization_error(base, tfit.Fit(0, 0, 0, 0, 1, fitted=1.05))
    assert not far.resolved and math.isnan(far.value) and far.fitted == 1.0
    assert "discretisation 0.15" in tfit.unresolved_reason(far) and "exceeds 0.1" in tfit.unresolved_reason(far)
    gone = tfit.with_discretization_error(base, tfit.Fit(0, 0, 0, 0, 1))  # the richer solve has no number
    assert not gone.resolved and math.isinf(gone.error)
