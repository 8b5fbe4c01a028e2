"""ngcrack: steady-state crack growth in poroelastic polymer gels on NGSolve.

Reproduces and extends Y. Yu, C. M. Landis, R. Huang, "Poroelastic effects on
steady state crack growth in polymer gels under plane stress", Mechanics of
Materials 143 (2020) 103320.

The public API::

    import ngcrack as nc
    problem = nc.StripProblem(peclet=10.0, faces="immersed", condition="stress")
    result = nc.solve(problem, nc.Discretization(order=4))
    result.J_over_Je, result.KI_over_Ke, result.J_spread
    nc.save_result("run.h5", result); nc.load_result("run.h5")
    nc.sweep(nc.grid(faces="both", Pe="1e-3:1e6:4"), store="fig6.h5", workers=2)
    nc.sweep_table("fig6.h5")["J_over_Je"]
    nc.plot_tip_fields(result)          # contours of mu, c, sigma22 near the tip (matplotlib)
    nc.export_vtk(result, "run")        # run.vtu for ParaView
"""

from __future__ import annotations

import os

# OpenBLAS threads compete with NGSolve's TaskManager and slow a solve 5-8x on small
# machines; this must happen before numpy is first imported.  A user's own setting wins.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

__version__ = "0.1.0"

from .discretization import Discretization, TipDiscretization
from .limits import closed_form
from .problems import StripProblem, TipProblem
from .result import FieldSnapshot, Profiles, Result
from .solver import SolveError
from .store import load_result, save_result
from .sweep import grid, load_sweep, sweep, sweep_table

__all__ = ["StripProblem", "TipProblem", "Discretization", "TipDiscretization", "Result", "Profiles", "FieldSnapshot",
           "SolveError", "solve", "closed_form", "save_result", "load_result", "__version__",
           "grid", "sweep", "load_sweep", "sweep_table", "traction_separation", "plot_tip_fields", "export_vtk"]


def solve(problem, discretization: Discretization | TipDiscretization | None = None, *, keep_solution: bool = True,
          snapshot: bool = True) -> Result:
    """Solve ``problem`` with ``discretization`` (defaults when ``None``).

    Returns a :class:`Result` with J*/J_e (domain integral (3.6), mean over the
    J* domains), K_I/K_e from J* by (4.9), the path-dependence spread, ndof,
    timings, profiles along x2 = 0 and a field snapshot.  ``keep_solution``
    keeps the live NGSolve mesh and GridFunction in ``result.solution``.
    A :class:`StripProblem` takes a :class:`Discretization`, a :class:`TipProblem`
    (the crack-tip model of Appendix B) a :class:`TipDiscretization`.
    """
    from .validation import check_bool

    check_bool("keep_solution", keep_solution)
    check_bool("snapshot", snapshot)
    wanted = {StripProblem: Discretization, TipProblem: TipDiscretization}.get(type(problem))
    if wanted is not None and discretization is not None and type(discretization) is not wanted:
        raise TypeError(f"discretization must be a {wanted.__name__} for a {type(problem).__name__}, "
                        f"got {type(discretization).__name__}")
    if isinstance(problem, StripProblem):
        from .models.strip import solve_strip

        return solve_strip(problem, discretization, keep_solution=keep_solution, snapshot=snapshot)
    if isinstance(problem, TipProblem):
        from .models.tip import solve_tip

        return solve_tip(problem, discretization, keep_solution=keep_solution, snapshot=snapshot)
    raise TypeError(f"problem must be a StripProblem or a TipProblem, got {type(problem).__name__}")


def traction_separation(result: Result):
    """(delta/(h eps_inf), sigma_c/(G eps_inf)) along the cohesive zone of a strip result,
    the rate-dependent traction-separation relation of Fig. 16d: sigma_c = k delta - mu/Omega
    (5.2) in a permeable zone, k delta in an impermeable one, delta = 2 u2."""
    from .models.strip import traction_separation as along_zone

    return along_zone(result)


def plot_tip_fields(result: Result, names=("mu", "c", "sigma22"), **options):
    """Contours of mu/(Omega G eps_inf), Omega(c - c0)/eps_inf (2.9) and sigma22/(G eps_inf)
    (2.10) near the tip, on (log10 r, theta) (the paper's log scale in r) or on (x1, x2),
    with the support circles of the J* domains (3.6); returns a matplotlib Figure.  The
    options are those of :func:`ngcrack.fieldplots.plot_tip_fields`."""
    from .fieldplots import plot_tip_fields as plot

    return plot(result, names, **options)


def export_vtk(result: Result, path, *, subdivision: int | None = None):
    """Write u (3 components, u3 = 0), mu, c, sigma_ab and the J* (3.6) integrand of
    ``result`` to ``path.vtu`` for ParaView (:func:`ngcrack.fieldplots.export_vtk`); returns the path written."""
    from .fieldplots import export_vtk as export

    return export(result, path, subdivision=subdivision)
