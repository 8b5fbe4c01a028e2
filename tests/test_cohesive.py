"""The poroelastic cohesive zone of Section 5 on the long strip (Figs. 9, 12, 13)."""

from __future__ import annotations

import numpy as np
import pytest

import ngcrack as nc
from ngcrack.fem.solver import SolveError
from ngcrack.physics import cohesive

NU = 0.2414


def fresh_solve(pe, faces="immersed", lc=1e-5, eps=1e-3, solve=nc.solve, **disc):
    problem = nc.StripProblem(peclet=pe, faces=faces, cohesive_length=lc, applied_strain=eps,
                              poisson_ratio=NU)
    return solve(problem, nc.Discretization(**disc), snapshot=False)


@pytest.fixture
def solve(solved):
    """``fresh_solve`` solved once per run (conftest ``solved``): test_tipfields solves some of
    these strips too, and Figs. 9 and 12 share a point."""
    return lambda pe, faces="immersed", lc=1e-5, eps=1e-3, **disc: fresh_solve(pe, faces, lc, eps, solved, **disc)


def no_zone(pe, faces, solve=nc.solve):
    return solve(nc.StripProblem(peclet=pe, faces=faces), snapshot=False).J_over_Je


@pytest.mark.unit
def test_paper_pairing_of_faces_and_zones():
    assert nc.StripProblem(peclet=1, cohesive_length=1e-3).zone == "permeable"
    assert nc.StripProblem(peclet=1, cohesive_length=1e-3, faces="not-immersed").zone == "impermeable"
    with pytest.raises(ValueError, match="zone"):
        nc.StripProblem(peclet=1, zone="permeable")
    with pytest.raises(ValueError, match="cohesive_length"):
        nc.StripProblem(peclet=1, cohesive_length=0.0)


@pytest.mark.verification
@pytest.mark.parametrize("faces", ["immersed", "not-immersed"])
@pytest.mark.parametrize("pe", [0.1, 10.0])
def test_small_zone_does_not_change_slow_cracks(pe, faces, solve, solved):
    """l_c/h = 1e-5, Pe <= 10: J*/J_e equals the no-zone value within 1e-3 (Fig. 9 vs Fig. 6)."""
    r = solve(pe, faces)
    assert abs(r.J_over_Je - no_zone(pe, faces, solved)) < 1e-3
    assert not r.flags


@pytest.mark.verification
@pytest.mark.parametrize("pe, faces", [(1.0, "immersed"), (1e3, "immersed"), (1e5, "immersed"),
                                       (1.0, "not-immersed"), (1e3, "not-immersed")])
def test_tip_opening_and_domain_j_agree(pe, faces, solve):
    """J*_tip from the opening (5.8)/(5.10) and the domain J* with the zone terms of
    (5.7)/(5.9) are independent; they agree within 1e-4 (in J*/J_e)."""
    r = solve(pe, faces)
    assert abs(r.J_over_Je - r.J_domain_over_Je) < 1e-4
    assert r.J_spread < 1e-5


@pytest.mark.verification
def test_not_immersed_approaches_the_applied_energy_release_rate(solve):
    """Not immersed at Pe = 1e3: J*/J_e tends to J_a/J_e = 1/(1 + 2 l_c/h) (6.5) as l_c/h grows."""
    gaps = []
    for lc in (0.1, 1.0):
        r = solve(1e3, "not-immersed", lc=lc)
        ja = 1.0 / (1.0 + 2.0 * lc)
        gaps.append((ja - r.J_over_Je) / ja)
    assert 0 < gaps[0] < 0.015       # measured 1.0 % (Fig. 13b: about 1 % below J_a at l_c/h = 0.1)
    assert 0 < gaps[1] < 0.003       # measured 0.15 %
    assert gaps[1] < gaps[0] / 3


@pytest.mark.verification
def test_fig9_trends_above_pe_100(solve):
    """l_c/h = 1e-5, eps_inf = 1e-3: for Pe > 100 the immersed J*/J_e falls and the
    not-immersed one rises toward 1 (Section 6.2)."""
    peclets = [1e2, 1e3, 1e4, 1e5]
    imm = np.array([solve(pe, "immersed", order=4).J_over_Je for pe in peclets])
    notimm = np.array([solve(pe, "not-immersed", order=4).J_over_Je for pe in peclets])
    assert np.all(np.diff(imm) < 0), imm
    assert np.all(np.diff(notimm) > 0), notimm
    # above the no-zone fast limit 2(1+nu)/3 and on its way to 1 (0.89 at Pe = 1e5)
    assert notimm[-1] > nc.closed_form("J_fast", NU) + 0.05


@pytest.mark.verification
def test_fig12_strain_dependence(solve):
    """Immersed: J*/J_e grows with eps_inf at Pe = 1e6, nearly constant at Pe = 1e2."""
    strains = [1e-4, 1e-3, 1e-2]
    fast = [solve(1e6, eps=e, order=4).J_over_Je for e in strains]
    slow = [solve(1e2, eps=e, order=4).J_over_Je for e in strains]
    assert fast[0] < fast[1] < fast[2] and fast[2] > 1.5 * fast[0]
    assert max(slow) - min(slow) < 0.02 * max(slow)


@pytest.mark.verification
def test_impermeable_zone_is_linear_in_the_strain(solve):
    """sigma_c = k delta: the not-immersed problem is linear, J*/J_e independent of eps_inf."""
    a = solve(1e3, "not-immersed", lc=1e-3, eps=1e-4)
    b = solve(1e3, "not-immersed", lc=1e-3, eps=1e-2)
    assert a.newton_iterations == 0
    assert a.J_over_Je == pytest.approx(b.J_over_Je, rel=1e-9)
    assert a.delta_tip_norm == pytest.approx(b.delta_tip_norm, rel=1e-9)


@pytest.mark.verification
@pytest.mark.parametrize("pe, eps", [(1e-2, 1e-4), (1e-2, 1e-2), (1e7, 1e-4), (1e7, 1e-2)])
def test_newton_converges_over_the_range(pe, eps, solve):
    r = solve(pe, eps=eps)
    assert 1 <= r.newton_iterations <= 10
    assert r.diagnostics["newton_history"][-1] < r.diagnostics["newton_history"][0]
    assert abs(r.J_over_Je - r.J_domain_over_Je) < 2e-4
    assert 0 < r.J_over_Je < 1


@pytest.mark.unit
def test_newton_failure_is_an_error_with_its_history(monkeypatch):
    import ngcrack.models.strip as strip

    monkeypatch.setattr(strip, "NEWTON_TOLERANCE", 1e-40)  # unreachable
    monkeypatch.setattr(strip, "NEWTON_MAXIT", 3)
    with pytest.raises(SolveError, match="Newton failed") as info:
        fresh_solve(1e4, order=2)  # a solve of its own: the run's shared solves are not patched
    assert len(info.value.diagnostics["newton_history"]) >= 2


@pytest.mark.verification
def test_zone_profiles_and_traction_separation(solve):
    r = solve(10.0, lc=1e-3)
    p = r.profiles
    ahead = p.x1 > 0
    assert np.all(np.isnan(p.traction[~ahead]))
    # opening ahead of the tip is the zone opening; it starts at delta_f and decays
    i0 = np.argmin(np.where(ahead, p.x1, np.inf))
    assert p.opening[i0] == pytest.approx(r.delta_tip_norm, rel=1e-3)
    # far ahead: traction = bulk sigma22 = 4 G eps_s with eps_s = eps/(1 + l_c/h)
    far = p.x1 > 20
    assert np.allclose(p.traction[far], 4.0 / (1 + 1e-3), rtol=1e-6)
    assert np.allclose(p.sigma22[far], 4.0 / (1 + 1e-3), rtol=1e-6)
    delta, sigma = nc.traction_separation(r)
    assert delta.shape == sigma.shape and np.all(np.isfinite(sigma))
    # permeable zone: sigma_c = k delta - mu/Omega, with k = 1/l_c in these units
    mu = p.mu[ahead]
    np.testing.assert_allclose(sigma, delta / 1e-3 - mu, rtol=1e-10, atol=1e-10)


@pytest.mark.integration
def test_zone_result_file_round_trip(tmp_path):
    r = nc.solve(nc.StripProblem(peclet=10.0, cohesive_length=1e-3), nc.Discretization(order=2))
    path = tmp_path / "zone.h5"
    nc.save_result(path, r)
    back = nc.load_result(path)
    assert back.problem == r.problem
    assert back.delta_tip_norm == r.delta_tip_norm
    assert back.newton_iterations == r.newton_iterations
    assert back.J_domain_over_Je == r.J_domain_over_Je
    np.testing.assert_array_equal(back.profiles.traction, r.profiles.traction)


@pytest.mark.unit
def test_zone_discretisation_defaults():
    """With a cohesive zone the displacement is one order higher (offset 2) and the permeable
    zone gets ligament layers when l_ss < h; either can be forced."""
    d = nc.Discretization()
    assert d.resolved_displacement_offset(None) == 1
    assert d.resolved_displacement_offset("permeable") == d.resolved_displacement_offset("impermeable") == 2
    assert nc.Discretization(displacement_offset=1).resolved_displacement_offset("permeable") == 1
    assert d.resolved_ligament_levels(1e-4, "permeable") > 0
    assert d.resolved_ligament_levels(1e-4, "impermeable") == 0
    assert d.resolved_ligament_levels(2.0, "permeable") == 0  # l_ss >= h: no layer to resolve
    assert nc.Discretization(ligament_layers="on").resolved_ligament_levels(1e-4, None) > 0
    with pytest.raises(ValueError, match="displacement_offset"):
        nc.Discretization(displacement_offset=3)
    with pytest.raises(ValueError, match="ligament_layers"):
        nc.Discretization(ligament_layers="yes")


@pytest.mark.verification
@pytest.mark.slow
def test_order_convergence_of_the_tip_opening_pe1e4():
    """Convergence of the zone in the order: at Pe = 1e4, immersed, l_c/h = 1e-5, successive orders of J*_tip (from the
    opening, (5.8)) within 1e-5 by order 5.  Measured on the default discretisation
    (displacement order p + 2, crack-face and ligament layers): J*_tip/J_e 0.78511716,
    0.78509728, 0.78509700 at p = 4, 5, 6 (steps 2.0e-5, 2.7e-7); with the displacement
    order p + 1 and no layers the steps were 2.3e-4 and 3.3e-5."""
    problem = nc.StripProblem(peclet=1e4, faces="immersed", cohesive_length=1e-5)
    r = {p: nc.solve(problem, nc.Discretization(order=p), keep_solution=False, snapshot=False)
         for p in (4, 5, 6)}
    assert abs(r[6].J_over_Je - r[5].J_over_Je) < 1e-5
    assert abs(r[5].J_over_Je - r[4].J_over_Je) < 5e-5
    for p in (5, 6):
        assert abs(r[p].J_over_Je - r[p].J_domain_over_Je) < 1e-5


@pytest.mark.integration
def test_g_is_the_papers_opening_in_json_and_result_file(tmp_path, capsys):
    """(6.7): delta_f = 2 h eps_inf g.  With the impermeable zone J* = k delta_f^2/2 (5.10),
    k = G/l_c, J_e = 4 G eps_inf^2 h, so g = sqrt(2 (l_c/h) J*/J_e).  J*_tip is computed from
    delta_f, so g is checked against the domain J* of the same solve (the zone terms of (5.9),
    not the opening: within 3.6e-4 at order 2, tolerance 2e-3) and against the opening profile
    ahead of the tip in the result file (5e-5): a factor 2 wrong in g fails by 100 %.  The same
    g in ``ngcrack run --json``, the HDF5 result file (/scalars/g) and ``Result.g``."""
    import json

    import h5py

    from ngcrack.cli.main import main

    lc = 1e-3
    path = tmp_path / "zone.h5"
    rc = main(["run", "--Pe", "10", "--faces", "not-immersed", "--lc", str(lc), "--order", "2",
               "--json", "-q", "--no-tip-fields", "-o", str(path)])
    out, err = capsys.readouterr()
    assert rc == 0, err
    obj = json.loads(out)
    assert obj["g"] == pytest.approx(np.sqrt(2.0 * lc * obj["J_domain_over_Je"]), rel=2e-3)
    with h5py.File(path, "r") as h5:
        assert float(h5["scalars/g"][()]) == obj["g"]
    result = nc.load_result(path)
    assert result.g == obj["g"]
    p = result.profiles
    ahead = np.where(p.x1 > 0, p.x1, np.inf)
    tip = np.argmin(ahead)
    assert ahead[tip] < 1e-6 and obj["g"] == pytest.approx(0.5 * p.opening[tip], rel=5e-4)
    # without a zone there is no opening: null, not 0
    rc = main(["run", "--Pe", "10", "--order", "1", "--json", "-q", "--no-tip-fields"])
    out, _ = capsys.readouterr()
    assert rc == 0 and json.loads(out)["g"] is None


@pytest.mark.unit
@pytest.mark.parametrize("zone", cohesive.ZONES)
def test_traction_and_j_tip_come_from_the_one_potential(zone):
    """sigma_c (5.2) = d phi_c/d delta of (5.1) (central differences); J*_tip (5.8)/(5.10) is the
    work of the traction over the opening at fixed mu_tip, int_0^delta_f sigma_c d delta
    (Gauss-Legendre, exact for the linear law); the impermeable zone's law does not see mu."""
    lc, delta, mu, h = 0.3, 0.02, -0.7, 1e-6
    phi = cohesive.cohesive_potential
    derivative = (phi(zone, lc, delta + h, mu) - phi(zone, lc, delta - h, mu)) / (2 * h)
    assert cohesive.cohesive_traction(zone, lc, delta, mu) == pytest.approx(derivative, rel=1e-8)
    nodes, weights = np.polynomial.legendre.leggauss(4)
    s = 0.5 * delta * (nodes + 1.0)
    work = 0.5 * delta * sum(w * cohesive.cohesive_traction(zone, lc, x, mu) for x, w in zip(s, weights))
    assert cohesive.j_tip(zone, lc, delta, mu) == pytest.approx(work, rel=1e-12)
    assert cohesive.j_tip(zone, lc, delta, mu) > 0
    other_mu = cohesive.j_tip(zone, lc, delta, mu + 0.5)
    assert (other_mu == cohesive.j_tip(zone, lc, delta, mu)) == (zone == "impermeable")
    assert cohesive.opening(0.01) == 0.02
