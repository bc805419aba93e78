#!/usr/bin/python3
"""Chapter 6 results: the claims of thesis section 6.5, computed from the runs,
and the acceptance checks.

    ch6_results.py SET_DIR [--reference RUN_DIR ...] [--step-sweep SWEEP_DIR] [--markdown FILE] [--check]
    ch6_results.py --grid-sweep SWEEP_DIR [--markdown FILE] [--check]
    ch6_results.py SET_DIR [--reference ...] [--step-sweep ...] [--grid-sweep ...] --write-results [FILE]
    ch6_results.py --self-test

SET_DIR holds run directories of `resbed run scenarios/ch6_*.yaml --out
SET_DIR` (a run that fails does not stop the set) and may hold reference runs
too (`resbed reference SCENARIO --out SET_DIR/<dir>`: summary.json "mode":
"reference"; without the key a run is sampled); --reference names reference
run directories elsewhere. --step-sweep reads the sampled-data boundary:
`resbed sweep scenarios/ch6_containment.yaml --grid step=0.001,0.0001,0.00001
...` (one row per h: outcome, t_fail, max |u|). --grid-sweep reads a sweep
over fault patterns and initial states. Every verdict is computed from the
summaries (chapters/ch6/ch6_claims.py): nothing is a fixed string.

Outcomes: a run completes, ends in a named numeric failure (the failure text
names the agent, t and the quantity), or crashes (a process died, went
silent, or any other failure); a crash never passes a check.

The claims: R1 (in continuous time the reversal is survived: the reference
run of ch6_containment completes, followers 1 and 3 end with beta_{i,1}
within 1e-3 of -pi and a finite max |z_{i,1,1}|), R2 (the sampled
implementation at step h survives it, or not), the hull (Fig. 6.2), the
residual set (Fig. 6.3), bounded signals under faults (Fig. 6.4), events
instead of continuous communication, no Zeno behaviour, the Nussbaum gain
against a fixed sign. The acceptance checks (--check exits 1 if one fails;
thresholds fixed in advance, not fitted to a run): ch6_containment sampled
ends in a named numeric failure of an agent (not a crash) or completes; every
completed sampled run has max |u| < 1e3, follower transmissions < 0.1 of
continuous and no Zeno; the no-fault runs (sigma = 1 and 5) and the
loss-of-effectiveness run complete with tail containment error < 0.5 rad;
the sigma = 5 variant is in the hull >= 0.8 of the tail; a reference run
completes with finite signals and no Zeno behaviour (its events located in
continuous time: the estimated bound alone decides), and the reference run of
ch6_containment agrees with an independent integration of the same closed
loop (peak |z_{i,1,1}| of followers 1 and 3 within 1 % of 117.44 rad, tail
containment errors within 10 % of 0.336 / 0.347 / 0.249 rad); no run of the
step sweep crashes. The checks of the sampled set apply when a sampled set is
given: a reference run alone is judged by its own checks, and each claim by
whichever runs it has (one without its runs is "not decided").

--write-results regenerates the tables of chapters/ch6/RESULTS.md (blocks
`claims`, `runs`, `reference`, `steps`, `grid`; a block whose input is not
given is kept, the prose around them is never touched). --self-test
(chapters/ch6/ch6_selftest.py) flips each verdict and each acceptance check
by a mutation of synthetic summaries. Exit 2 on bad input.
"""
import argparse
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
sys.path.insert(0, HERE)
from runreader.results import (add_output_arguments, cell, claims_block, finish, main_guard,  # noqa: E402
                               write_results)
from runreader.run import RunDir, RunError  # noqa: E402
from runreader.sweep import Sweep  # noqa: E402
from ch6_claims import (LABELS, ORDER, U_MAX, acceptance, claims, completed, deltas, fmt, followers,  # noqa: E402
                        leaders, mode, outcome, per, step_rows)

RESULTS_FILE = os.path.join(HERE, "RESULTS.md")


# --------------------------------------------------------------------------- reading


def load(set_dir, reference_dirs=(), reference_runs=None):
    """(sampled {name: summary}, reference {name: summary}) of the run
    directories below set_dir and of the given reference run directories;
    reference_runs, if given, gets {name: RunDir} of the reference runs."""
    sampled, reference = {}, {}
    dirs = []
    if set_dir:
        if not os.path.isdir(set_dir):
            raise RunError("%s: no such directory" % set_dir)
        dirs = [os.path.join(set_dir, d) for d in sorted(os.listdir(set_dir))
                if os.path.isfile(os.path.join(set_dir, d, "summary.json"))]
    for path in dirs + list(reference_dirs):
        run = RunDir(path)
        if "ch6" not in run.summary:
            continue
        target = reference if run.mode == "reference" else sampled
        if path in reference_dirs and run.mode != "reference":
            raise RunError("%s: --reference names a run whose summary says \"mode\": %r" % (path, run.mode))
        target.setdefault(run.name, run.summary)
        if reference_runs is not None and run.mode == "reference":
            reference_runs.setdefault(run.name, run)
    return sampled, reference


# A follower's record (traces/estimate_agent_<i>.csv, containment_agents.hpp): step, time,
# eta_i,1 (q), z_i,1 (q), u_bar_i (q), beta_i (q), psi_i (q), event; q = 2 (report_figures.py
# reads the same columns for Fig. 6.4).
INPUT_COLUMNS = slice(6, 8)


def tail_inputs(run, s):
    """{follower: [(max, median) of |u_bar_i,j| over the sample instants of the
    tail (t >= ch6.tail_start_s), per channel j]} from the run's traces; a
    follower without a trace is left out."""
    import numpy as np
    start = (s.get("ch6") or {}).get("tail_start_s")
    out = {}
    for a in followers(s):
        name = "estimate_agent_%d.csv" % a["id"]
        if start is None or not run.has_trace(name):
            continue
        d = run.trace(name).data
        u = np.abs(d[d[:, 1] >= start, INPUT_COLUMNS])
        if u.size:
            out[a["id"]] = [(float(c.max()), float(np.median(c))) for c in u.T]
    return out


def load_steps(sweep_dir):
    """[(h, summary)] of a sweep over the step (every run that exists)."""
    out = []
    for r in Sweep(sweep_dir).runs():
        if r.exists:
            s = r.open().summary
            out.append((s.get("step_s"), s))
    if not out:
        raise RunError("%s: no run of the step sweep exists" % sweep_dir)
    return out


# --------------------------------------------------------------------------- tables


def order(runs):
    return [n for n in ORDER if n in runs] + sorted(n for n in runs if n not in ORDER)


def run_table(runs, references):
    lines = ["| run | mode | outcome | containment error tail F1/F2/F3 [rad] | in hull (tail) | enters hull at [s] | "
             "max \\|u\\| | beta range F1/F2/F3 | tx followers / leaders (of continuous) | "
             "min inter-event F / L [s] | estimated bound F / L [s] |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    rows = [(n, runs[n]) for n in order(runs)] + [(n, references[n]) for n in order(references)]
    for name, s in rows:
        fs, ls = followers(s), leaders(s)
        o = outcome(s)
        status = o.describe() if o.kind == "completed" else "**%s**" % o.describe()
        beta = " / ".join("[%s, %s]" % (fmt(min(a.get("beta_min_j") or [math.nan])), fmt(max(a.get("beta_max_j") or [math.nan])))
                          if a.get("beta_min_j") else "—" for a in fs)
        cont = fs[0].get("continuous_equivalent") if fs else None
        tx = "%s / %s (%s)" % (per(fs, "transmissions"), per(ls, "transmissions"), fmt(cont))
        if completed(s):
            row = [per(fs, "containment_error_tail"), per(fs, "in_hull_fraction_tail", 2), per(fs, "time_to_enter_hull_s"),
                   per(fs, "max_abs_u"), beta, tx, per(fs, "min_inter_event_s") + " ; " + per(ls, "min_inter_event_s"),
                   per(fs, "inter_event_bound_estimated_s") + " ; " + per(ls, "inter_event_bound_estimated_s")]
        else:
            u = per(fs, "max_abs_u") if fs and any(a.get("max_abs_u") is not None for a in fs) else "—"
            if u == "—" and o.u_at_failure is not None:
                u = "%s (at the failing step)" % fmt(o.u_at_failure)
            row = ["—", "—", "—", u, "—", "—", "—", "—"]
        label = LABELS.get(name, "")
        lines.append("| %s | %s | %s | %s |" % (cell(name + (": " + label if label else "")), mode(s), cell(status),
                                                " | ".join(cell(c) for c in row)))
    return lines


def integrator_line(s):
    """How a reference run was integrated (its summary's "reference" section) and what it cost."""
    ref = s.get("reference") or {}
    it, st = ref.get("integrator") or {}, ref.get("statistics") or {}
    parts = [it.get("method", "integrator not stated")]
    for key, label in (("rtol", "rtol"), ("atol", "atol")):
        if it.get(key) is not None:
            parts.append("%s %g" % (label, it[key]))
    if it.get("jacobian"):
        parts.append("Jacobian " + it["jacobian"])
    for key, label in (("steps", "internal steps"), ("rhs_evaluations", "right-hand-side evaluations"),
                       ("roots_located", "events located"), ("recoverable_rhs_failures", "recoverable RHS failures")):
        if st.get(key) is not None:
            parts.append("%d %s" % (st[key], label))
    if s.get("wall_time_s") is not None:
        parts.append("wall time %.0f s (%s)" % (s["wall_time_s"], s.get("transport", "reference")))
    return ", ".join(parts)


def reference_table(references, tails=None):
    """Per reference run: how it was integrated; per follower: max |z_{i,1,j}|,
    beta_{i,j} at the end, max |u| (every internal step), max and median
    |u_bar| over the tail's sample instants (tails: {name: tail_inputs}),
    tail containment error."""
    tails = tails or {}
    lines = ["| reference run | follower | outcome | max \\|z_i,1,j\\| [rad] | beta_i,j at the end | max \\|u\\| | "
             "tail \\|u_i,j\\| max / median (sample instants) | tail containment error [rad] |",
             "|---|---|---|---|---|---|---|---|"]
    notes = ["", "How each reference run was integrated:", ""]
    for name in order(references):
        notes.append("* %s: %s" % (name, integrator_line(references[name])))
    for name in order(references):
        s = references[name]
        o = outcome(s)
        for a in followers(s):
            tail = tails.get(name, {}).get(a.get("id"))
            lines.append("| %s | %s | %s | %s | %s | %s | %s | %s |" % (
                name, a.get("id"), cell(o.describe()), fmt(a.get("max_abs_z1"), 5),
                "[" + ", ".join("%.7f" % b for b in a.get("beta_final_j") or []) + "]" if a.get("beta_final_j") else "—",
                fmt(a.get("max_abs_u")), ", ".join("%s / %s" % (fmt(m), fmt(md)) for m, md in tail) if tail else "—",
                fmt(a.get("containment_error_tail"))))
    return lines + notes


def step_table(steps):
    lines = ["| h [s] | outcome | t_fail [s] | by agent | quantity | max \\|u\\| reached |", "|---|---|---|---|---|---|"]
    for h, o, u in step_rows(steps):
        kind = {"completed": "completed", "numeric": "numeric failure", "crash": "crash"}[o.kind]
        t_fail = "—" if o.kind == "completed" else "%.6g" % (o.t if o.t is not None else o.t_end)
        lines.append("| %g | %s | %s | %s | %s | %s |" % (
            h, kind, t_fail, o.agent if o.agent is not None else "—", cell(o.quantity or ("—" if o.kind != "crash" else o.text[:80])),
            fmt(u) if u is not None else "—"))
    return lines


def claims_table(cl):
    lines = ["| claim of section 6.5 | measured | verdict |", "|---|---|---|"]
    for c in cl:
        lines.append("| %s | %s | %s |" % (cell(c.name), cell(c.value), cell(c.unit)))
    return lines


def acceptance_table(checks):
    lines = ["| run | check | result | evidence |", "|---|---|---|---|"]
    for c in checks:
        lines.append("| %s | %s | %s | %s |" % (c.run, cell(c.name), c.result, cell(c.value)))
    return lines


def report(runs, references, steps, tails=None):
    """(blocks {key: Markdown}, checks); tails: {reference name: tail_inputs}."""
    checks = acceptance(runs, references, steps)
    cl = claims(runs, references, steps)
    blocks = {"claims-table": "\n".join(claims_table(cl)) + "\n", "claims": claims_block(cl)}
    if runs or references:
        blocks["runs"] = "\n".join(run_table(runs, references) + ["", "Acceptance checks:", ""] +
                                   acceptance_table(checks)) + "\n"
    if references:
        blocks["reference"] = "\n".join(reference_table(references, tails)) + "\n"
    if steps:
        blocks["steps"] = "\n".join(step_table(steps)) + "\n"
    return blocks, checks


# --------------------------------------------------------------------------- the grid of fault patterns


def grid_report(sweep_dir, cells=None):
    """(markdown, ok) for a sweep over fault patterns and initial states.

    Every cell's faults come from its summary (ch6.faults: agent, delta,
    onset), never from the cell's name. Claims, counted over the cells:
      * a reversal (some delta < 0) is survived by the sampled
        implementation (reported: R1/R2 say why it is not at h = 1 ms);
      * with only loss-of-effectiveness faults (every delta > 0) the run
        completes with bounded signals (checked: G6).
    Every run must complete with bounded signals or end in a named numeric
    failure of an agent (checked: G6-named): never a crash.
    """
    sweep = Sweep(sweep_dir)
    if cells is None:
        cells = [(r.overrides, r.open().summary if r.exists else None) for r in sweep.runs()]
    keys = sweep.grid_keys
    lines = ["| " + " | ".join("`%s`" % k for k in keys) + " | faults (agent: delta from t) | outcome | "
             "after the first reversal [s] | max \\|u\\| F1/F2/F3 | tail containment error F1/F2/F3 [rad] |",
             "|" + "---|" * (len(keys) + 5)]
    reversal = {"n": 0, "failed": 0, "after": []}
    loe = {"n": 0, "bounded": 0}
    unnamed, missing = [], 0
    for sets, s in cells:
        cols = [cell(sets.get(k, "")) for k in keys]
        if s is None:
            missing += 1
            lines.append("| " + " | ".join(cols) + " | — | not run | — | — | — |")
            continue
        faults = (s.get("ch6") or {}).get("faults", [])
        ftext = ", ".join("%s: %s from %s s" % (f.get("agent"), fmt(f.get("delta")), fmt(f.get("from_s"))) for f in faults) or "none"
        ds = deltas(s)
        reversals = [f.get("from_s") for f in faults if (f.get("delta") or 0) < 0]
        fs = followers(s)
        umax = max((a.get("max_abs_u") if a.get("max_abs_u") is not None else math.inf) for a in fs) if fs else math.inf
        o = outcome(s)
        if o.kind == "completed" and not umax < U_MAX:
            unnamed.append(sets)
        elif o.kind == "crash":
            unnamed.append(sets)
        after = "—"
        if reversals:
            reversal["n"] += 1
            if o.kind != "completed":
                reversal["failed"] += 1
                reversal["after"].append(o.t_end - min(reversals))
                after = fmt(o.t_end - min(reversals))
        elif ds and all(d is not None and d > 0 for d in ds):
            loe["n"] += 1
            loe["bounded"] += o.kind == "completed" and umax < U_MAX
        lines.append("| " + " | ".join(cols) + " | %s | %s | %s | %s | %s |" % (
            cell(ftext), cell(o.describe() if o.kind == "completed" else "**%s**" % o.describe()), after,
            per(fs, "max_abs_u"), per(fs, "containment_error_tail") if o.kind == "completed" else "—"))
    after = reversal["after"]
    head = ["Chapter 6 over a grid of fault patterns and initial states (chapters/ch6/ch6_results.py "
            "--grid-sweep), %d runs%s." % (len(cells), ", %d not run" % missing if missing else ""),
            "", "Common overrides: " + (", ".join("`%s`" % o for o in sweep.common_overrides) or "none"), "",
            "| claim | measured | verdict |", "|---|---|---|",
            "| sampled: a reversal (delta < 0) is survived | %d of %d runs with a reversal fail%s | %s |" % (
                reversal["failed"], reversal["n"],
                ", %s-%s s after the reversal" % (fmt(min(after)), fmt(max(after))) if after else "",
                "does not hold" if reversal["failed"] else ("holds" if reversal["n"] else "not decided")),
            "| G6: loss of effectiveness only (delta > 0): completes, max \\|u\\| < %g | %d of %d | %s |" % (
                U_MAX, loe["bounded"], loe["n"], "holds" if loe["n"] and loe["bounded"] == loe["n"] else "does not hold"),
            "| G6-named: every run completes bounded or ends in a named numeric failure, never a crash | %d of %d | %s |" % (
                len(cells) - missing - len(unnamed), len(cells) - missing, "holds" if not unnamed else "does not hold"), ""]
    ok = not unnamed and not missing and loe["bounded"] == loe["n"]
    return "\n".join(head + lines) + "\n", ok


# --------------------------------------------------------------------------- main


def run(a):
    if a.self_test:
        from ch6_selftest import self_test
        return self_test()
    blocks, failures, text = {}, [], ""
    if a.grid_sweep:
        grid_text, ok = grid_report(a.grid_sweep)
        blocks["grid"] = grid_text
        text = grid_text
        if not ok:
            failures.append("grid: G6 or G6-named")
    if a.set_dir or a.reference or a.step_sweep:
        reference_runs = {}
        runs, references = load(a.set_dir, a.reference or [], reference_runs)
        steps = load_steps(a.step_sweep) if a.step_sweep else None
        if not (runs or references or steps):
            raise RunError("no chapter-6 runs in %s" % (a.set_dir or a.reference))
        tails = {n: tail_inputs(r, references[n]) for n, r in reference_runs.items()}
        more, checks = report(runs, references, steps, tails)
        blocks.update(more)
        failures += ["%s: %s" % (c.run, c.name) for c in checks if not c.ok]
        text = "\n".join(["### Claims of section 6.5", "", blocks["claims-table"]] +
                         (["### Runs", "", blocks["runs"]] if "runs" in blocks else []) +
                         (["### Reference runs", "", blocks["reference"]] if "reference" in blocks else []) +
                         (["### The sampled-data boundary (ch6_containment over h)", "", blocks["steps"]]
                          if "steps" in blocks else []))
    if not blocks:
        raise RunError("give SET_DIR, --reference, --step-sweep, --grid-sweep or --self-test")
    if a.write_results:
        blocks.pop("claims-table", None)  # the claims block is the same table, in the index's columns
        if not (a.set_dir or a.reference or a.step_sweep):
            blocks.pop("claims", None)
        write_results(a.write_results, blocks, "chapters/ch6/ch6_results.py --write-results")
    return finish("ch6_results", text, failures, a)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("set_dir", nargs="?")
    ap.add_argument("--reference", action="append", metavar="RUN_DIR",
                    help="a reference run directory (`resbed reference`; repeatable)")
    ap.add_argument("--step-sweep", metavar="SWEEP_DIR", help="a resbed sweep of ch6_containment over the step h")
    ap.add_argument("--grid-sweep", metavar="SWEEP_DIR", help="a resbed sweep with --grid cells (fault patterns, initial states)")
    ap.add_argument("--self-test", action="store_true", help="every verdict and check must flip on its mutation")
    add_output_arguments(ap, RESULTS_FILE)
    a = ap.parse_args()
    return main_guard("ch6_results", lambda: run(a))


if __name__ == "__main__":
    sys.exit(main())
