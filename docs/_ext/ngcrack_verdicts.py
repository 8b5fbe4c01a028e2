"""The verification page's verdicts: for each section, one computed pass/fail line with the
tolerance it is judged by (a named constant of ngcrack, so that the page and the code use the
same number), written from ``benchmarks/results/*`` into ``docs/_generated/verdict_*.md.inc``.
No Sphinx needed (``tests/test_docs_generated.py`` calls ``verdicts()``)."""

from __future__ import annotations

import importlib
import json
import os
import subprocess
import sys

from ngcrack_tables import RESULTS, ROOT, _read_csv


def _constant(name: str, *modules: str):
    """NAME from the first of MODULES that has it (modules move between branches)."""
    for module in modules:
        try:
            value = getattr(importlib.import_module(module), name, None)
        except ImportError:
            continue
        if value is not None:
            return value, f"{module}.{name}"
    raise ImportError(f"none of {modules} defines {name}")


CHECKS = ("ngcrack.analysis.checks",)


def _line(passed: int, total: int, what: str, tolerance: str) -> str:
    verdict = "**Pass**" if passed == total else "**Fail**"
    return f"{verdict}: {passed} of {total} {what}.  Tolerance: {tolerance}.\n"


def defaults() -> str:
    rows = _read_csv("defaults.csv")
    tol, tol_name = _constant("DEFAULT_TOLERANCE", "ngcrack.inputs.tolerance")
    spread, spread_name = _constant("SPREAD_TOLERANCE", *CHECKS)
    ok = [r for r in rows if abs(float(r["error"])) <= tol and float(r["spread"]) <= spread]
    return _line(len(ok), len(rows), "rows have an error within the tolerance and a path dependence within its limit",
                 f"error $\\le$ {tol:g} (`{tol_name}`, the default `--tol`), "
                 f"spread $\\le$ {spread:g} (`{spread_name}`)")


def convergence() -> str:
    parts = []
    for name in ("dofs_to_accuracy.csv", "dofs_to_accuracy_pe1e4.csv"):
        rows = [r for r in _read_csv(name) if r["J_error"] not in ("", "nan")]
        held = [r for r in rows if float(r["J_error"]) >= abs(float(r["error"]))]
        misses = [r for r in rows if r not in held]
        tol, tol_name = _constant("DEFAULT_TOLERANCE", "ngcrack.inputs.tolerance")
        text = _line(len(held), len(rows), f"error bars of `{name}` hold (`J_error` $\\ge$ the true error)",
                     "the bar itself (an error bar that holds is one not below the error)")
        if misses:
            text = text.rstrip("\n") + "  Missed: " + "; ".join(
                f"{r['family']} order {r['order']}, error {abs(float(r['error'])):.1e} against a bar of "
                f"{float(r['J_error']):.1e}, {tol / abs(float(r['error'])):.0f} times below the default "
                f"tolerance (`{tol_name}`)" for r in misses) + ".\n"
        parts.append(text)
    return "\n".join(parts)


def tip_radius() -> str:
    rows = _read_csv("tip_radius.csv")
    import ngcrack

    radius = ngcrack.TipDiscretization().radius
    at = [r for r in rows if _float(r["radius"]) == radius]
    tol, tol_name = _constant("LIMIT_TOLERANCE", *CHECKS)
    ok = [r for r in at if abs(float(r["J_err"])) <= tol]
    worst = max(abs(float(r["J_err"])) for r in at)
    return _line(len(ok), len(at), f"rows at the default radius R = {radius:g} $l_{{ss}}$ "
                 f"(`TipDiscretization().radius`) have $J^*/J_e$ within the tolerance of the exact limit "
                 f"(largest {worst:.1e})", f"{tol:g} (`{tol_name}`, the tolerance of the strip's closed-form limits)")


def tip_zone() -> str:
    rows = _read_csv("tip_zone_orders.csv")
    tol, tol_name = _constant("RADIUS_TOLERANCE", "ngcrack.models.tip")
    ok = [r for r in rows if float(r["extrapolation_error"]) <= tol * abs(float(r["J_over_Je"]))]
    flagged = [r for r in rows if r["flag_codes"]]
    text = _line(len(ok), len(rows), "rows have an extrapolation error bar within the tolerance of $J^*$ "
                 f"(largest {max(float(r['extrapolation_error']) / abs(float(r['J_over_Je'])) for r in rows):.1e})",
                 f"{tol:g} of $J^*$ (`{tol_name}`: above it a result is flagged `J_radius_unresolved`)")
    if flagged:
        text = text.rstrip("\n") + "  Flagged: " + "; ".join(
            f"$l_c/l_{{ss}}$ = {float(r['lc_over_lss']):g}, order {r['order']}: `{r['flag_codes']}`"
            for r in flagged) + ".\n"
    return text


def tip_annulus() -> str:
    rows = _read_csv("tip_annulus.csv")
    window, window_name = _constant("TIP_ANNULUS", "ngcrack.analysis.tipfits")
    a, b = window["opening"]
    at = [r for r in rows if (_float(r["a"]), _float(r["b"])) == (a, b)]
    worst = max(abs(float(r["KI_open_rel"])) for r in at)
    return (f"**No pass/fail**: the fits have no stated tolerance of their own; this section measures them "
            f"to choose their windows.  At the default window [{a:g}, {b:g}] (`{window_name}['opening']`) "
            f"$K_I$ from the opening lies within {worst:.1e} of $K_I$ from $J^*$ over {len(at)} rows; "
            f"over all {len(rows)} windows within {max(abs(float(r['KI_open_rel'])) for r in rows):.1e}.\n")


def zone_tables() -> str:
    accuracy, name = _constant("ZONE_ACCURACY", "ngcrack.io.tables")
    parts = []
    for faces, file in (("immersed", "zone_table_immersed.csv"), ("not-immersed", "zone_table_not_immersed.csv")):
        rows = _read_csv(file)
        tol = accuracy[faces]
        ok = [r for r in rows if abs(float(r["Lambda_error"])) <= tol and abs(float(r["g_error"])) <= tol]
        parts.append(_line(len(ok), len(rows), f"points of the {faces} table have $\\Lambda$ and $g$ within the "
                           f"stated accuracy (largest {max(abs(float(r['Lambda_error'])) for r in rows):.1e} and "
                           f"{max(abs(float(r['g_error'])) for r in rows):.1e})",
                           f"{tol:g}, relative (`{name}['{faces}']`)"))
    return "\n".join(parts)


def edge_values(run=None) -> str:
    """The tally, and each failed case with what ngcrack does with its arguments now (RUN:
    argv -> (exit status, first line of stderr); by default ``python -m ngcrack run``)."""
    rows = _read_csv("edge_values.csv")
    good = [r for r in rows if r["outcome"] in ("ok", "refused", "flagged")]
    text = _line(len(good), len(rows), "cases end as they should: solved (`ok`), solved and flagged, or "
                 "refused with exit status 2 and a message; a case that `failed` (exit 1) fails the section",
                 "the outcome (the deviations from the closed forms are those of the defaults, above)")
    for r in rows:
        if r["outcome"] in ("ok", "refused", "flagged"):
            continue
        status, first = (run or _run)(["run", *r["arguments"].split(), "--json", "--quiet"])
        named = "failed at" in first or "fails" in first
        now = (f"The file was measured before the allowed ranges had their present ends: with today's code "
               f"`ngcrack run {r['arguments']}` is refused (exit status {status}) by a range "
               + ("whose reason (see [Ranges](reference/ranges.md)) names this failure" if named else
                  "of [Ranges](reference/ranges.md)") + f": {_short(first)}"
               if status == 2 else f"Today it still exits with status {status}: {_short(first)}")
        newton = ("The zone's Newton stalls at an error measure far above its tolerance, and ngcrack stops "
                  "with exit status 1 rather than return an unconverged $J^*$.  " if "Newton" in r["message"] else "")
        message = r["message"].removeprefix("ngcrack: error: ")
        text += f"\n**The failed case, `{r['case']}`** ({r['reference_is']}): {message}.  {newton}{now}\n"
    return text


def reliability() -> str:
    rel = json.loads((RESULTS / "reliability.json").read_text())
    sections = {s: e for s, e in rel.items() if isinstance(e, dict) and "results lost" in e}
    ok = [s for s, e in sections.items() if e["results lost"] == 0]
    return _line(len(ok), len(sections), "runs lost no result (every kill and injected fault left either "
                 "a complete result or none)", "no result lost (`results lost` = 0)")


def _float(text) -> float | None:
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def _run(argv: list[str]) -> tuple[int, str]:
    proc = subprocess.run([sys.executable, "-P", "-m", "ngcrack", *argv], capture_output=True, text=True,
                          cwd=str(ROOT), env=dict(os.environ, OPENBLAS_NUM_THREADS="1"), timeout=600)
    return proc.returncode, (proc.stderr.strip().splitlines() or ["(nothing on stderr)"])[0]


def _short(text: str) -> str:
    return f"`{text[:200]} ...`" if len(text) > 200 else f"`{text}`"


VERDICTS = {"defaults": defaults, "convergence": convergence, "tip_radius": tip_radius, "tip_zone": tip_zone,
            "tip_annulus": tip_annulus, "zone_tables": zone_tables, "edge_values": edge_values,
            "reliability": reliability}


def verdicts() -> dict[str, str]:
    return {name: make() for name, make in VERDICTS.items()}
