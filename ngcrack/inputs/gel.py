"""The finite-strain gel strip's discretisation (:mod:`ngcrack.models.gel_strip`): the mesh of
the half strip with a sharp, hp-graded tip (or a rounded notch), the orders, the J* domains, the
load stepping and Newton's tolerance."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import ClassVar

__all__ = ["JDOMAINS", "GelDiscretization"]

JDOMAINS = ((0.1, 0.4), (0.2, 0.8), (0.1, 0.2), (0.4, 0.8), (0.2, 0.4))
"""(r1, r2) of the J* weights (q = 1 inside r1, 0 outside r2), in units of h."""


@dataclass(frozen=True, kw_only=True)
class GelDiscretization:
    """How the gel strip is discretised: ``order`` k of mu (u has k + 1, z = ln F33 has k, L2),
    ``maxh`` in the core, ``notch_maxh`` (over r_n) at the notch, ``tip_levels``/``tip_factor``/
    ``tip_maxh`` of a sharp tip, ``refined_zone`` = (radius, maxh) of a refined half disc at the tip
    (or None), ``length`` (the ends at length max(h, l_ss); the wake of not-immersed faces at
    length h), the J* ``domains``, the first load step, the Newton tolerance (Newton stops when
    sqrt(|r . du|) falls below it times eps_inf sqrt(A), A the strip's area: the energy norm of the
    strain eps_inf over the strip) and the direct solver."""

    order: int = 3
    maxh: float = 0.5
    notch_maxh: float = 0.25
    tip_levels: int = 4
    tip_factor: float = 0.2
    tip_maxh: float | None = 0.1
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
