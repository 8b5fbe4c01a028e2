"""The map: when is plane stress right?  J*/J_e of the 3D sheet (thickness mean and mid-plane)
against Pe for several thicknesses t/h and both face cases, beside the plane-stress strip at the
same Pe and the plane-strain strip at the matched Pe/(2(1-nu)) (the same mobility), and the same
against t/l_ss = Pe t/h; the criterion "plane stress holds within 1 % (and 1e-3) while
t/l_ss < X", X measured.

The points are those of ``ngcrack figure sheet`` (:func:`ngcrack.studies.figures.sheet_rows`),
solved through the sweep engine into benchmarks/results/sheet_map.h5 (resumable; a sheet that
does not fit in memory is stored as failed with its estimate), the strips at their default
discretisation; ``ngcrack figure sheet --store benchmarks/results/sheet_map.h5`` draws them.
Writes benchmarks/results/sheet_map.csv (+ _machine.json, + sheet_map_criterion.json; with the far end of
benchmarks/sheet_large.py, t/l_ss up to 1000, where the map's own discretisation needs more than
10 GiB) and the
same rows into the package, ngcrack/io/data/sheet_map.csv (ngcrack.io.tables.sheet_fraction).

    OPENBLAS_NUM_THREADS=1 python benchmarks/sheet_map.py
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import ngcrack as nc
from ngcrack.io.tables import SHEET_MAP_NAME, source_data_dir
from ngcrack.studies.figures import FACES, FigureContext, sheet_row, sheet_rows
from results_io import machine_info, write_rows  # benchmarks/ is on sys.path

RESULTS = Path(__file__).parent / "results"


def criterion(rows, relative: float | None = 0.01, absolute: float | None = None) -> dict:
    """The largest t/l_ss below which every solved sheet is within ``relative`` (or ``absolute``)
    of the plane-stress strip, and the smallest t/l_ss at which one is not."""
    ok, bad = [], []
    for row in rows:
        if not math.isfinite(row["J_over_Je"]):
            continue
        gap = abs(row["plane_stress_gap"])
        limit = absolute if absolute is not None else relative * row["J_plane_stress"]
        (ok if gap <= limit else bad).append(row["t_over_lss"])
    first_bad = min(bad) if bad else math.inf
    holds = max([x for x in ok if x < first_bad], default=0.0)
    return {"holds_up_to_t_over_lss": holds, "first_violation_t_over_lss": first_bad,
            "relative": relative if absolute is None else None, "absolute": absolute,
            "points": len(ok) + len(bad)}


def large_rows(rows) -> list[dict]:
    """The far end of the map (benchmarks/sheet_large.py: order 3/4, coarser layers), as rows like
    :func:`sheet_rows`' with the strips of the map's own rows at the same Pe and faces."""
    path = RESULTS / "sheet_large_runs.jsonl"
    if not path.exists():
        return []
    strips = {(r["faces"], r["Pe"]): (r["J_plane_stress"], r["J_plane_strain"]) for r in rows}
    out = []
    for line in path.read_text().splitlines():
        run = json.loads(line)
        o = run["options"]
        if "error" in run or (o["faces"], o["Pe"]) not in strips:
            continue
        problem = nc.SheetProblem(peclet=o["Pe"], thickness=o["thickness"], faces=o["faces"])
        row = sheet_row(problem, {k: run[k] for k in ("J_over_Je", "J_mid_over_Je", "J_surface_over_Je")},
                        *strips[o["faces"], o["Pe"]], status="ok", error=None, ndof=run["ndof"],
                        wall_s=run["wall_s"], flagged=bool(run["flags"]),
                        discretization="order 3/4, coarser layers (benchmarks/sheet_large.py)")
        out.append(row)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--store", default=str(RESULTS / "sheet_map.h5"))
    parser.add_argument("--quick", action="store_true", help="the quick map of ngcrack figure sheet --quick")
    args = parser.parse_args()
    ctx = FigureContext(store=args.store, quick=args.quick, progress=True)
    try:
        rows = sheet_rows(ctx)
    finally:
        ctx.close()
    if not args.quick:  # the far end replaces the points the map's 10 GiB refused
        far = large_rows(rows)
        done = {(r["faces"], r["thickness"], r["Pe"]) for r in far}
        rows = [r for r in rows if (r["faces"], r["thickness"], r["Pe"]) not in done] + far
        rows.sort(key=lambda r: (r["faces"] != "immersed", r["Pe"], r["thickness"]))
    for row in rows:  # the free face's local J* does not converge (the corner singularity): null, never a number
        row["J_surface_over_Je"] = None
    name = "sheet_map_quick" if args.quick else "sheet_map"
    write_rows(RESULTS / f"{name}.csv", rows)
    if not args.quick:  # the map ngcrack ships (ngcrack.io.tables.sheet_fraction: toughness with a thickness)
        write_rows(source_data_dir() / SHEET_MAP_NAME, rows)
    crit = {faces: {"1%": criterion([r for r in rows if r["faces"] == faces]),
                    "1e-3": criterion([r for r in rows if r["faces"] == faces], relative=None, absolute=1e-3)}
            for faces in FACES}
    (RESULTS / f"{name}_criterion.json").write_text(json.dumps(crit, indent=1) + "\n")
    (RESULTS / f"{name}_machine.json").write_text(json.dumps(machine_info(
        discretization=ctx.sheet_disc().to_dict()), indent=1) + "\n")
    if not args.quick:  # the docs' picture: the map with its far end
        from ngcrack.plotting.figures import draw_sheet_map, place_legends

        fig = draw_sheet_map(FigureContext(store=args.store), rows)
        fig.tight_layout()
        place_legends(fig)
        fig.savefig(Path(__file__).resolve().parent.parent / "docs" / "images" / "fig_sheet.png", dpi=110)
    for row in rows:
        print({k: (f"{v:.5g}" if isinstance(v, float) else v) for k, v in row.items()})
    print(json.dumps(crit, indent=1))


if __name__ == "__main__":
    main()
