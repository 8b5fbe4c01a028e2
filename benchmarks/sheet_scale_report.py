"""The results of benchmarks/sheet_scale.py: the lever against the all-3D solve, the points of the
large-t/l_ss law with f against the 2D strips, the fitted law and the surface layer's width.

Writes benchmarks/results/sheet_scale.csv (the lever), sheet_scale_law.csv (the points),
sheet_scale_fit.csv (the law), sheet_scale_machine.json, sheet_scale_strips.json (the 2D strips'
J*/J_e, solved here once at their default discretisation, as the map's), and the points into the
package, ngcrack/io/data/sheet_scale.csv (read with the map by ngcrack.io.tables.sheet_fraction).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from results_io import machine_info, write_rows  # benchmarks/ is on sys.path
from sheet_scale import INNER, LAYERS_CHECK, LEVERS, cases

HERE = Path(__file__).parent
RESULTS = HERE / "results"
STRIPS = RESULTS / "sheet_scale_strips.json"
PACKAGE = HERE.parent / "ngcrack" / "io" / "data" / "sheet_scale.csv"
LAW_LABEL = "lever"
TWIN = 1e-6  # two runs whose J*/J_e agree within this are the same solve (the lever part's point reused)


def strip_values(keys: list[tuple[str, float]]) -> dict[str, list[float]]:
    """{"faces Pe": [J plane stress, J plane strain at the matched Pe]} of the 2D strips, solved once
    (cached in sheet_scale_strips.json)."""
    import ngcrack as nc

    cache = json.loads(STRIPS.read_text()) if STRIPS.exists() else {}
    for faces, pe in keys:
        key = f"{faces} {pe:g}"
        if key not in cache:
            sheet = nc.SheetProblem(peclet=pe, thickness=1.0, faces=faces)
            strips = (sheet.plane_stress_strip(), sheet.plane_strain_strip())
            cache[key] = [nc.solve(strip).J_over_Je for strip in strips]
    STRIPS.write_text(json.dumps(cache, indent=1, sort_keys=True) + "\n")
    return cache


def surface_width(row: dict) -> float:
    """The deficit width of the free face's layer: (t/2)(1 - J_mean/J_mid), the depth over which
    J*(x3) would have to vanish, the rest of the half-thickness at the mid-plane's value, to give
    the thickness mean (units of h)."""
    return 0.5 * row["options"]["thickness"] * (1 - row["J_over_Je"] / row["J_mid_over_Je"])


def recovery_depth(row: dict, fraction: float = 0.5) -> float:
    """The depth from the free face (units of h) at which the local J*(x3) has recovered
    ``fraction`` of the way from its value on the level next to the face to the mid-plane's
    (linear between the levels); NaN where it never does."""
    half = 0.5 * row["options"]["thickness"]
    x3, J = np.array(row["x3"]) * half, np.array(row["J_x3"])
    depth, values = (half - x3)[::-1], J[::-1]  # from the face inward
    if len(values) < 3:
        return math.nan
    target = values[1] + fraction * (J[0] - values[1])
    for k in range(1, len(values) - 1):
        a, b = values[k] - target, values[k + 1] - target
        if a <= 0 <= b or b <= 0 <= a:
            return float(depth[k] + (depth[k + 1] - depth[k]) * (0 - a) / (b - a) if b != a else depth[k])
    return math.nan


REFERENCE_LABELS = ("all-3D", "inner reference", "inner reference, band 5/6",
                    *(f"{lever.label}, band 5/6" for lever in LEVERS.values()), "default")
"""The references of the lever table, in order of preference: the all-3D solve (the lever part), the
inner lever's richer solves (the inner part: order 4/5 with 5/6 in the inner tier; 3/4 with 5/6 where
that does not fit the machine), the other levers' (their parts: 5/6 in the inner tier), the default
(the supg part's cases of the default with both SUPG caps: the in-plane cap's change)."""


def lever_bar_table(runs: dict[str, dict]) -> dict[str, dict[tuple, float]]:
    """Each lever's bars by case, {label: {(faces, t/h, Pe): bar}}: :func:`inner_bars`, and for the
    levers of ``sheet_scale.LEVERS`` :func:`layered_bars` (their x3 layers checked) or
    :func:`lever_bars`, from their own checks (other runs of a part at a case, as the SUPG lever's
    comparison with the layer cap, are not in a bar)."""
    return {"inner lever": inner_bars(runs),
            **{lever.label: (layered_bars if lever.layered else lever_bars)(runs, part, lever.label,
                                                                            tuple(lever.checks))
               for part, lever in LEVERS.items()}}


def lever_rows(runs: dict[str, dict]) -> list[dict]:
    """The lever table: each run of the lever, inner and ``sheet_scale.LEVERS`` parts with its error against the
    reference of its case (:data:`REFERENCE_LABELS`, the first that ran; else the richest run, named)
    and, for the levers themselves, their bar (:func:`lever_bar_table`).  The
    runs of each part are compared within their part: their meshes differ."""
    rows = []
    by_case: dict[tuple, list[tuple[str, dict]]] = {}
    for part in ("lever", "inner", *LEVERS):
        for label, options in cases(part):
            key = json.dumps(options, sort_keys=True)
            if key in runs:
                by_case.setdefault((part, options["thickness"], options["Pe"], options["faces"]), []).append(
                    (label, runs[key]))
    bars = lever_bar_table(runs)
    for (_, t, pe, faces), items in by_case.items():
        solved = [(label, r) for label, r in items if "error" not in r]
        if not solved:
            continue
        preferred = [item for name in REFERENCE_LABELS for item in solved if item[0] == name]
        ref_label, ref = preferred[0] if preferred else max(solved, key=lambda item: item[1]["ndof"])
        for label, r in items:
            ok = "error" not in r
            rows.append({"thickness": t, "Pe": pe, "faces": faces, "t_over_lss": t * pe, "variant": label,
                         "orders": r.get("orders", ""), "layers": r.get("layers"), "ndof": r.get("ndof"),
                         "J_over_Je": r.get("J_over_Je"), "reference": ref_label,
                         "error": r["J_over_Je"] - ref["J_over_Je"] if ok else None,
                         "bar": bars.get(label, {}).get((faces, t, pe)),
                         "peak_rss_gib": r["peak_rss_gib"], "cpu_s": r["cpu_s"], "wall_s": r["process_s"],
                         "memory_estimate_gib": r.get("memory_estimate_gib"), "failed": r.get("error", "")})
    return rows


def inner_bars(runs: dict[str, dict]) -> dict[tuple, float]:
    """The inner lever's discretisation bar at each case where it was checked, {(faces, t/h, Pe): bar}:
    the larger of its difference from the case's reference (the richer orders on its mesh) and its
    change on the neighbouring mesh (tip_maxh 0.08 for 0.1), where each ran."""
    lever_key = {"thickness", "Pe", "faces", *INNER}
    by_case: dict[tuple, dict[str, float]] = {}
    for label, options in cases("inner"):
        run = runs.get(json.dumps(options, sort_keys=True))
        if run is None or "error" in run or "outer 1/2" in label:  # the outer-order check is not the lever
            continue
        by_case.setdefault((options["faces"], options["thickness"], options["Pe"]), {})[label] = run["J_over_Je"]
    for r in runs.values():  # the lever itself at each case (the law part's runs too)
        o = r["options"]
        if "error" not in r and set(o) == lever_key and all(o[k] == v for k, v in INNER.items()):
            by_case.setdefault((o["faces"], o["thickness"], o["Pe"]), {})["inner lever"] = r["J_over_Je"]
    bars = {}
    for key, js in by_case.items():
        if "inner lever" not in js:
            continue
        changes = [abs(js[name] - js["inner lever"]) for name in js if name != "inner lever"]
        if changes:
            bars[key] = max(changes)
    return bars


def inplane_error(pe: float) -> float:
    """The in-plane error of the inner lever's plane at the sheet's Pe, over its neighbouring meshes
    too (:func:`ngcrack.models.sheet_choice.inplane_error` with ``worst``: the 2D proxies of
    benchmarks/sheet_inplane.py)."""
    from ngcrack.models.sheet_choice import inplane_error as table_error

    return table_error("inner lever", pe, worst=True)


def point_bar(bars: dict[tuple, float], faces: str, t: float, pe: float) -> tuple[float, str]:
    """The bar of a law point: the larger of its 3D checks (:func:`inner_bars`: its own where it was
    checked, else the largest checked at its t/h, either face case, else the largest checked anywhere)
    and the in-plane error of its Pe (:func:`inplane_error`); with where it came from."""
    proxy = inplane_error(pe)
    if (faces, t, pe) in bars:
        checked, source = bars[(faces, t, pe)], "own"
    elif same := [b for (_, tc, _), b in bars.items() if tc == t]:
        checked, source = max(same), f"largest at t/h = {t:g}"
    else:
        checked, source = max(bars.values(), default=math.nan), "largest checked"
    return (checked, source) if checked >= proxy else (proxy, "in-plane (2D proxies)")


def _case_values(runs: dict[str, dict], part: str) -> dict[tuple, dict[str, float]]:
    """J*/J_e of the runs of ``part`` by case and label, {(faces, t/h, Pe): {label: J}}."""
    by_case: dict[tuple, dict[str, float]] = {}
    for name, options in cases(part):
        run = runs.get(json.dumps(options, sort_keys=True))
        if run is not None and "error" not in run:
            by_case.setdefault((options["faces"], options["thickness"], options["Pe"]), {})[name] = run["J_over_Je"]
    return by_case


def lever_bars(runs: dict[str, dict], part: str, label: str, checks: tuple[str, ...]) -> dict[tuple, float]:
    """A lever's bar at each case of ``part`` where it was checked, {(faces, t/h, Pe): bar}: the largest
    of its changes to its checks of that case (the runs labelled ``label + ", " + check`` for each of
    ``checks``: its richer solve on the same mesh, the neighbouring mesh)."""
    mine = {f"{label}, {check}" for check in checks}
    return {key: max(abs(js[name] - js[label]) for name in js if name in mine)
            for key, js in _case_values(runs, part).items() if label in js and mine & set(js)}


def layered_bars(runs: dict[str, dict], part: str, label: str, checks: tuple[str, ...]) -> dict[tuple, float]:
    """A 5-layer lever's bar at each case where it was checked, {(faces, t/h, Pe): bar}: its own
    (:func:`lever_bars` of its checks but the x3 one: its richer solve on the same mesh, the neighbouring
    mesh) plus the x3 check, its difference from the same settings on 7 layers (``label + ", 7 layers"``:
    a different error, so added, where it ran)."""
    seven = f"{label}, 7 layers"
    own = lever_bars(runs, part, label, tuple(check for check in checks if check not in LAYERS_CHECK))
    values = _case_values(runs, part)
    return {key: bar + abs(values[key][label] - values[key][seven])
            for key, bar in own.items() if seven in values[key]}


CHOICE_VARIANTS = {"inner lever": ("core 1 + inner 4/5", "inner"),
                   **{lever.label: (lever.variant, part) for part, lever in LEVERS.items()}}
"""The levers of benchmarks/sheet_scale.py in the choice table: label -> (the table's variant, the part)."""


def choice_rows(runs: dict[str, dict]) -> list[dict]:
    """The choice table's rows of the levers of :data:`CHOICE_VARIANTS` (ngcrack/models/sheet_choice_table.csv,
    written by benchmarks/sheet_choice.py --table): for each two neighbouring t/l_ss where a lever was
    checked against its references, the band between them with the larger 3D bar (:func:`inner_bars`,
    :func:`layered_bars`, :func:`lever_bars`), dofs and memory factor (peak over the memory estimate) of its
    ends, one row for each thinnest sheet (``t_over_h_low``: the row holds from it up) with the points
    no thinner than it, so that a lever that fails on the thinnest sheet measured still serves the
    thicker ones.  Its
    in-plane error is not in it: the choice takes it at the problem's Pe
    (ngcrack.models.sheet_choice.row_error)."""
    rows = []
    table = lever_bar_table(runs)
    for label, (variant, part) in CHOICE_VARIANTS.items():
        bars = table[label]
        settings = dict(INNER if part == "inner" else LEVERS[part].settings)
        at: dict[float, list[dict]] = {}
        for name, options in cases(part):
            run = runs.get(json.dumps(options, sort_keys=True))
            key = (options["faces"], options["thickness"], options["Pe"])
            if name != label or run is None or "error" in run or key not in bars:
                continue
            at.setdefault(round(options["thickness"] * options["Pe"], 9), []).append(
                {"bar": bars[key], "ndof": run["ndof"], "factor": run["peak_rss_gib"] / run["memory_estimate_gib"],
                 "faces": options["faces"], "thickness": options["thickness"]})
        ends = sorted(at)
        for lo, hi in zip(ends, ends[1:]):
            for floor in sorted({p["thickness"] for p in at[lo] + at[hi]}):  # a row for each thinnest sheet
                low, high = ([p for p in at[x] if p["thickness"] >= floor] for x in (lo, hi))
                if not low or not high or (rows and rows[-1]["variant"] == variant and rows[-1]["points"] ==
                                           len(low + high) and rows[-1]["t_over_lss_low"] == lo):
                    continue  # an end without a point this thick; or the same points as the row before
                both = low + high
                rows.append({"variant": variant, "t_over_lss_low": lo, "t_over_lss_high": hi,
                             "error": max(p["bar"] for p in both), "ndof": max(p["ndof"] for p in both),
                             "memory_factor": max(p["factor"] for p in both), "points": len(both),
                             "faces": "+".join(sorted({p["faces"] for p in both})), "t_over_h_low": floor,
                             **settings})
    return rows


def law_rows(runs: dict[str, dict]) -> list[dict]:
    """The law's points: the lever's runs of the law part, with f of the mean and of the mid-plane
    against the 2D strips, and the surface layer's widths."""
    points = [runs[json.dumps(o, sort_keys=True)] for _, o in cases("law") if json.dumps(o, sort_keys=True) in runs]
    points = [p for p in points if "error" not in p]
    strips = strip_values(sorted({(p["options"]["faces"], p["options"]["Pe"]) for p in points}))
    bars = inner_bars(runs)
    rows = []
    for p in points:
        o = p["options"]
        ps, pe = strips[f"{o['faces']} {o['Pe']:g}"]
        t, lss = o["thickness"], 1.0 / o["Pe"]
        width, depth = surface_width(p), recovery_depth(p)
        f_mean = (ps - p["J_over_Je"]) / (ps - pe)
        bar, source = point_bar(bars, o["faces"], t, o["Pe"])
        f_error = bar / (ps - pe)
        rows.append({"faces": o["faces"], "thickness": t, "Pe": o["Pe"], "t_over_lss": t / lss,
                     "J_over_Je": p["J_over_Je"], "J_mid_over_Je": p["J_mid_over_Je"], "J_plane_stress": ps,
                     "J_plane_strain": pe, "f_mean": f_mean, "f_error": f_error,
                     "J_bar": bar, "J_bar_source": source,
                     "f_mid": (ps - p["J_mid_over_Je"]) / (ps - pe), "one_minus_f": 1 - f_mean,
                     "deficit_width_over_lss": width / lss, "deficit_width_over_t": width / t,
                     "recovery_depth_over_lss": depth / lss, "ndof": p["ndof"], "layers": p["layers"],
                     "peak_rss_gib": p["peak_rss_gib"], "cpu_s": p["cpu_s"], "wall_s": p["process_s"]})
    return rows


def fit(points: list[dict], key: str = "one_minus_f") -> dict:
    """Least squares of log(key) = log A - b log(t/l_ss): b, its standard error, A and the largest
    residual (in log)."""
    x = np.log([p["t_over_lss"] for p in points])
    y = np.log([p[key] for p in points])
    if len(points) < 2 or np.ptp(x) == 0:
        return {}
    slope, intercept = np.polyfit(x, y, 1)
    resid = y - (intercept + slope * x)
    se = (math.sqrt(float(resid @ resid) / (len(x) - 2) / float(((x - x.mean()) ** 2).sum()))
          if len(x) > 2 else math.nan)
    return {"exponent": -float(slope), "exponent_se": se, "A": math.exp(float(intercept)),
            "largest_residual": float(np.abs(resid).max()), "points": len(points),
            "t_over_lss_low": float(math.exp(x.min())), "t_over_lss_high": float(math.exp(x.max()))}


def fit_rows(law: list[dict]) -> list[dict]:
    """The law of 1 - f (and of the deficit width over l_ss) for each face case: at each thickness,
    pooled, and the local exponents between neighbouring points of one thickness."""
    rows = []
    for faces in ("immersed", "not-immersed"):
        mine = [r for r in law if r["faces"] == faces and r["one_minus_f"] > 0]
        for t in sorted({r["thickness"] for r in mine}):
            curve = sorted((r for r in mine if r["thickness"] == t), key=lambda r: r["t_over_lss"])
            for a, b in zip(curve, curve[1:]):
                rows.append({"faces": faces, "kind": "local", "thickness": t, "t_over_lss_low": a["t_over_lss"],
                             "t_over_lss_high": b["t_over_lss"], "points": 2,
                             "exponent": -math.log(b["one_minus_f"] / a["one_minus_f"])
                             / math.log(b["t_over_lss"] / a["t_over_lss"])})
            if len(curve) >= 2:
                rows.append({"faces": faces, "kind": "fit", "thickness": t, **fit(curve)})
        if len({r["thickness"] for r in mine}) > 1:
            rows.append({"faces": faces, "kind": "fit, pooled", "thickness": "", **fit(mine)})
    return rows


def write_all(runs: dict[str, dict]) -> None:
    lever = lever_rows(runs)
    law = law_rows(runs)
    write_rows(RESULTS / "sheet_scale.csv", lever)
    write_rows(RESULTS / "sheet_scale_law.csv", law)
    write_rows(RESULTS / "sheet_scale_fit.csv", fit_rows(law))
    write_rows(PACKAGE, [{k: r[k] for k in ("faces", "thickness", "Pe", "t_over_lss", "J_over_Je", "J_plane_stress",
                                            "J_plane_strain", "f_mean", "f_error")} for r in law])
    (RESULTS / "sheet_scale_machine.json").write_text(json.dumps(machine_info(
        source="benchmarks/sheet_scale.py", note="2 cores shared with other sessions: wall times are upper bounds; "
        "cpu_s is the solving subprocess's user + system time, peak_rss_gib its maximum resident set"),
        indent=1) + "\n")
    for row in lever + law:
        print({k: (f"{v:.5g}" if isinstance(v, float) else v) for k, v in row.items()})
