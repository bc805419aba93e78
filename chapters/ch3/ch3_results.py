#!/usr/bin/python3
"""Chapter 3 results: acceptance checks and the thesis-claims table.

    ch3_results.py SET_DIR [--markdown FILE] [--check]
    ch3_results.py --sweep SWEEP_DIR [--markdown FILE] [--check]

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

With --check it exits 1 when any acceptance check fails (single set), or
when any check fails in any seed (--sweep). Standard library only.
"""
import argparse
import csv
import json
import math
import os
import statistics
import sys

ROLES = {"ch3_fdi": "method", "ch3_hinf_baseline": "baseline", "ch3_variant_alarm_hold": "variant",
         "ch3_sweep_fdi": "method", "ch3_sweep_hinf_baseline": "baseline",
         "ch3_sweep_variant_alarm_hold": "variant"}
LABELS = {"method": "as written", "variant": "variant alarm_hold"}

# Margins of the recovery and baseline checks, derived from the multi-seed
# spread (docs/results.md, "Chapter 3 over 40 seeds"). Over seeds 1-20 of the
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


class InputError(Exception):
    pass


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def load(path):
    with open(os.path.join(path, "summary.json")) as f:
        s = json.load(f)
    if not s.get("success"):
        raise InputError(f"{path}: the run failed: {s.get('failure')}")
    truth = read_csv(os.path.join(path, "traces", "true_state.csv"))
    est, internals = {}, {}
    for a in s["agents"]:
        i = a["id"]
        est[i] = read_csv(os.path.join(path, "traces", f"estimate_agent_{i}.csv"))
        p = os.path.join(path, "traces", f"internals_agent_{i}.csv")
        if os.path.exists(p):
            internals[i] = read_csv(p)
    run = {"path": path, "summary": s, "truth": truth, "est": est, "internals": internals}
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
    for r in read_csv(log_path):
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
    return {"name": name, "ok": bool(ok), "value": value, "metric": metric, "unit": unit}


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


def single_set_report(set_dir):
    runs = {}
    for name, role in ROLES.items():
        if os.path.isdir(os.path.join(set_dir, name)) and role not in runs:
            runs[role] = load(os.path.join(set_dir, name))
    m, v, b = analyse_set(runs)
    tn = oracle_tn(runs["method"])
    fmt = lambda x: "—" if x is None else (f"{x:.4g}" if isinstance(x, float) else str(x))
    L = ["| quantity | method as written (`ch3_fdi`) | variant `alarm_hold` | baseline (`ch3_hinf_baseline`) |",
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
    L += ["", "| acceptance check | result | value |", "|---|---|---|"]
    failed = []
    for c in all_checks(m, v, b):
        L.append(f"| {c['name']} | {'PASS' if c['ok'] else 'FAIL'} | {c['value']} |")
        if not c["ok"]:
            failed.append(c["name"])
    return "\n".join(L), failed


def fmt_metric(x):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    if isinstance(x, float) and math.isinf(x):
        return "never"
    return f"{x:.3g}"


def parse_seed_range(text):
    """'1-20' or '3' -> the set of seeds (None: all)."""
    if not text:
        return None
    a, _, b = text.partition('-')
    return set(range(int(a), int(b or a) + 1))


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


def sweep_report(sweep_dir, seeds=None, compact=False):
    """Per grid cell: each check's count of seeds in which it holds, its metric's median and range."""
    with open(os.path.join(sweep_dir, "runs.json")) as f:
        rows = [r for r in json.load(f) if seeds is None or r["seed"] in seeds]
    groups = {}  # (cell, seed) -> role -> row
    for r in rows:
        role = ROLES.get(r["scenario"])
        if role:
            groups.setdefault((r.get("cell", ""), r["seed"]), {})[role] = r
    cells = {}
    for (cell, seed), members in sorted(groups.items(), key=lambda kv: (kv[0][0], kv[0][1])):
        cells.setdefault(cell, []).append((seed, members))
    L, failed, compact_cols = [], [], []
    for cell, sets in cells.items():
        seeds = [seed for seed, _ in sets]
        results = {}   # check name -> [(seed, ok, metric)]
        unusable = []
        for seed, members in sets:
            try:
                runs = {}
                for role, r in members.items():
                    if r["status"] != "ok":
                        raise InputError(f"{r['run']}: {r['status']}: {r.get('failure')}")
                    runs[role] = load(os.path.join(sweep_dir, r["dir"]))
                checks = all_checks(*analyse_set(runs))
            except (InputError, OSError, KeyError) as e:
                unusable.append((seed, str(e)))
                continue
            for c in checks:
                results.setdefault(c["name"], []).append((seed, c["ok"], c["metric"], c["unit"]))
        if compact:
            # One row per cell: per check category, the seeds in which every check of the category holds.
            per_seed = {}
            for name, res in results.items():
                role = name.split(":")[0] if ":" in name else ""
                key = (role, category(name))
                for seed, ok, _, _ in res:
                    per_seed.setdefault(key, {}).setdefault(seed, True)
                    per_seed[key][seed] = per_seed[key][seed] and ok
            if not L:
                cols = list(dict.fromkeys(k for k in per_seed))
                L.append("| cell | seeds | " + " | ".join(f"{r}: {c}" for r, c in cols) + " |")
                L.append("|---|---|" + "---|" * len(cols))
                compact_cols = cols
            row = [f"`{cell}`" if cell else "as committed", str(len(seeds))]
            for key in compact_cols:
                got = per_seed.get(key)
                row.append(f"{sum(got.values())}/{len(seeds)}" if got else "-")
            L.append("| " + " | ".join(row) + " |")
            for seed, why in unusable:
                failed.append(f"{cell or 'committed'}: seed {seed} not evaluated ({why})")
            for name, res in results.items():
                if any(not ok for _, ok, _, _ in res):
                    failed.append(f"{cell or 'committed'}: {name}: fails in seeds {[sd for sd, ok, _, _ in res if not ok]}")
            continue
        title = f"cell `{cell}`" if cell else "the scenarios as committed"
        L.append(f"Chapter 3 over {len(seeds)} seeds ({title}; seeds {min(seeds)}-{max(seeds)}):\n")
        L.append("| acceptance check | holds in | metric | median | range |")
        L.append("|---|---|---|---|---|")
        for name, res in results.items():
            held = sum(1 for _, ok, _, _ in res if ok)
            metrics = [m for _, _, m, _ in res if m is not None and not math.isnan(m)]
            finite = [m for m in metrics if not math.isinf(m)]
            med = statistics.median(metrics) if metrics else None
            lo = min(metrics) if metrics else None
            hi = max(metrics) if metrics else None
            L.append(f"| {name} | {held}/{len(seeds)} | {res[0][3]} | {fmt_metric(med)} | "
                     f"[{fmt_metric(lo)}, {fmt_metric(hi)}] |")
            if held < len(seeds):
                bad = [seed for seed, ok, _, _ in res if not ok]
                failed.append(f"{cell or 'committed'}: {name}: fails in seeds {bad}")
            del finite
        for seed, why in unusable:
            L.append(f"\nseed {seed}: not evaluated ({why})")
            failed.append(f"{cell or 'committed'}: seed {seed} not evaluated")
        L.append("")
    return "\n".join(L), failed


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("set_dir", nargs="?")
    ap.add_argument("--sweep", help="a `resbed sweep` directory: the multi-seed table")
    ap.add_argument("--markdown", help="also write the Markdown to this file")
    ap.add_argument("--seeds", help="--sweep only: the seeds to table, e.g. 1-20 (default: all)")
    ap.add_argument("--compact", action="store_true",
                    help="--sweep only: one row per grid cell, per check category the seeds in which all its checks hold")
    ap.add_argument("--check", action="store_true", help="exit 1 if an acceptance check fails")
    o = ap.parse_args()
    if bool(o.set_dir) == bool(o.sweep):
        ap.error("give SET_DIR or --sweep SWEEP_DIR")
    try:
        text, failed = sweep_report(o.sweep, parse_seed_range(o.seeds), o.compact) if o.sweep else single_set_report(o.set_dir)
    except (InputError, OSError) as e:
        print(f"ch3_results: {e}", file=sys.stderr)
        return 2
    print(text)
    if o.markdown:
        with open(o.markdown, "w") as f:
            f.write(text + "\n")
    if o.check and failed:
        print("failed: " + "; ".join(failed), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
