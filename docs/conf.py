"""Sphinx configuration of the ngcrack documentation.

Build (from the repository root, after ``pip install ".[docs]"``)::

    OPENBLAS_NUM_THREADS=1 sphinx-build -W -b html docs docs/_build/html

The generated parts (verification tables and plots, reference lists) are made by
``docs/_ext/ngcrack_docs.py`` at build time; the tutorials' outputs are their full runs, kept
in ``docs/_executed/`` by ``docs/execute_tutorials.py``;  from the installed package and from
``benchmarks/results/*``; nothing here needs the network (MathJax is served from the build).
"""

import os
import sys
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
sys.path.insert(0, str(Path(__file__).resolve().parent / "_ext"))

import ngcrack

project = "ngcrack"
author = "ngcrack developers"
copyright = "2026, ngcrack developers"
release = version = ngcrack.__version__

extensions = [
    "myst_nb",                # Markdown pages (MyST) and the executed tutorials
    "sphinx.ext.autodoc",     # the API from the docstrings
    "sphinx.ext.napoleon",    # numpy-style docstrings
    "sphinx.ext.mathjax",     # maths, with a local MathJax (below)
    "sphinxarg.ext",          # the CLI from ngcrack.cli.main.build_parser
    "ngcrack_docs",           # the generated tables, plots, lists and notebooks
]

source_suffix = {".md": "myst-nb", ".ipynb": "myst-nb", ".rst": "restructuredtext"}
# _executed: the cached full runs (rendered from _generated/full); _generated/tutorials and
# _generated/quick: quick runs for the tests and for stale caches, not pages
exclude_patterns = ["_build", "jupyter_execute", "**.ipynb_checkpoints", "_executed",
                    "_generated/tutorials", "_generated/quick", "_generated/examples"]
root_doc = "index"

# MyST: $...$ and $$...$$ maths, ::: fences, heading anchors for links like page.md#anchor
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
myst_dmath_double_inline = True

# the notebooks are executed once in full by docs/execute_tutorials.py (docs/_executed/); myst-nb only renders
nb_execution_mode = "off"
nb_merge_streams = True

# offline MathJax 3: ngcrack_docs copies MathJax's es5 folder to _static/mathjax
mathjax_path = "mathjax/tex-chtml.js"

autodoc_default_options = {"member-order": "bysource"}
autodoc_typehints = "description"
autodoc_class_signature = "separated"
napoleon_numpy_docstring = True
napoleon_google_docstring = False

html_theme = "furo"
html_title = f"ngcrack {release}"
html_static_path = ["_static"]
html_show_sourcelink = False
suppress_warnings = ["mystnb.unknown_mime_type"]
html_css_files = ["ngcrack.css"]
smartquotes = False  # "--model" in the CLI help texts must stay two hyphens
highlight_language = "text"  # unlabelled blocks (the CLI usage of sphinx-argparse, plain fences) are not Python
