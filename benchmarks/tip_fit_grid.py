"""Are kappa, T and mu_tip resolved as ``ngcrack run`` fits them, and do their bars cover a converged
reference?  Over Section 6.1's Pe range, both faces.

For each face case and Pe: the fits on the solves of
:func:`ngcrack.inputs.discretization.tip_fit_discretizations` of the run's discretisation (``--tol`` 1e-4),
with the discretisation part of the bars from the richer one, against the fits of order 8 graded
to 1e-6 min(h, l_ss).  Prints one line per parameter (R resolved / U unresolved, the bar split into
the fit's and the discretisation part, the reference, |difference| and bar / |difference|); the
output of the run of 2026-12-23 is benchmarks/results/tip_fit_grid.txt.

    OPENBLAS_NUM_THREADS=1 python benchmarks/tip_fit_grid.py 0.05,0.3,1,3,10,100,1000 immersed,not-immersed
"""

from __future__ import annotations

import os
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import ngcrack as nc
from ngcrack.analysis import tipfits as tfit
from ngcrack.inputs.discretization import tip_fit_discretizations


def main():
    import ngsolve

    ngsolve.ngsglobals.msg_level = 0
    pes = [float(x) for x in (sys.argv[1] if len(sys.argv) > 1 else "0.05,0.3,1,3,10,100,1000").split(",")]
    faces_list = (sys.argv[2] if len(sys.argv) > 2 else "immersed,not-immersed").split(",")
    for faces in faces_list:
        for pe in pes:
            problem = nc.StripProblem(peclet=pe, faces=faces)
            fitted, richer = tip_fit_discretizations(nc.Discretization.for_tolerance(problem, 1e-4))
            t0 = time.perf_counter()
            r1, r2 = nc.solve(problem, fitted, snapshot=False), nc.solve(problem, richer, snapshot=False)
            tip = tfit.fit_tip_parameters(r1, richer=r2)
            wall = time.perf_counter() - t0
            ref = tfit.fit_tip_parameters(nc.solve(problem, nc.Discretization(order=8, tip_depth=1e-6),
                                                   snapshot=False))
            for name, fit in tip.fits().items():
                other = ref.fits()[name]
                diff = abs(fit.fitted - other.fitted)
                covered = (diff <= fit.error) if fit.resolved else None
                print(f"{faces[:3]} {pe:7g} {name:10s} {'R' if fit.resolved else 'U'} {fit.fitted:+.5f} +- "
                      f"{fit.error:.1e} (fit {fit.fit_error:.1e} disc {fit.discretization_error:.1e}) ref "
                      f"{other.fitted:+.5f}+-{other.error:.1e} diff {diff:.1e} ratio "
                      f"{fit.error / max(diff, 1e-300):.2f} {covered}", flush=True)
            print(f"{faces[:3]} {pe:7g} KI {tip.KI:.6f} +- {tip.KI_error:.1e} ref {ref.KI:.6f} diff "
                  f"{abs(tip.KI - ref.KI):.1e} time {wall:.2f} nd {r1.ndof} {r2.ndof}", flush=True)


if __name__ == "__main__":
    main()
