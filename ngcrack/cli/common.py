"""What the subcommands of the command line share: the input error (exit 2) and the
redirection of stdout while a solve runs (so that ``--json`` prints only the object)."""

from __future__ import annotations

import contextlib
import os
import sys

__all__ = ["InputError", "stdout_to_stderr"]


class InputError(Exception):
    """Bad command line input: reported as one line, exit status 2."""


@contextlib.contextmanager
def stdout_to_stderr():
    """Send everything written to stdout, by Python or by C++ (fd 1), to stderr."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        with contextlib.redirect_stdout(sys.stderr):
            yield
    finally:
        try:
            sys.stderr.flush()
        finally:
            os.dup2(saved, 1)
            os.close(saved)
