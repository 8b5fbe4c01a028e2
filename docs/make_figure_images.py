"""Make the pictures of the figures page (docs/guide/figures.md): the paper's Figs. 3-17 as
``ngcrack figure --all`` draws them from a full (not quick) store, scaled down to PNGs of at
most 900 pixels wide in docs/images/figures/figNN.png (committed; the build only shows them).

    OPENBLAS_NUM_THREADS=1 python docs/make_figure_images.py                       # solves into a temporary store
    OPENBLAS_NUM_THREADS=1 python docs/make_figure_images.py --store figures/figures.h5 --workers 2
    python docs/make_figure_images.py --from-dir figures      # only scale what ngcrack figure drew

Run it again when a figure's drawing or its data change; it takes what ``ngcrack figure --all``
takes (benchmarks/results/figure_times.csv), plus seconds.
"""

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

OUT = Path(__file__).resolve().parent / "images" / "figures"
WIDTH = 900


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--store", default=None, help="the sweep store (default: a new one in a temporary folder)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--from-dir", default=None, help="take the figNN.png of this folder, solve nothing")
    args = parser.parse_args()
    if args.from_dir:
        shrink_all(Path(args.from_dir))
        return
    with tempfile.TemporaryDirectory() as tmp:
        argv = [sys.executable, "-P", "-m", "ngcrack", "figure", "--all", "--workers", str(args.workers),
                "--outdir", tmp, "--quiet"]
        if args.store:
            argv += ["--store", str(Path(args.store).resolve())]
        subprocess.run(argv, check=True, cwd=tmp, env=dict(os.environ, OPENBLAS_NUM_THREADS="1"))
        shrink_all(Path(tmp))


def shrink_all(folder: Path) -> None:
    """figNN.png of FOLDER, at most WIDTH pixels wide, in 256 colours, into OUT."""
    from PIL import Image

    OUT.mkdir(parents=True, exist_ok=True)
    for png in sorted(folder.glob("fig[0-9][0-9].png")):
        image = Image.open(png).convert("RGB")
        if image.width > WIDTH:
            image = image.resize((WIDTH, round(image.height * WIDTH / image.width)), Image.LANCZOS)
        image.quantize(256).save(OUT / png.name, optimize=True)
        print(OUT / png.name)


if __name__ == "__main__":
    main()
