"""The 3D sheet at the scale of real sheets (t/l_ss up to 1e4): the lever that makes it fit, against
the all-3D solve, and the large-t/l_ss law from computed points.

Where the cost goes: the sheet's mesh is the strip's 2D mesh (about 210 elements, most of them in
the tip grading) extruded over at most 8 x3 layers; at order 3/4 (mu/u) the condensed system has
about 540 nonzeros a row and the direct solver's factor, not the assembly, takes the memory (at
t/l_ss = 1e3: 1.4 GiB after the assembly, 9.4 GiB peak in the factorisation, umfpack; pardiso's
nested-dissection ordering gives the same peak).  More than half of the 2D elements lie beyond
r = 1 (h) of the front, where the sheet is in plane stress and its fields are smooth: the lever is
the full orders only in a core around the front and mu of order ``outer_order`` (u one more)
beyond it (``SheetDiscretization(core_radius=..., outer_order=...)``).

Parts (``--part``):

- ``lever``: at t/l_ss = 1e3 (t/h = 1, Pe = 1e3) the all-3D solve, the core on its layers, and the
  lever (the core on layers graded by 4 from 0.25 l_ss, at most 8: they reach t/2 at t/l_ss = 1e4);
  at t/l_ss = 1e4 (t/h = 1, Pe = 1e4) the lever, its richer neighbours (a core of 2, finer
  layers, order 2/3 beyond the core: its convergence) and the all-3D default, which needs more
  than the 8 GiB;
- ``inner``: the inner lever (:data:`INNER`: the core with 2/3 beyond it, 4/5 from l_ss to 0.1 h, the
  tip's star fixed by a circle) at t/l_ss = 2 ... 1e4 (:data:`INNER_CASES`), each with its richer solve
  on the same mesh and neighbouring meshes, which make its bar;
- ``thick``: the thick lever (:data:`THICK`: the inner lever on 5 x3 layers, raised from 0.1 l_ss) at
  t/l_ss = 2 ... 1e4 (:data:`THICK_CASES`), with its richer solve on the same mesh, a neighbouring
  mesh and 7 layers;
- ``fine``: the fine lever (:data:`FINE`: the inner lever on in-plane elements of at most 0.5 h) at
  t/l_ss = 2 ... 1e3 (:data:`FINE_CASES`, thin sheets among them), with its richer solve on the same
  mesh and a neighbouring mesh;
- ``fine thick``: the fine lever on 5 layers (:data:`FINE_THICK`) at t/l_ss = 1e3 ... 1e4
  (:data:`FINE_THICK_CASES`, thin sheets among them), its checks as the thick lever's;
- ``supg``: the SUPG lever (:data:`SUPG`: the thick lever with SUPG's tau capped in the plane, not by
  the x3 layers) at t/l_ss = 2 ... 1e4 (:data:`SUPG_CASES`, thin sheets down to t/h = 0.02), its
  checks as the thick lever's; and the default discretisation with both caps at the map's thinnest
  sheets (:data:`SUPG_DEFAULT_CASES`);
- ``law``: the inner lever's points at t/l_ss = 1e3 ... 1e4 (t/h = 1 and 0.1, both face cases), from
  which ``--write`` fits the law of 1 - f; ``old law``: the same points of the lever on the default
  plane, whose in-plane error put f above 1.

Each solve in its own subprocess (``--one``), its peak resident set and CPU time from wait4; each
run appended to benchmarks/results/sheet_scale_runs.jsonl as it finishes (a rerun skips the runs
there).  ``--write`` writes benchmarks/results/sheet_scale.csv (+ _machine.json),
sheet_scale_law.csv and docs/guide/generated/sheet_scale.md (the sheet page's tables).

    OPENBLAS_NUM_THREADS=1 nice python benchmarks/sheet_scale.py --part lever
    OPENBLAS_NUM_THREADS=1 python benchmarks/sheet_scale.py --part inner   # the references alone: up to 21 GiB
    OPENBLAS_NUM_THREADS=1 nice python benchmarks/sheet_scale.py --part law
    python benchmarks/sheet_scale.py --write
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from results_io import last_line, run_measured  # benchmarks/ is on sys.path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")
HERE = Path(__file__).parent
RESULTS = HERE / "results"
RUNS = RESULTS / "sheet_scale_runs.jsonl"
PAGE = HERE.parent / "docs" / "guide" / "generated" / "sheet_scale.md"
MEMORY_LIMIT = 8.0  # GiB: the budget for one solve
ALL_3D_LIMIT = 13.0  # GiB: the all-3D reference solves, run one at a time on the shared machine
LAYERS_1E3 = {"surface_layer": 0.25, "layer_ratio": 0.3}  # benchmarks/sheet_large.py's layers
CORE = {"core_radius": 1.0, "outer_order": 1}
LAYERS = {"surface_layer": 0.25, "layer_ratio": 0.25, "max_layers": 8}  # reach t/2 from 0.25 l_ss at t/l_ss = 1e4
LAW_LEVER = {**CORE, **LAYERS}
COARSE_PLANE = {"maxh": 1.0, "tip_maxh": 0.1}  # the in-plane base of the sheet choice table's coarse rows
LEVER = [  # (label, t/h, Pe, faces, options)
    ("all-3D", 1.0, 1000.0, "immersed", {**LAYERS_1E3, "memory_limit": ALL_3D_LIMIT}),
    ("core 1, outer 1/2", 1.0, 1000.0, "immersed", {**LAYERS_1E3, **CORE}),
    ("lever", 1.0, 1000.0, "immersed", LAW_LEVER),
    ("lever", 1.0, 10000.0, "immersed", LAW_LEVER),
    ("lever, core 2", 1.0, 10000.0, "immersed", {**LAW_LEVER, "core_radius": 2.0}),
    ("lever", 0.1, 100000.0, "immersed", LAW_LEVER),
    ("lever + coarse plane", 0.1, 100000.0, "immersed", {**LAW_LEVER, **COARSE_PLANE}),
    ("lever + coarse plane", 1.0, 10000.0, "immersed", {**LAW_LEVER, **COARSE_PLANE}),
    ("lever, finer layers", 1.0, 10000.0, "immersed",
     {**CORE, "surface_layer": 0.125, "layer_ratio": 0.3, "max_layers": 10}),
    ("lever, outer 2/3", 1.0, 10000.0, "immersed", {**LAW_LEVER, "outer_order": 2}),
    ("all-3D", 1.0, 10000.0, "immersed", {"memory_limit": ALL_3D_LIMIT}),
    ("lever", 0.1, 10000.0, "immersed", LAW_LEVER),
    ("lever, finer plane", 0.1, 10000.0, "immersed", {**LAW_LEVER, "tip_maxh": 0.025}),
    ("lever, 7 layers", 0.1, 100000.0, "immersed", {**LAW_LEVER, "layer_ratio": 0.2, "max_layers": 7}),
    ("lever, 7 layers", 1.0, 10000.0, "immersed", {**LAW_LEVER, "layer_ratio": 0.2, "max_layers": 7}),
    ("all-3D", 0.1, 1000.0, "immersed", {**LAYERS_1E3, "memory_limit": ALL_3D_LIMIT}),
    ("lever", 0.1, 1000.0, "immersed", LAW_LEVER),
    ("lever, finer plane", 1.0, 10000.0, "immersed", {**LAW_LEVER, "tip_maxh": 0.025}),
    ("lever, finest plane", 0.1, 10000.0, "immersed", {**LAW_LEVER, "tip_maxh": 0.0125}),
    ("lever, finer plane", 1.0, 1000.0, "immersed", {**LAW_LEVER, "tip_maxh": 0.025}),
    ("lever, finer plane", 1.0, 3000.0, "immersed", {**LAW_LEVER, "tip_maxh": 0.025}),
]
INNER = {"core_radius": 1.0, "outer_order": 2, "surface_layer": 0.25, "layer_ratio": 0.2, "max_layers": 7,
         "tip_depth": 0.01, "tip_patch": 0.1, "tip_maxh": 0.1, "maxh": 1.0, "inner_radius": 0.1}
"""The inner lever: the core's orders lowered to 2/3 beyond r = 1 (not 1/2: on this plane's elements of
size 1 that moves the thickness mean by 1.4e-3 between neighbouring meshes at t/h = 1, where r = 1 is no
more than t), raised to 4/5 from l_ss to r = 0.1 (where the
fields pass from drained to undrained, nearly incompressible in the sheet's interior), the in-plane mesh
with its tip star fixed by a circle of r = 0.1 (``tip_patch``: without it J* scatters by up to 1e-3
between meshes at Pe >= 1e3, benchmarks/sheet_inplane.py) and 7 x3 layers graded by 5 from 0.25 l_ss."""
INNER_REFERENCE = {**INNER, "order": 4, "inner_order": 5, "memory_limit": 21.0}
INNER_BAND_REFERENCE = {**INNER, "inner_order": 5, "memory_limit": 21.0}
INNER_CASES = [(1.0, 1000.0), (1.0, 10000.0), (0.1, 10000.0), (0.1, 100000.0), (0.05, 4000.0), (0.1, 1000.0),
               (0.1, 100.0), (1.0, 20.0), (0.2, 10.0), (0.05, 20000.0)]
INNER_PARTS = [  # (label, options): at each case; the references alone on the machine (up to 19 GiB)
    ("inner lever", INNER),
    ("inner lever, tip_maxh 0.08", {**INNER, "tip_maxh": 0.08}),
    ("inner reference", INNER_REFERENCE),
    ("inner reference, band 5/6", INNER_BAND_REFERENCE),
]
INNER_SKIP = {("inner reference", 1.0, 10000.0), ("inner reference", 0.1, 10000.0),  # 290-330k dofs: beyond
              ("inner reference", 0.1, 100000.0), ("inner reference", 0.05, 20000.0)}  # 23 GiB (267k: 20.5)
"""The cases without the full reference; they get the band 5/6 one (the core's order not raised)."""
THICK = {**INNER, "max_layers": 5, "inner_from": 0.1}
"""The thick lever: the inner lever on 5 x3 layers (graded by 5 from 0.25 l_ss, the last one taking the
rest) instead of 7, its orders raised from 0.1 l_ss (not l_ss: on the 2D proxies with the core, the
inner lever's plane is 3.6e-4 off at Pe = 1e3 in plane strain, 2.5e-4 from 0.1 l_ss).  Below t/l_ss of
about 200 the 7 layers allowed are not all used; above it the layers given up are the thick
interior's, where J*(x3) is flat (at t/l_ss = 1e4, t/h = 1 the peak falls from 9.6 to 6.5 GiB)."""
THICK_CASES = [(1.0, 1000.0, "immersed"), (1.0, 10000.0, "immersed"), (0.1, 10000.0, "immersed"),
               (0.1, 100000.0, "immersed"), (1.0, 10000.0, "not-immersed"),
               (0.2, 10.0, "immersed"), (0.1, 100.0, "immersed"), (1.0, 20.0, "immersed"), (0.1, 1000.0, "immersed")]
"""Where the thick lever is checked: t/l_ss = 1e3 and 1e4 at t/h = 0.1 and 1, so that it holds for t/h
in [0.1, 1] (at t/h = 0.05 its elements of size h are 20 t across, and there the inner lever scatters
by 7.5e-4 between neighbouring meshes at t/l_ss = 1e3: the fine lever's case); and the inner lever's
cases at t/l_ss = 2, 10, 20 and 100, where its 5 layers are all the layers there are, so that it
serves where the inner lever's plane, raised from l_ss only, is over tol/3 (Pe ~ 1e3)."""
FINE = {**INNER, "maxh": 0.5, "inner_from": 0.1}
"""The fine lever: the inner lever with in-plane elements of at most 0.5 h instead of h, its orders
raised from 0.1 l_ss.  In a thin sheet the elements of size h beyond the tip grading are 20 t across
(t/h = 0.05): there the inner lever scatters by 1.3e-3 between neighbouring meshes and is 1.0e-3 from
its richer solve, while on elements of 0.5 h it moves by 2e-6 between them and is 7e-5 from that
richer solve (t/l_ss = 200)."""
FINE_CASES = [(0.1, 1000.0), (0.05, 4000.0), (0.02, 10000.0), (0.1, 10000.0), (1.0, 1000.0), (0.05, 20000.0),
              (0.05, 40.0), (0.05, 200.0), (0.05, 400.0), (0.05, 2000.0)]
"""Where the fine lever is checked: t/l_ss = 100, 200 (t/h = 0.05 and 0.02) and 1e3 (t/h = 0.1, 1 and 0.05),
the ends of the bands 100-200 and 200-1000; and thin sheets (t/h = 0.05) at t/l_ss = 2, 10, 20 and 100,
where the inner and thick levers are measured from t/h = 0.1 only."""
FINE_LIMITS = {(0.1, 10000.0): 12.0, (0.05, 20000.0): 12.0}
"""The fine lever's memory limit (GiB) where its estimate is over the 8 GiB of :data:`MEMORY_LIMIT`: at
t/l_ss = 1e3 on elements of 0.5 h it needs about 9 GiB (the default limit of a solve is 10)."""
FINE_THICK = {**FINE, "max_layers": 5}
"""The fine lever on the thick lever's 5 layers: thin sheets (t/h < 0.1) at t/l_ss = 1e3 and beyond, where
the fine lever on 7 layers needs more than 9 GiB."""
FINE_THICK_CASES = [(0.05, 20000.0), (0.05, 100000.0), (0.1, 100000.0), (1.0, 10000.0)]
"""Where the fine thick lever is checked: t/l_ss = 1e3 and 5e3 at t/h = 0.05, 1e4 at t/h = 0.1 and 1."""
SUPG = {**THICK, "supg_cap": "in-plane"}
"""The SUPG lever: the thick lever with SUPG's tau capped by each element's smallest in-plane extent
(``supg_cap="in-plane"``), not by its x3 layer.  Capped by its layers, tau all but vanishes wherever the
layers are far thinner than the elements are wide, in a thin sheet nearly everywhere, and the transport
there is Galerkin's on elements of mesh Peclet number up to ~1e4: the mean then moves by 7.3e-4 between
neighbouring in-plane meshes at t/h = 0.05, t/l_ss = 200 (the scatter that the fine lever's elements of
0.5 h damp), by 4.2e-5 with the in-plane cap.  The 2D proxies do not see it (in 2D both caps are the
same), so its plane is the thick lever's."""
SUPG_CASES = [(0.05, 4000.0), (0.02, 10000.0), (0.05, 20000.0), (0.05, 100000.0), (0.02, 50000.0),
              (0.02, 100000.0), (0.1, 100000.0), (1.0, 10000.0), (0.02, 100.0), (0.02, 1000.0), (0.05, 2000.0),
              (0.2, 10.0), (1.0, 20.0), (0.1, 1000.0)]
"""Where the SUPG lever is checked: thin sheets (t/h = 0.05 and 0.02) from t/l_ss = 2 to the end of the Pe
range (5e3 and 2e3), t/l_ss = 1e4 at t/h = 0.1 and 1, the far end of the bands, and the thick lever's
cases at t/l_ss = 2, 20 and 100 (t/h = 0.2, 1 and 0.1), where the in-plane cap leaves tau larger on the
free face's thin layers of a thick sheet."""
SUPG_SEALED = [(1.0, 10000.0), (0.05, 20000.0)]
"""Where the SUPG lever is checked with not-immersed faces too: t/l_ss = 1e4 (t/h = 1, as the thick lever)
and a thin sheet at 1e3."""
SUPG_CAP_CASES = [(0.05, 4000.0), (0.02, 10000.0)]
"""Where the SUPG lever's mesh is also solved with the layer cap and its neighbouring mesh (not in its bar):
the scatter the cap makes."""
SUPG_DEFAULT_CASES = [(0.01, 100.0), (0.01, 1000.0), (0.03, 1000.0)]
"""Where the default discretisation (the map's) is solved with both SUPG caps: the map's thin sheets at
its largest Pe, where the layers cap tau most."""
TIP_CHECK = {"tip_maxh 0.08": {"tip_maxh": 0.08}}
"""A lever's neighbouring mesh."""
BAND_CHECK = {"band 5/6": {"inner_order": 5, "memory_limit": 21.0}}
"""A lever's richer solve on the same mesh: its inner tier one order up."""
LAYERS_CHECK = {"7 layers": {"max_layers": 7, "memory_limit": 21.0}}
"""A 5-layer lever's x3 check: the same settings on 7 layers."""


@dataclass(frozen=True)
class Lever:
    """A lever of the choice table checked by a part of this benchmark: the runs' ``label``, the
    table's ``variant``, its ``settings``, its ``cases`` ((t/h, Pe, faces)) and its ``checks`` (label
    suffix: options over the settings); ``limits``, the memory limit (GiB) of its solves at a case
    (t/h, Pe) where its estimate is over :data:`MEMORY_LIMIT` (a check's own limit wins); ``beside``,
    runs of its part that are not its checks ((label, options), not in its bar)."""

    label: str
    variant: str
    settings: dict
    cases: list
    checks: dict
    limits: dict = field(default_factory=dict)
    beside: list = field(default_factory=list)

    @property
    def layered(self) -> bool:
        """Whether its x3 layers are checked (:data:`LAYERS_CHECK`)."""
        return set(LAYERS_CHECK) <= set(self.checks)

    def runs(self) -> list[tuple[str, dict]]:
        """(label, options) of every run: at each case the lever, then its checks; then ``beside``."""
        out = []
        for t, pe, faces in self.cases:
            limit = {"memory_limit": self.limits[(t, pe)]} if (t, pe) in self.limits else {}
            for name, extra in {"": {}, **self.checks}.items():
                out.append((f"{self.label}, {name}" if name else self.label,
                            {"thickness": t, "Pe": pe, "faces": faces, **limit, **self.settings, **extra}))
        return out + self.beside


def _supg_beside() -> list[tuple[str, dict]]:
    """The SUPG lever's runs beside its checks: at :data:`SUPG_CAP_CASES` its mesh with the layer cap
    and that on the neighbouring mesh (the scatter the cap makes), and the default with both caps at
    :data:`SUPG_DEFAULT_CASES`."""
    layer_cap = {"": {}, **{f", {name}": extra for name, extra in TIP_CHECK.items()}}
    out = [(f"supg lever, layer cap{name}", {"thickness": t, "Pe": pe, "faces": "immersed", **SUPG,
                                              "supg_cap": "element", **extra})
           for t, pe in SUPG_CAP_CASES for name, extra in layer_cap.items()]
    return out + [(label, {"thickness": t, "Pe": pe, "faces": "immersed", "memory_limit": 12.0, **extra})
                  for t, pe in SUPG_DEFAULT_CASES
                  for label, extra in (("default", {}), ("default, in-plane SUPG", {"supg_cap": "in-plane"}))]


LEVERS = {
    "thick": Lever("thick lever", "core 1 + inner 4/5 + 5 layers", THICK, THICK_CASES,
                   {**TIP_CHECK, **BAND_CHECK, **LAYERS_CHECK}),
    "fine": Lever("fine lever", "core 1 + inner 4/5 + maxh 0.5", FINE,
                  [(t, pe, "immersed") for t, pe in FINE_CASES], {**TIP_CHECK, **BAND_CHECK}, limits=FINE_LIMITS),
    "fine thick": Lever("fine thick lever", "core 1 + inner 4/5 + maxh 0.5 + 5 layers", FINE_THICK,
                        [(t, pe, "immersed") for t, pe in FINE_THICK_CASES],
                        {**TIP_CHECK, **BAND_CHECK, **LAYERS_CHECK}),
    "supg": Lever("supg lever", "core 1 + inner 4/5 + 5 layers + in-plane SUPG", SUPG,
                  [(t, pe, "immersed") for t, pe in SUPG_CASES] + [(t, pe, "not-immersed") for t, pe in SUPG_SEALED],
                  {**TIP_CHECK, **BAND_CHECK, **LAYERS_CHECK}, beside=_supg_beside()),
}
"""The levers after the inner lever, by part (``--part``): each checked at its cases against its richer
solve, its neighbouring mesh and (5 layers) 7 layers; benchmarks/sheet_scale_report.py makes their
bars and choice-table rows from these."""
LAW = [(t, pe, faces) for faces in ("immersed", "not-immersed") for t, pe in  # the ends of each curve first
       ((1.0, 1000.0), (1.0, 10000.0), (0.1, 10000.0), (0.1, 100000.0), (1.0, 3000.0), (0.1, 30000.0))]


def one(options: dict) -> dict:
    """Solve one sheet in this process: the JSON-able row (with the local J*(x3))."""
    from ngcrack.inputs.sheet import SheetDiscretization, SheetProblem
    from ngcrack.models.sheet import solve_sheet

    options = dict(options)
    problem = SheetProblem(peclet=options.pop("Pe"), thickness=options.pop("thickness"),
                           faces=options.pop("faces"))
    limit = options.pop("memory_limit", MEMORY_LIMIT)
    disc = SheetDiscretization(memory_limit_gib=limit, inverse="umfpack", **options)
    t0 = time.perf_counter()
    result = solve_sheet(problem, disc, keep_solution=False)
    front = result.front
    return {"J_over_Je": result.J_over_Je, "J_mid_over_Je": front.J_mid, "ndof": result.ndof,
            "layers": len(front.layers) - 1, "memory_estimate_gib": front.memory_estimate_gib,
            "x3": list(map(float, front.x3)), "J_x3": list(map(float, front.J_over_Je)),
            "J_band": float(front.J_band), "solve_s": result.timings.get("solve_s"),
            "wall_s": time.perf_counter() - t0, "J_spread": result.J_spread, "orders": disc.order_label()}


def run(options: dict) -> dict:
    """:func:`one` in a subprocess at low priority, with its peak resident set and CPU time."""
    stats, out, err = run_measured(["nice", sys.executable, __file__, "--one", json.dumps(options)])
    row = {"options": options, **stats}
    if stats["returncode"] != 0:
        row["error"] = last_line(err, "failed")
    else:
        row.update(json.loads(out.strip().splitlines()[-1]))
    return row


def done_runs() -> dict[str, dict]:
    done = {}
    if RUNS.exists():
        for line in RUNS.read_text().splitlines():
            if line.strip():
                row = json.loads(line)
                done[json.dumps(row["options"], sort_keys=True)] = row
    return done


def cases(part: str) -> list[tuple[str, dict]]:
    if part == "lever":
        return [(label, {"thickness": t, "Pe": pe, "faces": faces, **opts}) for label, t, pe, faces, opts in LEVER]
    if part == "inner":
        out = [(label, {"thickness": t, "Pe": pe, "faces": "immersed", **opts})
               for label, opts in INNER_PARTS for t, pe in INNER_CASES
               if (label, t, pe) not in INNER_SKIP
               and (label != "inner reference, band 5/6" or ("inner reference", t, pe) in INNER_SKIP)]
        out += [(label, {"thickness": 1.0, "Pe": 10000.0, "faces": "not-immersed", **INNER, **extra})
                for label, extra in (("inner lever", {}), ("inner lever, tip_maxh 0.08", {"tip_maxh": 0.08}))]
        out += [(f"inner lever, tip_maxh {size:g}", {"thickness": 0.05, "Pe": 4000.0, "faces": "immersed",
                                                     **INNER, "tip_maxh": size}) for size in (0.05, 0.04)]
        out += [(f"inner lever, tip_maxh {size:g}, circle 0.05",  # finer near the front: the scatter stays
                 {"thickness": 0.05, "Pe": 4000.0, "faces": "immersed", **INNER, "tip_maxh": size, "tip_patch": 0.05})
                for size in (0.025, 0.02)]
        out += [("inner lever, fewer tip levels, inner 0.05",  # fewer dofs, yet a higher peak: umfpack's fill
                 {"thickness": t, "Pe": pe, "faces": "immersed", **INNER, "tip_depth": 0.1, "inner_radius": 0.05})
                for t, pe in ((1.0, 10000.0), (0.1, 100000.0))]
        out += [(f"inner lever, x3 {name}",  # the x3 layers are not the scatter's cause either
                 {"thickness": 0.05, "Pe": 4000.0, "faces": "immersed", **INNER, **extra})
                for name, extra in (("9 by 0.3", {"max_layers": 9, "layer_ratio": 0.3}), ("5", {"max_layers": 5}),
                                    ("from 0.1 l_ss, 8", {"surface_layer": 0.1, "max_layers": 8}))]
        out += [(f"inner lever, outer 1/2{', tip_maxh 0.08' if size != 0.1 else ''}",  # why outer_order is 2
                 {"thickness": 1.0, "Pe": 1000.0, "faces": "immersed", **INNER, "outer_order": 1, "tip_maxh": size})
                for size in (0.1, 0.08)]
        return out
    if part in LEVERS:
        return LEVERS[part].runs()
    if part == "old law":
        return [("lever", {"thickness": t, "Pe": pe, "faces": faces, **LAW_LEVER}) for t, pe, faces in LAW]
    return [("inner lever", {"thickness": t, "Pe": pe, "faces": faces, **INNER}) for t, pe, faces in LAW]


def solve_part(part: str, only: str | None = None) -> None:
    done = done_runs()
    for label, options in cases(part):
        if only and only != label and only != options["faces"]:
            continue
        key = json.dumps(options, sort_keys=True)
        if key in done and "error" not in done[key]:
            continue
        row = {"label": label, **run(options)}
        with open(RUNS, "a") as fh:
            fh.write(json.dumps(row) + "\n")
        done[key] = row
        print(f"{label} {options}: J/Je = {row.get('J_over_Je')}, ndof {row.get('ndof')}, "
              f"{row['cpu_s']:.0f} s CPU, {row['process_s']:.0f} s wall, {row['peak_rss_gib']:.2f} GiB "
              f"{row.get('error', '')}", flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--one", default=None, help=argparse.SUPPRESS)
    parser.add_argument("--part", default=None,
                        choices=("lever", "inner", *LEVERS, "law", "old law"))
    parser.add_argument("--only", default=None, help="only the cases of this label or face case")
    parser.add_argument("--write", action="store_true", help="write the CSV files and the page's tables")
    args = parser.parse_args()
    if args.one:
        print(json.dumps(one(json.loads(args.one))))
        return
    if args.part:
        solve_part(args.part, args.only)
    if args.write:
        from sheet_scale_report import write_all  # benchmarks/ is on sys.path

        write_all(done_runs())


if __name__ == "__main__":
    main()
