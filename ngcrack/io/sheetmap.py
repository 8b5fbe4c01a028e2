"""The 3D sheet's map over nu: f(t/l_ss, t/h) for Poisson's ratios other than the map's.

The map of :class:`ngcrack.io.tables.SheetFraction` (``sheet_map.csv``: five thicknesses, nu =
0.2414) holds the dependence on t/l_ss and t/h.  The map over nu (``sheet_map_nu.csv``, written
by benchmarks/sheet_nu_map.py: the same sheets for nu in {0.1, 0.2414, 0.35, 0.45}, both faces, on a
coarser grid of t/h and t/l_ss, each nu at the same discretisation) gives the shift of f with nu at
each of its points, Delta(nu) = f(nu) - f(0.2414), solved at the same discretisation, so that most
of its discretisation error cancels.  At any nu in the computed range::

    f(nu, t/l_ss, t/h) = f_map(t/l_ss, t/h) + Delta(nu, t/l_ss, t/h)

with Delta interpolated as f is (linearly in log10 t/l_ss along each thickness, toward 0 below a
curve's first point; beyond its last point its last value shrunk as the base map's 1 - f, since f
goes to 1 for every nu; then linearly in log10 t/h, clamped) and then linearly in nu between the
computed nu.  The error bar adds to the map's: the shift's spread over the two bracketing
thicknesses (half their difference); where t/l_ss is beyond the computed shifts, the shift taken
there; and between computed nu the interpolation error measured
by leaving one computed nu out (the largest over the interior nu of |Delta - its interpolation
from the neighbours|, at the same t/l_ss and t/h), weighted 4 s (1 - s), s the position in the
nu interval (0 at a computed nu).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from functools import cache
from importlib import resources

import numpy as np

from ..inputs.strip import FACES
from ..validation import check_choice
from .tables import DATA_PACKAGE, SheetFraction, sheet_fraction

__all__ = ["SheetMap", "sheet_map", "SHEET_MAP_NU_NAME", "NU_TOLERANCE"]

SHEET_MAP_NU_NAME = "sheet_map_nu.csv"
"""The map over nu in ngcrack.io.data, written by benchmarks/sheet_nu_map.py (its rows: nu, faces,
thickness, Pe, t_over_lss, f_mean, status, ...)."""
NU_TOLERANCE = 1e-9
"""A nu within this of a computed one is that one."""


def _curve_value(xs: np.ndarray, ys: np.ndarray, x: float, beyond: float = 1.0) -> tuple[float, float]:
    """(value, error) of one thickness's shift curve at t/l_ss = x: linear in log10 x inside,
    toward 0 below the first point (f is 0 in plane stress for every nu); beyond the last, its last
    value times ``beyond`` (the base map's 1 - f there over 1 - f at the last point: f goes to 1
    for every nu), with that value as its error."""
    if x <= xs[0]:
        return float(ys[0] * x / xs[0]), 0.0
    if x <= xs[-1]:
        return float(np.interp(math.log10(x), np.log10(xs), ys)), 0.0
    return float(ys[-1] * beyond), abs(float(ys[-1] * beyond))


@dataclass(frozen=True)
class SheetMap:
    """f of the 3D sheet at any nu of the map over nu (see the module docstring): ``base`` the
    map at ``base.poisson_ratio``, ``rows`` the map over nu, (nu, faces, thickness, t_over_lss,
    f_mean) of its solved points."""

    base: SheetFraction
    rows: tuple

    @classmethod
    def load(cls, base: SheetFraction, path) -> SheetMap:
        with open(path, newline="") as fh:
            rows = [r for r in csv.DictReader(fh) if r["status"] == "ok" and r["f_mean"] not in ("", "nan")]
        return cls(base=base, rows=tuple((float(r["nu"]), r["faces"], float(r["thickness"]), float(r["t_over_lss"]),
                                          float(r["f_mean"])) for r in rows))

    def nus(self, faces: str) -> list[float]:
        """The computed nu of ``faces`` that have points, the base's among them."""
        return sorted({nu for nu, fc, *_ in self.rows if fc == faces} | {self.base.poisson_ratio})

    def nu_range(self, faces: str) -> tuple[float, float]:
        nus = self.nus(faces)
        return nus[0], nus[-1]

    def shift_curves(self, faces: str, nu: float) -> dict[float, tuple[np.ndarray, np.ndarray]]:
        """{t/h: (t/l_ss ascending, Delta)} of the computed nu ``nu``: f(nu) - f(base nu) at the
        points computed at both."""
        nu0 = self.base.poisson_ratio
        here = {(t, x): f for n, fc, t, x, f in self.rows if fc == faces and abs(n - nu) < NU_TOLERANCE}
        there = {(t, x): f for n, fc, t, x, f in self.rows if fc == faces and abs(n - nu0) < NU_TOLERANCE}
        out: dict[float, list] = {}
        for (t, x), f in here.items():
            if (t, x) in there and math.isfinite(f) and math.isfinite(there[t, x]):
                out.setdefault(t, []).append((x, f - there[t, x]))
        return {t: (np.array([p[0] for p in sorted(v)]), np.array([p[1] for p in sorted(v)]))
                for t, v in sorted(out.items())}

    def shift(self, faces: str, nu: float, t_over_lss: float, thickness: float) -> tuple[float, float]:
        """(Delta, error) at a computed nu: along each thickness (:func:`_curve_value`), then
        linearly in log10 t/h between the computed thicknesses (clamped), the error half the
        difference between the two bracketing ones plus the held value's beyond the curves."""
        if abs(nu - self.base.poisson_ratio) < NU_TOLERANCE:
            return 0.0, 0.0
        curves = self.shift_curves(faces, nu)
        if not curves:
            raise ValueError(f"the sheet map over nu has no points for {faces} faces at nu = {nu:g}")
        ts = np.array(list(curves))
        values = np.array([_curve_value(xs, ys, t_over_lss, self._beyond(faces, xs[-1], t_over_lss, t))
                           for t, (xs, ys) in curves.items()])
        lt = np.log10(ts)
        value = float(np.interp(math.log10(thickness), lt, values[:, 0]))
        held = float(np.interp(math.log10(thickness), lt, values[:, 1]))
        if len(ts) == 1:
            return value, held
        k = int(np.clip(np.searchsorted(lt, math.log10(thickness)), 1, len(lt) - 1))
        return value, held + 0.5 * abs(float(values[k, 0] - values[k - 1, 0]))

    def _beyond(self, faces: str, last: float, x: float, thickness: float) -> float:
        """(1 - f) of the base map at t/l_ss = x over (1 - f) at ``last`` (in [0, 1]; 1 at or below
        ``last`` or where the base map cannot say)."""
        if x <= last:
            return 1.0
        try:
            ratio = (1 - self.base(faces, x, thickness)[0]) / (1 - self.base(faces, last, thickness)[0])
        except (ValueError, ZeroDivisionError):
            return 1.0
        return float(np.clip(ratio, 0.0, 1.0)) if math.isfinite(ratio) else 1.0

    def leave_one_out(self, faces: str, t_over_lss: float, thickness: float) -> float:
        """The largest |Delta(nu_k) - (Delta linear between nu_(k-1) and nu_(k+1))| over the interior
        computed nu at this t/l_ss and t/h: the measured error of interpolating in nu (0 with
        fewer than three computed nu)."""
        nus = self.nus(faces)
        d = [self.shift(faces, nu, t_over_lss, thickness)[0] for nu in nus]
        worst = 0.0
        for k in range(1, len(nus) - 1):
            s = (nus[k] - nus[k - 1]) / (nus[k + 1] - nus[k - 1])
            worst = max(worst, abs(d[k] - (d[k - 1] + s * (d[k + 1] - d[k - 1]))))
        return worst

    def __call__(self, faces: str, t_over_lss: float, thickness: float,
                 poisson_ratio: float | None = None) -> tuple[float, float, str]:
        """``(f, error, source)`` at ``poisson_ratio`` (default the base map's); ``ValueError``
        outside the computed nu or where the base map cannot say (see :class:`SheetFraction`)."""
        check_choice("faces", faces, FACES)
        nu0 = self.base.poisson_ratio
        nu = nu0 if poisson_ratio is None else float(poisson_ratio)
        f, error, source = self.base(faces, t_over_lss, thickness)
        if abs(nu - nu0) < NU_TOLERANCE:
            return f, error, source
        lo, hi = self.nu_range(faces)
        if not lo - NU_TOLERANCE <= nu <= hi + NU_TOLERANCE:
            raise ValueError(f"the sheet map is computed for nu in [{lo:g}, {hi:g}] ({faces} faces); the gel's "
                             f"nu = {nu:g} is outside it")
        nus = self.nus(faces)
        k = int(np.clip(np.searchsorted(nus, nu), 1, len(nus) - 1))
        a, b = nus[k - 1], nus[k]
        s = (nu - a) / (b - a)
        (da, ea), (db, eb) = (self.shift(faces, n, t_over_lss, thickness) for n in (a, b))
        delta = da + s * (db - da)
        between = 4 * s * (1 - s) * self.leave_one_out(faces, t_over_lss, thickness)
        error += (1 - s) * ea + s * eb + between
        on_node = min(s, 1 - s) < NU_TOLERANCE / (b - a)
        where = (f"the nu = {a if s < 0.5 else b:g} shift" if on_node
                 else f"the shift interpolated in nu between {a:g} and {b:g}")
        return f + delta, error, f"{source}; {where}"


@cache
def sheet_map() -> SheetMap:
    """The shipped map over nu (:class:`SheetMap`) on the shipped map (:func:`sheet_fraction`);
    ``FileNotFoundError`` when either does not ship."""
    ref = resources.files(DATA_PACKAGE).joinpath(SHEET_MAP_NU_NAME)
    if not ref.is_file():
        raise FileNotFoundError(f"no sheet map over nu ships with this ngcrack ({SHEET_MAP_NU_NAME}); generate it "
                                "with python benchmarks/sheet_nu_map.py")
    with resources.as_file(ref) as path:
        return SheetMap.load(sheet_fraction(), path)
