"""The table of models: from a model's name (``"strip"``, ``"tip"``, ``"sheet"``) to everything
the rest of the package needs to know about it.

Each :class:`Model` names its problem and discretisation classes, its solve function, its
normalisations (what the fields and J_e are divided by), what a result file holds for it, what
``ngcrack run`` prints for it and what a convergence study varies.  Classes and functions are
named as ``"module:attribute"`` and imported when first asked for, so that a strip run imports
neither the crack-tip model's nor the sheet's modules; this module itself imports nothing of
ngcrack.

A new model is one new module (its problem, discretisation and solve) plus one :func:`register`
call: :func:`ngcrack.solve`, :func:`ngcrack.save_result` / :func:`ngcrack.load_result`, the
sweeps and the convergence studies take it from here (tests/test_registry.py registers one).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from importlib import import_module
from typing import Any

__all__ = ["Model", "MODELS", "register", "get", "model_of", "names", "load"]


def load(path: str) -> Any:
    """The attribute ``"module:attribute"``, its module imported if it is not yet."""
    module, _, attribute = path.partition(":")
    return getattr(import_module(module), attribute)


@dataclass(frozen=True, kw_only=True)
class Model:
    """One model of the table.

    Parameters
    ----------
    name
        The model's name: the ``model`` of ``problem.to_dict()``, of a result file and of a sweep
        store's records, and ``ngcrack run --model``'s value.
    problem, discretization
        ``"module:Class"`` of its problem and discretisation dataclasses (frozen, validated,
        ``to_dict()``; the problem has the class attribute ``model = name``).
    solve
        ``"module:function"``: ``solve(problem, discretization or None, *, keep_solution,
        snapshot) -> Result``.
    scale
        The problem's field that the stored fields and profiles are divided by:
        ``"applied_strain"`` (eps_inf = Delta/h, the strip and the sheet) or
        ``"stress_intensity"`` (K_e, the crack-tip model).
    j_elastic
        ``"module:function"``: J_e(problem), the energy release rate J*/J_e is normalised by:
        G h eps_inf^2 times the strip's factor (:func:`ngcrack.physics.law.j_elastic`), or the
        undrained K_e^2/E~ of the crack-tip model.
    profile_normalisation, field_normalisation
        ``"module:dict"``: the texts (``normalisation`` attributes of a result file's
        ``/profiles`` and ``/fields`` datasets) by quantity.
    summary
        ``"module:function"``: ``(result) -> dict``, the model's keys of ``ngcrack run --json``
        (:meth:`ngcrack.result.Result.summary`) between ``faces`` and the keys every model has.
    file_attrs
        ``"module:function"`` or ``None``: ``(problem, discretization) -> dict``, root attributes
        of a result file that the discretisation resolves (the strip's ``tip_levels_resolved``).
    commands
        ``"module:attribute"`` or ``None``: the :class:`ngcrack.cli.run.ModelCommands` of
        ``ngcrack run --model name`` (build from the options, the text summary, the progress
        line); ``None``: not on the command line.
    tolerance_table
        The tolerance table (:mod:`ngcrack.inputs.tolerance`, ``--tol``) holds the model.
    tip_fields
        The crack-tip fits of :mod:`ngcrack.analysis.tipfields` (``--tip-fields``) apply.
    limit_checks
        Without a zone, J*/J_e is checked against the closed-form slow and fast limits
        (:func:`ngcrack.analysis.checks.result_flags`).
    key_tip_patch
        The default ``tip_patch`` circle is part of a sweep point's key
        (:func:`ngcrack.io.sweeprecord.resolved_key_settings`).
    lengths_in_h
        Lengths are in units of the strip's half-width h (``False``: in l_ss, or l_c with a
        zone, as the crack-tip model's); plots label and window by it.
    study_length
        The discretisation field of a convergence study of the domain size: ``"length"`` (the
        strip's ends) or ``"radius"`` (the crack-tip model's disc).
    length_values
        That study's default values.
    tip_level_values
        The default values of a study of ``tip_levels``; ``None``: the resolved tip levels of the
        base discretisation -6 ... +3.
    richer
        ``"module:function"`` or ``None``: ``(problem, discretization) -> dict``, the changes
        besides one more order of the error bar's richer discretisation
        (:func:`ngcrack.studies.convergence.richer_discretization`).
    estimate_orders
        The orders the error bar's richer discretisation adds (``None``: the default of
        :data:`ngcrack.studies.convergence.ESTIMATE_EXTRA_ORDERS`; the sheet, whose solve grows like
        p^3, adds one).
    """

    name: str
    problem: str
    discretization: str
    solve: str
    scale: str = "applied_strain"
    j_elastic: str = "ngcrack.models.registry:strip_j_elastic"
    profile_normalisation: str = "ngcrack.result:PROFILE_NORMALISATION"
    field_normalisation: str = "ngcrack.result:FIELD_NORMALISATION"
    summary: str = "ngcrack.result:strip_summary"
    file_attrs: str | None = None
    commands: str | None = None
    tolerance_table: bool = False
    tip_fields: bool = False
    limit_checks: bool = False
    key_tip_patch: bool = False
    lengths_in_h: bool = True
    study_length: str = "length"
    length_values: tuple[float, ...] = (10.0, 20.0, 40.0, 80.0, 160.0, 320.0)
    tip_level_values: tuple[int, ...] | None = None
    richer: str | None = None
    estimate_orders: int | None = None
    law_discretizations: tuple[tuple[str, str], ...] = ()

    def problem_class(self) -> Any:
        return load(self.problem)

    def discretization_class(self, problem=None) -> Any:
        """The discretisation class of the model, or of ``problem``'s law where the law has one of its
        own (:attr:`law_discretizations`: the finite-strain gel's ``GelDiscretization``)."""
        kind = getattr(getattr(problem, "law", None), "name", None)
        return load(self.discretization if kind is None else dict(self.law_discretizations)[kind])

    def discretization_from_dict(self, settings: dict) -> Any:
        """The discretisation of ``to_dict()`` settings: the model's class, or the law's one that its
        ``kind`` key names."""
        settings = dict(settings)
        kind = settings.pop("kind", None)
        return load(self.discretization if kind is None else dict(self.law_discretizations)[kind])(**settings)

    def solve_function(self):
        return load(self.solve)

    def normalisations(self) -> tuple[dict, dict]:
        """(profile, field) normalisation texts by quantity."""
        return load(self.profile_normalisation), load(self.field_normalisation)

    def field_scale(self, problem) -> float:
        """The loading the stored fields are divided by (:attr:`scale` of ``problem``)."""
        return float(getattr(problem, self.scale))

    def J_elastic(self, problem) -> float:
        """J_e of ``problem`` (:attr:`j_elastic`)."""
        return float(load(self.j_elastic)(problem))

    def is_instance(self, problem) -> bool:
        """Whether ``problem`` is of this model's problem class, without importing its module:
        an object of a class whose module is not imported cannot be one."""
        module, _, attribute = self.problem.partition(":")
        loaded = sys.modules.get(module)
        return loaded is not None and isinstance(problem, getattr(loaded, attribute))


def strip_j_elastic(problem) -> float:
    """J_e of the strip and the sheet at the applied strain (:func:`ngcrack.physics.law.j_elastic`)."""
    return load("ngcrack.physics.law:j_elastic")(problem.applied_strain)


def tip_j_elastic(problem) -> float:
    """J_e = K_e^2/E~ (undrained) of the crack-tip model (:func:`ngcrack.physics.law.undrained_j_elastic`)."""
    return load("ngcrack.physics.law:undrained_j_elastic")(problem.stress_intensity, problem.condition)


MODELS: dict[str, Model] = {}
"""The registered models by name, in the order of registration."""


def register(model: Model) -> Model:
    """Add ``model`` to :data:`MODELS` (``ValueError`` if its name is taken); returns it."""
    if model.name in MODELS:
        raise ValueError(f"a model {model.name!r} is already registered")
    MODELS[model.name] = model
    return model


def get(name: str) -> Model:
    """The model ``name``; ``ValueError`` naming the known ones otherwise."""
    try:
        return MODELS[name]
    except (KeyError, TypeError):
        raise ValueError(f"unknown model {name!r} (known: {', '.join(MODELS)})") from None


def model_of(problem) -> Model:
    """The model whose problem class ``problem`` is; ``TypeError`` for anything else."""
    for model in MODELS.values():
        if model.is_instance(problem):
            return model
    classes = [m.problem.partition(":")[2] for m in MODELS.values()]
    raise TypeError(f"problem must be a {', a '.join(classes[:-1])} or a {classes[-1]}, "
                    f"got {type(problem).__name__}")


def names() -> tuple[str, ...]:
    """The names of the registered models."""
    return tuple(MODELS)


register(Model(
    name="strip", problem="ngcrack.inputs.strip:StripProblem",
    discretization="ngcrack.inputs.discretization:Discretization", solve="ngcrack.models.strips:solve",
    file_attrs="ngcrack.inputs.discretization:resolved_file_attrs", commands="ngcrack.cli.run:STRIP_COMMANDS",
    tolerance_table=True, tip_fields=True, limit_checks=True, key_tip_patch=True,
    richer="ngcrack.studies.convergence:richer_strip",
    law_discretizations=(("gel", "ngcrack.inputs.gel:GelDiscretization"),)))
register(Model(
    name="tip", problem="ngcrack.inputs.tip:TipProblem", discretization="ngcrack.inputs.tip:TipDiscretization",
    solve="ngcrack.models.tip:solve_tip", scale="stress_intensity", j_elastic="ngcrack.models.registry:tip_j_elastic",
    profile_normalisation="ngcrack.result:TIP_PROFILE_NORMALISATION",
    field_normalisation="ngcrack.result:TIP_FIELD_NORMALISATION", summary="ngcrack.result:tip_summary",
    commands="ngcrack.cli.run:TIP_COMMANDS", lengths_in_h=False, study_length="radius",
    length_values=(10.0, 1e2, 1e3, 1e4, 1e5), tip_level_values=tuple(range(0, 15, 2)),
    richer="ngcrack.studies.convergence:richer_tip"))
register(Model(
    name="sheet", problem="ngcrack.inputs.sheet:SheetProblem",
    discretization="ngcrack.inputs.sheet:SheetDiscretization", solve="ngcrack.models.sheet:solve_sheet",
    summary="ngcrack.result:sheet_summary", commands="ngcrack.cli.run:SHEET_COMMANDS", key_tip_patch=True,
    estimate_orders=1))
