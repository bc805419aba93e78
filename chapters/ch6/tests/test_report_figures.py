#!/usr/bin/python3
"""chapters/ch6/report_figures.py through tools/report.py on a synthetic
chapter-6 run directory (three followers, three leaders, one actuator fault):
the four chapter-6 figures are drawn, the run has no problem row, and a run of
another chapter gets none of them. Exit 77 (skip) without numpy/matplotlib."""
import json
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
try:
    import numpy  # noqa: F401
    import matplotlib  # noqa: F401
except ImportError:
    sys.exit(77)


def write_csv(path, header, rows):
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(repr(float(v)) for v in r) + "\n")


def make_run(root, ch6=True):
    os.makedirs(os.path.join(root, "traces"))
    K, h = 200, 0.01
    header = ["step", "time"] + ["f%d.%s" % (i, c) for i in (1, 2, 3) for c in ("y1", "y2", "y1dot", "y2dot")]
    rows = []
    for k in range(K):
        t = k * h
        rows.append([k, t] + [v for i in (1, 2, 3) for v in (0.1 * i * math.cos(t), 0.1 * math.sin(t), 0, 0)])
    write_csv(os.path.join(root, "traces", "true_state.csv"), header, rows)
    for i in (1, 2, 3):
        write_csv(os.path.join(root, "traces", "estimate_agent_%d.csv" % i), ["step", "time"] + ["z%d" % c for c in range(1, 12)],
                  [[k, k * h] + [0.0] * 4 + [math.sin(k * h), -1.0, -0.1, -0.2, 0.0, 0.0, 1.0 if k % 50 == 0 else 0.0]
                   for k in range(K)])
    for j, a in ((4, 1.0), (5, 1.4), (6, 1.6)):
        write_csv(os.path.join(root, "traces", "estimate_agent_%d.csv" % j), ["step", "time"] + ["z%d" % c for c in range(1, 8)],
                  [[k, k * h, a * math.sin(0.3 * k * h + j), math.cos(0.3 * k * h + j), 0, 0, 0, 0, 1.0 if k % 40 == 0 else 0.0]
                   for k in range(K)])
    summary = {"scenario": "ch6_synthetic", "transport": "inproc", "success": True, "steps_planned": K,
               "steps_completed": K, "step_s": h, "sim_time_s": (K - 1) * h, "metrics": {},
               "agents": [{"id": i, "transmissions": 4} for i in range(1, 7)],
               "attacks": [{"name": "fault_1_1", "kind": "actuator_fault", "active_windows": [[1.0, (K - 1) * h]]}]}
    if ch6:
        summary["ch6"] = {"followers": [1, 2, 3], "leaders": [4, 5, 6], "tail_start_s": 1.6,
                          "containment_weights": [[9 / 13, 3 / 13, 1 / 13], [5 / 13, 6 / 13, 2 / 13], [6 / 13, 2 / 13, 5 / 13]]}
    with open(os.path.join(root, "summary.json"), "w") as f:
        json.dump(summary, f)
    with open(os.path.join(root, "scenario.yaml"), "w") as f:
        f.write("name: ch6_synthetic\nduration: %g\nstep: %g\n" % ((K - 1) * h, h))


def main():
    tmp = tempfile.mkdtemp(prefix="ch6_report_")
    ok = True
    for name, ch6 in (("ch6run", True), ("other", False)):
        run = os.path.join(tmp, name)
        make_run(run, ch6)
        out = os.path.join(tmp, name + "_report")
        p = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "report.py"), run, "--out", out],
                           capture_output=True, text=True, timeout=300)
        if p.returncode != 0:
            print("FAIL: report.py exited %d: %s" % (p.returncode, p.stderr))
            return 1
        drawn = sorted(f for f in os.listdir(out) if "_ch6_" in f)
        want = ["%s_ch6_%s.png" % (name, s) for s in ("errors", "events", "inputs", "plane")] if ch6 else []
        if drawn != want:
            print("FAIL: %s: chapter-6 figures %s, expected %s" % (name, drawn, want))
            ok = False
        md = open(os.path.join(out, "report.md")).read()
        if "figures not drawn" in md or "expected the columns" in md:
            print("FAIL: %s: the report names a problem: %s" % (name, md[:2000]))
            ok = False
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
