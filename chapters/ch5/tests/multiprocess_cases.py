"""Chapter 5's multi-process cases (tests/integration/multiprocess.py runs them;
CTest mp_ch5_transports, mp_ch5_results)."""
import json
import os
import subprocess

from mp_support import case, fail, out_dir, resbed, summary


# Chapter 5 (chapters/ch5): shortened runs. 0.5 s covers the first switching
# (0.29-0.30 s); 2.5 s covers the identification of encoders 2 and 4 (1.39 s
# open loop, 1.47 s closed loop, chapters/ch5/RESULTS.md).
CH5_SIM = "scenarios/ch5_simulation.yaml"


CH5_EXP2A = "scenarios/ch5_experiment2_attacked.yaml"


def ch5_run(scenario, transport, name, extra=()):
    path = out_dir(name)
    proc, wall = resbed("run", scenario, "--transport", transport, "--out", path, "--quiet", *extra)
    if proc.returncode != 0:
        fail(f"{transport} {scenario} exited {proc.returncode}: {proc.stderr}")
    s = summary(path)
    if not s["success"] or s["steps_completed"] != s["steps_planned"]:
        fail(f"{transport} {scenario} incomplete: {s.get('failure')}")
    return path, s, wall


@case()
def ch5_transports():
    """Chapter 5 (the sparse attack in the middlebox on two of four encoder
    channels, the switching estimator, the backstepping input on the
    actuation link) bit-identical on inproc, cyclone, fastdds and mixed."""
    for scenario, short in [(CH5_EXP2A, "0.5"), (CH5_SIM, "0.5")]:
        ref = None
        for transport in ["inproc", "cyclone", "fastdds", "mixed"]:
            tag = os.path.basename(scenario)[:-5]
            _, s, wall = ch5_run(scenario, transport, f"{tag}-{transport}", ["--set", "duration=" + short])
            m = s["metrics"]
            got = (s["trace_digest"], s["true_state_digest"], s["attack_log_digest"], m["switch_times_s"],
                   m["final_excluded_sensors"], m["control_rms"])
            print(f"{tag} {transport}: {s['steps_completed']} steps in {wall:.1f} s, digest {s['trace_digest']}, "
                  f"switch times {m['switch_times_s']}")
            if m["switch_count"] < 1:
                fail(f"{tag} {transport}: no switching in {short} s")
            if ref is None:
                ref = got
            elif got != ref:
                fail(f"{tag} {transport} differs from inproc: {got} vs {ref}")


@case()
def ch5_results():
    """Shortened simulation study (2.5 s) and attacked Experiment 2 (6 s: the
    tracking recovers within about 1.5 s of the identification at 1.47 s) on
    cyclone: the final mode drops exactly the attacked encoders {2, 4}, checks
    A1 and A4 of chapters/ch5/ch5_results.py pass on them, and the check
    fails on a mutated summary (a final mode that keeps encoder 4)."""
    set_dir = out_dir("ch5-set")
    for scenario, duration in [(CH5_SIM, "2.5"), (CH5_EXP2A, "6")]:
        name = os.path.basename(scenario)[:-5]
        path = os.path.join(set_dir, name)
        proc, wall = resbed("run", scenario, "--transport", "cyclone", "--out", path, "--quiet",
                            "--set", "duration=" + duration)
        if proc.returncode != 0:
            fail(f"{name}: exited {proc.returncode}: {proc.stderr}")
        m = summary(path)["metrics"]
        print(f"{name}: {duration} s in {wall:.1f} s: switch times {m['switch_times_s']}, "
              f"final mode drops {m['final_excluded_sensors']}, identified at {m['identified_at_s']}")
        if m["final_excluded_sensors"] != [2, 4] or m["attacked_sensors"] != [2, 4]:
            fail(f"{name}: the final mode does not drop exactly the attacked encoders: {m}")
    script = "chapters/ch5/ch5_results.py"
    p = subprocess.run(["/usr/bin/python3", script, set_dir], capture_output=True, text=True)
    if p.returncode != 0 or "| A1 | `ch5_simulation` | pass |" not in p.stdout \
            or "| A4 | `ch5_experiment2_attacked` | pass |" not in p.stdout:
        fail(f"ch5_results on the shortened set: {p.returncode} {p.stdout} {p.stderr}")
    sp = os.path.join(set_dir, "ch5_simulation", "summary.json")
    with open(sp) as f:
        s = json.load(f)
    s["metrics"]["final_excluded_sensors"] = [1, 2]
    with open(sp, "w") as f:
        json.dump(s, f)
    p = subprocess.run(["/usr/bin/python3", script, set_dir, "--check"], capture_output=True, text=True)
    if p.returncode != 1 or "| A1 | `ch5_simulation` | FAIL |" not in p.stdout:
        fail(f"ch5_results --check passed a final mode that keeps encoder 4: {p.returncode} {p.stdout}")
    print("A1 and A4 pass on the shortened runs; A1 fails on the mutated summary")
