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
    report = nc.sweep(nc.grid(faces="both", Pe="1e-3:1e6:4"), store="fig6.sqlite")
    nc.sweep_table(report)["J_over_Je"]   # or nc.sweep_table("fig6.sqlite")
    nc.plot_tip_fields(result)          # contours of mu, c, sigma22 near the tip (matplotlib)
    nc.export_vtk(result, "run")        # run.vtu for ParaView
    sheet = nc.solve(nc.SheetProblem(peclet=10.0, thickness=0.02))   # the strip as a 3D sheet
    sheet.J_over_Je, sheet.front.J_mid, sheet.front.J_band  # the free face: the outer tenth of t/2
    gel = nc.solve(nc.StripProblem(peclet=1.0, law=nc.GelLaw(N_Omega=1e-3, chi=0.2), stretch=1.3))
    gel.J_over_Je                        # the finite-strain gel strip (J_e = G h (lam^2 + lam^-2 - 2))
    nc.plot_gel_tip(gel); nc.export_gel_vtk(gel, "gel")   # its opened tip; gel.vtu on the deformed mesh
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

from .version import __version__

if TYPE_CHECKING:  # the names as the type checker and the readers of the import graph see them
    from .api import solve, traction_separation
    from .errors import SolveError
    from .inputs.discretization import Discretization
    from .inputs.sheet import SheetDiscretization, SheetProblem
    from .inputs.strip import StripProblem
    from .inputs.tip import TipDiscretization, TipProblem
    from .io.results import load_result, save_result
    from .io.sweepstore import check_store, export_hdf5
    from .physics.gel import GelLaw
    from .physics.limits import closed_form
    from .plotting.fields import export_vtk, plot_tip_fields
    from .plotting.gel_fields import export_gel_vtk, plot_gel_tip
    from .result import FieldSnapshot, Profiles, Result, SheetFront
    from .studies.convergence import convergence, estimate_error
    from .studies.executors import dask_executor, process_pool
    from .studies.grid import grid
    from .studies.sweep import SweepReport, load_sweep, sweep, sweep_table

__all__ = ["StripProblem", "TipProblem", "SheetProblem", "Discretization", "TipDiscretization", "SheetDiscretization",
           "Result", "Profiles", "FieldSnapshot", "SheetFront",
           "SolveError", "solve", "closed_form", "save_result", "load_result", "__version__",
           "grid", "sweep", "load_sweep", "sweep_table", "traction_separation", "plot_tip_fields", "export_vtk",
           "plot_gel_tip", "export_gel_vtk",
           "SweepReport", "check_store", "export_hdf5", "process_pool", "dask_executor",
           "convergence", "estimate_error", "GelLaw"]

_HOMES = {
    "solve": ".api", "traction_separation": ".api",
    "Discretization": ".inputs.discretization", "SheetDiscretization": ".inputs.sheet",
    "TipDiscretization": ".inputs.tip",
    "SolveError": ".errors",
    "load_result": ".io.results", "save_result": ".io.results",
    "closed_form": ".physics.limits", "GelLaw": ".physics.gel",
    "export_vtk": ".plotting.fields", "plot_tip_fields": ".plotting.fields",  # matplotlib loads when a figure is drawn
    "export_gel_vtk": ".plotting.gel_fields", "plot_gel_tip": ".plotting.gel_fields",
    "SheetProblem": ".inputs.sheet", "StripProblem": ".inputs.strip", "TipProblem": ".inputs.tip",
    "FieldSnapshot": ".result", "Profiles": ".result", "Result": ".result", "SheetFront": ".result",
    "grid": ".studies.grid",
    "load_sweep": ".studies.sweep", "sweep": ".studies.sweep", "sweep_table": ".studies.sweep",
    "SweepReport": ".studies.sweep", "check_store": ".io.sweepstore", "export_hdf5": ".io.sweepstore",
    "process_pool": ".studies.executors", "dask_executor": ".studies.executors",
    "convergence": ".studies.convergence", "estimate_error": ".studies.convergence",
}
"""Each public name -> the module that owns it, imported when the name is first used (PEP 562):
``import ngcrack`` and every ``ngcrack.cli`` process (which imports this package first) load
only what they use; ``ngcrack run`` needs no sweep store (sqlite3, hashlib), no process pool,
no HDF5 writer and no figure tables (docs/notes/speed.md, "Where a whole `ngcrack run` goes")."""


def __getattr__(name: str) -> Any:
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(import_module(home, __name__), name)
    globals()[name] = value  # the next look-up is an ordinary attribute
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
