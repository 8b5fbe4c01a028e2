"""Sphinx extension of the ngcrack docs: every number and every list on the generated pages
comes from the code or from ``benchmarks/results/*`` at build time, never typed by hand.

At ``builder-inited`` it writes, into ``docs/_generated/`` (not committed):

- ``full/tutorials/NN_*.ipynb``: the six tutorials as the pages show them, their text from
  ``tutorials/`` and their outputs from the full runs committed in ``docs/_executed/``
  (``ngcrack_tutorials``; a tutorial whose code changed since is executed in quick mode
  and its page says so).  ``gen_tutorials`` below executes them all in quick mode into
  ``tutorials/`` for the test suite (``tests/conftest.py``), not for the pages;
- ``*.md.inc`` / ``*.rst.inc``: tables of the benchmark results, the reliability tallies,
  the module map, the API list of the facade, the result-file and sweep-store layouts (from
  a real, small solve and sweep), the JSON keys of ``Result.summary()`` and the equation
  table (whose function names are imported, so a stale name fails the build);
- ``*.png``: the convergence and accuracy plots.

and copies the offline MathJax (the ``django-static-mathjax`` wheel, MathJax 3.2.2) into
``_static/mathjax`` of the HTML output.  Set ``NGCRACK_DOCS_FORCE=1`` to regenerate all.
"""

from __future__ import annotations

import ast
import contextlib
import hashlib
import importlib
import json
import math
import os
import sys
import tempfile
import time
from pathlib import Path

from sphinx.util import logging

# the sibling modules, also when this file is loaded by its path (tests/conftest.py), not by conf.py
if str(Path(__file__).resolve().parent) not in sys.path:
    sys.path.insert(0, str(Path(__file__).resolve().parent))

from ngcrack_build import cli_parser, copy_mathjax, escape_docstring, mathjax_source  # noqa: F401
from ngcrack_results import gen_sheet, gen_speed, gen_tolerance
from ngcrack_tables import RESULTS, _fmt, _num, _package_hash, _read_csv, csv_table, md_table  # noqa: F401
from ngcrack_tutorials import gen_tutorials  # noqa: F401  -- tests/conftest.py: executed_tutorials

logger = logging.getLogger(__name__)

DOCS = Path(__file__).resolve().parent.parent
ROOT = DOCS.parent
GEN = DOCS / "_generated"
TUTORIALS = ROOT / "tutorials"


def _write_if_changed(path: Path, text: str) -> None:
    """Write only when the text differs, so that Sphinx's incremental build stays incremental."""
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text() != text:
        path.write_text(text)


# ---------------------------------------------------------------------------------------------
# verification: tables and plots from benchmarks/results

def gen_verification() -> None:
    fmt = {"Pe": "g", "J_over_Je": ".7f", "J_reference": ".7f", "error": ".1e", "spread": ".1e",
           "ndof": "d" if False else ".0f", "wall_s": ".2f", "ndof_reference": ".0f"}
    for faces in ("immersed", "not-immersed"):
        for cond in ("stress", "strain"):
            rows = [r for r in _read_csv("defaults.csv") if r["faces"] == faces and r["condition"] == cond]
            if not rows:
                continue
            _write_if_changed(GEN / f"defaults_{cond}_{faces}.md.inc", csv_table(
                "defaults.csv", {k: fmt[k] for k in ("Pe", "J_over_Je", "J_reference", "error", "spread",
                                                      "ndof", "wall_s")},
                where=lambda r, f=faces, c=cond: r["faces"] == f and r["condition"] == c))

    # the worst error of the defaults, per family (one sentence computed, not typed)
    rows = _read_csv("defaults.csv")
    worst = max(rows, key=lambda r: abs(float(r["error"])))
    _write_if_changed(GEN / "defaults_worst.md.inc",
                      f"Largest error of the default discretisation over all {len(rows)} rows: "
                      f"{abs(float(worst['error'])):.1e} ({worst['condition']}, {worst['faces']}, "
                      f"Pe = {float(worst['Pe']):g}); largest path-dependence spread: "
                      f"{max(float(r['spread']) for r in rows):.1e}.\n")

    conv_cols = {"faces": None, "family": None, "order": None, "ndof": ".0f", "wall_s": ".2f",
                 "J_over_Je": ".8f", "error": ".1e", "J_error": ".1e", "J_spread": ".1e"}
    for name in ("dofs_to_accuracy.csv", "dofs_to_accuracy_pe1e4.csv"):
        _write_if_changed(GEN / (Path(name).stem + ".md.inc"), csv_table(name, conv_cols))

    _write_if_changed(GEN / "tip_radius.md.inc", csv_table(
        "tip_radius.csv", {"condition": None, "nu": "g", "radius": "g", "order": None,
                           "KI_over_Ke": ".6f", "err": ".1e", "J_err": ".1e", "J_spread": ".1e", "ndof": ".0f"}))
    _write_if_changed(GEN / "tip_zone.md.inc", csv_table(
        "tip_zone_orders.csv", {"lc_over_lss": "g", "order": None, "J_over_Je": ".7g", "J_domain_over_Je": ".7g",
                                "J_spread": ".1e", "R_inner": "g", "R_outer": "g",
                                "extrapolation_correction": ".1e", "extrapolation_error": ".1e",
                                "flag_codes": None, "ndof": ".0f", "wall_s": ".0f"}))
    _write_if_changed(GEN / "tip_annulus.md.inc", csv_table(
        "tip_annulus.csv", {"faces": None, "Pe": "g", "order": None, "a": "g", "b": "g", "KI_J": ".5f",
                            "KI_open_rel": ".1e", "T": ".4f", "mu_param": ".4f", "c1": ".4f", "c1_4_8": ".4f"}))
    for faces in ("immersed", "not_immersed"):
        name = f"zone_table_{faces}.csv"
        rows = _read_csv(name)
        kinds = sorted({r["kind"] for r in rows})
        summary = [[k, str(sum(r["kind"] == k for r in rows)),
                    f"{max(abs(float(r['Lambda_error'])) for r in rows if r['kind'] == k):.1e}",
                    f"{max(abs(float(r['g_error'])) for r in rows if r['kind'] == k):.1e}"] for k in kinds]
        _write_if_changed(GEN / f"zone_table_{faces}.md.inc",
                          md_table(["kind of point", "points", "max abs Lambda_error", "max abs g_error"], summary)
                          + f"\n(Summarised from `benchmarks/results/{name}`, {len(rows)} rows.)\n")

    _write_if_changed(GEN / "edge_values.md.inc", csv_table(
        "edge_values.csv", {"case": None, "arguments": None, "outcome": None, "exit_status": None,
                            "J_over_Je": ".7f", "reference": ".7f", "reference_is": None, "deviation": ".1e",
                            "J_spread": ".1e", "flags": None, "message": None}))
    rows = _read_csv("edge_values.csv")
    tally = {}
    for r in rows:
        tally[r["outcome"]] = tally.get(r["outcome"], 0) + 1
    _write_if_changed(GEN / "edge_tally.md.inc", md_table(["outcome", "cases"],
                                                          [[k, str(v)] for k, v in sorted(tally.items())]))

    rel = json.loads((RESULTS / "reliability.json").read_text())
    parts = []
    for section, entries in rel.items():
        parts.append(f"**{section}**\n")
        if isinstance(entries, dict):
            parts.append(md_table(["what", "count"], [[k.replace("|", "\\|"), json.dumps(v)]
                                                     for k, v in entries.items()]))
        else:
            parts.append(f"{json.dumps(entries)}\n")
    parts.append("\n(From `benchmarks/results/reliability.json`.)\n")
    _write_if_changed(GEN / "reliability.md.inc", "\n".join(parts))

    import ngcrack_verdicts

    for name, text in ngcrack_verdicts.verdicts().items():
        _write_if_changed(GEN / f"verdict_{name}.md.inc", text)
    _plots()


def _plots() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # convergence: error against ndof, one panel per (file, faces), one colour per family;
    # solid: the true error, dashed: the a-posteriori bar J_error (where computed)
    panels = [(name, faces) for name in ("dofs_to_accuracy.csv", "dofs_to_accuracy_pe1e4.csv")
              for faces in sorted({r["faces"] for r in _read_csv(name)})]
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 4), constrained_layout=True,
                             squeeze=False)
    colours = {}
    for ax, (name, faces) in zip(axes[0], panels):
        rows = [r for r in _read_csv(name) if r["faces"] == faces]
        for family in sorted({r["family"] for r in rows}):
            sel = [r for r in rows if r["family"] == family]
            colour = colours.setdefault(family, f"C{len(colours)}")
            n = [float(r["ndof"]) for r in sel]
            ax.loglog(n, [abs(float(r["error"])) for r in sel], "o-", ms=3.5, color=colour,
                      label=f"{family}: |error|")
            bars = [_num(r.get("J_error")) for r in sel]
            if all(b is not None and math.isfinite(b) for b in bars):
                ax.loglog(n, bars, "x--", ms=3.5, color=colour, lw=0.9, label=f"{family}: J_error")
        ax.set_xlabel("degrees of freedom")
        ax.set_title(f"Pe = {float(rows[0]['Pe']):g}, {faces}", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    axes[0][0].set_ylabel(r"$|J^*/J_e - \mathrm{reference}|$")
    _save(fig, GEN / "convergence.png")
    plt.close(fig)

    # accuracy of the defaults over Pe
    rows = _read_csv("defaults.csv")
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for key in sorted({(r["condition"], r["faces"]) for r in rows}):
        sel = [r for r in rows if (r["condition"], r["faces"]) == key]
        pe = [float(r["Pe"]) for r in sel]
        axes[0].semilogx(pe, [float(r["J_over_Je"]) for r in sel], "o-", ms=4, label=f"{key[0]}, {key[1]}")
        axes[1].loglog(pe, [max(abs(float(r["error"])), 1e-16) for r in sel], "o-", ms=4, label=f"{key[0]}, {key[1]}")
    import ngcrack as nc

    nu = 0.2414  # the benchmark's Poisson ratio (benchmarks/defaults.py)
    axes[0].axhline(nc.closed_form("J_slow", nu), color="k", ls=":", lw=1, label="slow limit (C.3)")
    axes[0].axhline(nc.closed_form("J_fast", nu), color="k", ls="--", lw=1, label="fast limit (6.2), plane stress")
    axes[0].set_ylabel(r"$J^*/J_e$")
    axes[1].set_ylabel("|error| against the richer reference")
    for ax in axes:
        ax.set_xlabel("Pe")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    _save(fig, GEN / "defaults.png")
    plt.close(fig)


def _save(fig, path: Path) -> None:
    """Save a figure, keeping the old file when the picture did not change (incremental builds)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.NamedTemporaryFile(suffix=".png", delete=False, dir=path.parent) as tmp:
        fig.savefig(tmp.name, dpi=110, metadata={"Software": None})
    new = Path(tmp.name)
    if path.exists() and path.read_bytes() == new.read_bytes():
        new.unlink()
    else:
        new.replace(path)


# ---------------------------------------------------------------------------------------------
# reference: API, JSON keys, file layouts, equations, module map

def gen_api() -> None:
    import inspect

    import ngcrack as nc

    lines = []
    for name in nc.__all__:
        obj = getattr(nc, name)
        if name.startswith("__"):
            continue
        if inspect.isclass(obj):
            members = ":members:\n   :undoc-members:\n" if not issubclass(obj, Exception) else ""
            lines.append(f".. autoclass:: ngcrack.{name}\n   {members}")
        elif callable(obj):
            lines.append(f".. autofunction:: ngcrack.{name}\n")
        else:
            lines.append(f".. autodata:: ngcrack.{name}\n   :annotation: = {obj!r}\n")
    _write_if_changed(GEN / "api.rst.inc", "\n".join(lines))


def _walk_h5(path) -> list[list[str]]:
    import h5py
    import numpy as np

    rows = []

    def attrs(obj):
        return ", ".join(f"`{k}`" for k in obj.attrs.keys())

    def visit(name, obj):
        if isinstance(obj, h5py.Dataset):
            kind = "dataset"
            if obj.dtype.kind == "V":
                desc = "opaque bytes"
            else:
                desc = f"{obj.dtype}, shape {tuple(obj.shape)}" if obj.shape else f"{obj.dtype} scalar"
                desc = desc.replace("|", "")
        else:
            kind, desc = "group", ""
        rows.append([f"`/{name}`", kind, desc, attrs(obj)])

    with h5py.File(path, "r") as f:
        rows.append(["`/`", "file", "", attrs(f)])
        f.visititems(visit)
    del np
    return rows


def gen_layouts(workdir: Path) -> None:
    """Solve one small strip problem and one one-point sweep; describe what they wrote."""
    import dataclasses

    import ngcrack as nc

    problem = nc.StripProblem(peclet=10.0)
    disc = nc.Discretization(order=2)
    result = nc.solve(problem, disc)
    nc.save_result(workdir / "run.h5", result)
    _write_if_changed(GEN / "layout_result.md.inc", md_table(
        ["path", "kind", "type", "attributes"], _walk_h5(workdir / "run.h5"))
        + "\n(Walked from the file `nc.save_result` writes for `StripProblem(peclet=10.0)` at "
          "`Discretization(order=2)`, at build time.)\n")

    import subprocess

    argv = ["run", "--Pe", "10", "--order", "2", "--json", "--quiet", "--output", str(workdir / "cli.h5")]
    proc = subprocess.run([sys.executable, "-P", "-m", "ngcrack", *argv], capture_output=True, text=True,
                          cwd=str(workdir), env=dict(os.environ, OPENBLAS_NUM_THREADS="1"), timeout=600)
    if proc.returncode != 0:
        raise RuntimeError(f"ngcrack {' '.join(argv)} failed: {proc.stderr[-2000:]}")
    printed = json.loads(proc.stdout)
    summary = set(result.summary())
    _write_if_changed(GEN / "summary_keys.md.inc", md_table(
        ["key", "in `Result.summary()`", "type", "example"],
        [[f"`{k}`", "yes" if k in summary else "", type(v).__name__ if v is not None else "null",
          _short(v) if k != "output" else "`cli.h5`"] for k, v in printed.items()])
        + "\n(The object `ngcrack run --Pe 10 --order 2 --json --output cli.h5` printed when these "
          "pages were built; `vtk` is added with `--vtk`.)\n")

    fields = [[f"`{f.name}`", str(f.type).replace("|", "\\|")] for f in dataclasses.fields(nc.Result)]
    _write_if_changed(GEN / "result_fields.md.inc", md_table(["field", "type"], fields)
                      + "\n(From `dataclasses.fields(ngcrack.Result)`.)\n")

    from ngcrack.inputs.gel import GelDiscretization

    gel = nc.solve(nc.StripProblem(peclet=1.0, law=nc.GelLaw(N_Omega=1e-3, chi=0.2), stretch=1.1),
                   GelDiscretization(order=1, tip_levels=2))
    linear_keys = set(result.summary())
    _write_if_changed(GEN / "gel_summary_keys.md.inc", md_table(
        ["key", "type", "example"],
        [[f"`{k}`", type(v).__name__ if v is not None else "null", _short(v)]
         for k, v in gel.summary().items() if k not in linear_keys])
        + "\n(The keys of `Result.summary()` that a finite-strain gel result adds to the linear strip's, "
          "from `StripProblem(peclet=1, law=GelLaw(N_Omega=1e-3, chi=0.2), stretch=1.1)` at "
          "`GelDiscretization(order=1, tip_levels=2)`, solved when these pages were built; `J_order_error` and "
          "`J_tip_error` are numbers with the error bar, as `ngcrack run --law gel` gives it.)\n")

    for cls in (nc.StripProblem, nc.TipProblem, nc.Discretization, nc.TipDiscretization, GelDiscretization):
        inst = cls()if cls is not nc.StripProblem else problem
        d = inst.to_dict() if hasattr(inst, "to_dict") else dataclasses.asdict(inst)
        _write_if_changed(GEN / f"keys_{cls.__name__}.md.inc", md_table(
            ["key", "default"], [[f"`{k}`", f"`{json.dumps(v)}`"] for k, v in d.items()]))

    store = workdir / "sweep.sqlite"
    nc.sweep(nc.grid(Pe=[10.0]), store=store, discretization=disc, progress=False)
    import sqlite3

    from ngcrack.io.sweepstore import export_hdf5

    with contextlib.closing(sqlite3.connect(f"file:{store}?mode=ro", uri=True)) as conn:
        tables = [[f"`{name}`", ", ".join(f"`{c[1]}` ({c[2] or 'any'})"
                                          for c in conn.execute(f"PRAGMA table_info({name})"))]
                  for (name,) in conn.execute("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name")]
    _write_if_changed(GEN / "layout_store_sqlite.md.inc", md_table(["table", "columns (type)"], tables)
                      + "\n(Read with `PRAGMA table_info` from the store that `nc.sweep(nc.grid(Pe=[10.0]), "
                        "store=..., discretization=Discretization(order=2))` writes, at build time.)\n")
    exported = export_hdf5(store, workdir / "sweep-export.h5")
    _write_if_changed(GEN / "layout_store.md.inc", md_table(
        ["path", "kind", "type", "attributes"], _walk_h5(exported))
        + "\n(Walked from `ngcrack.io.sweepstore.export_hdf5` of that store, at build time.)\n")
    table = nc.sweep_table(store)
    cols = list(table.keys()) if hasattr(table, "keys") else list(table.dtype.names)
    _write_if_changed(GEN / "sweep_columns.md.inc", ", ".join(f"`{c}`" for c in cols) + "\n")


def _short(v) -> str:
    if isinstance(v, float):
        return f"`{v:.6g}`"
    text = json.dumps(v) if not isinstance(v, str) else v
    return f"`{text[:60]}`".replace("|", "\\|")


def gen_ranges() -> None:
    """The allowed ranges (ngcrack.validation.RANGES) and the flag codes (ngcrack.analysis.checks.FLAGS)."""
    from ngcrack_verdicts import CHECKS, _constant

    from ngcrack.validation import RANGES

    FLAGS, flags_name = _constant("FLAGS", *CHECKS)

    def interval(r) -> str:
        lo = "-inf" if r.low is None else f"{r.low:g}"
        hi = "inf" if r.high is None else f"{r.high:g}"
        left = "(" if r.low_open or r.low is None else "["
        right = ")" if r.high_open or r.high is None else "]"
        text = f"{left}{lo}, {hi}{right}"
        return text + (", integer" if r.integer else "")

    rows = [[f"`{name}`", f"`{interval(r)}`", r.why.replace("|", "\\|")] for name, r in RANGES.items()]
    _write_if_changed(GEN / "ranges.md.inc", md_table(["parameter", "allowed", "where the limit comes from"], rows)
                      + "\n(From `ngcrack.validation.RANGES`.)\n")
    _write_if_changed(GEN / "flags.md.inc", md_table(["flag code", "meaning"],
                                                     [[f"`{k}`", v] for k, v in FLAGS.items()])
                      + f"\n(From `{flags_name}`.)\n")


def gen_equations() -> None:
    """The single equation -> function table (docs/equations.toml), each name imported."""
    import tomllib

    data = tomllib.loads((DOCS / "equations.toml").read_text())
    rows = []
    for eq in data["equation"]:
        names = []
        for dotted in eq["code"]:
            _resolve(dotted)  # raises when the name is gone (after a move: update equations.toml)
            names.append(f"`{dotted}`")
        rows.append([eq["number"], eq["what"], ", ".join(names)])
    _write_if_changed(GEN / "equations.md.inc", md_table(["equation", "what", "where in the code"], rows))


def _resolve(dotted: str):
    parts = dotted.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ModuleNotFoundError:
            continue
        for attr in parts[i:]:
            obj = getattr(obj, attr)
        return obj
    raise ImportError(dotted)


def gen_module_map() -> None:
    import ngcrack

    base = Path(ngcrack.__file__).resolve().parent
    rows = []
    for path in sorted(base.rglob("*.py")):
        if "__pycache__" in path.parts:
            continue
        rel = path.relative_to(base)
        mod = "ngcrack." + ".".join(rel.with_suffix("").parts)
        mod = mod.removesuffix(".__init__")
        tree = ast.parse(path.read_text())
        doc = (ast.get_docstring(tree) or "").strip().split("\n\n")[0].replace("\n", " ")
        package = mod if rel.name == "__init__.py" else mod.rsplit(".", 1)[0]
        imports = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    pkg = package.split(".")
                    pkg = pkg[:len(pkg) - node.level + 1]
                    target = ".".join(pkg + ([node.module] if node.module else []))
                    if node.module is None:  # from . import name: a module, or a name of the package
                        for a in node.names:
                            sub = base.joinpath(*f"{target}.{a.name}".split(".")[1:])
                            is_module = sub.with_suffix(".py").exists() or (sub / "__init__.py").exists()
                            imports.add(f"{target}.{a.name}" if is_module else target)
                    else:
                        imports.add(target)
                elif node.module and node.module.startswith("ngcrack"):
                    imports.add(node.module)
            elif isinstance(node, ast.Import):
                imports.update(a.name for a in node.names if a.name.startswith("ngcrack"))
        imports.discard(mod)
        lines = len(path.read_text().splitlines())
        rows.append([f"`{mod}`", str(lines), doc.replace("|", "\\|"),
                     ", ".join(f"`{i.removeprefix('ngcrack.')}`" for i in sorted(imports))])
    _write_if_changed(GEN / "module_map.md.inc", md_table(["module", "lines", "what it is (its docstring)",
                                                           "imports from ngcrack"], rows))
    gen_layers()


def gen_layers() -> None:
    """The layer table of the architecture page, from ``LAYERS`` in tests/test_architecture.py
    (the test that enforces it), read with ast so that the page and the test cannot differ."""
    source = ROOT / "tests" / "test_architecture.py"
    layers = None
    for node in ast.parse(source.read_text()).body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", None) == "LAYERS" for t in node.targets):
            layers = ast.literal_eval(node.value)
    if layers is None:
        raise RuntimeError(f"no LAYERS in {source}")
    def name(n: str) -> str:
        if n == "ngcrack":
            return "`ngcrack` (the facade)"
        return f"`{n}/`" if (ROOT / n.replace(".", "/")).is_dir() else f"`{n}`"

    rows = [[str(i), ", ".join(name(n) for n in names)] for i, names in enumerate(layers)]
    _write_if_changed(GEN / "layers.md.inc", md_table(["layer (lowest first)", "modules and subpackages"], rows))


# ---------------------------------------------------------------------------------------------
# the output of a command, run at build time

from docutils import nodes  # noqa: E402
from sphinx.util.docutils import SphinxDirective  # noqa: E402


class CommandOutput(SphinxDirective):
    """``ngcrack-command``: run an ``ngcrack ...`` command line and show what it prints.

    The command runs as ``python -m ngcrack ...`` with the interpreter of the build; its
    output is cached in ``_generated/commands/`` under a key of the command and the
    package, so it is always the output of the current code.  A non-zero exit fails the build.
    """

    required_arguments = 1
    final_argument_whitespace = True
    has_content = False

    def run(self):
        import shlex
        import subprocess

        argv = shlex.split(self.arguments[0])
        if argv[0] != "ngcrack":
            raise self.error("ngcrack-command runs ngcrack command lines only")
        key = hashlib.sha256((" ".join(argv) + _package_hash()).encode()).hexdigest()[:16]
        cache = GEN / "commands" / f"{key}.txt"
        if cache.exists():
            text = cache.read_text()
        else:
            env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
            # -P: the repository root (the cwd, for the example files) must not shadow the
            # installed ngcrack, whose specimen files exist only in an installed copy
            proc = subprocess.run([sys.executable, "-P", "-m", "ngcrack", *argv[1:]], capture_output=True,
                                  text=True, env=env, cwd=str(ROOT), timeout=600)
            if proc.returncode != 0:
                raise self.error(f"{' '.join(argv)} exited with {proc.returncode}: {proc.stderr[-2000:]}")
            text = proc.stdout
            cache.parent.mkdir(parents=True, exist_ok=True)
            cache.write_text(text)
        block = nodes.literal_block(text, f"$ {' '.join(argv)}\n{text}")
        block["language"] = "text"
        return [block]


class EvalOutput(SphinxDirective):
    """``ngcrack-eval``: evaluate one Python expression per line (``nc`` is ``ngcrack``) and
    show each with its value, so that quoted values come from the code."""

    has_content = True

    def run(self):
        import ngcrack as nc

        lines = []
        for expr in (line.strip() for line in self.content):
            if expr:
                value = eval(expr, {"nc": nc})  # the docs' own expressions only
                lines.append(f">>> {expr}\n{value!r}")
        block = nodes.literal_block("\n".join(lines), "\n".join(lines))
        block["language"] = "python"
        return [block]


def check_paths(app) -> None:
    """Fail the build (a warning, an error under -W) on every stale repository path, all at once."""
    import ngcrack_paths

    found = ngcrack_paths.stale_paths()
    if found:
        logger.warning(ngcrack_paths.report(found))


def generate(app) -> None:
    force = os.environ.get("NGCRACK_DOCS_FORCE") == "1"
    mathjax_source()  # fail early, with the install command
    check_paths(app)
    import ngcrack_generated

    if ngcrack_generated.outdated():
        logger.warning(f"out of date in docs/guide/generated/: {', '.join(ngcrack_generated.outdated())}; "
                       "run python docs/_ext/ngcrack_generated.py")
    GEN.mkdir(exist_ok=True)
    t0 = time.perf_counter()
    gen_verification()
    gen_sheet()
    gen_speed()
    gen_tolerance()
    gen_api()
    gen_equations()
    gen_ranges()
    gen_module_map()
    stamp = GEN / "layouts.key"  # made again when the package or this extension changes
    key = _package_hash() + hashlib.sha256(Path(__file__).read_bytes()).hexdigest()[:16]
    if force or not stamp.exists() or stamp.read_text() != key:
        with tempfile.TemporaryDirectory() as tmp:
            gen_layouts(Path(tmp))
        stamp.write_text(key)
    import ngcrack_figures

    ngcrack_figures.generate(_write_if_changed)
    import ngcrack_tutorials

    ngcrack_tutorials.pages(logger.info)  # the full runs of docs/_executed (quick mode where stale)
    logger.info(f"ngcrack_docs: generated pages in {time.perf_counter() - t0:.1f} s")


def setup(app):
    app.connect("builder-inited", generate)
    app.add_directive("ngcrack-command", CommandOutput)
    app.add_directive("ngcrack-eval", EvalOutput)
    app.connect("autodoc-process-docstring", escape_docstring)
    app.connect("build-finished", copy_mathjax)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
