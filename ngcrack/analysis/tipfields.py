"""Fields around the crack tip of a strip solution: the angular fields on half circles with
their asymptotic forms (Fig. 7), the fields along x2 = 0 (Figs. 4, 5, 8), and
:func:`tip_fields`, which fits the crack-tip parameters (:mod:`ngcrack.analysis.tipfits`) and
samples both; what ``Result.tipfields`` holds.  Like the fits, it reads the live solution
and reports in the paper's normalisation (see :mod:`ngcrack.analysis.tipfits`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..physics import asymptotics as asy
from .evaluation import evaluate
from .tipfits import TipParameters, fit_tip_parameters

__all__ = ["AngularFields", "AxisFields", "ANGULAR_FIELDS", "TipFields", "tip_fields", "sample_angular",
           "sample_axis", "drop_tip_flags", "fit_tip_parameters"]


@dataclass
class AngularFields:
    """Fields on the half circle of radius ``r`` around the tip (Fig. 7).

    ``values`` and ``asymptotic`` map sigma11, sigma22, sigma12, c, mu to arrays over
    ``theta`` (0 ahead, pi on the face); ``asymptotic`` evaluates (4.1), (4.6)-(4.8)
    with the fitted parameters.  Normalisation as :data:`ngcrack.result.FIELD_NORMALISATION`.
    """

    r: float
    theta: np.ndarray
    values: dict[str, np.ndarray]
    asymptotic: dict[str, np.ndarray]


@dataclass
class AxisFields:
    """Fields along x2 = 0 (x1 < 0 the upper crack face, x1 > 0 the ligament):
    opening delta/(h eps_inf) = 2 u2 on the face, stresses, mu, c (Figs. 4, 5, 8)."""

    x1: np.ndarray
    opening: np.ndarray
    sigma11: np.ndarray
    sigma22: np.ndarray
    mu: np.ndarray
    c: np.ndarray


# -- sampling -------------------------------------------------------------------------------
ANGULAR_FIELDS = ("sigma11", "sigma22", "sigma12", "c", "mu")


def sample_angular(result, r: float, *, tip: TipParameters | None = None,
                   n_theta: int = 91) -> AngularFields:
    """sigma_ij, Omega(c - c0) and mu on the half circle of radius r (Fig. 7), with the
    asymptotic forms (4.1), (4.6), (4.7) at the fitted parameters ``tip`` (fitted here
    when ``None``).  An unresolved T enters the curves with its least-squares number
    (``Fit.fitted``); it is still reported unresolved."""
    p = result.problem
    tip = tip if tip is not None else fit_tip_parameters(result)
    theta = np.linspace(0.0, math.pi, n_theta)
    values = evaluate(result, ANGULAR_FIELDS, r, theta)
    nu, cond = p.poisson_ratio, p.condition
    def drawn(fit, imposed):  # the curves are drawn with the fitted number either way
        return imposed if fit is None else fit.value if fit.resolved else fit.fitted

    T, kappa, mu_tip = drawn(tip.T, None), drawn(tip.kappa, 3.0), drawn(tip.mu_tip, 0.0)
    c1 = asy.concentration_constant(T=T, mu_tip=mu_tip, poisson_ratio=nu, condition=cond)
    model = asy.stress_field(r, theta, K=tip.KI, T=T)
    model["c"] = asy.concentration(r, theta, K=tip.KI, c1=c1, poisson_ratio=nu, condition=cond)
    model["mu"] = asy.chemical_potential(r, theta, K=tip.KI, kappa=kappa,
                                         mu_tip=mu_tip, peclet=p.peclet,
                                         poisson_ratio=nu, condition=cond)
    model = {k: np.broadcast_to(np.asarray(v, dtype=float), theta.shape).copy() for k, v in model.items()}
    return AngularFields(r=float(r), theta=theta, values=values, asymptotic=model)


def sample_axis(result, x1) -> AxisFields:
    """Fields along x2 = 0 at the signed positions ``x1`` (see :class:`AxisFields`)."""
    x1 = np.asarray(x1, dtype=float)
    theta = np.where(x1 < 0, math.pi, 0.0)
    v = evaluate(result, ["u2", "sigma11", "sigma22", "mu", "c"], np.abs(x1), theta)
    opening = np.where(x1 < 0, 2 * v["u2"], 0.0)
    return AxisFields(x1=x1, opening=opening, sigma11=v["sigma11"], sigma22=v["sigma22"],
                      mu=v["mu"], c=v["c"])


@dataclass
class TipFields:
    """What :func:`tip_fields` returns and ``Result.tipfields`` holds (HDF5 group /tipfields)."""

    parameters: TipParameters
    angular: list[AngularFields] = field(default_factory=list)
    axis: AxisFields | None = None


def tip_fields(result, *, radii=(), axis_x1=None, cohesive_length: float | None = None,
               richer=None) -> TipFields:
    """Fit the crack-tip parameters and sample the angular fields at ``radii`` and the
    fields along x2 = 0 at ``axis_x1`` (signed).  ``cohesive_length`` defaults to the
    problem's (``None`` without a zone); ``richer`` (a result on a richer discretisation)
    puts the discretisation error into the bars (:func:`fit_tip_parameters`).  An
    unresolved parameter is reported by the parameters themselves (``None`` and its reason in
    the summary), not as a flag of the solve: the flags of ``result`` are left without
    ``*_unresolved`` codes (:func:`drop_tip_flags`)."""
    if cohesive_length is None:
        cohesive_length = getattr(result.problem, "cohesive_length", None)
    tip = fit_tip_parameters(result, cohesive_length=cohesive_length, richer=richer)
    drop_tip_flags(result)
    angular = [sample_angular(result, float(r), tip=tip) for r in radii]
    axis = sample_axis(result, axis_x1) if axis_x1 is not None else None
    return TipFields(parameters=tip, angular=angular, axis=axis)


def drop_tip_flags(result) -> None:
    """Remove the ``*_unresolved`` codes of :data:`ngcrack.analysis.checks.TIP_FLAGS` from ``result.flags``
    (written there by earlier versions): an unresolved crack-tip fit is a property of the fit,
    reported with it (``tip_unresolved``, ``tip_unresolved_reasons``), not a failed check of the
    solve."""
    from ..analysis.checks import TIP_FLAGS, flag_code

    result.flags[:] = [f for f in result.flags if flag_code(f) not in TIP_FLAGS.values()]
