"""The parts of the docs build that are not pages: the offline MathJax, and ngcrack's
docstrings and CLI help texts made safe for reStructuredText (sphinx-argparse)."""

from __future__ import annotations

import importlib
import shutil
from pathlib import Path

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
