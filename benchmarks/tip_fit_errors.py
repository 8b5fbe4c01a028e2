"""Do the error bars of the crack-tip fits contain the error?  Coverage over Pe and faces.

For each face case and Peclet number: one solve at the default discretisation and one
reference solve (order 7, the tip graded 100x deeper: tip_depth 1e-5), both fitted by
:func:`ngcrack.tipfields.fit_tip_parameters` (windows chosen from each mesh).  For every
parameter resolved in both, the default's error bar covers the reference when
|default - reference| <= error bar.  Writes benchmarks/results/tip_fit_errors.csv (one
row per face case, Pe and parameter; NaN where unresolved) and prints the coverage.

    OPENBLAS_NUM_THREADS=1 python benchmarks/tip_fit_errors.py
    OPENBLAS_NUM_THREADS=1 python benchmarks/tip_fit_errors.py --pe 10 1e5 --faces immersed
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import ngcrack as nc  # noqa: E402
from ngcrack import tipfields as tf  # noqa: E402

PECLET = [1e-3, 1e-2, 1e-1, 1.0, 10.0, 1e2, 1e3, 1e4, 1e5, 1e7]
REFERENCE = {"order": 7, "tip_depth": 1e-5}


def parameters(tip) -> dict:
    """name -> (value, error, resolved) of every fitted parameter, K_I from J* included."""
    out = {"KI": (tip.KI, tip.KI_error, math.isfinite(tip.KI_error))}
    for name, fit in tip.fits().items():
        out[name] = (fit.fitted, fit.error, fit.resolved)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pe", type=float, nargs="+", default=PECLET)
    parser.add_argument("--faces", nargs="+", default=["immersed", "not-immersed"])
    parser.add_argument("--output", default=str(Path(__file__).parent / "results" / "tip_fit_errors.csv"))
    args = parser.parse_args()
    import ngsolve

    ngsolve.ngsglobals.msg_level = 0
    rows = []
    t0 = time.perf_counter()
    for faces in args.faces:
        for pe in args.pe:
            problem = nc.StripProblem(peclet=pe, faces=faces)
            fitted = {}
            for label, disc in (("default", nc.Discretization()),
                                ("reference", nc.Discretization(**REFERENCE))):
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
