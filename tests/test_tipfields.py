"""Crack-tip fields (Section 4, 6.1, Appendix C): closed forms, the fits of K_I, T, kappa,
mu_tip, and the paper's claims about them at nu = 0.2414.  Measured values are in the
README ("Crack-tip fields") and benchmarks/tip_annulus.py."""

from __future__ import annotations

import dataclasses
import json
import math
import re
from functools import cache

import numpy as np
import pytest

import ngcrack as nc
from ngcrack.analysis import tipfields as tf
from ngcrack.analysis import tipfits as tfit
from ngcrack.analysis.checks import flag_codes
from ngcrack.physics import asymptotics as asy
from ngcrack.physics.law import plane_law

NU = 0.2414
K_E = 2 * math.sqrt(3)  # K_e / (G eps_inf sqrt h), plane stress (3.5)


SHARED = {}
"""``SHARED["solve"]`` is conftest's ``solved``, the run's shared solves (set for this module):
test_strip and test_cohesive solve some of the same strips."""


@pytest.fixture(autouse=True, scope="module")
def _shared_solves(solved):
    SHARED["solve"] = solved


@cache
def solved(pe, faces="immersed", order=5, **disc):
    problem = nc.StripProblem(peclet=pe, faces=faces, poisson_ratio=NU)
    result = SHARED["solve"](problem, nc.Discretization(order=order, **disc), snapshot=False)
    return result, tfit.fit_tip_parameters(result)


# -- closed forms ---------------------------------------------------------------------------
@pytest.mark.unit
def test_angular_functions_ahead_and_on_the_face():
    assert asy.f11(0.0) == pytest.approx(1.0) and asy.f22(0.0) == pytest.approx(1.0)
    assert asy.f12(0.0) == pytest.approx(0.0)
    for f in (asy.f11, asy.f22, asy.f12):
        assert f(math.pi) == pytest.approx(0.0, abs=1e-15)  # traction-free face, no singular sigma11
    # f11 = f22 where the T fit samples sigma11 - sigma22
    for theta in tfit.T_ANGLES:
        assert asy.f11(theta) == pytest.approx(asy.f22(theta), abs=1e-15)


@pytest.mark.unit
def test_link_4_8_from_the_constitutive_law():
    """A uniform sigma11 = T with mu = mu_tip gives Omega c1 of (4.8), both conditions."""
    T, mu_tip = -1.3, 0.4
    for condition in ("stress", "strain"):
        law = plane_law(NU, condition)
        lam, beta = law.stress_coefficients()
        # solve sigma11 = T, sigma22 = 0 for the uniform strains
        A = np.array([[2 + lam, lam], [lam, 2 + lam]])
        e11, e22 = np.linalg.solve(A, [T + beta * mu_tip, beta * mu_tip])
        eps = np.array([[e11, 0.0], [0.0, e22]])
        assert law.volumetric(eps, mu_tip) == pytest.approx(
            asy.concentration_constant(T=T, mu_tip=mu_tip, poisson_ratio=NU, condition=condition), rel=1e-12)


@pytest.mark.unit
def test_chemical_potential_4_7_solves_the_diffusion_equation_near_the_tip():
    """-adot d(Omega c)/dx1 = M0 lap mu with (4.6), (4.7) at leading order, any kappa."""
    pe, K = 10.0, 2.8
    for condition in ("stress", "strain"):
        m0 = plane_law(NU, condition).mobility
        x, y, d = 3e-3, 2e-3, 1e-6

        def c(x, y, condition=condition):
            return asy.concentration(math.hypot(x, y), math.atan2(y, x), K=K, c1=0.0,
                                     poisson_ratio=NU, condition=condition)

        def mu(x, y, condition=condition):
            return asy.chemical_potential(math.hypot(x, y), math.atan2(y, x), K=K, kappa=1.7,
                                          mu_tip=0.0, peclet=pe, poisson_ratio=NU, condition=condition)

        dc = (c(x + d, y) - c(x - d, y)) / (2 * d)
        lap = (mu(x + d, y) + mu(x - d, y) + mu(x, y + d) + mu(x, y - d) - 4 * mu(x, y)) / d ** 2
        assert -pe * dc == pytest.approx(m0 * lap, rel=1e-4)


@pytest.mark.unit
def test_zero_flux_face_needs_kappa_3_and_immersed_face_has_mu_tip():
    th, d = math.pi, 1e-7
    kw = dict(K=2.8, mu_tip=0.0, peclet=1.0, poisson_ratio=NU)
    dmu = asy.chemical_potential(0.01, th, kappa=3.0, **kw) - asy.chemical_potential(0.01, th - d, kappa=3.0, **kw)
    assert abs(dmu / d) < 1e-6
    assert asy.chemical_potential(0.01, th, kappa=1.234, **kw) == pytest.approx(0.0, abs=1e-15)


@pytest.mark.unit
def test_k_field_crossing_is_l_ss_for_6_2():
    K = 2 * (1 + NU) / 3 * K_E
    assert asy.k_field_crossing(K=K, kappa=3.0, K_e=K_E, poisson_ratio=NU) == pytest.approx(1.0)


@pytest.mark.unit
def test_slow_model_limits():
    kw = dict(peclet=0.01, poisson_ratio=NU)
    assert asy.slow_chemical_potential(0.0, **kw) == 0.0
    assert asy.slow_chemical_potential(1e6, **kw) == pytest.approx(-2.0)
    assert asy.slow_opening_stress(1e6, **kw) == pytest.approx(4.0)
    assert asy.slow_opening_stress(0.0, **kw) == pytest.approx(4 * (1 - (1 - 2 * NU) / (2 * (1 - NU))))


@pytest.mark.unit
def test_j_and_k_by_4_9_match_the_closed_forms():
    for limit in ("slow", "fast"):
        K = nc.closed_form(f"KI_{limit}", NU)
        J = asy.energy_release_rate(K, poisson_ratio=NU) / 4  # J*/J_e, J_e = 4 G eps^2 h
        assert J == pytest.approx(nc.closed_form(f"J_{limit}", NU), rel=1e-12)
    assert nc.closed_form("KI_slow", NU) == pytest.approx(2 * math.sqrt((1 + NU) / (1 - NU)))
    assert nc.closed_form("KI_fast", NU) == pytest.approx(4 * (1 + NU) / math.sqrt(3))


# -- K_I two ways -----------------------------------------------------------------------------
@pytest.mark.verification
@pytest.mark.parametrize("faces", ["immersed", "not-immersed"])
@pytest.mark.parametrize("pe", [1e-2, 1.0, 1e2, 1e5])
def test_ki_from_opening_agrees_with_j(pe, faces):
    """Within 1 % (measured: at most 4e-4, benchmarks/tip_annulus.py)."""
    _, tip = solved(pe, faces)
    assert tip.KI_opening.value == pytest.approx(tip.KI, rel=1e-2)
    assert tip.KI_opening.residual < 1e-3


@pytest.mark.verification
@pytest.mark.parametrize("faces", ["immersed", "not-immersed"])
def test_ki_limits(faces):
    slow, fast = solved(1e-3, faces)[1], solved(1e5, faces)[1]
    assert slow.KI == pytest.approx(2 * math.sqrt((1 + NU) / (1 - NU)), rel=1e-3)   # (C.4)
    assert fast.KI == pytest.approx(4 * (1 + NU) / math.sqrt(3), rel=1e-3)          # (6.2)
    assert slow.KI_opening.value == pytest.approx(slow.KI, rel=1e-2)
    assert fast.KI_opening.value == pytest.approx(fast.KI, rel=1e-2)


# -- Section 6.1: signs ---------------------------------------------------------------------
@pytest.mark.verification
@pytest.mark.parametrize("faces", ["immersed", "not-immersed"])
@pytest.mark.parametrize("pe", [1e-2, 1.0, 10.0])
def test_t_stress_negative(pe, faces):
    # T is resolved for Pe <= 10 at the default order (T_residual < 3e-2); see README
    _, tip = solved(pe, faces)
    assert tip.T.value < 0
    assert tip.T.residual < 3e-2


@pytest.mark.verification
def test_kappa_above_3_slow_below_3_fast():
    """Section 4: kappa > 3 for slow cracks, < 3 for Pe >= 10 and tending to 3; each side
    beyond the fit's error bar, so that the statement is resolved, not a fit's noise."""
    for pe in (1e-2, 0.1, 1.0):
        kappa = solved(pe)[1].kappa
        assert kappa.value - kappa.error > 3, (pe, kappa.value, kappa.error)
    for pe in (10.0, 1e2, 1e3, 1e5):
        kappa = solved(pe)[1].kappa
        assert kappa.value + kappa.error < 3, (pe, kappa.value, kappa.error)


@pytest.mark.verification
def test_mu_tip_negative_slow_positive_fast():
    """mu_tip < 0 slow, > 0 fast.  At Pe = 1e5 the default mesh does not resolve mu_tip
    (0.35 against 0.396 on a deeper one: benchmarks/tip_fit_errors.py) and says so; graded
    to 1e-5 l_ss at order 7 it does (error bar 5e-4)."""
    for pe in (1e-2, 1.0):
        mu_tip = solved(pe, "not-immersed")[1].mu_tip
        assert mu_tip.value + mu_tip.error < 0, (pe, mu_tip.value, mu_tip.error)
    mu_tip = solved(1e3, "not-immersed")[1].mu_tip
    assert mu_tip.value - mu_tip.error > 0, (mu_tip.value, mu_tip.error)
    default = solved(1e5, "not-immersed")[1].mu_tip
    assert not default.resolved and math.isnan(default.value) and default.fitted > 0
    fine = solved(1e5, "not-immersed", order=7, tip_depth=1e-5)[1].mu_tip
    assert fine.resolved and fine.value - fine.error > 0.3
    assert solved(1.0)[1].mu_tip is None and solved(1.0)[1].mu_tip_value == 0.0


@pytest.mark.verification
def test_c1_obeys_the_link_4_8():
    """c1 fitted on the face against (4.8) with the fitted T (order 7: measured 0.2-0.4 %).

    c1 and T are constant terms under singular ones; they are resolved on the purely
    layered tip mesh (tip_maxh None, tip_factor 0.2).  With the default grading, which
    J* prefers, the order-7 fits of c1 move by 1-3.5 % between orders (measured), so
    this check of (4.8) is made where c1 is resolved."""
    for pe in (1e-2, 10.0):
        _, tip = solved(pe, "immersed", order=7, tip_maxh=None, tip_factor=0.2)
        assert tip.c1.value == pytest.approx(tip.c1_from_4_8, rel=1e-2), pe


# -- Fig. 4b: the elastic K-field ahead of a fast crack --------------------------------------
@pytest.mark.verification
def test_fig4b_minimum_and_crossing_near_l_ss():
    """For Pe >> 1 the (4.7) and (6.1) curves cross at x1 = l_ss (measured 1.00-1.03 l_ss) and
    the minimum of mu lies close by (measured 1.24-1.27 l_ss); the rescaled curves
    mu sqrt(l_ss)/(Omega K_e) vs x1/l_ss collapse (measured: within 2.8 % of the Pe = 1e4 curve)."""
    curves = {}
    s = np.geomspace(1e-2, 10.0, 400)  # x1 / l_ss
    for pe in (1e2, 1e3, 1e4):
        result, tip = solved(pe)
        l_ss = 1 / pe
        cross = asy.k_field_crossing(K=tip.KI, kappa=tip.kappa.value, K_e=K_E, poisson_ratio=NU)
        assert 0.95 < cross < 1.05, (pe, cross)
        mu = tf.sample_axis(result, s * l_ss).mu
        x_min = s[np.argmin(mu)]
        assert 1.0 < x_min < 1.5, (pe, x_min)
        curves[pe] = mu * math.sqrt(l_ss) / K_E
    scale = np.abs(curves[1e4]).max()
    for pe in (1e2, 1e3):
        assert np.abs(curves[pe] - curves[1e4]).max() < 0.03 * scale, pe


@pytest.mark.verification
@pytest.mark.parametrize("pe", [1e3, 1e4])
def test_6_2_ki_over_ke(pe):
    """K_I = (2/3)(1+nu) K_e (6.2) within 0.5 % for Pe >= 1e3 (measured 0.2 %, 0.07 %)."""
    result, _ = solved(pe)
    assert result.KI_over_Ke == pytest.approx(2 * (1 + NU) / 3, rel=5e-3)


@pytest.mark.verification
def test_fig4_mu_meets_the_elastic_k_field_between_l_ss_and_h():
    """At Pe = 1e4, mu ahead of the tip is within 6 % of (6.1) over 3 l_ss <= x1 <= 0.1 h
    (measured 5.6 %; 7.3 % at Pe = 100, 5.0 % at Pe = 1e5: the gap closes as l_ss/h -> 0)."""
    result, _ = solved(1e4)
    x = np.geomspace(3e-4, 0.1, 100)
    mu = tf.sample_axis(result, x).mu
    elastic = asy.elastic_chemical_potential(x, 0.0, K_e=K_E)
    assert np.max(np.abs(mu - elastic) / np.abs(elastic)) < 0.06


# -- Fig. 5: the 1D slow-crack model --------------------------------------------------------
@pytest.mark.verification
@pytest.mark.parametrize("faces", ["immersed", "not-immersed"])
@pytest.mark.parametrize("pe", [1e-2, 1e-1])
def test_fig5_slow_crack_model(pe, faces):
    """For x1 >= h: |mu - (C.1)| <= 2 % of |mu_inf| = 2 G Omega eps_inf and
    |sigma22 - (C.2)| <= 2 % of 4 G eps_inf (measured at most 1.3 % and 0.8 %, at x1 = h)."""
    result, _ = solved(pe, faces)
    a = result.discretization.length * max(1.0, 1 / pe)
    x = np.geomspace(1.0, 0.999 * a, 300)
    ax = tf.sample_axis(result, x)
    mu = asy.slow_chemical_potential(x, peclet=pe, poisson_ratio=NU)
    s22 = asy.slow_opening_stress(x, peclet=pe, poisson_ratio=NU)
    assert np.abs(ax.mu - mu).max() <= 0.02 * 2.0
    assert np.abs(ax.sigma22 - s22).max() <= 0.02 * 4.0


def _slow_model_misfit(result, pe):
    """Largest misfit of mu to (C.1) over x1 >= h in units of |mu_inf|, and of sigma22 to
    (C.2) in units of 4 G eps_inf."""
    a = result.discretization.length * max(1.0, 1 / pe)
    x = np.geomspace(1.0, 0.999 * a, 300)
    ax = tf.sample_axis(result, x)
    err_mu = np.abs(ax.mu - asy.slow_chemical_potential(x, peclet=pe, poisson_ratio=NU)).max() / 2.0
    err_s = np.abs(ax.sigma22 - asy.slow_opening_stress(x, peclet=pe, poisson_ratio=NU)).max() / 4.0
    return err_mu, err_s


@pytest.mark.verification
@pytest.mark.parametrize("faces", ["immersed", "not-immersed"])
def test_fig5_the_1d_model_misses_mu_by_order_pe(faces):
    """(C.1) is the leading term for h << l_ss: its misfit to the 2D mu is O(h/l_ss) = O(Pe),
    a property of the model, not of the discretisation (order 5 and order 8 with a strip
    twice as long agree to 4 digits).  Measured misfit/Pe for Pe = 0.01, 0.1, 0.3: 0.090,
    0.091, 0.086 immersed; 0.13, 0.128, 0.120 not immersed; at Pe = 1 (l_ss = h) 0.050 and
    0.065.  So the 2 % of Fig. 5 holds for Pe <= 0.2 immersed (1.8 %) and Pe <= 0.15 not
    immersed, and no correct solution can bring (C.1) within 2 % at Pe = 1."""
    ratios = []
    for pe in (0.01, 0.1, 0.3):
        result, _ = solved(pe, faces)
        err_mu, err_s = _slow_model_misfit(result, pe)
        ratios.append(err_mu / pe)
        assert err_s < 0.012  # sigma22 within 1.2 % of 4 G eps_inf
    assert max(ratios) / min(ratios) < 1.15  # proportional to Pe
    result, _ = solved(1.0, faces)
    at_one = _slow_model_misfit(result, 1.0)[0]
    assert 0.03 < at_one < 0.08  # 5.0 % / 6.5 % of |mu_inf|
    reference, _ = solved(1.0, faces, order=8, length=80.0)
    assert _slow_model_misfit(reference, 1.0)[0] == pytest.approx(at_one, rel=1e-3)


# -- Fig. 7 without the cohesive zone ----------------------------------------------------------
@pytest.mark.verification
@pytest.mark.parametrize("faces", ["immersed", "not-immersed"])
def test_fig7_angular_fields_match_the_asymptotic_forms(faces):
    """Pe = 10, r/h = 1e-3 (= 1e-2 l_ss): each field within 2 % of its largest magnitude on
    the half circle (measured at most 1.0 %, Omega c).  With the zone: the next test."""
    result, tip = solved(10.0, faces)
    a = tf.sample_angular(result, 1e-3, tip=tip)
    assert a.theta[0] == 0.0 and a.theta[-1] == pytest.approx(math.pi)
    for key in tf.ANGULAR_FIELDS:
        scale = np.abs(a.values[key]).max()
        assert np.abs(a.values[key] - a.asymptotic[key]).max() < 0.02 * scale, key


# -- Fig. 7 with the cohesive zone -------------------------------------------------------------
@pytest.mark.verification
@pytest.mark.parametrize("faces", ["immersed", "not-immersed"])
def test_fig7_with_the_cohesive_zone(faces):
    """Pe = 10, l_c/h = 1e-5, r/h = 1e-3 = 100 l_c (Fig. 7a): the fields match (4.1), (4.6),
    (4.7) within 2 %: c and mu of their own largest magnitude on the half circle, the
    stresses of the largest stress there (~ K_I/sqrt(2 pi r)).  Measured: sigma11, sigma22
    1.0 %, sigma12 2.0 % of its own maximum (0.8 % of the stress scale: the zone's r^-1,
    r^-3/2 terms, absent from (4.1)), Omega c 0.7 %, mu 0.3 % immersed / 1.5 % not immersed.
    T: see the next test."""
    problem = nc.StripProblem(peclet=10.0, faces=faces, poisson_ratio=NU, cohesive_length=1e-5)
    result = SHARED["solve"](problem, snapshot=False)  # test_cohesive solves it too
    tip = tfit.fit_tip_parameters(result)
    mu_fit = tip.kappa if faces == "immersed" else tip.mu_tip
    assert mu_fit.r_min >= 100 * 1e-5 * (1 - 1e-12)  # mu is fitted outside the solvent layer of the zone
    a = tf.sample_angular(result, 1e-3, tip=tip)
    stresses = ("sigma11", "sigma22", "sigma12")
    stress_scale = max(np.abs(a.values[k]).max() for k in stresses)
    for key in tf.ANGULAR_FIELDS:
        scale = stress_scale if key in stresses else np.abs(a.values[key]).max()
        assert np.abs(a.values[key] - a.asymptotic[key]).max() < 0.02 * scale, key


@pytest.mark.verification
@pytest.mark.slow
@pytest.mark.parametrize("faces", ["immersed", "not-immersed"])
def test_t_stress_with_the_cohesive_zone(faces):
    """T fitted with the zone's r^-1, r^-3/2 terms (fit_t_stress) on [1e-3, 1e-2] h at
    Pe = 10, l_c/h = 1e-5 is the T of the crack without the zone, once the stresses are
    resolved: at order 7 -1.129 / -1.095 (immersed / not) against -1.091 / -1.064 without
    the zone.  The extra terms make the fit sensitive to stress errors: at the default
    order 5 it gave -0.80 / -1.26 (-1.03 / -1.00 without the zone)."""
    with_zone = nc.solve(nc.StripProblem(peclet=10.0, faces=faces, poisson_ratio=NU, cohesive_length=1e-5),
                         nc.Discretization(order=7), snapshot=False)
    without, _ = solved(10.0, faces, order=7)
    T = tfit.fit_t_stress(with_zone, (1e-3, 1e-2))
    assert T.residual < 1e-2
    assert abs(T.value - tfit.fit_t_stress(without, (1e-3, 1e-2)).value) < 0.1


# -- annulus, store, CLI -------------------------------------------------------------------
@pytest.mark.unit
def test_annulus_scales_with_l_ss_and_clears_a_cohesive_zone():
    p = nc.StripProblem(peclet=100.0)
    assert tfit.tip_annulus(p, "T") == pytest.approx((1e-4, 1e-3))
    assert tfit.tip_annulus(p, "mu") == pytest.approx((1e-5, 1e-4))
    assert tfit.tip_annulus(p, "T", cohesive_length=3e-5) == pytest.approx((3e-4, 1e-3))  # r >= 10 l_c
    with pytest.raises(ValueError, match="no annulus"):
        tfit.tip_annulus(p, "T", cohesive_length=1e-4)
    with pytest.raises(ValueError, match="quantity"):
        tfit.tip_annulus(p, "K")


@pytest.mark.unit
def test_needs_live_solution():
    result, _ = solved(1.0)
    import pickle

    back = pickle.loads(pickle.dumps(result))
    with pytest.raises(ValueError, match="live solution"):
        tfit.fit_tip_parameters(back)


@pytest.mark.integration
def test_tipfields_round_trip(tmp_path):
    result, _ = solved(10.0, "not-immersed")
    result.tipfields = tf.tip_fields(result, radii=(1e-3,), axis_x1=np.linspace(-0.5, 0.5, 21))
    try:
        path = nc.save_result(tmp_path / "tip.h5", result)
    finally:
        tipfields, result.tipfields = result.tipfields, None
    back = nc.load_result(path).tipfields
    np.testing.assert_equal(dataclasses.asdict(back.parameters), dataclasses.asdict(tipfields.parameters))  # NaN == NaN
    assert back.parameters.T.resolved and back.parameters.T.error > 0 and back.parameters.T_method == "interaction"
    np.testing.assert_array_equal(back.angular[0].values["mu"], tipfields.angular[0].values["mu"])
    np.testing.assert_array_equal(back.angular[0].asymptotic["c"], tipfields.angular[0].asymptotic["c"])
    np.testing.assert_array_equal(back.axis.sigma11, tipfields.axis.sigma11)


@pytest.mark.integration
def test_cli_json_has_tip_keys(capsys):
    from ngcrack.cli.main import TIP_KEYS, main

    assert main(["run", "--Pe", "10", "--faces", "not-immersed", "--order", "3", "--json", "-q"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(TIP_KEYS) <= set(out)
    assert out["kappa"] is None and out["mu_tip_norm"] < 0.5
    assert out["KI_opening_norm"] == pytest.approx(out["KI_norm"], rel=1e-2)
    # K_I from J* of the fits' own solve (order 5, not --order 3): within its bar of the run's
    assert abs(out["KI_norm"] - out["KI_over_Ke"] * K_E) <= out["KI_norm_error"]
    assert out["tip_discretization"]["order"] == 5 and out["tip_discretization"]["richer_order"] == 6
    assert out["tip_unresolved_reasons"].keys() == set(out["tip_unresolved"])
    assert main(["run", "--Pe", "10", "--order", "3", "--json", "-q", "--no-tip-fields"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert not set(TIP_KEYS) & set(out)


@pytest.mark.verification
@pytest.mark.slow
@pytest.mark.parametrize("faces", ["immersed", "not-immersed"])
def test_t_stress_is_negative_at_pe_1e3_with_a_resolved_tip(faces):
    """Section 6.1: T < 0 also for a fast crack.  At Pe = 1e3 the default order 5 does not
    resolve the stresses at r ~ 1e-2 l_ss well enough for T (residual 0.14); orders 7 and 8
    with the tip refined to 1e-5 / 1e-6 l_ss do (residual < 1e-2): measured T = -1.135 /
    -0.948 immersed, -1.307 / -1.120 not immersed on [1e-2, 1e-1] l_ss."""
    values = []
    for order, depth in ((7, 1e-5), (8, 1e-6)):
        result, _ = solved(1e3, faces, order=order, tip_depth=depth)
        fit = tfit.fit_t_stress(result, (1e-5, 1e-4))
        assert fit.residual < 2e-2
        values.append(fit.value)
    assert max(values) < -0.5
    assert abs(values[0] - values[1]) < 0.3


@pytest.mark.integration
def test_unresolved_fit_round_trips_with_its_reason(tmp_path):
    """An unresolved parameter is NaN in the file, None in the summary with its reason, and no
    flag of the solve (the default order-5 mesh does not resolve mu_tip at Pe = 1e5)."""
    result, _ = solved(1e5, "not-immersed")
    result.tipfields = tf.tip_fields(result)
    flags = list(result.flags)
    try:
        path = nc.save_result(tmp_path / "tip.h5", result)
    finally:
        result.tipfields = None
    back = nc.load_result(path)
    assert not any(code.endswith("_unresolved") for code in flag_codes(back.flags)) and back.flags == flags
    fit = back.tipfields.parameters.mu_tip
    assert not fit.resolved and math.isnan(fit.value) and fit.fitted > 0 and fit.error > tfit.UNRESOLVED_ABOVE["mu_tip"]
    summary = back.summary()
    assert summary["mu_tip_norm"] is None and summary["mu_tip_norm_error"] is None
    assert "mu_tip" in summary["tip_unresolved"]
    assert "exceeds 0.05" in summary["tip_unresolved_reasons"]["mu_tip"]


# -- T from the interaction integral, error bars ------------------------------------------------
@pytest.mark.unit
@pytest.mark.parametrize("condition", ["stress", "strain"])
def test_point_force_field_is_traction_free_in_equilibrium_and_gives_T_over_E(condition):
    """The auxiliary field of t_interaction: div sigma' = 0, sigma' = C eps' with eps' the
    symmetric part of the displacement gradient, sigma'.n = 0 on the faces, a resultant
    balancing the unit force, and the contour integral with a uniform sigma = T e1 e1 (and
    a uniform mu, which must drop out) equal to T / E~ (Kfouri)."""
    law = plane_law(NU, condition)
    lam, beta = law.stress_coefficients()

    def aux(x, y):
        return asy.point_force_field(np.asarray(x, float), np.asarray(y, float), lam=lam, e_tilde=law.e_tilde)

    x, y, d = 0.3, 0.2, 1e-6
    a = aux(x, y)
    ds11 = (aux(x + d, y)["sigma11"] - aux(x - d, y)["sigma11"]) / (2 * d)
    ds12y = (aux(x, y + d)["sigma12"] - aux(x, y - d)["sigma12"]) / (2 * d)
    ds12x = (aux(x + d, y)["sigma12"] - aux(x - d, y)["sigma12"]) / (2 * d)
    ds22 = (aux(x, y + d)["sigma22"] - aux(x, y - d)["sigma22"]) / (2 * d)
    assert abs(ds11 + ds12y) < 1e-6 and abs(ds12x + ds22) < 1e-6
    e11, u21 = a["du1"]
    tr_eps = (a["sigma11"] + a["sigma22"]) / (2 + 2 * lam)
    assert a["sigma11"] == pytest.approx(2 * e11 + lam * tr_eps, rel=1e-12)
    dtr = (aux(x + d, y)["sigma11"] + aux(x + d, y)["sigma22"] - aux(x - d, y)["sigma11"]
           - aux(x - d, y)["sigma22"]) / (2 * d) / (2 + 2 * lam)
    assert a["dtr1"] == pytest.approx(dtr, rel=1e-6)
    for th in (math.pi, -math.pi):  # the faces
        f = aux(math.cos(th), math.sin(th) + 0.0)
        assert abs(f["sigma22"]) < 1e-14 and abs(f["sigma12"]) < 1e-14
    th = np.linspace(-math.pi, math.pi, 40001)[:-1]
    f = aux(np.cos(th), np.sin(th))
    n1, n2 = np.cos(th), np.sin(th)
    assert (f["sigma11"] * n1 + f["sigma12"] * n2).mean() * 2 * math.pi == pytest.approx(-1.0, rel=1e-9)
    # uniform T and mu_tip: sigma0 = T e1 e1, eps0 = C^-1 (sigma0 + beta mu_tip I)
    T, mu_tip = -1.3, 0.7
    k = lam / (2 + 2 * lam)
    s0 = np.array([[T + beta * mu_tip, 0.0], [0.0, beta * mu_tip]])
    e0 = (s0 - k * np.trace(s0) * np.eye(2)) / 2
    e11a, u21a = f["du1"]
    P1 = T * e11a + f["sigma11"] * e0[0, 0] - (f["sigma11"] * e0[0, 0] + f["sigma22"] * e0[1, 1])
    P2 = f["sigma12"] * e0[0, 0]
    M = -(P1 * n1 + P2 * n2).mean() * 2 * math.pi
    assert M == pytest.approx(T / law.e_tilde, rel=1e-9)


@pytest.mark.verification
def test_t_interaction_is_path_independent_and_converges_in_order():
    """Pe = 1e-2: T on the J* domains within 1e-5 of each other (measured 4e-6), order 5 and
    order 7 graded 100x deeper within 1e-4 (measured 7e-6); the pointwise fit on the deep
    mesh on [5e-3, 5e-2] h agrees within its truncation (measured -1.2118 against -1.2088)."""
    T5 = tfit.t_interaction(solved(1e-2)[0], (0.3, 0.5, 0.8))
    fine, tip7 = solved(1e-2, order=7, tip_depth=1e-5)
    T7 = tfit.t_interaction(fine, (0.3, 0.5, 0.8))
    assert np.ptp(T5) < 1e-5 * abs(T5.mean()) and np.ptp(T7) < 1e-5 * abs(T7.mean())
    assert T5.mean() == pytest.approx(T7.mean(), abs=1e-4)
    assert tip7.T_method == "interaction" and tip7.T.value == pytest.approx(T7.mean(), rel=1e-12)
    assert tfit.fit_t_stress(fine, (5e-3, 5e-2)).value == pytest.approx(T7.mean(), abs=5e-3)


@pytest.mark.verification
@pytest.mark.parametrize("pe, faces", [(10.0, "immersed"), (1e3, "not-immersed")])
def test_error_bars_cover_a_resolved_reference(pe, faces):
    """Every parameter resolved at the default discretisation and on the reference (order 7,
    the tip graded 100x deeper) lies within its error bar of the reference (the benchmark
    over 1e-3 <= Pe <= 1e7 and both faces: benchmarks/tip_fit_errors.py); at these two
    points that is all of K_I, K_I (opening), T, c1 (Pe = 10) and kappa / mu_tip."""
    _, tip = solved(pe, faces)
    _, ref = solved(pe, faces, order=7, tip_depth=1e-5)
    checked = []
    for name, fit in tip.fits().items():
        other = ref.fits()[name]
        if fit.resolved and other.resolved:
            assert abs(fit.value - other.value) <= fit.error, (name, fit, other)
            checked.append(name)
    assert abs(tip.KI - ref.KI) <= tip.KI_error
    assert {"T", "KI_opening", "kappa" if faces == "immersed" else "mu_tip"} <= set(checked)
    assert tip.T.error < 0.05  # resolved, not vacuous


@pytest.mark.integration
def test_unresolved_is_null_with_its_reason_in_json_and_once_in_the_text(capsys):
    """Pe = 1e7: T is not resolved by the fits' own solves (order 5 graded to 1e-4 l_ss, order 6
    to 1e-5 l_ss), nor c1; kappa is (measured 2.990 +- 0.022).  No warning on stderr: the text
    says it once, in the summary."""
    from ngcrack.cli.main import main

    assert main(["run", "--Pe", "1e7", "--json", "-q"]) == 0
    captured = capsys.readouterr()
    out = json.loads(captured.out)
    assert out["T_norm"] is None and out["T_norm_error"] is None
    assert {"T", "c1"} <= set(out["tip_unresolved"]) and {"T", "c1"} <= set(out["tip_unresolved_reasons"])
    assert "exceeds 0.2" in out["tip_unresolved_reasons"]["T"]
    assert not any(code.endswith("_unresolved") for code in out["flag_codes"])
    assert abs(out["kappa"] - 3) <= out["kappa_error"] + 0.01 and out["kappa_error"] < 0.05
    assert "unresolved" not in captured.err
    assert main(["run", "--Pe", "1e7", "-q"]) == 0
    captured = capsys.readouterr()
    text = captured.out
    assert "T/(G eps_inf) = unresolved" in text and "Omega c1/eps_inf = unresolved" in text
    assert text.count("unresolved: T:") == 1 and "unresolved" not in captured.err
    assert re.search(r"kappa = 2\.9\d{3} \+- \d\.\de-0[23];", text), text


@pytest.mark.integration
def test_the_first_run_prints_no_warning(capsys):
    """The README's first command: no warning on stderr, every reported parameter with its bar."""
    from ngcrack.cli.main import main

    assert main(["run", "--Pe", "10", "--faces", "immersed"]) == 0
    captured = capsys.readouterr()
    assert "warning" not in captured.err, captured.err
    assert "unresolved" not in captured.err
    assert re.search(r"T/\(G eps_inf\) = -1\.0\d{3} \+- ", captured.out), captured.out
    assert re.search(r"kappa = 2\.9\d{3} \+- ", captured.out), captured.out


@pytest.mark.verification
def test_fit_windows_follow_the_mesh_and_the_asymptotic_region():
    """The windows scale with the innermost element size s0, stop at min(0.1 L, tip_size),
    and a mesh too coarse for a window and its neighbour leaves the parameter unresolved."""
    result, tip = solved(10.0)
    s0 = tfit.innermost_element_size(result)
    disc = result.discretization
    assert disc.tip_size * disc.tip_factor ** 7 < s0 < disc.tip_size * disc.tip_factor ** 5  # 6 levels
    L = 0.1
    base, others, ok = tfit.fit_windows(result, "mu", tip_element=s0)
    assert ok and base == pytest.approx((2.5 * s0, 25 * s0)) and others[0] == pytest.approx((7.5 * s0, 75 * s0))
    assert (tip.kappa.r_min, tip.kappa.r_max) == pytest.approx(base)
    base, others, ok = tfit.fit_windows(result, "opening", tip_element=s0)
    assert ok and base == pytest.approx((0.1 * L / 10, 0.1 * L)) and others[0][0] >= 2 * s0
    half = tfit.fit_windows(result, "mu", tip_element=s0 / 2)[0]
    assert half == pytest.approx((1.25 * s0, 12.5 * s0))  # a deeper grading moves mu inward
    assert not tfit.fit_windows(result, "mu", tip_element=1e-3)[2]  # 75 s0 > 0.1 L
    assert not tfit.fit_windows(result, "T", tip_element=2e-4)[2]  # 5 s0 > r_hi / 30
    base, _, _ = tfit.fit_windows(result, "T", cohesive_length=1e-5, tip_element=s0)
    assert base[0] >= 10 * 1e-5  # and outside a cohesive zone


@pytest.mark.unit
def test_error_bar_marks_what_it_cannot_bound():
    fit = tfit.Fit(1.0, 1e-3, 1e-3, 1e-2, 10, bound=0.01)
    near, far = tfit.Fit(1.02, 0, 0, 0, 1), tfit.Fit(1.5, 0, 0, 0, 1)
    good = tfit.error_bar([fit, near], ok=True, threshold=0.1)
    assert good.resolved and good.value == 1.0 and good.error == pytest.approx(tfit.SPREAD_FACTOR * 0.02)
    assert tfit.error_bar([fit, tfit.Fit(1.001, 0, 0, 0, 1)], ok=True, threshold=0.1).error == 0.01  # the bound
    bad = tfit.error_bar([fit, far], ok=True, threshold=0.1)
    assert not bad.resolved and math.isnan(bad.value) and bad.fitted == 1.0
    assert not tfit.error_bar([fit, near], ok=False, threshold=0.1).resolved
    assert not tfit.error_bar([fit], ok=True, threshold=0.1).resolved  # no neighbour, no bar


@pytest.mark.integration
def test_a_zone_as_long_as_h_leaves_the_fits_unresolved_not_a_traceback(capsys):
    """With l_c = h every fit window (beyond 10-100 l_c) lies outside the asymptotic region, the mu
    window even outside the strip: the parameters are null with their reasons, J* is reported
    (found by hypothesis: ``run --Pe 1 --lc 1.0`` raised "point (100, 1e-07) not found")."""
    from ngcrack.cli.main import main

    assert main(["run", "--Pe", "1", "--lc", "1.0", "--order", "1", "--json", "--quiet"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["J_over_Je"] > 0
    for key in ("T_norm", "kappa", "KI_opening_norm"):
        assert obj[key] is None, key
    assert {"T", "kappa", "KI_opening"} <= set(obj["tip_unresolved"])
    assert "no fit window" in obj["tip_unresolved_reasons"]["kappa"]


@pytest.mark.integration
def test_a_failed_solve_of_the_fits_leaves_the_run_standing(capsys, monkeypatch):
    """The fits' own solves can fail where the run's succeeded: J* is reported, the tip keys are
    null and the failure is said once on stderr (a warning: a solve did fail), rc 0."""
    import ngcrack.api
    from ngcrack.cli.main import main
    from ngcrack.errors import SolveError

    real = ngcrack.api.solve

    def failing(problem, discretization=None, **kwargs):
        if discretization is not None and discretization.order >= 5:
            raise SolveError("Newton did not converge", {})
        return real(problem, discretization, **kwargs)

    monkeypatch.setattr(ngcrack.api, "solve", failing)
    assert main(["run", "--Pe", "10", "--order", "2", "--json", "-q"]) == 0
    captured = capsys.readouterr()
    out = json.loads(captured.out)
    assert out["J_over_Je"] > 0 and out["T_norm"] is None and out["tip_discretization"] is None
    assert captured.err.count("no crack-tip fits: their solve failed") == 1
