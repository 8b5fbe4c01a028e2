"""The 3D sheet's inputs: :class:`SheetProblem` (what is solved) and :class:`SheetDiscretization`
(how), built on the strip's (:mod:`ngcrack.inputs.strip`, :mod:`ngcrack.inputs.discretization`): the sheet
is the strip extruded through its thickness.

A module of its own, as :mod:`ngcrack.inputs.tip`: a strip run does not build the classes it does
not use (docs/notes/speed.md).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

from ..validation import SUPG_CAPS, check, check_bool, check_choice
from .discretization import INVERSES, Discretization
from .strip import StripLengths, StripProblem, check_faces, check_no_law

__all__ = ["SheetProblem", "SheetDiscretization"]



@dataclass(frozen=True, kw_only=True)
class SheetProblem(StripLengths):
    """The pure-shear strip as a 3D sheet of thickness t (beyond the paper: does plane stress hold?).

    The strip of :class:`~ngcrack.inputs.strip.StripProblem` (half-width h = 1, semi-infinite crack on x2 = 0 through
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
        As for :class:`~ngcrack.inputs.strip.StripProblem`.
    cohesive_length, zone
        The cohesive zone on the ligament plane x2 = 0, as for :class:`~ngcrack.inputs.strip.StripProblem`; verified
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
    law: Any = None

    def __post_init__(self):
        check_no_law(self, 'sheet (SheetProblem)')
        check("peclet", self.peclet, key="peclet_sheet")
        check("thickness", self.thickness)
        check("poisson_ratio", self.poisson_ratio)
        check("applied_strain", self.applied_strain)
        check_faces(self)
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
        d = {"model": self.model, **asdict(self)}
        del d["law"]  # always None: not one of the model's keys
        return d


@dataclass(frozen=True, kw_only=True)
class SheetDiscretization:
    """Discretisation of the 3D sheet (:class:`ngcrack.SheetProblem`): the strip's 2D mesh
    (:class:`~ngcrack.inputs.discretization.Discretization`'s mesh settings) extruded in x3 into prisms (hexahedra where
    RefineHP leaves quadrilaterals) over layers graded toward the free face.

    Parameters
    ----------
    order
        Order of mu (H1); the displacement has ``order + displacement_offset``.  3: chosen from
        benchmarks/results/sheet_convergence.csv (order 3/4 within 1.5e-4 of order 4/5 where
        both were solved; docs/guide/sheet.md).
    displacement_offset
        1 or 2.
    surface_layer
        The thinnest x3 layer, at the free face x3 = t/2, as a fraction of min(l_ss, t/2) (the
        level nearest 0.9 t/2 is then moved onto it, the inner edge of the surface band:
        :func:`ngcrack.models.sheet.sheet_levels`).
    layer_ratio
        Thickness ratio of a layer to the one below it (toward the mid-plane they grow; none is
        thicker than t/6).  In benchmarks/results/sheet_convergence.csv, ``surface_layer`` 0.0625 ...
        0.25 with ratio 0.5 ... 0.3 move the thickness mean by at most 7e-6.
    max_layers
        At most this many layers over the half-thickness.
    maxh, tip_maxh, tip_patch, tip_levels, tip_depth, tip_factor, length, jintegral_radii
        The 2D strip mesh's settings (:class:`~ngcrack.inputs.discretization.Discretization`).
        ``tip_patch`` as there: by default a circle of :data:`~ngcrack.inputs.discretization.TIP_PATCH` h
        around the tip for a cohesive zone where l_ss > h (Pe < 1), chosen from
        benchmarks/sheet_zone.py --part patch (docs/notes/reliability.md).
    supg, inverse
        As for :class:`~ngcrack.inputs.discretization.Discretization`.
    supg_cap
        What caps SUPG's tau by its diffusive limit (:attr:`ngcrack.fem.assembly.CoupledProblem.supg_cap`):
        ``"element"``, each element's smallest extent, which on the sheet is its x3 layer, so that
        tau all but vanishes wherever the layers are far thinner than the elements are wide (a thin
        sheet's, whose mean then moves with the in-plane mesh); ``"in-plane"``, its smallest extent
        in x1, x2, as on the strip (the SUPG lever: docs/guide/sheet.md, "Real sheets").
    core_radius, outer_order
        With ``core_radius`` (units of h) the full orders only in the core, the elements with a
        vertex closer than it to the front (the line x1 = x2 = 0); the elements wholly outside
        it get mu of order ``outer_order`` and the displacement of ``outer_order +
        displacement_offset`` (:func:`ngcrack.fem.assembly.set_element_orders`; faces and edges shared
        with the core keep the full orders).  Away from the front the sheet is in plane stress
        and smooth, and most of the factor's fill is there (benchmarks/sheet_scale.py,
        docs/guide/sheet.md, "Real sheets").  It must exceed the largest J* radius, so that the
        domain integrals see the full orders, and is meant to hold the diffusion zone (a few
        l_ss) and the 3D region (a few t) too: at Pe = 1 (l_ss = h), t/h = 0.02, order 2/3 with
        1/2 beyond r = 1 moves the thickness mean by 1.5e-4, at Pe = 1e3, t/h = 1, order 3/4 by
        5e-5.  None: the full orders everywhere.
    inner_radius, inner_from, inner_order
        With ``inner_radius`` (units of h) mu of order ``inner_order`` (the displacement
        ``displacement_offset`` more) on the elements whose nearest vertex lies between
        ``inner_from`` l_ss and ``inner_radius`` h from the front: there a fast crack's fields have
        passed from drained (r << l_ss) to undrained (r >> l_ss), nearly incompressible in the
        sheet's interior, and order 3/4 is not enough (benchmarks/sheet_scale.py, docs/guide/sheet.md,
        "Real sheets"); the elements closer than ``inner_from`` l_ss, in the drained singular field,
        keep the core's order.  It must not exceed ``core_radius``.  None: no inner tier.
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
    core_radius: float | None = None
    outer_order: int = 1
    inner_radius: float | None = None
    inner_from: float = 1.0
    inner_order: int = 4
    supg_cap: str = "element"

    def __post_init__(self):
        check("order", self.order)
        check("displacement_offset", self.displacement_offset)
        check("surface_layer", self.surface_layer)
        check("layer_ratio", self.layer_ratio)
        check("max_layers", self.max_layers)
        check("memory_limit_gib", self.memory_limit_gib)
        object.__setattr__(self, "jintegral_radii", self.plane().jintegral_radii)
        check("outer_order", self.outer_order)
        if self.outer_order > self.order:
            raise ValueError(f"outer_order = {self.outer_order!r} must lie in [1, order = {self.order}]")
        if self.core_radius is not None:
            check("core_radius", self.core_radius)
            if not self.core_radius > max(self.jintegral_radii):
                raise ValueError(f"core_radius = {self.core_radius!r} must exceed the largest J* radius "
                                 f"{max(self.jintegral_radii):g} (the domain integrals need the full orders)")
        check("inner_order", self.inner_order)
        check("inner_from", self.inner_from)
        if self.inner_radius is not None:
            check("inner_radius", self.inner_radius)
            if self.core_radius is not None and self.inner_radius > self.core_radius:
                raise ValueError(f"inner_radius = {self.inner_radius!r} must not exceed core_radius = "
                                 f"{self.core_radius!r} (units of h)")
            if self.inner_order < self.order:
                raise ValueError(f"inner_order = {self.inner_order!r} must be at least order = {self.order}")
        check_bool("supg", self.supg)
        check_choice("supg_cap", self.supg_cap, SUPG_CAPS)
        check_choice("inverse", self.inverse, INVERSES)

    def plane(self) -> Discretization:
        """The 2D strip discretisation whose mesh is extruded (its mesh settings; its order is
        this one's, unused by the mesh)."""
        return Discretization(order=self.order, maxh=self.maxh, tip_maxh=self.tip_maxh,
                              tip_levels=self.tip_levels, tip_depth=self.tip_depth,
                              tip_factor=self.tip_factor, wake="off", ligament_layers="off",
                              length=self.length, jintegral_radii=self.jintegral_radii, tip_patch=self.tip_patch,
                              supg=self.supg, inverse=self.inverse)

    def order_label(self) -> str:
        """The orders in the one notation of the sheet's messages, JSON (``orders``) and docs:
        ``"3/4 (mu/u)"``, the order of mu / the order of the displacement; with a core,
        ``"3/4 (mu/u), 1/2 beyond r = 1"``."""
        label = f"{self.order}/{self.order + self.displacement_offset} (mu/u)"
        if self.core_radius is not None:
            outer = f"{self.outer_order}/{self.outer_order + self.displacement_offset}"
            label += f", {outer} beyond r = {self.core_radius:g}"
        if self.inner_radius is not None:
            inner = f"{self.inner_order}/{self.inner_order + self.displacement_offset}"
            label += f", {inner} for r from {self.inner_from:g} l_ss to {self.inner_radius:g}"
        return label

    def resolved_displacement_offset(self, zone: str | None = None) -> int:
        return self.displacement_offset

    def to_dict(self) -> dict:
        d = asdict(self)
        d["jintegral_radii"] = list(self.jintegral_radii)
        return d
