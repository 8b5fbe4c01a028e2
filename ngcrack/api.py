"""The functions of the public API that compute: solve a problem, and the traction-separation
relation of a result.

The facade :mod:`ngcrack` re-exports them; modules inside the package import them from here.
What is drawn or written from a result (:func:`ngcrack.plot_tip_fields`,
:func:`ngcrack.export_vtk`) lives in :mod:`ngcrack.plotting.fields`, a layer above this one.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .models.registry import model_of
from .result import Result

if TYPE_CHECKING:  # imported when a problem of theirs is solved: a strip run does not build them
    from .inputs.discretization import Discretization
    from .inputs.sheet import SheetDiscretization
    from .inputs.tip import TipDiscretization

__all__ = ["solve", "traction_separation"]


def solve(problem, discretization: Discretization | TipDiscretization | SheetDiscretization | None = None, *,
          keep_solution: bool = True,
          snapshot: bool = True) -> Result:
    """Solve ``problem`` with ``discretization`` (defaults when ``None``).

    Returns a :class:`Result` with J*/J_e (domain integral (3.6), mean over the
    J* domains), K_I/K_e from J* by (4.9), the path-dependence spread, ndof,
    timings, profiles along x2 = 0 and a field snapshot.  ``keep_solution``
    keeps the live NGSolve mesh and GridFunction in ``result.solution``.
    A :class:`StripProblem` takes a :class:`Discretization`, a :class:`TipProblem`
    (the crack-tip model of Appendix B) a :class:`TipDiscretization`, a :class:`SheetProblem`
    (the strip as a 3D sheet) a :class:`SheetDiscretization`: the model's solve function and
    classes come from the table of models (:mod:`ngcrack.models.registry`).
    """
    from .validation import check_bool

    check_bool("keep_solution", keep_solution)
    check_bool("snapshot", snapshot)
    model = model_of(problem)  # TypeError for anything but a registered model's problem
    _check_pair(problem, discretization, model.discretization_class(problem), model.discretization_class())
    return model.solve_function()(problem, discretization, keep_solution=keep_solution, snapshot=snapshot)


def _check_pair(problem, discretization, wanted: type, model_class: type) -> None:
    """TypeError unless ``discretization`` is ``None`` or of the class ``wanted``, the one the
    model of ``problem`` takes (for a law with a discretisation of its own, the gel's, also the
    model's ``model_class``, whose ``order`` it takes)."""
    if discretization is not None and type(discretization) not in (wanted, model_class):
        raise TypeError(f"discretization must be a {wanted.__name__} for a {type(problem).__name__}, "
                        f"got {type(discretization).__name__}")


def traction_separation(result: Result):
    """(delta/(h eps_inf), sigma_c/(G eps_inf)) along the cohesive zone of a strip result,
    the rate-dependent traction-separation relation of Fig. 16d: sigma_c = k delta - mu/Omega
    (5.2) in a permeable zone, k delta in an impermeable one, delta = 2 u2."""
    from .models.strip import traction_separation as along_zone

    return along_zone(result)
