"""ngcrack against a straightforward NGSolve script of the same model, timed interleaved.

    OPENBLAS_NUM_THREADS=1 python benchmarks/vs_script.py            # all cases, then the Fig. 6 sweep
    OPENBLAS_NUM_THREADS=1 python benchmarks/vs_script.py --quick    # Pe = 1 once, no reference (seconds)

The script is benchmarks/plain_strip.py (order 3/4 H1, core mesh 0.5 h, geometric tip refinement,
one direct solve or NGSolve's Newton, J* from one domain integral; it imports no ngcrack).  For each
case, ``--repeats`` times in turn (the default case ``--default-repeats``, 31, as its ratio is near
1): the script as a process (``python plain_strip.py --Pe ... --json``), ngcrack as a process
(``ngcrack run --Pe ... --json --quiet``) and the same ended by the interpreter's own exit
(:data:`EXIT_CODE`), each process first in turn, then both in this process (``plain_strip.solve``
and ``ngcrack.solve``, after one warm-up of each).  Whole-process times are wall times
(``time.perf_counter`` around ``subprocess.run``: start-up, imports, mesh, solve, post-processing;
with the bytecode cache, :data:`PROCESS_ENV`, after one untimed run of each); in-process times are
the assembly and solve alone (script: ``setup_s + solve_s``; ngcrack: ``timings["assemble_s"] +
timings["solve_s"]``), ngcrack in both at what ``ngcrack run`` solves with,
``Discretization.for_tolerance(problem, 1e-4)`` (``Discretization()`` before ``--tol``). Medians
over the repeats, with the min and max beside them.

Cases: the default ``ngcrack run --Pe 1`` and Pe = 1e-3, 1e3, 1e6 (plane stress, immersed,
nu = 0.2414), and the permeable zone Pe = 1e6, l_c/h = 1e-5 (at --tol 1e-4 and 1e-3).  Accuracy: J*/J_e of each
against a converged reference, ngcrack at order 7 with the wake layers on and a strip twice
as long (benchmarks/defaults.py uses order 8, within 5e-7 of order 10), with the closed form
(C.3) or (6.2) beside it.  Then the Fig. 6 sweep (``ngcrack sweep --faces both --Pe
1e-3:1e6:4 --workers 2``, 74 solves into a new store) against whole-process script solves of
the default case, interleaved: the sweep's cost in script solves.

``--script-order P`` runs the script at order P instead of 3 (a script that reaches the
accuracy ngcrack reaches), ``--cases 3,4 --no-sweep`` a subset of the cases.

Writes benchmarks/results/vs_script.csv and vs_script_machine.json (load average at start
and end).  The machine may be loaded: the medians and spreads are what to compare, and the
load average says how loaded.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import ngcrack as nc
from ngcrack.fem.solver import choose_inverse
from ngcrack.physics.limits import fast_limit, slow_limit

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import plain_strip  # noqa: E402
from results_io import machine_info, write_rows  # noqa: E402

SCRIPT = HERE / "plain_strip.py"
REFERENCE = nc.Discretization(order=7, wake="on", length=80.0)
CASES = [  # (name, Pe, l_c/h, ngcrack's --tol, the script's order: None takes --script-order)
    ("default Pe=1", 1.0, None, 1e-4, None),
    ("strip Pe=1e-3", 1e-3, None, 1e-4, None),
    ("strip Pe=1e3", 1e3, None, 1e-4, None),
    ("strip Pe=1e6", 1e6, None, 1e-4, None),
    ("zone Pe=1e6 lc=1e-5", 1e6, 1e-5, 1e-4, None),
    ("zone Pe=1e6 lc=1e-5 tol=1e-3", 1e6, 1e-5, 1e-3, None),
    ("zone Pe=1e6 lc=1e-5 tol=1e-3 script p=5", 1e6, 1e-5, 1e-3, 5),
]
"""The last two: the issue's goal for the zone, at 1e-3.  The script at its order 3 is 2e-3 off,
at order 4 1.5e-3; order 5 is its cheapest order that meets 1e-3 (2.2e-4; measured in process,
2026-12-18): the comparison at the accuracy asked for."""
FIG6 = ["sweep", "--faces", "both", "--Pe", "1e-3:1e6:4", "--workers", "2", "--quiet"]


def ngcrack_command(python: str = sys.executable) -> list[str]:
    """``ngcrack`` of the environment of ``python`` (its console script), else ``python -m ngcrack.cli``."""
    exe = Path(python).parent / "ngcrack"
    return [str(exe)] if exe.exists() else [python, "-m", "ngcrack.cli"]


def case_args(pe, lc) -> list[str]:
    return ["--Pe", repr(pe)] + ([] if lc is None else ["--lc", repr(lc)])


EXIT_CODE = "import sys; from ngcrack.cli.main import main; sys.exit(main(sys.argv[1:]))"
"""``ngcrack`` as :func:`ngcrack.cli.main.main` called from Python and ended by ``sys.exit``: since
the console script ends the same way (no ``os._exit``), its time matches the console script's
(``ngcrack_interpreter_exit_process_s``, kept as a column)."""

PROCESS_ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
"""The environment of the timed processes: with Python's bytecode cache, as an installed package
runs (pip compiles it at install).  This machine's environment sets PYTHONDONTWRITEBYTECODE=1,
under which every process compiles ngcrack's ~60 modules from source again (0.15 s a process,
measured with cProfile), while the script is one small file."""


def timed(cmd) -> tuple[float, dict]:
    """Wall time of the process ``cmd`` and its JSON output (the last line of stdout), with
    :data:`PROCESS_ENV`."""
    t0 = time.perf_counter()
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, env=PROCESS_ENV)
    wall = time.perf_counter() - t0
    return wall, json.loads(out.stdout.strip().splitlines()[-1]) if out.stdout.strip() else {}


def stats(values) -> tuple[float, float, float]:
    return statistics.median(values), min(values), max(values)


def closed_form(pe) -> float | None:
    """The limit J*/J_e that the strip approaches: (C.3) for Pe <= 1e-3, (6.2) for Pe >= 1e6."""
    nu = nc.StripProblem(peclet=1.0).poisson_ratio
    return slow_limit(nu) if pe <= 1e-3 else fast_limit(nu) if pe >= 1e6 else None


def measure_case(name, pe, lc, repeats, *, reference: bool, script_order: int = 3, tol: float = 1e-4) -> dict:
    load0 = os.getloadavg()[0]
    problem = nc.StripProblem(peclet=pe, cohesive_length=lc)
    disc = nc.Discretization.for_tolerance(problem, tol)  # what ngcrack run --tol TOL solves with
    script_cmd = [sys.executable, str(SCRIPT), "--json", "--order", str(script_order)] + case_args(pe, lc)
    run_args = ["run", "--json", "--quiet", "--tol", repr(tol)] + case_args(pe, lc)
    ngcrack_cmd = ngcrack_command() + run_args
    exit_cmd = [sys.executable, "-c", EXIT_CODE] + run_args
    timed(script_cmd), timed(ngcrack_cmd)  # warm-up of the processes (the bytecode cache, the page cache)
    plain_strip.solve(pe, lc=lc, order=script_order)  # warm-up of the in-process solves (code generation, caches)
    nc.solve(problem, disc, snapshot=False, keep_solution=False)
    t = {k: [] for k in ("sp", "np", "ne", "ss", "ns", "sw", "nw")}
    out = {}
    for i in range(repeats):
        processes = [("sp", script_cmd), ("np", ngcrack_cmd), ("ne", exit_cmd)]
        for key, cmd in processes[i % 3:] + processes[:i % 3]:  # each first in turn
            wall, out[key] = timed(cmd)
            t[key].append(wall)
        script_out, ngcrack_out = out["sp"], out["np"]
        t0 = time.perf_counter()
        s = plain_strip.solve(pe, lc=lc, order=script_order)
        t["sw"].append(time.perf_counter() - t0)
        t["ss"].append(s["setup_s"] + s["solve_s"])
        t0 = time.perf_counter()
        r = nc.solve(problem, disc, snapshot=False, keep_solution=False)
        t["nw"].append(time.perf_counter() - t0)
        t["ns"].append(r.timings["assemble_s"] + r.timings["solve_s"])
    ref = nc.solve(problem, REFERENCE, snapshot=False, keep_solution=False) if reference else None
    row = {"case": name, "Pe": pe, "lc": "" if lc is None else lc, "tol": tol, "ngcrack_order": disc.order,
           "repeats": repeats, "script_order": script_order}
    for key, label in (("sp", "script_process_s"), ("np", "ngcrack_process_s"),
                       ("ne", "ngcrack_interpreter_exit_process_s"),
                       ("ss", "script_solve_s"), ("ns", "ngcrack_solve_s"),
                       ("sw", "script_inprocess_s"), ("nw", "ngcrack_inprocess_s")):
        med, lo, hi = stats(t[key])
        row.update({label: med, label + "_min": lo, label + "_max": hi})
    row["ratio_process"] = row["ngcrack_process_s"] / row["script_process_s"]
    row["ratio_interpreter_exit_process"] = row["ngcrack_interpreter_exit_process_s"] / row["script_process_s"]
    row["ratio_solve"] = row["ngcrack_solve_s"] / row["script_solve_s"]
    row["ratio_inprocess"] = row["ngcrack_inprocess_s"] / row["script_inprocess_s"]
    J_ref = ref.J_over_Je if ref else None
    row.update({"script_ndof": script_out["ndof"], "ngcrack_ndof": ngcrack_out["ndof"],
                "script_newton": script_out["newton_iterations"], "ngcrack_newton": ngcrack_out["newton_iterations"],
                "script_J": script_out["J_over_Je"], "ngcrack_J": ngcrack_out["J_over_Je"],
                "reference_J": "" if J_ref is None else J_ref,
                "reference": f"ngcrack order {REFERENCE.order}, wake on, length {REFERENCE.length:g}" if ref else "",
                "reference_ndof": ref.ndof if ref else "",
                "closed_form_J": closed_form(pe) if lc is None else "",
                "script_error": "" if J_ref is None else abs(script_out["J_over_Je"] - J_ref),
                "ngcrack_error": "" if J_ref is None else abs(ngcrack_out["J_over_Je"] - J_ref),
                "inverse": ngcrack_out.get("inverse", ""), "load_start": load0, "load_end": os.getloadavg()[0]})
    return row


def measure_sweep(repeats) -> dict:
    """The Fig. 6 sweep (74 solves, 2 workers, a new store each time) against script processes."""
    load0 = os.getloadavg()[0]
    script_cmd = [sys.executable, str(SCRIPT), "--json", "--Pe", "1.0"]
    sweeps, scripts = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(repeats):
            scripts.append(timed(script_cmd)[0])
            t0 = time.perf_counter()
            subprocess.run(ngcrack_command() + FIG6 + ["--store", f"{tmp}/fig6_{i}.h5"], check=True, env=PROCESS_ENV,
                           capture_output=True)
            sweeps.append(time.perf_counter() - t0)
        n = len(nc.sweep_table(f"{tmp}/fig6_0.h5")["J_over_Je"])
    row = {"case": f"Fig. 6 sweep ({n} solves, 2 workers)", "Pe": "1e-3:1e6:4", "lc": "", "repeats": repeats}
    for values, label in ((scripts, "script_process_s"), (sweeps, "ngcrack_process_s")):
        med, lo, hi = stats(values)
        row.update({label: med, label + "_min": lo, label + "_max": hi})
    row["ratio_process"] = row["ngcrack_process_s"] / row["script_process_s"]  # in script solves
    row.update({"load_start": load0, "load_end": os.getloadavg()[0]})
    return row


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="the default case once, no reference, no sweep")
    parser.add_argument("--repeats", type=int, default=9, help="interleaved repeats of each strip case")
    parser.add_argument("--default-repeats", type=int, default=31,
                        help="interleaved repeats of the default case, whose ratio is near 1 (its goal: "
                             "no slower than the script), so that its median is not the noise of 9 runs")
    parser.add_argument("--zone-repeats", type=int, default=3, help="interleaved repeats of the zone case")
    parser.add_argument("--sweep-repeats", type=int, default=2, help="interleaved repeats of the Fig. 6 sweep")
    parser.add_argument("--script-order", type=int, default=3,
                        help="order p of the script's mu (u: p + 1, p + 2 with the zone); default 3, as the script")
    parser.add_argument("--cases", default=None,
                        help="comma-separated indices into CASES (0: Pe = 1, ..., 4-6: the zone; default all)")
    parser.add_argument("--no-sweep", action="store_true", help="skip the Fig. 6 sweep")
    parser.add_argument("--output", default=str(HERE / "results" / "vs_script.csv"))
    args = parser.parse_args(argv)
    start = machine_info()
    cases = CASES[:1] if args.quick else CASES
    if args.cases:
        cases = [CASES[int(i)] for i in args.cases.split(",")]
    rows = []
    for name, pe, lc, tol, script_order in cases:
        n = 1 if args.quick else args.zone_repeats if lc else args.default_repeats if name == CASES[0][0] \
            else args.repeats
        rows.append(measure_case(name, pe, lc, n, reference=not args.quick,
                                 script_order=args.script_order if script_order is None else script_order, tol=tol))
        r = rows[-1]
        print(f"{name:40s} process {r['script_process_s']:.2f} / {r['ngcrack_process_s']:.2f} s "
              f"(x{r['ratio_process']:.2f}), solve {r['script_solve_s']:.2f} / {r['ngcrack_solve_s']:.2f} s "
              f"(x{r['ratio_solve']:.2f}), errors {r['script_error'] or '-'} / {r['ngcrack_error'] or '-'}",
              flush=True)
    if not (args.quick or args.no_sweep):
        rows.append(measure_sweep(args.sweep_repeats))
        r = rows[-1]
        print(f"{r['case']}: {r['ngcrack_process_s']:.1f} s = {r['ratio_process']:.1f} script solves "
              f"of {r['script_process_s']:.2f} s", flush=True)
    keys = list(dict.fromkeys(k for row in rows for k in row))
    out = write_rows(args.output, [{k: row.get(k, "") for k in keys} for row in rows])
    info = Path(args.output).with_name(Path(args.output).stem + "_machine.json")
    end = os.getloadavg()
    info.write_text(json.dumps(machine_info(load_average_start=start["load_average"], load_average_end=list(end),
                                            inverse=choose_inverse("auto"),
                                            ngcrack=nc.__version__, script=SCRIPT.name), indent=1) + "\n")
    print(f"wrote {out} and {info}")


if __name__ == "__main__":
    main()
