#!/usr/bin/python3
"""Test of tools/report.py (CTest `report_py`, label unit).

Builds synthetic run directories in a temporary directory -- a chapter 4 run
(event-triggered internals, DoS and FDI windows in summary.json), a chapter 3
run (detector internals, attacks only in scenario.yaml, a wrong value in
summary.json) and a partial run (no summary.json, a truncated and a missing
estimate trace) -- runs report.py on them and checks the figures, report.md,
report.json and the error exits. The expected MSE values are computed here
from the synthetic data, independently of report.py.

Then (issue 15, item 6) about 120 malformed run directories generated from
--seed: every one must become a row naming the bad file, with no Python
traceback and exit code 0; output errors exit 2 (--out unusable) or 1 (a
failed write). docs/report.md, section "Test", lists them; the directories
are made by tools/report_fixtures.py.

    /usr/bin/python3 tools/test_report.py [--resbed BUILD/bin/resbed] [--seed N]
                                          [--random-mutants N] [--only-malformed]

With --resbed the same report is also made through `resbed report`.
Exit 0 pass, 1 fail, 77 skipped (numpy/matplotlib missing).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from report_fixtures import base_run, build_malformed, build_runs  # noqa: E402
REPORT = os.path.join(HERE, "report.py")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL: " + what)
    return cond


def check_malformed(root, seed, n_random, resbed=None):
    """Every malformed directory becomes a row naming its file; no traceback;
    exit 0 (some runs partial or failed is not an error, docs/report.md)."""
    mroot = os.path.join(root, "malformed")
    os.makedirs(mroot)
    good = base_run(mroot, "good")
    mutants = build_malformed(mroot, seed, n_random)
    dirs = [good] + [d for d, _, _ in mutants]
    out = os.path.join(root, "out-malformed")
    code, so, se = run([sys.executable, REPORT] + dirs + ["--out", out, "--json"], timeout=600)
    check("Traceback" not in se and "Traceback" not in so, "malformed: no Python traceback (seed %d):\n%s" % (seed, se[-3000:]))
    check(code == 0, "malformed: exit 0 with %d directories (got %d): %s" % (len(dirs), code, se[-2000:]))
    try:
        doc = json.load(open(os.path.join(out, "report.json")))
    except (OSError, ValueError) as exc:
        check(False, "malformed: report.json written (%s)" % exc)
        return
    rows = {r["label"]: r for r in doc["runs"]}
    check(len(doc["runs"]) == len(dirs), "malformed: one row per directory (%d rows, %d directories)"
          % (len(doc["runs"]), len(dirs)))
    check(rows.get("good", {}).get("status") == "ok" and rows.get("good", {}).get("summary_check") == "ok",
          "malformed: the good run beside the bad ones is still ok: %s" % rows.get("good", {}).get("status"))
    md = open(os.path.join(out, "report.md")).read()
    for d, what, fragment in mutants:
        label = os.path.basename(d)
        r = rows.get(label)
        if not check(r is not None, "malformed: %s has a row" % what):
            continue
        status = r.get("status", "")
        check("unexpected error" not in status, "malformed: %s is handled by a named check, not the catch-all: %s"
              % (what, status[:300]))
        if fragment is None:
            continue
        check(status != "ok" and fragment in status, "malformed: %s: the status names %s: %s" % (what, fragment, status[:300]))
        check("report.py: %s: " % label in se, "malformed: %s: a line on stderr" % what)
        check("| %s |" % label in md, "malformed: %s: a row of report.md" % what)
    # One malformed directory alone (a FIFO as summary.json must not block),
    # through the launcher when given.
    fifo_dir = [d for d, what, _ in mutants if what == "summary_fifo"][0]
    cmd = ([resbed, "report"] if resbed else [sys.executable, REPORT]) + [fifo_dir, "--out", os.path.join(root, "out-fifo")]
    code, so, se = run(cmd, timeout=60)
    check(code == 0 and "Traceback" not in se and "summary.json" in se,
          "malformed: a FIFO as summary.json alone: exit 0 and a line naming it (got %d: %s)" % (code, se.strip()[-500:]))
    # A directory whose only entry is a malformed summary.json is a (failed) run, not "not a run directory".
    only = os.path.join(mroot, "only_summary_dir")
    os.makedirs(os.path.join(only, "summary.json"))
    code, so, se = run([sys.executable, REPORT, only, "--out", os.path.join(root, "out-only")], timeout=60)
    check(code == 0 and "summary.json" in se and "Traceback" not in se,
          "malformed: summary.json a directory, nothing else: exit 0 naming it (got %d: %s)" % (code, se.strip()[-500:]))
    # Output errors: --out that is a file is bad input (2); a failed write
    # (ENOSPC through a link to /dev/full) fails the report (1), naming the file.
    a_file = os.path.join(root, "a_file")
    open(a_file, "w").close()
    code, so, se = run([sys.executable, REPORT, good, "--out", a_file], timeout=60)
    check(code == 2 and "Traceback" not in se and a_file in se, "--out is a file: exit 2 naming it (got %d: %s)" % (code, se.strip()))
    if os.path.exists("/dev/full"):
        full = os.path.join(root, "out-full")
        os.makedirs(full)
        os.symlink("/dev/full", os.path.join(full, "report.md"))
        code, so, se = run([sys.executable, REPORT, good, "--out", full], timeout=120)
        check(code == 1 and "Traceback" not in se and "report.md" in se and "No space left" in se,
              "a write that fails (ENOSPC): exit 1 naming report.md and the OS error (got %d: %s)" % (code, se.strip()))


# --------------------------------------------------------------------------- checks


def is_png(path):
    try:
        with open(path, "rb") as f:
            return f.read(8) == PNG_SIGNATURE and os.path.getsize(path) > 1000
    except OSError:
        return False


def run(cmd, timeout=300):
    """(exit code, stdout, stderr); a hang past timeout is exit code -1000."""
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True,
                           errors="backslashreplace", timeout=timeout)
    except subprocess.TimeoutExpired as exc:
        return -1000, "", "timed out after %s s: %s" % (timeout, exc)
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
    ap.add_argument("--seed", type=int, default=15, help="seed of the random malformed run directories (default 15)")
    ap.add_argument("--random-mutants", type=int, default=40,
                    help="number of random malformed run directories besides the fixed catalogue (default 40)")
    ap.add_argument("--only-malformed", action="store_true", help="run only the malformed-directory checks")
    args = ap.parse_args()
    try:
        import numpy  # noqa: F401
        import matplotlib  # noqa: F401
    except ImportError as exc:
        print("SKIP: %s (needs /usr/bin/python3 with python3-numpy and python3-matplotlib)" % exc)
        return 77

    with tempfile.TemporaryDirectory(prefix="resbed-report-test-") as root:
        check_malformed(root, args.seed, args.random_mutants, args.resbed)
        if args.only_malformed:
            return finish()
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

    return finish()


def finish():
    if failures:
        print("%d check(s) failed" % len(failures))
        return 1
    print("all report checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
