"""The permeable zone's Newton before and after factorisation reuse, against the plain script.

    OPENBLAS_NUM_THREADS=1 python benchmarks/newton_reuse.py [--repeats 3] [--orders 5,2,1]

The case is vs_script.py's zone case: plane stress, immersed faces, nu = 0.2414, eps_inf = 1e-3,
Pe = 1e6 and a solvent-permeable zone of l_c/h = 1e-5.  For ``--repeats`` rounds, in turn and
in this process (after one warm-up of each): the plain script (benchmarks/plain_strip.py, order
3, NGSolve's Newton from the Dirichlet data), ngcrack "before" at the default order 5 (every
step a Newton step with the whole form linearised: ``newton.MAX_REUSE = 0``,
``newton.BOUNDARY_JACOBIAN = False``, as ``ngsolve.solvers.Newton``), and ngcrack "after" (the
defaults: the boundary Jacobian and the chord steps of ``ngcrack.fem.newton.solve_newton``) at
each order of ``--orders``.  Times are the assembly and solve alone (script: ``setup_s +
solve_s``; ngcrack: ``timings["assemble_s"] + timings["solve_s"]``), medians over the rounds
with min and max; the ratio to the script is taken within each round, then the median.  The
machine is shared and may be loaded: the interleaved ratios are what to compare, the load
average says how loaded.

Accuracy: J*/J_e against ngcrack at order 7 with the wake layers on and a strip twice as long
(vs_script.py's reference), and "before" against "after" at order 5 (the same discrete
solution: they must agree to 1e-9).

Writes benchmarks/results/newton_reuse.csv and newton_reuse_machine.json.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import ngcrack as nc
from ngcrack.fem import newton, solver

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import plain_strip  # noqa: E402
from results_io import machine_info, write_rows  # noqa: E402

PE, LC = 1e6, 1e-5
PROBLEM = nc.StripProblem(peclet=PE, cohesive_length=LC)
REFERENCE = nc.Discretization(order=7, wake="on", length=80.0)
NOTE = ("a shared 2-core machine (three engineers and the lead's 3D solves): the absolute times are "
        "loaded, the ratios to the script within each round are what to compare")


def ngcrack_run(order: int, *, before: bool) -> dict:
    """One ngcrack solve at ``order``; ``before``: every step a Newton step on the whole form."""
    saved = newton.MAX_REUSE, newton.BOUNDARY_JACOBIAN
    if before:
        newton.MAX_REUSE, newton.BOUNDARY_JACOBIAN = 0, False
    try:
        r = nc.solve(PROBLEM, nc.Discretization(order=order), snapshot=False, keep_solution=False)
    finally:
        newton.MAX_REUSE, newton.BOUNDARY_JACOBIAN = saved
    d = r.diagnostics
    return {"solve_s": r.timings["assemble_s"] + r.timings["solve_s"], "J": r.J_over_Je, "ndof": r.ndof,
            "newton": d["newton_iterations"], "factorizations": d["factorizations"],
            "history": " ".join(f"{e:.1e}" for e in d["newton_history"])}


def script_run(order: int = 3) -> dict:
    s = plain_strip.solve(PE, lc=LC, order=order)
    return {"solve_s": s["setup_s"] + s["solve_s"], "J": s["J_over_Je"], "ndof": s["ndof"],
            "newton": s["newton_iterations"], "factorizations": s["newton_iterations"], "history": ""}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--orders", default="5,2,1", help="orders p of the 'after' solves")
    parser.add_argument("--output", default=str(HERE / "results" / "newton_reuse.csv"))
    args = parser.parse_args(argv)
    start = machine_info()
    variants = [("script order 3", script_run), ("ngcrack before, order 5", lambda: ngcrack_run(5, before=True))]
    variants += [(f"ngcrack after, order {p}", lambda p=p: ngcrack_run(p, before=False))
                 for p in map(int, args.orders.split(","))]
    for _, run in variants:  # warm-up: code generation, caches
        run()
    runs: dict[str, list[dict]] = {name: [] for name, _ in variants}
    for i in range(args.repeats):
        for name, run in variants:
            runs[name].append(run())
            print(f"round {i}: {name}: {runs[name][-1]['solve_s']:.2f} s", flush=True)
    t0 = time.perf_counter()
    J_ref = nc.solve(PROBLEM, REFERENCE, snapshot=False, keep_solution=False).J_over_Je
    reference_s = time.perf_counter() - t0
    script = runs["script order 3"]
    rows = []
    for name, _ in variants:
        values = [r["solve_s"] for r in runs[name]]
        ratios = [r["solve_s"] / s["solve_s"] for r, s in zip(runs[name], script)]
        last = runs[name][-1]
        rows.append({"variant": name, "ndof": last["ndof"], "newton_iterations": last["newton"],
                     "factorizations": last["factorizations"], "solve_s": statistics.median(values),
                     "solve_s_min": min(values), "solve_s_max": max(values),
                     "ratio_to_script": statistics.median(ratios), "J_over_Je": last["J"],
                     "error": abs(last["J"] - J_ref), "newton_history": last["history"]})
    before = runs["ngcrack before, order 5"][-1]["J"]
    after = runs.get("ngcrack after, order 5", [{"J": before}])[-1]["J"]
    for row in rows:
        row.update({"reference_J": J_ref, "before_after_relative": abs(after / before - 1)})
    out = write_rows(args.output, rows)
    info = Path(args.output).with_name(Path(args.output).stem + "_machine.json")
    info.write_text(json.dumps(machine_info(load_average_start=start["load_average"],
                                            load_average_end=list(os.getloadavg()),
                                            inverse=solver.choose_inverse("auto"), ngcrack=nc.__version__,
                                            repeats=args.repeats, reference_s=reference_s, note=NOTE,
                                            reference=f"ngcrack order {REFERENCE.order}, wake on, "
                                                      f"length {REFERENCE.length:g}"), indent=1) + "\n")
    for row in rows:
        print(f"{row['variant']:24s} {row['ndof']:6d} dofs  {row['factorizations']:2d} fact  "
              f"{row['newton_iterations']:2d} steps  {row['solve_s']:6.2f} s  x{row['ratio_to_script']:.2f}  "
              f"error {row['error']:.1e}")
    print(f"before/after J*/J_e at order 5: {rows[0]['before_after_relative']:.1e}; wrote {out} and {info}")


if __name__ == "__main__":
    main()
