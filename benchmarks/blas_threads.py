"""BLAS threads: the direct solve with ngcrack's limiter against the same solve without it.

ngcrack limits BLAS to one thread around every solve (``threadpoolctl`` in
:func:`ngcrack.fem.assembly.solve_steady`), because OpenBLAS's own thread pool competes with
NGSolve's TaskManager for the cores.  This measures why, in the situation of a notebook: NumPy
and NGSolve imported *before* ngcrack, ``OPENBLAS_NUM_THREADS`` unset or 1, the limiter on or
disabled (patched to a no-op).  Each variant is a fresh process; the variants are interleaved,
``--repeats`` rounds; each process solves the strip at Pe = 1, order 6, once to warm up, then
``--solves`` times, and reports the solver time of each solve (``timings["solve_s"]``).

    OPENBLAS_NUM_THREADS=1 python benchmarks/blas_threads.py            # writes results/blas_threads.csv
    python benchmarks/blas_threads.py --quick                            # order 3, 1 round, no file
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

from results_io import machine_info, write_rows  # benchmarks/ is on sys.path

HERE = Path(__file__).resolve().parent
CHILD = """
import json, sys
import numpy, ngsolve  # loaded before ngcrack, as in a notebook
limiter, order, solves = sys.argv[1] == "on", int(sys.argv[2]), int(sys.argv[3])
import ngcrack as nc
import ngcrack.fem.solver as solver
if not limiter:  # solve_steady then takes the BLAS as the environment left it
    solver.blas_limited_by_environment = lambda: True
p, d = nc.StripProblem(peclet=1.0), nc.Discretization(order=order)
nc.solve(p, d, snapshot=False)
times = [nc.solve(p, d, snapshot=False).timings["solve_s"] for _ in range(solves)]
print(json.dumps({"ndof": nc.solve(p, d, snapshot=False).ndof, "solve_s": times}))
"""
VARIANTS = [("on", None), ("on", "1"), ("off", None), ("off", "1")]


def run(limiter: str, env_value: str | None, order: int, solves: int) -> dict:
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    if env_value is not None:
        env["OPENBLAS_NUM_THREADS"] = env_value
    out = subprocess.run([sys.executable, "-c", CHILD, limiter, str(order), str(solves)], env=env,
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="order 3, one round, print only")
    parser.add_argument("--repeats", type=int, default=3, help="rounds of the four variants (default 3)")
    parser.add_argument("--solves", type=int, default=4, help="timed solves per process (default 4)")
    args = parser.parse_args()
    order, repeats = (3, 1) if args.quick else (6, args.repeats)
    load_start = os.getloadavg()
    samples: dict[tuple, list[float]] = {v: [] for v in VARIANTS}
    ndof = 0
    for _ in range(repeats):
        for limiter, env_value in VARIANTS:
            res = run(limiter, env_value, order, args.solves)
            samples[(limiter, env_value)] += res["solve_s"]
            ndof = res["ndof"]
    reference = statistics.median(samples[("on", "1")])
    rows = []
    for (limiter, env_value), ts in samples.items():
        med = statistics.median(ts)
        rows.append({"limiter": limiter, "OPENBLAS_NUM_THREADS": env_value or "unset", "order": order,
                     "ndof": ndof, "solves": len(ts), "solve_s_median": f"{med:.4f}",
                     "solve_s_min": f"{min(ts):.4f}", "solve_s_max": f"{max(ts):.4f}",
                     "ratio_to_limiter_and_1": f"{med / reference:.3f}"})
        print(rows[-1])
    if args.quick:
        return
    write_rows(HERE / "results" / "blas_threads.csv", rows)
    machine = machine_info(load_average_start=list(load_start), load_average_end=list(os.getloadavg()))
    (HERE / "results" / "blas_threads_machine.json").write_text(json.dumps(machine, indent=1) + "\n")


if __name__ == "__main__":
    main()
