"""The finite-strain gel strip in its deformed configuration: a VTK file of its fields on the
deformed mesh (:func:`export_gel_vtk`) and a picture of the blunted crack tip (:func:`plot_gel_tip`).

::

    import ngcrack as nc
    gel = nc.solve(nc.StripProblem(peclet=1.0, law=nc.GelLaw(N_Omega=1e-3, chi=0.2), stretch=1.3),
                   keep_solution=True)
    nc.export_gel_vtk(gel, "gel")            # gel.vtu: the fields on the deformed mesh
    fig = nc.plot_gel_tip(gel)               # the opened tip, coloured by c and sigma22

Where the points are (section 14 of the formulation): the strip is solved in the free-swollen
reference, X the position in the swollen, unloaded strip (lengths swollen, h = 1), Fs = I + Grad u
and F = lam0 Fs from the dry state.  The displacement u is relative to the swollen reference: the
current position is x = X + u in the same (swollen) lengths, h = 1; the dry network's position is
X/lam0.  Both functions draw x = X + u, in units of h (the swollen half height).

The fields are in the units of the gel strip (:mod:`ngcrack.physics.gel_forms`), not divided by
the applied strain as the linear strip's are: u/h, mu_n = (mu - mu0)/(Omega G), c = Omega (c - c0)
= det Fs - 1 (the solvent taken up per swollen volume, 0 in the free-swollen state, negative where
the gel has drained), lam3 = F33 (the thickness stretch; 1 in plane strain), the Cauchy
stresses sigma = s Fs^T/det Fs over G (true stress, per current area) and the energy W~/G per
swollen volume (zero in the free-swollen state).  A result needs its live solution
(``keep_solution=True``): ``result.solution = {"mesh": ..., "gfu": ...}`` of
:func:`ngcrack.models.gel_strip.solve_gel_strip`.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

__all__ = ["GEL_VTK_FIELDS", "GEL_FIELD_WORDS", "GEL_FIELD_LABELS", "gel_field_functions", "export_gel_vtk",
           "notch_radius", "face_height", "sample_gel_tip", "plot_gel_tip"]

GEL_VTK_FIELDS = ("u", "mu", "c", "lam3", "sigma11", "sigma22", "sigma12", "energy")
"""The point fields of :func:`export_gel_vtk`: u = (u1, u2, 0)/h (three components, ParaView's
vectors), mu = mu_n, c = det Fs - 1, lam3 = F33, the Cauchy stresses over G and the energy W~/G."""

GEL_FIELD_WORDS = {"u1": "displacement along the crack", "u2": "opening displacement",
                   "mu": "solvent chemical potential", "c": "solvent concentration change",
                   "lam3": "thickness stretch", "sigma11": "true stress along the crack line",
                   "sigma22": "true opening stress", "sigma12": "true shear stress",
                   "energy": "free energy density"}
"""The panel titles of :func:`plot_gel_tip`, in words."""

GEL_FIELD_LABELS = {"u1": r"$u_1/h$", "u2": r"$u_2/h$", "mu": r"$(\mu-\mu_0)/(\Omega G)$",
                    "c": r"$\Omega(c-c_0) = \det F_s - 1$", "lam3": r"$\lambda_3$",
                    "sigma11": r"$\sigma_{11}/G$", "sigma22": r"$\sigma_{22}/G$", "sigma12": r"$\sigma_{12}/G$",
                    "energy": r"$\tilde W/G$"}
"""The colour-bar labels of :func:`plot_gel_tip` (the fields in units of h and G)."""

PHYSICAL = {"u1": (r"$u_1$", "length"), "u2": (r"$u_2$", "length"), "mu": (r"$(\mu-\mu_0)/\Omega$", "Pa"),
            "c": (r"$\Omega(c-c_0)$", ""), "lam3": (r"$\lambda_3$", ""), "sigma11": (r"$\sigma_{11}$", "Pa"),
            "sigma22": (r"$\sigma_{22}$", "Pa"), "sigma12": (r"$\sigma_{12}$", "Pa"), "energy": (r"$\tilde W$", "Pa")}
"""Colour-bar symbols and units with a material (lengths in mm or um, stresses in Pa or kPa)."""

ODD = ("u2", "sigma12")
"""Fields that change sign under the mirror x2 -> -x2 of mode I (the others are even)."""


def _problem_and_solution(result):
    """(problem, {"mesh", "gfu"}) of a solved gel result; ValueError naming what is missing."""
    problem = getattr(result, "problem", None)
    if problem is None or getattr(problem, "law", None) is None or getattr(problem, "stretch", None) is None:
        raise ValueError("result: not a finite-strain gel result (its problem has no law and stretch)")
    sol = getattr(result, "solution", None)
    if not (isinstance(sol, dict) and sol.get("mesh") is not None and sol.get("gfu") is not None):
        raise ValueError("result: the gel result carries no live solution: solve it with keep_solution=True")
    return problem, sol


def _state(problem, sol, grad_u=None):
    """The PlaneState of the solution; with ``grad_u``, of that Grad u instead of the mesh's."""
    from ..physics.formulation import fields
    from ..physics.gel_forms import GelFormulation, PlaneState, gradient

    named = fields(GelFormulation(problem.law, problem.condition), sol["gfu"].components)
    z = named.get("z")
    import ngsolve as ngs

    lam3 = None if z is None else ngs.exp(z)
    grad = gradient(named["u1"], named["u2"]) if grad_u is None else grad_u(named)
    return named, PlaneState(problem.law, grad, named["mu"], lam3)


def _fields_of(named, state) -> dict:
    """The fields of :data:`GEL_VTK_FIELDS` (u as u1, u2) of a plane state, as CFs: those of
    :meth:`ngcrack.physics.gel_forms.GelFormulation.derived_fields` and the energy."""
    sigma = state.s2 * state.F2.trans / state.d
    return {"u1": named["u1"], "u2": named["u2"], "mu": named["mu"], "c": state.d - 1.0, "lam3": state.lam3,
            "sigma11": sigma[0, 0], "sigma22": sigma[1, 1], "sigma12": sigma[0, 1], "energy": state.energy()}


def gel_field_functions(result, *, current: bool = False) -> dict:
    """The gel's fields (u1, u2, mu, c, lam3, sigma11, sigma22, sigma12, energy) as NGSolve
    CoefficientFunctions of the solution, in the units of the module docstring.

    ``current=False``: to be evaluated on the undeformed mesh (points in the swollen reference X).
    ``current=True``: to be evaluated while the mesh carries the deformation u
    (``mesh.SetDeformation``), where NGSolve's gradients are taken in the current position x:
    Grad u is then rebuilt from g = du/dx as Fs = (I - g)^-1 (x = X + u, so dx/dX = Fs and
    du/dx = (Fs - I) Fs^-1 = I - Fs^-1), and the fields are the same material values.
    """
    import ngsolve as ngs

    from ..physics.gel_forms import gradient

    problem, sol = _problem_and_solution(result)
    if not current:
        return _fields_of(*_state(problem, sol))
    identity = ngs.CF((1.0, 0.0, 0.0, 1.0), dims=(2, 2))

    def grad_u(named):
        g = gradient(named["u1"], named["u2"])  # du/dx on the deformed mesh
        return ngs.Inv(identity - g) - identity
    return _fields_of(*_state(problem, sol, grad_u))


def export_gel_vtk(result, path, *, subdivision: int | None = None, deformed: bool = True) -> Path:
    """Write the gel's fields on the deformed mesh to ``PATH.vtu`` (ParaView).

    The points of the file are the current positions x = X + u (module docstring: X the swollen
    reference, in units of h); the point fields are :data:`GEL_VTK_FIELDS`: ``u`` = (u1, u2, 0)/h
    (ParaView's *Warp By Vector* of -1 times ``u`` shows the reference strip), ``mu`` = mu_n,
    ``c`` = det Fs - 1, ``lam3`` = F33, the Cauchy ``sigma11``, ``sigma22``, ``sigma12`` over G and
    ``energy`` = W~/G, the same values at the same material points as on the undeformed mesh.
    Written by NGSolve's ``VTKOutput`` with the mesh deformed by u (``Mesh.SetDeformation``, unset
    again afterwards); each element is subdivided ``subdivision`` times (default: 2 from order 3
    of mu on, else 1; more to see the tip region at r < 0.01 h).  A ``.vtu`` suffix of ``path`` is
    optional; returns the path written.  The folder must exist (``FileNotFoundError`` naming it:
    :func:`ngcrack.io.results.check_folder`).  Integration points where the gel is inverted (det
    Fs <= 0, a few at a sharp tip) give NaN stresses and energy.  ``deformed=False`` writes the
    same fields on the reference mesh (the points X).
    """
    import ngsolve as ngs

    from ..io.results import check_folder

    problem, sol = _problem_and_solution(result)
    path = Path(path)
    stem = path.with_suffix("") if path.suffix == ".vtu" else path
    check_folder(path)
    if subdivision is None:
        subdivision = 2 if result.discretization.order >= 3 else 1
    mesh, gfu = sol["mesh"], sol["gfu"]
    u1, u2 = gfu.components[0], gfu.components[1]
    deformation = ngs.GridFunction(ngs.VectorH1(mesh, order=u1.space.globalorder))
    for a, component in enumerate((u1, u2)):  # the same H1 space per component: u itself, dof by dof
        deformation.components[a].vec.data = component.vec
    cfs = gel_field_functions(result, current=deformed)
    coefs = {"u": ngs.CF((cfs["u1"], cfs["u2"], 0.0))} | {k: cfs[k] for k in GEL_VTK_FIELDS[1:]}
    if deformed:
        mesh.SetDeformation(deformation)
    try:
        vtk = ngs.VTKOutput(ma=mesh, coefs=list(coefs.values()), names=list(coefs), filename=str(stem),
                            subdivision=int(subdivision))
        vtk.Do()
    finally:
        mesh.UnsetDeformation()
    written = stem.with_name(stem.name + ".vtu")
    if not written.exists():
        raise OSError(f"VTKOutput did not write {written}")
    return written


def _graded(low: float, high: float, n: int, grading: float) -> np.ndarray:
    """``n`` points from ``low`` to ``high`` (low <= 0 <= high), spaced ~ |X|^(1 - 1/grading)
    toward 0 (the tip), with 0 among them."""
    t = np.linspace(-1.0, 1.0, n)
    s = np.sign(t) * np.abs(t) ** grading
    out = np.where(s < 0, -s * low, s * high)
    return np.unique(np.concatenate([out, [0.0]]))


def notch_radius(result) -> float:
    """r_n/h of a gel result's tip (0: a sharp crack): its problem's, or its gel outcome's
    (``result.gel.notch_radius`` of the house's Result, whose problem is a StripProblem)."""
    for owner in (result.problem, getattr(result, "gel", None)):
        value = getattr(owner, "notch_radius", None)
        if value is not None:
            return float(value)
    return 0.0


def face_height(X1, notch_radius: float):
    """The reference crack face X2 = b(X1) of the mesh (:func:`ngcrack.fem.notch_mesh.notched_strip_mesh`):
    0 for a sharp crack; for a notch of radius r_n, r_n behind X1 = -r_n, the quarter circle about
    (-r_n, 0) down to the root at the origin, 0 ahead (the ligament)."""
    X1 = np.asarray(X1, dtype=float)
    rn = float(notch_radius)
    if rn == 0.0:
        return np.zeros_like(X1)
    arc = np.sqrt(np.clip(rn ** 2 - (X1 + rn) ** 2, 0.0, None))
    return np.where(X1 <= -rn, rn, np.where(X1 < 0.0, arc, 0.0))


def _located(mesh, x, y, notch_radius: float):
    """The mesh points at (x, y) and which were found.  A sharp tip: every point
    (:func:`ngcrack.fem.sampling.locate_points`, which finds those of the deep tip grading that
    Netgen misses).  A notch: points on its curved face are nudged up into the gel (1e-9 r_n, then
    1e-6 and 1e-3 r_n for those the curved elements leave outside); the rest are not found."""
    from ..fem.sampling import locate_points

    if notch_radius == 0.0:
        return locate_points(mesh, x, y), np.ones(len(x), dtype=bool)
    y = np.array(y, dtype=float)
    face = y <= face_height(x, notch_radius) + 1e-12
    pts = mesh(x, np.where(face, y + 1e-9 * notch_radius, y))
    for nudge in (1e-6, 1e-3):
        missing = np.flatnonzero((pts["nr"] < 0) & face)
        if missing.size:
            pts[missing] = mesh(x[missing], y[missing] + nudge * notch_radius)
    return pts, pts["nr"] >= 0


def _values(cf, pts, found) -> np.ndarray:
    out = np.full(len(pts), np.nan)
    if found.any():
        out[found] = np.asarray(cf(pts[found])).ravel()
    return out


def sample_gel_tip(result, names=("c", "sigma22"), *, window: float = 0.5, n: int = 161,
                   grading: float = 2.0, material_lines: float | None = None) -> dict:
    """The fields of ``names`` on a grid of material points around the tip and where they are now.

    The grid covers the reference X1 in [-1.3 window, 1.3 window] and X2 from the crack face or
    ligament (:func:`face_height`: 0, or the notch's face) to 1.2 window (in h; the upper half, the
    lower half is its mirror), ``n`` points each way, graded toward the tip and the crack line
    (``grading``: spacing ~ |X|^(1 - 1/grading)).  Returns ``{"X1", "X2"}`` (the reference grid,
    (n2, n1)), ``{"x1", "x2"}`` (the current positions X + u), each name's values (in the units of
    the module docstring, NaN where the gel is inverted), and the crack face (with a notch: its
    face and round end): its reference points (``face_X1``, ``face_X2``) and their current positions
    (``face_x1``, ``face_x2``).  With ``material_lines`` (a spacing in h), ``"lines"``: the current
    positions (x1, x2) of the material lines X2 = k spacing and X1 = k spacing over the grid.
    """
    problem, sol = _problem_and_solution(result)
    cfs = gel_field_functions(result)
    unknown = [k for k in names if k not in cfs]
    if unknown:
        raise ValueError(f"unknown field {unknown[0]!r}; choose from {', '.join(cfs)}")
    if not 0.0 < window <= 1.0:
        raise ValueError(f"window = {window!r} must lie in (0, 1] (h)")
    rn = notch_radius(result)
    top = min(1.2 * window, 1.0)  # the grip is at X2 = h
    X1 = _graded(-1.3 * window, 1.3 * window, n, grading)
    S2 = _graded(0.0, top, 2 * n - 1, grading)  # the negative half collapses onto 0
    S, T = np.meshgrid(X1, S2)
    b = face_height(S, rn)
    XX, YY = S, b + T * (top - b) / top  # from the face (or ligament) up: the grid follows a notch
    mesh = sol["mesh"]
    pts, found = _located(mesh, XX.ravel(), YY.ravel(), rn)
    wanted = dict.fromkeys(("u1", "u2", *names))
    values = {k: _values(cfs[k], pts, found).reshape(XX.shape) for k in wanted}
    out = {"X1": XX, "X2": YY, "x1": XX + values["u1"], "x2": YY + values["u2"]}
    out.update({k: values[k] for k in names})
    face = -np.concatenate([np.geomspace(1.5 * window, 1e-5, 400), [0.0]])  # the tip refinement is finer
    face_X2 = face_height(face, rn)
    fp, ok = _located(mesh, face, face_X2, rn)
    out["face_X1"], out["face_X2"] = face[ok], face_X2[ok]
    out["face_x1"] = face[ok] + _values(cfs["u1"], fp, ok)[ok]
    out["face_x2"] = face_X2[ok] + _values(cfs["u2"], fp, ok)[ok]
    if material_lines:
        lines = [(X1, np.full_like(X1, k * material_lines))
                 for k in range(1, int(top / material_lines + 1e-9) + 1)]
        for k in range(math.ceil(X1[0] / material_lines - 1e-9), math.floor(X1[-1] / material_lines + 1e-9) + 1):
            at = np.full_like(S2, k * material_lines)
            b1 = face_height(at, rn)
            lines.append((at, b1 + S2 * (top - b1) / top))
        out["lines"] = []
        for L1, L2 in lines:
            lp, ok = _located(mesh, L1, L2, rn)
            out["lines"].append((L1[ok] + _values(cfs["u1"], lp, ok)[ok], L2[ok] + _values(cfs["u2"], lp, ok)[ok]))
    return out


def _levels(values, n: int, weights):
    """About ``n`` contour levels at round values over the 1st-99th percentile of the finite values,
    each value counted by its ``weight`` (the area it stands for: the grid is graded to the tip)."""
    from matplotlib.ticker import MaxNLocator

    ok = np.isfinite(values) & (weights > 0)
    order = np.argsort(values[ok])
    v, w = values[ok][order], np.cumsum(weights[ok][order])
    lo, hi = np.interp([0.01 * w[-1], 0.99 * w[-1]], w, v)
    if not hi > lo:
        lo, hi = float(v[0]), float(v[-1]) + 1e-12
    levels = MaxNLocator(nbins=max(2, n - 1), steps=[1, 2, 2.5, 5, 10]).tick_values(lo, hi)
    span = hi - lo
    inside = levels[(levels >= lo - 1e-12 * span) & (levels <= hi + 1e-12 * span)]
    return inside if len(inside) >= 2 else np.linspace(lo, hi, n)


def plot_gel_tip(result, names=("c", "sigma22"), *, window: float = 0.5, n: int = 161, levels: int = 21,
                 cmap: str = "viridis", material_lines: float | None = 0.1, material=None):
    """The blunted crack tip of a solved gel strip, deformed: one panel per field of ``names``
    (default: the solvent concentration change c and the true opening stress sigma22), a figure
    6.5 in wide (:data:`ngcrack.plotting.style.PAGE_WIDTH`) for print.

    Each panel is the current configuration x = X + u (module docstring) over -window <= x1,
    x2 <= window around the undeformed tip (``window`` in h, default 0.5: the opening of the faces
    out to half the strip's height; J/G is 0.2 h at lam = 1.3 and 0.55 h at lam = 1.5), both halves
    (mirrored), coloured by the field (:func:`sample_gel_tip`); the crack faces as they are now in
    black, the undeformed crack (x2 = 0 behind the tip, or a notch's outline) dashed and its tip
    dotted, and with ``material_lines`` (h) the material lines X1, X2 = const at that spacing, thin,
    as the deformation carries them.  Colour
    levels are round values over the 1st to 99th percentile (the tip is singular), values beyond in
    the end colours.  The title gives the stretch, Pe, the condition and the faces in words.
    ``material`` (an :class:`ngcrack.studies.units.Experiment`): lengths in mm or um (its h),
    stresses, mu/Omega and W~ in Pa or kPa (its shear modulus G).  Returns the matplotlib ``Figure``.
    """
    import matplotlib
    import matplotlib.pyplot as plt
    from matplotlib.ticker import FixedLocator, MaxNLocator, ScalarFormatter

    from .style import PAGE_WIDTH, RC, length_scale, quantity

    names = tuple(names)
    problem, _ = _problem_and_solution(result)
    data = sample_gel_tip(result, names, window=window, n=n, material_lines=material_lines)
    if material is None:
        to_length, axis_unit = 1.0, "/h"
    else:
        unit, factor = length_scale(window * material.h)
        to_length, axis_unit = material.h * factor, f" ({unit})"
    law = problem.law
    with matplotlib.rc_context(RC | {"axes.titlesize": 8.5}):
        width = PAGE_WIDTH if len(names) > 1 else PAGE_WIDTH / 2
        fig, axes = plt.subplots(1, len(names), figsize=(width, width / len(names) * 1.28 + 0.55),
                                 squeeze=False, layout="constrained", sharey=True)
        axes = axes.ravel()
        lim = window * to_length
        seen = (np.abs(data["x1"]) <= window) & (data["x2"] <= window)  # the points in the picture
        weights = np.gradient(data["X1"], axis=1) * np.gradient(data["X2"], axis=0) * seen
        for ax, name in zip(axes, names):
            values, unit = data[name], ""
            if material is not None:
                what = PHYSICAL.get(name, (name, ""))[1]
                if what == "length":
                    values = values * to_length
                elif what == "Pa":
                    values = values * material.material.shear_modulus
                    big = float(np.nanpercentile(np.abs(values), 99))
                    factor, unit = next(((f, u) for f, u in ((1e6, "MPa"), (1e3, "kPa")) if big >= f), (1.0, "Pa"))
                    values = values / factor
            lv = _levels(values, levels, weights)
            masked = np.ma.masked_invalid(values)
            for sign in (1.0, -1.0):
                shown = -masked if (sign < 0 and name in ODD) else masked
                cs = ax.contourf(data["x1"] * to_length, sign * data["x2"] * to_length, shown, levels=lv,
                                 cmap=cmap, extend="both")
                for x1, x2 in data.get("lines", []):
                    ax.plot(x1 * to_length, sign * x2 * to_length, color="w", lw=0.35, alpha=0.6)
                ax.plot(data["face_x1"] * to_length, sign * data["face_x2"] * to_length, color="k", lw=1.2)
            for sign in (1.0, -1.0):  # the undeformed crack (a slit, or the notch's outline)
                ax.plot(data["face_X1"] * to_length, sign * data["face_X2"] * to_length, color="k", lw=0.9,
                        ls=(0, (4, 2)))
            ax.plot([0.0], [0.0], marker="o", ms=2.5, color="k")
            ax.set_xlim(-lim, lim)
            ax.set_ylim(-lim, lim)
            ax.set_aspect("equal")
            ax.xaxis.set_major_locator(MaxNLocator(4, steps=[1, 2, 2.5, 5, 10], prune="both"))
            ax.yaxis.set_major_locator(MaxNLocator(5, steps=[1, 2, 2.5, 5, 10]))
            ax.set_xlabel(f"$x_1${axis_unit}")
            bar = fig.colorbar(cs, ax=ax, orientation="horizontal", location="bottom", aspect=25, pad=0.02)
            ticks = MaxNLocator(4, steps=[1, 2, 2.5, 5, 10]).tick_values(lv[0], lv[-1])
            span = lv[-1] - lv[0]
            bar.set_ticks(FixedLocator([v for v in ticks if lv[0] - 1e-9 * span <= v <= lv[-1] + 1e-9 * span]))
            if isinstance(bar.formatter, ScalarFormatter):
                bar.formatter.set_powerlimits((-2, 3))
            if material is None:
                label = GEL_FIELD_LABELS.get(name, name)
            else:
                symbol, what = PHYSICAL.get(name, (name, ""))
                what = axis_unit.strip(" ()") if what == "length" else unit
                label = symbol + (f" ({what})" if what else "")
            bar.set_label(label)
            ax.set_title(GEL_FIELD_WORDS.get(name, name))
        axes[0].set_ylabel(f"$x_2${axis_unit}")
        J = getattr(result, "J_over_Je", None)
        first = (f"The crack tip of the finite-strain gel, deformed: stretch $\\lambda$ = {problem.stretch:g}, "
                 f"Pe = {problem.peclet:g}, plane {problem.condition}, {problem.faces.replace('-', ' ')} crack faces")
        second = (f"gel N$\\Omega$ = {law.N_Omega:g}, $\\chi$ = {law.chi:g} (free swelling $\\lambda_0$ = "
                  f"{law.lam0:.3f}, $\\nu$ = {law.nu:.3f})" + ("" if J is None else f"; $J^*/J_e$ = {J:.4f}"))
        if material is not None:
            second += f"; h = {quantity(material.h, 'm')}, G = {quantity(material.material.shear_modulus, 'Pa')}"
        third = "black: the crack faces now; dashed, dot: the crack and its tip before loading"
        if material_lines:
            third += f"; white: material lines every {material_lines * to_length:g} {axis_unit.strip(' /()')}"
        fig.suptitle("\n".join([first, second, third]), fontsize=8)
    return fig
