"""The check of a discrete solution that the solvers make: every coefficient finite."""

from __future__ import annotations

import numpy as np

from ..errors import SolveError

__all__ = ["check_finite"]


def check_finite(gfu, names=("u1", "u2", "mu")) -> None:
    """``SolveError`` naming the fields of ``gfu`` (a compound GridFunction) that hold NaN or
    Inf, and how many coefficients."""

    components = gfu.components if len(gfu.components) else (gfu,)
    bad = {}
    for name, comp in zip(names, components):
        values = np.asarray(comp.vec.FV().NumPy())
        count = int(np.count_nonzero(~np.isfinite(values)))
        if count:
            bad[name] = count
    whole = gfu.vec.FV().NumPy()
    if not bad and not np.all(np.isfinite(whole)):
        bad["solution"] = int(np.count_nonzero(~np.isfinite(whole)))
    if bad:
        text = ", ".join(f"{name} ({n} coefficients)" for name, n in bad.items())
        raise SolveError(f"NaN or Inf in the field {text}", {"check": "fields_finite",
                                                             "nonfinite": bad})
