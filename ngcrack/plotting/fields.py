"""Pictures of the fields near the crack tip with matplotlib, and VTK export for ParaView.

::

    import ngcrack as nc
    result = nc.solve(nc.StripProblem(peclet=10.0))          # keep_solution=True (default)
    fig = nc.plot_tip_fields(result)                         # mu, c, sigma22 on (log10 r, theta)
    fig = nc.plot_tip_fields(result, log_r=False, r_max=1.0, mesh=True)   # (x1, x2) near the tip
    nc.export_vtk(result, "pe10")                            # pe10.vtu for ParaView

The fields are evaluated from the high-order solution (``result.solution``, kept by
:func:`ngcrack.solve`; a result read from a file is rebuilt with
:func:`ngcrack.io.results.restore_solution`), normalised as
:data:`ngcrack.result.FIELD_NORMALISATION` says: mu/(Omega G eps_inf),
Omega (c - c0)/eps_inf (2.9), sigma_ab/(G eps_inf) (2.10) for the strip (by K_e for the
crack-tip model, :data:`ngcrack.result.TIP_FIELD_NORMALISATION`).

The log-r map follows the paper's near-tip plots (Figs. 4, 5, 7: log scale in r): the
upper half plane 0 <= theta <= pi (the fields of mode I are symmetric about the crack
line) drawn over (log10 r, theta), so that the singular and boundary-layer structure
at r << h and the far field at r ~ h are seen at once.  The J* domains are drawn as the
support circles r = r1 of the weights q = (1 - r^2/r1^2)^4 of the domain integral (3.6)
(:mod:`ngcrack.physics.jintegral`; radii ``result.jintegral_radii``).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..models.registry import model_of

__all__ = ["FIELD_LABELS", "TIP_FIELD_LABELS", "FIELD_WORDS", "sample_polar", "sample_cartesian", "plot_tip_fields",
           "export_vtk", "VTK_FIELDS"]

FIELD_LABELS = {
    "u1": r"$u_1/(h\varepsilon_\infty)$",
    "u2": r"$u_2/(h\varepsilon_\infty)$",
    "mu": r"$\mu/(\Omega G\varepsilon_\infty)$",
    "c": r"$\Omega(c-c_0)/\varepsilon_\infty$",
    "sigma11": r"$\sigma_{11}/(G\varepsilon_\infty)$",
    "sigma22": r"$\sigma_{22}/(G\varepsilon_\infty)$",
    "sigma12": r"$\sigma_{12}/(G\varepsilon_\infty)$",
}
"""Axis labels of the strip's normalised fields (:data:`ngcrack.result.FIELD_NORMALISATION`)."""

VTK_FIELDS = ("u", "mu", "c", "sigma11", "sigma22", "sigma12", "J_density")
"""The point fields :func:`export_vtk` writes (u a 3-vector (u1, u2, 0), so that ParaView's
Warp By Vector and Glyph filters take it as a vector; all normalised by eps_inf, or
K_e for the crack-tip model; ``J_density`` is the integrand of the J* domain integral (3.6)
with the weight of the smallest J* domain, normalised by J_e)."""

VTK_FIELDS_3D = ("sigma33", "sigma13", "sigma23")
"""The point fields :func:`export_vtk` adds for the 3D sheet (u is then (u1, u2, u3))."""

_NUDGE = 1e-9
SINGULAR = ("c", "sigma11", "sigma22", "sigma12")
"""Fields singular like r^(-1/2) at the tip, (4.1), (4.6)."""


def _solution(result) -> dict:
    """The live solution of ``result``, rebuilt from its field snapshot when it has none."""
    sol = result.solution
    if isinstance(sol, dict) and sol.get("gfu") is not None and sol.get("mesh") is not None:
        return sol
    if result.fields is not None and result.fields.mesh_vol:
        from ..io.results import restore_solution

        result.solution = restore_solution(result)
        return result.solution
    raise ValueError("the result carries neither a live solution nor a field snapshot: solve with "
                     "keep_solution=True (the default) or snapshot=True")


def _scale(result) -> float:
    """The loading the fields are divided by (the model's ``scale``: eps_inf or K_e)."""
    return model_of(result.problem).field_scale(result.problem)


def _cfs(sol) -> dict:
    from ..analysis.evaluation import field_functions

    return field_functions(sol)


def _default_r_max(result) -> float:
    if not model_of(result.problem).lengths_in_h:  # the crack-tip model: inside its disc
        return 0.9 * result.discretization.radius
    return 0.95  # inside the strip (the top grip is at x2 = h = 1)


def _default_r_min(result) -> float:
    """The depth of the geometric tip refinement: below it the mesh no longer resolves r."""
    depth = getattr(result.discretization, "tip_depth", 1e-3)
    if not model_of(result.problem).lengths_in_h:
        return depth
    return depth * min(1.0, result.problem.diffusion_length)


def _evaluate(result, names, x, y) -> dict:
    from ..fem.sampling import locate_points

    sol = _solution(result)
    cfs = _cfs(sol)
    unknown = [n for n in names if n not in cfs]
    if unknown:
        raise ValueError(f"unknown field {unknown[0]!r}; choose from {', '.join(cfs)}")
    x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    pts = locate_points(sol["mesh"], x.ravel(), y.ravel())
    scale = _scale(result)
    return {n: cfs[n](pts).ravel().reshape(x.shape) / scale for n in names}


def sample_polar(result, names=("mu", "c", "sigma22"), *, r_min=None, r_max=None, n_r: int = 90,
                 n_theta: int = 61) -> dict:
    """Fields on a polar grid around the tip: ``r`` log-spaced from ``r_min`` to ``r_max``
    (in h; l_ss for the crack-tip model), ``theta`` from 0 (ligament) to pi (crack face).

    Returns ``{"r": (n_r,), "theta": (n_theta,), name: (n_theta, n_r), ...}``, normalised
    as the module docstring says.
    """
    r_min = _default_r_min(result) if r_min is None else float(r_min)
    r_max = _default_r_max(result) if r_max is None else float(r_max)
    if not 0 < r_min < r_max:
        raise ValueError(f"need 0 < r_min < r_max, got r_min = {r_min!r}, r_max = {r_max!r}")
    r = np.geomspace(r_min, r_max, n_r)
    theta = np.linspace(0.0, math.pi, n_theta)
    th = np.clip(theta, _NUDGE, math.pi - _NUDGE)
    R, T = np.meshgrid(r, th)
    out = {"r": r, "theta": theta}
    out.update(_evaluate(result, names, R * np.cos(T), R * np.sin(T)))
    return out


def sample_cartesian(result, names=("mu", "c", "sigma22"), *, r_max=None, n: int = 121) -> dict:
    """Fields on the square -r_max <= x1, x2 <= r_max around the tip (x2 < 0 by the mode-I
    symmetry: u2, sigma12 change sign, the other fields are even in x2).

    Returns ``{"x1": (n,), "x2": (n,), name: (n, n), ...}``.
    """
    r_max = _default_r_max(result) if r_max is None else float(r_max)
    x1 = np.linspace(-r_max, r_max, n)
    x2 = np.linspace(-r_max, r_max, n)
    X, Y = np.meshgrid(x1, x2)
    upper = np.maximum(np.abs(Y), _NUDGE * r_max)
    values = _evaluate(result, names, X, upper)
    odd = {"u2", "sigma12"}
    for name in names:
        if name in odd:
            values[name] = np.where(Y < 0, -values[name], values[name])
    out = {"x1": x1, "x2": x2}
    out.update(values)
    return out


def _levels(values, n):
    """Contour levels at round values (1, 2, 2.5 or 5 times a power of ten) over the 1st-99th
    percentile (singular fields would swamp the rest), about ``n`` of them."""
    from matplotlib.ticker import MaxNLocator

    finite = values[np.isfinite(values)]
    lo, hi = np.percentile(finite, [1, 99])
    if not hi > lo:
        lo, hi = float(finite.min()), float(finite.max()) + 1e-12
    levels = MaxNLocator(nbins=max(2, n - 1), steps=[1, 2, 2.5, 5, 10]).tick_values(lo, hi)
    inside = levels[(levels >= lo - 1e-12 * abs(hi - lo)) & (levels <= hi + 1e-12 * abs(hi - lo))]
    return inside if len(inside) >= 2 else np.linspace(lo, hi, n)


FIELD_WORDS = {"u1": "displacement along the crack", "u2": "opening displacement",
               "mu": "solvent chemical potential", "c": "solvent concentration change",
               "sigma11": "stress along the crack line", "sigma22": "opening stress", "sigma12": "shear stress"}
"""The panel titles of :func:`plot_tip_fields`, in words (the symbols label the colour bars)."""

PHYSICAL_LABELS = {"u1": (r"$u_1$", "length"), "u2": (r"$u_2$", "length"), "mu": (r"$\mu/\Omega$", "Pa"),
                   "c": (r"$\Omega(c-c_0)$", ""), "sigma11": (r"$\sigma_{11}$", "Pa"),
                   "sigma22": (r"$\sigma_{22}$", "Pa"), "sigma12": (r"$\sigma_{12}$", "Pa")}
"""Colour-bar labels and units of the strip's fields in physical units (with a material)."""


TIP_FIELD_LABELS = {
    "u1": r"$u_1 G/(K_e\sqrt{l})$",
    "u2": r"$u_2 G/(K_e\sqrt{l})$",
    "mu": r"$\mu\sqrt{l}/(\Omega K_e)$",
    "c": r"$\Omega(c-c_0)G\sqrt{l}/K_e$",
    "sigma11": r"$\sigma_{11}\sqrt{l}/K_e$",
    "sigma22": r"$\sigma_{22}\sqrt{l}/K_e$",
    "sigma12": r"$\sigma_{12}\sqrt{l}/K_e$",
}
"""Labels of the crack-tip model's fields (:data:`ngcrack.result.TIP_FIELD_NORMALISATION`),
l = l_ss (l_c with a cohesive zone)."""


def _unit(result) -> str:
    if model_of(result.problem).lengths_in_h:
        return "h"
    return "l_c" if result.problem.lc_over_lss is not None else "l_{ss}"


def _label(result, name):
    if not model_of(result.problem).lengths_in_h:
        return TIP_FIELD_LABELS.get(name, name).replace("{l}", "{" + _unit(result) + "}")
    return FIELD_LABELS.get(name, name)


def _physical(result, material):
    """(h in m, G eps_inf in Pa, eps_inf) of the strip ``result`` for ``material`` (an
    :class:`ngcrack.studies.units.Experiment`); ``None`` without one."""
    if material is None:
        return None
    if not model_of(result.problem).lengths_in_h:
        raise ValueError("material: physical units are drawn for the strip (the crack-tip model has no h)")
    eps = result.problem.applied_strain
    return material.h, material.material.shear_modulus * eps, eps


def _diffusion_length(result) -> float:
    """l_ss = D/adot in the plot's length unit (h for the strip; l_ss or l_c for the crack-tip model)."""
    if model_of(result.problem).lengths_in_h:
        return result.problem.diffusion_length
    lc = result.problem.lc_over_lss
    return 1.0 if lc is None else 1.0 / lc


def plot_tip_fields(result, names=("mu", "c", "sigma22"), *, log_r: bool = True, r_min=None, r_max=None,
                    jdomains: bool = True, mesh: bool = False, levels: int = 21, n: int = 90,
                    cmap: str = "viridis", singular_weight: bool | None = None, material=None):
    """Contours of ``names`` (default mu, c, sigma22) near the tip, one panel each, a figure
    6.5 in wide (:data:`ngcrack.plotting.style.PAGE_WIDTH`) for print.

    ``log_r=True`` (the default): a map over (r, theta) with r on a log axis, from ``r_min`` to
    ``r_max`` (defaults: the tip refinement depth, 1e-3 min(h, l_ss), and 0.95 h), the paper's log
    scale in r, theta in degrees from the ligament (0) to the crack face (180); ``log_r=False``:
    the plane (x1, x2) within ``r_max`` of the tip, with the crack face drawn and, with
    ``mesh=True``, the mesh edges.  ``jdomains`` draws the support circles r = r1 of the J*
    weights (3.6) (``result.jintegral_radii``, dashed); the diffusion length l_ss = D/adot (3.2)
    is marked (dotted) where it lies in the picture.  Colour levels are round values spanning the
    1st to 99th percentile of each field (the singular sigma22 and c would swamp the rest), values
    beyond are drawn in the end colours.  ``singular_weight`` (default: on the log-r map)
    multiplies the fields that are singular like r^(-1/2) at the tip (c (4.6) and the stresses
    (4.1)) by sqrt(2 pi r/h), so that the map shows their angular functions (sqrt(2 pi r)
    sigma22 -> K_I f22(theta), (4.2)-(4.4)) instead of the singularity.  ``material`` (an
    :class:`ngcrack.studies.units.Experiment`, strip only): lengths in mm or um, stresses and
    mu/Omega in kPa at the problem's applied strain, the crack speed adot = Pe D/h in the title.
    Panel titles name the fields in words, the colour bars carry their normalised symbols.
    Returns the matplotlib ``Figure``.
    """
    import matplotlib
    import matplotlib.pyplot as plt
    from matplotlib.ticker import FixedLocator, MaxNLocator, ScalarFormatter

    from .style import PAGE_WIDTH, RC, length_scale, quantity, round_log_axis

    if getattr(result.problem, "law", None) is not None:
        raise ValueError("result: a finite-strain gel result; draw its tip with ngcrack.plot_gel_tip")
    names = tuple(names)
    physical = _physical(result, material)
    radii = [r for r in result.jintegral_radii] if jdomains else []
    unit = _unit(result)
    lss = _diffusion_length(result)
    if physical is None:
        to_length, length_label = 1.0, (unit if unit == "h" else f"${unit}$")
        axis_unit = rf"$/{unit}$"
    else:
        largest = (r_max if r_max is not None else _default_r_max(result)) * physical[0]
        name, factor = length_scale(largest)
        to_length, length_label, axis_unit = physical[0] * factor, name, f" ({name})"
    with matplotlib.rc_context(RC | {"axes.titlesize": 8.5}):
        width = PAGE_WIDTH if len(names) > 1 else PAGE_WIDTH / 2
        fig, axes = plt.subplots(1, len(names), figsize=(width, 3.1 if log_r else 3.3), squeeze=False,
                                 layout="constrained", sharey=True)
        axes = axes.ravel()
        weight = log_r and (True if singular_weight is None else singular_weight)

        def colour_label(name, pressure_unit):
            if physical is None:
                label = _label(result, name) + (f" ({pressure_unit})" if pressure_unit else "")
            else:
                symbol, what = PHYSICAL_LABELS.get(name, (name, ""))
                what = length_label if what == "length" else pressure_unit
                label = symbol + (f" ({what})" if what else "")
            if weight and name in SINGULAR:
                label = rf"$\sqrt{{2\pi r/{unit}}}\,$" + label
            return label

        def scaled(name, values):
            """The field in the units drawn and the unit of a stress (Pa, kPa or MPa by its size);
            a field of size below 1e-2 or above 1e4 is drawn in units of a power of ten."""
            unit = ""
            if physical is not None:
                h, stress, eps = physical
                if name in ("u1", "u2"):
                    values = values * eps * to_length
                elif name == "c":
                    values = values * eps
                else:
                    values = values * stress
                    big = float(np.nanpercentile(np.abs(values), 99))
                    factor, unit = next(((f, u) for f, u in ((1e6, "MPa"), (1e3, "kPa")) if big >= f), (1.0, "Pa"))
                    values = values / factor
            big = float(np.nanpercentile(np.abs(values), 99))
            if big > 0 and not 1e-2 <= big < 1e4:
                power = math.floor(math.log10(big))
                values = values / 10.0 ** power
                unit = rf"$10^{{{power}}}$ {unit}".strip()
            return values, unit

        if log_r:
            data = sample_polar(result, names, r_min=r_min, r_max=r_max, n_r=n,
                                n_theta=max(31, 2 * (n // 3) + 1))
            r, th = data["r"] * to_length, np.degrees(data["theta"])
        else:
            data = sample_cartesian(result, names, r_max=r_max, n=n)
            X, Y = np.meshgrid(data["x1"] * to_length, data["x2"] * to_length)
            rm = data["x1"][-1]
        for ax, name in zip(axes, names):
            values = data[name]
            if log_r and weight and name in SINGULAR:
                values = values * np.sqrt(2 * math.pi * data["r"])[None, :]
            values, pressure_unit = scaled(name, values)
            lv = _levels(values, levels)
            if log_r:
                cs = ax.contourf(r, th, values, levels=lv, cmap=cmap, extend="both")
                for r1 in radii:
                    if data["r"][0] <= r1 <= data["r"][-1]:
                        ax.axvline(r1 * to_length, color="w", ls="--", lw=0.9)
                if data["r"][0] <= lss <= data["r"][-1]:
                    ax.axvline(lss * to_length, color="tab:red", ls=":", lw=1.3)
                    ax.text(lss * to_length / 1.25, 172, r"$l_{ss}$", color="tab:red", ha="right", va="top",
                            fontsize=7.5, bbox={"fc": "white", "ec": "none", "alpha": 0.75, "pad": 1.0})
                ax.set_xscale("log")
                round_log_axis(ax.xaxis, r[0], r[-1], powers=physical is None)
                ax.set_ylim(0, 180)
                ax.yaxis.set_major_locator(FixedLocator([0, 45, 90, 135, 180]))
                ax.set_xlabel(rf"distance from the tip $r${axis_unit}")
            else:
                cs = ax.contourf(X, Y, values, levels=lv, cmap=cmap, extend="both")
                if mesh and result.fields is not None:
                    pts, tri = result.fields.points, result.fields.triangles
                    near = np.all(np.abs(pts[tri]).max(axis=2) < 1.2 * rm, axis=1)
                    for sign in (1, -1):
                        ax.triplot(pts[:, 0] * to_length, sign * pts[:, 1] * to_length, tri[near], color="k",
                                   lw=0.2, alpha=0.5)
                ax.plot([-rm * to_length, 0], [0, 0], color="k", lw=2.0)  # the crack
                t = np.linspace(0, 2 * math.pi, 200)
                for r1 in radii:
                    if r1 <= rm * 1.5:
                        ax.plot(r1 * to_length * np.cos(t), r1 * to_length * np.sin(t), color="w", ls="--",
                                lw=0.9)
                if lss <= rm:
                    ax.plot(lss * to_length * np.cos(t), lss * to_length * np.sin(t), color="tab:red", ls=":",
                            lw=1.3)
                ax.set_xlim(-rm * to_length, rm * to_length)
                ax.set_ylim(-rm * to_length, rm * to_length)
                ax.set_aspect("equal")
                # no ticks at the ends: the neighbouring panels' end labels would touch
                ax.xaxis.set_major_locator(MaxNLocator(4, steps=[1, 2, 2.5, 5, 10], prune="both"))
                ax.yaxis.set_major_locator(MaxNLocator(4, steps=[1, 2, 2.5, 5, 10]))
                ax.set_xlabel(rf"$x_1${axis_unit}" if physical else rf"$x_1/{unit}$")
            bar = fig.colorbar(cs, ax=ax, orientation="horizontal", location="bottom", aspect=25, pad=0.02)
            ticks = MaxNLocator(4, steps=[1, 2, 2.5, 5, 10]).tick_values(lv[0], lv[-1])
            span = lv[-1] - lv[0]
            bar.set_ticks(FixedLocator([v for v in ticks if lv[0] - 1e-9 * span <= v <= lv[-1] + 1e-9 * span]))
            if isinstance(bar.formatter, ScalarFormatter):
                bar.formatter.set_powerlimits((-2, 3))
            bar.set_label(colour_label(name, pressure_unit))
            ax.set_title(FIELD_WORDS.get(name, name))
        if log_r:
            axes[0].set_ylabel("angle $\\theta$ (°)\n0: ligament, 180: crack face")
        else:
            axes[0].set_ylabel(rf"$x_2${axis_unit}" if physical else rf"$x_2/{unit}$")
        problem = result.problem
        if model_of(problem).lengths_in_h:
            what = f"Fields near the crack tip at Pe = {problem.peclet:g}"
            if physical is not None:
                speed = problem.peclet * material.D / material.h
                what += f" (crack speed {quantity(speed, 'm/s')}, h = {quantity(material.h, 'm')})"
        else:
            what = "Fields near the crack tip (crack-tip model)"
        lines = [f"{what}, {problem.faces.replace('-', ' ')} crack faces, plane {problem.condition}"]
        marks = []
        if radii:
            shown = ", ".join(f"{r1 * to_length:g}" for r1 in radii)
            marks.append(f"dashed: J* domains (3.6), r1 = {shown} {length_label}")
        marks.append(r"dotted: diffusion length $l_{ss} = D/\dot a$" + ("" if physical is None else
                                                                      f" = {quantity(lss * physical[0], 'm')}"))
        lines.append("; ".join(marks))
        fig.suptitle("\n".join(lines), fontsize=8)
    return fig


def export_vtk(result, path, *, subdivision: int | None = None) -> Path:
    """Write the fields of ``result`` to a VTK file (``PATH.vtu``) for ParaView.

    Point fields :data:`VTK_FIELDS`: the displacement ``u`` (a 3-component vector with
    u3 = 0 in the 2D models: ParaView's Warp By Vector and Glyph filters take only
    3-component arrays as vectors), ``mu``, ``c``,
    ``sigma11``, ``sigma22``, ``sigma12`` (normalised as :data:`ngcrack.result.FIELD_NORMALISATION`,
    i.e. by eps_inf; by K_e for the crack-tip model) and ``J_density``, the integrand of
    the domain J* (3.6) with the weight q of the smallest J* domain, divided by J_e.  The 3D
    sheet's file has u = (u1, u2, u3) and :data:`VTK_FIELDS_3D` (sigma33, sigma13, sigma23) too.
    NGSolve's ``VTKOutput`` stores vertex values only, so each element is subdivided
    ``subdivision`` times (default: 2 for order >= 3, else 1) to show the high-order
    solution; a picture zoomed to the diffusion length l_ss = h/Pe (or closer to the tip) needs
    ``subdivision >= 4``, with the default 2 the elements' facets show.  A ``.vtu`` suffix of
    ``path`` is optional; returns the path written.  The folder of ``path`` must exist
    (``FileNotFoundError`` naming it otherwise: :func:`ngcrack.io.results.check_folder`).
    """
    if getattr(result.problem, "law", None) is not None:  # the finite-strain gel: on the deformed mesh
        from .gel_fields import export_gel_vtk

        return export_gel_vtk(result, path, subdivision=subdivision)
    import ngsolve as ngs

    from ..io.results import check_folder
    from ..physics.formulation import fields as named_fields
    from ..physics.jintegral import j_integrand, weight

    sol = _solution(result)
    cfs = _cfs(sol)
    scale = _scale(result)
    path = Path(path)
    stem = path.with_suffix("") if path.suffix == ".vtu" else path
    check_folder(path)
    if subdivision is None:
        subdivision = 2 if result.discretization.order >= 3 else 1
    *u, mu = sol["gfu"].components
    dim = len(u)
    displacement = (cfs["u1"], cfs["u2"], cfs["u3"] if dim == 3 else 0.0)
    fields = {"u": ngs.CF(displacement) / scale} | {k: cfs[k] / scale for k in VTK_FIELDS[1:-1]}
    if dim == 3:  # the 3D sheet: the out-of-plane stresses too
        fields |= {k: cfs[k] / scale for k in VTK_FIELDS_3D}
    q, gq = weight(min(result.jintegral_radii), dim=dim)
    problem = result.problem
    J_e = model_of(problem).J_elastic(problem)  # at the problem's loading, which ``scale`` is
    fields["J_density"] = 2.0 * j_integrand(sol["law"], named_fields(sol["law"], sol["gfu"].components), q, gq) / J_e
    names, coefs = list(fields), list(fields.values())
    vtk = ngs.VTKOutput(ma=sol["mesh"], coefs=coefs, names=names, filename=str(stem),
                        subdivision=int(subdivision))
    vtk.Do()
    written = stem.with_name(stem.name + ".vtu")
    if not written.exists():
        raise OSError(f"VTKOutput did not write {written}")
    return written
