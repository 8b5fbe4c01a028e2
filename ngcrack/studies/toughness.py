"""Intrinsic toughness from a pure-shear test, and the strain a toughness needs (Section 6.3).

A long pure-shear strip of half-width h, stretched by eps_inf, grows a crack at the
steady speed adot.  The applied energy release rate J_e = 4 G eps_inf^2 h is what is
usually reported as the toughness; the crack tip receives only J* = J_e Lambda, the
rest being dissipated by solvent diffusion (poroelastic toughening).  Steady growth
means J* = Gamma_ss, the intrinsic toughness, so (6.6)

    Gamma_ss(adot) = J_e Lambda(Pe, nu),   Pe = adot h / D,

with Lambda = J*/J_e of the strip without a cohesive zone, read from the shipped tables
(:mod:`ngcrack.io.tables`).  With a cohesive zone (Section 5) Lambda also depends on
eps_inf and l_c/h (5.12); an experiment's crack-tip opening delta_f fixes l_c/h through
(6.7), delta_f = 2 h eps_inf g(Pe, eps_inf, l_c/h, nu), i.e. delta_f/(h eps_inf) = 2 g =
``Result.delta_tip_norm`` (``Result.g`` is g itself), and then (6.8) Gamma_ss = k delta_f^2/2 =
G delta_f^2/(2 l_c).  The functions below take and return the opening as
delta_f/(h eps_inf) (``opening_norm``, the ``delta_tip_norm`` normalisation); the rows of
:func:`intrinsic_toughness` and :func:`predict` also carry ``g``.  Zone tables
(:func:`ngcrack.io.tables.zone_table`, plane stress, nu = 0.2414, Pe 1e2-1e7, l_c/h
1e-6-1e-2, eps_inf 1e-4-0.1) give Lambda and the opening in milliseconds; outside them a row is
solved with the strip model directly (a few nonlinear solves, seconds to a minute).

One row is inverted by :func:`invert_row` with a *theory*, the source of Lambda
(:class:`ngcrack.studies.theory.LinearTheory`: the linear poroelastic strip, strains up to
:data:`MAX_STRAIN`; the finite-strain gel is another theory with the same methods,
:class:`ngcrack.studies.gel_theory.GelTheory`, whose J_e is the gel strip's ``theory.applied_J``).  Each row
carries error bars (:data:`ERROR_KEYS`, :func:`toughness_errors`): Lambda's accuracy and the
measurement's standard uncertainties carried through Gamma_ss = J_e(eps_inf) Lambda(Pe(adot))
to first order.  :class:`BadRows` lists every bad row at once.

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
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ..inputs.strip import FACES
from ..validation import check_choice
from .theory import (
    LC_RANGE,
    MAX_STRAIN,
    LinearTheory,
    ZoneResponse,
    fit_cohesive_length,
    lambda_no_zone,
    lambda_zone,
    limits,
    zone_response,
)
from .units import Experiment

__all__ = ["MAX_STRAIN", "NEUTRAL_SLOPE", "SHEET_KEYS", "ERROR_KEYS", "Measurement", "BadRows", "lambda_no_zone",
           "lambda_zone", "ZoneResponse", "zone_response", "LinearTheory", "check_measurement", "invert_row",
           "toughness_errors",
           "measurement_slopes", "intrinsic_toughness", "fit_cohesive_length", "predict", "ToughnessTable",
           "LC_RANGE", "limits"]

NEUTRAL_SLOPE = 1e-4
"""|d ln J*/d ln adot - d ln Gamma_ss/d ln adot| below which stability is not decided
(the tables' derivative is not accurate to better than this)."""

ERROR_STEP = 0.01
"""The step in ln(x) of the central differences d ln Gamma_ss/d ln x that carry a measurement's
error to Gamma_ss (:func:`toughness_errors`)."""

ERROR_KEYS = ("toughness_error", "toughness_error_table", "toughness_error_measurement")
"""The error bars of Gamma_ss every row of :func:`intrinsic_toughness` carries (J/m^2)."""


@dataclass(frozen=True)
class Measurement:
    """One steady state: crack speed (m/s), applied strain, optional crack-tip opening (m), and
    optional standard uncertainties (one standard deviation, independent) of each, in the same
    units: ``speed_error`` (m/s), ``strain_error``, ``tip_opening_error`` (m)."""

    crack_speed: float
    applied_strain: float
    tip_opening: float | None = None
    speed_error: float | None = None
    strain_error: float | None = None
    tip_opening_error: float | None = None


class BadRows(ValueError):
    """Every bad row of a data set at once: ``problems`` holds one line per bad row and column,
    each ``"WHERE, column NAME: what is wrong"``; the message is those lines."""

    def __init__(self, problems):
        self.problems = list(problems)
        super().__init__("\n".join(self.problems))


def _where(index) -> str:
    return index if isinstance(index, str) else f"row {index}"


def check_measurement(m: Measurement, index, theory=None) -> list[str]:
    """What is wrong with one measurement: one line per bad column (empty if none), each naming
    ``index`` (a row number or a text) and the column.  ``theory`` adds its own limits
    (:meth:`ngcrack.studies.theory.LinearTheory.check`: the strain range)."""
    where, problems = _where(index), []

    def bad(column, text):
        problems.append(f"{where}, column {column}: {text}")

    if not (math.isfinite(m.crack_speed) and m.crack_speed > 0):
        bad("crack_speed", f"{m.crack_speed!r} must be a finite speed > 0 (m/s)")
    if not (math.isfinite(m.applied_strain) and m.applied_strain > 0):
        bad("applied_strain", f"{m.applied_strain!r} must be > 0")
    elif theory is not None and (why := theory.check(m.applied_strain)) is not None:
        bad("applied_strain", why)
    if m.tip_opening is not None and not (math.isfinite(m.tip_opening) and m.tip_opening > 0):
        bad("tip_opening", f"{m.tip_opening!r} must be > 0 (m)")
    elif m.tip_opening is not None and theory is not None and not theory.cohesive_zone:
        bad("tip_opening", f"the {theory.name} has no cohesive zone (not yet): leave the column out")
    for column, unit in (("speed_error", " m/s"), ("strain_error", ""), ("tip_opening_error", " m")):
        value = getattr(m, column)
        if value is not None and not (math.isfinite(value) and value >= 0):
            bad(column, f"{value!r} must be a finite uncertainty >= 0{unit}")
    if m.tip_opening is None and m.tip_opening_error is not None:
        bad("tip_opening_error", "given without a tip_opening")
    return problems


def invert_row(theory, experiment: Experiment, m: Measurement, *, accuracy: bool = True) -> dict:
    """Gamma_ss of one observed steady state with ``theory`` (:class:`LinearTheory` or another
    source of Lambda, e.g. :class:`ngcrack.studies.gel_theory.GelTheory`): the row of
    :func:`intrinsic_toughness` without the error bars.  J_e is the theory's
    (``theory.applied_J``: 4 G eps_inf^2 h for the linear theory).

    Without an opening and without a material cohesive length: Gamma_ss = J_e Lambda(Pe) (6.6).
    With ``tip_opening``: l_c/h from (6.7) and Gamma_ss = G delta_f^2/(2 l_c) (6.8).  Without an
    opening but with the material's ``cohesive_length``: Gamma_ss = J_e Lambda(Pe, eps_inf, l_c/h).
    The row's ``toughness_error_table`` is the part of the error bar that comes from Lambda (the
    theory's accuracy; without ``accuracy`` it is not estimated, ``None``, where that costs solves:
    the rows :func:`measurement_slopes` differences); ``ValueError`` when no cohesive length fits
    the opening.
    """
    G, h = experiment.material.shear_modulus, experiment.h
    pe = experiment.peclet(m.crack_speed)
    J_e = theory.applied_J(experiment, m.applied_strain)
    lam0, sources = theory.no_zone(pe, strain=m.applied_strain)
    lam0, source0 = float(lam0[0]), str(sources[0])
    row: dict[str, Any] = {
        "crack_speed": m.crack_speed, "applied_strain": m.applied_strain, "tip_opening": m.tip_opening,
        "peclet": pe, "diffusion_length": experiment.diffusion_length(m.crack_speed), "J_e": J_e,
        "Lambda_no_zone": lam0, "speed_error": m.speed_error, "strain_error": m.strain_error,
        "tip_opening_error": m.tip_opening_error}
    if m.tip_opening is None and experiment.material.cohesive_length is None:
        gamma = J_e * lam0
        row.update({"Lambda": lam0, "toughness": gamma, "lc_over_h": None, "cohesive_length": None,
                    "source": source0, "g": None,
                    "toughness_error_table": (gamma * theory.no_zone_error(pe, source0, strain=m.applied_strain)
                                              if accuracy else None)})
    elif m.tip_opening is not None:
        opening = m.tip_opening / (h * m.applied_strain)  # delta_f/(h eps_inf) = 2 g
        lc, response = theory.cohesive_length(pe, m.applied_strain, opening)
        gamma = G * m.tip_opening ** 2 / (2.0 * lc * h)  # (6.8), k = G/l_c
        # an error a in the opening g(l_c) moves l_c, and Gamma ~ 1/l_c, by a / (d ln g/d ln l_c)
        slope = theory.opening_slope(pe, m.applied_strain, lc, response)
        row.update({"Lambda": gamma / J_e, "toughness": gamma, "lc_over_h": lc, "cohesive_length": lc * h,
                    "source": f"{response.source} (6.7)", "Lambda_check": response.Lambda, "g": 0.5 * opening,
                    "toughness_error_table": gamma * response.error / max(abs(slope), 1e-3)})
    else:
        lc = experiment.lc_over_h()
        assert lc is not None  # the first branch took the rows without a material cohesive length
        response = theory.zone(pe, m.applied_strain, lc)
        gamma = J_e * response.Lambda
        row.update({"Lambda": response.Lambda, "toughness": gamma, "lc_over_h": lc, "cohesive_length": lc * h,
                    "source": response.source, "g": response.g,
                    "toughness_error_table": gamma * response.error})
    return row


_MEASURED = (("crack_speed", "speed_error"), ("applied_strain", "strain_error"),
             ("tip_opening", "tip_opening_error"))


def measurement_slopes(theory, experiment: Experiment, m: Measurement, row: dict) -> dict[str, float]:
    """d ln Gamma_ss/d ln x over the measured inputs x given with an error (``crack_speed``,
    ``applied_strain``, ``tip_opening``): central differences of :func:`invert_row` over ln x +-
    :data:`ERROR_STEP` (one-sided below the theory's largest strain and inside its Pe range); ``row``
    is the row at ``m``."""
    slopes = {}
    for field, error_field in _MEASURED:
        value, error = getattr(m, field), getattr(m, error_field)
        if value is None or not error:
            continue
        lo, hi = value * math.exp(-ERROR_STEP), value * math.exp(ERROR_STEP)
        if field == "applied_strain" and hi > theory.max_strain:
            lo, hi = value * math.exp(-2 * ERROR_STEP), value
        elif field == "crack_speed":  # one-sided at an end of the theory's Pe range (the gel strip's)
            if theory.check_peclet(experiment.peclet(hi)) is not None:
                lo, hi = value * math.exp(-2 * ERROR_STEP), value
            elif theory.check_peclet(experiment.peclet(lo)) is not None:
                lo, hi = value, value * math.exp(2 * ERROR_STEP)
        g_lo = (row["toughness"] if lo == value
                else invert_row(theory, experiment, replace(m, **{field: lo}), accuracy=False)["toughness"])
        g_hi = (row["toughness"] if hi == value
                else invert_row(theory, experiment, replace(m, **{field: hi}), accuracy=False)["toughness"])
        slopes[field] = math.log(g_hi / g_lo) / math.log(hi / lo)
    return slopes


def toughness_errors(theory, experiment: Experiment, m: Measurement, row: dict) -> dict:
    """The error bars of ``row`` = :func:`invert_row` (theory, experiment, m), J/m^2:

    - ``toughness_error_measurement``: the measurement's standard uncertainties carried through
      Gamma_ss = J_e(eps_inf) Lambda(Pe(adot)) to first order, sigma_Gamma/Gamma = sqrt(sum_i
      (d ln Gamma/d ln x_i sigma_i/x_i)^2) over the inputs x_i given with an error (speed, strain,
      opening), the slopes of :func:`measurement_slopes`; ``None`` when no error is given;
    - ``toughness_error_table``: Lambda's accuracy (set by :func:`invert_row`);
    - ``toughness_error``: both in quadrature (the table's part alone without measurement errors).
    """
    slopes = measurement_slopes(theory, experiment, m, row)
    terms = [slopes[field] * getattr(m, error_field) / getattr(m, field)
             for field, error_field in _MEASURED if field in slopes]
    gamma, table = row["toughness"], row["toughness_error_table"]
    carried = gamma * math.sqrt(sum(t * t for t in terms)) if terms else None
    return {"toughness_error_measurement": carried, "toughness_error_table": table,
            "toughness_error": table if carried is None else math.hypot(table, carried)}


def intrinsic_toughness(experiment: Experiment, measurements, *, faces: str = "immersed",
                        rows=None, use_table: bool = True, theory=None) -> list[dict]:
    """Gamma_ss for each measurement, one dict per row (SI units), by :func:`invert_row`.

    Without openings and without a material cohesive length: (6.6) from the tables.  With
    ``tip_opening``: l_c/h from (6.7) and Gamma_ss = G delta_f^2/(2 l_c) (6.8).  Without
    openings but with the material's ``cohesive_length``: Gamma_ss = J_e Lambda(Pe, eps_inf,
    l_c/h, nu) from the zone table (:func:`ngcrack.io.tables.zone_table`) or, outside it
    (``use_table=False``: always), by a direct solve.  ``rows`` numbers the measurements in
    error messages (default 1, 2, ...).  Each row's ``source`` says which.  ``g`` is the
    paper's g = delta_f/(2 h eps_inf) (6.7): the experiment's with ``tip_opening``, the model's with a
    material cohesive length, ``None`` without a zone.  Each row carries the error bars
    :data:`ERROR_KEYS` (:func:`toughness_errors`).  ``theory`` defaults to the
    :class:`LinearTheory` of the experiment.  :class:`BadRows` (a ``ValueError``) lists every
    bad row at once.
    """
    check_choice("faces", faces, FACES)
    if theory is None:
        theory = LinearTheory(poisson_ratio=experiment.material.poisson_ratio, faces=faces,
                              condition=experiment.condition, use_table=use_table)
    ms = list(measurements)
    rows = list(rows) if rows is not None else list(range(1, len(ms) + 1))
    problems = []
    for m, index in zip(ms, rows):
        bad = check_measurement(m, index, theory)
        if not bad and (why := theory.check_peclet(experiment.peclet(m.crack_speed), experiment)) is not None:
            bad = [f"{_where(index)}, column crack_speed: {why}"]
        problems.extend(bad)
    if problems:
        raise BadRows(problems)
    out = []
    for m, index in zip(ms, rows):
        try:
            row = invert_row(theory, experiment, m)
            row.update(toughness_errors(theory, experiment, m, row))
        except ValueError as exc:
            problems.append(f"{_where(index)}, column tip_opening: {exc}")
            continue
        out.append(row)
    if problems:
        raise BadRows(problems)
    if experiment.specimen.thickness is not None:
        _add_sheet(experiment, out, faces)
    return out


SHEET_KEYS = ("thickness", "t_over_lss", "sheet_fraction", "sheet_fraction_error", "Lambda_sheet",
              "toughness_sheet", "toughness_sheet_error", "sheet_source")
"""The columns :func:`intrinsic_toughness` adds when the specimen has a thickness."""


def _add_sheet(experiment: Experiment, rows: list[dict], faces: str) -> None:
    """The 3D sheet's toughness beside the plane-stress one (``toughness``): Lambda_sheet =
    Lambda_stress(Pe) + f(t/l_ss) (Lambda_strain(Pe/(2(1-nu))) - Lambda_stress(Pe)), f the
    fraction of the way to plane strain at the gel's nu (:class:`ngcrack.io.sheetmap.SheetMap`:
    the map, shifted and interpolated in nu over the map over nu, with the interpolation's error in
    the bar), its error bar from f's.  Marked (``None`` with the reason in ``sheet_source``) where
    the map does not apply: a cohesive zone, nu outside the computed range, plane strain."""
    from ..io.sheetmap import sheet_map

    t = experiment.specimen.thickness
    assert t is not None  # the caller checked
    nu = experiment.material.poisson_ratio
    table = sheet_map()
    reason = None
    if experiment.condition != "stress":
        reason = "the sheet's Pe is in the plane-stress diffusivity D*_s: give condition stress"
    else:
        lo, hi = table.nu_range(faces)
        if not lo - 1e-9 <= nu <= hi + 1e-9:
            reason = (f"the sheet map is computed for nu in [{lo:g}, {hi:g}] ({faces} faces): the gel's nu = {nu:g} "
                      "is outside it (the plane-stress columns hold for any nu in [0, 0.5))")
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
            f, error, source = table(faces, row["t_over_lss"], t / experiment.h, nu)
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
        if lc is not None and source == "table":  # the zone tables' slope is coarser (ZONE_SLOPE_ACCURACY)
            from ..io.tables import ZONE_SLOPE_ACCURACY

            neutral = max(neutral, ZONE_SLOPE_ACCURACY[faces])
        state = "neutral" if abs(margin) < neutral else ("stable" if margin < 0 else "unstable")
        row = {"crack_speed": speed, "peclet": pe, "toughness": gamma, "Lambda": lam,
               "applied_strain": strain, "J_e": J_e, "dlnJ_dlnv": dlnJ,
               "dlnGamma_dlnv": toughness.dlog(speed), "stability": state, "source": source,
               "g": opening_g}
        if strain > MAX_STRAIN:
            row["warning"] = (f"applied strain {strain:.3g} exceeds {MAX_STRAIN:g}: beyond the reach "
                              "of the linear theory: name the gel in the material file (law = \"gel\") and "
                              "predict solves it with the finite-strain gel law")
        out.append(row)
    return out

