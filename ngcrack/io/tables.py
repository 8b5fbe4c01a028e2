"""Tables of Lambda(Pe, nu) = J*/J_e without a cohesive zone, shipped with the package.

Section 6.3 of the paper: the intrinsic steady-state toughness measured in a pure-shear
strip is Gamma_ss = J_e Lambda(Pe, nu) (6.6), Lambda = J*/J_e of the strip without a
cohesive zone (Fig. 6 at nu = 0.2414).  ``ngcrack toughness`` and ``ngcrack predict``
read Lambda from the tables in ``ngcrack/data/lambda_<condition>.npz`` so that they answer
in a fraction of a second; this module makes those tables (a sweep of the strip model)
and interpolates them.

Generate (about 10 min per condition on 2 cores)::

    OPENBLAS_NUM_THREADS=1 ngcrack tables --condition stress --store /tmp/lambda.h5

Each table holds ``Pe`` (log grid), ``nu`` and, per face case, ``J_over_Je`` of shape
(len(nu), len(Pe)) with the path-dependence spread ``J_spread`` and a JSON string
``meta`` (discretisation, grid, provenance).  Interpolation: not-a-knot cubic splines in log10 Pe,
then in nu, of 2 (1 - nu) Lambda, whose limits are quadratic in nu.  Outside the Pe range the
closed-form limits take over: the slow limit 1/(2(1-nu)) (C.3) below the grid and the
fast limit (6.2) above it; the table ends (1e-3, 1e7) already agree with them to
about 6e-5.  The measured accuracy is stated in :data:`ACCURACY` and checked by
``tests/test_toughness.py`` (an off-grid point against a direct solve).

With the cohesive zone (Section 5) Lambda = J*_tip/J_e and the tip opening
delta_f/(h eps_inf) = 2 g, g of the paper's (6.7), depend on (Pe, eps_inf, l_c/h, nu) (5.12): :class:`ZoneTable`
holds them per face case at nu = 0.2414 in plane stress (:data:`ZONE_GRIDS`), in
``ngcrack/data/lambda_zone_stress_<faces>.npz``, with the accuracy :data:`ZONE_ACCURACY`
measured by ``benchmarks/zone_table.py``.  Generate::

    OPENBLAS_NUM_THREADS=1 ngcrack tables --zone immersed --store /tmp/zone.h5
"""

from __future__ import annotations

import argparse
import json
import sys
from functools import lru_cache
from importlib import resources
from pathlib import Path

import numpy as np

from ..physics.limits import fast_limit, slow_limit
from ..problems import CONDITIONS, FACES, check_choice

__all__ = ["LambdaTable", "lambda_table", "Lambda", "generate", "ACCURACY", "PE_GRID", "NU_GRID",
           "ZoneTable", "zone_table", "generate_zone", "ZONE_GRIDS", "ZONE_ACCURACY",
           "ZONE_POISSON_RATIO"]

PE_GRID = "1e-3:1e7:4"
"""Pe of the tables: 1e-3 to 1e7, 4 points per decade (41 values)."""
NU_GRID = (0.0, 0.1, 0.2414, 0.35, 0.45)
"""Poisson ratios of the tables (five: each takes about 6 minutes of a shared 2-core machine
per condition; cubic interpolation in nu needs at least four)."""

ACCURACY = {"stress": 2e-4, "strain": 2e-4}
"""Stated relative accuracy of the interpolated Lambda inside the tables, per condition.

Measured (``benchmarks/lambda_table.py``) against direct solves at off-grid points, both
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
    def load(cls, source) -> "LambdaTable":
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
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp.npz")
    np.savez_compressed(tmp, **arrays)
    tmp.replace(path)
    return path


@lru_cache(maxsize=None)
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


def generate(*, condition: str, store, pe=PE_GRID, nu=NU_GRID, workers: int = 2,
             discretization=None, progress=None) -> LambdaTable:
    """Sweep the strip over ``pe`` x ``nu`` x both face cases into ``store`` and return the
    table (resumable: the store keeps finished points).  ``workers=None`` solves nothing and
    builds the table from the points the store holds (all of ``pe`` x ``nu`` must be there)."""
    from ..version import __version__
    from ..discretization import Discretization
    from .provenance import provenance
    from ..studies.grid import grid, parse_values
    from ..studies.sweep import sweep

    disc = discretization or Discretization()
    pes = parse_values(pe, name="Pe") if isinstance(pe, str) else [float(v) for v in pe]
    nus = [float(v) for v in nu]
    rows = {}
    # the paper's nu first, then the ends of the range: an interrupted generation leaves the
    # most useful points in the store
    if workers is not None:  # workers=None: build from what the store holds, solve nothing
        for n in sorted(nus, key=lambda v: (v != 0.2414, -abs(v - 0.2414))):
            points = grid(faces="both", condition=condition, nu=[n], Pe=pes)
            sweep(points, store=store, discretization=disc, workers=workers, progress=progress)
    from ..studies.sweep import load_sweep

    for r in load_sweep(store):
        if r["status"] == "ok" and r["condition"] == condition and r.get("lc") is None \
                and r["order"] == disc.order:
            rows[(r["faces"], r["nu"], r["Pe"])] = r
    values, spread = {}, {}
    for faces in FACES:
        v = np.full((len(nus), len(pes)), np.nan)
        s = np.full_like(v, np.nan)
        for i, n in enumerate(nus):
            for j, p in enumerate(pes):
                row = rows.get((faces, n, p))
                if row is not None:
                    v[i, j], s[i, j] = row["J_over_Je"], row["J_spread"]
        if np.isnan(v).any():
            raise RuntimeError(f"{int(np.isnan(v).sum())} points of the {faces} table failed or are "
                               f"missing; run again to retry them")
        values[faces], spread[faces] = v, s
    meta = {"discretization": disc.to_dict(), "pe_grid": pe if isinstance(pe, str) else pes,
            "ngcrack_version": __version__, "provenance": provenance(),
            "max_J_spread": float(max(np.nanmax(s) for s in spread.values()))}
    return LambdaTable(pes, nus, values, condition=condition, meta=meta, spread=spread)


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

Measured (``benchmarks/zone_table.py``, ``benchmarks/results/zone_table_<faces>.csv``)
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
+-0.1 in ln Pe, as :func:`ngcrack.studies.toughness.predict` takes it), measured against direct
solves by ``benchmarks/zone_table.py``; below it ``predict`` calls a state neutral."""

ZONE_METHOD = "cubic"
"""The spline degree of the zone tables' interpolation (``"cubic"`` or ``"quintic"``; chosen
by ``benchmarks/zone_table.py``, which measures both)."""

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

    def with_method(self, method: str) -> "ZoneTable":
        """The same table interpolated with another spline degree."""
        return ZoneTable(self.axes, self.values, faces=self.faces, condition=self.condition,
                         poisson_ratio=self.poisson_ratio, meta=self.meta, method=method)

    @classmethod
    def load(cls, source) -> "ZoneTable":
        with np.load(source, allow_pickle=False) as data:
            meta = json.loads(str(data["meta"]))
            axes = {name: data[f"axis_{name}"] for name in ZONE_AXES if f"axis_{name}" in data}
            values = {k: data[k] for k in ("J_over_Je", "delta_tip_norm", "J_spread") if k in data}
        faces, condition, nu = meta.pop("faces"), meta.pop("condition"), meta.pop("poisson_ratio")
        return cls(axes, values, faces=faces, condition=condition, poisson_ratio=nu, meta=meta)


def zone_table_name(faces: str, condition: str = "stress") -> str:
    return f"lambda_zone_{condition}_{faces.replace('-', '_')}.npz"


@lru_cache(maxsize=None)
def zone_table(faces: str = "immersed", condition: str = "stress") -> ZoneTable:
    """The shipped zone table of ``faces`` and ``condition``; ``FileNotFoundError`` when none
    ships (plane strain: none does; those rows are solved directly)."""
    check_choice("faces", faces, FACES)
    check_choice("condition", condition, CONDITIONS)
    return _load_shipped(zone_table_name(faces, condition), ZoneTable.load,
                         what=f"zone table for {faces} faces in plane {condition}",
                         options=f"--zone {faces} --condition {condition}")


def generate_zone(*, faces: str, condition: str = "stress", store, grid_spec: dict | None = None,
                  poisson_ratio: float = ZONE_POISSON_RATIO, workers: int | None = 2,
                  discretization=None, progress=None) -> ZoneTable:
    """Sweep the strip with the default cohesive zone of ``faces`` over ``grid_spec``
    (default :data:`ZONE_GRIDS`) into ``store`` and return the zone table (resumable;
    ``workers=None`` solves nothing and builds the table from the store)."""
    from ..version import __version__
    from ..discretization import Discretization
    from .provenance import provenance
    from ..studies.grid import grid, parse_values
    from ..studies.sweep import load_sweep, sweep

    check_choice("faces", faces, FACES)
    spec = dict(grid_spec or ZONE_GRIDS[faces])
    disc = discretization or Discretization()
    axes = {name: parse_values(spec[name], name=name) if isinstance(spec[name], str)
            else [float(v) for v in spec[name]] for name in ZONE_AXES if name in spec}
    strains = axes.get("strain", [ZONE_STRAIN])
    if workers is not None:
        points = grid(faces=faces, condition=condition, nu=[poisson_ratio], strain=strains,
                      Pe=axes["Pe"], lc=axes["lc"])
        sweep(points, store=store, discretization=disc, workers=workers, progress=progress)
    rows = {}
    for r in load_sweep(store):
        if (r["status"] == "ok" and r["condition"] == condition and r["faces"] == faces
                and r["nu"] == poisson_ratio and r.get("lc") is not None and r["order"] == disc.order):
            rows[(r["Pe"], r["lc"], r["strain"])] = r
    shape = tuple(len(a) for a in axes.values())
    values = {k: np.full(shape, np.nan) for k in ("J_over_Je", "delta_tip_norm", "J_spread")}
    for index in np.ndindex(*shape):
        at = {name: axes[name][i] for name, i in zip(axes, index)}
        row = rows.get((at["Pe"], at["lc"], at.get("strain", ZONE_STRAIN)))
        if row is not None:
            for k in values:
                values[k][index] = row[k]
    missing = int(np.isnan(values["J_over_Je"]).sum())
    if missing:
        raise RuntimeError(f"{missing} points of the {faces} zone table failed or are missing; "
                           "run again to retry them")
    meta = {"discretization": disc.to_dict(), "grid": spec, "ngcrack_version": __version__,
            "provenance": provenance(), "max_J_spread": float(np.nanmax(values["J_spread"]))}
    return ZoneTable(axes, values, faces=faces, condition=condition, poisson_ratio=poisson_ratio,
                     meta=meta)


DESCRIPTION = ("Generate the shipped Lambda tables: Lambda(Pe, nu) without a zone, or with --zone FACES "
               "the cohesive zone's Lambda and tip opening over (Pe, l_c/h[, eps_inf]).")


def main(argv=None) -> int:
    """``python -m ngcrack.io.tables`` (the same as ``ngcrack tables``)."""
    parser = argparse.ArgumentParser(prog="python -m ngcrack.io.tables", description=DESCRIPTION)
    add_arguments(parser)
    return run(parser.parse_args(argv), parser)


def add_arguments(parser) -> None:
    """The options of ``ngcrack tables`` (and ``python -m ngcrack.io.tables``)."""
    parser.add_argument("--condition", choices=CONDITIONS, default="stress")
    parser.add_argument("--zone", choices=FACES, default=None,
                        help="the zone table of these faces (immersed: permeable zone over Pe, l_c/h, "
                             "eps_inf; not-immersed: impermeable zone over Pe, l_c/h)")
    parser.add_argument("--store", required=True, help="sweep store (resumable)")
    parser.add_argument("--Pe", default=None, help=f"Pe values (default {PE_GRID}; with --zone "
                                                    "that of ZONE_GRIDS)")
    parser.add_argument("--nu", default=None,
                        help="Poisson ratios (default " + ",".join(f"{v:g}" for v in NU_GRID)
                             + f"; with --zone one value, default {ZONE_POISSON_RATIO:g})")
    parser.add_argument("--lc", default=None, help="with --zone: l_c/h values")
    parser.add_argument("--strain", default=None, help="with --zone immersed: eps_inf values")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--order", type=int, default=None,
                        help="element order of the solves (default: that of Discretization())")
    parser.add_argument("--from-store", action="store_true",
                        help="solve nothing: build the table from the points the store holds")
    parser.add_argument("--output", default=None,
                        help="table file (default: the shipped file in ngcrack/data/ of the source)")


def run(args, parser) -> int:
    """Generate the table ``args`` ask for; ``parser.error`` (exit 2) on bad options."""
    workers = None if args.from_store else args.workers
    data = Path(__file__).resolve().parent / "data"
    try:
        table, out = _generate_from_args(parser, args, workers, data)
    except RuntimeError as exc:
        print(f"{parser.prog}: error: {exc}", file=sys.stderr)
        return 1
    print(f"wrote {table.save(out)} (max J* spread {table.meta['max_J_spread']:.1e})", file=sys.stderr)
    return 0


def _generate_from_args(parser, args, workers, data):
    from ..discretization import Discretization

    disc = Discretization() if args.order is None else Discretization(order=args.order)
    if args.zone is None:
        if args.lc is not None or args.strain is not None:
            parser.error("--lc and --strain need --zone")
        table = generate(condition=args.condition, store=args.store, pe=args.Pe or PE_GRID,
                         nu=[float(v) for v in (args.nu or ",".join(map(str, NU_GRID))).split(",")],
                         workers=workers, discretization=disc)
        out = args.output or data / f"lambda_{args.condition}.npz"
    else:
        spec = dict(ZONE_GRIDS[args.zone])
        for name, value in (("Pe", args.Pe), ("lc", args.lc), ("strain", args.strain)):
            if value is not None:
                if name == "strain" and args.zone == "not-immersed":
                    parser.error("--strain: the not-immersed (impermeable) zone is linear, its table "
                                 "has no strain axis")
                spec[name] = value
        nu = float(args.nu) if args.nu is not None else ZONE_POISSON_RATIO
        table = generate_zone(faces=args.zone, condition=args.condition, store=args.store,
                              grid_spec=spec, poisson_ratio=nu, workers=workers, discretization=disc)
        out = args.output or data / zone_table_name(args.zone, args.condition)
    return table, out


if __name__ == "__main__":
    sys.exit(main())
