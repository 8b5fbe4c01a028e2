"""The 3D sheet's part of ``ngcrack run``: its problem and discretisation from the options, the
choice of the discretisation for ``--tol`` (:func:`ngcrack.models.sheet_choice.sheet_choice`, with what
the options given override), and its text summary."""

from __future__ import annotations

from ..physics.limits import closed_form
from .common import OPTION_NAMES, InputError, option_message

__all__ = ["build_sheet", "choose", "sweep_choices", "sheet_choice_text", "text_lines", "free_face_text",
           "sheet_value", "SHEET_OPTIONS", "SHEET_ACCURACY_OPTIONS"]

SHEET_OPTIONS = ("order", "displacement_offset", "tip_levels", "length", "maxh", "inverse", "surface_layer",
                 "layer_ratio", "memory_limit_gib")
"""Command-line options that set a :class:`~ngcrack.inputs.sheet.SheetDiscretization` field of the same name."""


def build_sheet(args):
    """``(SheetProblem, SheetDiscretization, given)`` from the arguments, ``given`` the
    discretisation options set on the command line; InputError on bad input."""
    from ..inputs.sheet import SheetDiscretization, SheetProblem

    missing = [name for name, value in (("--Pe", args.Pe), ("--thickness", args.thickness)) if value is None]
    if missing:
        raise InputError(f"the following arguments are required: {', '.join(missing)} (for --model sheet)")
    for option, value in (("--radius", args.radius), ("--Ke", args.Ke), ("--lc-over-lss", args.lc_over_lss),
                          ("--wake", args.wake), ("--ligament-layers", args.ligament_layers)):
        if value is not None:
            raise InputError(f"{option} does not apply to --model sheet (its x3 layers are set by "
                             "--surface-layer and --layer-ratio)")
    if args.condition != "stress":
        raise InputError("--condition does not apply to --model sheet: the sheet is 3D, neither plane "
                         "stress nor plane strain")
    try:
        problem = SheetProblem(peclet=args.Pe, thickness=args.thickness, poisson_ratio=args.nu,
                               applied_strain=args.strain, faces=args.faces, cohesive_length=args.lc,
                               zone=args.zone)
        given = {k: v for k, v in ((k, getattr(args, k, None)) for k in SHEET_OPTIONS) if v is not None}
        disc = SheetDiscretization(**given)
    except (ValueError, TypeError) as exc:
        raise InputError(option_message(exc)) from None
    return problem, disc, given


SHEET_ACCURACY_OPTIONS = tuple(k for k in SHEET_OPTIONS if k not in ("inverse", "memory_limit_gib"))
"""The sheet's options that set its accuracy: given any, the choice for ``--tol`` is not used."""


def choose(args, problem, disc, given: dict):
    """The sheet's discretisation for ``--tol`` (default :data:`ngcrack.models.sheet_choice.SHEET_TOLERANCE`
    on the thickness mean): :func:`ngcrack.models.sheet_choice.sheet_choice` unless an accuracy option is
    given (then ``disc``, the options alone); its JSON keys go to ``args.sheet_tol_keys``.
    ``MemoryError`` (the refusal) where no tabulated choice fits."""
    from ..models.sheet_choice import SHEET_TOLERANCE, sheet_choice

    tol = args.tol if getattr(args, "tol_given", False) and args.tol is not None else SHEET_TOLERANCE
    overridden = [OPTION_NAMES.get(k, "--" + k.replace("_", "-")) for k in given if k in SHEET_ACCURACY_OPTIONS]
    if overridden:
        summary = {"source": "given", "note": f"{', '.join(overridden)} given: the choice for tol is not used "
                                              "(SheetDiscretization with the options given)"}
    else:
        choice = sheet_choice(problem, tol, base=disc)
        summary = choice.summary()
        from dataclasses import replace

        disc = replace(disc, **choice.settings)
    args.sheet_tol_keys = {"tol": tol, "tol_choice": summary, "tol_overridden": overridden,
                           "tol_used": not overridden}
    return disc


def sweep_choices(args, problems, disc, given: dict) -> list[tuple]:
    """``(problem, SheetDiscretization)`` of each sheet of ``ngcrack sweep --model sheet``: the
    choice of ``run`` for ``--tol`` (:func:`choose`'s rule: the table's cheapest row that meets it
    within the memory limit, unless an accuracy option is given), ``disc`` the options given.  A
    point that no candidate fits keeps the candidate of least memory: its solve refuses itself
    and the sweep stores it as failed with the estimate."""
    from dataclasses import replace

    from ..models.sheet_choice import SHEET_TOLERANCE, sheet_choice

    if any(k in SHEET_ACCURACY_OPTIONS for k in given):
        return [(p, disc) for p in problems]
    tol = args.tol if getattr(args, "tol_given", False) and args.tol is not None else SHEET_TOLERANCE
    return [(p, replace(disc, **sheet_choice(p, tol, base=disc, refuse=False).settings)) for p in problems]


def sheet_value(value: float | None, error: float | None) -> str:
    return "unresolved" if value is None else f"{value:.5f} +- {error:.1e}"


def free_face_text(front, zone) -> str:
    """The free face of the text summary: J*_tip there with a zone; without one the surface band's
    mean with its bar (the local value is not converged), or ``unresolved``."""
    if zone is not None:
        return f"{front.J_surface:.6f} (J*_tip at the face)"
    keys = front.surface_summary(zone)
    band = keys["J_surface_layer_over_Je"]
    where = f"mean over the outer {front.band_fraction:.0%} of t/2"
    return ("unresolved (the corner singularity; the " + where + " too)" if band is None
            else f"unresolved (the corner singularity); {where} {band:.5f} +- {keys['J_surface_layer_error']:.1e}")


def sheet_choice_text(c: dict) -> str:
    """What the sheet's choice (the JSON ``tol_choice``) chose, for the progress line."""
    if c["source"] != "table":
        return c.get("note", c["source"])
    from ..models.sheet_choice import CHOICE_KNOBS

    knobs = ", ".join(f"{k} {c[k]:g}" if isinstance(c[k], (int, float)) else f"{k} {c[k]}"
                      for k in CHOICE_KNOBS if k in c)
    inplane = f", in-plane error {c['inplane_error']:.1e} at this Pe" if c.get("inplane_error") is not None else ""
    return (f"the table's {c['variant']!r} ({knobs or 'the default'}), {c['ndof']} dofs, about "
            f"{c['memory_estimate_gib']:.1f} GiB; measured error {c['measured_error']:.1e} over t/l_ss in "
            f"[{c['t_over_lss_band'][0]:g}, {c['t_over_lss_band'][1]:g}]{inplane}")


def text_lines(result, cost_line: str) -> list[str]:
    """The lines of the sheet's text summary, ``cost_line`` the last (ngcrack.cli.run)."""
    from ..models.sheet import order_label

    p, d, front = result.problem, result.discretization, result.front
    stress = closed_form("J_fast", p.poisson_ratio, "stress")
    slow = closed_form("J_slow", p.poisson_ratio, "stress")
    lines = [
        f"ngcrack sheet: t/h = {p.thickness:g}, Pe = {p.peclet:g} (t/l_ss = {p.t_over_lss:g}), "
        f"{p.faces} faces, nu = {p.poisson_ratio:g}, order {order_label(d)}, "
        f"{len(front.layers) - 1} layers in x3",
        f"  J*/J_e   = {result.J_over_Je:.6f}   (thickness mean; path dependence: spread over {len(result.J_domains)} "
        f"domains {result.J_spread:.1e})",
        f"  local    : mid-plane {front.J_mid:.6f}, free face {free_face_text(front, p.zone)}",
        f"  K_I/K_e  : mid-plane {sheet_value(*front.KI_at(0))}, free face {sheet_value(*front.KI_at(-1))} "
        "(from the opening, drained plane-strain E')",
        f"  limits   : slow {slow:.6f} (every t), fast plane stress {stress:.6f}, fast plane strain "
        f"{closed_form('J_fast', p.poisson_ratio, 'strain'):.6f}  (closed form)",
        cost_line + f", memory estimate {front.memory_estimate_gib:.1f} GiB",
    ]
    return lines
