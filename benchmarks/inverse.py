"""pardiso (mkl installed) against umfpack (without mkl): ngcrack's time, results and mkl's size.

    OPENBLAS_NUM_THREADS=1 python benchmarks/inverse.py --mkl-python /work/venv-mkl/bin/python
    OPENBLAS_NUM_THREADS=1 python benchmarks/inverse.py --mkl-python ... --quick     # Pe = 1 once
    ... --measure-install        # also time `pip install mkl` into a new, empty venv (about 1 GB, once)

Two environments with the same ngcrack: this Python (without mkl: ``inverse="auto"`` is
umfpack) and ``--mkl-python`` (``pip install mkl`` added: ``auto`` should be pardiso).  For
the cases of benchmarks/vs_script.py, ``--repeats`` times in turn: ``ngcrack run --json
--quiet`` of the plain environment, then of the mkl one (whole-process wall time, and the
process's own ``assemble_s + solve_s``); then once in the mkl environment with ``--inverse
umfpack``, so that J*/J_e of pardiso and umfpack are compared on the same installation.
Medians with min and max.

Also written: which inverse ``choose_inverse("auto")`` picks in each environment, the size on
disk of the distributions that ``pip install mkl`` adds (mkl and what it requires, summed
from their installed files' records), and with ``--measure-install`` the wall time of ``pip
install mkl`` into a new venv and the growth of that venv (``du``).

Writes benchmarks/results/inverse.csv and inverse_machine.json.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from results_io import machine_info, write_rows  # noqa: E402
from vs_script import CASES, case_args, ngcrack_command, stats, timed  # noqa: E402

PROBE = "from ngcrack.fem.solver import choose_inverse; print(choose_inverse('auto'))"
SIZE = """
import json, importlib.metadata as md, re
seen, todo, size = set(), ["mkl"], 0
while todo:
    name = todo.pop()
    try:
        dist = md.distribution(name)
    except md.PackageNotFoundError:
        continue
    key = dist.metadata["Name"].lower()
    if key in seen:
        continue
    seen.add(key)
    size += sum(f.size or 0 for f in dist.files or [])
    todo += [re.split(r"[ ;<>=!~\\[(]", r, maxsplit=1)[0] for r in dist.requires or [] if "extra ==" not in r]
print(json.dumps({"distributions": sorted(seen), "bytes": size}))
"""


def du_bytes(path) -> int:
    out = subprocess.run(["du", "-sb", str(path)], check=True, capture_output=True, text=True).stdout
    return int(out.split()[0])


def _earlier_install(info: Path) -> dict:
    """The install measurement of an earlier run (``--measure-install``), kept with its date: it
    does not depend on the cases timed here."""
    if not info.exists():
        return {}
    earlier = json.loads(info.read_text())
    if "install_s" not in earlier:
        return {}
    return {"install_s": earlier["install_s"], "install_added_bytes": earlier["install_added_bytes"],
            "install_measured": earlier.get("install_measured", earlier.get("date"))}


def measure_install() -> dict:
    """Wall time of ``pip install mkl`` into a new venv, and what it adds on disk."""
    with tempfile.TemporaryDirectory() as tmp:
        venv = Path(tmp) / "venv"
        subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
        before = du_bytes(venv)
        t0 = time.perf_counter()
        subprocess.run([str(venv / "bin" / "pip"), "install", "-q", "mkl"], check=True, capture_output=True)
        wall = time.perf_counter() - t0
        return {"install_s": wall, "install_added_bytes": du_bytes(venv) - before}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mkl-python", required=True, help="the Python of an environment with mkl installed")
    parser.add_argument("--quick", action="store_true", help="the default case once")
    parser.add_argument("--repeats", type=int, default=3, help="interleaved repeats of each case")
    parser.add_argument("--measure-install", action="store_true", help="time pip install mkl into a new venv")
    parser.add_argument("--output", default=str(HERE / "results" / "inverse.csv"))
    args = parser.parse_args(argv)
    start = machine_info()
    plain, mkl = sys.executable, args.mkl_python
    picks = {label: subprocess.run([py, "-c", PROBE], check=True, capture_output=True, text=True).stdout.strip()
             for label, py in (("plain", plain), ("mkl", mkl))}
    size = json.loads(subprocess.run([mkl, "-c", SIZE], check=True, capture_output=True, text=True).stdout)
    print(f"auto picks {picks}; mkl adds {size['bytes'] / 2**20:.0f} MiB ({', '.join(size['distributions'])})",
          flush=True)
    rows = []
    cases = [case for case in CASES if case[4] is None]  # the script's order does not matter here
    for name, pe, lc, tol, _ in cases[:1] if args.quick else cases:
        run = ["run", "--json", "--quiet", "--tol", repr(tol)] + case_args(pe, lc)
        load0 = os.getloadavg()[0]
        t = {k: [] for k in ("pp", "mp", "ps", "ms")}
        for _ in range(1 if args.quick else args.repeats):
            for label, py in (("p", plain), ("m", mkl)):
                wall, out = timed(ngcrack_command(py) + run)
                t[label + "p"].append(wall)
                t[label + "s"].append(out["assemble_s"] + out["solve_s"])
                if label == "p":
                    plain_out = out
                else:
                    mkl_out = out
        _, umf = timed(ngcrack_command(mkl) + run + ["--inverse", "umfpack"])
        row = {"case": name, "Pe": pe, "lc": "" if lc is None else lc, "tol": tol, "repeats": len(t["pp"]),
               "ndof": plain_out["ndof"]}
        for key, label in (("pp", "plain_process_s"), ("mp", "mkl_process_s"),
                           ("ps", "plain_solve_s"), ("ms", "mkl_solve_s")):
            med, lo, hi = stats(t[key])
            row.update({label: med, label + "_min": lo, label + "_max": hi})
        row.update({"speedup_process": row["plain_process_s"] / row["mkl_process_s"],
                    "speedup_solve": row["plain_solve_s"] / row["mkl_solve_s"],
                    "plain_inverse": plain_out["inverse"], "mkl_inverse": mkl_out["inverse"],
                    "mkl_umfpack_inverse": umf["inverse"],
                    "plain_J": plain_out["J_over_Je"], "mkl_J": mkl_out["J_over_Je"], "mkl_umfpack_J": umf["J_over_Je"],
                    "J_pardiso_minus_umfpack": mkl_out["J_over_Je"] - umf["J_over_Je"],
                    "J_mkl_minus_plain": mkl_out["J_over_Je"] - plain_out["J_over_Je"],
                    "newton": plain_out["newton_iterations"], "load_start": load0, "load_end": os.getloadavg()[0]})
        rows.append(row)
        print(f"{name:30s} process {row['plain_process_s']:.2f} / {row['mkl_process_s']:.2f} s "
              f"(x{row['speedup_process']:.2f}), solve {row['plain_solve_s']:.2f} / {row['mkl_solve_s']:.2f} s "
              f"(x{row['speedup_solve']:.2f}), {row['mkl_inverse']} - umfpack: "
              f"{row['J_pardiso_minus_umfpack']:.1e}", flush=True)
    info = Path(args.output).with_name(Path(args.output).stem + "_machine.json")
    extra = measure_install() if args.measure_install else _earlier_install(info)
    keys = list(dict.fromkeys(k for row in rows for k in row))
    out = write_rows(args.output, [{k: row.get(k, "") for k in keys} for row in rows])
    info.write_text(json.dumps(machine_info(load_average_start=start["load_average"],
                                            load_average_end=list(os.getloadavg()),
                                            auto_inverse=picks, mkl_python=mkl, mkl_distributions=size["distributions"],
                                            mkl_added_bytes=size["bytes"], **extra), indent=1) + "\n")
    print(f"wrote {out} and {info}" + (f"; pip install mkl: {extra['install_s']:.1f} s, "
                                       f"{extra['install_added_bytes'] / 2**20:.0f} MiB" if extra else ""))


if __name__ == "__main__":
    main()
