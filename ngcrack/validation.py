"""Allowed ranges of every numeric input, in one table, and the checks that enforce them.

:data:`RANGES` is the one place where a range is written down.  The dataclasses
(:class:`ngcrack.StripProblem`, :class:`ngcrack.TipProblem`, :class:`ngcrack.Discretization`,
:class:`ngcrack.TipDiscretization`) call :func:`check` in ``__post_init__``; the command line
builds them, so ``ngcrack run|sweep|convergence`` refuse the same values with the same
message (the option named instead of the parameter, exit status 2).

A refusal names the parameter, the value, the allowed range and, where the range is not the
mathematical one, why: each limit that is not a physical one comes from a measurement
(``benchmarks/edge_values.py``, the README's "Reliability" table), not a guess.

Types: a real number is an ``int``, ``float`` or any ``numbers.Real`` (numpy scalars too)
but not a ``bool``; an integer is a ``numbers.Integral`` but not a ``bool``.  Anything else
raises ``TypeError``; NaN and infinities raise ``ValueError``.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from typing import Any

__all__ = ["CONDITIONS", "FACES", "ZONES", "Range", "RANGES",
           "check", "check_range", "check_choice", "check_bool", "check_radii",
           "check_path", "range_text", "table_rows"]


CONDITIONS = ("stress", "strain")
"""Plane stress (sigma33 = 0, the paper's case) or plane strain (eps33 = 0)."""

FACES = ("immersed", "not-immersed")
"""Crack faces in equilibrium with a solution (mu = 0) or impermeable (zero flux)."""

SUPG_CAPS = ("element", "in-plane")
"""The extents that may cap SUPG's tau by its diffusive limit: an element's smallest in any
direction, or in x1, x2 alone (the 3D sheet's x3 layers left out)."""

ZONES = ("permeable", "impermeable")
"""Cohesive zones of Section 5: solvent-permeable (sigma_c = k delta - mu/Omega, solvent
stored and diffusing in the zone; nonlinear) or impermeable (sigma_c = k delta; linear)."""


@dataclass(frozen=True)
class Range:
    """An allowed interval: ``low``/``high`` inclusive unless ``low_open``/``high_open``
    (``None``: unbounded); ``integer`` for integers; ``why`` says where a limit that is
    not the mathematical one comes from (shown when a value is refused)."""

    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    integer: bool = False
    why: str = ""


RANGES: dict[str, Range] = {
    # -- StripProblem --------------------------------------------------------------------
    "peclet": Range(1e-10, 1e12, why=(
        "measured (benchmarks/edge_values.py, edge_study.py; both faces, 0 <= nu <= 0.45): from "
        "1e-10 to 1e12 J*/J_e is within 1.2e-4 of the closed-form slow/fast limits in plane "
        "stress (1.2e-5 at the slow end; the largest at Pe = 1e12, nu = 0), in plane strain "
        "within 5.1e-4 at Pe = 1e12; at Pe = 1e14 the tip refinement, which follows the "
        "diffusion length l_ss/h = 1/Pe down to 1e-3 l_ss, makes elements from h down to "
        "1e-17 h, and the linear solve fails (relative residual 0.1, ill-conditioned)")),
    "peclet_plane_strain": Range(1e-4, 1e12, why=(
        "in plane strain (benchmarks/edge_values.py): below Pe = 1e-4 J*/J_e depends "
        "on the strip length and the mesh (Pe = 1e-6: 0.73, 0.88, 0.96 for length 40, 160 and "
        "maxh 0.25, slow limit 0.659; Pe = 1e-5: off by 4e-3) because the strip, 40 l_ss = 40 h/Pe "
        "long, slides under its grip and is held in x1 only at its left end: the system is too "
        "badly conditioned for the direct solver, although its residual passes; at 1e-4 the "
        "results agree to 4e-5; the short drained wake that cured plane stress does not cure "
        "it (at 3e-5 the default and order 7 with a strip twice as long differ by 1.7e-4)")),
    "peclet_zone": Range(1e-5, 1e7, why=(
        "with a cohesive zone (benchmarks/edge_study.py, l_c/h = 1e-5, nu = 0 ... 0.45): "
        "at the slow end the strip, 40 l_ss = 40 h/Pe long with the zone on the whole ligament, "
        "is too badly conditioned: at Pe = 1e-10 J*_tip from the tip opening is 1.7e-3 to 3.4e-3 "
        "off the domain J* (impermeable zone), with the permeable zone J*_tip is 5e-3 off at 5e-7 "
        "and Newton stalls from 1e-7 on; at the fast end, Pe = 1e12, the impermeable zone gives "
        "J*_tip/J_e = 1.0003, above J_a/J_e = 1/(1 + 2 l_c/h), and Newton does not finish for the "
        "permeable one at 1e10 and 1e12 (within 400 s; it failed at 1e12 with l_c/h = 1e-8); "
        "the range is where the study and the zone tables (Pe 1e2 ... 5.6e6) verified it")),
    "peclet_zone_plane_strain": Range(1e-3, 1e6, why=(
        "with a cohesive zone in plane strain (benchmarks/edge_study.py, l_c/h = 1e-5, "
        "permeable zone): at Pe = 1e-4 Newton stalls at an error of 1.3e-11 to 2e-11 against its "
        "tolerance 1e-11 (nu = 0.2414; the plane-strain strip, held in x1 at one end only, is "
        "badly conditioned, see the plane-strain range); at 1e-3 it converges in 2 iterations "
        "and J*_tip is within 3e-5 of the domain J*; at 1e7 (nu = 0.2414) J*_tip/J_e = 0.0246 "
        "against the domain J*/J_e = 0.0522 (path dependence 1.7e-2, flagged), at 1e6 they "
        "agree to 3.4e-6")),
    "poisson_ratio": Range(0.0, 0.5, high_open=True, why=(
        "the drained Poisson ratio of the gel; 0.5 (drained = undrained) makes the "
        "diffusivity D = G M Omega^2/(1 - 2 nu) infinite; verified up to 0.4999999999999 "
        "(J*/J_e within 2e-7 of the limits)")),
    "applied_strain": Range(1e-12, 1.0, why=(
        "linear (small-strain) poroelasticity; verified from 1e-12 to 1 (without a zone "
        "J*/J_e does not change by more than 1e-14; with a permeable zone Newton converges "
        "in a few iterations); beyond 1 the model has no meaning")),
    "cohesive_length": Range(1e-10, 10.0, why=(
        "l_c/h; verified from 1e-10 (the tip refinement grades to 1e-3 l_c) to 10 (J*/J_e "
        "= 0.0476 against J_a/J_e = 1/21); beyond 10 the zone is longer than the strip is "
        "wide and the model of Section 5 does not apply")),
    # -- SheetProblem --------------------------------------------------------------------
    "thickness": Range(1e-3, 10.0, why=(
        "t/h of the 3D sheet (ngcrack.SheetProblem): from a thousandth of the strip's half-width "
        "to ten times it")),
    "peclet_sheet": Range(1e-3, 1e5, why=(
        "the 3D sheet: below 1e-3 the slow limit holds for every thickness (at 1e-3: "
        "within 1e-4 of 1/(2(1-nu)) at t/h = 0.02 and 1, as the plane-stress strip); above 1e5 "
        "the tip grading to 1e-3 l_ss times the layers in x3 needs more than the memory of a "
        "workstation; a case inside the range that would not fit is refused with its estimate "
        "(ngcrack.models.sheet.memory_estimate)")),
    # -- TipProblem ----------------------------------------------------------------------
    "stress_intensity": Range(0.0, None, low_open=True),  # K_e/(G sqrt(l)); not studied at edges
    "lc_over_lss": Range(1e-4, 1e5, why=(
        "the paper's Fig. 10 spans 1e-3 to 1e5; above 1e5 the disc that J* needs (10 l_c^2/l_ss) "
        "spans more than OCC meshes from the innermost ring (0.25 l_ss) on: at 1e6 the rings "
        "curved wrong and the solve failed")),
    # -- Discretization / TipDiscretization -------------------------------------------------
    "order": Range(1, 10, integer=True, why=(
        "verified: order 10 gives J*/J_e within 2e-6 of order 5 (Pe = 10, 1e-6, 1e12)")),
    "maxh": Range(0.0, 1.0, low_open=True, why="the core element size in units of h"),
    "tip_levels": Range(0, 40, integer=True),
    "tip_depth": Range(0.0, 1.0, low_open=True),
    "tip_factor": Range(0.01, 0.9),
    "wake_depth": Range(0.0, 1.0, low_open=True),
    "displacement_offset": Range(1, 2, integer=True, why=(
        "the displacement order minus the chemical potential's (Taylor-Hood-like pairs)")),
    "length": Range(2.0, 1e4),
    "radius": Range(4.0, 1e8),
    "ring_ratio": Range(1.2, 8.0),
    "layer_ratio": Range(0.1, 1.0, why="thickness ratio of successive x3 layers of the sheet"),
    "surface_layer": Range(0.0, 1.0, low_open=True, why=(
        "the sheet's thinnest x3 layer (at the free face) over min(l_ss, t/2)")),
    "max_layers": Range(2, 40, integer=True),
    "core_radius": Range(0.0, 1e4, low_open=True, why=(
        "the radius (units of h) around the sheet's front within which the full orders are kept")),
    "outer_order": Range(1, 10, integer=True, why="the order of mu beyond the sheet's core_radius"),
    "inner_radius": Range(0.0, 1e4, low_open=True, why=(
        "the radius (units of h) around the sheet's front within which inner_order is used")),
    "inner_from": Range(0.0, 1e6, why="where the sheet's inner tier starts, in units of l_ss"),
    "inner_order": Range(1, 10, integer=True, why="the order of mu in the sheet's inner tier"),
    "memory_limit_gib": Range(0.0, None, low_open=True),
    "size_ratio": Range(0.05, 2.0),
    # -- sweeps ----------------------------------------------------------------------------
    "consolidate_every": Range(0.0, None),
    "workers": Range(1, None, integer=True),
}
"""Every numeric input with its allowed range (see the module docstring)."""


def range_text(low=None, high=None, low_open=False, high_open=False) -> str:
    """``[0, 0.5)``, ``(0, inf)``: the interval as the messages write it."""
    lo = "-inf" if low is None else f"{low:g}"
    hi = "inf" if high is None else f"{high:g}"
    return (f"{'(' if low_open or low is None else '['}{lo}, {hi}"
            f"{')' if high_open or high is None else ']'}")


def _is_real(value) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool) and \
        type(value).__name__ != "bool_"


def _is_integer(value) -> bool:
    return isinstance(value, numbers.Integral) and not isinstance(value, bool) and \
        type(value).__name__ != "bool_"


def check_range(name: str, value, *, low=None, high=None, low_open=False, high_open=False,
                integer=False, why: str = "") -> None:
    """Raise ``TypeError``/``ValueError`` naming ``name``, ``value`` and the allowed range.

    ``low``/``high`` are inclusive unless ``low_open``/``high_open``.  NaN and
    infinities are always refused.  ``why`` is appended to a range error.
    """
    if integer:
        if not _is_integer(value):
            raise TypeError(f"{name} must be an integer, got {value!r}")
    elif not _is_real(value):
        raise TypeError(f"{name} must be a real number, got {value!r}")
    allowed = range_text(low, high, low_open, high_open)
    reason = f" ({why})" if why else ""
    if not math.isfinite(value):
        raise ValueError(f"{name} = {value!r} is not finite; allowed range {allowed}")
    bad = (low is not None and (value < low or (low_open and value == low))) or \
          (high is not None and (value > high or (high_open and value == high)))
    if bad:
        raise ValueError(f"{name} = {value!r} is outside the allowed range {allowed}{reason}")


def check(name: str, value, *, key: str | None = None, **override) -> None:
    """Check ``value`` against ``RANGES[key or name]`` (``override`` changes single limits,
    e.g. ``high=maxh`` for ``tip_maxh``)."""
    r = RANGES[key or name]
    limits: dict[str, Any] = {"low": r.low, "high": r.high, "low_open": r.low_open, "high_open": r.high_open,
                              "integer": r.integer, "why": r.why}
    limits.update(override)
    check_range(name, value, **limits)


def check_choice(name: str, value, choices) -> None:
    """Raise ``ValueError`` naming ``name`` and the allowed values (``TypeError`` for a
    value that is not a string when the choices are strings)."""
    if all(isinstance(c, str) for c in choices) and not isinstance(value, str):
        raise TypeError(f"{name} must be one of {', '.join(map(repr, choices))}, got {value!r}")
    if value not in choices:
        raise ValueError(f"{name} = {value!r} is not one of {', '.join(map(repr, choices))}")


def check_bool(name: str, value) -> None:
    """``TypeError`` unless ``value`` is ``True`` or ``False``."""
    if not isinstance(value, bool):
        raise TypeError(f"{name} must be True or False, got {value!r}")


def check_radii(name: str, radii, *, high: float, what: str) -> tuple[float, ...]:
    """A sequence of at least two real numbers in (0, high), returned as floats."""
    if isinstance(radii, (str, bytes)) or not hasattr(radii, "__iter__"):
        raise TypeError(f"{name} must be a sequence of at least two numbers in {what}, got {radii!r}")
    radii = tuple(radii)
    for r in radii:
        check_range(name, r, low=0, high=high, low_open=True, high_open=True)
    if len(radii) < 2:
        raise ValueError(f"{name} = {radii!r}: give at least two radii in {what}")
    return tuple(float(r) for r in radii)


def check_path(name: str, path) -> None:
    """``TypeError`` unless ``path`` is a ``str`` or an ``os.PathLike``."""
    import os

    if not isinstance(path, (str, os.PathLike)) or (isinstance(path, str) and not path):
        raise TypeError(f"{name} must be a file path (str or os.PathLike), got {path!r}")


def table_rows() -> list[dict]:
    """``[{parameter, range, why}]`` for the README's table."""
    return [{"parameter": name, "range": range_text(r.low, r.high, r.low_open, r.high_open)
             + (" (integer)" if r.integer else ""), "why": r.why} for name, r in RANGES.items()]
