"""Convergence studies: J*/J_e (and K_I/K_e, delta_f) against one discretisation parameter.

A study solves one problem (:class:`~ngcrack.inputs.strip.StripProblem` or
:class:`~ngcrack.inputs.tip.TipProblem`) with a base discretisation in which one field
varies: the element order (``study="order"``, p = 1 ... 8 by default), the geometric
tip refinement depth (``"tip"``, ``tip_levels``) or the domain size (``"length"``:
the strip's ``length``; for the crack-tip model its disc ``radius``).  The returned
:class:`ConvergenceTable` holds ndof, wall time, the values, the successive
differences and the differences against the finest (last) entry, which stands in for
the converged value; it writes CSV and HDF5 and plots the error against ndof.

The a-posteriori error bar of a single result (:func:`estimate_error`, ``ngcrack run
--error-estimate``) is ``J_error = 3 |J*(richer) - J*(p)|/J_e`` from one extra solve at
order p + 2 with 8 more geometric tip levels and the crack-face wake layers on: under
the exponential convergence in p the change to the richer solve is the error of J*(p)
up to the much smaller error of the richer one, and the factor 3 is the stated margin
(:data:`ESTIMATE_SAFETY`).  It
measures the error of the element order and of the tip and wake grading; not the
truncation of the strip or disc (see the ``length`` study) nor the core size ``maxh``,
except for the crack-tip model with a cohesive zone, whose J* is extrapolated to an
infinite disc: the bar of that extrapolation is added.
"""

from __future__ import annotations

import csv
import dataclasses
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..models.registry import load, model_of

if TYPE_CHECKING:
    from ..inputs.discretization import Discretization
    from ..inputs.strip import StripProblem
    from ..inputs.tip import TipDiscretization, TipProblem

__all__ = ["ConvergenceTable", "convergence", "estimate_error", "richer_discretization",
           "study_discretizations", "STUDIES", "richer_strip", "richer_tip",
           "default_values", "parse_int_range", "power_law_limit"]

STUDIES = ("order", "tip", "length")
"""The studies: element order, tip refinement depth, domain length (strip) / radius (tip)."""

MAX_ORDER = 10


def _field(problem, study: str) -> str:
    if study not in STUDIES:
        raise ValueError(f"study = {study!r} is not one of {', '.join(STUDIES)}")
    if study == "order":
        return "order"
    if study == "tip":
        return "tip_levels"
    return model_of(problem).study_length


def _base_discretization(problem, discretization):
    if discretization is not None:
        return discretization
    return model_of(problem).discretization_class(problem)()


def default_values(problem, discretization=None, study: str = "order") -> list:
    """The values a study runs through by default.

    ``order``: 1 ... 8.  ``tip``: the resolved tip levels of the base discretisation
    -6 ... +3 (strip; at least 0) or 0, 2, ..., 14 (crack-tip model).  ``length``:
    strip lengths 10 ... 320 (``benchmarks/archive/domain_length.py``), disc radii 10 ... 1e5.
    The model's values are its ``tip_level_values`` and ``length_values`` in the table of
    models (:mod:`ngcrack.models.registry`).
    """
    disc = _base_discretization(problem, discretization)
    name = _field(problem, study)
    model = model_of(problem)
    if name == "order":
        return list(range(1, 9))
    if name == "tip_levels":
        if model.tip_level_values is not None:
            return list(model.tip_level_values)
        levels = disc.resolved_tip_levels(problem.smallest_length)
        return list(range(max(0, levels - 6), levels + 4))
    return list(model.length_values)


def parse_int_range(text: str, *, name: str = "--orders", low: int = 1, high: int = MAX_ORDER) -> list[int]:
    """``"a:b"`` (both ends included) or a list ``"1,3,5"`` of integers in [low, high].

    Raises ``ValueError`` with a one-line message naming ``name``.
    """
    text = str(text).strip()
    try:
        if ":" in text:
            a, b = (int(part) for part in text.split(":"))
            values = list(range(a, b + 1))
        else:
            values = [int(part) for part in text.split(",") if part.strip()]
    except ValueError:
        raise ValueError(f"{name} = {text!r}: give a range a:b or a list a,b,c of integers") from None
    if not values:
        raise ValueError(f"{name} = {text!r}: no values (a range a:b needs a <= b)")
    bad = [v for v in values if not low <= v <= high]
    if bad:
        raise ValueError(f"{name} = {text!r}: {bad[0]} is outside the allowed range [{low}, {high}]")
    return values


@dataclass
class ConvergenceTable:
    """The outcome of :func:`convergence`: one entry per value of ``parameter``.

    ``difference_from_finest`` is |J*_i - J*_last|/J_e against the finest (last) entry (0
    there): not the error of J*_i, which it approaches only when the finest entry's own error is
    small against it; ``error`` is the same numbers under the name the CSV column and the HDF5
    dataset have always had.  ``difference`` is |J*_i - J*_{i-1}|/J_e (NaN for the first in this
    array, ``None`` in :meth:`rows`, the CSV's empty cell, as every NaN there).
    ``error_estimate`` is J_error of each entry (:func:`estimate_error`) where the study computed
    it (``convergence(..., error_estimate=True)``), NaN otherwise.  ``KI_over_Ke`` and
    ``delta_tip_norm`` (NaN without a cohesive zone) are the other results, with
    :attr:`g` = delta_tip_norm/2 = delta_f/(2 h eps_inf), the paper's (6.7), on the strip;
    ``J_spread`` the path dependence of each; ``wall_s`` the solve time.
    """

    study: str
    parameter: str
    values: np.ndarray
    ndof: np.ndarray
    wall_s: np.ndarray
    J_over_Je: np.ndarray
    KI_over_Ke: np.ndarray
    delta_tip_norm: np.ndarray
    J_spread: np.ndarray
    orders: np.ndarray
    problem: StripProblem | TipProblem | None = None
    discretization: Discretization | TipDiscretization | None = None
    error_estimate: np.ndarray | None = None
    difference: np.ndarray = field(init=False)
    error: np.ndarray = field(init=False)
    KI_error: np.ndarray = field(init=False)
    delta_error: np.ndarray = field(init=False)

    COLUMNS = ("study", "parameter", "value", "order", "ndof", "wall_s", "J_over_Je", "difference",
               "error", "J_spread", "KI_over_Ke", "KI_error", "delta_tip_norm", "delta_error", "g",
               "difference_from_finest", "error_estimate")

    def __post_init__(self):
        j = np.asarray(self.J_over_Je, dtype=float)
        self.error_estimate = (np.full_like(j, np.nan) if self.error_estimate is None
                               else np.asarray(self.error_estimate, dtype=float))
        self.difference = np.concatenate([[np.nan], np.abs(np.diff(j))]) if len(j) else j.copy()
        self.error = np.abs(j - j[-1]) if len(j) else j.copy()
        k = np.asarray(self.KI_over_Ke, dtype=float)
        self.KI_error = np.abs(k - k[-1]) if len(k) else k.copy()
        d = np.asarray(self.delta_tip_norm, dtype=float)
        self.delta_error = np.abs(d - d[-1]) if len(d) else d.copy()

    @property
    def difference_from_finest(self) -> np.ndarray:
        """|J*_i - J*_last|/J_e (the ``error`` column by what it is)."""
        return self.error

    @property
    def g(self) -> np.ndarray:
        """delta_f/(2 h eps_inf), the paper's g of (6.7) (NaN without a zone and for the
        crack-tip model, whose opening is normalised by K_e)."""
        d = np.asarray(self.delta_tip_norm, dtype=float)
        if self.problem is not None and model_of(self.problem).scale != "applied_strain":
            return np.full_like(d, np.nan)
        return 0.5 * d

    def rows(self) -> list[dict]:
        """One flat dict per entry (the CSV columns): a NaN of the arrays (the first
        ``difference``, ``delta_tip_norm`` without a zone, ...) is ``None`` here, an empty cell in
        the CSV (:meth:`to_csv`) and ``null`` in JSON."""
        out = []
        for i in range(len(self.values)):
            row = {"study": self.study, "parameter": self.parameter, "value": _py(self.values[i]),
                   "order": int(self.orders[i]), "ndof": int(self.ndof[i])}
            for name in ("wall_s", "J_over_Je", "difference", "error", "J_spread", "KI_over_Ke",
                         "KI_error", "delta_tip_norm", "delta_error", "g", "difference_from_finest",
                         "error_estimate"):
                v = float(getattr(self, name)[i])
                row[name] = None if not math.isfinite(v) else v
            out.append(row)
        return out

    def to_csv(self, path) -> Path:
        path = Path(path)
        with open(path, "w", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=list(self.COLUMNS))
            writer.writeheader()
            for row in self.rows():
                writer.writerow({k: "" if v is None else v for k, v in row.items()})
        return path

    def to_hdf5(self, path) -> Path:
        """One group ``/convergence`` with a dataset per column, the problem and base
        discretisation as JSON attributes (written atomically: :func:`ngcrack.io.results.hdf5_written_atomically`)."""
        import json

        from ..io.results import hdf5_written_atomically
        from ..version import __version__

        path = Path(path)
        with hdf5_written_atomically(path) as h5:
            h5.attrs["format"] = "ngcrack-convergence"
            h5.attrs["ngcrack_version"] = __version__
            h5.attrs["study"] = self.study
            h5.attrs["parameter"] = self.parameter
            if self.problem is not None:
                h5.attrs["problem"] = json.dumps(self.problem.to_dict(), sort_keys=True)
            if self.discretization is not None:
                h5.attrs["discretization"] = json.dumps(self.discretization.to_dict(), sort_keys=True)
            g = h5.create_group("convergence")
            for name in ("values", "orders", "ndof", "wall_s", "J_over_Je", "difference", "error",
                         "J_spread", "KI_over_Ke", "KI_error", "delta_tip_norm", "delta_error",
                         "g", "difference_from_finest", "error_estimate"):
                g.create_dataset(name, data=np.asarray(getattr(self, name)))
        return path

    def plot(self, path=None, *, ax=None):
        """The difference of J*/J_e from the finest entry, the successive differences and, where
        the study computed it, the error estimate J_error, against ndof: semilog (log
        difference, linear ndof) for the order study, log-log for the tip and length studies.
        Returns the matplotlib Axes; writes ``path`` when given."""
        fig = None
        if ax is None:  # a figure of its own, outside pyplot: no backend is switched
            from matplotlib.figure import Figure

            fig = Figure(figsize=(5, 3.6))
            ax = fig.add_subplot()
        mask = self.error > 0
        ax.plot(self.ndof[mask], self.error[mask], "o-", label=r"from the finest: $|J^* - J^*_{finest}|/J_e$")
        mask_d = np.isfinite(self.difference) & (self.difference > 0)
        ax.plot(self.ndof[mask_d], self.difference[mask_d], "s--", label="successive difference",
                alpha=0.7)
        estimate = (np.full_like(self.error, np.nan) if self.error_estimate is None
                    else np.asarray(self.error_estimate, dtype=float))
        mask_e = np.isfinite(estimate) & (estimate > 0)
        if mask_e.any():
            ax.plot(self.ndof[mask_e], estimate[mask_e], "^:", label="error estimate $J_{error}$")
        ax.set_yscale("log")
        if self.study != "order":
            ax.set_xscale("log")
        _readable_ndof_ticks(ax, self.ndof)
        for x, y, v in zip(self.ndof[mask], self.error[mask], self.values[mask]):
            ax.annotate(f"{_py(v):g}", (x, y), textcoords="offset points", xytext=(3, 3), fontsize=7)
        ax.set_xlabel("ndof")
        ax.set_ylabel("difference in $J^*/J_e$" + (" and its error estimate" if mask_e.any() else ""))
        ax.set_title(f"{self.parameter} study", fontsize=9)
        ax.legend(fontsize=7)
        if path is not None:
            (fig or ax.figure).tight_layout()
            (fig or ax.figure).savefig(path, dpi=150)
        return ax


def _readable_ndof_ticks(ax, ndof) -> None:
    """x ticks whose labels do not overlap: at most five on the linear ndof axis of the
    order study (matplotlib's default put eight labels of five digits on 5 inches); on a
    log axis, labelled decades only, or 1-2-5 steps when the dofs span less than two
    decades."""
    from matplotlib.ticker import LogFormatterSciNotation, LogLocator, MaxNLocator, NullFormatter

    if ax.get_xscale() == "log":
        n = np.asarray(ndof, dtype=float)
        n = n[np.isfinite(n) & (n > 0)]
        ax.xaxis.set_minor_formatter(NullFormatter())
        if n.size and np.log10(n.max() / n.min()) < 2:
            ax.xaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
            ax.xaxis.set_major_formatter(LogFormatterSciNotation(labelOnlyBase=False))
    else:
        ax.xaxis.set_major_locator(MaxNLocator(nbins=5, integer=True))


def _py(v):
    """A numpy scalar as a plain Python number."""
    return np.asarray(v).item()


def _solve(problem, disc):
    from ..api import solve

    t0 = time.perf_counter()
    result = solve(problem, disc, keep_solution=False, snapshot=False)
    if not math.isfinite(result.wall_s):
        result.timings["wall_s"] = time.perf_counter() - t0
    return result


def study_discretizations(problem, discretization, study: str, values) -> list:
    """The discretisations of a study: ``discretization`` with the studied field set to
    each value (``ValueError`` from the dataclass checks for a bad one).  In a radius
    study the default J* radii of the crack-tip model follow the radius."""
    name = _field(problem, study)
    disc = _base_discretization(problem, discretization)
    extra: dict[str, None] = {}  # fields set besides the studied one
    if name == "radius" and disc.jintegral_radii == type(disc)(radius=disc.radius).jintegral_radii:
        extra["jintegral_radii"] = None
    return [dataclasses.replace(disc, **{name: v}, **extra) for v in values]


def convergence(problem, discretization=None, *, study: str = "order", values=None,
                progress=None, error_estimate: bool = False) -> ConvergenceTable:
    """Solve ``problem`` once per value of the studied discretisation parameter.

    Parameters
    ----------
    problem
        A :class:`~ngcrack.inputs.strip.StripProblem` or :class:`~ngcrack.inputs.tip.TipProblem`.
    discretization
        The base discretisation (default: the model's default); every other field stays.
    study
        ``"order"``, ``"tip"`` (``tip_levels``) or ``"length"`` (strip ``length``, disc
        ``radius``); see :data:`STUDIES`.
    values
        The values of the parameter, coarse to fine (default: :func:`default_values`);
        the last is the reference of ``error``.
    progress
        Called with each finished row (a dict), e.g. to print it.
    error_estimate
        Also compute J_error of every entry (:func:`estimate_error`: one more solve each), the
        column ``error_estimate``.

    Returns
    -------
    ConvergenceTable
        One entry per value.  Raises ``ValueError`` for a bad study or value (from the
        discretisation's own checks) and :class:`ngcrack.errors.SolveError` when a solve fails.
    """
    disc = _base_discretization(problem, discretization)
    name = _field(problem, study)
    values = default_values(problem, disc, study) if values is None else list(values)
    if not values:
        raise ValueError("values: give at least one value")
    discs = study_discretizations(problem, disc, study, values)  # validates all first
    cols: dict[str, list[float]] = {k: [] for k in ("ndof", "wall_s", "J", "KI", "delta", "spread", "estimate")}
    for v, d in zip(values, discs):
        r = _solve(problem, d)
        cols["estimate"].append(estimate_error(problem, d, r)[0] if error_estimate else np.nan)
        cols["ndof"].append(r.ndof)
        cols["wall_s"].append(r.wall_s)
        cols["J"].append(r.J_over_Je)
        cols["KI"].append(r.KI_over_Ke)
        cols["delta"].append(np.nan if r.delta_tip_norm is None else r.delta_tip_norm)
        cols["spread"].append(r.J_spread)
        if progress is not None:
            progress({name: v, "ndof": r.ndof, "J_over_Je": r.J_over_Je, "wall_s": r.wall_s})
    return ConvergenceTable(study=study, parameter=name, values=np.asarray(values),
                            ndof=np.asarray(cols["ndof"], dtype=np.int64),
                            wall_s=np.asarray(cols["wall_s"], dtype=float),
                            J_over_Je=np.asarray(cols["J"], dtype=float),
                            KI_over_Ke=np.asarray(cols["KI"], dtype=float),
                            delta_tip_norm=np.asarray(cols["delta"], dtype=float),
                            J_spread=np.asarray(cols["spread"], dtype=float),
                            orders=np.asarray([d.order for d in discs], dtype=np.int64),
                            problem=problem, discretization=disc,
                            error_estimate=np.asarray(cols["estimate"], dtype=float))


ESTIMATE_SAFETY = 3.0
"""Factor of the error bar over the change to the richer discretisation (see
:func:`estimate_error`): the margin of J_error over the error it bounds when the richer solve's own
error is small against the change.  Chosen from the order study at Pe = 100, not-immersed faces,
p = 1 ... 8 of ``Discretization()`` against order 8 graded to 1e-7 with the wake layers
(benchmarks/estimate_coverage.py): J_error / |J*(p) - J*(converged)| = 2.5 ... 3.6 at p = 1 ... 8."""
ESTIMATE_EXTRA_ORDERS = 2
"""Orders of the richer discretisation above the estimated one.  One order is not enough: with
the wake layers and the extra tip levels order p + 1 is at low p no better than order p + 1 alone
(Pe = 100, not immersed: order 3 with them 1.1e-4 off, without 4.0e-5), so that at p = 2 the
change, 5.4e-5, times 3 misses the error, 1.66e-4; two orders more leave the richer solve's error
below a sixth of the change at every p of that study."""
ESTIMATE_EXTRA_LEVELS = 8
"""Extra geometric tip levels of the richer discretisation (0.3^8 ~ 6.6e-5 at the strip's
default tip_factor): the default tip grading leaves a floor of ~5e-7 - 1e-6 in J*/J_e at
Pe = 1 that one more order alone does not see (benchmarks/dofs_to_accuracy.py)."""


def richer_discretization(problem, discretization=None):
    """The discretisation of the error bar: :data:`ESTIMATE_EXTRA_ORDERS` orders more (at most 10; the
    3D sheet one order more, its dofs and memory growing like p^3),
    ``ESTIMATE_EXTRA_LEVELS`` more tip levels (at most 40) and, for the strip, the
    crack-face wake layers on where ``"auto"`` leaves them off (they exist only for
    l_ss < h)."""
    disc = _base_discretization(problem, discretization)
    model = model_of(problem)
    extra = ESTIMATE_EXTRA_ORDERS if model.estimate_orders is None else model.estimate_orders
    change = {"order": min(disc.order + extra, MAX_ORDER)}
    if model.richer is not None:
        change.update(load(model.richer)(problem, disc))
    return dataclasses.replace(disc, **change)


def richer_strip(problem, discretization) -> dict:
    """The strip's changes of :func:`richer_discretization` besides the order: its resolved tip
    levels + :data:`ESTIMATE_EXTRA_LEVELS` (at most 40), and the wake layers on where ``"auto"``."""
    levels = discretization.resolved_tip_levels(problem.smallest_length)
    change: dict = {"tip_levels": min(40, levels + ESTIMATE_EXTRA_LEVELS)}
    if discretization.wake == "auto":
        change["wake"] = "on"
    return change


def richer_tip(problem, discretization) -> dict:
    """The crack-tip model's changes of :func:`richer_discretization` besides the order: its tip
    levels + :data:`ESTIMATE_EXTRA_LEVELS` (at most 40)."""
    return {"tip_levels": min(40, discretization.tip_levels + ESTIMATE_EXTRA_LEVELS)}


def estimate_error(problem, discretization=None, result=None) -> tuple[float, object]:
    """The a-posteriori error bar of J*/J_e:
    ``J_error = 3 |J*(richer) - J*(p)| / J_e`` from one extra solve on the richer
    discretisation of :func:`richer_discretization` (order p + 2, 8 more geometric tip
    levels, the wake layers on).

    Under the exponential convergence in p the error of J*(p) is the change plus the
    (smaller) error of the richer solve, so the factor 3 (``ESTIMATE_SAFETY``) covers
    an error ratio up to 2/3 between the two; the extra tip levels put the
    tip-grading error in the bar too.  The crack-tip model with a cohesive zone extrapolates
    J* to an infinite disc (:func:`ngcrack.models.tip.solve_tip`); the error bar of that
    extrapolation (``diagnostics["radius_extrapolation"]["error"]``) is added.  Not in it:
    the truncation of the strip (``length``) or of the disc without a zone (``radius``, the
    dominant error of the crack-tip model without a zone: see the ``length`` study) and
    the core element size ``maxh``.

    ``result`` is the solve with ``discretization`` when the caller has it (else it is
    solved here).  Returns ``(J_error, other)``, ``other`` the
    :class:`~ngcrack.result.Result` of the extra solve.
    """
    disc = _base_discretization(problem, discretization)
    if result is None:
        result = _solve(problem, disc)
    other = _solve(problem, richer_discretization(problem, disc))
    bar = ESTIMATE_SAFETY * abs(other.J_over_Je - result.J_over_Je)
    extrapolation = (result.diagnostics or {}).get("radius_extrapolation")
    if extrapolation:  # the crack-tip model with a zone: the bar of its R -> infinity too
        bar += extrapolation["error"]
    return bar, other


def power_law_limit(x, values, exponents=None) -> tuple[float, float, float]:
    """The limit at x -> 0 of ``values`` = J0 + a x^p, fitted by least squares over the exponents p
    (default 0.1 ... 2 in steps of 0.01): (J0, p, rms residual) -- a regularisation's limit, the
    gel's notch radius r_n -> 0 say."""
    x, values = np.asarray(x, dtype=float), np.asarray(values, dtype=float)
    best = None
    for p in np.linspace(0.1, 2.0, 191) if exponents is None else exponents:
        A = np.column_stack([np.ones_like(x), x ** p])
        coef, *_ = np.linalg.lstsq(A, values, rcond=None)
        res = float(np.sum((A @ coef - values) ** 2))
        if best is None or res < best[0]:
            best = (res, float(p), float(coef[0]))
    assert best is not None
    return best[2], best[1], math.sqrt(best[0] / len(x))
