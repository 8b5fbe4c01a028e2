"""The sheet map over nu, its solves: the 3D sheet (thickness mean, mid-plane, surface band) beside
the plane-stress strip at the same Pe and the plane-strain strip at the matched Pe/(2(1-nu)), for
nu in {0.1, 0.2414, 0.3, 0.35, 0.45}, both face cases, a few t/l_ss per decade.

Each point is solved in its own subprocess (its peak resident set and CPU time from ``wait4``) with
its ``variant``, a row of the choice table's variants (``VARIANTS``): the map's points all with
:data:`MAP_VARIANT`, one discretisation for every nu; the points at nu = 0.2414 with the other
variants are the choice table's measurements (benchmarks/sheet_choice.py; their references the
map's own solves).  ``variant`` :data:`CHOICE` takes what ``ngcrack run --model sheet`` chooses for
``--tol 1e-3``.  Each finished point is appended to benchmarks/results/sheet_nu_runs.jsonl at once
(a rerun skips the points already there and solves again one that was refused), so a run cut
short keeps what it solved.  benchmarks/sheet_nu_map.py makes the map and its tables from that
file: more points (larger t/l_ss, other nu) are added to :func:`points` (or with ``--point``) and
the script rerun.

    OPENBLAS_NUM_THREADS=1 nice python benchmarks/sheet_nu_runs.py [--only-nu 0.45] [--limit N]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

from results_io import last_line, run_measured
from sheet_choice import VARIANTS as CHOICE_VARIANTS  # benchmarks/ is on sys.path
from sheet_scale import INNER

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
RESULTS = Path(__file__).parent / "results"
RUNS = RESULTS / "sheet_nu_runs.jsonl"
MEMORY_LIMIT = 8.0  # GiB of one solve on this shared machine
SHIFT_VARIANT = "inner lever"
"""The variant of the shift check (:data:`SHIFT_CHECK`): benchmarks/sheet_scale.py's inner lever."""
VARIANTS = {**CHOICE_VARIANTS, "default": {}, SHIFT_VARIANT: INNER}
"""The choice table's variants (benchmarks/sheet_choice.py) by name, the default, and the inner lever
(benchmarks/sheet_scale.py: the shift check)."""
MAP_VARIANT = "plane coarse + 5 layers"
CHOICE = "choice"
"""A point's ``variant`` that is resolved, before it is solved, to the variant
``ngcrack run --model sheet`` chooses for it at --tol 1e-3 (the row of the choice table)."""
CHOICE_POINTS = {"maxh 1 + 5 layers": [(0.1, 10.0), (0.1, 100.0), (0.1, 1000.0), (1.0, 1000.0)],
                 "5 layers": [(0.1, 1000.0), (1.0, 1000.0), (0.1, 100.0), (0.3, 1000.0)]}
"""(t/h, Pe) where the variants of the choice table are measured at nu = 0.2414 beyond the map's
own variant (t/l_ss = 10 ... 1000; references: the map's default solves, benchmarks/sheet_choice.py)."""
CHOICE_ONE_FACE = [("plane coarse", "immersed", 0.3, 1000.0)]
"""(variant, faces, t/h, Pe) measured for the choice table with one face case only (where the map's
reference has one: t/l_ss = 300)."""
GRID = [(0.1, 1.0), (0.1, 10.0), (0.1, 100.0), (0.1, 1000.0), (1.0, 1000.0)]
"""(t/h, Pe) of the map over nu, first pass: t/l_ss = 0.1, 1, 10, 100, 1000 (a point of the
nu = 0.2414 map each)."""
GRID_MORE = [(1.0, 10.0), (0.1, 3.0), (1.0, 100.0), (0.1, 30.0), (0.1, 300.0), (1.0, 300.0)]
"""Second pass: t/l_ss = 10 and 100 at t/h = 1 (the thickness dependence of the shift at the same
t/l_ss), 0.3 at t/h = 0.1 (the plane-stress criterion); then 3, 30 and 300 (two t/l_ss a decade)."""
SHIFT_CHECK = [(1.0, 300.0), (1.0, 1000.0), (0.1, 300.0), (0.1, 1000.0)]
"""(t/h, Pe) where the map's points are solved again with the inner lever, every nu and both faces: the
map's points lie on the coarse plane, whose in-plane error grows with Pe (8e-4 in J*/J_e at Pe 1e3 on
its own mesh, 1.4e-3 on neighbouring ones, benchmarks/sheet_inplane.py); these are its points at
Pe >= 300; the shift in nu cancels only what every nu shares of it, and at
nu = 0.45 it does not (benchmarks/sheet_nu_map.py, sheet_nu_check.csv).  Where every nu has the inner
lever's solve, the map takes it (:func:`sheet_nu_map.prefer_inner`)."""
NUS = (0.2414, 0.45, 0.1, 0.35)
FACES = ("immersed", "not-immersed")


def points() -> list[dict]:
    """The points in the order they are solved: nu = 0.2414 first (the choice table's measurements
    against the map's default solves), then the other nu, the check at nu = 0.3 (immersed), the
    checks of the map's assumptions (the nu shift at another t/h; the variant at nu = 0.45 against
    the default; the shift with the inner lever, :data:`SHIFT_CHECK`)."""
    out = [{"nu": 0.2414, "faces": faces, "thickness": t, "Pe": pe, "variant": MAP_VARIANT}
           for t, pe in GRID for faces in FACES]
    out += [{"nu": 0.2414, "faces": faces, "thickness": t, "Pe": pe, "variant": v}
            for v, where in CHOICE_POINTS.items() for t, pe in where for faces in FACES]
    out += [{"nu": 0.2414, "faces": faces, "thickness": t, "Pe": pe, "variant": v}
            for v, faces, t, pe in CHOICE_ONE_FACE]
    out += [{"nu": nu, "faces": faces, "thickness": t, "Pe": pe, "variant": MAP_VARIANT}
            for nu in NUS for t, pe in GRID for faces in FACES]
    out += [{"nu": 0.3, "faces": "immersed", "thickness": t, "Pe": pe, "variant": MAP_VARIANT} for t, pe in GRID]
    out += [{"nu": 0.45, "faces": "immersed", "thickness": 0.1, "Pe": 10.0, "variant": "default"}]
    for t, pe in GRID_MORE:  # point by point over every nu: a run cut short leaves whole points
        out += _every_nu(t, pe, MAP_VARIANT)
    for t, pe in SHIFT_CHECK:
        out += _every_nu(t, pe, SHIFT_VARIANT)
    seen: set = set()
    return [p for p in out if not (key(p) in seen or seen.add(key(p)))]


def _every_nu(t: float, pe: float, variant: str) -> list[dict]:
    """One point (t/h, Pe) of ``variant`` at every nu and both faces, and at nu = 0.3 (immersed), as the
    map has it."""
    return [{"nu": nu, "faces": faces, "thickness": t, "Pe": pe, "variant": variant} for nu in NUS for faces in FACES] \
        + [{"nu": 0.3, "faces": "immersed", "thickness": t, "Pe": pe, "variant": variant}]


def key(point: dict) -> str:
    return json.dumps(point, sort_keys=True)


def resolved(point: dict) -> dict:
    """``point`` with the variant :data:`CHOICE` replaced by the name of the choice table's row that
    :func:`ngcrack.models.sheet_choice.sheet_choice` takes for it at tol 1e-3 within
    :data:`MEMORY_LIMIT` (``"default"`` where it takes the default)."""
    if point["variant"] != CHOICE:
        return point
    from ngcrack.inputs.sheet import SheetProblem
    from ngcrack.models.sheet_choice import sheet_choice

    problem = SheetProblem(peclet=point["Pe"], thickness=point["thickness"], faces=point["faces"],
                           poisson_ratio=point["nu"])
    try:
        return {**point, "variant": sheet_choice(problem, 1e-3, limit_gib=MEMORY_LIMIT).variant}
    except MemoryError:  # no row fits: the default, whose solve is then refused and recorded as failed
        return {**point, "variant": "default"}


def one(point: dict) -> dict:
    """Solve the sheet of ``point`` and its two strips in this process; the JSON-able row."""
    import ngcrack as nc
    from ngcrack.inputs.sheet import SheetDiscretization, SheetProblem
    from ngcrack.models.sheet import solve_sheet

    problem = SheetProblem(peclet=point["Pe"], thickness=point["thickness"], faces=point["faces"],
                           poisson_ratio=point["nu"])
    disc = SheetDiscretization(memory_limit_gib=MEMORY_LIMIT, **VARIANTS[point["variant"]])
    t0, c0 = time.perf_counter(), time.process_time()
    result = solve_sheet(problem, disc, keep_solution=False)
    sheet_s, sheet_cpu = time.perf_counter() - t0, time.process_time() - c0
    strips = {}
    for name, strip in (("J_plane_stress", problem.plane_stress_strip()),
                        ("J_plane_strain", problem.plane_strain_strip())):
        strips[name] = nc.solve(strip).J_over_Je
    front = result.front
    return {"J_over_Je": result.J_over_Je, "J_mid_over_Je": front.J_mid, "J_band_over_Je": front.J_band,
            "J_spread": result.J_spread, "ndof": result.ndof, "layers": len(front.layers) - 1,
            "memory_estimate_gib": front.memory_estimate_gib, "sheet_wall_s": sheet_s, "sheet_cpu_s": sheet_cpu,
            "flags": [f.split(":")[0] if isinstance(f, str) else str(f) for f in result.flags], **strips}


def run(point: dict) -> dict:
    """:func:`one` in a subprocess, with its peak resident set and CPU time."""
    stats, out, err = run_measured([sys.executable, __file__, "--one", json.dumps(point)])
    row = {"point": point, **stats, "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
           "load_average": list(os.getloadavg())}
    if stats["returncode"] != 0:
        row["error"] = last_line(err, "failed")
    else:
        row.update(json.loads(out.strip().splitlines()[-1]))
    return row


def done_runs(path: Path = RUNS) -> dict[str, dict]:
    """The finished runs of ``path`` by :func:`key` of their point (the last one of a point wins)."""
    if not path.exists():
        return {}
    return {key(r["point"]): r for r in (json.loads(line) for line in path.read_text().splitlines() if line.strip())}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--one", default=None, help=argparse.SUPPRESS)
    parser.add_argument("--only-nu", type=float, default=None, help="solve only the points of this nu")
    parser.add_argument("--limit", type=int, default=None, help="solve at most this many points")
    parser.add_argument("--point", action="append", default=[],
                        help='a point to add, JSON: {"nu": 0.3, "faces": "immersed", "thickness": 1, "Pe": 1e4, '
                             '"variant": "plane coarse + 5 layers"}')
    args = parser.parse_args()
    if args.one:
        print(json.dumps(one(json.loads(args.one))))
        return
    RESULTS.mkdir(parents=True, exist_ok=True)
    done = done_runs()
    todo = [p for p in points() + [json.loads(s) for s in args.point]
            if args.only_nu is None or p["nu"] == args.only_nu]
    solved = 0
    for point in todo:
        point = resolved(point)  # the table as it is now (benchmarks/sheet_choice.py --table rewrites it)
        finished = key(point) in done and "error" not in done[key(point)]
        if finished or (args.limit is not None and solved >= args.limit):
            continue  # a point refused (the machine's memory was short at the time) is solved again
        solved += 1
        done[key(point)] = row = run(point)
        with open(RUNS, "a") as fh:
            fh.write(json.dumps(row) + "\n")
        print(json.dumps({k: row.get(k) for k in ("point", "J_over_Je", "J_plane_stress", "J_plane_strain", "ndof",
                                                  "cpu_s", "process_s", "peak_rss_gib", "error")}), flush=True)


if __name__ == "__main__":
    main()
