"""What the figures leave out, measured: the profile cut of Figs. 4 and 5 and the fit
residual above which Fig. 3 counts a crack-tip parameter as unresolved (old result files).

For each face case and Peclet number, one strip solve at the default discretisation
(no cohesive zone) with the crack-tip fits.  Columns: the innermost tip element size h_in
(``ngcrack.plotting.figures.innermost_element``), sigma22 sqrt(2 pi x1)/K_I (K_I from J*, (4.9))
at x1 = f h_in for f = 0.1, 0.3, 1, 3 (1 where the mesh resolves the singular field), and
the relative residuals of the fits of K_I (opening), T, kappa or mu_tip.
Writes benchmarks/archive/results/figure_cuts.csv and prints it.

    OPENBLAS_NUM_THREADS=1 python benchmarks/archive/figure_cuts.py
    OPENBLAS_NUM_THREADS=1 python benchmarks/archive/figure_cuts.py --pe 1 1e3 --faces immersed
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

import ngcrack as nc
from ngcrack.analysis.tipfields import tip_fields
from ngcrack.physics import asymptotics as asy
from ngcrack.plotting.figures import innermost_element
from ngcrack.studies.grid import log_range

sys.path.insert(0, str(Path(__file__).parent.parent))  # benchmarks/results_io.py
from results_io import write_rows

FACTORS = (0.1, 0.3, 1.0, 3.0)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pe", type=float, nargs="+", default=log_range(1e-3, 1e6, 2),
                        help="Peclet numbers (default: those of Fig. 3, 2 per decade over 1e-3 ... 1e6)")
    parser.add_argument("--faces", nargs="+", default=["immersed", "not-immersed"])
    parser.add_argument("--output", default=str(Path(__file__).parent / "results" / "figure_cuts.csv"))
    args = parser.parse_args()
    rows = []
    for faces in args.faces:
        for pe in args.pe:
            problem = nc.StripProblem(peclet=pe, faces=faces)
            result = nc.solve(problem, nc.Discretization(), snapshot=False)
            h_in = innermost_element(result)
            pr = result.profiles
            ahead = pr.x1 > 0
            x, s22 = pr.x1[ahead], pr.sigma22[ahead]
            K = math.sqrt(4 * result.J_over_Je * asy.e_tilde(problem.poisson_ratio))
            row = {"faces": faces, "Pe": pe, "h_in": h_in}
            for f in FACTORS:
                ratio = np.exp(np.interp(math.log(f * h_in), np.log(x), np.log(s22 * np.sqrt(2 * math.pi * x) / K)))
                row[f"sigma22_ratio_at_{f:g}h_in"] = float(ratio)
            s = tip_fields(result).parameters.summary()
            row.update({"KI_opening_residual": s["KI_opening_residual"], "T_residual": s["T_residual"],
                        "kappa_residual": s["kappa_residual"], "mu_tip_residual": s["mu_tip_residual"]})
            rows.append(row)
            print("  ".join(f"{k}={v:.3g}" if isinstance(v, float) else f"{k}={v}" for k, v in row.items()
                            if v is not None), flush=True)
    print(f"wrote {write_rows(args.output, rows)}")


if __name__ == "__main__":
    main()
