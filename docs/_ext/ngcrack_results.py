"""The tables of the sheet, speed and accuracy pages (docs/guide/sheet.md, docs/notes/speed.md,
docs/notes/accuracy.md) from ``benchmarks/results/*``, into ``docs/_generated/*.md.inc``."""

from __future__ import annotations

import json
from pathlib import Path

from ngcrack_tables import RESULTS, _read_csv, csv_table, md_table

GEN = Path(__file__).resolve().parent.parent / "_generated"


def _write_if_changed(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text() != text:
        path.write_text(text)


def gen_sheet() -> None:
    """The 3D sheet's tables (docs/guide/sheet.md) from benchmarks/results/sheet_*."""
    _write_if_changed(GEN / "sheet_convergence.md.inc", csv_table(
        "sheet_convergence.csv", {"thickness": "g", "Pe": "g", "faces": None, "t_over_lss": "g", "variant": None,
                                  "layers": ".0f", "ndof": ".0f", "J_over_Je": ".6f", "J_mid_over_Je": ".5f",
                                  "change_to_reference": ".1e", "J_spread": ".1e", "wall_s": ".0f",
                                  "peak_rss_gib": ".1f", "memory_estimate_gib": ".1f"}))
    _write_if_changed(GEN / "sheet_choice.md.inc", csv_table(
        "sheet_choice.csv", {"thickness": "g", "Pe": "g", "faces": None, "t_over_lss": "g", "variant": None,
                             "ndof": ".0f", "layers": ".0f", "J_over_Je": ".6f", "error": "+.1e",
                             "peak_rss_gib": ".2f", "memory_estimate_gib": ".2f", "solve_s": ".0f"}))
    _write_if_changed(GEN / "sheet_scale.md.inc", csv_table(
        "sheet_scale.csv", {"thickness": "g", "Pe": "g", "faces": None, "t_over_lss": "g", "variant": None,
                            "orders": None, "layers": ".0f", "ndof": ".0f", "J_over_Je": ".6f", "reference": None,
                            "error": "+.1e", "bar": ".1e",
                            "peak_rss_gib": ".2f", "cpu_s": ".0f", "wall_s": ".0f"}))
    _write_if_changed(GEN / "sheet_scale_law.md.inc", csv_table(
        "sheet_scale_law.csv", {"faces": None, "thickness": "g", "Pe": "g", "t_over_lss": "g", "J_over_Je": ".5f",
                                "J_mid_over_Je": ".5f", "J_plane_strain": ".5f", "f_mean": ".4f", "f_error": ".3f",
                                "f_mid": ".4f",
                                "one_minus_f": ".2e", "deficit_width_over_lss": ".1f",
                                "recovery_depth_over_lss": ".1f", "ndof": ".0f", "peak_rss_gib": ".2f",
                                "cpu_s": ".0f"}))
    _write_if_changed(GEN / "sheet_scale_fit.md.inc", csv_table(
        "sheet_scale_fit.csv", {"faces": None, "kind": None, "thickness": "g", "t_over_lss_low": "g",
                                "t_over_lss_high": "g", "points": ".0f", "exponent": ".3f", "exponent_se": ".3f",
                                "A": ".3g"}))
    _write_if_changed(GEN / "sheet_inplane.md.inc", csv_table(
        "sheet_inplane.csv", {"condition": None, "Pe_sheet": "g", "Pe_strip": ".4g", "variant": None,
                              "J_over_Je": ".6f", "error": "+.1e", "scatter": ".1e", "worst_error": ".1e"}))
    _write_if_changed(GEN / "sheet_choice_table.md.inc", _choice_table())
    # the map, its criterion and the applied table: committed generated pages (ngcrack_generated), checked in generate()
    _write_if_changed(GEN / "sheet_zone.md.inc", csv_table(
        "sheet_zone.csv", {"zone": None, "thickness": "g", "Pe": "g", "cohesive_length": "g", "order": ".0f",
                           "t_over_lc": "g",
                           "ndof": ".0f", "J_tip_mean": ".5f", "J_domain_mean": ".5f", "J_tip_mid": ".5f",
                           "J_tip_surface": ".5f", "J_strip_plane_stress": ".5f", "change_to_strip": ".1e",
                           "wall_s": ".0f"}))
    _write_if_changed(GEN / "sheet_iterative.md.inc", csv_table(
        "sheet_iterative.csv", {"thickness": "g", "Pe": "g", "order": ".0f", "ndof": ".0f", "solver": None,
                                "iterations": ".0f", "converged": None, "gmres_final_error": ".1e",
                                "J_over_Je": ".6f", "J_change_to_direct": ".1e", "assemble_s": ".1f",
                                "solve_s": ".1f", "time_ratio_to_direct": ".2f", "peak_rss_gib": ".2f",
                                "memory_ratio_to_direct": ".2f", "load_average_1min": ".1f"}))


def _choice_table() -> str:
    """The sheet's choice table (ngcrack/models/sheet_choice_table.csv): the bands of t/l_ss, the
    error measured at their ends, the in-plane error of each row's plane, and the Pe at which it holds
    for --tol 1e-3 (3 times its error at that Pe at most 1e-3: ngcrack.models.sheet_choice.row_error)."""
    from ngcrack.models.sheet_choice import SAFETY, inplane_peclets, row_error, row_plane, table_rows

    measured = inplane_peclets()

    def holds(row) -> str:
        ok = [pe for pe in measured if SAFETY * row_error(row, pe) <= 1e-3]
        return "none of " + ", ".join(f"{pe:g}" for pe in measured) if not ok else ", ".join(f"{pe:g}" for pe in ok)

    body = [[r["variant"], f"{r['t_over_lss_low']:g}-{r['t_over_lss_high']:g}", f"{r['t_over_h_low']:g}",
             f"{r['error']:.1e}", row_plane(r["settings"]), holds(r), str(r["ndof"]), f"{r['memory_factor']:.2f}"]
            for r in table_rows()]
    return (md_table(["variant", "t/l_ss band", "t/h from", "largest error at its points", "in-plane mesh",
                      "holds for 1e-3 at Pe", "ndof (largest)", "memory factor"], body)
            + "\n(From `ngcrack/models/sheet_choice_table.csv`, written by `benchmarks/sheet_choice.py --table`, and "
              "`ngcrack/models/sheet_inplane_table.csv`, by `benchmarks/sheet_inplane.py`.)\n")


def _machine_line(name: str) -> str:
    """When and how loaded: the date and load averages of ``benchmarks/results/NAME``."""
    info = json.loads((RESULTS / name).read_text())
    start = info.get("load_average_start", info.get("load_average"))
    end = info.get("load_average_end", info.get("load_average"))
    start = start[0] if isinstance(start, list) else start
    end = end[0] if isinstance(end, list) else end
    return (f"Measured {info['date']} on {info['cpus']} cores ({info['cpu']}), NGSolve {info['ngsolve']}, "
            f"load average {float(start):.1f} at the start and {float(end):.1f} at the end "
            f"(`benchmarks/results/{name}`).\n")


def gen_speed() -> None:
    """The speed page's tables (docs/notes/speed.md) from benchmarks/results."""
    _write_if_changed(GEN / "vs_script.md.inc", csv_table(
        "vs_script.csv", {"case": None, "tol": "g", "ngcrack_order": None, "script_ndof": None,
                          "ngcrack_ndof": None, "script_error": ".1e", "ngcrack_error": ".1e"}, source=False)
        + "\n" + csv_table(
        "vs_script.csv", {"case": None, "script_process_s": ".2f", "ngcrack_process_s": ".2f",
                          "ratio_process": ".2f", "ngcrack_interpreter_exit_process_s": ".2f",
                          "script_solve_s": ".2f", "ngcrack_solve_s": ".2f", "ratio_solve": ".2f"})
        + "\n" + _machine_line("vs_script_machine.json"))
    _write_if_changed(GEN / "sheet_zone_patch.md.inc", csv_table(
        "sheet_zone_patch.csv", {"zone": None, "order": None, "tip_patch": None, "ndof": None,
                                 "J_tip_mean": ".6f", "J_domain_mean": ".6f", "J_strip_plane_stress": ".6f",
                                 "change_to_strip": ".1e"})
        + "\n" + _machine_line("sheet_zone_patch_machine.json"))
    _write_if_changed(GEN / "process_phases.md.inc", csv_table(
        "process_phases.csv", {"program": None, "startup_s": ".3f", "before_ngsolve_s": ".3f",
                               "ngsolve_import_s": ".3f", "work_s": ".3f", "solve_s": ".3f",
                               "tip_fits_s": ".3f", "exit_s": ".3f", "total_s": ".3f"})
        + "\n" + csv_table("process_phases.csv", {"program": None, "ngcrack_modules_s": ".3f",
                                                  "dataclasses_s": ".3f", "dataclasses": None, "modules": None,
                                                  "ratio_total": ".3f"},
                            where=lambda r: r["program"] == "ngcrack", source=False)
        + "\n" + _machine_line("process_phases_machine.json"))
    _write_if_changed(GEN / "vs_script_before.md.inc", csv_table(
        "vs_script_before.csv", {"case": None, "ngcrack_ndof": None, "script_process_s": ".2f",
                                 "ngcrack_process_s": ".2f", "ratio_process": ".2f", "ratio_solve": ".2f",
                                 "ngcrack_error": ".1e"})
        + "\n" + _machine_line("vs_script_before_machine.json"))
    _write_if_changed(GEN / "figure_times.md.inc", csv_table(
        "figure_times.csv", {"figure": None, "solves": None, "failed": None, "seconds": ".1f",
                             "script_solves": ".0f", "goal_s": "g", "within_goal": None})
        + "\n" + _machine_line("figure_times_machine.json"))
    _write_if_changed(GEN / "sweep_reuse_split.md.inc", csv_table(
        "sweep_reuse.csv", {"grid": None, "points": None, "distinct_meshes": None, "wall_s": ".1f",
                            "mesh_share": ".3f", "forms_share": ".3f", "saving_bound_share": ".3f"},
        where=lambda r: r["part"] == "split") + "\n" + _machine_line("sweep_reuse_machine.json"))
    _write_if_changed(GEN / "sweep_reuse_continuation.md.inc", csv_table(
        "sweep_continuation.csv", {"grid": None, "strain": "g", "strain_ratio": ".3g", "cold_newton": None,
                                   "cold_factorizations": None, "cold_s": ".2f", "warm_newton": None,
                                   "warm_factorizations": None, "warm_s": ".2f", "J_difference": ".1e"},
        where=lambda r: bool(r.get("warm_newton")))
        + "\n" + _machine_line("sweep_continuation_machine.json"))
    _write_if_changed(GEN / "newton_reuse.md.inc", csv_table(
        "newton_reuse.csv", {"variant": None, "ndof": None, "newton_iterations": None, "factorizations": None,
                             "solve_s": ".2f", "ratio_to_script": ".2f", "error": ".1e"})
        + "\n" + _machine_line("newton_reuse_machine.json"))
    _write_if_changed(GEN / "dask_vs_pool.md.inc", csv_table(
        "dask_vs_pool.csv", {"run": None, "executor": None, "points": None, "sweep_s": ".1f",
                             "cluster_start_s": ".1f", "per_point_s": ".3f", "overhead_percent": ".1f",
                             "overhead_with_start_percent": ".1f"})
        + "\n" + _machine_line("dask_vs_pool_machine.json"))
    _write_if_changed(GEN / "solve_times.md.inc", csv_table(
        "solve_times.csv", {"condition": None, "faces": None, "Pe": "g", "order": None, "ndof": None,
                            "solve_s": ".3f", "solve_s_max": ".3f", "error": ".1e", "within_0_3_s": None})
        + "\n" + _machine_line("solve_times_machine.json"))


def _tolerance_pivot(rows: list[dict]) -> str:
    """Rows (condition, faces, zone, l_c/h, tol) x Pe columns of 'order (maxh): error'."""
    pes = sorted({float(r["Pe"]) for r in rows})
    table: dict = {}
    for r in rows:
        key = (r["condition"], r["faces"], r["zone"] or "none", r["lc"] and f"{float(r['lc']):g}", float(r["tol"]))
        mesh = f" ({float(r['maxh']):g})" if r.get("maxh") else ""
        table.setdefault(key, {})[float(r["Pe"])] = f"{r['order']}{mesh}: {float(r['error']):.0e}"
    body = [[c, f, z, lc or "", f"{tol:.0e}", *[cells.get(pe, "") for pe in pes]]
            for (c, f, z, lc, tol), cells in table.items()]
    return md_table(["condition", "faces", "zone", "l_c/h", "tol", *[f"{pe:g}" for pe in pes]], body)


def _tolerance_summary(rows: list[dict], where: str) -> str:
    within = sum(r["within"] == "True" for r in rows)
    parts = []
    for tol in sorted({float(r["tol"]) for r in rows}, reverse=True):
        sub = [r for r in rows if float(r["tol"]) == tol]
        worst = max(sub, key=lambda r: float(r["error"]))
        parts.append(f"at {tol:g} the largest error is {float(worst['error']) / tol:.2f} of the tolerance "
                     f"({worst['condition']}, {worst['faces']}, zone {worst['zone'] or 'none'}, Pe = "
                     f"{float(worst['Pe']):g})")
    text = f"**{within} of {len(rows)} within their tolerance** {where}; " + "; ".join(parts) + "."
    if rows and "tol_unverified" in rows[0]:  # the zone's check of its two J* (ngcrack.analysis.checks)
        missed = [r for r in rows if r["within"] != "True"]
        flagged = [r for r in missed if r["tol_unverified"] == "True"]
        spurious = [r for r in rows if r["within"] == "True" and r["tol_unverified"] == "True"]
        lead = (f"Of the {len(missed)} that miss it, {len(flagged)} carry the flag `tol_unverified`; "
                f"{len(spurious)} within their tolerance carry it too" if missed else
                f"None misses it; the flag `tol_unverified` is raised on {len(spurious)} of them all the same")
        text += ("  " + lead
                 + (" (" + "; ".join(f"{r['zone']} zone, l_c/h = {float(r['lc']):g}, Pe = {float(r['Pe']):g}, "
                                     f"tol {float(r['tol']):g}" for r in spurious) + ")" if spurious else "") + ".")
    return text + "\n"


def gen_tolerance() -> None:
    """The accuracy page's tables of the tolerance table's choices (docs/notes/accuracy.md)."""
    for name, where in (("tolerance_check", "at the measured Pe decades"),
                        ("tolerance_between", "between the measured Pe decades")):
        rows = _read_csv(name + ".csv")
        text = (_tolerance_summary(rows, where) + "\n" + _tolerance_pivot(rows)
                + f"\n(From `benchmarks/results/{name}.csv`, {len(rows)} rows: the order, the core element size "
                f"maxh/h in brackets, and the error against the reference.)\n\n"
                + _machine_line(name + "_machine.json"))
        _write_if_changed(GEN / f"{name}.md.inc", text)
