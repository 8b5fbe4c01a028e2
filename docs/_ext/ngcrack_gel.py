"""The verification of the finite-strain gel page (docs/gel.md), from ``benchmarks/results/gel_*.csv``
(``benchmarks/gel_strip_study.py``) into ``docs/_generated/gel_*.md.inc`` and ``gel_order.png``.

Every number the page shows is computed here from a results file, and each section opens with a
verdict against the target it is judged by.  The exact slow limit is evaluated again
from the code (``ngcrack.physics.gel.slow_limit``) and must equal the file's column.  No Sphinx
needed: ``tests/test_docs_generated.py`` calls :func:`texts`.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
from ngcrack_tables import RESULTS, _read_csv, md_table

GEN = Path(__file__).resolve().parent.parent / "_generated"

SMALL_TOLERANCE = 1e-4
"""Issue 30: lam = 1 + 1e-4 reproduces the linear strip at the gel's nu within 1e-4."""
SLOW_TOLERANCE = 1e-3
"""Issue 30: at Pe <= 1e-3, J*/J_e = W_drained/W_undrained within 1e-3 (lam = 1.2 and 1.5)."""
TIME_GOAL_S = 60.0
"""Issue 30: a solve at lam = 1.3, Pe = 10, plane stress, to 1e-3, under 60 s ..."""
TIME_GOAL_RATIO = 20.0
"""... and within 20 times the linear solve at the same Pe."""
ACCURACY_GOAL = 1e-3
"""Issue 30: J*/J_e to 1e-3."""


def _f(row: dict, key: str) -> float:
    value = row.get(key)
    return float(value) if value not in (None, "") else float("nan")


def _verdict(passed: int, total: int, what: str, tolerance: str) -> str:
    return f"{'**Pass**' if passed == total else '**Fail**'}: {passed} of {total} {what}.  Target: {tolerance}.\n"


def _cases(rows: list[dict]) -> dict:
    out: dict = {}
    for r in rows:
        out.setdefault((r["condition"], r["faces"], _f(r, "peclet")), []).append(r)
    return out


def small(name: str = "gel_small.csv", *, on_offset: bool = False) -> str:
    """lam = 1 + eps against the linear strip: the verdict at the smallest eps (with ``on_offset``: on
    the offset a, the limit eps -> 0, where the slope b is large), the fit gel - linear = a + b eps
    over the eps of each case, and the rows."""
    rows = [r for r in _read_csv(name) if not r["error"]]
    fits = []
    for (cond, faces, pe), sel in sorted(_cases(rows).items()):
        eps = np.array([_f(r, "stretch") - 1.0 for r in sel])
        d = np.array([_f(r, "J_over_Je") - _f(r, "J_linear_over_Je") for r in sel])
        b, a = np.polyfit(eps, d, 1)
        fits.append((cond, faces, pe, b, a, abs(d[np.argmin(eps)]), float(eps.min())))
    order = sorted({r["order"] for r in rows})
    if on_offset:
        ok = [f for f in fits if abs(f[4]) <= SMALL_TOLERANCE]
        worst = max(fits, key=lambda f: abs(f[4]))
        text = _verdict(len(ok), len(fits), f"cases (condition, faces, Pe; order {', '.join(order)}) extrapolate to "
                        f"the linear strip as eps -> 0 within the target (largest offset {abs(worst[4]):.1e}: "
                        f"{worst[0]}, {worst[1]}, Pe = {worst[2]:g})", f"{SMALL_TOLERANCE:g} (the target)")
    else:
        ok = [f for f in fits if f[5] <= SMALL_TOLERANCE]
        worst = max(fits, key=lambda f: f[5])
        text = _verdict(len(ok), len(fits), f"cases (condition, faces, Pe; order {', '.join(order)}) are within the "
                        f"target of the linear strip at the smallest strain, eps = {worst[6]:g} (largest "
                        f"{worst[5]:.1e}: {worst[0]}, {worst[1]}, Pe = {worst[2]:g})",
                        f"{SMALL_TOLERANCE:g} (the target)")
    text += ("\n" + md_table(["condition", "faces", "Pe", "slope b", "offset a",
                              "abs(gel - linear) at the smallest eps"],
                             [[c, f, f"{pe:g}", f"{b:+.3f}", f"{a:+.1e}", f"{d0:.1e}"]
                              for c, f, pe, b, a, d0, _ in fits])
             + f"\n(Fitted gel - linear = a + b eps over the strains of each case in `benchmarks/results/{name}`.)\n")
    return text


def small_rows(name: str = "gel_small.csv") -> str:
    rows = [r for r in _read_csv(name) if not r["error"]]
    body = []
    for r in rows:
        eps = _f(r, "stretch") - 1.0
        d = _f(r, "J_over_Je") - _f(r, "J_linear_over_Je")
        body.append([r["condition"], r["faces"], f"{_f(r, 'peclet'):g}", f"{eps:.0e}", r["order"],
                     f"{_f(r, 'J_over_Je'):.6f}", f"{_f(r, 'J_linear_over_Je'):.6f}", f"{d:+.2e}", f"{d / eps:+.3f}",
                     f"{_f(r, 'J_spread'):.1e}"])
    return (md_table(["condition", "faces", "Pe", "eps", "order", "J*/J_e gel", "linear", "gel - linear",
                      "(gel - linear)/eps", "spread"], body)
            + f"\n(From `benchmarks/results/{name}`, {len(rows)} rows.)\n")


def slow(name: str = "gel_slow.csv") -> str:
    """The slow limit at finite stretch: the file's J*/J_e against W_drained/W_undrained,
    evaluated again here."""
    from ngcrack.physics.gel import GelLaw, slow_limit

    law = GelLaw(N_Omega=1e-3, chi=0.2)  # the gel of benchmarks/gel_strip_study.py
    rows = [r for r in _read_csv(name) if not r["error"]]
    body, ok, worst = [], 0, 0.0
    for r in rows:
        exact = slow_limit(law, _f(r, "stretch"), r["condition"])
        if abs(exact - _f(r, "slow_limit")) > 1e-9:
            raise ValueError(f"benchmarks/results/{name}: the slow limit {r['slow_limit']} is not the code's "
                             f"{exact!r} (lam = {r['stretch']}, {r['condition']}): run the benchmark again")
        d = _f(r, "J_over_Je") - exact
        ok += abs(d) <= SLOW_TOLERANCE
        worst = max(worst, abs(d))
        body.append([r["condition"], f"{_f(r, 'stretch'):g}", f"{_f(r, 'peclet'):g}", f"{_f(r, 'notch_radius'):g}",
                     r["order"], f"{_f(r, 'J_over_Je'):.6f}", f"{exact:.6f}", f"{d:+.1e}", f"{_f(r, 'J_spread'):.1e}",
                     r["load_steps"], r["newton_iterations"]])
    return (_verdict(ok, len(rows), f"rows are within the target of the exact slow limit (largest {worst:.1e})",
                     f"{SLOW_TOLERANCE:g} (the target)")
            + "\n" + md_table(["condition", "lam", "Pe", "r_n/h", "order", "J*/J_e", "exact (G.16)", "difference",
                               "spread", "load steps", "Newton"], body)
            + f"\n(From `benchmarks/results/{name}`; the exact column is `slow_limit` evaluated when these pages "
              "were built, equal to the file's to 1e-9.)\n")


def extrapolate(rn, J) -> tuple[float, float, float]:
    """J(r_n) = J0 + a r_n^p by least squares over p in [0.1, 2]: (J0, p, rms)
    (:func:`ngcrack.studies.convergence.power_law_limit`)."""
    from ngcrack.studies.convergence import power_law_limit

    return power_law_limit(rn, J)


def _sharp_rows(name: str = "gel_sharp.csv") -> list[dict]:
    return [r for r in _read_csv(name) if not r["error"]]


def tip(notch: str = "gel_notch_k3.csv", sharp: str = "gel_sharp.csv") -> str:
    """J*/J_e over the notch radius with the fit r_n -> 0, beside the sharp tip at the same order."""
    rows = [r for r in _read_csv(notch) if not r["error"]]
    sharps = {(_f(r, "peclet"), _f(r, "stretch")): r for r in _sharp_rows(sharp)
              if (r["condition"], r["faces"], r["tip_levels"]) == ("stress", "immersed", "4")}
    radii = sorted({_f(r, "notch_radius") for r in rows}, reverse=True)
    body = []
    for pe, lam in sorted({(_f(r, "peclet"), _f(r, "stretch")) for r in rows}):
        sel = {_f(r, "notch_radius"): _f(r, "J_over_Je") for r in rows
               if (_f(r, "peclet"), _f(r, "stretch")) == (pe, lam)}
        j0, p, rms = extrapolate(list(sel), list(sel.values()))
        s = sharps.get((pe, lam))
        js = _f(s, "J_over_Je") if s else float("nan")
        body.append([f"{pe:g}", f"{lam:g}", *[f"{sel[rn]:.6f}" if rn in sel else "" for rn in radii],
                     f"{j0:.5f}", f"{p:.2f}", f"{rms:.0e}", f"{js:.6f}" if s else "",
                     f"{js - sel[min(sel)]:+.1e}" if s else ""])
    order = sorted({r["order"] for r in rows})
    return (md_table(["Pe", "lam", *[f"r_n = {rn:g} h" for rn in radii], "fit J0", "fit p", "fit rms",
                      "sharp tip", "sharp - smallest r_n"], body)
            + f"\n(Plane stress, immersed, order {', '.join(order)}: `benchmarks/results/{notch}` and, sharp tip with "
              f"4 tip levels, `benchmarks/results/{sharp}`; the fit J0 + a r_n^p by least squares.)\n")


def sharp(name: str = "gel_sharp.csv") -> str:
    rows = _sharp_rows(name)
    by_levels = [r for r in rows if (r["condition"], r["faces"], _f(r, "peclet"), _f(r, "stretch"))
                 == ("stress", "immersed", 1.0, 1.3)]
    values = [_f(r, "J_over_Je") for r in by_levels]
    levels = ", ".join(r["tip_levels"] for r in by_levels)
    text = (f"With {levels} tip levels (plane stress, immersed, Pe = 1, lam = 1.3) the sharp tip's J*/J_e spans "
            f"{max(values) - min(values):.1e}.\n\n") if len(values) > 1 else ""
    body = [[f"{_f(r, 'peclet'):g}", r["condition"], r["faces"], f"{_f(r, 'stretch'):g}", r["order"], r["tip_levels"],
             f"{_f(r, 'J_over_Je'):.7f}", f"{_f(r, 'J_spread'):.1e}", r["load_steps"], r["newton_iterations"],
             f"{_f(r, 'cpu_s'):.1f}"] for r in rows]
    return text + md_table(["Pe", "condition", "faces", "lam", "order", "tip levels", "J*/J_e", "spread",
                            "load steps", "Newton", "cpu s"], body) + f"\n(From `benchmarks/results/{name}`.)\n"


def order(name: str = "gel_order.csv") -> str:
    rows = [r for r in _read_csv(name) if not r["error"]]
    last = _f(rows[-1], "J_over_Je")
    diffs = [abs(_f(r, "J_over_Je") - last) for r in rows[:-1]]
    gains = [a / b for a, b in zip(diffs, diffs[1:]) if b > 0]
    r0 = rows[0]
    text = (f"Plane stress, immersed, Pe = {_f(r0, 'peclet'):g}, lam = {_f(r0, 'stretch'):g}, a notch of "
            f"{_f(r0, 'notch_radius'):g} h: each order divides the difference to order {rows[-1]['order']} by "
            f"{min(gains):.0f} to {max(gains):.0f}; the domains agree to {_f(rows[-1], 'J_spread'):.0e} at order "
            f"{rows[-1]['order']} and {_f(rows[-2], 'J_spread'):.0e} at order {rows[-2]['order']} "
            "(path independence).\n\n")
    body = [[r["order"], r["ndof"], f"{_f(r, 'J_over_Je'):.7f}", f"{_f(r, 'J_over_Je') - last:+.1e}",
             f"{_f(r, 'J_spread'):.1e}", r["newton_iterations"], f"{_f(r, 'cpu_s'):.1f}"] for r in rows]
    return text + md_table(["order (mu; u one above)", "dofs", "J*/J_e", "minus the highest order", "spread",
                            "Newton", "cpu s"], body) + f"\n(From `benchmarks/results/{name}`.)\n"


LINEAR_TIME = re.compile(r"first step ([\d.]+); linear solve \(order (\d+)\) ([\d.]+) s wall, ([\d.]+) s cpu")


def _timed(r: dict, name: str) -> tuple[float, str, float, float]:
    """(first step, linear order, linear wall s, linear cpu s) of a timed row: its columns, or the
    note of the first version of the file."""
    if r.get("linear_cpu_s"):
        return float(r["first_step"]), str(int(r["order"]) + 2), float(r["linear_wall_s"]), float(r["linear_cpu_s"])
    m = LINEAR_TIME.search(r["error"])
    if m is None:
        raise ValueError(f"benchmarks/results/{name}: no linear solve time in the row {r}")
    return float(m[1]), m[2], float(m[3]), float(m[4])


def time_table(name: str = "gel_time.csv") -> str:
    """The timed solves at lam = 1.3, Pe = 10, with the linear strip's solve beside each; the verdict
    on the fastest solve within the accuracy goal of the reference (the file's ``J_reference``, else
    the sharp tip at the highest order)."""
    rows = [r for r in _read_csv(name) if not r["error"].startswith("failed")]
    body, parsed = [], []
    for r in rows:
        first, lin_order, lin_wall, lin_cpu = _timed(r, name)
        parsed.append((r, lin_wall, lin_cpu))
        body.append([f"{_f(r, 'notch_radius'):g}", r["order"], f"{first:g}", f"{_f(r, 'J_over_Je'):.6f}",
                     r["load_steps"], r["newton_iterations"], r["factorisations"], f"{_f(r, 'wall_s'):.1f}",
                     f"{_f(r, 'cpu_s'):.1f}",
                     lin_order, f"{lin_wall:.2f}", f"{lin_cpu:.2f}", f"{_f(r, 'cpu_s') / lin_cpu:.1f}"])
    if rows[0].get("J_reference"):
        ref_value, ref_text = _f(rows[0], "J_reference"), f"the file's reference ({_f(rows[0], 'J_reference'):.6f})"
        ref = None
    else:
        sharp = [p for p in parsed if _f(p[0], "notch_radius") == 0.0]
        ref = max(sharp, key=lambda p: int(p[0]["order"]))[0]
        ref_value = _f(ref, "J_over_Je")
        ref_text = f"the sharp tip at order {ref['order']} ({ref_value:.6f})"
    good = [p for p in parsed if abs(_f(p[0], "J_over_Je") - ref_value) <= ACCURACY_GOAL and p[0] is not ref]
    r, lin_wall, lin_cpu = min(good, key=lambda p: _f(p[0], "cpu_s"))
    within = _f(r, "cpu_s") <= TIME_GOAL_S and _f(r, "cpu_s") / lin_cpu <= TIME_GOAL_RATIO
    tip = "the sharp tip" if _f(r, "notch_radius") == 0 else f"a notch of {_f(r, 'notch_radius'):g} h"
    text = (f"{'**Pass**' if within else '**Fail**'}: the fastest solve within {ACCURACY_GOAL:g} of {ref_text} "
            f"is {tip} at order {r['order']}: {_f(r, 'J_over_Je') - ref_value:+.1e} from it, {r['load_steps']} load "
            f"step(s), {r['newton_iterations']} Newton iterations, {_f(r, 'cpu_s'):.1f} s CPU "
            f"({_f(r, 'wall_s'):.1f} s wall), {_f(r, 'cpu_s') / lin_cpu:.1f} times the linear strip's "
            f"{lin_cpu:.2f} s CPU.  Target: under {TIME_GOAL_S:g} s and within {TIME_GOAL_RATIO:g} times the "
            "linear solve (the target), judged on the CPU time (the wall time carries the shared machine's load).\n\n")
    machine = RESULTS / name.replace(".csv", "_machine.json")
    if machine.exists():
        from ngcrack_results import _machine_line

        text += _machine_line(machine.name) + "\n"
    return text + md_table(["r_n/h", "order", "first step", "J*/J_e", "load steps", "Newton", "factorisations",
                            "wall s", "cpu s", "linear order", "linear wall s", "linear cpu s", "cpu ratio"], body) \
        + f"\n(From `benchmarks/results/{name}`: lam = 1.3, Pe = 10, plane stress, immersed; r_n = 0 the sharp tip.)\n"


def map_check(first: str = "gel_map.csv", full: str = "gel_validity.csv") -> str:
    """The validity map against the strip studies: the points of the first cut (``gel_map.csv``, direct
    solves by benchmarks/gel_strip_study.py) that the map (``gel_validity.csv``, a sweep) also holds."""
    def label(r):
        return f"N_Omega={_f(r, 'N_Omega') if 'N_Omega' in r else 0:g}"

    rows = _read_csv(full)
    on_map = {(r["gel"], r["condition"], r["faces"], _f(r, "Pe"), round(_f(r, "strain"), 6)): r for r in rows}
    pairs = []
    for r in _read_csv(first):
        m = re.match(r"N_Omega = ([\d.e-]+), chi = ([\d.e-]+)", r["error"])
        if not m:
            continue
        key = (f"N_Omega={float(m[1]):g}, chi={float(m[2]):g}", r["condition"], r["faces"], _f(r, "peclet"),
               round(_f(r, "stretch") - 1.0, 6))
        if key in on_map:
            pairs.append(abs(_f(r, "J_over_Je") - _f(on_map[key], "J_gel_over_Je")))
    solved = sum(r["status"] == "ok" for r in rows)
    tol = 1e-6
    return _verdict(sum(d <= tol for d in pairs), len(pairs),
                    f"points of the first cut (`benchmarks/results/{first}`, direct solves) are the map's "
                    f"(`benchmarks/results/{full}`, a sweep; {solved} of {len(rows)} gel points solved) within the "
                    f"target (largest difference {max(pairs):.1e})",
                    f"{tol:g}, the same discretisation (Newton's tolerance)")


def map_summary(criterion: str = "gel_validity_criterion.csv", paper: str = "gel_validity_toughness.csv") -> str:
    """The criterion over the whole map in one sentence: the smallest strain at each level over every
    gel, case and Pe, and the deviation at the paper's 10 J/m^2."""
    rows = [r for r in _read_csv(criterion) if r["strain"] not in ("", "nan")]
    parts = []
    for level in sorted({_f(r, "level") for r in rows}):
        sel = [r for r in rows if _f(r, "level") == level]
        low = min(sel, key=lambda r: _f(r, "strain"))
        parts.append(f"{100 * level:g} % below eps_inf = {_f(low, 'strain'):.3f} (the smallest over "
                     f"{len(sel)} cases: {low['gel']}, {low['condition']}, {low['faces']}, Pe = {_f(low, 'Pe'):g})")
    tough = [r for r in _read_csv(paper) if r["deviation"] not in ("", "nan")]
    dev = [100 * _f(r, "deviation") for r in tough]
    eps = [_f(r, "strain") for r in tough]
    return (f"Over the whole map the linear theory is within {'; within '.join(parts)}.  A gel of toughness "
            f"{_f(tough[0], 'toughness_J_per_m2'):g} J/m^2 in the paper's specimen (G h = "
            f"{_f(tough[0], 'Gh_J_per_m2'):.0f} J/m^2) grows its crack at eps_inf = {min(eps):.3f}-{max(eps):.3f}, "
            f"where the linear J*/J_e is off by {min(dev):+.1f} % to {max(dev):+.1f} %.\n")


def toughness(small_name: str = "gel_toughness_small.csv", example: str = "gel_toughness_example.csv") -> str:
    """The gel's toughness inversion against the linear theory's at small strain (the verdict at the
    smallest strain), and the cost of the three-row example."""
    rows = _read_csv(small_name)
    eps0 = min(_f(r, "strain") for r in rows)
    first = [r for r in rows if _f(r, "strain") == eps0]
    ok = [r for r in first if r["within_bar"] == "True"]
    text = _verdict(len(ok), len(first), f"orders give the linear theory's Gamma_ss at strain {eps0:g} within the "
                    "error bar of the ratio", "the ratio's error bar (both theories' accuracies)")
    body = [[r["order"], f"{_f(r, 'strain'):g}", f"{_f(r, 'Pe'):.4g}", f"{_f(r, 'Lambda'):.6f}",
             f"{_f(r, 'Lambda_linear'):.6f}", f"{_f(r, 'ratio_minus_1'):+.1e}", f"{_f(r, 'ratio_error'):.1e}",
             f"{_f(r, 'ratio_minus_1_over_eps'):+.3f}", r["within_bar"]] for r in rows]
    text += ("\n" + md_table(["order", "strain", "Pe", "Lambda gel", "Lambda linear", "gel/linear - 1", "its bar",
                              "(gel/linear - 1)/eps", "within the bar"], body)
             + f"\n(From `benchmarks/results/{small_name}`.)\n")
    ex = _read_csv(example)
    runs = []
    for order in sorted({r["order"] for r in ex}):
        sel = [r for r in ex if r["order"] == order]
        strains = ", ".join(f"{_f(r, 'strain'):g}" for r in sel)
        linear = [r for r in sel if r["toughness_linear"]]
        ratio = (f"; at {_f(linear[0], 'strain'):g} the linear theory's Gamma_ss is "
                 f"{1 / _f(linear[0], 'toughness_ratio'):.3f} times the gel's") if linear else ""
        runs.append(f"order {order}: {sel[0]['solves_of_run']} strip solves, {_f(sel[0], 'cpu_s_of_run'):.0f} s CPU "
                    f"for the rows at {strains}{ratio}")
    return text + "\nThe example `examples/pure_shear_gel.csv` with `examples/gel_finite.toml` (`" + example + "`): " \
        + "; ".join(runs) + ".\n"


def spread() -> str:
    """Path independence over every solved row of the gel's results files: the spread of J* over its
    domains against the house's limit (the one the code flags)."""
    from ngcrack.analysis.checks import SPREAD_TOLERANCE

    rows = [(path.name, r) for path in sorted(RESULTS.glob("gel_*.csv")) for r in _read_csv(path.name)
            if r.get("J_spread") not in (None, "") and not r.get("error", "").startswith("failed")
            and int(r["order"]) >= 2 and r.get("status", "ok") == "ok"]  # order 1: the convergence study's first row
    ok = [r for _, r in rows if _f(r, "J_spread") <= SPREAD_TOLERANCE]
    worst_name, worst = max(rows, key=lambda nr: _f(nr[1], "J_spread"))
    below = sum(_f(r, "J_spread") <= 1e-4 for _, r in rows)
    return _verdict(len(ok), len(rows), f"solved rows of order 2 and above in the gel's results files "
                    "(`benchmarks/results/gel_*.csv`) "
                    f"have J* path independent within the limit ({below} within 1e-4; the largest spread "
                    f"{_f(worst, 'J_spread'):.1e}, `{worst_name}`, order {worst['order']}, {worst['condition']}, "
                    f"Pe = {_f(worst, 'peclet' if 'peclet' in worst else 'Pe'):g}, lam = {_f(worst, 'stretch'):g})",
                    f"spread $\\le$ {SPREAD_TOLERANCE:g} (`ngcrack.analysis.checks.SPREAD_TOLERANCE`)")


FAST_FILES = ("gel_fast.csv", "gel_fast_stress_1e4.csv", "gel_fast_strain_1e3.csv", "gel_large.csv", "gel_extreme.csv")
"""The studies of fast cracks and large stretch (benchmarks/gel_strip_study.py fast, large, extreme)."""


def fast(names=FAST_FILES) -> str:
    """The rows of the fast-crack and large-stretch studies, one table (the files that exist)."""
    body, used = [], []
    for name in names:
        if not (RESULTS / name).exists():
            continue
        used.append(name)
        for r in _read_csv(name):
            failed = r.get("error", "")
            lin = _f(r, "J_linear_over_Je")
            body.append([name.removeprefix("gel_").removesuffix(".csv"), r["condition"], r["faces"],
                         f"{_f(r, 'peclet'):g}", f"{_f(r, 'stretch'):g}", r["order"], r.get("tip_levels", ""),
                         "failed: " + failed if failed else f"{_f(r, 'J_over_Je'):.6f}",
                         "" if failed else f"{_f(r, 'J_spread'):.1e}",
                         "" if failed or math.isnan(lin) else f"{lin:.6f}",
                         "" if failed else f"{_f(r, 'slow_limit'):.6f}", r["load_steps"], r["newton_iterations"],
                         f"{_f(r, 'cpu_s'):.1f}"])
    return (md_table(["study", "condition", "faces", "Pe", "lam", "order", "tip levels", "J*/J_e", "spread",
                      "linear", "slow limit (G.16)", "load steps", "Newton", "cpu s"], body)
            + "\n(From " + ", ".join(f"`benchmarks/results/{n}`" for n in used) + ".)\n")


def texts() -> dict[str, str]:
    """The generated pieces of docs/gel.md by file name."""
    return {"gel_small.md.inc": small(), "gel_small_k3.md.inc": small("gel_small_k3.csv"),
            "gel_small_rows.md.inc": small_rows(), "gel_slow.md.inc": slow(), "gel_tip.md.inc": tip(),
            "gel_sharp.md.inc": sharp(), "gel_order.md.inc": order(), "gel_time.md.inc": time_table(),
            "gel_toughness.md.inc": toughness(), "gel_spread.md.inc": spread(), "gel_map_check.md.inc": map_check(),
            "gel_map_summary.md.inc": map_summary(), "gel_fast.md.inc": fast(),
            "gel_small_fast.md.inc": small("gel_small_fast.csv", on_offset=True)}


def order_plot(path: Path, name: str = "gel_order.csv") -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [r for r in _read_csv(name) if not r["error"]]
    last = _f(rows[-1], "J_over_Je")
    k = [int(r["order"]) for r in rows[:-1]]
    fig, ax = plt.subplots(figsize=(4.6, 3.4), constrained_layout=True)
    ax.semilogy(k, [abs(_f(r, "J_over_Je") - last) for r in rows[:-1]], "o-", label="|J*_k - J*_highest| / J_e")
    ax.semilogy([int(r["order"]) for r in rows], [_f(r, "J_spread") for r in rows], "s--",
                label="spread over the domains")
    ax.set_xlabel("order k of mu (u: k + 1)")
    ax.set_title(f"gel strip, lam = {_f(rows[0], 'stretch'):g}, Pe = {_f(rows[0], 'peclet'):g}", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    from ngcrack_docs import _save

    _save(fig, path)
    plt.close(fig)


def gen_gel(write) -> None:
    """Write the pieces with ``write(path, text)`` (only when changed) and the order plot."""
    for file, text in texts().items():
        write(GEN / file, text)
    order_plot(GEN / "gel_order.png")
