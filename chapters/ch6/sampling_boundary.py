#!/usr/bin/python3
"""The sampled-data boundary of chapter 6's reversal, as a table (issue 27, item 3).

    chapters/ch6/sampling_boundary.py RUN_OR_SWEEP_DIR... [--follower 1] [--markdown FILE]

Each argument is a run directory (`resbed run` or `resbed reference`) or a
sweep directory (its runs/*/). One row per run: whether it is the sampled
realisation or the sample-free reference, the sample period h, the outcome
(completes, or the named numeric failure: agent, t_k), and for the follower
(default 1, the one whose actuator is reversed at 1 s):

  max |u|        the largest |ū_{i,j}|: over every internal step of the
                 reference, or over the recorded samples of a sampled run
                 (the outcome gives the failing sample's, from its message);
  max |z_{i,1}|  the largest |z_{i,1,j}| (same instants);
  beta end       β_{i,1} at the end (for a failure: at the failing sample);
  |u| > 1e6, 1e9 for the reference: how long ||ū_i||_∞ stays above 1e6 and
                 above 1e9 in all, and when |ū| peaks (the actuation
                 bandwidth the continuous loop asks for); a sampled run
                 holds ū for h, so it cannot follow a transient shorter
                 than a few h.

Reads only summary.json and traces/estimate_agent_<i>.csv (the follower's
record [η_{i,1}, z_{i,1}, ū_i, β_i, ψ_i, event], chapters/ch6/
containment_agents.hpp). Exit 0, or 2 for a directory that is not a run.
"""
import argparse
import csv
import glob
import json
import os
import re
import sys


def run_dirs(paths):
    out = []
    for p in paths:
        if os.path.isfile(os.path.join(p, "summary.json")):
            out.append((p, os.path.basename(os.path.normpath(p))))
            continue
        runs = sorted(d for d in glob.glob(os.path.join(p, "runs", "**", "summary.json"), recursive=True))
        if not runs:
            raise SystemExit(f"sampling_boundary.py: {p}: neither a run directory nor a sweep directory (no summary.json)")
        out += [(os.path.dirname(r), os.path.basename(os.path.normpath(p)) + ": " +
                 os.path.relpath(os.path.dirname(r), os.path.join(p, "runs"))) for r in runs]
    return out


def numbers(text):
    return [float(v) for v in text.split(",") if v.strip()]


def named_failure(text):
    """(agent, t_k, beta list, u list) of a named numeric failure of chapter 6, or None."""
    m = re.search(r"agent (\d+) \(containment_nussbaum\) at t_k = ([-0-9.e+]+) s: beta = \[([^\]]*)\], u = \[([^\]]*)\]",
                  text or "")
    if not m:
        return None
    return int(m.group(1)), float(m.group(2)), numbers(m.group(3)), numbers(m.group(4))


def trace_extremes(run, follower, q=2):
    """max |ū|, max |z_1| and the last β_{i,1} over the recorded samples (None without the trace)."""
    path = os.path.join(run, "traces", f"estimate_agent_{follower}.csv")
    if not os.path.isfile(path):
        return None
    max_u = max_z = 0.0
    beta = None
    with open(path) as f:
        rows = csv.reader(f)
        next(rows, None)
        for row in rows:
            v = [float(x) for x in row[2:]]
            if len(v) < 5 * q + 1:
                continue
            max_z = max(max_z, max(abs(x) for x in v[q:2 * q]))
            max_u = max(max_u, max(abs(x) for x in v[2 * q:3 * q]))
            beta = v[3 * q]
    return max_u, max_z, beta


def row_of(run, name, follower):
    with open(os.path.join(run, "summary.json")) as f:
        s = json.load(f)
    mode = s.get("mode", "sampled")
    h = s.get("step_s")
    agent = next((a for a in s.get("agents", []) if a.get("id") == follower), {})
    if s.get("success"):
        outcome = f"completes ({s.get('sim_time_s', 0):g} s)"
    else:
        failure = named_failure(s.get("failure", ""))
        outcome = (f"fails at {failure[1]:g} s (agent {failure[0]}, named; there \\|u\\| = {max(map(abs, failure[3])):.3g})"
                   if failure
                   else "fails: " + (s.get("failure") or "no failure text")[:80])
    max_u = max_z = beta = None
    if "max_abs_u" in agent:  # the agent's own extremes (a completed run, or the reference)
        max_u, max_z = agent["max_abs_u"], max(agent.get("max_abs_z1", [0.0]))
        beta = (agent.get("beta_final_j") or [None])[0]
    else:
        t = trace_extremes(run, follower)
        if t:
            max_u, max_z, beta = t
        failure = named_failure(s.get("failure", ""))
        if failure and failure[0] == follower:
            beta = failure[2][0]
    above = agent.get("u_above_s", {}) if mode == "reference" else {}
    return {"run": name, "mode": mode, "h": h, "outcome": outcome, "max_u": max_u, "max_z": max_z,
            "beta": beta, "above6": above.get("1e6"), "above9": above.get("1e9"), "t_peak": agent.get("t_max_abs_u_s")
            if mode == "reference" else None}


def fmt(v, spec="{:.3g}"):
    return "—" if v is None else spec.format(v)


def table(rows, follower):
    head = (f"| run | mode | h [s] | outcome | max \\|u_{follower}\\| (recorded) | max \\|z_{follower},1\\| [rad] | "
            f"beta_{follower},1 at the end | time with \\|u_{follower}\\| > 1e6 / > 1e9 [s] | max \\|u_{follower}\\| at t [s] |")
    lines = [head, "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        h = f"no hold (recorded every {r['h']:g})" if r["mode"] == "reference" else fmt(r["h"], "{:g}")
        lines.append(f"| {r['run']} | {r['mode']} | {h} | {r['outcome']} | {fmt(r['max_u'])} | "
                     f"{fmt(r['max_z'], '{:.5g}')} | {fmt(r['beta'], '{:.7g}')} | "
                     f"{fmt(r['above6'])} / {fmt(r['above9'])} | {fmt(r['t_peak'], '{:.5f}')} |")
    return "\n".join(lines)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("dirs", nargs="+")
    p.add_argument("--follower", type=int, default=1)
    p.add_argument("--markdown", help="also write the table to this file")
    a = p.parse_args()
    try:
        rows = [row_of(r, name, a.follower) for r, name in run_dirs(a.dirs)]
    except SystemExit as e:
        print(e, file=sys.stderr)
        return 2
    rows.sort(key=lambda r: (r["mode"] != "reference", -(r["h"] or 0)))
    text = table(rows, a.follower)
    print(text)
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
