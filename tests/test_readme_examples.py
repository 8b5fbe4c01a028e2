"""The README's and the getting-started page's code runs as written (issue 33: the README's
``nc.sweep_table(nc.sweep(...))`` raised TypeError): every ```python block is executed in a
temporary folder, as a script (``__name__ == "__main__"``); every ``ngcrack`` command line of
their ```bash blocks is run there too.  pip, jupyter, sphinx and pytest lines are installs and
builds, not examples, and are left to CI.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.integration

ROOT = Path(__file__).resolve().parent.parent
PAGES = ("README.md", "docs/getting-started.md")
NOT_EXAMPLES = ("pip", "jupyter", "sphinx-build", "python")  # installs, builds and the suite itself


def blocks(page: str, language: str) -> list[str]:
    text = (ROOT / page).read_text()
    return re.findall(rf"^```{language}\n(.*?)^```", text, flags=re.MULTILINE | re.DOTALL)


def commands(page: str) -> list[list[str]]:
    """The ngcrack command lines of the bash blocks of ``page``, without the environment
    assignments and comments."""
    out = []
    for block in blocks(page, "bash"):
        for line in block.splitlines():
            words = [w for w in shlex.split(line, comments=True) if not re.match(r"^[A-Z_]+=", w)]
            if not words or words[0] in NOT_EXAMPLES:
                continue
            assert words[0] == "ngcrack", f"{page}: a command this test does not know: {line}"
            out.append(words[1:])
    return out


def test_the_pages_have_examples():
    """The extraction finds what the pages show (a test that ran nothing would pass)."""
    assert all(blocks(page, "python") for page in PAGES)
    assert [c[0] for c in commands("README.md")] == ["run", "run", "run"]


@pytest.mark.parametrize("page", PAGES)
def test_python_blocks_run_as_written(page, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for number, code in enumerate(blocks(page, "python"), 1):
        namespace = {"__name__": "__main__"}
        try:
            exec(compile(code, f"{page}, python block {number}", "exec"), namespace)
        except Exception as exc:
            raise AssertionError(f"{page}, python block {number} fails: {type(exc).__name__}: {exc}\n{code}") \
                from exc
    if page == "README.md":  # the sweep's table came back, along Pe
        table = namespace["table"]
        for faces in ("immersed", "not-immersed"):
            pe = table["Pe"][table["faces"] == faces]
            assert pe.tolist() == sorted(pe) and len(pe) == 5


@pytest.mark.parametrize("page", PAGES)
def test_ngcrack_commands_run_as_written(page, tmp_path):
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    for args in commands(page):
        proc = subprocess.run([sys.executable, "-m", "ngcrack", *args], cwd=tmp_path, env=env,
                              capture_output=True, text=True, timeout=300)
        assert proc.returncode == 0, (page, args, proc.stderr)
        assert "J*/J_e" in proc.stdout
