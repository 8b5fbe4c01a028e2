"""Tables of Lambda(Pe, nu) = J*/J_e without a cohesive zone, shipped with the package.

Section 6.3 of the paper: the intrinsic steady-state toughness observed in a pure-shear
strip is Gamma_ss = J_e Lambda(Pe, nu) (6.6), Lambda = J*/J_e of the strip without a
cohesive zone (Fig. 6 at nu = 0.2414).  ``ngcrack toughness`` and ``ngcrack predict``
read Lambda from the tables in ``ngcrack/io/data/lambda_<condition>.npz`` so that they answer
in a fraction of a second; this module loads and interpolates those tables
(:func:`ngcrack.studies.tables.generate` makes them: a sweep of the strip model).

Generate (about 10 min per condition on 2 cores)::

    OPENBLAS_NUM_THREADS=1 ngcrack tables --condition stress --store /tmp/lambda.h5

Each table holds ``Pe`` (log grid), ``nu`` and, per face case, ``J_over_Je`` of shape
(len(nu), len(Pe)) with the path-dependence spread ``J_spread`` and a JSON string
``meta`` (discretisation, grid, provenance).  Interpolation: not-a-knot cubic splines in log10 Pe,
then in nu, of 2 (1 - nu) Lambda, whose limits are quadratic in nu.  Outside the Pe range the
closed-form limits take over: the slow limit 1/(2(1-nu)) (C.3) below the grid and the
fast limit (6.2) above it; the table ends (1e-3, 1e7) already agree with them to
about 6e-5.  The accuracy is stated in :data:`ACCURACY` and checked by
``tests/test_toughness.py`` (an off-grid point against a direct solve).

With the cohesive zone (Section 5) Lambda = J*_tip/J_e and the tip opening
delta_f/(h eps_inf) = 2 g, g of the paper's (6.7), depend on (Pe, eps_inf, l_c/h, nu) (5.12): :class:`ZoneTable`
holds them per face case at nu = 0.2414 in plane stress (:data:`ZONE_GRIDS`), in
``ngcrack/io/data/lambda_zone_stress_<faces>.npz``, with the accuracy :data:`ZONE_ACCURACY`
from ``benchmarks/zone_table_accuracy.py``.  Generate::

    OPENBLAS_NUM_THREADS=1 ngcrack tables --zone immersed --store /tmp/zone.h5
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from functools import cache
from importlib import resources
from pathlib import Path

import numpy as np

from ..inputs.strip import CONDITIONS, FACES
from ..physics.limits import fast_limit, slow_limit
from ..validation import check_choice

__all__ = ["SheetFraction", "sheet_fraction", "SHEET_MAP_NAME", "SHEET_SCALE_NAME", "LambdaTable", "lambda_table",
           "Lambda", "ACCURACY", "PE_GRID", "NU_GRID",
           "ZoneTable", "zone_table", "zone_table_name", "ZONE_GRIDS", "ZONE_ACCURACY",
           "ZONE_POISSON_RATIO", "ZONE_STRAIN", "ZONE_AXES", "source_data_dir"]

PE_GRID = "1e-3:1e7:4"
"""Pe of the tables: 1e-3 to 1e7, 4 points per decade (41 values)."""
NU_GRID = (0.0, 0.1, 0.2414, 0.35, 0.45)
"""Poisson ratios of the tables (five: each takes about 6 minutes of a shared 2-core machine
per condition; cubic interpolation in nu needs at least four)."""

ACCURACY = {"stress": 2e-4, "strain": 2e-4}
"""Stated relative accuracy of the interpolated Lambda inside the tables, per condition.

From ``benchmarks/lambda_table_accuracy.py``: against direct solves at off-grid points, both
face cases.  Plane stress: 160 points (the midpoints in log Pe of all intervals at
nu = 0.2414 and of every fourth at nu = 0.05, 0.2, 0.3, 0.4): largest error 1.2e-4
(immersed, nu = 0.05, Pe = 2.4, where Lambda rises fastest), median 1e-6.  Plane strain
(``--quick``, 80 points: every second midpoint at nu = 0.2414, every fourth at 0.05, 0.3):
largest 1.2e-4 (immersed, nu = 0.2414, Pe = 4.2, at the peak of Lambda), median 2e-6.
The solves themselves agree with converged values to about 1e-5 (J* path dependence at
most 3.4e-6 in plane stress, 5.2e-6 in plane strain)."""

DATA_PACKAGE = "ngcrack.io.data"


class LambdaTable:
    """One condition's table: ``Lambda(faces, peclet, poisson_ratio)`` interpolated."""

    def __init__(self, peclet, poisson_ratio, values: dict, *, condition: str, meta: dict | None = None,
                 spread: dict | None = None):
        from scipy.interpolate import CubicSpline

        self.condition = condition
        self.peclet = np.asarray(peclet, dtype=float)
        self.poisson_ratio = np.asarray(poisson_ratio, dtype=float)
        self.values = {k: np.asarray(v, dtype=float) for k, v in values.items()}
        self.spread = spread or {}
        self.meta = meta or {}
        # interpolated: Lambda / slow limit = 2 (1 - nu) Lambda, which is 1 for Pe -> 0 and
        # 4 (1 + nu)(1 - nu)/3 (plane stress) or 1 (plane strain) for Pe -> inf: polynomials of
        # degree <= 2 in nu that a cubic reproduces exactly (Lambda itself is not: interpolating
        # it directly left 3.2e-4 at nu = 0.4, Pe = 2.4e-3).  A not-a-knot cubic spline in
        # log10 Pe per nu row, then one across nu at the query Pe.
        scale = 2.0 * (1.0 - self.poisson_ratio)[:, None]
        logpe = np.log10(self.peclet)
        self._rows = {faces: CubicSpline(logpe, v * scale, axis=1) for faces, v in self.values.items()}

    def _interpolate(self, faces, logpe, nu):
        from scipy.interpolate import CubicSpline

        rows = self._rows[faces](logpe)  # (len(nu grid), len(logpe))
        if len(self.poisson_ratio) == 1:
            return rows[0] / (2.0 * (1.0 - nu))
        return CubicSpline(self.poisson_ratio, rows, axis=0)(nu) / (2.0 * (1.0 - nu))

    @property
    def pe_range(self) -> tuple[float, float]:
        return float(self.peclet[0]), float(self.peclet[-1])

    @property
    def nu_range(self) -> tuple[float, float]:
        return float(self.poisson_ratio[0]), float(self.poisson_ratio[-1])

    def covers(self, peclet, poisson_ratio) -> bool:
        """Whether ``poisson_ratio`` lies inside the table (any Pe is covered: beyond the
        Pe grid the closed-form limits hold)."""
        lo, hi = self.nu_range
        return lo <= poisson_ratio <= hi

    def __call__(self, faces: str, peclet, poisson_ratio: float) -> np.ndarray:
        """Lambda = J*/J_e at ``peclet`` (scalar or array) and ``poisson_ratio``."""
        check_choice("faces", faces, tuple(self.values))
        pe = np.atleast_1d(np.asarray(peclet, dtype=float))
        if np.any(~np.isfinite(pe)) or np.any(pe <= 0):
            raise ValueError(f"peclet must be finite and > 0, got {peclet!r}")
        if not self.covers(1.0, poisson_ratio):
            raise ValueError(f"poisson_ratio = {poisson_ratio!r} is outside the table's range "
                             f"[{self.nu_range[0]:g}, {self.nu_range[1]:g}]")
        lo, hi = self.pe_range
        out = np.empty_like(pe)
        inside = (pe >= lo) & (pe <= hi)
        if inside.any():
            out[inside] = self._interpolate(faces, np.log10(pe[inside]), poisson_ratio)
        out[pe < lo] = slow_limit(poisson_ratio, self.condition)
        out[pe > hi] = fast_limit(poisson_ratio, self.condition)
        return out if np.ndim(peclet) else out[:1].reshape(())

    def save(self, path) -> Path:
        arrays = {"Pe": self.peclet, "nu": self.poisson_ratio,
                  "meta": np.array(json.dumps({"condition": self.condition, **self.meta}))}
        for faces, v in self.values.items():
            arrays[f"J_over_Je_{faces.replace('-', '_')}"] = v
            if faces in self.spread:
                arrays[f"J_spread_{faces.replace('-', '_')}"] = self.spread[faces]
        return _save_npz(path, arrays)

    @classmethod
    def load(cls, source) -> LambdaTable:
        with np.load(source, allow_pickle=False) as data:
            meta = json.loads(str(data["meta"]))
            values, spread = {}, {}
            for faces in FACES:
                key = faces.replace("-", "_")
                if f"J_over_Je_{key}" in data:
                    values[faces] = data[f"J_over_Je_{key}"]
                    if f"J_spread_{key}" in data:
                        spread[faces] = data[f"J_spread_{key}"]
            condition = meta.pop("condition")
            return cls(data["Pe"], data["nu"], values, condition=condition, meta=meta, spread=spread)


def _save_npz(path, arrays: dict) -> Path:
    """Write ``arrays`` to ``path`` (.npz, compressed) through a temporary file, so a table
    being written is never half there."""
    from .results import check_folder

    path = Path(path)
    check_folder(path)  # the folder of a file a user names must exist, as for every writer
    tmp = path.with_suffix(".tmp.npz")
    np.savez_compressed(tmp, **arrays)
    tmp.replace(path)
    return path


@cache
def lambda_table(condition: str = "stress") -> LambdaTable:
    """The shipped table of ``condition``; ``FileNotFoundError`` when none ships."""
    check_choice("condition", condition, CONDITIONS)
    return _load_shipped(f"lambda_{condition}.npz", LambdaTable.load,
                         what=f"Lambda table for plane {condition}", options=f"--condition {condition}")


def _load_shipped(name: str, load, *, what: str, options: str):
    """Load the data file ``name`` of ngcrack.io.data with ``load``; ``FileNotFoundError``
    saying how to generate it when it does not ship."""
    ref = resources.files(DATA_PACKAGE).joinpath(name)
    if not ref.is_file():
        raise FileNotFoundError(f"no {what} ships with this ngcrack ({name}); generate it with "
                                f"ngcrack tables {options}")
    with resources.as_file(ref) as path:
        return load(path)


def Lambda(peclet, poisson_ratio: float = 0.2414, *, faces: str = "immersed",
           condition: str = "stress"):
    """Lambda(Pe, nu) = J*/J_e without a cohesive zone, from the shipped table (6.6)."""
    return lambda_table(condition)(faces, peclet, poisson_ratio)


# -- with the cohesive zone ---------------------------------------------------------------
ZONE_POISSON_RATIO = 0.2414
"""The Poisson ratio of the zone tables (the paper's; other values are solved directly)."""

ZONE_GRIDS = {
    "immersed": {"Pe": "1e2:1e7:2", "lc": "1e-6:1e-2:2", "strain": "1e-4:1e-1:2"},
    "not-immersed": {"Pe": "1e2:1e7:4", "lc": "1e-6:1e-2:4"},
}
"""Grids of the zone tables (log ranges, points per decade), per face case.  The immersed
faces carry the solvent-permeable zone, nonlinear, so Lambda depends on eps_inf (5.12);
the not-immersed faces the impermeable, linear zone, where Lambda and delta_f/(h eps_inf)
do not depend on eps_inf (solved at eps_inf = 1e-3, the table holds for every strain)."""

ZONE_STRAIN = 1e-3
"""The applied strain of the linear (impermeable) zone table's solves."""

ZONE_ACCURACY = {"immersed": 5e-3, "not-immersed": 5e-5}
"""Stated relative accuracy of the interpolated zone tables (Lambda and the tip opening g of
(6.7); relative errors of g and of delta_f/(h eps_inf) = 2 g are the same),
per face case.

From ``benchmarks/zone_table_accuracy.py`` (``benchmarks/results/zone_table_<faces>.csv``):
against direct solves at the centres of every 16th (immersed) / 8th (not immersed) table
cell and the midpoints of the same cells' edges along each axis alone, 120 points each.
Immersed (permeable zone, 2 points per decade in Pe, l_c/h and eps_inf): Lambda largest
3.0e-3, median 1.0e-4; g largest 1.5e-3, median 5e-5; the largest errors at
l_c/l_ss = 0.1-10, where Lambda turns from the no-zone value to its fall (Fig. 10a); a
quintic spline gave 2.5e-3.  Not immersed (impermeable zone, 4 points per decade): Lambda
largest 2.8e-5, median 1e-6; g 1.4e-5.  The solves themselves: J* path dependence at most
3.7e-4 (immersed, at l_c/l_ss >= 1e3, where the order-5 J*_tip moves by ~1e-2 with the
order, see the README) and 3.5e-7 (not immersed)."""

ZONE_SLOPE_ACCURACY = {"immersed": 5e-3, "not-immersed": 5e-5}
"""Absolute accuracy of d ln Lambda/d ln Pe from the zone tables (central difference over
+-0.1 in ln Pe, as :func:`ngcrack.studies.toughness.predict` takes it), checked against direct
solves by ``benchmarks/zone_table_accuracy.py``; below it ``predict`` calls a state neutral."""

ZONE_METHOD = "cubic"
"""The spline degree of the zone tables' interpolation (``"cubic"`` or ``"quintic"``; chosen
by ``benchmarks/zone_table_accuracy.py``, which measures both)."""

ZONE_AXES = ("Pe", "lc", "strain")
"""The axes of a zone table, in the order of its arrays (the linear zone has no strain)."""


class ZoneTable:
    """Lambda = J*_tip/J_e and the tip opening delta_f/(h eps_inf) = 2 g (g of (6.7)) with the
    paper's cohesive zone, at one Poisson ratio and face case, interpolated over (Pe, l_c/h[,
    eps_inf]).  The opening is stored and returned in the ``delta_tip_norm`` normalisation
    (the data files' key ``delta_tip_norm``), not as g.

    Interpolation: a tensor-product cubic spline (not-a-knot, scipy's
    ``RegularGridInterpolator(method="cubic")``, fitted by a direct sparse solve) of ln Lambda
    and ln delta_tip_norm in log10 of every axis;
    Lambda falls by two decades across l_c/l_ss = (l_c/h) Pe ~ 1, which the logarithm keeps
    smooth.  :meth:`covers` says where the table holds; outside it the strip is solved.
    """

    def __init__(self, axes: dict, values: dict, *, faces: str, condition: str, poisson_ratio: float,
                 meta: dict | None = None, method: str | None = None):
        from scipy.interpolate import RegularGridInterpolator
        from scipy.sparse.linalg import spsolve

        check_choice("faces", faces, FACES)
        self.faces, self.condition, self.poisson_ratio = faces, condition, float(poisson_ratio)
        self.axes = {name: np.asarray(axes[name], dtype=float) for name in ZONE_AXES if name in axes}
        self.values = {k: np.asarray(v, dtype=float) for k, v in values.items()}
        self.meta = meta or {}
        self.method = method or ZONE_METHOD
        check_choice("method", self.method, ("cubic", "quintic"))
        shape = tuple(len(a) for a in self.axes.values())
        for name in ("J_over_Je", "delta_tip_norm"):
            v = self.values[name]
            if v.shape != shape or not np.all(np.isfinite(v)) or np.any(v <= 0):
                raise ValueError(f"zone table {name}: expected finite positive values of shape {shape}")
        coords = tuple(np.log10(a) for a in self.axes.values())
        # spsolve: the default iterative solver fits the spline only to about 1e-6
        self._interp = {name: RegularGridInterpolator(coords, np.log(self.values[name]), method=self.method,
                                                      solver=spsolve)
                        for name in ("J_over_Je", "delta_tip_norm")}

    @property
    def linear(self) -> bool:
        """Whether the zone is linear (no strain axis: the impermeable zone)."""
        return "strain" not in self.axes

    def range(self, name: str) -> tuple[float, float]:
        a = self.axes[name]
        return float(a[0]), float(a[-1])

    def covers(self, peclet, strain, lc_over_h, poisson_ratio) -> bool:
        """Whether (Pe, eps_inf, l_c/h, nu) lies inside the table."""
        if abs(poisson_ratio - self.poisson_ratio) > 1e-9:
            return False
        given = {"Pe": peclet, "lc": lc_over_h, "strain": strain}
        for name in self.axes:
            lo, hi = self.range(name)
            if not lo * (1 - 1e-12) <= given[name] <= hi * (1 + 1e-12):
                return False
        return True

    def _point(self, peclet, strain, lc_over_h):
        given = {"Pe": peclet, "lc": lc_over_h, "strain": strain}
        pts = []
        for name in self.axes:
            lo, hi = self.range(name)
            pts.append(np.clip(np.log10(given[name]), np.log10(lo), np.log10(hi)))
        return np.array(pts)

    def __call__(self, peclet, strain, lc_over_h) -> tuple[float, float]:
        """``(Lambda, delta_f/(h eps_inf))`` at one point inside the table (``ValueError``
        outside); the paper's g (6.7) is half the second."""
        if not self.covers(peclet, strain, lc_over_h, self.poisson_ratio):
            raise ValueError(f"(Pe = {peclet:g}, eps_inf = {strain:g}, l_c/h = {lc_over_h:g}) is outside "
                             f"the {self.faces} zone table ({self.describe()})")
        x = self._point(peclet, strain, lc_over_h)
        return (float(np.exp(self._interp["J_over_Je"](x)[0])),
                float(np.exp(self._interp["delta_tip_norm"](x)[0])))

    def opening_range(self, peclet, strain) -> tuple[float, float]:
        """delta_f/(h eps_inf) (= 2 g) at the table's smallest and largest l_c/h."""
        lo, hi = self.range("lc")
        return self(peclet, strain, lo)[1], self(peclet, strain, hi)[1]

    def cohesive_length(self, peclet, strain, opening_norm) -> float | None:
        """The l_c/h whose delta_f/(h eps_inf) (= 2 g, (6.7)) is ``opening_norm``, inverted on
        the table (the opening grows with l_c, Fig. 14); ``None`` when it lies outside the
        table's l_c/h."""
        from scipy.optimize import brentq

        lowest, highest = self.opening_range(peclet, strain)
        if not lowest <= opening_norm <= highest:
            return None
        lo, hi = (np.log10(v) for v in self.range("lc"))
        target = np.log(opening_norm)
        f = lambda y: np.log(self(peclet, strain, 10.0 ** y)[1]) - target  # noqa: E731
        if f(lo) == 0.0:
            return 10.0 ** lo
        return float(10.0 ** brentq(f, lo, hi, xtol=1e-12, rtol=1e-12))

    def describe(self) -> str:
        parts = [f"{name} in [{lo:g}, {hi:g}]" for name, (lo, hi) in
                 ((n, self.range(n)) for n in self.axes)]
        return ", ".join(parts) + f", nu = {self.poisson_ratio:g}"

    def save(self, path) -> Path:
        arrays = {f"axis_{name}": a for name, a in self.axes.items()}
        arrays.update(self.values)
        arrays["meta"] = np.array(json.dumps({"faces": self.faces, "condition": self.condition,
                                              "poisson_ratio": self.poisson_ratio, **self.meta}))
        return _save_npz(path, arrays)

    def with_method(self, method: str) -> ZoneTable:
        """The same table interpolated with another spline degree."""
        return ZoneTable(self.axes, self.values, faces=self.faces, condition=self.condition,
                         poisson_ratio=self.poisson_ratio, meta=self.meta, method=method)

    @classmethod
    def load(cls, source) -> ZoneTable:
        with np.load(source, allow_pickle=False) as data:
            meta = json.loads(str(data["meta"]))
            axes = {name: data[f"axis_{name}"] for name in ZONE_AXES if f"axis_{name}" in data}
            values = {k: data[k] for k in ("J_over_Je", "delta_tip_norm", "J_spread") if k in data}
        faces, condition, nu = meta.pop("faces"), meta.pop("condition"), meta.pop("poisson_ratio")
        return cls(axes, values, faces=faces, condition=condition, poisson_ratio=nu, meta=meta)


def zone_table_name(faces: str, condition: str = "stress") -> str:
    return f"lambda_zone_{condition}_{faces.replace('-', '_')}.npz"


@cache
def zone_table(faces: str = "immersed", condition: str = "stress") -> ZoneTable:
    """The shipped zone table of ``faces`` and ``condition``; ``FileNotFoundError`` when none
    ships (plane strain: none does; those rows are solved directly)."""
    check_choice("faces", faces, FACES)
    check_choice("condition", condition, CONDITIONS)
    return _load_shipped(zone_table_name(faces, condition), ZoneTable.load,
                         what=f"zone table for {faces} faces in plane {condition}",
                         options=f"--zone {faces} --condition {condition}")


SHEET_MAP_NAME = "sheet_map.csv"
"""The 3D sheet's map in ngcrack.io.data, written by benchmarks/sheet_map.py (its rows: faces,
thickness, Pe, t_over_lss, f_mean, ...; :func:`ngcrack.studies.figures.sheet_rows`)."""
SHEET_SCALE_NAME = "sheet_scale.csv"
"""The map's far end in ngcrack.io.data, t/l_ss = 1e3 ... 1e4 at t/h = 1 and 0.1, written by
benchmarks/sheet_scale.py (the sheet's core lever: rows faces, thickness, Pe, t_over_lss,
f_mean, ...); :func:`sheet_fraction` reads it with the map."""


@dataclass(frozen=True)
class SheetFraction:
    """The fraction f of the way from the plane-stress to the plane-strain strip that the
    3D sheet's thickness-mean J* goes, as a function of t/l_ss and t/h (``benchmarks/sheet_map.py``,
    nu = 0.2414).

    ``f(faces, t_over_lss, thickness)`` interpolates each computed thickness's curve linearly in
    log10(t/l_ss), then between the thicknesses linearly in log10(t/h) (clamped to the computed
    t/h); the error bar is half the difference between the two thicknesses bracketing t/h, or,
    where one thickness alone reaches this t/l_ss, its difference to the pooled fit below and to 1 (f
    depends on t/h as well as on t/l_ss: at t/l_ss = 10 the map has f = 0.27 at t/h = 0.01 and 0.44
    at t/h = 1).  Below a curve's smallest t/l_ss, f goes linearly to 0 (plane stress).  Beyond the
    largest t/l_ss of the curves that reach :attr:`HOLD_FROM` (the map's computed far end,
    :data:`SHEET_SCALE_NAME`), f is held at their values there, with the bar the larger of |f - 1|
    (as t/l_ss grows the sheet and the plane-strain strip tend to the same fast limit, so f -> 1),
    the curve's change over its last computed decade and half the spread between the thicknesses
    (and every bar at least the discretisation bar of the computed points near this t/l_ss,
    :meth:`point_error`: a point's own ``f_error``, or for a point of the default in-plane mesh its
    in-plane error at its Pe over J_ps - J_pe, which grows with Pe: :func:`_inplane_f_error`):
    1 - f follows no power law there (it changes sign; docs/guide/sheet.md, "The large-t/l_ss
    law").  Only where no curve reaches this t/l_ss (a map without its far end), 1 - f follows the
    power law A (t/l_ss)^b fitted (least squares in log-log) to the points at t/l_ss >=
    :attr:`FIT_FROM` with f < 1, its bar from f at the map's largest t/l_ss to 1, and at least
    (1 - f) (e^r - 1), r the largest residual of the fit in log(1 - f).
    Returns ``(f, error, source)``, source ``"map"``, ``"map, toward plane stress"``, ``"map,
    held beyond its largest t/l_ss"`` or ``"map, extrapolated as 1 - f = A (t/l_ss)^b"``.
    """

    rows: tuple
    errors: tuple = ()
    """((faces, t/h, t/l_ss, f_error), ...): the discretisation bars a map gives its points
    (``f_error``; the far end's, from its in-plane refinement), which the bar of an interpolated
    f includes."""
    FIT_FROM = 1000.0
    HOLD_FROM = 5000.0
    poisson_ratio = 0.2414

    @classmethod
    def load(cls, path, *more) -> SheetFraction:
        """The rows of the map ``path`` and of the further maps ``more`` (the same columns; a row
        whose ``status`` is not ``ok``, or without ``f_mean``, is left out; a later map's row
        replaces an earlier one's at the same faces, t/h and t/l_ss)."""
        import csv

        rows: dict[tuple[str, float, float], float] = {}
        errors: dict[tuple[str, float, float], float] = {}
        for source in (path, *more):
            with open(source, newline="") as fh:
                for r in csv.DictReader(fh):
                    if r.get("status", "ok") == "ok" and r["f_mean"] not in ("", "nan"):
                        key = (r["faces"], float(r["thickness"]), float(r["t_over_lss"]))
                        rows[key] = float(r["f_mean"])
                        errors[key] = float(r.get("f_error") or 0.0) or _inplane_f_error(r)
        return cls(rows=tuple((*key, f) for key, f in rows.items()),
                   errors=tuple((*key, e) for key, e in errors.items() if e > 0))

    def point_error(self, faces: str, t_over_lss: float) -> float:
        """The largest discretisation bar of the points of ``faces`` whose t/l_ss lies within a
        factor 3 of ``t_over_lss`` or below it beyond the largest computed one (0 without any)."""
        xs = [x for fc, _, x, _ in self.errors if fc == faces]
        if not xs:
            return 0.0
        x = min(float(t_over_lss), max(xs))
        return max([e for fc, _, xe, e in self.errors if fc == faces and x / 3 <= xe <= 3 * x], default=0.0)

    def curves(self, faces: str) -> dict[float, tuple[np.ndarray, np.ndarray]]:
        """{t/h: (t/l_ss ascending, f)} of the computed points of ``faces``."""
        out: dict[float, list] = {}
        for fc, t, x, f in self.rows:
            if fc == faces and math.isfinite(f):
                out.setdefault(t, []).append((x, f))
        return {t: (np.array([p[0] for p in sorted(v)]), np.array([p[1] for p in sorted(v)]))
                for t, v in sorted(out.items())}

    def rows_of(self, faces: str) -> list[tuple[float, float]]:
        """(t/l_ss, f) of the computed points of ``faces``."""
        return [(x, f) for fc, _, x, f in self.rows if fc == faces and math.isfinite(f)]

    def fit(self, faces: str) -> tuple[float, float, float]:
        """(A, b, r) of 1 - f = A (t/l_ss)^b over the points at t/l_ss >= FIT_FROM, r the largest
        residual in log(1 - f)."""
        pts = [(x, f) for fc, _, x, f in self.rows if fc == faces and x >= self.FIT_FROM and f < 1]
        if len({p[0] for p in pts}) < 2:
            raise ValueError(f"the sheet map has fewer than two values of t/l_ss >= {self.FIT_FROM:g} for "
                             f"{faces} faces: no extrapolation")
        lx = np.log([p[0] for p in pts])
        ly = np.log([1 - p[1] for p in pts])
        b, logA = np.polyfit(lx, ly, 1)
        r = float(np.abs(ly - (logA + b * lx)).max())
        return float(np.exp(logA)), float(b), r

    def __call__(self, faces: str, t_over_lss: float, thickness: float) -> tuple[float, float, str]:
        check_choice("faces", faces, FACES)
        curves = self.curves(faces)
        if not curves:
            raise ValueError(f"the sheet map has no points for {faces} faces")
        x = float(t_over_lss)
        values, sources, held = [], set(), []
        for xs, fs in curves.values():
            if x <= xs[0]:
                values.append(fs[0] * x / xs[0])
                sources.add("map, toward plane stress")
            elif x <= xs[-1]:
                values.append(float(np.interp(np.log10(x), np.log10(xs), fs)))
                sources.add("map")
            elif xs[-1] >= self.HOLD_FROM:  # a computed far end: f held there, 1 within the bar
                values.append(float(fs[-1]))
                decade = float(np.interp(np.log10(xs[-1]) - 1, np.log10(xs), fs))
                held.append(float(max(abs(fs[-1] - 1), abs(fs[-1] - decade))))
                sources.add("map, held beyond its largest t/l_ss")
            else:
                values.append(math.nan)
        ts = np.array(list(curves))
        known = np.isfinite(values)
        if not known.any() or (thickness > ts[known].max() and not known[-1]):
            A, b, r = self.fit(faces)
            f = 1 - A * x ** b
            # f grows with t/l_ss over the map toward 1: beyond it, f lies between its value at the
            # largest computed t/l_ss and 1, whatever the fit says -- the bar covers that range
            last = max(self.rows_of(faces), key=lambda row: row[0])[1]
            error = max(1 - f, f - last, (1 - f) * math.expm1(r))
            return f, error, "map, extrapolated as 1 - f = A (t/l_ss)^b"
        lt, vs = np.log10(ts[known]), np.array(values)[known]
        f = float(np.interp(math.log10(thickness), lt, vs))
        if held:
            error = float(max(held + ([0.5 * float(np.ptp(vs))] if len(vs) > 1 else [])))
            return f, max(error, self.point_error(faces, x)), "map, held beyond its largest t/l_ss"
        if len(lt) > 1:
            k = int(np.clip(np.searchsorted(lt, math.log10(thickness)), 1, len(lt) - 1))
            error = 0.5 * abs(float(vs[k] - vs[k - 1]))
        else:  # one computed thickness reaches this t/l_ss: the pooled fit is the other estimate
            try:
                A, b, _ = self.fit(faces)
                error = max(1 - f, abs(f - (1 - A * x ** b)))
            except ValueError:
                error = abs(f)
        return f, max(error, self.point_error(faces, x)), "map" if "map" in sources else sources.pop()


def _inplane_f_error(row: dict) -> float:
    """The bar in f of a map point solved on the sheet's default in-plane mesh (a row without its own
    ``f_error``): the in-plane error of that mesh at the point's Pe (the 2D proxies,
    :func:`ngcrack.models.sheet_choice.inplane_error`) over J_ps - J_pe; 0 without the columns."""
    try:
        pe, gap = float(row["Pe"]), float(row["J_plane_stress"]) - float(row["J_plane_strain"])
    except (KeyError, TypeError, ValueError):
        return 0.0
    if not (math.isfinite(pe) and gap > 0):
        return 0.0
    from ..models.sheet_choice import inplane_error

    return inplane_error("sheet default", pe) / gap


@cache
def sheet_fraction() -> SheetFraction:
    """The shipped sheet map (:class:`SheetFraction`) with its far end (:data:`SHEET_SCALE_NAME`,
    where it ships); ``FileNotFoundError`` when no map ships."""
    ref = resources.files(DATA_PACKAGE).joinpath(SHEET_MAP_NAME)
    if not ref.is_file():
        raise FileNotFoundError(f"no sheet map ships with this ngcrack ({SHEET_MAP_NAME}); generate it "
                                "with python benchmarks/sheet_map.py")
    far = resources.files(DATA_PACKAGE).joinpath(SHEET_SCALE_NAME)
    with resources.as_file(ref) as path:
        if not far.is_file():
            return SheetFraction.load(path)
        with resources.as_file(far) as far_path:
            return SheetFraction.load(path, far_path)


def source_data_dir() -> Path:
    """The folder ``ngcrack/io/data`` of this source tree, where ``ngcrack tables`` writes a
    regenerated table by default (an editable install ships it as is)."""
    return Path(__file__).resolve().parent / "data"
