"""Every figure of the paper from an empty store: the time of each, against a script solve.

    OPENBLAS_NUM_THREADS=1 python benchmarks/figure_times.py              # --all, 2 workers
    OPENBLAS_NUM_THREADS=1 python benchmarks/figure_times.py --figures 6,12

Runs ``ngcrack figure --all --workers 2`` (or the figures given) once into a new store in a
temporary folder, as a user would from a clean start, and reads the line the command prints for
each figure when stderr is not a terminal (``figure N: K solves, T s -> path``).  Before and
after it, the straightforward script of benchmarks/plain_strip.py is timed as a whole process
(Pe = 1, the default case of benchmarks/vs_script.py), three times each: the figures' times are
also given in script solves, which carries over between machines and loads better than seconds.

The goals (this machine, idle, 2 workers): all figures under 6 minutes,
Fig. 12 under 60 s.  Writes benchmarks/results/figure_times.csv (one row per figure and a row
"all") and figure_times_machine.json (load average at the start and the end).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from results_io import machine_info, write_rows  # noqa: E402
from vs_script import PROCESS_ENV, SCRIPT, ngcrack_command, timed  # noqa: E402

GOALS = {"all": 360.0, "12": 60.0}
"""Seconds: every figure under 6 minutes, Fig. 12 under one minute (idle, 2 workers)."""
LINE = re.compile(r"figure (\w+): (\d+) solves(?:, (\d+) failed)?[^,]*, ([\d.]+) s")


def script_solves(repeats: int = 3) -> list[float]:
    """Whole-process wall times of the plain script at Pe = 1."""
    return [timed([sys.executable, str(SCRIPT), "--json", "--Pe", "1"])[0] for _ in range(repeats)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--figures", default=None, help="comma-separated figure numbers (default: --all)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--output", default=str(HERE / "results" / "figure_times.csv"))
    args = parser.parse_args()

    load_start = os.getloadavg()
    before = script_solves()
    with tempfile.TemporaryDirectory() as tmp:
        which = ["--all"] if args.figures is None else []
        figures = [] if args.figures is None else args.figures.split(",")
        rows, total = [], 0.0
        for group in ([which] if which else [[n] for n in figures]):
            cmd = ngcrack_command() + ["figure", *group, "--workers", str(args.workers),
                                       "--store", str(Path(tmp) / "figures.h5"), "--outdir", tmp]
            t0 = time.perf_counter()
            out = subprocess.run(cmd, capture_output=True, text=True, env=PROCESS_ENV)
            total += time.perf_counter() - t0
            if out.returncode != 0:
                raise SystemExit(f"{' '.join(cmd)} failed ({out.returncode}):\n{out.stderr}")
            for m in LINE.finditer(out.stderr):
                rows.append({"figure": m.group(1), "solves": int(m.group(2)),
                             "failed": int(m.group(3) or 0), "seconds": float(m.group(4))})
    after = script_solves()
    script = statistics.median(before + after)
    rows.append({"figure": "all", "solves": sum(r["solves"] for r in rows),
                 "failed": sum(r["failed"] for r in rows), "seconds": total})
    for r in rows:
        r["script_solves"] = r["seconds"] / script
        r["goal_s"] = GOALS.get(r["figure"], "")
        r["within_goal"] = r["seconds"] <= GOALS[r["figure"]] if r["figure"] in GOALS else ""
        print(f"figure {r['figure']:>4}: {r['solves']:4d} solves, {r['seconds']:7.1f} s = "
              f"{r['script_solves']:6.1f} script solves"
              + (f"  (goal {r['goal_s']:.0f} s: {'met' if r['within_goal'] else 'NOT met'})" if r["goal_s"] else ""))
    out = write_rows(args.output, rows)
    info = machine_info(load_average_start=list(load_start), load_average_end=list(os.getloadavg()),
                        workers=args.workers, script="plain_strip.py --Pe 1 (whole process)",
                        script_s=script, script_s_all=before + after)
    (out.parent / (out.stem + "_machine.json")).write_text(json.dumps(info, indent=1) + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
