"""Applied: for the paper's Section 6.3 numbers (D*_s = 1e-11 m^2/s, h = 10 mm, crack speeds
0.001-10 mm/s, so Pe = 1e3-1e7) and sheets 0.5, 1 and 3 mm thick, which law holds over the
speeds, and the intrinsic toughness the 3D sheet gives against the plane-stress inversion:
Lambda_sheet/Lambda_plane_stress = Gamma_3D/Gamma_ss at the same measured strain (the ratio does
not depend on the strain or on G).  From the shipped sheet map (ngcrack.io.tables.sheet_fraction)
and the Lambda tables, as ``ngcrack toughness`` with a ``thickness`` in the material file.
Writes benchmarks/results/sheet_applied.csv.

    OPENBLAS_NUM_THREADS=1 python benchmarks/sheet_applied.py
"""

from __future__ import annotations

from pathlib import Path

from ngcrack.studies.toughness import Measurement, intrinsic_toughness
from ngcrack.studies.units import Experiment, Material, Specimen
from results_io import write_rows  # benchmarks/ is on sys.path

RESULTS = Path(__file__).parent / "results"
SPEEDS_MM_S = (0.001, 0.01, 0.1, 1.0, 10.0)
THICKNESS_MM = (0.5, 1.0, 3.0)


def main():
    material = Material(shear_modulus=1e4, poisson_ratio=0.2414, diffusivity=1e-11)
    rows = []
    for faces in ("immersed", "not-immersed"):
        for t in THICKNESS_MM:
            experiment = Experiment(material, Specimen(half_width=0.01, thickness=t * 1e-3))
            out = intrinsic_toughness(experiment, [Measurement(v * 1e-3, 0.05) for v in SPEEDS_MM_S], faces=faces)
            for v, r in zip(SPEEDS_MM_S, out):
                rows.append({"faces": faces, "thickness_mm": t, "speed_mm_s": v, "Pe": r["peclet"],
                             "t_over_lss": r["t_over_lss"], "f": r["sheet_fraction"],
                             "f_error": r["sheet_fraction_error"], "Lambda_plane_stress": r["Lambda"],
                             "Lambda_sheet": r["Lambda_sheet"], "ratio": r["toughness_sheet"] / r["toughness"],
                             "source": r["sheet_source"]})
    write_rows(RESULTS / "sheet_applied.csv", rows)
    for row in rows:
        print(row)


if __name__ == "__main__":
    main()
