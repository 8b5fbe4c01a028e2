"""The fixed set: J*/J_e of a few cases at fixed discretisations, recorded before a restructuring.

A restructuring of the code (one assembly for every model, a new layout) must not change a single
number: ``tests/test_fixed_set.py`` solves each case again and asks for the recorded J*/J_e
(and, with a zone, J*_tip) to roundoff (1e-11 relative, tests/test_fixed_set.py).  The cases cover
every model and branch of the
assembly: the strip and the crack-tip model, both faces, both conditions, without a zone and with
a permeable (nonlinear) and an impermeable (linear) cohesive zone; each at a small discretisation
written out in full, so that a later change of the defaults does not move them.

    OPENBLAS_NUM_THREADS=1 python benchmarks/fixed_set.py            # print the values now
    OPENBLAS_NUM_THREADS=1 python benchmarks/fixed_set.py --write    # record them (tests/data/fixed_set.json)

Record only when the physics or the discretisation changed on purpose, and say why in the commit.
"""

from __future__ import annotations

import argparse
import json
import subprocess
from pathlib import Path

import ngcrack as nc

TARGET = Path(__file__).resolve().parent.parent / "tests" / "data" / "fixed_set.json"

STRIP_DISC = dict(order=3, maxh=0.5, tip_maxh=0.05, tip_levels=8, tip_factor=0.3, length=40.0)
TIP_DISC = dict(order=3, radius=200.0, ring_ratio=2.0, size_ratio=0.5, tip_levels=8, tip_factor=0.2)

CASES = [
    ("strip", dict(peclet=10.0, faces="immersed", condition="stress"), STRIP_DISC),
    ("strip", dict(peclet=10.0, faces="not-immersed", condition="stress"), STRIP_DISC),
    ("strip", dict(peclet=10.0, faces="immersed", condition="strain"), STRIP_DISC),
    ("strip", dict(peclet=10.0, faces="not-immersed", condition="strain"), STRIP_DISC),
    ("strip", dict(peclet=0.1, faces="not-immersed", condition="stress", poisson_ratio=0.45), STRIP_DISC),
    ("strip", dict(peclet=1e3, faces="immersed", cohesive_length=1e-4), STRIP_DISC),
    ("strip", dict(peclet=1e3, faces="not-immersed", cohesive_length=1e-4), STRIP_DISC),
    ("tip", dict(faces="immersed", condition="stress"), TIP_DISC),
    ("tip", dict(faces="immersed", condition="strain"), TIP_DISC),
    ("tip", dict(faces="immersed", condition="stress", lc_over_lss=1.0), TIP_DISC),
]


def case_id(model: str, problem: dict) -> str:
    return model + ":" + ",".join(f"{k}={v}" for k, v in sorted(problem.items()))


def solve_case(model: str, problem: dict, disc: dict):
    if model == "strip":
        return nc.solve(nc.StripProblem(**problem), nc.Discretization(**disc), keep_solution=False, snapshot=False)
    return nc.solve(nc.TipProblem(**problem), nc.TipDiscretization(**disc), keep_solution=False, snapshot=False)


def values(result) -> dict:
    out = {"J_over_Je": result.J_over_Je, "J_domain_over_Je": result.J_domain_over_Je, "ndof": result.ndof}
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--write", action="store_true", help=f"record the values in {TARGET}")
    args = parser.parse_args(argv)
    rows = []
    for model, problem, disc in CASES:
        result = solve_case(model, problem, disc)
        row = {"id": case_id(model, problem), "model": model, "problem": problem, "discretization": disc,
               **values(result)}
        rows.append(row)
        print(f"{row['id']:<75} J/Je = {row['J_over_Je']:.15g}  ndof = {row['ndof']}")
    if args.write:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                                cwd=TARGET.parent).stdout.strip()
        TARGET.write_text(json.dumps({"recorded_at_commit": commit, "cases": rows}, indent=1) + "\n")
        print(f"wrote {TARGET}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
