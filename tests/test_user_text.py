"""User-facing text says what it means: no references to the project's issue tracker
("issue 10") in the README, environment.md, the tutorials, the package's docstrings and
messages, or the command line's help."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from ngcrack.cli.main import build_parser

pytestmark = pytest.mark.integration

ROOT = Path(__file__).resolve().parent.parent
ISSUE = re.compile(r"\bissues?\b[\s#:-]*\d+|\bissue\s*:", re.IGNORECASE)


def _texts():
    files = [ROOT / "README.md", ROOT / "environment.md", ROOT / "tutorials" / "README.md"]
    files += sorted((ROOT / "tutorials").glob("*.ipynb")) + sorted((ROOT / "tutorials").glob("*.py"))
    files += sorted((ROOT / "ngcrack").rglob("*.py")) + sorted((ROOT / "benchmarks").glob("*.py"))
    files += [ROOT / "tests" / "conftest.py"]  # its terminal summary is printed to users
    files += sorted((ROOT / "docs").rglob("*.md")) if (ROOT / "docs").is_dir() else []
    return [f for f in files if f.is_file()]


def test_the_pattern_finds_issue_numbers():
    for text in ("(issue 10)", "Issue 3: at Pe", "see issue #12", "issues 15-19", "(issue: a = 10"):
        assert ISSUE.search(text), text
    for text in ("reissue", "the tissue", "an issue of the journal"):
        assert not ISSUE.search(text), text


@pytest.mark.parametrize("path", _texts(), ids=lambda p: str(p.relative_to(ROOT)))
def test_no_issue_numbers_in_user_text(path):
    hits = [f"line {n}: {line.strip()}" for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
            if ISSUE.search(line)]
    assert not hits, f"{path.relative_to(ROOT)} refers to the issue tracker: " + "; ".join(hits)


def test_no_issue_numbers_in_the_help(capsys):
    parser = build_parser()
    texts = [parser.format_help()]
    for action in parser._subparsers._group_actions:  # every subcommand's --help
        texts += [p.format_help() for p in action.choices.values()]
    hits = [line for text in texts for line in text.splitlines() if ISSUE.search(line)]
    assert len(texts) > 4 and not hits, hits
