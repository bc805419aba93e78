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
Standard library and python3-yaml.
"""
import argparse
import csv
import json
import math
import os
import sys

import yaml  # python3-yaml

LITERAL = "ch4_power_grid"
NO_COMP = "ch4_no_attack_compensation"
ORACLE = "ch4_diagnostic_oracle"
# A family: a method and its ablations (the no-compensation run is common to
# all: with v = 0 neither the sign nor eps_i of (4.21) matters).
FAMILIES = {
    "as printed": {"method": LITERAL, "no_dr": "ch4_no_disturbance_rejection", "periodic": "ch4_periodic"},
    "VARIANT sign": {"method": "ch4_variant_compensation_sign", "no_dr": "ch4_variant_no_disturbance_rejection",
                     "periodic": "ch4_variant_periodic"},
    "VARIANT tuned": {"method": "ch4_variant_tuned", "no_dr": "ch4_variant_tuned_no_disturbance_rejection",
                      "periodic": "ch4_variant_tuned_periodic"},
}
# --check requires the acceptance checks of this family (the thesis as printed
# is reported, not enforced: docs/results.md says where and why it fails).
CHECKED_FAMILY = "VARIANT tuned"
LABELS = {
    LITERAL: "proposed method, as printed",
    "ch4_no_disturbance_rejection": "as printed, without disturbance rejection (Fig. 4.4)",
    NO_COMP: "without attack compensation (Fig. 4.5)",
    "ch4_periodic": "as printed, periodic communication",
    "ch4_variant_compensation_sign": "VARIANT sign: (4.21) with the sign of the proof",
    "ch4_variant_no_disturbance_rejection": "VARIANT sign, without disturbance rejection",
    "ch4_variant_periodic": "VARIANT sign, periodic communication",
    "ch4_variant_tuned": "VARIANT tuned: the sign of the proof and eps_i = 0.5",
    "ch4_variant_tuned_no_disturbance_rejection": "VARIANT tuned, without disturbance rejection",
    "ch4_variant_tuned_periodic": "VARIANT tuned, periodic communication",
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
            internals[a["id"]] = [(float(r["time"]), float(r["eps_hat"]), float(r["mu_sq"]), float(r["varpi"]))
                                  for r in rows]
    with open(os.path.join(path, "scenario.yaml")) as f:
        resolved = yaml.safe_load(f)
    agents_spec = {a["id"]: a.get("event_resilient", {}) for a in resolved["agents"]}
    return {"summary": s, "internals": internals, "agents_spec": agents_spec}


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
    for agent, rows in run["internals"].items():
        series = [(t, e) for t, e, _, _ in rows]
        values = [v for _, v in series]
        if not values or not all(math.isfinite(v) for v in values):
            verdicts[agent] = (False, float("nan"))
            continue
        last = [v for t, v in series if t >= end - end / 6]
        before = [v for t, v in series if end - end / 3 <= t < end - end / 6]
        ok = max(last) <= 1.5 * max(before) + 1.0 if before else True
        verdicts[agent] = (ok, max(values))
    return verdicts


def zeno_bound(run):
    """(4.60): t_i,k+1 - t_i,k >= varsigma / (rbar (rho + q)), rbar a bound of
    |d ||mu_i||^2 / dt|, estimated here as the largest growth rate of mu_sq
    between recorded rows (resets at events excluded). None without internals."""
    bounds = []
    for agent, rows in run["internals"].items():
        er = run["agents_spec"][agent]
        rbar = 0.0
        for (t0, _, m0, _), (t1, _, m1, _) in zip(rows, rows[1:]):
            if m1 >= m0 and t1 > t0:
                rbar = max(rbar, (m1 - m0) / (t1 - t0))
        if rbar > 0:
            bounds.append(er["varsigma"] / (rbar * (er["rho"] + er["q"])))
    return min(bounds) if bounds else None


def acceptance(method, no_dr, periodic):
    checks = []
    pre_m, pre_nodr = window(method, "pre_attack"), window(no_dr, "pre_attack")
    checks.append(("disturbance rejection: pre_attack MSE at least 100x below the no-disturbance-rejection run's",
                   f"{fmt(pre_m)} vs {fmt(pre_nodr)} (x{fmt(pre_nodr / pre_m)})", pre_nodr >= 100 * pre_m))
    tx_m, _, _ = totals(method)
    tx_p, _, _ = totals(periodic)
    tail_m, tail_p = method["summary"]["metrics"]["mse_tail"], periodic["summary"]["metrics"]["mse_tail"]
    checks.append(("event-triggered transmissions at most 20% of the periodic run's",
                   f"{tx_m} / {tx_p} = {fmt(tx_m / tx_p)}", tx_m <= 0.2 * tx_p))
    checks.append(("event-triggered mse_tail within 2x of the periodic run's (at most twice it)",
                   f"{fmt(tail_m)} vs {fmt(tail_p)} (ratio {fmt(tail_m / tail_p)})", tail_m <= 2 * tail_p))
    mins = [a.get("min_inter_event_s") for a in method["summary"]["agents"]]
    checks.append(("no Zeno behaviour: min_inter_event_s per agent positive",
                   ", ".join(fmt(m) for m in mins), all(m is not None and m > 0 for m in mins)))
    verdicts = eps_hat_bounded(method)
    checks.append(("epsilon-hat_i bounded (finite; no sustained growth over the last 5 s)",
                   ", ".join(f"agent {a}: max {fmt(m)}" for a, (_, m) in sorted(verdicts.items())),
                   bool(verdicts) and all(ok for ok, _ in verdicts.values())))
    return checks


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
    required = [LITERAL, NO_COMP] + list(FAMILIES[CHECKED_FAMILY].values()) if args.check else [LITERAL, NO_COMP]
    missing = [n for n in required if n not in runs]
    if missing:
        print(f"ch4_results: missing runs in {args.set_dir}: {', '.join(missing)}", file=sys.stderr)
        return 2

    out = []
    lit = runs[LITERAL]
    transports = sorted({r["summary"]["transport"] for r in runs.values()})
    out.append(f"Runs: {len(runs)} scenarios (transport {', '.join(transports)}, seed {lit['summary']['seed']}, "
               f"{lit['summary']['steps_completed']} steps of {lit['summary']['step_s']} s).\n")
    out.append("| run | MSE pre_attack [10,20] s | MSE post_attack [20,30] s | mse_tail | transmissions | "
               "periodic equivalent | ratio | blocked | min inter-event [s] | (4.60) bound [s] | epsilon-hat final (agents 1-4) | trace digest |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, run in runs.items():
        s = run["summary"]
        tx, periodic, blocked = totals(run)
        mins = [a.get("min_inter_event_s") for a in s["agents"]]
        eps = [a.get("epsilon_hat_final") for a in s["agents"]]
        known = [m for m in mins if m is not None]
        out.append(f"| {LABELS[name]} (`{name}`) | {fmt(window(run, 'pre_attack'))} | {fmt(window(run, 'post_attack'))} | "
                   f"{fmt(s['metrics']['mse_tail'])} | {tx} | {periodic} | {fmt(tx / periodic if periodic else None)} | "
                   f"{blocked} | {fmt(min(known) if known else None)} | {fmt(zeno_bound(run))} | "
                   f"{', '.join(fmt(e) for e in eps)} | `{s['trace_digest']}` |")
    out.append("")

    failed_checked = False
    for family, members in FAMILIES.items():
        if not all(m in runs for m in members.values()):
            continue
        method, no_dr, per = (runs[members[k]] for k in ("method", "no_dr", "periodic"))
        checks = acceptance(method, no_dr, per)
        out.append(f"Acceptance checks, {family} (`{members['method']}` with its ablations):\n")
        out.append("| acceptance check | measured | holds |")
        out.append("|---|---|---|")
        for what, measured, ok in checks:
            out.append(f"| {what} | {measured} | {'yes' if ok else '**no**'} |")
        out.append("")
        if family == CHECKED_FAMILY and not all(ok for _, _, ok in checks):
            failed_checked = True

        post = {k: window(runs[m], "post_attack") for k, m in members.items()}
        pre = {k: window(runs[m], "pre_attack") for k, m in members.items()}
        post["no_comp"], pre["no_comp"] = window(runs[NO_COMP], "post_attack"), window(runs[NO_COMP], "pre_attack")
        lowest = min(("method", "no_dr", "no_comp"), key=lambda k: post[k])
        names = {"method": "the method", "no_dr": "no disturbance rejection", "no_comp": "no attack compensation"}
        claims = [
            ("Fig. 4.3: the estimates track the states despite DoS and deception (post_attack MSE within 10x of pre_attack)",
             f"post_attack {fmt(post['method'])}, pre_attack {fmt(pre['method'])}", post["method"] < 10 * pre["method"]),
            ("Fig. 4.4: without disturbance rejection the estimates are worse",
             f"pre_attack {fmt(pre['no_dr'])} vs {fmt(pre['method'])}", pre["no_dr"] > pre["method"]),
            ("Fig. 4.5: without attack compensation the estimates are worse after 20 s",
             f"post_attack {fmt(post['no_comp'])} vs {fmt(post['method'])}", post["no_comp"] > post["method"]),
            ("Fig. 4.6: epsilon-hat_i bounded", checks[-1][1], checks[-1][2]),
            ("Fig. 4.7: the method has the lowest MSE after the deception attack starts",
             f"lowest post_attack MSE: {names[lowest]}", lowest == "method"),
        ]
        out.append(f"Claims of section 4.6, {family}:\n")
        out.append("| claim | resbed measures | holds |")
        out.append("|---|---|---|")
        for what, measured, ok in claims:
            out.append(f"| {what} | {measured} | {'yes' if ok else '**no**'} |")
        out.append("")
    if ORACLE in runs:
        o = runs[ORACLE]
        out.append(f"Diagnostic: with the true f(t) as compensation, post_attack MSE {fmt(window(o, 'post_attack'))} "
                   f"(pre_attack {fmt(window(o, 'pre_attack'))}): the gains and the event-based scheme cope with the "
                   f"attack once v_i is right.\n")

    text = "\n".join(out)
    print(text)
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(text + "\n")
    if args.check and failed_checked:
        print(f"ch4_results: acceptance checks of '{CHECKED_FAMILY}' failed", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
