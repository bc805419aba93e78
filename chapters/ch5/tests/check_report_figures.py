#!/usr/bin/python3
"""CTest `ch5_report_figures`: a 0.4 s inproc run of chapters/ch5/tests/
fixtures/good/ch5_minimal.yaml (one switching, at 0.30 s) and a Experiment-2
style variant of it, then `resbed report` on both: the chapter-5 figure
plugin (chapters/ch5/report_figures.py) draws its figures (PNG files linked
from report.md), the tracking figure only where a control law tracks x1d,
and the summary names the switching it draws.

    check_report_figures.py --resbed BUILD/bin/resbed [--tmp DIR]
Exit 0 pass, 1 fail, 77 skipped (numpy/matplotlib missing).
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
FIXTURE = os.path.join(HERE, "fixtures", "good", "ch5_minimal.yaml")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--resbed", required=True)
    ap.add_argument("--tmp")
    a = ap.parse_args()
    try:
        import matplotlib  # noqa: F401
        import numpy  # noqa: F401
    except ImportError:
        print("skipped: numpy/matplotlib missing")
        return 77
    root = a.tmp or tempfile.mkdtemp(prefix="resbed_ch5_report_")
    failures = []
    runs = {"open_loop": [], "backstepping": ["--set", "agents[0].secure_kfilter.control=backstepping"]}
    for name, extra in runs.items():
        out = os.path.join(root, name)
        shutil.rmtree(out, ignore_errors=True)
        p = subprocess.run([a.resbed, "run", FIXTURE, "--transport", "inproc", "--out", out, "--quiet",
                            "--set", "duration=0.4", "--set", "name=ch5_" + name, *extra],
                           capture_output=True, text=True, timeout=300)
        if p.returncode != 0:
            print(f"FAIL: run {name}: {p.stderr}")
            return 1
        with open(os.path.join(out, "summary.json")) as f:
            m = json.load(f)["metrics"]
        if m.get("switch_count") != 1 or m.get("attacked_sensors") != [2, 4]:
            failures.append(f"{name}: expected one switching and attacked {{2,4}}: {m.get('switch_count')}, "
                            f"{m.get('attacked_sensors')}")
    rep = os.path.join(root, "report")
    shutil.rmtree(rep, ignore_errors=True)
    p = subprocess.run([a.resbed, "report", os.path.join(root, "open_loop"), os.path.join(root, "backstepping"),
                        "--out", rep], capture_output=True, text=True, timeout=300)
    if p.returncode != 0:
        print(f"FAIL: report: {p.stderr}")
        return 1
    md = open(os.path.join(rep, "report.md")).read()
    want = {"open_loop_ch5_estimates.png", "open_loop_ch5_monitoring.png", "open_loop_ch5_input.png",
            "backstepping_ch5_estimates.png", "backstepping_ch5_monitoring.png",
            "backstepping_ch5_tracking.png", "backstepping_ch5_input.png"}
    for f in sorted(want):
        path = os.path.join(rep, f)
        if not os.path.exists(path) or open(path, "rb").read(8) != b"\x89PNG\r\n\x1a\n":
            failures.append(f"{f} is not a PNG")
        if "](%s)" % f not in md:
            failures.append(f"report.md does not link {f}")
    if os.path.exists(os.path.join(rep, "open_loop_ch5_tracking.png")):
        failures.append("an open-loop run got a tracking figure")
    if "figures not drawn" in md:
        failures.append("the chapter-5 plugin failed: " + md[md.index("figures not drawn") - 200:][:400])
    for f in failures:
        print("FAIL: " + f)
    if not failures:
        print("PASS: %d chapter-5 figures" % len(want))
    if not a.tmp:
        shutil.rmtree(root, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
