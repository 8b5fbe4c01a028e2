"""The finite-strain gel strip's discretisation (:mod:`ngcrack.models.gel_strip`): the mesh of
the half strip with a sharp, hp-graded tip (or a rounded notch), the orders, the J* domains, the
load stepping and Newton's tolerance."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import ClassVar

from ..validation import check_choice

__all__ = ["JDOMAINS", "TIP_LEVELS_MAX", "GelDiscretization"]

JDOMAINS = ((0.1, 0.4), (0.2, 0.8), (0.1, 0.2), (0.4, 0.8), (0.2, 0.4))
"""(r1, r2) of the J* weights (q = 1 inside r1, 0 outside r2), in units of h."""


TIP_LEVELS_MAX = 8
"""The most tip levels ``tip_depth`` asks for: with 9 (tip elements of 5e-8 h) plane-stress Newton did
not converge at Pe = 1e4, lam = 1 + 1e-4 (8 levels: 14 iterations; docs/notes/gel.md, "Fast cracks")."""


@dataclass(frozen=True, kw_only=True)
class GelDiscretization:
    """How the gel strip is discretised: ``order`` k of mu (u has k + 1, z = ln F33 has k, L2), ``maxh`` in the
    core, ``notch_maxh`` (over r_n) at the notch, ``tip_levels``/``tip_factor``/``tip_maxh`` of a sharp tip (at
    least ``tip_levels`` levels; where l_ss < h as many as bring the tip elements below ``tip_depth`` l_ss, as
    on the linear strip, to at most :data:`TIP_LEVELS_MAX`; ``tip_depth`` None: ``tip_levels`` exactly),
    ``supg`` (the SUPG term of the solvent balance, as on the linear strip), ``wake`` (``"auto"``: where l_ss <
    h, geometric layers along the crack face of a sharp tip over the linear strip's wake length, down to
    ``wake_depth`` l_ss, at most :data:`TIP_LEVELS_MAX` of them, since the tip gets as many levels; ``"off"``:
    none), ``refined_zone`` = (radius, maxh) of a refined half disc at the tip (or None), ``length`` (the ends
    at length max(h, l_ss); the wake of not-immersed faces at length h), the J* ``domains``, the first load
    step, the Newton tolerance (Newton stops when sqrt(|r . du|) falls below it times eps_inf sqrt(A)
    sqrt(max(1, Pe)), A the strip's area: the energy norm of the strain eps_inf over the strip; the solvent
    rows carry Pe, and the rounding floor of the measure grows as sqrt(Pe), docs/notes/gel.md) and the direct
    solver."""

    order: int = 3
    maxh: float = 0.5
    notch_maxh: float = 0.25
    tip_levels: int = 4
    tip_factor: float = 0.2
    tip_maxh: float | None = 0.1
    tip_depth: float | None = 1e-3
    supg: bool = True
    wake: str = "auto"
    wake_depth: float = 0.1
    refined_zone: tuple | None = None
    length: float = 40.0
    domains: tuple = JDOMAINS
    first_step: float = 0.25
    newton_tolerance: float = 1e-8
    inverse: str = "umfpack"
    curve_order: int | None = None

    kind: ClassVar[str] = "gel"
    """The ``kind`` key of :meth:`to_dict`: a stored gel discretisation is told from the linear strip's."""

    def __post_init__(self):
        if not (1 <= int(self.order) <= 8):
            raise ValueError(f"order = {self.order!r} must lie in [1, 8]")
        check_choice("wake", self.wake, ("auto", "off"))
        # as read back from JSON (lists): the tuples that compare and hash equal
        object.__setattr__(self, "domains", tuple(tuple(float(r) for r in pair) for pair in self.domains))
        if self.refined_zone is not None:
            object.__setattr__(self, "refined_zone", tuple(float(v) for v in self.refined_zone))

    def to_dict(self) -> dict:
        """The settings by name with ``kind = "gel"`` (:func:`ngcrack.models.registry.discretization_from_dict`
        reads it back)."""
        return {"kind": self.kind, **asdict(self)}

    @property
    def jintegral_radii(self) -> tuple[float, ...]:
        """The outer radii r2 of the J* domains (the house's name for a result's domains)."""
        return tuple(r2 for _, r2 in self.domains)

    @property
    def tip_size(self) -> float:
        """The element size at the tip vertex before the geometric refinement."""
        return self.maxh if self.tip_maxh is None else self.tip_maxh

    def _levels_to(self, target: float) -> int:
        return max(1, math.ceil(math.log(target / self.tip_size) / math.log(self.tip_factor)))

    def resolved_tip_levels(self, diffusion_length: float) -> int:
        """The sharp tip's refinement levels: ``tip_levels``, or more where l_ss < h (``tip_depth``),
        but not more than :data:`TIP_LEVELS_MAX` (unless ``tip_levels`` asks for them)."""
        if self.tip_depth is None or diffusion_length >= 1.0:
            return self.tip_levels
        wanted = min(self._levels_to(self.tip_depth * diffusion_length), TIP_LEVELS_MAX)
        return max(self.tip_levels, wanted)

    def resolved_wake_levels(self, diffusion_length: float) -> int:
        """The layers along the crack face (``wake``): none where l_ss >= h; at most
        :data:`TIP_LEVELS_MAX` (the tip vertex is refined as often as the deepest layer)."""
        if self.wake == "off" or diffusion_length >= 1.0:
            return 0
        return min(self._levels_to(self.wake_depth * diffusion_length), TIP_LEVELS_MAX)
