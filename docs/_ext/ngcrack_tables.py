"""Markdown tables of ``benchmarks/results/*``: the helpers of the docs extension and of the
committed generated pages (``ngcrack_generated``); no Sphinx needed."""

from __future__ import annotations

import csv
import functools
import hashlib
import math
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent
RESULTS = ROOT / "benchmarks" / "results"


def _read_csv(name: str) -> list[dict]:
    with open(RESULTS / name, newline="") as f:
        return list(csv.DictReader(f))


def _num(text: str):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def _fmt(value, spec: str | None) -> str:
    if value in (None, ""):
        return ""
    if spec is None:
        return str(value).replace("|", "\\|")
    x = _num(value)
    if x is None:
        return str(value).replace("|", "\\|")
    if math.isnan(x):
        return ""  # not computed (e.g. no error bar for the paper-like family)
    return format(x, spec)


def md_table(header: list[str], rows: list[list[str]]) -> str:
    """A GitHub/MyST pipe table."""
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out) + "\n"


def csv_table(name: str, columns: dict[str, str | None], *, where=None, source=True) -> str:
    """A table of ``benchmarks/results/NAME`` with the given columns (name -> format spec);
    a column missing from the file is an error (the build fails rather than show a gap)."""
    rows = _read_csv(name)
    missing = [c for c in columns if rows and c not in rows[0]]
    if missing:
        raise KeyError(f"benchmarks/results/{name} has no column(s) {missing}")
    if where is not None:
        rows = [r for r in rows if where(r)]
    text = md_table(list(columns), [[_fmt(r[c], spec) for c, spec in columns.items()] for r in rows])
    if source:
        text += f"\n(From `benchmarks/results/{name}`, {len(rows)} rows.)\n"
    return text


@functools.lru_cache(maxsize=1)
def _package_hash() -> str:
    """A hash of every source file of the imported ngcrack (outputs must be current)."""
    import ngcrack

    h = hashlib.sha256()
    base = Path(ngcrack.__file__).resolve().parent
    for p in sorted(base.rglob("*")):
        if p.suffix in (".py", ".toml", ".npz") and "__pycache__" not in p.parts:
            h.update(str(p.relative_to(base)).encode())
            h.update(p.read_bytes())
    return h.hexdigest()[:16]


