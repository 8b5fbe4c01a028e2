"""Where the whole process of ``ngcrack run --Pe 1`` goes, beside the plain script's.

    OPENBLAS_NUM_THREADS=1 python benchmarks/process_phases.py              # 20 interleaved runs of each
    OPENBLAS_NUM_THREADS=1 python benchmarks/process_phases.py --repeats 5

Each process runs under :data:`WRAPPER` (``python -c``), which stamps ``time.perf_counter()`` --
CLOCK_MONOTONIC, one clock for this process and its children -- at its first line, when the
import of ngsolve begins and ends (an import hook), around ``ngcrack.solve`` and the crack-tip
fits (``ngcrack.cli.run._add_tip_fields``), and when the command has returned; this process
stamps the spawn and the end.  The script is ``benchmarks/plain_strip.py --Pe 1 --json``, ngcrack
``ngcrack run --Pe 1 --json --quiet`` through its console entry (:func:`ngcrack.cli.main.console`,
which ends the process with ``os._exit``), both with the bytecode cache (vs_script.PROCESS_ENV),
each first in turn.  The phases (seconds, medians over the runs):

- ``startup_s``: spawn to the wrapper's first line (Python and its site);
- ``before_ngsolve_s``: to the start of the ngsolve import (ngcrack: its command-line modules,
  the parser and the problem; the script: argparse and json);
- ``ngsolve_import_s``: the import of ngsolve (with NumPy, Netgen and the OCC libraries), the
  same library in both;
- ``work_s``: from there to the command's return (ngcrack: the rest of its modules, the mesh,
  solve and J*, the crack-tip fits and the output; the script: mesh, solve, J*), of which ngcrack's
  ``solve_s`` (``ngcrack.solve`` with the modules it imports) and ``tip_fits_s``;
- ``exit_s``: from the return to the end of the process (the script: the interpreter's exit and
  the teardown of NGSolve, Netgen and OCC).

``ngcrack_modules_s`` and ``dataclasses_s`` (ngcrack's row): in a fresh process with ngsolve
imported first, the import of the ngcrack modules that ``ngcrack run`` loads, and of that the
time Python spends building their dataclasses (``dataclasses._process_class``), median of 5.

Writes benchmarks/results/process_phases.csv and process_phases_machine.json.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from results_io import machine_info, write_rows  # noqa: E402
from vs_script import PROCESS_ENV, SCRIPT  # noqa: E402

MARK = "@@phases "  # the line of stamps that WRAPPER writes on stderr

WRAPPER = r'''
import builtins, json, os, sys, time
stamps = {"start": time.perf_counter()}
real_import = builtins.__import__
wrapped = set()

def stamped(module, name, before, after):
    function = getattr(module, name)
    def call(*args, **kwargs):
        stamps[before] = time.perf_counter()
        try:
            return function(*args, **kwargs)
        finally:
            stamps[after] = time.perf_counter()
    setattr(module, name, call)

def hook(name, globals=None, locals=None, fromlist=(), level=0):
    first = name == "ngsolve" and "ngsolve" not in sys.modules
    if first:
        stamps["ngsolve_0"] = time.perf_counter()
    module = real_import(name, globals, locals, fromlist, level)
    if first:
        stamps["ngsolve_1"] = time.perf_counter()
    for target, function, before, after in (("ngcrack.api", "solve", "solve_0", "solve_1"),
                                           ("ngcrack.cli.run", "_add_tip_fields", "tips_0", "tips_1")):
        if target not in wrapped and hasattr(sys.modules.get(target), function):  # once it is defined
            wrapped.add(target)
            stamped(sys.modules[target], function, before, after)
    return module

builtins.__import__ = hook

def report():
    stamps["main_end"] = time.perf_counter()
    os.write(2, ("@@phases " + json.dumps(stamps) + "\n").encode())

program, args = sys.argv[1], sys.argv[2:]
if program == "ngcrack":
    import ngcrack.cli.main as cli
    command = cli.main
    def main(argv=None):
        try:
            return command(argv)
        finally:
            report()
    cli.main = main
    sys.argv = ["ngcrack", *args]
    cli.console()
else:
    import runpy
    sys.argv = [program, *args]
    try:
        runpy.run_path(program, run_name="__main__")
    finally:
        report()
'''
"""The wrapper of the timed processes (``python -c WRAPPER PROGRAM ARGS...``); its stamps come on
stderr after :data:`MARK`."""

MODULES = r'''
import dataclasses, json, sys, time
import ngsolve, netgen.occ
import argparse, csv, tomllib, copy  # the standard library that ngcrack adds to ngsolve's
spent = [0.0]
build = dataclasses._process_class
def timed(*args, **kwargs):
    t0 = time.perf_counter()
    try:
        return build(*args, **kwargs)
    finally:
        spent[0] += time.perf_counter() - t0
dataclasses._process_class = timed
t0 = time.perf_counter()
for name in sys.argv[1:]:
    __import__(name)
print(json.dumps({"modules_s": time.perf_counter() - t0, "dataclasses_s": spent[0],
                  "dataclasses": sum(1 for m in list(sys.modules) if m.startswith("ngcrack")
                                     for v in vars(sys.modules[m]).values()
                                     if isinstance(v, type) and v.__module__ == m
                                     and dataclasses.is_dataclass(v))}))
'''
"""ngcrack's modules after ngsolve, and their dataclasses (``python -c MODULES NAMES...``)."""


def commands() -> dict[str, list[str]]:
    wrapper = [sys.executable, "-c", WRAPPER]
    return {"script": wrapper + [str(SCRIPT), "--Pe", "1", "--json"],
            "ngcrack": wrapper + ["ngcrack", "run", "--Pe", "1", "--json", "--quiet"]}


def phases(cmd) -> dict:
    """One timed process: its phases (seconds)."""
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, env=PROCESS_ENV)
    end = time.perf_counter()
    if proc.returncode != 0:
        raise RuntimeError(f"{cmd[3:]} exited with {proc.returncode}: {proc.stderr[-500:]}")
    s = json.loads(next(line[len(MARK):] for line in proc.stderr.splitlines() if line.startswith(MARK)))
    out = {"startup_s": s["start"] - t0, "before_ngsolve_s": s["ngsolve_0"] - s["start"],
           "ngsolve_import_s": s["ngsolve_1"] - s["ngsolve_0"], "work_s": s["main_end"] - s["ngsolve_1"],
           "exit_s": end - s["main_end"], "total_s": end - t0}
    if "solve_0" in s:
        out["solve_s"] = s["solve_1"] - s["solve_0"]
        out["tip_fits_s"] = s["tips_1"] - s["tips_0"]
    return out


def run_modules() -> list[str]:
    """The ngcrack modules that ``ngcrack run --Pe 1 --json`` has loaded when it returns."""
    code = ("import sys, io, contextlib\nimport ngcrack.cli.main as m\n"
            "with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):\n"
            "    m.main(['run', '--Pe', '1', '--json', '--quiet'])\n"
            "print(' '.join(sorted(k for k in sys.modules if k.startswith('ngcrack'))))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=PROCESS_ENV)
    return out.stdout.split()


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=20, help="interleaved runs of each process")
    parser.add_argument("--output", default=str(HERE / "results" / "process_phases.csv"))
    args = parser.parse_args(argv)
    start = machine_info()
    cmds = commands()
    for cmd in cmds.values():  # warm-up: the bytecode and page caches
        phases(cmd)
    runs: dict[str, list[dict]] = {name: [] for name in cmds}
    names = list(cmds)
    for i in range(args.repeats):
        for name in names[i % 2:] + names[:i % 2]:  # each first in turn
            runs[name].append(phases(cmds[name]))
    modules = run_modules()
    measured = [json.loads(subprocess.run([sys.executable, "-c", MODULES, *modules], capture_output=True,
                                          text=True, check=True, env=PROCESS_ENV).stdout) for _ in range(5)]
    rows = []
    for name, samples in runs.items():
        row: dict = {"program": name, "runs": len(samples)}
        for key in samples[0]:
            row[key] = statistics.median(s[key] for s in samples)
        if name == "ngcrack":
            row["ngcrack_modules_s"] = statistics.median(m["modules_s"] for m in measured)
            row["dataclasses_s"] = statistics.median(m["dataclasses_s"] for m in measured)
            row["dataclasses"] = measured[0]["dataclasses"]
            row["modules"] = len(modules)
        rows.append(row)
    script, ngcrack = rows
    ngcrack["ratio_total"] = ngcrack["total_s"] / script["total_s"]
    out = write_rows(args.output, rows)
    info = Path(args.output).with_name(Path(args.output).stem + "_machine.json")
    info.write_text(json.dumps(machine_info(load_average_start=start["load_average"],
                                            load_average_end=list(os.getloadavg())), indent=1) + "\n")
    for row in rows:
        print(", ".join(f"{k} {v:.3f}" if isinstance(v, float) else f"{k} {v}" for k, v in row.items()))
    print(f"wrote {out} and {info}")


if __name__ == "__main__":
    main()
