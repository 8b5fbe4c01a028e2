"""The far end of the sheet map: t/l_ss = 100 ... 1000, where the default discretisation of the
map needs more than its 10 GiB.  The same order 3/4 with the coarser x3 layers that the convergence
study measured within 6e-6 of the default ones (benchmarks/results/sheet_convergence.csv: thinnest
layer 0.25 min(l_ss, t/2), ratio 0.3), one subprocess per run with its peak memory.  Writes
benchmarks/results/sheet_large_runs.jsonl, which benchmarks/sheet_map.py adds to the map.

    OPENBLAS_NUM_THREADS=1 python benchmarks/sheet_large.py
"""

from __future__ import annotations

import argparse
from pathlib import Path

from sheet_runs import run_all

RESULTS = Path(__file__).parent / "results"
COARSER = {"order": 3, "surface_layer": 0.25, "layer_ratio": 0.3}
CASES = [(1.0, 100.0, "immersed"), (0.3, 1000.0, "immersed"), (1.0, 1000.0, "immersed"),
         (1.0, 100.0, "not-immersed"), (0.1, 1000.0, "immersed"), (0.1, 1000.0, "not-immersed"),
         (1.0, 1000.0, "not-immersed")]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--memory-limit", type=float, default=14.0)
    args = parser.parse_args()
    cases = [{"thickness": t, "Pe": pe, "faces": faces, "memory_limit": args.memory_limit, **COARSER}
             for t, pe, faces in CASES]
    run_all(cases, RESULTS / "sheet_large_runs.jsonl")


if __name__ == "__main__":
    main()
