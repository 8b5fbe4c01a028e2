"""The cohesive zone on the 3D sheet against the plane-stress strip (the thin limit).

The assembly's interface terms (:func:`ngcrack.fem.assembly.bilinear_form`,
:func:`ngcrack.physics.cohesive.traction_work`) do not depend on the dimension, so the sheet's
ligament plane x2 = 0, x1 > 0 becomes the interface: its u2 is no longer prescribed, the zone's
traction (5.2) acts on it, and far ahead mu = -2 eps_s with the strip strain eps_s of the
cohesive layer in series (footnote 4, (6.4)), as on the strip.  The in-plane mesh is the strip's
mesh with the zone (ligament layers), extruded over the sheet's layers
(:func:`ngcrack.models.sheet.build_mesh`); the solve is
:func:`ngcrack.models.sheet.solve_sheet` of a problem with the zone (:func:`zoned_sheet`).
J*_tip(z_k) = k delta_f^2/2 (5.10) from the opening delta_f at the front at each level, their
thickness mean (the front hats' weights), and the thickness mean of the domain integral with the
zone terms (5.9) as a check, against the plane-stress strip with the same zone: the thin limit.

Writes benchmarks/results/sheet_zone.csv (+ _machine.json); ``process_peak_rss_gib`` is the peak
of the one process that runs the cases in turn (so far), not of each solve.

``--part patch``: the tip patch (``SheetDiscretization.tip_patch``, the strip's circle of 0.1 h
around the tip for a zone where l_ss > h) on the thin sheet at Pe = 0.3, without it ("off") and
with it (the default, "auto"), against the same plane-stress strip: sheet_zone_patch.csv.

    OPENBLAS_NUM_THREADS=1 python benchmarks/sheet_zone.py
    OPENBLAS_NUM_THREADS=1 python benchmarks/sheet_zone.py --part patch
"""

from __future__ import annotations

import json
import os
import resource
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

RESULTS = Path(__file__).parent / "results"
CASES = [  # (t/h, Pe, l_c/h, order, zone): t/l_c = 2 and 0.2
    (0.02, 10.0, 1e-2, 2, "impermeable"), (0.02, 10.0, 1e-2, 3, "impermeable"), (0.002, 10.0, 1e-2, 2, "impermeable"),
    (0.02, 10.0, 1e-2, 2, "permeable"), (0.02, 10.0, 1e-2, 3, "permeable"), (0.02, 10.0, 1e-2, 4, "permeable"),
    (0.002, 10.0, 1e-2, 2, "permeable"), (0.002, 10.0, 1e-2, 3, "permeable"),
]
"""The permeable zone with immersed faces, as the paper pairs them; order 4/5 at t/h = 0.02 is the
reference of the order study (309k dofs, 17 GiB: :data:`MEMORY_LIMIT_GIB`)."""
MEMORY_LIMIT_GIB = 20.0
PATCH_CASES = [  # (t/h, Pe, l_c/h, order, zone, tip_patch): t/l_c = 0.2, l_ss = 3.3 h
    (0.002, 0.3, 1e-2, 2, "impermeable", "off"), (0.002, 0.3, 1e-2, 2, "impermeable", None),
    (0.002, 0.3, 1e-2, 3, "impermeable", "off"), (0.002, 0.3, 1e-2, 3, "impermeable", None),
    (0.002, 0.3, 1e-2, 2, "permeable", "off"), (0.002, 0.3, 1e-2, 2, "permeable", None),
]


def zoned_sheet(thickness: float, peclet: float, cohesive_length: float, zone: str):
    """The sheet with the zone (immersed faces, the default)."""
    import ngcrack as nc

    return nc.SheetProblem(peclet=peclet, thickness=thickness, cohesive_length=cohesive_length, zone=zone)


def sheet_with_zone(thickness: float, peclet: float, cohesive_length: float, order: int, zone: str,
                    tip_patch: str | None = None) -> dict:
    """One sheet solve (:func:`ngcrack.models.sheet.solve_sheet`) with the zone."""
    import ngsolve as ngs

    import ngcrack as nc
    from ngcrack.models import sheet

    ngs.SetNumThreads(1)
    disc = nc.SheetDiscretization(order=order, memory_limit_gib=MEMORY_LIMIT_GIB, tip_patch=tip_patch)
    r = sheet.solve_sheet(zoned_sheet(thickness, peclet, cohesive_length, zone), disc, keep_solution=False)
    return {"ndof": r.ndof, "J_tip_mean": r.J_over_Je, "J_tip_mid": r.front.J_mid,
            "J_tip_surface": r.front.J_surface, "J_domain_mean": r.J_domain_over_Je, "J_spread": r.J_spread,
            "flags": ";".join(r.flags), "wall_s": r.wall_s, "solve_s": r.timings["solve_s"],
            "process_peak_rss_gib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2 ** 20}


def main(argv=None):
    import argparse
    import sys

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--part", choices=["zone", "patch"], default="zone",
                        help="zone: CASES into sheet_zone.csv; patch: PATCH_CASES into sheet_zone_patch.csv")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(Path(__file__).parent))
    import ngcrack as nc
    from results_io import machine_info, write_rows

    name = "sheet_zone" if args.part == "zone" else "sheet_zone_patch"
    cases = [(*case, None) for case in CASES] if args.part == "zone" else PATCH_CASES
    rows = []
    strips: dict = {}
    for t, pe, lc, order, zone, patch in cases:
        if (pe, lc, zone) not in strips:  # the plane-stress strip with the same zone, default discretisation
            strips[(pe, lc, zone)] = nc.solve(zoned_sheet(t, pe, lc, zone).plane_stress_strip(),
                                              keep_solution=False, snapshot=False).J_over_Je
        row = {"thickness": t, "Pe": pe, "cohesive_length": lc, "zone": zone, "order": order}
        if args.part == "patch":
            row["tip_patch"] = patch or "auto"
        row.update({"t_over_lc": t / lc, "t_over_lss": t * pe, **sheet_with_zone(t, pe, lc, order, zone, patch),
                    "J_strip_plane_stress": strips[(pe, lc, zone)]})
        row["change_to_strip"] = row["J_tip_mean"] - row["J_strip_plane_stress"]
        print(row, flush=True)
        rows.append(row)
        write_rows(RESULTS / f"{name}.csv", rows)
    (RESULTS / f"{name}_machine.json").write_text(json.dumps(machine_info(threads=1), indent=1) + "\n")


if __name__ == "__main__":
    main()
