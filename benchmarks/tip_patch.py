"""The zone's J*_tip against the shape of the elements the tip refinement starts from.

Below Pe = 1 the strip ends lie 40 l_ss from the tip, so the Netgen mesh changes with Pe, and with it
the patch of elements at the tip that ``Mesh.RefineHP`` copies at every level.  This solves the
impermeable zone (not-immersed faces, l_c/h = 1e-5, plane stress) at order 4 for Pe in [0.15, 0.7]
with the default tip size 0.05 h, with 0.04 h and 0.06 h, and with strip lengths 60 and 80, each
without the circle around the tip that the mesh now follows (``Discretization.tip_patch = "off"``, as
before it) and with it (0.1 h, the default for a zone below Pe = 1), against a reference at order 6
(wake layers on, length 80, with the circle), and writes J*_tip and the domain J* of each
(``benchmarks/results/tip_patch.csv``): docs/notes/accuracy.md, "Accuracy asked for".

    OPENBLAS_NUM_THREADS=1 python benchmarks/tip_patch.py
"""

from __future__ import annotations

import itertools
import json
import os
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import ngcrack as nc
from results_io import machine_info, write_rows  # benchmarks/ is on sys.path

HERE = Path(__file__).parent
OUTPUT = HERE / "results" / "tip_patch.csv"
PECLET = (0.15, 0.2, 0.3, 0.5, 0.7)
VARIANTS = {"default": {}, "tip_maxh 0.04": {"tip_maxh": 0.04}, "tip_maxh 0.06": {"tip_maxh": 0.06},
            "length 60": {"length": 60.0}, "length 80": {"length": 80.0}}
PATCHES = ("off", 0.1)
ORDER = 4
REFERENCE = dict(order=6, wake="on", length=80.0)


def main() -> None:
    rows = []
    for pe in PECLET:
        problem = nc.StripProblem(peclet=pe, faces="not-immersed", zone="impermeable", cohesive_length=1e-5)
        ref = nc.solve(problem, nc.Discretization(**REFERENCE), snapshot=False, keep_solution=False)
        for (name, knobs), patch in itertools.product(VARIANTS.items(), PATCHES):
            disc = nc.Discretization(order=ORDER, tip_patch=patch, **knobs)
            r = nc.solve(problem, disc, snapshot=False, keep_solution=False)
            rows.append({"Pe": pe, "variant": name, "tip_patch": "none" if patch == "off" else patch, "order": ORDER,
                         "ndof": r.ndof, "J_tip": r.J_over_Je,
                         "J_domain": r.J_domain_over_Je, "J_reference": ref.J_over_Je,
                         "J_domain_reference": ref.J_domain_over_Je,
                         "J_tip_error": abs(r.J_over_Je - ref.J_over_Je),
                         "J_domain_error": abs(r.J_domain_over_Je - ref.J_over_Je)})
            print(f"Pe={pe:g} {name}, tip_patch {patch}: J_tip error {rows[-1]['J_tip_error']:.1e}, domain "
                  f"{rows[-1]['J_domain_error']:.1e}", flush=True)
    write_rows(OUTPUT, rows)
    (OUTPUT.parent / (OUTPUT.stem + "_machine.json")).write_text(json.dumps(machine_info(), indent=1) + "\n")


if __name__ == "__main__":
    main()
