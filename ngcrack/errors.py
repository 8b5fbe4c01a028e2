"""The errors ngcrack raises beyond ``ValueError``/``TypeError`` for bad input."""

from __future__ import annotations

__all__ = ["SolveError"]


class SolveError(RuntimeError):
    """A solve that did not give a trustworthy answer; ``diagnostics`` says why."""

    def __init__(self, message: str, diagnostics: dict | None = None):
        super().__init__(message)
        self.diagnostics = diagnostics or {}
