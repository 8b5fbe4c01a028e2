"""The choice table's reference at t/l_ss = 200 re-run: the default discretisation (order 3/4,
246850 dofs, about 11.4 GiB by the estimate) of ``ngcrack run --model sheet --thickness 0.05
--Pe 4000``, in its own process with its peak resident set (benchmarks/sheet_runs.py), appended to
benchmarks/results/sheet_choice_reference_runs.jsonl; benchmarks/sheet_choice.py takes it as the
reference of that case when it is there.

    OPENBLAS_NUM_THREADS=1 nice python benchmarks/sheet_choice_reference.py [--memory-limit 14]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from sheet_runs import run_all  # benchmarks/ is on sys.path

RUNS = Path(__file__).parent / "results" / "sheet_choice_reference_runs.jsonl"
CASES = [{"thickness": 0.05, "Pe": 4000.0, "faces": "immersed", "order": 3}]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--memory-limit", type=float, default=14.0)
    args = parser.parse_args()
    run_all([{**case, "memory_limit": args.memory_limit} for case in CASES], RUNS)


if __name__ == "__main__":
    main()
