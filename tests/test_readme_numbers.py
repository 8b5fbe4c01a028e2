"""Every number the README quotes from a run is checked against a run (or against the result
file the run wrote), so that it cannot drift from what the code prints.

How it works.  :data:`QUOTES` is a table of quotes.  Each quote is a piece of the README's text
(a sentence, a table row) written as a template: literal text with placeholders
``{key:format}`` where the README shows a number.  The template is searched in the one file the
quote names (``Quote.file``: README.md, environment.md or a page of docs/), with any run of white
space matching any other, and must be found there exactly once (a template that matches no text,
or two places, fails: the text changed shape); the numbers found at the placeholders are then
compared with ``key`` of the quote's source:

- :class:`Run`: the JSON that a command line prints (``ngcrack run ... --json``, ``ngcrack
  toughness ... --json``), run once per session and shared by every quote that names it;
- :class:`CsvRow`, :class:`JsonFile`: a row of a CSV file or a value of a JSON file in
  ``benchmarks/results/`` (numbers measured by a benchmark or by the test suite itself);
- :class:`ClosedForm`: the closed forms of ``ngcrack.physics.limits`` that the CLI prints beside a run.

A quoted number passes when it equals the source's value rounded to the digits the text shows:
the tolerance is half a unit of its last digit (``0.6591493`` -> 5e-8), plus the quote's
``slack``.  ``{key!unresolved}`` stands for the word "unresolved": the source must report the
value as unresolved (``null``, or a fit residual ``<key>_residual`` above
:data:`UNRESOLVED_RESIDUAL`).  Every placeholder is checked: a number the text shows that no
source reproduces (a wall time of another run) is left out of the template, which then ends
before it.  A quote that is not found fails: delete or move the entry with its text, so that no
entry silently checks nothing.

To regenerate the quoted numbers after a change of the code (e.g. new crack-tip fits)::

    OPENBLAS_NUM_THREADS=1 python tests/test_readme_numbers.py           # print every quote, current values
    OPENBLAS_NUM_THREADS=1 python tests/test_readme_numbers.py --write   # and rewrite them in README.md

A new number quoted from a run gets a new entry here.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import re
import sys
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import pytest

pytestmark = pytest.mark.integration

ROOT = Path(__file__).resolve().parent.parent
README = "README.md"
ACCURACY = "docs/notes/accuracy.md"

UNRESOLVED_RESIDUAL = 0.1
"""A crack-tip fit whose relative residual is above this is unresolved: the README states T
resolved for residuals <= 2e-2 (Pe <= 10) and unresolved at 0.2-0.9 (Pe >= 1e3)."""

NUMBER = r"[−+\-]?(?:\d+\.?\d*|\.\d+)(?:[eE][−+\-]?\d+)?"
TEX_NUMBER = r"[−+\-]?\d+(?:\.\d+)?\\cdot10\^\{[−+\-]?\d+\}"
r"""A number as the docs' LaTeX writes it, ``3.7\cdot10^{-3}`` (a placeholder ``{key!tex}``)."""


def _tex_to_plain(text: str) -> str:
    r"""``3.7\cdot10^{-3}`` -> ``3.7e-3``; any other text unchanged."""
    return re.sub(r"\\cdot10\^\{([^}]*)\}", r"e\1", text)


# -- sources ------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Run:
    """The JSON printed by ``ngcrack ARGV --json --quiet`` (in this process); ``row`` picks an
    object of a JSON list (``toughness``, ``predict``); ``cwd`` relative to the repository."""

    argv: tuple[str, ...]
    select: tuple[str, str] | None = None  # (key, text): the row whose key formatted :g is text
    cwd: str = "."

    def values(self) -> dict:
        out = _run_json(self.argv, self.cwd)
        if self.select is None:
            return out
        key, text = self.select
        rows = [r for r in out if format(r[key], "g") == text]
        if len(rows) != 1:
            raise LookupError(f"{self.describe()}: {len(rows)} rows with {key} = {text} (need 1)")
        return rows[0]

    def describe(self) -> str:
        return ("ngcrack " + " ".join(self.argv) + " --json"
                + (f" (the row with {self.select[0]} = {self.select[1]})" if self.select else ""))


@dataclass(frozen=True)
class CsvRow:
    """The row of a CSV file (relative to the repository) whose columns equal ``where``."""

    path: str
    where: tuple[tuple[str, str], ...]

    def values(self) -> dict:
        rows = [r for r in _csv(self.path) if all(r.get(k) == v for k, v in self.where)]
        if len(rows) != 1:
            raise LookupError(f"{self.path}: {len(rows)} rows with {dict(self.where)} (need 1)")
        return {k: _maybe_float(v) for k, v in rows[0].items()}

    def describe(self) -> str:
        return f"{self.path} row {dict(self.where)}"


@dataclass(frozen=True)
class Merged:
    """Several sources in one quote (a table row whose cells come from several rows of a file):
    the keys of each prefixed, ``{prefix}_{key}``."""

    sources: tuple[tuple[str, object], ...]

    def values(self) -> dict:
        return {f"{prefix}_{k}": v for prefix, source in self.sources for k, v in source.values().items()}

    def describe(self) -> str:
        return "; ".join(f"{prefix}: {source.describe()}" for prefix, source in self.sources)


@dataclass(frozen=True)
class Derived:
    """``source``'s values plus ``{name: f(values)}`` (e.g. a product of two of them)."""

    source: object
    name: str
    f: object

    def values(self) -> dict:
        v = dict(self.source.values())
        v[self.name] = self.f(v)
        return v

    def describe(self) -> str:
        return self.source.describe()


@dataclass(frozen=True)
class JsonFile:
    """A JSON object of a file (relative to the repository), ``section`` a top-level key."""

    path: str
    section: str | None = None

    def values(self) -> dict:
        data = json.loads((ROOT / self.path).read_text())
        return data[self.section] if self.section is not None else data

    def describe(self) -> str:
        return self.path + (f" [{self.section!r}]" if self.section else "")


@dataclass(frozen=True)
class ClosedForm:
    """``ngcrack.physics.limits.closed_form(name, nu, condition)`` for the names used as keys."""

    poisson_ratio: float = 0.2414
    condition: str = "stress"

    def values(self) -> dict:
        from ngcrack.physics.limits import closed_form

        return {name: closed_form(name, self.poisson_ratio, self.condition)
                for name in ("J_slow", "J_fast", "KI_slow", "KI_fast")}

    def describe(self) -> str:
        return f"ngcrack.physics.limits.closed_form(nu = {self.poisson_ratio}, plane {self.condition})"


@cache
def _run_json_cached(argv: tuple[str, ...], cwd: str) -> str:
    import os

    from ngcrack.cli.main import main

    buf, err = io.StringIO(), io.StringIO()
    here = os.getcwd()
    os.chdir(ROOT / cwd)
    try:
        with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(err):
            rc = main([*argv, "--json"] + (["--quiet"] if argv[0] in ("run", "sweep", "convergence") else []))
    finally:
        os.chdir(here)
    if rc != 0:
        raise RuntimeError(f"ngcrack {' '.join(argv)} exited {rc}: {err.getvalue().strip()}")
    return buf.getvalue()


def _run_json(argv, cwd):
    return json.loads(_run_json_cached(tuple(argv), cwd))


@cache
def _csv(path: str) -> tuple[dict, ...]:
    with open(ROOT / path, newline="") as fh:
        return tuple(csv.DictReader(fh))


def _maybe_float(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return text


# -- quotes -------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Quote:
    """A README text with placeholders ``{key:format}``, ``{key!unresolved}``,
    checked against ``source``; ``slack`` (absolute) is added to the rounding tolerance."""

    name: str
    template: str
    source: object
    file: str = README  # the one file (relative to the repository) that holds the text
    slack: float = 0.0
    minus: str = "-"  # how the README writes a minus sign ("−" in the prose tables)

    def parts(self):
        """``[(literal, None) | (key, kind, format)]`` of the template."""
        out, pos = [], 0
        for m in re.finditer(r"\{([A-Za-z_][A-Za-z0-9_]*)(?:!(unresolved|tex)|:([^}]*))?\}", self.template):
            out.append(("text", self.template[pos:m.start()]))
            out.append(("value", m.group(1), m.group(2) or "number", m.group(3) or "g"))
            pos = m.end()
        out.append(("text", self.template[pos:]))
        return out

    def regex(self) -> re.Pattern:
        pattern = ""
        for part in self.parts():
            if part[0] == "text":  # any run of white space matches any other
                pattern += "".join(r"\s+" if t.isspace() else re.escape(t)
                                   for t in re.split(r"(\s+)", part[1]) if t)
            elif part[2] == "unresolved":
                pattern += "(unresolved)"
            elif part[2] == "tex":
                pattern += f"({TEX_NUMBER})"
            else:
                pattern += f"({NUMBER})"
        return re.compile(pattern)

    def fill(self, values: dict) -> str:
        text = ""
        for part in self.parts():
            if part[0] == "text":
                text += part[1]
            elif part[2] == "unresolved":
                text += "unresolved"
            elif part[2] == "tex":  # two significant digits, as the docs write them
                mantissa, _, exponent = f"{values.get(part[1]):.1e}".partition("e")
                text += f"{mantissa}\\cdot10^{{{int(exponent)}}}".replace("-", self.minus)
            else:
                v = values.get(part[1])
                text += "unresolved" if v is None else _format(v, part[3]).replace("-", self.minus)
        return text


def find(quote: Quote):
    """``(path, match)`` of the quote in its file, ``None`` if not there, or the number of
    places (an int > 1) if the template matches more than one."""
    path = ROOT / quote.file
    matches = list(quote.regex().finditer(path.read_text(encoding="utf-8")))
    if len(matches) > 1:
        return len(matches)
    return (path, matches[0]) if matches else None


def quoted_precision(text: str) -> float:
    """Half a unit of the last digit of a number as written (``0.8153`` -> 5e-5, ``2e-7`` ->
    5e-8, ``21343`` -> 0.5)."""
    t = text.replace("−", "-").lstrip("+-")
    mantissa, _, exponent = t.lower().partition("e")
    decimals = len(mantissa.partition(".")[2])
    return 0.5 * 10.0 ** (-decimals + (int(exponent) if exponent else 0))


def unresolved(values: dict, key: str) -> bool:
    if values.get(key) is None:
        return True
    base = key[:-5] if key.endswith("_norm") else key
    residual = values.get(f"{base}_residual")
    return residual is not None and residual > UNRESOLVED_RESIDUAL


def check(quote: Quote) -> list[str]:
    """What is wrong with ``quote`` (empty: it holds)."""
    found = find(quote)
    if found is None:
        return [f"{quote.name}: the text is not in {quote.file} "
                f"(template {quote.template!r}); remove or update the entry"]
    if isinstance(found, int):
        return [f"{quote.name}: the template matches {found} places in {quote.file} (need 1): "
                f"make it longer ({quote.template!r})"]
    path, m = found
    values = quote.source.values()
    problems = []
    placeholders = [p for p in quote.parts() if p[0] == "value"]
    for (_, key, kind, fmt), text in zip(placeholders, m.groups()):
        if kind == "unresolved":
            if not unresolved(values, key):
                problems.append(f"{quote.name}: {key} is quoted as unresolved, but {quote.source.describe()} "
                                f"gives {values.get(key)!r} (residual within {UNRESOLVED_RESIDUAL})")
            continue
        if key not in values:
            problems.append(f"{quote.name}: {quote.source.describe()} has no key {key!r}")
            continue
        actual = values[key]
        if actual is None or (key in _RESIDUAL_CHECKED and unresolved(values, key)):
            residual = values.get(key[:-5] + "_residual" if key.endswith("_norm") else key + "_residual")
            problems.append(f"{quote.name}: {key} is quoted as {text} but {quote.source.describe()} gives "
                            f"it as unresolved ({actual!r}, residual {residual!r})")
            continue
        text = _tex_to_plain(text)
        quoted = float(text.replace("−", "-"))
        tol = quoted_precision(text) * (1 + 1e-9) + quote.slack
        if not abs(quoted - float(actual)) <= tol:
            problems.append(f"{quote.name}: {path.name} quotes {key} = {text}, {quote.source.describe()} gives "
                            f"{_format(actual, fmt)} ({actual!r}; allowed +-{tol:.1g})")
    return problems


def _format(value, fmt: str) -> str:
    try:
        return format(value, fmt)
    except (TypeError, ValueError):  # e.g. an integer format for a float read from a CSV
        return format(float(value), "g")


_RESIDUAL_CHECKED = {"T_norm", "kappa", "mu_tip_norm", "KI_opening_norm"}
"""Crack-tip fits quoted as numbers must also be resolved (their residual in range)."""


# -- the quotes ---------------------------------------------------------------------------------
PE10 = Run(("run", "--Pe", "10", "--faces", "immersed"))


def _tip_run(pe: str, faces: str) -> Run:
    # --order 5: the table is of Discretization() (order 5), not of --tol's choice for J*/J_e; the
    # fits are made on their own solves from it (order 5 graded to 1e-4 L, and order 6 for the bars)
    return Run(("run", "--Pe", pe, "--faces", faces, "--order", "5"))


TIP_TABLE_ROWS = [  # the crack-tip table: (faces as written, faces option, Pe as written, T, kappa/mu)
    ("immersed", "immersed", "1e-2", "{T_norm:.3f}", "κ {kappa:.3f}"),
    ("immersed", "immersed", "1", "{T_norm:.3f}", "κ {kappa:.3f}"),
    ("immersed", "immersed", "10", "{T_norm:.3f}", "κ {kappa:.3f}"),
    ("immersed", "immersed", "1e3", "{T_norm:.3f}", "κ {kappa:.3f}"),
    ("immersed", "immersed", "1e5", "{T_norm!unresolved}", "κ {kappa:.3f}"),
    ("not immersed", "not-immersed", "1e-2", "{T_norm:.3f}", "μ_tip {mu_tip_norm:+.4f}"),
    ("not immersed", "not-immersed", "1", "{T_norm:.3f}", "μ_tip {mu_tip_norm:+.3f}"),
    ("not immersed", "not-immersed", "10", "{T_norm:.3f}", "μ_tip {mu_tip_norm:+.4f}"),
    ("not immersed", "not-immersed", "1e3", "{T_norm:.3f}", "μ_tip {mu_tip_norm:+.3f}"),
    ("not immersed", "not-immersed", "1e5", "{T_norm!unresolved}", "μ_tip {mu_tip_norm:+.3f}"),
]

QUOTES: list[Quote] = [
    # "A first result": the command of "Install and first run"
    Quote("first result: J*/J_e and spread",
          "At Pe = 10 with immersed crack faces the tip receives J*/J_e = {J_over_Je:.6f} of the applied energy\n"
          "release rate (spread over the three J* domains {J_spread:.0e};", PE10),
    Quote("first result: the converged value",
          "the converged value is {J_reference:.7f}",
          CsvRow("benchmarks/results/defaults.csv", (("condition", "stress"), ("faces", "immersed"), ("Pe", "10.0")))),
    Quote("first result: the limits",
          "slow and fast limits are {J_slow:.6f} and {J_fast:.6f}", ClosedForm()),
]
QUOTES += [
    Quote(f"crack-tip table: {faces}, Pe = {pe}",
          f"| {faces} | {pe} | {{KI_norm:.5f}} | {{KI_opening_norm:.5f}} | {t} | {free} |",
          _tip_run(pe, option), file="docs/notes/crack-tip-fields.md", minus="−")
    for faces, option, pe, t, free in TIP_TABLE_ROWS
]


def _defaults_rows():
    """The long-strip accuracy table against ``benchmarks/results/defaults.csv``; the template
    ends before the last cell, the wall time of another, idle run."""
    out = []
    for r in _csv("benchmarks/results/defaults.csv"):
        pe = f"{float(r['Pe']):.0e}"
        out.append(Quote(f"defaults table: {r['condition']}, {r['faces']}, Pe = {pe}",
                         f"| {r['condition']} | {r['faces']} | {pe} | {{J_over_Je:.7f}} | {{J_reference:.7f}} "
                         f"| {{error:.1e}} | {{spread:.0e}} | {{ndof:.0f}} | ",
                         CsvRow("benchmarks/results/defaults.csv", (("condition", r["condition"]),
                                                                    ("faces", r["faces"]), ("Pe", r["Pe"]))),
                         file=ACCURACY))
    return out


QUOTES += _defaults_rows()


def _defaults(faces, pe):
    return CsvRow("benchmarks/results/defaults.csv", (("condition", "stress"), ("faces", faces), ("Pe", pe)))


QUOTES += [
    Quote("long strip: the closed forms against the default discretisation",
          "plane stress Pe = 10⁻³ gives {a_J_over_Je:.6f} (immersed) and {b_J_over_Je:.6f} (not immersed) against\n"
          "1/(2(1−ν)) = {c_J_slow:.6f}; Pe = 10⁵ gives {d_J_over_Je:.5f} and {e_J_over_Je:.5f} against 2(1+ν)/3 = "
          "{c_J_fast:.5f}.",
          Merged((("a", _defaults("immersed", "0.001")), ("b", _defaults("not-immersed", "0.001")),
                  ("c", ClosedForm()), ("d", _defaults("immersed", "100000.0")),
                  ("e", _defaults("not-immersed", "100000.0")))), file=ACCURACY),
]

def _tip_radius_rows():
    """The crack-tip model's truncation table against ``benchmarks/results/tip_radius.csv``."""
    out = []
    for condition, nu in [(c, n) for c in ("stress", "strain") for n in ("0", "0.25", "0.45")]:
        cells = tuple((f"r{i}", CsvRow("benchmarks/results/tip_radius.csv",
                                       (("condition", condition), ("nu", str(float(nu))), ("radius", radius))))
                      for i, radius in enumerate(("10.0", "100.0", "1000.0", "10000.0")))
        source = Derived(Merged(cells), "errR", lambda v: v["r2_err"] * 1e3)
        out.append(Quote(f"tip radius table: {condition}, nu = {nu}",
                         f"| {condition:<9} | {nu:<4} | {{r0_err:.2e}} | {{r1_err:.2e}} | {{r2_err:.2e}}     "
                         f"| {{r3_err:.1e}} | {{errR:.2f}}     |", source, file=ACCURACY))
    return out


QUOTES += _tip_radius_rows()

TIP_ZONE_ORDERS = "benchmarks/results/tip_zone_orders.csv"
QUOTES += [
    Quote(f"tip model with a zone: J*/J_e at orders 3, 4, 5, l_c/l_ss = {shown}",
          f"| {shown} | {{p3_J_over_Je:.7g}} | {{p4_J_over_Je:.7g}} | {{p5_J_over_Je:.7g}} |",
          Merged(tuple((f"p{order}", CsvRow(TIP_ZONE_ORDERS, (("lc_over_lss", lc), ("order", str(order)))))
                       for order in (3, 4, 5))), file=ACCURACY)
    for shown, lc in [("0.001", "0.001"), ("0.01", "0.01"), ("0.1", "0.1"), ("1", "1.0"), ("10", "10.0"),
                      ("100", "100.0"), ("1000", "1000.0"), ("10000", "10000.0"), ("100000", "100000.0")]
]

TOUGHNESS_ZONE = Run(("toughness", "--data", "measurements_zone.csv", "--material", "gel.toml"), cwd="examples")
QUOTES += [
    Quote(f"toughness with the zone, {speed} m/s",
          f"\n {speed}   {{applied_strain:.4g}}  {{peclet:.4g}}  {{Lambda:.5f}}  {{J_e:.5g}}  "
          f"{{toughness:.5g}}  {{toughness_error:.2g}}  {{lc_over_h:.3g}}  table (6.7)",
          Run(TOUGHNESS_ZONE.argv, select=("crack_speed", speed), cwd="examples"),
          file="docs/notes/toughness.md")
    for speed in ("1e-06", "1e-05", "0.0001", "0.001", "0.01")
]

RELIABILITY = JsonFile("benchmarks/results/reliability.json",
                       "default test suite (OPENBLAS_NUM_THREADS=1 python -m pytest -q)")


class _Tallies:
    """The reliability report under short keys."""

    def __init__(self, source):
        self.source = source

    def values(self) -> dict:
        v = self.source.values()
        it = "inputs tried: "
        api = [v.get(f"{it}{cls}(...), accepted", 0)
               for cls in ("StripProblem", "TipProblem", "Discretization", "TipDiscretization")]
        solves = f"{it}solve(StripProblem(...)) at order 1"
        return {"run": v[it + "ngcrack run command lines"],
                "run_refused": v.get(it + "ngcrack run command lines, refused", 0),
                "run_solved": v.get(it + "ngcrack run command lines, solved", 0)
                + v.get(it + "ngcrack run command lines, flagged", 0),
                "run_flagged": v.get(it + "ngcrack run command lines, flagged", 0),
                "sweep": v[it + "ngcrack sweep command lines"],
                "sweep_refused": v.get(it + "ngcrack sweep command lines, refused", 0),
                "api_accepted_min": min(api), "api_accepted_max": max(api),
                "solves": v[solves], "solves_clean": v.get(solves + ", solved", 0),
                "solves_flagged": v.get(solves + ", flagged", 0),
                "solves_failed": v.get(solves + ", solve failed", 0),
                "solves_refused": v.get(solves + ", refused", 0),
                "inputs": sum(n for k, n in v.items() if k.startswith(it) and "," not in k[len(it):]),
                "lost": v["results lost"]}

    def describe(self) -> str:
        return self.source.describe()


QUOTES += [
    Quote("reliability: inputs tried",
          "| inputs tried (hypothesis, derandomised) | {inputs:d}: {run:d} `run` command lines ({run_refused:d} "
          "refused, {run_solved:d} solved ({run_flagged:d} flagged), none unflagged non-finite), {sweep:d} `sweep` "
          "command lines ({sweep_refused:d} refused), 400 each of `StripProblem`, `TipProblem`, `Discretization`, "
          "`TipDiscretization` keyword sets ({api_accepted_min:d}-{api_accepted_max:d} accepted, the rest refused "
          "naming a parameter), {solves:d} solves at order 1 over edge values ({solves_clean:d} clean, "
          "{solves_flagged:d} flagged, {solves_failed:d} `SolveError`, {solves_refused:d} refused)",
          _Tallies(RELIABILITY), file="docs/notes/reliability.md"),
]


# -- the tests ----------------------------------------------------------------------------------
def pytest_generate_tests(metafunc):
    if "quote" in metafunc.fixturenames:
        metafunc.parametrize("quote", QUOTES, ids=[q.name for q in QUOTES])


TOLERANCE_CHECK = "benchmarks/results/tolerance_check.csv"


def _tol_choice(pe: str) -> CsvRow:
    """The --tol 1e-4 choice of ``benchmarks/tolerance_table.py --check`` for the strip, plane
    stress, immersed faces, at Pe (as the file writes it)."""
    where = (("condition", "stress"), ("faces", "immersed"), ("zone", ""), ("Pe", pe), ("tol", "0.0001"))
    return CsvRow(TOLERANCE_CHECK, where)


QUOTES += [
    Quote("README: the --tol choice at Pe = 1 and 10",
          "at Pe = 1 with immersed faces order {p1_order:.0f} on a core mesh of h, {p1_ndof:.0f} dofs, "
          "{p1_error:.1e} off the converged value; at Pe = 10 order {p10_order:.0f}, {p10_ndof:.0f} dofs, "
          "{p10_error:.1e} off.",
          Merged((("p1", _tol_choice("1.0")), ("p10", _tol_choice("10.0"))))),
]
SWEEP_STORE = "benchmarks/results/sweep_store.csv"
QUOTES += [
    Quote("README: the sweep store's commit cost",
          "a commit takes {commit_ms_median:.1f} ms\n(median) at 10 points",
          CsvRow(SWEEP_STORE, (("implementation", "sqlite"), ("points", "10")))),
    Quote("README: the sweep store at 10^4 points",
          "and {commit_ms_median:.1f} ms at 10^4 points, reading the 10^4-point table back {read_table_s:.1f} s",
          CsvRow(SWEEP_STORE, (("implementation", "sqlite"), ("points", "10000")))),
    Quote("README: the journal store's fold-in at 10^4 points",
          "against {consolidate_ms:.0f} ms for each fold-in of the HDF5 journal store",
          CsvRow(SWEEP_STORE, (("implementation", "hdf5-journal"), ("points", "10000")))),
]

BLAS_THREADS = "benchmarks/results/blas_threads.csv"
QUOTES += [
    Quote(f"BLAS threads: limiter {limiter}, OPENBLAS_NUM_THREADS {env}",
          f"| {label} | {env} | {{solve_s_median:.3f}} s | {{ratio_to_limiter_and_1:{ratio}}} |",
          CsvRow(BLAS_THREADS, (("limiter", limiter), ("OPENBLAS_NUM_THREADS", env))), file="environment.md")
    for limiter, label, env, ratio in [("on", "on (ngcrack)", "unset", ".2f"), ("on", "on (ngcrack)", "1", ".0f"),
                                       ("off", "off", "unset", ".2f"), ("off", "off", "1", ".2f")]
]


def test_quote_holds(quote):
    problems = check(quote)
    assert not problems, "\n".join(problems)


class Fixed:
    """A source of fixed values, for the checker's own tests."""

    def __init__(self, **v):
        self.v = v

    def values(self):
        return self.v

    def describe(self):
        return "fixed"


def test_the_checker_fails_on_a_drifted_number():
    """The checker is not vacuous: a quote whose number differs from the source in the last
    quoted digit fails, one that differs below it passes, a missing text fails, a template that
    matches two places fails, and a value quoted as unresolved that is resolved fails."""

    text = ROOT / "README.md"
    snippet = "At Pe = 10 with immersed crack faces the tip receives J*/J_e = "
    assert snippet in text.read_text()
    q = Quote("t", snippet + "{J_over_Je:.6f}", Fixed(J_over_Je=0.0))
    number = float(find(q)[1].group(1))
    assert not check(Quote("t", q.template, Fixed(J_over_Je=number + 4e-7)))
    assert check(Quote("t", q.template, Fixed(J_over_Je=number + 6e-7)))
    assert check(Quote("t", "no such text {J_over_Je:.6f} in the README", Fixed(J_over_Je=1.0)))
    assert check(Quote("t", "At Pe = 10 with immersed crack faces the tip receives J*/J_e = {J_over_Je:.6f}",
                       Fixed(J_over_Je=number), file="docs/notes/crack-tip-fields.md"))  # not in that file
    assert isinstance(find(Quote("t", "| {a:g} |", Fixed(a=1.0), file=ACCURACY)), int)  # fits many rows
    assert check(Quote("t", "| {a:g} |", Fixed(a=1.0), file=ACCURACY))
    assert check(Quote("t", "| immersed | 1e3 | {KI_norm:.5f} | {KI_opening_norm:.5f} | {T_norm!unresolved}",
                       Fixed(KI_norm=9.0, KI_opening_norm=9.0, T_norm=-1.0, T_residual=1e-3),
                       file="docs/notes/crack-tip-fields.md"))
    assert quoted_precision("0.8153") == 5e-5 and quoted_precision("2e-7") == 5e-8
    assert quoted_precision("1.0e-07") == 5e-9 and quoted_precision("21343") == 0.5
    assert quoted_precision("−1.058") == 5e-4


# -- regeneration -------------------------------------------------------------------------------
def main(argv=None) -> int:
    import argparse

    parser = argparse.ArgumentParser(description="Print (and with --write rewrite) the README's quoted "
                                                 "numbers from current runs and result files.")
    parser.add_argument("--write", action="store_true", help="rewrite the quotes in place")
    args = parser.parse_args(argv)
    edits: dict[Path, list] = {}
    failed = 0
    for q in QUOTES:
        new = q.fill(q.source.values())
        problems = check(q)
        found = find(q)
        found = None if isinstance(found, int) else found
        print(("ok   " if not problems else "DIFF ") + q.name + "\n     " + new.replace("\n", "\n     "))
        for p in problems:
            print("     " + p)
        failed += bool(problems)
        if found is not None and problems:  # replace the numbers only, keep the layout
            values = q.source.values()
            m = found[1]
            for i, (_, key, kind, fmt) in enumerate((p for p in q.parts() if p[0] == "value"), start=1):
                if kind == "number" and values.get(key) is not None:
                    edits.setdefault(found[0], []).append(
                        (m.start(i), m.end(i), _format(values[key], fmt).replace("-", q.minus)))
    if args.write:
        for path, spans in edits.items():
            text = path.read_text(encoding="utf-8")
            for start, end, new in sorted(spans, reverse=True):
                text = text[:start] + new + text[end:]
            path.write_text(text, encoding="utf-8")
            print(f"rewrote {len(spans)} numbers in {path}")
    print(f"{len(QUOTES) - failed} of {len(QUOTES)} quotes hold")
    return 1 if failed and not args.write else 0


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    sys.exit(main())

SHEET = "docs/guide/sheet.md"
SHEET_SCALE = "benchmarks/results/sheet_scale.csv"
SHEET_INPLANE = "benchmarks/results/sheet_inplane.csv"
SHEET_LAW = "benchmarks/results/sheet_scale_law.csv"
SHEET_FIT = "benchmarks/results/sheet_scale_fit.csv"


def _inner(t: str, pe: str) -> CsvRow:
    return CsvRow(SHEET_SCALE, (("thickness", t), ("Pe", pe), ("faces", "immersed"), ("variant", "inner lever")))


def _thick(t: str, pe: str) -> CsvRow:
    return _lever("thick lever", t, pe)


def _lever(variant: str, t: str, pe: str) -> CsvRow:
    return CsvRow(SHEET_SCALE, (("thickness", t), ("Pe", pe), ("faces", "immersed"), ("variant", variant)))


def _law(faces: str, t: str, pe: str) -> CsvRow:
    return CsvRow(SHEET_LAW, (("faces", faces), ("thickness", t), ("Pe", pe)))


def _fit(faces: str, t: str) -> CsvRow:
    return CsvRow(SHEET_FIT, (("faces", faces), ("kind", "fit"), ("thickness", t)))


QUOTES += [
    Quote("sheet: the inner lever at t/l_ss = 1e4, t/h = 1",
          "At $t/h = 1$ (Pe $= 10^4$) it takes {ndof:.0f} dofs, {peak_rss_gib:.2f} GiB peak and {cpu_s:.0f} s CPU "
          "and is ${error!tex}$ from its richer solve", _inner("1.0", "10000.0"), file=SHEET),
    Quote("sheet: the inner lever at t/l_ss = 1e4, t/h = 0.1",
          "(Pe $= 10^5$, two more tip levels) {ndof:.0f} dofs, {peak_rss_gib:.2f} GiB and {cpu_s:.0f} s CPU, "
          "${error!tex}$ from its richer solve", _inner("0.1", "100000.0"), file=SHEET),
    Quote("sheet: the thick lever at t/l_ss = 1e4, t/h = 1",
          "it takes {ndof:.0f} dofs, {peak_rss_gib:.2f} GiB peak and {cpu_s:.0f} s CPU, with a bar of ${bar!tex}$",
          _thick("1.0", "10000.0"), file=SHEET),
    Quote("sheet: the thick lever at t/l_ss = 1e4, t/h = 0.1",
          "(Pe $= 10^5$) {ndof:.0f} dofs, {peak_rss_gib:.2f} GiB and {cpu_s:.0f} s CPU, with a bar of ${bar!tex}$",
          _thick("0.1", "100000.0"), file=SHEET),
    Quote("sheet: the fine thick lever at t/h = 0.05, t/l_ss = 1e3",
          "on 5 layers (`--part fine thick`, the rows `fine thick ...`) {peak_rss_gib:.2f} GiB there",
          _lever("fine thick lever", "0.05", "20000.0"), file=SHEET),
    Quote("sheet: the fine thick lever at t/h = 0.05, t/l_ss = 5e3",
          "(the fine lever on 5 layers: {ndof:.0f} dofs, {peak_rss_gib:.2f} GiB)",
          _lever("fine thick lever", "0.05", "100000.0"), file=SHEET),
    Quote("sheet: the SUPG lever at t/h = 0.05, t/l_ss = 5e3",
          "(Pe $= 10^5$) it takes {ndof:.0f} dofs and {peak_rss_gib:.2f} GiB, with a bar of\n  ${bar!tex}$",
          _lever("supg lever", "0.05", "100000.0"), file=SHEET),
    Quote("sheet: the SUPG lever at t/h = 0.02, t/l_ss = 2e3",
          "(Pe $= 10^5$) {ndof:.0f} dofs and {peak_rss_gib:.2f} GiB, with a bar of ${bar!tex}$.",
          _lever("supg lever", "0.02", "100000.0"), file=SHEET),
    Quote("sheet: the in-plane cap on the default at the map's thinnest sheets",
          "in-plane cap moves the default by ${a_error!tex}$ and ${b_error!tex}$ ($t/h$ = 0.01 and 0.03",
          Merged(tuple((k, _lever("default, in-plane SUPG", t, "1000.0")) for k, t in (("a", "0.01"), ("b", "0.03")))),
          file=SHEET),
    Quote("sheet: the inner tier on the plane-strain proxy at Pe = 1e4",
          "Pe $= 10^4$ from ${a_error!tex}$ to ${b_error!tex}$ of the reference",
          Merged(tuple((k, CsvRow(SHEET_INPLANE, (("condition", "strain"), ("Pe_sheet", "10000.0"), ("variant", v))))
                       for k, v in (("a", "sheet default"), ("b", "inner lever")))), file=SHEET),
    Quote("sheet: the strip's own default on neighbouring meshes at Pe = 1e4",
          "for the strip's own default (order 5/6), by ${scatter!tex}$ at Pe $= 10^4$",
          CsvRow(SHEET_INPLANE, (("condition", "stress"), ("Pe_sheet", "10000.0"), ("variant", "strip default"))),
          file=SHEET),
    Quote("sheet: f of the large-t/l_ss law, immersed, t/h = 1",
          "With immersed faces $f$ = {a_f_mean:.4f}, {b_f_mean:.4f} and {c_f_mean:.4f} at",
          Merged((("a", _law("immersed", "1.0", "1000.0")), ("b", _law("immersed", "1.0", "3000.0")),
                  ("c", _law("immersed", "1.0", "10000.0")))), file=SHEET),
    Quote("sheet: f of the large-t/l_ss law, immersed, t/h = 0.1",
          "($t/h = 1$), {d_f_mean:.4f}, {e_f_mean:.4f} and {f_f_mean:.4f} at $t/h = 0.1$, each within a bar",
          Merged((("d", _law("immersed", "0.1", "10000.0")), ("e", _law("immersed", "0.1", "30000.0")),
                  ("f", _law("immersed", "0.1", "100000.0")))), file=SHEET),
    Quote("sheet: the exponents of the large-t/l_ss law",
          "give $b = {a_exponent:.3f} \\pm {a_exponent_se:.3f}$ ($t/h = 1$) and ${b_exponent:.3f} \\pm "
          "{b_exponent_se:.3f}$ ($t/h = 0.1$) for immersed faces, ${c_exponent:.2f} \\pm {c_exponent_se:.2f}$ and "
          "${d_exponent:.2f} \\pm {d_exponent_se:.2f}$ for impermeable ones",
          Merged((("a", _fit("immersed", "1.0")), ("b", _fit("immersed", "0.1")), ("c", _fit("not-immersed", "1.0")),
                  ("d", _fit("not-immersed", "0.1")))), file=SHEET),
]


def test_the_checker_reads_the_docs_latex_numbers():
    """``{key!tex}`` matches the docs' ``3.7\\cdot10^{-3}`` and compares it to its last digit."""

    template = "Pe $= 10^4$ from ${a_error!tex}$ to ${b_error!tex}$ of the reference"
    a, b = (float(_tex_to_plain(g)) for g in find(Quote("t", template, Fixed(), file=SHEET))[1].groups())
    assert not check(Quote("t", template, Fixed(a_error=a + 4e-5, b_error=b), file=SHEET))
    assert check(Quote("t", template, Fixed(a_error=a + 6e-5, b_error=b), file=SHEET))
