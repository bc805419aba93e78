"""Chapter 4's multi-process cases (tests/integration/multiprocess.py runs them;
CTest mp_ch4_transports, mp_ch4_set, mp_full_length_dds, mp_design_on_the_fly)."""
import os
import subprocess

from mp_support import (case, check_committed, edit_summary, expect_check_fails, fail, mutated_set, out_dir,
                        resbed, summary)

CH4 = "scenarios/ch4_power_grid.yaml"


# Section 4.6 and every comparison (chapters/ch4/RESULTS.md): the thesis as printed,
# its ablations, the labelled variants with theirs, and the oracle diagnostic.
CH4_SET = ["scenarios/" + name + ".yaml" for name in [
    "ch4_power_grid", "ch4_no_disturbance_rejection", "ch4_no_attack_compensation", "ch4_periodic",
    "ch4_variant_compensation_sign", "ch4_variant_no_disturbance_rejection", "ch4_variant_periodic",
    "ch4_variant_tuned", "ch4_variant_tuned_no_disturbance_rejection", "ch4_variant_tuned_periodic",
    "ch4_diagnostic_oracle"]]


# A shortened chapter-4 run: the DoS intervals H_j up to 4 s, the deception from 2 s.
CH4_SHORT = ["--set", "duration=4", "--set", "attacks[1].from=2"]


@case()
def ch4_transports():
    """Chapter 4 (event triggers, ack-based DoS detection, CVODE in the
    agents, deception on the actuation link) bit-identical on four transports."""
    ref = None
    for transport in ["inproc", "cyclone", "fastdds", "mixed"]:
        path = out_dir("ch4-" + transport)
        proc, wall = resbed("run", CH4, "--transport", transport, "--out", path, "--quiet", *CH4_SHORT)
        if proc.returncode != 0:
            fail(f"{transport} ch4 run exited {proc.returncode}: {proc.stderr}")
        s = summary(path)
        if not s["success"] or s["steps_completed"] != s["steps_planned"]:
            fail(f"{transport} ch4 run incomplete")
        got = (s["trace_digest"], s["true_state_digest"], s["attack_log_digest"],
               [(a["transmissions"], a["blocked"], a["epsilon_hat_final"]) for a in s["agents"]])
        print(f"{transport}: {s['steps_completed']} steps in {wall:.1f} s, digest {s['trace_digest']}, "
              f"transmissions {[a['transmissions'] for a in s['agents']]}")
        if not os.path.exists(os.path.join(path, "traces", "internals_agent_1.csv")):
            fail("no internals trace")
        if any(a["blocked"] == 0 for a in s["agents"]):
            fail(f"{transport}: the DoS intervals blocked no transmission of some agent")
        if ref is None:
            ref = got
        elif got != ref:
            fail(f"{transport} differs from inproc: {got} vs {ref}")


@case(timeout=1500, cost=65)
def ch4_set():
    """Section 4.6 and its comparisons, full length, in one command; then the
    acceptance checks of chapters/ch4/ch4_results.py."""
    path = out_dir("ch4-set")
    proc, wall = resbed("run", *CH4_SET, "--transport", "inproc", "--out", path, "--quiet", timeout=1200)
    if proc.returncode != 0:
        fail(f"ch4 set exited {proc.returncode}: {proc.stderr}")
    print(f"ch4 set: {len(CH4_SET)} runs in {wall:.1f} s")
    for scenario in CH4_SET:
        name = os.path.basename(scenario)[:-5]
        check_committed(name, summary(os.path.join(path, name)))
    check = subprocess.run(["/usr/bin/python3", "chapters/ch4/ch4_results.py", path, "--check"], capture_output=True, text=True)
    print(check.stdout)
    if check.returncode != 0:
        fail("ch4 acceptance: " + check.stderr)
    if "| no Zeno behaviour" not in check.stdout or check.stdout.count("| no Zeno behaviour") != 3:
        fail("the Zeno check is not reported for the three families")
    as_printed = check.stdout.split("Acceptance checks, as printed")[1].split("Claims")[0]
    if not any(l.startswith("| no Zeno") and l.endswith("| **no** |") for l in as_printed.splitlines()):
        fail("the Zeno check holds for the method as printed, which fires in consecutive steps")
    # The checks can fail: a trigger that fires in consecutive steps in the enforced family.
    def one_step(s):
        s["agents"][1]["min_inter_event_event_mode_s"] = s["step_s"]
    expect_check_fails("chapters/ch4/ch4_results.py", mutated_set(path, "ch4_variant_tuned", edit_summary(one_step)), 1,
                       "no Zeno behaviour")


@case()
def design_on_the_fly():
    """A scenario whose gains file does not exist yet is designed first (its
    design: section), and the run equals one with the committed gains file
    (the design is deterministic and scenarios/gains/ is its output)."""
    work = out_dir("design-on-the-fly")
    os.makedirs(work)
    with open(CH4) as f:
        text = f.read()
    if "gains_file: gains/ch4_power_grid.yaml" not in text:
        fail("ch4_power_grid.yaml no longer names gains/ch4_power_grid.yaml")
    copy = os.path.join(work, "ch4_power_grid.yaml")
    with open(copy, "w") as f:
        f.write(text.replace("gains_file: gains/ch4_power_grid.yaml", "gains_file: not_designed_yet.yaml"))
    runs = {}
    for name, scenario in [("fly", copy), ("committed", CH4)]:
        path = os.path.join(work, name)
        proc, _ = resbed("run", scenario, "--transport", "inproc", "--out", path, "--quiet", "--set", "duration=1")
        if proc.returncode != 0:
            fail(f"{name} run exited {proc.returncode}: {proc.stderr}")
        runs[name] = summary(path)
    if not os.path.exists(os.path.join(work, "fly", "gains.yaml")):
        fail("no gains.yaml in the run directory of the on-the-fly design")
    if os.path.exists(os.path.join(work, "not_designed_yet.yaml")):
        fail("the on-the-fly design wrote into the scenario's folder")
    if runs["fly"]["trace_digest"] != runs["committed"]["trace_digest"]:
        fail(f"on-the-fly design differs from the committed gains: {runs['fly']['trace_digest']} vs "
             f"{runs['committed']['trace_digest']}")
    print("digest", runs["fly"]["trace_digest"])


@case(timeout=1500, cost=25)
def full_length_dds():
    """The full-length chapter-4 tuned variant (30 s, 30001 steps) on cyclone gives the committed
    digests, which full-length inproc runs produced (mp_ch4_set checks those): bit-identity across
    transports for a full-length run, not only for the shortened ones of mp_ch4_transports."""
    path = out_dir("ch4-variant-tuned-cyclone")
    proc, wall = resbed("run", "scenarios/ch4_variant_tuned.yaml", "--transport", "cyclone", "--out", path, "--quiet",
                        timeout=1200)
    if proc.returncode != 0:
        fail(f"cyclone ch4_variant_tuned exited {proc.returncode}: {proc.stderr}")
    s = summary(path)
    check_committed("ch4_variant_tuned", s)
    print(f"ch4_variant_tuned full length on cyclone in {wall:.1f} s: digests {s['trace_digest']}, "
          f"{s['true_state_digest']}, {s['attack_log_digest']} equal the committed ones")
