"""What the docs generate or keep, checked without building them: every repository path the
pages name exists, the committed generated pages (docs/guide/generated/) are what the results
give now, the verification verdicts are computed, the tutorials' cached full runs
(docs/_executed/) are current, and Getting started stays short.

The helpers are the docs extension's own modules (docs/_ext/), which need no Sphinx.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
EXT = ROOT / "docs" / "_ext"

pytestmark = pytest.mark.unit


@pytest.fixture(scope="module")
def ext():
    sys.path.insert(0, str(EXT))
    try:
        import ngcrack_generated
        import ngcrack_paths
        import ngcrack_tutorials
        import ngcrack_verdicts

        yield {"paths": ngcrack_paths, "generated": ngcrack_generated, "tutorials": ngcrack_tutorials,
               "verdicts": ngcrack_verdicts}
    finally:
        sys.path.remove(str(EXT))


# -- paths ------------------------------------------------------------------------------------

def test_every_named_path_exists(ext):
    paths = ext["paths"]
    found = paths.stale_paths()
    assert not found, paths.report(found)


def test_the_path_check_finds_stale_paths_with_page_and_line(ext, monkeypatch):
    paths = ext["paths"]
    page = ("docs/guide/x.md", "first line\nsee `ngcrack/gone.py` and ngcrack/nowhere/\n"
            "`ngcrack/io/results.py`, benchmarks/defaults.py, tests/test_docs.py, geometry/*.toml\n"
            "git show 1ef34f7:ngcrack/sweepstore.py; https://example.org/ngcrack/gone.py\n"
            "`benchmarks/results/missing.csv`, `tests/test_gone.py`.\n")
    monkeypatch.setattr(paths, "texts", lambda: [page, ("ngcrack run --help", "reads geometry/gone.toml")])
    assert paths.stale_paths() == [
        ("docs/guide/x.md", 2, "ngcrack/gone.py"), ("docs/guide/x.md", 2, "ngcrack/nowhere/"),
        ("docs/guide/x.md", 5, "benchmarks/results/missing.csv"), ("docs/guide/x.md", 5, "tests/test_gone.py"),
        ("ngcrack run --help", 1, "geometry/gone.toml")]
    assert "docs/guide/x.md:2: ngcrack/gone.py" in paths.report(paths.stale_paths())


def test_the_help_texts_are_checked(ext):
    where = [w for w, _ in ext["paths"].help_texts()]
    assert "ngcrack tables --help" in where and "ngcrack run --help" in where


# -- committed generated pages ------------------------------------------------------------------

def test_generated_pages_are_up_to_date(ext):
    """docs/guide/generated/*.md are what benchmarks/results give now (regenerated in memory):
    python docs/_ext/ngcrack_generated.py writes them."""
    assert not ext["generated"].outdated(), "run python docs/_ext/ngcrack_generated.py"


def test_the_midplane_sentence_counts_the_map(ext):
    import csv

    with open(ROOT / "benchmarks" / "results" / "sheet_map.csv", newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["status"] == "ok"]
    below = sum(float(r["J_mid_over_Je"]) < float(r["J_over_Je"]) for r in rows)
    text = ext["generated"].midplane_sentence()
    assert f"above the thickness mean at {len(rows) - below} of the {len(rows)}" in text
    assert f"below the mean at {below} points" in text
    page = (ROOT / "docs" / "guide" / "sheet.md").read_text()
    assert "above the mean at every" not in page  # the claim the map contradicts
    assert "generated/sheet_map.md" in page and "generated/sheet_criterion.md" in page


# -- verification verdicts ------------------------------------------------------------------------

def test_every_section_has_a_verdict_with_its_tolerance(ext):
    verdicts = ext["verdicts"].verdicts()
    page = (ROOT / "docs" / "verification.md").read_text()
    for name, text in verdicts.items():
        assert text.startswith(("**Pass**", "**Fail**", "**No pass/fail**")), (name, text)
        assert f"_generated/verdict_{name}.md.inc" in page, name
        if not text.startswith("**No pass/fail**"):
            assert "Tolerance:" in text, name


def test_a_verdict_fails_when_a_row_misses_its_tolerance(ext, monkeypatch):
    verdicts = ext["verdicts"]
    rows = verdicts._read_csv("defaults.csv")
    assert verdicts.defaults().startswith("**Pass**")
    rows[3]["error"] = "2e-4"
    monkeypatch.setattr(verdicts, "_read_csv", lambda name: rows)
    assert verdicts.defaults().startswith(f"**Fail**: {len(rows) - 1} of {len(rows)}")


def test_the_failed_edge_case_is_explained(ext):
    text = ext["verdicts"].edge_values(run=lambda argv: (2, "ngcrack: error: outside the allowed range"))
    assert "**The failed case" in text and "is refused (exit status 2)" in text


# -- tutorials ----------------------------------------------------------------------------------

def test_tutorial_cache_is_current(ext):
    """Each tutorial's full run in docs/_executed/ has the code cells of tutorials/ (run
    python docs/execute_tutorials.py for the stale ones)."""
    assert not ext["tutorials"].stale(), "run OPENBLAS_NUM_THREADS=1 python docs/execute_tutorials.py"


def test_cached_tutorials_are_full_runs_and_tidy(ext):
    for path in sorted((ROOT / "docs" / "_executed").glob("*.ipynb")):
        nb = json.loads(path.read_text())
        assert nb["metadata"]["ngcrack_docs"]["quick"] is False, path.name
        text = json.dumps([c.get("outputs", []) for c in nb["cells"]])
        assert "/tmp" not in text and "anywidget" not in text, path.name
        assert "full mode" in text, path.name  # each notebook prints its mode first


def test_a_changed_code_cell_makes_the_cache_stale(ext, monkeypatch, tmp_path):
    tutorials = ext["tutorials"]
    src = sorted((ROOT / "tutorials").glob("[0-9][0-9]_*.ipynb"))[0]
    nb = json.loads(src.read_text())
    monkeypatch.setattr(tutorials, "TUTORIALS", tmp_path)
    (tmp_path / src.name).write_text(json.dumps(nb))
    assert src.name not in tutorials.stale()
    next(c for c in nb["cells"] if c["cell_type"] == "markdown")["source"] = "a new text"
    (tmp_path / src.name).write_text(json.dumps(nb))
    assert src.name not in tutorials.stale()  # text: the page shows it, the outputs stand
    next(c for c in nb["cells"] if c["cell_type"] == "code")["source"] = "print(1)"
    (tmp_path / src.name).write_text(json.dumps(nb))
    assert src.name in tutorials.stale()


# -- the paper's figures ---------------------------------------------------------------------------

def test_every_figure_of_the_paper_has_a_small_picture(ext):
    """docs/images/figures/figNN.png (docs/make_figure_images.py) for every figure ngcrack draws."""
    from ngcrack.plotting.figures import FIGURES

    sys.path.insert(0, str(EXT))
    try:
        import ngcrack_figures
    finally:
        sys.path.remove(str(EXT))
    for n in FIGURES:
        picture = ngcrack_figures.image(n)
        assert picture.stat().st_size < 400_000, (picture, picture.stat().st_size)


# -- getting started -------------------------------------------------------------------------------

def test_getting_started_is_short():
    text = (ROOT / "docs" / "getting-started.md").read_text()
    words = len(re.findall(r"\S+", text))
    assert words < 600, words
    assert "{include}" not in text  # environment.md is on its own notes page
    for heading in ("## Install", "## A first run", "## A first picture", "## Next steps"):
        assert heading in text, heading


# -- the finite-strain gel page (docs/gel.md) ---------------------------------------------------------

@pytest.fixture(scope="module")
def gel_ext():
    sys.path.insert(0, str(EXT))
    try:
        import ngcrack_gel

        yield ngcrack_gel
    finally:
        sys.path.remove(str(EXT))


def test_the_gel_page_includes_every_generated_piece(gel_ext):
    texts = gel_ext.texts()
    page = (ROOT / "docs" / "gel.md").read_text()
    for name, text in texts.items():
        assert f"_generated/{name}" in page, name
        assert "nan" not in text, name
    for name in ("gel_small.md.inc", "gel_slow.md.inc", "gel_time.md.inc"):
        assert texts[name].startswith(("**Pass**", "**Fail**")) and "Target:" in texts[name], name
    assert "_generated/gel_order.png" in page


def test_the_gel_verdicts_follow_the_results(gel_ext, monkeypatch):
    """The verdicts are computed: a row moved beyond its target turns them to Fail; a slow limit in the
    file that is not the code's fails the build."""
    rows = gel_ext._read_csv("gel_small.csv")
    assert gel_ext.small().startswith("**Pass**: 8 of 8")
    first = min(rows, key=lambda r: float(r["stretch"]))
    first["J_over_Je"] = str(float(first["J_linear_over_Je"]) + 2 * gel_ext.SMALL_TOLERANCE)
    monkeypatch.setattr(gel_ext, "_read_csv", lambda name: rows)
    assert gel_ext.small().startswith("**Fail**: 7 of 8")
    monkeypatch.undo()
    rows = gel_ext._read_csv("gel_slow.csv")
    rows[0]["slow_limit"] = str(float(rows[0]["slow_limit"]) + 1e-6)
    monkeypatch.setattr(gel_ext, "_read_csv", lambda name: rows)
    with pytest.raises(ValueError, match="not the code's"):
        gel_ext.slow()


def test_the_gel_notch_fit_recovers_a_power_law(gel_ext):
    rn = [0.04, 0.02, 0.01, 0.005]
    j0, p, rms = gel_ext.extrapolate(rn, [0.79 + 0.01 * r ** 0.4 for r in rn])
    assert j0 == pytest.approx(0.79, abs=1e-9) and p == pytest.approx(0.4, abs=1e-9) and rms < 1e-12
