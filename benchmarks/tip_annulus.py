"""Crack-tip fits versus the annulus and the element order (the choice of TIP_ANNULUS).

For each face case, Peclet number and element order, one strip solve; then K_I from
the opening, T, kappa / mu_tip and c1 fitted over annuli [a, b] L, L = min(h, l_ss).
Writes benchmarks/results/tip_annulus.csv and prints a table.

    OPENBLAS_NUM_THREADS=1 python benchmarks/tip_annulus.py
    OPENBLAS_NUM_THREADS=1 python benchmarks/tip_annulus.py --pe 10 --orders 5 7
"""

from __future__ import annotations

import argparse
import csv
import os
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import ngcrack as nc
from ngcrack.analysis import tipfields as tf

ANNULI = [(1e-3, 1e-2), (3e-3, 3e-2), (1e-2, 1e-1), (3e-2, 3e-1), (1e-2, 3e-1)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pe", type=float, nargs="+", default=[1e-2, 1.0, 10.0, 1e3, 1e5])
    parser.add_argument("--orders", type=int, nargs="+", default=[5, 7])
    parser.add_argument("--faces", nargs="+", default=["immersed", "not-immersed"])
    parser.add_argument("--output", default=str(Path(__file__).parent / "results" / "tip_annulus.csv"))
    args = parser.parse_args()
    rows = []
    for faces in args.faces:
        for pe in args.pe:
            for order in args.orders:
                problem = nc.StripProblem(peclet=pe, faces=faces)
                result = nc.solve(problem, nc.Discretization(order=order), snapshot=False)
                L = min(1.0, problem.diffusion_length)
                for a, b in ANNULI:
                    tip = tf.fit_tip_parameters(result, annulus=(a * L, b * L))
                    mu = tip.kappa if tip.kappa is not None else tip.mu_tip
                    row = {"faces": faces, "Pe": pe, "order": order, "a": a, "b": b,
                           "KI_J": tip.KI, "KI_open_rel": tip.KI_opening.value / tip.KI - 1,
                           "open_res": tip.KI_opening.residual, "T": tip.T.value,
                           "T_res": tip.T.residual, "mu_param": mu.value, "mu_res": mu.residual,
                           "c1": tip.c1.value, "c1_4_8": tip.c1_from_4_8}
                    rows.append(row)
                    print(f"{faces:12s} Pe={pe:7.0e} p={order} [{a:.0e},{b:.0e}]L "
                          f"K_J={tip.KI:.5f} Kopen/K_J-1={row['KI_open_rel']:+.1e} ({row['open_res']:.0e}) "
                          f"T={row['T']:+.4f} ({row['T_res']:.0e}) "
                          f"{'kappa' if tip.kappa is not None else 'mu_tip'}={mu.value:+.4f} ({mu.residual:.0e}) "
                          f"c1={row['c1']:+.4f} (4.8) {row['c1_4_8']:+.4f}", flush=True)
    Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    with open(args.output, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


if __name__ == "__main__":
    main()
