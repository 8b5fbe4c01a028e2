"""The steady-state weak form of the finite-strain gel strip and its J* integrand (section 14 of
the formulation), as NGSolve symbolic expressions of a plane state.

Reference: the free-swollen strip, Fs = I + Grad u, lengths swollen and h = 1; the paper's
normalisation of :mod:`ngcrack.physics.gel` (stresses by G, mu_n = (mu - mu0)/(Omega G),
Omega(c - c0) = det Fs - 1), and the effective diffusivity of the condition D* = 1, so that the
crack speed is V = Pe.  Plane strain: F33 = 1.  Plane stress: F33 = lam3 = exp(z) with z an
unknown (so that lam3 > 0 at every integration point) and s33 = 0 weakly; the sheet's faces are
sealed (no out-of-plane flux).  Nothing here assembles anything.
"""

from __future__ import annotations

import ngsolve as ngs

from .formulation import Unknown
from .gel import GelLaw, plane_deformation

__all__ = ["PlaneState", "GelFormulation", "gradient", "plane_state", "residual", "transport_residual",
           "j_integrands"]

IDENTITY2 = ngs.CF((1, 0, 0, 1), dims=(2, 2))


class PlaneState:
    """The kinematics and stresses of a plane state of the gel, as CFs.

    ``grad_u`` = Grad u (the in-plane 2 x 2 CF, [i, J] = du_i/dX_J), ``F2`` = I + Grad u,
    ``lam3`` = F33, ``d`` = det Fs, ``s2`` the in-plane block of the nominal stress over G, ``s33``
    its out-of-plane component (both :meth:`GelLaw.stress` of diag(F2, lam3)), ``mu`` = mu_n.
    """

    def __init__(self, law: GelLaw, grad_u, mu, lam3=None):
        self.law = law
        self.grad_u = grad_u
        self.F2 = IDENTITY2 + self.grad_u
        self.lam3 = ngs.CF(1.0) if lam3 is None else lam3
        self.mu = mu
        F2it = ngs.Inv(self.F2).trans
        self.F2it = F2it
        self.d = ngs.Det(self.F2) * self.lam3
        P = law.pressure(self.d, mu)
        a = 1.0 / law.lam0 ** 2
        self.s2 = self.F2 - a * F2it + P * F2it
        self.s33 = self.lam3 - a / self.lam3 + P / self.lam3

    @property
    def F(self):
        """The 3 x 3 Fs = diag(F2, lam3)."""
        return plane_deformation(self.F2, self.lam3)

    def energy(self):
        """W~/G (:meth:`GelLaw.energy`)."""
        return self.law.energy(self.F, self.mu)

    def inverse_right_cauchy_green(self):
        """The in-plane block of Cs^-1 = Fs^-1 Fs^-T."""
        Fi = ngs.Inv(self.F2)
        return Fi * Fi.trans


def gradient(u1, u2):
    """Grad u of the scalar components (u1, u2) (H1 trial, test or grid functions) as a 2 x 2 CF."""
    g1, g2 = ngs.grad(u1), ngs.grad(u2)
    return ngs.CF((g1[0], g1[1], g2[0], g2[1]), dims=(2, 2))


def plane_state(law: GelLaw, u, mu, z=None) -> PlaneState:
    """The :class:`PlaneState` of the displacement components ``u`` = (u1, u2), ``mu`` = mu_n and,
    in plane stress, ``z`` = ln lam3 (``None``: plane strain)."""
    return PlaneState(law, gradient(*u), mu, None if z is None else ngs.exp(z))


def residual(law: GelLaw, condition: str, peclet: float, state: PlaneState, v, w, y=None, s33_scale=None):
    """The integrand of the steady residual, tested with v = (v1, v2) (displacement), w (mu_n) and y (z):

        int s : Grad v + Pe (d - 1) dw/dX1 + M (m/m0) (Cs^-1 Grad mu_n) . Grad w  dA
        [+ int s33 lam3 y / h_e^2 dA in plane stress]

    the balance Div s = 0 and the conservative solvent balance -(V/Omega) d(det Fs)/dX1 + Div J = 0
    with the advection integrated onto dw/dX1 (the boundary term vanishes where mu is prescribed
    and where N1 = 0), M = :meth:`GelLaw.mobility` of the condition, m/m0 = :meth:`GelLaw.relative_mobility`.
    The s33 row is dF33/dz times s33 (the derivative of the energy in z) over the element size squared
    ``s33_scale`` (h_e^2, so that its rows do not scale with the element area; an element constant
    does not change the solution).
    """
    mob = law.mobility(condition)
    m = (state.d - law.lam0 ** -3) / (1.0 - law.lam0 ** -3)
    flux = mob * m * (state.inverse_right_cauchy_green() * ngs.grad(state.mu))
    out = (ngs.InnerProduct(state.s2, gradient(*v)) + peclet * (state.d - 1.0) * ngs.grad(w)[0]
           + ngs.InnerProduct(flux, ngs.grad(w)))
    if y is not None:
        scale = 1.0 if s33_scale is None else 1.0 / s33_scale
        out = out + scale * state.s33 * state.lam3 * y
    return out


def transport_residual(law: GelLaw, condition: str, peclet: float, u, mu, z=None):
    """The strong residual of the steady solvent balance per reference area (the term SUPG weights),

        R = -Pe d(det Fs)/dX1 - Div(M (m/m0) Cs^-1 Grad mu_n),

    of the displacement components ``u`` = (u1, u2) and ``mu`` = mu_n (H1 trial or grid functions,
    whose element Hessians it takes) and, in plane stress, ``z`` = ln lam3 (L2; its gradient inside
    the element).  Zero for the exact solution (the balance of :func:`residual` integrated by parts),
    so the stabilisation is consistent; at small strain it is the linear R = -adot dc/dx1 -
    M0 lap mu of :meth:`ngcrack.physics.law.SmallStrainLaw.stabilisation`.  With K = Cs^-1 = F^-1 F^-T
    (in plane), dF/dX_K [i, J] = u_i,JK, d(F^-1)/dX_K = -F^-1 dF/dX_K F^-1 and
    d(det Fs)/dX_K = det Fs (tr(F^-1 dF/dX_K) + z_,K), the divergence is
    M [(m/m0)_,I (K Grad mu)_I + (m/m0) (dK_IJ/dX_I) mu_,J + (m/m0) K : Hess mu]."""
    state = plane_state(law, u, mu, z)
    hessians = [c.Operator("hesse") for c in u]
    Fi = ngs.Inv(state.F2)
    gz = ngs.grad(z) if z is not None else None
    grad_mu, hess_mu = ngs.grad(mu), mu.Operator("hesse")
    a = law.lam0 ** -3
    dF = [ngs.CF(tuple(hessians[i][J, k] for i in range(2) for J in range(2)), dims=(2, 2)) for k in range(2)]
    dFi = [-(Fi * dF[k] * Fi) for k in range(2)]
    dd = [state.d * (ngs.Trace(Fi * dF[k]) + (gz[k] if gz is not None else 0.0)) for k in range(2)]
    K = Fi * Fi.trans
    m = (state.d - a) / (1.0 - a)
    flux = K * grad_mu
    divergence = m * ngs.InnerProduct(K, hess_mu)
    for k in range(2):
        dK = dFi[k] * Fi.trans + Fi * dFi[k].trans
        divergence = divergence + dd[k] / (1.0 - a) * flux[k] + m * (dK * grad_mu)[k]
    return -peclet * dd[0] - law.mobility(condition) * divergence


def j_integrands(state: PlaneState, weights) -> list:
    """The integrand of the domain J* of Bouklas et al. (2015) over one half of the strip for each
    weight (q, grad q) of ``weights``,
        -(W~ dq/dX1 - s_iJ du_i/dX1 dq/dX_J) + (d - 1)(dmu_n/dX1) q,
    per reference area, over G h; the strip's J* is twice its integral.  The W~ and s terms are
    taken only where grad q != 0: at a sharp tip a converged solution can hold a few inverted
    integration points of the tip elements (det Fs < 0, W~ and s undefined) where q = 1."""
    du1 = ngs.CF((state.grad_u[0, 0], state.grad_u[1, 0]))
    energy = state.energy()
    source = (state.d - 1.0) * ngs.grad(state.mu)[0]
    return [ngs.IfPos(ngs.InnerProduct(gq, gq), -(energy * gq[0] - ngs.InnerProduct(state.s2 * gq, du1)), 0.0)
            + source * q for q, gq in weights]


class GelFormulation:
    """The finite-strain gel as a :class:`~ngcrack.physics.formulation.Formulation` (section 14 of
    the formulation), in the swollen reference and the normalisation of this module.

    Unknowns: ``u1``, ``u2`` (H1), ``mu`` = mu_n (H1) and, in plane stress (``condition =
    "stress"``), ``z`` = ln F33 (L2 of the potential order, condensed element by element).  The
    residual is :func:`residual` (one integrand, the s33 row scaled by 1/h_e^2), nonlinear; the SUPG
    term is :meth:`stabilisation` (of :func:`transport_residual`);
    J* is :func:`j_integrands` of the Bouklas et al. (2015) domain form; the derived fields are
    u_a, mu, c = Omega (c - c0) = det Fs - 1, ``lam3`` and the Cauchy stress sigma = s Fs^T/det Fs
    over G (``sigma11``, ``sigma22``, ``sigma12``) beside the nominal ``s11``, ``s12``, ``s21``, ``s22``.
    """

    dim = 2
    linear = False

    def __init__(self, law: GelLaw, condition: str = "stress"):
        if condition not in ("stress", "strain"):
            raise ValueError(f"condition = {condition!r} must be 'stress' or 'strain'")
        self.law, self.condition = law, condition

    @property
    def plane_stress(self) -> bool:
        return self.condition == "stress"

    @property
    def mobility(self) -> float:
        """M0 G Omega^2/D* of the swollen state (:meth:`GelLaw.mobility` of the condition)."""
        return self.law.mobility(self.condition)

    def unknowns(self, *, displacement_order: int, potential_order: int, dirichlet) -> tuple[Unknown, ...]:
        """u1, u2 (``displacement_order``), mu (``potential_order``) and, in plane stress, z = ln F33
        (L2, ``potential_order``)."""
        out = (Unknown("u1", displacement_order, dirichlet.get("u1", "")),
               Unknown("u2", displacement_order, dirichlet.get("u2", "")),
               Unknown("mu", potential_order, dirichlet.get("mu", "")))
        return (*out, Unknown("z", potential_order, space="L2")) if self.plane_stress else out

    def state(self, fields) -> PlaneState:
        """The :class:`PlaneState` of a mapping of the unknowns' names to CFs."""
        return plane_state(self.law, (fields["u1"], fields["u2"]), fields["mu"],
                           fields["z"] if self.plane_stress else None)

    def kinematics(self, state):
        """The 3 x 3 deformation gradient Fs = diag(I + Grad u, F33)."""
        return self.state(state).F

    def residual(self, trial, test, crack_speed: float) -> list:
        """[:func:`residual`] at V = ``crack_speed`` (Pe), the s33 row over h_e^2."""
        h_e = ngs.specialcf.mesh_size
        return [residual(self.law, self.condition, crack_speed, self.state(trial), (test["u1"], test["u2"]),
                         test["mu"], test["z"] if self.plane_stress else None, s33_scale=h_e * h_e)]

    def stabilisation(self, trial, test, crack_speed: float, tau):
        """sum_e int_e tau R (-Pe dw/dX1): the SUPG term of the solvent balance, R the strong
        residual :func:`transport_residual` (consistent: zero for the exact solution), weighted along
        X1 (the steady advection is along X1 in the swollen reference) with the linear strip's tau."""
        R = transport_residual(self.law, self.condition, crack_speed, (trial["u1"], trial["u2"]), trial["mu"],
                               trial["z"] if self.plane_stress else None)
        return tau * R * (-crack_speed * ngs.grad(test["mu"])[0])

    def j_integrands(self, state, weights) -> list:
        """:func:`j_integrands` for each weight (q, grad q)."""
        return j_integrands(self.state(state), weights)

    def derived_fields(self, state) -> dict:
        """u_a, mu, c = det Fs - 1, lam3, the Cauchy stress sigma_ab and the nominal s_aB, over G."""
        s = self.state(state)
        sigma = s.s2 * s.F2.trans / s.d
        out = {"u1": state["u1"], "u2": state["u2"], "mu": state["mu"], "c": s.d - 1.0, "lam3": s.lam3,
               "sigma11": sigma[0, 0], "sigma22": sigma[1, 1], "sigma12": sigma[0, 1]}
        out.update({f"s{a + 1}{b + 1}": s.s2[a, b] for a in range(2) for b in range(2)})
        return out

    def energy(self, state):
        """W~/G (:meth:`GelLaw.energy`), zero in the swollen state."""
        return self.state(state).energy()
