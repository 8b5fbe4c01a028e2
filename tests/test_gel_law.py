"""The finite-strain gel law (ngcrack.physics.gel): free swelling, linearisation, stress as the
derivative of the energy, the measured-input constructor, the far fields and the slow limit."""

from __future__ import annotations

import numpy as np
import pytest

from ngcrack.physics.gel import (
    BOLTZMANN,
    WATER_VOLUME,
    GelLaw,
    drained_pure_shear,
    far_potential,
    j_elastic,
    plane_deformation,
    slow_limit,
    undrained_energy,
)

pytestmark = pytest.mark.unit

PAPER = GelLaw(N_Omega=1e-3, chi=0.2)


def _bisect(fun, a, b, n=200):
    fa = fun(a)
    for _ in range(n):
        m = 0.5 * (a + b)
        fm = fun(m)
        if np.sign(fm) == np.sign(fa):
            a, fa = m, fm
        else:
            b = m
    return 0.5 * (a + b)


def test_the_papers_gel_swells_to_3_215_with_nu_0_2414():
    assert PAPER.lam0 == pytest.approx(3.2150, abs=5e-5)
    assert PAPER.nu == pytest.approx(0.24144, abs=5e-6)
    assert PAPER.G == pytest.approx(1e-3 / PAPER.lam0, rel=1e-14)


@pytest.mark.parametrize(("n_omega", "chi", "nu"), [(1e-3, 0.4, 0.2497), (1e-2, 0.4, 0.2512), (1e-3, 0.68, 0.4909)])
def test_the_other_gels_of_the_note(n_omega, chi, nu):
    assert GelLaw(N_Omega=n_omega, chi=chi).nu == pytest.approx(nu, abs=6e-5)  # the note: 0.2497, 0.2512, 0.49


def test_the_swelling_equation_holds_at_lam0_with_a_bath_potential():
    law = GelLaw(N_Omega=1e-2, chi=0.4, mu0=-0.05)
    s = law.nominal_stress(law.lam0 * np.eye(3), law.mu0)
    assert np.abs(s).max() < 1e-12
    assert law.lam0 < GelLaw(N_Omega=1e-2, chi=0.4).lam0  # a poorer bath swells less


@pytest.mark.parametrize("law", [PAPER, GelLaw(N_Omega=1e-2, chi=0.4), GelLaw(N_Omega=1e-3, chi=0.68)])
def test_the_linearised_moduli_are_the_stress_of_small_strains_about_the_swollen_state(law):
    """Dry-reference stress about F = lam0 I: true shear stress / shear = G; the drained uniaxial
    stress's lateral contraction / axial strain = nu."""
    lam0, e = law.lam0, 1e-6
    F = lam0 * (np.eye(3) + e * np.outer([1, 0, 0], [0, 1, 0]))
    sigma = law.nominal_stress(F, law.mu0) @ F.T / np.linalg.det(F)
    assert sigma[0, 1] / e == pytest.approx(law.G, rel=1e-5)

    def lateral(t):
        F = lam0 * np.diag([1 + e, t, t])
        return law.nominal_stress(F, law.mu0)[1, 1]

    t = _bisect(lateral, 1 - 10 * e, 1 + e)
    assert -(t - 1) / e == pytest.approx(law.nu, rel=1e-5)


def test_the_diffusivities_are_the_linear_ones_of_the_mobility():
    """D* = 2(1-nu)/(1-2nu) G M0 Omega^2 with G M0 Omega^2 = (G Omega/kT)(1 - lam0^-3) D."""
    law = PAPER
    gm = law.G * (1 - law.lam0 ** -3)
    assert law.D_star == pytest.approx(2 * (1 - law.nu) / (1 - 2 * law.nu) * gm, rel=1e-13)
    assert law.D_star_s == pytest.approx(gm / (1 - 2 * law.nu), rel=1e-13)
    assert law.mobility("stress") == pytest.approx(1 - 2 * law.nu)


def _fd(fun, x, e):
    """The fourth-order central difference of ``fun`` at ``x`` with step ``e``."""
    return (8 * (fun(x + e) - fun(x - e)) - (fun(x + 2 * e) - fun(x - 2 * e))) / (12 * e)


def _fd_tensor(fun, F, e):
    out = np.zeros((3, 3))
    for i in range(3):
        for j in range(3):
            d = np.zeros((3, 3))
            d[i, j] = 1.0
            out[i, j] = _fd(lambda t, d=d: fun(F + t * d), 0.0, e)
    return out


def _random_deformation(seed):
    rng = np.random.default_rng(seed)
    return np.eye(3) + 0.2 * rng.standard_normal((3, 3))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_stress_is_the_derivative_of_the_energy(seed):
    law, Fs, mu, e = PAPER, _random_deformation(seed), 0.3, 1e-3
    assert np.abs(_fd_tensor(lambda F: law.energy(F, mu), Fs, e) - law.stress(Fs, mu)).max() < 1e-9
    dmu = _fd(lambda m: law.energy(Fs, m), mu, e)
    assert dmu == pytest.approx(-law.volume_change(Fs), rel=1e-9)
    # the dry-reference pair too, and the swollen one is its rescaling
    F, mu_kt = law.lam0 * Fs, law.mu0 + law.G * mu
    fd = _fd_tensor(lambda F: law.free_energy(F, mu_kt), F, e)
    s = law.nominal_stress(F, mu_kt)
    assert np.abs(fd - s).max() < 1e-9
    assert np.abs(s / (law.lam0 ** 2 * law.G) - law.stress(Fs, mu)).max() < 1e-10
    shifted = (law.free_energy(F, mu_kt) - law.free_energy(law.lam0 * np.eye(3), law.mu0)) / (law.lam0 ** 3 * law.G)
    assert shifted + mu * (1 - law.lam0 ** -3) == pytest.approx(law.energy(Fs, mu), rel=1e-10)


def test_the_energy_and_stress_are_zero_at_the_swollen_state():
    assert PAPER.energy(np.eye(3), 0.0) == 0.0
    assert np.abs(PAPER.stress(np.eye(3), 0.0)).max() < 1e-15


def test_the_coefficient_functions_are_the_numpy_values():
    ngs = pytest.importorskip("ngsolve")
    mesh = ngs.Mesh(ngs.unit_square.GenerateMesh(maxh=0.5))
    F2 = np.array([[1.1, 0.2], [-0.1, 0.95]])
    lam3, mu = 0.9, -0.2
    F_cf = plane_deformation(ngs.CF(tuple(F2.ravel()), dims=(2, 2)), ngs.CF(lam3))
    F_np = plane_deformation(F2, lam3)
    mip = mesh(0.3, 0.4)
    law = PAPER
    assert law.energy(F_cf, mu)(mip) == pytest.approx(law.energy(F_np, mu), rel=1e-12)
    s_cf = np.array(law.stress(F_cf, mu)(mip)).reshape(3, 3)
    assert np.abs(s_cf - law.stress(F_np, mu)).max() < 1e-12
    W_cf = law.free_energy(law.lam0 * F_cf, mu)(mip)
    assert W_cf == pytest.approx(law.free_energy(law.lam0 * F_np, mu), rel=1e-12)
    assert law.relative_mobility(F_cf)(mip) == pytest.approx(law.relative_mobility(F_np), rel=1e-12)


@pytest.mark.parametrize("law", [PAPER, GelLaw(N_Omega=1e-2, chi=0.4, mu0=-0.1)])
def test_from_measured_returns_the_gel(law):
    G_pa = law.G * BOLTZMANN * 298.0 / WATER_VOLUME
    back = GelLaw.from_measured(shear_modulus=G_pa, poisson_ratio=law.nu, mu0=law.mu0)
    assert back.N_Omega == pytest.approx(law.N_Omega, rel=1e-9)
    assert back.chi == pytest.approx(law.chi, rel=1e-9)
    other = GelLaw.from_measured(shear_modulus=G_pa, poisson_ratio=law.nu, temperature=310.0,
                                 molecular_volume=2 * WATER_VOLUME, mu0=law.mu0)
    assert other.G * BOLTZMANN * 310.0 / (2 * WATER_VOLUME) == pytest.approx(G_pa, rel=1e-9)
    assert other.nu == pytest.approx(law.nu, rel=1e-9)


def test_the_far_fields_are_the_incompressible_pure_shear():
    lam = 1.3
    Fs = np.diag([1.0, lam, 1 / lam])
    s = PAPER.stress(Fs, far_potential(lam))
    assert abs(s[2, 2]) < 1e-12  # s33 = 0 with the undrained mu_inf
    assert PAPER.energy(Fs, far_potential(lam)) == pytest.approx(undrained_energy(lam), rel=1e-10)
    assert j_elastic(lam) == pytest.approx(2 * undrained_energy(lam))
    assert j_elastic(1 + 1e-4) == pytest.approx(4e-8, rel=1e-3)
    assert far_potential(1 + 1e-6) == pytest.approx(-2e-6, rel=1e-5)


@pytest.mark.parametrize("law", [PAPER, GelLaw(N_Omega=1e-3, chi=0.4), GelLaw(N_Omega=1e-2, chi=0.4)])
def test_the_slow_limit_tends_to_the_linear_one_linearly_in_the_strain(law):
    linear = 1 / (2 * (1 - law.nu))  # (C.3)
    slopes = [(slow_limit(law, 1 + e) - linear) / e for e in (1e-2, 1e-3, 1e-4)]
    assert abs(slopes[2] - slopes[1]) < 0.02 * abs(slopes[1])
    assert abs(slow_limit(law, 1 + 1e-4) - linear) < 1e-4


def test_the_slow_limit_values_of_the_note_in_both_conditions():
    assert slow_limit(PAPER, 1.1) == pytest.approx(0.687, abs=5e-4)
    assert slow_limit(PAPER, 1.5) == pytest.approx(0.770, abs=5e-4)
    for lam in (1.2, 1.5):
        assert slow_limit(PAPER, lam, "strain") == pytest.approx(slow_limit(PAPER, lam, "stress"), rel=1e-10)
    t, _ = drained_pure_shear(PAPER, 1.5, "stress")
    assert abs(PAPER.stress(np.diag([1.0, 1.5, t]), 0.0)[2, 2]) < 1e-12


@pytest.mark.parametrize(("kwargs", "match"), [
    (dict(N_Omega=0.0, chi=0.2), "N_Omega"),
    (dict(N_Omega=2.0, chi=0.2), "N_Omega"),
    (dict(N_Omega="x", chi=0.2), "N_Omega"),
    (dict(N_Omega=1e-3, chi=5.0), "chi"),
    (dict(N_Omega=1e-3, chi=float("nan")), "chi"),
    (dict(N_Omega=1e-3, chi=0.2, mu0=-9.0), "mu0"),
    (dict(N_Omega=1e-3, chi=0.2, mu0=0.5), "no free-swelling solution"),
])
def test_bad_inputs_name_the_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        GelLaw(**kwargs)


def test_bad_measured_inputs():
    with pytest.raises(ValueError, match="poisson_ratio"):
        GelLaw.from_measured(shear_modulus=1e4, poisson_ratio=0.5)
    with pytest.raises(ValueError, match="shear_modulus"):
        GelLaw.from_measured(shear_modulus=-1.0, poisson_ratio=0.3)
    with pytest.raises(ValueError, match="stretch"):
        slow_limit(PAPER, 0.9)
    with pytest.raises(ValueError, match="condition"):
        slow_limit(PAPER, 1.1, "plane")
