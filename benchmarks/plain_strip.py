"""The strip of Section 3 as a user would write it in plain NGSolve: the yardstick of vs_script.py.

    OPENBLAS_NUM_THREADS=1 python benchmarks/plain_strip.py --Pe 1 [--lc 1e-5] [--order 3] [--json]

Same model as ``ngcrack run --Pe ...`` (plane stress, immersed faces, nu = 0.2414,
eps_inf = 1e-3, optionally the solvent-permeable cohesive zone of Section 5), written
without ngcrack: one OCC strip of 40 max(h, l_ss) each side of the tip, elements of 0.5 h
in the core (x1 stretched exponentially beyond |x1| = 2 h, as in geometry/strip.toml),
geometric refinement of the tip vertex (factor 0.25) down to 1e-3 of the smallest length,
H1 of order p for mu and p + 1 for u (p + 2 with the zone), static condensation, one direct
solve (``solvers.BVP``) or, with the zone, NGSolve's ``solvers.Newton`` on the whole form
from the Dirichlet data, and J* as one domain integral (3.6) with q = (1 - r^2/r1^2)^4,
r1 = 0.5 h (plus the zone terms of (5.7) on the ligament); with the zone J*/J_e is
J*_tip = k delta_f^2/2 - delta_f mu_tip (5.8) and the domain value is reported beside it.

Weak form: (A.1) sigma(u, mu) : grad v (2.10) plus the cohesive traction sigma_c v2 on the
ligament (5.2); (A.2) Pe Omega(c - c0) dw/dx1 + M0 grad mu . grad w (2.9, 2.14), SUPG with
tau = h/(2 Pe) min(1, Pe_e/3), Pe_e = Pe h/2, h = mesh_size/p, for Pe >= 1, and the zone's
transport -Pe du2/dx1 w + M0 u2 dmu/dx1 dw/dx1 on the ligament (5.5).  Normalised G = Omega
= D = h = 1.  Nothing here imports ngcrack: the timings are those of the script alone.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import ngsolve as ngs
import numpy as np
from netgen.occ import OCCGeometry, WorkPlane
from ngsolve.solvers import BVP, Newton

NU = 0.2414
EPS = 1e-3
CORE, STRETCH = 2.0, 2.0  # x1 = xi in the core, exponential beyond (geometry/strip.toml)


def stretch(xi):
    s = np.abs(xi)
    return np.where(s <= CORE, xi, np.sign(xi) * (CORE + STRETCH * np.expm1(np.maximum(s - CORE, 0) / STRETCH)))


def unstretch(x):
    return x if x <= CORE else CORE + STRETCH * math.log1p((x - CORE) / STRETCH)


def mesh_strip(length, smallest, maxh=0.5, factor=0.25):
    """Upper half strip [-length, length] x [0, 1], the tip vertex at the origin refined."""
    a = unstretch(length)
    wp = WorkPlane().MoveTo(-a, 0)
    for (x, y), name in zip([(0, 0), (a, 0), (a, 1), (-a, 1), (-a, 0)],
                            ["crack", "ligament", "right", "top", "left"]):
        wp.LineTo(x, y, name=name)
    face = wp.Face()
    for v in face.vertices:
        if abs(v.p.x) < 1e-12 and abs(v.p.y) < 1e-12:
            v.hpref = 1
    ngmesh = OCCGeometry(face, dim=2).GenerateMesh(maxh=maxh)
    xy = ngmesh.Coordinates()
    xy[:, 0] = stretch(xy[:, 0])
    mesh = ngs.Mesh(ngmesh)
    mesh.RefineHP(levels=max(1, math.ceil(math.log(1e-3 * smallest / maxh) / math.log(factor))), factor=factor)
    return mesh


def solve(pe, *, lc=None, order=3, inverse="umfpack"):
    """J*/J_e of the strip at Peclet number ``pe`` (with a permeable zone of l_c/h = ``lc``)."""
    times = {}
    t0 = time.perf_counter()
    mesh = mesh_strip(40 * max(1.0, 1 / pe), min(1.0, 1 / pe, lc or 1.0))
    times["mesh_s"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    pu = order + (2 if lc else 1)
    fes = (ngs.H1(mesh, order=pu, dirichlet="left|top|right")
           * ngs.H1(mesh, order=pu, dirichlet="top" if lc else "top|ligament")
           * ngs.H1(mesh, order=order, dirichlet="left|right|crack"))
    (u1, u2, mu), (v1, v2, w) = fes.TnT()

    def strain(a, b):
        e12 = (ngs.grad(a)[1] + ngs.grad(b)[0]) / 2
        return ngs.CF((ngs.grad(a)[0], e12, e12, ngs.grad(b)[1]), dims=(2, 2))

    identity = ngs.CF((1, 0, 0, 1), dims=(2, 2))
    lam, beta, m0 = 2 * NU / (1 - NU), (1 - 2 * NU) / (1 - NU), 1 - 2 * NU  # (2.10), (2.14)

    def sigma(e, m):
        return 2 * e + (lam * (e[0, 0] + e[1, 1]) - beta * m) * identity

    def conc(e, m):  # Omega (c - c0), (2.9)
        return beta * (e[0, 0] + e[1, 1] + m / 2)

    e = strain(u1, u2)
    a = ngs.BilinearForm(fes, condense=True)
    a += (ngs.InnerProduct(sigma(e, mu), strain(v1, v2))
          + pe * conc(e, mu) * ngs.grad(w)[0] + m0 * ngs.grad(mu) * ngs.grad(w)) * ngs.dx
    if pe >= 1:  # SUPG on the strong residual of (3.1)
        h = ngs.specialcf.mesh_size / order
        pe_e = pe * h / 2
        tau = h / (2 * pe) * ngs.IfPos(pe_e - 3, 1, pe_e / 3)
        hu1, hu2, hmu = u1.Operator("hesse"), u2.Operator("hesse"), mu.Operator("hesse")
        dc = beta * (hu1[0, 0] + hu2[1, 0] + ngs.grad(mu)[0] / 2)
        a += tau * (-pe * dc - m0 * (hmu[0, 0] + hmu[1, 1])) * (-pe * ngs.grad(w)[0]) * ngs.dx
    dlig = ngs.ds(definedon=mesh.Boundaries("ligament"), bonus_intorder=2)
    if lc:  # the permeable zone: sigma_c = 2 u2/l_c - mu (5.2) and its transport (5.5)
        a += (2 * u2 / lc - mu) * v2 * dlig
        a += (-pe * ngs.grad(u2).Trace()[0] * w
              + m0 * u2 * ngs.grad(mu).Trace()[0] * ngs.grad(w).Trace()[0]) * dlig
    f = ngs.LinearForm(fes)
    gfu = ngs.GridFunction(fes)
    s = 1 / (1 + lc) if lc else 1.0  # the cohesive layer in series (footnote 4)
    gfu.components[1].Set(EPS, definedon=mesh.Boundaries("top"))
    gfu.components[2].Set(-2 * s * EPS, definedon=mesh.Boundaries("right"))
    times["setup_s"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    with ngs.TaskManager():
        if lc:
            status, iterations = Newton(a, gfu, freedofs=fes.FreeDofs(True), inverse=inverse,
                                        maxit=25, maxerr=1e-8 * EPS, printing=False)
            if status != 0:
                raise RuntimeError(f"Newton did not converge in {iterations} iterations")
        else:
            f.Assemble()
            BVP(bf=a, lf=f, gf=gfu, inverse=inverse)
            iterations = 0
    times["solve_s"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    U1, U2, MU = gfu.components
    r1 = 0.5
    ss = 1 - (ngs.x ** 2 + ngs.y ** 2) / r1 ** 2
    q = ngs.IfPos(ss, ss ** 4, 0)
    dq = ngs.IfPos(ss, -8 * ss ** 3 / r1 ** 2, 0)
    gq = ngs.CF((dq * ngs.x, dq * ngs.y))
    E = strain(U1, U2)
    S = sigma(E, MU)
    e33 = -NU / (1 - NU) * (E[0, 0] + E[1, 1]) + beta * MU / 2  # (2.8)
    vol = NU * (1 - 2 * NU) / (1 - NU) ** 2 * (E[0, 0] + E[1, 1] + MU / 2) ** 2
    phi = E[0, 0] ** 2 + E[1, 1] ** 2 + 2 * E[0, 1] ** 2 + e33 ** 2 + vol - MU * conc(E, MU)  # (3.7)
    du = ngs.CF((ngs.grad(U1)[0], ngs.grad(U2)[0]))
    integrand = ngs.InnerProduct(S * du, gq) - phi * gq[0] + q * conc(E, MU) * ngs.grad(MU)[0]
    with ngs.TaskManager():
        J = 2 * ngs.Integrate(integrand, mesh, order=2 * pu + 4)
        if lc:  # (5.7): -phi_c dq/dx1 + q zeta dmu/dx1 on the ligament (of the whole crack: not doubled)
            delta = 2 * U2
            phic = delta ** 2 / (2 * lc) - MU * delta
            J += ngs.Integrate(-phic * gq[0] + q * delta * ngs.grad(MU).Trace()[0], mesh, ngs.BND,
                                   order=2 * pu + 4, definedon=mesh.Boundaries("ligament"))
        J_domain = J
        if lc:  # J*_tip = k delta_f^2/2 - delta_f mu_tip (5.8), the paper's J* with a zone
            tip = mesh(0.0, 0.0)
            delta_f = 2 * U2(tip)
            J = delta_f ** 2 / (2 * lc) - delta_f * MU(tip)
    times["post_s"] = time.perf_counter() - t0
    return {"J_over_Je": J / (4 * EPS ** 2), "J_domain_over_Je": J_domain / (4 * EPS ** 2), "ndof": fes.ndof,
            "newton_iterations": iterations, **times}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--Pe", type=float, required=True)
    parser.add_argument("--lc", type=float, default=None, help="l_c/h of a permeable zone (default: none)")
    parser.add_argument("--order", type=int, default=3, help="order p of mu; u has p + 1 (p + 2 with the zone)")
    parser.add_argument("--inverse", default="umfpack")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    out = solve(args.Pe, lc=args.lc, order=args.order, inverse=args.inverse)
    print(json.dumps(out) if args.json else f"J*/J_e = {out['J_over_Je']:.10f} ({out['ndof']} dofs)")


if __name__ == "__main__":
    main()
