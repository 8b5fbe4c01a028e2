"""The tables of docs/notes/gel.md from benchmarks/results/gel_*.csv (benchmarks/gel_strip_study.py):
small strain against the linear strip, the slow limit, J* over the notch radius with its r_n -> 0
extrapolation, the order convergence and the timing.

Usage: python benchmarks/gel_tables.py [small|slow|notch|order|time|orders:fast ...] (NAME:TAG reads
gel_NAMETAG.csv, e.g. small_fit:_fast, orders:large)
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).resolve().parent / "results"


def _rows(name):
    path = RESULTS / f"gel_{name}.csv"
    if not path.is_file():
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def _f(row, key):
    value = row.get(key)
    return float(value) if value not in (None, "") else float("nan")


def table_small(tag=""):
    print("| condition | faces | Pe | eps | J*/J_e gel | linear | gel - linear | (gel - linear)/eps | spread |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in _rows("small" + tag):
        eps = _f(r, "stretch") - 1
        d = _f(r, "J_over_Je") - _f(r, "J_linear_over_Je")
        print(f"| {r['condition']} | {r['faces']} | {_f(r, 'peclet'):g} | {eps:.0e} | {_f(r, 'J_over_Je'):.6f} | "
              f"{_f(r, 'J_linear_over_Je'):.6f} | {d:+.2e} | {d / eps:+.3f} | {_f(r, 'J_spread'):.1e} |")


def table_small_fit(tag=""):
    """gel - linear = a + b eps fitted over the eps of each case: b the O(eps) deviation, a the
    discretisation offset."""
    rows = _rows("small" + tag)
    cases = sorted({(r["condition"], r["faces"], _f(r, "peclet")) for r in rows})
    print("| condition | faces | Pe | slope b | offset a | abs(gel - linear) at eps = 1e-4 |")
    print("|---|---|---|---|---|---|")
    for cond, faces, pe in cases:
        sel = [r for r in rows if (r["condition"], r["faces"], _f(r, "peclet")) == (cond, faces, pe)]
        eps = np.array([_f(r, "stretch") - 1 for r in sel])
        d = np.array([_f(r, "J_over_Je") - _f(r, "J_linear_over_Je") for r in sel])
        b, a = np.polyfit(eps, d, 1)
        first = abs(d[np.argmin(eps)])
        print(f"| {cond} | {faces} | {pe:g} | {b:+.3f} | {a:+.1e} | {first:.1e} |")


def table_slow(tag=""):
    print("| condition | lam | r_n | order | J*/J_e | exact slow limit | difference | spread | steps | Newton |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in _rows("slow" + tag):
        if r["error"]:
            print(f"| {r['condition']} | {_f(r, 'stretch'):g} | {_f(r, 'notch_radius'):g} | {r['order']} | "
                  f"failed: {r['error']} | | | | | |")
            continue
        d = _f(r, "J_over_Je") - _f(r, "slow_limit")
        print(f"| {r['condition']} | {_f(r, 'stretch'):g} | {_f(r, 'notch_radius'):g} | {r['order']} | "
              f"{_f(r, 'J_over_Je'):.6f} | {_f(r, 'slow_limit'):.6f} | {d:+.1e} | {_f(r, 'J_spread'):.1e} | "
              f"{r['load_steps']} | {r['newton_iterations']} |")


def _extrapolate(rn, J):
    """J(r_n) = J0 + a r_n^p fitted through the points (least squares over p in (0.1, 2),
    ngcrack.studies.convergence.power_law_limit), and the two-point linear extrapolation from the two
    smallest radii."""
    from ngcrack.studies.convergence import power_law_limit

    rn, J = np.asarray(rn), np.asarray(J)
    j0, p, rms = power_law_limit(rn, J)
    order = np.argsort(rn)
    r1, r2 = rn[order[0]], rn[order[1]]
    j1, j2 = J[order[0]], J[order[1]]
    linear = j1 - (j2 - j1) * r1 / (r2 - r1)
    return j0, p, rms, linear


def table_notch(tag=""):
    rows = [r for r in _rows("notch" + tag) if not r["error"]]
    keys = sorted({(_f(r, "peclet"), _f(r, "stretch")) for r in rows})
    radii = sorted({_f(r, "notch_radius") for r in rows}, reverse=True)
    print("| Pe | lam | " + " | ".join(f"r_n = {rn:g}" for rn in radii)
          + " | fit J0 + a r_n^p: J0 | p | rms | linear from the two smallest |")
    print("|---|---|" + "---|" * len(radii) + "---|---|---|---|")
    for pe, lam in keys:
        sel = {(_f(r, "notch_radius")): _f(r, "J_over_Je") for r in rows
               if _f(r, "peclet") == pe and _f(r, "stretch") == lam}
        cells = [f"{sel[rn]:.6f}" if rn in sel else "" for rn in radii]
        if len(sel) >= 3:
            j0, p, rms, lin = _extrapolate(list(sel), list(sel.values()))
            extra = f"{j0:.5f} | {p:.2f} | {rms:.0e} | {lin:.5f}"
        else:
            extra = " | | | "
        print(f"| {pe:g} | {lam:g} | " + " | ".join(cells) + f" | {extra} |")


def table_order(tag=""):
    rows = [r for r in _rows("order" + tag) if not r["error"]]
    if not rows:
        return
    last = _f(rows[-1], "J_over_Je")
    print("| order (mu; u one above) | dofs | J*/J_e | minus the highest order | spread | Newton | cpu s |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['order']} | {r['ndof']} | {_f(r, 'J_over_Je'):.7f} | {_f(r, 'J_over_Je') - last:+.1e} | "
              f"{_f(r, 'J_spread'):.1e} | {r['newton_iterations']} | {_f(r, 'cpu_s'):.1f} |")


def table_sharp(tag=""):
    print("| Pe | condition | faces | lam | order | tip levels | J*/J_e | spread | steps | Newton | cpu s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in _rows("sharp" + tag):
        head = (f"| {_f(r, 'peclet'):g} | {r['condition']} | {r['faces']} | {_f(r, 'stretch'):g} | {r['order']} | "
                f"{r.get('tip_levels', '')} |")
        if r["error"]:
            print(f"{head} failed: {r['error']} | | | | |")
            continue
        print(f"{head} {_f(r, 'J_over_Je'):.6f} | {_f(r, 'J_spread'):.1e} | {r['load_steps']} | "
              f"{r['newton_iterations']} | {_f(r, 'cpu_s'):.1f} |")


def table_map(tag=""):
    print("| gel | Pe | lam | J*/J_e gel | linear | gel/linear - 1 | spread | Newton | cpu s |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in _rows("map" + tag):
        gel = r["error"] if r["error"].startswith("N_Omega") else "failed: " + r["error"]
        ratio = _f(r, "J_over_Je") / _f(r, "J_linear_over_Je") - 1
        print(f"| {gel} | {_f(r, 'peclet'):g} | {_f(r, 'stretch'):g} | {_f(r, 'J_over_Je'):.6f} | "
              f"{_f(r, 'J_linear_over_Je'):.6f} | {100 * ratio:+.2f} % | {_f(r, 'J_spread'):.1e} | "
              f"{r['newton_iterations']} | {_f(r, 'cpu_s'):.1f} |")


def table_orders(name="fast"):
    """J*/J_e over the order of each case of a study on one mesh (fast, large, extreme): the change
    from the order below, the linear strip's value and the ratio."""
    rows = _rows(name)
    print("| condition | faces | Pe | lam | order | J*/J_e | minus the order below | linear | gel/linear - 1 | "
          "spread | steps | Newton | cpu s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    previous = {}
    for r in rows:
        case = (r["condition"], r["faces"], r["peclet"], r["stretch"])
        j = _f(r, "J_over_Je")
        if r.get("error"):
            print(f"| {case[0]} | {case[1]} | {float(case[2]):g} | {float(case[3]):g} | {r['order']} | failed: "
                  f"{r['error'][:90]} | | | | | | | {_f(r, 'cpu_s'):.1f} |")
            continue
        change = f"{j - previous[case]:+.1e}" if case in previous else ""
        previous[case] = j
        lin = _f(r, "J_linear_over_Je")
        print(f"| {case[0]} | {case[1]} | {float(case[2]):g} | {float(case[3]):g} | {r['order']} | {j:.7f} | "
              f"{change} | {lin:.6f} | {100 * (j / lin - 1):+.2f} % | {_f(r, 'J_spread'):.1e} | {r['load_steps']} | "
              f"{r['newton_iterations']} | {_f(r, 'cpu_s'):.1f} |")


def table_time(tag=""):
    """The timing benchmark (gel_time.csv of the time study): best of the repeats, wall and CPU."""
    print("| order | first step | J*/J_e | minus order 5 | steps | Newton | factorisations | gel wall s | "
          "gel cpu s | linear wall s | linear cpu s | ratio wall | ratio cpu |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in _rows("time" + tag):
        error = _f(r, "J_over_Je") - _f(r, "J_reference")
        print(f"| {r['order']} | {r['first_step']} | {_f(r, 'J_over_Je'):.6f} | {error:+.1e} | {r['load_steps']} | "
              f"{r['newton_iterations']} | {r['factorisations']} | {_f(r, 'wall_s'):.1f} | "
              f"{_f(r, 'cpu_s'):.2f} | {_f(r, 'linear_wall_s'):.2f} | {_f(r, 'linear_cpu_s'):.2f} | "
              f"{_f(r, 'ratio_wall'):.1f} | {_f(r, 'ratio_cpu'):.1f} |")


def main(argv=None):
    everything = ["small", "small_fit", "slow", "notch", "order", "time", "sharp", "map"]
    names = (argv if argv is not None else sys.argv[1:]) or everything
    for name in names:
        base, _, tag = name.partition(":")
        print(f"\n### {name}\n")
        globals()[f"table_{base}"](tag)
    return 0


if __name__ == "__main__":
    sys.exit(main())
