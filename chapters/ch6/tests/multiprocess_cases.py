"""Chapter 6's multi-process cases (tests/integration/multiprocess.py runs them;
CTest mp_ch6_transports, mp_ch6_failure)."""
import os
import sys

from mp_support import ROOT, case, fail, out_dir, resbed, summary

sys.path.insert(0, os.path.join(ROOT, "chapters", "ch6"))
from ch6_claims import outcome  # noqa: E402


# Chapter 6 (scenarios/ch6_containment.yaml): 1.5 s contains the reversal
# delta_{1,1} = -1 at 1 s and 0.5 s of the loop after it; the run as printed
# fails at 2.938 s with a SolverError of agent 1 (chapters/ch6/RESULTS.md).
CH6 = "scenarios/ch6_containment.yaml"


CH6_SHORT = ["--set", "duration=1.5"]


@case()
def ch6_transports():
    """Chapter 6 (eight processes: plant, middlebox, three Nussbaum followers with
    CVODE and event triggers, three sensorless leaders; per-element actuator
    faults in the middlebox) bit-identical on four transports, and the
    followers' transmissions a measured fraction of continuous communication."""
    ref = None
    for transport in ["inproc", "cyclone", "fastdds", "mixed"]:
        path = out_dir("ch6-" + transport)
        proc, wall = resbed("run", CH6, "--transport", transport, "--out", path, "--quiet", *CH6_SHORT)
        if proc.returncode != 0:
            fail(f"{transport} ch6 run exited {proc.returncode}: {proc.stderr}")
        s = summary(path)
        if not s["success"] or s["steps_completed"] != s["steps_planned"]:
            fail(f"{transport} ch6 run incomplete")
        got = (s["trace_digest"], s["true_state_digest"], s["attack_log_digest"],
               [(a["transmissions"], a.get("max_abs_u"), a.get("beta_max")) for a in s["agents"]])
        print(f"{transport}: {s['steps_completed']} steps in {wall:.1f} s, digests {s['trace_digest']} "
              f"{s['true_state_digest']} {s['attack_log_digest']}, transmissions {[a['transmissions'] for a in s['agents']]}")
        ch6 = s.get("ch6") or fail("no ch6 section in summary.json")
        frac = ch6["transmissions_fraction"]
        if not (0 < frac["followers"] < 0.2 and 0 < frac["leaders"] < 0.2):
            fail(f"{transport}: transmissions are not a small measured fraction of continuous: {frac}")
        altered = [l for l in s["links"] if l["kind"] == "actuation" and l.get("altered", 0) > 0]
        if sorted(l["from"] for l in altered) != ["agent-1"]:
            fail(f"{transport}: only follower 1's actuation (delta_1,1 from 1 s) should be faulted by 1.5 s: {s['links']}")
        if ref is None:
            ref = got
        elif got != ref:
            fail(f"{transport} differs from inproc: {got} vs {ref}")


@case(cost=22)
def ch6_failure():
    """Section 6.5 as printed over Cyclone DDS: the eight processes run until
    follower 1's controller fails after the reversal delta_{1,1} = -1 at 1 s;
    the launcher exits 1 naming agent 1, beta and the quantity (a state that
    is not finite, or the integrator's failure with its largest state; the
    agent's log over DDS says the same), over the same
    integration interval as the in-process run, and summary.json records the
    failure. The traces end at the last step every process completed (each
    process writes its count on its way out, the failing agent too), which
    is the step of the failure: not after it, and not the coordinator's
    lagging view of the run, some dozens of steps before it. A set whose
    first run fails still runs the next one."""
    import re
    intervals = {}
    for transport in ["inproc", "cyclone"]:
        path = out_dir("ch6-failure-" + transport)
        proc, wall = resbed("run", CH6, "--transport", transport, "--out", path, "--quiet", "--set", "duration=4")
        if proc.returncode != 1:
            fail(f"{transport}: expected exit 1 (the named failure), got {proc.returncode}: {proc.stderr[-2000:]}")
        s = summary(path)
        if s["success"]:
            fail(f"{transport}: summary does not record the failure")
        text = proc.stderr + s.get("failure", "")
        # The results script calls it what it is on either transport: a named
        # numeric failure of agent 1, not a crash (chapters/ch6/ch6_claims.py).
        o = outcome(s)
        if (o.kind, o.agent) != ("numeric", 1):
            fail(f"{transport}: ch6_claims.outcome() reads the failure as {o.kind} of agent {o.agent}: {s.get('failure')}")
        if transport != "inproc":  # a DDS run names the process; its log has the agent's error
            if "agent-1" not in text:
                fail(f"{transport}: the failure does not name agent-1: {text[-2000:]}")
            with open(os.path.join(path, "logs", "agent-1.log")) as f:
                text = f.read()
        for word in ["agent 1", "beta", o.quantity.split()[0]]:  # the quantity: a state, or the integrator's largest
            if word not in text:
                fail(f"{transport}: the failure does not name '{word}': {text[-2000:]}")
        m = re.search(r"while integrating \[([0-9.e+-]+), ([0-9.e+-]+)\] s", text)
        if not m:
            fail(f"{transport}: the failure does not name the integration interval: {text[-2000:]}")
        intervals[transport] = (m.group(1), m.group(2))
        t_fail = float(m.group(1))
        if not 2.5 < t_fail < 3.5:
            fail(f"{transport}: failed at {t_fail} s, expected about 2.94 s")
        t_cut = s["steps_completed"] * s["step_s"]
        if abs(t_cut - t_fail) > s["step_s"] * 1.5:
            fail(f"{transport}: traces kept up to t = {t_cut} s, not up to the failure at {t_fail} s")
        print(f"{transport}: exit 1 after {wall:.1f} s, failure while integrating [{m.group(1)}, {m.group(2)}] s, "
              f"traces to t = {t_cut:.3f} s")
    if intervals["inproc"] != intervals["cyclone"]:
        fail(f"the failure interval differs: {intervals}")
    # A failing run does not stop a set: the run after it still runs, and
    # the set exits 1 naming the failed one.
    path = out_dir("ch6-failure-set")
    proc, wall = resbed("run", CH6, "scenarios/ch6_no_faults.yaml", "--transport", "inproc", "--out", path,
                        "--quiet", "--set", "duration=4")
    if proc.returncode != 1 or "1 of 2 runs failed: ch6_containment" not in proc.stderr:
        fail(f"set with a failing run: exit {proc.returncode}, expected 1 naming ch6_containment: {proc.stderr[-2000:]}")
    after = summary(os.path.join(path, "ch6_no_faults"))
    if not after["success"] or after["steps_completed"] != after["steps_planned"]:
        fail(f"the run after the failing one did not complete: {after.get('failure')}")
    print(f"set: ch6_containment fails, ch6_no_faults still runs to 4 s; exit 1 after {wall:.1f} s")
