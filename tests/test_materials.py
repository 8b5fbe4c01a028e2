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


def test_plane_stress_sigma33_vanishes():
    """(2.8) is the eps33 that makes the 3D stress sigma33 = 2 eps33 + 2nu/(1-2nu) e - mu vanish."""
    nu = 0.3
    law = plane_law(nu)
    e = np.array([[1e-3, 2e-4], [2e-4, -5e-4]])
    mu = 1e-3
    e33 = law.eps33(e, mu)
    vol = e[0, 0] + e[1, 1] + e33
    assert 2 * e33 + 2 * nu / (1 - 2 * nu) * vol - mu == pytest.approx(0, abs=1e-15)
    assert law.volumetric(e, mu) == pytest.approx(vol, rel=1e-12)  # (2.2)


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


def test_mobility_gives_unit_effective_diffusivity():
    nu = 0.2414
    # (2.14): D*_s = G M0 Omega^2/(1-2nu); plane strain D* = 2(1-nu)/(1-2nu) G M0 Omega^2
    assert plane_law(nu).mobility / (1 - 2 * nu) == pytest.approx(1.0)
    m = plane_law(nu, "strain").mobility
    assert 2 * (1 - nu) / (1 - 2 * nu) * m == pytest.approx(1.0)


@pytest.mark.parametrize("bad", [0.5, -0.1, float("nan"), 0.7])
def test_bad_poisson_ratio(bad):
    with pytest.raises(ValueError, match="poisson_ratio"):
        plane_law(bad)


@pytest.mark.parametrize("condition", ["stress", "strain"])
def test_j_e_and_k_e_of_the_strip_and_of_the_tip_model_agree(condition):
    """K_e = sqrt(J_e E~_u) (3.4), (3.5): the crack-tip model's J_e = K_e^2/E~_u at the strip's
    K_e is the strip's J_e = 4 G eps^2 h, and E~ of the law is the module function's."""
    from ngcrack.physics.law import (
        e_tilde,
        j_elastic,
        k_elastic,
        stress_intensity,
        undrained_e_tilde,
        undrained_j_elastic,
    )

    assert undrained_j_elastic(k_elastic(condition), condition) == pytest.approx(j_elastic(1.0), rel=1e-15)
    assert undrained_e_tilde(condition) == e_tilde(0.5, condition)
    law = plane_law(0.3, condition)
    assert law.e_tilde == e_tilde(0.3, condition)
    assert stress_intensity(-1.0, e_tilde=law.e_tilde) == 0.0
    assert stress_intensity(2.0, e_tilde=law.e_tilde) ** 2 == pytest.approx(2.0 * law.e_tilde, rel=1e-15)  # (4.9)
