"""Does 1 - f of the 3D sheet follow (t/l_ss)^(-1/2) at large t/l_ss (docs/guide/sheet.md, the
extrapolation of benchmarks/sheet_applied.py)?  From the map's points (benchmarks/results/sheet_map.csv,
no new solves): the local exponent -d ln(1 - f)/d ln(t/l_ss) between neighbouring t/l_ss (the
thickness fixed where the map has it, else the nearest), and the least-squares exponent over
t/l_ss >= 30 for each face case.  Writes benchmarks/results/sheet_large_law.csv.

    python benchmarks/sheet_large_law.py
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from results_io import write_rows  # benchmarks/ is on sys.path

RESULTS = Path(__file__).parent / "results"
FROM = 30.0


def main():
    with open(RESULTS / "sheet_map.csv") as fh:
        rows = [r for r in csv.DictReader(fh) if r["status"] == "ok" and r["f_mean"] not in ("", "nan")]
    out = []
    for faces in ("immersed", "not-immersed"):
        mine = sorted((r for r in rows if r["faces"] == faces and float(r["t_over_lss"]) >= 10),
                      key=lambda r: (float(r["t_over_lss"]), -float(r["thickness"])))
        by_x: dict[float, list[dict]] = {}
        for r in mine:
            by_x.setdefault(float(r["t_over_lss"]), []).append(r)
        xs = sorted(by_x)
        for a, b in zip(xs, xs[1:]):
            for ra in by_x[a]:
                rb = min(by_x[b], key=lambda r: abs(math.log(float(r["thickness"]) / float(ra["thickness"]))))
                ga, gb = 1 - float(ra["f_mean"]), 1 - float(rb["f_mean"])
                out.append({"faces": faces, "kind": "local", "t_over_lss_a": a, "t_over_lss_b": b,
                            "thickness_a": float(ra["thickness"]), "thickness_b": float(rb["thickness"]),
                            "one_minus_f_a": ga, "one_minus_f_b": gb,
                            "exponent": -math.log(gb / ga) / math.log(b / a), "points": 2})
        big = [r for r in mine if float(r["t_over_lss"]) >= FROM]
        x = np.log([float(r["t_over_lss"]) for r in big])
        y = np.log([1 - float(r["f_mean"]) for r in big])
        if len(big) >= 3:
            A = np.vstack([np.ones_like(x), x]).T
            coef, res, *_ = np.linalg.lstsq(A, y, rcond=None)
            resid = y - A @ coef
            se = math.sqrt(float(resid @ resid) / (len(big) - 2) / float(((x - x.mean()) ** 2).sum()))
            out.append({"faces": faces, "kind": f"fit t/l_ss >= {FROM:g}", "t_over_lss_a": math.exp(x.min()),
                        "t_over_lss_b": math.exp(x.max()), "exponent": -float(coef[1]), "exponent_se": se,
                        "A": math.exp(float(coef[0])), "points": len(big)})
    write_rows(RESULTS / "sheet_large_law.csv", out)
    for row in out:
        print(row)


if __name__ == "__main__":
    main()
