"""Intrinsic toughness from a pure-shear test, and the strain a toughness needs (Section 6.3).

A long pure-shear strip of half-width h, stretched by eps_inf, grows a crack at the
steady speed adot.  The applied energy release rate J_e = 4 G eps_inf^2 h is what is
usually reported as the toughness; the crack tip receives only J* = J_e Lambda, the
rest being dissipated by solvent diffusion (poroelastic toughening).  Steady growth
means J* = Gamma_ss, the intrinsic toughness, so (6.6)

    Gamma_ss(adot) = J_e Lambda(Pe, nu),   Pe = adot h / D,

with Lambda = J*/J_e of the strip without a cohesive zone, read from the shipped tables
(:mod:`ngcrack.io.tables`).  With a cohesive zone (Section 5) Lambda also depends on
eps_inf and l_c/h (5.12); a measured crack-tip opening delta_f fixes l_c/h through
(6.7), delta_f = 2 h eps_inf g(Pe, eps_inf, l_c/h, nu), i.e. delta_f/(h eps_inf) = 2 g =
``Result.delta_tip_norm`` (``Result.g`` is g itself), and then (6.8) Gamma_ss = k delta_f^2/2 =
G delta_f^2/(2 l_c).  The functions below take and return the opening as
delta_f/(h eps_inf) (``opening_norm``, the ``delta_tip_norm`` normalisation); the rows of
:func:`intrinsic_toughness` and :func:`predict` also carry ``g``.  Zone tables
(:func:`ngcrack.io.tables.zone_table`, plane stress, nu = 0.2414, Pe 1e2-1e7, l_c/h
1e-6-1e-2, eps_inf 1e-4-0.1) give Lambda and the opening in milliseconds; outside them a row is
solved with the strip model directly (a few nonlinear solves, seconds to a minute).

:func:`predict` runs the other way (Fig. 15b): for a toughness Gamma_ss(adot) it gives
the strain and J_e needed at each speed, and whether that steady state is stable.

Stability (the argument of Section 6.3): hold eps_inf fixed and let the crack speed up
slightly.  If the driving force J*(adot) then exceeds the resistance Gamma_ss(adot) the
crack accelerates further (unstable); if it falls below, it slows back (stable).  The
criterion implemented is therefore

    stable  <=>  d J*/d ln adot |_{eps_inf} < d Gamma_ss / d ln adot,

with d J*/d ln adot = J_e d Lambda/d ln Pe, a central difference at Pe e^{+-0.1} (of
the tables, or of two direct solves outside them).  A constant Gamma_ss makes it
the sign of d Lambda/d Pe, the paper's reading of Figs. 6 and 9 (not immersed:
unstable everywhere; immersed: stable for Pe > ~100 where J*/J_e decreases).  Where
|d ln J*/d ln adot - d ln Gamma/d ln adot| < :data:`NEUTRAL_SLOPE` (with a zone, read
from the zone tables: :data:`ngcrack.io.tables.ZONE_SLOPE_ACCURACY`) the tables cannot
resolve the sign and the state is reported ``"neutral"`` (e.g. the fast limit, where
Lambda is constant).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..inputs.strip import CONDITIONS, FACES
from ..physics.limits import fast_limit, slow_limit
from ..validation import check_choice
from .units import Experiment

__all__ = ["MAX_STRAIN", "NEUTRAL_SLOPE", "SHEET_KEYS", "Measurement", "lambda_no_zone", "lambda_zone",
           "ZoneResponse", "zone_response",
           "intrinsic_toughness", "fit_cohesive_length", "predict", "ToughnessTable"]

MAX_STRAIN = 0.1
"""The largest applied strain the linear poroelastic theory is taken to describe."""

NEUTRAL_SLOPE = 1e-4
"""|d ln J*/d ln adot - d ln Gamma_ss/d ln adot| below which stability is not decided
(the tables' derivative is not accurate to better than this)."""


@dataclass(frozen=True)
class Measurement:
    """One steady state: crack speed (m/s), applied strain, optional crack-tip opening (m)."""

    crack_speed: float
    applied_strain: float
    tip_opening: float | None = None


def _discretization():
    from ..inputs.discretization import Discretization

    return Discretization()


def lambda_no_zone(peclet, poisson_ratio: float, *, faces: str, condition: str):
    """Lambda(Pe, nu) without a zone and where it came from: ``(values, source)``, source
    ``"table"``, ``"limit"`` (beyond the Pe grid) or ``"solve"`` (nu outside the table:
    one strip solve per value)."""
    from ..io.tables import lambda_table

    pe = np.atleast_1d(np.asarray(peclet, dtype=float))
    try:
        table = lambda_table(condition)
    except FileNotFoundError:
        table = None
    if table is not None and table.covers(1.0, poisson_ratio):
        lo, hi = table.pe_range
        sources = np.where((pe >= lo) & (pe <= hi), "table", "limit")
        return table(faces, pe, poisson_ratio), sources
    from ..api import solve
    from ..inputs.strip import StripProblem
    from ..validation import RANGES

    # beyond the Pe the strip is measured to solve (ngcrack.validation), the closed-form limits
    allowed = RANGES["peclet_plane_strain" if condition == "strain" else "peclet"]
    slow, fast = limits(poisson_ratio, condition)
    values: list[float] = []
    origins: list[str] = []
    for p in pe:
        if allowed.low <= p <= allowed.high:
            values.append(solve(StripProblem(peclet=float(p), poisson_ratio=poisson_ratio,
                                             faces=faces, condition=condition), _discretization(),
                                keep_solution=False, snapshot=False).J_over_Je)
            origins.append("solve")
        else:
            values.append(slow if p < allowed.low else fast)
            origins.append("limit")
    return np.array(values), np.array(origins)


def _zone_solve(peclet, strain, lc_over_h, poisson_ratio, faces, condition):
    from ..api import solve
    from ..inputs.strip import StripProblem

    problem = StripProblem(peclet=peclet, poisson_ratio=poisson_ratio, applied_strain=strain,
                           faces=faces, condition=condition, cohesive_length=lc_over_h)
    result = solve(problem, _discretization(), keep_solution=False, snapshot=False)
    return result


def _zone_table(faces, condition):
    from ..io.tables import zone_table

    try:
        return zone_table(faces, condition)
    except FileNotFoundError:
        return None


@dataclass(frozen=True)
class ZoneResponse:
    """The strip with the paper's cohesive zone at one (Pe, eps_inf, l_c/h, nu):
    ``Lambda`` = J*_tip/J_e, ``opening_norm`` = delta_f/(h eps_inf) = 2 g (6.7) and where
    they came from, ``"table"`` (:func:`ngcrack.io.tables.zone_table`) or ``"solve"``."""

    Lambda: float
    opening_norm: float
    source: str

    @property
    def g(self) -> float:
        """The paper's g = delta_f/(2 h eps_inf) of (6.7)."""
        return 0.5 * self.opening_norm


def zone_response(peclet, strain, lc_over_h, poisson_ratio, *, faces, condition,
                  use_table: bool = True) -> ZoneResponse:
    """Lambda and delta_f/(h eps_inf) with the cohesive zone: from the shipped zone table
    where it covers the point (seconds for a whole data file), else by a direct solve."""
    table = _zone_table(faces, condition) if use_table else None
    if table is not None and table.covers(peclet, strain, lc_over_h, poisson_ratio):
        lam, opening = table(peclet, strain, lc_over_h)
        return ZoneResponse(lam, opening, "table")
    result = _zone_solve(peclet, strain, lc_over_h, poisson_ratio, faces, condition)
    return ZoneResponse(result.J_over_Je, result.delta_tip_norm, "solve")


def lambda_zone(peclet, strain, lc_over_h, poisson_ratio, *, faces, condition,
                use_table: bool = True) -> float:
    """Lambda(Pe, eps_inf, l_c/h, nu) = J*_tip/J_e with the paper's cohesive zone (the zone
    table where it covers the point, else a direct solve)."""
    return zone_response(peclet, strain, lc_over_h, poisson_ratio, faces=faces, condition=condition,
                         use_table=use_table).Lambda


LC_RANGE = (1e-8, 10.0)
"""The l_c/h that :func:`fit_cohesive_length` searches (the strip model allows (0, 10])."""


def fit_cohesive_length(peclet, strain, opening_norm, poisson_ratio, *, faces, condition,
                        rtol: float = 1e-4, maxit: int = 12,
                        use_table: bool = True) -> tuple[float, ZoneResponse]:
    """Invert (6.7): the l_c/h whose strip gives delta_f/(h eps_inf) = ``opening_norm``.

    Inside the zone table (Pe, eps_inf and the opening within its range): a root of the
    interpolated opening(l_c/h) (milliseconds).  Otherwise by direct solves: starts from the
    small-zone estimate delta_f = sqrt(2 l_c J*/G) with J* = J_e Lambda (no zone), i.e.
    l_c/h = o^2 / (8 Lambda) with o = ``opening_norm`` = delta_f/(h eps_inf) = 2 g, then
    iterates the secant method in (ln l_c, ln o) (the opening grows
    with l_c, Fig. 14; about sqrt(l_c) for small zones).  Returns ``(l_c/h, response)``
    with Lambda = J*_tip/J_e at that l_c/h; ``ValueError`` when no l_c/h in
    :data:`LC_RANGE` fits.
    """
    table = _zone_table(faces, condition) if use_table else None
    if table is not None and table.covers(peclet, strain, table.range("lc")[0], poisson_ratio):
        lc = table.cohesive_length(peclet, strain, opening_norm)
        if lc is not None:
            lam, opening = table(peclet, strain, lc)
            return lc, ZoneResponse(lam, opening, "table")
    lam, _ = lambda_no_zone(peclet, poisson_ratio, faces=faces, condition=condition)
    x = math.log(min(max(opening_norm ** 2 / (8.0 * float(lam[0])), LC_RANGE[0]), LC_RANGE[1]))
    target = math.log(opening_norm)
    history = []
    for _ in range(maxit):
        result = _zone_solve(peclet, strain, math.exp(x), poisson_ratio, faces, condition)
        opening = result.delta_tip_norm
        if opening is None or not opening > 0:
            raise ValueError(f"the strip with l_c/h = {math.exp(x):.3g} gave no tip opening")
        y = math.log(opening)
        if abs(y - target) < rtol:
            return math.exp(x), ZoneResponse(result.J_over_Je, opening, "solve")
        history.append((x, y))
        if len(history) >= 2 and history[-1][1] != history[-2][1]:
            (x0, y0), (x1, y1) = history[-2], history[-1]
            slope = (y1 - y0) / (x1 - x0)
            slope = min(max(slope, 0.1), 2.0)  # the opening grows with l_c, between l_c^0.1 and l_c^2
        else:
            slope = 0.5  # the small-zone law delta_f ~ sqrt(l_c)
        x_new = x + (target - y) / slope
        lo, hi = math.log(LC_RANGE[0]), math.log(LC_RANGE[1])
        if (x_new < lo and x <= lo + 1e-12) or (x_new > hi and x >= hi - 1e-12):
            raise ValueError(f"no cohesive length l_c/h in [{LC_RANGE[0]:g}, {LC_RANGE[1]:g}] gives "
                             f"delta_f/(h eps_inf) = {opening_norm:.4g} at Pe = {peclet:.4g}")
        x = min(max(x_new, lo), hi)
    raise ValueError(f"the cohesive length for delta_f/(h eps_inf) = {opening_norm:.4g} at "
                     f"Pe = {peclet:.4g} did not converge in {maxit} solves")


def _where(index) -> str:
    return index if isinstance(index, str) else f"row {index}"


def _check_measurement(m: Measurement, index) -> None:
    where = _where(index)
    if not (math.isfinite(m.crack_speed) and m.crack_speed > 0):
        raise ValueError(f"{where}, column crack_speed: {m.crack_speed!r} must be a finite speed > 0 "
                         "(m/s)")
    if not (math.isfinite(m.applied_strain) and m.applied_strain > 0):
        raise ValueError(f"{where}, column applied_strain: {m.applied_strain!r} must be > 0")
    if m.applied_strain > MAX_STRAIN:
        raise ValueError(f"{where}, column applied_strain: {m.applied_strain:g} exceeds "
                         f"{MAX_STRAIN:g}, beyond the reach of the linear poroelastic theory "
                         "(small strains)")
    if m.tip_opening is not None and not (math.isfinite(m.tip_opening) and m.tip_opening > 0):
        raise ValueError(f"{where}, column tip_opening: {m.tip_opening!r} must be > 0 (m)")


def intrinsic_toughness(experiment: Experiment, measurements, *, faces: str = "immersed",
                        rows=None, use_table: bool = True) -> list[dict]:
    """Gamma_ss for each measurement, one dict per row (SI units).

    Without openings and without a material cohesive length: (6.6) from the tables.  With
    ``tip_opening``: l_c/h from (6.7) and Gamma_ss = G delta_f^2/(2 l_c) (6.8).  Without
    openings but with the material's ``cohesive_length``: Gamma_ss = J_e Lambda(Pe, eps_inf,
    l_c/h, nu) from the zone table (:func:`ngcrack.io.tables.zone_table`) or, outside it
    (``use_table=False``: always), by a direct solve.  ``rows`` numbers the measurements in
    error messages (default 1, 2, ...).  Each row's ``source`` says which.  ``g`` is the
    paper's g = delta_f/(2 h eps_inf) (6.7): measured with ``tip_opening``, the model's with a
    material cohesive length, ``None`` without a zone.
    """
    check_choice("faces", faces, FACES)
    ms = list(measurements)
    rows = list(rows) if rows is not None else list(range(1, len(ms) + 1))
    for m, index in zip(ms, rows):
        _check_measurement(m, index)
    G, h, nu = experiment.material.shear_modulus, experiment.h, experiment.material.poisson_ratio
    cond = experiment.condition
    pe = np.array([experiment.peclet(m.crack_speed) for m in ms])
    lam0, sources = lambda_no_zone(pe, nu, faces=faces, condition=cond) if ms else ([], [])
    out = []
    for i, m in enumerate(ms):
        J_e = experiment.applied_J(m.applied_strain)
        row = {"crack_speed": m.crack_speed, "applied_strain": m.applied_strain,
               "tip_opening": m.tip_opening, "peclet": float(pe[i]),
               "diffusion_length": experiment.diffusion_length(m.crack_speed), "J_e": J_e,
               "Lambda_no_zone": float(lam0[i])}
        if m.tip_opening is None and experiment.material.cohesive_length is None:
            row.update({"Lambda": float(lam0[i]), "toughness": J_e * float(lam0[i]),
                        "lc_over_h": None, "cohesive_length": None, "source": str(sources[i]),
                        "g": None})
        elif m.tip_opening is not None:
            opening = m.tip_opening / (h * m.applied_strain)  # delta_f/(h eps_inf) = 2 g
            try:
                lc, response = fit_cohesive_length(float(pe[i]), m.applied_strain, opening, nu,
                                                   faces=faces, condition=cond, use_table=use_table)
            except ValueError as exc:
                raise ValueError(f"{_where(rows[i])}, column tip_opening: {exc}") from None
            gamma = G * m.tip_opening ** 2 / (2.0 * lc * h)  # (6.8), k = G/l_c
            row.update({"Lambda": gamma / J_e, "toughness": gamma, "lc_over_h": lc,
                        "cohesive_length": lc * h, "source": f"{response.source} (6.7)",
                        "Lambda_check": response.Lambda, "g": 0.5 * opening})
        else:
            zone_lc = experiment.lc_over_h()
            # the first branch took the rows without a material cohesive length
            assert zone_lc is not None
            lc = zone_lc
            response = zone_response(float(pe[i]), m.applied_strain, lc, nu, faces=faces,
                                     condition=cond, use_table=use_table)
            row.update({"Lambda": response.Lambda, "toughness": J_e * response.Lambda,
                        "lc_over_h": lc, "cohesive_length": lc * h, "source": response.source,
                        "g": response.g})
        out.append(row)
    if experiment.specimen.thickness is not None:
        _add_sheet(experiment, out, faces)
    return out


SHEET_KEYS = ("thickness", "t_over_lss", "sheet_fraction", "sheet_fraction_error", "Lambda_sheet",
              "toughness_sheet", "toughness_sheet_error", "sheet_source")
"""The columns :func:`intrinsic_toughness` adds when the specimen has a thickness."""


def _add_sheet(experiment: Experiment, rows: list[dict], faces: str) -> None:
    """The 3D sheet's toughness beside the plane-stress one (``toughness``): Lambda_sheet =
    Lambda_stress(Pe) + f(t/l_ss) (Lambda_strain(Pe/(2(1-nu))) - Lambda_stress(Pe)), f the
    measured fraction of the way to plane strain (:class:`ngcrack.io.tables.SheetFraction`),
    its error bar from f's.  Marked (``None`` with the reason in ``sheet_source``) where the map
    does not apply: a cohesive zone, nu other than the map's, plane strain."""
    from ..io.tables import sheet_fraction

    t = experiment.specimen.thickness
    assert t is not None  # the caller checked
    nu = experiment.material.poisson_ratio
    table = sheet_fraction()
    reason = None
    if experiment.condition != "stress":
        reason = "the sheet's Pe is in the plane-stress diffusivity D*_s: give condition stress"
    elif abs(nu - table.poisson_ratio) > 1e-9:
        reason = f"the sheet map is measured at nu = {table.poisson_ratio:g} only (the gel's nu = {nu:g})"
    for row in rows:
        row["thickness"] = t
        row["t_over_lss"] = t / row["diffusion_length"]
        here = reason or ("the sheet map has no cohesive zone" if row["lc_over_h"] is not None else None)
        if here is not None:
            row.update({k: None for k in SHEET_KEYS[2:]})
            row["sheet_source"] = f"not computed: {here}"
            continue
        pe = row["peclet"]
        stress = row["Lambda_no_zone"]
        strain = float(lambda_no_zone(pe / (2 * (1 - nu)), nu, faces=faces, condition="strain")[0][0])
        try:
            f, error, source = table(faces, row["t_over_lss"], t / experiment.h)
        except ValueError as exc:  # beyond the map, without a fit to extrapolate with
            row.update({k: None for k in SHEET_KEYS[2:]})
            row["sheet_source"] = f"not computed: {exc}"
            continue
        lam = stress + f * (strain - stress)
        row.update({"sheet_fraction": f, "sheet_fraction_error": error, "Lambda_sheet": lam,
                    "toughness_sheet": row["J_e"] * lam,
                    "toughness_sheet_error": row["J_e"] * error * abs(strain - stress), "sheet_source": source})


class ToughnessTable:
    """Gamma_ss against crack speed: a constant, or a table interpolated linearly in
    (ln adot, ln Gamma) and held constant beyond its ends."""

    def __init__(self, speeds=None, values=None, *, constant: float | None = None):
        self.constant: float | None
        self.speeds: np.ndarray | None  # None with a constant
        self.values: np.ndarray | None
        if constant is not None:
            if not (math.isfinite(constant) and constant > 0):
                raise ValueError(f"toughness = {constant!r} must be a finite value > 0 (J/m^2)")
            self.constant, self.speeds, self.values = float(constant), None, None
            return
        s, v = np.asarray(speeds, dtype=float), np.asarray(values, dtype=float)
        if s.ndim != 1 or s.shape != v.shape or len(s) < 1:
            raise ValueError("a toughness table needs matching columns crack_speed and toughness")
        if np.any(~np.isfinite(s)) or np.any(s <= 0) or np.any(~np.isfinite(v)) or np.any(v <= 0):
            raise ValueError("a toughness table needs speeds > 0 and toughness values > 0")
        order = np.argsort(s)
        self.constant, self.speeds, self.values = None, s[order], v[order]

    def __call__(self, speed: float) -> float:
        if self.constant is not None:
            return self.constant
        assert self.speeds is not None and self.values is not None  # __init__: no constant, a table
        return float(np.exp(np.interp(math.log(speed), np.log(self.speeds), np.log(self.values))))

    def dlog(self, speed: float, step: float = 0.05) -> float:
        """d ln Gamma / d ln adot (central difference)."""
        if self.constant is not None:
            return 0.0
        return (math.log(self(speed * math.exp(step))) - math.log(self(speed * math.exp(-step)))) / (2 * step)


def predict(experiment: Experiment, toughness: ToughnessTable, speeds, *, faces: str = "immersed",
            step: float = 0.1, use_table: bool = True) -> list[dict]:
    """The applied strain and J_e for steady growth at each speed (Fig. 15b), and stability.

    No cohesive zone: J_e = Gamma_ss / Lambda(Pe, nu).  With the material's cohesive
    length: eps_inf is iterated, eps <- eps sqrt(Gamma_ss / J*(eps)), with direct solves
    until J* = Gamma_ss to 1e-6 (1e-4 by direct solves; Lambda depends on eps_inf there,
    Fig. 15a), from the zone
    table where it covers the point, else by direct solves (``use_table=False``: always).
    With a zone each row's ``g`` is the paper's g = delta_f/(2 h eps_inf) (6.7) of that steady
    state (``None`` without one).
    """
    check_choice("faces", faces, FACES)
    nu, cond = experiment.material.poisson_ratio, experiment.condition
    lc = experiment.lc_over_h()
    out = []
    for index, speed in enumerate(speeds, start=1):
        if not (math.isfinite(speed) and speed > 0):
            raise ValueError(f"speed {index}: {speed!r} must be a finite speed > 0 (m/s)")
        pe = experiment.peclet(speed)
        gamma = toughness(speed)
        opening_g = None
        if lc is None:
            lam_all, sources = lambda_no_zone([pe * math.exp(-step), pe, pe * math.exp(step)], nu,
                                              faces=faces, condition=cond)
            lam = float(lam_all[1])
            dlnJ = (math.log(lam_all[2]) - math.log(lam_all[0])) / (2 * step)
            J_e = gamma / lam
            strain = experiment.strain_for(J_e)
            source = str(sources[1])
        else:
            def zone(p, e):
                return zone_response(p, e, lc, nu, faces=faces, condition=cond, use_table=use_table)

            strain = experiment.strain_for(gamma / float(lambda_no_zone(pe, nu, faces=faces,
                                                                         condition=cond)[0][0]))
            for _ in range(30):
                response = zone(pe, strain)
                J_star = experiment.applied_J(strain) * response.Lambda
                # a table answers in microseconds; a direct solve is good to ~1e-5 anyway
                if abs(J_star / gamma - 1) < (1e-6 if response.source == "table" else 1e-4):
                    break
                strain *= math.sqrt(gamma / J_star)
            else:
                raise ValueError(f"speed {index}: the strain for Gamma_ss = {gamma:g} J/m^2 did not "
                                 "converge")
            lam, J_e = response.Lambda, experiment.applied_J(strain)
            lam_lo, lam_hi = zone(pe * math.exp(-step), strain).Lambda, zone(pe * math.exp(step), strain).Lambda
            dlnJ = (math.log(lam_hi) - math.log(lam_lo)) / (2 * step)
            source = response.source
            opening_g = response.g
        margin = dlnJ - toughness.dlog(speed)
        neutral = NEUTRAL_SLOPE
        if lc is not None and source == "table":  # the zone tables' slope is coarser (measured)
            from ..io.tables import ZONE_SLOPE_ACCURACY

            neutral = max(neutral, ZONE_SLOPE_ACCURACY[faces])
        state = "neutral" if abs(margin) < neutral else ("stable" if margin < 0 else "unstable")
        row = {"crack_speed": speed, "peclet": pe, "toughness": gamma, "Lambda": lam,
               "applied_strain": strain, "J_e": J_e, "dlnJ_dlnv": dlnJ,
               "dlnGamma_dlnv": toughness.dlog(speed), "stability": state, "source": source,
               "g": opening_g}
        if strain > MAX_STRAIN:
            row["warning"] = (f"applied strain {strain:.3g} exceeds {MAX_STRAIN:g}: beyond the reach "
                              "of the linear theory")
        out.append(row)
    return out


def limits(poisson_ratio: float, condition: str) -> tuple[float, float]:
    """(slow, fast) limits of Lambda without a zone: (C.3) and (6.2)."""
    check_choice("condition", condition, CONDITIONS)
    return slow_limit(poisson_ratio, condition), fast_limit(poisson_ratio, condition)
