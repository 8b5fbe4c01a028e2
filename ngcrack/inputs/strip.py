"""Problem definitions: the physics and the loading, dimensionless and validated.

A problem says *what* is solved, never *how*: element order, meshing and domain
length live in :class:`ngcrack.inputs.discretization.Discretization`.

Normalisation (Yu, Landis & Huang 2020, Section 6): lengths by the strip
half-width h, stresses by the shear modulus G, chemical potential by Omega G,
concentration as Omega c, crack speed by D/h so that ``adot = Pe``.  D is the
effective diffusivity of the chosen condition: D*_s = G M0 Omega^2/(1-2 nu) in
plane stress (2.14), D* = 2(1-nu)/(1-2nu) G M0 Omega^2 in plane strain.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

from ..validation import CONDITIONS, FACES, ZONES, check, check_choice

__all__ = ["CONDITIONS", "FACES", "FACE_ALIASES", "ZONES", "check_faces", "StripLengths", "StripProblem"]
# CONDITIONS, FACES, ZONES: the choices of a problem, defined with the other checks in
# ngcrack.validation (so that the physics, below this package, reads them from there)

FACE_ALIASES = {"impermeable": "not-immersed"}
"""Other names of the face cases: a problem given one stores the name of :data:`FACES`."""


def check_faces(problem) -> None:
    """Replace an alias of ``problem.faces`` (:data:`FACE_ALIASES`) by its name, then check it is
    one of :data:`FACES` (``ValueError`` naming ``faces`` otherwise)."""
    if isinstance(problem.faces, str) and problem.faces in FACE_ALIASES:
        object.__setattr__(problem, "faces", FACE_ALIASES[problem.faces])
    check_choice("faces", problem.faces, FACES)


class StripLengths:
    """What the strip and the sheet (:class:`ngcrack.inputs.sheet.SheetProblem`) share: the face
    case, the lengths of Pe and l_c, the cohesive zone's checks and the far strain (a mixin of
    the two dataclasses; ``peclet``, ``faces``, ``cohesive_length`` and ``zone`` are theirs)."""

    peclet: float
    faces: str
    cohesive_length: float | None
    zone: str | None

    @property
    def immersed(self) -> bool:
        return self.faces == "immersed"

    @property
    def diffusion_length(self) -> float:
        """l_ss / h = 1/Pe (3.2), D the plane-stress D*_s (the plane-strain D* for a plane-strain strip)."""
        return 1.0 / self.peclet

    @property
    def smallest_length(self) -> float:
        """The smallest physical length the mesh must resolve: min(h, l_ss, l_c) / h."""
        return min(1.0, self.diffusion_length, self.cohesive_length or 1.0)

    def _check_zone(self, *, plane_strain: bool = False) -> None:
        """The cohesive zone's inputs (a zone needs a cohesive_length; the default zone type
        follows the faces, Section 5) and the Pe range with a zone; normalises l_c to a float."""
        if self.cohesive_length is None:
            if self.zone is not None:
                raise ValueError(f"zone = {self.zone!r} needs a cohesive_length (l_c/h in [1e-10, 10])")
            return
        check("cohesive_length", self.cohesive_length)
        object.__setattr__(self, "cohesive_length", float(self.cohesive_length))
        if self.zone is None:
            object.__setattr__(self, "zone", "permeable" if self.faces == "immersed" else "impermeable")
        check_choice("zone", self.zone, ZONES)
        check("peclet", self.peclet, key="peclet_zone")
        if plane_strain:
            check("peclet", self.peclet, key="peclet_zone_plane_strain")

    @property
    def strip_strain(self) -> float:
        """Strain of the gel far ahead, eps_s / eps_inf: a cohesive layer in series with
        the strip takes part of the grip displacement (footnote 4 of the paper):
        1/(1 + 2 l_c/h) for the impermeable zone (6.4), 1/(1 + l_c/h) for the permeable
        one (mu is continuous into the layer, sigma_c = k delta - mu/Omega)."""
        if self.cohesive_length is None:
            return 1.0
        factor = 2.0 if self.zone == "impermeable" else 1.0
        return 1.0 / (1.0 + factor * self.cohesive_length)


@dataclass(frozen=True, kw_only=True)
class StripProblem(StripLengths):
    """Steady-state crack growth in a long pure-shear strip (Section 3, Fig. 1).

    A strip of half-width h = 1 with a semi-infinite crack on x2 = 0 moving at
    constant speed in +x1, the top face displaced by u2 = h eps_inf.  Far ahead
    the gel is undrained and incompressible (mu_inf = -2 G Omega eps_inf,
    sigma22 = 4 G eps_inf); far behind it is unloaded (mu = 0).

    Parameters
    ----------
    peclet
        Pe = adot h / D (3.3), in [1e-10, 1e12]; in plane strain [1e-4, 1e12], with a
        cohesive zone [1e-5, 1e7] (plane strain [1e-3, 1e6]) (where the limits come from:
        :data:`ngcrack.validation.RANGES`).
    poisson_ratio
        Drained Poisson ratio nu in [0, 0.5); the undrained ratio is 1/2.
    applied_strain
        eps_inf = Delta/h in [1e-12, 1].  Without a cohesive zone the problem is linear and
        the normalised results do not depend on it.
    condition
        ``"stress"`` (the paper's case) or ``"strain"``.
    faces
        ``"immersed"`` (mu = 0 on the crack faces) or ``"not-immersed"``
        (zero flux; ``"impermeable"`` is its alias, stored as ``"not-immersed"``).
    cohesive_length
        l_c / h = G / (k h) of the cohesive zone on the ligament (5.11), in
        [1e-10, 10]; ``None`` (default): no zone, the ligament is a symmetry plane.
    zone
        ``"permeable"`` or ``"impermeable"``; ``None`` takes the paper's pairing:
        permeable for immersed faces, impermeable for not-immersed ones.  Only
        meaningful with a ``cohesive_length``.
    """

    peclet: float
    poisson_ratio: float = 0.2414
    applied_strain: float = 1e-3
    condition: str = "stress"
    faces: str = "immersed"
    cohesive_length: float | None = None
    zone: str | None = None

    def __post_init__(self):
        check("peclet", self.peclet)
        check("poisson_ratio", self.poisson_ratio)
        check("applied_strain", self.applied_strain)
        check_choice("condition", self.condition, CONDITIONS)
        check_faces(self)
        if self.condition == "strain":
            check("peclet", self.peclet, key="peclet_plane_strain")
        # normalise ints to floats so that equal problems compare and hash equal
        for name in ("peclet", "poisson_ratio", "applied_strain"):
            object.__setattr__(self, name, float(getattr(self, name)))
        self._check_zone(plane_strain=self.condition == "strain")

    model = "strip"

    def to_dict(self) -> dict:
        return {"model": self.model, **asdict(self)}
