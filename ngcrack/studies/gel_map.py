"""The validity map of the linear theory: J*_gel/J*_linear - 1 of the finite-strain gel strip over
(Pe, eps_inf) for several gels, both plane conditions and face cases, and the criterion read from it.

::

    from ngcrack.studies import gel_map
    points = gel_map.map_points()                     # gel strips and their linear strips
    nc.sweep(points, store="gel_validity.sqlite")     # benchmarks/gel_map.py does this
    rows = gel_map.map_rows("gel_validity.sqlite")    # one row per gel point, beside its linear strip
    table = gel_map.criterion_rows(rows)              # eps_inf within 1 % and 5 %, and the toughness

Each gel point is a :class:`~ngcrack.inputs.strip.StripProblem` with ``law=GelLaw(...)`` and
``stretch = 1 + eps_inf``; its linear strip is the same Pe, condition and faces at the gel's
linearised nu (:attr:`~ngcrack.physics.gel.GelLaw.nu`), solved as a point of its own (one per
(nu, condition, faces, Pe), shared by every strain) at the order two above the gel's, the order
:func:`ngcrack.models.gel_strip.solve_gel_strip` compares with.  The deviation is
``deviation = J_gel_over_Je / J_linear_over_Je - 1`` (J_e of each theory its own:
G h (lam^2 + lam^-2 - 2) and 4 G h eps^2).

The criterion (:func:`strain_at`): the applied strain at which abs(deviation) first reaches a level
(1 %, 5 %) along the strains of a (gel, condition, faces, Pe), by linear interpolation in eps_inf
between the two grid strains that bracket the crossing, the deviation being exactly 0 at
eps_inf = 0 (the small-strain limit; docs/notes/gel.md (a)) so that a crossing below the smallest
strain is interpolated from the origin.  ``strain_interp_error`` is the distance to the quadratic
through the bracket and the next point below it: the interpolation's share of the uncertainty.
The toughness it corresponds to, per G h: ``Gh_eps2`` = eps^2, ``Je_over_Gh`` = lam^2 + lam^-2 - 2
(the gel's applied energy release rate at that strain) and ``Gamma_over_Gh`` = (J*/J_e) J_e/(G h),
the intrinsic toughness of a gel whose crack runs steadily at that strain; in J/m^2 for a gel of
shear modulus G and half width h (:func:`paper_scale`: the paper's gel and specimen).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from ..inputs.discretization import Discretization
from ..inputs.gel import GelDiscretization
from ..inputs.strip import StripProblem
from ..physics.gel import BOLTZMANN, WATER_VOLUME, GelLaw, j_elastic

__all__ = ["GELS", "PAPER_GEL", "PECLET", "PECLET_SUPG", "STRAINS", "COARSE_PECLET", "COARSE_STRAINS",
           "LEVELS", "CONDITIONS", "FACES",
           "GEL_ORDER", "PAPER_HALF_WIDTH", "PAPER_TEMPERATURE", "PAPER_TOUGHNESS", "MAP_COLUMNS",
           "CRITERION_COLUMNS", "default_store", "shear_modulus", "paper_scale", "gel_problem", "linear_problem",
           "map_points", "map_rows", "strain_at", "criterion_rows", "toughness_rows", "gel_label"]

GELS = ((1e-3, 0.2), (1e-3, 0.4), (1e-2, 0.4))
"""(N Omega, chi) of the map's gels: the paper's (nu = 0.2414) first."""
PAPER_GEL = GELS[0]
"""The gel whose linearised nu is the paper's 0.2414 (formulation section 14)."""
PECLET = (1e-3, 1e-2, 0.1, 1.0, 10.0)
"""Pe of the map without SUPG in the gel residual."""
PECLET_SUPG = (1e2, 1e3, 1e4)
"""Pe the map adds where the gel residual has SUPG."""
STRAINS = (0.01, 0.02, 0.03, 0.05, 0.07, 0.1, 0.15, 0.2, 0.3, 0.5)
"""eps_inf = lam - 1 of the map (the gel strip's range ends at lam = 1.5)."""
COARSE_PECLET = (1e-3, 0.1, 1.0, 10.0)
COARSE_STRAINS = (0.01, 0.02, 0.03, 0.05, 0.1, 0.2, 0.3, 0.5)
"""The grid the gels other than the paper's are solved on first (:func:`map_points`)."""
LEVELS = (0.01, 0.05)
"""The deviations of the criterion: the linear theory within 1 % and 5 %."""
CONDITIONS = ("stress", "strain")
FACES = ("immersed", "not-immersed")
GEL_ORDER = 3
"""The gel's order of mu (u one above) of the map; the linear strips at GEL_ORDER + 2."""
PAPER_HALF_WIDTH = 10e-3
"""h (m) of the paper's estimate of Pe in experiments ("h on the order of 10 mm", Section 7)."""
PAPER_TEMPERATURE = 298.0
"""T (K) of the gel law's kT when G is given in Pa (water's molecular volume)."""
PAPER_TOUGHNESS = 10.0
"""J/m^2: the paper's conclusion, linear poroelasticity for "brittle gels with fracture
toughness less than ~10 J/m^2"."""


def default_store() -> Path:
    """The store benchmarks/gel_map.py makes, gel_validity.sqlite in the results folder of the
    benchmarks of the source tree of this ngcrack (absent from an installed package)."""
    return Path(__file__).resolve().parents[2] / "benchmarks" / "results" / "gel_validity.sqlite"


SHIPPED_MAP = "gel_validity.csv"
"""The map's rows as benchmarks/gel_map.py wrote them (:data:`MAP_COLUMNS`), shipped in
ngcrack/io/data: what ``ngcrack figure gel`` draws without a store (an installed package has none)."""


def shipped_map() -> Path:
    """The path of the shipped map table (:data:`SHIPPED_MAP`)."""
    from importlib import resources

    return Path(str(resources.files("ngcrack.io.data").joinpath(SHIPPED_MAP)))


def read_map_table(path) -> list[dict]:
    """The rows of a map table written by benchmarks/gel_map.py (CSV of :data:`MAP_COLUMNS`): numbers
    as floats (empty: NaN), the gel's label, condition, faces, status and error as text."""
    import csv

    text = {"gel", "condition", "faces", "status", "error"}
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    if not rows or set(MAP_COLUMNS) - set(rows[0]):
        raise ValueError(f"{path} is not a map table of benchmarks/gel_map.py (columns {', '.join(MAP_COLUMNS)})")
    return [{k: (v if k in text else (float(v) if v not in ("", "None") else math.nan)) for k, v in row.items()}
            for row in rows]


def gel_label(n_omega: float, chi: float) -> str:
    """A gel's name in the tables and figures: N Omega and chi."""
    return f"N_Omega={n_omega:g}, chi={chi:g}"


def shear_modulus(law: GelLaw, *, molecular_volume: float = WATER_VOLUME,
                  temperature: float = PAPER_TEMPERATURE) -> float:
    """G in Pa of ``law`` (linearised about free swelling, N kT/lam0) for a solvent of molecular
    volume ``molecular_volume`` (m^3, water by default) at ``temperature`` (K)."""
    return law.G * BOLTZMANN * temperature / molecular_volume


def paper_scale() -> dict:
    """The scale of the paper's material: G (Pa) of the paper's gel (N Omega = 1e-3, chi = 0.2, water,
    298 K), h (m) of its Section 7, and G h (J/m^2)."""
    G = shear_modulus(GelLaw(N_Omega=PAPER_GEL[0], chi=PAPER_GEL[1]))
    return {"G_Pa": G, "h_m": PAPER_HALF_WIDTH, "Gh_J_per_m2": G * PAPER_HALF_WIDTH}


def gel_problem(n_omega: float, chi: float, peclet: float, strain: float, condition: str, faces: str) -> StripProblem:
    """The finite-strain gel strip of a map point (a sharp crack, stretch 1 + strain)."""
    return StripProblem(peclet=peclet, law=GelLaw(N_Omega=n_omega, chi=chi), stretch=1.0 + strain,
                        condition=condition, faces=faces)


def linear_problem(problem: StripProblem) -> StripProblem:
    """The linear strip a gel point is compared with: same Pe, condition and faces, the gel's nu."""
    return StripProblem(peclet=problem.peclet, poisson_ratio=problem.law.nu, condition=problem.condition,
                        faces=problem.faces)


def map_points(*, gels=GELS, peclet=PECLET, strains=STRAINS, conditions=CONDITIONS, faces=FACES,
               order: int = GEL_ORDER, coarse=(COARSE_PECLET, COARSE_STRAINS)
               ) -> list[tuple[StripProblem, Discretization | GelDiscretization]]:
    """(problem, discretization) pairs of the map, in the order worth solving them, by blocks of
    (gel, condition, faces): plane stress with immersed faces (the paper's case) for every gel first,
    the paper's gel before the others; then the paper's gel in the other cases; then the others.  Each
    block has its linear strips first, then its gel points by Pe and strain.  The gels other than the
    paper's take only the points of the ``coarse`` (Pe, strains) grid in their block, the rest of
    theirs at the end (``coarse=None``: every point in its block).  A sweep cut short keeps the
    first blocks."""
    paper = tuple(gels[0]) if tuple(PAPER_GEL) not in map(tuple, gels) else tuple(PAPER_GEL)
    blocks = [(tuple(g), c, f) for g in gels for c in conditions for f in faces]
    blocks.sort(key=lambda b: ((b[1], b[2]) != (conditions[0], faces[0]), b[0] != paper,
                               conditions.index(b[1]), faces.index(b[2]), [tuple(g) for g in gels].index(b[0])))
    now: list[tuple[StripProblem, Discretization | GelDiscretization]] = []
    later: list[tuple[StripProblem, Discretization | GelDiscretization]] = []
    gel_disc, linear_disc = GelDiscretization(order=order), Discretization(order=order + 2)
    for (n_omega, chi), condition, face in blocks:
        for pe in peclet:
            first = coarse is None or (n_omega, chi) == paper or pe in coarse[0]
            point = gel_problem(n_omega, chi, pe, strains[0], condition, face)
            (now if first else later).append((linear_problem(point), linear_disc))
        for pe in peclet:
            for eps in strains:
                first = coarse is None or (n_omega, chi) == paper or (pe in coarse[0] and eps in coarse[1])
                (now if first else later).append((gel_problem(n_omega, chi, pe, eps, condition, face), gel_disc))
    return now + later


MAP_COLUMNS = ("gel", "N_Omega", "chi", "nu", "condition", "faces", "Pe", "strain", "stretch", "status",
               "J_gel_over_Je", "J_linear_over_Je", "deviation", "deviation_error", "J_error", "J_spread",
               "J_linear_error", "slope", "slow_limit", "Gh_eps2", "Je_over_Gh", "Gamma_over_Gh",
               "inversion_error", "Je_paper_J_per_m2", "Gamma_paper_J_per_m2", "load_steps", "newton_iterations",
               "order", "linear_order", "wall_s", "error")
"""The columns of :func:`map_rows` (benchmarks/results/gel_validity.csv), in their order:
``deviation`` = J_gel_over_Je/J_linear_over_Je - 1; ``deviation_error`` its error bar from the gel's
``J_error`` and the linear strip's; ``slope`` = (J_gel_over_Je - J_linear_over_Je)/strain (its
eps -> 0 limit is the small-strain slope b of docs/notes/gel.md (a)); ``slow_limit`` the exact
J*/J_e of Pe -> 0 at the stretch (W_drained/W_undrained, which the points of Pe = 1e-3 approach);
``Gh_eps2`` = eps^2, ``Je_over_Gh`` =
lam^2 + lam^-2 - 2 and ``Gamma_over_Gh`` = J_gel_over_Je Je_over_Gh per G h; ``inversion_error`` the
relative error of the toughness the linear theory infers from the strain, J_linear_over_Je 4 eps^2
against Gamma_over_Gh (both J*/J_e and J_e linear against both finite-strain); the ``_paper`` columns
in J/m^2 for the paper's G h (:func:`paper_scale`)."""


def _law_of(row: dict) -> tuple[float, float] | None:
    """(N Omega, chi) of a stored row: the result's keys, or the problem's law (failed points)."""
    if row.get("N_Omega") is not None:
        return float(row["N_Omega"]), float(row["chi"])
    law = row.get("law")
    if isinstance(law, dict):
        return float(law["N_Omega"]), float(law["chi"])
    return None


def _number(value) -> float:
    return math.nan if value is None else float(value)


def _linear_key(nu: float, condition: str, faces: str, pe: float) -> tuple:
    return round(float(nu), 9), condition, faces, float(f"{pe:.12g}")


def map_rows(source, *, scale: dict | None = None) -> list[dict]:
    """The rows of the map from a sweep store (its path), its rows (:func:`ngcrack.studies.sweep.load_sweep`)
    or a map table (a ``.csv`` path, :func:`read_map_table`, as written):
    one per gel point (columns :data:`MAP_COLUMNS`), with the J*/J_e of its linear strip (the
    store's linear point at the gel's nu, Pe, condition and faces, the most accurate one when
    several); sorted by gel, condition, faces, Pe, strain.  A gel point without a stored linear
    strip takes the J_linear_over_Je its own result carries, if any; failed points have NaN
    values and their ``error``."""
    from .sweep import load_sweep

    if not isinstance(source, list) and str(source).endswith(".csv"):  # a map table: its rows as written
        return read_map_table(source)
    rows = load_sweep(source) if not isinstance(source, list) else source
    scale = scale or paper_scale()
    linear: dict[tuple, dict] = {}
    for row in rows:
        if _law_of(row) is None and row.get("model") == "strip" and row.get("status") == "ok":
            key = _linear_key(row["nu"], row["condition"], row["faces"], row["Pe"])
            if key not in linear or (row.get("ndof") or 0) >= (linear[key].get("ndof") or 0):
                linear[key] = row
    best: dict[tuple, dict] = {}
    for row in rows:
        law = _law_of(row)
        if law is None:
            continue
        strain = float(row["stretch"]) - 1.0 if row.get("stretch") is not None else float(row["strain"])
        ident = (law, row["condition"], row["faces"], float(row["Pe"]), round(strain, 12))
        old = best.get(ident)
        if old is None or (row.get("status") == "ok", row.get("ndof") or 0) >= (old.get("status") == "ok",
                                                                                 old.get("ndof") or 0):
            best[ident] = row
    out = []
    for (law, condition, faces, pe, strain), row in best.items():
        nu = GelLaw(N_Omega=law[0], chi=law[1]).nu
        lin = linear.get(_linear_key(nu, condition, faces, pe))
        ok = row.get("status") == "ok"
        j_gel = _number(row.get("J_over_Je")) if ok else math.nan
        j_lin = _number(lin["J_over_Je"]) if lin is not None else _number(row.get("J_linear_over_Je"))
        dev = j_gel / j_lin - 1.0
        err_gel, err_lin = _number(row.get("J_error")) if ok else math.nan, \
            _number(lin.get("J_error")) if lin is not None else math.nan
        # the error bar of a ratio: the relative errors add (a missing linear error counts as 0)
        dev_err = (1.0 + dev) * (err_gel / j_gel + (0.0 if math.isnan(err_lin) else err_lin / j_lin))
        lam = 1.0 + strain
        je = j_elastic(lam)
        out.append({
            "gel": gel_label(*law), "N_Omega": law[0], "chi": law[1], "nu": nu, "condition": condition,
            "faces": faces, "Pe": pe, "strain": strain, "stretch": lam, "status": row.get("status"),
            "J_gel_over_Je": j_gel, "J_linear_over_Je": j_lin, "deviation": dev, "deviation_error": dev_err,
            "J_error": err_gel, "J_spread": _number(row.get("J_spread")) if ok else math.nan,
            "J_linear_error": err_lin, "slope": (j_gel - j_lin) / strain,
            "slow_limit": _number(row.get("slow_limit")), "Gh_eps2": strain ** 2, "Je_over_Gh": je,
            "Gamma_over_Gh": j_gel * je, "inversion_error": j_lin * 4.0 * strain ** 2 / (j_gel * je) - 1.0,
            "Je_paper_J_per_m2": je * scale["Gh_J_per_m2"],
            "Gamma_paper_J_per_m2": j_gel * je * scale["Gh_J_per_m2"],
            "load_steps": row.get("load_steps"), "newton_iterations": row.get("newton_iterations"),
            "order": row.get("order"), "linear_order": lin.get("order") if lin is not None else None,
            "wall_s": row.get("wall_s"), "error": row.get("error")})
    gel_order = {gel_label(*g): i for i, g in enumerate(GELS)}
    out.sort(key=lambda r: (gel_order.get(r["gel"], len(GELS)), r["gel"], CONDITIONS.index(r["condition"]),
                            FACES.index(r["faces"]), r["Pe"], r["strain"]))
    return out


def strain_at(strains: Iterable[float], deviations: Iterable[float], level: float) -> dict:
    """Where abs(deviation) first reaches ``level`` along ``strains`` (ascending; NaN points are
    skipped; deviation(0) = 0 is taken as a point): ``strain`` interpolated linearly between the
    bracketing points (NaN when no point reaches the level: ``above`` is then the largest strain
    solved, the criterion holds at least to it), ``below``/``above`` the bracket,
    ``interp_error`` the distance to the quadratic through the bracket and the point below it."""
    eps = np.array([0.0, *strains], dtype=float)
    dev = np.abs(np.array([0.0, *deviations], dtype=float))
    keep = np.isfinite(dev)
    eps, dev = eps[keep], dev[keep]
    order = np.argsort(eps)
    eps, dev = eps[order], dev[order]
    hit = np.nonzero(dev >= level)[0]
    if hit.size == 0:
        return {"strain": math.nan, "below": float(eps[-1]), "above": math.nan, "interp_error": math.nan}
    i = int(hit[0])
    e0, e1, d0, d1 = eps[i - 1], eps[i], dev[i - 1], dev[i]
    strain = float(e0 + (level - d0) * (e1 - e0) / (d1 - d0))
    interp_error = math.nan
    if i >= 2:  # the quadratic through (i - 2, i - 1, i), its root in the bracket
        coeffs = np.polyfit(eps[i - 2:i + 1], dev[i - 2:i + 1] - level, 2)
        roots = [r.real for r in np.roots(coeffs) if abs(r.imag) < 1e-12 and e0 - 1e-12 <= r.real <= e1 + 1e-12]
        if roots:
            interp_error = float(min(abs(r - strain) for r in roots))
    return {"strain": strain, "below": float(e0), "above": float(e1), "interp_error": interp_error}


CRITERION_COLUMNS = ("gel", "N_Omega", "chi", "nu", "condition", "faces", "Pe", "level", "strain", "below",
                     "above", "strain_interp_error", "Gh_eps2", "Je_over_Gh", "Gamma_over_Gh",
                     "Je_paper_J_per_m2", "Gamma_paper_J_per_m2", "points")
"""The columns of :func:`criterion_rows` (benchmarks/results/gel_validity_criterion.csv): ``strain``
the eps_inf below which the linear theory is within ``level`` (NaN: within it up to the largest
strain solved, ``below``), the bracket ``below``/``above``, and what it corresponds to per G h and
in J/m^2 for the paper's G h (``Gamma``: J*_gel at that strain, interpolated as the strain is)."""


def _groups(rows):
    groups: dict[tuple, list[dict]] = {}
    for row in rows:
        groups.setdefault((row["gel"], row["condition"], row["faces"], row["Pe"]), []).append(row)
    return groups


def criterion_rows(rows: list[dict], *, levels=LEVELS, scale: dict | None = None) -> list[dict]:
    """For each (gel, condition, faces, Pe) of the map rows and each level: the applied strain below
    which abs(deviation) < level (:func:`strain_at`) and the toughness it corresponds to."""
    scale = scale or paper_scale()
    out = []
    for (gel, condition, faces, pe), mine in _groups(rows).items():
        mine = sorted(mine, key=lambda r: r["strain"])
        eps = [r["strain"] for r in mine]
        for level in levels:
            hit = strain_at(eps, [r["deviation"] for r in mine], level)
            e = hit["strain"]
            j_gel = float(np.interp(e, eps, [r["J_gel_over_Je"] for r in mine])) if math.isfinite(e) else math.nan
            je = j_elastic(1.0 + e) if math.isfinite(e) else math.nan
            first = mine[0]
            out.append({"gel": gel, "N_Omega": first["N_Omega"], "chi": first["chi"], "nu": first["nu"],
                        "condition": condition, "faces": faces, "Pe": pe, "level": level, "strain": e,
                        "below": hit["below"], "above": hit["above"], "strain_interp_error": hit["interp_error"],
                        "Gh_eps2": e ** 2, "Je_over_Gh": je, "Gamma_over_Gh": j_gel * je,
                        "Je_paper_J_per_m2": je * scale["Gh_J_per_m2"],
                        "Gamma_paper_J_per_m2": j_gel * je * scale["Gh_J_per_m2"],
                        "points": sum(math.isfinite(r["deviation"]) for r in mine)})
    return out


def toughness_rows(rows: list[dict], *, toughness: float = PAPER_TOUGHNESS, scale: dict | None = None) -> list[dict]:
    """The paper's bound checked against the map: for each (gel, condition, faces, Pe), the applied
    strain at which a gel of the paper's G h and intrinsic toughness ``toughness`` (J/m^2) grows its
    crack steadily (Gamma = J*_gel, interpolated in log Gamma against log eps_inf) and the deviation
    of the linear theory there (interpolated linearly in eps_inf); NaN outside the strains solved."""
    scale = scale or paper_scale()
    target = toughness / scale["Gh_J_per_m2"]
    out = []
    for (gel, condition, faces, pe), mine in _groups(rows).items():
        mine = sorted((r for r in mine if math.isfinite(r["Gamma_over_Gh"]) and math.isfinite(r["deviation"])),
                      key=lambda r: r["strain"])
        eps = np.array([r["strain"] for r in mine])
        gamma = np.array([r["Gamma_over_Gh"] for r in mine])
        e = dev = math.nan
        if len(mine) >= 2 and gamma[0] <= target <= gamma[-1] and np.all(np.diff(gamma) > 0):
            e = float(np.exp(np.interp(math.log(target), np.log(gamma), np.log(eps))))
            dev = float(np.interp(e, eps, [r["deviation"] for r in mine]))
        out.append({"gel": gel, "condition": condition, "faces": faces, "Pe": pe, "toughness_J_per_m2": toughness,
                    "G_Pa": scale["G_Pa"], "h_m": scale["h_m"], "Gh_J_per_m2": scale["Gh_J_per_m2"],
                    "strain": e, "deviation": dev,
                    "Je_paper_J_per_m2": j_elastic(1.0 + e) * scale["Gh_J_per_m2"] if math.isfinite(e) else math.nan})
    return out
