"""The strip model's solve (the ``solve`` of the registry's ``"strip"`` entry): a
:class:`~ngcrack.inputs.strip.StripProblem` of the linear gel goes to
:func:`ngcrack.models.strip.solve_strip`, one with ``law`` a GelLaw to the finite-strain gel strip
(:mod:`ngcrack.models.gel_strip`, imported only then)."""

from __future__ import annotations

from typing import Any

from ..inputs.discretization import Discretization
from ..inputs.strip import StripProblem
from .strip import solve_strip

__all__ = ["solve"]


def solve(problem: StripProblem, discretization: Discretization | None = None, *, keep_solution: bool = True,
          snapshot: bool = True) -> Any:
    """The linear strip's :class:`ngcrack.result.Result`, or for a GelLaw the gel strip's
    (:func:`ngcrack.models.gel_strip.solve_gel_problem`, with the linear strip's J*/J_e at the
    gel's nu for comparison, ``result.gel.J_linear_over_Je``: a
    :class:`~ngcrack.inputs.discretization.Discretization`'s ``order`` is the gel's order of mu;
    ``snapshot`` does not apply: a gel result has no field snapshot)."""
    if problem.law is None:
        return solve_strip(problem, discretization, keep_solution=keep_solution, snapshot=snapshot)
    from .gel_strip import solve_gel_problem

    return solve_gel_problem(problem, discretization, keep_solution=keep_solution, linear=True)
