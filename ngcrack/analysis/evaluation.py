"""Evaluation of a live solution at points around the crack tip, in the paper's normalisation
(fields / eps_inf), for the tip-field fits (:mod:`ngcrack.analysis.tipfits`) and the sampling
(:mod:`ngcrack.analysis.tipfields`)."""

from __future__ import annotations

import math

import numpy as np

from ..fem.sampling import derived_fields, locate_points

__all__ = ["NUDGE", "live_solution", "field_functions", "evaluate"]

NUDGE = 1e-9
"""Angles this close to 0 or pi are moved inside the domain (relative)."""


def live_solution(result):
    """``result.solution``, checked to hold the live mesh and GridFunction."""
    sol = result.solution
    if not isinstance(sol, dict) or sol.get("gfu") is None or sol.get("mesh") is None:
        raise ValueError("the result carries no live solution: solve with keep_solution=True "
                         "or rebuild it with ngcrack.io.results.restore_solution")
    return sol


def field_functions(sol):
    """The derived fields (:func:`ngcrack.fem.sampling.derived_fields`) of a solution dict
    ``{"mesh", "gfu", "law"}``, made on the first call and kept in it as ``sol["fields"]``
    (CoefficientFunctions of the GridFunction: they follow its values), which the tip fits
    evaluate six times."""
    fields = sol.get("fields")
    if fields is None:
        fields = sol["fields"] = derived_fields(sol["law"], sol["gfu"].components)
    return fields


def evaluate(result, names, r, theta) -> dict:
    """Field values (normalised by eps_inf) at polar points (r, theta) around the tip.

    ``r`` and ``theta`` broadcast; theta is clipped into [nudge, pi - nudge] so that
    points on the ligament and the crack face fall inside the mesh.
    """
    sol = live_solution(result)
    cfs = field_functions(sol)
    r, theta = np.broadcast_arrays(np.asarray(r, dtype=float), np.asarray(theta, dtype=float))
    th = np.clip(theta, NUDGE, math.pi - NUDGE)
    pts = locate_points(sol["mesh"], (r * np.cos(th)).ravel(), (r * np.sin(th)).ravel())
    eps = result.problem.applied_strain
    return {k: cfs[k](pts).ravel().reshape(r.shape) / eps for k in names}
