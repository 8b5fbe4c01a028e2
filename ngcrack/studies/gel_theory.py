"""The finite-strain gel as the theory a pure-shear test is read with (section 14 of the formulation).

:class:`GelTheory` has the interface of :class:`ngcrack.studies.theory.LinearTheory`, so that
:func:`ngcrack.studies.toughness.invert_row` and :func:`ngcrack.studies.toughness.intrinsic_toughness`
take it as they are.  Its Lambda = J*/J_e comes from the finite-strain gel strip
(:func:`ngcrack.models.gel_strip.solve_gel_problem`) at the row's stretch lam = 1 + eps_inf (eps_inf
measured from the free-swollen strip) and Pe, and its J_e is the strip's,

    J_e = G h (lam^2 + lam^-2 - 2)       (= 4 G eps_inf^2 h (1 - eps_inf + O(eps_inf^2))),

G the linearised shear modulus of the swollen gel (the material file's ``shear_modulus``), h the
swollen half-height.  Pe = adot h/D with D the effective diffusivity of the condition, the
linearised D*_s in plane stress and D* in plane strain (:meth:`ngcrack.studies.units.Material.
effective_diffusivity` at the gel's nu: ``diffusivity_3d`` is D*, D*_s = D*/(2(1 - nu))), which is
what the strip is normalised by (V = Pe with D* of the condition = 1).  So Gamma_ss = J* =
(J*/J_e) J_e, and at small strain the gel's Gamma_ss and the linear theory's agree to O(eps_inf).

Accuracy of one Lambda: |J*_k - J*_(k-1)|/J*_k, the strip at order k and k - 1 on the same mesh
(the estimate of :func:`ngcrack.models.gel_strip.solve_with_error`; convergence in the order is
exponential, docs/notes/gel.md).  Every solve is kept per (Pe, lam, order) for the run.  The strip's
range, lam in :data:`ngcrack.inputs.strip.GEL_STRETCH` and Pe in
:data:`ngcrack.inputs.strip.GEL_PECLET`, is the theory's (:meth:`GelTheory.check`,
:meth:`GelTheory.check_peclet`); there is no cohesive zone (not yet).

:func:`gel_toughness` inverts the rows with both theories: the gel's Gamma_ss (``toughness``), the
linear theory's at the gel's nu (``toughness_linear``, ``None`` with the reason in ``linear_source``
where it cannot take the row) and their ratio, each with its error bar.  :func:`gel_predict` runs
the other way: the strain at which the gel strip's J* equals a toughness, found by the secant
method on ln J*(ln eps_inf) at the speed's Pe, the linear theory's strain beside it.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace
from typing import Any

from ..validation import CONDITIONS, FACES, check_choice
from .theory import MAX_STRAIN, LinearTheory
from .toughness import (
    NEUTRAL_SLOPE,
    ToughnessTable,
    intrinsic_toughness,
    invert_row,
    measurement_slopes,
    toughness_errors,
)
from .toughness import predict as linear_predict
from .units import Experiment

__all__ = ["DEFAULT_ORDER", "GelTheory", "LINEAR_KEYS", "PREDICT_LINEAR_KEYS", "gel_toughness", "gel_predict",
           "PREDICT_RTOL"]

DEFAULT_ORDER = 3
"""The gel strip's order k of mu (u has k + 1) without ``order``; its error estimate is order k - 1."""

PREDICT_RTOL = 1e-6
"""|ln(J*/Gamma_ss)| at which :func:`gel_predict` stops the secant iteration in the strain."""

LINEAR_KEYS = ("stretch", "Lambda_linear", "J_e_linear", "toughness_linear", "toughness_linear_error",
               "toughness_ratio", "toughness_ratio_error", "linear_source")
"""The keys :func:`gel_toughness` adds to a row of the gel: the stretch lam = 1 + eps_inf, the linear
theory's Lambda, J_e = 4 G eps^2 h and Gamma_ss with its error bar, the ratio gel/linear of the two
Gamma_ss with its error bar (``None`` where the linear theory cannot take the row) and what the
linear theory did (its source, or ``"not computed: ..."`` with the reason)."""

PREDICT_LINEAR_KEYS = ("stretch", "applied_strain_error", "J_e_error", "Lambda_linear", "applied_strain_linear",
                       "J_e_linear", "strain_ratio", "strain_ratio_error", "linear_source")
"""The keys :func:`gel_predict` adds to a row of :func:`ngcrack.studies.toughness.predict`'s: the
stretch, the error bars of the strain and of J_e (from Lambda's accuracy), the linear theory's
Lambda, strain and J_e, the ratio gel/linear of the strains with its error bar, and the linear
theory's source (``"not computed: ..."`` with the reason where its strain exceeds its range)."""


def _gel_limits() -> tuple[tuple[float, float], tuple[float, float]]:
    """(GEL_STRETCH, GEL_PECLET): the ranges the finite-strain strip's problem checks."""
    from ..inputs.strip import GEL_PECLET, GEL_STRETCH

    return GEL_STRETCH, GEL_PECLET


class GelTheory:
    """The finite-strain gel strip (no cohesive zone) at one (law, faces, condition, order).

    ``law`` is a :class:`ngcrack.physics.gel.GelLaw`; ``order`` (>= 2) the strip's order of mu.
    ``solves`` and ``cpu_s`` count the strip solves made and their CPU time, ``points`` lists them.
    """

    name = "finite-strain gel law"
    cohesive_zone = False

    def __init__(self, law, *, faces: str = "immersed", condition: str = "stress", order: int = DEFAULT_ORDER):
        check_choice("faces", faces, FACES)
        check_choice("condition", condition, CONDITIONS)
        if not (isinstance(order, int) and 2 <= order <= 8):
            raise ValueError(f"order = {order!r} must be an integer in [2, 8] (the error estimate is order - 1)")
        self.law, self.faces, self.condition, self.order = law, faces, condition, order
        self.poisson_ratio = float(law.nu)
        self._solved: dict[tuple[float, float, int, int], float] = {}
        self.solves, self.cpu_s = 0, 0.0

    @property
    def points(self) -> tuple[tuple[float, float, int, int], ...]:
        """The (Pe, lam, order, extra tip levels) solved so far, in the order solved."""
        return tuple(self._solved)

    @property
    def max_strain(self) -> float:
        """The largest applied strain, lam - 1 at the top of the strip's stretch range."""
        return _gel_limits()[0][1] - 1.0

    @property
    def peclet_range(self) -> tuple[float, float]:
        return _gel_limits()[1]

    def describe(self) -> str:
        law = self.law
        return (f"finite-strain gel: N_Omega = {law.N_Omega:.6g}, chi = {law.chi:.6g}, mu0 = {law.mu0:g} "
                f"(lam0 = {law.lam0:.4f}, nu = {law.nu:.5f}), strip order {self.order} (+- from order "
                f"{self.order - 1}); J_e = G h (lam^2 + lam^-2 - 2)")

    def check(self, strain: float) -> str | None:
        """Why the gel strip cannot take a row at applied strain ``strain``, or ``None``."""
        (low, high), _ = _gel_limits()
        if not low < 1.0 + strain <= high:
            return (f"{strain:g} is outside the finite-strain gel strip's range: strains in ({low - 1:g}, "
                    f"{high - 1:g}] (stretch lam = 1 + eps in ({low:g}, {high:g}])")
        return None

    def check_peclet(self, peclet: float, experiment: Experiment | None = None) -> str | None:
        """Why the gel strip cannot take a row at ``peclet``, or ``None``; with ``experiment`` the
        message gives the range as crack speeds too."""
        low, high = self.peclet_range
        if low <= peclet <= high:
            return None
        speeds = ("" if experiment is None else
                  f" (crack speeds {experiment.speed(low):.3g} to {experiment.speed(high):.3g} m/s for this "
                  "gel and strip)")
        return (f"Pe = adot h/D = {peclet:.4g} is outside the finite-strain gel strip's range "
                f"[{low:g}, {high:g}]{speeds}; the linear theory takes any Pe at strains up to {MAX_STRAIN:g} "
                "(a material file without law = \"gel\")")

    def applied_J(self, experiment: Experiment, strain: float) -> float:
        """J_e = G h (lam^2 + lam^-2 - 2) (J/m^2), lam = 1 + ``strain`` (the strip's J_e)."""
        from ..physics.gel import j_elastic

        return experiment.material.shear_modulus * experiment.h * j_elastic(1.0 + strain)

    def lambda_at(self, peclet: float, stretch: float, order: int | None = None, extra_tip_levels: int = 0) -> float:
        """J*/J_e of the gel strip at (Pe, lam), order ``order`` (default the theory's), the default
        tip grading with ``extra_tip_levels`` more levels: one solve, kept for the run.  ``ValueError``
        outside the strip's range; a failed solve raises :class:`ngcrack.errors.SolveError`."""
        from ..inputs.gel import GelDiscretization
        from ..inputs.strip import StripProblem
        from ..models.gel_strip import solve_gel_problem

        order = self.order if order is None else order
        key = (float(peclet), float(stretch), order, extra_tip_levels)
        if key not in self._solved:
            problem = StripProblem(peclet=float(peclet), law=self.law, stretch=float(stretch), faces=self.faces,
                                   condition=self.condition)
            start = time.process_time()
            disc = GelDiscretization(order=order)
            result = solve_gel_problem(problem, replace(disc, tip_levels=disc.tip_levels + extra_tip_levels))
            self.cpu_s += time.process_time() - start
            self.solves += 1
            self._solved[key] = float(result.J_over_Je)
        return self._solved[key]

    def error_at(self, peclet: float, stretch: float) -> float:
        """The relative accuracy of :meth:`lambda_at`, as the gel strip's ``J_error``
        (:func:`ngcrack.models.gel_strip.solve_with_error`): (|J*_k - J*_(k-1)| + |J*_(k-1) with
        :data:`~ngcrack.models.gel_strip.TIP_ERROR_LEVELS` more tip levels - J*_(k-1)|)/J*_k (two more
        solves)."""
        from ..models.gel_strip import TIP_ERROR_LEVELS, error_parts

        high, low = self.lambda_at(peclet, stretch), self.lambda_at(peclet, stretch, self.order - 1)
        deeper = self.lambda_at(peclet, stretch, self.order - 1, TIP_ERROR_LEVELS)
        return sum(error_parts(high, low, deeper)) / high

    def no_zone(self, peclet, strain=None):
        """``(Lambda, source)`` arrays at ``peclet`` and the stretch 1 + ``strain`` (required)."""
        import numpy as np

        if strain is None:
            raise ValueError("the finite-strain gel's Lambda depends on the applied strain: give strain")
        pe = np.atleast_1d(np.asarray(peclet, dtype=float))
        values = [self.lambda_at(float(p), 1.0 + float(strain)) for p in pe]
        return np.array(values), np.array([f"gel solve (order {self.order})"] * len(values))

    def no_zone_error(self, peclet: float, source: str, strain=None) -> float:
        """Relative accuracy of :meth:`no_zone`'s Lambda (:meth:`error_at`)."""
        if strain is None:
            raise ValueError("the finite-strain gel's Lambda depends on the applied strain: give strain")
        return self.error_at(peclet, 1.0 + float(strain))

    def _no_zone_only(self, *args, **kwargs):
        raise ValueError("the finite-strain gel strip has no cohesive zone (not yet): a tip_opening or a "
                         "cohesive_length needs the linear theory")

    zone = cohesive_length = opening_slope = _no_zone_only


def _ratio_error(ratio, parts) -> float:
    return ratio * math.sqrt(sum(p * p for p in parts))


def gel_toughness(experiment: Experiment, measurements, theory: GelTheory, *, rows=None,
                  use_table: bool = True) -> list[dict]:
    """Gamma_ss of each measurement with the finite-strain gel (:func:`intrinsic_toughness` with
    ``theory``) and, beside it, the linear theory's at the gel's nu with the ratio of the two
    (the keys :data:`LINEAR_KEYS`).

    The ratio's error bar: the two theories' accuracies (``toughness_error_table`` of each) and
    the measurement's errors carried through the ratio itself (d ln(ratio)/d ln x = the
    difference of the two theories' :func:`ngcrack.studies.toughness.measurement_slopes`; it is
    small, the strain's error entering both through J_e alike), in quadrature.  A row the linear
    theory cannot take (a strain above its :data:`ngcrack.studies.theory.MAX_STRAIN`) has
    ``None`` in the linear keys and the reason in ``linear_source``.
    """
    ms = list(measurements)
    out = intrinsic_toughness(experiment, ms, faces=theory.faces, rows=rows, theory=theory)
    linear = LinearTheory(poisson_ratio=theory.poisson_ratio, faces=theory.faces, condition=theory.condition,
                          use_table=use_table)
    for m, row in zip(ms, out):
        row["stretch"] = 1.0 + m.applied_strain
        if m.applied_strain > linear.max_strain:
            row.update({k: None for k in LINEAR_KEYS[1:-1]})
            row["linear_source"] = (f"not computed: the strain {m.applied_strain:g} exceeds {linear.max_strain:g}, "
                                    "beyond the reach of the linear poroelastic theory")
            continue
        lin = invert_row(linear, experiment, m)
        lin.update(toughness_errors(linear, experiment, m, lin))
        ratio = row["toughness"] / lin["toughness"]
        parts = [row["toughness_error_table"] / row["toughness"], lin["toughness_error_table"] / lin["toughness"]]
        gel_slopes, lin_slopes = (measurement_slopes(t, experiment, m, r) for t, r in ((theory, row), (linear, lin)))
        errors = {"crack_speed": m.speed_error, "applied_strain": m.strain_error}
        parts += [(gel_slopes[f] - lin_slopes[f]) * errors[f] / getattr(m, f) for f in gel_slopes]
        row.update({"Lambda_linear": lin["Lambda"], "J_e_linear": lin["J_e"], "toughness_linear": lin["toughness"],
                    "toughness_linear_error": lin["toughness_error"], "toughness_ratio": ratio,
                    "toughness_ratio_error": _ratio_error(ratio, parts), "linear_source": lin["source"]})
    return out


def _solve_strain(theory: GelTheory, experiment: Experiment, peclet: float, gamma: float, guess: float,
                  where: str, maxit: int = 12) -> tuple[float, float, float]:
    """The strain at which J* = J_e Lambda(Pe, lam) of the gel strip equals ``gamma``: the secant
    method on ln J*(ln eps_inf) from ``guess`` (the linear theory's strain; the first slope 2, as
    J_e ~ eps^2).  Returns (strain, the last |ln(J*/gamma)|, d ln J*/d ln eps); ``ValueError``
    when the strain leaves the strip's range."""
    top = theory.max_strain

    def residual(eps):
        return math.log(theory.applied_J(experiment, eps) * theory.lambda_at(peclet, 1.0 + eps) / gamma)

    x = math.log(min(guess, top))
    f = residual(math.exp(x))
    slope = 2.0
    for _ in range(maxit):
        if abs(f) < PREDICT_RTOL:
            return math.exp(x), abs(f), slope
        x_new = x - f / slope
        if x_new > math.log(top):
            if x >= math.log(top) - 1e-12:
                raise ValueError(f"{where}: Gamma_ss = {gamma:g} J/m^2 needs a strain above the finite-strain gel "
                                 f"strip's range (up to {top:g}): J* at {top:g} is "
                                 f"{gamma * math.exp(f):.4g} J/m^2")
            x_new = math.log(top)
        f_new = residual(math.exp(x_new))
        if x_new != x and f_new != f:
            slope = min(max((f_new - f) / (x_new - x), 0.5), 4.0)  # J* ~ eps^2 Lambda(eps), Lambda slowly varying
        x, f = x_new, f_new
    raise ValueError(f"{where}: the strain for Gamma_ss = {gamma:g} J/m^2 did not converge in {maxit} solves")


def gel_predict(experiment: Experiment, toughness: ToughnessTable, speeds, theory: GelTheory, *,
                step: float = 0.1, use_table: bool = True) -> list[dict]:
    """For a toughness Gamma_ss(adot), the strain and J_e of steady growth at each speed with the
    finite-strain gel, and its stability, with the linear theory's strain beside it
    (:data:`PREDICT_LINEAR_KEYS`): the rows of :func:`ngcrack.studies.toughness.predict`.

    The strain: J_e(eps) Lambda(Pe, 1 + eps) = Gamma_ss to :data:`PREDICT_RTOL` (:func:`_solve_strain`,
    a solve of the strip per step, usually three).  Its error bar: Lambda's accuracy (order k - 1)
    over d ln J*/d ln eps.  Stability: d ln J*/d ln adot at fixed strain from two more solves at
    Pe e^(+-step) (one-sided at an end of the strip's Pe range); ``"neutral"`` where the margin is
    below NEUTRAL_SLOPE or Lambda's accuracy over the step (the slope's own accuracy).
    """
    low, high = theory.peclet_range
    out = []
    for index, speed in enumerate(speeds, start=1):
        where = f"speed {index}"
        if not (math.isfinite(speed) and speed > 0):
            raise ValueError(f"{where}: {speed!r} must be a finite speed > 0 (m/s)")
        pe = experiment.peclet(speed)
        why = theory.check_peclet(pe, experiment)
        if why is not None:
            raise ValueError(f"{where} ({speed:g} m/s): {why}")
        gamma = toughness(speed)
        lin = linear_predict(experiment, toughness, [speed], faces=theory.faces, step=step, use_table=use_table)[0]
        strain, miss, slope = _solve_strain(theory, experiment, pe, gamma, lin["applied_strain"], where)
        lam = theory.lambda_at(pe, 1.0 + strain)
        error = theory.error_at(pe, 1.0 + strain) + miss  # Lambda's accuracy and where the iteration stopped
        p_lo, p_hi = max(pe * math.exp(-step), low), min(pe * math.exp(step), high)
        up, down = theory.lambda_at(p_hi, 1.0 + strain), theory.lambda_at(p_lo, 1.0 + strain)
        dlnJ = math.log(up / down) / math.log(p_hi / p_lo)
        margin = dlnJ - toughness.dlog(speed)
        neutral = max(NEUTRAL_SLOPE, 2.0 * error / math.log(p_hi / p_lo))
        state = "neutral" if abs(margin) < neutral else ("stable" if margin < 0 else "unstable")
        J_e = theory.applied_J(experiment, strain)
        row: dict[str, Any] = {
            "crack_speed": speed, "peclet": pe, "toughness": gamma, "Lambda": lam, "applied_strain": strain,
            "J_e": J_e, "dlnJ_dlnv": dlnJ, "dlnGamma_dlnv": toughness.dlog(speed), "stability": state,
            "source": f"gel solve (order {theory.order})", "g": None, "stretch": 1.0 + strain,
            "applied_strain_error": strain * error / slope, "J_e_error": J_e * error}
        if lin["applied_strain"] > MAX_STRAIN:
            row.update({k: None for k in PREDICT_LINEAR_KEYS[3:-1]})
            row["linear_source"] = (f"not computed: the linear theory's strain {lin['applied_strain']:.4g} exceeds "
                                    f"{MAX_STRAIN:g}, beyond its reach")
        else:
            ratio = strain / lin["applied_strain"]
            lin_error = _linear_accuracy(experiment, theory, pe, use_table)
            row.update({"Lambda_linear": lin["Lambda"], "applied_strain_linear": lin["applied_strain"],
                        "J_e_linear": lin["J_e"], "strain_ratio": ratio,
                        "strain_ratio_error": _ratio_error(ratio, [error / slope, 0.5 * lin_error]),
                        "linear_source": lin["source"]})
        out.append(row)
    return out


def _linear_accuracy(experiment: Experiment, theory: GelTheory, peclet: float, use_table: bool) -> float:
    """The relative accuracy of the linear theory's Lambda at ``peclet`` (its ``no_zone_error``)."""
    linear = LinearTheory(poisson_ratio=theory.poisson_ratio, faces=theory.faces, condition=theory.condition,
                          use_table=use_table)
    _, sources = linear.no_zone(peclet)
    return linear.no_zone_error(peclet, str(sources[0]))
