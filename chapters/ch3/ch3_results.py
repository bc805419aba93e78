#!/usr/bin/python3
"""Chapter 3 results: acceptance checks and the thesis-claims table.

    ch3_results.py SET_DIR [--markdown FILE] [--check]
    ch3_results.py --sweep SWEEP_DIR [--seeds 1-20] [--compact] [--markdown FILE] [--check]
    ch3_results.py SET_DIR --sweep SWEEP_DIR --write-results [FILE]

SET_DIR holds the runs of
`resbed run scenarios/ch3_fdi.yaml scenarios/ch3_hinf_baseline.yaml scenarios/ch3_variant_alarm_hold.yaml --out SET_DIR`
(one sub-directory per scenario name; the variant is optional). The tool
reads summary.json and the traces (true_state, estimate_agent_<i>,
internals_agent_<i>, attack_log) and computes the acceptance checks.

The attacks are never assumed: the injected bias of every agent comes from
summary.json (`agents[i].bias_phases`, written by the launcher from the
scenario) and is cross-checked against the middlebox's ground truth
(traces/attack_log.csv: delivered - original on measurement:plant->i); a
disagreement is an error (exit 2). Windows, derived from the attack phases:
pre-attack [t1 - 5, t1) with t1 the first attack onset; after each change of
the attacks at b_k, the 5 s before the next change b_{k+1} ([b_{k+1} - 5,
b_{k+1})), and for the last change the last 10 s of the run.

--sweep SWEEP_DIR reads a `resbed sweep` directory (runs.json): the runs of
one grid cell and seed form a set (roles by scenario name: ch3_fdi or
ch3_sweep_fdi is the method, ch3_hinf_baseline or ch3_sweep_hinf_baseline
the baseline, ch3_variant_alarm_hold or ch3_sweep_variant_alarm_hold the
variant) and the tool tables, per cell and check, in how many seeds it holds
and the median and range of its metric.

--write-results regenerates the tables of chapters/ch3/RESULTS.md (its
block `set` from SET_DIR, `sweep` from SWEEP_DIR, `claims` from both; a
block whose input is not given is kept; the prose around them is never
touched).

With --check it exits 1 when any acceptance check fails (single set), or
when any check fails in any seed (--sweep); 2 is bad input. Reads the runs
through tools/runreader (numpy, python3-yaml).
"""
import argparse
import math
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from runreader.results import (Check, add_output_arguments, claims_block, failed, finish, main_guard,  # noqa: E402
                               md_table, seed_table, sweep_sets, write_results)
from runreader.run import RunDir, RunError, find_runs, parse_seed_range  # noqa: E402
from runreader.sweep import Sweep  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
RESULTS_FILE = os.path.join(HERE, "RESULTS.md")

ROLES = {"ch3_fdi": "method", "ch3_hinf_baseline": "baseline", "ch3_variant_alarm_hold": "variant",
         "ch3_sweep_fdi": "method", "ch3_sweep_hinf_baseline": "baseline",
         "ch3_sweep_variant_alarm_hold": "variant"}
LABELS = {"method": "as written", "variant": "variant alarm_hold"}

# Margins of the recovery and baseline checks, derived from the multi-seed
# spread (chapters/ch3/RESULTS.md, "Over 40 seeds"). Over seeds 1-20 of the
# committed scenarios (resbed sweep ... --seeds 1-20), the method's RMS error
# in a window after an attack was at most RECOVERY_WORST times its own
# pre-attack RMS error, and the baseline's at least BASELINE_LEAST times the
# method's. Each margin lies a factor SPREAD_FACTOR beyond that extreme: a
# method 1.5x worse than its worst seed, or a baseline 1.5x better than its
# best seed, fails. Seeds 21-40 (which include the thesis seed 36) were not
# used to set them and are the check: method at most 3.53, baseline at
# least 16.3.
RECOVERY_WORST = 4.29     # max over seeds 1-20 and both windows: method error_after / error_pre
BASELINE_LEAST = 19.4     # min over seeds 1-20 and both windows: baseline error_after / method error_pre
SPREAD_FACTOR = 1.5
RECOVERY_MARGIN = round(SPREAD_FACTOR * RECOVERY_WORST, 1)    # 6.4
BASELINE_MARGIN = round(BASELINE_LEAST / SPREAD_FACTOR, 1)    # 12.9
DETECTION_WINDOW = 2.0    # s: an attacked agent must be in alarm within this time of its attack's onset
TRACKING_TOLERANCE = 0.10  # relative: D2 f_hat within 10% of the injected bias


InputError = RunError  # bad input: exit 2


def load(run_dir):
    """A set member: its summary, traces (as rows of floats) and the verified attack phases."""
    run_dir = run_dir if isinstance(run_dir, RunDir) else RunDir(run_dir)
    run_dir.require_success()
    s = run_dir.summary
    est, internals = {}, {}
    for a in s["agents"]:
        i = a["id"]
        est[i] = run_dir.trace(f"estimate_agent_{i}.csv").records()
        if run_dir.has_trace(f"internals_agent_{i}.csv"):
            internals[i] = run_dir.trace(f"internals_agent_{i}.csv").records()
    run = {"path": run_dir.path, "dir": run_dir, "summary": s, "truth": run_dir.trace("true_state.csv").records(),
           "est": est, "internals": internals}
    run["phases"] = verified_phases(run)
    return run


def verified_phases(run):
    """agent id -> [(start, end, bias)] from summary.json, checked against the attack log."""
    s = run["summary"]
    phases = {}
    for a in s["agents"]:
        if "bias_phases" not in a:
            raise InputError(f"{run['path']}: summary.json agent {a['id']} has no bias_phases (built before they existed?)")
        phases[a["id"]] = [tuple(p) for p in a["bias_phases"]]
    log_path = os.path.join(run["path"], "traces", "attack_log.csv")
    seen = {i: [False] * len(p) for i, p in phases.items()}
    for r in run["dir"].records("attack_log.csv"):
        if r["link"] != "measurement" or r["from"] != "plant" or r["action"] != "altered":
            continue
        i, t = int(r["to"].split("-")[1]), float(r["time"])
        injected = sum(float(d) - float(o) for o, d in zip(r["original"].split(), r["delivered"].split())) / \
            max(1, len(r["original"].split()))
        for k, (a, b, bias) in enumerate(phases[i]):
            if a - 1e-9 <= t < b - 1e-9 or (k == len(phases[i]) - 1 and t <= b + 1e-9):
                if abs(injected - bias) > 1e-9 * (1 + abs(bias)) + 1e-12 * (1 + abs(float(r["original"].split()[0]))):
                    raise InputError(f"{log_path}: agent {i} at {t:g} s: the middlebox injected {injected:.12g}, "
                                     f"summary.json bias_phases says {bias:g}")
                seen[i][k] = True
                break
    for i, p in phases.items():
        for k, (a, b, bias) in enumerate(p):
            if bias != 0 and b > a and not seen[i][k]:
                raise InputError(f"{log_path}: agent {i}: no altered sample in the phase [{a:g}, {b:g}) of bias {bias:g}")
    return phases


def bias_at(phases, t):
    for a, b, bias in phases:
        if a - 1e-9 <= t < b - 1e-9:
            return bias
    return phases[-1][2] if phases else 0.0


def errors(run):
    """t -> RMS over agents of ||x - xhat_i||."""
    out = []
    for k, row in enumerate(run["truth"]):
        t = float(row["time"])
        x = [float(row["x1"]), float(row["x2"])]
        sq = 0.0
        for i, rows in run["est"].items():
            r = rows[k]
            sq += (x[0] - float(r["z1"])) ** 2 + (x[1] - float(r["z2"])) ** 2
        out.append((t, math.sqrt(sq / len(run["est"]))))
    return out


def rms(series, a, b):
    v = [e for t, e in series if a - 1e-9 <= t < b - 1e-9]
    return math.sqrt(sum(e * e for e in v) / len(v)) if v else float("nan")


def oracle_tn(run, eps=0.05):
    """First t with ||e_bar|| = ||[e_x; e_d]|| over all agents <= eps (needs the truth)."""
    if not run["internals"]:
        return None
    for k, row in enumerate(run["truth"]):
        x = [float(row["x1"]), float(row["x2"])]
        sq = 0.0
        for i, rows in run["est"].items():
            r = rows[k]
            sq += (x[0] - float(r["z1"])) ** 2 + (x[1] - float(r["z2"])) ** 2
            d = [float(row[f"d{2 * (i - 1) + 1}"]), float(row[f"d{2 * (i - 1) + 2}"])]
            sq += (d[0] - float(r["z3"])) ** 2 + (d[1] - float(r["z4"])) ** 2
        if math.sqrt(sq) <= eps:
            return float(row["time"])
    return None


def schedule(run):
    """(t1, windows): the first onset, and per attack change b_k its recovery window (label, a, b)."""
    end = float(run["truth"][-1]["time"])
    changes = sorted({a for p in run["phases"].values() for a, _, _ in p if a > 0})
    onsets = sorted({a for p in run["phases"].values() for a, _, bias in p if bias != 0})
    if not onsets:
        raise InputError(f"{run['path']}: no FDI bias attack in the run")
    t1 = onsets[0]
    windows = []
    for k, b in enumerate(changes):
        if b < t1:
            continue
        if k + 1 < len(changes):
            windows.append((f"[{changes[k + 1] - 5:g}, {changes[k + 1]:g}) s, after the attacks of {b:g} s",
                            changes[k + 1] - 5, changes[k + 1]))
        else:
            windows.append((f"last 10 s, after the attacks of {b:g} s", end - 10, end + 1))
    return t1, windows, end


def value_at(rows, column, t):
    best = min(rows, key=lambda r: abs(float(r["time"]) - t))
    return float(best[column])


def alarm_during(run, i, a, b):
    return any(float(r["alarm"]) > 0 for r in run["internals"][i] if a - 1e-9 <= float(r["time"]) <= b + 1e-9)


def check(name, ok, value, metric, unit=""):
    """An acceptance check: its name, whether it holds, the measured text, and its metric (a number)."""
    return Check(name, bool(ok), value, metric, unit)


def analyse_method(run, label):
    s = run["summary"]
    E = errors(run)
    t1, windows, end = schedule(run)
    pre = rms(E, t1 - 5, t1)
    agents = {a["id"]: a for a in s["agents"]}
    checks = []
    first_alarm = min([t for a in agents.values() for t in a.get("detection_times_s", [])] or [math.inf])
    checks.append(check(f"{label}: no alarm before the first attack ({t1:g} s)", first_alarm >= t1 - 1e-9,
                        f"first alarm at {first_alarm:g} s", first_alarm - t1, "s after t1"))
    for i in sorted(agents):
        fa = agents[i].get("false_alarms")
        checks.append(check(f"{label}: agent {i}: no false alarm (no alarm onset while its own sensor is clean)",
                            fa == 0, f"{fa} false of {len(agents[i].get('detection_times_s', []))} onsets", fa,
                            "false alarms"))
    for i in sorted(agents):
        for a, b, bias in run["phases"][i]:
            if bias == 0:
                continue
            det = [t for t in agents[i].get("detection_times_s", []) if a - 1e-9 <= t <= a + DETECTION_WINDOW + 1e-9]
            up = alarm_during(run, i, a, a + DETECTION_WINDOW)
            delay = (det[0] - a) if det else (0.0 if up else math.inf)
            checks.append(check(f"{label}: agent {i} in alarm within {DETECTION_WINDOW:g} s of its attack at {a:g} s",
                                bool(det) or up, f"onsets {agents[i].get('detection_times_s', [])[:4]}", delay,
                                "s detection delay"))
    after = []
    for wlabel, a, b in windows:
        e = rms(E, a, b)
        after.append((wlabel, a, b, e))
        checks.append(check(f"{label}: error {wlabel} < {RECOVERY_MARGIN:g}x pre-attack", e < RECOVERY_MARGIN * pre,
                            f"{e:.3g} vs {RECOVERY_MARGIN:g} x {pre:.3g}", e / pre, "x pre-attack"))
    track = []
    for wlabel, a, b in windows:
        at = min(b, end) - 0.1 if b <= end else end
        for i in sorted(agents):
            want = bias_at(run["phases"][i], at)
            if want == 0:
                continue
            got = agents[i]["bias_hat_final"][0] if b > end else value_at(run["internals"][i], "bias_hat1", at)
            track.append((i, at if b <= end else end, got, want))
    for i, t, got, want in track:
        rel = abs(got - want) / abs(want)
        checks.append(check(f"{label}: agent {i} D2 f_hat within {TRACKING_TOLERANCE:.0%} of the injected bias at {t:g} s",
                            rel <= TRACKING_TOLERANCE, f"{got:.3f} vs {want:g}", rel, "relative error"))
    return {"E": E, "t1": t1, "pre": pre, "after": after, "checks": checks, "agents": agents,
            "switch": s["metrics"].get("stage_switch_per_agent_s"), "epsilon": s["metrics"].get("epsilon"),
            "beta": s["metrics"].get("beta"), "track": track, "mse_tail": s["metrics"].get("mse_tail")}


def analyse_baseline(run, method):
    E = errors(run)
    _, windows, _ = schedule(run)
    pre = rms(E, method["t1"] - 5, method["t1"])
    checks, after = [], []
    for wlabel, a, b in windows:
        e = rms(E, a, b)
        after.append(e)
        checks.append(check(f"baseline: error {wlabel} does not return (> {BASELINE_MARGIN:g}x the method's pre-attack level)",
                            e > BASELINE_MARGIN * method["pre"], f"{e:.3g} vs {BASELINE_MARGIN:g} x {method['pre']:.3g}",
                            e / method["pre"], "x method pre-attack"))
    return {"pre": pre, "after": after, "checks": checks, "mse_tail": run["summary"]["metrics"].get("mse_tail")}


def analyse_set(runs):
    """runs: role -> loaded run. Returns (method, variant, baseline) analyses."""
    if "method" not in runs or "baseline" not in runs:
        raise InputError("need the method (ch3_fdi) and the baseline (ch3_hinf_baseline)")
    m = analyse_method(runs["method"], LABELS["method"])
    v = analyse_method(runs["variant"], LABELS["variant"]) if "variant" in runs else None
    b = analyse_baseline(runs["baseline"], m)
    return m, v, b


def all_checks(m, v, b):
    return m["checks"] + b["checks"] + (v["checks"] if v else [])


def load_set(set_dir):
    runs = {}
    for name, run in find_runs(set_dir, list(ROLES)).items():
        runs.setdefault(ROLES[name], load(run))
    return runs


def set_tables(runs):
    """(Markdown, the acceptance checks) of one set (role -> loaded run)."""
    m, v, b = analyse_set(runs)
    tn = oracle_tn(runs["method"])
    fmt = lambda x: "—" if x is None else (f"{x:.4g}" if isinstance(x, float) else str(x))
    s = runs["method"]["summary"]
    L = [f"Runs: `ch3_fdi`, `ch3_hinf_baseline`{', `ch3_variant_alarm_hold`' if v else ''} (transport "
         f"{s.get('transport')}, seed {s.get('seed')}, {s.get('steps_completed')} steps of {s.get('step_s')} s).", "",
         "| quantity | method as written (`ch3_fdi`) | variant `alarm_hold` | baseline (`ch3_hinf_baseline`) |",
         "|---|---|---|---|",
         f"| RMS error, pre-attack [{m['t1'] - 5:g}, {m['t1']:g}) s | {m['pre']:.4g} | {fmt(v['pre'] if v else None)} | {b['pre']:.4g} |"]
    for k, (wlabel, _, _, e) in enumerate(m["after"]):
        L.append(f"| RMS error, {wlabel} | {e:.4g} | {fmt(v['after'][k][3] if v else None)} | {b['after'][k]:.4g} |")
    L.append(f"| mse_tail | {fmt(m['mse_tail'])} | {fmt(v['mse_tail'] if v else None)} | {fmt(b['mse_tail'])} |")
    L.append(f"| stage switch per agent [s] | {m['switch']} | {v['switch'] if v else '—'} | — |")
    L.append(f"| oracle t_n (first ‖ē‖ ≤ 0.05, true state) | {fmt(tn)} | | |")
    for i in sorted(m["agents"]):
        a = m["agents"][i]
        va = v["agents"][i] if v else None
        L.append(f"| agent {i}: alarm onsets [s] (first 6) | {[round(t, 6) for t in a['detection_times_s'][:6]]} "
                 f"({len(a['detection_times_s'])} in all, false {a['false_alarms']}) | "
                 f"{([round(t, 6) for t in va['detection_times_s'][:6]], va['false_alarms']) if va else '—'} | — |")
    for (i, t, got, want), vt in zip(m["track"], v["track"] if v else [None] * len(m["track"])):
        L.append(f"| agent {i}: D2 f_hat at {t:g} s (injected {want:g}, from the attack log) | {got:.4g} | "
                 f"{fmt(vt[2] if vt else None)} | — |")
    checks = all_checks(m, v, b)
    L += [""] + md_table(["acceptance check", "result", "value"],
                         [[c.name, "PASS" if c.ok else "FAIL", c.value] for c in checks])
    return "\n".join(L) + "\n", checks, (m, v, b)


# Thesis values of section 3.6 that the runs are set against (docs/thesis-notes.md rows 22-38).
THESIS_EPSILON = 0.5681
THESIS_BETA = 0.748
THESIS_TN = 18.0


GAINS_FILE = os.path.join(HERE, "..", "..", "scenarios", "gains", "ch3_fdi.yaml")


def design_claims(path=GAINS_FILE):
    """The feasibility of Omega (3.14) and Omega_2 (3.31) at the thesis' gamma,
    from the report `resbed design` wrote at the head of the committed gains
    file (CTest mp_ch3_set checks that the design reproduces the file)."""
    out = []
    try:
        with open(path) as f:
            head = [l for l in f if l.startswith("#")]
    except OSError as exc:
        return [Check("Theorem 3.3.1: Ω (3.14) feasible at the thesis' γ", None, "no design report: %s" % exc,
                      unit="not decided")]
    section, found = None, {}
    for line in head:
        m = re.match(r"#\s+(Omega(?:_2)? \(3\.\d+\)), Theorem (3\.\d\.\d)", line)
        if m:
            section = m.groups()
        m = re.match(r"#\s+gamma ([\d.]+):\s+(INFEASIBLE|feasible)(?:; designed at gamma = ([\d.e+-]+))?", line)
        if m and section:
            found[section] = m.groups()
    for (omega, theorem), (gamma, verdict, designed) in found.items():
        ok = verdict == "feasible"
        out.append(Check("Theorem %s: %s feasible at γ = %s" % (theorem, omega.replace("Omega", "Ω"), gamma), ok,
                         "resbed design: %s%s (`scenarios/gains/ch3_fdi.yaml`; the labelled nominal formulation, "
                         "docs/lmi.md)" % (verdict.lower(), "; designed at γ = %.4g" % float(designed) if designed else ""),
                         unit="holds" if ok else "does not hold"))
    return out


def claims(runs, per_seed=None):
    """The claims of section 3.6 as Checks (name = the claim), from one set;
    per_seed ({category: (held, n)}) adds the multi-seed count."""
    m, v, b = analyse_set(runs)
    sm = runs["method"]["summary"]["metrics"]

    def seeds(*cats):
        if not per_seed:
            return ""
        got = [per_seed[c] for c in cats if c in per_seed]
        if not got:
            return ""
        return "; over %d seeds: holds in %d" % (got[0][1], min(h for h, _ in got))

    out = design_claims()
    eps, beta = sm.get("epsilon"), sm.get("beta")
    out.append(Check("Ω₁ infimum ε = %g (Theorem 3.4.1)" % THESIS_EPSILON, False,
                     "ε = %s (M₂ is not given; ε > max‖D1_i‖² = 0.106 is forced)" % ("%.4g" % eps if eps else "—"),
                     unit="differs"))
    out.append(Check("threshold β = %g (3.23)" % THESIS_BETA, False,
                     "β = %s: the thesis pair (ε, β) is impossible under (3.23)" % ("%.4g" % beta if beta else "—"),
                     unit="differs"))
    sw = m["switch"] or []
    out.append(Check("stage switch at t_n = %g s (‖ē‖ ≤ ε)" % THESIS_TN, False,
                     "switch at %s s on the agent's own residue; ‖ē‖ ≤ 0.05 never happens (true state)"
                     % ("%.4g-%.4g" % (min(sw), max(sw)) if sw else "—"), unit="differs"))
    ratio = b["pre"] / m["pre"]
    out.append(Check("Fig. 3.3 vs 3.2: the anti-disturbance estimator rejects the disturbances, the H∞ filter does not",
                     ratio > 1, "pre-attack RMS error %.3g (method) vs %.3g (baseline), %.2g×" % (m["pre"], b["pre"], ratio)))
    cs = [c for c in m["checks"] if "alarm" in c.name]
    ok = all(c.ok for c in cs)
    first = min([t for a in m["agents"].values() for t in a.get("detection_times_s", [])] or [math.inf])
    out.append(Check("Fig. 3.4: the attacks take δ_i above β and start the attack estimation; no false alarm", ok,
                     "first alarm %.4g s (first attack %.4g s), %d false alarms" % (
                         first, m["t1"], sum(a.get("false_alarms") or 0 for a in m["agents"].values()))
                     + seeds("detection, every attacked agent", "no false alarm, every agent")))
    cs = [c for c in m["checks"] if "pre-attack" in c.name or "D2 f_hat" in c.name]
    worst = max((c.metric for c in cs if "pre-attack" in c.name), default=math.nan)
    out.append(Check("Fig. 3.6: the attack-resilient estimator recovers and tracks the attack", all(c.ok for c in cs),
                     "error after the attacks at most %.3g× pre-attack; f̂ within %d%% of the bias on every attacked agent"
                     % (worst, round(100 * TRACKING_TOLERANCE)) + seeds("recovery, every window", "tracking, every attacked agent")))
    out.append(Check("Fig. 3.5: the H∞ filter is biased by the attacks", all(c.ok for c in b["checks"]),
                     "baseline error after the attacks %s× the method's pre-attack level"
                     % " / ".join("%.3g" % c.metric for c in b["checks"]) + seeds("stays biased, every window")))
    out.append(Check("Fig. 3.7: comparison with Reference [1]", None, "the method of [1] is not implemented",
                     unit="not reproduced"))
    return out


CATEGORIES = [("no alarm before the first attack", "no early alarm"),
              ("no false alarm", "no false alarm, every agent"),
              ("in alarm within", "detection, every attacked agent"),
              ("D2 f_hat within", "tracking, every attacked agent"),
              ("baseline: error", "stays biased, every window"),
              ("error ", "recovery, every window")]


def category(name):
    for key, label in CATEGORIES:
        if key in name:
            return label
    return name


def sweep_results(sweep_dir, seeds=None):
    """{cell: (seeds, {check name: [(seed, Check)]}, unusable [(seed, why)])}."""
    out = {}
    for cell, sets in sweep_sets(Sweep(sweep_dir), ROLES.get, seeds).items():
        results, unusable, used = {}, [], []
        for seed, members, why in sets:
            used.append(seed)
            if why is None:
                try:
                    checks = all_checks(*analyse_set({role: load(r) for role, r in members.items()}))
                except (RunError, KeyError) as e:
                    why = str(e)
            if why is not None:
                unusable.append((seed, why))
                continue
            for c in checks:
                results.setdefault(c.name, []).append((seed, c))
        out[cell] = (used, results, unusable)
    return out


def per_category(results):
    """{(role, category): {seed: all its checks hold}}."""
    per_seed = {}
    for name, res in results.items():
        role = name.split(":")[0] if ":" in name else ""
        for seed, c in res:
            key = (role, category(name))
            per_seed.setdefault(key, {}).setdefault(seed, True)
            per_seed[key][seed] = per_seed[key][seed] and c.ok
    return per_seed


def sweep_report(sweep_dir, seeds=None, compact=False, evaluated=None):
    """Per grid cell: each check's count of seeds in which it holds, its metric's median and range
    (evaluated: sweep_results of the sweep, when already computed)."""
    L, failures, compact_cols = [], [], []
    for cell, (used, results, unusable) in (evaluated or sweep_results(sweep_dir, seeds)).items():
        where = cell or "committed"
        for seed, why in unusable:
            failures.append(f"{where}: seed {seed} not evaluated ({why})")
        if compact:
            per_seed = per_category(results)
            if not L:
                compact_cols = list(per_seed)
                L += md_table(["cell", "seeds"] + [f"{r}: {c}" for r, c in compact_cols], [])
            row = [f"`{cell}`" if cell else "as committed", str(len(used))]
            row += [f"{sum(per_seed[k].values())}/{len(used)}" if k in per_seed else "-" for k in compact_cols]
            L.append("| " + " | ".join(row) + " |")
            failures += [f"{where}: {name}: fails in seeds {[sd for sd, c in res if not c.ok]}"
                         for name, res in results.items() if any(not c.ok for _, c in res)]
            continue
        title = f"cell `{cell}`" if cell else "the scenarios as committed"
        L.append(f"Chapter 3 over {len(used)} seeds ({title}; seeds {min(used)}-{max(used)}):\n")
        lines, failing = seed_table(results)
        L += lines
        failures += [f"{where}: {name}: fails in seeds {bad}" for name, bad in failing]
        for seed, why in unusable:
            L.append(f"\nseed {seed}: not evaluated ({why})")
        L.append("")
    return "\n".join(L).rstrip("\n") + "\n", failures


def seed_counts(evaluated):
    """{category: (seeds in which all its checks hold, seeds)} of the method
    and the baseline over the committed cell (of sweep_results), for the claims."""
    out = {}
    for cell, (used, results, _) in evaluated.items():
        if cell:
            continue
        for (role, cat), by_seed in per_category(results).items():
            if role in (LABELS["method"], "baseline"):
                held, n = out.get(cat, (0, 0))
                out[cat] = (held + sum(by_seed.values()), n + len(by_seed))
    return {c: (h, n) for c, (h, n) in out.items()}


def run(o):
    if not (o.set_dir or o.sweep):
        raise RunError("give SET_DIR, --sweep SWEEP_DIR, or both (with --write-results)")
    if o.set_dir and o.sweep and not o.write_results:
        raise RunError("give SET_DIR or --sweep SWEEP_DIR (both only with --write-results)")
    blocks, text, failures = {}, "", []
    runs = load_set(o.set_dir) if o.set_dir else None
    evaluated = sweep_results(o.sweep, parse_seed_range(o.seeds)) if o.sweep else None
    if o.sweep:
        sweep_text, sweep_failures = sweep_report(o.sweep, compact=o.compact, evaluated=evaluated)
        text, failures = sweep_text, sweep_failures
        blocks["sweep"] = sweep_text
    if runs is not None:
        set_text, checks, _ = set_tables(runs)
        text, failures = set_text, [c.name for c in failed(checks)]
        blocks["set"] = set_text
        if evaluated or not o.write_results:  # the claims block states the seed counts too: it needs both
            blocks["claims"] = claims_block(claims(runs, seed_counts(evaluated) if evaluated else None))
    if o.write_results:
        write_results(o.write_results, blocks, "chapters/ch3/ch3_results.py --write-results")
        text = "\n".join(blocks[k] for k in ("claims", "set", "sweep") if k in blocks)
    return finish("ch3_results", text, failures, o)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("set_dir", nargs="?")
    ap.add_argument("--sweep", help="a `resbed sweep` directory: the multi-seed table")
    ap.add_argument("--seeds", help="--sweep only: the seeds to table, e.g. 1-20 (default: all)")
    ap.add_argument("--compact", action="store_true",
                    help="--sweep only: one row per grid cell, per check category the seeds in which all its checks hold")
    add_output_arguments(ap, RESULTS_FILE)
    o = ap.parse_args()
    return main_guard("ch3_results", lambda: run(o))


if __name__ == "__main__":
    sys.exit(main())
