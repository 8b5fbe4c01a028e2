"""Plotting never switches the user's matplotlib backend (a notebook's inline backend must
survive ``ngcrack`` drawing a convergence plot, a toughness plot or a figure)."""

from __future__ import annotations

import re
from pathlib import Path

import matplotlib
import pytest

import ngcrack
from ngcrack.cli.main import main

PACKAGE = Path(ngcrack.__file__).resolve().parent


@pytest.mark.unit
def test_no_module_of_the_package_calls_matplotlib_use():
    offenders = [str(p.relative_to(PACKAGE)) for p in PACKAGE.rglob("*.py")
                 if re.search(r"matplotlib\s*\.\s*use\s*\(", p.read_text())]
    assert offenders == []


@pytest.mark.integration
def test_a_convergence_plot_keeps_the_backend(tmp_path):
    before = matplotlib.get_backend()
    matplotlib.use("svg")
    try:
        assert main(["convergence", "--Pe", "1", "--orders", "1:2", "--plot", str(tmp_path / "c.png"),
                     "--quiet"]) == 0
        assert matplotlib.get_backend() == "svg"
        assert (tmp_path / "c.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    finally:
        matplotlib.use(before)
