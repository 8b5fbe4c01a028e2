"""The points of the paper's figures (Figs. 3-17) as data: which problems, on which grids,
read from (or solved into) one sweep store.

:mod:`ngcrack.plotting.figures` draws them; this module says what each figure computes and
gets it.  A :class:`FigureContext` holds the store, the workers and the ``quick`` switch;
``figN_...`` functions give a figure's grid (``ctx.pick(quick, full)``), and
:func:`point_rows` the rows of a list of problems (:func:`ngcrack.studies.sweep.record_row`),
solving through :func:`ngcrack.studies.sweep.sweep` those the store lacks: points already
stored are not solved again.  The profiles along x2 = 0 of Figs. 4, 5, 8, 11 and 16 are the
profiles the store keeps with each point.  The two figures that need the live solution
(Fig. 3: the crack-tip fits of :mod:`ngcrack.analysis.tipfields`; Fig. 7: the angular
fields) solve their few cases directly (:func:`live_results`) and keep each as a result file
``STORE.cache/KEY.h5`` (KEY: the point key of the store), so a second run reads them.

What is not a resolved value is marked here, for the drawing to show it: a row whose
result carries plausibility flags is :func:`flagged_rows`; a crack-tip parameter that is
unresolved (its error ``None``, a flag code ``T_unresolved`` etc., or -- in result files from
before those keys -- a fit residual above :data:`UNRESOLVED_RESIDUAL`) is NaN
(:func:`tip_point`); profiles start at the innermost tip element (:func:`innermost_element`).

``quick=True`` takes a few points per curve at order 2: enough to draw every figure in
seconds (the tests), not to reproduce the paper.
"""

from __future__ import annotations

import math
import sys
from concurrent import futures as cf
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..inputs.discretization import Discretization
from ..inputs.sheet import SheetDiscretization, SheetProblem
from ..inputs.strip import StripProblem
from ..inputs.tip import TipDiscretization, TipProblem
from ..io.results import load_result, save_result
from ..io.sweepstore import point_key, read_records
from ..models.registry import model_of
from .executors import InlineExecutor, process_pool
from .grid import log_range
from .sweep import load_sweep, sweep

__all__ = ["NU", "EPS", "LC", "KE_TIP", "GAMMA_SS", "K_E", "UNRESOLVED_RESIDUAL", "FACES", "FigureContext",
           "point_rows", "column", "flagged_rows", "flags_values", "g_column", "innermost_element", "ahead",
           "live_results", "tip_point", "tip_column", "strip_problems", "tip_model_problems", "zone_problem",
           "zone_rows", "profile_rows", "lc_grid", "lc_rows", "toughness_strains", "e_ss_flagged",
           "SHEET_THICKNESS", "SHEET_PECLET", "SHEET_THICKNESS_NOT_IMMERSED", "sheet_points", "sheet_rows",
           "sheet_row"]

NU = 0.2414
"""The paper's drained Poisson ratio (all figures)."""
EPS = 1e-3
"""The paper's applied strain eps_inf of Figs. 7-11, 13, 14."""
LC = 1e-5
"""The paper's cohesive length l_c/h of Figs. 7-12, 15, 16."""
KE_TIP = 2 * math.sqrt(3) * EPS / math.sqrt(LC)
"""K_e/(G sqrt(l_c)) of the crack-tip model equivalent to the strip at EPS, LC (1.095)."""
GAMMA_SS = 1e-4
"""The intrinsic toughness Gamma_ss/(G h) of Figs. 15b and 16."""
K_E = 2 * math.sqrt(3)
"""K_e/(G eps_inf sqrt(h)) of the strip: J_e = 4 G eps^2 h with the undrained E~ = 3 G."""
UNRESOLVED_RESIDUAL = 0.1
"""A crack-tip fit whose relative residual exceeds this counts as unresolved in result files
without the error keys (``T_norm_error`` ...).  Chosen from Fig. 3 at the default
discretisation (1e-3 <= Pe <= 1e6, both faces): T's residual is 2e-3 - 4.5e-2 up to
Pe = 316 and 0.12 - 0.54 from Pe = 1e3 on, where T is not resolved; the K_I, kappa and
mu_tip fits stay below 5e-3 (benchmarks/archive/figure_cuts.py)."""
FACES = ("immersed", "not-immersed")
"""The face cases, in the order the figures draw them."""


class _CountingExecutor(cf.Executor):
    """Runs the tasks on ``inner`` (``None``: in the calling thread), counts them in
    ``ctx.solved`` and advances the figure's progress bar as each finishes."""

    def __init__(self, inner, ctx):
        self._inner = inner if inner is not None else InlineExecutor()
        self._ctx = ctx
        self.max_workers = getattr(self._inner, "max_workers", 1)

    def submit(self, fn, /, *args, **kwargs):
        future = self._inner.submit(fn, *args, **kwargs)
        self._ctx.solved += 1  # here, not in the callback: that may run after the sweep returned
        future.add_done_callback(lambda _: self._ctx._advance())
        return future

    def shutdown(self, wait=True, *, cancel_futures=False):  # the inner executor is the context's
        pass


@dataclass
class FigureContext:
    """Where the data of the figures live and how missing points are solved.

    ``store``: the sweep store; ``workers``: local processes for missing points
    (``None``: solved in this process); ``quick``: coarse grids at order 2;
    ``progress``: a tqdm bar on stderr over each figure's solves (``None``: when stderr
    is a terminal).  While a figure is drawn, ``series`` collects its computed points
    (:class:`ngcrack.plotting.figures.Series`), ``solved`` counts its solves and ``failed``
    its points without a result (failed or missing); ``flag_legend`` remembers the axes that
    have their "flagged" legend entry.
    """

    store: Path
    workers: int | None = None
    quick: bool = False
    progress: bool | None = None
    series: list = field(default_factory=list)
    solved: int = 0
    failed: int = 0
    _executor: cf.ProcessPoolExecutor | None = field(default=None, repr=False)
    _bar: Any = field(default=None, repr=False)  # a tqdm bar (tqdm has no types) or None
    _failed_keys: set = field(default_factory=set, repr=False)
    flag_legend: set = field(default_factory=set, repr=False)

    def __post_init__(self):
        self.store = Path(self.store)
        self.store.parent.mkdir(parents=True, exist_ok=True)

    @property
    def cache(self) -> Path:
        return self.store.with_name(self.store.name + ".cache")

    def strip_disc(self) -> Discretization:
        return Discretization(order=2) if self.quick else Discretization()

    def tip_disc(self) -> TipDiscretization:
        return TipDiscretization(order=2, radius=50.0) if self.quick else TipDiscretization()

    def sheet_disc(self) -> SheetDiscretization:
        return SheetDiscretization(order=1) if self.quick else SheetDiscretization()

    def discretization_for(self, problem):
        """The figures' discretisation of the model of ``problem`` (:mod:`ngcrack.models.registry`)."""
        by_model = {"strip": self.strip_disc, "tip": self.tip_disc, "sheet": self.sheet_disc}
        return by_model[model_of(problem).name]()

    def executor(self):
        if self.workers is None or self.workers <= 1:
            return None
        if self._executor is None:
            self._executor = process_pool(self.workers)
        return self._executor

    def counting_executor(self):
        return _CountingExecutor(self.executor(), self)

    def close(self):
        self.end()
        if self._executor is not None:
            self._executor.shutdown(wait=True, cancel_futures=True)
            self._executor = None

    def pick(self, quick, full):
        return quick if self.quick else full

    # -- one figure at a time: its series, solves and progress bar
    def begin(self, number: int) -> None:
        from tqdm import tqdm

        self.end()
        self.series, self.solved, self.failed = [], 0, 0
        self._failed_keys, self.flag_legend = set(), set()
        enabled = sys.stderr.isatty() if self.progress is None else bool(self.progress)
        self._bar = tqdm(total=0, desc=f"fig {number}", file=sys.stderr, disable=not enabled,
                         unit="solve", dynamic_ncols=True, leave=True)

    def end(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def _will_solve(self, n: int) -> None:
        if self._bar is not None and n:
            self._bar.total += n
            self._bar.refresh()

    def _advance(self) -> None:
        bar = self._bar
        if bar is not None:
            bar.update(1)

    def _count_failed(self, keys) -> None:
        self._failed_keys.update(keys)
        self.failed = len(self._failed_keys)
        if self._bar is not None and self.failed:
            self._bar.set_postfix(failed=self.failed, refresh=False)


# -- rows of a list of problems -------------------------------------------------------
def point_rows(ctx, points, *, results=False) -> list[dict]:
    """Rows (:func:`ngcrack.studies.sweep.record_row`) of ``points``, in their order, solving those
    the store lacks (or holds as failed); with ``results`` each row has its ``"result"``
    (profiles)."""
    if not points:
        return []
    disc = ctx.discretization_for(points[0])
    keys = [point_key(p, disc) for p in points]
    try:
        stored = {k: rec.status for k, rec in read_records(ctx.store).items()}
    except FileNotFoundError:
        stored = {}
    ctx._will_solve(len({k for k in keys if stored.get(k) in (None, "failed")}))
    sweep(points, store=ctx.store, discretization=disc, executor=ctx.counting_executor(), progress=False)
    rows = {row["key"]: row for row in load_sweep(ctx.store, results=results)}
    out = [rows.get(k, missing_row(p)) for k, p in zip(keys, points)]
    ctx._count_failed(k for k, row in zip(keys, out) if row.get("status") != "ok")
    return out


def missing_row(problem) -> dict:
    return {"J_over_Je": None, "KI_over_Ke": None, "delta_tip_norm": None, "status": "missing",
            "result": None, "flags": []}


def value(row, name) -> float:
    v = row.get(name)
    return float("nan") if v is None or row.get("status") != "ok" else float(v)


def column(rows, name) -> np.ndarray:
    return np.array([value(r, name) for r in rows])


def flags_values(flags) -> bool:
    """Whether ``flags`` put the result's values in doubt: any flag but those that mark one
    crack-tip parameter unresolved (code ``<name>_unresolved``), which concern only that
    parameter (Fig. 3 leaves it out)."""
    return any(not flag.split(":", 1)[0].strip().endswith("_unresolved") for flag in flags or ())


def flagged_rows(rows) -> np.ndarray:
    """Which rows carry plausibility flags (``ngcrack.analysis.checks.FLAGS``) on their values."""
    return np.array([row.get("status") == "ok" and flags_values(row.get("flags")) for row in rows],
                    dtype=bool)


def g_column(rows) -> np.ndarray:
    """g = delta_f/(2 h eps_inf) of (6.7): the row's ``g``, else ``delta_tip_norm / 2``."""
    return np.array([value(r, "g") if r.get("g") is not None else value(r, "delta_tip_norm") / 2
                     for r in rows])


def innermost_element(result) -> float:
    """Size (in h) of the innermost elements at the tip of the strip's mesh: the tip size
    times ``tip_factor`` per geometric refinement level.  The profiles of Figs. 4 and 5
    start there: on the default discretisation (Pe = 1e-2 ... 1e5, both faces),
    sigma22 sqrt(2 pi x1)/K_I is within 2 % of 1 at x1 = this size, within 0.5 % at three
    times it, and 6-60 % off inside it, where one element cannot follow r^(-1/2)
    (benchmarks/archive/figure_cuts.py)."""
    disc, problem = result.discretization, result.problem
    levels = disc.resolved_tip_levels(problem.smallest_length)
    return disc.tip_size * disc.tip_factor ** levels


def ahead(result):
    """(mask, profiles): the mask keeps x1 from the innermost tip element on, ahead of the tip."""
    pr = result.profiles
    keep = pr.x1 >= innermost_element(result)
    return keep, pr


def solve_live(problem, disc, radii=()):
    """Worker task: solve, fit the crack-tip parameters (and the angular fields at ``radii``)."""
    import ngsolve

    from ..analysis.tipfields import tip_fields
    from ..api import solve

    ngsolve.ngsglobals.msg_level = 0
    result = solve(problem, disc, keep_solution=True, snapshot=False)
    result.tipfields = tip_fields(result, radii=radii)
    return result


def live_results(ctx, problems, *, radii=()) -> list:
    """Results with ``tipfields`` of ``problems``, from ``ctx.cache`` or solved (and cached)."""
    disc = ctx.strip_disc()
    ctx.cache.mkdir(parents=True, exist_ok=True)
    paths = [ctx.cache / f"{point_key(p, disc)}{'-r' if radii else ''}.h5" for p in problems]
    todo = [i for i, path in enumerate(paths) if not path.exists()]
    ctx._will_solve(len(todo))
    ex = ctx.counting_executor()
    if ctx.executor() is None:  # one at a time: each saved before the next (and its mesh) exists
        for i in todo:
            save_result(paths[i], ex.submit(solve_live, problems[i], disc, radii).result())
    else:
        futures = {ex.submit(solve_live, problems[i], disc, radii): i for i in todo}
        for future in cf.as_completed(futures):
            save_result(paths[futures[future]], future.result())
    return [load_result(path) for path in paths]


def pe_range(ctx, start, stop, per_decade):
    if ctx.quick:  # two points, where the solves are cheap
        return [max(start, 1.0), min(stop, 1e4)]
    return log_range(start, stop, per_decade)


TIP_FLAG_NAMES = {"KI_norm": "KI", "KI_opening_norm": "KI_opening", "T_norm": "T", "kappa": "kappa",
                  "mu_tip_norm": "mu_tip"}
"""The key of each crack-tip parameter and the name in its flag code (``T_unresolved``)."""
_RESIDUAL_KEYS = {"KI_opening_norm": "KI_opening_residual", "T_norm": "T_residual", "kappa": "kappa_residual",
                  "mu_tip_norm": "mu_tip_residual"}


def tip_point(summary: dict, codes, key: str) -> tuple[float, float]:
    """(value, error bar) of the crack-tip parameter ``key`` from the keys of
    ``TipParameters.summary()`` and the result's flag codes: NaN value when unresolved
    (its error ``None``, a flag code ``<name>_unresolved``; in files without the error
    keys, a fit residual above :data:`UNRESOLVED_RESIDUAL`), NaN error when there is none."""
    value = summary.get(key)
    name = TIP_FLAG_NAMES[key]
    codes = set(codes) | set(summary.get("flag_codes") or ())
    if value is None or f"{name}_unresolved" in codes or f"{key}_unresolved" in codes:
        return math.nan, math.nan
    if f"{key}_error" in summary:
        err = summary[f"{key}_error"]
        return (math.nan, math.nan) if err is None else (float(value), float(err))
    residual = summary.get(_RESIDUAL_KEYS.get(key))
    if residual is not None and residual > UNRESOLVED_RESIDUAL:  # a file from before the error keys
        return math.nan, math.nan
    return float(value), math.nan


def tip_column(results, key):
    pts = [tip_point(r.tipfields.parameters.summary(), [f.split(":", 1)[0].strip() for f in r.flags], key)
           for r in results]
    return np.array([p[0] for p in pts]), np.array([p[1] for p in pts])


def strip_problems(pe_values, faces="immersed") -> list:
    """The strip without a cohesive zone at the paper's nu, at each Pe of ``pe_values``."""
    return [StripProblem(peclet=p, poisson_ratio=NU, faces=faces) for p in pe_values]


def tip_model_problems(nu_values, condition="stress") -> list:
    """The crack-tip model without a zone (the fast limit, Appendix B) at each nu."""
    return [TipProblem(poisson_ratio=n, condition=condition) for n in nu_values]


# -- the points of each figure ----------------------------------------------------------------
def fig3_pe(ctx):
    """Pe of Fig. 3 (crack-tip parameters, solved live: two points per decade)."""
    return pe_range(ctx, 1e-3, 1e6, 2)


def fig4_pe(ctx):
    """Pe of the profiles of Fig. 4 (fast cracks, Pe > 1)."""
    return ctx.pick([1e4], [10.0, 100.0, 1e3, 1e4, 1e5])


def fig5_pe(ctx):
    """Pe of the profiles of Fig. 5 (slow cracks, Pe <= 1)."""
    return ctx.pick([1.0], [0.01, 0.1, 1.0])


def fig6_points(ctx, faces=FACES):
    """{faces: strip problems} of Fig. 6: four points per decade of Pe."""
    pe = pe_range(ctx, 1e-3, 1e6, 4)
    return {f: strip_problems(pe, f) for f in faces}


def profile_rows(ctx, pe_values, faces="immersed"):
    """Rows with their results (profiles along x2 = 0) of the strip without a zone."""
    return point_rows(ctx, strip_problems(pe_values, faces), results=True)


def zone_problem(pe, faces="immersed", *, strain=EPS, lc=LC):
    """The strip with the paper's cohesive zone (default l_c/h = 1e-5, eps_inf = 1e-3)."""
    return StripProblem(peclet=pe, poisson_ratio=NU, faces=faces, applied_strain=strain, cohesive_length=lc)


PE_FIGS_7_8 = 10.0
"""Pe of the angular fields (Fig. 7) and the profiles (Fig. 8) with the cohesive zone."""
FIG7_RADII = (1e-3, 1e-6)
"""r/h of the angular fields of Fig. 7."""


def fig7_result(ctx):
    """The live result of Fig. 7 (immersed, zone, Pe = 10) with its angular fields at
    :data:`FIG7_RADII`."""
    return live_results(ctx, [zone_problem(PE_FIGS_7_8)], radii=FIG7_RADII)[0]


def zone_rows(ctx, pe_values, faces="immersed", *, strain=EPS, lc=LC, results=True):
    """Rows of the strip with the cohesive zone at each Pe of ``pe_values``."""
    return point_rows(ctx, [zone_problem(p, faces, strain=strain, lc=lc) for p in pe_values], results=results)


def fig9_pe(ctx):
    return pe_range(ctx, 1e-2, 1e6, 2)


def fig11_pe(ctx):
    """Pe of the zone openings of Fig. 11, on the grid of Fig. 9 (so that they are stored)."""
    pe = ctx.pick([1.0, 1e4], [1.0, 1e2, 1e3, 1e4, 1e5, 1e6])
    pe9 = fig9_pe(ctx)
    return [min(pe9, key=lambda q: abs(math.log(q / p))) for p in pe]


def tip_zone_points(ctx):
    """The crack-tip model with a permeable zone of Fig. 10, over l_c/l_ss, loaded like the
    strip at eps_inf = 1e-3, l_c/h = 1e-5 (:data:`KE_TIP`)."""
    values = ctx.pick([1e-2, 10.0], [1e-3, 1e-2, 1e-1, 1.0, 10.0, 1e2, 1e3, 1e4, 1e5])
    return [TipProblem(stress_intensity=KE_TIP, poisson_ratio=NU, lc_over_lss=v) for v in values]


def zone_strains(ctx):
    """eps_inf of Figs. 12, 15 and 16."""
    return ctx.pick([1e-3, 1e-2], [1e-3, 1.5e-3, 2.2e-3, 3.3e-3, 5e-3, 7e-3, 1e-2, 1.5e-2, 2.2e-2])


def fig12_strains(ctx):
    """eps_inf of Fig. 12: :func:`zone_strains` and, in full, two smaller ones."""
    return ctx.pick([], [1e-4, 3e-4]) + zone_strains(ctx)


def fig12_pe(ctx):
    """Pe of the curves of Fig. 12."""
    return ctx.pick([1e6], [1e2, 1e4, 1e6])


def fig15_pe(ctx):
    """Pe of Fig. 15 (and the candidates of Fig. 16)."""
    return ctx.pick([1e2, 1e6], [1e2, 1e3, 1e4, 1e5, 1e6])


def lc_grid(ctx):
    """(l_c/h values, Pe values) of Figs. 13 and 14: Pe = 1e5 and 1e6 are the fast cracks
    that the paper's text discusses."""
    lcs = ctx.pick([1e-4, 1e-2], [1e-5, 1e-4, 1e-3, 1e-2, 1e-1, 1.0])
    pes = ctx.pick([1e2], [1.0, 1e2, 1e5, 1e6])
    return lcs, pes


def lc_rows(ctx):
    lcs, pes = lc_grid(ctx)
    data = {}
    for faces in FACES:
        for p in pes:
            data[faces, p] = point_rows(ctx, [zone_problem(p, faces, lc=lc) for lc in lcs])
    return lcs, pes, data


def toughness_strains(ctx):
    """{Pe: (strains, J*_tip/(G h), strain at J*_tip = Gamma_ss, flagged, error bar of
    J*_tip/(G h) from J_error)} for Figs. 15 and 16."""
    strains = np.array(zone_strains(ctx))
    out = {}
    for p in fig15_pe(ctx):
        rows = point_rows(ctx, [zone_problem(p, strain=float(e)) for e in strains])
        jtip = column(rows, "J_over_Je") * 4 * strains ** 2
        ok = np.isfinite(jtip)
        flagged = flagged_rows(rows)
        e_ss = float("nan")
        if ok.sum() >= 2 and jtip[ok].min() <= GAMMA_SS <= jtip[ok].max():
            e_ss = float(np.exp(np.interp(math.log(GAMMA_SS), np.log(jtip[ok]), np.log(strains[ok]))))
        elif ok.sum() >= 2:  # extrapolate in log-log from the two nearest points
            le, lj = np.log(strains[ok]), np.log(jtip[ok])
            i = [0, 1] if GAMMA_SS < jtip[ok].min() else [-2, -1]
            slope = (lj[i[1]] - lj[i[0]]) / (le[i[1]] - le[i[0]])
            e_ss = float(np.exp(le[i[0]] + (math.log(GAMMA_SS) - lj[i[0]]) / slope))
        out[p] = (strains, jtip, e_ss, flagged, column(rows, "J_error") * 4 * strains ** 2)
    return out


def e_ss_flagged(strains, e_ss, flagged) -> bool:
    """Whether the strain for Gamma_ss rests on a flagged point: one of the two strains
    around it (or the two it is extrapolated from)."""
    if not math.isfinite(e_ss) or not flagged.any():
        return False
    i = int(np.clip(np.searchsorted(strains, e_ss), 1, len(strains) - 1))
    return bool(flagged[i - 1] or flagged[i])


def fig16_pe(ctx):
    """Pe of the zones of Fig. 16 (each at the strain for Gamma_ss, :func:`toughness_strains`)."""
    return ctx.pick([1e2, 1e6], [1e2, 1e4, 1e6])


def fig17_nu(ctx):
    """nu of Fig. 17 (the crack-tip model, plane stress and strain)."""
    return ctx.pick([0.0, 0.45], [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45])


# -- beyond the paper: the 3D sheet ------------------------------------------------------
SHEET_THICKNESS = (0.01, 0.03, 0.1, 0.3, 1.0)
"""t/h of the sheet map (``ngcrack figure sheet``, benchmarks/sheet_map.py), immersed faces."""
SHEET_THICKNESS_NOT_IMMERSED = (0.01, 0.1, 1.0)
"""t/h of the sheet map with impermeable faces."""
SHEET_PECLET = (1.0, 10.0, 100.0, 1000.0)
"""Pe of the sheet map (above 1e3 the thick sheets exceed 10 GiB: refused)."""


def sheet_points(ctx) -> list:
    """The sheets of the map, the cheap ones first (a map cut short keeps the cheap part)."""
    thickness = {"immersed": ctx.pick((0.02, 0.2), SHEET_THICKNESS),
                 "not-immersed": ctx.pick((0.2,), SHEET_THICKNESS_NOT_IMMERSED)}
    return [SheetProblem(peclet=pe, thickness=t, faces=faces, poisson_ratio=NU)
            for pe in ctx.pick((1.0, 10.0), SHEET_PECLET) for faces in FACES for t in thickness[faces]]


def sheet_rows(ctx) -> list[dict]:
    """One row per sheet of :func:`sheet_points`: its J*/J_e (thickness mean, mid-plane, free
    face) beside the plane-stress strip at the same Pe (``J_plane_stress``) and the plane-strain
    strip at the matched Pe/(2(1-nu)) (``J_plane_strain``), ``f_mean``/``f_mid``, the fraction
    of the way from the first to the second (NaN where they are closer than 1e-3), and the width d
    of the equivalent surface layer (``surface_layer_over_lss``, ``surface_layer_over_t``): were the
    interior in plane strain and a layer d at each free face in plane stress, the mean would be
    J_plane_strain + (J_plane_stress - J_plane_strain) d/(t/2), i.e. d = (t/2)(1 - f_mean)."""
    sheets = sheet_points(ctx)
    rows = point_rows(ctx, sheets)
    stress = {(p.faces, p.peclet): r for p, r in zip(
        sheets, point_rows(ctx, [p.plane_stress_strip() for p in sheets]))}
    strain = {(p.faces, p.peclet): r for p, r in zip(
        sheets, point_rows(ctx, [p.plane_strain_strip() for p in sheets]))}
    return [sheet_row(p, {k: value(row, k) for k in ("J_over_Je", "J_mid_over_Je", "J_surface_over_Je")},
                      value(stress[p.faces, p.peclet], "J_over_Je"), value(strain[p.faces, p.peclet], "J_over_Je"),
                      status=row.get("status"), error=row.get("error"), ndof=row.get("ndof"),
                      wall_s=row.get("wall_s"), flagged=bool(flags_values(row.get("flags") or [])))
            for p, row in zip(sheets, rows)]


def sheet_row(problem, values: dict, J_stress: float, J_strain: float, **extra) -> dict:
    """The row of :func:`sheet_rows` for the sheet ``problem`` with ``values`` (``J_over_Je``,
    ``J_mid_over_Je``, ``J_surface_over_Je``) beside the strips' J*/J_e; ``extra`` columns
    (status, ndof, ...) are added as given."""
    p = problem
    entry = {"faces": p.faces, "thickness": p.thickness, "Pe": p.peclet, "t_over_lss": p.t_over_lss,
             **extra, **values, "J_plane_stress": J_stress, "J_plane_strain": J_strain}
    span = J_strain - J_stress
    for key, name in (("f_mean", "J_over_Je"), ("f_mid", "J_mid_over_Je")):
        entry[key] = (entry[name] - J_stress) / span if abs(span) > 1e-3 else float("nan")
    entry["plane_stress_gap"] = entry["J_over_Je"] - J_stress
    # the surface layer: were the interior in plane strain and a layer of width d at each free
    # face in plane stress, the mean would be J_strain + (J_stress - J_strain) d/(t/2): d = (t/2)(1 - f)
    d = 0.5 * p.thickness * (1 - entry["f_mean"])
    entry["surface_layer_over_lss"] = d * p.peclet
    entry["surface_layer_over_t"] = d / p.thickness
    first = [k for k in SHEET_ROW_COLUMNS if k in entry]
    return {k: entry[k] for k in first + [k for k in entry if k not in first]}


SHEET_ROW_COLUMNS = ("faces", "thickness", "Pe", "t_over_lss", "status", "error", "J_over_Je", "J_mid_over_Je",
                     "J_surface_over_Je", "J_plane_stress", "J_plane_strain", "ndof", "wall_s", "flagged",
                     "f_mean", "f_mid", "plane_stress_gap", "surface_layer_over_lss", "surface_layer_over_t")
"""The columns of :func:`sheet_row` in their order (benchmarks/results/sheet_map.csv); others follow."""
