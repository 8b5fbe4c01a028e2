"""Physical units: a gel, a pure-shear specimen, and the conversions to the model's numbers.

The model is dimensionless (lengths by h, stresses by G, speed by D/h; see
:mod:`ngcrack.inputs.strip`).  An experiment has a gel of shear modulus G (Pa), drained
Poisson ratio nu and effective diffusivity D (m^2/s), a strip of half-width h (m) and
measures a crack speed adot (m/s) at an applied strain eps_inf.  The conversions
(Sections 3 and 6.3 of the paper):

- Peclet number          Pe   = adot h / D                      (3.3)
- diffusion length       l_ss = D / adot                        (3.2)
- cohesive length        l_c / h, l_c = G / k                   (5.11)
- applied energy release J_e  = 4 G eps_inf^2 h   (J/m^2)       (3.4)

Which D: the model's Pe = adot h / D takes the effective diffusivity of the condition it
solves, D*_s = G M0 Omega^2/(1-2nu) in plane stress (2.14) and D* = 2(1-nu)/(1-2nu) G M0
Omega^2 in plane strain, so D*_s = D*/(2(1-nu)).  D* is the 3D (cooperative) diffusivity,
the one a swelling or poroelastic relaxation (indentation, stress relaxation) test of the gel
measures.  A material file gives exactly one of

- ``diffusivity_3d``: the 3D (cooperative) D* from a swelling or relaxation test; converted to D*_s = D*/(2(1-nu)) in
  plane stress, taken as it is in plane strain;
- ``diffusivity``: the effective D of the condition solved, D*_s with ``--condition stress``
  (the default), D* with ``--condition strain``;
- ``mobility`` M0 (1/(J m s)) and ``molecular_volume`` Omega (m^3).

A material file (TOML) has the fixed keys::

    shear_modulus = "10 kPa"          # G; a number is Pa
    poisson_ratio = 0.2414            # drained nu, in [0, 0.5)
    diffusivity_3d = "2.6e-11 m^2/s"  # 3D (cooperative) D* of a test; a number is m^2/s
    half_width    = "5 mm"            # h: HALF the height between the clamps; a number is m
    cohesive_length = "1 um"          # optional: l_c = G/k of a cohesive zone; a number is m
    thickness     = "1 mm"            # optional: the sheet's thickness t; a number is m

(``diffusivity``, or ``mobility`` and ``molecular_volume`` (SI numbers), instead of
``diffusivity_3d``).

The finite-strain gel (section 14 of the formulation, :class:`ngcrack.physics.gel.GelLaw`) is named
by ``law = "gel"`` (``law = "linear"``, the default, is the linear gel above) and one of

- ``N_Omega`` and ``chi`` (optional ``mu0``, the bath's chemical potential in kT, default 0): the
  law's own parameters; ``shear_modulus`` is then the gel's G in Pa (the scale of J_e) and nu
  follows from the law (a ``poisson_ratio`` given must agree with it to :data:`NU_AGREEMENT`);
- ``shear_modulus``, ``poisson_ratio`` and ``molecular_volume`` (the solvent's Omega, m^3; optional
  ``temperature``, K, default 298, and ``mu0``): the gel of that linearised G and nu
  (:meth:`ngcrack.physics.gel.GelLaw.from_measured`).

The diffusivity is given as above: Pe = adot h/D takes the gel's linearised D*_s (plane stress) or
D* (plane strain), the D of the linear law at the gel's nu, which is what the finite-strain strip is
normalised by.  No ``cohesive_length`` and no ``thickness`` with the gel (not yet).

h is half the height of the strip between the clamps (J_e = 4 G eps_inf^2 h: a full height taken
for h doubles Gamma_ss).
A string value is a number followed by one of the units :data:`UNITS` lists for its
kind; a unit that does not parse is a ``ValueError`` naming the key.  A bare number is SI; one
outside :data:`PLAUSIBLE` (implausible for a gel) gives a :class:`UnitWarning` naming the unit
it was likely meant in (:func:`plausibility`).
"""

from __future__ import annotations

import math
import re
import tomllib
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..inputs.strip import CONDITIONS
from ..validation import check_choice, check_range

__all__ = ["UNITS", "PLAUSIBLE", "UnitWarning", "parse_quantity", "plausibility", "Material", "Specimen",
           "Experiment", "load_material", "LAWS", "GEL_KEYS", "NU_AGREEMENT", "DEFAULT_TEMPERATURE"]

LAWS = ("linear", "gel")
"""The values of a material file's ``law``: the linear gel (the default) and the finite-strain gel."""
GEL_KEYS = ("N_Omega", "chi", "mu0", "temperature")
"""The material file's keys of the finite-strain gel alone (with ``law = "gel"``)."""
NU_AGREEMENT = 5e-4
"""How close a ``poisson_ratio`` given beside ``N_Omega`` and ``chi`` must be to the law's nu."""
DEFAULT_TEMPERATURE = 298.0
"""T (K) of a gel named by shear_modulus, poisson_ratio and molecular_volume without ``temperature``."""

UNITS = {
    "pressure": {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "GPa": 1e9},
    "length": {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6, "µm": 1e-6, "micron": 1e-6,
               "nm": 1e-9},
    "diffusivity": {"m^2/s": 1.0, "m2/s": 1.0, "cm^2/s": 1e-4, "cm2/s": 1e-4, "mm^2/s": 1e-6,
                    "mm2/s": 1e-6, "um^2/s": 1e-12, "um2/s": 1e-12, "µm^2/s": 1e-12},
    "speed": {"m/s": 1.0, "cm/s": 1e-2, "mm/s": 1e-3, "um/s": 1e-6, "µm/s": 1e-6,
              "nm/s": 1e-9, "m/min": 1 / 60, "cm/min": 1e-2 / 60, "mm/min": 1e-3 / 60,
              "um/min": 1e-6 / 60, "µm/min": 1e-6 / 60, "mm/h": 1e-3 / 3600, "um/h": 1e-6 / 3600,
              "µm/h": 1e-6 / 3600},
    "energy_per_area": {"J/m^2": 1.0, "J/m2": 1.0, "N/m": 1.0, "mJ/m^2": 1e-3, "mJ/m2": 1e-3,
                        "kJ/m^2": 1e3, "kJ/m2": 1e3},
    "dimensionless": {"": 1.0, "%": 1e-2},
    "temperature": {"K": 1.0},
}
"""The units accepted for each kind of quantity and their factor to SI (a bare number is SI).
The micro sign may be written µ (U+00B5) or μ (U+03BC)."""

PLAUSIBLE = {"speed": (0.0, 0.1), "diffusivity": (1e-13, 1e-7), "pressure": (1.0, 1e8),
             "length": (1e-5, 1.0), "small_length": (1e-10, 1e-2)}
"""The SI range of a plausible value for a gel, per kind: crack speeds up to 0.1 m/s (fast
tearing of a gel runs at mm/s to cm/s), diffusivities 1e-13 to 1e-7 m^2/s (water in a gel:
about 1e-11 to 1e-9), shear moduli 1 Pa to 100 MPa, a specimen's lengths (h, t) 10 um to 1 m,
small lengths (a cohesive length, a crack-tip opening: ``small_length``, a length) 0.1 nm to
1 cm.  A bare number outside its range is probably in another unit: :func:`plausibility`."""

LIKELY_UNITS = {"speed": ("mm/s", "mm/min", "um/s"), "diffusivity": ("mm^2/s", "cm^2/s", "um^2/s"),
                "pressure": ("kPa", "MPa", "Pa"), "length": ("mm", "um", "cm"),
                "small_length": ("um", "nm", "mm")}
"""The units a bare number out of :data:`PLAUSIBLE` is checked against, most likely first."""


class UnitWarning(UserWarning):
    """A bare number (read in SI) that is implausible for a gel: likely a unit left out."""


def plausibility(value: float, kind: str, *, name: str = "value", raw=None) -> str | None:
    """A warning text if ``value`` (SI, of ``kind``) lies outside :data:`PLAUSIBLE`, naming the
    unit it was likely written in (the first of :data:`LIKELY_UNITS` under which the same number
    is plausible); ``None`` if it is plausible.  ``raw`` is the number as written."""
    if kind not in PLAUSIBLE or not math.isfinite(value) or value <= 0:
        return None
    lo, hi = PLAUSIBLE[kind]
    if lo <= value <= hi:
        return None
    units = UNITS["length" if kind == "small_length" else kind]
    si = next(u for u in units if units[u] == 1.0)
    shown = f"{raw if raw is not None else value:g}"
    text = (f"{name} = {shown} is read as {value:g} {si} (a bare number is SI), implausible for a "
            f"gel (expected {lo:g} to {hi:g} {si})" if lo > 0 else
            f"{name} = {shown} is read as {value:g} {si} (a bare number is SI), implausible for a "
            f"gel (expected up to {hi:g} {si})")
    for unit in LIKELY_UNITS[kind]:
        if lo <= value * units[unit] <= hi:
            return text + f"; if it is in {unit}, write '{shown} {unit}'"
    return text + "; check its unit"


def warn_if_implausible(raw, value: float, kind: str, *, name: str) -> None:
    """:func:`plausibility` as a :class:`UnitWarning`, for a ``raw`` value given as a bare number."""
    if isinstance(raw, (int, float)) and not isinstance(raw, bool):
        text = plausibility(value, kind, name=name, raw=raw)
        if text is not None:
            warnings.warn(text, UnitWarning, stacklevel=3)

_QUANTITY = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(\S*(?:\s*\S+)*)\s*$")


def parse_quantity(value, kind: str, *, name: str = "value") -> float:
    """A number (SI) or a string "NUMBER UNIT" of ``kind`` (a key of :data:`UNITS`) in SI.

    Raises ``ValueError`` naming ``name`` for a string that is not a number with a
    known unit of that kind, and ``TypeError`` for anything that is neither.
    """
    check_choice("kind", kind, tuple(UNITS))
    if isinstance(value, bool):
        raise TypeError(f"{name} must be a number or a string with a unit, got {value!r}")
    if isinstance(value, (int, float)):
        return float(value)
    if not isinstance(value, str):
        raise TypeError(f"{name} must be a number or a string with a unit, got {value!r}")
    match = _QUANTITY.match(value)
    units = UNITS[kind]
    if match is None:
        raise ValueError(f"{name} = {value!r} is not a number with a unit "
                         f"(e.g. '1.5 {next(u for u in units if u) if len(units) > 1 else ''}')")
    number, unit = float(match.group(1)), re.sub(r"\s+", "", match.group(2)).replace("\u03bc", "\u00b5")
    if unit not in units:
        known = ", ".join(u for u in units if u) or "none"
        raise ValueError(f"{name} = {value!r}: unit {unit!r} is not a unit of {kind.replace('_', ' ')} "
                         f"(known: {known}; a bare number is SI)")
    return number * units[unit]


@dataclass(frozen=True, kw_only=True)
class Material:
    """A linear poroelastic gel in SI units.

    Parameters
    ----------
    shear_modulus
        G in Pa, > 0.
    poisson_ratio
        Drained Poisson ratio nu in [0, 0.5).
    diffusivity
        The effective diffusivity D (m^2/s) of the condition the gel is used in
        (D*_s in plane stress, D* in plane strain).  Or, instead:
    diffusivity_3d
        The 3D (cooperative) diffusivity D* (m^2/s) found by a swelling or poroelastic
        relaxation test; plane stress uses D*_s = D*/(2(1-nu)).  Or, instead:
    mobility, molecular_volume
        M0 (1/(J m s)) and Omega (m^3); D then follows from (2.14) or its plane-strain
        form, see :meth:`effective_diffusivity`.
    cohesive_length
        l_c = G/k (m) of a cohesive zone on the crack plane, > 0, or ``None``.
    law
        ``None`` (the linear gel) or the finite-strain :class:`ngcrack.physics.gel.GelLaw` whose
        linearised shear modulus is ``shear_modulus`` and whose nu is ``poisson_ratio`` (to 1e-9);
        no cohesive zone with it.
    """

    shear_modulus: float
    poisson_ratio: float
    diffusivity: float | None = None
    diffusivity_3d: float | None = None
    mobility: float | None = None
    molecular_volume: float | None = None
    cohesive_length: float | None = None
    law: Any = None

    def __post_init__(self):
        if self.law is not None:
            nu: float | None = getattr(self.law, "nu", None)
            if nu is None:
                raise ValueError(f"law = {self.law!r} must be None (the linear gel) or a GelLaw")
            if abs(self.poisson_ratio - nu) > 1e-9:
                raise ValueError(f"poisson_ratio = {self.poisson_ratio!r} is not the gel law's nu = {nu:.6g}")
            if self.cohesive_length is not None:
                raise ValueError(f"cohesive_length = {self.cohesive_length!r}: the finite-strain gel strip has no "
                                 "cohesive zone (not yet)")
        check_range("shear_modulus", self.shear_modulus, low=0, low_open=True)
        check_range("poisson_ratio", self.poisson_ratio, low=0, high=0.5, high_open=True)
        given = [name for name, v in (("diffusivity", self.diffusivity), ("diffusivity_3d", self.diffusivity_3d),
                                      ("mobility", self.mobility), ("molecular_volume", self.molecular_volume))
                 if v is not None]
        if not given:
            raise ValueError("give diffusivity_3d (the measured 3D D*, m^2/s), diffusivity (the D of the "
                             "condition solved, m^2/s), or mobility and molecular_volume")
        if "diffusivity" in given or "diffusivity_3d" in given:
            if len(given) > 1:
                raise ValueError(f"give one of diffusivity_3d, diffusivity, or mobility and molecular_volume, "
                                 f"not {' and '.join(given)}")
            name = given[0]
            check_range(name, getattr(self, name), low=0, low_open=True)
        else:
            if self.mobility is None or self.molecular_volume is None:
                raise ValueError("give mobility and molecular_volume together (or diffusivity_3d, or "
                                 "diffusivity)")
            check_range("mobility", self.mobility, low=0, low_open=True)
            check_range("molecular_volume", self.molecular_volume, low=0, low_open=True)
        if self.cohesive_length is not None:
            check_range("cohesive_length", self.cohesive_length, low=0, low_open=True)
        for name in ("shear_modulus", "poisson_ratio", "diffusivity", "diffusivity_3d", "mobility",
                     "molecular_volume", "cohesive_length"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, float(getattr(self, name)))

    def effective_diffusivity(self, condition: str = "stress") -> float:
        """D in m^2/s of ``condition``: ``diffusivity`` as given; from ``diffusivity_3d`` D*,
        D*_s = D*/(2(1-nu)) in plane stress and D* in plane strain; from the mobility, G M0
        Omega^2/(1-2nu) in plane stress (2.14) and 2(1-nu)/(1-2nu) G M0 Omega^2 in plane strain."""
        check_choice("condition", condition, CONDITIONS)
        if self.diffusivity is not None:
            return self.diffusivity
        nu = self.poisson_ratio
        if self.diffusivity_3d is not None:
            return self.diffusivity_3d / (2 * (1 - nu)) if condition == "stress" else self.diffusivity_3d
        mobility, omega = self.mobility, self.molecular_volume
        # __post_init__ raised unless both are given when diffusivity is None
        assert mobility is not None and omega is not None
        base = self.shear_modulus * mobility * omega ** 2
        return base / (1 - 2 * nu) if condition == "stress" else 2 * (1 - nu) / (1 - 2 * nu) * base


@dataclass(frozen=True, kw_only=True)
class Specimen:
    """A long pure-shear strip: h (m) > 0, half the height between the clamps (the strip is 2h high;
    J_e = 4 G eps_inf^2 h) and, optionally, the
    sheet's thickness t (m) > 0, which adds the 3D sheet's toughness to the plane-stress one
    (:func:`ngcrack.studies.toughness.intrinsic_toughness`)."""

    half_width: float
    thickness: float | None = None

    def __post_init__(self):
        if not (isinstance(self.half_width, (int, float)) and math.isfinite(self.half_width)
                and self.half_width > 0):
            raise ValueError(f"half_width = {self.half_width!r} must be h > 0 (m), half the height between "
                             "the clamps")
        object.__setattr__(self, "half_width", float(self.half_width))
        if self.thickness is not None:
            check_range("thickness", self.thickness, low=0, low_open=True)
            object.__setattr__(self, "thickness", float(self.thickness))


@dataclass(frozen=True)
class Experiment:
    """A gel in a specimen, tested in ``condition``: the conversions of Section 6.3."""

    material: Material
    specimen: Specimen
    condition: str = "stress"

    def __post_init__(self):
        check_choice("condition", self.condition, CONDITIONS)

    @property
    def D(self) -> float:
        return self.material.effective_diffusivity(self.condition)

    @property
    def h(self) -> float:
        return self.specimen.half_width

    def peclet(self, speed: float) -> float:
        """Pe = adot h / D (3.3)."""
        return speed * self.h / self.D

    def speed(self, peclet: float) -> float:
        """adot = Pe D / h (m/s)."""
        return peclet * self.D / self.h

    def diffusion_length(self, speed: float) -> float:
        """l_ss = D / adot (m) (3.2)."""
        return self.D / speed

    def lc_over_h(self) -> float | None:
        """l_c / h of the material's cohesive zone, ``None`` without one."""
        lc = self.material.cohesive_length
        return None if lc is None else lc / self.h

    def applied_J(self, strain: float) -> float:
        """J_e = 4 G eps_inf^2 h (J/m^2) (3.4)."""
        return 4.0 * self.material.shear_modulus * strain ** 2 * self.h

    def strain_for(self, J_e: float) -> float:
        """eps_inf = sqrt(J_e / (4 G h)), the inverse of :meth:`applied_J`."""
        return math.sqrt(J_e / (4.0 * self.material.shear_modulus * self.h))


MATERIAL_KEYS = {"shear_modulus": "pressure", "poisson_ratio": "dimensionless",
                 "diffusivity": "diffusivity", "diffusivity_3d": "diffusivity", "half_width": "length",
                 "cohesive_length": "length", "mobility": None, "molecular_volume": None,
                 "thickness": "length", "law": "law", "N_Omega": None, "chi": None, "mu0": None,
                 "temperature": "temperature"}
"""The keys of a material file and the kind of unit each takes (``None``: SI numbers only;
``law``: one of :data:`LAWS`)."""


def load_material(path) -> tuple[Material, Specimen]:
    """Read a material file (TOML, the keys of :data:`MATERIAL_KEYS`; the finite-strain gel with
    ``law = "gel"``, the module's docstring).

    ``ValueError`` naming the file and the key for a missing or unknown key, a unit that
    does not parse, or a value out of range (and for a gel with no free-swelling state);
    ``OSError`` if it cannot be read.  A bare number outside :data:`PLAUSIBLE` gives a
    :class:`UnitWarning` naming the file and the key.
    """
    path = Path(path)
    try:
        with open(path, "rb") as fh:
            data = tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{path}: not valid TOML: {exc}") from None
    except UnicodeDecodeError as exc:  # tomllib decodes UTF-8 itself: a binary file
        raise ValueError(f"{path}: not a TOML text file (not UTF-8: {exc.reason} at byte "
                         f"{exc.start})") from None
    unknown = sorted(set(data) - set(MATERIAL_KEYS))
    if unknown:
        raise ValueError(f"{path}: unknown key {unknown[0]!r} (known: {', '.join(MATERIAL_KEYS)})")
    law = data.pop("law", "linear")
    if law not in LAWS:
        raise ValueError(f"{path}: law = {law!r} must be one of {', '.join(map(repr, LAWS))}")
    gel_only = [k for k in GEL_KEYS if k in data]
    if law == "linear" and gel_only:
        raise ValueError(f"{path}: {gel_only[0]} is a key of the finite-strain gel: add law = \"gel\" (or leave "
                         f"{gel_only[0]} out for the linear gel)")
    named_by_law = law == "gel" and ("N_Omega" in data or "chi" in data)
    for key in ("shear_modulus", "poisson_ratio", "half_width"):
        if key not in data and not (key == "poisson_ratio" and named_by_law):
            what = " (h, half the height between the clamps)" if key == "half_width" else ""
            raise ValueError(f"{path}: missing key {key!r}{what}")
    values: dict[str, Any] = {}
    for key, raw in data.items():
        kind = MATERIAL_KEYS[key]
        try:
            if kind is None:
                if isinstance(raw, bool) or not isinstance(raw, (int, float)):
                    raise ValueError(f"{key} = {raw!r} must be a number in SI units")
                values[key] = float(raw)
            else:
                values[key] = parse_quantity(raw, kind, name=key)
        except (ValueError, TypeError) as exc:
            raise ValueError(f"{path}: {exc}") from None
        if kind is not None:
            plausible = "small_length" if key == "cohesive_length" else kind
            warn_if_implausible(raw, values[key], plausible, name=f"{path}: {key}")
    h = values.pop("half_width")
    t = values.pop("thickness", None)
    if law == "gel":
        if t is not None:
            raise ValueError(f"{path}: thickness: the 3D sheet's columns are of the linear theory only; leave "
                             "thickness out with law = \"gel\"")
        if "cohesive_length" in values:
            raise ValueError(f"{path}: cohesive_length: the finite-strain gel strip has no cohesive zone (not "
                             "yet); leave it out with law = \"gel\"")
        try:
            gel = _gel_law(values)
        except ValueError as exc:
            raise ValueError(f"{path}: {exc}") from None
        values["law"], values["poisson_ratio"] = gel, gel.nu
    try:
        return Material(**values), Specimen(half_width=h, thickness=t)
    except (ValueError, TypeError) as exc:
        raise ValueError(f"{path}: {exc}") from None


def _gel_law(values: dict):
    """The GelLaw a material file names (``law = "gel"``), its keys taken out of ``values``:
    N_Omega and chi (and mu0), or shear_modulus, poisson_ratio and molecular_volume (and
    temperature, mu0); ``ValueError`` naming the key."""
    from ..physics.gel import GelLaw

    mu0 = values.pop("mu0", 0.0)
    temperature = values.pop("temperature", None)
    if "N_Omega" in values or "chi" in values:
        for key in ("N_Omega", "chi"):
            if key not in values:
                raise ValueError(f"missing key {key!r}: a gel named by its law needs N_Omega and chi (or name it "
                                 "by shear_modulus, poisson_ratio and molecular_volume)")
        if temperature is not None:
            raise ValueError("temperature applies to a gel named by shear_modulus, poisson_ratio and "
                             "molecular_volume, not to one named by N_Omega and chi")
        law = GelLaw(N_Omega=values.pop("N_Omega"), chi=values.pop("chi"), mu0=mu0)
        nu = values.get("poisson_ratio")
        if nu is not None and abs(nu - law.nu) > NU_AGREEMENT:
            raise ValueError(f"poisson_ratio = {nu:g} contradicts the gel law's nu = {law.nu:.5f} of N_Omega = "
                             f"{law.N_Omega:g}, chi = {law.chi:g}: leave poisson_ratio out (the law gives it)")
        return law
    omega = values.get("molecular_volume")
    if omega is None:
        raise ValueError("missing key 'molecular_volume' (the solvent's Omega, m^3; water 3.0e-29): a gel named "
                         "by shear_modulus and poisson_ratio needs it (or give N_Omega and chi)")
    if "mobility" not in values:  # Omega is the gel's here; with a mobility, D's too
        values.pop("molecular_volume")
    return GelLaw.from_measured(shear_modulus=values["shear_modulus"], poisson_ratio=values["poisson_ratio"],
                                molecular_volume=omega, mu0=mu0,
                                temperature=DEFAULT_TEMPERATURE if temperature is None else temperature)
