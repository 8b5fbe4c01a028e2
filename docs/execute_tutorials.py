"""Execute the tutorials in full (not quick mode) and keep them, with their outputs, in
docs/_executed/ for the docs pages (docs/_ext/ngcrack_tutorials.py).

Run from anywhere, after changing a tutorial (tests/test_docs_generated.py says which are stale)::

    OPENBLAS_NUM_THREADS=1 python docs/execute_tutorials.py            # the stale ones
    OPENBLAS_NUM_THREADS=1 python docs/execute_tutorials.py --all      # every one
    OPENBLAS_NUM_THREADS=1 python docs/execute_tutorials.py 04_convergence.ipynb
"""

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent / "_ext"))

import ngcrack_tutorials as nt


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("names", nargs="*", help="notebook file names (default: the stale ones)")
    parser.add_argument("--all", action="store_true", help="execute every tutorial")
    args = parser.parse_args()
    names = args.names or ([s.name for s in nt.sources()] if args.all else nt.stale())
    for name in names:
        nt.execute(nt.TUTORIALS / name, nt.EXECUTED / name, quick=False, log=lambda m: print(m, flush=True))


if __name__ == "__main__":
    main()
