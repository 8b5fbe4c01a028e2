"""Every repository path a reader is told about exists: the code paths that the docs pages,
README.md, environment.md and the CLI's help texts name (``ngcrack/...``, ``benchmarks/...``,
``geometry/...``, ``tests/...``, ``examples/...``, ``tutorials/...``, ``docs/...``).

``stale_paths()`` lists each named path that matches no file or folder of the repository, with
the file (or ``ngcrack SUBCOMMAND --help``) and the line that names it.  The docs build fails on
any (``ngcrack_docs``, a warning under ``sphinx -W``), and so does ``tests/test_docs_generated.py``.
A path after ``git show COMMIT:`` names a file of an old commit and is not checked.
"""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent
TOPS = ("ngcrack", "benchmarks", "geometry", "tests", "examples", "tutorials", "docs")
# a path starts at one of TOPS, not inside a longer word, an address or another path
PATH = re.compile(r"(?<![\w/.:-])(?:" + "|".join(TOPS) + r")/[\w./*\-]*")
OLD_COMMIT = re.compile(r"[0-9a-f]{7,40}:$")
# what these files name without existing in the repository on purpose: build outputs
MADE = ("docs/_build", "docs/_generated", "tutorials/outputs")
# stale paths on pages that another branch rewrites (left to it): (where, path) -> why.  The
# test requires each entry to be still stale, so an entry goes as soon as the page is fixed.
PENDING: dict[tuple[str, str], str] = {}


def texts() -> list[tuple[str, str]]:
    """(where, text) of everything checked: the pages, README.md, environment.md, the help texts."""
    out = []
    for path in [ROOT / "README.md", ROOT / "environment.md", ROOT / "tutorials" / "README.md",
                 *sorted((ROOT / "docs").rglob("*.md")), *sorted((ROOT / "docs").rglob("*.rst"))]:
        rel = path.relative_to(ROOT).as_posix()
        if rel.startswith(("docs/_build/", "docs/_generated/")) or not path.exists():
            continue
        out.append((rel, path.read_text()))
    out += help_texts()
    return out


def help_texts() -> list[tuple[str, str]]:
    """(``ngcrack SUB --help``, text) of every parser of the CLI."""
    import argparse

    from ngcrack.cli.main import build_parser

    out = []

    def visit(parser, name):
        parts = [parser.description or "", parser.epilog or ""]
        for action in parser._actions:
            if action.help and action.help is not argparse.SUPPRESS:
                parts.append(action.help)
            if isinstance(action, argparse._SubParsersAction):
                for choice in action._choices_actions:
                    parts.append(choice.help or "")
                for sub_name, sub in action.choices.items():
                    visit(sub, f"{name} {sub_name}")
        out.append((f"{name} --help", "\n".join(parts)))

    visit(build_parser(), "ngcrack")
    return out


def _exists(path: str) -> bool:
    path = path.rstrip(".")
    if path.startswith(MADE):
        return True
    if any(c in path for c in "*?["):
        return any(ROOT.glob(path))
    return (ROOT / path).exists()


def stale_paths(*, pending: bool = False) -> list[tuple[str, int, str]]:
    """(where, line, path) of each named path that does not exist; those of PENDING only with
    ``pending=True``."""
    found = []
    for where, text in texts():
        for number, line in enumerate(text.splitlines(), 1):
            for m in PATH.finditer(line):
                if OLD_COMMIT.search(line[:m.start()]):
                    continue
                path = m.group(0).rstrip(".")
                if not _exists(path) and (pending or (where, path) not in PENDING):
                    found.append((where, number, path))
    return found


def report(found) -> str:
    return (f"{len(found)} path(s) named in the docs, README.md, environment.md or a CLI help text do not "
            "exist:\n" + "\n".join(f"  {where}:{line}: {path}" for where, line, path in found))


if __name__ == "__main__":
    print(report(stale_paths()) if stale_paths() else "every named path exists")
