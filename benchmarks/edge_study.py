"""Edge study of the strip: every accepted input right or refused.

Pe at both ends of its range (plane stress [1e-10, 1e12], plane strain [1e-4, 1e12]; with a
zone [1e-5, 1e7], in plane strain [1e-3, 1e6]) x faces
{immersed, not-immersed} x condition {stress, strain} x nu in {0, 0.2414, 0.45} x without /
with a cohesive zone (l_c/h = 1e-5, eps_inf = 1e-3, the paper's pairing of zone and faces),
plus the slow not-immersed corner that was wrong before (plane stress, Pe = 1e-5, 1e-6, 1e-8)
and the inputs just outside the ranges (refusals, with their message).

Each accepted case is solved with ``ngcrack run --json`` in a subprocess at the default
discretisation; with a zone (no closed form) also at a converged reference (``--order 7
--length 80``: two orders higher and a strip twice as long).  Every reported number is
compared: J*/J_e (with a zone J*_tip), J_domain/J_e, K_I/K_e and, with a zone, delta_tip_norm
(relative) against the reference; without a zone J*/J_e (= J_domain/J_e) against the
closed-form limit -- the slow limit 1/(2(1-nu)) (C.3) at the slow end, the fast
limit 2(1+nu)/3 (6.2) in plane stress or 1/(2(1-nu)) in plane strain at the fast end -- which
holds there up to the physical O(Pe) (slow) or O(Pe^-1/2) (fast) departure, so that that
column is an upper bound of the error.  ``largest_error`` is the largest of the absolute
differences of J*/J_e, J_domain/J_e, K_I/K_e to the reference and of J*/J_e to the closed form
(where it holds to 1e-6, i.e. not at plane strain's Pe = 1e-4).

    OPENBLAS_NUM_THREADS=1 nice -n 10 python benchmarks/edge_study.py [--budget MIN] [--only TEXT]

Finished runs are kept in ``benchmarks/results/edge_study_runs.jsonl`` (one line per command
line), so the study can be run in pieces (``--budget`` minutes each); every invocation rewrites
``benchmarks/results/edge_study.csv`` and ``benchmarks/results/edge_study_summary.md`` from all
runs kept so far.  One solve at a time (2-core machine).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from edge_values import run_case  # noqa: E402
from results_io import write_rows  # noqa: E402

RESULTS = HERE / "results"
NUS = (0.0, 0.2414, 0.45)
REFERENCE = ["--order", "7", "--length", "80"]
LOW = {"stress": 1e-10, "strain": 1e-4}
LOW_ZONE = {"stress": 1e-5, "strain": 1e-3}  # RANGES["peclet_zone"], ["peclet_zone_plane_strain"]
HIGH_ZONE = {"stress": 1e7, "strain": 1e6}
HIGH = 1e12
ZONE = ["--lc", "1e-5", "--strain", "1e-3"]


def slow(nu):
    return 1.0 / (2.0 * (1.0 - nu))


def fast(nu, condition):
    return 2.0 * (1.0 + nu) / 3.0 if condition == "stress" else slow(nu)


def cases():
    """(group, name, arguments, closed form or None, whether the closed form holds to 1e-6):
    the refusals and the slow not-immersed corner first (cheap), then the grid."""
    first = []
    for pe in (1e-5, 1e-6, 1e-8):  # the slow not-immersed corner (once wrong by up to 1.2e-2)
        for nu in NUS:
            args = ["--Pe", f"{pe:g}", "--nu", f"{nu:g}", "--faces", "not-immersed"]
            group = "stress not-immersed no zone corner"
            first.append((group, f"{group} Pe={pe:g} nu={nu:g}", args, slow(nu), True))
    refusals = [
        ["--Pe", "1e-5", "--condition", "strain"],
        ["--Pe", "1e-5", "--condition", "strain", "--faces", "not-immersed"],
        ["--Pe", "1e-11"],
        ["--Pe", "1e-11", "--faces", "not-immersed"],
        ["--Pe", "1e13"],
        ["--nu", "0.5", "--Pe", "1"],
        ["--nu", "-0.1", "--Pe", "1"],
        ["--lc", "1e-11", "--Pe", "1"],
        ["--lc", "11", "--Pe", "1"],
        ["--Pe", "1e-6", "--lc", "1e-5"],
        ["--Pe", "1e-6", "--lc", "1e-5", "--faces", "not-immersed", "--zone", "permeable"],
        ["--Pe", "1e-10", "--lc", "1e-5", "--faces", "not-immersed"],
        ["--Pe", "1e8", "--lc", "1e-5"],
        ["--Pe", "1e12", "--lc", "1e-5", "--faces", "not-immersed"],
        ["--Pe", "1e-4", "--lc", "1e-5", "--condition", "strain"],
        ["--Pe", "1e7", "--lc", "1e-5", "--condition", "strain"],
    ]
    for args in refusals:
        first.append(("refusal", "refusal " + " ".join(args), args, None, False))
    out = []
    for condition in ("stress", "strain"):
        for faces in ("immersed", "not-immersed"):
            for zone in (False, True):
                low = max(LOW[condition], LOW_ZONE[condition]) if zone else LOW[condition]
                high = HIGH_ZONE[condition] if zone else HIGH
                for end, pe in (("slow", low), ("fast", high)):
                    for nu in NUS:
                        args = ["--Pe", f"{pe:g}", "--nu", f"{nu:g}", "--condition", condition,
                                "--faces", faces] + (ZONE if zone else [])
                        closed = None if zone else (slow(nu) if end == "slow" else fast(nu, condition))
                        holds = closed is not None and not (end == "slow" and pe > 1e-5)
                        group = f"{condition} {faces} {'zone' if zone else 'no zone'} {end}"
                        out.append((group, f"{group} Pe={pe:g} nu={nu:g}", args, closed, holds))
    return first + out


def load_runs(path):
    runs = {}
    if path.exists():
        for line in path.read_text().splitlines():
            if line.strip():
                rec = json.loads(line)
                runs[rec["key"]] = rec
    return runs


def run(args, runs, path, timeout):
    key = " ".join(args)
    if key in runs:
        return runs[key], False
    r = run_case(args, timeout)
    rec = {"key": key, "rc": r["rc"], "wall": round(r["wall"], 2), "out": r["out"], "message": r["message"]}
    with open(path, "a") as fh:
        fh.write(json.dumps(rec) + "\n")
    runs[key] = rec
    return rec, True


def outcome(rec):
    if rec["rc"] == 0:
        return "flagged" if rec["out"]["flags"] else "ok"
    return {2: "refused", None: "timeout"}.get(rec["rc"], "failed")


NUMBERS = ("J_over_Je", "J_domain_over_Je", "KI_over_Ke")


def row_for(group, name, args, closed, holds, rec, ref):
    row = {"group": group, "case": name, "arguments": " ".join(args), "outcome": outcome(rec),
           "exit_status": rec["rc"]}
    out = rec["out"] or {}
    rout = (ref or {}).get("out") or {}
    for k in NUMBERS + ("delta_tip_norm",):
        row[k] = out.get(k)
        row[k + "_ref"] = rout.get(k)
    errors = {}
    for k in NUMBERS:
        if out.get(k) is not None and rout.get(k) is not None:
            errors[k] = abs(out[k] - rout[k])
    row["error_vs_reference"] = max(errors.values()) if errors else None
    d, dr = out.get("delta_tip_norm"), rout.get("delta_tip_norm")
    row["delta_tip_rel_error"] = abs(d - dr) / abs(dr) if d is not None and dr else None
    row["closed_form"] = closed
    row["closed_form_holds"] = holds if closed is not None else None
    row["deviation_from_closed_form"] = (out["J_over_Je"] - closed
                                        if closed is not None and out.get("J_over_Je") is not None else None)
    candidates = list(errors.values())
    if holds and row["deviation_from_closed_form"] is not None:
        candidates.append(abs(row["deviation_from_closed_form"]))
    row["largest_error"] = max(candidates) if candidates else None
    row["J_spread"] = out.get("J_spread")
    row["ndof"] = out.get("ndof")
    row["flags"] = "; ".join(out.get("flags", []))
    row["message"] = rec["message"] if rec["rc"] != 0 else ""
    row["reference_outcome"] = outcome(ref) if ref else None
    row["wall_s"] = rec["wall"]
    row["reference_wall_s"] = ref["wall"] if ref else None
    return row


def fmt(v, spec=".1e"):
    return "" if v is None else format(v, spec)


def _short(message, n=230):
    """A refusal's message up to the start of its reason (the range), shortened."""
    return message if len(message) <= n else message[:n] + " ..."


def summary(rows) -> str:
    lines = ["# Edge study of the strip (benchmarks/edge_study.py)", "",
             "Default discretisation against a converged reference (`--order 7 --length 80`) and, "
             "without a zone, the closed-form limit.  `largest error`: the largest absolute "
             "difference of J*/J_e, J_domain/J_e, K_I/K_e over the group (see the script's "
             "docstring); `delta_tip`: the largest relative difference of delta_tip_norm.", "",
             "| group | cases | outcomes | largest error | largest |J* - closed form| | delta_tip "
             "| largest J* spread |",
             "|---|---|---|---|---|---|---|"]
    groups = {}
    for r in rows:
        if r["group"] != "refusal":
            groups.setdefault(r["group"], []).append(r)

    def mx(rs, key, absval=False):
        vals = [abs(r[key]) if absval else r[key] for r in rs if r[key] is not None]
        return max(vals) if vals else None

    for g, rs in groups.items():
        outs = {}
        for r in rs:
            outs[r["outcome"]] = outs.get(r["outcome"], 0) + 1
        lines.append(f"| {g} | {len(rs)} | {', '.join(f'{k} {v}' for k, v in outs.items())} | "
                     f"{fmt(mx(rs, 'largest_error'))} | {fmt(mx(rs, 'deviation_from_closed_form', True))} | "
                     f"{fmt(mx(rs, 'delta_tip_rel_error'))} | {fmt(mx(rs, 'J_spread'))} |")
    bad = [r for r in rows if r["group"] != "refusal" and r["outcome"] != "ok"]
    if bad:
        lines += ["", "Accepted inputs that did not give a clean result:", ""]
        lines += [f"- `{r['arguments']}`: {r['outcome']} {r['flags'] or r['message']}" for r in bad]
    lines += ["", "Refusals (exit status 2 expected):", ""]
    lines += [f"- `{r['arguments']}`: exit {r['exit_status']}: {_short(r['message'])}" for r in rows
              if r["group"] == "refusal"]
    lines += ["", "Notes: at plane strain's slow end (Pe = 1e-4) the closed form holds only to its "
              "O(Pe) departure and the reference, a strip twice as long, is itself affected by the "
              "conditioning that sets the range there, so both columns are upper bounds.  Runs not "
              "yet made are missing from the table (the study runs in pieces, see the docstring).  The "
              "runs that set the zone's Pe ranges (before the refusals) are in "
              "`edge_study_refused_zone_runs.md`."]
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--budget", type=float, default=9.0, help="minutes of new runs in this invocation")
    ap.add_argument("--only", default=None, help="run only cases whose name contains this text")
    ap.add_argument("--timeout", type=float, default=400.0)
    ap.add_argument("--runs", default=str(RESULTS / "edge_study_runs.jsonl"))
    ap.add_argument("--prune", action="store_true",
                    help="drop the kept runs of command lines that are no longer cases")
    args = ap.parse_args(argv)
    runs_path = Path(args.runs)
    runs_path.parent.mkdir(parents=True, exist_ok=True)
    runs = load_runs(runs_path)
    t_end = time.monotonic() + 60 * args.budget
    rows, pending = [], 0
    for group, name, cli, closed, holds in cases():
        selected = args.only is None or args.only in name
        key = " ".join(cli)
        if selected and key not in runs and time.monotonic() < t_end:
            run(cli, runs, runs_path, args.timeout)
        if key not in runs:
            pending += 1
            continue
        rec = runs[key]
        ref = None
        if rec["rc"] == 0 and group != "refusal" and (closed is None or not holds):
            rkey = " ".join(cli + REFERENCE)
            if selected and rkey not in runs and time.monotonic() < t_end:
                run(cli + REFERENCE, runs, runs_path, args.timeout)
            ref = runs.get(" ".join(cli + REFERENCE))
            if ref is None:
                pending += 1
        row = row_for(group, name, cli, closed, holds, rec, ref)
        rows.append(row)
        print(f"{name:60s} {row['outcome']:8s} J={fmt(row['J_over_Je'], '.8f')} "
              f"err={fmt(row['largest_error'])} closed={fmt(row['deviation_from_closed_form'])} "
              f"{row['flags'] or row['message'][:200]}", flush=True)
    if args.prune:
        used = {" ".join(c[2]) for c in cases()} | {" ".join(c[2] + REFERENCE) for c in cases()}
        kept = [rec for key, rec in runs.items() if key in used]
        runs_path.write_text("".join(json.dumps(rec) + "\n" for rec in kept))
        print(f"pruned {len(runs) - len(kept)} runs")
    if rows:
        write_rows(RESULTS / "edge_study.csv", rows)
        (RESULTS / "edge_study_summary.md").write_text(summary(rows))
    print(f"{len(rows)} cases written, {pending} runs still to do")


if __name__ == "__main__":
    main()
