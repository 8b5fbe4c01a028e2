"""A new constitutive law is one object: a Biot-type plane-strain law, written here and nowhere
else, solved on the strip through the formulation protocol (ngcrack.physics.formulation) and
checked against its closed forms.

The law (plane strain, G = Omega = 1): the free energy

    phi(eps, mu) = eps_ab eps_ab + (lam/2) tr(eps)^2 - b mu tr(eps) - mu^2/(2 M),

lam = 2 nu/(1 - 2 nu), so that sigma = d phi/d eps = 2 eps + (lam tr(eps) - b mu) I and
Omega (c - c0) = -d phi/d mu = b tr(eps) + mu/M (a coupling b and a Biot modulus M; the gel of the
paper is b = 1, M = infinity).  Its undrained modulus is lam_u = lam + b^2 M, nu_u =
lam_u/(2 (1 + lam_u)).

Closed forms of the strip in plane strain (the grip slides, sigma11 = 0 in a uniform state):

- far ahead, undrained (c = c0) pure shear eps22 = eps: tr(eps) = 2 eps/(2 + lam_u),
  mu_inf = -b M tr(eps), sigma22 = 2 eps + lam_u tr(eps), and the energy W_u = eps^2/(1 - nu_u),
  so J_e = 2 h W_u (= 4 eps^2 h for the gel);
- slow limit (Pe -> 0): the tip sees the drained strip (mu = 0), J* = 2 h W_d with W_d =
  eps^2/(1 - nu); fast limit (Pe -> infinity): J*/J_e = E~_d/E~_u = (1 - nu_u)/(1 - nu), the same
  number in plane strain, as 1/(2 (1 - nu)) is for the gel;
- the mobility enters only as Pe/M0: without SUPG (whose tau takes D = 1) the law with mobility
  s M0 at Pe s is the law with M0 at Pe, to the rounding of the solve.

The fast limit is the law-sensitive closed form (nu_u moves J*); the slow limit checks the drained
energy and, with the far-field values, the undrained state the residual must hold.
"""

from __future__ import annotations

from dataclasses import dataclass

import ngsolve as ngs
import numpy as np
import pytest

import ngcrack as nc
from ngcrack.fem.assembly import DirichletDatum, solve_coupled
from ngcrack.fem.sampling import derived_fields, locate_on_axis
from ngcrack.models import strip
from ngcrack.physics.forms import identity, strain, strain_gradient_x1
from ngcrack.physics.formulation import Formulation, Unknown, displacement, fields
from ngcrack.physics.jintegral import j_domains
from ngcrack.physics.law import SmallStrainLaw

NU, COUPLING, MODULUS = 0.25, 0.7, 5.0
EPS = 1e-3


@dataclass(frozen=True, kw_only=True)
class BiotPlaneStrainLaw(SmallStrainLaw):
    """The plane-strain law of the module docstring: coupling ``coupling`` (b), Biot modulus
    ``modulus`` (M), mobility ``mobility_scale`` (1 - 2nu)/(2 (1 - nu))."""

    coupling: float = COUPLING
    modulus: float = MODULUS
    mobility_scale: float = 1.0

    @property
    def mobility(self) -> float:
        nu = self.poisson_ratio
        return self.mobility_scale * (1 - 2 * nu) / (2 * (1 - nu))

    def volumetric_of_trace(self, tr, mu):
        return self.coupling * tr + mu / self.modulus

    def stress_coefficients(self):
        nu = self.poisson_ratio
        return 2 * nu / (1 - 2 * nu), self.coupling

    def free_energy(self, eps, mu):
        lam, b = self.stress_coefficients()
        tr = self.trace(eps)
        inner = eps[0, 0] ** 2 + eps[1, 1] ** 2 + 2 * eps[0, 1] * eps[1, 0]
        return inner + lam / 2 * tr ** 2 - b * mu * tr - mu ** 2 / (2 * self.modulus)

    # the closed forms of the module docstring, per unit eps_inf
    def undrained_lambda(self) -> float:
        return self.stress_coefficients()[0] + self.coupling ** 2 * self.modulus

    def undrained(self) -> dict:
        lam_u = self.undrained_lambda()
        tr = 2 / (2 + lam_u)
        nu_u = lam_u / (2 * (1 + lam_u))
        return {"tr": tr, "mu": -self.coupling * self.modulus * tr, "sigma22": 2 + lam_u * tr,
                "J_e": 2 / (1 - nu_u), "nu_u": nu_u}

    def limit(self) -> float:
        """J*/J_e of the slow and the fast limit, (1 - nu_u)/(1 - nu)."""
        return (1 - self.undrained()["nu_u"]) / (1 - self.poisson_ratio)


def _problem(pe: float):
    return nc.StripProblem(peclet=pe, condition="strain", poisson_ratio=NU, applied_strain=EPS)


def _solve_strip(law, pe: float, *, mesh_pe: float | None = None, **disc):
    """The strip of ngcrack.models.strip (its mesh, boundaries and J* domains) with ``law``, its
    far-field potential mu_inf the law's undrained one, on the mesh of the strip at ``mesh_pe``
    (default ``pe``); returns (J*/J_e of the law, the spread of J* over the domains, sigma22/eps,
    Omega(c - c0)/eps and mu/eps ahead at 0.9 of the right end, the solution)."""
    problem = _problem(pe)
    discretization = nc.Discretization(**disc)
    mesh = strip.build_mesh(_problem(mesh_pe or pe), discretization)
    coupled = strip.coupled_problem(problem, discretization, law)
    far = law.undrained()
    data = [DirichletDatum(field="u2", value=EPS, boundaries="top"),
            DirichletDatum(field="mu", value=far["mu"] * EPS, boundaries="right")]
    gfu, diagnostics, _ = solve_coupled(mesh, coupled, data, inverse="umfpack")
    assert diagnostics["factorizations"] == 1 and diagnostics["newton_iterations"] == 0  # linear: one solve
    state = fields(law, gfu.components)
    _, J, spread = j_domains(law, mesh, state, discretization.jintegral_radii,
                             order=2 * coupled.displacement_order + 4)
    right = strip.strip_ends(_problem(mesh_pe or pe), discretization)[1]
    cfs = derived_fields(law, gfu.components)
    point = locate_on_axis(mesh, np.array([0.9 * right]))  # ahead, far from the tip and the end's layer
    ahead = {key: float(cfs[key](point).ravel()[0]) / EPS for key in ("sigma22", "c", "mu")}
    return J / (far["J_e"] * EPS ** 2), spread, ahead, gfu


@pytest.mark.unit
def test_the_new_law_is_a_formulation_and_its_energy_is_its_potential():
    """The protocol check (mypy's, at run time too) and the law's consistency: d phi/d eps =
    sigma, d phi/d mu = -Omega(c - c0) by central differences."""
    law = BiotPlaneStrainLaw(poisson_ratio=NU)
    assert isinstance(law, Formulation)
    checked: Formulation = law  # mypy: the law satisfies the protocol
    assert checked.linear and checked.dim == 2
    rng = np.random.default_rng(3)
    e = rng.normal(size=(2, 2)) * 1e-3
    e = (e + e.T) / 2
    mu, h = 0.7e-3, 1e-7
    sigma = law.stress(e, mu, np.eye(2))
    for i in range(2):
        for j in range(2):
            d = np.zeros((2, 2))
            d[i, j] = d[j, i] = h
            numeric = (law.free_energy(e + d, mu) - law.free_energy(e - d, mu)) / (2 * h)
            assert numeric == pytest.approx(sigma[i, j] * (1 if i == j else 2), abs=1e-9)
    numeric = (law.free_energy(e, mu + h) - law.free_energy(e, mu - h)) / (2 * h)
    assert numeric == pytest.approx(-law.volumetric(e, mu), abs=1e-9)
    # the gel of the paper is b = 1, M -> infinity: its limit 1/(2(1-nu))
    gel = BiotPlaneStrainLaw(poisson_ratio=NU, coupling=1.0, modulus=1e12)
    assert gel.limit() == pytest.approx(nc.closed_form("J_slow", NU, "strain"), rel=1e-9)
    assert gel.undrained()["mu"] == pytest.approx(-2.0, rel=1e-9)


@pytest.mark.verification
@pytest.mark.parametrize("pe, tol", [(1e-3, 1e-4), (1e6, 1e-3)])
def test_the_new_law_on_the_strip_meets_its_slow_and_fast_limits(pe, tol):
    """Slow (Pe = 1e-3) and fast (Pe = 1e6) limits of the new law, (1 - nu_u)/(1 - nu) = 0.8165,
    against the gel's 0.6667 at the same nu (a difference of 0.15).  Measured at the default
    discretisation: 1.8e-5 (slow) and 2.2e-4 (fast) above the limit; the tolerances are those of
    the gel's plane-strain limits (tests/test_strip.py, CLOSED_FORMS), 1e-4 for the slow one.  The far field ahead holds
    the law's undrained state: c = c0 and sigma22 = 2 + lam_u tr (3.27 eps against the gel's 4)."""
    law = BiotPlaneStrainLaw(poisson_ratio=NU)
    J, spread, ahead, _ = _solve_strip(law, pe)
    assert abs(J - law.limit()) < tol, (J, law.limit())
    assert spread < 1e-3
    far = law.undrained()
    assert ahead["sigma22"] == pytest.approx(far["sigma22"], rel=1e-4)
    assert abs(ahead["c"]) < 1e-4 * far["tr"]
    assert ahead["mu"] == pytest.approx(far["mu"], rel=1e-4)


@pytest.mark.verification
def test_the_mobility_enters_as_pe_over_it():
    """The law with mobility 3 M0 at Pe = 30 is the law with M0 at Pe = 10 on the same mesh (SUPG
    off: its tau takes D = 1): the same solution vector to the rounding of the direct solve."""
    base = _solve_strip(BiotPlaneStrainLaw(poisson_ratio=NU), 10.0, supg=False)
    scaled = _solve_strip(BiotPlaneStrainLaw(poisson_ratio=NU, mobility_scale=3.0), 30.0, mesh_pe=10.0, supg=False)
    assert scaled[0] == pytest.approx(base[0], rel=1e-10)
    a, b = (s[3].vec.FV().NumPy() for s in (base, scaled))
    assert np.max(np.abs(a - b)) <= 1e-9 * np.max(np.abs(a))
    other = _solve_strip(BiotPlaneStrainLaw(poisson_ratio=NU), 30.0, mesh_pe=10.0, supg=False)  # it can fail
    assert abs(other[0] - base[0]) > 1e-4


@dataclass(frozen=True, kw_only=True)
class OutOfPlaneStrainLaw:
    """The plane-stress gel written as the 3D law with its out-of-plane strain z = eps33 an extra
    unknown (an L2 field, as the gel's ln lam3) and sigma33 = 0 its equation: the protocol
    implemented directly, without :class:`SmallStrainLaw`.  sigma_ij = 2 eps_ij + (lam eps_kk - mu)
    delta_ij, lam = 2 nu/(1 - 2 nu), Omega (c - c0) = eps_kk, M0 = 1 - 2 nu (2.14)."""

    poisson_ratio: float
    dim = 2
    linear = True

    @property
    def mobility(self) -> float:
        return 1 - 2 * self.poisson_ratio

    def unknowns(self, *, displacement_order, potential_order, dirichlet):
        return (Unknown("u1", displacement_order, dirichlet.get("u1", "")),
                Unknown("u2", displacement_order, dirichlet.get("u2", "")),
                Unknown("mu", potential_order, dirichlet.get("mu", "")),
                Unknown("z", displacement_order - 1, space="L2"))

    def kinematics(self, state):
        e = strain(*displacement(state, 2))
        return ngs.CF((e[0, 0], e[0, 1], 0, e[1, 0], e[1, 1], 0, 0, 0, state["z"]), dims=(3, 3))

    def _relations(self, state):
        """(eps (3 x 3), sigma (3 x 3), Omega (c - c0))."""
        nu, mu = self.poisson_ratio, state["mu"]
        eps = self.kinematics(state)
        tr = eps[0, 0] + eps[1, 1] + eps[2, 2]
        return eps, 2 * eps + (2 * nu / (1 - 2 * nu) * tr - mu) * identity(3), tr

    def residual(self, trial, test, crack_speed):
        eps, sigma, c = self._relations(trial)
        virtual = self.kinematics(test)  # (eps(v), t): sigma33 t is the equation of z
        mechanics = ngs.InnerProduct(sigma, virtual)
        mu, w = trial["mu"], test["mu"]
        diffusion = crack_speed * c * ngs.grad(w)[0] + self.mobility * ngs.InnerProduct(ngs.grad(mu), ngs.grad(w))
        return [mechanics, diffusion]

    def stabilisation(self, trial, test, crack_speed, tau):
        mu, w = trial["mu"], test["mu"]
        dc = strain_gradient_x1(trial["u1"], trial["u2"]) + ngs.grad(trial["z"])[0]
        hess = mu.Operator("hesse")
        residual = -crack_speed * dc - self.mobility * (hess[0, 0] + hess[1, 1])
        return tau * residual * (-crack_speed * ngs.grad(w)[0])

    def energy(self, state):
        nu, mu = self.poisson_ratio, state["mu"]
        eps, _, tr = self._relations(state)
        return ngs.InnerProduct(eps, eps) + nu / (1 - 2 * nu) * tr ** 2 - mu * tr

    def j_integrands(self, state, weights):
        u, mu = displacement(state, 2), state["mu"]
        _, sigma, c = self._relations(state)
        flux = ngs.CF((sigma[0, 0], sigma[0, 1], sigma[1, 0], sigma[1, 1]), dims=(2, 2)) \
            * ngs.CF(tuple(ngs.grad(x)[0] for x in u))
        phi = self.energy(state)
        return [ngs.InnerProduct(flux, gq) - phi * gq[0] + q * c * ngs.grad(mu)[0] for q, gq in weights]

    def derived_fields(self, state):
        _, sigma, c = self._relations(state)
        return {"u1": state["u1"], "u2": state["u2"], "mu": state["mu"], "c": c, "sigma11": sigma[0, 0],
                "sigma22": sigma[1, 1], "sigma12": sigma[0, 1], "eps33": state["z"]}


@pytest.mark.verification
@pytest.mark.parametrize("pe, tol", [(1.0, 1e-7), (100.0, 5e-5)])
def test_an_extra_unknown_reproduces_the_plane_stress_strip(pe, tol):
    """Plane stress with eps33 as an L2 unknown and sigma33 = 0 as its equation is the
    plane-stress strip: eps33 of (2.8) lies in the L2 space of order p_u - 1 on the straight
    triangles, so the discrete solutions coincide there, and the eps33 field is (2.8) of the
    solution; on the tip's hp quadrilaterals it does not (the gradients of Q_k are not in Q_(k-1)),
    which leaves a difference of the order of the discretisation error.  Measured (order 3):
    J*/J_e 1.6e-8 from ngcrack's plane-stress strip at Pe = 1, 1.2e-5 at Pe = 100 (a finer tip
    grading, more quadrilaterals)."""
    law = OutOfPlaneStrainLaw(poisson_ratio=0.2414)
    assert isinstance(law, Formulation)
    problem = nc.StripProblem(peclet=pe)
    disc = nc.Discretization(order=3)
    reference = nc.solve(problem, disc, snapshot=False)
    mesh = strip.build_mesh(problem, disc)
    coupled = strip.coupled_problem(problem, disc, law)
    eps = problem.applied_strain
    data = [DirichletDatum(field="u2", value=eps, boundaries="top"),
            DirichletDatum(field="mu", value=-2.0 * eps, boundaries="right")]
    gfu, diagnostics, _ = solve_coupled(mesh, coupled, data, inverse="umfpack")
    assert len(gfu.components) == 4 and diagnostics["factorizations"] == 1
    state = fields(law, gfu.components)
    _, J, _ = j_domains(law, mesh, state, disc.jintegral_radii, order=2 * coupled.displacement_order + 4)
    assert J / (4 * eps ** 2) == pytest.approx(reference.J_over_Je, rel=tol)
    plane = nc.physics.law.PlaneStressLaw(poisson_ratio=0.2414)
    e33 = plane.eps33(strain(state["u1"], state["u2"]), state["mu"])
    point = mesh(0.3, 0.4)
    assert state["z"](point) == pytest.approx(e33(point), rel=1e-8, abs=1e-12 * eps)
