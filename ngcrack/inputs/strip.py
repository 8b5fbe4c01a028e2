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
from typing import Any

from ..validation import CONDITIONS, FACES, ZONES, check, check_choice, check_range

__all__ = ["CONDITIONS", "FACES", "FACE_ALIASES", "ZONES", "GEL_STRETCH", "GEL_PECLET", "check_faces", "check_no_law",
           "StripLengths", "StripProblem"]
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


GEL_STRETCH = (1.0, 2.0)
"""The stretch lam = 1 + Delta/h of the finite-strain gel strip, (1, 2]: lam = 1 is the unloaded
strip; verified to 1.5 in both conditions and face cases, and at lam = 2 in plane stress and strain
from Pe = 1 to 1e3 (docs/notes/gel.md, "Fast cracks")."""
GEL_STRETCH_NOT_IMMERSED = 1.5
"""The largest stretch of the finite-strain gel strip with not-immersed faces (verified to 1.5; lam = 2
was run with immersed faces only)."""
GEL_PECLET = (1e-3, 1e4)
"""Pe of the finite-strain gel strip, [1e-3, 1e4]: verified from the slow limit (1e-3) to 1e4 (with
the SUPG term of the solvent balance: the small strain against the linear strip, lam = 1.3 over the
order; docs/notes/gel.md, "Fast cracks"); Pe = 1e6 is not verified."""


def check_no_law(problem, model: str) -> None:
    """ValueError unless ``problem.law`` is None: the finite-strain gel is not yet available for
    ``model`` (the crack-tip model, the sheet)."""
    if problem.law is not None:
        raise ValueError(f"law = {problem.law!r}: the finite-strain gel law is not yet available for the "
                         f"{model}; only the strip (StripProblem) takes law=GelLaw(...)")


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
    law
        ``None`` (default): the linear gel of Section 2 (of ``poisson_ratio``); a
        :class:`ngcrack.physics.gel.GelLaw`: the finite-strain gel of section 14 of the formulation
        (its own nu; ``poisson_ratio`` is set to it), solved by :mod:`ngcrack.models.gel_strip`,
        without a cohesive zone, Pe in :data:`GEL_PECLET`.
    stretch
        lam = 1 + Delta/h in :data:`GEL_STRETCH`, only with a GelLaw (which needs it);
        ``applied_strain`` is then lam - 1.
    """

    peclet: float
    poisson_ratio: float = 0.2414
    applied_strain: float = 1e-3
    condition: str = "stress"
    faces: str = "immersed"
    cohesive_length: float | None = None
    zone: str | None = None
    law: Any = None
    stretch: float | None = None

    def __post_init__(self):
        self._check_law()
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

    def _check_law(self) -> None:
        """The finite-strain gel's inputs: a GelLaw with a stretch in :data:`GEL_STRETCH` (to
        :data:`GEL_STRETCH_NOT_IMMERSED` with not-immersed faces), Pe in
        :data:`GEL_PECLET`, no cohesive zone; sets ``applied_strain`` = lam - 1 and
        ``poisson_ratio`` = the law's nu.  No stretch without a GelLaw."""
        if self.law is None:
            if self.stretch is not None:
                raise ValueError(f"stretch = {self.stretch!r} is an input of the finite-strain gel only "
                                 "(law=GelLaw(...)); the linear law takes applied_strain = Delta/h")
            return
        from ..physics.gel import GelLaw

        if isinstance(self.law, dict):  # as to_dict() writes it (a store, a result file)
            given = dict(self.law)
            if given.pop("name", "gel") != "gel":
                raise ValueError(f"law = {self.law!r}: the only law by name is 'gel'")
            object.__setattr__(self, "law", GelLaw(**given))
        if not isinstance(self.law, GelLaw):
            raise ValueError(f"law = {self.law!r} must be None (the linear gel) or a GelLaw")
        if self.stretch is None:
            raise ValueError(f"law = {self.law!r} needs a stretch lam = 1 + Delta/h in "
                             f"({GEL_STRETCH[0]:g}, {GEL_STRETCH[1]:g}]")
        low, high = GEL_STRETCH
        check_range("stretch", self.stretch, low=low, high=high, low_open=True,
                    why=f"the finite-strain gel strip: lam = 1 is unloaded, verified to lam = {high:g}")
        if FACE_ALIASES.get(self.faces, self.faces) == "not-immersed":
            check_range("stretch", self.stretch, low=low, high=GEL_STRETCH_NOT_IMMERSED, low_open=True,
                        why="the finite-strain gel strip with not-immersed faces: verified to lam = "
                            f"{GEL_STRETCH_NOT_IMMERSED:g}")
        check_range("peclet", self.peclet, low=GEL_PECLET[0], high=GEL_PECLET[1],
                    why=f"the finite-strain gel strip: verified from {GEL_PECLET[0]:g} to {GEL_PECLET[1]:g}")
        if self.cohesive_length is not None:
            raise ValueError(f"cohesive_length = {self.cohesive_length!r}: the finite-strain gel strip "
                             "has no cohesive zone (not yet)")
        stretch = float(self.stretch)
        if self.applied_strain != 1e-3 and abs(self.applied_strain - (stretch - 1.0)) > 1e-15:
            raise ValueError(f"applied_strain = {self.applied_strain!r} contradicts stretch = {stretch!r}: "
                             "with a GelLaw give the stretch alone (applied_strain = stretch - 1)")
        object.__setattr__(self, "stretch", stretch)
        object.__setattr__(self, "applied_strain", stretch - 1.0)
        object.__setattr__(self, "poisson_ratio", float(self.law.nu))

    def to_dict(self) -> dict:
        """The inputs by name (``law`` and ``stretch`` only for a GelLaw, ``law`` as
        ``{"name": "gel", "N_Omega": ..., "chi": ..., "mu0": ...}``: the linear strip's keys are
        those it always had)."""
        d = {"model": self.model, **asdict(self)}
        if self.law is None:
            del d["law"], d["stretch"]
        else:
            d["law"] = {"name": "gel", **d["law"]}
        return d
