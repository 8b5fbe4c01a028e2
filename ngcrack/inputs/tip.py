"""The crack-tip model's inputs (Appendix B, Section 6.2): :class:`TipProblem` (what is solved) and
:class:`TipDiscretization` (how).  A module of its own, as :mod:`ngcrack.inputs.sheet`: a strip run
does not build the classes it does not use.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

from ..validation import check, check_bool, check_choice, check_radii, check_range
from .discretization import INVERSES
from .strip import CONDITIONS, check_faces, check_no_law

__all__ = ["TipProblem", "TipDiscretization"]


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
    (:class:`ngcrack.inputs.tip.TipDiscretization`).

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
    law: Any = None

    def __post_init__(self):
        check_no_law(self, 'crack-tip model (TipProblem)')
        check("stress_intensity", self.stress_intensity)
        check("poisson_ratio", self.poisson_ratio)
        check_choice("condition", self.condition, CONDITIONS)
        check_faces(self)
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
        d = {"model": self.model, **asdict(self)}
        del d["law"]  # always None: not one of the model's keys
        return d


@dataclass(frozen=True, kw_only=True)
class TipDiscretization:
    """Discretisation settings of the crack-tip model (:class:`ngcrack.inputs.tip.TipProblem`).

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
        Displacement order minus ``order``, 1 or 2; ``None`` takes 1, with or without
        the zone (the tip model's zone results are verified with 1; 2 costs 1.3x the dofs).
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
        the zone and the faces, which the mesh does not resolve (at l_c/l_ss =
        1e3, order 4: radii (0.5, 2, 8) l_c gave domain J*/J_e 0.0191, 0.0146, -0.0233
        against J*_tip 0.0191; (1/64, 1/16, 1/4) l_c agree with J*_tip to 5e-6).
    face_layers
        ``"auto"`` (with a cohesive zone), ``"on"``, ``"off"``: geometric layers toward
        x2 = 0 (RefineHP on the face edges, factor ``tip_factor``) along the whole crack
        face and ligament, for the solvent layers of thickness ~ sqrt(l_ss |x1|) that the
        permeable zone draws from the bulk along the zone and that trail the tip along the
        faces.  At l_c/l_ss = 1e3, without them, J*/J_e is 0.0200, 0.0188, 0.0175 at orders
        4, 5, 7 (14 % above the converged 0.0161) and does not converge.
    face_layer_depth, face_layer_radius
        The number of layers: the thinnest, at r = ``face_layer_radius`` max(l_c, l_ss),
        is at most ``face_layer_depth`` sqrt(l_ss r) (at l_c/l_ss = 1e3, order 4: 3 layers,
        sized at r = l_c, and 4, at r = 4 l_c, give J*/J_e within 2e-6).
    radius_extrapolation, extrapolation_ratio
        ``"auto"`` (with a cohesive zone), ``"on"``, ``"off"``: solve on the discs R and
        ``extrapolation_ratio`` R and extrapolate J*_tip (through delta_f), the domain J*
        and delta_f linearly in 1/R to R = infinity.  With a zone the K-field on the arc
        misses the far field's r^(-1/2) term (the zone shifts the apparent tip), an error
        in J*/J_e of ~ 0.1-0.4 l_c/R that is large against J*/J_e ~ 1e-3 at l_c/l_ss =
        1e5 (at l_c/l_ss = 1e3: J*/J_e = 0.018566, 0.016486, 0.016161, 0.016124 at R = 1e2,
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

    def face_layer_levels(self, problem: TipProblem) -> int:
        """Geometric layers toward x2 = 0 along the whole crack face and ligament (RefineHP
        levels; 0: none).  As many as make the thinnest layer at r = ``face_layer_radius``
        max(l_ss, l_c) at most ``face_layer_depth * sqrt(l_ss r)``, the thickness of the
        solvent layer along the zone and the faces there; the same number on every face
        segment (where it changes RefineHP leaves hanging nodes).  ``face_layers``:
        ``"auto"`` makes them with a cohesive zone."""
        if self.face_layers == "off" or (self.face_layers == "auto" and not problem.cohesive):
            return 0
        unit = problem.largest_length
        lss, r = problem.l_ss / unit, self.face_layer_radius
        thinnest = self.face_layer_depth * math.sqrt(lss * r)
        return int(min(40, max(1, math.ceil(math.log(thinnest / (self.size_ratio * r)) / math.log(self.tip_factor)))))

    def resolved_extrapolation_ratio(self, problem: TipProblem) -> float | None:
        """R / R_inner of the Richardson extrapolation R -> infinity (``None``: off);
        ``radius_extrapolation = "auto"`` extrapolates with a cohesive zone."""
        on = self.radius_extrapolation == "on" or (self.radius_extrapolation == "auto"
                                                   and problem.cohesive)
        return self.extrapolation_ratio if on else None

    def jintegral_radii_for(self, problem: TipProblem) -> tuple[float, ...]:
        """The J* radii in the model's length unit: ``zone_jintegral_radii`` (times l_c)
        when a cohesive zone is longer than l_ss, else ``jintegral_radii``."""
        lc = problem.lc_over_lss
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
