"""Run 3D sheet solves (``ngcrack run --model sheet --json``) one per subprocess, with their peak
memory, and append each to a JSON-lines file as soon as it finishes (a study that dies keeps the
runs it finished; a rerun skips the runs already there).

Used by benchmarks/sheet_convergence.py and benchmarks/sheet_map.py.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

from results_io import last_line, run_measured  # benchmarks/ is on sys.path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


def run_key(options: dict) -> str:
    """A stable key of one run's options (the memory limit is not part of it: a run is the same
    run whatever limit admitted it; a refused one is run again)."""
    return json.dumps({k: v for k, v in options.items() if k != "memory_limit"}, sort_keys=True)


def done_runs(path: Path) -> dict[str, dict]:
    """The runs already in the JSON-lines file ``path``, by :func:`run_key` of their options."""
    if not path.exists():
        return {}
    runs = {}
    for line in path.read_text().splitlines():
        if line.strip():
            row = json.loads(line)
            runs[run_key(row["options"])] = row
    return runs


def sheet_run(options: dict, *, python: str = sys.executable) -> dict:
    """One ``ngcrack run --model sheet --json`` with ``options`` ({"thickness": 0.02, "Pe": 10,
    "order": 3, ...}: option names without the dashes, underscores for dashes).  Returns the
    JSON summary with ``peak_rss_gib`` (the subprocess's maximum resident set) and
    ``process_s``, or ``{"error": ...}`` when the run fails."""
    argv = [python, "-m", "ngcrack.cli", "run", "--model", "sheet", "--json", "--quiet", "--no-tip-fields"]
    for name, value in options.items():
        flag = "--" + name.replace("_", "-")
        argv += [flag] if value is True else [flag, str(value)]
    stats, out, err = run_measured(argv)
    row: dict = {"options": options, **stats}
    if stats["returncode"] != 0:
        row["error"] = last_line(err, f"exit {stats['returncode']}")
        return row
    row.update(json.loads(out))
    return row


def run_all(cases: list[dict], path: Path, *, python: str = sys.executable, log=print) -> list[dict]:
    """Run every case not yet in ``path`` (appending each as it finishes); all rows of the cases."""
    path.parent.mkdir(parents=True, exist_ok=True)
    done = done_runs(path)
    rows = []
    for options in cases:
        key = run_key(options)
        if key not in done or "error" in done[key]:
            row = sheet_run(options, python=python)
            with open(path, "a") as fh:
                fh.write(json.dumps(row) + "\n")
            done[key] = row
            log(f"{key}: J/Je = {row.get('J_over_Je')}, mid {row.get('J_mid_over_Je')}, ndof {row.get('ndof')}, "
                f"{row['process_s']:.0f} s, {row['peak_rss_gib']:.1f} GiB {row.get('error', '')}")
        rows.append(done[key])
    return rows
