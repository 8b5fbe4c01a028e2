"""Draw the sketch of the strip on the Theory page (docs/images/strip_sketch.svg): the half
strip -a <= x1 <= a, 0 <= x2 <= h of the model, the crack behind the tip, the ligament ahead,
the diffusion zone of size l_ss around the tip, and each boundary's conditions (docs/theory.md).

    python docs/make_strip_sketch.py            # writes docs/images/strip_sketch.svg

The picture is committed; run this again only when the sketch should change.
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.patches import Arc, FancyArrowPatch

OUT = Path(__file__).resolve().parent / "images" / "strip_sketch.svg"


def main() -> None:
    plt.rcParams.update({"svg.hashsalt": "ngcrack", "font.size": 10})
    fig, ax = plt.subplots(figsize=(9.0, 4.2))
    a, h = 4.0, 1.8  # drawn, not to scale (the model's strip is 80 h long)
    ax.fill([-a, a, a, -a], [0, 0, h, h], color="#eef3f8", zorder=0)
    ax.plot([-a, a, a, -a, -a], [0, 0, h, h, 0], color="k", lw=1.2)
    ax.plot([-a, 0], [0, 0], color="C3", lw=3.0, solid_capstyle="butt")          # crack face
    ax.plot([0, a], [0, 0], color="k", lw=1.2, ls=(0, (4, 3)))                    # ligament
    ax.plot([0], [0], "o", color="C3", ms=5, zorder=5)
    ax.add_patch(Arc((0, 0), 1.6, 1.6, theta1=0, theta2=180, ls=":", color="C0", lw=1.4))
    ax.text(-0.85, 0.72, "diffusion zone\n$l_{ss} = D/\\dot a$", color="C0", ha="right", va="bottom")
    ax.add_patch(FancyArrowPatch((1.0, 0.25), (2.0, 0.25), arrowstyle="-|>", mutation_scale=12, color="C3"))
    ax.text(1.5, 0.32, "tip speed $\\dot a$", color="C3", ha="center", va="bottom")
    for x in (-3.0, -1.5, 0.0, 1.5, 3.0):  # the grip pulls the top up
        ax.add_patch(FancyArrowPatch((x, h + 0.05), (x, h + 0.4), arrowstyle="-|>", mutation_scale=10, color="k"))
    ax.text(0, h + 0.5, "top $x_2 = h$: $u_2 = h\\varepsilon_\\infty$, $u_1 = 0$, no flux",
            ha="center", va="bottom")
    ax.text(-a / 2, -0.15, "crack face $x_1 < 0$: traction free;\nimmersed $\\mu = 0$, or not immersed: no flux",
            ha="center", va="top", color="C3")
    ax.text(a / 2, -0.15, "ligament $x_1 > 0$ (symmetry):\n$u_2 = 0$, $\\sigma_{12} = 0$, no flux",
            ha="center", va="top")
    ax.text(-a - 0.12, h / 2, "$x_1 = -a$:\n$u_1 = 0$, $t_2 = 0$,\n$\\mu = 0$", ha="right", va="center")
    far = "$\\mu = \\mu_\\infty = -2G\\Omega\\varepsilon_\\infty$"
    ax.text(a + 0.12, h / 2, "$x_1 = a$:\n$u_1 = 0$, $t_2 = 0$,\n" + far, ha="left", va="center")
    ax.annotate("", xy=(-a + 0.3, h), xytext=(-a + 0.3, 0), arrowprops={"arrowstyle": "<->", "lw": 0.8})
    ax.text(-a + 0.4, h / 2, "$h$", va="center")
    ax.annotate("", xy=(0.9, 1.15), xytext=(0.3, 1.15), arrowprops={"arrowstyle": "-|>", "lw": 0.8})
    ax.annotate("", xy=(0.3, 1.75 - 0.05), xytext=(0.3, 1.15), arrowprops={"arrowstyle": "-|>", "lw": 0.8})
    ax.text(0.95, 1.15, "$x_1$", va="center")
    ax.text(0.38, 1.6, "$x_2$", va="center")
    ax.text(-0.1, 0.06, "tip", color="C3", ha="right", va="bottom", fontsize=9)
    ax.text(a - 0.15, h - 0.12, "gel: $G$, $\\nu$, $M_0$, $\\Omega$", ha="right", va="top", fontsize=9, color="0.3")
    ax.set_xlim(-a - 1.9, a + 2.9)
    ax.set_ylim(-0.8, h + 0.9)
    ax.set_aspect("equal")
    ax.axis("off")
    fig.tight_layout()
    OUT.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(OUT, bbox_inches="tight", metadata={"Date": None, "Creator": None})
    print(OUT)


if __name__ == "__main__":
    main()
