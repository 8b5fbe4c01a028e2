"""A 200-point sweep on a dask LocalCluster (2 workers) against the local process pool (2 workers).

    OPENBLAS_NUM_THREADS=1 python benchmarks/dask_vs_pool.py             # 200 points, 2 repeats each
    OPENBLAS_NUM_THREADS=1 python benchmarks/dask_vs_pool.py --quick     # 14 points, once each

The points are cheap strips: ``nc.grid(faces="both", Pe="1e-3:1e6:11")`` (100 Pe per face
case, plane stress) at ``Discretization(order=2)``.  In turn, ``--repeats`` times: the pool,
``nc.sweep(points, store=..., workers=2)`` (its two spawned workers start inside the timed
call, as for ``ngcrack sweep --workers 2``), then dask, ``nc.sweep(points, store=...,
scheduler=address)`` on a ``LocalCluster(n_workers=2, threads_per_worker=1)`` (as ``ngcrack
sweep --scheduler ADDRESS``; one NGSolve thread per task, as the pool's workers have).  Each
sweep starts from a new, empty store.  The cluster is started before the timed call and
its start-up is reported apart (``cluster_start_s``): a cluster is started once and serves
many sweeps.  The overhead is (dask - pool)/pool of the medians, without and with the
cluster's start-up.

Writes benchmarks/results/dask_vs_pool.csv (one row per sweep, then a summary row) and
dask_vs_pool_machine.json.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import dask
import distributed
from dask.distributed import LocalCluster

import ngcrack as nc

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from results_io import machine_info, write_rows  # noqa: E402

DISC = nc.Discretization(order=2)


def run(points, store, **where) -> tuple[float, int]:
    t0 = time.perf_counter()
    report = nc.sweep(points, store=store, discretization=DISC, progress=False, **where)
    wall = time.perf_counter() - t0
    if not report.ok or report.computed != len(points):
        raise RuntimeError(f"sweep incomplete: {report.computed} of {len(points)} computed, {report.failed} failed")
    return wall, report.computed


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="14 points (Pe 1e-3 ... 1e3, both faces), once each")
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--output", default=str(HERE / "results" / "dask_vs_pool.csv"))
    args = parser.parse_args(argv)
    start = machine_info()
    points = nc.grid(faces="both", Pe="1e-3:1e3:1" if args.quick else "1e-3:1e6:11")
    repeats = 1 if args.quick else args.repeats
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(repeats):
            load0 = os.getloadavg()[0]
            wall, n = run(points, f"{tmp}/pool_{i}.h5", workers=2)
            rows.append({"run": i, "executor": "process pool (2 workers)", "points": n, "sweep_s": wall,
                         "cluster_start_s": 0.0, "per_point_s": wall / n, "load_start": load0,
                         "load_end": os.getloadavg()[0]})
            print(f"pool  {i}: {wall:.1f} s for {n} points", flush=True)
            load0 = os.getloadavg()[0]
            t0 = time.perf_counter()
            with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
                started = time.perf_counter() - t0
                wall, n = run(points, f"{tmp}/dask_{i}.h5", scheduler=cluster.scheduler_address)
            rows.append({"run": i, "executor": "dask LocalCluster (2 workers, 1 thread each)", "points": n,
                         "sweep_s": wall, "cluster_start_s": started, "per_point_s": wall / n,
                         "load_start": load0, "load_end": os.getloadavg()[0]})
            print(f"dask  {i}: {wall:.1f} s for {n} points (+{started:.1f} s cluster start)", flush=True)
    pool = statistics.median(r["sweep_s"] for r in rows if r["executor"].startswith("process"))
    dsk = [r for r in rows if r["executor"].startswith("dask")]
    dask_s = statistics.median(r["sweep_s"] for r in dsk)
    dask_start = statistics.median(r["sweep_s"] + r["cluster_start_s"] for r in dsk)
    summary = {"run": "median", "executor": "dask against pool", "points": len(points), "sweep_s": dask_s,
               "cluster_start_s": statistics.median(r["cluster_start_s"] for r in dsk),
               "per_point_s": dask_s / len(points), "pool_sweep_s": pool,
               "overhead_percent": 100 * (dask_s - pool) / pool,
               "overhead_with_start_percent": 100 * (dask_start - pool) / pool}
    rows.append(summary)
    keys = list(dict.fromkeys(k for row in rows for k in row))
    out = write_rows(args.output, [{k: row.get(k, "") for k in keys} for row in rows])
    info = Path(args.output).with_name(Path(args.output).stem + "_machine.json")
    info.write_text(json.dumps(machine_info(load_average_start=start["load_average"],
                                            load_average_end=list(os.getloadavg()), dask=dask.__version__,
                                            distributed=distributed.__version__, ngcrack=nc.__version__,
                                            discretization=DISC.to_dict()), indent=1) + "\n")
    print(f"dask overhead {summary['overhead_percent']:+.1f} % (with the cluster start "
          f"{summary['overhead_with_start_percent']:+.1f} %); wrote {out} and {info}")


if __name__ == "__main__":
    main()
