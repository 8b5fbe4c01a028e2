"""The sheet map over nu from the solves of benchmarks/sheet_nu_runs.py: f(t/l_ss) for each nu and
face case, the criteria (plane stress holds below, plane strain above, which t/l_ss), and the
checks of the interpolation in nu.

Writes benchmarks/results/sheet_nu_map.csv (one row per solved point, the columns of the map's
rows, :func:`ngcrack.studies.figures.sheet_row`, with nu, the discretisation and the cost), the
same rows into the package (ngcrack/io/data/sheet_map_nu.csv: ngcrack.io.sheetmap.sheet_map, which
``ngcrack toughness`` uses), sheet_nu_criterion.json, sheet_nu_check.csv (f at each point of a nu
computed directly against its interpolation from the other nu, with the bar) and
sheet_nu_machine.json.  Whatever points the runs file holds are used: more t/l_ss or nu need no
change here.  docs/_ext/ngcrack_generated.py renders the tables on the sheet page.

    OPENBLAS_NUM_THREADS=1 python benchmarks/sheet_nu_map.py
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from results_io import machine_info, write_rows  # benchmarks/ is on sys.path
from sheet_nu_runs import MAP_VARIANT, RUNS, SHIFT_VARIANT, VARIANTS, done_runs

RESULTS = Path(__file__).parent / "results"
RELATIVE = 0.01
ABSOLUTE = 1e-3


def map_rows() -> list[dict]:
    """One row per solved point of the runs file (a failed one with its error)."""
    import ngcrack as nc
    from ngcrack.studies.figures import sheet_row

    rows = []
    for run in done_runs().values():
        p = run["point"]
        problem = nc.SheetProblem(peclet=p["Pe"], thickness=p["thickness"], faces=p["faces"], poisson_ratio=p["nu"])
        extra = {"nu": p["nu"], "variant": p["variant"], "in_map": p["variant"] == MAP_VARIANT,
                 "settings": json.dumps(VARIANTS[p["variant"]]),
                 "status": "failed" if "error" in run else "ok", "error": run.get("error", ""),
                 "ndof": run.get("ndof"), "peak_rss_gib": run["peak_rss_gib"], "cpu_s": run["cpu_s"],
                 "wall_s": run["process_s"]}
        if "error" in run:
            values = {"J_over_Je": math.nan, "J_mid_over_Je": math.nan}
            rows.append(sheet_row(problem, values, math.nan, math.nan, **extra))
            continue
        values = {"J_over_Je": run["J_over_Je"], "J_mid_over_Je": run["J_mid_over_Je"]}
        rows.append(sheet_row(problem, values, run["J_plane_stress"], run["J_plane_strain"], **extra))
    prefer_inner(rows)
    first = ["nu", "faces", "thickness", "Pe", "t_over_lss"]
    rows = [{k: r[k] for k in first + [k for k in r if k not in first]} for r in rows]
    return sorted(rows, key=lambda r: (r["nu"], r["faces"] != "immersed", r["variant"], r["t_over_lss"],
                                       r["thickness"]))


def prefer_inner(rows: list[dict]) -> None:
    """Mark the map's rows (``in_map``): at each point (faces, t/h, Pe) where every nu the map's variant
    solved has the inner lever's solve too (benchmarks/sheet_nu_runs.py, SHIFT_CHECK), the inner lever's
    rows, else the map's variant's.  One discretisation for every nu at a point, so the shift in nu is
    taken within it; the inner lever where it ran, because the coarse plane's shift is off by up to 0.01
    at nu = 0.45 and Pe = 1e3 (:func:`shift_checks`)."""
    solved: dict[tuple, dict[str, set]] = {}
    for r in rows:
        if r["status"] == "ok" and r["variant"] in (MAP_VARIANT, SHIFT_VARIANT):
            solved.setdefault((r["faces"], r["thickness"], r["Pe"]), {}).setdefault(r["variant"], set()).add(r["nu"])
    inner = {k for k, v in solved.items() if v.get(MAP_VARIANT, set()) <= v.get(SHIFT_VARIANT, set())}
    for r in rows:
        chosen = SHIFT_VARIANT if (r["faces"], r["thickness"], r["Pe"]) in inner else MAP_VARIANT
        r["in_map"] = r["variant"] == chosen


def _crossing(points: list[tuple[float, float]], limit_of) -> float | None:
    """The t/l_ss where the gap g(t/l_ss) (ascending points) first reaches its limit, interpolated
    log-log between the last point below and the first above (None if it never does)."""
    for (x0, g0), (x1, g1) in zip(points, points[1:]):
        l0, l1 = limit_of(x0), limit_of(x1)
        if g0 <= l0 and g1 > l1:
            if g0 <= 0:
                return x0
            a0, a1 = math.log(g0 / l0), math.log(g1 / l1)
            return float(math.exp(math.log(x0) + (0 - a0) / (a1 - a0) * (math.log(x1) - math.log(x0))))
    return None


def criterion(rows: list[dict], toward: str, relative: float | None, absolute: float | None) -> dict:
    """Plane stress (``toward`` "stress": the thickness mean within ``relative`` of the plane-stress
    strip, or within ``absolute``) holds up to which t/l_ss; plane strain (``toward`` "strain")
    from which t/l_ss on.  Over the solved points of ``rows`` (one nu, one face case, every t/h)."""
    key = "J_plane_stress" if toward == "stress" else "J_plane_strain"
    pts = sorted((r["t_over_lss"], abs(r["J_over_Je"] - r[key]), r[key]) for r in rows if math.isfinite(r["J_over_Je"]))
    def ok(gap, J):
        return gap <= (absolute if absolute is not None else relative * J)
    good = [x for x, g, J in pts if ok(g, J)]
    bad = [x for x, g, J in pts if not ok(g, J)]
    out = {"relative": relative, "absolute": absolute, "points": len(pts),
           "t_over_lss_computed": [min(x for x, *_ in pts), max(x for x, *_ in pts)] if pts else None}
    if toward == "stress":
        first_bad = min(bad) if bad else math.inf
        out["holds_up_to_t_over_lss"] = max([x for x in good if x < first_bad], default=0.0)
        out["first_violation_t_over_lss"] = first_bad
        # the crossing along the mean over thicknesses at each t/l_ss (the gap grows with t/l_ss)
        by_x: dict[float, list] = {}
        for x, g, J in pts:
            by_x.setdefault(x, []).append((g, J))
        mean = [(x, max(g for g, _ in v)) for x, v in sorted(by_x.items())]
        Js = {x: min(J for _, J in v) for x, v in by_x.items()}
        out["crossing_t_over_lss"] = _crossing(mean, lambda x: absolute if absolute is not None else relative * Js[x])
    else:
        last_bad = max(bad) if bad else 0.0
        out["holds_from_t_over_lss"] = min([x for x in good if x > last_bad], default=math.inf)
        out["last_violation_t_over_lss"] = last_bad
    return out


def criteria(rows: list[dict]) -> dict:
    """{nu: {faces: {"plane stress 1%", "plane stress 1e-3", "plane strain 1%"}}} over the rows of the
    map's own variant (``in_map``)."""
    out: dict = {}
    for nu in sorted({r["nu"] for r in rows}):
        for faces in ("immersed", "not-immersed"):
            these = [r for r in rows if r["nu"] == nu and r["faces"] == faces and r["in_map"]]
            if these:
                out.setdefault(f"{nu:g}", {})[faces] = {
                    "plane stress 1%": criterion(these, "stress", RELATIVE, None),
                    "plane stress 1e-3": criterion(these, "stress", None, ABSOLUTE),
                    "plane strain 1%": criterion(these, "strain", RELATIVE, None)}
    return out


def checks(rows: list[dict]) -> list[dict]:
    """Each solved point of a nu strictly inside the computed range, against the interpolation in
    nu from the map without that nu (leave one out): f there computed (the map's f at nu = 0.2414
    plus the shift computed at that nu) against the interpolated f, and the bar of the
    interpolation; the variant against the default at the same point where both were solved."""
    from ngcrack.io.sheetmap import SheetMap
    from ngcrack.io.tables import sheet_fraction

    base = sheet_fraction()
    full = SheetMap(base=base, rows=tuple((r["nu"], r["faces"], r["thickness"], r["t_over_lss"], r["f_mean"])
                                          for r in rows if r["status"] == "ok" and r["in_map"]))
    out = []
    for faces in ("immersed", "not-immersed"):
        nus = full.nus(faces)
        for nu in nus[1:-1]:
            if abs(nu - base.poisson_ratio) < 1e-9:
                continue
            without = SheetMap(base=base, rows=tuple(r for r in full.rows if abs(r[0] - nu) > 1e-9))
            for n, fc, t, x, _ in full.rows:
                if fc != faces or abs(n - nu) > 1e-9:
                    continue
                direct = base(faces, x, t)[0] + full.shift(faces, nu, x, t)[0]
                f_int, bar, _ = without(faces, x, t, nu)
                f_base, bar_base, _ = base(faces, x, t)
                out.append({"check": "interpolation in nu (leave one out)", "nu": nu, "faces": faces, "thickness": t,
                            "t_over_lss": x, "f_computed": direct, "f_interpolated": f_int,
                            "difference": f_int - direct, "interpolation_bar": bar - bar_base,
                            "within_bar": abs(f_int - direct) <= bar - bar_base + 1e-12})
    by_point = {}
    for r in rows:
        by_point.setdefault((r["nu"], r["faces"], r["thickness"], r["Pe"]), {})[r["variant"]] = r
    for (nu, faces, t, pe), v in sorted(by_point.items()):
        if "default" in v and MAP_VARIANT in v:
            d = v.pop("default")
            for name, r in ((MAP_VARIANT, v[MAP_VARIANT]),):
                out.append({"check": f"{name} against the default", "nu": nu, "faces": faces, "thickness": t,
                            "t_over_lss": t * pe, "J_variant": r["J_over_Je"], "J_default": d["J_over_Je"],
                            "difference": r["J_over_Je"] - d["J_over_Je"], "f_variant": r["f_mean"],
                            "f_default": d["f_mean"]})
    out += shift_checks(by_point)
    return out


def shift_checks(by_point: dict) -> list[dict]:
    """The map's shift in nu, Delta = f(nu) - f(0.2414), against the same shift solved with the inner
    lever (benchmarks/sheet_nu_runs.py, SHIFT_CHECK) at each point where both ran: what is left of the
    map's in-plane error after the shift's cancellation, against the map's bar of the shift there."""
    from ngcrack.io.sheetmap import sheet_map

    shipped = sheet_map()
    out = []
    for (nu, faces, t, pe), v in sorted(by_point.items()):
        ref = by_point.get((0.2414, faces, t, pe), {})
        names = (MAP_VARIANT, SHIFT_VARIANT)
        if abs(nu - 0.2414) < 1e-9 or not all(n in v and n in ref for n in names):
            continue
        if any(r[n]["status"] != "ok" for r in (v, ref) for n in names):
            continue
        shift = {n: v[n]["f_mean"] - ref[n]["f_mean"] for n in names}
        _, bar, _ = shipped(faces, t * pe, t, nu)
        out.append({"check": "the shift in nu, inner lever against the map's variant", "nu": nu, "faces": faces,
                    "thickness": t, "t_over_lss": t * pe, "shift_map": shift[MAP_VARIANT],
                    "shift_inner": shift[SHIFT_VARIANT], "difference": shift[MAP_VARIANT] - shift[SHIFT_VARIANT],
                    "f_map_0.2414": ref[MAP_VARIANT]["f_mean"], "f_inner_0.2414": ref[SHIFT_VARIANT]["f_mean"],
                    "f_bar": bar, "within_bar": abs(shift[MAP_VARIANT] - shift[SHIFT_VARIANT]) <= bar})
    return out


def draw(rows: list[dict], path: Path) -> None:
    """f of the thickness mean against t/l_ss, one line per nu and t/h, one panel per face case."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(9, 3.8), sharey=True)
    nus = sorted({r["nu"] for r in rows})
    colors = dict(zip(nus, plt.cm.viridis([i / max(1, len(nus) - 1) for i in range(len(nus))])))
    for ax, faces in zip(axes, ("immersed", "not-immersed")):
        for nu in nus:
            for t, style in ((0.1, "o-"), (1.0, "s--")):
                pts = sorted((r["t_over_lss"], r["f_mean"]) for r in rows if r["in_map"] and r["nu"] == nu
                             and r["faces"] == faces and r["thickness"] == t and math.isfinite(r["f_mean"]))
                if pts:
                    ax.plot(*zip(*pts), style, color=colors[nu], ms=4,
                            label=f"nu = {nu:g}, t/h = {t:g}" if faces == "immersed" else None)
        ax.set_xscale("log")
        ax.set_xlabel("t / l_ss")
        ax.set_title(f"{faces} faces")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("f (0: plane stress, 1: plane strain)")
    fig.legend(loc="lower center", ncol=5, fontsize=7, frameon=False)
    fig.tight_layout(rect=(0, 0.14, 1, 1))
    fig.savefig(path, dpi=110)


def main():
    from ngcrack.io.sheetmap import SHEET_MAP_NU_NAME
    from ngcrack.io.tables import source_data_dir

    rows = map_rows()
    write_rows(RESULTS / "sheet_nu_map.csv", rows)
    shipped = [r for r in rows if r["in_map"]]  # the map's own variant: one discretisation for every nu
    write_rows(source_data_dir() / SHEET_MAP_NU_NAME, shipped)
    crit = criteria(rows)
    (RESULTS / "sheet_nu_criterion.json").write_text(json.dumps(crit, indent=1) + "\n")
    write_rows(RESULTS / "sheet_nu_check.csv", checks(rows))
    draw(rows, Path(__file__).resolve().parent.parent / "docs" / "images" / "fig_sheet_nu.png")
    cpu = sum(r["cpu_s"] for r in rows)
    (RESULTS / "sheet_nu_machine.json").write_text(json.dumps(machine_info(
        runs=str(RUNS.name), points=len(rows), cpu_s_total=cpu,
        peak_rss_gib_max=max(r["peak_rss_gib"] for r in rows)), indent=1) + "\n")
    print(f"{len(rows)} points, {cpu / 60:.1f} min CPU")
    print(json.dumps(crit, indent=1))


if __name__ == "__main__":
    main()
