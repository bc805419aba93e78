#!/usr/bin/python3
"""Chapter 5 results: the claims table against thesis section 5.5, the
ablation and beyond-the-thesis rows, and acceptance checks that can fail.

    ch5_results.py SET_DIR [SET_DIR ...] [--markdown FILE] [--check]
    ch5_results.py --sweep SWEEP_DIR [--markdown FILE] [--check]
    ch5_results.py --grid-sweep SWEEP_DIR [--grid-sweep ...] [--markdown FILE] [--check]
    ch5_results.py [SET_DIR] [--sweep DIR] [--grid-sweep DIR ...] --write-results [FILE]
    ch5_results.py --self-test

Each SET_DIR holds the runs of `resbed run scenarios/ch5_*.yaml --out SET_DIR`
(one sub-directory per scenario name), typically one SET_DIR per root seed
(`--set seed=N`): a row then lists every distinct value over the seeds (one
value: all seeds agree) and the worst case of the continuous metrics.
--sweep reads a `resbed sweep scenarios/ch5_*.yaml --seeds ...` directory
(SWEEP_DIR/runs/<scenario>/seed-<S>/summary.json, no grid): one set per seed.
--grid-sweep reads a `resbed sweep ... --grid ...` directory (robustness over
initial angles, attack sizes, ...): one row per run with its grid values
(from sweep.json) and the check G1: in every run the final mode drops
exactly the attacked encoders (and, with a control law, the tail tracking
error is <= TRACK_TOL). The
numbers are read from each run's summary.json (metrics of the chapter-5
summary section, chapters/ch5/ch5_summary.hpp); nothing is typed in.

The acceptance checks (issue 16), per seed:
  A1 ch5_simulation: the final mode drops exactly the attacked encoders
     {2, 4}, and the tail error is within the (5.25) bound;
  A2 ch5_experiment1: the final mode drops exactly {2, 4};
  A3 ch5_experiment2 (attack-free): no switching, tail |x1 - x1d| <= TRACK_TOL;
  A4 ch5_experiment2_attacked: the final mode drops exactly {2, 4} and the
     tail |x1 - x1d| <= TRACK_TOL (it tracks x1d after identification);
  A5 ch5_experiment2_attacked_printed_floor: the simple observable choice
     never switches (the issue's reference finding; this check fails if the
     ablation stops reproducing it).
TRACK_TOL = 0.05 rad is 10% of the amplitude of x1d = 0.5 sin t, stated
before any run. A scenario whose runs are absent is reported as not run
(and fails --check if it is one of the checked ones). With --check the tool
exits 1 when a check fails in any seed, 2 on bad input.

--write-results regenerates the tables of chapters/ch5/RESULTS.md: its
blocks `claims` and `set` from SET_DIR, `seeds` from --sweep, and
`grid-<scenario>` from each --grid-sweep (a block whose input is not given is
kept; the prose around them is never touched). --self-test builds a passing
synthetic set of summaries and requires that each acceptance check fails on
its own mutation (both halves of A1, the mode and the tracking parts of A3 and
A4, A5) while the others still pass, and that each claim's verdict flips on its
mutation: a check that cannot fail is a defect. Reads the runs through
tools/runreader.
"""
import argparse
import copy
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from runreader.results import (Check, add_output_arguments, claims_block, finish, main_guard,  # noqa: E402
                               write_results)
from runreader.run import RunError, find_runs  # noqa: E402
from runreader.sweep import Sweep  # noqa: E402

RESULTS_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "RESULTS.md")

TRACK_TOL = 0.05

LABELS = {
    "ch5_simulation": "simulation study (§5.5), default observable monitoring",
    "ch5_simulation_diagnostic": "DIAGNOSTIC: ϖ as printed (5.22), true x1",
    "ch5_simulation_printed_floor": "ablation: y_η − x̂1 against ψ as printed (5.21)",
    "ch5_simulation_no_switching": "ablation: no switching, four encoders averaged",
    "ch5_simulation_mu5": "ablation: μ = 5, violates (5.24)",
    "ch5_simulation_torque": "VARIANT reading 101: γ a torque (\\|γ\\| ≤ 0.1 N m)",
    "ch5_simulation_s3": "beyond: s = 3 assumed, {2,4} attacked",
    "ch5_simulation_s3_three_attacked": "beyond: s = 3, {2,3,4} attacked",
    "ch5_simulation_ramp": "beyond: ramp a_i = 5 + 2t",
    "ch5_simulation_late_attack": "beyond: attack from t = 10 s",
    "ch5_experiment1": "Experiment 1 (simulated), feedforward along 0.2 cos t",
    "ch5_experiment2": "Experiment 2 (simulated), attack-free as printed",
    "ch5_experiment2_attacked": "Experiment 2 under the attack (not in the thesis)",
    "ch5_experiment2_attacked_diagnostic": "DIAGNOSTIC: Experiment 2 attacked, ϖ as printed, true x1",
    "ch5_experiment2_attacked_printed_floor": "ablation: Experiment 2 attacked, y_η − x̂1 against (5.21) as printed",
    "ch5_experiment2_attacked_no_switching": "ablation: Experiment 2 attacked, no switching",
    "ch5_experiment2_attacked_mu5": "ablation: Experiment 2 attacked, μ = 5",
}


InputError = RunError  # bad input: exit 2


def is_ch5(s):
    return "ch5_agent" in (s.get("metrics") or {})


def load_set(path):
    """{scenario: summary} of the chapter-5 runs of a set directory; a failed run is bad input."""
    runs = {}
    for name, run in find_runs(path).items():
        if is_ch5(run.summary):
            runs[name] = run.require_success().summary
    return runs


def load_sweep(path):
    """[{scenario: summary}] per seed of a sweep directory without grid cells."""
    by_seed = {}
    for r in Sweep(path).runs():
        if not r.exists:
            continue
        s = r.open().summary
        if not is_ch5(s):
            continue
        if not s.get("success"):
            raise InputError(f"{r.path}/summary.json: the run failed: {s.get('failure')}")
        by_seed.setdefault(r.seed, {})[s.get("scenario") or r.scenario] = s
    return [by_seed[k] for k in sorted(by_seed, key=lambda x: (not isinstance(x, int), str(x) if not isinstance(x, int) else x))]


def fmt(v, digits=3):
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.{digits}g}"
    return str(v)


def fset(ids):
    return "{" + ",".join(str(i) for i in ids) + "}"


def distinct(values):
    out = []
    for v in values:
        if v not in out:
            out.append(v)
    return " / ".join(out)


def worst(values):
    vals = [v for v in values if v is not None]
    return max(vals) if vals else None


def span(values):
    lo, hi = min(values), max(values)
    return f"{lo:.4g}" if lo == hi else f"{lo:.4g}–{hi:.4g}"


def row(name, runs):
    ms = [r["metrics"] for r in runs]
    first = ms[0]
    return [
        f"`{name}`", LABELS.get(name, ""), str(len(ms)),
        distinct(str(m["switch_count"]) for m in ms),
        ", ".join(f"{t:.3f}" for t in (first.get("switch_times_s") or [])[:6]) or "—",
        distinct(fset(m.get("final_excluded_sensors") or []) for m in ms),
        distinct(fset(m.get("attacked_sensors") or []) for m in ms),
        span([m.get("identified_at_s") for m in ms]) if all(m.get("identified_at_s") is not None for m in ms)
        else ("—" if all(m.get("identified_at_s") is None for m in ms) else "not in every seed"),
        fmt(worst(m.get("error_tail") for m in ms)), fmt(first.get("error_bound")),
        fmt(first.get("mu_condition_524")),
        fmt(worst(m.get("tracking_error_tail") for m in ms)),
        fmt(worst(m.get("control_rms") for m in ms)), fmt(worst(m.get("max_abs_u") for m in ms)),
        fmt(worst(m.get("max_abs_x2") for m in ms)),
    ]


HEADER = ["scenario", "what", "seeds", "switchings", "switch times, first seed [s]", "final mode drops", "attacked",
          "identified at (range over seeds) [s]", "max tail ‖x̃‖", "(5.25) bound", "(5.24) holds", "max tail \\|x1 − x1d\\| [rad]",
          "max u rms [N m]", "max \\|u\\| [N m]", "max \\|x2\\| [rad/s]"]


def table(rows):
    out = ["| " + " | ".join(HEADER) + " |", "|" + "---|" * len(HEADER)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(out)


def per_seed(sets, name):
    return [s[name] for s in sets if name in s]


def check_exact(runs, want):
    bad = [r["metrics"].get("final_excluded_sensors") for r in runs
           if sorted(r["metrics"].get("final_excluded_sensors") or []) != want
           or sorted(r["metrics"].get("attacked_sensors") or []) != want]
    return not bad, f"final mode drops {fset(want)} in {len(runs) - len(bad)} of {len(runs)} seeds"


def tracks(r):
    """Tail |x1 - x1d| within TRACK_TOL (a run without the metric does not track)."""
    e = r["metrics"].get("tracking_error_tail")
    return e is not None and e <= TRACK_TOL


def checks(sets):
    """The acceptance checks A1-A5 (Checks with cid and run)."""
    out = []

    def add(cid, name, fn):
        runs = per_seed(sets, name)
        if not runs:
            out.append(Check(name, False, "not run", run=name, cid=cid))
            return
        ok, what = fn(runs)
        out.append(Check(name, ok, what, run=name, cid=cid))

    def a1(runs):
        ok1, w1 = check_exact(runs, [2, 4])
        within = [r["metrics"].get("error_within_bound") is True for r in runs]
        return ok1 and all(within), w1 + f"; tail ‖x̃‖ within (5.25) in {sum(within)} of {len(runs)}"

    def a3(runs):
        sw = [r["metrics"].get("switch_count") == 0 for r in runs]
        tr = [tracks(r) for r in runs]
        return all(sw) and all(tr), (f"no switching in {sum(sw)} of {len(runs)}; tail \\|x1 − x1d\\| ≤ {TRACK_TOL} in "
                                     f"{sum(tr)} of {len(runs)} (max {fmt(worst(r['metrics'].get('tracking_error_tail') for r in runs))})")

    def a4(runs):
        ok1, w1 = check_exact(runs, [2, 4])
        tr = [tracks(r) for r in runs]
        return ok1 and all(tr), w1 + (f"; tail \\|x1 − x1d\\| ≤ {TRACK_TOL} in {sum(tr)} of {len(runs)} "
                                      f"(max {fmt(worst(r['metrics'].get('tracking_error_tail') for r in runs))})")

    def a5(runs):
        none = [r["metrics"].get("switch_count") == 0 for r in runs]
        return all(none), f"no switching in {sum(none)} of {len(runs)} seeds"

    add("A1", "ch5_simulation", a1)
    add("A2", "ch5_experiment1", lambda runs: check_exact(runs, [2, 4]))
    add("A3", "ch5_experiment2", a3)
    add("A4", "ch5_experiment2_attacked", a4)
    add("A5", "ch5_experiment2_attacked_printed_floor", a5)
    return out


def claims(sets):
    """The claims of section 5.5 as Checks (ok None: not run)."""
    def m(name, key):
        runs = per_seed(sets, name)
        return [r["metrics"].get(key) for r in runs] if runs else None

    rows = []

    def claim(text, name, key, judge, render):
        vals = m(name, key)
        if vals is None:
            rows.append(Check(text, None, f"`{name}` not run", run=name))
            return
        rows.append(Check(text, bool(judge(vals)), f"`{name}`: " + render(vals), run=name))

    claim("simulation: the switching reaches the attack-free mode (drops {2,4})", "ch5_simulation",
          "final_excluded_sensors", lambda v: all(sorted(x or []) == [2, 4] for x in v),
          lambda v: "final mode drops " + distinct(fset(x or []) for x in v))
    claim("simulation: \"activates the switching mechanism three times\" (Fig. 5.3)", "ch5_simulation",
          "switch_count", lambda v: all(x == 3 for x in v), lambda v: distinct(str(x) for x in v) + " switchings")
    claim("simulation: the K-filters estimate x1, x2; ‖x̃‖ ends within (5.25)", "ch5_simulation",
          "error_within_bound", lambda v: all(x is True for x in v),
          lambda v: f"max tail ‖x̃‖ {fmt(worst(m('ch5_simulation', 'error_tail')))} vs bound "
                    f"{fmt((m('ch5_simulation', 'error_bound') or [None])[0])}")
    claim("Experiment 1: switches to the attack-free mode (Fig. 5.6)", "ch5_experiment1", "final_excluded_sensors",
          lambda v: all(sorted(x or []) == [2, 4] for x in v), lambda v: "final mode drops " + distinct(fset(x or []) for x in v))
    claim("Experiment 1: estimates the trajectory after switching (Fig. 5.5)", "ch5_experiment1",
          "error_within_bound", lambda v: all(x is True for x in v),
          lambda v: f"max tail ‖x̃‖ {fmt(worst(m('ch5_experiment1', 'error_tail')))}")
    claim(f"Experiment 2 (attack-free): x1 tracks x1d (Fig. 5.7; criterion tail \\|x1 − x1d\\| ≤ {TRACK_TOL} rad)",
          "ch5_experiment2", "tracking_error_tail", lambda v: all(x is not None and x <= TRACK_TOL for x in v),
          lambda v: f"max tail \\|x1 − x1d\\| {fmt(worst(v))} rad")
    claim("(not in the thesis) Experiment 2 under the attack tracks x1d after identification", "ch5_experiment2_attacked",
          "tracking_error_tail", lambda v: all(x is not None and x <= TRACK_TOL for x in v),
          lambda v: f"max tail \\|x1 − x1d\\| {fmt(worst(v))} rad, identified by "
                    f"{fmt(worst(m('ch5_experiment2_attacked', 'identified_at_s') or []))} s")
    return rows


def grid_report(path):
    """(markdown, ok, scenarios) for a sweep with grid cells."""
    sweep = Sweep(path)
    keys = sweep.grid_keys
    lines = ["| scenario | " + " | ".join(f"`{k}`" for k in keys) + " | seed | switchings | final mode drops | attacked "
             "| identified at [s] | max tail ‖x̃‖ | within (5.25) | max tail \\|x1 − x1d\\| | max \\|u\\| | G1 |",
             "|" + "---|" * (len(keys) + 11)]
    passed = total = 0
    scenarios = []
    for run in sweep.runs():
        name = run.scenario
        if name not in scenarios:
            scenarios.append(name)
        cells = [run.overrides.get(k, "").replace("|", "\\|") for k in keys]
        seed = run.overrides.get("seed", "")
        total += 1
        if not run.exists:
            lines.append(f"| `{name}` | " + " | ".join(cells) + " | " + seed + " | not run |" + " |" * 9)
            continue
        m = run.open().metrics
        ok = (sorted(m.get("final_excluded_sensors") or []) == sorted(m.get("attacked_sensors") or [])
              and (m.get("tracking_error_tail") is None or m["tracking_error_tail"] <= TRACK_TOL))
        passed += ok
        lines.append(f"| `{name}` | " + " | ".join(cells) + f" | {seed} | {m.get('switch_count')} | "
                     f"{fset(m.get('final_excluded_sensors') or [])} | {fset(m.get('attacked_sensors') or [])} | "
                     f"{fmt(m.get('identified_at_s'), 4)} | {fmt(m.get('error_tail'))} | {fmt(m.get('error_within_bound'))} | "
                     f"{fmt(m.get('tracking_error_tail'))} | {fmt(m.get('max_abs_u'))} | {'pass' if ok else 'FAIL'} |")
    head = [f"Chapter 5 robustness grid (tool output of chapters/ch5/ch5_results.py --grid-sweep): "
            f"G1 holds in {passed} of {total} runs.", "", "Common overrides: " +
            (", ".join(f"`{o}`" for o in sweep.common_overrides) or "none"), ""]
    return "\n".join(head + lines) + "\n", passed == total, scenarios


def report(sets):
    """(Markdown, checks) of seed sets."""
    names = [n for n in LABELS if any(n in s for s in sets)]
    names += sorted({n for s in sets for n in s} - set(names))
    lines = [f"Chapter 5 results over {len(sets)} seed set(s) (tool output of chapters/ch5/ch5_results.py).", "",
             "### Claims of section 5.5", "", "| claim | measured | holds? |", "|---|---|---|"]
    lines += [f"| {c.name} | {c.value} | {'not run' if c.ok is None else ('yes' if c.ok else 'no')} |" for c in claims(sets)]
    lines += ["", "### Runs", "", table([row(n, per_seed(sets, n)) for n in names]), "", "### Acceptance checks", "",
              "| check | scenario | result | measured |", "|---|---|---|---|"]
    results = checks(sets)
    lines += [f"| {c.cid} | `{c.run}` | {'pass' if c.ok else 'FAIL'} | {c.value} |" for c in results]
    return "\n".join(lines) + "\n", results


def digests_table(sets):
    """Wall time and digests of the runs of the first seed set (from their summaries)."""
    lines = ["| scenario | transport | wall [s] | trace digest | true-state digest | attack-log digest |",
             "|---|---|---|---|---|---|"]
    for name in sorted(sets[0]):
        s = sets[0][name]
        lines.append(f"| `{name}` | {s.get('transport')} | {fmt(s.get('wall_time_s'))} | {s.get('trace_digest')} | "
                     f"{s.get('true_state_digest')} | {s.get('attack_log_digest')} |")
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------- --self-test


def synthetic():
    """A passing seed set: the shape of real summaries, the values of seed 5."""
    def run(switches, dropped, attacked, within=True, track=None, law="open_loop"):
        m = {"ch5_agent": 1, "switch_count": switches, "switch_times_s": [0.3 * k for k in range(1, switches + 1)],
             "final_excluded_sensors": dropped, "attacked_sensors": attacked, "identified_at_s": 1.4 if switches else None,
             "error_tail": 0.0147, "error_bound": 0.0828, "error_within_bound": within, "mu_condition_524": True,
             "tracking_error_tail": track, "control_rms": 0.01, "max_abs_u": 0.5, "max_abs_x2": 13.0, "control_law": law}
        return {"success": True, "steps_planned": 200001, "steps_completed": 200001, "metrics": m}
    return [{
        "ch5_simulation": run(4, [2, 4], [2, 4]),
        "ch5_experiment1": run(4, [2, 4], [2, 4], track=6.5e-5, law="feedforward"),
        "ch5_experiment2": run(0, [1, 2], [], track=0.00706, law="backstepping"),
        "ch5_experiment2_attacked": run(4, [2, 4], [2, 4], track=0.00706, law="backstepping"),
        "ch5_experiment2_attacked_printed_floor": run(0, [1, 2], [2, 4], track=0.696, law="backstepping"),
    }]


def _set(key, value):
    def mutate(sets):
        name, metric = key.split(".")
        sets[0][name]["metrics"][metric] = value
    mutate.__name__ = "%s=%s" % (key, value)
    return mutate


# (the check that must fail alone, the mutation): both halves of A1, the mode
# and the tracking parts of A3 and A4, A2 and A5.
CHECK_MUTATIONS = [
    ("A1", _set("ch5_simulation.final_excluded_sensors", [1, 2])),   # A1: the mode
    ("A1", _set("ch5_simulation.error_within_bound", False)),        # A1: the (5.25) bound
    ("A2", _set("ch5_experiment1.final_excluded_sensors", [2])),
    ("A3", _set("ch5_experiment2.switch_count", 1)),                 # A3: no switching
    ("A3", _set("ch5_experiment2.tracking_error_tail", 0.2)),        # A3: the tracking
    ("A3", _set("ch5_experiment2.tracking_error_tail", None)),       # A3: no tracking metric is no tracking
    ("A4", _set("ch5_experiment2_attacked.attacked_sensors", [2, 3])),  # A4: the mode
    ("A4", _set("ch5_experiment2_attacked.tracking_error_tail", 0.2)),  # A4: the tracking
    ("A5", _set("ch5_experiment2_attacked_printed_floor.switch_count", 2)),
]
# (claim index, mutation): each flips that claim's verdict.
CLAIM_MUTATIONS = [
    (0, _set("ch5_simulation.final_excluded_sensors", [1, 3])),
    (1, _set("ch5_simulation.switch_count", 3)),
    (2, _set("ch5_simulation.error_within_bound", False)),
    (3, _set("ch5_experiment1.final_excluded_sensors", [1, 3])),
    (4, _set("ch5_experiment1.error_within_bound", False)),
    (5, _set("ch5_experiment2.tracking_error_tail", 0.06)),
    (6, _set("ch5_experiment2_attacked.tracking_error_tail", 0.06)),
]


def self_test():
    base = synthetic()
    misses = []
    verdicts = {c.cid: c.ok for c in checks(base)}
    if not all(verdicts.values()):
        misses.append("the synthetic set should pass every check: %s" % verdicts)
    for cid, mutate in CHECK_MUTATIONS:
        sets = copy.deepcopy(base)
        mutate(sets)
        got = {c.cid: c.ok for c in checks(sets)}
        wrong = [k for k, ok in got.items() if ok != (k != cid)]
        print("self-test: %s: %s" % (mutate.__name__, "fails %s alone" % cid if not wrong else "MISSED (%s)" % got))
        if wrong:
            misses.append(mutate.__name__)
    base_claims = [c.ok for c in claims(base)]
    for k, mutate in CLAIM_MUTATIONS:
        sets = copy.deepcopy(base)
        mutate(sets)
        got = [c.ok for c in claims(sets)]
        flipped = [j for j in range(len(got)) if got[j] != base_claims[j]]
        print("self-test: claim %d (%s): %s" % (k + 1, mutate.__name__, "flips" if flipped == [k] else "MISSED (%s)" % flipped))
        if flipped != [k]:
            misses.append("claim %d" % (k + 1))
    sets = copy.deepcopy(base)
    del sets[0]["ch5_experiment2"]
    if [c.ok for c in checks(sets) if c.cid == "A3"] != [False]:
        misses.append("a check whose run is absent must fail")
    print("self-test: %s" % ("every check and claim fails on its mutation" if not misses else "MISSED: " + ", ".join(misses)))
    return 1 if misses else 0


# --------------------------------------------------------------------------- main


def run(a):
    if a.self_test:
        return self_test()
    blocks, text, failures = {}, "", []
    for path in a.grid_sweep or []:
        gtext, ok, scenarios = grid_report(path)
        text += gtext
        blocks["grid-" + "-".join(scenarios)] = gtext
        if not ok:
            failures.append(f"G1 fails in {path}")
    if a.sets or a.sweep:
        sets = [load_set(p) for p in a.sets] + ([] if a.write_results else (load_sweep(a.sweep) if a.sweep else []))
        if a.write_results and a.sweep:
            seed_text, seed_checks = report(load_sweep(a.sweep))
            blocks["seeds"] = seed_text
            failures += [f"{c.cid} (seeds)" for c in seed_checks if not c.ok]
        if sets:
            text, results = report(sets)
            failures += [c.cid for c in results if not c.ok]
            if a.write_results:
                blocks["set"] = text + "\nWall times and digests of these runs (from their summary.json):\n\n" + digests_table(sets)
                blocks["claims"] = claims_block(claims(sets))
    if not blocks and not text:
        raise InputError("no set directory, --sweep, --grid-sweep or --self-test given")
    if a.write_results:
        write_results(a.write_results, blocks, "chapters/ch5/ch5_results.py --write-results")
        text = "\n".join(blocks[k] for k in blocks)
    return finish("ch5_results", text, failures, a)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("sets", nargs="*", help="set directories (one per seed)")
    ap.add_argument("--sweep", help="a resbed sweep directory instead of set directories")
    ap.add_argument("--grid-sweep", action="append", help="a resbed sweep directory with --grid cells (robustness table)")
    ap.add_argument("--self-test", action="store_true", help="every check and claim must fail on its mutation")
    add_output_arguments(ap, RESULTS_FILE)
    a = ap.parse_args()
    return main_guard("ch5_results", lambda: run(a))


if __name__ == "__main__":
    sys.exit(main())
