"""One assembly of the coupled problem (A.1), (A.2), for every model and every formulation.

A model supplies its mesh, a :class:`CoupledProblem` (the formulation, the crack speed, the
orders, the Dirichlet boundaries of each field, the cohesive zone if any) and its Dirichlet data
(:class:`DirichletDatum`); :func:`solve_coupled` builds the spaces, the forms and the solution
and returns it with the solver's diagnostics:

- spaces (:func:`spaces`): H1 of each unknown of the formulation
  (:meth:`~ngcrack.physics.formulation.Formulation.unknowns`: u_1 ... u_dim, dim = ``mesh.dim``,
  mu, and any extra one), as one product space;
- forms (:func:`bilinear_form`): the formulation's residual and its SUPG stabilisation and, with
  a cohesive zone, the cohesive traction on the interface (the second term of (A.1)); the
  permeable zone's transport (the third term of (A.2)) is nonlinear and returned apart
  (:func:`zone_transport`);
- static condensation of the element-interior dofs; a linear formulation is solved directly
  (one factorisation), and with the permeable zone Newton continues from that solution; a
  nonlinear formulation is solved by Newton with a line search from the model's first guess,
  optionally along a load path (:mod:`ngcrack.fem.newton`).

No body force, no flux or traction data: all loading is Dirichlet.  The crack lies in the
plane x2 = 0 and the crack speed is along x1 in every model; the opening is 2 u_2.
"""

from __future__ import annotations

import operator
import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import reduce

import ngsolve as ngs
import numpy as np

from ..errors import SolveError
from ..physics.cohesive import ZONES, traction_work, zone_diffusion
from ..physics.forms import supg_tau
from ..physics.formulation import Formulation, Unknown
from ..validation import SUPG_CAPS, check_choice
from . import newton
from .newton import BoundaryJacobian, LoadPath, continuation, solve_newton
from .sampling import element_extents
from .solver import blas_limits, choose_inverse, solve_linear

__all__ = ["CoupledProblem", "DirichletDatum", "spaces", "set_element_orders", "trial_and_test",
           "bilinear_form", "zone_transport", "set_dirichlet", "BoundaryValues", "solve_steady", "solve_coupled"]


@dataclass(frozen=True, kw_only=True)
class CoupledProblem:
    """What the assembly needs of a model: the coupled problem (A.1), (A.2) on its mesh.

    Parameters
    ----------
    formulation
        The constitutive law (:class:`~ngcrack.physics.formulation.Formulation`); its ``dim`` is
        the number of displacement components.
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
    supg_cap
        The extent that caps SUPG's tau by its diffusive limit (:func:`ngcrack.physics.forms.supg_tau`):
        ``"element"``, each element's smallest extent in any direction; ``"in-plane"``, its smallest
        in x1 and x2 (on the 3D sheet, whose x3 layers are far thinner than its elements are wide:
        capped by them, tau all but vanishes there; :class:`ngcrack.SheetDiscretization`).  The same
        on a 2D mesh.
    zone, cohesive_length
        The cohesive zone (``"permeable"``, ``"impermeable"`` or ``None``) on the boundary
        ``interface`` and its l_c (units of the mesh).
    outer_elements, outer_orders
        Volume elements (their numbers) where the orders are lowered to ``outer_orders``
        (displacement, potential): their cells, faces and edges, but for the faces and edges they
        share with an element outside the set, which keep the full orders (:func:`spaces`).
    inner_elements, inner_orders
        Volume elements where the orders are raised to ``inner_orders`` (displacement,
        potential), with the faces and edges they share with their neighbours (:func:`spaces`).
    """

    formulation: Formulation
    crack_speed: float
    displacement_order: int
    potential_order: int
    displacement_dirichlet: tuple[str, ...]
    potential_dirichlet: str
    supg: bool = True
    zone: str | None = None
    cohesive_length: float | None = None
    interface: str = "ligament"
    supg_cap: str = "element"
    outer_elements: frozenset[int] = frozenset()
    outer_orders: tuple[int, int] | None = None
    inner_elements: frozenset[int] = frozenset()
    inner_orders: tuple[int, int] | None = None

    def __post_init__(self):
        if len(self.displacement_dirichlet) != self.formulation.dim:
            raise ValueError(f"displacement_dirichlet = {self.displacement_dirichlet!r}: one entry per "
                             f"displacement component, {self.formulation.dim} for this law")
        if self.zone is not None and self.zone not in ZONES:
            raise ValueError(f"zone = {self.zone!r} is not one of None, {', '.join(map(repr, ZONES))}")
        check_choice("supg_cap", self.supg_cap, SUPG_CAPS)
        if self.zone is not None and not (self.cohesive_length and self.cohesive_length > 0):
            raise ValueError(f"cohesive_length = {self.cohesive_length!r}: a cohesive zone needs l_c > 0")
        if self.outer_elements and self.outer_orders is None:
            raise ValueError("outer_elements without outer_orders: the orders to lower them to")
        if self.inner_elements and self.inner_orders is None:
            raise ValueError("inner_elements without inner_orders: the orders to raise them to")
        if self.inner_elements and self.outer_elements & self.inner_elements:
            raise ValueError("an element both in inner_elements and in outer_elements")

    @property
    def dim(self) -> int:
        return self.formulation.dim

    @property
    def nonlinear(self) -> bool:
        """Whether the problem needs Newton: a nonlinear formulation, or the permeable zone's
        transport (5.5)."""
        return self.zone == "permeable" or not self.formulation.linear

    def unknowns(self) -> tuple[Unknown, ...]:
        """The formulation's unknowns at this problem's orders and Dirichlet boundaries."""
        dirichlet = {f"u{a + 1}": d for a, d in enumerate(self.displacement_dirichlet)}
        dirichlet["mu"] = self.potential_dirichlet
        return self.formulation.unknowns(displacement_order=self.displacement_order,
                                         potential_order=self.potential_order, dirichlet=dirichlet)


@dataclass(frozen=True, kw_only=True)
class DirichletDatum:
    """A prescribed value of one field on some boundaries: ``field`` is ``"u1"``, ...,
    ``"u<dim>"`` or ``"mu"``, ``value`` a number or CoefficientFunction, ``boundaries`` the
    names (``"a|b"``)."""

    field: str
    value: object
    boundaries: str


def spaces(mesh, problem: CoupledProblem):
    """The product space of the formulation's unknowns (H1 with its Dirichlet boundaries, or L2),
    with the orders of ``problem.outer_elements`` lowered and those of ``problem.inner_elements``
    raised (:func:`set_element_orders`)."""
    if mesh.dim != problem.dim:
        raise ValueError(f"a {mesh.dim}D mesh for a law of {problem.dim} displacement components")
    unknowns = problem.unknowns()
    tiers = [(problem.outer_elements, problem.outer_orders), (problem.inner_elements, problem.inner_orders)]
    tiers = [(elements, orders) for elements, orders in tiers if elements]

    def order_of(unknown, orders):
        return orders[1] if unknown.name == "mu" else orders[0]

    parts = []
    for unknown in unknowns:
        if unknown.space != "H1":
            parts.append(ngs.L2(mesh, order=unknown.order))
            continue
        highest = max([unknown.order, *(order_of(unknown, orders) for _, orders in tiers)])
        part = ngs.H1(mesh, order=highest, dirichlet=unknown.dirichlet)
        if tiers:
            set_element_orders(mesh, part, [(elements, order_of(unknown, orders)) for elements, orders in tiers],
                               default=unknown.order)
        parts.append(part)
    return reduce(operator.mul, parts)


def set_element_orders(mesh, space, tiers, *, default: int) -> None:
    """Set the order of ``space`` (H1) element by element: ``tiers`` is a sequence of
    ``(elements, order)``, the volume elements (their numbers) that get ``order`` (on their cells,
    faces and edges); every other element gets ``default``.  The elements are set in ascending
    order, so that a face or edge shared by elements of two orders takes the higher (conforming:
    the shared node's dofs are one set, and the element of the higher order keeps all of them);
    then ``space.Update()``."""
    order = {}
    for elements, p in tiers:
        if not 1 <= p:
            raise ValueError(f"order = {p!r} of an element tier must be at least 1")
        order.update(dict.fromkeys(elements, p))
    volume = sorted(mesh.Elements(ngs.VOL), key=lambda el: order.get(el.nr, default))
    for el in volume:
        p = order.get(el.nr, default)
        space.SetOrder(ngs.NodeId(ngs.ELEMENT, el.nr), p)  # the cell in 3D, the face in 2D
        for node in (*el.faces, *el.edges) if mesh.dim == 3 else el.edges:
            space.SetOrder(node, p)
    space.Update()


def trial_and_test(fes, problem: CoupledProblem) -> tuple[dict, dict]:
    """``(trial, test)`` of the product space as mappings from the unknowns' names."""
    names = [unknown.name for unknown in problem.unknowns()]
    trial, test = fes.TnT()
    return dict(zip(names, trial, strict=True)), dict(zip(names, test, strict=True))


def _interface(mesh, problem: CoupledProblem):
    return ngs.ds(definedon=mesh.Boundaries(problem.interface), bonus_intorder=2)


def bilinear_form(mesh, fes, problem: CoupledProblem, functions) -> ngs.BilinearForm:
    """The form of the residual on ``fes``, statically condensed, but for the permeable zone's
    transport (:func:`zone_transport`): the formulation's residual, its SUPG stabilisation (with
    ``problem.supg``) and the cohesive traction (with a zone).  Bilinear for a linear
    formulation.  ``functions`` is :func:`trial_and_test` of ``fes``."""
    trial, test = functions
    formulation, adot = problem.formulation, problem.crack_speed
    a = ngs.BilinearForm(fes, condense=True)  # static condensation: see solver.solve_linear
    # each integrand compiled (Compile(): one flat program instead of the expression tree, the
    # same matrix to the last bit, assembled faster: docs/notes/speed.md, "Compiled integrands")
    for term in formulation.residual(trial, test, adot):
        a += term.Compile() * ngs.dx
    if problem.supg:
        directions = 2 if problem.supg_cap == "in-plane" else None
        tau = supg_tau(adot, *element_extents(mesh, directions), problem.potential_order)
        stabilisation = formulation.stabilisation(trial, test, adot, tau)
        if stabilisation is not None:
            a += stabilisation.Compile() * ngs.dx
    if problem.zone is not None:
        if problem.cohesive_length is None:  # unreachable: __post_init__ requires l_c > 0 with a zone
            raise ValueError(f"zone = {problem.zone!r} without a cohesive_length")
        a += traction_work(problem.zone, problem.cohesive_length, trial["u2"], trial["mu"],
                           test["u2"]).Compile() * _interface(mesh, problem)
    return a


def zone_transport(mesh, problem: CoupledProblem, functions):
    """The permeable zone's solvent transport (5.5), the third term of (A.2), as a symbolic
    form on the interface; ``None`` without a permeable zone."""
    if problem.zone != "permeable":
        return None
    trial, test = functions
    return zone_diffusion(problem.formulation, problem.crack_speed, trial["u2"], trial["mu"], test["mu"]) \
        * _interface(mesh, problem)


def set_dirichlet(gfu: ngs.GridFunction, dirichlet, problem: CoupledProblem) -> None:
    """Set each :class:`DirichletDatum` on its component of ``gfu`` (named by the unknowns)."""
    index = {unknown.name: i for i, unknown in enumerate(problem.unknowns())}
    mesh = gfu.space.mesh
    for datum in dirichlet:
        if datum.field not in index:
            raise ValueError(f"Dirichlet datum for {datum.field!r}: not one of {', '.join(index)}")
        gfu.components[index[datum.field]].Set(datum.value, definedon=mesh.Boundaries(datum.boundaries))


class BoundaryValues:
    """Dirichlet data of one component of a product space on some boundaries, written into a
    GridFunction dof by dof: ``GridFunction.Set(value, definedon=mesh.Boundaries(...))`` sets
    the component's other dofs to zero, which destroys a load step's predictor (the secant
    through the last two solutions), so the value is interpolated into a work GridFunction and
    only the dofs of those boundaries are copied."""

    def __init__(self, fes, component: int, boundaries: str):
        self.component, self.boundaries = component, boundaries
        self.work = ngs.GridFunction(fes)
        mesh, start = fes.mesh, fes.Range(component).start
        region = mesh.Boundaries(boundaries).Mask()
        dofs: set[int] = set()
        for el in fes.components[component].Elements(ngs.BND):
            if region[el.index]:
                dofs.update(d for d in el.dofs if d >= 0)
        self.dofs = np.array(sorted(start + d for d in dofs), dtype=int)

    def set(self, gfu: ngs.GridFunction, value) -> None:
        """Set the component of ``gfu`` to ``value`` (a number or CoefficientFunction) on the
        boundaries, leaving every other dof as it is."""
        mesh = gfu.space.mesh
        self.work.components[self.component].Set(value, definedon=mesh.Boundaries(self.boundaries))
        gfu.vec.FV().NumPy()[self.dofs] = self.work.vec.FV().NumPy()[self.dofs]


def solve_steady(a: ngs.BilinearForm, f: ngs.LinearForm, gfu: ngs.GridFunction, *,
                 inverse: str, nonlinear=None, linear: bool = True,
                 maxerr: float | Callable[[], float] | None = None,
                 maxit: int = 25, load: LoadPath | None = None) -> tuple[dict, dict]:
    """Assemble and solve a steady problem whose Dirichlet values are set in ``gfu``.

    With ``linear`` the form ``a`` is solved directly; with ``nonlinear`` (a symbolic form such
    as the permeable zone's transport, added to ``a``) Newton continues from that solution
    (:func:`~ngcrack.fem.newton.solve_newton`, tolerance ``maxerr``, on the
    :class:`~ngcrack.fem.newton.BoundaryJacobian` when the form lives on boundary elements and
    :data:`~ngcrack.fem.newton.BOUNDARY_JACOBIAN` is set).  Without ``linear`` (a nonlinear
    formulation) Newton with a line search starts from ``gfu`` itself, along ``load``
    (:func:`~ngcrack.fem.newton.continuation`) when given.  Like ``ngsolve.solvers.Newton`` it
    solves A(u) = 0, i.e. ``f`` must be 0 there (all loading here is Dirichlet).  Returns the
    diagnostics (``factorizations`` counts the linear solve's and Newton's) and the times
    ``{"assemble_s", "solve_s"}``.
    """
    with blas_limits():
        if not linear:
            return _solve_nonlinear(a, gfu, inverse=inverse, nonlinear=nonlinear, maxerr=maxerr, maxit=maxit,
                                    load=load)
        return _solve_steady(a, f, gfu, inverse=inverse, nonlinear=nonlinear, maxerr=maxerr, maxit=maxit)


def _solve_steady(a, f, gfu, *, inverse, nonlinear, maxerr, maxit):
    t0 = time.perf_counter()
    try:
        with ngs.TaskManager():
            a.Assemble()
            f.Assemble()
    except Exception as exc:  # static condensation inverts each element's interior block
        raise SolveError(f"assembly failed (singular element matrix or bad coefficients): {exc}",
                         {"check": "factorisation"}) from exc
    times = {"assemble_s": time.perf_counter() - t0}
    t0 = time.perf_counter()
    with ngs.TaskManager():
        diagnostics = solve_linear(a, f, gfu, inverse=inverse)
    diagnostics["newton_iterations"] = 0
    diagnostics["factorizations"] = 1
    if nonlinear is not None:
        with ngs.TaskManager():
            jacobian = BoundaryJacobian(a, nonlinear) if newton.BOUNDARY_JACOBIAN else None
            if jacobian is not None and not jacobian.applies(gfu.vec):
                jacobian = None
        a += nonlinear
        steps = solve_newton(a, gfu, inverse=inverse, maxerr=maxerr, maxit=maxit, jacobian=jacobian)
        steps["boundary_jacobian"] = jacobian is not None
        steps["factorizations"] += diagnostics["factorizations"]
        diagnostics.update(steps)
    times["solve_s"] = time.perf_counter() - t0
    return diagnostics, times


def _solve_nonlinear(a, gfu, *, inverse, nonlinear, maxerr, maxit, load):
    if maxerr is None:
        raise ValueError("a nonlinear formulation needs a Newton tolerance (newton_tolerance)")
    if nonlinear is not None:
        a += nonlinear
    t0 = time.perf_counter()

    def solve() -> dict:
        tolerance = maxerr() if callable(maxerr) else maxerr
        return solve_newton(a, gfu, inverse=inverse, maxerr=tolerance, maxit=maxit, line_search=True)
    diagnostics = {"inverse": choose_inverse(inverse), "condensed": bool(a.condense)}
    diagnostics.update(solve() if load is None else continuation(solve, gfu, load))
    return diagnostics, {"assemble_s": 0.0, "solve_s": time.perf_counter() - t0}


def solve_coupled(mesh, problem: CoupledProblem, dirichlet, *, inverse: str = "auto",
                  newton_tolerance: float | Callable[[], float] | None = None, newton_maxit: int = 25, admit=None,
                  initial: Callable[[ngs.GridFunction], None] | None = None,
                  load: Callable[[ngs.GridFunction], LoadPath] | None = None):
    """Solve (A.1), (A.2) on ``mesh`` with the Dirichlet data ``dirichlet``.

    A linear formulation is solved directly; with the permeable zone Newton continues from
    that solution (the transport (5.5) is nonlinear) until its error measure falls below
    ``newton_tolerance`` (absolute), at most ``newton_maxit`` iterations.  A nonlinear
    formulation starts from ``initial(gfu)`` (the model's first guess, called after the Dirichlet
    data are set; default: zero but for them) and is solved by Newton with a line search, along
    the load path ``load(gfu)`` when given; there ``newton_tolerance`` may be a function of no
    arguments, read at each load step (a tolerance that scales with the load).  ``admit(ndof)``,
    when given, is called once the spaces are built and before anything is assembled (a model's
    memory check, which raises to refuse the solve).  Newton always starts from the linear
    solve: a neighbouring solution of a sweep, scaled, was never the better start
    (benchmarks/results/sweep_continuation.csv; docs/notes/sweeps.md, "Newton's start").

    Returns ``(gfu, diagnostics, times)``: the GridFunction on :func:`spaces`, the solver's
    diagnostics (:func:`solve_steady`) and ``{"assemble_s", "solve_s"}`` (``assemble_s``
    includes building the spaces and forms).  Raises :class:`ngcrack.errors.SolveError` when the
    solve fails.
    """
    t0 = time.perf_counter()
    inverse = choose_inverse(inverse)  # outside the TaskManager: the probe meshes
    fes = spaces(mesh, problem)
    if admit is not None:
        admit(fes.ndof)
    functions = trial_and_test(fes, problem)
    a = bilinear_form(mesh, fes, problem, functions)
    f = ngs.LinearForm(fes)  # no body force, no flux or traction data: all loading is Dirichlet
    gfu = ngs.GridFunction(fes)
    set_dirichlet(gfu, dirichlet, problem)
    linear = problem.formulation.linear
    if initial is not None and not linear:
        initial(gfu)
    setup = time.perf_counter() - t0
    diagnostics, times = solve_steady(a, f, gfu, inverse=inverse, nonlinear=zone_transport(mesh, problem, functions),
                                      linear=linear, maxerr=newton_tolerance, maxit=newton_maxit,
                                      load=None if load is None or linear else load(gfu))
    return gfu, diagnostics, {"assemble_s": setup + times["assemble_s"], "solve_s": times["solve_s"]}
