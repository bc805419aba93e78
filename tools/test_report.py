#!/usr/bin/python3
"""Test of tools/report.py (CTest `report_py`, label unit).

Builds synthetic run directories in a temporary directory -- a chapter 4 run
(event-triggered internals, DoS and FDI windows in summary.json), a chapter 3
run (detector internals, attacks only in scenario.yaml, a wrong value in
summary.json) and a partial run (no summary.json, a truncated and a missing
estimate trace) -- runs report.py on them and checks the figures, report.md,
report.json and the error exits. The expected MSE values are computed here
from the synthetic data, independently of report.py.

    /usr/bin/python3 tools/test_report.py [--resbed BUILD/bin/resbed]

With --resbed the same report is also made through `resbed report`.
Exit 0 pass, 1 fail, 77 skipped (numpy/matplotlib missing).
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REPORT = os.path.join(HERE, "report.py")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL: " + what)
    return cond


def write_csv(path, header, rows):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(repr(v) if isinstance(v, float) else str(v) for v in r) + "\n")


# --------------------------------------------------------------------------- synthetic runs

DT = 0.01          # recorded every 10 steps of 1 ms
ROWS = 101         # t = 0 .. 1 s
DURATION = 1.0


def truth_row(k, nx, nd):
    t = k * DT
    x = [5.0 * math.exp(-t) * math.cos(t + c) for c in range(nx)]
    d = [0.3 * math.sin(2 * t + c) for c in range(nd)]
    return [k * 10, t] + x + d


def estimate_row(k, nx, nd, agent):
    t = k * DT
    tr = truth_row(k, nx, nd)
    z = [tr[2 + c] - (1.0 + 0.5 * agent + c) * math.exp(-3 * t) - 0.01 * agent * math.sin(7 * t + c)
         for c in range(nx)]
    z += [tr[2 + nx + c] + 0.1 * math.exp(-t) for c in range(nd)]
    return [k * 10, t] + z


def mse_of(rows_truth, rows_est, nx):
    """(times, mse) with the definition of run_summary.hpp, in plain Python."""
    times, mse = [], []
    n_agents = len(rows_est)
    for r in range(len(rows_truth)):
        if any(r >= len(e) or e[r][0] != rows_truth[r][0] for e in rows_est):
            break
        s = 0.0
        for e in rows_est:
            s += sum((rows_truth[r][2 + c] - e[r][2 + c]) ** 2 for c in range(nx))
        times.append(rows_truth[r][1])
        mse.append(s / n_agents)
    return times, mse


def mean_over(times, mse, a, b):
    v = [m for t, m in zip(times, mse) if a - 1e-12 <= t <= b + 1e-12]
    return sum(v) / len(v) if v else None


def scenario_yaml(name, agents, attacks_yaml="attacks: []\n"):
    agents_yaml = "agents:\n" + "".join("  - id: %d\n    estimator: luenberger\n    luenberger:\n"
                                        "      augmented: true\n" % i for i in agents)
    return ("name: %s\ndescription: \"synthetic\"\nduration: %s\nstep: 0.001\nseed: 1\n"
            "plant:\n  model: linear_exosystem\n  A:\n    - [-1, 0]\n    - [0, -1]\n"
            "%s%s"
            "recording:\n  every: 10\n"
            "metrics:\n  windows:\n    early: [0, 0.25]\n    late: [0.5, 1]\n" % (name, DURATION, agents_yaml, attacks_yaml))


def make_run(root, name, nx, nd, agents, internals, summary_extra=None, attacks_yaml="attacks: []\n",
             corrupt=None, partial=False, missing=None):
    """Writes a run directory; returns the expected metrics."""
    d = os.path.join(root, name)
    tr = [truth_row(k, nx, nd) for k in range(ROWS)]
    est = {i: [estimate_row(k, nx, nd, i) for k in range(ROWS)] for i in agents}
    if partial:  # agent 1 stopped at row 60
        est[agents[0]] = est[agents[0]][:60]
    write_csv(os.path.join(d, "traces", "true_state.csv"),
              ["step", "time"] + ["x%d" % (c + 1) for c in range(nx)] + ["d%d" % (c + 1) for c in range(nd)], tr)
    for i in agents:
        if i == missing:  # this agent wrote no estimate trace
            continue
        write_csv(os.path.join(d, "traces", "estimate_agent_%d.csv" % i),
                  ["step", "time"] + ["z%d" % (c + 1) for c in range(nx + nd)], est[i])
    for i, cols in internals.items():
        rows = [[k * 10, k * DT] + [f(k * DT, i) for f in cols.values()] for k in range(ROWS)]
        write_csv(os.path.join(d, "traces", "internals_agent_%d.csv" % i), ["step", "time"] + list(cols), rows)
    with open(os.path.join(d, "scenario.yaml"), "w") as f:
        f.write(scenario_yaml(name, agents, attacks_yaml))
    if missing is not None:  # the MSE over all agents is undefined
        return d, None
    times, mse = mse_of(tr, [est[i] for i in agents], nx)
    expected = {
        "mse_tail": mean_over(times, mse, DURATION - DURATION / 3.0, DURATION),
        "mse_mean": mean_over(times, mse, 0.0, DURATION),
        "mse_final": mse[-1],
        "mse_windows": {"early": mean_over(times, mse, 0, 0.25), "late": mean_over(times, mse, 0.5, 1)},
    }
    if summary_extra is not None:
        metrics = json.loads(json.dumps(expected))
        if corrupt:
            metrics[corrupt] *= 2.0
        summary = {"scenario": name, "transport": "inproc", "success": True, "steps_planned": 1001,
                   "steps_completed": 1001, "step_s": 0.001, "sim_time_s": 1.0,
                   "trace_digest": "00000000deadbeef", "true_state_digest": "0123456789abcdef",
                   "attack_log_digest": "cbf29ce484222325", "metrics": metrics}
        summary["metrics"].update(summary_extra.pop("metrics_extra", {}))
        summary.update(summary_extra)
        with open(os.path.join(d, "summary.json"), "w") as f:
            json.dump(summary, f, indent=2)
    return d, expected


def build_runs(root):
    ch4_internals = {i: {"eps_hat": lambda t, i: 3.0 * (1 - math.exp(-2 * t)) + 0.1 * i,
                         "varpi": lambda t, i: 0.5 + 0.1 * math.exp(-t),
                         "mu_sq": lambda t, i: abs(math.sin(9 * t + i)),
                         "event": lambda t, i: 1 if int(round(t / DT)) % (3 + i) == 0 else 0,
                         "dos_mode": lambda t, i: 1 if 0.2 <= t < 0.4 else 0,
                         "gain_norm": lambda t, i: 2.0 + i}  # unknown column: generic figure
                     for i in (1, 2, 3)}
    ch4_agents = [{"id": i, "transmissions": 20 + i, "min_inter_event_s": 0.03, "periodic_equivalent": 1001,
                   "blocked": 2 * i, "epsilon_hat_final": 3.0 + 0.1 * i} for i in (1, 2, 3)]
    ch4 = make_run(root, "ch4", 2, 1, [1, 2, 3], ch4_internals, summary_extra={
        "agents": ch4_agents,
        "attacks": [{"name": "dos_links", "kind": "dos", "active_windows": [[0.2, 0.4], [0.7, 0.75]]},
                    {"name": "fdi_sine", "kind": "fdi", "active_windows": [[0.5, 1.0]]}]})
    ch3_internals = {i: {"residue": lambda t, i: 0.2 + (2.0 if t >= 0.5 else 0.0) * i,
                         "threshold": lambda t, i: 1.0,
                         "alarm": lambda t, i: 1 if t >= 0.52 else 0,
                         "stage": lambda t, i: 1 if t < 0.3 else (2 if t < 0.52 else 3),
                         "f_hat1": lambda t, i: 5.0 * (t >= 0.5),
                         "f_hat2": lambda t, i: 0.0}
                     for i in (1, 2)}
    ch3_agents = [{"id": i, "transmissions": 1001, "periodic_equivalent": 1001, "detection_times_s": [0.52],
                   "false_alarms": 0} for i in (1, 2)]
    ch3 = make_run(root, "ch3", 2, 2, [1, 2], ch3_internals, summary_extra={"agents": ch3_agents, "attacks": [],
                                                                          "metrics_extra": {"detection_delay_s": 0.0234}},
                   attacks_yaml="attacks:\n  - name: bias\n    kind: fdi\n    links: [\"measurement:plant->1\"]\n"
                                "    intervals: [[0.5, 1]]\n    bias: 5\n  - name: dos\n    kind: dos\n"
                                "    links: [\"estimate:1->2\"]\n    intervals: [[0.1, 0.2]]\n",
                   corrupt="mse_mean")
    partial = make_run(root, "partial", 2, 0, [1, 2], {}, summary_extra=None, partial=True)
    broken = make_run(root, "broken", 2, 0, [1, 2], {}, summary_extra=None, missing=2)
    return ch4, ch3, partial, broken


# --------------------------------------------------------------------------- checks


def is_png(path):
    try:
        with open(path, "rb") as f:
            return f.read(8) == PNG_SIGNATURE and os.path.getsize(path) > 1000
    except OSError:
        return False


def run(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
    return p.returncode, p.stdout, p.stderr


def check_report(out, exp_ch4, exp_ch3, exp_partial, how):
    figures = ["mse_comparison.png",
               "ch4_states.png", "ch4_error_norm.png", "ch4_eps_hat.png", "ch4_trigger.png", "ch4_events.png",
               "ch4_internals.png",
               "ch3_states.png", "ch3_error_norm.png", "ch3_residue.png", "ch3_internals.png",
               "partial_states.png", "partial_error_norm.png", "broken_states.png", "broken_error_norm.png"]
    for f in figures:
        check(is_png(os.path.join(out, f)), "%s: %s is a PNG" % (how, f))
    for f in ["ch3_eps_hat.png", "ch3_trigger.png", "ch3_events.png", "ch4_residue.png"]:
        check(not os.path.exists(os.path.join(out, f)), "%s: no %s (no such internals)" % (how, f))
    md = open(os.path.join(out, "report.md")).read()
    for name, exp in (("ch4", exp_ch4), ("ch3", exp_ch3), ("partial", exp_partial)):
        for key in ("mse_tail", "mse_mean", "mse_final"):
            if exp[key] is None:  # the partial run has no row in the tail window
                continue
            check(("%.4g" % exp[key]) in md, "%s: report.md has %s %s = %.4g" % (how, name, key, exp[key]))
        for w, v in exp["mse_windows"].items():
            check(("%.4g" % v) in md, "%s: report.md has %s mse[%s] = %.4g" % (how, name, w, v))
    for f in figures:
        check("](%s)" % f in md, "%s: report.md links %s" % (how, f))
    check("other estimator internals: gain_norm](ch4_internals.png)" in md, how + ": ch4 generic internals = gain_norm")
    check("other estimator internals: stage, f_hat1, f_hat2](ch3_internals.png)" in md,
          how + ": ch3 generic internals = stage, f_hat1, f_hat2")
    check("ch3_residue.png" in open(os.path.join(out, "report.html")).read(), how + ": report.html links the figures")
    check("mismatch" in md and "mse_mean" in md, how + ": report.md flags the wrong mse_mean of ch3")
    check("no summary.json" in md and "traces complete only up to row 60 of 101" in md, how + ": partial run reported")
    check("no traces/estimate_agent_2.csv" in md, how + ": missing trace of the broken run reported")
    check("%.4g" % (66 / 3003.0) in md, how + ": transmission ratio of ch4")

    doc = json.load(open(os.path.join(out, "report.json")))
    runs = {r["label"]: r for r in doc["runs"]}
    check(sorted(runs) == ["broken", "ch3", "ch4", "partial"], how + ": report.json has the four runs")
    close = lambda a, b: (a is None and b is None) or (a is not None and b is not None and abs(a - b) <= 1e-9 * abs(b))
    for name, exp in (("ch4", exp_ch4), ("ch3", exp_ch3), ("partial", exp_partial)):
        r = runs.get(name, {})
        for key in ("mse_tail", "mse_mean", "mse_final"):
            check(close(r.get(key), exp[key]), "%s: report.json %s %s %s vs %s" % (how, name, key, r.get(key), exp[key]))
        for w, v in exp["mse_windows"].items():
            check(close(r.get("mse_windows", {}).get(w), v), "%s: report.json %s mse_windows.%s" % (how, name, w))
    r4 = runs.get("ch4", {})
    check(r4.get("status") == "ok" and r4.get("summary_check") == "ok", how + ": ch4 ok and consistent")
    check(r4.get("transmissions_total") == 66 and r4.get("periodic_equivalent_total") == 3003, how + ": ch4 totals")
    check(r4.get("blocked_total") == 12, how + ": ch4 blocked_total")
    check(r4.get("epsilon_hat_final") == {"1": 3.1, "2": 3.2, "3": 3.3}, how + ": ch4 epsilon_hat_final")
    check(r4.get("digests", {}).get("trace_digest") == "00000000deadbeef", how + ": digests")
    check({f["file"] for f in r4.get("figures", [])} >= {"ch4_states.png", "ch4_eps_hat.png"}, how + ": figure list")
    r3 = runs.get("ch3", {})
    check(r3.get("summary_check", "").startswith("mismatch") and "mse_mean" in r3.get("summary_check", ""),
          how + ": ch3 mismatch of mse_mean")
    check(r3.get("detection_times_s") == {"1": [0.52], "2": [0.52]} and r3.get("false_alarms") == {"1": 0, "2": 0},
          how + ": ch3 detection times / false alarms")
    check(r3.get("other_metrics") == {"detection_delay_s": 0.0234} and "| detection_delay_s |" in md
          and "| 0.0234 |" in md, how + ": ch3 extra summary metric as a column")
    rp = runs.get("partial", {})
    check(exp_partial["mse_tail"] is None and rp.get("mse_tail", 0) is None, how + ": partial run has no mse_tail")
    check(rp.get("status", "ok") != "ok" and rp.get("recorded_rows") == 60, how + ": partial run: 60 complete rows")
    rb = runs.get("broken", {})
    check("no traces/estimate_agent_2.csv" in rb.get("status", "") and rb.get("mse_mean", 0) is None
          and rb.get("mse_windows", {}).get("early", 0) is None, how + ": broken run: no MSE, reported")
    check(doc.get("mse_figure") == "mse_comparison.png", how + ": mse_figure")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--resbed", help="the resbed launcher, to test `resbed report` too")
    args = ap.parse_args()
    try:
        import numpy  # noqa: F401
        import matplotlib  # noqa: F401
    except ImportError as exc:
        print("SKIP: %s (needs /usr/bin/python3 with python3-numpy and python3-matplotlib)" % exc)
        return 77

    with tempfile.TemporaryDirectory(prefix="resbed-report-test-") as root:
        (ch4, e4), (ch3, e3), (partial, ep), (broken, _) = build_runs(root)
        out = os.path.join(root, "out")
        code, so, se = run([sys.executable, REPORT, ch4, ch3, partial, broken, "--out", out, "--json", "--title", "synthetic"])
        check(code == 0, "report.py exit 0 (got %d): %s" % (code, se.strip()))
        if code == 0:
            check_report(out, e4, e3, ep, "report.py")

        # Default --out for one run: RUN_DIR/report.
        code, so, se = run([sys.executable, REPORT, ch4])
        check(code == 0 and is_png(os.path.join(ch4, "report", "ch4_states.png")), "default --out RUN_DIR/report")

        # Error paths: exit code 2 and a message.
        empty = os.path.join(root, "not_a_run")
        os.makedirs(empty)
        for cmd, what in (([empty], "a directory that is not a run"),
                          ([os.path.join(root, "missing")], "a missing directory"),
                          ([ch4, ch3, "--labels", "only_one"], "--labels of the wrong length")):
            code, so, se = run([sys.executable, REPORT] + cmd + ["--out", os.path.join(root, "err")])
            check(code == 2 and se.strip(), "exit 2 with a message for %s (got %d: %s)" % (what, code, se.strip()))

        if args.resbed:
            out2 = os.path.join(root, "out-launcher")
            code, so, se = run([args.resbed, "report", ch4, ch3, partial, broken, "--out", out2, "--json",
                                "--labels", "ch4,ch3,partial,broken"])
            check(code == 0, "resbed report exit 0 (got %d): %s" % (code, se.strip()))
            if code == 0:
                check_report(out2, e4, e3, ep, "resbed report")
            code, so, se = run([args.resbed, "report", empty])
            check(code == 2, "resbed report passes exit code 2 through (got %d)" % code)
            code, so, se = run([args.resbed, "report", "--help"])
            check(code == 0 and "--labels" in so, "resbed report --help shows report.py's options")

    if failures:
        print("%d check(s) failed" % len(failures))
        return 1
    print("all report checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
