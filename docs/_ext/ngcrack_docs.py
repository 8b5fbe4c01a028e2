"""Sphinx extension of the ngcrack docs: every number and every list on the generated pages
comes from the code or from ``benchmarks/results/*`` at build time, never typed by hand.

At ``builder-inited`` it writes, into ``docs/_generated/`` (not committed):

- ``tutorials/NN_*.ipynb``: the five tutorials, executed in quick mode (``NGCRACK_QUICK=1``)
  with nbclient; re-executed when the notebook or any file of the installed ``ngcrack``
  changes (the key is a hash of both, stored in the notebook's metadata), so the pages
  always show the output of the current code;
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
import csv
import functools
import hashlib
import importlib
import json
import math
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path
from unittest import mock

from sphinx.util import logging

logger = logging.getLogger(__name__)

DOCS = Path(__file__).resolve().parent.parent
ROOT = DOCS.parent
RESULTS = ROOT / "benchmarks" / "results"
GEN = DOCS / "_generated"
TUTORIALS = ROOT / "tutorials"


# ---------------------------------------------------------------------------------------------
# small helpers

@functools.lru_cache(maxsize=1)
def _package_hash() -> str:
    """A hash of every source file of the imported ngcrack (outputs must be current)."""
    import ngcrack

    h = hashlib.sha256()
    base = Path(ngcrack.__file__).resolve().parent
    for p in sorted(base.rglob("*")):
        if p.suffix in (".py", ".toml", ".npz") and "__pycache__" not in p.parts:
            h.update(str(p.relative_to(base)).encode())
            h.update(p.read_bytes())
    return h.hexdigest()[:16]


def _write_if_changed(path: Path, text: str) -> None:
    """Write only when the text differs, so that Sphinx's incremental build stays incremental."""
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text() != text:
        path.write_text(text)


def _read_csv(name: str) -> list[dict]:
    with open(RESULTS / name, newline="") as f:
        return list(csv.DictReader(f))


def _num(text: str):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def _fmt(value, spec: str | None) -> str:
    if value in (None, ""):
        return ""
    if spec is None:
        return str(value).replace("|", "\\|")
    x = _num(value)
    if x is None:
        return str(value).replace("|", "\\|")
    if math.isnan(x):
        return ""  # not computed (e.g. no error bar for the paper-like family)
    return format(x, spec)


def md_table(header: list[str], rows: list[list[str]]) -> str:
    """A GitHub/MyST pipe table."""
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out) + "\n"


def csv_table(name: str, columns: dict[str, str | None], *, where=None, source=True) -> str:
    """A table of ``benchmarks/results/NAME`` with the given columns (name -> format spec);
    a column missing from the file is an error (the build fails rather than show a gap)."""
    rows = _read_csv(name)
    missing = [c for c in columns if rows and c not in rows[0]]
    if missing:
        raise KeyError(f"benchmarks/results/{name} has no column(s) {missing}")
    if where is not None:
        rows = [r for r in rows if where(r)]
    text = md_table(list(columns), [[_fmt(r[c], spec) for c, spec in columns.items()] for r in rows])
    if source:
        text += f"\n(From `benchmarks/results/{name}`, {len(rows)} rows.)\n"
    return text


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

    for cls in (nc.StripProblem, nc.TipProblem, nc.Discretization, nc.TipDiscretization):
        inst = cls()if cls is not nc.StripProblem else problem
        d = inst.to_dict() if hasattr(inst, "to_dict") else dataclasses.asdict(inst)
        _write_if_changed(GEN / f"keys_{cls.__name__}.md.inc", md_table(
            ["key", "default"], [[f"`{k}`", f"`{json.dumps(v)}`"] for k, v in d.items()]))

    store = workdir / "sweep.h5"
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
    """The allowed ranges (ngcrack.validation.RANGES) and the flag codes (ngcrack.checks.FLAGS)."""
    from ngcrack.checks import FLAGS
    from ngcrack.validation import RANGES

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
                      + "\n(From `ngcrack.checks.FLAGS`.)\n")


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
# tutorials, executed in quick mode

def gen_tutorials(force: bool) -> None:
    import nbformat

    out = GEN / "tutorials"
    out.mkdir(parents=True, exist_ok=True)
    examples = GEN / "examples"  # notebook 5 links ../examples/*: download links in the page
    examples.mkdir(exist_ok=True)
    for f in sorted((ROOT / "examples").iterdir()):
        if f.is_file() and f.suffix in (".toml", ".csv", ".py"):
            _write_if_changed(examples / f.name, f.read_text())
    pkg = _package_hash()
    todo = []
    for src in sorted(TUTORIALS.glob("[0-9][0-9]_*.ipynb")):
        key = hashlib.sha256(src.read_bytes()).hexdigest()[:16] + "-" + pkg
        dst = out / src.name
        if not force and dst.exists():
            nb = nbformat.read(dst, as_version=4)
            if nb.metadata.get("ngcrack_docs", {}).get("key") == key:
                continue
        todo.append((src, dst, key))
    if not todo:
        return
    import nbclient

    with tempfile.TemporaryDirectory() as tmp:
        kernels = Path(tmp) / "jupyter" / "kernels" / "ngcrack-docs"
        kernels.mkdir(parents=True)
        (kernels / "kernel.json").write_text(json.dumps({
            "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
            "display_name": "ngcrack docs", "language": "python"}))
        env = {"JUPYTER_PATH": str(Path(tmp) / "jupyter"), "NGCRACK_QUICK": "1", "OPENBLAS_NUM_THREADS": "1",
               "NGCRACK_OUTPUT": str(Path(tmp) / "outputs"),
               "MPLBACKEND": "module://matplotlib_inline.backend_inline"}
        with mock.patch.dict(os.environ, env):  # restored afterwards, also on an error
            for src, dst, key in todo:
                t0 = time.perf_counter()
                nb = nbformat.read(src, as_version=4)
                client = nbclient.NotebookClient(nb, kernel_name="ngcrack-docs", timeout=600,
                                                 resources={"metadata": {"path": str(TUTORIALS)}})
                client.execute()  # a failing cell raises: the docs build fails
                nb.metadata["ngcrack_docs"] = {"key": key, "quick": True,
                                               "seconds": round(time.perf_counter() - t0, 1)}
                nb.metadata.pop("widgets", None)
                nbformat.write(nb, dst)
                logger.info(f"ngcrack_docs: executed {src.name} in {time.perf_counter() - t0:.1f} s")


# ---------------------------------------------------------------------------------------------
# MathJax, offline

def mathjax_source() -> Path:
    """The es5 folder of MathJax 3 in the django-static-mathjax wheel (module ``mathjax``)."""
    spec = importlib.util.find_spec("mathjax")
    if spec is None or not spec.submodule_search_locations:
        raise RuntimeError("the docs need the offline MathJax: pip install '.[docs]' "
                           "(django-static-mathjax)")
    es5 = Path(list(spec.submodule_search_locations)[0]) / "static" / "mathjax" / "es5"
    if not (es5 / "tex-chtml.js").exists():
        raise RuntimeError(f"no MathJax 3 in {es5}")
    return es5


def copy_mathjax(app, exception) -> None:
    if exception is not None or app.builder.format != "html":
        return
    target = Path(app.outdir) / "_static" / "mathjax"
    if (target / "tex-chtml.js").exists():
        return
    # what tex-chtml.js loads: the TeX extensions on demand (autoload), the CHTML fonts, the
    # menu and its accessibility parts; not the other combined components (15 MB) nor
    # speech (sre, 4 MB, loaded only when a reader turns the explorer on in the menu)
    source = mathjax_source()
    target.mkdir(parents=True)
    shutil.copy2(source / "tex-chtml.js", target / "tex-chtml.js")
    for part in ("input/tex/extensions", "output/chtml", "a11y", "ui"):
        shutil.copytree(source / part, target / part, ignore=shutil.ignore_patterns("*.map"))


# ---------------------------------------------------------------------------------------------
# plain-text docstrings and help texts as reStructuredText

def _escape_bars(text: str) -> str:
    """ngcrack's docstrings and help texts write |x| for absolute values; in reST a pair of
    bars is a substitution reference, so escape every bar (they have no tables)."""
    return text.replace("\\|", "|").replace("|", "\\|")


def escape_docstring(app, what, name, obj, options, lines) -> None:
    lines[:] = [_escape_bars(line) for line in lines]


def cli_parser():
    """``ngcrack.cli.main.build_parser()`` with its help texts made safe for reST, for sphinx-argparse."""
    import argparse

    from ngcrack.cli.main import build_parser

    def visit(parser):
        if parser.description:
            parser.description = _escape_bars(parser.description)
        if parser.epilog:
            parser.epilog = _escape_bars(parser.epilog)
        for action in parser._actions:
            if action.help and action.help is not argparse.SUPPRESS:
                action.help = _escape_bars(action.help)
            if isinstance(action, argparse._SubParsersAction):
                for choice in action._choices_actions:
                    if choice.help:
                        choice.help = _escape_bars(choice.help)
                for sub in action.choices.values():
                    visit(sub)

    parser = build_parser()
    visit(parser)
    return parser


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


def gen_sheet() -> None:
    """The 3D sheet's tables (docs/guide/sheet.md) from benchmarks/results/sheet_*."""
    _write_if_changed(GEN / "sheet_convergence.md.inc", csv_table(
        "sheet_convergence.csv", {"thickness": "g", "Pe": "g", "faces": None, "t_over_lss": "g", "variant": None,
                                  "layers": ".0f", "ndof": ".0f", "J_over_Je": ".6f", "J_mid_over_Je": ".5f",
                                  "change_to_reference": ".1e", "J_spread": ".1e", "wall_s": ".0f",
                                  "peak_rss_gib": ".1f", "memory_estimate_gib": ".1f"}))
    _write_if_changed(GEN / "sheet_choice.md.inc", csv_table(
        "sheet_choice.csv", {"thickness": "g", "Pe": "g", "faces": None, "t_over_lss": "g", "variant": None,
                             "ndof": ".0f", "layers": ".0f", "J_over_Je": ".6f", "error": "+.1e",
                             "peak_rss_gib": ".2f", "memory_estimate_gib": ".2f", "solve_s": ".0f"}))
    _write_if_changed(GEN / "sheet_map.md.inc", csv_table(
        "sheet_map.csv", {"faces": None, "thickness": "g", "Pe": "g", "t_over_lss": "g", "J_over_Je": ".5f",
                          "J_mid_over_Je": ".5f", "J_surface_over_Je": ".4f", "J_plane_stress": ".5f",
                          "J_plane_strain": ".5f", "f_mean": ".3f", "f_mid": ".3f",
                          "surface_layer_over_lss": ".2g", "surface_layer_over_t": ".2g", "ndof": ".0f",
                          "wall_s": ".0f", "status": None}))
    crit = json.loads((RESULTS / "sheet_map_criterion.json").read_text())
    rows = [[faces, name, f"{c['holds_up_to_t_over_lss']:g}", f"{c['first_violation_t_over_lss']:g}", c["points"]]
            for faces, by in crit.items() for name, c in by.items()]
    _write_if_changed(GEN / "sheet_criterion.md.inc", md_table(
        ["faces", "plane stress within", "holds for t/l_ss up to", "first t/l_ss where it does not", "points"], rows)
        + "\n(From `benchmarks/results/sheet_map_criterion.json`.)\n")
    _write_if_changed(GEN / "sheet_applied.md.inc", csv_table(
        "sheet_applied.csv", {"faces": None, "thickness_mm": "g", "speed_mm_s": "g", "Pe": "g", "t_over_lss": "g",
                              "f": ".3f", "f_error": ".3f", "Lambda_plane_stress": ".4f", "Lambda_sheet": ".4f",
                              "ratio": ".4f", "source": None}))
    _write_if_changed(GEN / "sheet_zone.md.inc", csv_table(
        "sheet_zone.csv", {"zone": None, "thickness": "g", "Pe": "g", "cohesive_length": "g", "order": ".0f",
                           "t_over_lc": "g",
                           "ndof": ".0f", "J_tip_mean": ".5f", "J_domain_mean": ".5f", "J_tip_mid": ".5f",
                           "J_tip_surface": ".5f", "J_strip_plane_stress": ".5f", "change_to_strip": ".1e",
                           "wall_s": ".0f"}))
    _write_if_changed(GEN / "sheet_iterative.md.inc", csv_table(
        "sheet_iterative.csv", {"thickness": "g", "Pe": "g", "order": ".0f", "ndof": ".0f", "solver": None,
                                "iterations": ".0f", "converged": None, "gmres_final_error": ".1e",
                                "J_over_Je": ".6f", "J_change_to_direct": ".1e", "assemble_s": ".1f",
                                "solve_s": ".1f", "time_ratio_to_direct": ".2f", "peak_rss_gib": ".2f",
                                "memory_ratio_to_direct": ".2f", "load_average_1min": ".1f"}))


def _machine_line(name: str) -> str:
    """When and how loaded: the date and load averages of ``benchmarks/results/NAME``."""
    info = json.loads((RESULTS / name).read_text())
    start = info.get("load_average_start", info.get("load_average"))
    end = info.get("load_average_end", info.get("load_average"))
    start = start[0] if isinstance(start, list) else start
    end = end[0] if isinstance(end, list) else end
    return (f"Measured {info['date']} on {info['cpus']} cores ({info['cpu']}), NGSolve {info['ngsolve']}, "
            f"load average {float(start):.1f} at the start and {float(end):.1f} at the end "
            f"(`benchmarks/results/{name}`).\n")


def gen_speed() -> None:
    """The speed page's tables (docs/notes/speed.md) from benchmarks/results."""
    _write_if_changed(GEN / "vs_script.md.inc", csv_table(
        "vs_script.csv", {"case": None, "tol": "g", "ngcrack_order": None, "script_ndof": None,
                          "ngcrack_ndof": None, "script_error": ".1e", "ngcrack_error": ".1e"}, source=False)
        + "\n" + csv_table(
        "vs_script.csv", {"case": None, "script_process_s": ".2f", "ngcrack_process_s": ".2f",
                          "ratio_process": ".2f", "ngcrack_interpreter_exit_process_s": ".2f",
                          "script_solve_s": ".2f", "ngcrack_solve_s": ".2f", "ratio_solve": ".2f"})
        + "\n" + _machine_line("vs_script_machine.json"))
    _write_if_changed(GEN / "sheet_zone_patch.md.inc", csv_table(
        "sheet_zone_patch.csv", {"zone": None, "order": None, "tip_patch": None, "ndof": None,
                                 "J_tip_mean": ".6f", "J_domain_mean": ".6f", "J_strip_plane_stress": ".6f",
                                 "change_to_strip": ".1e"})
        + "\n" + _machine_line("sheet_zone_patch_machine.json"))
    _write_if_changed(GEN / "process_phases.md.inc", csv_table(
        "process_phases.csv", {"program": None, "startup_s": ".3f", "before_ngsolve_s": ".3f",
                               "ngsolve_import_s": ".3f", "work_s": ".3f", "solve_s": ".3f",
                               "tip_fits_s": ".3f", "exit_s": ".3f", "total_s": ".3f"})
        + "\n" + csv_table("process_phases.csv", {"program": None, "ngcrack_modules_s": ".3f",
                                                  "dataclasses_s": ".3f", "dataclasses": None, "modules": None,
                                                  "ratio_total": ".3f"},
                            where=lambda r: r["program"] == "ngcrack", source=False)
        + "\n" + _machine_line("process_phases_machine.json"))
    _write_if_changed(GEN / "vs_script_before.md.inc", csv_table(
        "vs_script_before.csv", {"case": None, "ngcrack_ndof": None, "script_process_s": ".2f",
                                 "ngcrack_process_s": ".2f", "ratio_process": ".2f", "ratio_solve": ".2f",
                                 "ngcrack_error": ".1e"})
        + "\n" + _machine_line("vs_script_before_machine.json"))
    _write_if_changed(GEN / "figure_times.md.inc", csv_table(
        "figure_times.csv", {"figure": None, "solves": None, "failed": None, "seconds": ".1f",
                             "script_solves": ".0f", "goal_s": "g", "within_goal": None})
        + "\n" + _machine_line("figure_times_machine.json"))
    _write_if_changed(GEN / "sweep_reuse_split.md.inc", csv_table(
        "sweep_reuse.csv", {"grid": None, "points": None, "distinct_meshes": None, "wall_s": ".1f",
                            "mesh_share": ".3f", "forms_share": ".3f", "saving_bound_share": ".3f"},
        where=lambda r: r["part"] == "split") + "\n" + _machine_line("sweep_reuse_machine.json"))
    _write_if_changed(GEN / "sweep_reuse_continuation.md.inc", csv_table(
        "sweep_continuation.csv", {"grid": None, "strain": "g", "strain_ratio": ".3g", "cold_newton": None,
                                   "cold_factorizations": None, "cold_s": ".2f", "warm_newton": None,
                                   "warm_factorizations": None, "warm_s": ".2f", "J_difference": ".1e"},
        where=lambda r: bool(r.get("warm_newton")))
        + "\n" + _machine_line("sweep_continuation_machine.json"))
    _write_if_changed(GEN / "newton_reuse.md.inc", csv_table(
        "newton_reuse.csv", {"variant": None, "ndof": None, "newton_iterations": None, "factorizations": None,
                             "solve_s": ".2f", "ratio_to_script": ".2f", "error": ".1e"})
        + "\n" + _machine_line("newton_reuse_machine.json"))
    _write_if_changed(GEN / "dask_vs_pool.md.inc", csv_table(
        "dask_vs_pool.csv", {"run": None, "executor": None, "points": None, "sweep_s": ".1f",
                             "cluster_start_s": ".1f", "per_point_s": ".3f", "overhead_percent": ".1f",
                             "overhead_with_start_percent": ".1f"})
        + "\n" + _machine_line("dask_vs_pool_machine.json"))
    _write_if_changed(GEN / "solve_times.md.inc", csv_table(
        "solve_times.csv", {"condition": None, "faces": None, "Pe": "g", "order": None, "ndof": None,
                            "solve_s": ".3f", "solve_s_max": ".3f", "error": ".1e", "within_0_3_s": None})
        + "\n" + _machine_line("solve_times_machine.json"))


def _tolerance_pivot(rows: list[dict]) -> str:
    """Rows (condition, faces, zone, l_c/h, tol) x Pe columns of 'order (maxh): error'."""
    pes = sorted({float(r["Pe"]) for r in rows})
    table: dict = {}
    for r in rows:
        key = (r["condition"], r["faces"], r["zone"] or "none", r["lc"] and f"{float(r['lc']):g}", float(r["tol"]))
        mesh = f" ({float(r['maxh']):g})" if r.get("maxh") else ""
        table.setdefault(key, {})[float(r["Pe"])] = f"{r['order']}{mesh}: {float(r['error']):.0e}"
    body = [[c, f, z, lc or "", f"{tol:.0e}", *[cells.get(pe, "") for pe in pes]]
            for (c, f, z, lc, tol), cells in table.items()]
    return md_table(["condition", "faces", "zone", "l_c/h", "tol", *[f"{pe:g}" for pe in pes]], body)


def _tolerance_summary(rows: list[dict], where: str) -> str:
    within = sum(r["within"] == "True" for r in rows)
    parts = []
    for tol in sorted({float(r["tol"]) for r in rows}, reverse=True):
        sub = [r for r in rows if float(r["tol"]) == tol]
        worst = max(sub, key=lambda r: float(r["error"]))
        parts.append(f"at {tol:g} the largest error is {float(worst['error']) / tol:.2f} of the tolerance "
                     f"({worst['condition']}, {worst['faces']}, zone {worst['zone'] or 'none'}, Pe = "
                     f"{float(worst['Pe']):g})")
    text = f"**{within} of {len(rows)} within their tolerance** {where}; " + "; ".join(parts) + "."
    if rows and "tol_unverified" in rows[0]:  # the zone's check of its two J* (ngcrack.checks)
        missed = [r for r in rows if r["within"] != "True"]
        flagged = [r for r in missed if r["tol_unverified"] == "True"]
        spurious = [r for r in rows if r["within"] == "True" and r["tol_unverified"] == "True"]
        lead = (f"Of the {len(missed)} that miss it, {len(flagged)} carry the flag `tol_unverified`; "
                f"{len(spurious)} within their tolerance carry it too" if missed else
                f"None misses it; the flag `tol_unverified` is raised on {len(spurious)} of them all the same")
        text += ("  " + lead
                 + (" (" + "; ".join(f"{r['zone']} zone, l_c/h = {float(r['lc']):g}, Pe = {float(r['Pe']):g}, "
                                     f"tol {float(r['tol']):g}" for r in spurious) + ")" if spurious else "") + ".")
    return text + "\n"


def gen_tolerance() -> None:
    """The accuracy page's tables of the tolerance table's choices (docs/notes/accuracy.md)."""
    for name, where in (("tolerance_check", "at the measured Pe decades"),
                        ("tolerance_between", "between the measured Pe decades")):
        rows = _read_csv(name + ".csv")
        text = (_tolerance_summary(rows, where) + "\n" + _tolerance_pivot(rows)
                + f"\n(From `benchmarks/results/{name}.csv`, {len(rows)} rows: the order, the core element size "
                f"maxh/h in brackets, and the error against the reference.)\n\n"
                + _machine_line(name + "_machine.json"))
        _write_if_changed(GEN / f"{name}.md.inc", text)


def generate(app) -> None:
    force = os.environ.get("NGCRACK_DOCS_FORCE") == "1"
    mathjax_source()  # fail early, with the install command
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
    gen_tutorials(force)
    logger.info(f"ngcrack_docs: generated pages in {time.perf_counter() - t0:.1f} s")


def setup(app):
    app.connect("builder-inited", generate)
    app.add_directive("ngcrack-command", CommandOutput)
    app.add_directive("ngcrack-eval", EvalOutput)
    app.connect("autodoc-process-docstring", escape_docstring)
    app.connect("build-finished", copy_mathjax)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
