"""The tutorials as the docs show them: executed in full (not quick mode) once by
``docs/execute_tutorials.py`` into ``docs/_executed/`` (committed, with outputs), and copied by
the docs build into ``docs/_generated/full/tutorials/`` for myst-nb to render as they are.

A page is the tutorial's source with the outputs of its cached run, cell by cell: the text
cells come from ``tutorials/`` (an edit of the text shows at once), the outputs from the cache,
which is current while its code cells are those of the source (``code_key``).  When a code
cell changes, the cache is stale: the build then executes that tutorial in quick mode instead
and says so at the top of its page, and ``tests/test_docs_generated.py`` fails until the cache
is made again.  (The cache does not follow changes of the package; make it again when a
change of ngcrack changes what the tutorials print.)
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import tempfile
import time
from pathlib import Path
from unittest import mock

from ngcrack_tables import _package_hash

DOCS = Path(__file__).resolve().parent.parent
ROOT = DOCS.parent
TUTORIALS = ROOT / "tutorials"
EXECUTED = DOCS / "_executed"
PAGES = DOCS / "_generated" / "full"
GEN = DOCS / "_generated"
GEN_QUICK = GEN / "quick"  # quick runs of tutorials whose cache is stale

# what a reader of the pages does not need: NGSolve's webgui needs a live Jupyter (a cell that
# mentions anywidget prints why it is skipped outside one)
HIDDEN_OUTPUT_MARK = "anywidget"


def code_key(nb) -> str:
    """A hash of the notebook's code cells (their source texts, in order): what its outputs depend on."""
    h = hashlib.sha256()
    for cell in nb["cells"]:
        if cell["cell_type"] == "code":
            source = cell["source"] if isinstance(cell["source"], str) else "".join(cell["source"])
            h.update(source.encode() + b"\0")
    return h.hexdigest()[:16]


def sources() -> list[Path]:
    return sorted(TUTORIALS.glob("[0-9][0-9]_*.ipynb"))


def stale() -> list[str]:
    """The tutorials whose cached full run is missing or older than their source."""
    out = []
    for src in sources():
        cached = EXECUTED / src.name
        if not cached.exists():
            out.append(src.name)
            continue
        if code_key(json.loads(cached.read_text())) != code_key(json.loads(src.read_text())):
            out.append(src.name)
    return out


def tidy(nb) -> None:
    """Hide the webgui cell's output (it needs a live Jupyter) and drop widget state."""
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        if HIDDEN_OUTPUT_MARK in cell.source:
            tags = cell.metadata.setdefault("tags", [])
            if "remove-output" not in tags:
                tags.append("remove-output")
            cell.outputs = []
    nb.metadata.pop("widgets", None)


def kernel_env(tmp: Path) -> dict:
    """A kernel spec for this interpreter in TMP (JUPYTER_PATH), so the notebooks run with it."""
    kernels = tmp / "jupyter" / "kernels" / "ngcrack-docs"
    kernels.mkdir(parents=True)
    (kernels / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "ngcrack docs", "language": "python"}))
    return {"JUPYTER_PATH": str(tmp / "jupyter"), "OPENBLAS_NUM_THREADS": "1",
            "MPLBACKEND": "module://matplotlib_inline.backend_inline"}


def execute(src: Path, dst: Path, *, quick: bool, log=print) -> None:
    """Execute the tutorial SRC in a scratch copy of tutorials/ (its files go to outputs/ there,
    so the printed paths are the ones a reader gets) and write it with outputs to DST."""
    import shutil

    import nbclient
    import nbformat

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        work = tmp / "tutorials"
        work.mkdir()
        shutil.copytree(ROOT / "examples", tmp / "examples")
        env = kernel_env(tmp)
        env["NGCRACK_QUICK"] = "1" if quick else "0"
        with mock.patch.dict(os.environ, env):
            os.environ.pop("NGCRACK_OUTPUT", None)
            t0 = time.perf_counter()
            nb = nbformat.read(src, as_version=4)
            client = nbclient.NotebookClient(nb, kernel_name="ngcrack-docs", timeout=7200,
                                             resources={"metadata": {"path": str(work)}})
            client.execute()  # a failing cell raises
            import ngcrack

            nb.metadata["ngcrack_docs"] = {"quick": quick, "ngcrack": ngcrack.__version__,
                                           "seconds": round(time.perf_counter() - t0, 1)}
            tidy(nb)
            dst.parent.mkdir(parents=True, exist_ok=True)
            nbformat.write(nb, dst)
            log(f"executed {src.name} ({'quick' if quick else 'full'}) in {time.perf_counter() - t0:.0f} s")


QUICK_NOTE = ("```{note}\nThis page shows a **quick-mode** run (`NGCRACK_QUICK=1`: smaller sweeps and "
              "orders), made at build time because the full run cached in `docs/_executed/` is older "
              "than this notebook; the plots and numbers are coarser than the text describes.  "
              "`python docs/execute_tutorials.py` makes the cache again.\n```\n")


def pages(log) -> None:
    """Copy each cached full run into _generated/full/tutorials/, or, when its cache is stale,
    execute the tutorial in quick mode there, with a note at the top of its page."""
    import nbformat

    out = PAGES / "tutorials"
    out.mkdir(parents=True, exist_ok=True)
    examples = PAGES / "examples"  # notebook 5 links ../examples/*: download links in the page
    examples.mkdir(exist_ok=True)
    for f in sorted((ROOT / "examples").iterdir()):
        if f.is_file() and f.suffix in (".toml", ".csv", ".py"):
            _write_if_changed(examples / f.name, f.read_text())
    old = set(stale())
    for src in sources():
        dst = out / src.name
        nb = nbformat.read(src, as_version=4)
        if src.name in old:
            quick = GEN_QUICK / src.name  # executed once per change of its code
            if not quick.exists() or code_key(nbformat.read(quick, as_version=4)) != code_key(nb):
                log(f"ngcrack_docs: the full run of {src.name} in docs/_executed is stale; "
                    "executing it in quick mode")
                execute(src, quick, quick=True, log=log)
            ran = nbformat.read(quick, as_version=4)
        else:
            ran = nbformat.read(EXECUTED / src.name, as_version=4)
        merge(nb, ran)
        if src.name in old:
            nb.cells.insert(1, nbformat.v4.new_markdown_cell(QUICK_NOTE))
        _write_if_changed(dst, nbformat.writes(nb) + "\n")


def merge(nb, ran) -> None:
    """Give NB's code cells the outputs of RAN's (the same code, in order), NB's text stays."""
    code = [c for c in nb.cells if c.cell_type == "code"]
    done = [c for c in ran.cells if c.cell_type == "code"]
    if len(code) != len(done):
        raise RuntimeError("the executed notebook has other code cells than its source")
    for cell, run in zip(code, done):
        cell.outputs, cell.execution_count = run.outputs, run.execution_count
        cell.metadata = run.metadata
    nb.metadata["ngcrack_docs"] = ran.metadata.get("ngcrack_docs", {})
    nb.metadata.setdefault("kernelspec", ran.metadata.get("kernelspec"))
    tidy(nb)


def _write_if_changed(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text() != text:
        path.write_text(text)


# tutorials, executed in quick mode (for tests/test_tutorials.py, through tests/conftest.py)

def gen_tutorials(force: bool, log=print) -> None:
    """Execute every tutorial in quick mode into docs/_generated/tutorials/ (for the test suite:
    tests/conftest.py, executed_tutorials), each again only when it or the package changed."""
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
                log(f"ngcrack_docs: executed {src.name} in {time.perf_counter() - t0:.1f} s")


