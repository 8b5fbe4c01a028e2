"""Edge values of the inputs: does ``ngcrack run`` give a correct, finite, checked result, or
refuse with the reason?  (the README's "Reliability" table)

Each case runs the command line in a subprocess (``ngcrack run --json ...``, a timeout of
``--timeout`` s) and records the exit status, J*/J_e, the spread of J* over its domains, the
flags, the refusal or failure message and the wall time, with a reference where one is known:
the closed-form slow limit 1/(2(1-nu)) (C.3) for a slow crack, the fast limit 2(1+nu)/3 (6.2)
for a fast one, the same problem at a default input (eps_inf, order) where the result must not
change, or J_a/J_e = 1/(1 + 2 l_c/h) for a long impermeable zone.

    OPENBLAS_NUM_THREADS=1 python benchmarks/edge_values.py [--only NAME ...] [--output CSV]

writes ``benchmarks/results/edge_values.csv``.  One solve at a time (2-core machine).
These cases are immersed faces (but two); ``benchmarks/edge_study.py`` runs both
ends of the Pe range for both faces, both conditions, three nu, with and without a zone,
against converged references, with :func:`run_case` from here.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results_io import write_rows

NU = 0.2414
SLOW = 1.0 / (2.0 * (1.0 - NU))
FAST = 2.0 * (1.0 + NU) / 3.0


def slow(nu):
    return 1.0 / (2.0 * (1.0 - nu))


def fast(nu):
    return 2.0 * (1.0 + nu) / 3.0


# name, arguments of ngcrack run, reference value (or the name of a case whose J*/J_e it must
# equal), what the reference is
CASES = [
    ("Pe=1e-10", ["--Pe", "1e-10"], SLOW, "slow limit (C.3)"),
    ("Pe=1e-8", ["--Pe", "1e-8"], SLOW, "slow limit (C.3)"),
    ("Pe=1e-6", ["--Pe", "1e-6"], SLOW, "slow limit (C.3)"),
    ("Pe=1e-4", ["--Pe", "1e-4"], SLOW, "slow limit (C.3)"),
    ("Pe=1e7", ["--Pe", "1e7"], FAST, "fast limit (6.2)"),
    ("Pe=1e8", ["--Pe", "1e8"], FAST, "fast limit (6.2)"),
    ("Pe=1e10", ["--Pe", "1e10"], FAST, "fast limit (6.2)"),
    ("Pe=1e12", ["--Pe", "1e12"], FAST, "fast limit (6.2)"),
    ("Pe=1e14", ["--Pe", "1e14"], FAST, "fast limit (6.2)"),
    ("Pe=1e16", ["--Pe", "1e16"], FAST, "fast limit (6.2)"),
    ("Pe=1e12 not-immersed", ["--Pe", "1e12", "--faces", "not-immersed"], FAST, "fast limit (6.2)"),
    ("Pe=1e12 strain", ["--Pe", "1e12", "--condition", "strain"], slow(NU), "fast limit, plane strain"),
    ("Pe=1e-6 strain", ["--Pe", "1e-6", "--condition", "strain"], slow(NU), "slow limit (C.3)"),
    ("nu=0 Pe=1e-4", ["--nu", "0", "--Pe", "1e-4"], slow(0.0), "slow limit (C.3)"),
    ("nu=0.499 Pe=1e-4", ["--nu", "0.499", "--Pe", "1e-4"], slow(0.499), "slow limit (C.3)"),
    ("nu=0.499 Pe=1e7", ["--nu", "0.499", "--Pe", "1e7"], fast(0.499), "fast limit (6.2)"),
    ("nu=0.4999999 Pe=1e-4", ["--nu", "0.4999999", "--Pe", "1e-4"], slow(0.4999999),
     "slow limit (C.3)"),
    ("nu=0.4999999 Pe=1e7", ["--nu", "0.4999999", "--Pe", "1e7"], fast(0.4999999),
     "fast limit (6.2)"),
    ("nu=0.4999999 Pe=10", ["--nu", "0.4999999", "--Pe", "10"], None, "bounded by 1"),
    ("nu=0.4999999 Pe=10 strain", ["--nu", "0.4999999", "--Pe", "10", "--condition", "strain"],
     None, "bounded by 1"),
    ("nu=0.4999999999 Pe=1e-4", ["--nu", "0.4999999999", "--Pe", "1e-4"], slow(0.4999999999),
     "slow limit (C.3)"),
    ("nu=0.4999999999999 Pe=1e-4", ["--nu", "0.4999999999999", "--Pe", "1e-4"],
     slow(0.4999999999999), "slow limit (C.3)"),
    ("strain=1e-3 Pe=10", ["--strain", "1e-3", "--Pe", "10"], None, "(reference for strain)"),
    ("strain=1e-8 Pe=10", ["--strain", "1e-8", "--Pe", "10"], "strain=1e-3 Pe=10",
     "same as eps_inf = 1e-3 (linear)"),
    ("strain=0.1 Pe=10", ["--strain", "0.1", "--Pe", "10"], "strain=1e-3 Pe=10",
     "same as eps_inf = 1e-3 (linear)"),
    ("strain=1e-12 Pe=10", ["--strain", "1e-12", "--Pe", "10"], "strain=1e-3 Pe=10",
     "same as eps_inf = 1e-3 (linear)"),
    ("strain=1 Pe=10", ["--strain", "1", "--Pe", "10"], "strain=1e-3 Pe=10",
     "same as eps_inf = 1e-3 (linear)"),
    ("zone strain=1e-8", ["--Pe", "1e4", "--lc", "1e-5", "--strain", "1e-8"], None,
     "permeable zone, Newton"),
    ("zone strain=1e-3", ["--Pe", "1e4", "--lc", "1e-5", "--strain", "1e-3"], None,
     "permeable zone, Newton"),
    ("zone strain=0.1", ["--Pe", "1e4", "--lc", "1e-5", "--strain", "0.1"], None,
     "permeable zone, Newton"),
    ("zone strain=1e-12", ["--Pe", "1e4", "--lc", "1e-5", "--strain", "1e-12"], None,
     "permeable zone, Newton"),
    ("zone strain=1", ["--Pe", "1e4", "--lc", "1e-5", "--strain", "1"], None,
     "permeable zone, Newton"),
    ("lc=1e-10 Pe=1e3", ["--Pe", "1e3", "--lc", "1e-10"], None, "permeable zone, Newton"),
    ("lc=1e-8 Pe=1e3", ["--Pe", "1e3", "--lc", "1e-8"], None, "permeable zone, Newton"),
    ("lc=1e-8 Pe=1e3 not-immersed", ["--Pe", "1e3", "--lc", "1e-8", "--faces", "not-immersed"],
     None, "impermeable zone"),
    ("lc=10 Pe=1e3 not-immersed", ["--Pe", "1e3", "--lc", "10", "--faces", "not-immersed"],
     1.0 / 21.0, "J_a/J_e = 1/(1 + 2 l_c/h), upper bound"),
    ("lc=10 Pe=1e3", ["--Pe", "1e3", "--lc", "10"], None, "permeable zone, Newton"),
    ("lc=1e-8 Pe=1e-6", ["--Pe", "1e-6", "--lc", "1e-8"], None, "permeable zone, Newton"),
    ("lc=1e-8 Pe=1e12", ["--Pe", "1e12", "--lc", "1e-8"], None, "permeable zone, Newton"),
    ("lc=10 Pe=1e-6", ["--Pe", "1e-6", "--lc", "10"], None, "permeable zone, Newton"),
    ("lc=100 Pe=1e3 not-immersed", ["--Pe", "1e3", "--lc", "100", "--faces", "not-immersed"],
     1.0 / 201.0, "J_a/J_e = 1/(1 + 2 l_c/h), upper bound"),
    ("order=5 Pe=10", ["--order", "5", "--Pe", "10"], None, "(reference for order)"),
    ("order=10 Pe=10", ["--order", "10", "--Pe", "10"], "order=5 Pe=10", "order 5 (converged to ~1e-6)"),
    ("order=1 Pe=10", ["--order", "1", "--Pe", "10"], "order=5 Pe=10", "order 5 (converged to ~1e-6)"),
    ("order=10 Pe=1e12", ["--order", "10", "--Pe", "1e12"], FAST, "fast limit (6.2)"),
    ("order=10 Pe=1e-6", ["--order", "10", "--Pe", "1e-6"], SLOW, "slow limit (C.3)"),
    ("order=10 lc=1e-5 Pe=1e4", ["--order", "10", "--Pe", "1e4", "--lc", "1e-5"], None,
     "permeable zone, Newton"),
    ("order=11", ["--order", "11", "--Pe", "10"], None, "beyond the range"),
    ("tip model nu=0.4999999", ["--model", "tip", "--nu", "0.4999999"], fast(0.4999999),
     "K_I/K_e = 2(1+nu)/3 (J*/J_e likewise)"),
]


def run_case(args, timeout):
    cmd = [sys.executable, "-m", "ngcrack.cli.main", "run", *args, "--json", "--quiet", "--no-tip-fields"]
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    t0 = time.perf_counter()
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
    except subprocess.TimeoutExpired:
        return {"rc": None, "wall": time.perf_counter() - t0, "out": None,
                "message": f"timeout after {timeout} s"}
    wall = time.perf_counter() - t0
    out = json.loads(proc.stdout) if proc.returncode == 0 and proc.stdout.strip() else None
    lines = [line for line in proc.stderr.splitlines() if line.startswith("ngcrack: ")]
    tb = "Traceback" in proc.stderr
    message = ("TRACEBACK " if tb else "") + " | ".join(lines)
    return {"rc": proc.returncode, "wall": wall, "out": out, "message": message}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", nargs="*", default=None, help="case names to run")
    ap.add_argument("--timeout", type=float, default=900.0)
    ap.add_argument("--output", default=str(Path(__file__).resolve().parent / "results" / "edge_values.csv"))
    args = ap.parse_args(argv)
    rows, values = [], {}
    for name, cli, ref, what in CASES:
        if args.only and name not in args.only and not (isinstance(ref, str) and ref in args.only):
            continue
        r = run_case(cli, args.timeout)
        out = r["out"]
        J = None if out is None else out["J_over_Je"]
        values[name] = J
        reference = values.get(ref) if isinstance(ref, str) else ref
        if r["rc"] == 0:
            outcome = "flagged" if out["flags"] else "ok"
        elif r["rc"] == 2:
            outcome = "refused"
        elif r["rc"] is None:
            outcome = "timeout"
        else:
            outcome = "failed"
        deviation = None if (J is None or reference is None) else J - reference
        row = {"case": name, "arguments": " ".join(cli), "outcome": outcome, "exit_status": r["rc"],
               "J_over_Je": J, "reference": reference, "reference_is": what,
               "deviation": deviation,
               "J_spread": None if out is None else out["J_spread"],
               "ndof": None if out is None else out["ndof"],
               "flags": "" if out is None else "; ".join(out["flags"]),
               "message": r["message"], "wall_s": round(r["wall"], 2)}
        rows.append(row)
        print(f"{name:32s} {outcome:8s} J = {J if J is None else f'{J:.8f}'} ref = {reference} "
              f"dev = {deviation if deviation is None else f'{deviation:.1e}'} "
              f"spread = {row['J_spread']} wall {row['wall_s']} s {r['message'][:300]}", flush=True)
    print("wrote", write_rows(args.output, rows))


if __name__ == "__main__":
    main()
