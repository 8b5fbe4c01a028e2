"""The tutorials (tutorials/*.ipynb): committed without outputs, and every notebook runs
from the first cell to the last without an error in quick mode (NGCRACK_QUICK=1).

Each notebook ends its run with ``assert`` checks of its results against closed forms or
stored converged values, so a notebook that runs is also a notebook whose numbers hold.
The kernel is the interpreter running the tests (a kernel spec written to a temporary
JUPYTER_PATH), so the notebooks import the same ngcrack as the rest of the suite.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import ipykernel  # noqa: F401  -- the kernel; all three come with the test extra
import nbclient
import nbformat
import pytest

pytestmark = pytest.mark.integration

TUTORIALS = Path(__file__).resolve().parent.parent / "tutorials"
NOTEBOOKS = sorted(TUTORIALS.glob("[0-9][0-9]_*.ipynb"))
KERNEL = "ngcrack-tests"
TIMEOUT = 600  # seconds per cell; quick mode needs a few


def test_the_five_tutorials_exist():
    names = [p.name for p in NOTEBOOKS]
    assert len(names) >= 5, names
    assert [n[:2] for n in names] == [f"{i:02d}" for i in range(1, len(names) + 1)], names


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_is_committed_clean(path):
    """No outputs, no execution counts, no widget state: a clean diff and no stale results."""
    nb = nbformat.read(path, as_version=4)
    nbformat.validate(nb)
    for i, cell in enumerate(nb.cells):
        if cell.cell_type == "code":
            assert cell.outputs == [], f"{path.name} cell {i} has outputs"
            assert cell.execution_count is None, f"{path.name} cell {i} has an execution count"
    assert "widgets" not in nb.metadata, f"{path.name} carries widget state"
    first_code = next(c for c in nb.cells if c.cell_type == "code")
    assert "NGCRACK_QUICK" in first_code.source, "the first code cell must read NGCRACK_QUICK"
    assert nb.cells[0].cell_type == "markdown" and "What it shows" in nb.cells[0].source
    checks = [c for c in nb.cells if c.cell_type == "code" and "assert " in c.source]
    assert checks, f"{path.name} has no check of its results"


@pytest.fixture(scope="module")
def kernel_path(tmp_path_factory):
    """A kernel spec for this interpreter, found first through JUPYTER_PATH."""
    root = tmp_path_factory.mktemp("jupyter")
    spec = root / "kernels" / KERNEL
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "ngcrack tests", "language": "python"}))
    return root


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_runs_in_quick_mode(path, kernel_path, tmp_path, monkeypatch, executed_tutorials):
    """Run in this session: by the docs extension's executor for the whole run when the docs
    extra is there (conftest ``executed_tutorials``, the same settings as below: quick mode,
    one BLAS thread, outputs to a temporary folder, the inline backend, this interpreter's
    kernel), which the docs build of tests/test_docs.py then shows; here otherwise."""
    t0 = time.perf_counter()
    if path.name in executed_tutorials:
        nb = nbformat.read(executed_tutorials[path.name], as_version=4)
    else:
        monkeypatch.setenv("JUPYTER_PATH", str(kernel_path))
        monkeypatch.setenv("NGCRACK_QUICK", "1")
        monkeypatch.setenv("OPENBLAS_NUM_THREADS", "1")
        monkeypatch.setenv("NGCRACK_OUTPUT", str(tmp_path))  # the notebooks write here, not into tutorials/
        monkeypatch.setenv("MPLBACKEND", "module://matplotlib_inline.backend_inline")
        nb = nbformat.read(path, as_version=4)
        client = nbclient.NotebookClient(nb, kernel_name=KERNEL, timeout=TIMEOUT,
                                         resources={"metadata": {"path": str(TUTORIALS)}})
        try:
            client.execute()
        except nbclient.exceptions.CellExecutionError as exc:  # names the cell and the traceback
            pytest.fail(f"{path.name}: {exc}", pytrace=False)
    elapsed = time.perf_counter() - t0
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs if o.output_type == "error"]
    assert not errors, errors
    images = sum(1 for c in nb.cells if c.cell_type == "code" for o in c.outputs
                 if o.output_type == "display_data" and "image/png" in o.get("data", {}))
    assert images >= 1, f"{path.name} drew no picture"
    print(f"{path.name}: {elapsed:.1f} s, {images} pictures")


def test_readme_figure_script_leaves_the_tracked_picture_alone(tmp_path):
    """``make_readme_figure.py`` writes by default outside the tracked files (an ignored
    folder), and to a named ``--output``; the README's own picture changes only when named."""
    import importlib.util
    import subprocess

    spec = importlib.util.spec_from_file_location("make_readme_figure",
                                                  TUTORIALS / "make_readme_figure.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    assert script.DEFAULT != script.README_FIGURE
    rel = script.DEFAULT.relative_to(TUTORIALS.parent)
    ignored = subprocess.run(["git", "check-ignore", "-q", str(rel)], cwd=TUTORIALS.parent)
    if ignored.returncode == 128:
        pytest.skip("not in a git work tree")
    assert ignored.returncode == 0, f"{rel} is not ignored by git"
    before = script.README_FIGURE.read_bytes()
    out = tmp_path / "fig.png"
    assert script.main(["--output", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 10_000
    assert script.README_FIGURE.read_bytes() == before
    assert script.main(["--output", str(tmp_path / "missing" / "fig.png")]) == 2
