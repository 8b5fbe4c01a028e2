"""The tolerance table of ``ngcrack run --tol``: the cheapest measured discretisation per case class.

For each case (model strip; condition x faces x Pe decade x zone none / impermeable / permeable at
each l_c/h of ``ZONE_LCS``) the candidates (families of mesh knobs, element orders within each: order
first, then the knobs) are solved and compared with the converged reference of
``benchmarks/defaults.py`` (order 8, the crack-face wake layers on, strip twice as long; its
J_reference column is reused for the zone-free cases, and the same reference at order 7 is solved
for the zone cases, whose displacements are of order p + 2).  Every solve is one row of
benchmarks/results/tolerance_errors.csv (appended as it finishes: a killed run resumes).

The table (``--table``): Pe bands [Pe_k, Pe_k+1] between neighbouring measured decades; for each
band and each tolerance of ``TOLERANCES`` the candidate of fewest dofs whose error at both ends of
the band, times ``SAFETY``, is at most the tolerance, and that of no higher order of its family
measured there exceeds the tolerance (a dip of an unsettled error does not qualify). Bands where no
candidate qualifies have no row for that tolerance (``ngcrack run --tol`` then refuses it for such
a case); a band without a row at 1e-4, the CLI's default, is left out (its cases keep
``Discretization()``). Written into the package, ``ngcrack/inputs/tolerance_table.csv`` (read by
``ngcrack.inputs.tolerance.tolerance_choice``), with the machine and the date in its header.

    OPENBLAS_NUM_THREADS=1 python benchmarks/tolerance_table.py --part strip   # 40 cases
    OPENBLAS_NUM_THREADS=1 python benchmarks/tolerance_table.py --part zone    # plane stress, 20 cases
    OPENBLAS_NUM_THREADS=1 python benchmarks/tolerance_table.py --part zone --lc 1e-5   # one l_c/h only
    OPENBLAS_NUM_THREADS=1 python benchmarks/tolerance_table.py --table        # write the table
    OPENBLAS_NUM_THREADS=1 python benchmarks/tolerance_table.py --check 1e-4 1e-3   # the choices solved
    OPENBLAS_NUM_THREADS=1 python benchmarks/tolerance_table.py --check-between   # ... between the decades
    OPENBLAS_NUM_THREADS=1 python benchmarks/tolerance_table.py --part strip --nu 0.1   # at another nu
    OPENBLAS_NUM_THREADS=1 python benchmarks/tolerance_table.py --check-nu 0.17 0.3 0.4   # ... between them

The Poisson ratio: the rows of ERRORS carry the nu of their case (:data:`NU0`, that of
benchmarks/defaults.py, for the zone rows and the first study); at another nu (``--nu``) the
references are solved here (:data:`REFERENCE`, into results/tolerance_references_nu.csv).  The
table holds the choices at each measured nu; ``tolerance_choice`` takes, between two of them, the
costlier of their two choices, checked at nu between them by ``--check-nu``.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import ngcrack as nc
from ngcrack.inputs.tolerance import tolerance_choice
from results_io import machine_info, write_rows  # benchmarks/ is on sys.path

HERE = Path(__file__).parent
ERRORS = HERE / "results" / "tolerance_errors.csv"
DEFAULTS = HERE / "results" / "defaults.csv"
NU_REFERENCES = HERE / "results" / "tolerance_references_nu.csv"
"""The references (:data:`REFERENCE`) of the zone-free cases at nu other than :data:`NU0`, one row
each (appended as it is solved: a killed run resumes)."""
TABLE = HERE.parent / "ngcrack" / "inputs" / "tolerance_table.csv"

NU0 = 0.2414
"""The Poisson ratio of benchmarks/defaults.py, the paper's: ERRORS rows without a nu are at it."""
TOLERANCES = (1e-2, 1e-3, 1e-4, 1e-5, 1e-6)
DEFAULT_TOLERANCE = 1e-4
"""``ngcrack run``'s default: a band that no candidate meets it in is left out of the table."""
SAFETY = 3.0
"""A candidate meets tol in a band when SAFETY x its larger error at the band's two ends <= tol."""

STRIP_PECLET = [1e-3, 1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6]
ZONE_PECLET = [1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6]
"""Every decade: measured every second one only, the table missed a peak of the permeable zone's
error at Pe = 0.1 (l_c/h = 1e-5: order 5 1.4e-4 off, where it is 9e-6 and 2e-6 at Pe = 0.01 and
1), found by ``--check-between``."""
ZONE_LCS = (1e-2, 1e-5)
"""The representative cohesive lengths l_c/h of the zone rows: 1e-2, and the paper's 1e-5 (Figs.
7-12, 15, 16); ``tolerance_choice`` applies each within a decade of it."""
ZONES = {"permeable": "immersed", "impermeable": "not-immersed"}
"""The zone type and the face case it is measured with (the paper's pairs, the CLI's defaults)."""

REFERENCE = dict(order=8, wake="on", length=80.0)  # benchmarks/defaults.py
ZONE_REFERENCE = dict(order=7, wake="on", length=80.0)  # benchmarks/vs_script.py

FAMILIES = {  # name -> (knobs, orders)
    "default": ({}, range(1, 7)),
    "wake": ({"wake": "on"}, range(3, 7)),
    "deep": ({"wake": "on", "tip_depth": 1e-7}, range(5, 7)),
    "coarse": ({"maxh": 1.0}, range(1, 7)),
}
"""Candidate discretisations: the default mesh at orders 1-6, the crack-face wake layers on (a
knob only in plane stress without a zone and for Pe > 1, l_ss < h: elsewhere "auto" already makes
them, or there are none), the tip graded to 1e-7 min(h, l_ss) with them, and the default mesh
with core elements of h instead of 0.5 h (at Pe = 1, plane stress, immersed, order 3: 2.9k dofs
1.2e-5 off, where the default mesh takes 4.7k for 7.5e-6)."""
ZONE_FAMILIES = {"default": ({}, range(1, 7)), "coarse": ({"maxh": 1.0, "wake_depth": 1.0}, range(1, 7))}
"""The zone's candidates: the default mesh, and a coarser one (core elements of h, the wake and
ligament layers down to l_ss instead of 0.1 l_ss).  Why the coarser one: at Pe = 1e6, l_c/h =
1e-5, order 2 the default mesh is 1.5e-4 off with 17.4k dofs, the coarse one 1.9e-4 with 12.6k
(and its Newton solve 0.46 s against 0.75 s), so at --tol 1e-3 it is the cheaper choice."""

KNOBS = ("wake", "tip_depth", "maxh", "wake_depth")
"""The Discretization fields a table row sets besides the order (others: the defaults)."""

FIELDS = ["condition", "faces", "zone", "lc", "Pe", "family", "order", "wake", "tip_depth", "ndof",
          "J_over_Je", "J_reference", "error", "wall_s", "solve_s", "newton_iterations", "maxh", "wake_depth", "nu"]
NU_FIELDS = ["condition", "faces", "nu", "Pe", "J_reference", "ndof", "wall_s", "order", "wake", "length"]
FAMILY_RANK = list(FAMILIES) + [name for name in ZONE_FAMILIES if name not in FAMILIES]
"""Ties in dofs go to the family listed first: the plainer one."""


def _solve(problem, disc):
    return nc.solve(problem, disc, snapshot=False, keep_solution=False)


def _measured() -> list[dict]:
    """The rows of ERRORS (one per solved candidate, the columns of :data:`FIELDS`)."""
    if not ERRORS.exists():
        return []
    with open(ERRORS) as fh:
        return list(csv.DictReader(fh))


def _nu(row) -> float:
    """The Poisson ratio of a row of ERRORS (:data:`NU0` where the column is empty or absent)."""
    return float(row["nu"]) if row.get("nu") else NU0


def _done() -> set:
    return {(r["condition"], r["faces"], r["zone"], _lc(r), float(r["Pe"]), r["family"], int(r["order"]), _nu(r))
            for r in _measured()}


def _zone_reference(condition, faces, zone, lc, pe, nu=NU0) -> float | None:
    """The reference of a zone case already measured (each row of ERRORS carries it)."""
    for r in _measured():
        if (r["condition"], r["faces"], r["zone"], _lc(r), float(r["Pe"]), _nu(r)) == (condition, faces, zone, lc,
                                                                                      pe, nu):
            return float(r["J_reference"])
    return None


def _lc(row) -> float | None:
    return float(row["lc"]) if row.get("lc") else None


def _append(row: dict, path: Path = ERRORS, fields=FIELDS) -> None:
    """Append ``row`` to ``path`` (the header first in a new file; a file written before the
    column nu was added is rewritten once with it, :data:`NU0` in its rows)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.exists():
        with open(path) as fh:
            old = list(csv.DictReader(fh))
        if old and "nu" not in old[0]:
            write_rows(path, [{**r, "nu": NU0} for r in old])
    new = not path.exists()
    with open(path, "a", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=fields)
        if new:
            writer.writeheader()
        writer.writerow(row)


def _stored_references(nu: float = NU0) -> dict:
    """The references (condition, faces, Pe) -> J*/J_e at ``nu``: benchmarks/results/defaults.csv
    at :data:`NU0`, :data:`NU_REFERENCES` elsewhere."""
    if nu == NU0:
        with open(DEFAULTS) as fh:
            return {(r["condition"], r["faces"], float(r["Pe"])): float(r["J_reference"]) for r in csv.DictReader(fh)}
    if not NU_REFERENCES.exists():
        return {}
    with open(NU_REFERENCES) as fh:
        return {(r["condition"], r["faces"], float(r["Pe"])): float(r["J_reference"]) for r in csv.DictReader(fh)
                if float(r["nu"]) == nu}


def _reference(problem) -> float:
    """The zone-free reference of ``problem`` (:data:`REFERENCE`): stored, or solved and, away from
    :data:`NU0`, appended to :data:`NU_REFERENCES`."""
    nu = problem.poisson_ratio
    ref = _stored_references(nu).get((problem.condition, problem.faces, problem.peclet))
    if ref is None:
        r = _solve(problem, nc.Discretization(**REFERENCE))
        ref = r.J_over_Je
        if nu != NU0:
            _append({"condition": problem.condition, "faces": problem.faces, "nu": nu, "Pe": problem.peclet,
                     "J_reference": ref, "ndof": r.ndof, "wall_s": r.wall_s, **REFERENCE}, NU_REFERENCES, NU_FIELDS)
    return ref


def _cases(part: str, conditions, lcs=ZONE_LCS):
    if part == "strip":
        for condition in conditions:
            for faces in ("immersed", "not-immersed"):
                for pe in STRIP_PECLET:
                    yield condition, faces, "", None, pe
    else:
        for lc in lcs:
            for condition in conditions:
                for zone, faces in ZONES.items():
                    for pe in ZONE_PECLET:
                        yield condition, faces, zone, lc, pe


def measure(part: str, conditions, zones=None, lcs=ZONE_LCS, nu: float = NU0, peclets=None) -> None:
    """Solve every candidate of every case of ``part`` (of the zone types ``zones``, default
    all; at Poisson ratio ``nu``; at the Pe of ``peclets``, default every decade) not yet in
    ERRORS (read again before each case, so that two processes can share a part)."""
    families = FAMILIES if part == "strip" else ZONE_FAMILIES
    for condition, faces, zone, lc, pe in _cases(part, conditions, lcs):
        if (zone and zones and zone not in zones) or (peclets and pe not in peclets):
            continue
        done = _done()
        todo = [(name, knobs, p) for name, (knobs, orders) in families.items() for p in orders
                if (condition, faces, zone, lc, pe, name, p, nu) not in done
                and not (name == "wake" and (condition == "strain" or pe <= 1))]  # "auto" or none
        if not todo:
            continue
        kw = {"cohesive_length": lc, "zone": zone} if zone else {}
        problem = nc.StripProblem(peclet=pe, faces=faces, condition=condition, poisson_ratio=nu, **kw)
        if zone:
            ref = _zone_reference(condition, faces, zone, lc, pe, nu)
            if ref is None:
                ref = _solve(problem, nc.Discretization(**ZONE_REFERENCE)).J_over_Je
        else:
            ref = _reference(problem)
        for name, knobs, p in todo:
            disc = nc.Discretization(order=p, **knobs)
            r = _solve(problem, disc)
            row = {"condition": condition, "faces": faces, "zone": zone, "lc": lc if zone else "",
                   "Pe": pe, "family": name, "order": p, "wake": disc.wake, "tip_depth": disc.tip_depth,
                   "maxh": disc.maxh, "wake_depth": disc.wake_depth, "ndof": r.ndof,
                   "J_over_Je": r.J_over_Je, "J_reference": ref,
                   "error": abs(r.J_over_Je - ref), "wall_s": r.wall_s,
                   "solve_s": r.timings.get("solve_s"), "newton_iterations": r.newton_iterations, "nu": nu}
            _append(row)
            print(f"nu={nu:g} {condition} {faces} {zone or '-'} lc={lc} Pe={pe:g} {name} p={p} ndof={r.ndof} "
                  f"err={row['error']:.1e} solve {row['solve_s']:.2f}s", flush=True)


def _class_order(item):
    (condition, faces, zone, lc, nu), _ = item
    # the rows at NU0 first (as they were before the nu column), then by nu; a zone's: larger l_c first
    return nu != NU0, nu, condition, faces, zone, -float(lc) if lc else 0.0


def _settled(cand, common, low, high, tol) -> bool:
    """Whether ``cand`` (family, order) meets ``tol`` with the safety factor at both band ends
    and no higher order of its family is measured above ``tol`` there: a dip of an error that
    has not settled (measured: the impermeable zone at l_c/h = 1e-5, Pe = 1e6, errors 1.5e-5,
    7.5e-5, 3.1e-5 at orders 3, 4, 5; the strip at Pe = 1e6, immersed, default mesh, 9.5e-6,
    4.3e-5, 7.2e-5 at orders 4, 5, 6) may qualify only for a tolerance the family stays below."""
    family, order = cand

    def error(c):
        return max(float(low[c]["error"]), float(high[c]["error"]))
    higher = [c for c in common if c[0] == family and c[1] > order]
    return SAFETY * error(cand) <= tol and all(error(c) <= tol for c in higher)


def choose(rows: list[dict]) -> list[dict]:
    """The table's rows from the measured ``rows`` (see the module docstring)."""
    classes: dict = {}
    for r in rows:
        key = (r["condition"], r["faces"], r["zone"], r["lc"], _nu(r))
        cand = (r["family"], int(r["order"]))
        classes.setdefault(key, {}).setdefault(float(r["Pe"]), {})[cand] = r
    out = []
    for (condition, faces, zone, lc, nu), by_pe in sorted(classes.items(), key=_class_order):
        pes = sorted(by_pe)
        for lo, hi in zip(pes[:-1], pes[1:]):
            common = set(by_pe[lo]) & set(by_pe[hi])
            band = []
            for tol in TOLERANCES:
                best = None
                for cand in common:
                    a, b = by_pe[lo][cand], by_pe[hi][cand]
                    error = max(float(a["error"]), float(b["error"]))
                    ndof = max(int(a["ndof"]), int(b["ndof"]))
                    rank = (ndof, cand[1], FAMILY_RANK.index(cand[0]))  # ties: the plainer family
                    if _settled(cand, common, by_pe[lo], by_pe[hi], tol) and (best is None or rank < best[0]):
                        best = (rank, a, error)
                if best is None:
                    continue
                (ndof, order, _), a, error = best
                band.append({"model": "strip", "condition": condition, "faces": faces, "zone": zone or "none",
                             "lc": a["lc"] or "", "Pe_low": lo, "Pe_high": hi, "tol": tol, "order": order,
                             "wake": a["wake"], "tip_depth": float(a["tip_depth"]), "error": error,
                             "ndof": ndof, "maxh": float(a["maxh"]), "wake_depth": float(a["wake_depth"]),
                             "nu": nu})
            if any(r["tol"] == DEFAULT_TOLERANCE for r in band):  # else the band keeps the default
                out += band
            else:
                print(f"no candidate meets {DEFAULT_TOLERANCE:g} in nu {nu:g} {condition} {faces} {zone or '-'} "
                      f"lc {lc or '-'} "
                      f"[{lo:g}, {hi:g}]: left out (Discretization() there)")
    return out


def write_table(rows: list[dict]) -> None:
    info = machine_info(safety=SAFETY, source="benchmarks/tolerance_table.py",
                        reference="order 8, wake on, length 80 (zone: order 7)")
    with open(TABLE, "w", newline="") as fh:
        fh.write("# The tolerance table of ngcrack run --tol (ngcrack.inputs.tolerance.tolerance_choice).\n")
        fh.write("# Regenerate: python benchmarks/tolerance_table.py --part strip --part zone --table\n")
        fh.write(f"# nu: the strip measured at {', '.join(f'{nu:g}' for nu in sorted({r['nu'] for r in rows}))} "
                 f"(--part strip --nu NU), the zones at {NU0:g}\n")
        fh.write(f"# machine: {json.dumps(info)}\n")
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        for r in rows:
            writer.writerow({k: (f"{v:g}" if k == "nu" else f"{v:.3g}" if isinstance(v, float) else v)
                             for k, v in r.items()})


def _unverified(result) -> bool:
    """Whether the result carries the flag ``tol_unverified`` (a zone's two J* differ by more
    than the tolerance: ngcrack.analysis.checks.result_flags)."""
    return any(f.startswith("tol_unverified") for f in result.flags)


def _choice_rows(problem, tolerances, ref: float) -> list[dict]:
    """``problem`` solved with the table's choice at each of ``tolerances``, against ``ref``: one
    row each (printed as it is solved)."""
    rows = []
    zone, lc = problem.zone or "", problem.cohesive_length if problem.zone else None
    for tol in tolerances:
        choice = tolerance_choice(problem, tol)
        disc = nc.Discretization.for_tolerance(problem, tol)
        r = _solve(problem, disc)
        error = abs(r.J_over_Je - ref)
        rows.append({"condition": problem.condition, "faces": problem.faces, "zone": zone, "lc": lc or "",
                     "Pe": problem.peclet, "nu": problem.poisson_ratio, "tol": tol, "source": choice.source,
                     "table_nu": " ".join(f"{m:g}" for m in choice.table_nu), "verified": choice.verified,
                     "order": disc.order,
                     "wake": disc.wake, "tip_depth": disc.tip_depth, "maxh": disc.maxh,
                     "wake_depth": disc.wake_depth, "ndof": r.ndof, "J_over_Je": r.J_over_Je, "J_reference": ref,
                     "error": error, "within": error <= tol, "wall_s": r.wall_s, "solve_s": r.timings.get("solve_s"),
                     "J_domain": r.J_domain_over_Je, "tol_unverified": _unverified(r)})
        print(f"nu={problem.poisson_ratio:g} {problem.condition} {problem.faces} {zone or '-'} lc={lc} "
              f"Pe={problem.peclet:g} tol={tol:g} "
              f"{choice.source} p={disc.order} ndof={r.ndof} err={error:.1e} {'ok' if error <= tol else 'OVER'} "
              f"solve {rows[-1]['solve_s']:.2f}s", flush=True)
    return rows


def _write_check(output: Path, rows: list[dict]) -> None:
    write_rows(output, rows)
    (output.parent / (output.stem + "_machine.json")).write_text(json.dumps(machine_info(), indent=1) + "\n")


def check(tolerances, output: Path) -> None:
    """Solve the 40 cases of benchmarks/defaults.py (and the zone cases) with the table's choice
    (``Discretization.for_tolerance``, the package's table) at each of ``tolerances``, against
    their references; write ``output``."""
    stored = _stored_references()
    zone_refs = {(r["condition"], r["faces"], r["zone"], float(r["lc"]), float(r["Pe"])): float(r["J_reference"])
                 for r in _measured() if r["zone"]}
    cases = [(c, f, "", None, pe, ref) for (c, f, pe), ref in sorted(stored.items())]
    cases += [(c, f, z, lc, pe, ref) for (c, f, z, lc, pe), ref in sorted(zone_refs.items())]
    rows = []
    for condition, faces, zone, lc, pe, ref in cases:
        kw = {"cohesive_length": lc, "zone": zone} if zone else {}
        problem = nc.StripProblem(peclet=pe, faces=faces, condition=condition, **kw)
        rows += _choice_rows(problem, tolerances, ref)
    _write_check(output, rows)
    bad = [r for r in rows if not r["within"]]
    print(f"{len(rows) - len(bad)} of {len(rows)} within their tolerance; largest solve "
          f"{max(r['solve_s'] for r in rows):.2f} s (loaded machine)")


BETWEEN_PECLET = [0.3, 3.0, 30.0, 3e3, 3e5]
"""Strip Pe between the measured decades, where the table's choice rests on its safety factor."""
BETWEEN_ZONE_PECLET = [0.03, 0.3, 3.0, 30.0, 3e3, 3e5]


def check_between(tolerances, output: Path) -> None:
    """Solve cases between the measured Pe decades (:data:`BETWEEN_PECLET`: the 20 strip cases of
    both conditions and face cases; the zone cases at :data:`BETWEEN_ZONE_PECLET`) with the
    table's choice at each of ``tolerances``, against a reference solved here (order 8, or 7 with
    a zone; wake on, length 80); write ``output``."""
    cases = [(c, f, "", None, pe) for c in ("stress", "strain") for f in ("immersed", "not-immersed")
             for pe in BETWEEN_PECLET]
    cases += [("stress", faces, zone, lc, pe) for lc in ZONE_LCS for zone, faces in ZONES.items()
              for pe in BETWEEN_ZONE_PECLET]
    rows = []
    for condition, faces, zone, lc, pe in cases:
        kw = {"cohesive_length": lc, "zone": zone} if zone else {}
        problem = nc.StripProblem(peclet=pe, faces=faces, condition=condition, **kw)
        if all(tolerance_choice(problem, tol).source != "table" for tol in tolerances):
            continue  # outside the table (the permeable zone at l_c/h = 1e-2 above Pe = 100)
        ref = _solve(problem, nc.Discretization(**(ZONE_REFERENCE if zone else REFERENCE))).J_over_Je
        rows += _choice_rows(problem, tolerances, ref)
    _write_check(output, rows)
    bad = [r for r in rows if not r["within"]]
    print(f"{len(rows) - len(bad)} of {len(rows)} within their tolerance between the decades")


NU_CHECK = (0.17, 0.3, 0.4)
"""Poisson ratios between the measured ones, where the table's choice rests on its rule (the
costlier of the two neighbouring choices)."""


def check_nu(nus, tolerances, output: Path, conditions=("stress", "strain")) -> None:
    """Solve the zone-free cases (both face cases, every Pe decade of :data:`STRIP_PECLET`, the
    ``conditions``) at each Poisson ratio of ``nus`` with the table's choice at each of
    ``tolerances`` (none: the references only), against :data:`REFERENCE` (solved here once, kept
    in :data:`NU_REFERENCES`); the rows are appended to ``output`` case by case (a case already
    there at every tolerance is skipped: a killed run resumes, two processes can share it)."""
    def done() -> set:
        if not output.exists():
            return set()
        with open(output) as fh:
            return {(float(r["nu"]), r["condition"], r["faces"], float(r["Pe"]), float(r["tol"]))
                    for r in csv.DictReader(fh)}
    for nu in nus:
        for condition, faces, _, _, pe in _cases("strip", conditions):
            if tolerances and all((nu, condition, faces, pe, tol) in done() for tol in tolerances):
                continue
            problem = nc.StripProblem(peclet=pe, faces=faces, condition=condition, poisson_ratio=nu)
            ref = _reference(problem)
            for row in _choice_rows(problem, tolerances, ref) if tolerances else []:
                _append(row, output, list(row))
    if output.exists():
        with open(output) as fh:
            rows = [r for r in csv.DictReader(fh) if float(r["nu"]) in nus]
        bad = [r for r in rows if r["within"] != "True"]
        print(f"{len(rows) - len(bad)} of {len(rows)} within their tolerance at nu = {', '.join(map(str, nus))}")
        (output.parent / (output.stem + "_machine.json")).write_text(json.dumps(machine_info(), indent=1) + "\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--part", action="append", choices=["strip", "zone"], default=[])
    parser.add_argument("--condition", action="append", choices=["stress", "strain"], default=None)
    parser.add_argument("--zone", action="append", choices=list(ZONES), default=None,
                        help="--part zone: only these zone types")
    parser.add_argument("--lc", type=float, action="append", default=None,
                        help="--part zone: only these l_c/h (default: all of ZONE_LCS)")
    parser.add_argument("--nu", type=float, default=NU0,
                        help=f"--part: the Poisson ratio of the cases (default {NU0:g}); at another nu the "
                             "references are solved here into results/tolerance_references_nu.csv")
    parser.add_argument("--pe", type=float, action="append", default=None,
                        help="--part: only these Pe (default: every measured decade)")
    parser.add_argument("--table", action="store_true", help="write ngcrack/inputs/tolerance_table.csv")
    parser.add_argument("--check", type=float, nargs="*", default=None, metavar="TOL",
                        help="solve the defaults grid with the table's choice at these tolerances "
                             "(default 1e-4) into results/tolerance_check.csv")
    parser.add_argument("--check-between", type=float, nargs="*", default=None, metavar="TOL",
                        help="solve cases between the measured Pe decades with the table's choice at "
                             "these tolerances (default 1e-4 1e-3) into results/tolerance_between.csv")
    parser.add_argument("--check-nu", type=float, nargs="*", default=None, metavar="NU",
                        help=f"solve the defaults grid at these nu (default {' '.join(map(str, NU_CHECK))}) with the "
                             "table's choice at --check-tol into results/tolerance_check_nu.csv")
    parser.add_argument("--check-tol", type=float, nargs="*", default=[1e-4, 1e-3], metavar="TOL",
                        help="--check-nu's tolerances (default 1e-4 1e-3; none: the references only); "
                             "--condition narrows it too")
    args = parser.parse_args()
    for part in args.part:
        measure(part, args.condition or (["stress", "strain"] if part == "strip" else ["stress"]), args.zone,
                tuple(args.lc) if args.lc else ZONE_LCS, args.nu, args.pe)
    if args.table:
        rows = choose(_measured())
        write_table(rows)
        print(f"wrote {TABLE}: {len(rows)} rows")
    if args.check is not None:
        check(args.check or [1e-4], HERE / "results" / "tolerance_check.csv")
    if args.check_nu is not None:
        check_nu(args.check_nu or NU_CHECK, args.check_tol, HERE / "results" / "tolerance_check_nu.csv",
                 args.condition or ("stress", "strain"))
    if args.check_between is not None:
        check_between(args.check_between or [1e-4, 1e-3], HERE / "results" / "tolerance_between.csv")


if __name__ == "__main__":
    main()
