"""One assembly of the coupled problem (A.1), (A.2), for every model.

A model supplies its mesh, a :class:`CoupledProblem` (the law, the crack speed, the orders,
the Dirichlet boundaries of each field, the cohesive zone if any) and its Dirichlet data
(:class:`DirichletDatum`); :func:`solve_coupled` builds the spaces, the forms and the
solution and returns it with the solver's diagnostics:

- spaces (:func:`spaces`): H1 of order ``displacement_order`` for each displacement
  component u_1 ... u_dim (dim = ``mesh.dim``, which must be the law's) and H1 of order
  ``potential_order`` for mu, as one product space (u_1, ..., u_dim, mu);
- forms (:func:`bilinear_form`): the bulk mechanics of (A.1), the Galerkin diffusion of
  (A.2), SUPG (its second term) and, with a cohesive zone, the cohesive traction on the
  interface (the second term of (A.1)); the permeable zone's transport (the third term of
  (A.2)) is nonlinear and returned apart (:func:`zone_transport`);
- static condensation of the element-interior dofs, the direct solve of the linear problem
  and, with the permeable zone, Newton from that solution (:mod:`ngcrack.fem.solver`).

No body force, no flux or traction data: all loading is Dirichlet.  The crack lies in the
plane x2 = 0 and the crack speed is along x1 in every model; the opening is 2 u_2.
"""

from __future__ import annotations

import operator
import time
from dataclasses import dataclass
from functools import reduce

import ngsolve as ngs

from ..physics.cohesive import ZONES, traction_work, zone_diffusion
from ..physics.forms import bulk_mechanics, diffusion_galerkin, supg_stabilisation, supg_tau
from ..physics.law import Law
from .sampling import element_extents
from .solver import choose_inverse, solve_steady

__all__ = ["CoupledProblem", "DirichletDatum", "spaces", "trial_and_test", "bilinear_form", "zone_transport",
           "set_dirichlet", "solve_coupled"]

OPENING_COMPONENT = 1
"""Index of u_2 among the displacement components: normal to the crack plane x2 = 0."""


@dataclass(frozen=True, kw_only=True)
class CoupledProblem:
    """What the assembly needs of a model: the coupled problem (A.1), (A.2) on its mesh.

    Parameters
    ----------
    law
        The constitutive law (2.8)-(2.10); its ``dim`` is the number of displacement components.
    crack_speed
        adot in the units of the mesh (D = 1): Pe for the strip, L/l_ss for the tip model.
    displacement_order, potential_order
        Polynomial orders of the H1 spaces of u_a and of mu.
    displacement_dirichlet
        One entry per displacement component u_1 ... u_dim: the boundary names (``"a|b"``)
        where that component is prescribed.
    potential_dirichlet
        The boundary names where mu is prescribed.
    supg
        Whether the SUPG term of (A.2) is added.
    zone, cohesive_length
        The cohesive zone (``"permeable"``, ``"impermeable"`` or ``None``) on the boundary
        ``interface`` and its l_c (units of the mesh).
    """

    law: Law
    crack_speed: float
    displacement_order: int
    potential_order: int
    displacement_dirichlet: tuple[str, ...]
    potential_dirichlet: str
    supg: bool = True
    zone: str | None = None
    cohesive_length: float | None = None
    interface: str = "ligament"

    def __post_init__(self):
        if len(self.displacement_dirichlet) != self.law.dim:
            raise ValueError(f"displacement_dirichlet = {self.displacement_dirichlet!r}: one entry per "
                             f"displacement component, {self.law.dim} for this law")
        if self.zone is not None and self.zone not in ZONES:
            raise ValueError(f"zone = {self.zone!r} is not one of None, {', '.join(map(repr, ZONES))}")
        if self.zone is not None and not (self.cohesive_length and self.cohesive_length > 0):
            raise ValueError(f"cohesive_length = {self.cohesive_length!r}: a cohesive zone needs l_c > 0")

    @property
    def dim(self) -> int:
        return self.law.dim

    @property
    def nonlinear(self) -> bool:
        """Whether the problem needs Newton: the permeable zone's transport (5.5)."""
        return self.zone == "permeable"


@dataclass(frozen=True, kw_only=True)
class DirichletDatum:
    """A prescribed value of one field on some boundaries: ``field`` is ``"u1"``, ...,
    ``"u<dim>"`` or ``"mu"``, ``value`` a number or CoefficientFunction, ``boundaries`` the
    names (``"a|b"``)."""

    field: str
    value: object
    boundaries: str


def spaces(mesh, problem: CoupledProblem):
    """The product space H1^dim x H1 of (u_1, ..., u_dim, mu) with the problem's Dirichlet
    boundaries."""
    if mesh.dim != problem.dim:
        raise ValueError(f"a {mesh.dim}D mesh for a law of {problem.dim} displacement components")
    displacement = [ngs.H1(mesh, order=problem.displacement_order, dirichlet=d)
                    for d in problem.displacement_dirichlet]
    potential = ngs.H1(mesh, order=problem.potential_order, dirichlet=problem.potential_dirichlet)
    return reduce(operator.mul, displacement + [potential])


def trial_and_test(fes, dim: int):
    """``((u, mu), (v, w))`` of the product space: u and v the tuples of the dim
    displacement components."""
    trial, test = fes.TnT()
    return (tuple(trial[:dim]), trial[dim]), (tuple(test[:dim]), test[dim])


def _interface(mesh, problem: CoupledProblem):
    return ngs.ds(definedon=mesh.Boundaries(problem.interface), bonus_intorder=2)


def bilinear_form(mesh, fes, problem: CoupledProblem, functions) -> ngs.BilinearForm:
    """The linear part of (A.1) + (A.2) on ``fes``, statically condensed: bulk mechanics,
    Galerkin diffusion, SUPG (with ``problem.supg``) and the cohesive traction (with a zone).
    ``functions`` is :func:`trial_and_test` of ``fes``."""
    (u, mu), (v, w) = functions
    law, adot = problem.law, problem.crack_speed
    a = ngs.BilinearForm(fes, condense=True)  # static condensation: see solver.solve_linear
    # each linear integrand compiled (Compile(): one flat program instead of the expression tree;
    # the same matrix to the last bit, assembled 20-25 % faster: a strip at Pe = 100, order 5/6,
    # 80 -> 56 ms with SUPG, its Hessians half of it)
    a += bulk_mechanics(law, u, mu, v).Compile() * ngs.dx
    a += diffusion_galerkin(law, adot, u, mu, w).Compile() * ngs.dx
    if problem.supg:
        tau = supg_tau(adot, *element_extents(mesh), problem.potential_order)
        a += supg_stabilisation(law, adot, u, mu, w, tau).Compile() * ngs.dx
    if problem.zone is not None:
        if problem.cohesive_length is None:  # unreachable: __post_init__ requires l_c > 0 with a zone
            raise ValueError(f"zone = {problem.zone!r} without a cohesive_length")
        a += traction_work(problem.zone, problem.cohesive_length, u[OPENING_COMPONENT], mu,
                           v[OPENING_COMPONENT]).Compile() * _interface(mesh, problem)
    return a


def zone_transport(mesh, problem: CoupledProblem, functions):
    """The permeable zone's solvent transport (5.5), the third term of (A.2), as a symbolic
    form on the interface; ``None`` without a permeable zone (the problem is linear)."""
    if not problem.nonlinear:
        return None
    (u, mu), (_, w) = functions
    return zone_diffusion(problem.law, problem.crack_speed, u[OPENING_COMPONENT], mu, w) \
        * _interface(mesh, problem)


def set_dirichlet(gfu: ngs.GridFunction, dirichlet, dim: int) -> None:
    """Set each :class:`DirichletDatum` on its component of ``gfu`` (u_a is component a - 1,
    mu is component dim)."""
    index = {f"u{a + 1}": a for a in range(dim)} | {"mu": dim}
    mesh = gfu.space.mesh
    for datum in dirichlet:
        if datum.field not in index:
            raise ValueError(f"Dirichlet datum for {datum.field!r}: not one of {', '.join(index)}")
        gfu.components[index[datum.field]].Set(datum.value, definedon=mesh.Boundaries(datum.boundaries))


def solve_coupled(mesh, problem: CoupledProblem, dirichlet, *, inverse: str = "auto",
                  newton_tolerance: float | None = None, newton_maxit: int = 25, admit=None):
    """Solve (A.1), (A.2) on ``mesh`` with the Dirichlet data ``dirichlet``.

    The linear problem is solved directly; with the permeable zone Newton continues from
    that solution (the transport (5.5) is nonlinear) until its error measure falls below
    ``newton_tolerance`` (absolute), at most ``newton_maxit`` iterations.  ``admit(ndof)``, when
    given, is called once the spaces are built and before anything is assembled (a model's
    memory check, which raises to refuse the solve).  Newton always starts from the linear
    solve: a neighbouring solution of a sweep, scaled, was never the better start
    (benchmarks/results/sweep_continuation.csv, measured with the option ``start`` of 93d3dbc,
    removed since).

    Returns ``(gfu, diagnostics, times)``: the GridFunction on :func:`spaces`, the solver's
    diagnostics (:func:`ngcrack.fem.solver.solve_steady`) and ``{"assemble_s", "solve_s"}``
    (``assemble_s`` includes building the spaces and forms).  Raises
    :class:`ngcrack.errors.SolveError` when the solve fails.
    """
    t0 = time.perf_counter()
    inverse = choose_inverse(inverse)  # outside the TaskManager: the probe meshes
    fes = spaces(mesh, problem)
    if admit is not None:
        admit(fes.ndof)
    functions = trial_and_test(fes, problem.dim)
    a = bilinear_form(mesh, fes, problem, functions)
    f = ngs.LinearForm(fes)  # no body force, no flux or traction data: all loading is Dirichlet
    gfu = ngs.GridFunction(fes)
    set_dirichlet(gfu, dirichlet, problem.dim)
    setup = time.perf_counter() - t0
    diagnostics, times = solve_steady(a, f, gfu, inverse=inverse, nonlinear=zone_transport(mesh, problem, functions),
                                      maxerr=newton_tolerance, maxit=newton_maxit)
    return gfu, diagnostics, {"assemble_s": setup + times["assemble_s"], "solve_s": times["solve_s"]}
