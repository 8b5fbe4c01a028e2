"""How the strip is discretised: element order, tip refinement, domain length, J* domains.

Kept apart from the problem (the physics) so that convergence studies vary one
without touching the other.  Defaults come from the studies in ``benchmarks/``
(see the README's table).  :meth:`Discretization.for_tolerance` picks the cheapest
discretisation known to meet an accuracy on J*/J_e (3.6), (5.8) from the tolerance table
(:mod:`ngcrack.inputs.tolerance`): what ``ngcrack run --tol`` solves with.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace

from ..validation import check, check_bool, check_choice, check_radii, check_range
from .tolerance import DEFAULT_TOLERANCE, check_tolerance, tolerance_choice

__all__ = ["Discretization", "INVERSES", "TIP_PATCH", "TIP_FIT_ORDER", "TIP_FIT_DEPTH", "tip_fit_discretizations",
           "resolved_file_attrs"]

INVERSES = ("auto", "umfpack", "pardiso")
"""Direct solvers for the nonsymmetric systems.  ``auto`` takes pardiso when NGSolve
has it (with ``mkl`` installed) and umfpack otherwise.  Cholesky-type inverses are
not offered: they return wrong answers on nonsymmetric matrices without an error."""


@dataclass(frozen=True, kw_only=True)
class Discretization:
    """Discretisation settings.

    Parameters
    ----------
    order
        Polynomial order p of the chemical potential (H1); the displacement has
        order p + ``displacement_offset``.  1 <= p <= 10.
    displacement_offset
        Displacement order minus ``order``, 1 or 2; ``None`` takes 1 without a
        cohesive zone and 2 with one: the zone's J*_tip, from the opening at one point
        (5.8), (5.10), converges more slowly in order than the domain J* (the study:
        docs/notes/convergence.md, "Discretisation defaults").
    maxh
        Element size in the unstretched core around the tip, in units of h.
    tip_maxh
        Element size at the tip vertex before the geometric refinement
        (``None``: ``maxh``); Netgen grades the mesh from it to ``maxh``.
        Its default, with ``tip_factor`` 0.3, is chosen from benchmarks/defaults.py.  Another
        value can leave a poor star of elements at the tip (J* off by up to 1e-3 at Pe >= 1e3):
        give ``tip_patch`` with it (docs/notes/convergence.md, "Discretisation defaults").
    tip_patch
        Radius r/h of a half circle around the tip that the mesh follows, so that the elements
        at the tip, which ``Mesh.RefineHP`` copies at every refinement level, are meshed from that
        circle alone and are the same whatever the rest of the strip; ``"off"``: none; ``None``
        (the default): :data:`TIP_PATCH` for a cohesive zone where the strip's ends depend on Pe
        (l_ss > h: they lie 40 l_ss from the tip), none elsewhere (where the ends do not depend
        on Pe the whole mesh is the same at every Pe; without a zone J* comes from the domains,
        which the patch moves by less than 6e-6).  The circle keeps the cohesive zone's J*_tip,
        a point value of the opening (5.8), (5.10), from changing with the strip's length: 1.4e-5
        off with it against 3.0e-3 without (benchmarks/tip_patch.py; the study and why it is not
        used everywhere: docs/notes/convergence.md, "Discretisation defaults").  A number below
        the smallest of ``jintegral_radii`` forces it.
    tip_levels
        Geometric refinement levels at the tip; ``None`` chooses them from the
        problem so that the tip elements reach ``tip_depth`` times the smallest
        physical length (h, l_ss).
    tip_depth
        See ``tip_levels``.
    tip_factor
        Size ratio between successive refinement layers (0 < factor < 1).
    wake
        Geometric layers along the crack face behind the tip (over the length
        ``wake`` of ``geometry/strip.toml``) down to ``wake_depth * l_ss``, for the
        solvent boundary layer of thickness ~ sqrt(l_ss |x1|) that trails a fast
        crack; only made when l_ss < h.  ``"auto"`` makes them in plane strain
        and with a cohesive zone, whose J*_tip from one point of the opening they make
        converge in order, but not in plane stress without a zone, where they change
        J*/J_e by less than 5e-5 at twice the cost (docs/notes/convergence.md,
        "Discretisation defaults").  ``"on"``/``"off"`` force them.
    wake_depth
        See ``wake``.
    ligament_layers
        The same geometric layers on the ligament ahead of the tip (over the length
        ``ahead`` of ``geometry/strip.toml``, down to ``wake_depth * l_ss``), for the
        layer of solvent that a solvent-permeable cohesive zone draws from the bulk
        along the ligament (thickness ~ sqrt(l_ss x1)).  ``"auto"`` makes them for the
        permeable zone when l_ss < h (at Pe = 1e6, l_c/h = 1e-5, order 5: J*/J_e 1.2e-4 off
        without them, 1e-5 with them).  ``"on"``/``"off"`` force them.
    length
        Each end of the strip lies ``length * max(h, l_ss)`` from the tip, except the left
        end behind impermeable faces without a permeable zone, which lies ``length * h``
        behind it (the wake is drained there: ``ngcrack.models.strip.drained_wake``).
    jintegral_radii
        Radii r1/h of the J* weights q = (1 - r^2/r1^2)^4; at least two, each
        inside the strip (r1 < h), so that every result carries the spread of J*
        over domains.
    supg
        Streamline-upwind Petrov-Galerkin stabilisation of the diffusion equation.
    inverse
        Direct solver, one of :data:`INVERSES`.
    tol
        The accuracy on J*/J_e this discretisation is meant to meet (:meth:`for_tolerance` sets
        it; ``None``: none stated).  With a cohesive zone, a result whose J*_tip and domain J*
        differ by more than it carries the flag ``tol_unverified``
        (:func:`ngcrack.analysis.checks.result_flags`).  Not a setting of the mesh or the spaces.
    """

    order: int = 5
    displacement_offset: int | None = None
    maxh: float = 0.5
    tip_maxh: float | None = 0.05
    tip_patch: float | str | None = None
    tip_levels: int | None = None
    tip_depth: float = 1e-3
    tip_factor: float = 0.3
    wake: str = "auto"
    wake_depth: float = 0.1
    ligament_layers: str = "auto"
    length: float = 40.0
    jintegral_radii: tuple[float, ...] = (0.3, 0.5, 0.8)
    supg: bool = True
    inverse: str = "auto"
    tol: float | None = None

    def __post_init__(self):
        check("order", self.order)
        if self.tol is not None:
            object.__setattr__(self, "tol", check_tolerance(self.tol))
        if self.displacement_offset is not None:
            check("displacement_offset", self.displacement_offset)
        check("maxh", self.maxh)
        if self.tip_maxh is not None:
            check("tip_maxh", self.tip_maxh, key="maxh", high=self.maxh)
        if self.tip_levels is not None:
            check("tip_levels", self.tip_levels)
        check("tip_depth", self.tip_depth)
        check("tip_factor", self.tip_factor)
        check_choice("wake", self.wake, ("auto", "on", "off"))
        check("wake_depth", self.wake_depth)
        check_choice("ligament_layers", self.ligament_layers, ("auto", "on", "off"))
        check("length", self.length)
        radii = check_radii("jintegral_radii", self.jintegral_radii, high=1, what="(0, 1)")
        object.__setattr__(self, "jintegral_radii", radii)
        if isinstance(self.tip_patch, str):
            check_choice("tip_patch", self.tip_patch, ("off",))
        elif self.tip_patch is not None:
            check_range("tip_patch", self.tip_patch, low=0.0, high=min(radii), low_open=True, high_open=True,
                        why=f"below the smallest J* radius {min(radii):g} (jintegral_radii), in units of h")
        check_bool("supg", self.supg)
        check_choice("inverse", self.inverse, INVERSES)

    def resolved_tip_levels(self, smallest_length: float) -> int:
        """Refinement levels that bring the tip elements below tip_depth * smallest_length."""
        if self.tip_maxh is not None:
            check_range("tip_maxh", self.tip_maxh, low=0, high=self.maxh, low_open=True)
        if self.tip_levels is not None:
            return self.tip_levels
        target = self.tip_depth * min(1.0, smallest_length)
        return max(1, math.ceil(math.log(target / self.tip_size) / math.log(self.tip_factor)))

    @property
    def tip_size(self) -> float:
        """Element size at the tip before the geometric refinement."""
        return self.maxh if self.tip_maxh is None else self.tip_maxh

    def resolved_wake_levels(self, diffusion_length: float, condition: str, zone: str | None = None) -> int:
        """Layers along the crack face: down to wake_depth * l_ss; none when l_ss >= h."""
        wanted = self.wake == "on" or (self.wake == "auto" and (condition == "strain" or zone is not None))
        return self._layer_levels(diffusion_length) if wanted else 0

    def resolved_tip_patch(self, diffusion_length: float, zone: str | None) -> float | None:
        """The radius of the circle around the tip (see ``tip_patch``), or ``None``."""
        if self.tip_patch is None:
            return TIP_PATCH if zone is not None and diffusion_length > 1.0 else None
        return None if self.tip_patch == "off" else float(self.tip_patch)

    def resolved_displacement_offset(self, zone: str | None) -> int:
        """Displacement order minus ``order`` (see ``displacement_offset``)."""
        if self.displacement_offset is not None:
            return self.displacement_offset
        return 1 if zone is None else 2

    def resolved_ligament_levels(self, diffusion_length: float, zone: str | None) -> int:
        """Layers along the ligament (see ``ligament_layers``); none when l_ss >= h."""
        wanted = self.ligament_layers == "on" or (self.ligament_layers == "auto" and zone == "permeable")
        return self._layer_levels(diffusion_length) if wanted else 0

    def _layer_levels(self, diffusion_length: float) -> int:
        """Geometric layers from the tip size down to wake_depth * l_ss; none when l_ss >= h."""
        if diffusion_length >= 1.0:
            return 0
        target = self.wake_depth * diffusion_length
        return max(1, math.ceil(math.log(target / self.tip_size) / math.log(self.tip_factor)))

    def plane(self) -> Discretization:
        """The settings of the 2D strip mesh: itself (a sheet's are its
        :meth:`ngcrack.inputs.sheet.SheetDiscretization.plane`)."""
        return self

    def to_dict(self) -> dict:
        d = asdict(self)
        d["jintegral_radii"] = list(self.jintegral_radii)
        return d

    @classmethod
    def for_tolerance(cls, problem, tol: float = DEFAULT_TOLERANCE, **overrides) -> Discretization:
        """The cheapest discretisation known to meet ``tol`` on J*/J_e for ``problem``
        (:func:`ngcrack.inputs.tolerance.tolerance_choice`), with ``overrides`` (any field) taking precedence.

        ``Discretization()`` itself is not changed by this: the API's default stays the one
        found within 4.3e-5 of the converged J*/J_e at every case of benchmarks/defaults.py;
        ``ngcrack run`` uses this with ``--tol`` (default 1e-4)."""
        choice = tolerance_choice(problem, tol)  # checks tol
        return cls(**{**choice.settings, "tol": choice.tol, **overrides})


TIP_FIT_ORDER = 5
"""The lowest element order of the crack-tip fits' own solve (:func:`tip_fit_discretizations`)."""
TIP_FIT_DEPTH = 1e-4
"""The largest ``tip_depth`` of the crack-tip fits' own solve: its innermost elements lie below
1e-4 min(h, l_ss), so that the mu fits (windows from 2.5 innermost element sizes on) sit at
r << l_ss (:mod:`ngcrack.physics.tipwindows`)."""


def tip_fit_discretizations(base: Discretization) -> tuple[Discretization, Discretization]:
    """The two discretisations of the crack-tip fits (K_I, T, kappa, mu_tip, c1 of Section 4) of a
    run solved with ``base``: the fitted one, ``base`` with at least :data:`TIP_FIT_ORDER` and its
    tip graded to at most :data:`TIP_FIT_DEPTH` (``tip_levels`` cleared, ``tol`` None: it is chosen
    for the fits, not for J*/J_e), and its richer companion, one order more (at most 10) and the
    tip graded 10 times deeper, whose change of each fit is the discretisation part of the fit's
    error bar (:func:`ngcrack.analysis.tipfits.fit_tip_parameters` with ``richer``).  ``base``
    itself when it is already that fine (then the run's own solve is fitted)."""
    depth = min(base.tip_depth, TIP_FIT_DEPTH)
    fitted = base if (base.order >= TIP_FIT_ORDER and base.tip_levels is None and base.tip_depth <= TIP_FIT_DEPTH) \
        else replace(base, order=max(base.order, TIP_FIT_ORDER), tip_depth=depth, tip_levels=None, tol=None)
    richer = replace(fitted, order=min(fitted.order + 1, 10), tip_depth=fitted.tip_depth / 10, tol=None)
    return fitted, richer


TIP_PATCH = 0.1
"""The radius r/h of the default ``tip_patch``'s circle: twice the tip size 0.05 h, below the J* radii.
An exploratory run of benchmarks/tip_patch.py's 25 cases with 0.1 and 0.15, against the order-6
reference without a circle: 0.1 within 1.1e-5 in every case, 0.15 once 7.9e-5 off (not kept in
benchmarks/results; the file holds 0.1 against the reference with the circle)."""


def resolved_file_attrs(problem, discretization: Discretization) -> dict:
    """The root attributes of a strip's result file that the discretisation resolves:
    ``tip_levels_resolved``, the geometric tip levels :meth:`Discretization.resolved_tip_levels`
    gives for the problem's smallest length (none for the finite-strain gel's discretisation)."""
    if not isinstance(discretization, Discretization):
        return {}
    return {"tip_levels_resolved": discretization.resolved_tip_levels(problem.smallest_length)}
