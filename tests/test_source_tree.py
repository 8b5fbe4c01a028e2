"""The source tree is importable: from the repository root the folder ``ngcrack/`` shadows any
installed copy and has no ``ngcrack.specimens``, and still loads the specimens (from ``geometry/``)."""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.integration

ROOT = Path(__file__).resolve().parent.parent

# an editable install's finder maps ngcrack.specimens to geometry/; without it (as with a
# non-editable install, whose copy the root's ngcrack/ shadows) the package has no specimens
CODE = """
import sys
sys.meta_path[:] = [f for f in sys.meta_path if "__editable__" not in (getattr(f, "__module__", "") or "")]
import importlib.util, pathlib
import ngcrack
from ngcrack.fem.mesh import load_specimen, specimen_files
try:
    found = importlib.util.find_spec("ngcrack.specimens") is not None
except ModuleNotFoundError:
    found = False
print(pathlib.Path(ngcrack.__file__).resolve().parent)
print(found)
print(pathlib.Path(str(specimen_files())).resolve())
print(sorted(load_specimen("strip")))
"""


def test_the_source_tree_loads_a_specimen():
    if not (ROOT / "geometry" / "strip.toml").is_file():
        pytest.skip("not run from a source tree")
    env = {**os.environ, "PYTHONPATH": str(ROOT), "OPENBLAS_NUM_THREADS": "1"}
    out = subprocess.run([sys.executable, "-c", CODE], capture_output=True, text=True, cwd=ROOT, env=env)
    assert out.returncode == 0, out.stderr
    package, found, files, keys = out.stdout.splitlines()
    assert Path(package) == ROOT / "ngcrack"  # the root's folder, shadowing any installed copy
    assert found == "False"  # ... which has no ngcrack.specimens
    assert Path(files) == ROOT / "geometry"
    assert len(ast.literal_eval(keys)) > 0
