"""The strip length as part of the discretisation error (a = 10 max(h, l_ss) is not enough).

J*/J_e against the half-length a = L max(h, l_ss) for L = 10 ... 320 at Pe = 1e-2, 1
and 1e2, both face cases, plane stress, default order and mesh.  The reference is the
longest strip.  The stretched far field keeps the cost nearly independent of L.

    OPENBLAS_NUM_THREADS=1 python benchmarks/archive/domain_length.py
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import ngcrack as nc

LENGTHS = [10.0, 20.0, 40.0, 80.0, 160.0, 320.0]


def main():
    print("| faces | Pe | " + " | ".join(f"L = {L:g}" for L in LENGTHS) + " |")
    print("|---|---|" + "---|" * len(LENGTHS))
    for faces in ("immersed", "not-immersed"):
        for pe in (1e-2, 1.0, 1e2):
            values, ndofs = [], []
            for L in LENGTHS:
                r = nc.solve(nc.StripProblem(peclet=pe, faces=faces), nc.Discretization(length=L),
                             snapshot=False, keep_solution=False)
                values.append(r.J_over_Je)
                ndofs.append(r.ndof)
            ref = values[-1]
            cells = [f"{abs(v - ref):.1e} ({n})" for v, n in zip(values[:-1], ndofs[:-1])]
            print(f"| {faces} | {pe:g} | " + " | ".join(cells) + f" | {ref:.7f} ({ndofs[-1]}) |",
                  flush=True)
    print("\ncells: |J*/J_e(L) - J*/J_e(320)| (ndof); last column: the L = 320 value")


if __name__ == "__main__":
    main()
