"""Does the installed NGSolve solve on a mesh distributed over MPI ranks, and with which direct
solvers?  A Poisson problem on the unit square, H1 order 2, each inverse named on the command line
(docs/guide/sheet.md, "Where one machine is not enough").

    mpirun --allow-run-as-root -np 2 python benchmarks/mpi_distributed.py masterinverse umfpack mumps
"""

import sys

import ngsolve as ngs
from mpi4py import MPI
from netgen.geom2d import unit_square

comm = MPI.COMM_WORLD
if comm.rank == 0:
    ngmesh = unit_square.GenerateMesh(maxh=0.1)
    ngmesh = ngmesh.Distribute(comm)
else:
    import netgen.meshing
    ngmesh = netgen.meshing.Mesh.Receive(comm)
mesh = ngs.Mesh(ngmesh)
fes = ngs.H1(mesh, order=2, dirichlet=".*")
u, v = fes.TnT()
a = ngs.BilinearForm(ngs.grad(u) * ngs.grad(v) * ngs.dx).Assemble()
f = ngs.LinearForm(v * ngs.dx).Assemble()
gfu = ngs.GridFunction(fes)
print(comm.rank, "local elements", mesh.ne, "global ndof", fes.ndofglobal, flush=True)
for inv in sys.argv[1:]:
    try:
        gfu.vec.data = a.mat.Inverse(fes.FreeDofs(), inverse=inv) * f.vec
        print(comm.rank, inv, "ok, integral", ngs.Integrate(gfu, mesh), flush=True)
    except Exception as e:
        print(comm.rank, inv, "failed:", str(e).splitlines()[0][:150], flush=True)
