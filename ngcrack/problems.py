"""Problem definitions: the physics and the loading, dimensionless and validated.

A problem says *what* is solved, never *how*: element order, meshing and domain
length live in :class:`ngcrack.discretization.Discretization`.

Normalisation (Yu, Landis & Huang 2020, Section 6): lengths by the strip
half-width h, stresses by the shear modulus G, chemical potential by Omega G,
concentration as Omega c, crack speed by D/h so that ``adot = Pe``.  D is the
effective diffusivity of the chosen condition: D*_s = G M0 Omega^2/(1-2 nu) in
plane stress (2.14), D* = 2(1-nu)/(1-2nu) G M0 Omega^2 in plane strain.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from .validation import RANGES, check, check_choice, check_range  # noqa: F401  (check_range: re-exported)

__all__ = ["CONDITIONS", "FACES", "ZONES", "StripProblem", "SheetProblem", "TipProblem", "check_choice", "check_range"]

CONDITIONS = ("stress", "strain")
"""Plane stress (sigma33 = 0, the paper's case) or plane strain (eps33 = 0)."""

FACES = ("immersed", "not-immersed")
"""Crack faces in equilibrium with a solution (mu = 0) or impermeable (zero flux)."""

ZONES = ("permeable", "impermeable")
"""Cohesive zones of Section 5: solvent-permeable (sigma_c = k delta - mu/Omega, solvent
stored and diffusing in the zone; nonlinear) or impermeable (sigma_c = k delta; linear)."""


class _StripLengths:
    """What the strip and the sheet share: the face case, the lengths of Pe and l_c, the cohesive
    zone's checks and the far strain (a mixin of the two dataclasses; ``peclet``, ``faces``,
    ``cohesive_length`` and ``zone`` are theirs)."""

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
class StripProblem(_StripLengths):
    """Steady-state crack growth in a long pure-shear strip (Section 3, Fig. 1).

    A strip of half-width h = 1 with a semi-infinite crack on x2 = 0 moving at
    constant speed in +x1, the top face displaced by u2 = h eps_inf.  Far ahead
    the gel is undrained and incompressible (mu_inf = -2 G Omega eps_inf,
    sigma22 = 4 G eps_inf); far behind it is unloaded (mu = 0).

    Parameters
    ----------
    peclet
        Pe = adot h / D (3.3), in [1e-10, 1e12]; in plane strain [1e-4, 1e12], with a
        cohesive zone [1e-5, 1e7] (plane strain [1e-3, 1e6]) (measured limits: :data:`ngcrack.validation.RANGES`).
    poisson_ratio
        Drained Poisson ratio nu in [0, 0.5); the undrained ratio is 1/2.
    applied_strain
        eps_inf = Delta/h in [1e-12, 1].  Without a cohesive zone the problem is linear and
        the normalised results do not depend on it.
    condition
        ``"stress"`` (the paper's case) or ``"strain"``.
    faces
        ``"immersed"`` (mu = 0 on the crack faces) or ``"not-immersed"``
        (zero flux).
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
        check_choice("faces", self.faces, FACES)
        if self.condition == "strain":
            check("peclet", self.peclet, key="peclet_plane_strain")
        # normalise ints to floats so that equal problems compare and hash equal
        for name in ("peclet", "poisson_ratio", "applied_strain"):
            object.__setattr__(self, name, float(getattr(self, name)))
        self._check_zone(plane_strain=self.condition == "strain")

    model = "strip"

    def to_dict(self) -> dict:
        return {"model": self.model, **asdict(self)}


@dataclass(frozen=True, kw_only=True)
class SheetProblem(_StripLengths):
    """The pure-shear strip as a 3D sheet of thickness t (beyond the paper: does plane stress hold?).

    The strip of :class:`StripProblem` (half-width h = 1, semi-infinite crack on x2 = 0 through
    the thickness, straight front moving in +x1, grip u2 = h eps_inf), solved in 3D on the quarter
    0 <= x2 <= h, 0 <= x3 <= t/2 with the 3D law (:class:`ngcrack.physics.law.SolidLaw`): the
    sheet faces x3 = +-t/2 are traction free and sealed (zero flux, the 2D model's assumption),
    x3 = 0 is the mid-plane.  With free faces the undrained far field is the plane-stress one for
    every t (eps33 = -eps_inf, sigma33 = 0), so J_e = 4 G eps_inf^2 h as for the strip.

    Parameters
    ----------
    peclet
        Pe = adot h / D*_s with the plane-stress diffusivity D*_s (2.14), so that a thin sheet
        compares with the plane-stress strip at the same Pe; in [1e-3, 1e5].
    thickness
        t/h in [1e-3, 10].
    poisson_ratio, applied_strain, faces
        As for :class:`StripProblem`.
    cohesive_length, zone
        The cohesive zone on the ligament plane x2 = 0, as for :class:`StripProblem`; measured
        (benchmarks/sheet_zone.py, Pe = 10, l_c/h = 1e-2): the thin limit t << l_c is the
        plane-stress strip's within 1e-3 for both zones at the default order 3/4.
    """

    peclet: float
    thickness: float
    poisson_ratio: float = 0.2414
    applied_strain: float = 1e-3
    faces: str = "immersed"
    cohesive_length: float | None = None
    zone: str | None = None

    def __post_init__(self):
        check("peclet", self.peclet, key="peclet_sheet")
        check("thickness", self.thickness)
        check("poisson_ratio", self.poisson_ratio)
        check("applied_strain", self.applied_strain)
        check_choice("faces", self.faces, FACES)
        for name in ("peclet", "thickness", "poisson_ratio", "applied_strain"):
            object.__setattr__(self, name, float(getattr(self, name)))
        self._check_zone()

    model = "sheet"
    condition = "3d"
    """No plane condition: the sheet is 3D; its 2D counterparts are the plane-stress strip (thin,
    slow) and the plane-strain strip at the matched Pe/(2(1 - nu)) (thick, fast)."""

    @property
    def t_over_lss(self) -> float:
        """t / l_ss = Pe t / h: the number that decides between plane stress and plane strain."""
        return self.thickness * self.peclet

    def plane_stress_strip(self) -> StripProblem:
        """The 2D counterpart of a thin sheet: the plane-stress strip at the same Pe."""
        return StripProblem(peclet=self.peclet, poisson_ratio=self.poisson_ratio,
                            applied_strain=self.applied_strain, faces=self.faces,
                            cohesive_length=self.cohesive_length, zone=self.zone)

    def plane_strain_strip(self) -> StripProblem:
        """The 2D counterpart of a thick sheet's interior: the plane-strain strip at the same
        mobility, i.e. at Pe/(2(1 - nu)) in its own normalisation (D* = 2(1-nu) D*_s)."""
        return StripProblem(peclet=self.peclet / (2 * (1 - self.poisson_ratio)),
                            poisson_ratio=self.poisson_ratio, applied_strain=self.applied_strain,
                            condition="strain", faces=self.faces,
                            cohesive_length=self.cohesive_length, zone=self.zone)

    def to_dict(self) -> dict:
        return {"model": self.model, **asdict(self)}




@dataclass(frozen=True, kw_only=True)
class TipProblem:
    """The crack-tip model of the fast limit Pe >> 1 (Appendix B, Section 6.2).

    The upper half disc of radius R >> max(l_ss, l_c) around the tip of a semi-infinite
    crack moving at constant speed in +x1.  On the arc r = R the gel is undrained and
    incompressible: the elastic K-field (B.1), (B.2) of stress intensity K_e and its
    chemical potential (6.1) are imposed.  Crack faces are traction free and immersed
    (mu = 0).  Without a cohesive zone the ligament is the symmetry plane; with one
    (``lc_over_lss``) it carries the solvent-permeable cohesive zone of Section 5
    (sigma_c = k delta - mu/Omega, solvent diffusing in the zone; nonlinear), the zone
    the paper pairs with immersed faces (Fig. 10).

    Normalisation (formulation section 8): stresses by G, mu by Omega G, lengths by
    l_ss = D/adot without a zone (adot = D = 1) and by l_c = G/k with one (k = G = 1,
    adot = D/l_ss = l_c/l_ss in units of D/l_c).  R is a discretisation setting
    (:class:`ngcrack.discretization.TipDiscretization`).

    Parameters
    ----------
    stress_intensity
        The loading K_e / (G sqrt(l)) > 0 in the length unit l: K_e/(G sqrt(l_ss))
        without a zone, where the problem is linear and K_e only scales the fields (the
        normalised results do not depend on it); K_e/(G sqrt(l_c)) with a zone, where
        J*/J_e depends on it (6.3).  The paper's strip at eps_inf, l_c/h maps to
        K_e/(G sqrt(l_c)) = 2 sqrt(3) eps_inf sqrt(h/l_c), 1.095 for eps_inf = 1e-3,
        l_c/h = 1e-5.
    poisson_ratio
        Drained Poisson ratio nu in [0, 0.5); the undrained ratio is 1/2.
    condition
        ``"stress"`` (the paper's case) or ``"strain"``.
    faces
        ``"immersed"`` only: the paper applies the K-field boundary conditions for
        immersed faces, whose mu = 0 the K-field chemical potential (6.1) satisfies.
    lc_over_lss
        l_c / l_ss of a permeable cohesive zone on the ligament, in [1e-4, 1e5]
        (the strip maps to it by l_c/l_ss = (l_c/h) Pe); ``None`` (default): no zone.
    """

    stress_intensity: float = 1.0
    poisson_ratio: float = 0.2414
    condition: str = "stress"
    faces: str = "immersed"
    lc_over_lss: float | None = None

    def __post_init__(self):
        check("stress_intensity", self.stress_intensity)
        check("poisson_ratio", self.poisson_ratio)
        check_choice("condition", self.condition, CONDITIONS)
        check_choice("faces", self.faces, FACES)
        if self.faces != "immersed":
            raise ValueError(f"faces = {self.faces!r} is not available in the crack-tip model: its "
                             "far field, the elastic K-field with the chemical potential (6.1), "
                             "needs mu = 0 on the crack faces, i.e. faces = 'immersed' (Appendix B); "
                             "use the strip (StripProblem) for not-immersed faces")
        for name in ("stress_intensity", "poisson_ratio"):
            object.__setattr__(self, name, float(getattr(self, name)))
        if self.lc_over_lss is not None:
            check("lc_over_lss", self.lc_over_lss)
            object.__setattr__(self, "lc_over_lss", float(self.lc_over_lss))

    model = "tip"

    @property
    def immersed(self) -> bool:
        return True

    @property
    def cohesive(self) -> bool:
        """Whether the ligament carries a cohesive zone."""
        return self.lc_over_lss is not None

    @property
    def zone(self) -> str | None:
        """``"permeable"`` with a cohesive zone (immersed faces), else ``None``."""
        return "permeable" if self.cohesive else None

    @property
    def length_unit(self) -> str:
        """The length unit of the model: ``"l_c"`` with a cohesive zone, ``"l_ss"`` without."""
        return "l_c" if self.cohesive else "l_ss"

    @property
    def l_ss(self) -> float:
        """The diffusion length l_ss = D/adot in the model's length unit."""
        return 1.0 / self.lc_over_lss if self.lc_over_lss is not None else 1.0

    @property
    def l_c(self) -> float | None:
        """The cohesive length l_c = G/k in the model's length unit (``None`` without a zone)."""
        return 1.0 if self.cohesive else None

    @property
    def crack_speed(self) -> float:
        """adot in units of D / (length unit): 1 without a zone, l_c/l_ss with one."""
        return self.lc_over_lss if self.lc_over_lss is not None else 1.0

    @property
    def largest_length(self) -> float:
        """max(l_ss, l_c) in the model's unit: the unit of the disc radius R."""
        return max(self.l_ss, self.l_c or 0.0)

    @property
    def shortest_length(self) -> float:
        """min(l_ss, l_c) in the model's unit, which the mesh grades down to."""
        return min(self.l_ss, self.l_c or math.inf)

    def to_dict(self) -> dict:
        return {"model": self.model, **asdict(self)}
