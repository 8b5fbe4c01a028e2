"""The SUPG term of the finite-strain gel strip and its mesh where l_ss < h (Pe > 1): the strong
residual it weights is the solvent balance of the weak form integrated by parts (so the term is
consistent), the crack face gets the linear strip's layers, and at small strain the gel strip at
Pe = 1e3 is the linear strip at the gel's nu.  Tolerances from benchmarks/gel_strip_study.py
(docs/notes/gel.md, "Fast cracks")."""

from __future__ import annotations

import pytest

from ngcrack.physics.gel import GelLaw

GEL = GelLaw(N_Omega=1e-3, chi=0.2)


@pytest.mark.unit
@pytest.mark.parametrize("condition", ["stress", "strain"])
def test_the_strong_residual_is_the_weak_balance_integrated_by_parts(condition):
    """For smooth fields and a bubble w: int R w dA = int (Pe (det Fs - 1) w,1 + J . Grad w) dA (the
    weak residual of the balance),
    R = -Pe d(det Fs)/dX1 - Div J of gel_forms.transport_residual; a term of Div J left out (the
    Hessian of mu, the gradient of Cs^-1 or of m, or lam3's gradient in plane stress) breaks it."""
    ngs = pytest.importorskip("ngsolve")
    from ngcrack.physics.gel_forms import plane_state, residual, transport_residual

    mesh = ngs.Mesh(ngs.unit_square.GenerateMesh(maxh=0.3))
    x, y = ngs.x, ngs.y

    def field(cf, space):
        gf = ngs.GridFunction(space)
        gf.Set(cf)
        return gf

    h1 = ngs.H1(mesh, order=4)
    u = (field(0.1 * x * y + 0.05 * y * y - 0.03 * x * x * y, h1),
         field(0.08 * x * x - 0.05 * x * y + 0.02 * y ** 3, h1))
    mu = field(0.3 * x * x * y - 0.1 * y + 0.2 * x ** 3, h1)
    z = field(0.05 * x * y - 0.03 * y * y, ngs.L2(mesh, order=3)) if condition == "stress" else None
    w = field(x * (1 - x) * y * (1 - y) * (1 + x), ngs.H1(mesh, order=5))
    zero = field(0.0, h1)
    pe = 7.0
    strong = ngs.Integrate(transport_residual(GEL, condition, pe, u, mu, z) * w, mesh, order=20)
    weak = ngs.Integrate(residual(GEL, condition, pe, plane_state(GEL, u, mu, z), (zero, zero), w), mesh, order=20)
    assert abs(strong) > 1e-3
    assert strong == pytest.approx(weak, rel=1e-9)  # measured 6e-13


def _face_layer(mesh):
    """The height of the thinnest element on the crack face over -1.5 < X1 < -0.5."""
    import ngsolve as ngs
    import numpy as np
    xy = np.asarray(mesh.ngmesh.Coordinates())
    heights = []
    for el in mesh.Elements(ngs.VOL):
        v = xy[[vertex.nr for vertex in el.vertices]]
        if np.sum(np.abs(v[:, 1]) < 1e-14) >= 2 and v[:, 0].max() < -0.5 and v[:, 0].min() > -1.5:
            heights.append(v[:, 1].max())
    return min(heights)


@pytest.mark.unit
def test_a_fast_crack_gets_the_face_layers_and_a_deeper_tip():
    """Pe = 1e3 (l_ss = 1e-3 h): the crack face is layered down to about wake_depth l_ss (measured
    4.8e-5 h) and the tip refined to tip_depth l_ss (8 levels); at Pe = 1, or with wake = "off", the face
    elements are the core's (0.15 h) and the tip keeps its 4 levels."""
    pytest.importorskip("ngsolve")
    from ngcrack.models.gel_strip import GelDiscretization, GelStripProblem, gel_strip_mesh

    fast = GelStripProblem(law=GEL, stretch=1.1, peclet=1e3)
    disc = GelDiscretization()
    l_ss = fast.diffusion_length
    assert disc.resolved_tip_levels(l_ss) == 8 and disc.resolved_wake_levels(l_ss) == 5
    assert _face_layer(gel_strip_mesh(fast, disc)) < 1e-4
    assert _face_layer(gel_strip_mesh(fast, GelDiscretization(wake="off"))) > 0.1
    slow = GelStripProblem(law=GEL, stretch=1.1, peclet=1.0)
    assert disc.resolved_tip_levels(1.0) == 4 and disc.resolved_wake_levels(1.0) == 0
    assert _face_layer(gel_strip_mesh(slow, disc)) > 0.1
    with pytest.raises(ValueError, match="wake"):
        GelDiscretization(wake="on")


@pytest.mark.unit
@pytest.mark.parametrize("condition", ["stress", "strain"])
def test_at_small_strain_the_gel_supg_term_is_the_linear_strips(condition):
    """Fields delta (U, MU) with delta = 1e-8 (and, in plane stress, z = delta eps33 of the linear law):
    the gel's SUPG integrand over delta is the linear law's of (U, MU) at the gel's nu, to O(delta)."""
    ngs = pytest.importorskip("ngsolve")
    from ngcrack.physics.forms import strain
    from ngcrack.physics.gel_forms import GelFormulation
    from ngcrack.physics.law import plane_law

    mesh = ngs.Mesh(ngs.unit_square.GenerateMesh(maxh=0.3))
    x, y = ngs.x, ngs.y
    h1 = ngs.H1(mesh, order=4)

    def field(cf, space=h1):
        gf = ngs.GridFunction(space)
        gf.Set(cf)
        return gf

    shapes = {"u1": x * y + 0.5 * y * y - 0.3 * x * x * y, "u2": 0.8 * x * x - 0.5 * x * y + 0.2 * y ** 3,
              "mu": 3 * x * x * y - y + 2 * x ** 3}
    linear = plane_law(GEL.nu, condition)
    big = {name: field(cf) for name, cf in shapes.items()}
    delta = 1e-8
    small = {name: field(delta * cf) for name, cf in shapes.items()}
    if condition == "stress":
        small["z"] = field(delta * linear.eps33(strain(big["u1"], big["u2"]), big["mu"]), ngs.L2(mesh, order=3))
    w = {"mu": field(x * (1 - x) * y * (1 - y))}
    pe, tau = 30.0, ngs.CF(0.01)
    gel = ngs.Integrate(GelFormulation(GEL, condition).stabilisation(small, w, pe, tau), mesh, order=16) / delta
    reference = ngs.Integrate(linear.stabilisation(big, w, pe, tau), mesh, order=16)
    assert abs(reference) > 1e-2
    assert gel == pytest.approx(reference, rel=1e-6)  # 1.6e-5 at delta = 1e-6: O(delta)


@pytest.mark.slow
@pytest.mark.verification
def test_a_fast_crack_at_small_strain_is_the_linear_strip():
    """Pe = 1e3, plane stress, immersed, sharp tip, order 5 (SUPG, the face layers, 8 tip levels): the
    eps -> 0 limit of J*/J_e (from lam = 1 + 1e-4 and 1 + 2e-4) is the linear strip's at the gel's nu
    (measured +2e-5 against the linear strip at order 7, 0.8310719; order 6 gives 0.8310745), and the
    finite-strain slope is about -0.7 (measured -0.68; it grows with Pe: docs/notes/gel.md)."""
    import ngcrack
    from ngcrack.models.gel_strip import GelDiscretization, GelStripProblem, solve_gel_strip

    values = [solve_gel_strip(GelStripProblem(law=GEL, stretch=1 + eps, peclet=1e3),
                              GelDiscretization(order=5, tip_levels=8)).J_over_Je for eps in (1e-4, 2e-4)]
    limit, slope = 2 * values[0] - values[1], (values[1] - values[0]) / 1e-4
    linear = ngcrack.solve(ngcrack.StripProblem(peclet=1e3, poisson_ratio=GEL.nu), ngcrack.Discretization(order=6))
    assert limit == pytest.approx(linear.J_over_Je, abs=5e-5)
    assert -1.0 < slope < -0.4
