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
from dataclasses import asdict, dataclass, field
from importlib import resources

from .validation import check, check_bool, check_choice, check_radii, check_range

__all__ = ["Discretization", "SheetDiscretization", "TipDiscretization", "INVERSES", "TIP_PATCH", "TOLERANCE_RANGE",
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

_FLOATS = ("Pe_low", "Pe_high", "tol", "tip_depth", "error", "maxh", "wake_depth")
TABLE_KNOBS = ("wake", "tip_depth", "maxh", "wake_depth")
"""The Discretization fields a row of the table sets besides the order."""


@functools.lru_cache(maxsize=1)
def _table_text() -> str:
    return resources.files(__package__).joinpath(TOLERANCE_TABLE).read_text()


def tolerance_table() -> list[dict]:
    """The rows of the tolerance table: model, condition, faces, zone ("none"), lc, the Pe
    band [Pe_low, Pe_high], tol, the chosen order and :data:`TABLE_KNOBS` (wake, tip_depth,
    maxh, wake_depth), the measured error (the larger at the band's two ends) and ndof."""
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
    """

    tol: float
    source: str
    settings: dict = field(default_factory=dict)
    table_tol: float | None = None
    peclet_band: tuple[float, float] | None = None
    measured_error: float | None = None
    ndof: int | None = None
    note: str = ""

    def summary(self) -> dict:
        """The JSON object ``tol_choice`` of ``ngcrack run --json``."""
        out: dict = {"source": self.source, **self.settings}
        if self.source == "table":
            out.update({"table_tol": self.table_tol, "Pe_band": list(self.peclet_band or ()),
                        "measured_error": self.measured_error, "ndof": self.ndof})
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


def tolerance_choice(problem, tol: float = DEFAULT_TOLERANCE) -> ToleranceChoice:
    """The cheapest discretisation measured (``benchmarks/tolerance_table.py``) to meet ``tol``
    on J*/J_e (3.6), or J*_tip (5.8) with a zone, for ``problem``, with a safety factor 3 at the
    two measured Pe decades around its Pe.

    ``ValueError`` for ``tol`` outside :data:`TOLERANCE_RANGE`, or tighter than what the table
    holds for the problem's case (the message gives the allowed range).  Cases the table does not
    hold (the crack-tip model, Pe outside the measured decades, a zone in plane strain or with
    l_c/h farther than :data:`ZONE_LC_DECADES` from a measured one) get ``source = "default"``:
    ``Discretization()``."""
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
                           ndof=r["ndof"])


@dataclass(frozen=True, kw_only=True)
class SheetDiscretization:
    """Discretisation of the 3D sheet (:class:`ngcrack.SheetProblem`): the strip's 2D mesh
    (:class:`Discretization`'s mesh settings) extruded in x3 into prisms (hexahedra where
    RefineHP leaves quadrilaterals) over layers graded toward the free face.

    Parameters
    ----------
    order
        Order of mu (H1); the displacement has ``order + displacement_offset``.  3 (measured,
        benchmarks/results/sheet_convergence.csv, against order 4/5: 8e-6 at t/h = 0.02, Pe = 1
        and 1.5e-4 at t/h = 0.2, Pe = 10 (order 2/3: 1e-4 and 1.7e-3); at t/h = 1, Pe = 20, where
        order 4/5 needs 20 GiB, orders 2/3 and 3/4 differ by 2.7e-3, i.e. 3/4 is about 2.5e-4 off
        at the ratio of the second case; the x3 layers (thinnest doubled or halved) move J*/J_e
        by at most 7e-6).
    displacement_offset
        1 or 2.
    surface_layer
        The thinnest x3 layer, at the free face x3 = t/2, as a fraction of min(l_ss, t/2).
    layer_ratio
        Thickness ratio of a layer to the one below it (toward the mid-plane they grow; none is
        thicker than t/6).  Measured in three cases (sheet_convergence.csv): ``surface_layer``
        0.0625 ... 0.25 with ratio 0.5 ... 0.3 move the thickness mean by at most 7e-6 and the
        mid-plane value by at most 7e-4 (it is the mean over the layer at the mid-plane).
    max_layers
        At most this many layers over the half-thickness.
    maxh, tip_maxh, tip_patch, tip_levels, tip_depth, tip_factor, length, jintegral_radii
        The 2D strip mesh's settings (:class:`Discretization`).  ``tip_patch`` as there: by
        default a circle of :data:`TIP_PATCH` h around the tip for a cohesive zone where l_ss > h
        (Pe < 1); measured on the thin sheet (t/l_c = 0.2, Pe = 0.3; benchmarks/sheet_zone.py
        --part patch), J*_tip against the plane-stress strip: order 2, both zones, 1.8e-3 off
        without it (flagged ``J_tip_domain_mismatch``), 1.9e-4 and 1.8e-4 with it (impermeable,
        permeable); order 3 3.4e-4 off without it (not flagged) and 6.7e-5 with it.
    supg, inverse
        As for :class:`Discretization`.
    memory_limit_gib
        A solve whose estimated memory (:func:`ngcrack.models.sheet.memory_estimate`) exceeds
        this, or the machine's available memory, is refused before it starts.
    """

    order: int = 3
    displacement_offset: int = 1
    surface_layer: float = 0.125
    layer_ratio: float = 0.4
    max_layers: int = 8
    maxh: float = 0.5
    tip_maxh: float | None = 0.05
    tip_patch: float | str | None = None
    tip_levels: int | None = None
    tip_depth: float = 1e-3
    tip_factor: float = 0.3
    length: float = 40.0
    jintegral_radii: tuple[float, ...] = (0.3, 0.5, 0.8)
    supg: bool = True
    inverse: str = "auto"
    memory_limit_gib: float = 10.0

    def __post_init__(self):
        check("order", self.order)
        check("displacement_offset", self.displacement_offset)
        check("surface_layer", self.surface_layer)
        check("layer_ratio", self.layer_ratio)
        check("max_layers", self.max_layers)
        check("memory_limit_gib", self.memory_limit_gib)
        object.__setattr__(self, "jintegral_radii", self.plane().jintegral_radii)
        check_bool("supg", self.supg)
        check_choice("inverse", self.inverse, INVERSES)

    def plane(self) -> Discretization:
        """The 2D strip discretisation whose mesh is extruded (its mesh settings; its order is
        this one's, unused by the mesh)."""
        return Discretization(order=self.order, maxh=self.maxh, tip_maxh=self.tip_maxh,
                              tip_levels=self.tip_levels, tip_depth=self.tip_depth,
                              tip_factor=self.tip_factor, wake="off", ligament_layers="off",
                              length=self.length, jintegral_radii=self.jintegral_radii, tip_patch=self.tip_patch,
                              supg=self.supg, inverse=self.inverse)

    def resolved_displacement_offset(self, zone: str | None = None) -> int:
        return self.displacement_offset

    def to_dict(self) -> dict:
        d = asdict(self)
        d["jintegral_radii"] = list(self.jintegral_radii)
        return d


@dataclass(frozen=True, kw_only=True)
class TipDiscretization:
    """Discretisation settings of the crack-tip model (:class:`ngcrack.problems.TipProblem`).

    Lengths in units of l_ss.  The mesh (``geometry/tip.toml``) is graded
    geometrically: half circles at radii 0.25 * ring_ratio^k up to ``radius``, each
    half annulus with elements of ``size_ratio`` times its outer radius, then
    ``tip_levels`` RefineHP levels toward the tip.

    Parameters
    ----------
    order
        Polynomial order p of the chemical potential (H1); the displacement has
        order p + ``displacement_offset``.  1 <= p <= 10.
    displacement_offset
        Displacement order minus ``order``, 1 or 2; ``None`` takes 1 (with or without
        the zone: unlike the strip's, the tip model's default was not changed to 2,
        which costs 1.3x the dofs, because its zone results were measured with 1).
    radius
        Disc radius R / l_ss (R / max(l_c, l_ss) with a zone) where the K-field is
        imposed.  Truncating the disc is a discretisation error that falls like l_ss/R
        (benchmarks/tip_radius.py: |K_I/K_e error| * R / l_ss = 0.04-0.42 over nu in
        [0, 0.45], both conditions); the default leaves at most 4e-4.  With a cohesive
        zone the solve also runs on 10 R and extrapolates (``radius_extrapolation``);
        with a zone longer than R l_ss / max(l_c, l_ss) (l_c/l_ss > 1e3 at the default)
        the extrapolation's inner disc is raised to l_c^2/l_ss, or the largest whose outer
        disc meshes (:func:`ngcrack.models.tip.asymptotic_radius`).
    ring_ratio
        Radius ratio of successive half circles (1.2 to 8).
    size_ratio
        Element size / outer radius of each half annulus (0.05 to 2).
    tip_levels
        Geometric refinement levels at the tip, 0 to 40.
    tip_factor
        Size ratio between successive refinement layers (0 < factor < 1).
    jintegral_radii
        Radii r1 / l_ss of the J* weights q = (1 - r^2/r1^2)^4; at least two, each
        below radius/2.  Circles of these radii are added to the mesh.  ``None``:
        (0.5, 2, 8) for radius >= 32, else radius * (1/64, 1/16, 1/4).
    zone_jintegral_radii
        The J* radii / l_c used instead when a cohesive zone is longer than l_ss
        (l_c/l_ss > 1): beyond a few l_c the domains cross the thin solvent layers along
        the zone and the faces, which the mesh does not resolve (measured at l_c/l_ss =
        1e3, order 4: radii (0.5, 2, 8) l_c gave domain J*/J_e 0.0191, 0.0146, -0.0233
        against J*_tip 0.0191; (1/64, 1/16, 1/4) l_c agree with J*_tip to 5e-6).
    face_layers
        ``"auto"`` (with a cohesive zone), ``"on"``, ``"off"``: geometric layers toward
        x2 = 0 (RefineHP on the face edges, factor ``tip_factor``) along the whole crack
        face and ligament, for the solvent layers of thickness ~ sqrt(l_ss |x1|) that the
        permeable zone draws from the bulk along the zone and that trail the tip along the
        faces.  Measured at l_c/l_ss = 1e3: without them J*/J_e was 0.0200, 0.0188, 0.0175
        at orders 4, 5, 7 (14 % above the converged 0.0161) and did not converge.
    face_layer_depth, face_layer_radius
        The number of layers: the thinnest, at r = ``face_layer_radius`` max(l_c, l_ss),
        is at most ``face_layer_depth`` sqrt(l_ss r) (measured at 1e3, order 4: 3 layers,
        sized at r = l_c, and 4, at r = 4 l_c, give J*/J_e within 2e-6).
    radius_extrapolation, extrapolation_ratio
        ``"auto"`` (with a cohesive zone), ``"on"``, ``"off"``: solve on the discs R and
        ``extrapolation_ratio`` R and extrapolate J*_tip (through delta_f), the domain J*
        and delta_f linearly in 1/R to R = infinity.  With a zone the K-field on the arc
        misses the far field's r^(-1/2) term (the zone shifts the apparent tip), an error
        in J*/J_e of ~ 0.1-0.4 l_c/R that is large against J*/J_e ~ 1e-3 at l_c/l_ss =
        1e5 (measured at 1e3: J*/J_e = 0.018566, 0.016486, 0.016161, 0.016124 at R = 1e2,
        1e3, 1e4, 1e5).  The bar of the extrapolation is in ``Result.diagnostics
        ["radius_extrapolation"]["error"]``, and a bar above 1e-3 of J* is flagged
        (``J_radius_unresolved``).  Where the disc of 10 R cannot carry the face layers
        (hanging nodes) the next conforming one of 30 R, 100 R, 50 R, ... (at most 1e6,
        and 1e11 l_ss) is taken, and failing all, the discs R/10 and R.  The bar is 0.3
        times the correction when the inner disc is at least max(1e3, l_c/l_ss)
        max(l_c, l_ss), else 2 times (l_c/l_ss = 1e5: 1e4 l_c was not asymptotic, 1e5 is).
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
    radius: float = 1000.0
    ring_ratio: float = 2.0
    size_ratio: float = 0.5
    tip_levels: int = 10
    tip_factor: float = 0.2
    jintegral_radii: tuple[float, ...] | None = None
    zone_jintegral_radii: tuple[float, ...] = (1 / 64, 1 / 16, 1 / 4)
    face_layers: str = "auto"
    face_layer_depth: float = 0.25
    face_layer_radius: float = 1.0
    radius_extrapolation: str = "auto"
    extrapolation_ratio: float = 10.0
    supg: bool = True
    inverse: str = "auto"

    def face_layer_levels(self, problem) -> int:
        """Geometric layers toward x2 = 0 along the whole crack face and ligament (RefineHP
        levels; 0: none).  As many as make the thinnest layer at r = ``face_layer_radius``
        max(l_ss, l_c) at most ``face_layer_depth * sqrt(l_ss r)``, the thickness of the
        solvent layer along the zone and the faces there; the same number on every face
        segment (where it changes RefineHP leaves hanging nodes).  ``face_layers``:
        ``"auto"`` makes them with a cohesive zone."""
        if self.face_layers == "off" or (self.face_layers == "auto" and not getattr(problem, "cohesive", False)):
            return 0
        unit = problem.largest_length
        lss, r = problem.l_ss / unit, self.face_layer_radius
        thinnest = self.face_layer_depth * math.sqrt(lss * r)
        return int(min(40, max(1, math.ceil(math.log(thinnest / (self.size_ratio * r)) / math.log(self.tip_factor)))))

    def resolved_extrapolation_ratio(self, problem) -> float | None:
        """R / R_inner of the Richardson extrapolation R -> infinity (``None``: off);
        ``radius_extrapolation = "auto"`` extrapolates with a cohesive zone."""
        on = self.radius_extrapolation == "on" or (self.radius_extrapolation == "auto"
                                                   and getattr(problem, "cohesive", False))
        return self.extrapolation_ratio if on else None

    def jintegral_radii_for(self, problem) -> tuple[float, ...]:
        """The J* radii in the model's length unit: ``zone_jintegral_radii`` (times l_c)
        when a cohesive zone is longer than l_ss, else ``jintegral_radii``."""
        lc = getattr(problem, "lc_over_lss", None)
        if lc is not None and lc > 1.0:
            return self.zone_jintegral_radii
        assert self.jintegral_radii is not None  # __post_init__ replaced None by the default radii
        return self.jintegral_radii

    def __post_init__(self):
        check("order", self.order)
        if self.displacement_offset is not None:
            check("displacement_offset", self.displacement_offset)
        check("radius", self.radius)
        check("ring_ratio", self.ring_ratio)
        check("size_ratio", self.size_ratio)
        check("tip_levels", self.tip_levels)
        check("tip_factor", self.tip_factor)
        check_choice("face_layers", self.face_layers, ("auto", "on", "off"))
        check_range("face_layer_depth", self.face_layer_depth, low=0, high=10, low_open=True)
        check_choice("radius_extrapolation", self.radius_extrapolation, ("auto", "on", "off"))
        check_range("extrapolation_ratio", self.extrapolation_ratio, low=2, high=100)
        check_range("face_layer_radius", self.face_layer_radius, low=0, high=self.radius, low_open=True)
        object.__setattr__(self, "zone_jintegral_radii",
                           check_radii("zone_jintegral_radii", self.zone_jintegral_radii,
                                       high=self.radius / 2, what="(0, radius/2)"))
        if self.jintegral_radii is None:
            scale = 1.0 if self.radius >= 32 else self.radius / 32
            object.__setattr__(self, "jintegral_radii", tuple(scale * r for r in (0.5, 2.0, 8.0)))
        radii = check_radii("jintegral_radii", self.jintegral_radii, high=self.radius / 2,
                            what="(0, radius/2)")
        object.__setattr__(self, "jintegral_radii", radii)
        object.__setattr__(self, "radius", float(self.radius))
        check_bool("supg", self.supg)
        check_choice("inverse", self.inverse, INVERSES)

    def resolved_displacement_offset(self, zone: str | None = None) -> int:
        """Displacement order minus ``order`` (see ``displacement_offset``)."""
        return 1 if self.displacement_offset is None else self.displacement_offset

    def resolved_tip_levels(self, smallest_length: float = 1.0) -> int:
        """The tip refinement levels (given explicitly here)."""
        return self.tip_levels

    def to_dict(self) -> dict:
        d = asdict(self)
        d["jintegral_radii"] = list(d["jintegral_radii"])
        if "zone_jintegral_radii" in d:
            d["zone_jintegral_radii"] = list(d["zone_jintegral_radii"])
        return d
