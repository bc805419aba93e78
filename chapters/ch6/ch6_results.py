#!/usr/bin/python3
"""Chapter 6 results: the claims table against thesis section 6.5 and the
acceptance checks.

    ch6_results.py SET_DIR [--markdown FILE] [--check]
    ch6_results.py --grid-sweep SWEEP_DIR [--markdown FILE] [--check]
    ch6_results.py --self-test

SET_DIR holds one run directory per scenario name (`resbed run
scenarios/ch6_*.yaml --out SET_DIR`: a run that fails does not stop the set,
which exits 1 listing the failed runs). The tool reads each run's
summary.json (the chapter-6 fields of the summary section `ch6` and the
agents' final stats) and prints Markdown: one row per run (status, the
failure if any, per-follower tail containment error, in-hull fraction, time
to enter the hull, max |u|, beta ranges, transmissions against continuous
communication, minimum inter-event time against the estimated Lemma 6.3.1
bound), then the claims of section 6.5 with the measured evidence, the
equations as printed first and the variants labelled.

--check exits 1 if an acceptance check fails. The checks (thresholds fixed in
advance, not fitted to a run):
  * as printed (ch6_containment): the run ends in a named failure of an
    agent (not NaN in the traces), or completes;
  * every run that completes: all signals bounded (max |u| < U_MAX,
    |beta| < the agent's beta_limit 20 is implied by completing), follower
    transmissions < EVENT_FRACTION of continuous communication, and no Zeno
    (min inter-event >= the estimated bound and > one step) for every agent
    under the event rule;
  * CHECKED runs (no faults at sigma = 1, VARIANT sigma = 5 without faults,
    the loss-of-effectiveness faults only): complete, tail containment error
    < RESIDUAL rad for every follower;
  * VARIANT sigma = 5 without faults: every follower inside the hull for at
    least IN_HULL of the tail.
--self-test mutates a synthetic passing set and requires every check to fail
on its mutation (a check that cannot fail is a defect).
Standard library only.
"""
import argparse
import copy
import json
import math
import os
import sys

LITERAL = "ch6_containment"
LABELS = {
    "ch6_containment": "section 6.5 as printed (faults, events, Nussbaum)",
    "ch6_no_faults": "as printed, without faults",
    "ch6_no_reversals": "as printed, only the faults with delta > 0 (0.7, 0.3, 0.5)",
    "ch6_continuous": "as printed, continuous communication",
    "ch6_continuous_no_faults": "continuous communication, without faults",
    "ch6_fixed_sign": "ablation: Nussbaum gain replaced by +1 (faults)",
    "ch6_fixed_minus": "ablation: gain replaced by -1, the true pre-fault direction (faults)",
    "ch6_fixed_minus_no_faults": "ablation: gain replaced by -1, without faults",
    "ch6_double_reversal": "not in the thesis: both actuators of follower 2 reversed at 10 s",
    "ch6_sigma5": "VARIANT sigma = 5 (faults)",
    "ch6_sigma5_no_faults": "VARIANT sigma = 5, without faults",
}
ORDER = list(LABELS)
CHECKED = ["ch6_no_faults", "ch6_sigma5_no_faults", "ch6_no_reversals"]
HULL_VARIANT = "ch6_sigma5_no_faults"
U_MAX = 1e3          # torque units: 45x the largest |u| of the no-fault run at sigma = 1 (22)
EVENT_FRACTION = 0.1  # events must save at least 90 % of continuous communication
RESIDUAL = 0.5        # rad: half the leaders' unit amplitude
IN_HULL = 0.8         # fraction of the tail


def load(set_dir):
    runs = {}
    for name in ORDER:
        p = os.path.join(set_dir, name, "summary.json")
        if os.path.isfile(p):
            with open(p) as f:
                runs[name] = json.load(f)
    return runs


def followers(s):
    ids = (s.get("ch6") or {}).get("followers", [1, 2, 3])
    return [a for a in s.get("agents", []) if a.get("id") in ids]


def leaders(s):
    ids = (s.get("ch6") or {}).get("leaders", [4, 5, 6])
    return [a for a in s.get("agents", []) if a.get("id") in ids]


def completed(s):
    return bool(s.get("success")) and s.get("steps_completed") == s.get("steps_planned")


def fail_time(s):
    """t at which the run ended: the failing step's t_k (steps 0..k-1 completed), or the end."""
    if completed(s):
        return s.get("sim_time_s", (s.get("steps_completed", 1) - 1) * s.get("step_s", 0.0))
    return s.get("steps_completed", 0) * s.get("step_s", 0.0)


def cell(text):
    """A Markdown table cell: | escaped."""
    return str(text).replace("|", "\\|")


def fmt(v, digits=3):
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int):
        return str(v)
    if not math.isfinite(v):
        return str(v)
    if v != 0 and (abs(v) < 1e-2 or abs(v) >= 1e4):
        return "%.2e" % v
    return "%.*g" % (digits, v)


def per(agents, key, digits=3):
    return " / ".join(fmt(a.get(key), digits) for a in agents)


def fraction(s, who):
    return ((s.get("ch6") or {}).get("transmissions_fraction") or {}).get(who)


def zeno_ok(a, h):
    """min inter-event >= the estimated Lemma 6.3.1 bound and > one step (event rule only)."""
    if a.get("communication") != "event":
        return True
    m, b = a.get("min_inter_event_s"), a.get("inter_event_bound_estimated_s")
    if m is None:  # fewer than two events: nothing to accumulate
        return True
    return m > h * 1.5 and (b is None or m >= b)


def named_failure(s):
    """The run ended in a failure an agent named (its quantity), not NaN in a trace or a crash."""
    msg = s.get("failure", "")
    return "agent" in msg and ("blow-up" in msg or "not finite" in msg or "CVODE" in msg)


def acceptance(runs):
    """[(name, check, ok, evidence)]"""
    out = []
    s = runs.get(LITERAL)
    if s is None:
        out.append((LITERAL, "run present", False, "no run"))
    elif not completed(s):
        msg = s.get("failure", "")
        named = named_failure(s) or ("agent" in msg and "exited" in msg)
        out.append((LITERAL, "ends in a named failure of an agent (not NaN in the traces)", named,
                    "t = %.3f s: %s" % (fail_time(s), msg[:160])))
    for name, s in runs.items():
        if not completed(s):
            continue
        h = s.get("step_s", 1e-3)
        fs = followers(s)
        umax = max((a.get("max_abs_u") or math.inf) for a in fs) if fs else math.inf
        out.append((name, "signals bounded: max |u| < %g" % U_MAX, umax < U_MAX, "max |u| = %s" % fmt(umax)))
        if all(a.get("communication") == "event" for a in fs):
            fr = fraction(s, "followers")
            out.append((name, "follower transmissions < %g of continuous" % EVENT_FRACTION,
                        fr is not None and fr < EVENT_FRACTION, "fraction = %s" % fmt(fr)))
        bad = [a["id"] for a in s.get("agents", []) if not zeno_ok(a, h)]
        out.append((name, "no Zeno: min inter-event >= estimated bound and > h", not bad,
                    "violated by %s" % bad if bad else "every agent"))
    for name in CHECKED:
        s = runs.get(name)
        if s is None:
            out.append((name, "run present", False, "no run"))
            continue
        out.append((name, "completes", completed(s), "t_end = %.3f s" % fail_time(s) if completed(s)
                    else "fails at %.3f s" % fail_time(s)))
        errs = [a.get("containment_error_tail") for a in followers(s)]
        ok = completed(s) and errs and all(e is not None and e < RESIDUAL for e in errs)
        out.append((name, "tail containment error < %g rad" % RESIDUAL, bool(ok), per(followers(s), "containment_error_tail")))
    s = runs.get(HULL_VARIANT)
    if s is not None:
        fr = [a.get("in_hull_fraction_tail") for a in followers(s)]
        ok = completed(s) and fr and all(f is not None and f >= IN_HULL for f in fr)
        out.append((HULL_VARIANT, "every follower in the hull >= %g of the tail" % IN_HULL, bool(ok),
                    per(followers(s), "in_hull_fraction_tail", 2)))
    return out


def run_table(runs):
    lines = ["| run | status | containment error tail F1/F2/F3 [rad] | in hull (tail) | enters hull at [s] | "
             "max \\|u\\| | beta range F1/F2/F3 | tx followers / leaders (of continuous) | "
             "min inter-event F / L [s] | estimated bound F / L [s] |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for name in ORDER:
        s = runs.get(name)
        if s is None:
            continue
        fs, ls = followers(s), leaders(s)
        status = "completes (%.0f s)" % fail_time(s) if completed(s) else "**fails at %.3f s**" % fail_time(s)
        beta = " / ".join("[%s, %s]" % (fmt(min(a.get("beta_min_j") or [math.nan])), fmt(max(a.get("beta_max_j") or [math.nan])))
                          if a.get("beta_min_j") else "—" for a in fs)
        cont = fs[0].get("continuous_equivalent") if fs else None
        tx = "%s / %s (%s)" % (per(fs, "transmissions"), per(ls, "transmissions"), fmt(cont))
        if completed(s):
            row = [per(fs, "containment_error_tail"), per(fs, "in_hull_fraction_tail", 2), per(fs, "time_to_enter_hull_s"),
                   per(fs, "max_abs_u"), beta, tx, per(fs, "min_inter_event_s") + " ; " + per(ls, "min_inter_event_s"),
                   per(fs, "inter_event_bound_estimated_s") + " ; " + per(ls, "inter_event_bound_estimated_s")]
        else:
            row = ["—", "—", "—", "— (stats lost with the failed agent)" if not fs or fs[0].get("max_abs_u") is None
                   else per(fs, "max_abs_u"), "—", "—", "—", "—"]
        lines.append("| %s: %s | %s | %s |" % (name, LABELS[name], status, " | ".join(row)))
    return lines


def claim_rows(runs):
    def get(name):
        return runs.get(name)
    rows = []
    lit, nf, s5 = get(LITERAL), get("ch6_no_faults"), get("ch6_sigma5_no_faults")
    def hull_text(s):
        if s is None:
            return "no run"
        if not completed(s):
            return "fails at %.3f s" % fail_time(s)
        return "in hull %s" % per(followers(s), "in_hull_fraction_tail", 2)
    rows.append(("Followers enter the leaders' hull Z(t) (Fig. 6.2)",
                 "as printed: %s; without faults (sigma = 1): %s; VARIANT sigma = 5 without faults: %s" % (
                     hull_text(lit), hull_text(nf), hull_text(s5)),
                 "no (as printed); only with the VARIANT" if s5 and completed(s5) and all(
                     (a.get("in_hull_fraction_tail") or 0) >= IN_HULL for a in followers(s5)) else "no"))
    def err_text(s):
        if s is None:
            return "no run"
        return "fails at %.3f s" % fail_time(s) if not completed(s) else per(followers(s), "containment_error_tail")
    rows.append(("Containment errors converge to a small residual set (Fig. 6.3)",
                 "tail max ||y_i - r_i||: as printed %s; no faults %s; delta > 0 faults only %s; VARIANT sigma = 5 %s" % (
                     err_text(lit), err_text(nf), err_text(get("ch6_no_reversals")), err_text(s5)),
                 "not with the printed faults; yes without reversals"))
    bounded = [n for n in ORDER if n in runs and completed(runs[n])]
    failed = ["%s (%.3f s)" % (n, fail_time(runs[n])) for n in ORDER if n in runs and not completed(runs[n])]
    rows.append(("All signals bounded under unknown-direction faults (Fig. 6.4)",
                 "completed: %s; failed: %s" % (", ".join(bounded) or "none", ", ".join(failed) or "none"),
                 "no: every run with a reversal fails" if any("containment" in f or "double_reversal" in f for f in failed) else "yes"))
    ev = []
    for n in [LITERAL, "ch6_no_faults", "ch6_sigma5_no_faults"]:
        s = runs.get(n)
        if s is not None and completed(s):
            ev.append("%s: followers %s, leaders %s of continuous" % (n, fmt(fraction(s, "followers")), fmt(fraction(s, "leaders"))))
    rows.append(("Event-triggered instead of continuous communication", "; ".join(ev) or "no completed run", "yes" if ev else "—"))
    z = []
    for n in ["ch6_no_faults", "ch6_sigma5_no_faults"]:
        s = runs.get(n)
        if s is not None and completed(s):
            z.append("%s: min inter-event %s vs bound %s s" % (n, per(s.get("agents", []), "min_inter_event_s"),
                                                               per(s.get("agents", []), "inter_event_bound_estimated_s")))
    rows.append(("No Zeno behaviour (Lemma 6.3.1)", "; ".join(z) or "no completed run", "yes (bound estimated from the samples)" if z else "—"))
    fp, fm = get("ch6_fixed_sign"), get("ch6_fixed_minus_no_faults")
    rows.append(("The Nussbaum gain handles the unknown direction (ablation)",
                 "fixed +1: %s; fixed -1 (known true sign), no faults: %s; Nussbaum, no faults: %s" % (
                     "fails at %.3f s" % fail_time(fp) if fp and not completed(fp) else (err_text(fp)),
                     err_text(fm), err_text(nf)),
                 "the initial direction: yes; a direction change: no"))
    lines = ["| claim of section 6.5 | measured | holds? |", "|---|---|---|"]
    for c, m, h in rows:
        lines.append("| %s | %s | %s |" % (cell(c), cell(m), cell(h)))
    return lines


def report(runs):
    lines = ["### Runs (tool output: chapters/ch6/ch6_results.py)", ""] + run_table(runs)
    lines += ["", "### Claims of section 6.5 (tool output)", ""] + claim_rows(runs)
    checks = acceptance(runs)
    lines += ["", "### Acceptance checks (tool output)", "", "| run | check | result | evidence |", "|---|---|---|---|"]
    for name, what, ok, ev in checks:
        lines.append("| %s | %s | %s | %s |" % (name, cell(what), "pass" if ok else "**FAIL**", cell(ev)))
    return lines, checks


def grid_cells(sweep_dir):
    """[(sets {key: value}, summary or None)] of a `resbed sweep --grid` directory."""
    with open(os.path.join(sweep_dir, "sweep.json")) as f:
        sweep = json.load(f)
    out = []
    for run in sweep["runs"]:
        sets = dict(o.partition("=")[::2] for o in run["overrides"])  # seed first, then common, then the cell
        p = os.path.join(sweep_dir, run["dir"], "summary.json")
        summary = None
        if os.path.isfile(p):
            with open(p) as f:
                summary = json.load(f)
        out.append((sets, summary))
    return sweep, out


def fault_deltas(s):
    return [f.get("delta") for f in (s.get("ch6") or {}).get("faults", [])]


def grid_report(sweep_dir):
    """(markdown, ok) for a sweep over fault patterns and initial states.

    Every cell's faults come from its summary (ch6.faults: agent, delta,
    onset), never from the cell's name. Claims, counted over the cells:
      * a reversal (some delta < 0) ends the run in a named failure of an
        agent within the horizon (reported: the thesis claims the opposite);
      * with only loss-of-effectiveness faults (every delta > 0) the run
        completes with bounded signals (checked: G6).
    Every run must either complete with bounded signals or end in a named
    failure of an agent (checked: G6-named): never NaN in the traces.
    """
    sweep, cells = grid_cells(sweep_dir)
    keys = [g["key"] for g in sweep.get("grid", [])]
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
        deltas = fault_deltas(s)
        reversals = [f.get("from_s") for f in faults if (f.get("delta") or 0) < 0]
        fs = followers(s)
        umax = max((a.get("max_abs_u") or math.inf) for a in fs) if fs else math.inf
        done = completed(s)
        if done:
            outcome = "completes (%.0f s)" % fail_time(s)
        elif named_failure(s):
            outcome = "**fails at %.3f s** (%s)" % (fail_time(s), s.get("failure", "").split(":")[0])
        else:
            outcome = "**fails at %.3f s, not named**: %s" % (fail_time(s), s.get("failure", "")[:80])
            unnamed.append(sets)
        if done and not umax < U_MAX:
            unnamed.append(sets)
        after = "—"
        if reversals:
            reversal["n"] += 1
            if not done:
                reversal["failed"] += 1
                reversal["after"].append(fail_time(s) - min(reversals))
                after = fmt(fail_time(s) - min(reversals))
        elif deltas and all(d > 0 for d in deltas):
            loe["n"] += 1
            loe["bounded"] += done and umax < U_MAX
        lines.append("| " + " | ".join(cols) + " | %s | %s | %s | %s | %s |" % (
            cell(ftext), cell(outcome), after, per(fs, "max_abs_u"),
            per(fs, "containment_error_tail") if done else "—"))
    after = reversal["after"]
    head = ["Chapter 6 over a grid of fault patterns and initial states (tool output of "
            "chapters/ch6/ch6_results.py --grid-sweep), %d runs%s." % (len(cells), ", %d not run" % missing if missing else ""),
            "", "Common overrides: " + (", ".join("`%s`" % o for o in sweep.get("overrides", [])) or "none"), "",
            "| claim | measured | holds? |", "|---|---|---|",
            "| a reversal (delta < 0) is survived (Theorem 6.4.1) | %d of %d runs with a reversal fail%s | %s |" % (
                reversal["failed"], reversal["n"],
                " (named), %s-%s s after the reversal" % (fmt(min(after)), fmt(max(after))) if after else "",
                "no" if reversal["failed"] else ("yes" if reversal["n"] else "—")),
            "| G6: loss of effectiveness only (delta > 0): completes, max \\|u\\| < %g | %d of %d | %s |" % (
                U_MAX, loe["bounded"], loe["n"], "yes" if loe["n"] and loe["bounded"] == loe["n"] else "no"),
            "| G6-named: every run completes bounded or ends in a named agent failure | %d of %d | %s |" % (
                len(cells) - missing - len(unnamed), len(cells) - missing, "yes" if not unnamed else "no"), ""]
    ok = not unnamed and not missing and loe["bounded"] == loe["n"]
    return "\n".join(head + lines) + "\n", ok


def synthetic():
    """A passing set: the shape of real summaries, values of the no-fault runs."""
    def agent(i, follower, frac_tx=350, err=0.3, hull=1.0, m=0.1, b=0.05):
        a = {"id": i, "transmissions": frac_tx, "continuous_equivalent": 60001, "communication": "event",
             "min_inter_event_s": m, "inter_event_bound_estimated_s": b}
        if follower:
            a.update({"containment_error_tail": err, "in_hull_fraction_tail": hull, "time_to_enter_hull_s": 10.0,
                      "max_abs_u": 22.0, "beta_min_j": [-0.4, -0.4], "beta_max_j": [0.0, 0.0]})
        return a
    def run(success=True, steps=60001):
        return {"success": success, "steps_completed": steps, "steps_planned": 60001, "step_s": 0.001,
                "ch6": {"followers": [1, 2, 3], "leaders": [4, 5, 6],
                        "transmissions_fraction": {"followers": 0.006, "leaders": 0.007}},
                "agents": [agent(i, i <= 3) for i in range(1, 7)]}
    runs = {n: run() for n in CHECKED}
    lit = run(False, 2938)
    lit["failure"] = "agent-1 failed: agent 1 (containment_nussbaum) ... numeric blow-up ..."
    runs[LITERAL] = lit
    return runs


def grid_self_test():
    """The grid checks pass on a synthetic sweep directory and fail on each mutation; returns the misses."""
    import tempfile
    def run_summary(delta, success, steps, failure="", umax=22.0):
        r = synthetic()["ch6_no_faults"]
        r.update({"success": success, "steps_completed": steps, "failure": failure})
        r["ch6"]["faults"] = [{"agent": 1, "delta": delta, "from_s": 1.0, "elements": [0]}]
        r["agents"][0]["max_abs_u"] = umax
        return r
    good = [run_summary(-1, False, 2938, "agent-1 failed: agent 1 ... numeric blow-up ..."), run_summary(0.5, True, 60001)]
    def m_loe_fails(c): c[1] = run_summary(0.5, False, 100, "agent-1 failed: agent 1 ... numeric blow-up ...")
    def m_loe_unbounded(c): c[1] = run_summary(0.5, True, 60001, umax=5e3)
    def m_unnamed(c): c[0] = run_summary(-1, False, 2938, "plant: trace value is nan")
    def m_missing(c): c[1] = None
    misses = 0
    for mutate in [None, m_loe_fails, m_loe_unbounded, m_unnamed, m_missing]:
        cells = copy.deepcopy(good)
        if mutate:
            mutate(cells)
        with tempfile.TemporaryDirectory() as d:
            runs = []
            for i, c in enumerate(cells):
                runs.append({"dir": "runs/c%d" % i, "overrides": ["attacks[0].delta=%s" % fault_deltas(good[i])[0]]})
                os.makedirs(os.path.join(d, "runs/c%d" % i))
                if c is not None:
                    with open(os.path.join(d, "runs/c%d" % i, "summary.json"), "w") as f:
                        json.dump(c, f)
            with open(os.path.join(d, "sweep.json"), "w") as f:
                json.dump({"grid": [{"key": "attacks[0].delta"}], "overrides": [], "runs": runs}, f)
            _, ok = grid_report(d)
        if ok != (mutate is None):
            print("self-test: grid %s: ok = %s" % (mutate.__name__ if mutate else "unmutated set", ok))
            misses += 1
        elif mutate:
            print("self-test: grid %s caught" % mutate.__name__)
    return misses


def self_test():
    base = synthetic()
    _, checks = report(base)
    if not all(ok for _, _, ok, _ in checks):
        print("self-test: the synthetic set should pass: %s" % [c for c in checks if not c[2]])
        return 1
    def m_u(r): r["ch6_no_faults"]["agents"][0]["max_abs_u"] = 5e3
    def m_tx(r): r["ch6_no_faults"]["ch6"]["transmissions_fraction"]["followers"] = 1.0
    def m_zeno(r): r["ch6_no_faults"]["agents"][4]["min_inter_event_s"] = 0.001
    def m_bound(r): r["ch6_no_faults"]["agents"][1]["min_inter_event_s"] = 0.04
    def m_err(r): r["ch6_no_reversals"]["agents"][2]["containment_error_tail"] = 0.9
    def m_hull(r): r[HULL_VARIANT]["agents"][0]["in_hull_fraction_tail"] = 0.5
    def m_incomplete(r): r["ch6_no_faults"]["steps_completed"] = 100; r["ch6_no_faults"]["success"] = False
    def m_nan(r): r[LITERAL]["failure"] = "summary: trace value is nan"
    def m_missing(r): del r["ch6_sigma5_no_faults"]
    bad = grid_self_test()
    for mutate in [m_u, m_tx, m_zeno, m_bound, m_err, m_hull, m_incomplete, m_nan, m_missing]:
        r = copy.deepcopy(base)
        mutate(r)
        _, checks = report(r)
        if all(ok for _, _, ok, _ in checks):
            print("self-test: mutation %s is not caught" % mutate.__name__)
            bad += 1
        else:
            print("self-test: %s caught by %s" % (mutate.__name__, [w for _, w, ok, _ in checks if not ok][:1]))
    return 1 if bad else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("set_dir", nargs="?")
    ap.add_argument("--markdown", help="also write the Markdown to this file")
    ap.add_argument("--check", action="store_true", help="exit 1 if an acceptance check fails")
    ap.add_argument("--self-test", action="store_true", help="every check must fail on its mutation")
    ap.add_argument("--grid-sweep", help="a resbed sweep directory with --grid cells (fault patterns, initial states)")
    a = ap.parse_args()
    if a.self_test:
        return self_test()
    if a.grid_sweep:
        try:
            text, ok = grid_report(a.grid_sweep)
        except (OSError, ValueError, KeyError) as e:
            print("ch6_results: %s: %s" % (a.grid_sweep, e), file=sys.stderr)
            return 2
        sys.stdout.write(text)
        if a.markdown:
            with open(a.markdown, "w") as f:
                f.write(text)
        return 1 if a.check and not ok else 0
    if not a.set_dir:
        ap.error("SET_DIR or --self-test")
    runs = load(a.set_dir)
    if not runs:
        print("no chapter-6 runs in %s" % a.set_dir)
        return 2
    lines, checks = report(runs)
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write(text)
    if a.check and not all(ok for _, _, ok, _ in checks):
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
