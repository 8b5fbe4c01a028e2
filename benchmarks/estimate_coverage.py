"""Do the error bars cover the error at every order?  J_error and the crack-tip parameters' bars
in an order study against a converged reference solve.

For one problem (default Pe = 100, not-immersed faces) and p = 1 ... 8 of ``Discretization()``:
the solve at order p, the richer solve of :func:`ngcrack.studies.convergence.richer_discretization`
(order p + 2, 8 more tip levels, the wake layers), ``J_error = 3 |J*(richer) - J*(p)|`` and the
crack-tip fits of order p with the discretisation part from that richer solve
(:func:`ngcrack.analysis.tipfits.fit_tip_parameters` with ``richer``); the reference is order 8 with
the tip graded to 1e-7 and the wake layers on.  Writes benchmarks/results/estimate_coverage.csv
(one row per order and quantity: value, bar, true error, bar / true error) and prints it.

    OPENBLAS_NUM_THREADS=1 python benchmarks/estimate_coverage.py
    OPENBLAS_NUM_THREADS=1 python benchmarks/estimate_coverage.py --pe 10 --faces immersed --orders 2 3 5
"""

from __future__ import annotations

import argparse
import csv
import math
import os
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import ngcrack as nc
from ngcrack.analysis import tipfits as tfit
from ngcrack.studies.convergence import ESTIMATE_SAFETY, richer_discretization

REFERENCE = {"order": 8, "tip_depth": 1e-7, "wake": "on"}
"""The converged reference solve (48k dofs at Pe = 100)."""


def study(pe: float, faces: str, orders) -> list[dict]:
    """The rows of the study (see the module docstring)."""
    problem = nc.StripProblem(peclet=pe, faces=faces)
    ref = nc.solve(problem, nc.Discretization(**REFERENCE), snapshot=False)
    ref_tip = tfit.fit_tip_parameters(ref)
    rows = []
    for p in orders:
        disc = nc.Discretization(order=p)
        result = nc.solve(problem, disc, snapshot=False)
        richer = nc.solve(problem, richer_discretization(problem, disc), snapshot=False)
        tip = tfit.fit_tip_parameters(result, richer=richer)
        quantities = {"J_over_Je": (result.J_over_Je, ESTIMATE_SAFETY * abs(richer.J_over_Je - result.J_over_Je),
                                    True, ref.J_over_Je),
                      "KI": (tip.KI, tip.KI_error, math.isfinite(tip.KI_error), ref_tip.KI)}
        for name, fit in tip.fits().items():
            quantities[name] = (fit.fitted, fit.error, fit.resolved, ref_tip.fits()[name].fitted)
        for name, (value, bar, resolved, exact) in quantities.items():
            error = abs(value - exact)
            rows.append({"Pe": pe, "faces": faces, "order": p, "ndof": result.ndof, "quantity": name,
                         "value": value, "bar": bar, "resolved": int(resolved), "reference": exact,
                         "true_error": error, "bar_over_error": bar / error if error > 0 else math.inf,
                         "covered": int(error <= bar)})
            print(f"p={p} {name:10s} {value:+.7f} bar {bar:.2e} true {error:.2e} ratio "
                  f"{bar / error if error > 0 else math.inf:6.2f} {'resolved' if resolved else 'unresolved'}",
                  flush=True)
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pe", type=float, default=100.0)
    parser.add_argument("--faces", default="not-immersed")
    parser.add_argument("--orders", type=int, nargs="+", default=list(range(1, 9)))
    parser.add_argument("--output", default=str(Path(__file__).parent / "results" / "estimate_coverage.csv"))
    args = parser.parse_args()
    import ngsolve

    ngsolve.ngsglobals.msg_level = 0
    rows = study(args.pe, args.faces, args.orders)
    with open(args.output, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
