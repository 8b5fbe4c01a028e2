"""The constitutive laws of Section 2: derivatives of the free energy, far fields, limits."""

from __future__ import annotations

import numpy as np
import pytest

from ngcrack.physics.law import plane_law

pytestmark = pytest.mark.unit

RNG = np.random.default_rng(7)
I2 = np.eye(2)


def energy(law, e, mu):
    return float(law.free_energy(e, mu))


@pytest.mark.parametrize("condition", ["stress", "strain"])
@pytest.mark.parametrize("nu", [0.0, 0.2414, 0.45])
def test_free_energy_derivatives(condition, nu):
    """d phi/d eps_ab = sigma_ab and d phi/d mu = -Omega(c - c0) (3.7), by central differences."""
    law = plane_law(nu, condition)
    a = RNG.normal(size=(2, 2)) * 1e-2
    e = 0.5 * (a + a.T)
    mu = 3e-3
    h = 1e-6
    sigma = law.stress(e, mu, I2)
    for i in range(2):
        for j in range(2):
            d = np.zeros((2, 2))
            d[i, j] = d[j, i] = h
            # symmetric perturbation: d phi = sigma_ij d eps_ij summed over both (ij), (ji)
            num = (energy(law, e + d, mu) - energy(law, e - d, mu)) / (2 * h)
            expected = sigma[i, j] * (1 if i == j else 2)
            assert num == pytest.approx(expected, rel=1e-6, abs=1e-10)
    dmu = (energy(law, e, mu + h) - energy(law, e, mu - h)) / (2 * h)
    assert dmu == pytest.approx(-law.volumetric(e, mu), rel=1e-6, abs=1e-10)


def stress_3d(e3, mu, nu):
    """The 3D law of Section 2 written out here, G = Omega = 1: sigma_ij = 2 [eps_ij + nu/(1-2nu)
    eps_kk delta_ij] - mu delta_ij, and Omega (c - c0) = eps_kk."""
    return 2 * (e3 + nu / (1 - 2 * nu) * np.trace(e3) * np.eye(3)) - mu * np.eye(3)


def free_energy_3d(e3, mu, nu):
    """phi/G = eps_ij eps_ij + nu/(1-2nu) eps_kk^2 - mu eps_kk, whose eps-derivative is stress_3d."""
    return float(np.sum(e3 * e3) + nu / (1 - 2 * nu) * np.trace(e3) ** 2 - mu * np.trace(e3))


def embed(e, e33):
    e3 = np.zeros((3, 3))
    e3[:2, :2] = e
    e3[2, 2] = e33
    return e3


@pytest.mark.parametrize("nu", [0.0, 0.2414, 0.3, 0.45])
def test_plane_stress_is_the_3d_law_with_sigma33_zero(nu):
    """(2.8)-(2.10): eps33 solved numerically (brentq) from sigma33 = 0 of the 3D law gives the
    law's eps33, in-plane stress, Omega (c - c0) = eps_kk and free energy."""
    from scipy.optimize import brentq

    law = plane_law(nu)
    for _ in range(3):
        a = RNG.normal(size=(2, 2)) * 1e-2
        e, mu = 0.5 * (a + a.T), float(RNG.normal()) * 1e-2
        e33 = brentq(lambda x, e=e, mu=mu: stress_3d(embed(e, x), mu, nu)[2, 2], -1.0, 1.0, xtol=1e-15)
        e3 = embed(e, e33)
        assert law.eps33(e, mu) == pytest.approx(e33, abs=1e-13)
        np.testing.assert_allclose(law.stress(e, mu, I2), stress_3d(e3, mu, nu)[:2, :2], atol=1e-12)
        assert law.volumetric(e, mu) == pytest.approx(np.trace(e3), abs=1e-13)
        assert energy(law, e, mu) == pytest.approx(free_energy_3d(e3, mu, nu), rel=1e-9, abs=1e-14)


@pytest.mark.parametrize("nu", [0.0, 0.2414, 0.45])
def test_plane_strain_is_the_3d_law_with_eps33_zero(nu):
    law = plane_law(nu, "strain")
    a = RNG.normal(size=(2, 2)) * 1e-2
    e, mu = 0.5 * (a + a.T), 4e-3
    e3 = embed(e, 0.0)
    np.testing.assert_allclose(law.stress(e, mu, I2), stress_3d(e3, mu, nu)[:2, :2], atol=1e-12)
    assert law.volumetric(e, mu) == pytest.approx(np.trace(e3), abs=1e-14)
    assert energy(law, e, mu) == pytest.approx(free_energy_3d(e3, mu, nu), rel=1e-9, abs=1e-14)


@pytest.mark.parametrize("condition, e11", [("stress", 0.0), ("strain", -1.0)])
def test_undrained_far_field(condition, e11):
    """Far ahead: c = c0 with mu_inf = -2 G Omega eps_inf and sigma22 = 4 G eps_inf (Section 6),
    in plane strain with the relaxed eps11 = -eps_inf and sigma11 = 0."""
    law = plane_law(0.2414, condition)
    e = np.array([[e11, 0.0], [0.0, 1.0]])
    mu = -2.0
    assert law.volumetric(e, mu) == pytest.approx(0.0, abs=1e-14)
    s = law.stress(e, mu, I2)
    assert s[1, 1] == pytest.approx(4.0)
    if condition == "strain":
        assert s[0, 0] == pytest.approx(0.0, abs=1e-14)


def uniaxial(law, field, x, mu):
    e = np.array([[x, 0.0], [0.0, 0.0]])
    return law.stress(e, mu, I2)[0, 0] if field == "sigma11" else law.volumetric(e, mu)


@pytest.mark.parametrize("condition", ["stress", "strain"])
@pytest.mark.parametrize("nu", [0.0, 0.2414, 0.45])
def test_mobility_gives_unit_consolidation_diffusivity(condition, nu):
    """The Peclet number's D* (2.14) is the 1D consolidation coefficient: with eps22 = 0 and a
    fixed sigma11, c obeys dc/dt = D* d^2c/dx1^2 with D* = M0 / (d Omega c/d mu); M0 G Omega^2
    = ``mobility`` must make it 1 in both conditions.  d(Omega c)/d mu from the law's stress and
    volumetric strain by differences (both linear, so exact)."""
    law = plane_law(nu, condition)
    h = 1e-3
    ds_dx = (uniaxial(law, "sigma11", h, 0.0) - uniaxial(law, "sigma11", -h, 0.0)) / (2 * h)
    ds_dmu = (uniaxial(law, "sigma11", 0.0, h) - uniaxial(law, "sigma11", 0.0, -h)) / (2 * h)
    dv_dx = (uniaxial(law, "c", h, 0.0) - uniaxial(law, "c", -h, 0.0)) / (2 * h)
    dv_dmu = (uniaxial(law, "c", 0.0, h) - uniaxial(law, "c", 0.0, -h)) / (2 * h)
    dc_dmu = dv_dmu - dv_dx * ds_dmu / ds_dx  # along sigma11 = const
    assert law.mobility / dc_dmu == pytest.approx(1.0, rel=1e-12)


@pytest.mark.parametrize("bad", [0.5, -0.1, float("nan"), 0.7])
def test_bad_poisson_ratio(bad):
    with pytest.raises(ValueError, match="poisson_ratio"):
        plane_law(bad)


@pytest.mark.parametrize("condition", ["stress", "strain"])
@pytest.mark.parametrize("nu", [0.0, 0.3, 0.45])
def test_e_tilde_is_the_uniaxial_modulus_of_the_law(condition, nu):
    """E~/G of (4.5), (4.9) is sigma11/eps11 under sigma22 = 0 at fixed mu (drained; eps22
    solved from the law's stress)."""
    law = plane_law(nu, condition)

    def sigma(e11, e22):
        return law.stress(np.array([[e11, 0.0], [0.0, e22]]), 0.0, I2)

    e22 = -sigma(1.0, 0.0)[1, 1] / (sigma(1.0, 1.0)[1, 1] - sigma(1.0, 0.0)[1, 1])  # linear in e22
    assert sigma(1.0, e22)[1, 1] == pytest.approx(0.0, abs=1e-12)
    assert law.e_tilde == pytest.approx(sigma(1.0, e22)[0, 0], rel=1e-12)


@pytest.mark.parametrize("condition", ["stress", "strain"])
def test_j_e_and_k_e_of_the_strip_and_of_the_tip_model_agree(condition):
    """K_e = sqrt(J_e E~_u) (3.4), (3.5): the crack-tip model's J_e = K_e^2/E~_u at the strip's
    K_e is the strip's J_e = 4 G eps^2 h; K_I = sqrt(J* E~) (4.9) inverts G = K^2/E~."""
    from ngcrack.physics.law import energy_release_rate, j_elastic, k_elastic, stress_intensity, undrained_j_elastic

    assert undrained_j_elastic(k_elastic(condition), condition) == pytest.approx(j_elastic(1.0), rel=1e-15)
    law = plane_law(0.3, condition)
    assert stress_intensity(-1.0, e_tilde=law.e_tilde) == 0.0
    k = stress_intensity(2.0, e_tilde=law.e_tilde)
    assert energy_release_rate(k, poisson_ratio=0.3, condition=condition) == pytest.approx(2.0, rel=1e-14)
