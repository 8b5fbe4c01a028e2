"""The sheet's in-plane discretisation, measured on its 2D proxies: the plane-stress strip at the
sheet's Pe and the plane-strain strip at the matched Pe/(2(1 - nu)) (the thin sheet and the thick
sheet's interior), on the sheet's in-plane mesh and orders.

Why 2D: the sheet's mesh is the strip's 2D mesh extruded, and a change of the in-plane mesh moves the
sheet's thickness mean as it moves these strips (benchmarks/results/sheet_scale.csv: the sheet at
t/l_ss = 1e3 and 1e4, t/h = 1, moved by +1.5e-3 and +2.4e-3 when tip_maxh was halved, the
plane-strain proxy by +1.4e-3 and +2.6e-3), while a 2D solve costs a second.  So the in-plane error
of a sheet discretisation is read here, against a converged 2D reference (order 6/7, the tip's star
fixed by a circle of r = 0.06, ``tip_patch``), and the sheet's own benchmark (sheet_scale.py) checks
it in 3D at the points that matter.

For each Pe and plane condition (``variant``):

- ``sheet default``: order 3/4 on the sheet's default in-plane mesh (``SheetDiscretization().plane()``);
- ``sheet order 2``: order 2/3 on the default in-plane mesh;
- ``sheet coarse plane``: order 3/4 on the choice table's coarser plane (maxh 1, tip_maxh 0.1);
- ``inner lever``: the plane of benchmarks/sheet_scale.py's INNER: order 3/4 with 4/5 from l_ss to
  r = 0.1 h (the sheet's ``inner_radius``) and 2/3 beyond r = h (``core_radius``, ``outer_order``),
  maxh 1, tip_maxh 0.1, tip_patch 0.1, tip_depth 1e-2;
- ``thick lever``, ``fine lever``: the planes of sheet_scale.py's other levers (:func:`lever_plane` of
  their settings, one for each plane): the orders raised from 0.1 l_ss, and for the fine lever
  elements of at most 0.5 h (their x3 layers are not in a 2D proxy);
- ``strip default``: the strip's own default (order 5/6, tip_maxh 0.05, no circle), and with the tip's
  star fixed by a circle of r = 0.06 (``tip_patch``);

``error`` is its J*/J_e against the reference, ``scatter`` the largest change over neighbouring meshes
(tip_maxh times 0.9, 0.8, 0.7: the same discretisation on a mesh Netgen makes a little differently),
which is what the tip's star costs: without the circle the elements at the tip are whatever Netgen
leaves there, and at tip_maxh = 0.035 the strip's default is 1.3e-3 off at Pe = 1e4.

    OPENBLAS_NUM_THREADS=1 python benchmarks/sheet_inplane.py [--table: only the package table from the CSV]

writes benchmarks/results/sheet_inplane.csv (+ _machine.json), which the sheet page renders, and
ngcrack/models/sheet_inplane_table.csv (each plane's error at each Pe: the larger ``worst_error`` of
the two conditions), which the sheet's choice (ngcrack.models.sheet_choice) reads.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import os
import time
from pathlib import Path

from sheet_scale import INNER, LEVERS  # benchmarks/ is on sys.path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
RESULTS = Path(__file__).parent / "results"
PACKAGE = Path(__file__).parent.parent / "ngcrack" / "models" / "sheet_inplane_table.csv"
PECLET = (1.0, 10.0, 100.0, 300.0, 1000.0, 3000.0, 10000.0, 100000.0)
NU = 0.2414
REFERENCE = {"order": 6, "tip_patch": 0.06, "tip_maxh": 0.025}


def lever_plane(settings: dict) -> tuple[dict, dict]:
    """The 2D proxy of a sheet lever's ``settings`` (benchmarks/sheet_scale.py): the strip's
    Discretization of its in-plane mesh and orders, and its order tiers for :func:`inner_tier` (its
    x3 layers have no 2D counterpart)."""
    from ngcrack.inputs.sheet import SheetDiscretization

    disc = SheetDiscretization(**settings)
    plane = {"order": disc.order, "wake": "off", "maxh": disc.maxh, "tip_maxh": disc.tip_maxh,
             "tip_patch": disc.tip_patch, "tip_depth": disc.tip_depth}
    tier = {"radius": disc.inner_radius, "from": disc.inner_from, "order": disc.inner_order,
            "core": disc.core_radius, "outer_order": disc.outer_order}
    return plane, tier


def _lever_planes() -> dict[str, tuple[dict, dict]]:
    """The proxies of ``sheet_scale.LEVERS`` by label, one for each plane (a lever whose plane an
    earlier one has, as the fine lever on 5 layers the fine lever's, is left out)."""
    out: dict[str, tuple[dict, dict]] = {}
    for lever in LEVERS.values():
        plane = lever_plane(lever.settings)
        if plane not in [lever_plane(INNER), *out.values()]:
            out[lever.label] = plane
    return out


VARIANTS = {  # name: (Discretization settings, order tiers or None)
    "sheet default": ({"order": 3, "wake": "off", "tip_patch": "off"}, None),
    "sheet coarse plane": ({"order": 3, "wake": "off", "tip_patch": "off", "maxh": 1.0, "tip_maxh": 0.1}, None),
    "sheet order 2": ({"order": 2, "wake": "off", "tip_patch": "off"}, None),
    "inner lever": lever_plane(INNER),
    **_lever_planes(),
    "strip default": ({}, None),
    "strip default, circle 0.06": ({"tip_patch": 0.06}, None),
}
SCATTER = (0.9, 0.8, 0.7)


@contextlib.contextmanager
def inner_tier(tier: dict | None):
    """The strip solved with the sheet's order tiers (:attr:`ngcrack.SheetDiscretization.inner_radius`,
    ``core_radius``): ``ngcrack.models.strip.coupled_problem`` with the elements whose nearest vertex
    lies between ``from`` l_ss and ``radius`` h raised to ``order`` and those wholly beyond ``core``
    lowered to ``outer_order`` (the displacement one more in each), as the sheet's levers have them,
    for this benchmark only (the strip itself has no such tiers)."""
    from ngcrack.models import sheet, strip

    if tier is None:
        yield
        return
    build, couple, meshes = strip.build_mesh, strip.coupled_problem, []

    def build_mesh(problem, disc):
        meshes.append(build(problem, disc))
        return meshes[-1]

    def coupled_problem(problem, disc, formulation=None):
        coupled = couple(problem, disc, formulation)
        raised = sheet.inner_elements(meshes[-1], tier["from"] * problem.diffusion_length, tier["radius"])
        lowered = sheet.outer_elements(meshes[-1], tier["core"])
        return dataclasses.replace(coupled, inner_elements=raised, inner_orders=(tier["order"] + 1, tier["order"]),
                                   outer_elements=lowered, outer_orders=(tier["outer_order"] + 1, tier["outer_order"]))

    strip.build_mesh, strip.coupled_problem = build_mesh, coupled_problem
    try:
        yield
    finally:
        strip.build_mesh, strip.coupled_problem = build, couple


def solve(problem, settings: dict, tier: dict | None) -> float:
    import ngcrack as nc

    with inner_tier(tier):
        return nc.solve(problem, nc.Discretization(**settings)).J_over_Je


def main():
    import ngcrack as nc
    from results_io import machine_info, write_rows  # benchmarks/ is on sys.path

    rows = []
    for condition in ("stress", "strain"):
        for pe in PECLET:
            sheet = nc.SheetProblem(peclet=pe, thickness=1.0, poisson_ratio=NU)
            problem = sheet.plane_stress_strip() if condition == "stress" else sheet.plane_strain_strip()
            t0 = time.perf_counter()
            reference = solve(problem, REFERENCE, None)
            own = solve(problem, {**REFERENCE, "order": 5}, None) - reference
            for name, (settings, tier) in VARIANTS.items():
                value = solve(problem, settings, tier)
                size = nc.Discretization(**settings).tip_size
                near = [solve(problem, {**settings, "tip_maxh": factor * size}, tier) for factor in SCATTER]
                rows.append({"condition": condition, "Pe_sheet": pe, "Pe_strip": problem.peclet,
                             "variant": name, "J_over_Je": value, "reference": reference,
                             "reference_order5_change": own, "error": value - reference,
                             "scatter": max(abs(v - value) for v in near),
                             "worst_error": max(abs(v - reference) for v in [value, *near])})
                print(rows[-1], flush=True)
            print(f"{condition} Pe {pe:g}: {time.perf_counter() - t0:.0f} s", flush=True)
    write_rows(RESULTS / "sheet_inplane.csv", rows)
    write_table(rows)
    (RESULTS / "sheet_inplane_machine.json").write_text(json.dumps(machine_info(
        source="benchmarks/sheet_inplane.py"), indent=1) + "\n")


def write_table(rows: list[dict]) -> None:
    """ngcrack/models/sheet_inplane_table.csv: plane (the variants but the strip's own), Pe (the
    sheet's), error (the larger |error| of the two plane conditions, on the plane's own mesh) and
    worst (the larger worst_error: with the neighbouring meshes)."""
    table: dict[tuple[str, float], list[float]] = {}
    for r in rows:
        if not r["variant"].startswith("strip default"):
            entry = table.setdefault((r["variant"], r["Pe_sheet"]), [0.0, 0.0])
            entry[0] = max(entry[0], abs(r["error"]))
            entry[1] = max(entry[1], r["worst_error"])
    lines = ["# The sheet's in-plane error on its 2D proxies (ngcrack.models.sheet_choice.inplane_error); "
             "regenerate: python benchmarks/sheet_inplane.py", "plane,Pe,error,worst"]
    lines += [f"{plane},{pe:g},{error:.3g},{worst:.3g}" for (plane, pe), (error, worst) in table.items()]
    PACKAGE.write_text("\n".join(lines) + "\n")


def rewrite_table() -> None:
    """The package table again from benchmarks/results/sheet_inplane.csv (no solve)."""
    import csv

    with open(RESULTS / "sheet_inplane.csv", newline="") as fh:
        rows = [{**r, "Pe_sheet": float(r["Pe_sheet"]), "error": float(r["error"]),
                 "worst_error": float(r["worst_error"])} for r in csv.DictReader(fh)]
    write_table(rows)


if __name__ == "__main__":
    import sys

    rewrite_table() if "--table" in sys.argv[1:] else main()
