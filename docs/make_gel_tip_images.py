"""Make the pictures of the opened tip of the finite-strain gel (docs/guide/fields-paraview.md):
``ngcrack run --law gel --stretch LAM --Pe 1 --plot`` at lam = 1.3 and 1.5 (plane stress, immersed
faces, the paper's gel, order 3), scaled down to PNGs of at most 900 pixels wide in
docs/images/gel_tip_LAM.png (committed; the build only shows them).

    OPENBLAS_NUM_THREADS=1 python docs/make_gel_tip_images.py

Run it again when the picture's drawing or the gel strip change; it takes two gel runs (each three
solves: orders 2 and 3 and the linear strip), about 10 s of CPU.
"""

import os
import subprocess
import sys
import tempfile
from pathlib import Path

OUT = Path(__file__).resolve().parent / "images"
WIDTH = 900
STRETCHES = ("1.3", "1.5")


def main() -> None:
    from PIL import Image

    with tempfile.TemporaryDirectory() as tmp:
        for lam in STRETCHES:
            png = Path(tmp) / f"gel_tip_{lam}.png"
            subprocess.run([sys.executable, "-P", "-m", "ngcrack", "run", "--law", "gel", "--stretch", lam, "--Pe", "1",
                            "--condition", "stress", "--faces", "immersed", "--plot", str(png), "--quiet"],
                           check=True, cwd=tmp, env=dict(os.environ, OPENBLAS_NUM_THREADS="1"))
            image = Image.open(png).convert("RGB")
            if image.width > WIDTH:
                image = image.resize((WIDTH, round(image.height * WIDTH / image.width)), Image.LANCZOS)
            image.quantize(256).save(OUT / png.name, optimize=True)
            print(OUT / png.name)


if __name__ == "__main__":
    main()
