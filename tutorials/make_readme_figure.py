"""Draw the README's first result: mu, c and sigma22 near the tip at Pe = 10.

The run of ``ngcrack run --Pe 10 --faces immersed`` (default discretisation): mu, c and
sigma22 near the tip on the paper's log scale in r, with the J* domains, as
tutorials/01_first_crack.ipynb draws them.

By default the picture goes to ``tutorials/outputs/first_crack.png`` (ignored by git), so that
running the script does not change a tracked file.  The README's picture is regenerated
deliberately, by naming it::

    OPENBLAS_NUM_THREADS=1 python tutorials/make_readme_figure.py                # a copy to look at
    OPENBLAS_NUM_THREADS=1 python tutorials/make_readme_figure.py --output tutorials/figures/first_crack.png
"""

import argparse
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
DEFAULT = HERE / "outputs" / "first_crack.png"
README_FIGURE = HERE / "figures" / "first_crack.png"
"""The tracked picture the README shows (written only when named with ``--output``)."""


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="Draw the README's first result (Pe = 10, immersed).")
    parser.add_argument("--output", "-o", metavar="FILE.png", default=str(DEFAULT),
                        help=f"where to write the picture (default: {DEFAULT.relative_to(HERE.parent)}, "
                             f"ignored by git; the README's is {README_FIGURE.relative_to(HERE.parent)})")
    args = parser.parse_args(argv)
    out = Path(args.output)
    if out == DEFAULT:
        out.parent.mkdir(parents=True, exist_ok=True)
    elif not out.resolve().parent.is_dir():
        print(f"make_readme_figure.py: error: --output = {args.output!r}: the directory "
              f"{out.resolve().parent} does not exist", file=sys.stderr)
        return 2

    import matplotlib

    matplotlib.use("Agg")
    import ngcrack as nc

    result = nc.solve(nc.StripProblem(peclet=10.0, faces="immersed"))
    fig = nc.plot_tip_fields(result, n=80)
    fig.savefig(out, dpi=110)  # the plot's own titles (fields in words, the J* domains, l_ss)
    print(f"{out}: {out.stat().st_size // 1024} KiB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
