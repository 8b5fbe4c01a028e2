"""Figures a paper can print: the page size, the fonts, round ticks and physical units.

A figure is :data:`PAGE_WIDTH` inches wide (a single-column text width of a journal page) and
drawn with :data:`RC` (8-9 pt text, thin lines).  Log axes carry ticks at round values,
labelled as plain numbers (0.01, 0.1, 1, 10) between 1e-3 and 1e4 and as powers of ten beyond
(:func:`round_log_axis`).  Physical values are written with an SI prefix
(:func:`quantity`: "20 kPa", "5 mm", "1.32e-10 m^2/s").
"""

from __future__ import annotations

import math
from typing import Any

__all__ = ["PAGE_WIDTH", "DPI", "RC", "quantity", "length_scale", "round_log_axis", "plain_number",
           "power_of_ten"]

PAGE_WIDTH = 6.5
"""Figure width in inches: the text width of a letter or A4 page with 1 in margins."""

DPI = 200
"""Resolution of the PNG files the command line writes (a 6.5 in figure: 1300 pixels wide)."""

RC: Any = {"font.size": 8, "axes.titlesize": 9, "axes.labelsize": 8, "xtick.labelsize": 7.5,
      "ytick.labelsize": 7.5, "legend.fontsize": 7.5, "lines.linewidth": 1.2, "lines.markersize": 4.5,
      "axes.linewidth": 0.7, "savefig.dpi": 300, "mathtext.fontset": "dejavusans"}
"""matplotlib settings of the figures drawn for print (used in an ``rc_context``)."""

_PREFIXES = ((1e9, "G"), (1e6, "M"), (1e3, "k"), (1.0, ""), (1e-3, "m"), (1e-6, "µ"), (1e-9, "n"))


def quantity(value: float, unit: str, *, digits: int = 3) -> str:
    """``value`` (SI, in ``unit``: "Pa", "m", "m/s", ...) as text with the SI prefix that puts it in
    [1, 1000): ``quantity(2e4, "Pa")`` is "20 kPa"; units with a power (m^2/s) are written in
    powers of ten instead."""
    if not math.isfinite(value) or value == 0:
        return f"{value:g} {unit}"
    if "^" in unit or ("/" in unit and not unit.startswith("m/")):
        return f"{value:.{digits}g} {unit}"
    for factor, prefix in _PREFIXES:
        if abs(value) >= factor * (1 - 1e-12):
            return f"{value / factor:.{digits}g} {prefix}{unit}"
    return f"{value:.{digits}g} {unit}"


def length_scale(largest: float) -> tuple[str, float]:
    """(unit, factor from m) for lengths up to ``largest`` (m): mm from 1 mm up, µm below."""
    return ("mm", 1e3) if largest >= 0.5e-3 else ("µm", 1e6)


def plain_number(value: float, _pos=None) -> str:
    """A tick label: a plain number (0.01, 0.5, 20) from 1e-3 to 1e4, else a power of ten."""
    if value <= 0 or not math.isfinite(value):
        return ""
    if 1e-3 <= value < 1e4:
        return f"{value:.4g}"
    return power_of_ten(value)


def power_of_ten(value: float, _pos=None) -> str:
    """A tick label as a power of ten (10^3, 2x10^4)."""
    if value <= 0 or not math.isfinite(value):
        return ""
    exponent = math.floor(math.log10(value) + 1e-9)
    mantissa = value / 10 ** exponent
    if abs(mantissa - 1) < 1e-6:
        return rf"$10^{{{exponent}}}$"
    return rf"${mantissa:.2g}\times10^{{{exponent}}}$"


def round_log_axis(axis, low: float, high: float, *, powers: bool = False) -> None:
    """Ticks of a log ``axis`` (``ax.xaxis`` or ``ax.yaxis``) at round values: every decade when
    the range spans more than three, else at 1, 2, 5 times a power of ten (finer below half a
    decade; the minor ticks unlabelled), labelled by :func:`plain_number` (``powers``: every
    decade, as powers of ten)."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    decades = math.log10(high / low) if low > 0 and high > low else 0.0
    if powers:
        axis.set_major_locator(LogLocator(base=10, subs=(1.0,), numticks=12))
        axis.set_major_formatter(FuncFormatter(power_of_ten))
        axis.set_minor_locator(LogLocator(base=10, subs=tuple(range(2, 10)), numticks=12))
        axis.set_minor_formatter(NullFormatter())
        return
    if decades > 6:
        major = LogLocator(base=10, numticks=8)
    elif decades >= 3:
        major = LogLocator(base=10, subs=(1.0,))
    elif decades >= 0.5:
        major = LogLocator(base=10, subs=(1.0, 2.0, 5.0))
    else:
        major = LogLocator(base=10, subs=(1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0))
    axis.set_major_locator(major)
    axis.set_major_formatter(FuncFormatter(plain_number))
    axis.set_minor_locator(LogLocator(base=10, subs=tuple(range(2, 10))))
    axis.set_minor_formatter(NullFormatter())
