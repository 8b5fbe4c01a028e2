"""Cost and convergence of the cohesive-zone strip (Section 5).

1. Time of the nonlinear (permeable, immersed) solve at Pe = 1e6, l_c/h = 1e-5,
   eps_inf = 1e-3 with the default discretisation (goal: at most 20 s here).
2. Convergence in element order at Pe = 1e4, immersed, l_c/h = 1e-5: J*_tip/J_e,
   the domain J*/J_e and delta_f/(h eps_inf) for orders 3..8.
3. The smallest lengths at once: l_c/h = 1e-6 with Pe = 1e7 (l_ss/h = 1e-7).

    OPENBLAS_NUM_THREADS=1 python benchmarks/archive/cohesive.py
"""

from __future__ import annotations

import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import ngcrack as nc


def timed(problem, disc=None):
    t0 = time.perf_counter()
    r = nc.solve(problem, disc, snapshot=False, keep_solution=False)
    return r, time.perf_counter() - t0


def main():
    print("1. nonlinear solve, Pe = 1e6, l_c/h = 1e-5, immersed (permeable zone)")
    problem = nc.StripProblem(peclet=1e6, cohesive_length=1e-5)
    timed(problem)  # warm-up
    r, wall = timed(problem)
    print(f"   J*_tip/J_e = {r.J_over_Je:.6f}, domain {r.J_domain_over_Je:.6f}, "
          f"Newton iterations {r.newton_iterations}, ndof {r.ndof}, wall {wall:.2f} s "
          f"(solve {r.timings['solve_s']:.2f} s)")

    print("2. order convergence, Pe = 1e4, l_c/h = 1e-5, immersed")
    print("   | order | ndof | J*_tip/J_e | domain J*/J_e | delta_f/(h eps) | Newton | wall s |")
    print("   |---|---|---|---|---|---|---|")
    previous = None
    for order in range(3, 9):
        r, wall = timed(nc.StripProblem(peclet=1e4, cohesive_length=1e-5), nc.Discretization(order=order))
        step = "" if previous is None else f" (step {abs(r.J_over_Je - previous):.1e})"
        previous = r.J_over_Je
        print(f"   | {order} | {r.ndof} | {r.J_over_Je:.8f}{step} | {r.J_domain_over_Je:.8f} | "
              f"{r.delta_tip_norm:.7f} | {r.newton_iterations} | {wall:.2f} |")

    print("3. l_c/h = 1e-6 and l_ss/h = 1e-7 at once (Pe = 1e7), both faces")
    for faces in ("immersed", "not-immersed"):
        r, wall = timed(nc.StripProblem(peclet=1e7, cohesive_length=1e-6, faces=faces))
        print(f"   {faces:12s} J*_tip/J_e = {r.J_over_Je:.6f}, domain {r.J_domain_over_Je:.6f}, "
              f"spread {r.J_spread:.1e}, ndof {r.ndof}, {wall:.2f} s, flags {r.flags}")


if __name__ == "__main__":
    main()
