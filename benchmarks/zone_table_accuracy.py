"""Accuracy of the shipped zone tables: interpolated Lambda and tip opening against direct solves.

    OPENBLAS_NUM_THREADS=1 python benchmarks/zone_table_accuracy.py --faces immersed [--every 8]
        [--table FILE.npz] [--store FILE.h5] [--output benchmarks/results/zone_table_immersed.csv]

Off-grid points: the centres of the table's cells, the midpoints in log10 of every axis at
once (in each direction the farthest a point can be from the nodes), every ``--every``-th
cell in a fixed order (immersed: 10 x 8 x 6 = 480 cells; not immersed: 20 x 16 = 320), and
the midpoints of the cell edges along each axis alone at the cell centres' other
coordinates on the table's nodes.  Each is solved with the default discretisation through
the sweep engine (resumable store) and compared with the table: |table/solve - 1| for
Lambda = J*_tip/J_e and g = delta_f/(h eps_inf).  Prints the largest and median error
overall and by l_c/l_ss decade, writes one CSV row per point.
"""

from __future__ import annotations

import argparse
import csv
import itertools
from pathlib import Path

import numpy as np

import ngcrack as nc
from ngcrack.io.tables import ZONE_STRAIN, ZoneTable, zone_table


def offgrid_points(table: ZoneTable, every: int) -> list[dict]:
    """Cell centres (every ``every``-th) and, per axis, edge midpoints at nodes of the others."""
    logs = {name: np.log10(a) for name, a in table.axes.items()}
    mids = {name: 10 ** (0.5 * (v[1:] + v[:-1])) for name, v in logs.items()}
    names = list(table.axes)
    points = []
    cells = list(itertools.product(*(range(len(mids[n])) for n in names)))
    for k, cell in enumerate(cells):
        if k % every:
            continue
        points.append({"kind": "centre", **{n: float(f"{mids[n][i]:.12g}") for n, i in zip(names, cell)}})
        # the same cell's edge midpoints along one axis, the other coordinates on nodes
        for axis in names:
            p = {"kind": f"edge-{axis}"}
            for n, i in zip(names, cell):
                p[n] = float(f"{mids[n][i]:.12g}") if n == axis else float(table.axes[n][i])
            points.append(p)
    return points


def main(argv=None):
    parser = argparse.ArgumentParser()
    parser.add_argument("--faces", default="immersed", choices=["immersed", "not-immersed"])
    parser.add_argument("--table", default=None, help="a zone table .npz (default: the shipped one)")
    parser.add_argument("--store", default=None, help="sweep store (default /tmp/zone_offgrid_<faces>.h5)")
    parser.add_argument("--every", type=int, default=8, help="every N-th cell (default 8)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--derivatives", type=int, default=12,
                        help="at this many cell centres also d ln Lambda/d ln Pe (central difference "
                             "over +-0.1 in ln Pe, as ngcrack predict takes it) against direct solves")
    parser.add_argument("--output", default=None, help="CSV (default benchmarks/results/zone_table_<faces>.csv)")
    args = parser.parse_args(argv)
    table = ZoneTable.load(args.table) if args.table else zone_table(args.faces)
    tag = args.faces.replace("-", "_")
    store = args.store or f"/tmp/zone_offgrid_{tag}.h5"
    output = Path(args.output or Path(__file__).parent / "results" / f"zone_table_{tag}.csv")
    wanted = offgrid_points(table, args.every)
    problems = [nc.StripProblem(peclet=p["Pe"], cohesive_length=p["lc"], faces=args.faces,
                                applied_strain=p.get("strain", ZONE_STRAIN),
                                poisson_ratio=table.poisson_ratio, condition=table.condition)
                for p in wanted]
    centres = [p for p in wanted if p["kind"] == "centre"]
    step = 0.1
    slope_points = centres[::max(1, len(centres) // max(args.derivatives, 1))][:args.derivatives]
    for p in slope_points:
        for sign in (-1, 1):
            problems.append(nc.StripProblem(peclet=p["Pe"] * float(np.exp(sign * step)), cohesive_length=p["lc"],
                                            faces=args.faces, applied_strain=p.get("strain", ZONE_STRAIN),
                                            poisson_ratio=table.poisson_ratio, condition=table.condition))
    report = nc.sweep(problems, store=store, workers=args.workers)
    solved = {(r["Pe"], r["lc"], r["strain"]): r for r in report.rows if r["status"] == "ok"}
    others = {m: table.with_method(m) for m in ("cubic", "quintic") if m != table.method}
    rows = []
    for p in wanted:
        strain = p.get("strain", ZONE_STRAIN)
        r = solved.get((p["Pe"], p["lc"], strain))
        if r is None:
            print("failed:", p)
            continue
        lam, g = table(p["Pe"], strain, p["lc"])
        other = {}
        for method, t in others.items():
            lam_m, g_m = t(p["Pe"], strain, p["lc"])
            other[f"Lambda_error_{method}"] = lam_m / r["J_over_Je"] - 1
            other[f"g_error_{method}"] = g_m / r["delta_tip_norm"] - 1
        rows.append({"kind": p["kind"], "Pe": p["Pe"], "lc_over_h": p["lc"], "strain": strain,
                     "lc_over_lss": p["lc"] * p["Pe"], "Lambda_table": lam, "Lambda_solve": r["J_over_Je"],
                     "Lambda_error": lam / r["J_over_Je"] - 1, "g_table": g, "g_solve": r["delta_tip_norm"],
                     "g_error": g / r["delta_tip_norm"] - 1, "J_spread": r["J_spread"], **other})
    output.parent.mkdir(parents=True, exist_ok=True)
    with open(output, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        for row in rows:
            w.writerow({k: (f"{v:.10g}" if isinstance(v, float) else v) for k, v in row.items()})
    el = np.abs([r["Lambda_error"] for r in rows])
    eg = np.abs([r["g_error"] for r in rows])
    x = np.log10([r["lc_over_lss"] for r in rows])
    print(f"{args.faces} zone table ({table.describe()}): {len(rows)} off-grid points -> {output}")
    print(f"  Lambda: max {el.max():.2e}, median {np.median(el):.2e};  g: max {eg.max():.2e}, "
          f"median {np.median(eg):.2e}")
    for method in others:
        em = np.abs([r[f"Lambda_error_{method}"] for r in rows])
        gm = np.abs([r[f"g_error_{method}"] for r in rows])
        print(f"  {method} instead of {table.method}: Lambda max {em.max():.2e}, median {np.median(em):.2e}; "
              f"g max {gm.max():.2e}, median {np.median(gm):.2e}")
    print(f"  {'l_c/l_ss':>14} {'n':>4} {'max Lambda':>11} {'max g':>9}")
    for lo in range(int(np.floor(x.min())), int(np.ceil(x.max()))):
        sel = (x >= lo) & (x < lo + 1)
        if sel.any():
            print(f"  [1e{lo:+d}, 1e{lo + 1:+d}) {int(sel.sum()):4d} {el[sel].max():11.2e} {eg[sel].max():9.2e}")
    slope_errors = []
    for p in slope_points:
        strain = p.get("strain", ZONE_STRAIN)
        lo = solved.get((p["Pe"] * float(np.exp(-step)), p["lc"], strain))
        hi = solved.get((p["Pe"] * float(np.exp(step)), p["lc"], strain))
        if lo is None or hi is None:
            continue
        direct = np.log(hi["J_over_Je"] / lo["J_over_Je"]) / (2 * step)
        interp = np.log(table(p["Pe"] * np.exp(step), strain, p["lc"])[0]
                        / table(p["Pe"] * np.exp(-step), strain, p["lc"])[0]) / (2 * step)
        slope_errors.append((abs(interp - direct), direct, p))
    if slope_errors:
        e_max = max(slope_errors, key=lambda t: t[0])
        print(f"  d ln Lambda/d ln Pe at {len(slope_errors)} cell centres: largest absolute error "
              f"{e_max[0]:.2e} (direct {e_max[1]:+.3e} at Pe = {e_max[2]['Pe']:.3g}, l_c/h = "
              f"{e_max[2]['lc']:.3g}); median {np.median([t[0] for t in slope_errors]):.2e}")
    worst = rows[int(np.argmax(el))]
    print("  worst Lambda:", {k: worst[k] for k in ("kind", "Pe", "lc_over_h", "strain", "Lambda_table",
                                                     "Lambda_solve")})


if __name__ == "__main__":
    main()
