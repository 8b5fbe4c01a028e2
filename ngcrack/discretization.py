"""How a problem is discretised: element order, tip refinement, domain length, J* domains.

Kept apart from the problem (the physics) so that convergence studies vary one
without touching the other.  Defaults come from the studies in ``benchmarks/``
(see the README's table).  :func:`tolerance_choice` and :meth:`Discretization.for_tolerance`
pick the cheapest discretisation measured to meet an accuracy on J*/J_e (3.6), (5.8) from the
table that ``benchmarks/tolerance_table.py`` writes (``ngcrack/tolerance_table.csv``): what
``ngcrack run --tol`` solves with.
"""

from __future__ import annotations

import csv
import functools
import math
from dataclasses import asdict, dataclass, field, replace
from importlib import resources

from .validation import check, check_bool, check_choice, check_radii, check_range

__all__ = ["Discretization", "INVERSES", "TIP_PATCH", "TOLERANCE_RANGE", "TIP_FIT_ORDER", "TIP_FIT_DEPTH",
           "tip_fit_discretizations",
           "check_tolerance", "DEFAULT_TOLERANCE", "ToleranceChoice", "tolerance_choice", "tolerance_table",
           "tolerance_table_header"]

INVERSES = ("auto", "umfpack", "pardiso")
"""Direct solvers for the nonsymmetric systems.  ``auto`` takes pardiso when NGSolve
has it (with ``mkl`` installed) and umfpack otherwise.  Cholesky-type inverses are
not offered: they return wrong answers on nonsymmetric matrices without an error."""


@dataclass(frozen=True, kw_only=True)
class Discretization:
    """Discretisation settings.

    Parameters
    ----------
    order
        Polynomial order p of the chemical potential (H1); the displacement has
        order p + ``displacement_offset``.  1 <= p <= 10.
    displacement_offset
        Displacement order minus ``order``, 1 or 2; ``None`` takes 1 without a
        cohesive zone and 2 with one.  The zone's J*_tip comes from the opening at one
        point (5.8), (5.10), which converges more slowly in order than the domain J*:
        measured at Pe = 1e4, immersed, l_c/h = 1e-5, orders 4 -> 5 -> 6 moved
        J*_tip/J_e by 2.3e-4, 3.3e-5 with offset 1 and by 2.9e-4, 1.1e-5 with offset 2
        (with the ligament layers; 2.0e-5, 3e-7 with the crack-face layers too), for
        1.3x the dofs of offset 1 at the same order.
    maxh
        Element size in the unstretched core around the tip, in units of h.
    tip_maxh
        Element size at the tip vertex before the geometric refinement
        (``None``: ``maxh``); Netgen grades the mesh from it to ``maxh``.
        With ``tip_factor`` 0.3 (measured, benchmarks/defaults.py): at order 5
        J*/J_e at Pe = 1e4 moved from 4e-5 to 5e-6 off the converged value in
        plane stress and from 2e-4 to 1.4e-5 in plane strain, where
        ``tip_maxh = None, tip_factor = 0.2`` converged in order only slowly.
    tip_patch
        Radius r/h of a half circle around the tip that the mesh follows, so that the elements
        at the tip, which ``Mesh.RefineHP`` copies at every refinement level, are meshed from that
        circle alone and are the same whatever the rest of the strip; ``"off"``: none; ``None``
        (the default): :data:`TIP_PATCH` for a cohesive zone where the strip's ends depend on Pe
        (l_ss > h: they lie 40 l_ss from the tip), none elsewhere (where the ends do not depend
        on Pe the whole mesh is the same at every Pe; without a zone J* comes from the domains,
        which the patch moved by less than 6e-6 in the cases below).  Why:
        without it the patch changed with the strip's length, and the cohesive zone's J*_tip, a
        point value of the opening (5.8), (5.10), with it; measured (benchmarks/tip_patch.py), the
        impermeable zone at l_c/h = 1e-5, order 4, Pe = 0.15 ... 0.7, tip sizes 0.04-0.06 h,
        lengths 40-80, against order 6 with it: up to 3.0e-3 off without the circle, at most
        1.4e-5 with it, while the domain J* was within 6e-6 either way.
        Not everywhere, because where the mesh does not change with Pe its patch is measured as it
        is (the tolerance table at Pe >= 1), and the circle costs about 8 % more dofs at the same
        order and, at Pe = 1e6, l_c/h = 1e-5, made order 2 1.1e-3 off where the patch without it
        gives 1.9e-4 (order 3: 1.1e-4 against 1.6e-4).  A number below the smallest of
        ``jintegral_radii`` forces it.
    tip_levels
        Geometric refinement levels at the tip; ``None`` chooses them from the
        problem so that the tip elements reach ``tip_depth`` times the smallest
        physical length (h, l_ss).
    tip_depth
        See ``tip_levels``.
    tip_factor
        Size ratio between successive refinement layers (0 < factor < 1).
    wake
        Geometric layers along the crack face behind the tip (over the length
        ``wake`` of ``geometry/strip.toml``) down to ``wake_depth * l_ss``, for the
        solvent boundary layer of thickness ~ sqrt(l_ss |x1|) that trails a fast
        crack; only made when l_ss < h.  ``"auto"`` makes them in plane strain,
        where they are needed (measured at Pe = 1e5, immersed: J* path dependence
        1e-5 without, 5e-7 with, and the error in J*/J_e from 2.7e-4 to 8e-5), and
        with a cohesive zone, whose J*_tip from one point of the opening they make
        converge in order (Pe = 1e4, immersed, l_c/h = 1e-5: successive orders 5 ->
        6 -> 7 within 3e-7 with them, wandering by 1e-5 without), but not in plane
        stress without a zone, where they change J*/J_e by less than 5e-5 at twice
        the cost.  ``"on"``/``"off"`` force them.
    wake_depth
        See ``wake``.
    ligament_layers
        The same geometric layers on the ligament ahead of the tip (over the length
        ``ahead`` of ``geometry/strip.toml``, down to ``wake_depth * l_ss``), for the
        layer of solvent that a solvent-permeable cohesive zone draws from the bulk
        along the ligament (thickness ~ sqrt(l_ss x1)).  ``"auto"`` makes them for the
        permeable zone when l_ss < h: measured at Pe = 1e6, l_c/h = 1e-5, order 5,
        J*/J_e is 1.2e-4 off without them and 1e-5 with them.  ``"on"``/``"off"``
        force them.
    length
        Each end of the strip lies ``length * max(h, l_ss)`` from the tip, except the left
        end behind impermeable faces without a permeable zone, which lies ``length * h``
        behind it (the wake is drained there: ``ngcrack.models.strip.drained_wake``).
    jintegral_radii
        Radii r1/h of the J* weights q = (1 - r^2/r1^2)^4; at least two, each
        inside the strip (r1 < h), so that every result carries the spread of J*
        over domains.
    supg
        Streamline-upwind Petrov-Galerkin stabilisation of the diffusion equation.
    inverse
        Direct solver, one of :data:`INVERSES`.
    tol
        The accuracy on J*/J_e this discretisation is meant to meet (:meth:`for_tolerance` sets
        it; ``None``: none stated).  With a cohesive zone, a result whose J*_tip and domain J*
        differ by more than it carries the flag ``tol_unverified``
        (:func:`ngcrack.checks.result_flags`).  Not a setting of the mesh or the spaces.
    """

    order: int = 5
    displacement_offset: int | None = None
    maxh: float = 0.5
    tip_maxh: float | None = 0.05
    tip_patch: float | str | None = None
    tip_levels: int | None = None
    tip_depth: float = 1e-3
    tip_factor: float = 0.3
    wake: str = "auto"
    wake_depth: float = 0.1
    ligament_layers: str = "auto"
    length: float = 40.0
    jintegral_radii: tuple[float, ...] = (0.3, 0.5, 0.8)
    supg: bool = True
    inverse: str = "auto"
    tol: float | None = None

    def __post_init__(self):
        check("order", self.order)
        if self.tol is not None:
            object.__setattr__(self, "tol", check_tolerance(self.tol))
        if self.displacement_offset is not None:
            check("displacement_offset", self.displacement_offset)
        check("maxh", self.maxh)
        if self.tip_maxh is not None:
            check("tip_maxh", self.tip_maxh, key="maxh", high=self.maxh)
        if self.tip_levels is not None:
            check("tip_levels", self.tip_levels)
        check("tip_depth", self.tip_depth)
        check("tip_factor", self.tip_factor)
        check_choice("wake", self.wake, ("auto", "on", "off"))
        check("wake_depth", self.wake_depth)
        check_choice("ligament_layers", self.ligament_layers, ("auto", "on", "off"))
        check("length", self.length)
        radii = check_radii("jintegral_radii", self.jintegral_radii, high=1, what="(0, 1)")
        object.__setattr__(self, "jintegral_radii", radii)
        if isinstance(self.tip_patch, str):
            check_choice("tip_patch", self.tip_patch, ("off",))
        elif self.tip_patch is not None:
            check_range("tip_patch", self.tip_patch, low=0.0, high=min(radii), low_open=True, high_open=True,
                        why=f"below the smallest J* radius {min(radii):g} (jintegral_radii), in units of h")
        check_bool("supg", self.supg)
        check_choice("inverse", self.inverse, INVERSES)

    def resolved_tip_levels(self, smallest_length: float) -> int:
        """Refinement levels that bring the tip elements below tip_depth * smallest_length."""
        if self.tip_maxh is not None:
            check_range("tip_maxh", self.tip_maxh, low=0, high=self.maxh, low_open=True)
        if self.tip_levels is not None:
            return self.tip_levels
        target = self.tip_depth * min(1.0, smallest_length)
        return max(1, math.ceil(math.log(target / self.tip_size) / math.log(self.tip_factor)))

    @property
    def tip_size(self) -> float:
        """Element size at the tip before the geometric refinement."""
        return self.maxh if self.tip_maxh is None else self.tip_maxh

    def resolved_wake_levels(self, diffusion_length: float, condition: str, zone: str | None = None) -> int:
        """Layers along the crack face: down to wake_depth * l_ss; none when l_ss >= h."""
        wanted = self.wake == "on" or (self.wake == "auto" and (condition == "strain" or zone is not None))
        return self._layer_levels(diffusion_length) if wanted else 0

    def resolved_tip_patch(self, diffusion_length: float, zone: str | None) -> float | None:
        """The radius of the circle around the tip (see ``tip_patch``), or ``None``."""
        if self.tip_patch is None:
            return TIP_PATCH if zone is not None and diffusion_length > 1.0 else None
        return None if self.tip_patch == "off" else float(self.tip_patch)

    def resolved_displacement_offset(self, zone: str | None) -> int:
        """Displacement order minus ``order`` (see ``displacement_offset``)."""
        if self.displacement_offset is not None:
            return self.displacement_offset
        return 1 if zone is None else 2

    def resolved_ligament_levels(self, diffusion_length: float, zone: str | None) -> int:
        """Layers along the ligament (see ``ligament_layers``); none when l_ss >= h."""
        wanted = self.ligament_layers == "on" or (self.ligament_layers == "auto" and zone == "permeable")
        return self._layer_levels(diffusion_length) if wanted else 0

    def _layer_levels(self, diffusion_length: float) -> int:
        """Geometric layers from the tip size down to wake_depth * l_ss; none when l_ss >= h."""
        if diffusion_length >= 1.0:
            return 0
        target = self.wake_depth * diffusion_length
        return max(1, math.ceil(math.log(target / self.tip_size) / math.log(self.tip_factor)))

    def to_dict(self) -> dict:
        d = asdict(self)
        d["jintegral_radii"] = list(self.jintegral_radii)
        return d

    @classmethod
    def for_tolerance(cls, problem, tol: float = 1e-4, **overrides) -> Discretization:
        """The cheapest discretisation measured to meet ``tol`` on J*/J_e for ``problem``
        (:func:`tolerance_choice`), with ``overrides`` (any field) taking precedence.

        ``Discretization()`` itself is not changed by this: the API's default stays the one
        measured within 4.3e-5 of the converged J*/J_e at every case of benchmarks/defaults.py;
        ``ngcrack run`` uses this with ``--tol`` (default 1e-4)."""
        choice = tolerance_choice(problem, tol)  # checks tol
        return cls(**{**choice.settings, "tol": choice.tol, **overrides})


TIP_FIT_ORDER = 5
"""The lowest element order of the crack-tip fits' own solve (:func:`tip_fit_discretizations`)."""
TIP_FIT_DEPTH = 1e-4
"""The largest ``tip_depth`` of the crack-tip fits' own solve: its innermost elements lie below
1e-4 min(h, l_ss), so that the mu fits (windows from 2.5 innermost element sizes on) sit at
r << l_ss (:mod:`ngcrack.physics.tipwindows`)."""


def tip_fit_discretizations(base: Discretization) -> tuple[Discretization, Discretization]:
    """The two discretisations of the crack-tip fits (K_I, T, kappa, mu_tip, c1 of Section 4) of a
    run solved with ``base``: the fitted one, ``base`` with at least :data:`TIP_FIT_ORDER` and its
    tip graded to at most :data:`TIP_FIT_DEPTH` (``tip_levels`` cleared, ``tol`` None: it is chosen
    for the fits, not for J*/J_e), and its richer companion, one order more (at most 10) and the
    tip graded 10 times deeper, whose change of each fit is the discretisation part of the fit's
    error bar (:func:`ngcrack.analysis.tipfits.fit_tip_parameters` with ``richer``).  ``base``
    itself when it is already that fine (then the run's own solve is fitted)."""
    depth = min(base.tip_depth, TIP_FIT_DEPTH)
    fitted = base if (base.order >= TIP_FIT_ORDER and base.tip_levels is None and base.tip_depth <= TIP_FIT_DEPTH) \
        else replace(base, order=max(base.order, TIP_FIT_ORDER), tip_depth=depth, tip_levels=None, tol=None)
    richer = replace(fitted, order=min(fitted.order + 1, 10), tip_depth=fitted.tip_depth / 10, tol=None)
    return fitted, richer


TIP_PATCH = 0.1
"""The radius r/h of the default ``tip_patch``'s circle: twice the tip size 0.05 h, below the J* radii.
An exploratory run of benchmarks/tip_patch.py's 25 cases with 0.1 and 0.15, against the order-6
reference without a circle: 0.1 within 1.1e-5 in every case, 0.15 once 7.9e-5 off (not kept in
benchmarks/results; the file holds 0.1 against the reference with the circle)."""

TOLERANCE_RANGE = (1e-6, 1e-2)
"""The accuracies on J*/J_e that ``benchmarks/tolerance_table.py`` measures (1e-2 ... 1e-6)."""

DEFAULT_TOLERANCE = 1e-4
"""``ngcrack run --tol``'s default: the accuracy the defaults are measured for."""

TOLERANCE_TABLE = "tolerance_table.csv"
"""The table's file in the package, written by ``benchmarks/tolerance_table.py``."""

ZONE_LC_DECADES = 1.0
"""A zone row measured at l_c/h = l applies to cohesive lengths within this many decades of l
(the table measures l = 1e-2 and the paper's 1e-5: l_c/h in [1e-3, 1e-1] and [1e-6, 1e-4]);
elsewhere a zone problem keeps ``Discretization()``."""

TABLE_NU = 0.2414
"""The Poisson ratio of a row of a table without the column nu."""

_FLOATS = ("Pe_low", "Pe_high", "tol", "tip_depth", "error", "maxh", "wake_depth")
TABLE_KNOBS = ("wake", "tip_depth", "maxh", "wake_depth")
"""The Discretization fields a row of the table sets besides the order."""


@functools.lru_cache(maxsize=1)
def _table_text() -> str:
    return resources.files(__package__).joinpath(TOLERANCE_TABLE).read_text()


def tolerance_table() -> list[dict]:
    """The rows of the tolerance table: model, condition, faces, zone ("none"), lc, the Pe
    band [Pe_low, Pe_high], tol, the chosen order and :data:`TABLE_KNOBS` (wake, tip_depth,
    maxh, wake_depth), the measured error (the larger at the band's two ends), ndof and the
    Poisson ratio nu it was measured at."""
    return [dict(row) for row in _table_rows()]


def _table_rows() -> tuple[dict, ...]:
    """Every row of the table, parsed (:func:`_case_rows` of all its cases, in the table's order)."""
    return tuple(row for case in _table_lines()[1] for row in _case_rows(*case))


@functools.lru_cache(maxsize=1)
def _table_lines() -> tuple[list[str], dict[tuple[str, ...], list[str]]]:
    """The table's column names, and its data lines, unparsed, by case (model, condition, faces,
    zone)."""
    lines = [line for line in _table_text().splitlines() if line and not line.startswith("#")]
    by_case: dict[tuple[str, ...], list[str]] = {}
    for line in lines[1:]:
        by_case.setdefault(tuple(line.split(",", 4)[:4]), []).append(line)
    return lines[0].split(","), by_case


@functools.cache
def _case_rows(model: str, condition: str, faces: str, zone: str) -> tuple[dict, ...]:
    """The rows of one case, parsed once a process (a sweep asks at every point; parsing the
    whole table would cost 2 ms of a 0.45 s ``ngcrack run``, measured)."""
    header, by_case = _table_lines()
    rows = []
    for values in csv.reader(by_case.get((model, condition, faces, zone), [])):
        row: dict = dict(zip(header, values, strict=True))
        for key in _FLOATS:
            row[key] = float(row[key])
        row["order"], row["ndof"] = int(row["order"]), int(row["ndof"])
        row["lc"] = float(row["lc"]) if row["lc"] else None
        row["nu"] = float(row["nu"]) if row.get("nu") else TABLE_NU
        rows.append(row)
    return tuple(rows)


def tolerance_table_header() -> list[str]:
    """The table's comment lines: how it was made, the machine and the date."""
    return [line[1:].strip() for line in _table_text().splitlines() if line.startswith("#")]


@dataclass(frozen=True, kw_only=True)
class ToleranceChoice:
    """What the tolerance table chose for one problem.

    Parameters
    ----------
    tol
        The accuracy asked for on J*/J_e.
    source
        ``"table"``, or ``"default"`` where the case is not in the table (then ``settings`` is
        empty: ``Discretization()``; ``note`` says why).
    settings
        The Discretization fields the table sets (order and :data:`TABLE_KNOBS`).
    table_tol
        The tabulated tolerance used: the loosest one at most ``tol``.
    peclet_band
        The measured Pe band [Pe_low, Pe_high] holding the problem's Pe.
    measured_error
        The larger |J*/J_e - reference| of the choice at the band's two ends; the table requires
        3 times it to be at most ``table_tol``.
    ndof
        The larger of its dofs at the band's two ends.
    table_nu
        The measured Poisson ratios whose rows made the choice: the problem's, the two around it
        (the costlier row of the two), or the nearest one outside the measured range.
    verified
        False where the problem's nu lies outside the range measured for its case (``note`` says
        so): the nearest measured nu's choice, not measured at this nu.
    """

    tol: float
    source: str
    settings: dict = field(default_factory=dict)
    table_tol: float | None = None
    peclet_band: tuple[float, float] | None = None
    measured_error: float | None = None
    ndof: int | None = None
    table_nu: tuple[float, ...] = ()
    verified: bool = True
    note: str = ""

    def summary(self) -> dict:
        """The JSON object ``tol_choice`` of ``ngcrack run --json``."""
        out: dict = {"source": self.source, **self.settings}
        if self.source == "table":
            out.update({"table_tol": self.table_tol, "Pe_band": list(self.peclet_band or ()),
                        "measured_error": self.measured_error, "ndof": self.ndof, "table_nu": list(self.table_nu)})
            if not self.verified:
                out["verified"] = False
        if self.note:
            out["note"] = self.note
        return out


def check_tolerance(tol) -> float:
    """``tol`` as a float, or ``ValueError`` naming :data:`TOLERANCE_RANGE` (the accuracies the
    table measures)."""
    low, high = TOLERANCE_RANGE
    check_range("tol", tol, low=low, high=high,
                why="the accuracies on J*/J_e that benchmarks/tolerance_table.py measures")
    return float(tol)


def _rows_at_nu(rows: list[dict], nu: float, case: str) -> tuple[list[dict], tuple[float, ...], str]:
    """The rows of one case for the Poisson ratio ``nu``, the measured nu they come from, and a
    note where they are not verified there.  At a measured nu its rows; between two measured nu,
    for each Pe band and tolerance both hold, the costlier (more dofs, then higher order) of the
    two rows; outside the measured range the nearest nu's rows, with the note."""
    measured = sorted({r["nu"] for r in rows})
    at = {m: [r for r in rows if r["nu"] == m] for m in measured}
    exact = [m for m in measured if math.isclose(m, nu, rel_tol=0.0, abs_tol=1e-9)]
    if exact:
        return at[exact[0]], (exact[0],), ""
    if measured[0] < nu < measured[-1]:
        low = max(m for m in measured if m < nu)
        high = min(m for m in measured if m > nu)
        by_key = [{(r["Pe_low"], r["Pe_high"], r["tol"]): r for r in at[m]} for m in (low, high)]
        both = [key for key in by_key[0] if key in by_key[1]]
        return ([max(by_key[0][k], by_key[1][k], key=lambda r: (r["ndof"], r["order"])) for k in both],
                (low, high), "")
    nearest = min(measured, key=lambda m: abs(m - nu))
    where = f"nu = {measured[0]:g}" if len(measured) == 1 else f"nu in [{measured[0]:g}, {measured[-1]:g}]"
    return at[nearest], (nearest,), (f"{case}: the table is measured at {where}; nu = {nu:g} takes the "
                                     f"choice measured at nu = {nearest:g}")


def tolerance_choice(problem, tol: float = DEFAULT_TOLERANCE) -> ToleranceChoice:
    """The cheapest discretisation measured (``benchmarks/tolerance_table.py``) to meet ``tol``
    on J*/J_e (3.6), or J*_tip (5.8) with a zone, for ``problem``, with a safety factor 3 at the
    two measured Pe decades around its Pe.

    ``ValueError`` for ``tol`` outside :data:`TOLERANCE_RANGE`, or tighter than what the table
    holds for the problem's case (the message gives the allowed range).  Cases the table does not
    hold (the crack-tip model, Pe outside the measured decades, a zone in plane strain or with
    l_c/h farther than :data:`ZONE_LC_DECADES` from a measured one) get ``source = "default"``:
    ``Discretization()``.  The Poisson ratio: :func:`_rows_at_nu` (between two measured nu the
    costlier of their choices; outside the measured range the nearest one's, ``verified`` false)."""
    tol = check_tolerance(tol)

    def default(why: str) -> ToleranceChoice:
        return ToleranceChoice(tol=tol, source="default", note=f"{why}: the default discretisation")

    if getattr(problem, "model", None) != "strip":
        return default(f"the {getattr(problem, 'model', '?')} model is not in the tolerance table")
    zone = problem.zone or "none"
    rows = list(_case_rows("strip", problem.condition, problem.faces, zone))
    if zone != "none" and rows:
        measured = sorted({r["lc"] for r in rows})
        distance = {lc: abs(math.log10(problem.cohesive_length / lc)) for lc in measured}
        nearest = min(measured, key=distance.__getitem__)
        if distance[nearest] > ZONE_LC_DECADES * (1 + 1e-9):
            return default(f"the {zone} zone rows are measured at l_c/h = "
                           f"{', '.join(f'{lc:g}' for lc in measured)} and applied within "
                           f"{ZONE_LC_DECADES:g} decade of each; l_c/h = {problem.cohesive_length:g}")
        rows = [r for r in rows if r["lc"] == nearest]
    case = f"plane {problem.condition}, {problem.faces} faces, zone {zone}"
    if not rows:
        return default(f"{case} is not in the tolerance table")
    rows, table_nu, unverified = _rows_at_nu(rows, problem.poisson_ratio, case)
    pe = problem.peclet
    band = [r for r in rows if r["Pe_low"] <= pe <= r["Pe_high"]]
    if not band:
        bands = sorted({(r["Pe_low"], r["Pe_high"]) for r in rows})
        return default(f"{case}: Pe = {pe:g} is outside the Pe bands the table holds "
                       f"({', '.join(f'[{a:g}, {b:g}]' for a, b in bands)})")
    fits = [r for r in band if r["tol"] <= tol * (1 + 1e-9)]
    if not fits:
        tightest = min(r["tol"] for r in band)
        raise ValueError(f"tol = {tol!r} is tighter than the tolerance table holds for {case}, "
                         f"Pe = {pe:g}: allowed range [{tightest:g}, {TOLERANCE_RANGE[1]:g}]")
    loosest = max(r["tol"] for r in fits)
    r = min((r for r in fits if r["tol"] == loosest), key=lambda r: (r["ndof"], r["order"]))
    settings = {"order": r["order"], **{knob: r[knob] for knob in TABLE_KNOBS}}
    return ToleranceChoice(tol=tol, source="table", settings=settings, table_tol=loosest,
                           peclet_band=(r["Pe_low"], r["Pe_high"]), measured_error=r["error"],
                           ndof=r["ndof"], table_nu=table_nu, verified=not unverified, note=unverified)
