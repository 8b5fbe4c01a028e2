"""Cheaper discretisations of the 3D sheet against the all-3D default at the same accuracy: dofs,
peak memory and time of each, one subprocess per solve (its peak resident set from wait4).

Levers: the in-plane 2D base mesh coarser away from the front (``maxh``, ``tip_maxh``; the 3D
effect lives within a few t and l_ss of the front), coarser x3 layers (``surface_layer``,
``layer_ratio``, ``max_layers``), the order.  Each case's reference is its richest admitted solve
or, where that needs more memory than this machine's budget for one solve, the value given in
``REFERENCES`` (with its source).  Writes benchmarks/results/sheet_choice.csv (+ _machine.json) and
the raw runs (sheet_choice_runs.jsonl: a rerun skips the runs already there).  The rows that meet
the tolerance with the safety factor go to ngcrack/models/sheet_choice_table.csv (``--table``).

    OPENBLAS_NUM_THREADS=1 python benchmarks/sheet_choice.py [--table]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

from ngcrack.models.sheet_choice import CHOICE_KNOBS
from results_io import last_line, machine_info, run_measured, write_rows  # benchmarks/ is on sys.path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
RESULTS = Path(__file__).parent / "results"
RUNS = RESULTS / "sheet_choice_runs.jsonl"
TABLE = Path(__file__).parent.parent / "ngcrack" / "models" / "sheet_choice_table.csv"
SAFETY = 3.0
MEMORY_LIMIT = 8.0  # GiB of one solve on this shared machine
CASES = [  # (t/h, Pe, faces)
    (0.05, 4000.0, "immersed"),     # t/l_ss = 200: the default needs 11.4 GiB
    (0.2, 10.0, "not-immersed"),    # t/l_ss = 2
    (1.0, 20.0, "immersed"),        # t/l_ss = 20
]
REFERENCES = {  # J*/J_e of cases whose reference solve exceeds MEMORY_LIMIT here
    (0.05, 4000.0, "immersed"): (0.69117, "default order 3/4 (mu/u), 246850 dofs, 11.4 GiB estimate: "
                                          "the value reported for it, not re-run here"),
    (0.2, 10.0, "not-immersed"): (0.8014046193888983, "order 4/5 (mu/u), sheet_convergence.csv"),
    (1.0, 20.0, "immersed"): (0.7670762098191947, "order 3/4, finer layers, sheet_convergence.csv"),
}
VARIANTS = {
    "order 2/3": {"order": 2},
    "plane coarse": {"maxh": 1.0, "tip_maxh": 0.1},
    "plane coarse + layers coarse": {"maxh": 1.0, "tip_maxh": 0.1, "surface_layer": 0.25, "layer_ratio": 0.3},
    "plane coarse + 5 layers": {"maxh": 1.0, "tip_maxh": 0.1, "max_layers": 5, "layer_ratio": 0.25},
    "maxh 1 + 5 layers": {"maxh": 1.0, "max_layers": 5, "layer_ratio": 0.25},
    "maxh 1": {"maxh": 1.0},
    "5 layers": {"max_layers": 5, "layer_ratio": 0.25},
}


def one(options: dict) -> dict:
    """Solve one sheet in this process; the JSON-able row."""
    from ngcrack.inputs.sheet import SheetDiscretization, SheetProblem
    from ngcrack.models.sheet import solve_sheet

    problem = SheetProblem(peclet=options["Pe"], thickness=options["thickness"], faces=options["faces"])
    knobs = {k: v for k, v in options.items() if k not in ("Pe", "thickness", "faces")}
    disc = SheetDiscretization(memory_limit_gib=MEMORY_LIMIT, **knobs)
    t0 = time.perf_counter()
    result = solve_sheet(problem, disc, keep_solution=False)
    return {"J_over_Je": result.J_over_Je, "J_mid_over_Je": result.front.J_mid, "ndof": result.ndof,
            "layers": len(result.front.layers) - 1, "memory_estimate_gib": result.front.memory_estimate_gib,
            "solve_s": result.timings.get("solve_s"), "wall_s": time.perf_counter() - t0,
            "J_spread": result.J_spread}


def run(options: dict) -> dict:
    """:func:`one` in a subprocess, with its peak resident set."""
    stats, out, err = run_measured([sys.executable, __file__, "--one", json.dumps(options)])
    row = {"options": options, **stats}
    if stats["returncode"] != 0:
        row["error"] = last_line(err, "failed")
    else:
        row.update(json.loads(out.strip().splitlines()[-1]))
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--one", default=None, help=argparse.SUPPRESS)
    parser.add_argument("--table", action="store_true", help="write ngcrack/models/sheet_choice_table.csv")
    args = parser.parse_args()
    if args.one:
        print(json.dumps(one(json.loads(args.one))))
        return
    done = {}
    if RUNS.exists():
        for line in RUNS.read_text().splitlines():
            row = json.loads(line)
            done[json.dumps(row["options"], sort_keys=True)] = row
    table = []
    references = {**REFERENCES, **rerun_references()}
    for t, pe, faces in CASES:
        ref, source = references[(t, pe, faces)]
        for name, variant in VARIANTS.items():
            options = {"thickness": t, "Pe": pe, "faces": faces, **variant}
            key = json.dumps(options, sort_keys=True)
            if key not in done:
                done[key] = run(options)
                with open(RUNS, "a") as fh:
                    fh.write(json.dumps(done[key]) + "\n")
                print(done[key], flush=True)
            row = done[key]
            table.append({"thickness": t, "Pe": pe, "faces": faces, "t_over_lss": t * pe, "variant": name,
                          **{k: variant.get(k, "") for k in CHOICE_KNOBS},
                          "ndof": row.get("ndof"), "layers": row.get("layers"), "J_over_Je": row.get("J_over_Je"),
                          "reference": ref, "reference_source": source,
                          "error": None if "J_over_Je" not in row else row["J_over_Je"] - ref,
                          "peak_rss_gib": row["peak_rss_gib"], "memory_estimate_gib": row.get("memory_estimate_gib"),
                          "solve_s": row.get("solve_s"), "wall_s": row.get("wall_s"), "failed": row.get("error", "")})
    table += map_measurements()
    write_rows(RESULTS / "sheet_choice.csv", table)
    (RESULTS / "sheet_choice_machine.json").write_text(json.dumps(machine_info(), indent=1) + "\n")
    if args.table:
        write_table(table)


def rerun_references() -> dict:
    """The references re-run by benchmarks/sheet_choice_reference.py (the default where it exceeds
    :data:`MEMORY_LIMIT`), by case, where that run finished."""
    path = RESULTS / "sheet_choice_reference_runs.jsonl"
    out = {}
    if path.exists():
        for line in path.read_text().splitlines():
            run = json.loads(line)
            o = run["options"]
            if "error" not in run:
                out[(o["thickness"], o["Pe"], o["faces"])] = (
                    run["J_over_Je"], f"default order 3/4 (mu/u), {run['ndof']} dofs, re-run "
                                      f"(sheet_choice_reference_runs.jsonl, peak {run['peak_rss_gib']:.1f} GiB)")
    return out


def map_measurements() -> list[dict]:
    """The rows of the map over nu at nu = 0.2414 (benchmarks/sheet_nu_runs.py: a variant of
    :data:`VARIANTS` at t/l_ss = 0.1 ... 1000, both faces) whose sheet the map solved at its own
    discretisation (benchmarks/results/sheet_map.csv: the default, or at t/l_ss >= 100 the default's
    orders with coarser layers): that solve is the reference."""
    import csv

    from sheet_nu_runs import done_runs

    with open(RESULTS / "sheet_map.csv", newline="") as fh:
        refs = {(r["faces"], float(r["thickness"]), float(r["Pe"])): r
                for r in csv.DictReader(fh) if r["status"] == "ok"}
    out = []
    for run in done_runs().values():
        p = run["point"]
        ref = refs.get((p["faces"], p["thickness"], p["Pe"]))
        if p["nu"] != 0.2414 or p["variant"] not in VARIANTS or ref is None or "J_over_Je" not in run:
            continue
        variant = VARIANTS[p["variant"]]
        reference = float(ref["J_over_Je"])
        out.append({"thickness": p["thickness"], "Pe": p["Pe"], "faces": p["faces"],
                    "t_over_lss": p["thickness"] * p["Pe"], "variant": p["variant"],
                    **{k: variant.get(k, "") for k in CHOICE_KNOBS},
                    "ndof": run["ndof"], "layers": run["layers"], "J_over_Je": run["J_over_Je"],
                    "reference": reference,
                    "reference_source": "sheet_map.csv, " + (ref.get("discretization") or "the default discretisation"),
                    "error": run["J_over_Je"] - reference, "peak_rss_gib": run["peak_rss_gib"],
                    "memory_estimate_gib": run["memory_estimate_gib"], "solve_s": run["sheet_wall_s"],
                    "wall_s": run["process_s"], "cpu_s": run["cpu_s"], "failed": ""})
    return sorted(out, key=lambda r: (r["t_over_lss"], r["faces"], r["thickness"]))


def band_rows(table: list[dict]) -> list[dict]:
    """The choice table's rows: for each variant and each two neighbouring measured t/l_ss, the
    band between them with the larger error, dofs and memory factor of its two ends and the thinnest
    sheet measured there (``t_over_h_low``, from which up the row holds); the default
    (order 3/4, all-3D) from benchmarks/results/sheet_convergence.csv over t/l_ss in [0.02, 2],
    where it was measured against order 4/5; the inner lever's rows from benchmarks/sheet_scale.py
    (:func:`sheet_scale_report.choice_rows`).  A point's error is its difference from its reference
    plus the reference's own in-plane error at its Pe (the default's in-plane mesh and orders, from
    the 2D proxies: :func:`ngcrack.models.sheet_choice.inplane_error`), which no comparison on that
    mesh can see."""
    import csv

    from ngcrack.models.sheet_choice import inplane_error
    from sheet_scale import done_runs
    from sheet_scale_report import choice_rows

    def bound(r: dict) -> float:
        return abs(r["error"]) + inplane_error("sheet default", r["Pe"])

    rows = []
    for name, variant in VARIANTS.items():
        at: dict[float, list[dict]] = {}  # the measured points of the variant by t/l_ss (both faces, every t/h)
        for r in table:
            if r["variant"] == name and r["error"] is not None:
                at.setdefault(round(r["t_over_lss"], 9), []).append(r)
        ends = sorted(at)
        for lo, hi in zip(ends, ends[1:]):
            both = at[lo] + at[hi]
            rows.append({"variant": name, "t_over_lss_low": lo, "t_over_lss_high": hi,
                         "error": max(bound(r) for r in both), "ndof": max(r["ndof"] for r in both),
                         "memory_factor": max(r["peak_rss_gib"] / r["memory_estimate_gib"] for r in both),
                         "points": len(both), "faces": "+".join(sorted({r["faces"] for r in both})),
                         "t_over_h_low": min(r["thickness"] for r in both),
                         **{k: variant.get(k, "") for k in CHOICE_KNOBS}})
    with open(RESULTS / "sheet_convergence.csv") as fh:
        default = [r for r in csv.DictReader(fh) if r["variant"] == "order 3/4" and r["thickness"] in ("0.02", "0.2")]
    rows.append({"variant": "default", "t_over_lss_low": 0.02, "t_over_lss_high": 2.0,
                 "error": max(abs(float(r["change_to_reference"])) + inplane_error("sheet default", float(r["Pe"]))
                              for r in default),
                 "ndof": max(int(r["ndof"]) for r in default),
                 "memory_factor": max(float(r["peak_rss_gib"]) / float(r["memory_estimate_gib"]) for r in default),
                 "points": len(default), "faces": "+".join(sorted({r["faces"] for r in default})),
                 "t_over_h_low": min(float(r["thickness"]) for r in default),
                 **{k: "" for k in CHOICE_KNOBS}})
    rows += [{**row, **{k: row.get(k, "") for k in CHOICE_KNOBS}} for row in choice_rows(done_runs())]
    return rows


def write_table(table: list[dict]) -> None:
    """ngcrack/models/sheet_choice_table.csv from :func:`band_rows`, with the machine."""
    rows = band_rows(table)
    columns = list(rows[0])
    lines = ["# The 3D sheet's choice table (ngcrack.models.sheet_choice.sheet_choice); regenerate: "
             "python benchmarks/sheet_choice.py --table",
             f"# machine: {json.dumps(machine_info(safety=3.0, source='benchmarks/sheet_choice.py'))}",
             ",".join(columns)]
    lines += [",".join(f"{row[c]:.4g}" if isinstance(row[c], float) else str(row[c]) for c in columns) for row in rows]
    TABLE.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
