"""Gamma_ss with the finite-strain gel against the linear theory, and what it costs.

    python benchmarks/gel_toughness.py            # both parts
    python benchmarks/gel_toughness.py small      # eps = 1e-4, 1e-3, 1e-2 at orders 2, 3, 4
    python benchmarks/gel_toughness.py example    # examples/pure_shear_gel.csv at orders 2, 3

``small``: one row at Pe = 1.52 (examples/gel_finite.toml, 1 um/s) per strain and order:
the gel's Lambda and Gamma_ss, the linear theory's, the ratio - 1 with its error bar, and
(ratio - 1)/eps (the O(eps) difference: J_e's -eps and Lambda's).  ``example``: the guide's
three rows, strains 0.10, 0.12, 0.15 with strain errors, each order's Gamma_ss and bars, the
number of strip solves and their CPU time.  Writes results/gel_toughness_small.csv,
results/gel_toughness_example.csv and a _machine.json beside each.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from ngcrack.cli.toughness import read_measurements
from ngcrack.studies.gel_theory import GelTheory, gel_toughness
from ngcrack.studies.toughness import Measurement
from ngcrack.studies.units import Experiment, load_material

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
from results_io import machine_info, write_rows  # noqa: E402

MATERIAL = ROOT / "examples" / "gel_finite.toml"
DATA = ROOT / "examples" / "pure_shear_gel.csv"


def _write(name: str, rows: list[dict], load_start) -> None:
    out = write_rows(HERE / "results" / f"{name}.csv", rows)
    info = machine_info(load_average_start=list(load_start), load_average_end=list(os.getloadavg()))
    (out.parent / f"{name}_machine.json").write_text(json.dumps(info, indent=1) + "\n")
    print(f"wrote {out}")


def small(experiment: Experiment) -> None:
    load_start, rows = os.getloadavg(), []
    for order in (2, 3, 4):
        for eps in (1e-4, 1e-3, 1e-2):
            theory = GelTheory(experiment.material.law, order=order)
            wall = time.perf_counter()
            (r,) = gel_toughness(experiment, [Measurement(crack_speed=1e-6, applied_strain=eps)], theory)
            row = {"order": order, "strain": eps, "Pe": r["peclet"], "Lambda": r["Lambda"],
                   "Lambda_linear": r["Lambda_linear"], "toughness": r["toughness"],
                   "toughness_error": r["toughness_error"], "toughness_linear": r["toughness_linear"],
                   "toughness_linear_error": r["toughness_linear_error"], "ratio_minus_1": r["toughness_ratio"] - 1,
                   "ratio_error": r["toughness_ratio_error"],
                   "ratio_minus_1_over_eps": (r["toughness_ratio"] - 1) / eps,
                   "within_bar": abs(r["toughness_ratio"] - 1) <= r["toughness_ratio_error"],
                   "solves": theory.solves, "cpu_s": theory.cpu_s, "wall_s": time.perf_counter() - wall}
            rows.append(row)
            print(f"order {order} eps {eps:g}: ratio - 1 = {row['ratio_minus_1']:+.3e} +- {row['ratio_error']:.2e} "
                  f"({row['ratio_minus_1_over_eps']:+.3f} eps), cpu {theory.cpu_s:.1f} s", flush=True)
    _write("gel_toughness_small", rows, load_start)


def example(experiment: Experiment) -> None:
    load_start, rows = os.getloadavg(), []
    _, data = read_measurements(DATA)
    for order in (2, 3):
        theory = GelTheory(experiment.material.law, order=order)
        wall = time.perf_counter()
        out = gel_toughness(experiment, [m for _, m in data], theory)
        wall = time.perf_counter() - wall
        for r in out:
            rows.append({"order": order, "crack_speed": r["crack_speed"], "strain": r["applied_strain"],
                         "Pe": r["peclet"], "Lambda": r["Lambda"], "J_e": r["J_e"], "toughness": r["toughness"],
                         "toughness_error": r["toughness_error"], "toughness_error_table": r["toughness_error_table"],
                         "toughness_linear": r["toughness_linear"], "toughness_ratio": r["toughness_ratio"],
                         "toughness_ratio_error": r["toughness_ratio_error"], "solves_of_run": theory.solves,
                         "cpu_s_of_run": theory.cpu_s, "wall_s_of_run": wall})
        print(f"order {order}: " + ", ".join(f"{r['toughness']:.5g} +- {r['toughness_error']:.2g}" for r in out)
              + f" J/m^2; {theory.solves} solves, {theory.cpu_s:.1f} s cpu, {wall:.1f} s wall", flush=True)
    _write("gel_toughness_example", rows, load_start)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("part", nargs="?", choices=("small", "example", "all"), default="all")
    args = parser.parse_args()
    experiment = Experiment(*load_material(MATERIAL))
    if args.part in ("small", "all"):
        small(experiment)
    if args.part in ("example", "all"):
        example(experiment)


if __name__ == "__main__":
    main()
