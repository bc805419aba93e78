#!/usr/bin/python3
"""Chapter 4 results: acceptance checks and the thesis-claims table.

    ch4_results.py SET_DIR [--markdown FILE] [--check]
    ch4_results.py --sweep SWEEP_DIR [--seeds 1-20] [--markdown FILE] [--check]
    ch4_results.py SET_DIR --sweep SWEEP_DIR --write-results [FILE]

SET_DIR holds the runs of `resbed run scenarios/ch4_*.yaml --out SET_DIR`
(one sub-directory per scenario name). The tool reads each run's
summary.json and traces, computes the acceptance checks of the chapter-4
issue and the comparisons behind the claims of thesis section 4.6, and
prints them as Markdown (chapters/ch4/RESULTS.md's tables are this
output). Every family (the method as printed, VARIANT sign, VARIANT tuned,
each with its ablations) gets the same checks; with --check it exits 1 when
a check of the family CHECKED_FAMILY fails (the others, and the thesis
claims, are reported, not enforced: resbed says where they do not hold).

--sweep SWEEP_DIR reads a `resbed sweep` directory (runs.json) of the
random-DoS scenarios (scenarios/ch4_random_dos_*.yaml, or the thesis ones):
the runs of one grid cell and seed form a set, and the tool tables per
family and check in how many seeds it holds and the median and range of
its metric. With --check it exits 1 when a check of CHECKED_FAMILY fails in
any seed.

--write-results regenerates the tables of chapters/ch4/RESULTS.md: its
block `set` from SET_DIR, `sweep` from SWEEP_DIR, `claims` (the verdicts
with the random-DoS seed counts) from both; a block whose input is not given
is kept, and the prose around them is never touched. Exit 2 on bad
input. Reads the runs through tools/runreader (numpy, python3-yaml).
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from runreader.results import (Check, add_output_arguments, claims_block, finish, main_guard, seed_table,  # noqa: E402
                               sweep_sets, write_results)
from runreader.results import cell as md_cell  # noqa: E402
from runreader.run import RunDir, RunError, find_runs, parse_seed_range  # noqa: E402
from runreader.sweep import Sweep  # noqa: E402

RESULTS_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "RESULTS.md")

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
# is reported, not enforced: chapters/ch4/RESULTS.md says where and why it fails).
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


def load_run(run_dir):
    run_dir = run_dir if isinstance(run_dir, RunDir) else RunDir(run_dir)
    run_dir.require_success()
    s = run_dir.summary
    resolved = run_dir.scenario
    agents_spec = {a["id"]: a.get("event_resilient", {}) for a in resolved["agents"]}
    B = resolved["plant"]["B"]
    internals, s_rate = {}, {}
    for a in s["agents"]:
        name = f"internals_agent_{a['id']}.csv"
        if run_dir.has_trace(name):
            internals[a["id"]] = [(r["time"], r["eps_hat"], r["mu_sq"], r["varpi"]) for r in run_dir.trace(name).records()]
        s_rate[a["id"]] = max_signal_rate(run_dir.trace(f"estimate_agent_{a['id']}.csv"), B)
    return {"summary": s, "internals": internals, "agents_spec": agents_spec, "s_rate": s_rate, "path": run_dir.path}


InputError = RunError  # bad input: exit 2


def max_signal_rate(trace, B):
    """max ||s(t_{k+1}) - s(t_k)|| / (t_{k+1} - t_k) over the recorded rows of the
    estimate trace [xhat; dhat], s = xhat + B dhat (4.4). An estimate of
    sup ||s'|| from the traces (at the recording interval: a lower estimate
    of the true supremum)."""
    n = len(B)
    best, prev = 0.0, None
    for r in trace.records():
        z = [r[f"z{k + 1}"] for k in range(n + len(B[0]))]
        sig = [z[i] + sum(B[i][j] * z[n + j] for j in range(len(B[0]))) for i in range(n)]
        t = r["time"]
        if prev is not None and t > prev[0]:
            rate = math.sqrt(sum((a - b) ** 2 for a, b in zip(sig, prev[1]))) / (t - prev[0])
            if not math.isfinite(rate):
                return math.inf
            best = max(best, rate)
        prev = (t, sig)
    return best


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
    at most 1.5x the max over the sixth before it (+ 1). agent -> (ok, max, growth)."""
    end = run["summary"]["sim_time_s"]
    verdicts = {}
    for agent, rows in run["internals"].items():
        series = [(t, e) for t, e, _, _ in rows]
        values = [v for _, v in series]
        if not values or not all(math.isfinite(v) for v in values):
            verdicts[agent] = (False, float("nan"), float("inf"))
            continue
        last = [v for t, v in series if t >= end - end / 6]
        before = [v for t, v in series if end - end / 3 <= t < end - end / 6]
        growth = max(last) / (1.5 * max(before) + 1.0) if before else 0.0
        ok = growth <= 1.0
        verdicts[agent] = (ok, max(values), growth)
    return verdicts


def zeno_bounds(run):
    """(4.60) per agent: t_i,k+1 - t_i,k >= varsigma / (rbar (rho + q)).

    rbar bounds |d ||mu_i||^2 / dt| = |2 mu_i^T s_i'| <= 2 ||mu_i|| ||s_i'||.
    From the design constants: in event mode ||mu_i||^2 < varpi_i, and (4.8)
    gives varpi_i' <= -rho varpi_i + varsigma, so varpi_i <= varpi_max =
    max(varpi_i(0), varsigma/rho) for all t. ESTIMATED from the traces:
    sup ||s_i'|| (max_signal_rate). So rbar = 2 sqrt(varpi_max) sup||s_i'||.
    Returns agent -> (bound [s], varpi_max, sup||s'||)."""
    out = {}
    for agent, er in run["agents_spec"].items():
        rho, q, vs, v0 = er["rho"], er["q"], er["varsigma"], er["varpi0"]
        varpi_max = max(v0, vs / rho)
        rate = run["s_rate"].get(agent)
        if rate is None:
            continue
        rbar = 2.0 * math.sqrt(varpi_max) * rate
        bound = vs / (rbar * (rho + q)) if rbar > 0 and math.isfinite(rbar) else (0.0 if rbar else math.inf)
        out[agent] = (bound, varpi_max, rate)
    return out


def zeno_bound(run):
    bounds = [b for b, _, _ in zeno_bounds(run).values()]
    return min(bounds) if bounds else None


def check(what, measured, ok, metric, unit):
    return Check(what, bool(ok), measured, metric, unit)


def acceptance(method, no_dr, periodic):
    checks = []
    pre_m, pre_nodr = window(method, "pre_attack"), window(no_dr, "pre_attack")
    checks.append(check("disturbance rejection: pre_attack MSE at least 100x below the no-disturbance-rejection run's",
                        f"{fmt(pre_m)} vs {fmt(pre_nodr)} (x{fmt(pre_nodr / pre_m)})", pre_nodr >= 100 * pre_m,
                        pre_nodr / pre_m, "factor"))
    tx_m, _, _ = totals(method)
    tx_p, _, _ = totals(periodic)
    tail_m, tail_p = method["summary"]["metrics"]["mse_tail"], periodic["summary"]["metrics"]["mse_tail"]
    checks.append(check("event-triggered transmissions at most 20% of the periodic run's",
                        f"{tx_m} / {tx_p} = {fmt(tx_m / tx_p)}", tx_m <= 0.2 * tx_p, tx_m / tx_p, "ratio"))
    checks.append(check("event-triggered mse_tail within 2x of the periodic run's (at most twice it)",
                        f"{fmt(tail_m)} vs {fmt(tail_p)} (ratio {fmt(tail_m / tail_p)})", tail_m <= 2 * tail_p,
                        tail_m / tail_p, "ratio"))
    h = method["summary"]["step_s"]
    mins = {a["id"]: a.get("min_inter_event_event_mode_s") for a in method["summary"]["agents"]}
    bounds = zeno_bounds(method)
    parts, ok, steps = [], bool(mins), []
    for agent in sorted(mins):
        m = mins[agent]
        b = bounds.get(agent, (None, None, None))[0]
        agent_ok = m is not None and m > 1.5 * h and b is not None and m >= b
        ok = ok and agent_ok
        steps.append(m / h if m is not None else math.nan)
        parts.append(f"{agent}: {fmt(m)} vs {fmt(b)}")
    checks.append(check("no Zeno behaviour: every agent's minimum event-mode inter-event time is more than one step "
                        "and at least the (4.60) bound (varpi_max from the design constants, sup||s'|| estimated "
                        "from the traces)", "; ".join(parts), ok, min(steps) if steps else math.nan,
                        "steps (min over agents)"))
    verdicts = eps_hat_bounded(method)
    checks.append(check("epsilon-hat_i bounded (finite; no sustained growth over the last 5 s)",
                        ", ".join(f"agent {a}: max {fmt(m)}" for a, (_, m, _) in sorted(verdicts.items())),
                        bool(verdicts) and all(ok for ok, _, _ in verdicts.values()),
                        max((g for _, _, g in verdicts.values()), default=math.nan),
                        "max last 5 s / (1.5 max 5 s before + 1), holds <= 1"))
    return checks


def claims(family_runs, no_comp, checks):
    """The claims of section 4.6 for a family: {method, no_dr, periodic} runs and the no-compensation run."""
    post = {k: window(r, "post_attack") for k, r in family_runs.items()}
    pre = {k: window(r, "pre_attack") for k, r in family_runs.items()}
    post["no_comp"], pre["no_comp"] = window(no_comp, "post_attack"), window(no_comp, "pre_attack")
    lowest = min(("method", "no_dr", "no_comp"), key=lambda k: post[k])
    names = {"method": "the method", "no_dr": "no disturbance rejection", "no_comp": "no attack compensation"}
    other = min(post["no_dr"], post["no_comp"])
    return [
        check("Fig. 4.3: the estimates track the states despite DoS and deception (post_attack MSE within 10x of pre_attack)",
              f"post_attack {fmt(post['method'])}, pre_attack {fmt(pre['method'])}", post["method"] < 10 * pre["method"],
              post["method"] / pre["method"], "post/pre"),
        check("Fig. 4.4: without disturbance rejection the estimates are worse",
              f"pre_attack {fmt(pre['no_dr'])} vs {fmt(pre['method'])}", pre["no_dr"] > pre["method"],
              pre["no_dr"] / pre["method"], "factor"),
        check("Fig. 4.5: without attack compensation the estimates are worse after 20 s",
              f"post_attack {fmt(post['no_comp'])} vs {fmt(post['method'])}", post["no_comp"] > post["method"],
              post["no_comp"] / post["method"], "factor"),
        check("Fig. 4.6: epsilon-hat_i bounded", checks[-1].value, checks[-1].ok, checks[-1].metric,
              checks[-1].unit),
        check("Fig. 4.7: the method has the lowest MSE after the deception attack starts",
              f"lowest post_attack MSE: {names[lowest]}", lowest == "method", post["method"] / other,
              "method / best ablation"),
    ]


def family_tables(runs):
    """runs: scenario name (thesis names) -> loaded run. Returns
    [(family, members, checks, claims)] for every family whose runs are all there."""
    out = []
    for family, members in FAMILIES.items():
        if not all(m in runs for m in members.values()) or NO_COMP not in runs:
            continue
        fr = {k: runs[m] for k, m in members.items()}
        checks = acceptance(fr["method"], fr["no_dr"], fr["periodic"])
        out.append((family, members, checks, claims(fr, runs[NO_COMP], checks)))
    return out


def load_set(set_dir):
    return {name: load_run(r) for name, r in find_runs(set_dir, list(LABELS)).items()}


def single_set(set_dir, check_mode, runs=None):
    runs = runs if runs is not None else load_set(set_dir)
    required = [LITERAL, NO_COMP] + list(FAMILIES[CHECKED_FAMILY].values()) if check_mode else [LITERAL, NO_COMP]
    missing = [n for n in required if n not in runs]
    if missing:
        raise InputError(f"missing runs in {set_dir}: {', '.join(missing)}")
    out = []
    lit = runs[LITERAL]
    transports = sorted({r["summary"]["transport"] for r in runs.values()})
    out.append(f"Runs: {len(runs)} scenarios (transport {', '.join(transports)}, seed {lit['summary']['seed']}, "
               f"{lit['summary']['steps_completed']} steps of {lit['summary']['step_s']} s).\n")
    out.append("| run | MSE pre_attack [10,20] s | MSE post_attack [20,30] s | mse_tail | transmissions | "
               "periodic equivalent | ratio | blocked | min event-mode inter-event [s] | (4.60) bound [s] | "
               "epsilon-hat final (agents 1-4) | trace digest |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, run in runs.items():
        s = run["summary"]
        tx, periodic, blocked = totals(run)
        mins = [a.get("min_inter_event_event_mode_s") for a in s["agents"]]
        eps = [a.get("epsilon_hat_final") for a in s["agents"]]
        known = [m for m in mins if m is not None]
        out.append(f"| {LABELS[name]} (`{name}`) | {fmt(window(run, 'pre_attack'))} | {fmt(window(run, 'post_attack'))} | "
                   f"{fmt(s['metrics']['mse_tail'])} | {tx} | {periodic} | {fmt(tx / periodic if periodic else None)} | "
                   f"{blocked} | {fmt(min(known) if known else None)} | {fmt(zeno_bound(run))} | "
                   f"{', '.join(fmt(e) for e in eps)} | `{s['trace_digest']}` |")
    out.append("")
    out.append("(4.60) bound: varsigma / (rbar (rho + q)) with rbar = 2 sqrt(varpi_max) sup||s_i'||, varpi_max = "
               "max(varpi_i(0), varsigma/rho) from the design constants and sup||s_i'|| ESTIMATED from the estimate "
               "traces (finite differences over the recorded rows); minimum over the agents.\n")
    failed = []
    for family, members, checks, cl in family_tables(runs):
        enforced = family == CHECKED_FAMILY
        out.append(f"Acceptance checks, {family} (`{members['method']}` with its ablations; "
                   f"{'enforced by --check and CTest' if enforced else 'reported, not enforced'}):\n")
        out.append("| acceptance check | measured | holds |")
        out.append("|---|---|---|")
        for c in checks:
            out.append(f"| {md_cell(c.name)} | {md_cell(c.value)} | {c.verdict} |")
            if enforced and not c.ok:
                failed.append(f"{family}: {c.name}")
        out.append("")
        out.append(f"Claims of section 4.6, {family} (reported, never enforced):\n")
        out.append("| claim | resbed measures | holds |")
        out.append("|---|---|---|")
        for c in cl:
            out.append(f"| {md_cell(c.name)} | {md_cell(c.value)} | {c.verdict} |")
        out.append("")
    if ORACLE in runs:
        o = runs[ORACLE]
        out.append(f"Diagnostic: with the true f(t) as compensation, post_attack MSE {fmt(window(o, 'post_attack'))} "
                   f"(pre_attack {fmt(window(o, 'pre_attack'))}): the gains and the event-based scheme cope with the "
                   f"attack once v_i is right.\n")
    return "\n".join(out), failed


RANDOM_PREFIX = "ch4_random_dos_"


def thesis_name(scenario):
    """ch4_random_dos_X -> ch4_X; thesis names unchanged; None for others."""
    name = "ch4_" + scenario[len(RANDOM_PREFIX):] if scenario.startswith(RANDOM_PREFIX) else scenario
    return name if name in LABELS else None


def sweep_results(sweep_dir, seeds=None):
    """{cell: (seeds, {(family, kind, name): [(seed, Check)]}, unusable [(seed, why)])}."""
    out = {}
    for cell, sets in sweep_sets(Sweep(sweep_dir), thesis_name, seeds).items():
        results, unusable, used = {}, [], []
        for seed, members, why in sets:
            used.append(seed)
            if why is None:
                try:
                    tables = family_tables({name: load_run(r) for name, r in members.items()})
                except (RunError, KeyError) as e:
                    why = str(e)
            if why is not None:
                unusable.append((seed, why))
                continue
            for family, _, checks, cl in tables:
                for kind, items in (("check", checks), ("claim", cl)):
                    for c in items:
                        results.setdefault((family, kind, c.name), []).append((seed, c))
        out[cell] = (used, results, unusable)
    return out


def sweep_tables(sweep_dir, seeds=None, results=None):
    out, failures = [], []
    for cell, (seeds, results, unusable) in (results or sweep_results(sweep_dir, seeds)).items():
        where = f"cell `{cell}`, " if cell else ""
        for family in FAMILIES:
            for kind in ("check", "claim"):
                keys = [k for k in results if k[0] == family and k[1] == kind]
                if not keys:
                    continue
                enforced = kind == "check" and family == CHECKED_FAMILY
                head = "Acceptance checks" if kind == "check" else "Claims of section 4.6"
                out.append(f"{head}, {family}, over {len(seeds)} seeds ({where}seeds {seeds[0]}-{seeds[-1]}; "
                           f"{'enforced' if enforced else 'reported, not enforced'}):\n")
                lines, failing = seed_table({k[2]: results[k] for k in keys},
                                            "acceptance check" if kind == "check" else "claim")
                out += lines
                if enforced:
                    failures += [f"{family}: {name}: fails in seeds {bad}" for name, bad in failing]
                out.append("")
        for seed, why in unusable:
            out.append(f"seed {seed} not evaluated ({why})\n")
            failures.append(f"seed {seed} not evaluated")
    return "\n".join(out).rstrip("\n") + "\n", failures


def claims_index(runs, sweep=None):
    """One claim Check per figure claim of section 4.6: its verdict for each
    family on the thesis' DoS pattern, and over the random DoS patterns of a
    sweep when given."""
    by_family = {family: cl for family, _, _, cl in family_tables(runs)}
    counts = {}
    for cell, (_, results, _) in (sweep or {}).items():
        for (family, kind, name), res in results.items():
            if kind == "claim" and not cell:
                counts[(family, name)] = (sum(1 for _, c in res if c.ok), len(res))
    out = []
    first = next(iter(by_family.values()), [])
    for k, c0 in enumerate(first):
        parts, verdicts = [], []
        for family, cl in by_family.items():
            c = cl[k]
            held = counts.get((family, c.name))
            parts.append("%s: %s (%s%s)" % (family, "yes" if c.ok else "no", c.value,
                                            "; %d/%d random DoS seeds" % held if held else ""))
            verdicts.append(c.ok)
        if verdicts and all(verdicts):
            verdict = "holds"
        elif verdicts[0] is False and any(verdicts[1:]):
            verdict = "holds only with a VARIANT"
        else:
            verdict = "does not hold"
        out.append(Check(c0.name, all(verdicts), "; ".join(parts), unit=verdict))
    return out


def run(args):
    if not (args.set_dir or args.sweep):
        raise RunError("give SET_DIR, --sweep SWEEP_DIR, or both (with --write-results)")
    if args.set_dir and args.sweep and not args.write_results:
        raise RunError("give SET_DIR or --sweep SWEEP_DIR (both only with --write-results)")
    blocks, text, failures, sweep = {}, "", [], None
    if args.sweep:
        sweep = sweep_results(args.sweep, parse_seed_range(args.seeds))
        text, failures = sweep_tables(args.sweep, results=sweep)
        blocks["sweep"] = text
    if args.set_dir:
        runs = load_set(args.set_dir)
        text, failures = single_set(args.set_dir, args.check or bool(args.write_results), runs)
        blocks["set"] = text
        if sweep or not args.write_results:  # the claims block states the seed counts too: it needs both
            blocks["claims"] = claims_block(claims_index(runs, sweep))
    if args.write_results:
        write_results(args.write_results, blocks, "chapters/ch4/ch4_results.py --write-results")
        text = "\n".join(blocks[k] for k in ("claims", "set", "sweep") if k in blocks)
    return finish("ch4_results", text, failures, args)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("set_dir", nargs="?")
    ap.add_argument("--sweep", help="a `resbed sweep` directory: the multi-seed tables")
    ap.add_argument("--seeds", help="--sweep only: the seeds to table, e.g. 1-20 (default: all)")
    add_output_arguments(ap, RESULTS_FILE)
    args = ap.parse_args()
    return main_guard("ch4_results", lambda: run(args))


if __name__ == "__main__":
    sys.exit(main())
