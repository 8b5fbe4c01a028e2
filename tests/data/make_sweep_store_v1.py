"""Write a sweep store of before (HDF5 and its journal, as a killed writer left it) with the
sweepstore.py of git commit 1ef34f7: ``python tests/data/make_sweep_store_v1.py PATH`` (from the
repository root).  tests/data/sweep_store_v1.h5 and its .journal were made so (the .lock
file it also leaves is not kept)."""
import importlib.util
import os
import subprocess
import sys
import tempfile

import numpy as np

import ngcrack as nc
from ngcrack.result import Profiles, Result

OLD = os.path.join(tempfile.mkdtemp(), "sweepstore.py")
with open(OLD, "w") as fh:
    fh.write(subprocess.run(["git", "show", "1ef34f7:ngcrack/sweepstore.py"], check=True,
                            capture_output=True, text=True).stdout)
spec = importlib.util.spec_from_file_location("ngcrack._old_sweepstore", OLD)
old = importlib.util.module_from_spec(spec)
sys.modules[spec.name] = old
spec.loader.exec_module(old)

disc = nc.Discretization(order=1)
prov = {"ngcrack_version": "0.1.0", "ngsolve_version": "6.2", "netgen_version": "6.2",
        "git_commit": "1ef34f7", "git_dirty": "False", "created": "2026-12-15T20:00:00+00:00",
        "python_version": "3.11", "platform": "Linux", "host": "old-host"}

def rec(pe, status="ok", computations=1, **extra):
    problem = nc.StripProblem(peclet=pe, faces="not-immersed" if pe == 3.0 else "immersed")
    key = old.point_key(problem, disc)
    if status == "failed":
        return old.PointRecord(key=key, status="failed", problem=problem, discretization=disc,
                               provenance=prov, computations=computations, error="SolveError: Newton did not converge")
    x = np.linspace(-1, 1, 5) * pe
    result = Result(problem=problem, discretization=disc, J_over_Je=0.8 - 0.01 * pe, KI_over_Ke=0.9,
                    J_domains=np.array([0.8, 0.8 + 1e-5, 0.8 - 1e-5]) - 0.01 * pe, jintegral_radii=(0.3, 0.5, 0.8),
                    J_spread=2.5e-5, ndof=321, timings={"mesh_s": 0.1, "solve_s": 0.2, "wall_s": 0.3},
                    profiles=Profiles(x1=x, opening=x ** 2, sigma22=-x, mu=x / 2), fields=None,
                    diagnostics={"inverse": "umfpack"}, flags=[], **extra)
    return old.PointRecord(key=key, status="ok", problem=problem, discretization=disc, provenance=prov,
                           computations=computations, result=result)

path = sys.argv[1]
st = old.SweepStore(path, consolidate_every=3600)
st.commit(rec(1.0, J_error=1e-4))
st.commit(rec(2.0, status="failed"))
st.consolidate()
st.commit(rec(3.0))
st.commit(rec(2.0, computations=2))
os._exit(0)  # as a killed writer: the last two points only in the journal
