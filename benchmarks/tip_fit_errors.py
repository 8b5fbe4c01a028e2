"""Do the error bars of the crack-tip parameters contain the error?  Coverage over Pe and faces.

For each face case and Peclet number: one solve at the default discretisation and one
reference solve (order 7, the tip graded 100x deeper: tip_depth 1e-5), both fitted by
:func:`ngcrack.analysis.tipfields.fit_tip_parameters` (windows chosen from each mesh).  For every
parameter resolved in both, the default's error bar covers the reference when
|default - reference| <= error bar.  Writes benchmarks/results/tip_fit_errors.csv (one
row per face case, Pe and parameter; NaN where unresolved) and prints the coverage.

    OPENBLAS_NUM_THREADS=1 python benchmarks/tip_fit_errors.py
    OPENBLAS_NUM_THREADS=1 python benchmarks/tip_fit_errors.py --pe 10 1e5 --faces immersed
    OPENBLAS_NUM_THREADS=1 python benchmarks/tip_fit_errors.py --tier fine   # order 7 vs order 8

``--tier fine`` tests order 7 graded to tip_depth 1e-5 against order 8 graded to 1e-6
(results/tip_fit_errors_fine.csv), for the fast cracks where the default leaves T unresolved.
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import ngcrack as nc
from ngcrack.analysis import tipfields as tf

PECLET = [1e-3, 1e-2, 1e-1, 1.0, 10.0, 1e2, 1e3, 1e4, 1e5, 1e7]
TIERS = {  # tested discretisation, reference, default Pe values, output file
    "default": ({}, {"order": 7, "tip_depth": 1e-5}, PECLET, "tip_fit_errors.csv"),
    "fine": ({"order": 7, "tip_depth": 1e-5}, {"order": 8, "tip_depth": 1e-6},
             [1e3, 1e4, 1e5, 1e6, 1e7], "tip_fit_errors_fine.csv"),
}


def parameters(tip) -> dict:
    """name -> (value, error, resolved) of every fitted parameter, K_I from J* included."""
    out = {"KI": (tip.KI, tip.KI_error, math.isfinite(tip.KI_error))}
    for name, fit in tip.fits().items():
        out[name] = (fit.fitted, fit.error, fit.resolved)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tier", choices=list(TIERS), default="default",
                        help="default: the default discretisation against order 7 graded to 1e-5 L; "
                             "fine: that one against order 8 graded to 1e-6 L, for the fast cracks")
    parser.add_argument("--pe", type=float, nargs="+", default=None)
    parser.add_argument("--faces", nargs="+", default=["immersed", "not-immersed"])
    parser.add_argument("--output", default=None)
    args = parser.parse_args()
    tested, reference, peclet, name = TIERS[args.tier]
    args.pe = args.pe or peclet
    args.output = args.output or str(Path(__file__).parent / "results" / name)
    import ngsolve

    ngsolve.ngsglobals.msg_level = 0
    rows = []
    t0 = time.perf_counter()
    for faces in args.faces:
        for pe in args.pe:
            problem = nc.StripProblem(peclet=pe, faces=faces)
            fitted = {}
            for label, disc in (("default", nc.Discretization(**tested)),
                                ("reference", nc.Discretization(**reference))):
                result = nc.solve(problem, disc, snapshot=False)
                fitted[label] = parameters(tf.fit_tip_parameters(result))
            for name, (value, error, ok) in fitted["default"].items():
                ref, ref_error, ref_ok = fitted["reference"][name]
                diff = value - ref
                row = {"faces": faces, "Pe": pe, "parameter": name,
                       "value": value if ok else math.nan, "error": error if ok else math.nan,
                       "resolved": int(ok), "fitted": value,
                       "reference": ref if ref_ok else math.nan,
                       "reference_error": ref_error if ref_ok else math.nan,
                       "reference_resolved": int(ref_ok),
                       "difference": diff if ok and ref_ok else math.nan,
                       "covered": (int(abs(diff) <= error) if ok and ref_ok else "")}
                rows.append(row)
                print(f"{faces:12s} Pe={pe:7.0e} {name:10s} "
                      + (f"{value:+.5f} +- {error:.1e}" if ok else f"unresolved ({value:+.4g})")
                      + "  ref " + (f"{ref:+.5f} +- {ref_error:.1e}" if ref_ok else "unresolved")
                      + (f"  |diff| {abs(diff):.1e} {'covered' if abs(diff) <= error else 'NOT COVERED'}"
                         if ok and ref_ok else ""), flush=True)
    Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    with open(args.output, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    counted = [r for r in rows if r["covered"] != ""]
    covered = sum(r["covered"] for r in counted)
    print(f"coverage: {covered}/{len(counted)} = {covered / max(len(counted), 1):.1%} of the cases resolved "
          f"in both; unresolved (null + flag) at the default: {sum(1 - r['resolved'] for r in rows)} of "
          f"{len(rows)}; {time.perf_counter() - t0:.0f} s")
    for name in dict.fromkeys(r["parameter"] for r in rows):
        sub = [r for r in counted if r["parameter"] == name]
        print(f"  {name:10s} {sum(r['covered'] for r in sub)}/{len(sub)} covered, "
              f"{sum(1 - r['resolved'] for r in rows if r['parameter'] == name)} unresolved")


if __name__ == "__main__":
    main()
