"""The paper's figures on the pages: ``docs/images/figures/figNN.png`` (committed, made by
``docs/make_figure_images.py`` from a full ``ngcrack figure --all``), each shown with the line
that ``ngcrack figure --help`` gives for it (``ngcrack.plotting.figures.DESCRIPTIONS``).

Writes ``docs/_generated/figure_NN.md.inc`` (one figure, for the guide pages that show it; the
path from the source folder, /images/..., so that it holds on any page) and
``figure_gallery.md.inc`` (all of them, for the figures page); a figure of the paper without
its picture is an error (the build fails rather than show a gap).
"""

from __future__ import annotations

from pathlib import Path

DOCS = Path(__file__).resolve().parent.parent
IMAGES = DOCS / "images" / "figures"
GEN = DOCS / "_generated"


def image(n: int) -> Path:
    for name in (f"fig{n:02d}.png", f"fig{n}.png"):
        if (IMAGES / name).exists():
            return IMAGES / name
    raise FileNotFoundError(f"no picture of Fig. {n} in {IMAGES}: run python docs/make_figure_images.py")


def block(n: int) -> str:
    from ngcrack.plotting.figures import DESCRIPTIONS

    what = DESCRIPTIONS[n].removesuffix(f" (Fig. {n})")
    return (f"```{{figure}} /{image(n).relative_to(DOCS).as_posix()}\n:alt: Fig. {n}: {what}\n\n"
            f"Fig. {n}: {what}.  (`ngcrack figure {n}`, full grids.)\n```\n")


def generate(write) -> None:
    """WRITE(path, text) each include: one per figure and the gallery."""
    from ngcrack.plotting.figures import FIGURES

    for n in FIGURES:
        write(GEN / f"figure_{n:02d}.md.inc", block(n))
    write(GEN / "figure_gallery.md.inc", "\n".join(block(n) for n in FIGURES))
