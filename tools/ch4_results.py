#!/usr/bin/python3
"""Chapter 4 results: acceptance checks and the thesis-claims table.

    ch4_results.py SET_DIR [--markdown FILE] [--check]

SET_DIR holds the runs of `resbed run scenarios/ch4_*.yaml --out SET_DIR`
(one sub-directory per scenario name). The tool reads each run's
summary.json and traces, computes the acceptance checks of the chapter-4
issue and the comparisons behind the claims of thesis section 4.6, and
prints them as Markdown (docs/results.md's chapter-4 section is this
output). With --check it exits 1 when an acceptance check fails (the thesis
claims are reported, not enforced: resbed says where they do not hold).
Standard library only.
"""
import argparse
import csv
import json
import math
import os
import sys

LITERAL = "ch4_power_grid"
NO_DR = "ch4_no_disturbance_rejection"
NO_COMP = "ch4_no_attack_compensation"
PERIODIC = "ch4_periodic"
SIGN = "ch4_variant_compensation_sign"
ORACLE = "ch4_diagnostic_oracle"
LABELS = {
    LITERAL: "proposed method (as printed)",
    NO_DR: "without disturbance rejection (Fig. 4.4)",
    NO_COMP: "without attack compensation (Fig. 4.5)",
    PERIODIC: "periodic communication",
    SIGN: "VARIANT: (4.21) with the sign of the proof",
    ORACLE: "DIAGNOSTIC: oracle compensation v = f(t)",
}


def load_run(path):
    with open(os.path.join(path, "summary.json")) as f:
        s = json.load(f)
    internals = {}
    for a in s["agents"]:
        p = os.path.join(path, "traces", f"internals_agent_{a['id']}.csv")
        if os.path.exists(p):
            with open(p) as f:
                rows = list(csv.DictReader(f))
            internals[a["id"]] = [(float(r["time"]), float(r["eps_hat"])) for r in rows]
    return {"summary": s, "eps_hat": internals}


def fmt(v):
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int,)) and not isinstance(v, bool):
        return str(v)
    if isinstance(v, float) and (math.isnan(v) or math.isinf(v)):
        return str(v)
    return f"{v:.4g}"


def window(run, name):
    return run["summary"]["metrics"]["mse_windows"].get(name)


def totals(run):
    agents = run["summary"]["agents"]
    tx = sum(a["transmissions"] or 0 for a in agents)
    periodic = sum(a["periodic_equivalent"] or 0 for a in agents)
    blocked = sum(a.get("blocked") or 0 for a in agents)
    return tx, periodic, blocked


def eps_hat_bounded(run):
    """Finite, and no sustained growth: max over the last sixth of the run
    at most 1.5x the max over the sixth before it (+ 1)."""
    end = run["summary"]["sim_time_s"]
    verdicts = {}
    for agent, series in run["eps_hat"].items():
        values = [v for _, v in series]
        if not values or not all(math.isfinite(v) for v in values):
            verdicts[agent] = (False, float("nan"))
            continue
        last = [v for t, v in series if t >= end - end / 6]
        before = [v for t, v in series if end - end / 3 <= t < end - end / 6]
        ok = max(last) <= 1.5 * max(before) + 1.0 if before else True
        verdicts[agent] = (ok, max(values))
    return verdicts


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("set_dir")
    ap.add_argument("--markdown", help="also write the Markdown to this file")
    ap.add_argument("--check", action="store_true", help="exit 1 if an acceptance check fails")
    args = ap.parse_args()

    runs = {}
    for name in LABELS:
        path = os.path.join(args.set_dir, name)
        if os.path.exists(os.path.join(path, "summary.json")):
            runs[name] = load_run(path)
    missing = [n for n in (LITERAL, NO_DR, NO_COMP, PERIODIC) if n not in runs]
    if missing:
        print(f"ch4_results: missing runs in {args.set_dir}: {', '.join(missing)}", file=sys.stderr)
        return 2

    out = []
    lit = runs[LITERAL]
    transports = sorted({r["summary"]["transport"] for r in runs.values()})
    out.append(f"Runs: {', '.join(runs)} (transport {', '.join(transports)}, seed {lit['summary']['seed']}, "
               f"{lit['summary']['steps_completed']} steps of {lit['summary']['step_s']} s).\n")
    out.append("| run | MSE pre_attack [10,20] s | MSE post_attack [20,30] s | mse_tail | mse_mean | transmissions | "
               "periodic equivalent | ratio | blocked | min inter-event [s] | epsilon-hat final (agents 1-4) | trace digest |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, run in runs.items():
        s = run["summary"]
        tx, periodic, blocked = totals(run)
        mins = [a.get("min_inter_event_s") for a in s["agents"]]
        eps = [a.get("epsilon_hat_final") for a in s["agents"]]
        out.append(f"| {LABELS[name]} (`{name}`) | {fmt(window(run, 'pre_attack'))} | {fmt(window(run, 'post_attack'))} | "
                   f"{fmt(s['metrics']['mse_tail'])} | {fmt(s['metrics']['mse_mean'])} | {tx} | {periodic} | "
                   f"{fmt(tx / periodic if periodic else None)} | {blocked} | "
                   f"{fmt(min(m for m in mins if m is not None) if any(m is not None for m in mins) else None)} | "
                   f"{', '.join(fmt(e) for e in eps)} | `{s['trace_digest']}` |")
    out.append("")

    checks = []
    pre_lit, pre_nodr = window(lit, "pre_attack"), window(runs[NO_DR], "pre_attack")
    checks.append(("disturbance rejection: pre_attack MSE of the method at least 100x below the ablation's",
                   f"{fmt(pre_lit)} vs {fmt(pre_nodr)} (x{fmt(pre_nodr / pre_lit)})", pre_nodr >= 100 * pre_lit))
    tx_lit, _, _ = totals(lit)
    tx_per, _, _ = totals(runs[PERIODIC])
    tail_lit, tail_per = lit["summary"]["metrics"]["mse_tail"], runs[PERIODIC]["summary"]["metrics"]["mse_tail"]
    checks.append(("event-triggered transmissions at most 20% of the periodic scheme's",
                   f"{tx_lit} / {tx_per} = {fmt(tx_lit / tx_per)}", tx_lit <= 0.2 * tx_per))
    checks.append(("event-triggered mse_tail within 2x of the periodic run's (at most twice it)",
                   f"{fmt(tail_lit)} vs {fmt(tail_per)} (ratio {fmt(tail_lit / tail_per)})", tail_lit <= 2 * tail_per))
    mins = [a.get("min_inter_event_s") for a in lit["summary"]["agents"]]
    checks.append(("no Zeno behaviour: min_inter_event_s reported per agent and positive",
                   ", ".join(fmt(m) for m in mins), all(m is not None and m > 0 for m in mins)))
    verdicts = eps_hat_bounded(lit)
    checks.append(("epsilon-hat_i bounded (finite; no sustained growth over the last 5 s)",
                   ", ".join(f"agent {a}: max {fmt(m)}" for a, (_, m) in sorted(verdicts.items())),
                   bool(verdicts) and all(ok for ok, _ in verdicts.values())))
    out.append("| acceptance check | measured | holds |")
    out.append("|---|---|---|")
    for what, measured, ok in checks:
        out.append(f"| {what} | {measured} | {'yes' if ok else '**no**'} |")
    out.append("")

    # The claims of section 4.6, next to the measurements.
    post = {n: window(r, "post_attack") for n, r in runs.items()}
    pre = {n: window(r, "pre_attack") for n, r in runs.items()}
    claims = []
    lowest_post = min((n for n in (LITERAL, NO_DR, NO_COMP) if post.get(n) is not None), key=lambda n: post[n])
    claims.append(("Fig. 4.3: the estimator tracks the states despite DoS and deception",
                   f"post_attack MSE {fmt(post[LITERAL])} (pre_attack {fmt(pre[LITERAL])})",
                   post[LITERAL] < 10 * pre[LITERAL]))
    claims.append(("Fig. 4.4: without disturbance rejection the estimates are worse",
                   f"pre_attack MSE {fmt(pre[NO_DR])} vs {fmt(pre[LITERAL])}", pre[NO_DR] > pre[LITERAL]))
    claims.append(("Fig. 4.5: without attack compensation the estimates are worse after 20 s",
                   f"post_attack MSE {fmt(post[NO_COMP])} vs {fmt(post[LITERAL])}", post[NO_COMP] > post[LITERAL]))
    claims.append(("Fig. 4.6: epsilon-hat_i bounded",
                   ", ".join(f"{fmt(m)}" for _, (_, m) in sorted(verdicts.items())), checks[-1][2]))
    claims.append(("Fig. 4.7: the proposed method has the lowest MSE after the deception attack starts",
                   f"lowest post_attack MSE: {LABELS[lowest_post]}", lowest_post == LITERAL))
    if SIGN in runs:
        claims.append(("(variant) the sign of the proof restores Fig. 4.5's ordering",
                       f"post_attack MSE {fmt(post[SIGN])} vs no compensation {fmt(post[NO_COMP])}",
                       post[SIGN] < post[NO_COMP]))
    if ORACLE in runs:
        claims.append(("(diagnostic) a perfect compensation through F removes the attack's effect",
                       f"post_attack MSE {fmt(post[ORACLE])} vs pre_attack {fmt(pre[ORACLE])}",
                       post[ORACLE] < 10 * pre[ORACLE]))
    out.append("| claim of section 4.6 | resbed measures | holds |")
    out.append("|---|---|---|")
    for what, measured, ok in claims:
        out.append(f"| {what} | {measured} | {'yes' if ok else '**no**'} |")
    out.append("")

    text = "\n".join(out)
    print(text)
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(text + "\n")
    if args.check and not all(ok for _, _, ok in checks):
        print("ch4_results: acceptance checks failed", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
