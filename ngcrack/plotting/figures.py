"""The figures of Yu, Landis & Huang (2020), Figs. 3-17, from one sweep store.

::

    from ngcrack.plotting import figures
    figures.make_figure(6, store="figures/figures.h5", outdir="figures", workers=2)
    figures.make_all(store="figures/figures.h5", outdir="figures", workers=2)

or ``ngcrack figure 6`` / ``ngcrack figure --all`` on the command line.

Every ``figure_N(ctx)`` returns a matplotlib ``Figure``.  The J*/J_e, K_I/K_e and
delta_f data come from the sweep store (:func:`ngcrack.studies.sweep`: points the store
already holds are not solved again); the profiles along x2 = 0 of Figs. 4, 5, 8, 11
and 16 are the profiles the store keeps with each point.  The two figures that need
the live solution (Fig. 3: the crack-tip fits of :mod:`ngcrack.analysis.tipfields`; Fig. 7:
the angular fields) solve their few cases directly and keep each as a result file
``STORE.cache/KEY.h5`` (KEY: the point key of the store), so a second run reads them.

The computed points of a figure are data: every computed series is drawn through
:func:`_draw`, which records it as a :class:`Series` (``ctx.series``), and
:func:`make_figure` writes them with the figure as ``figNN.json`` (keys ``figure``,
``title``, ``solved``, ``failed``, ``legend_overlaps``, ``series``: ``panel``, ``label``,
``x``, ``y``, ``yerr``, ``flagged``; NaN as ``null``).  Drawn so that what is not a
resolved value never looks like one:

- a point whose result carries plausibility flags (``flags``) is drawn hollow, with a
  legend entry "flagged", and is left out of its line;
- an error bar is drawn where the row has one (``J_error`` for J*/J_e; for the crack-tip
  parameters of Fig. 3 ``KI_norm_error``, ``T_norm_error``, ``kappa_error``,
  ``mu_tip_norm_error``); a crack-tip parameter that is unresolved (its error ``None``,
  a flag code ``T_unresolved`` etc., or -- in result files from before those keys -- a
  fit residual above :data:`UNRESOLVED_RESIDUAL`) is left out;
- profiles along x2 = 0 stop at the innermost tip element (:func:`innermost_element`),
  inside which the mesh does not resolve the singular fields;
- no legend covers data: :func:`place_legends` tries the places inside each panel and
  puts the legend outside when none is free (:func:`legend_overlaps` checks it).

``quick=True`` takes a few points per curve at order 2: enough to draw every
figure in seconds (the tests), not to reproduce the paper.  ``progress`` shows a
tqdm bar on stderr over each figure's solves (``None``: when stderr is a terminal).
"""

from __future__ import annotations

import json
import math
import sys
from concurrent import futures as cf
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

import ngcrack.physics.asymptotics as asy
from ..discretization import Discretization, TipDiscretization
from ..physics.limits import closed_form
from ..problems import StripProblem, TipProblem

__all__ = ["FIGURES", "DESCRIPTIONS", "FigureContext", "Series", "make_figure", "make_all",
           "innermost_element", "place_legends", "legend_overlaps"] + \
          [f"figure_{n}" for n in range(3, 18)]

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
without the error keys (``T_norm_error`` ...).  Measured on Fig. 3 at the default
discretisation (1e-3 <= Pe <= 1e6, both faces): T's residual is 2e-3 - 4.5e-2 up to
Pe = 316 and 0.12 - 0.54 from Pe = 1e3 on, where T is not resolved; the K_I, kappa and
mu_tip fits stay below 5e-3 (benchmarks/figure_cuts.py)."""

DESCRIPTIONS = {
    3: "K_I, T, kappa, mu_tip vs Pe, no cohesive zone (Fig. 3)",
    4: "mu ahead of the tip for Pe > 1 with the K-field (6.1), also in l_ss (Fig. 4)",
    5: "mu and sigma22 ahead of the tip for Pe <= 1 against the 1D model (C.1), (C.2) (Fig. 5)",
    6: "J*/J_e vs Pe without a cohesive zone, both faces, with the limits (Fig. 6)",
    7: "angular fields at r/h = 1e-3, 1e-6 with a cohesive zone, Pe = 10 (Fig. 7)",
    8: "opening, sigma22, mu along x2 = 0 with a cohesive zone, Pe = 10 (Fig. 8)",
    9: "J*/J_e vs Pe with a cohesive zone, both faces (Fig. 9)",
    10: "crack-tip model J*/J_e vs l_c/l_ss, and against the strip (Fig. 10)",
    11: "opening in the cohesive zone for increasing Pe, both faces (Fig. 11)",
    12: "J*/J_e vs eps_inf with a cohesive zone at Pe = 1e2, 1e4, 1e6 (Fig. 12)",
    13: "J*/J_e vs l_c/h, both faces, with J_a/J_e (Fig. 13)",
    14: "crack-tip opening g = delta_f/(2 h eps_inf) (6.7) vs l_c/h, both faces (Fig. 14)",
    15: "J*_tip vs eps_inf and the J_e needed for Gamma_ss = 1e-4 G h vs Pe (Fig. 15)",
    16: "the zone at Gamma_ss = 1e-4 G h: opening, traction, mu, traction-separation (Fig. 16)",
    17: "crack-tip model K_I/K_e vs nu, plane stress and strain, fast limit (Fig. 17)",
}
"""Figure number -> one line saying what it shows (``ngcrack figure --help``)."""


@dataclass
class Series:
    """One drawn series of computed points (``ctx.series``, ``figNN.json``): the panel
    (index of the axes in the figure), its legend label, the points, their error bars
    (``None``: none) and which are flagged (drawn hollow, out of the line)."""

    panel: int
    label: str
    x: list
    y: list
    yerr: list | None = None
    flagged: list | None = None


class _CountingExecutor(cf.Executor):
    """Runs the tasks on ``inner`` (``None``: in the calling thread), counts them in
    ``ctx.solved`` and advances the figure's progress bar as each finishes."""

    def __init__(self, inner, ctx):
        from ..studies.executors import InlineExecutor

        self._inner = inner if inner is not None else InlineExecutor()
        self._ctx = ctx
        self._max_workers = getattr(self._inner, "_max_workers", 1)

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
    (:class:`Series`), ``solved`` counts its solves and ``failed`` its points without a
    result (failed or missing).
    """

    store: Path
    workers: int | None = None
    quick: bool = False
    progress: bool | None = None
    series: list = field(default_factory=list)
    solved: int = 0
    failed: int = 0
    _executor: object = field(default=None, repr=False)
    _bar: object = field(default=None, repr=False)
    _failed_keys: set = field(default_factory=set, repr=False)
    _flag_legend: set = field(default_factory=set, repr=False)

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

    def executor(self):
        if self.workers is None or self.workers <= 1:
            return None
        if self._executor is None:
            from ..studies.executors import process_pool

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
        self._failed_keys, self._flag_legend = set(), set()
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


# -- data ---------------------------------------------------------------------------------
def _points(ctx, points, *, results=False) -> list[dict]:
    """Rows (:func:`ngcrack.studies.sweep.record_row`) of ``points``, in their order, solving those
    the store lacks (or holds as failed); with ``results`` each row has its ``"result"``
    (profiles)."""
    from ..studies.sweep import load_sweep, sweep
    from ..io.sweepstore import point_key, read_records

    if not points:
        return []
    disc = ctx.tip_disc() if isinstance(points[0], TipProblem) else ctx.strip_disc()
    keys = [point_key(p, disc) for p in points]
    try:
        stored = {k: rec.status for k, rec in read_records(ctx.store).items()}
    except FileNotFoundError:
        stored = {}
    ctx._will_solve(len({k for k in keys if stored.get(k) in (None, "failed")}))
    sweep(points, store=ctx.store, discretization=disc, executor=ctx.counting_executor(), progress=False)
    rows = {row["key"]: row for row in load_sweep(ctx.store, results=results)}
    out = [rows.get(k, _missing(p)) for k, p in zip(keys, points)]
    ctx._count_failed(k for k, row in zip(keys, out) if row.get("status") != "ok")
    return out


def _missing(problem) -> dict:
    return {"J_over_Je": None, "KI_over_Ke": None, "delta_tip_norm": None, "status": "missing",
            "result": None, "flags": []}


def _value(row, name) -> float:
    v = row.get(name)
    return float("nan") if v is None or row.get("status") != "ok" else float(v)


def _column(rows, name) -> np.ndarray:
    return np.array([_value(r, name) for r in rows])


def _flags_values(flags) -> bool:
    """Whether ``flags`` put the result's values in doubt: any flag but those that mark one
    crack-tip parameter unresolved (code ``<name>_unresolved``), which concern only that
    parameter (Fig. 3 leaves it out)."""
    return any(not flag.split(":", 1)[0].strip().endswith("_unresolved") for flag in flags or ())


def _flagged(rows) -> np.ndarray:
    """Which rows carry plausibility flags (``ngcrack.checks.FLAGS``) on their values."""
    return np.array([row.get("status") == "ok" and _flags_values(row.get("flags")) for row in rows],
                    dtype=bool)


def _g_column(rows) -> np.ndarray:
    """g = delta_f/(2 h eps_inf) of (6.7): the row's ``g``, else ``delta_tip_norm / 2``."""
    return np.array([_value(r, "g") if r.get("g") is not None else _value(r, "delta_tip_norm") / 2
                     for r in rows])


def innermost_element(result) -> float:
    """Size (in h) of the innermost elements at the tip of the strip's mesh: the tip size
    times ``tip_factor`` per geometric refinement level.  The profiles of Figs. 4 and 5
    start there: measured on the default discretisation (Pe = 1e-2 ... 1e5, both faces),
    sigma22 sqrt(2 pi x1)/K_I is within 2 % of 1 at x1 = this size, within 0.5 % at three
    times it, and 6-60 % off inside it, where one element cannot follow r^(-1/2)
    (benchmarks/figure_cuts.py)."""
    disc, problem = result.discretization, result.problem
    levels = disc.resolved_tip_levels(problem.smallest_length)
    return disc.tip_size * disc.tip_factor ** levels


def _ahead(result):
    """(mask, profiles): the mask keeps x1 from the innermost tip element on, ahead of the tip."""
    pr = result.profiles
    keep = pr.x1 >= innermost_element(result)
    return keep, pr


def _solve_live(problem, disc, radii=()):
    """Worker task: solve, fit the crack-tip parameters (and the angular fields at ``radii``)."""
    import ngsolve

    from ..api import solve
    from ..analysis.tipfields import tip_fields

    ngsolve.ngsglobals.msg_level = 0
    result = solve(problem, disc, keep_solution=True, snapshot=False)
    result.tipfields = tip_fields(result, radii=radii)
    return result


def _live_results(ctx, problems, *, radii=()) -> list:
    """Results with ``tipfields`` of ``problems``, from ``ctx.cache`` or solved (and cached)."""
    from ..io.results import load_result, save_result
    from ..io.sweepstore import point_key

    disc = ctx.strip_disc()
    ctx.cache.mkdir(parents=True, exist_ok=True)
    paths = [ctx.cache / f"{point_key(p, disc)}{'-r' if radii else ''}.h5" for p in problems]
    todo = [i for i, path in enumerate(paths) if not path.exists()]
    ctx._will_solve(len(todo))
    ex = ctx.counting_executor()
    if ctx.executor() is None:  # one at a time: each saved before the next (and its mesh) exists
        for i in todo:
            save_result(paths[i], ex.submit(_solve_live, problems[i], disc, radii).result())
    else:
        futures = {ex.submit(_solve_live, problems[i], disc, radii): i for i in todo}
        for future in cf.as_completed(futures):
            save_result(paths[futures[future]], future.result())
    return [load_result(path) for path in paths]


def _pe_range(ctx, start, stop, per_decade):
    from ..studies.grid import log_range

    if ctx.quick:  # two points, where the solves are cheap
        return [max(start, 1.0), min(stop, 1e4)]
    return log_range(start, stop, per_decade)


# -- drawing ------------------------------------------------------------------------------
def _draw(ctx, ax, x, y, fmt="o-", *, label=None, yerr=None, flagged=None, **kw):
    """Draw computed points: a line through the resolved ones, error bars where ``yerr``
    is finite and positive, hollow markers (legend "flagged") for ``flagged`` ones; NaN
    values are left out.  Records the series in ``ctx.series``."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    flagged = np.zeros(len(x), dtype=bool) if flagged is None else np.asarray(flagged, dtype=bool)
    good = np.isfinite(y) & ~flagged
    # NaN where a point is left out: the line breaks there, and x still sets the limits
    (line,) = ax.plot(x, np.where(good, y, np.nan), fmt, label=label, **kw)
    err = None
    if yerr is not None:
        err = np.asarray(yerr, dtype=float)
        bar = good & np.isfinite(err) & (err > 0)
        if bar.any():
            ax.errorbar(x[bar], y[bar], yerr=err[bar], fmt="none", ecolor=line.get_color(),
                        elinewidth=0.9, capsize=2.5)
    hollow = flagged & np.isfinite(y)
    if hollow.any():
        marker = line.get_marker() if line.get_marker() not in (None, "", "None", "none") else "o"
        ax.plot(x[hollow], y[hollow], ls="none", marker=marker, mfc="none", mec=line.get_color(),
                ms=max(kw.get("ms", 4), 4) + 1)
        if id(ax) not in ctx._flag_legend:
            ctx._flag_legend.add(id(ax))
            ax.plot([], [], ls="none", marker="o", mfc="none", mec="k", label="flagged")
    panel = ax.figure.axes.index(ax)
    ctx.series.append(Series(panel=panel, label="" if label is None else str(label), x=x.tolist(), y=y.tolist(),
                             yerr=None if err is None else err.tolist(),
                             flagged=flagged.tolist()))
    return line


def _finish(ax, *, xlabel=None, ylabel=None, xlog=True, ylog=False, legend=True):
    if xlabel:
        ax.set_xlabel(xlabel)
    if ylabel:
        ax.set_ylabel(ylabel)
    if xlog:
        ax.set_xscale("log")
    if ylog:
        ax.set_yscale("log")
    ax._ngcrack_legend = legend  # placed off the data by place_legends once the layout is final
    if legend and ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7)
    ax.grid(True, which="major", alpha=0.3)


def _drawn_points(ax, step: float = 3.0) -> np.ndarray:
    """Display coordinates of what the axes show of its lines and line collections (error
    bars): the vertices, and points every ``step`` pixels along drawn segments; only what
    lies inside the axes (the rest is clipped)."""
    from matplotlib.collections import LineCollection

    paths = []
    for line in ax.get_lines():
        if not line.get_visible():
            continue
        xy = line.get_transform().transform(np.asarray(line.get_xydata(), dtype=float))
        paths.append((xy, line.get_linestyle() not in ("None", "none", "", " ")))
    for coll in ax.collections:
        if isinstance(coll, LineCollection) and coll.get_visible():
            tr = coll.get_transform()
            for seg in coll.get_segments():
                paths.append((tr.transform(np.asarray(seg, dtype=float)), True))
    pts = []
    for xy, joined in paths:
        ok = np.all(np.isfinite(xy), axis=1)
        pts.append(xy[ok])
        if joined:
            for a, b, oa, ob in zip(xy[:-1], xy[1:], ok[:-1], ok[1:]):
                if oa and ob:
                    n = int(np.hypot(*(b - a)) // step)
                    if n > 0:
                        t = np.linspace(0, 1, n + 2)[1:-1, None]
                        pts.append(a + t * (b - a))
    if not pts:
        return np.zeros((0, 2))
    pts = np.concatenate(pts)
    box = ax.get_window_extent()
    inside = (pts[:, 0] >= box.x0) & (pts[:, 0] <= box.x1) & (pts[:, 1] >= box.y0) & (pts[:, 1] <= box.y1)
    return pts[inside]


def legend_overlaps(fig, *, pad: float = 2.0) -> list[int]:
    """For each axes of ``fig``, how many drawn points (see :func:`_drawn_points`) lie
    inside its legend's box (grown by ``pad`` pixels); 0 for axes without a legend."""
    renderer = fig.canvas.get_renderer()
    out = []
    for ax in fig.axes:
        leg = ax.get_legend()
        if leg is None:
            out.append(0)
            continue
        box = leg.get_window_extent(renderer).padded(pad)
        pts = _drawn_points(ax)
        out.append(int(np.sum((pts[:, 0] >= box.x0) & (pts[:, 0] <= box.x1) &
                              (pts[:, 1] >= box.y0) & (pts[:, 1] <= box.y1))))
    return out


_INSIDE = ("best", "upper right", "upper left", "lower left", "lower right", "center right",
           "center left", "upper center", "lower center")


def _free_place(ax, renderer, fontsize):
    """The first place of :data:`_INSIDE` where the legend covers no drawn point, with the
    y range as drawn or, failing that, with head room added above the data (a third, two
    thirds, all of the range, in decades on a log axis), in one column or two; ``None``
    (limits as they were)
    when there is none."""
    bottom, top = ax.get_ylim()
    for room in (0.0, 1 / 3, 2 / 3, 1.0):
        if room:
            if ax.get_yscale() == "log" and bottom > 0:
                ax.set_ylim(bottom, top * (top / bottom) ** room)
            else:
                ax.set_ylim(bottom, top + room * (top - bottom))
        pts = _drawn_points(ax)
        for ncol in (1, 2):
            for loc in _INSIDE if not room else ("upper right", "upper left", "upper center"):
                leg = ax.legend(fontsize=fontsize, loc=loc, ncol=ncol)
                box = leg.get_window_extent(renderer).padded(2.0)
                if not np.any((pts[:, 0] >= box.x0) & (pts[:, 0] <= box.x1) &
                              (pts[:, 1] >= box.y0) & (pts[:, 1] <= box.y1)):
                    return loc
    ax.set_ylim(bottom, top)
    return None


def place_legends(fig, *, fontsize=7) -> None:
    """A legend for every axes that asked for one (:func:`_finish`), where it covers no
    drawn point: the first free place inside (:func:`_free_place`), else outside, right of
    the axes.
    Call after the layout (``tight_layout``); it lays the figure out again when a
    legend went outside."""
    renderer = fig.canvas.get_renderer()
    placed = {}
    for _ in range(3):  # a legend put outside shrinks the axes: check the others again
        outside = False
        for ax in fig.axes:
            if not getattr(ax, "_ngcrack_legend", True) or not ax.get_legend_handles_labels()[0] \
                    or placed.get(id(ax)) == "outside":
                continue
            loc = _free_place(ax, renderer, fontsize)
            if loc is None:
                ax.legend(fontsize=fontsize, loc="upper left", bbox_to_anchor=(1.02, 1.0),
                          borderaxespad=0.0)
                outside = True
            placed[id(ax)] = loc or "outside"
        if not outside:
            break
        fig.tight_layout()


def _limits(ax, condition="stress", *, label=True):
    ax.axhline(closed_form("J_slow", NU, condition), ls=":", color="k",
               label=r"slow limit $1/(2(1-\nu))$" if label else None)
    ax.axhline(closed_form("J_fast", NU, condition), ls="--", color="k",
               label=r"fast limit $2(1+\nu)/3$" if label else None)


def _figure(rows=1, cols=1, *, size=None):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    # a Figure of its own on an Agg canvas, not pyplot's: no global backend switched, no
    # figure left open in a user's session
    fig = Figure(figsize=size or (4.2 * cols, 3.4 * rows))
    FigureCanvasAgg(fig)
    axes = fig.subplots(rows, cols, squeeze=False)
    return fig, axes.ravel()


FACES = ("immersed", "not-immersed")
MARKERS = {"immersed": "o-", "not-immersed": "s--"}
NU_TEXT = r"$\nu = 0.2414$"
EPS_TEXT = r"$\varepsilon_\infty = 10^{-3}$"
LC_TEXT = r"$l_c/h = 10^{-5}$"


# -- Fig. 3, 4, 5, 6: no cohesive zone -----------------------------------------------------
def _fig6_points(ctx, faces=FACES):
    pe = _pe_range(ctx, 1e-3, 1e6, 4)
    return {f: [StripProblem(peclet=p, poisson_ratio=NU, faces=f) for p in pe] for f in faces}


TIP_FLAG_NAMES = {"KI_norm": "KI", "KI_opening_norm": "KI_opening", "T_norm": "T", "kappa": "kappa",
                  "mu_tip_norm": "mu_tip"}
"""The key of each crack-tip parameter and the name in its flag code (``T_unresolved``)."""
_RESIDUAL_KEYS = {"KI_opening_norm": "KI_opening_residual", "T_norm": "T_residual", "kappa": "kappa_residual",
                  "mu_tip_norm": "mu_tip_residual"}


def _tip_point(summary: dict, codes, key: str) -> tuple[float, float]:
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


def _tip_column(results, key):
    pts = [_tip_point(r.tipfields.parameters.summary(), [f.split(":", 1)[0].strip() for f in r.flags], key)
           for r in results]
    return np.array([p[0] for p in pts]), np.array([p[1] for p in pts])


def figure_3(ctx):
    """Crack-tip parameters K_I, T, kappa (immersed), mu_tip (not immersed) vs Pe."""
    pe = _pe_range(ctx, 1e-3, 1e6, 2)
    fig, ax = _figure(2, 2)
    left_out = {}
    for faces in FACES:
        results = _live_results(ctx, [StripProblem(peclet=p, poisson_ratio=NU, faces=faces) for p in pe])
        flagged = np.array([_flags_values(r.flags) for r in results])
        style = MARKERS[faces]
        ki, ki_err = _tip_column(results, "KI_norm")
        if np.all(np.isnan(ki_err)):  # K_I from J* (4.9): dK/K = dJ/(2J) where J_error exists
            j_err = np.array([math.nan if r.J_error is None else r.J_error for r in results])
            ki_err = ki * j_err / (2 * np.array([r.J_over_Je for r in results]))
        _draw(ctx, ax[0], pe, ki, style, ms=3, label=f"{faces} ($J^*$)", yerr=ki_err, flagged=flagged)
        ko, ko_err = _tip_column(results, "KI_opening_norm")
        _draw(ctx, ax[0], pe, ko, "x", ms=4, label=f"{faces} (opening)", yerr=ko_err, flagged=flagged)
        panels = [(1, "T_norm")] + [(2, "kappa")] * (faces == "immersed") + [(3, "mu_tip_norm")] * (faces != "immersed")
        for k, key in panels:
            v, e = _tip_column(results, key)
            _draw(ctx, ax[k], pe, v, style, ms=3, label=faces, yerr=e, flagged=flagged)
            left_out[k] = left_out.get(k, 0) + int(np.sum(np.isnan(v)))
    ax[0].axhline(closed_form("KI_slow", NU), ls=":", color="k", label="slow limit")
    ax[0].axhline(closed_form("KI_fast", NU), ls="--", color="k", label="fast limit")
    ax[0].axhline(K_E, ls="-.", color="grey", label=r"elastic strip (3.5), $2\sqrt{3}$")
    ax[2].axhline(3.0, ls=":", color="grey", label=r"$\kappa = 3$")
    for k, n in left_out.items():
        if n:
            ax[k].plot([], [], ls="none", label=f"unresolved: {n} left out")
    for a in ax:  # the range of Pe even where a panel has no resolved point
        a.set_xlim(min(pe) / 2, max(pe) * 2)
    _finish(ax[0], xlabel="Pe", ylabel=r"$K_I/(G\varepsilon_\infty\sqrt{h})$")
    _finish(ax[1], xlabel="Pe", ylabel=r"$T/(G\varepsilon_\infty)$")
    _finish(ax[2], xlabel="Pe", ylabel=r"$\kappa$ (immersed)")
    _finish(ax[3], xlabel="Pe", ylabel=r"$\mu_{tip}/(\Omega G\varepsilon_\infty)$ (not immersed)")
    fig.suptitle(f"Fig. 3: crack-tip parameters, {NU_TEXT} (unresolved fits left out)", fontsize=9)
    return fig


def _profile_rows(ctx, pe_values, faces="immersed"):
    points = [StripProblem(peclet=p, poisson_ratio=NU, faces=faces) for p in pe_values]
    return _points(ctx, points, results=True)


def figure_4(ctx):
    """mu ahead of the tip for Pe > 1 with the elastic K-field (6.1); rescaled by l_ss."""
    pe = ctx.pick([1e4], [10.0, 100.0, 1e3, 1e4, 1e5])
    rows = _profile_rows(ctx, pe)
    fig, ax = _figure(1, 2, size=(9.0, 3.6))
    for p, row in zip(pe, rows):
        if row.get("result") is None:
            continue
        keep, pr = _ahead(row["result"])
        x, mu = pr.x1[keep], -pr.mu[keep]
        _draw(ctx, ax[0], x, mu, "-", label=f"Pe = {p:g}")
        _draw(ctx, ax[1], x * p, mu / (K_E * math.sqrt(p)), "-", label=f"Pe = {p:g}")
    x = np.geomspace(1e-6, 1e2, 50)
    ax[0].plot(x, -asy.elastic_chemical_potential(x, 0.0, K_e=K_E), "k--", label="K-field (6.1)")
    ax[0].axhline(2.0, color="k", ls=":", label=r"$-\mu_\infty$")
    xs = np.geomspace(1e-3, 1e4, 50)
    ax[1].plot(xs, -asy.elastic_chemical_potential(xs, 0.0, K_e=1.0), "k--", label="K-field (6.1)")
    xt = np.geomspace(1e-6, 1e2, 50)  # (4.7), kappa = 3, K_I = (2/3)(1 + nu) K_e (6.2), in l_ss
    ax[1].plot(xt, -asy.chemical_potential(xt, 0.0, K=closed_form("KI_tip_model", NU), kappa=3.0, mu_tip=0.0,
                                           peclet=1.0, poisson_ratio=NU), "k:",
               label=r"tip field (4.7), $\kappa = 3$, (6.2)")
    _finish(ax[0], xlabel="$x_1/h$", ylabel=r"$-\mu/(\Omega G\varepsilon_\infty)$", ylog=True)
    _finish(ax[1], xlabel=r"$x_1/l_{ss}$", ylabel=r"$-\mu\sqrt{l_{ss}}/(\Omega K_e)$", ylog=True)
    fig.suptitle("Fig. 4: chemical potential ahead of the tip, immersed, Pe > 1 "
                 "(from the innermost tip element on)", fontsize=9)
    return fig


def figure_5(ctx):
    """mu and sigma22 ahead of the tip for Pe <= 1 against the 1D model (C.1), (C.2)."""
    pe = ctx.pick([1.0], [0.01, 0.1, 1.0])
    fig, ax = _figure(1, 2, size=(9.0, 3.6))
    for faces in FACES:
        rows = _profile_rows(ctx, pe, faces)
        for k, (p, row) in enumerate(zip(pe, rows)):
            if row.get("result") is None:
                continue
            keep, pr = _ahead(row["result"])
            color = f"C{k}"
            ls = "-" if faces == "immersed" else "--"
            _draw(ctx, ax[0], pr.x1[keep], -pr.mu[keep], ls, color=color, label=f"Pe = {p:g}, {faces}")
            _draw(ctx, ax[1], pr.x1[keep], pr.sigma22[keep], ls, color=color, label=f"Pe = {p:g}, {faces}")
    for k, p in enumerate(pe):
        x = np.geomspace(0.1, 40 * max(1, 1 / p), 60)
        ax[0].plot(x, -asy.slow_chemical_potential(x, peclet=p, poisson_ratio=NU), "k:", lw=1.5,
                   label="1D model (C.1)" if k == 0 else None)
        ax[1].plot(x, asy.slow_opening_stress(x, peclet=p, poisson_ratio=NU), "k:", lw=1.5,
                   label="1D model (C.2)" if k == 0 else None)
    for a in ax:
        a.axvline(1.0, color="grey", lw=0.8)
    _finish(ax[0], xlabel="$x_1/h$", ylabel=r"$-\mu/(\Omega G\varepsilon_\infty)$", ylog=True)
    ax[0].set_ylim(1e-4, 4)
    ax[1].set_ylim(1, 1e3)
    _finish(ax[1], xlabel="$x_1/h$", ylabel=r"$\sigma_{22}/(G\varepsilon_\infty)$", ylog=True)
    fig.suptitle(r"Fig. 5: ahead of the tip for Pe $\leq$ 1 (from the innermost tip element on) "
                 "and the 1D model (dotted)", fontsize=9)
    return fig


def figure_6(ctx):
    """J*/J_e vs Pe without a cohesive zone, both face cases, both limits."""
    fig, ax = _figure()
    for faces, points in _fig6_points(ctx).items():
        rows = _points(ctx, points)
        _draw(ctx, ax[0], [p.peclet for p in points], _column(rows, "J_over_Je"), MARKERS[faces], ms=3,
              label=faces, yerr=_column(rows, "J_error"), flagged=_flagged(rows))
    _limits(ax[0])
    _finish(ax[0], xlabel="Pe", ylabel="$J^*/J_e$")
    ax[0].set_title(f"Fig. 6: no cohesive zone, {NU_TEXT}", fontsize=9)
    return fig


# -- Figs. 7-11: the cohesive zone at eps = 1e-3, l_c/h = 1e-5 ---------------------------
def _zone(pe, faces="immersed", *, strain=EPS, lc=LC):
    return StripProblem(peclet=pe, poisson_ratio=NU, faces=faces, applied_strain=strain, cohesive_length=lc)


def figure_7(ctx):
    """Angular distributions at r/h = 1e-3 and 1e-6 (Pe = 10, immersed, zone), with (4.1), (4.6)."""
    radii = (1e-3, 1e-6)
    result = _live_results(ctx, [_zone(10.0)], radii=radii)[0]
    fig, ax = _figure(1, 4, size=(15, 3.4))
    names = [("sigma11", r"$\sigma_{11}/G$"), ("sigma22", r"$\sigma_{22}/G$"), ("sigma12", r"$\sigma_{12}/G$"),
             ("c", r"$\Omega(c-c_0)$")]
    for af in result.tipfields.angular:
        scale = math.sqrt(af.r)  # r^(1/2) times the field: O(1) near the tip
        deg = np.degrees(af.theta)
        for a, (name, label) in zip(ax, names):
            _draw(ctx, a, deg, af.values[name] * scale, "-", label=f"$r/h = {af.r:g}$")
            if af.r >= 1e-4:
                a.plot(deg, af.asymptotic[name] * scale, "k--", label=f"asymptotic, $r/h = {af.r:g}$")
            _finish(a, xlabel=r"$\theta$ (deg)", ylabel=label + r"$\cdot\sqrt{r/h}/\varepsilon_\infty$", xlog=False)
    fig.suptitle(f"Fig. 7: angular fields, immersed, Pe = 10, {EPS_TEXT}, {LC_TEXT} "
                 "(stresses / G)", fontsize=9)
    return fig


def _zone_rows(ctx, pe_values, faces="immersed", *, strain=EPS, lc=LC, results=True):
    return _points(ctx, [_zone(p, faces, strain=strain, lc=lc) for p in pe_values], results=results)


def figure_8(ctx):
    """Opening, sigma22, mu along x2 = 0 with the zone (Pe = 10, immersed)."""
    row = _zone_rows(ctx, [10.0])[0]
    fig, ax = _figure(2, 2)
    if row.get("result") is not None:
        pr = row["result"].profiles
        near = np.abs(pr.x1) <= 20 * LC
        behind, ahead = pr.x1 < 0, pr.x1 > 0
        _draw(ctx, ax[0], pr.x1[near] / LC, pr.opening[near] * EPS / LC, "-", label="numerical")
        K = math.sqrt(4 * row["J_over_Je"] * asy.e_tilde(NU))  # K_I/(G eps sqrt h) by (4.9)
        r = -pr.x1[behind]
        _draw(ctx, ax[1], r, pr.opening[behind], "-", label="numerical")
        ax[1].plot(r, 2 * asy.opening(r, K=K, poisson_ratio=NU), "k--", label=r"(4.5), $K_I$ from $J^*$")
        face = pr.x1[near & behind]
        ax[0].plot(face / LC, 2 * asy.opening(-face, K=K, poisson_ratio=NU) * EPS / LC, "k--", label="(4.5)")
        _draw(ctx, ax[2], pr.x1[ahead], pr.sigma22[ahead], "-", label="numerical")
        ax[2].plot(pr.x1[ahead], K / np.sqrt(2 * math.pi * pr.x1[ahead]), "k--", label=r"$K_I/\sqrt{2\pi r}$")
        _draw(ctx, ax[3], pr.x1[ahead], -pr.mu[ahead], "-", label="numerical")
    for a in ax[1:]:
        a.axvline(LC, color="grey", ls=":")
        a.axvline(0.1, color="grey", ls="-.")
    _finish(ax[0], xlabel="$x_1/l_c$", ylabel=r"$\delta/l_c$", xlog=False)
    _finish(ax[1], xlabel="$-x_1/h$", ylabel=r"$\delta/(h\varepsilon_\infty)$", ylog=True)
    _finish(ax[2], xlabel="$x_1/h$", ylabel=r"$\sigma_{22}/(G\varepsilon_\infty)$", ylog=True)
    _finish(ax[3], xlabel="$x_1/h$", ylabel=r"$-\mu/(\Omega G\varepsilon_\infty)$", ylog=True)
    fig.suptitle(f"Fig. 8: along $x_2 = 0$, immersed, Pe = 10, {EPS_TEXT}, {LC_TEXT} "
                 r"(dotted: $l_c$, dash-dot: $l_{ss}$)", fontsize=9)
    return fig


def _fig9_pe(ctx):
    return _pe_range(ctx, 1e-2, 1e6, 2)


def figure_9(ctx):
    """J*/J_e vs Pe with the cohesive zone, both faces, and the no-zone limits."""
    pe = _fig9_pe(ctx)
    fig, ax = _figure()
    for faces in FACES:
        rows = _zone_rows(ctx, pe, faces, results=False)
        _draw(ctx, ax[0], pe, _column(rows, "J_over_Je"), MARKERS[faces], ms=3, label=faces,
              yerr=_column(rows, "J_error"), flagged=_flagged(rows))
    _limits(ax[0])
    ax[0].axhline(1.0, color="grey", lw=0.8)
    _finish(ax[0], xlabel="Pe", ylabel="$J^*/J_e$")
    ax[0].set_title(f"Fig. 9: cohesive zone, {EPS_TEXT}, {LC_TEXT}", fontsize=9)
    return fig


def _tip_zone_points(ctx):
    values = ctx.pick([1e-2, 10.0], [1e-3, 1e-2, 1e-1, 1.0, 10.0, 1e2, 1e3, 1e4, 1e5])
    return [TipProblem(stress_intensity=KE_TIP, poisson_ratio=NU, lc_over_lss=v) for v in values]


def figure_10(ctx):
    """(a) crack-tip model J*/J_e vs l_c/l_ss; (b) with the strip of Fig. 9 up to Pe = 1e10."""
    points = _tip_zone_points(ctx)
    rows = _points(ctx, points)
    x = np.array([p.lc_over_lss for p in points])
    J, J_err, flagged = _column(rows, "J_over_Je"), _column(rows, "J_error"), _flagged(rows)
    fig, ax = _figure(1, 2, size=(9.0, 3.6))
    _draw(ctx, ax[0], x, J, "o-", ms=3, label=r"crack-tip model, $K_e/(G\sqrt{l_c}) = 1.095$", yerr=J_err,
          flagged=flagged)
    ax[0].axhline(closed_form("J_fast", NU), ls="--", color="k", label="fast limit (no zone)")
    _finish(ax[0], xlabel="$l_c/l_{ss}$", ylabel="$J^*/J_e$")
    pe = _fig9_pe(ctx)
    strip = _zone_rows(ctx, pe, results=False)
    _draw(ctx, ax[1], pe, _column(strip, "J_over_Je"), "o-", ms=3, label="strip, immersed",
          yerr=_column(strip, "J_error"), flagged=_flagged(strip))
    _draw(ctx, ax[1], x / LC, J, "s--", ms=3, label="crack-tip model", yerr=J_err, flagged=flagged)
    _limits(ax[1])
    _finish(ax[1], xlabel="Pe", ylabel="$J^*/J_e$")
    fig.suptitle(rf"Fig. 10: crack-tip model with a permeable zone ({LC_TEXT}: Pe = $10^5\,l_c/l_{{ss}}$)",
                 fontsize=9)
    return fig


def figure_11(ctx):
    """Opening in the zone for increasing Pe at eps = 1e-3, l_c/h = 1e-5, in the paper's
    normalisation delta/(2 h eps_inf) of (6.7) (g at the tip)."""
    pe = ctx.pick([1.0, 1e4], [1.0, 1e2, 1e3, 1e4, 1e5, 1e6])
    pe9 = _fig9_pe(ctx)
    pe = [min(pe9, key=lambda q: abs(math.log(q / p))) for p in pe]  # on the grid of Fig. 9
    fig, ax = _figure(1, 2)
    for a, faces in zip(ax, FACES):
        for p, row in zip(pe, _zone_rows(ctx, pe, faces)):
            if row.get("result") is None:
                continue
            pr = row["result"].profiles
            near = (pr.x1 > 0) & (pr.x1 < 20 * LC)  # the zone, from the tip (delta_f) on
            _draw(ctx, a, pr.x1[near] / LC, pr.opening[near] / 2, "-", label=f"Pe = {p:g}")
        _finish(a, xlabel="$x_1/l_c$", ylabel=r"$\delta/(2h\varepsilon_\infty)$ (6.7)", xlog=False)
        a.set_ylim(bottom=0)
        a.set_title(faces, fontsize=9)
    fig.suptitle(f"Fig. 11: opening in the cohesive zone, {EPS_TEXT}, {LC_TEXT}", fontsize=9)
    return fig


# -- Figs. 12-16: strain, cohesive length, toughness ---------------------------------------
def _strains(ctx):
    return ctx.pick([1e-3, 1e-2], [1e-3, 1.5e-3, 2.2e-3, 3.3e-3, 5e-3, 7e-3, 1e-2, 1.5e-2, 2.2e-2])


def _fig15_pe(ctx):
    return ctx.pick([1e2, 1e6], [1e2, 1e3, 1e4, 1e5, 1e6])


def figure_12(ctx):
    """J*/J_e vs eps_inf (immersed, l_c/h = 1e-5) at several Pe."""
    strains = ctx.pick([], [1e-4, 3e-4]) + _strains(ctx)
    fig, ax = _figure()
    for p in ctx.pick([1e6], [1e2, 1e4, 1e6]):
        rows = _points(ctx, [_zone(p, strain=e) for e in strains])
        _draw(ctx, ax[0], strains, _column(rows, "J_over_Je"), "o-", ms=3, label=f"Pe = {p:g}",
              yerr=_column(rows, "J_error"), flagged=_flagged(rows))
    _finish(ax[0], xlabel=r"$\varepsilon_\infty$", ylabel="$J^*/J_e$")
    ax[0].set_title(f"Fig. 12: immersed, {LC_TEXT}", fontsize=9)
    return fig


def _lc_grid(ctx):
    """(l_c/h values, Pe values) of Figs. 13 and 14: Pe = 1e5 and 1e6 are the fast cracks
    that the paper's text discusses."""
    lcs = ctx.pick([1e-4, 1e-2], [1e-5, 1e-4, 1e-3, 1e-2, 1e-1, 1.0])
    pes = ctx.pick([1e2], [1.0, 1e2, 1e5, 1e6])
    return lcs, pes


def _lc_rows(ctx):
    lcs, pes = _lc_grid(ctx)
    data = {}
    for faces in FACES:
        for p in pes:
            data[faces, p] = _points(ctx, [_zone(p, faces, lc=lc) for lc in lcs])
    return lcs, pes, data


def figure_13(ctx):
    """J*/J_e vs l_c/h both faces, with J_a/J_e = 1/(1 + 2 l_c/h)."""
    lcs, pes, data = _lc_rows(ctx)
    fig, ax = _figure(1, 2, size=(9.0, 3.6))
    x = np.geomspace(min(lcs), max(lcs), 60)
    for a, faces in zip(ax, FACES):
        for p in pes:
            rows = data[faces, p]
            _draw(ctx, a, lcs, _column(rows, "J_over_Je"), "o-", ms=3, label=f"Pe = {p:g}",
                  yerr=_column(rows, "J_error"), flagged=_flagged(rows))
        a.plot(x, 1 / (1 + 2 * x), "k--", label="$J_a/J_e = 1/(1+2l_c/h)$")
        _finish(a, xlabel="$l_c/h$", ylabel="$J^*/J_e$")
        a.set_title(faces, fontsize=9)
    fig.suptitle(f"Fig. 13: {EPS_TEXT}, {NU_TEXT}", fontsize=9)
    return fig


def figure_14(ctx):
    """g = delta_f/(2 h eps_inf) of (6.7) vs l_c/h, both faces."""
    lcs, pes, data = _lc_rows(ctx)
    fig, ax = _figure(1, 2, size=(9.0, 3.6))
    for a, faces in zip(ax, FACES):
        for p in pes:
            rows = data[faces, p]
            _draw(ctx, a, lcs, _g_column(rows), "o-", ms=3, label=f"Pe = {p:g}", flagged=_flagged(rows))
        _finish(a, xlabel="$l_c/h$", ylabel=r"$g = \delta_f/(2h\varepsilon_\infty)$ (6.7)", ylog=True)
        a.set_title(faces, fontsize=9)
    fig.suptitle(f"Fig. 14: crack-tip opening, {EPS_TEXT}, {NU_TEXT}", fontsize=9)
    return fig


def _toughness_strains(ctx):
    """{Pe: (strains, J*_tip/(G h), strain at J*_tip = Gamma_ss, flagged, error bar of
    J*_tip/(G h) from J_error)} for Figs. 15 and 16."""
    strains = np.array(_strains(ctx))
    out = {}
    for p in _fig15_pe(ctx):
        rows = _points(ctx, [_zone(p, strain=float(e)) for e in strains])
        jtip = _column(rows, "J_over_Je") * 4 * strains ** 2
        ok = np.isfinite(jtip)
        flagged = _flagged(rows)
        e_ss = float("nan")
        if ok.sum() >= 2 and jtip[ok].min() <= GAMMA_SS <= jtip[ok].max():
            e_ss = float(np.exp(np.interp(math.log(GAMMA_SS), np.log(jtip[ok]), np.log(strains[ok]))))
        elif ok.sum() >= 2:  # extrapolate in log-log from the two nearest points
            le, lj = np.log(strains[ok]), np.log(jtip[ok])
            i = [0, 1] if GAMMA_SS < jtip[ok].min() else [-2, -1]
            slope = (lj[i[1]] - lj[i[0]]) / (le[i[1]] - le[i[0]])
            e_ss = float(np.exp(le[i[0]] + (math.log(GAMMA_SS) - lj[i[0]]) / slope))
        out[p] = (strains, jtip, e_ss, flagged, _column(rows, "J_error") * 4 * strains ** 2)
    return out


def _e_ss_flagged(strains, e_ss, flagged) -> bool:
    """Whether the strain for Gamma_ss rests on a flagged point: one of the two strains
    around it (or the two it is extrapolated from)."""
    if not math.isfinite(e_ss) or not flagged.any():
        return False
    i = int(np.clip(np.searchsorted(strains, e_ss), 1, len(strains) - 1))
    return bool(flagged[i - 1] or flagged[i])


def figure_15(ctx):
    """(a) J*_tip vs eps_inf at several Pe; (b) J_e needed for Gamma_ss = 1e-4 G h vs Pe."""
    data = _toughness_strains(ctx)
    fig, ax = _figure(1, 2, size=(9.0, 3.6))
    for p, (strains, jtip, _, flagged, jtip_err) in data.items():
        _draw(ctx, ax[0], strains, jtip, "o-", ms=3, label=f"Pe = {p:g}", flagged=flagged, yerr=jtip_err)
    ax[0].axhline(GAMMA_SS, color="k", ls=":", label=r"$\Gamma_{ss} = 10^{-4}Gh$")
    _finish(ax[0], xlabel=r"$\varepsilon_\infty$", ylabel="$J^*_{tip}/(Gh)$", ylog=True)
    pe = np.array(list(data))
    e_ss = np.array([data[p][2] for p in pe])
    e_flag = [_e_ss_flagged(data[p][0], data[p][2], data[p][3]) for p in pe]
    _draw(ctx, ax[1], pe, 4 * e_ss ** 2, "o-", ms=3, label="immersed, $l_c/h = 10^{-5}$", flagged=e_flag)
    ax[1].axhline(GAMMA_SS, color="k", ls=":", label=r"$J_e = \Gamma_{ss}$")
    _finish(ax[1], xlabel="Pe", ylabel="$J_e/(Gh)$", ylog=True)
    fig.suptitle(f"Fig. 15: immersed, {LC_TEXT}", fontsize=9)
    return fig


def figure_16(ctx):
    """Opening, traction, mu in the zone and the traction-separation curves at Gamma_ss = 1e-4 G h."""
    from ..api import traction_separation

    data = _toughness_strains(ctx)
    wanted = ctx.pick([1e2, 1e6], [1e2, 1e4, 1e6])
    fig, ax = _figure(2, 2)
    for p in wanted:
        e_ss = data[p][2]
        if not math.isfinite(e_ss):
            continue
        e_ss = float(f"{e_ss:.4g}")
        row = _points(ctx, [_zone(p, strain=e_ss)], results=True)[0]
        if row.get("result") is None:
            continue
        res = row["result"]
        pr = res.profiles
        zone = (pr.x1 > 0) & (pr.x1 < 20 * LC)
        label = rf"Pe = {p:g} ($\varepsilon_\infty$ = {e_ss:.3g})"
        _draw(ctx, ax[0], pr.x1[zone] / LC, pr.opening[zone] * e_ss / LC, "-", label=label)
        _draw(ctx, ax[1], pr.x1[zone] / LC, pr.traction[zone] * e_ss, "-", label=label)
        _draw(ctx, ax[2], pr.x1[zone] / LC, pr.mu[zone] * e_ss, "-", label=label)
        delta, sigma = traction_separation(res)
        _draw(ctx, ax[3], delta * e_ss / LC, sigma * e_ss, "-", label=label)
    d = np.linspace(0, ax[3].get_xlim()[1], 20)
    ax[3].plot(d, d, "k:", label=r"$\sigma = k\delta$")
    _finish(ax[0], xlabel="$x_1/l_c$", ylabel=r"$\delta/l_c$", xlog=False)
    _finish(ax[1], xlabel="$x_1/l_c$", ylabel=r"$\sigma_c/G$", xlog=False)
    _finish(ax[2], xlabel="$x_1/l_c$", ylabel=r"$\mu/(\Omega G)$", xlog=False)
    _finish(ax[3], xlabel=r"$\delta/l_c$", ylabel=r"$\sigma_c/G$ ($=\sigma_c/(k l_c)$)", xlog=False)
    fig.suptitle(rf"Fig. 16: the permeable zone at $\Gamma_{{ss}} = 10^{{-4}}\,Gh$, {LC_TEXT}", fontsize=9)
    return fig


def figure_17(ctx):
    """Crack-tip model K_I/K_e vs nu, plane stress and plane strain, with (6.2)."""
    nus = ctx.pick([0.0, 0.45], [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45])
    fig, ax = _figure()
    x = np.linspace(0, 0.5, 50)
    for cond, line in (("stress", 2 * (1 + x) / 3), ("strain", 1 / (2 * (1 - x)))):
        rows = _points(ctx, [TipProblem(poisson_ratio=n, condition=cond) for n in nus])
        _draw(ctx, ax[0], nus, _column(rows, "KI_over_Ke"), "o", label=f"crack-tip model, plane {cond}",
              flagged=_flagged(rows))
        ax[0].plot(x, line, "k--" if cond == "stress" else "k:",
                   label=r"$2(1+\nu)/3$ (6.2)" if cond == "stress" else r"$1/(2(1-\nu))$")
    _finish(ax[0], xlabel=r"$\nu$", ylabel="$K_I/K_e$", xlog=False)
    ax[0].set_title("Fig. 17: crack-tip model, fast limit", fontsize=9)
    return fig


FIGURES = {n: globals()[f"figure_{n}"] for n in range(3, 18)}
"""Figure number -> function of a :class:`FigureContext` returning a matplotlib Figure."""


def _jsonable(values):
    """Numbers for JSON: NaN and infinities as ``None``."""
    if values is None:
        return None
    return [None if not math.isfinite(v) else v for v in values]


def _limits_without_data(fig, series) -> None:
    """Limits for the axes of a panel that has no finite point (every solve of it failed,
    or every value was left out), which matplotlib cannot put on a log scale: x over the
    panel's drawn x values, y (1, 10) on a log scale."""
    for k, ax in enumerate(fig.axes):
        lim = ax.dataLim
        if not np.all(np.isfinite(lim.intervalx)):
            xs = np.array([v for s in series if s.panel == k for v in s.x], dtype=float)
            xs = xs[np.isfinite(xs) & ((xs > 0) if ax.get_xscale() == "log" else True)]
            if xs.size:
                lo, hi = xs.min(), xs.max()
                ax.set_xlim(*((lo / 2, hi * 2) if ax.get_xscale() == "log" else (lo - 0.5, hi + 0.5)))
            elif ax.get_xscale() == "log":
                ax.set_xlim(1, 10)
        if not np.all(np.isfinite(lim.intervaly)) and ax.get_yscale() == "log":
            ax.set_ylim(1, 10)


def make_figure(number: int, *, store, outdir=".", workers: int | None = None, quick: bool = False,
                ctx: FigureContext | None = None, progress: bool | None = None) -> list[Path]:
    """Draw Fig. ``number`` (3-17) into ``outdir/figNN.png`` and ``.pdf``; returns the paths.

    Writes the drawn points as ``outdir/figNN.json`` too (see the module docstring); they
    stay in ``ctx.series`` until the next figure.  ``progress``: a progress bar over the
    figure's solves on stderr (``None``: when stderr is a terminal; ignored with ``ctx``).
    """
    if number not in FIGURES:
        raise ValueError(f"figure {number!r} is not one of {min(FIGURES)}..{max(FIGURES)}")
    own = ctx is None
    ctx = ctx or FigureContext(store=store, workers=workers, quick=quick, progress=progress)
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    try:
        ctx.begin(number)
        fig = FIGURES[number](ctx)
        ctx.end()
        _limits_without_data(fig, ctx.series)
        fig.tight_layout()
        place_legends(fig)
        overlaps = legend_overlaps(fig)
        paths = [outdir / f"fig{number:02d}.{ext}" for ext in ("png", "pdf")]
        for path in paths:
            fig.savefig(path, dpi=130)
        title = fig.get_suptitle() or "; ".join(a.get_title() for a in fig.axes if a.get_title())
        data = {"figure": number, "title": title, "quick": ctx.quick, "solved": ctx.solved,
                "failed": ctx.failed, "legend_overlaps": overlaps,
                "series": [{**asdict(s), "x": _jsonable(s.x), "y": _jsonable(s.y),
                            "yerr": _jsonable(s.yerr)} for s in ctx.series]}
        (outdir / f"fig{number:02d}.json").write_text(json.dumps(data, indent=1) + "\n")
    finally:
        ctx.end()
        if own:
            ctx.close()
    return paths


def make_all(*, store, outdir=".", workers: int | None = None, quick: bool = False,
             numbers=None, log=None, progress: bool | None = None) -> dict[int, list[Path]]:
    """Every figure (or ``numbers``) with one process pool; returns {number: paths}.
    ``log`` gets one line per figure (its solves, failures and time)."""
    import time

    ctx = FigureContext(store=store, workers=workers, quick=quick, progress=progress)
    out = {}
    try:
        for n in numbers or FIGURES:
            t0 = time.perf_counter()
            out[n] = make_figure(n, store=store, outdir=outdir, ctx=ctx)
            if log:
                failed = f", {ctx.failed} failed" if ctx.failed else ""
                log(f"figure {n}: {ctx.solved} solves{failed}, {time.perf_counter() - t0:.1f} s -> {out[n][0]}")
    finally:
        ctx.close()
    return out
