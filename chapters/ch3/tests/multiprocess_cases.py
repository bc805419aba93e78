"""Chapter 3's multi-process cases (tests/integration/multiprocess.py runs them;
CTest mp_ch3_transports, mp_ch3_set)."""
import os
import subprocess

from mp_support import (case, check_committed, edit_summary, expect_check_fails, fail, mutated_set, out_dir,
                        resbed, summary)


CH3 = ["scenarios/ch3_fdi.yaml", "scenarios/ch3_hinf_baseline.yaml", "scenarios/ch3_variant_alarm_hold.yaml"]


# Shortened chapter 3: 30 s, sensors 2-4 attacked from 22 s, sensor 1 from 26 s.
CH3_SHORT = ["--set", "duration=30", "--set", "attacks[0].from=22", "--set", "attacks[1].from=26"]


@case(cost=21)
def ch3_transports():
    """Chapter 3 (CVODE plant with sin(10 pi t) terms, seeded measurement noise,
    FDI biases, stage switch and alarms in the agents) bit-identical on
    inproc, cyclone, fastdds and mixed, for the method and the baseline."""
    for scenario in CH3[:2]:
        ref = None
        for transport in ["inproc", "cyclone", "fastdds", "mixed"]:
            path = out_dir(os.path.basename(scenario)[:-5] + "-" + transport)
            proc, wall = resbed("run", scenario, "--transport", transport, "--out", path, "--quiet", *CH3_SHORT)
            if proc.returncode != 0:
                fail(f"{transport} {scenario} exited {proc.returncode}: {proc.stderr}")
            s = summary(path)
            if not s["success"] or s["steps_completed"] != s["steps_planned"]:
                fail(f"{transport} {scenario} incomplete")
            digests = [s["trace_digest"], s["true_state_digest"], s["attack_log_digest"]]
            for a in s["agents"]:
                p = os.path.join(path, "traces", f"internals_agent_{a['id']}.csv")
                digests.append(open(p).read() if os.path.exists(p) else None)
            got = (digests, [(a.get("detection_times_s"), a.get("stage_switch_s"), a.get("f_hat_final")) for a in s["agents"]])
            print(f"{transport} {scenario}: {s['steps_completed']} steps in {wall:.1f} s, digest {s['trace_digest']}, "
                  f"alarms {[a.get('detection_times_s', [])[:2] for a in s['agents']]}")
            if ref is None:
                ref = got
            elif got != ref:
                fail(f"{transport} {scenario} differs from inproc")


@case(timeout=1500)
def ch3_set():
    """Section 3.6 full length (100 s) on inproc: the method as written, the
    baseline and the alarm_hold variant in one command, then the acceptance
    checks of chapters/ch3/ch3_results.py. First: resbed design reproduces the
    committed gains files exactly (the gains are designed, not tuned)."""
    for name in ["ch3_fdi", "ch3_hinf_baseline"]:
        regen = os.path.join(out_dir("ch3-design-" + name), "gains.yaml")
        os.makedirs(os.path.dirname(regen), exist_ok=True)
        proc, _ = resbed("design", f"scenarios/{name}.yaml", "--out", regen)
        if proc.returncode != 0:
            fail(f"resbed design {name} exited {proc.returncode}: {proc.stderr}")
        strip = lambda p: [l for l in open(p).read().splitlines() if not l.startswith("#")]
        if strip(regen) != strip(f"scenarios/gains/{name}.yaml"):
            fail(f"resbed design {name} does not reproduce scenarios/gains/{name}.yaml")
        print(proc.stdout)
    path = out_dir("ch3-set")
    proc, wall = resbed("run", *CH3, "--transport", "inproc", "--out", path, "--quiet", timeout=1200)
    if proc.returncode != 0:
        fail(f"ch3 set exited {proc.returncode}: {proc.stderr}")
    print(f"ch3 set: {len(CH3)} runs in {wall:.1f} s")
    for scenario in CH3:
        name = os.path.basename(scenario)[:-5]
        check_committed(name, summary(os.path.join(path, name)))
    check = subprocess.run(["/usr/bin/python3", "chapters/ch3/ch3_results.py", path, "--check"], capture_output=True, text=True)
    print(check.stdout)
    if check.returncode != 0:
        fail("ch3 acceptance: " + check.stderr)
    # The checks can fail: a false alarm on a clean sensor, and an attack log that contradicts the summary.
    def false_alarm(s):
        s["agents"][0]["false_alarms"] = 1
    expect_check_fails("chapters/ch3/ch3_results.py", mutated_set(path, "ch3_fdi", edit_summary(false_alarm)), 1,
                       "agent 1: no false alarm")
    def forged_log(run_dir):
        p = os.path.join(run_dir, "traces", "attack_log.csv")
        with open(p) as f:
            lines = f.read().splitlines()
        cells = lines[1].split(",")
        cells[-1] = repr(float(cells[-1]) + 1.0)  # one delivered value 1 off
        lines[1] = ",".join(cells)
        with open(p, "w") as f:
            f.write("\n".join(lines) + "\n")
    expect_check_fails("chapters/ch3/ch3_results.py", mutated_set(path, "ch3_fdi", forged_log), 2, "attack_log.csv")
