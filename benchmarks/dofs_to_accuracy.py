"""Degrees of freedom and time to reach 1e-4 and 1e-6 on J*/J_e: ngcrack against a paper-like mesh.

ngcrack: the element order p = 1 ... 8 on the default mesh (geometric tip refinement to
1e-3 min(h, l_ss)) and on the same mesh with the tip graded to 1e-7 min(h, l_ss)
(``tip_depth=1e-7``: 7-8 more levels, a few hundred dofs).
Paper-like: second-order displacement, first-order chemical potential
(``Discretization(order=1)``, like the paper's 8u4p elements) on a mesh graded by Netgen
toward the tip, WITHOUT geometric refinement (``tip_levels=0``), h-refined by decreasing
``tip_maxh`` and ``maxh`` together.  Both against one converged reference (order 8, deep
geometric tip refinement ``tip_depth=1e-7``, the crack-face wake layers on, ``length=80``).
For each, the first entry whose error is below the target gives its ndof and solve time;
where the paper-like family does not reach a target, the ndof is extrapolated from a
log-log fit of its last three errors (marked ``~``).  Also checks the error bar
``J_error`` (:func:`ngcrack.studies.convergence.estimate_error`) of each ngcrack entry against
the true error.  Writes benchmarks/results/dofs_to_accuracy.csv.

    OPENBLAS_NUM_THREADS=1 python benchmarks/dofs_to_accuracy.py            # Pe = 1, both faces
    OPENBLAS_NUM_THREADS=1 python benchmarks/dofs_to_accuracy.py --Pe 1 100
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

import ngcrack as nc
from ngcrack.studies.convergence import estimate_error
from results_io import write_rows  # benchmarks/ is on sys.path

REFERENCE = nc.Discretization(order=8, tip_depth=1e-7, wake="on", length=80.0)
TARGETS = (1e-4, 1e-6)
ORDERS = range(1, 9)
# (maxh, tip_maxh) of the paper-like h-family, coarse to fine
PAPER_MESHES = [(0.5, 1e-2), (0.35, 3e-3), (0.25, 1e-3), (0.18, 3e-4), (0.125, 1e-4),
                (0.09, 3e-5), (0.0625, 1e-5), (0.045, 3e-6), (0.03, 1e-6)]
FAMILIES = {"ngcrack": {}, "ngcrack-deep": {"tip_depth": 1e-7}}
"""ngcrack's p-families: the default mesh, and the tip graded to 1e-7 min(h, l_ss)."""


def _solve(problem, disc):
    return nc.solve(problem, disc, keep_solution=False, snapshot=False)


def _first_below(ndof, wall, err, target):
    for n, w, e in zip(ndof, wall, err):
        if e <= target:
            return float(n), float(w), False
    if len(err) >= 3 and all(e > 0 for e in err[-3:]):  # extrapolate err ~ C ndof^-r
        slope, icpt = np.polyfit(np.log(ndof[-3:]), np.log(err[-3:]), 1)
        if slope < 0:
            n = float(np.exp((np.log(target) - icpt) / slope))
            return n, float("nan"), True
    return float("nan"), float("nan"), True


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--Pe", type=float, nargs="+", default=[1.0])
    parser.add_argument("--faces", nargs="+", default=["immersed", "not-immersed"])
    parser.add_argument("--meshes", type=int, default=len(PAPER_MESHES),
                        help="how many of the paper-like meshes (coarse first)")
    parser.add_argument("--output", default=str(Path(__file__).parent / "results" / "dofs_to_accuracy.csv"))
    args = parser.parse_args()
    rows, summary = [], []
    for pe in args.Pe:
        for faces in args.faces:
            problem = nc.StripProblem(peclet=pe, faces=faces)
            _solve(problem, nc.Discretization(order=2))  # warm-up
            ref = _solve(problem, REFERENCE).J_over_Je
            print(f"Pe = {pe:g} {faces}: reference J*/J_e = {ref:.10f}", flush=True)
            fam = {}
            for family, mesh in FAMILIES.items():
                for p in ORDERS:
                    r = _solve(problem, nc.Discretization(order=p, **mesh))
                    err = abs(r.J_over_Je - ref)
                    bar = estimate_error(problem, r.discretization, r)[0]
                    rows.append({"Pe": pe, "faces": faces, "family": family, "order": r.discretization.order,
                                 "maxh": r.discretization.maxh, "tip_maxh": r.discretization.tip_maxh,
                                 "tip_levels": r.discretization.resolved_tip_levels(problem.smallest_length),
                                 "ndof": r.ndof, "wall_s": r.wall_s, "J_over_Je": r.J_over_Je,
                                 "error": err, "J_error": bar, "J_spread": r.J_spread})
                    print(f"  {family} p={r.discretization.order} ndof={r.ndof:7d} {r.wall_s:6.2f}s "
                          f"err={err:.1e} bar={bar:.1e}", flush=True)
                fam[family] = [row for row in rows if row["family"] == family and row["Pe"] == pe
                               and row["faces"] == faces]
            for maxh, tip_maxh in PAPER_MESHES[:args.meshes]:
                r = _solve(problem, nc.Discretization(order=1, tip_levels=0, maxh=maxh, tip_maxh=tip_maxh))
                err = abs(r.J_over_Je - ref)
                rows.append({"Pe": pe, "faces": faces, "family": "paper-like", "order": 1, "maxh": maxh,
                             "tip_maxh": tip_maxh, "tip_levels": 0, "ndof": r.ndof, "wall_s": r.wall_s,
                             "J_over_Je": r.J_over_Je, "error": err, "J_error": float("nan"),
                             "J_spread": r.J_spread})
                print(f"  paper-like maxh={maxh} tip_maxh={tip_maxh:g} ndof={r.ndof:7d} "
                      f"{r.wall_s:6.2f}s err={err:.1e}", flush=True)
            fam["paper-like"] = [row for row in rows if row["family"] == "paper-like" and row["Pe"] == pe
                               and row["faces"] == faces]
            for target in TARGETS:
                got = {}
                for name, fr in fam.items():
                    got[name] = _first_below(np.array([x["ndof"] for x in fr], dtype=float),
                                             np.array([x["wall_s"] for x in fr], dtype=float),
                                             np.array([x["error"] for x in fr], dtype=float), target)
                summary.append((pe, faces, target, got))
    write_rows(args.output, rows)
    print("\ncells: ndof (solve s) of the first entry with |J*/J_e - reference| <= target; "
          "~: extrapolated (log-log, last three entries)")
    print("| Pe | faces | target | ngcrack default mesh | ngcrack, tip to 1e-7 | paper-like | "
          "dof ratio (paper-like / ngcrack, tip 1e-7) |")
    print("|---|---|---|---|---|---|---|")
    cell = lambda n, w, x: (f"~{n:.3g}" if x else f"{n:.0f} ({w:.2f})")  # noqa: E731
    for pe, faces, target, got in summary:
        (n1, w1, x1), (n3, w3, x3), (n2, w2, x2) = got["ngcrack"], got["ngcrack-deep"], got["paper-like"]
        print(f"| {pe:g} | {faces} | {target:.0e} | {cell(n1, w1, x1)} | {cell(n3, w3, x3)} | "
              f"{cell(n2, w2, x2)} | {'~' if x3 or x2 else ''}{n2 / n3:.3g} |")
    print("\nerror bar J_error (ngcrack.studies.convergence.estimate_error) against the true error:")
    for row in rows:
        if row["family"] != "paper-like":
            ok = "ok" if row["error"] <= row["J_error"] else "UNDER"
            print(f"  Pe={row['Pe']:g} {row['faces']:12s} {row['family']:12s} p={row['order']} "
                  f"true={row['error']:.1e} bar={row['J_error']:.1e} {ok}")


if __name__ == "__main__":
    main()
