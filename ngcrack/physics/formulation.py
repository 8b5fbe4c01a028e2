"""What a constitutive law is to the rest of ngcrack: a :class:`Formulation`.

A formulation owns everything that depends on the law of the bulk (formulation note,
Sections 1, 2, 5, 6 for the linear gel; Section 14 for the finite-strain gel):

- its unknowns (:meth:`Formulation.unknowns`): the names, H1 orders and Dirichlet boundaries of
  the fields it solves for, in the order of the product space (``u1`` ... ``u<dim>``, ``mu`` and
  any extra one, such as the gel's out-of-plane ``z`` = ln lam3 in plane stress);
- its kinematics (:meth:`Formulation.kinematics`): the small strain eps_ab (2.1) of a linear law,
  the deformation gradient F of a finite-strain one;
- its residual (:meth:`Formulation.residual`): the bulk part of the weak form (A.1), (A.2) as
  symbolic NGSolve integrands in the trial and test functions, nonlinear in general;
  :attr:`Formulation.linear` says whether it is linear in the trial functions, in which case the
  solver assembles it once and factorises once (no Newton);
- its stabilisation (:meth:`Formulation.stabilisation`): the SUPG integrand of its own strong
  transport residual, or ``None``;
- its J* integrand (:meth:`Formulation.j_integrands`): the domain form of (3.6);
- its derived fields (:meth:`Formulation.derived_fields`): the CoefficientFunctions that
  sampling, VTK, plots and the tip fits read (``u1`` ..., ``mu``, ``c`` = Omega (c - c0),
  ``sigma11`` ...), and the free energy density (:meth:`Formulation.energy`).

Fields are passed as a mapping from the unknowns' names to CoefficientFunctions (trial or test
functions in a form, GridFunction components after a solve); :func:`fields` makes it from a
product space's components.  The geometry, the boundary data and the post-processing are the
models'; the cohesive zone's interface terms are :mod:`ngcrack.physics.cohesive`'s, and they need
of the bulk only its :attr:`Formulation.mobility`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import ngsolve as ngs

__all__ = ["Unknown", "Formulation", "fields", "displacement"]


@dataclass(frozen=True)
class Unknown:
    """One unknown field of a formulation: its ``name``, the polynomial ``order`` of its space,
    the boundaries (``"a|b"``, ``""`` for none) where it is prescribed and the ``space``: ``"H1"``
    (continuous) or ``"L2"`` (discontinuous, its dofs local to the elements: static condensation
    eliminates them, and it takes no Dirichlet boundaries)."""

    name: str
    order: int
    dirichlet: str = ""
    space: str = "H1"

    def __post_init__(self):
        if self.space not in ("H1", "L2"):
            raise ValueError(f"Unknown {self.name!r}: space = {self.space!r} is not 'H1' or 'L2'")
        if self.space == "L2" and self.dirichlet:
            raise ValueError(f"Unknown {self.name!r}: an L2 field takes no Dirichlet boundaries")


@runtime_checkable
class Formulation(Protocol):
    """The protocol every constitutive law of ngcrack implements (see the module docstring).

    Units are the paper's normalisation: G = Omega = 1, the law's diffusivity D = 1, so that the
    crack speed ``crack_speed`` of the forms is adot = Pe in the strip.
    """

    @property
    def dim(self) -> int:
        """Number of displacement components, equal to the dimension of the mesh."""
        ...

    @property
    def linear(self) -> bool:
        """Whether :meth:`residual` is linear in the trial functions."""
        ...

    @property
    def mobility(self) -> float:
        """M0 G Omega^2 / D of the reference state (the cohesive zone's transport (5.5) uses it)."""
        ...

    def unknowns(self, *, displacement_order: int, potential_order: int,
                 dirichlet: Mapping[str, str]) -> tuple[Unknown, ...]:
        """The unknowns in the order of the product space; ``dirichlet`` maps the names of the
        fields a model prescribes (``u1`` ..., ``mu``) to their boundaries."""
        ...

    def kinematics(self, state: Mapping[str, ngs.CoefficientFunction]) -> ngs.CoefficientFunction:
        """The strain measure of the law (eps_ab, or F) of the displacement in ``state``."""
        ...

    def residual(self, trial: Mapping[str, ngs.CoefficientFunction], test: Mapping[str, ngs.CoefficientFunction],
                 crack_speed: float) -> list[ngs.CoefficientFunction]:
        """The bulk integrands (to be multiplied by ``dx``) of the weak form, as a list of terms
        (each compiled and added on its own)."""
        ...

    def stabilisation(self, trial: Mapping[str, ngs.CoefficientFunction], test: Mapping[str, ngs.CoefficientFunction],
                      crack_speed: float, tau) -> ngs.CoefficientFunction | None:
        """The SUPG integrand tau R (-adot dw/dx1) of the strong transport residual R, or ``None``."""
        ...

    def j_integrands(self, state: Mapping[str, ngs.CoefficientFunction], weights) -> list[ngs.CoefficientFunction]:
        """The domain integrand of J* (3.6) on the half model (before doubling) for each weight
        (q, grad q) of ``weights``."""
        ...

    def derived_fields(self, state: Mapping[str, ngs.CoefficientFunction]) -> dict[str, ngs.CoefficientFunction]:
        """``u1`` ... ``u<dim>``, ``mu``, ``c`` = Omega (c - c0) and the stresses ``sigma11``,
        ``sigma22``, ... (the diagonal, then ``sigma12``, ``sigma13``, ``sigma23``) / G."""
        ...

    def energy(self, state: Mapping[str, ngs.CoefficientFunction]) -> ngs.CoefficientFunction:
        """The free energy density phi / G of the J* integral (3.7) (zero in the reference state)."""
        ...


def fields(formulation: Formulation, components: Sequence, *, displacement_order: int = 1,
           potential_order: int = 1) -> dict:
    """The mapping name -> component of a product space's ``components`` (trial or test
    functions, or a GridFunction's components), named by the formulation's unknowns."""
    names = [unknown.name for unknown in formulation.unknowns(
        displacement_order=displacement_order, potential_order=potential_order, dirichlet={})]
    if len(names) != len(components):
        raise ValueError(f"{len(components)} components for the unknowns {', '.join(names)}")
    return dict(zip(names, components, strict=True))


def displacement(state: Mapping, dim: int) -> tuple:
    """The displacement components (u_1, ..., u_dim) of ``state``."""
    return tuple(state[f"u{a + 1}"] for a in range(dim))
