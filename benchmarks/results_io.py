"""Shared by the benchmark scripts: write their rows as a CSV next to the README tables."""

from __future__ import annotations

import csv
from pathlib import Path


def write_rows(path, rows: list[dict]) -> Path:
    """Write ``rows`` (dicts; a key missing from a row is an empty cell) to the CSV file ``path``,
    creating its folder."""
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    with open(out, "w", newline="") as fh:
        names = list(dict.fromkeys(key for row in rows for key in row))  # every row's keys, in first-seen order
        writer = csv.DictWriter(fh, fieldnames=names)
        writer.writeheader()
        writer.writerows(rows)
    return out


def machine_info(**extra) -> dict:
    """The machine a timing was made on: host, CPU model, cores, load average (now), platform,
    Python, NGSolve and NumPy versions, the date; ``extra`` adds or overrides keys."""
    import os
    import platform
    import socket
    import time

    import ngsolve
    import numpy

    cpu = "unknown"
    try:
        with open("/proc/cpuinfo") as fh:
            cpu = next(line.split(":", 1)[1].strip() for line in fh if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    info = {"host": socket.gethostname(), "cpu": cpu, "cpus": os.cpu_count(),
            "load_average": list(os.getloadavg()), "platform": platform.platform(),
            "python": platform.python_version(), "ngsolve": ngsolve.__version__, "numpy": numpy.__version__,
            "OPENBLAS_NUM_THREADS": os.environ.get("OPENBLAS_NUM_THREADS"),
            "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
    info.update(extra)
    return info


def run_measured(argv: list[str]) -> tuple[dict, str, str]:
    """``argv`` in a subprocess, waited for with ``os.wait4``: ``(stats, stdout, stderr)``, stats
    ``process_s`` (wall), ``cpu_s`` (its user + system time), ``peak_rss_gib`` (its maximum resident
    set) and ``returncode``."""
    import os
    import subprocess
    import time

    t0 = time.perf_counter()
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    _, status, usage = os.wait4(proc.pid, 0)
    out, err = proc.stdout.read(), proc.stderr.read()
    stats = {"process_s": time.perf_counter() - t0, "cpu_s": usage.ru_utime + usage.ru_stime,
             "peak_rss_gib": usage.ru_maxrss / 2 ** 20, "returncode": os.waitstatus_to_exitcode(status)}
    return stats, out, err


def last_line(text: str, default: str) -> str:
    """The last line of ``text`` (a failed run's stderr: its error), or ``default`` when it is empty."""
    return text.strip().splitlines()[-1] if text.strip() else default
