"""ngcrack.plotting.figures (the drawing), ngcrack.studies.figures (their points) and
``ngcrack figure``: every figure of the paper draws in quick mode,
with the points it draws (``figNN.json``) checked, not only the files' existence.

The figures share one quick store (module scope), so points that several figures use
are solved once; the CLI test reads the same store.
"""

import json
import math
import re
from types import SimpleNamespace

import numpy as np
import pytest

from ngcrack.cli.main import main
from ngcrack.inputs.discretization import Discretization
from ngcrack.inputs.strip import StripProblem
from ngcrack.physics.limits import closed_form
from ngcrack.plotting import drawing, figures
from ngcrack.studies import figures as figure_data


@pytest.fixture(scope="module")
def context(tmp_path_factory):
    ctx = figures.FigureContext(store=tmp_path_factory.mktemp("figures") / "quick.h5", quick=True)
    yield ctx
    ctx.close()


# How many computed series each quick figure draws (panels x curves): a figure whose
# solves failed or whose data went missing draws fewer, or none.
QUICK_SERIES = {3: 8, 4: 2, 5: 4, 6: 2, 7: 8, 8: 4, 9: 2, 10: 3, 11: 4, 12: 1, 13: 2, 14: 2, 15: 3,
                16: 8, 17: 2}


@pytest.mark.integration
@pytest.mark.parametrize("number", sorted(figures.FIGURES))
def test_figure_quick_draws_its_points(number, context, tmp_path):
    paths = figures.make_figure(number, store=context.store, outdir=tmp_path, ctx=context)
    assert [p.suffix for p in paths] == [".png", ".pdf"]
    for path in paths:
        assert path.stat().st_size > 1000, path
    assert paths[0].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert paths[1].read_bytes()[:5] == b"%PDF-"
    data = json.loads((tmp_path / f"fig{number:02d}.json").read_text())
    assert data["figure"] == number and data["quick"] is True
    assert data["failed"] == 0, "a solve of the figure failed"
    assert len(data["series"]) == QUICK_SERIES[number]
    for s in data["series"]:
        assert len(s["x"]) == len(s["y"]) == len(s["flagged"]) >= 1, s["label"]
        if number != 3:  # Fig. 3 leaves unresolved fits out (NaN); every other series has values
            assert any(v is not None for v in s["y"]), s["label"]
    assert data["legend_overlaps"] == [0] * len(data["legend_overlaps"]), "a legend covers data"
    for text in [data["title"]] + [s["label"] for s in data["series"]]:  # symbols, as in the axes
        plain = re.sub(r"\$[^$]*\$", "", text)
        assert not re.search(r"\b(nu|eps|kappa|Gamma\w*|l_c|l_ss|sqrt|mu_tip)\b", plain), text


def _series(ctx, number, tmp_path):
    figures.make_figure(number, store=ctx.store, outdir=tmp_path, ctx=ctx)
    return json.loads((tmp_path / f"fig{number:02d}.json").read_text())["series"]


@pytest.mark.verification
def test_figure_6_values_between_the_limits(context, tmp_path):
    """J*/J_e of Fig. 6 lies between the slow and fast limits (C.3), (6.2), and rises with Pe."""
    series = _series(context, 6, tmp_path)
    slow, fast = closed_form("J_slow", figure_data.NU), closed_form("J_fast", figure_data.NU)
    for s in series:
        y = np.array(s["y"], dtype=float)
        assert np.all((y > slow - 1e-3) & (y < fast + 1e-3)), (s["label"], y)
        assert np.all(np.diff(y) > 0), (s["label"], y)


@pytest.mark.verification
def test_figure_17_against_the_fast_limit(context, tmp_path):
    """The crack-tip model gives K_I/K_e = 2(1 + nu)/3 (6.2) in plane stress and
    1/(2(1 - nu)) in plane strain; measured at the quick order 2, radius 50 l_ss: 3.0e-3,
    7.5e-4 (stress) and 3.8e-3, 4.1e-3 (strain) off at nu = 0, 0.45."""
    series = {s["label"].split()[-1]: s for s in _series(context, 17, tmp_path)}
    limit = {"stress": lambda nu: 2 * (1 + nu) / 3, "strain": lambda nu: 1 / (2 * (1 - nu))}
    assert sorted(series) == ["strain", "stress"]
    for cond, s in series.items():
        assert len(s["x"]) == 2
        for nu, k in zip(s["x"], s["y"]):
            assert k == pytest.approx(limit[cond](nu), abs=5e-3), (cond, nu)


@pytest.mark.verification
def test_figure_14_is_g_of_6_7(context, tmp_path):
    """Fig. 14 draws g = delta_f/(2 h eps_inf) (6.7): half of the stored delta_tip_norm."""
    from ngcrack.studies.sweep import load_sweep

    series = _series(context, 14, tmp_path)
    rows = {(r["faces"], r["Pe"], r["lc"]): r for r in load_sweep(context.store)
            if r["model"] == "strip" and r.get("lc") is not None and r["strain"] == figure_data.EPS}
    faces = iter(["immersed", "not-immersed"])
    for s in series:
        f = next(faces)
        pe = float(s["label"].split("=")[1])
        for lc, g in zip(s["x"], s["y"]):
            row = rows[f, pe, lc]
            expected = row["g"] if row.get("g") is not None else row["delta_tip_norm"] / 2
            assert g == pytest.approx(expected, rel=1e-12)


@pytest.mark.integration
def test_profiles_start_at_the_innermost_tip_element(context, tmp_path):
    """Figs. 4 and 5 cut the profiles where the mesh stops resolving them."""
    from ngcrack.studies.sweep import load_sweep

    series = {number: _series(context, number, tmp_path) for number in (4, 5)}  # solves into the store
    keys = {r["key"]: r for r in load_sweep(context.store, results=True)}
    h_in = {}
    for row in keys.values():
        if row["result"] is not None and row["model"] == "strip" and row.get("lc") is None:
            h_in[row["Pe"]] = figure_data.innermost_element(row["result"])
    for number in (4, 5):
        for s in series[number]:
            if s["panel"] == 0:
                pe = float(s["label"].split(",")[0].split("=")[1])
                assert min(s["x"]) >= h_in[pe] * (1 - 1e-12), (number, s["label"])
                assert min(s["x"]) < 1.5 * h_in[pe]  # cut there, not further out


@pytest.mark.unit
def test_innermost_element_of_the_default_mesh():
    """Tip size 0.05 h, factor 0.3, levels from tip_depth 1e-3 times the smallest length."""
    at = lambda pe: figure_data.innermost_element(SimpleNamespace(discretization=Discretization(),  # noqa: E731
                                                              problem=StripProblem(peclet=pe)))
    assert at(1.0) == pytest.approx(0.05 * 0.3 ** 4)  # 1e-3 needs 4 levels
    assert at(1e5) == pytest.approx(0.05 * 0.3 ** 13)  # 1e-8 needs 13


@pytest.mark.integration
def test_figures_13_and_14_have_the_fast_cracks_of_the_text(tmp_path):
    lcs, pes = figure_data.lc_grid(figure_data.FigureContext(store=tmp_path / "s.h5"))
    assert {1e5, 1e6} <= set(pes)


@pytest.mark.integration
def test_figure_store_is_reused(tmp_path, monkeypatch):
    """A second drawing of a figure solves nothing: every point comes from the store.

    Counted twice, independently: by the figure's own solve counter and by the store's
    count of computations per point (a re-solve makes it 2); and the second drawing runs
    with a solver that raises, so a re-solve would also fail the figure."""
    import importlib

    from ngcrack.studies.sweep import load_sweep

    sweep_module = importlib.import_module("ngcrack.studies.sweep")  # ngcrack.studies.sweep is also the function

    ctx = figures.FigureContext(store=tmp_path / "fresh.h5", quick=True)
    try:
        figures.make_figure(6, store=ctx.store, outdir=tmp_path, ctx=ctx)
        assert ctx.solved == 4 and ctx.failed == 0  # 2 Pe x 2 faces
        assert [r["computations"] for r in load_sweep(ctx.store)] == [1] * 4

        def no_solve(*args, **kwargs):
            raise AssertionError("solved again")

        monkeypatch.setattr(sweep_module, "solve_point", no_solve)
        figures.make_figure(6, store=ctx.store, outdir=tmp_path, ctx=ctx)
        assert ctx.solved == 0 and ctx.failed == 0
        assert [r["computations"] for r in load_sweep(ctx.store)] == [1] * 4
        data = json.loads((tmp_path / "fig06.json").read_text())
        assert all(v is not None for s in data["series"] for v in s["y"])
    finally:
        ctx.close()


@pytest.mark.integration
def test_figure_with_failed_solves_says_so(tmp_path, monkeypatch):
    """Every solve failing still draws the figure, and its data say so (the smoke test above
    fails on ``failed``)."""
    import importlib

    def broken(*args, **kwargs):
        raise RuntimeError("broken solver")

    monkeypatch.setattr(importlib.import_module("ngcrack.studies.sweep"), "solve_point", broken)
    ctx = figures.FigureContext(store=tmp_path / "broken.h5", quick=True)
    try:
        paths = figures.make_figure(6, store=ctx.store, outdir=tmp_path, ctx=ctx)
    finally:
        ctx.close()
    data = json.loads((tmp_path / "fig06.json").read_text())
    assert paths[0].exists() and data["solved"] == 4 and data["failed"] == 4
    assert all(v is None for s in data["series"] for v in s["y"])


# -- drawing rules, without solves ---------------------------------------------------------
def _axes():
    fig, ax = drawing.new_figure()
    return fig, ax[0]


@pytest.mark.integration
def test_flagged_points_are_hollow_and_out_of_the_line(tmp_path):
    ctx = figures.FigureContext(store=tmp_path / "s.h5")
    fig, ax = _axes()
    line = drawing.draw(ctx, ax, [1, 2, 3], [1.0, 2.0, 3.0], "o-", label="a", flagged=[False, True, False],
                         yerr=[0.1, 0.1, math.nan])
    assert np.isnan(line.get_ydata()[1]) and line.get_ydata()[0] == 1.0
    hollow = [ln for ln in ax.get_lines() if ln.get_mfc() == "none" and len(ln.get_xdata())]
    assert len(hollow) == 1 and list(hollow[0].get_xdata()) == [2.0]
    assert "flagged" in ax.get_legend_handles_labels()[1]
    bars = ax.collections  # one error bar: the flagged point and the NaN error have none
    assert len(bars) == 1 and len(bars[0].get_segments()) == 1
    assert ctx.series[0].flagged == [False, True, False]


@pytest.mark.unit
def test_an_unresolved_tip_parameter_does_not_flag_the_values():
    """A flag that marks one crack-tip parameter unresolved leaves J*/J_e drawn as a value."""
    rows = [{"status": "ok", "flags": ["T_unresolved: the T fit is not resolved"]},
            {"status": "ok", "flags": ["J_path_dependence: spread 2e-3"]},
            {"status": "ok", "flags": []}, {"status": "failed", "flags": []}]
    assert figure_data.flagged_rows(rows).tolist() == [False, True, False, False]


@pytest.mark.unit
def test_legend_check_sees_a_legend_over_data_and_placement_clears_it():
    fig, ax = _axes()
    x = np.linspace(0, 1, 50)
    for k in range(6):  # lines everywhere in the upper half, free space below
        ax.plot(x, 1 + 0.1 * k + 0 * x, label=f"line {k}")
    ax.set_ylim(0, 1.6)
    ax.legend(loc="upper right")
    assert figures.legend_overlaps(fig)[0] > 0
    drawing.finish(ax, xlog=False)
    figures.place_legends(fig)
    assert figures.legend_overlaps(fig) == [0]


@pytest.mark.unit
def test_tip_parameters_resolved_or_left_out():
    tp = figure_data.tip_point
    # with the error keys: a value with its bar, or left out when the bar is None or flagged
    assert tp({"T_norm": -1.0, "T_norm_error": 0.01}, [], "T_norm") == (-1.0, 0.01)
    assert all(math.isnan(v) for v in tp({"T_norm": -1.0, "T_norm_error": None}, [], "T_norm"))
    assert all(math.isnan(v) for v in tp({"T_norm": None, "T_norm_error": None}, [], "T_norm"))
    assert all(math.isnan(v) for v in tp({"T_norm": -1.0, "T_norm_error": 0.01}, ["T_unresolved"], "T_norm"))
    assert tp({"kappa": 3.0, "kappa_error": 0.01}, ["T_unresolved"], "kappa") == (3.0, 0.01)
    # an old file without the error keys: the fit residual decides (UNRESOLVED_RESIDUAL)
    old = {"T_norm": -1.3, "T_residual": 0.4}
    assert all(math.isnan(v) for v in tp(old, [], "T_norm"))
    value, err = tp({"T_norm": -1.0, "T_residual": 0.005}, [], "T_norm")
    assert value == -1.0 and math.isnan(err)


def _overlapping_labels(ax):
    renderer = ax.figure.canvas.get_renderer()
    boxes = [t.get_window_extent(renderer) for t in ax.get_xticklabels()
             if t.get_visible() and t.get_text() and ax.get_xlim()[0] <= t.get_position()[0] <= ax.get_xlim()[1]]
    boxes.sort(key=lambda b: b.x0)
    return sum(a.x1 + 2 > b.x0 for a, b in zip(boxes, boxes[1:]))  # at least 2 pixels apart


@pytest.mark.unit
@pytest.mark.parametrize("study, ndof", [("order", [1110, 2552, 4667, 7352, 10707, 14588, 19123]),
                                         ("order", [9100, 21000, 38000, 61000, 89000, 123000, 163000]),
                                         ("tip", [3000, 3600, 4200, 4800, 5400, 6000, 9000])])
def test_convergence_plot_tick_labels_do_not_overlap(study, ndof, tmp_path):
    """The convergence plot's x tick labels (matplotlib's default put eight five-digit labels
    on the order study's linear ndof axis; the old figure's labels overlapped)."""
    from ngcrack.studies.convergence import ConvergenceTable

    n = len(ndof)
    table = ConvergenceTable(study=study, parameter=study, values=np.arange(1, n + 1), ndof=np.array(ndof),
                             wall_s=np.ones(n), J_over_Je=0.7 + np.logspace(-2, -8, n),
                             KI_over_Ke=np.ones(n), delta_tip_norm=np.full(n, np.nan),
                             J_spread=np.zeros(n), orders=np.arange(1, n + 1))
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(5, 3.6))  # the size plot() takes for a figure of its own
    FigureCanvasAgg(fig)
    ax = table.plot(ax=fig.add_subplot())
    fig.tight_layout()
    fig.canvas.draw()
    assert _overlapping_labels(ax) == 0
    assert len([t for t in ax.get_xticklabels() if t.get_text()]) >= 2


@pytest.mark.integration
def test_cli_figure_6_quick(context, tmp_path, capsys):
    status = main(["figure", "6", "--quick", "--store", str(context.store), "--outdir", str(tmp_path),
                   "--quiet"])
    assert status == 0
    captured = capsys.readouterr()
    assert captured.out.split() == [str(tmp_path / "fig06.png"), str(tmp_path / "fig06.pdf")]
    assert captured.err == ""
    assert (tmp_path / "fig06.png").stat().st_size > 1000


@pytest.mark.integration
def test_cli_figure_one_line_per_figure_when_not_a_terminal(context, tmp_path, capsys):
    assert main(["figure", "6", "--quick", "--store", str(context.store), "--outdir", str(tmp_path)]) == 0
    lines = capsys.readouterr().err.splitlines()
    assert [ln for ln in lines if ln.startswith("ngcrack: figure 6:")] == \
        [f"ngcrack: figure 6: 0 solves, {lines[0].split(', ')[1].split(' ->')[0]} -> {tmp_path / 'fig06.png'}"]
    assert not any("%|" in ln for ln in lines)  # no progress bar into a pipe


@pytest.mark.integration
def test_progress_bar_over_the_solves(context, tmp_path, capsys):
    ctx = figures.FigureContext(store=context.store, quick=True, progress=True)
    try:
        figures.make_figure(6, store=ctx.store, outdir=tmp_path, ctx=ctx)
    finally:
        ctx.close()
    assert "fig 6" in capsys.readouterr().err


@pytest.mark.integration
def test_cli_figure_help_names_every_figure(capsys):
    assert main(["figure", "--help"]) == 0
    out = capsys.readouterr().out
    for n in [*figures.FIGURES, *figures.EXTRA_FIGURES]:
        assert f"  {str(n) + ':':<4}{figures.DESCRIPTIONS[n]}" in out
    assert set(figures.DESCRIPTIONS) == set(figures.FIGURES) | set(figures.EXTRA_FIGURES)


@pytest.mark.integration
@pytest.mark.parametrize("argv", [["figure"], ["figure", "2"], ["figure", "6", "--all"],
                                  ["figure", "6", "--workers", "0"]])
def test_cli_figure_bad_input(argv, capsys):
    assert main(argv) == 2
    assert capsys.readouterr().err.startswith("ngcrack: error: ")


@pytest.mark.unit
def test_sheet_map_drawing_marks_what_is_not_a_value(tmp_path):
    """``ngcrack figure sheet`` draws rows of ``studies.figures.sheet_rows``: a refused sheet (NaN)
    is left out, a flagged one hollow, both face cases and the f panels drawn, no legend on data."""
    nan = float("nan")

    def row(faces, t, pe, J, mid, flagged=False):
        stress, strain = 0.70 + 0.01 * pe ** 0.5, 0.68
        return {"faces": faces, "thickness": t, "Pe": pe, "t_over_lss": t * pe, "J_over_Je": J,
                "J_mid_over_Je": mid, "J_plane_stress": stress, "J_plane_strain": strain, "flagged": flagged,
                "f_mean": (J - stress) / (strain - stress), "f_mid": (mid - stress) / (strain - stress)}

    rows = [row(f, t, pe, 0.70, 0.71) for f in ("immersed", "not-immersed") for t in (0.02, 0.2) for pe in (1.0, 10.0)]
    rows[1] = row("immersed", 0.02, 10.0, nan, nan)  # refused by the memory estimate
    rows[2] = row("immersed", 0.2, 1.0, 0.69, 0.70, flagged=True)
    ctx = figures.FigureContext(store=tmp_path / "s.h5")
    fig = figures.draw_sheet_map(ctx, rows)
    fig.tight_layout()
    figures.place_legends(fig)
    assert len(fig.axes) == 4 and not any(figures.legend_overlaps(fig))
    drawn = {(s.panel, s.label): s for s in ctx.series}
    thin = drawn[0, "$t/h = 0.02$"]
    assert thin.x == [1.0, 10.0] and math.isnan(thin.y[1])
    assert drawn[0, "$t/h = 0.2$"].flagged == [True, False]
    assert {s.panel for s in ctx.series} == {0, 1, 2, 3}
