"""Checks of every solve: what raises, what flags the result.

Raised (:class:`ngcrack.errors.SolveError`, with ``diagnostics``): a failed factorisation or
a singular matrix, a linear residual above 1e-8, Newton without convergence (with its
residual history), NaN or Inf in a field (named: u1, u2, mu) -- :func:`ngcrack.fem.checks.check_finite`, which
:mod:`ngcrack.fem.solver` calls -- and
a J* that is not finite (:func:`result_flags`).  A non-finite number is never returned.

Flagged (``Result.flags``, the result is returned): plausibility checks that a converged,
finite solution can still fail.  Each flag is one string ``"code: text"``; the codes are the
keys of :data:`FLAGS` (:func:`flag_code` reads the code back).  Flags travel with the result
into its HDF5 file, ``ngcrack run --json`` (``flags``, and ``flag_codes``), the sweep store
and :func:`ngcrack.sweep_table`; the command line prints them as ``ngcrack: warning: ...``.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import SolveError
from ..models.registry import model_of

__all__ = ["FLAGS", "TIP_FLAGS", "SPREAD_TOLERANCE", "ZONE_TOLERANCE", "APPLIED_TOLERANCE", "LIMIT_TOLERANCE",
           "SLOW_LIMIT_TOLERANCE", "flag",
           "flag_code", "flag_codes", "result_flags"]

SPREAD_TOLERANCE = 1e-3
"""Largest path dependence (max - min)/|mean| of J* over its domains that passes.  The
default discretisation gives 1e-7 to 5e-6 (benchmarks/defaults.py); order 1 at Pe = 10 gives
1.4e-3 and is flagged."""

ZONE_TOLERANCE = 1e-3
"""Largest relative difference between J*_tip (from the tip opening) and the domain J* with
the zone terms that passes (the default discretisation gives 5e-5 at order 5)."""

APPLIED_TOLERANCE = 1e-6
"""How far J*/J_e may exceed 1.  The energy balance of steady growth says J_e = J*_tip + the
solvent dissipation in the bulk (+ in a permeable zone), all >= 0: J* <= J_e with and without
a cohesive zone (with the layer in series even J* <= J_a = J_e/(1 + 2 l_c/h) < J_e,
impermeable).  Near nu = 1/2 both limits tend to 1; at nu = 0.4999999999 the solve gives
J*/J_e = 1 + 1.2e-7 (discretisation error)."""

FLAGS = {
    "J_path_dependence": f"the spread of J* over its domains exceeds {SPREAD_TOLERANCE:g}: the "
                         "discretisation does not resolve the fields (raise the order or the tip "
                         "refinement)",
    "J_tip_domain_mismatch": f"J*_tip from the tip opening and the domain J* with the zone terms "
                             f"differ by more than {ZONE_TOLERANCE:g} (relative)",
    "tol_unverified": "a cohesive zone solved for an accuracy tol (ngcrack run --tol, "
                      "Discretization.tol): J*_tip from the tip opening and the domain J* differ by more "
                      "than tol, so one of them is off by at least half of that and J*_tip may miss tol "
                      "(check with --error-estimate or a higher --order)",
    "J_above_applied": f"J*/J_e exceeds 1 + {APPLIED_TOLERANCE:g}: the crack tip cannot receive "
                       "more than the applied energy release rate",
    "J_negative": "J* < 0: the crack tip cannot give energy back",
    "J_radius_unresolved": "crack-tip model with a cohesive zone: the error bar of the "
                           "extrapolation of J* to an infinite disc exceeds 1e-3 of J* (the "
                           "flag text gives it)",
    "free_face_unresolved": "the 3D sheet without a cohesive zone: its local J* at the free face is "
                            "not converged (the corner singularity where the front meets the face), so "
                            "J_surface_over_Je is null; the mean over the outer tenth of the "
                            "half-thickness is given instead with its bar, or null when its bar exceeds "
                            "5 % of it",
    "J_off_limit": "a strip without a cohesive zone at Pe <= 1e-4 (>= 1e8) is more than "
                   "1e-4 (1e-3) off the closed-form slow (fast) limit",
    "stretch_not_reached": "the finite-strain gel: the load stepping stalled before the stretch asked "
                           "for; this result is the last converged stretch (its problem's stretch), the "
                           "flag text names the one asked for and why",
}
"""Flag codes and what they mean."""

TIP_FLAGS = {"KI_opening": "KI_opening_unresolved", "T": "T_unresolved", "kappa": "kappa_unresolved",
             "mu_tip": "mu_tip_unresolved", "c1": "c1_unresolved"}
"""The codes that earlier versions flagged for each crack-tip fit (:data:`ngcrack.analysis.tipfits.TIP_FITS`)
that the mesh did not resolve.  No solve is flagged with them now: an unresolved fit is reported by
the fit itself (``None`` in JSON, its name in ``tip_unresolved`` and why in ``tip_unresolved_reasons``,
once in the text summary), and :func:`ngcrack.analysis.tipfields.tip_fields` removes them from a
result's flags; they stay known codes so that the result files and stores that carry them read
back with their codes."""
FLAGS.update({code: f"(written by earlier versions only) the crack-tip fit of {name} was unresolved; "
                    "an unresolved fit is now reported by the fit itself: null, its name in tip_unresolved "
                    "and why in tip_unresolved_reasons"
              for name, code in TIP_FLAGS.items()})


def flag(code: str, text: str) -> str:
    """The flag string ``"code: text"`` (``code`` one of :data:`FLAGS`)."""
    if code not in FLAGS:
        raise ValueError(f"unknown flag code {code!r}")
    return f"{code}: {text}"


def flag_code(text: str) -> str:
    """The code of a flag string (``"other"`` for a flag not written by :func:`flag`)."""
    code = text.split(":", 1)[0].strip()
    return code if code in FLAGS else "other"


def flag_codes(flags) -> list[str]:
    """The codes of a list of flag strings."""
    return [flag_code(f) for f in flags]


LIMIT_TOLERANCE = 1e-3
"""How far J*/J_e of a strip without a zone may lie from the closed-form fast limit at Pe >= 1e8.
Chosen from benchmarks/edge_study.py (default discretisation, both faces, 0 <= nu <= 0.45): at
most 1.1e-4 in plane stress and 5.1e-4 in plane strain (Pe = 1e12, immersed, nu = 0.2414; the
shipped tables: 1.7e-4 at Pe = 1e7, nu = 0.45)."""
SLOW_LIMIT_TOLERANCE = 1e-4
"""The same for the slow limit at Pe <= 1e-4.  Chosen from benchmarks/edge_study.py (default
discretisation, both faces, both conditions, 0 <= nu <= 0.45): at most 1e-5 for
1e-10 <= Pe <= 1e-4, of which the physical O(Pe) departure is below 7e-6 (6.3e-5 at Pe = 1e-3,
the shipped tables)."""
SLOW_PECLET, FAST_PECLET = 1e-4, 1e8


def result_flags(*, J_domains, J_star: float, J_domain_mean: float, spread: float,
                 zone: str | None, problem=None, tol: float | None = None) -> list[str]:
    """The plausibility flags of a solve (see the module docstring); ``SolveError`` when J*
    is not finite.  Values are J*/J_e; ``problem`` (a strip) adds the limit check, ``tol`` (the
    accuracy the discretisation was chosen for) the check of a zone's two J* against it.

    Why the last: the zone's J*_tip is a point value of the opening (5.8), (5.10), and its error
    depends on the shape of the elements the tip refinement starts from far more than the domain
    J*'s, so |J*_tip - J*_domain| > tol flags a tip patch the tolerance table does not cover
    (another length, tip size or l_c; docs/notes/reliability.md, "The zone's two J*")."""

    J_domains = np.asarray(J_domains, dtype=float)
    values = {"J*/J_e": J_star, "domain J*/J_e": J_domain_mean}
    bad = [name for name, v in values.items() if not math.isfinite(v)]
    if not np.all(np.isfinite(J_domains)):
        bad.append("J*/J_e on the domains " + ", ".join(f"{v:g}" for v in J_domains))
    if bad:
        raise SolveError("J* is not finite (" + "; ".join(bad) + "): the solution is not usable",
                         {"check": "J_finite", "J_domains": J_domains.tolist()})
    flags = []
    if not spread <= SPREAD_TOLERANCE:  # also NaN
        flags.append(flag("J_path_dependence", f"J* path dependence {spread:.1e} exceeds "
                                               f"{SPREAD_TOLERANCE:g}"))
    if zone is not None and abs(J_star - J_domain_mean) > ZONE_TOLERANCE * abs(J_star):
        flags.append(flag("J_tip_domain_mismatch",
                          f"J*_tip/J_e = {J_star:.6f} and the domain J*/J_e = {J_domain_mean:.6f} "
                          f"differ by more than {ZONE_TOLERANCE:g}"))
    if zone is not None and tol is not None and abs(J_star - J_domain_mean) > tol:
        flags.append(flag("tol_unverified",
                          f"J*_tip/J_e = {J_star:.6f} and the domain J*/J_e = {J_domain_mean:.6f} differ by "
                          f"{abs(J_star - J_domain_mean):.1e}, more than the tolerance {tol:g} asked for"))
    if J_star > 1.0 + APPLIED_TOLERANCE:
        flags.append(flag("J_above_applied", f"J*/J_e = {J_star:.6f} exceeds the applied energy "
                                             "release rate"))
    if J_star < 0:
        flags.append(flag("J_negative", f"J*/J_e = {J_star:.6g} is negative"))
    if problem is not None and model_of(problem).limit_checks and zone is None:
        from ..physics.limits import fast_limit, slow_limit

        pe = problem.peclet
        kind, limit = (("slow", slow_limit(problem.poisson_ratio, problem.condition)) if pe <= SLOW_PECLET
                       else ("fast", fast_limit(problem.poisson_ratio, problem.condition))
                       if pe >= FAST_PECLET else (None, None))
        tolerance = SLOW_LIMIT_TOLERANCE if kind == "slow" else LIMIT_TOLERANCE
        if limit is not None and abs(J_star - limit) > tolerance:
            flags.append(flag("J_off_limit", f"J*/J_e = {J_star:.6f} at Pe = {pe:g} is "
                                             f"{J_star - limit:+.1e} off the {kind} limit {limit:.6f} "
                                             f"(more than {tolerance:g})"))
    return flags
