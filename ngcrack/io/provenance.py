"""Where a result came from: package versions, source commit, time, Python.

Every function here is best effort and never raises: a missing ``git`` or an
installed copy outside any repository gives ``"unknown"``.
"""

from __future__ import annotations

import datetime as _dt
import platform
import subprocess
import sys
from functools import cache
from importlib import metadata
from pathlib import Path

__all__ = ["provenance", "git_commit", "package_version"]

_PACKAGE_DIR = Path(__file__).resolve().parent


def package_version(distribution: str) -> str:
    """Installed version of ``distribution`` or ``"unknown"``."""
    try:
        return metadata.version(distribution)
    except Exception:
        return "unknown"


def _git(*args: str) -> str | None:
    try:
        out = subprocess.run(["git", "-C", str(_PACKAGE_DIR), *args], capture_output=True,
                             text=True, timeout=10, check=False)
    except Exception:  # no git, timeout, odd file system
        return None
    return out.stdout.strip() if out.returncode == 0 else None


@cache
def git_commit() -> tuple[str, str]:
    """``(commit, dirty)`` of the repository holding this package's source.

    Only a repository that tracks this package (its __init__.py) counts (an installed copy in a
    virtual environment that happens to sit inside some other work tree gives
    ``"unknown"``).  ``dirty`` is ``"true"``, ``"false"`` or ``"unknown"``; it
    ignores untracked files.
    """
    if _git("ls-files", "--error-unmatch", "__init__.py") is None:
        return "unknown", "unknown"
    commit = _git("rev-parse", "HEAD") or "unknown"
    status = _git("status", "--porcelain", "--untracked-files=no")
    dirty = "unknown" if status is None else ("true" if status else "false")
    return commit, dirty


def provenance() -> dict[str, str]:
    """Provenance attributes written at the root of every result file."""
    from ..version import __version__

    commit, dirty = git_commit()
    return {
        "ngcrack_version": __version__,
        "ngsolve_version": package_version("ngsolve"),
        "netgen_version": package_version("netgen-mesher"),
        "git_commit": commit,
        "git_dirty": dirty,
        "created": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
        "python_version": platform.python_version(),
        "platform": f"{sys.platform} {platform.machine()}",
    }
