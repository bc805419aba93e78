#!/usr/bin/python3
"""Chapter 3 results: acceptance checks and the thesis-claims table.

    ch3_results.py SET_DIR [--markdown FILE] [--check] [--t1 25 --t2 50]

SET_DIR holds the runs of
`resbed run scenarios/ch3_fdi.yaml scenarios/ch3_hinf_baseline.yaml scenarios/ch3_variant_alarm_hold.yaml --out SET_DIR`
(one sub-directory per scenario name; the variant is optional). The tool
reads summary.json and the traces (true_state, estimate_agent_<i>,
internals_agent_<i>) and computes the acceptance checks of the chapter-3
issue. --t1/--t2 are the attack onsets (sensors 2-4, sensor 1), for
shortened runs. Windows: pre-attack [t1 - 5, t1), after the first attack
[t2 - 5, t2), after the second [end - 10, end]. With --check it exits 1 when
any acceptance check fails (the method as written, the baseline and the
labelled variant alarm_hold alike). Standard library only.
"""
import argparse
import csv
import json
import math
import os
import sys

METHOD, BASELINE, VARIANT = "ch3_fdi", "ch3_hinf_baseline", "ch3_variant_alarm_hold"


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def load(path):
    with open(os.path.join(path, "summary.json")) as f:
        s = json.load(f)
    truth = read_csv(os.path.join(path, "traces", "true_state.csv"))
    est, internals = {}, {}
    for a in s["agents"]:
        i = a["id"]
        est[i] = read_csv(os.path.join(path, "traces", f"estimate_agent_{i}.csv"))
        p = os.path.join(path, "traces", f"internals_agent_{i}.csv")
        if os.path.exists(p):
            internals[i] = read_csv(p)
    return {"summary": s, "truth": truth, "est": est, "internals": internals}


def errors(run):
    """t -> RMS over agents of ||x - xhat_i||, and per agent."""
    out, per = [], {i: [] for i in run["est"]}
    for k, row in enumerate(run["truth"]):
        t = float(row["time"])
        x = [float(row["x1"]), float(row["x2"])]
        sq = 0.0
        for i, rows in run["est"].items():
            r = rows[k]
            e = math.hypot(x[0] - float(r["z1"]), x[1] - float(r["z2"]))
            per[i].append((t, e))
            sq += e * e
        out.append((t, math.sqrt(sq / len(run["est"]))))
    return out, per


def rms(series, a, b):
    v = [e for t, e in series if a - 1e-9 <= t < b - 1e-9]
    return math.sqrt(sum(e * e for e in v) / len(v)) if v else float("nan")


def oracle_tn(run, eps=0.05):
    """First t with ||e_bar|| = ||[e_x; e_d]|| over all agents <= eps (needs the truth)."""
    s = run["summary"]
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


def bias_hat_at(run, i, t):
    rows = run["internals"][i]
    best = min(rows, key=lambda r: abs(float(r["time"]) - t))
    return float(best["bias_hat1"])


def alarm_during(run, i, a, b):
    return any(float(r["alarm"]) > 0 for r in run["internals"][i] if a - 1e-9 <= float(r["time"]) <= b + 1e-9)


def analyse_method(run, t1, t2, label):
    s = run["summary"]
    E, per = errors(run)
    end = float(run["truth"][-1]["time"])
    pre, after1, after2 = rms(E, t1 - 5, t1), rms(E, t2 - 5, t2), rms(E, end - 10, end + 1)
    agents = {a["id"]: a for a in s["agents"]}
    checks = []
    first_alarm = min([t for a in agents.values() for t in a.get("detection_times_s", [])] or [math.inf])
    checks.append((f"{label}: no alarm before {t1:g} s", first_alarm >= t1 - 1e-9, f"first alarm at {first_alarm:g} s"))
    for i in (2, 3, 4):
        det = [t for t in agents[i]["detection_times_s"] if t >= t1 - 1e-9]
        ok = bool(det) and det[0] <= t1 + 2 + 1e-9
        checks.append((f"{label}: agent {i} alarms within 2 s of {t1:g} s", ok, f"onsets {agents[i]['detection_times_s'][:4]}"))
    det1 = [t for t in agents[1]["detection_times_s"] if t1 - 1e-9 <= t <= t2 + 2 + 1e-9]
    ok1 = alarm_during(run, 1, t2, t2 + 2) or any(t >= t2 - 1e-9 for t in det1)
    checks.append((f"{label}: agent 1 in alarm by {t2 + 2:g} s", ok1, f"onsets {agents[1]['detection_times_s'][:4]}"))
    checks.append((f"{label}: error after the first attack < 10x pre-attack", after1 < 10 * pre,
                   f"{after1:.3g} vs 10 x {pre:.3g}"))
    checks.append((f"{label}: error after the second attack < 10x pre-attack", after2 < 10 * pre,
                   f"{after2:.3g} vs 10 x {pre:.3g}"))
    track = []
    for i in (2, 3, 4):
        b = bias_hat_at(run, i, t2 - 0.1)
        track.append((i, t2 - 0.1, b, 5.0))
    for i in (1, 2, 3, 4):
        a = agents[i]
        track.append((i, end, a["bias_hat_final"][0], a["bias_injected_final"][0]))
    for i, t, b, want in track:
        checks.append((f"{label}: agent {i} D2 f_hat within 10% of the bias at {t:g} s", abs(b - want) <= 0.1 * abs(want),
                       f"{b:.3f} vs {want:g}"))
    return {"E": E, "pre": pre, "after1": after1, "after2": after2, "checks": checks, "agents": agents,
            "switch": s["metrics"].get("stage_switch_per_agent_s"), "switch_max": s["metrics"].get("stage_switch_s"),
            "epsilon": s["metrics"].get("epsilon"), "beta": s["metrics"].get("beta"), "track": track,
            "mse_tail": s["metrics"].get("mse_tail"), "digest": s["trace_digest"]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("set_dir")
    ap.add_argument("--markdown")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--t1", type=float, default=25.0)
    ap.add_argument("--t2", type=float, default=50.0)
    o = ap.parse_args()
    runs = {n: load(os.path.join(o.set_dir, n)) for n in (METHOD, BASELINE, VARIANT) if os.path.isdir(os.path.join(o.set_dir, n))}
    if METHOD not in runs or BASELINE not in runs:
        print(f"need {METHOD} and {BASELINE} under {o.set_dir}", file=sys.stderr)
        return 2
    m = analyse_method(runs[METHOD], o.t1, o.t2, "as written")
    v = analyse_method(runs[VARIANT], o.t1, o.t2, "variant alarm_hold") if VARIANT in runs else None
    Eb, _ = errors(runs[BASELINE])
    end = float(runs[BASELINE]["truth"][-1]["time"])
    b = {"pre": rms(Eb, o.t1 - 5, o.t1), "after1": rms(Eb, o.t2 - 5, o.t2), "after2": rms(Eb, end - 10, end + 1),
         "mse_tail": runs[BASELINE]["summary"]["metrics"].get("mse_tail")}
    bchecks = [("baseline: error after the first attack does not return (> 10x the method's pre-attack level)",
                b["after1"] > 10 * m["pre"], f"{b['after1']:.3g} vs 10 x {m['pre']:.3g}"),
               ("baseline: error after the second attack does not return (> 10x the method's pre-attack level)",
                b["after2"] > 10 * m["pre"], f"{b['after2']:.3g} vs 10 x {m['pre']:.3g}")]
    tn = oracle_tn(runs[METHOD])
    L = []
    L.append("| quantity | method as written (`ch3_fdi`) | variant `alarm_hold` | baseline (`ch3_hinf_baseline`) |")
    L.append("|---|---|---|---|")
    fmt = lambda x: "—" if x is None else (f"{x:.4g}" if isinstance(x, float) else str(x))
    L.append(f"| RMS error, pre-attack [{o.t1 - 5:g}, {o.t1:g}) s | {m['pre']:.4g} | {fmt(v['pre'] if v else None)} | {b['pre']:.4g} |")
    L.append(f"| RMS error, [{o.t2 - 5:g}, {o.t2:g}) s (after sensors 2-4) | {m['after1']:.4g} | {fmt(v['after1'] if v else None)} | {b['after1']:.4g} |")
    L.append(f"| RMS error, last 10 s (after sensor 1) | {m['after2']:.4g} | {fmt(v['after2'] if v else None)} | {b['after2']:.4g} |")
    L.append(f"| mse_tail | {fmt(m['mse_tail'])} | {fmt(v['mse_tail'] if v else None)} | {fmt(b['mse_tail'])} |")
    L.append(f"| stage switch per agent [s] | {m['switch']} | {v['switch'] if v else '—'} | — |")
    L.append(f"| oracle t_n (first ‖ē‖ ≤ 0.05, true state) | {fmt(tn)} | | |")
    for i in (1, 2, 3, 4):
        L.append(f"| agent {i}: alarm onsets [s] (first 6) | {m['agents'][i]['detection_times_s'][:6]} "
                 f"({len(m['agents'][i]['detection_times_s'])} in all, false {m['agents'][i]['false_alarms']}) | "
                 f"{(v['agents'][i]['detection_times_s'][:6], v['agents'][i]['false_alarms']) if v else '—'} | — |")
    for (i, t, bh, want), vt in zip(m["track"], v["track"] if v else [None] * len(m["track"])):
        L.append(f"| agent {i}: D2 f_hat at {t:g} s (injected {want:g}) | {bh:.4g} | {fmt(vt[2] if vt else None)} | — |")
    L.append("")
    L.append("| acceptance check | result | value |")
    L.append("|---|---|---|")
    failed = []
    for name, ok, val in m["checks"] + bchecks + (v["checks"] if v else []):
        L.append(f"| {name} | {'PASS' if ok else 'FAIL'} | {val} |")
        if not ok:
            failed.append(name)
    text = "\n".join(L)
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
