"""Iterative solvers for the 3D sheet against the direct one: time, peak memory, iterations, J*.

The sheet's condensed system (:func:`ngcrack.models.sheet.coupled_problem` on the one assembly,
static condensation) is nonsymmetric (the advective term of (A.2) and SUPG), so the Krylov solver
is GMRes (never CG, never sparsecholesky), preconditioned with what NGSolve offers for the
condensed system: ``bddc`` (element-wise Schur complements, its wire-basket coarse problem
factorised by umfpack) and ``local`` (block Jacobi on the coupling dofs).  ``multigrid`` does not
apply: the extruded mesh has no hierarchy (it is not refined from a coarser one), so its
"multigrid" is the coarse direct solve of the whole system.  The direct solve is umfpack, as
:func:`ngcrack.fem.solver.solve_linear` does it.

Each (case, solver) runs in its own subprocess (its peak resident set is its own, from
``os.wait4``), the solvers of one case one after another (interleaved, so that the load of the
shared machine affects them alike: compare the ratios; the 1-minute load average is beside each
run, the machine in sheet_iterative_machine.json).  One NGSolve thread, one BLAS thread.  GMRes
stops at a relative preconditioned residual of 1e-10 of the condensed system or after 400
iterations (no restart): ``converged`` False, ``gmres_final_error`` its last error over its first
(the preconditioned residual's reduction).

Writes benchmarks/results/sheet_iterative.csv (+ _machine.json).

    OPENBLAS_NUM_THREADS=1 python benchmarks/sheet_iterative.py
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

from results_io import last_line, run_measured  # benchmarks/ is on sys.path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

RESULTS = Path(__file__).parent / "results"
CASES = [  # (t/h, Pe, order): 15k (order 1/2, where BDDC still converges), 48k, 112k, 138k dofs
    (0.02, 10.0, 1), (0.02, 10.0, 2), (0.02, 10.0, 3), (0.3, 10.0, 3),
]
SOLVERS = ("direct", "gmres+bddc", "gmres+local")
PRECONDITIONERS = {  # NGSolve's flags of each preconditioner
    "bddc": {"inverse": "umfpack"},  # the coarse (wire-basket: vertex) problem by umfpack
    "local": {},  # block Jacobi
}
TOLERANCE = 1e-10
MAXITER = 400


def solve_one(thickness: float, peclet: float, order: int, solver: str) -> dict:
    """One sheet solve with ``solver`` in this process: J*/J_e (thickness mean) and the costs."""
    import resource

    import ngsolve as ngs
    from ngsolve.krylovspace import GMResSolver

    import ngcrack as nc
    from ngcrack.fem.assembly import DirichletDatum, bilinear_form, set_dirichlet, spaces, trial_and_test
    from ngcrack.fem.solver import solve_linear, solve_with
    from ngcrack.models import sheet
    from ngcrack.physics.formulation import fields
    from ngcrack.physics.jintegral import j_domains
    from ngcrack.physics.law import j_elastic

    ngs.SetNumThreads(1)
    problem = nc.SheetProblem(peclet=peclet, thickness=thickness)
    disc = nc.SheetDiscretization(order=order, memory_limit_gib=8)
    mesh = sheet.build_mesh(problem, disc)
    coupled = sheet.coupled_problem(problem, disc)
    t0 = time.perf_counter()
    fes = spaces(mesh, coupled)
    a = bilinear_form(mesh, fes, coupled, trial_and_test(fes, coupled))
    pre = None
    if solver != "direct":
        kind = solver.split("+")[1]
        pre = ngs.Preconditioner(a, kind, **PRECONDITIONERS[kind])
    f = ngs.LinearForm(fes)
    gfu = ngs.GridFunction(fes)
    eps = problem.applied_strain
    set_dirichlet(gfu, [DirichletDatum(field="u2", value=eps, boundaries="top"),
                        DirichletDatum(field="mu", value=-2.0 * eps, boundaries="right")], coupled)
    with ngs.TaskManager():
        a.Assemble()
        f.Assemble()
    assemble_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    iterations = final_error = None
    with ngs.TaskManager():
        if pre is None:
            solve_linear(a, f, gfu, inverse="umfpack")
        else:  # the condensed solve of solve_linear with GMRes in place of the factorisation
            inv = GMResSolver(mat=a.mat, pre=pre.mat, tol=TOLERANCE,
                              maxiter=MAXITER, printrates=False)
            solve_with(a, f, gfu, inv)
            iterations = inv.iterations
            final_error = float(inv.errors[-1] / inv.errors[0]) if inv.errors else None
    solve_s = time.perf_counter() - t0
    J, J_mean, _ = j_domains(coupled.formulation, mesh, fields(coupled.formulation, gfu.components),
                             disc.jintegral_radii,
                             order=2 * coupled.displacement_order + 2)
    return {"thickness": thickness, "Pe": peclet, "order": order, "solver": solver, "ndof": fes.ndof,
            "coupling_dofs": sum(fes.FreeDofs(True)), "assemble_s": assemble_s, "solve_s": solve_s,
            "iterations": iterations, "converged": iterations is None or iterations < MAXITER,
            "gmres_final_error": final_error,
            "J_over_Je": J_mean / (0.5 * thickness * j_elastic(eps)),
            "peak_rss_self_gib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2 ** 20}


def run(case, solver: str) -> dict:
    """:func:`solve_one` in a subprocess, with its peak resident set."""
    stats, out, err = run_measured([sys.executable, __file__, "--one", json.dumps([*case, solver])])
    row = {"thickness": case[0], "Pe": case[1], "order": case[2], "solver": solver,
           "process_s": stats["process_s"], "peak_rss_gib": stats["peak_rss_gib"],
           "load_average_1min": os.getloadavg()[0]}
    if stats["returncode"] != 0:
        row["error"] = last_line(err, "failed")
        return row
    row.update({k: v for k, v in json.loads(out.strip().splitlines()[-1]).items() if k not in row or k == "solver"})
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--one", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:
        print(json.dumps(solve_one(*json.loads(args.one))))
        return
    sys.path.insert(0, str(Path(__file__).parent))
    from results_io import machine_info, write_rows

    rows = []
    for case in CASES:
        mine = [run(case, solver) for solver in SOLVERS]
        direct = mine[0]
        for row in mine:
            if "error" not in row and "error" not in direct:
                row["J_change_to_direct"] = row["J_over_Je"] - direct["J_over_Je"]
                row["time_ratio_to_direct"] = (row["assemble_s"] + row["solve_s"]) / (
                    direct["assemble_s"] + direct["solve_s"])
                row["memory_ratio_to_direct"] = row["peak_rss_gib"] / direct["peak_rss_gib"]
            print(row, flush=True)
        rows += mine
        write_rows(RESULTS / "sheet_iterative.csv", rows)
    (RESULTS / "sheet_iterative_machine.json").write_text(
        json.dumps(machine_info(threads=1, tolerance=TOLERANCE, maxiter=MAXITER), indent=1) + "\n")


if __name__ == "__main__":
    main()
