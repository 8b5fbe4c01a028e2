"""The theory a pure-shear test is read with: where Lambda = J*/J_e comes from, and how well.

:func:`ngcrack.studies.toughness.invert_row` turns one observed steady state into Gamma_ss
with a *theory*: an object that says which rows it can take (:meth:`LinearTheory.check`)
and gives

- ``no_zone(peclet)``: Lambda(Pe, nu) without a cohesive zone (6.6) and its source;
- ``zone(peclet, strain, lc_over_h)``: Lambda = J*_tip/J_e and the tip opening
  delta_f/(h eps_inf) = 2 g (6.7) with the paper's cohesive zone (5.12);
- ``cohesive_length(peclet, strain, opening_norm)``: the l_c/h of an observed opening (6.7);
- ``opening_slope(peclet, strain, lc_over_h, response)``: d ln delta_f/d ln l_c there;
- ``no_zone_error(peclet, source)``: the relative accuracy of the Lambda it gave;
- ``applied_J(experiment, strain)``: the J_e (J/m^2) its Lambda = J*/J_e is normalised by;
- ``check_peclet(peclet)``: why it cannot take a row at that Pe, or ``None``; and
  ``cohesive_zone``: whether it has the cohesive zone at all.

``no_zone`` and ``no_zone_error`` take the row's applied strain as ``strain`` (the linear theory's
Lambda does not depend on it; the finite-strain gel's does:
:class:`ngcrack.studies.gel_theory.GelTheory`).

:class:`LinearTheory` is the paper's linear poroelastic strip (Sections 2-6), valid for
applied strains up to :data:`MAX_STRAIN`; its Lambda comes from the shipped tables
(:mod:`ngcrack.io.tables`) or, outside them, from direct solves of the strip model.  A
finite-strain gel law is another theory with the same methods (its own Lambda(Pe, eps_inf)
source and strain range: :mod:`ngcrack.studies.gel_theory`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..physics.limits import fast_limit, slow_limit
from ..validation import CONDITIONS, FACES, check_choice

__all__ = ["MAX_STRAIN", "SOLVE_ACCURACY", "LC_RANGE", "LinearTheory", "ZoneResponse", "lambda_no_zone",
           "zone_response", "lambda_zone", "fit_cohesive_length", "limits"]

MAX_STRAIN = 0.1
"""The largest applied strain the linear poroelastic theory is taken to describe."""

SOLVE_ACCURACY = 1e-5
"""Relative accuracy of Lambda from one direct solve with the default discretisation (the
solves agree with converged values to about 1e-5: docs/notes/toughness.md); a solve's own path
dependence is taken where it is larger."""

LC_RANGE = (1e-8, 10.0)
"""The l_c/h that :func:`fit_cohesive_length` searches (the strip model allows (0, 10])."""


def _discretization():
    from ..inputs.discretization import Discretization

    return Discretization()


def limits(poisson_ratio: float, condition: str) -> tuple[float, float]:
    """(slow, fast) limits of Lambda without a zone: (C.3) and (6.2)."""
    check_choice("condition", condition, CONDITIONS)
    return slow_limit(poisson_ratio, condition), fast_limit(poisson_ratio, condition)


def _lambda_table(condition):
    from ..io.tables import lambda_table

    try:
        return lambda_table(condition)
    except FileNotFoundError:
        return None


def lambda_no_zone(peclet, poisson_ratio: float, *, faces: str, condition: str):
    """Lambda(Pe, nu) without a zone and where it came from: ``(values, source)``, source
    ``"table"``, ``"limit"`` (beyond the Pe grid) or ``"solve"`` (nu outside the table:
    one strip solve per value)."""
    pe = np.atleast_1d(np.asarray(peclet, dtype=float))
    table = _lambda_table(condition)
    if table is not None and table.covers(1.0, poisson_ratio):
        lo, hi = table.pe_range
        sources = np.where((pe >= lo) & (pe <= hi), "table", "limit")
        return table(faces, pe, poisson_ratio), sources
    from ..api import solve
    from ..inputs.strip import StripProblem
    from ..validation import RANGES

    # beyond the Pe range where the strip solves right (ngcrack.validation), the closed-form limits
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
    return solve(problem, _discretization(), keep_solution=False, snapshot=False)


def _solve_error(result) -> float:
    """A direct solve's relative accuracy: :data:`SOLVE_ACCURACY`, or its J* path dependence (and,
    with a zone, J*_tip against the domain integral) where larger."""
    error = max(SOLVE_ACCURACY, float(result.J_spread))
    domain = getattr(result, "J_domain_over_Je", None)
    if domain is not None and result.J_over_Je:
        error = max(error, abs(domain / result.J_over_Je - 1.0))
    return error


def _zone_table(faces, condition):
    from ..io.tables import zone_table

    try:
        return zone_table(faces, condition)
    except FileNotFoundError:
        return None


@dataclass(frozen=True)
class ZoneResponse:
    """The strip with the paper's cohesive zone at one (Pe, eps_inf, l_c/h, nu):
    ``Lambda`` = J*_tip/J_e, ``opening_norm`` = delta_f/(h eps_inf) = 2 g (6.7), where
    they came from, ``"table"`` (:func:`ngcrack.io.tables.zone_table`) or ``"solve"``, and
    ``error``, the relative accuracy of both (the table's stated
    :data:`ngcrack.io.tables.ZONE_ACCURACY`, or the solve's)."""

    Lambda: float
    opening_norm: float
    source: str
    error: float = 0.0

    @property
    def g(self) -> float:
        """The paper's g = delta_f/(2 h eps_inf) of (6.7)."""
        return 0.5 * self.opening_norm


def _table_response(table, peclet, strain, lc_over_h, faces) -> ZoneResponse:
    from ..io.tables import ZONE_ACCURACY

    lam, opening = table(peclet, strain, lc_over_h)
    return ZoneResponse(lam, opening, "table", ZONE_ACCURACY[faces])


def zone_response(peclet, strain, lc_over_h, poisson_ratio, *, faces, condition,
                  use_table: bool = True) -> ZoneResponse:
    """Lambda and delta_f/(h eps_inf) with the cohesive zone: from the shipped zone table
    where it covers the point (seconds for a whole data file), else by a direct solve."""
    table = _zone_table(faces, condition) if use_table else None
    if table is not None and table.covers(peclet, strain, lc_over_h, poisson_ratio):
        return _table_response(table, peclet, strain, lc_over_h, faces)
    result = _zone_solve(peclet, strain, lc_over_h, poisson_ratio, faces, condition)
    return ZoneResponse(result.J_over_Je, result.delta_tip_norm, "solve", _solve_error(result))


def lambda_zone(peclet, strain, lc_over_h, poisson_ratio, *, faces, condition,
                use_table: bool = True) -> float:
    """Lambda(Pe, eps_inf, l_c/h, nu) = J*_tip/J_e with the paper's cohesive zone (the zone
    table where it covers the point, else a direct solve)."""
    return zone_response(peclet, strain, lc_over_h, poisson_ratio, faces=faces, condition=condition,
                         use_table=use_table).Lambda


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
            return lc, _table_response(table, peclet, strain, lc, faces)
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
            return math.exp(x), ZoneResponse(result.J_over_Je, opening, "solve", _solve_error(result))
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


class LinearTheory:
    """The paper's linear poroelastic strip (Sections 2-6) at one (nu, faces, condition).

    Lambda from the shipped tables where they cover a point, else from direct solves
    (``use_table=False``: the zone rows always by direct solves); applied strains up to
    :data:`MAX_STRAIN` (small strains).
    """

    name = "linear poroelastic theory"
    max_strain = MAX_STRAIN
    cohesive_zone = True

    def __init__(self, *, poisson_ratio: float, faces: str = "immersed", condition: str = "stress",
                 use_table: bool = True):
        check_choice("faces", faces, FACES)
        check_choice("condition", condition, CONDITIONS)
        self.poisson_ratio, self.faces, self.condition = float(poisson_ratio), faces, condition
        self.use_table = use_table
        self._solved: dict[float, tuple[float, str]] = {}  # Pe -> Lambda of a direct solve, once per Pe

    def check(self, strain: float) -> str | None:
        """Why this theory cannot take a row at applied strain ``strain``, or ``None``."""
        if strain > self.max_strain:
            from ..inputs.strip import GEL_STRETCH

            return (f"{strain:g} exceeds {self.max_strain:g}, beyond the reach of the linear poroelastic "
                    "theory (small strains); the finite-strain gel law takes strains up to "
                    f"{GEL_STRETCH[1] - 1:g}: name the gel in the material file (law = \"gel\" with N_Omega and "
                    "chi, or with shear_modulus, poisson_ratio and molecular_volume)")
        return None

    def check_peclet(self, peclet: float, experiment=None) -> str | None:
        """``None``: the tables and the closed-form limits cover every Pe > 0."""
        return None

    def applied_J(self, experiment, strain: float) -> float:
        """J_e = 4 G eps_inf^2 h (J/m^2) (3.4) of ``experiment`` (an :class:`ngcrack.studies.units.Experiment`)."""
        return experiment.applied_J(strain)

    def no_zone(self, peclet, strain=None):
        """``(Lambda, source)`` arrays without a zone at ``peclet`` (:func:`lambda_no_zone`; ``strain``
        does not enter); a direct solve (nu outside the table) is made once per Pe and kept."""
        pe = np.atleast_1d(np.asarray(peclet, dtype=float))
        table = _lambda_table(self.condition)
        if table is not None and table.covers(1.0, self.poisson_ratio):
            return lambda_no_zone(pe, self.poisson_ratio, faces=self.faces, condition=self.condition)
        for p in {float(x) for x in pe} - set(self._solved):
            value, source = lambda_no_zone(p, self.poisson_ratio, faces=self.faces, condition=self.condition)
            self._solved[p] = (float(value[0]), str(source[0]))
        return (np.array([self._solved[float(x)][0] for x in pe]),
                np.array([self._solved[float(x)][1] for x in pe]))

    def no_zone_error(self, peclet: float, source: str, strain=None) -> float:
        """Relative accuracy of :meth:`no_zone`'s Lambda: the table's stated
        :data:`ngcrack.io.tables.ACCURACY`; beyond the Pe grid (``"limit"``) the larger of that and
        the table end's distance from the closed-form limit (Lambda approaches its limit
        monotonically there); :data:`SOLVE_ACCURACY` for a direct solve."""
        from ..io.tables import ACCURACY

        if source == "solve":
            return SOLVE_ACCURACY
        error = ACCURACY[self.condition]
        table = _lambda_table(self.condition)
        if source == "limit" and table is not None and table.covers(1.0, self.poisson_ratio):
            lo, hi = table.pe_range
            end = lo if peclet < lo else hi
            slow, fast = limits(self.poisson_ratio, self.condition)
            at_end = float(table(self.faces, end, self.poisson_ratio))
            error = max(error, abs(at_end / (slow if peclet < lo else fast) - 1.0))
        return error

    def zone(self, peclet: float, strain: float, lc_over_h: float) -> ZoneResponse:
        """Lambda and the opening with the cohesive zone (:func:`zone_response`)."""
        return zone_response(peclet, strain, lc_over_h, self.poisson_ratio, faces=self.faces,
                             condition=self.condition, use_table=self.use_table)

    def cohesive_length(self, peclet: float, strain: float, opening_norm: float) -> tuple[float, ZoneResponse]:
        """l_c/h of an observed opening delta_f/(h eps_inf) (:func:`fit_cohesive_length`)."""
        return fit_cohesive_length(peclet, strain, opening_norm, self.poisson_ratio, faces=self.faces,
                                   condition=self.condition, use_table=self.use_table)

    def opening_slope(self, peclet: float, strain: float, lc_over_h: float, response: ZoneResponse,
                      step: float = 0.01) -> float:
        """d ln delta_f/d ln l_c at ``lc_over_h`` (about 0.5 for small zones, Fig. 14): a central
        difference over ln l_c +- ``step`` on the zone table when ``response`` came from it (the
        step kept inside its l_c range), else two direct solves."""
        table = _zone_table(self.faces, self.condition) if response.source == "table" else None
        if table is not None:
            lo, hi = table.range("lc")
            a, b = max(lc_over_h * math.exp(-step), lo), min(lc_over_h * math.exp(step), hi)
            return math.log(table(peclet, strain, b)[1] / table(peclet, strain, a)[1]) / math.log(b / a)
        up = self.zone(peclet, strain, lc_over_h * math.exp(step)).opening_norm
        down = self.zone(peclet, strain, lc_over_h * math.exp(-step)).opening_norm
        return math.log(up / down) / (2 * step)
