#!/usr/bin/python3
"""Test of tools/runreader (CTest `runreader_py`, label unit): the YAML loader
(yaml-cpp's numbers, line numbers, nesting, syntax errors), RunDir on a
complete, a failed and a malformed run directory, Sweep on a plan without
runs.json, the RESULTS.md blocks (replaced, kept, a missing marker named),
seed ranges and the committed digests of the chapters (no scenario in two
files). The report's tolerant reading is tools/test_report.py's.
Exit 0 pass, 1 fail."""
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from runreader import chapters, files, results  # noqa: E402
from runreader.run import RunDir, RunError, find_runs, parse_seed_range, scenario_info  # noqa: E402
from runreader.sweep import Sweep  # noqa: E402

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL: " + what)


def raises(fn, fragment):
    try:
        fn()
    except (RunError, files.Unreadable) as exc:
        return fragment in str(exc)
    return False


def test_yaml():
    doc = files.parse_yaml("name: x\nstep: 1e-05\nduration: 30\nmetrics:\n  windows:\n    early: [0, 2.5e1]\n", "s.yaml")
    check(doc["step"] == 1e-05 and isinstance(doc["step"], float), "yaml-cpp's 1e-05 is a float")
    check(doc["duration"] == 30 and isinstance(doc["duration"], int), "an integer stays an integer")
    check(doc["metrics"]["windows"]["early"] == [0, 25.0], "flow list with an exponent")
    check(doc.line("metrics") == 4 and doc["metrics"]["windows"].line("early") == 6, "keys know their lines")
    check(raises(lambda: files.parse_yaml("a: [1, 2\n", "s.yaml"), "s.yaml:2: not YAML"), "a syntax error names its line")
    check(raises(lambda: files.parse_yaml("a: " + "[" * 100 + "]" * 100, "s.yaml"), "nested deeper than 64"),
          "deep nesting is refused before parsing")
    check(raises(lambda: files.parse_yaml("a: " + "9" * 5000, "s.yaml"), "s.yaml: not usable YAML"),
          "an integer of 5000 digits is named, not a traceback")
    info, problems = scenario_info(files.parse_yaml("duration: long\nattacks:\n  - name: a\n    intervals: [1, 2]\n",
                                                    "scenario.yaml"))
    check(info["duration"] is None and "scenario.yaml:1: duration: not a positive number: long" in problems,
          "scenario_info names a bad duration with its line: %s" % problems)
    check(any(p.startswith("scenario.yaml:4: attacks.intervals") for p in problems), "and a bad interval: %s" % problems)


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def test_run_dirs(root):
    ok = os.path.join(root, "set", "a")
    write(os.path.join(ok, "summary.json"), json.dumps({
        "scenario": "a", "success": True, "steps_planned": 3, "steps_completed": 3, "step_s": 0.1,
        "agents": [{"id": 1, "estimator": "luenberger"}, {"id": 2, "algorithm": "three_stage"}]}))
    write(os.path.join(ok, "scenario.yaml"), "name: a\nstep: 1e-01\n")
    write(os.path.join(ok, "traces", "true_state.csv"), "step,time,x1\n0,0,1.5\n1,0.1,2\n2,0.2,nan\n")
    write(os.path.join(ok, "traces", "bad.csv"), "step,time,x1\n0,0,abc\n1,0.1,2\n")
    failed = os.path.join(root, "set", "b")
    write(os.path.join(failed, "summary.json"), json.dumps({"scenario": "b", "success": False, "failure": "boom",
                                                            "steps_planned": 3, "steps_completed": 1, "mode": "reference"}))
    write(os.path.join(root, "set", "c", "summary.json"), "{not json")
    run = RunDir(ok)
    check(run.completed and run.mode == "sampled" and run.name == "a", "a complete sampled run")
    from runreader.run import algorithm
    check([algorithm(a) for a in run.agents] == ["luenberger", "three_stage"], "algorithm() reads both spellings")
    t = run.trace("true_state.csv")
    check(list(t.column("x1"))[:2] == [1.5, 2.0] and t.records()[1]["time"] == 0.1, "a trace's column and records")
    check(run.scenario["step"] == 0.1, "the resolved scenario through the loader")
    check(raises(lambda: run.trace("bad.csv"), "bad.csv:2: column x1 is not a number"), "a malformed trace names its cell")
    check(raises(lambda: run.trace("missing.csv"), "no such trace"), "a missing trace is named")
    b = RunDir(failed)
    check(b.mode == "reference" and not b.completed and raises(b.require_success, "the run failed: boom"),
          "a failed reference run")
    check(raises(lambda: RunDir(os.path.join(root, "set", "c")), "not valid JSON"), "a summary that is not JSON")
    check(raises(lambda: RunDir(os.path.join(root, "nowhere")), "no such directory"), "a missing directory")
    check(raises(lambda: find_runs(os.path.join(root, "set")), "not valid JSON"), "find_runs stops at a bad run")


def test_sweep(root):
    d = os.path.join(root, "sweep")
    write(os.path.join(d, "sweep.json"), json.dumps({"grid": [{"key": "attacks[0].bias"}], "overrides": ["duration=2"],
          "runs": [{"id": "s/bias=2/seed-1", "dir": "runs/s/bias=2/seed-1", "overrides": ["seed=1", "duration=2", "attacks[0].bias=2"]},
                   {"id": "s/bias=2/seed-2", "dir": "runs/s/bias=2/seed-2", "overrides": ["seed=2", "duration=2", "attacks[0].bias=2"]}]}))
    write(os.path.join(d, "runs/s/bias=2/seed-1/summary.json"), json.dumps({"scenario": "s", "success": True}))
    sweep = Sweep(d)
    runs = sweep.runs()
    check(sweep.grid_keys == ["attacks[0].bias"] and not sweep.collected, "the plan without runs.json")
    check([(r.seed, r.cell, r.status, r.value("attacks[0].bias")) for r in runs] ==
          [(1, "bias=2", "ok", "2"), (2, "bias=2", "not run", "2")], "runs from the plan: %s" %
          [(r.seed, r.cell, r.status) for r in runs])
    check(raises(runs[1].open, "not run"), "opening a run that did not run")
    check([r.seed for r in sweep.runs({2})] == [2], "runs of some seeds")
    sets = results.sweep_sets(sweep, lambda name: "method" if name == "s" else None)
    check(list(sets) == ["bias=2"] and sets["bias=2"][1][2] is not None and sets["bias=2"][0][2] is None,
          "sweep_sets: one usable set, one with the reason it is not")


def test_blocks(root):
    path = os.path.join(root, "RESULTS.md")
    write(path, "# T\n\nprose `<!-- BEGIN generated: x -->`\n<!-- BEGIN generated: a -->\nold\n<!-- END generated: a -->\n"
                "middle\n<!-- BEGIN generated: b (g) -->\nkept\n<!-- END generated: b -->\n")
    results.write_results(path, {"a": "new table\n"}, "g")
    text = open(path).read()
    check("new table\n<!-- END generated: a -->" in text and "old" not in text and "kept" in text and "middle" in text,
          "a block is replaced, the other and the prose kept:\n" + text)
    check(results.block_keys(text) == ["a", "b"], "block keys (a marker quoted in prose is not one): %s" % results.block_keys(text))
    check(results.read_block(text, "b") == "kept\n", "read_block")
    check(raises(lambda: results.replace_blocks(text, {"c": "x"}, "g"), "no block 'c'"), "a missing block is named")


def test_misc():
    check(parse_seed_range("1-3,7") == {1, 2, 3, 7} and parse_seed_range("") is None, "seed ranges")
    try:
        digests = chapters.committed_digests()
        check("grid_luenberger" in digests and "ch4_power_grid" in digests, "the committed digests of every file")
    except ValueError as exc:
        check(False, str(exc))
    check(chapters.digests_file_for("ch4_new").endswith(os.path.join("chapters", "ch4", "tests", "digests.json")),
          "a new chapter-4 scenario's digests go to its chapter")
    c = results.Check("x", None)
    check(c.result == "not run" and results.claim_row(results.Check("y", False, "e")) == ["y", "does not hold", "e"],
          "check and claim texts")


def main():
    test_yaml()
    with tempfile.TemporaryDirectory(prefix="resbed-runreader-") as root:
        test_run_dirs(root)
        test_sweep(root)
        test_blocks(root)
    test_misc()
    print("%d check(s) failed" % len(failures) if failures else "all runreader checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
