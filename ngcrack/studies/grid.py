"""The grid of a sweep: which problem parameters it ranges over and the points themselves.

::

    from ngcrack.studies.grid import grid, parse_values
    points = grid(faces="both", Pe="1e-3:1e6:4")   # 2 x 37 StripProblems
    parse_values("0.1,1,10"), parse_values("1e-3:1e6:4")

:data:`PARAMETERS` is the table of sweep parameters (``Pe``, ``strain``, ``nu``, ``lc``,
``stretch``, ``thickness``, ``lc_over_lss``): :func:`grid`, the command line (``ngcrack sweep``) and the sweep's rows
(:func:`ngcrack.studies.sweep.record_row`) take their names from it.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..inputs.strip import GEL_STRETCH
from ..models.registry import MODELS

__all__ = ["PARAMETERS", "CHOICES", "SweepParameter", "grid", "parse_values", "log_range"]


@dataclass(frozen=True)
class SweepParameter:
    """A problem parameter that a sweep can range over.

    ``name`` is the keyword of :func:`grid` and the column of :func:`ngcrack.studies.sweep.sweep_table`
    and of ``ngcrack sweep --json``; ``option`` the command line option; ``field``
    the problem dataclass field it sets.  ``per_lss`` marks a length given in units
    of l_ss = h/Pe instead of h (field = value / Pe).
    """

    name: str
    option: str
    field: str
    help: str
    per_lss: bool = False


PARAMETERS = (
    SweepParameter("Pe", "--Pe", "peclet", "Peclet number adot h / D in [1e-10, 1e12] (plane strain [1e-4, 1e12])"),
    SweepParameter("strain", "--strain", "applied_strain", "applied strain eps_inf = Delta/h in [1e-12, 1]"),
    SweepParameter("nu", "--nu", "poisson_ratio", "drained Poisson ratio in [0, 0.5)"),
    SweepParameter("lc", "--lc", "cohesive_length", "cohesive length l_c/h in [1e-10, 10] (default: no zone)"),
    SweepParameter("stretch", "--stretch", "stretch",
                   f"stretch lam = 1 + Delta/h of the finite-strain gel (--law gel), in ({GEL_STRETCH[0]:g}, "
                   f"{GEL_STRETCH[1]:g}]"),
    SweepParameter("thickness", "--thickness", "thickness", "sheet thickness t/h in [1e-3, 10] (--model sheet)"),
    SweepParameter("lc_over_lss", "--lc-over-lss", "cohesive_length",
                   "cohesive length in units of l_ss, l_c/l_ss = l_c Pe / h", per_lss=True),
)
"""The parameters a sweep ranges over: a new one is one line here (the command line
and :func:`grid` take it from this table)."""

_BY_NAME = {p.name: p for p in PARAMETERS}

CHOICES = {"faces": ("immersed", "not-immersed"), "condition": ("stress", "strain")}
"""Choice parameters of :func:`grid`; ``"both"`` takes every choice."""


def log_range(start: float, stop: float, per_decade: int) -> list[float]:
    """``per_decade`` points per decade from ``start`` to ``stop``, both included.

    When the decades are not a whole number of steps the spacing is the nearest
    finer one that ends on ``stop``.  Values are rounded to 12 significant digits so
    that the same range always gives the same floats (and the same point keys).
    """
    for name, value in (("start", start), ("stop", stop)):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ValueError(f"log range {name} = {value!r} must be a finite number > 0")
    if stop < start:
        raise ValueError(f"log range stop = {stop!r} is below start = {start!r}")
    if isinstance(per_decade, bool) or not isinstance(per_decade, int) or per_decade < 1:
        raise ValueError(f"log range points per decade = {per_decade!r} must be an integer >= 1")
    lo, hi = math.log10(start), math.log10(stop)
    steps = math.ceil(round((hi - lo) * per_decade, 9))
    if steps == 0:
        return [float(start)]
    values = [10.0 ** (lo + k * (hi - lo) / steps) for k in range(steps + 1)]
    values[0], values[-1] = float(start), float(stop)
    return [float(f"{v:.12g}") for v in values]


_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


def parse_values(text: str, *, name: str = "value") -> list[float]:
    """``"1e-3:1e6:4"`` (a log range, see :func:`log_range`), ``"0.1,1,10"`` or ``"10"``.

    Raises ``ValueError`` naming ``name`` for anything else.
    """
    text = text.strip()
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3 or not all(re.fullmatch(_NUMBER, p.strip()) for p in parts[:2]) \
                or not re.fullmatch(r"\d+", parts[2].strip()):
            raise ValueError(f"{name} = {text!r}: a log range is START:STOP:POINTS_PER_DECADE, "
                             "e.g. 1e-3:1e6:4")
        try:
            return log_range(float(parts[0]), float(parts[1]), int(parts[2]))
        except ValueError as exc:
            raise ValueError(f"{name} = {text!r}: {exc}") from None
    values = []
    for part in text.split(","):
        try:
            values.append(float(part))
        except ValueError:
            raise ValueError(f"{name} = {text!r}: {part.strip()!r} is not a number (give a list "
                             "0.1,1,10 or a log range 1e-3:1e6:4)") from None
    return values


def _values(name, spec) -> list:
    if isinstance(spec, str):
        return parse_values(spec, name=name)
    if isinstance(spec, (list, tuple, np.ndarray, range)):
        return [v.item() if isinstance(v, np.generic) else v for v in spec]
    return [spec]


def grid(model: str = "strip", *, faces="immersed", condition="stress", **ranges) -> list:
    """Problems on the Cartesian product of parameter values.

    ``faces`` and ``condition`` are a choice, a list of them or ``"both"``; every
    other keyword is a name of :data:`PARAMETERS` (``Pe``, ``strain``, ``nu``,
    ``lc``, ``lc_over_lss``) with a number, a list or a string that
    :func:`parse_values` reads (``"1e-3:1e6:4"``), or a field of the problem class
    held fixed (``zone="permeable"``).  The order is faces, condition, then the
    keywords in the order given, the last varying fastest.  Raises ``ValueError``
    for unknown names or values the problem refuses.
    """
    if model not in MODELS:
        raise ValueError(f"model = {model!r} is not one of {', '.join(map(repr, MODELS))}")
    cls = MODELS[model].problem_class()
    fields = {f.name for f in dataclasses.fields(cls)}
    textual = {"zone"} & fields  # a choice, not numbers (as faces and condition, next)
    axes: dict[str, list] = {}  # name: its values (numbers, or the choices of faces, condition)
    for name, spec in (("faces", faces), ("condition", condition)):
        if name not in fields:
            if spec not in (None, CHOICES[name][0]):
                raise ValueError(f"{name} = {spec!r}: the {model} model has no {name}")
            continue
        if spec == "both":
            axes[name] = list(CHOICES[name])
        else:
            axes[name] = [spec] if isinstance(spec, str) else list(spec)
    for name, spec in ranges.items():
        param = _BY_NAME.get(name)
        if param is not None and name in fields:  # a field of this model by that name wins
            param = None
        if param is None and name not in fields:
            known = [p.name for p in PARAMETERS] + sorted(fields)
            raise ValueError(f"{name!r} is not a sweep parameter of the {model} model "
                             f"(known: {', '.join(known)})")
        if param is not None and param.field not in fields:
            raise ValueError(f"{name} sets {param.field}, which the {model} model does not have")
        axes[name] = ([spec] if isinstance(spec, str) else list(spec)) if name in textual else _values(name, spec)
    mapped = {name: _BY_NAME[name] for name in axes if name in _BY_NAME and name not in fields}
    seen: dict[str, str] = {}  # field: the name that sets it
    for name in axes:
        target = mapped[name].field if name in mapped else name
        if target in seen:
            raise ValueError(f"{seen[target]} and {name} both set {target}: give one of them")
        seen[target] = name
    points = []
    for combo in itertools.product(*axes.values()):
        values = dict(zip(axes, combo))
        kwargs: dict[str, Any] = {}  # the problem's fields: numbers and choices
        for name, value in values.items():
            param = mapped.get(name)
            if param is None:
                kwargs[name] = value
            elif not param.per_lss:
                kwargs[param.field] = value
        for name, value in values.items():
            param = mapped.get(name)
            if param is not None and param.per_lss:
                if "peclet" not in kwargs:
                    raise ValueError(f"{name} needs Pe (l_ss = h/Pe)")
                from ..validation import check, check_range

                check("peclet", kwargs["peclet"])  # before dividing by it (Pe = 0: no traceback)
                check_range(name, value, low=0, low_open=True)
                kwargs[param.field] = value / kwargs["peclet"]
        points.append(cls(**kwargs))
    return points
