"""Make tutorials/figures/first_crack.png, the README's first result.

The run of ``ngcrack run --Pe 10 --faces immersed`` (default discretisation): mu, c and
sigma22 near the tip on the paper's log scale in r, with the J* domains, as
tutorials/01_first_crack.ipynb draws them.

    OPENBLAS_NUM_THREADS=1 python tutorials/make_readme_figure.py
"""

from pathlib import Path

import ngcrack as nc

OUT = Path(__file__).resolve().parent / "figures" / "first_crack.png"


def main():
    import matplotlib

    matplotlib.use("Agg")
    result = nc.solve(nc.StripProblem(peclet=10.0, faces="immersed"))
    fig = nc.plot_tip_fields(result, n=80)
    fig.suptitle(f"ngcrack run --Pe 10 --faces immersed: J*/J_e = {result.J_over_Je:.6f} "
                 f"(spread {result.J_spread:.0e}); dashed: the J* domains r1 = 0.3, 0.5, 0.8 h",
                 fontsize=9)
    OUT.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(OUT, dpi=80)
    print(f"{OUT}: {OUT.stat().st_size // 1024} KiB")


if __name__ == "__main__":
    main()
