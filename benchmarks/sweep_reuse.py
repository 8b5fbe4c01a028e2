"""What a sweep could reuse between points: measured.

    OPENBLAS_NUM_THREADS=1 python benchmarks/sweep_reuse.py            # both grids
    OPENBLAS_NUM_THREADS=1 python benchmarks/sweep_reuse.py --quick    # a few points of each

Sweeps were asked to reuse what does not change between points (meshes of the same
geometry, spaces, compiled forms) and to order points so that continuation helps.  Before
building that, this measures what it could save, on the two grids it would matter for:

- Fig. 6 (the strip without a zone, 74 points at ``--tol 1e-4``) and Fig. 12 (the permeable zone,
  11 strains at each of Pe = 1e2, 1e4, 1e6, l_c/h = 1e-5, ``Discretization()`` as the figure):
  per point the time of the mesh, of building the spaces and forms (symbolic, compiled: what
  ``Parameter`` coefficients would keep), of the assembly and solve and of the post-processing;
  and how many points share one mesh (the same geometry: ends, tip grading, layers).  A mesh or
  form cache could save at most its time on the points whose geometry repeats.
Continuation in eps_inf along Fig. 12's strains (each point from the linear solve and from the
previous strain's solution scaled by the strain ratio) was measured by this script at commit
93d3dbc, through an option ``start`` of ``solve_strip`` since removed because the scaled
neighbour was never the better start: benchmarks/results/sweep_continuation.csv
(``git checkout 93d3dbc && python benchmarks/sweep_reuse.py`` repeats it).

Writes benchmarks/results/sweep_reuse.csv (``part`` = split) and sweep_reuse_machine.json.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import ngsolve as ngs

import ngcrack as nc
from ngcrack.fem import assembly
from ngcrack.inputs.discretization import Discretization
from ngcrack.models import strip
from ngcrack.studies.figures import FigureContext, fig6_points, fig12_pe, fig12_strains, zone_problem

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from results_io import machine_info, write_rows  # noqa: E402


def mesh_key(problem, disc) -> tuple:
    """What the strip's mesh depends on (:func:`ngcrack.models.strip.mesh_arguments`)."""
    return tuple(sorted(strip.mesh_arguments(problem, disc).items()))


def forms_time(problem, disc, mesh) -> float:
    """Seconds to build the spaces and the symbolic, compiled forms of one point (no assembly)."""
    t0 = time.perf_counter()
    coupled = strip.coupled_problem(problem, disc)
    fes = assembly.spaces(mesh, coupled)
    functions = assembly.trial_and_test(fes, coupled)
    assembly.bilinear_form(mesh, fes, coupled, functions)
    assembly.zone_transport(mesh, coupled, functions)
    return time.perf_counter() - t0


def split(name, points) -> dict:
    """Per-point times of ``points`` [(problem, disc)] and the meshes they share."""
    keys = [mesh_key(p, d) for p, d in points]
    totals = dict.fromkeys(("mesh_s", "forms_s", "assemble_s", "solve_s", "post_s", "wall_s"), 0.0)
    for p, d in points:
        r = nc.solve(p, d, keep_solution=True, snapshot=False)
        for k in ("mesh_s", "assemble_s", "solve_s", "post_s", "wall_s"):
            totals[k] += r.timings[k]
        totals["forms_s"] += forms_time(p, d, r.solution["mesh"])
    distinct = len(set(keys))
    repeats = len(points) - distinct
    per_mesh = totals["mesh_s"] / len(points)
    per_forms = totals["forms_s"] / len(points)
    row = {"part": "split", "grid": name, "points": len(points), "distinct_meshes": distinct, **totals,
           "mesh_share": totals["mesh_s"] / totals["wall_s"], "forms_share": totals["forms_s"] / totals["wall_s"],
           "saving_bound_s": repeats * (per_mesh + per_forms),
           "saving_bound_share": repeats * (per_mesh + per_forms) / totals["wall_s"]}
    print(f"{name}: {len(points)} points, {distinct} distinct meshes; mesh {row['mesh_share']:.1%}, "
          f"spaces+forms {row['forms_share']:.1%} of {totals['wall_s']:.1f} s; a cache saves at most "
          f"{row['saving_bound_s']:.2f} s ({row['saving_bound_share']:.1%})", flush=True)
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--output", default=str(HERE / "results" / "sweep_reuse.csv"))
    args = parser.parse_args()
    ngs.SetNumThreads(1)
    load_start = os.getloadavg()
    full = FigureContext(store=Path(tempfile.mkdtemp()) / "unused.h5")  # only the figures' grids
    fig6 = [p for ps in fig6_points(full).values() for p in ps]
    strains = fig12_strains(full)
    pes = fig12_pe(full)
    if args.quick:
        fig6, strains, pes = fig6[::12], strains[:3], pes[:1]
    rows = [split("Fig. 6 (tol 1e-4)", [(p, Discretization.for_tolerance(p, 1e-4)) for p in fig6]),
            split("Fig. 12 (Discretization())", [(zone_problem(pe, strain=e), Discretization())
                                                 for pe in pes for e in strains])]
    out = write_rows(args.output, rows)
    info = machine_info(load_average_start=list(load_start), load_average_end=list(os.getloadavg()),
                        ngsolve_threads=1)
    (out.parent / (out.stem + "_machine.json")).write_text(json.dumps(info, indent=1) + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
