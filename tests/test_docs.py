"""The documentation site (docs/): ``sphinx-build -W`` (warnings are errors) passes, and the
pages show what the code and benchmarks/results/* say, so a broken page fails CI.

The tutorial pages show the full runs kept in docs/_executed/ (docs/execute_tutorials.py); the
build executes a tutorial (in quick mode) only when its code changed since its run.  It needs the
docs extra (``pip install ".[docs]"``, which .ci/run installs); without it the test is
skipped, except under CI (``CI`` set), where a missing extra is a failure.
"""

from __future__ import annotations

import csv
import importlib.util
import json
import os
import re
import subprocess
import sys
import time
from html.parser import HTMLParser
from pathlib import Path

import pytest

pytestmark = pytest.mark.integration

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
EXTRA = ("sphinx", "myst_nb", "furo", "sphinxarg", "mathjax")
PAGES = ["index", "getting-started", "tutorials", "theory", "verification", "gel", "architecture",
         "reference/cli", "reference/api", "reference/files", "reference/json", "reference/ranges",
         "guide/single-runs", "guide/cohesive-zone", "guide/crack-tip-model", "guide/sweeps",
         "guide/figures", "guide/convergence", "guide/toughness", "guide/fields-paraview", "guide/sheet",
         "guide/generated/sheet_map", "guide/generated/sheet_criterion", "guide/generated/sheet_applied",
         "guide/generated/sheet_nu_map", "guide/generated/sheet_nu_criterion", "guide/generated/gel_validity",
         "notes/environment", "notes/gel"]
TUTORIAL_PAGES = "_generated/full/tutorials"


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    missing = [m for m in EXTRA if importlib.util.find_spec(m) is None]
    if missing:
        if os.environ.get("CI"):
            pytest.fail(f"the docs extra is not installed (missing {missing}): pip install '.[docs]'")
        pytest.skip(f"the docs extra is not installed (missing {missing}): pip install '.[docs]'")
    out = tmp_path_factory.mktemp("docs")
    t0 = time.perf_counter()
    # run from outside the repository so that the source folder does not shadow the installed ngcrack
    proc = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-b", "html",
                           "-d", str(out / "doctrees"), str(DOCS), str(out / "html")],
                          cwd=str(out), capture_output=True, text=True,
                          env=dict(os.environ, OPENBLAS_NUM_THREADS="1"), timeout=1800)
    seconds = time.perf_counter() - t0
    assert proc.returncode == 0, f"sphinx-build -W failed after {seconds:.0f} s:\n{proc.stderr[-6000:]}"
    print(f"docs built in {seconds:.1f} s")
    return out / "html"


def _text(site, page):
    return (site / f"{page}.html").read_text()


class _Content(HTMLParser):
    """What a page says, without the theme's markup: its visible text (scripts and styles left
    out) and its tables as rows of cell texts."""

    def __init__(self):
        super().__init__()
        self.words, self.tables, self._skip, self._cell = [], [], 0, None

    def handle_starttag(self, tag, attrs):
        if tag in ("script", "style"):
            self._skip += 1
        elif tag == "table":
            self.tables.append([])
        elif tag == "tr" and self.tables:
            self.tables[-1].append([])
        elif tag in ("td", "th"):
            self._cell = []

    def handle_endtag(self, tag):
        if tag in ("script", "style"):
            self._skip -= 1
        elif tag in ("td", "th") and self._cell is not None and self.tables and self.tables[-1]:
            self.tables[-1][-1].append(" ".join("".join(self._cell).split()))
            self._cell = None

    def handle_data(self, data):
        if self._skip:
            return
        self.words.append(data)
        if self._cell is not None:
            self._cell.append(data)


def _content(html: str) -> _Content:
    parser = _Content()
    parser.feed(html)
    parser.text = " ".join(" ".join(parser.words).split())
    return parser


def test_every_page_is_built(site):
    for page in PAGES:
        assert (site / f"{page}.html").exists(), page
    tutorials = sorted((site / TUTORIAL_PAGES).glob("*.html"))
    assert [p.stem[:2] for p in tutorials] == ["01", "02", "03", "04", "05", "06", "07"], tutorials


def test_maths_render_offline(site):
    """MathJax comes from the build (no CDN): the script tag points into _static/mathjax."""
    theory = _text(site, "theory")
    scripts = re.findall(r'<script[^>]*src="([^"]*mathjax[^"]*)"', theory, flags=re.I)
    assert scripts and all(not s.startswith(("http:", "https:", "//")) for s in scripts), scripts
    assert (site / "_static" / "mathjax" / "tex-chtml.js").exists()
    assert (site / "_static" / "mathjax" / "output" / "chtml" / "fonts" / "woff-v2").is_dir()
    assert r"\tag{2.10}" in theory and r"\tag{A.2}" in theory


def _printed_lines(notebook: Path) -> list[str]:
    """The non-empty lines the notebook's cells printed (stream outputs), as executed for the build."""
    cells = json.loads(notebook.read_text())["cells"]
    return [line.strip() for c in cells for o in c.get("outputs", []) if o.get("output_type") == "stream"
            for line in "".join(o.get("text", "")).splitlines() if line.strip()]


def test_tutorials_show_their_outputs_and_pictures(site):
    """Each tutorial's page says what its executed notebook printed (every printed line is in the
    page's text) and shows a picture; none shows an error."""
    for page in sorted((site / TUTORIAL_PAGES).glob("*.html")):
        html = page.read_text()
        text = _content(html).text
        printed = _printed_lines(DOCS / TUTORIAL_PAGES / f"{page.stem}.ipynb")
        assert printed, f"{page.stem}.ipynb printed nothing"
        missing = [line for line in printed if " ".join(line.split()) not in text]
        assert not missing, f"{page.name} does not show {missing[:3]}"
        assert re.search(r'<img[^>]+src="[^"]+\.png"', html), f"{page.name} shows no picture"
        assert "Traceback (most recent call last)" not in text, f"{page.name} shows an error"
        assert "full mode" in text and "quick-mode" not in text, f"{page.name} is not the full run"
        assert "anywidget'" not in text and "/tmp/" not in text, f"{page.name} shows the webgui's or a scratch path"
    first = (site / TUTORIAL_PAGES / "01_first_crack.html").read_text()
    assert "J*/J_e = 0.8153" in first  # the printed result of the run, Pe = 10 (tutorial 1's check)


def test_verification_tables_come_from_the_results(site):
    html = _text(site, "verification")
    with open(ROOT / "benchmarks" / "results" / "defaults.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:  # every value of the file is on the page, in the page's format
        assert f"{float(r['J_over_Je']):.7f}" in html, r
        assert f"{float(r['error']):.1e}" in html, r
    for image in ("defaults.png", "convergence.png"):
        assert image in html
    assert "faults injected" in html  # the reliability tallies
    text = _content(html).text
    assert text.count("Tolerance:") >= 7 and re.search(r"Pass\s*:", text)  # a verdict per section
    assert html.count("<details>") >= 8  # the long tables folded
    assert "The failed case" in text


def test_cli_blocks_are_not_highlighted_as_python(site):
    """A block that shows an ngcrack command line is console or plain text, never Python (whose
    lexer takes the "not" of not-immersed for a keyword)."""
    html = _text(site, "reference/cli")
    assert "highlight-python" not in html and "highlight-default" not in html
    for page in ("getting-started", "guide/single-runs", "guide/cohesive-zone", "guide/sheet"):
        blocks = re.findall(r'<div class="highlight-(\w+) notranslate"><div class="highlight"><pre>(.*?)</pre>',
                            _text(site, page), flags=re.S)
        commands = [(lexer, pre) for lexer, pre in blocks
                    if re.search(r"\bngcrack [a-z]+ --", re.sub(r"<[^>]+>", "", pre))]
        assert commands, page
        assert all(lexer in ("console", "text") for lexer, _ in commands), (page, [lx for lx, _ in commands])


def test_pages_show_their_pictures(site):
    assert "strip_sketch.svg" in _text(site, "theory")
    assert "first_crack.png" in _text(site, "getting-started")
    assert "convergence.png" in _text(site, "guide/convergence")
    assert "fig09.png" in _text(site, "guide/cohesive-zone") and "fig10.png" in _text(site, "guide/crack-tip-model")
    assert "gel_tip_1.3.png" in _text(site, "guide/fields-paraview")  # docs/make_gel_tip_images.py
    figures = _text(site, "guide/figures")
    assert all(f"fig{n:02d}.png" in figures for n in range(3, 18))


def test_cli_reference_lists_every_subcommand_and_option(site):
    import argparse

    from ngcrack.cli.main import build_parser

    html = _text(site, "reference/cli")
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    for name, subparser in sub.choices.items():
        assert f">{name}<" in html or f"ngcrack {name}" in html, name
        for action in subparser._actions:
            if isinstance(action, argparse._HelpAction):
                continue  # sphinx-argparse leaves out -h/--help
            for option in action.option_strings:
                assert option in html, f"{name} {option}"


def test_api_reference_documents_the_facade(site):
    import ngcrack as nc

    html = _text(site, "reference/api")
    for name in nc.__all__:
        if not name.startswith("__"):
            assert f'id="ngcrack.{name}"' in html, name


def test_ranges_and_flags_come_from_the_code(site):
    from ngcrack.analysis.checks import FLAGS
    from ngcrack.validation import RANGES

    html = _text(site, "reference/ranges")
    for name in list(RANGES) + list(FLAGS):
        assert f">{name}<" in html, name


def test_equation_table_names_code_that_exists(site):
    html = _text(site, "theory")
    for name in ("ngcrack.physics.jintegral.j_domains", "ngcrack.physics.law.SmallStrainLaw.residual",
                 "ngcrack.physics.limits.slow_limit"):
        assert name in html, name
    assert "0.6591" in html  # closed_form("J_slow") evaluated at build time


def test_sheet_page_states_the_measured_criterion(site):
    """The 3D sheet's page shows the map's numbers from benchmarks/results (not typed in): the
    criterion table, the map and the applied table, and the picture."""
    html = _text(site, "guide/sheet")
    page = _content(html)
    criterion = json.loads((ROOT / "benchmarks" / "results" / "sheet_map_criterion.json").read_text())
    rows = [row for table in page.tables for row in table]
    for faces, by in criterion.items():
        for name, c in by.items():
            row = [faces, name, f"{c['holds_up_to_t_over_lss']:g}", f"{c['first_violation_t_over_lss']:g}",
                   str(c["points"])]
            assert row in rows, row
    for source in ("sheet_map.csv", "sheet_convergence.csv", "sheet_applied.csv", "sheet_map_criterion.json"):
        assert source in page.text, source
    assert "fig_sheet.png" in html
