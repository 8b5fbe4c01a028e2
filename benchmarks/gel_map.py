"""The validity map of the linear theory for the finite-strain gel: J*_gel/J*_linear - 1
over (Pe, eps_inf) for the three gels of ngcrack.studies.gel_map.GELS, both plane conditions and
face cases, the criterion read from it (eps_inf within 1 % and 5 %) and the paper's "~10 J/m^2".

    OPENBLAS_NUM_THREADS=1 nice python benchmarks/gel_map.py sweep|paths [--supg] [--store FILE]
    OPENBLAS_NUM_THREADS=1 python benchmarks/gel_map.py tables [--store FILE]
    OPENBLAS_NUM_THREADS=1 nice python benchmarks/gel_map.py cost

- sweep:  every point of ngcrack.studies.gel_map.map_points (the gel strips at order 3, their linear
          strips at order 5 as points of their own) through ngcrack.sweep into the store
          benchmarks/results/gel_validity.sqlite, in one process (resumable: run it again after a
          kill, the stored points are skipped); --supg adds Pe = 1e2, 1e3, 1e4;
- paths:  the same points, the gel strips of one (gel, condition, faces, Pe) by one load stepping
          through their strains (ngcrack.models.gel_strip.solve_gel_path; --workers processes),
          committed under the keys the sweep gives them, then the sweep for the rest;
- tables: the store to benchmarks/results/gel_validity.csv (one row per gel point),
          gel_validity_criterion.csv (eps_inf within 1 % and 5 %, and the toughness),
          gel_validity_toughness.csv (the deviation at Gamma = 10 J/m^2; the docs render both through
          docs/_ext/ngcrack_generated.py), gel_validity_machine.json, and the figure
          docs/images/fig_gel.png;
- cost:   the cost and accuracy of one point over the order (direct calls of
          ngcrack.models.gel_strip.solve_gel_strip, linear=True): benchmarks/results/gel_validity_cost.csv.
"""

from __future__ import annotations

import argparse
import json
import resource
import shutil
import sys
import time
from pathlib import Path

from ngcrack.studies import gel_map
from results_io import machine_info, write_rows  # benchmarks/ is on sys.path

RESULTS = Path(__file__).resolve().parent / "results"
STORE = RESULTS / "gel_validity.sqlite"
IMAGES = Path(__file__).resolve().parent.parent / "docs" / "images"


def _cpu() -> float:
    """CPU seconds of this process and its children (NGSolve's threads included)."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def run_sweep(args) -> None:
    import ngcrack as nc

    peclet = gel_map.PECLET + (gel_map.PECLET_SUPG if args.supg else ())
    points = gel_map.map_points(peclet=peclet)
    t0, c0 = time.perf_counter(), _cpu()
    try:
        report = nc.sweep(points, store=args.store, progress=True, error_estimate=args.error_estimate)
    finally:
        print(f"{len(points)} points, {time.perf_counter() - t0:.0f} s wall, {_cpu() - c0:.0f} s cpu",
              file=sys.stderr)
    print(f"computed {report.computed}, skipped {report.skipped}, failed {report.failed} -> {report.store}")


def _solve_path(problem, stretches, disc):
    """One load stepping through ``stretches`` (a worker's task): the Results, or the error text."""
    import ngsolve

    from ngcrack.models.gel_strip import GelStripProblem, solve_gel_path

    ngsolve.ngsglobals.msg_level = 0
    gel = GelStripProblem(law=problem.law, stretch=max(stretches), peclet=problem.peclet,
                          condition=problem.condition, faces=problem.faces)
    try:
        return solve_gel_path(gel, stretches, disc, linear=True), None
    except Exception as exc:  # the stretches reached are kept; the rest is left to the point-by-point sweep
        reached = getattr(exc, "diagnostics", {}).get("at_stops", [])
        return reached, f"{type(exc).__name__}: {' '.join(str(exc).split())}"


def run_paths(args) -> None:
    """The gel points of the map by load paths: one stepping per (gel, condition, faces, Pe) through
    the strains not yet stored (ngcrack.models.gel_strip.solve_gel_path: the Results a solve at each
    stretch gives, to Newton's tolerance), committed point by point under the keys a sweep gives them;
    then the sweep itself for the rest (the linear strips, any point a path did not give)."""
    import concurrent.futures as cf

    import ngcrack as nc
    from ngcrack.io.sweepstore import PointRecord, SweepStore, point_key, point_provenance

    peclet = gel_map.PECLET_SUPG if args.supg_only else gel_map.PECLET + (gel_map.PECLET_SUPG if args.supg else ())
    points = gel_map.map_points(peclet=peclet)
    t0, c0 = time.perf_counter(), _cpu()
    groups: dict[tuple, list] = {}
    with SweepStore(args.store) as store:
        for problem, disc in points:
            if problem.law is not None and point_key(problem, disc) not in store:
                ident = (problem.law, problem.condition, problem.faces, problem.peclet, disc)
                groups.setdefault(ident, []).append(problem)
        print(f"{sum(map(len, groups.values()))} gel points on {len(groups)} load paths", file=sys.stderr)
        with cf.ProcessPoolExecutor(max_workers=args.workers) as pool:
            futures = {pool.submit(_solve_path, problems[0], sorted(p.stretch for p in problems), ident[-1]): ident
                       for ident, problems in groups.items()}
            for future in cf.as_completed(futures):
                ident, (out, failure) = futures[future], future.result()
                if failure is not None:
                    print(f"path {ident[:4]} failed after {len(out)} stretches: {failure}", file=sys.stderr)
                for result in out:
                    key = point_key(result.problem, ident[-1])
                    store.commit(PointRecord(key=key, status="ok", problem=result.problem, discretization=ident[-1],
                                             provenance=point_provenance(), computations=store.computations(key) + 1,
                                             result=result))
                print(f"path {ident[1:4]} {ident[0]}: {len(out)} points", file=sys.stderr, flush=True)
    report = nc.sweep(points, store=args.store, progress=False, workers=args.workers)
    print(f"{len(points)} points, {time.perf_counter() - t0:.0f} s wall, {_cpu() - c0:.0f} s cpu; the sweep after "
          f"the paths: computed {report.computed}, skipped {report.skipped}, failed {report.failed}", file=sys.stderr)


def run_tables(args) -> None:
    from ngcrack.plotting.figures_gel import draw_gel_map

    rows = gel_map.map_rows(args.store)
    scale = gel_map.paper_scale()
    criterion = gel_map.criterion_rows(rows, scale=scale)
    toughness = gel_map.toughness_rows(rows, scale=scale)
    write_rows(RESULTS / "gel_validity.csv", [{k: r[k] for k in gel_map.MAP_COLUMNS} for r in rows])
    # what ngcrack figure gel draws without a store
    shutil.copyfile(RESULTS / "gel_validity.csv", gel_map.shipped_map())
    write_rows(RESULTS / "gel_validity_criterion.csv", [{k: r[k] for k in gel_map.CRITERION_COLUMNS}
                                                         for r in criterion])
    write_rows(RESULTS / "gel_validity_toughness.csv", toughness)
    stored = [r for r in rows if r["status"] == "ok"]
    (RESULTS / "gel_validity_machine.json").write_text(json.dumps(machine_info(
        store=str(Path(args.store).name), points=len(rows), ok=len(stored),
        wall_s_total=sum(r["wall_s"] or 0.0 for r in stored), scale=scale), indent=1) + "\n")
    fig = draw_gel_map(rows)
    fig.tight_layout()
    IMAGES.mkdir(parents=True, exist_ok=True)
    fig.savefig(IMAGES / "fig_gel.png", dpi=200)
    print(f"{len(rows)} gel points ({len(stored)} ok) -> {RESULTS / 'gel_validity.csv'}")
    for r in criterion:
        if r["gel"] == gel_map.gel_label(*gel_map.PAPER_GEL):
            print(f"{r['condition']:6s} {r['faces']:12s} Pe {r['Pe']:<6g} {100 * r['level']:g} %: "
                  f"eps {r['strain']:.4g} (bracket {r['below']:g}-{r['above']:g}), "
                  f"Gamma {r['Gamma_paper_J_per_m2']:.3g} J/m^2")


def run_cost(args) -> None:
    """J*_gel/J*_linear - 1 of a few points at the orders asked for (linear strip at order + 2), with
    CPU times, into gel_validity_cost.csv; the rows already there are kept and not solved again."""
    import csv

    import ngsolve

    from ngcrack.errors import SolveError
    from ngcrack.inputs.gel import GelDiscretization
    from ngcrack.models.gel_strip import GelStripProblem, solve_gel_strip
    from ngcrack.physics.gel import GelLaw

    ngsolve.ngsglobals.msg_level = 0
    law = GelLaw(N_Omega=gel_map.PAPER_GEL[0], chi=gel_map.PAPER_GEL[1])
    path = RESULTS / "gel_validity_cost.csv"
    rows = list(csv.DictReader(open(path, newline=""))) if path.exists() else []

    def key(condition, faces, pe, eps, order):
        return condition, faces, float(pe), float(eps), int(order)

    done = {key(r["condition"], r["faces"], r["Pe"], r["strain"], r["order"]) for r in rows}
    for condition in gel_map.CONDITIONS:
        for faces in gel_map.FACES:
            for pe in (1e-3, 1.0, 10.0):
                for eps in (0.02, 0.1, 0.5):
                    for order in args.orders:
                        if key(condition, faces, pe, eps, order) in done:
                            continue
                        p = GelStripProblem(law=law, stretch=1 + eps, peclet=pe, condition=condition, faces=faces)
                        t0, c0 = time.perf_counter(), _cpu()
                        row = {"condition": condition, "faces": faces, "Pe": pe, "strain": eps, "order": order}
                        try:
                            r = solve_gel_strip(p, GelDiscretization(order=order), linear=True)
                            j_lin = r.gel.J_linear_over_Je
                            row.update(J_gel_over_Je=r.J_over_Je, J_linear_over_Je=j_lin,
                                       deviation=r.J_over_Je / j_lin - 1, J_spread=r.J_spread,
                                       load_steps=r.gel.load_steps, newton_iterations=r.newton_iterations,
                                       ndof=r.ndof, error="")
                        except SolveError as exc:
                            row["error"] = " ".join(str(exc).split())[:200]
                        row.update(wall_s=time.perf_counter() - t0, cpu_s=_cpu() - c0)
                        rows.append(row)
                        print(json.dumps(row), flush=True)
                        write_rows(path, rows)
    (RESULTS / "gel_validity_cost_machine.json").write_text(json.dumps(machine_info(), indent=1) + "\n")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("what", choices=("sweep", "paths", "tables", "cost"))
    parser.add_argument("--workers", type=int, default=2, help="processes of paths (default %(default)s)")
    parser.add_argument("--store", default=str(STORE), help="the sweep store (default: %(default)s)")
    parser.add_argument("--supg", action="store_true", help="add Pe = 1e2, 1e3, 1e4 (needs SUPG in the gel)")
    parser.add_argument("--supg-only", action="store_true",
                        help="paths: Pe = 1e2, 1e3, 1e4 alone (the points of Pe <= 10 stay as stored)")
    parser.add_argument("--error-estimate", action="store_true", help="J_error of each point (the sweep's)")
    parser.add_argument("--orders", type=lambda s: [int(v) for v in s.split(",")], default=[2, 3, 4],
                        help="orders of the cost study (default 2,3,4)")
    args = parser.parse_args()
    {"sweep": run_sweep, "paths": run_paths, "tables": run_tables, "cost": run_cost}[args.what](args)


if __name__ == "__main__":
    main()
