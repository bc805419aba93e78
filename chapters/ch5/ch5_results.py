#!/usr/bin/python3
"""Chapter 5 results: the claims table against thesis section 5.5, the
ablation and beyond-the-thesis rows, and acceptance checks that can fail.

    ch5_results.py SET_DIR [SET_DIR ...] [--markdown FILE] [--check]
    ch5_results.py --sweep SWEEP_DIR [--markdown FILE] [--check]
    ch5_results.py --grid-sweep SWEEP_DIR [--markdown FILE] [--check]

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
exits 1 when a check fails in any seed. Standard library only.
"""
import argparse
import json
import os
import sys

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


class InputError(Exception):
    pass


def load_set(path):
    runs = {}
    for name in sorted(os.listdir(path)):
        p = os.path.join(path, name, "summary.json")
        if not os.path.exists(p):
            continue
        with open(p) as f:
            s = json.load(f)
        if "ch5_agent" not in s.get("metrics", {}):
            continue
        if not s.get("success"):
            raise InputError(f"{p}: the run failed: {s.get('failure')}")
        runs[s.get("scenario") or name] = s
    return runs


def load_sweep(path):
    """{seed: {scenario: summary}} of a sweep directory without grid cells."""
    by_seed = {}
    root = os.path.join(path, "runs")
    if not os.path.isdir(root):
        raise InputError(f"{path}: no runs/ directory (not a resbed sweep directory)")
    for name in sorted(os.listdir(root)):
        for seed_dir in sorted(os.listdir(os.path.join(root, name))):
            p = os.path.join(root, name, seed_dir, "summary.json")
            if not seed_dir.startswith("seed-") or not os.path.exists(p):
                continue
            with open(p) as f:
                s = json.load(f)
            if "ch5_agent" not in s.get("metrics", {}):
                continue
            if not s.get("success"):
                raise InputError(f"{p}: the run failed: {s.get('failure')}")
            by_seed.setdefault(seed_dir[5:], {})[s.get("scenario") or name] = s
    return [by_seed[k] for k in sorted(by_seed, key=lambda x: int(x) if x.isdigit() else x)]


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


def checks(sets):
    out = []

    def add(cid, name, fn):
        runs = per_seed(sets, name)
        if not runs:
            out.append((cid, name, False, "not run"))
            return
        ok, what = fn(runs)
        out.append((cid, name, ok, what))

    def a1(runs):
        ok1, w1 = check_exact(runs, [2, 4])
        within = [r["metrics"].get("error_within_bound") is True for r in runs]
        return ok1 and all(within), w1 + f"; tail ‖x̃‖ within (5.25) in {sum(within)} of {len(runs)}"

    def a3(runs):
        sw = [r["metrics"]["switch_count"] == 0 for r in runs]
        tr = [(r["metrics"].get("tracking_error_tail") or 1e9) <= TRACK_TOL for r in runs]
        return all(sw) and all(tr), (f"no switching in {sum(sw)} of {len(runs)}; tail \\|x1 − x1d\\| ≤ {TRACK_TOL} in "
                                     f"{sum(tr)} of {len(runs)} (max {fmt(worst(r['metrics'].get('tracking_error_tail') for r in runs))})")

    def a4(runs):
        ok1, w1 = check_exact(runs, [2, 4])
        tr = [(r["metrics"].get("tracking_error_tail") or 1e9) <= TRACK_TOL for r in runs]
        return ok1 and all(tr), w1 + (f"; tail \\|x1 − x1d\\| ≤ {TRACK_TOL} in {sum(tr)} of {len(runs)} "
                                      f"(max {fmt(worst(r['metrics'].get('tracking_error_tail') for r in runs))})")

    def a5(runs):
        none = [r["metrics"]["switch_count"] == 0 for r in runs]
        return all(none), f"no switching in {sum(none)} of {len(runs)} seeds"

    add("A1", "ch5_simulation", a1)
    add("A2", "ch5_experiment1", lambda runs: check_exact(runs, [2, 4]))
    add("A3", "ch5_experiment2", a3)
    add("A4", "ch5_experiment2_attacked", a4)
    add("A5", "ch5_experiment2_attacked_printed_floor", a5)
    return out


def claims(sets):
    """The claims of section 5.5, each with its measured value (None: not run)."""
    def m(name, key):
        runs = per_seed(sets, name)
        return [r["metrics"].get(key) for r in runs] if runs else None

    rows = []

    def claim(text, name, key, judge, render):
        vals = m(name, key)
        if vals is None:
            rows.append((text, f"`{name}` not run", "not run"))
            return
        rows.append((text, f"`{name}`: " + render(vals), "yes" if judge(vals) else "no"))

    claim("simulation: the switching reaches the attack-free mode (drops {2,4})", "ch5_simulation",
          "final_excluded_sensors", lambda v: all(sorted(x) == [2, 4] for x in v),
          lambda v: "final mode drops " + distinct(fset(x) for x in v))
    claim("simulation: \"activates the switching mechanism three times\" (Fig. 5.3)", "ch5_simulation",
          "switch_count", lambda v: all(x == 3 for x in v), lambda v: distinct(str(x) for x in v) + " switchings")
    claim("simulation: the K-filters estimate x1, x2; ‖x̃‖ ends within (5.25)", "ch5_simulation",
          "error_within_bound", lambda v: all(x is True for x in v),
          lambda v: f"max tail ‖x̃‖ {fmt(worst(m('ch5_simulation', 'error_tail')))} vs bound "
                    f"{fmt((m('ch5_simulation', 'error_bound') or [None])[0])}")
    claim("Experiment 1: switches to the attack-free mode (Fig. 5.6)", "ch5_experiment1", "final_excluded_sensors",
          lambda v: all(sorted(x) == [2, 4] for x in v), lambda v: "final mode drops " + distinct(fset(x) for x in v))
    claim("Experiment 1: estimates the trajectory after switching (Fig. 5.5)", "ch5_experiment1",
          "error_within_bound", lambda v: all(x is True for x in v),
          lambda v: f"max tail ‖x̃‖ {fmt(worst(m('ch5_experiment1', 'error_tail')))}")
    claim(f"Experiment 2 (attack-free): x1 tracks x1d (Fig. 5.7; criterion tail \\|x1 − x1d\\| ≤ {TRACK_TOL} rad)",
          "ch5_experiment2", "tracking_error_tail", lambda v: all(x is not None and x <= TRACK_TOL for x in v),
          lambda v: f"max tail \\|x1 − x1d\\| {fmt(worst(v))} rad")
    claim(f"(not in the thesis) Experiment 2 under the attack tracks x1d after identification", "ch5_experiment2_attacked",
          "tracking_error_tail", lambda v: all(x is not None and x <= TRACK_TOL for x in v),
          lambda v: f"max tail \\|x1 − x1d\\| {fmt(worst(v))} rad, identified by "
                    f"{fmt(worst(m('ch5_experiment2_attacked', 'identified_at_s') or []))} s")
    return rows


def grid_report(path):
    """(markdown, ok) for a sweep with grid cells."""
    with open(os.path.join(path, "sweep.json")) as f:
        sweep = json.load(f)
    keys = [g["key"] for g in sweep.get("grid", [])]
    lines = ["| scenario | " + " | ".join(f"`{k}`" for k in keys) + " | seed | switchings | final mode drops | attacked "
             "| identified at [s] | max tail ‖x̃‖ | within (5.25) | max tail \\|x1 − x1d\\| | max \\|u\\| | G1 |",
             "|" + "---|" * (len(keys) + 11)]
    passed = total = 0
    for run in sweep["runs"]:
        p = os.path.join(path, run["dir"], "summary.json")
        sets = dict(o.partition("=")[::2] for o in run["overrides"])  # seed first, then common, then the cell
        name = run["id"].split("/")[0]
        cells = [sets.get(k, "") .replace("|", "\\|") for k in keys]
        if not os.path.exists(p):
            lines.append(f"| `{name}` | " + " | ".join(cells) + " | " + sets.get("seed", "") + " | not run |" + " |" * 9)
            total += 1
            continue
        with open(p) as f:
            m = json.load(f).get("metrics", {})
        ok = (sorted(m.get("final_excluded_sensors") or []) == sorted(m.get("attacked_sensors") or [])
              and (m.get("tracking_error_tail") is None or m["tracking_error_tail"] <= TRACK_TOL))
        total += 1
        passed += ok
        lines.append(f"| `{name}` | " + " | ".join(cells) + f" | {sets.get('seed', '')} | {m.get('switch_count')} | "
                     f"{fset(m.get('final_excluded_sensors') or [])} | {fset(m.get('attacked_sensors') or [])} | "
                     f"{fmt(m.get('identified_at_s'), 4)} | {fmt(m.get('error_tail'))} | {fmt(m.get('error_within_bound'))} | "
                     f"{fmt(m.get('tracking_error_tail'))} | {fmt(m.get('max_abs_u'))} | {'pass' if ok else 'FAIL'} |")
    head = [f"Chapter 5 robustness grid (tool output of chapters/ch5/ch5_results.py --grid-sweep): "
            f"G1 holds in {passed} of {total} runs.", "", "Common overrides: " +
            (", ".join(f"`{o}`" for o in sweep.get("overrides", [])) or "none"), ""]
    return "\n".join(head + lines) + "\n", passed == total


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("sets", nargs="*", help="set directories (one per seed)")
    ap.add_argument("--sweep", help="a resbed sweep directory instead of set directories")
    ap.add_argument("--grid-sweep", help="a resbed sweep directory with --grid cells (robustness table)")
    ap.add_argument("--markdown", help="also write the Markdown here")
    ap.add_argument("--check", action="store_true", help="exit 1 if an acceptance check fails")
    a = ap.parse_args()
    if a.grid_sweep:
        try:
            text, ok = grid_report(a.grid_sweep)
        except (OSError, KeyError, json.JSONDecodeError) as e:
            print(f"ch5_results: {a.grid_sweep}: {e}", file=sys.stderr)
            return 2
        print(text)
        if a.markdown:
            with open(a.markdown, "w") as f:
                f.write(text)
        return 1 if a.check and not ok else 0
    try:
        sets = [load_set(p) for p in a.sets] + (load_sweep(a.sweep) if a.sweep else [])
        if not sets:
            raise InputError("no set directory and no --sweep given")
    except (InputError, OSError, json.JSONDecodeError) as e:
        print(f"ch5_results: {e}", file=sys.stderr)
        return 2
    names = [n for n in LABELS if any(n in s for s in sets)]
    names += sorted({n for s in sets for n in s} - set(names))
    lines = [f"Chapter 5 results over {len(sets)} seed set(s) (tool output of chapters/ch5/ch5_results.py).", "",
             "### Claims of section 5.5", "", "| claim | measured | holds? |", "|---|---|---|"]
    lines += [f"| {c} | {v} | {h} |" for c, v, h in claims(sets)]
    lines += ["", "### Runs", "", table([row(n, per_seed(sets, n)) for n in names]), "", "### Acceptance checks", "",
              "| check | scenario | result | measured |", "|---|---|---|---|"]
    results = checks(sets)
    lines += [f"| {cid} | `{name}` | {'pass' if ok else 'FAIL'} | {what} |" for cid, name, ok, what in results]
    text = "\n".join(lines) + "\n"
    print(text)
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write(text)
    if a.check and not all(ok for _, _, ok, _ in results):
        print("ch5_results: acceptance checks failed: " + ", ".join(cid for cid, _, ok, _ in results if not ok),
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
