#!/usr/bin/python3
"""Real-time mode (issue 14, docs/hosts.md): pacing behaviour, not tight timing.

 * A paced run (--realtime=FACTOR) is bit-identical to the unpaced inproc
   run, on inproc and on Cyclone.
 * Its wall time of the lockstep is not less than the paced time
   (steps - 1) h / FACTOR.
 * summary.json records the lateness (p50, p99, max), the deadline misses
   and the longest run of misses for every step but the last.
 * The progress line of a paced run counts the deadline misses as they
   happen (the plant reports them to the coordinator); an unpaced run's
   line has no such count.
 * --overrun fail:1 at a factor no machine can hold (1 us per step) fails
   the run, naming the plant and the policy; a bad --overrun is bad input.
Run inside a private network namespace (tools/netns-run.sh).
"""
import json
import math
import os
import shutil
import subprocess
import sys

BIN = os.environ.get("RESBED_BIN", "build/bin")
TMP = os.environ.get("RESBED_TMP", "/tmp/resbed-test-runs")
FLAGSHIP = "scenarios/grid_luenberger.yaml"
SHORT = ["--set", "duration=1", "--set", "attacks[0].intervals=[[0.3, 0.5]]"]
DIGESTS = ["trace_digest", "true_state_digest", "attack_log_digest"]


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def run(name, *args, quiet=True):
    out = os.path.join(TMP, "realtime_" + name)
    shutil.rmtree(out, ignore_errors=True)
    proc = subprocess.run([os.path.join(BIN, "resbed"), "run", FLAGSHIP, *SHORT, "--out", out,
                           *(["--quiet"] if quiet else []), *args],
                          capture_output=True, text=True, timeout=600)
    summary = None
    if os.path.exists(os.path.join(out, "summary.json")):
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
    return proc, summary


def check_paced(name, summary, factor):
    rt = summary.get("realtime")
    if not rt or not rt.get("recorded"):
        fail(f"{name}: summary.json has no recorded realtime section: {rt}")
    if rt["factor"] != factor:
        fail(f"{name}: summary records factor {rt['factor']}, asked for {factor}")
    steps = summary["steps_completed"]
    if rt["steps_timed"] != steps - 1:
        fail(f"{name}: {rt['steps_timed']} steps timed, expected {steps - 1}")
    for key in ("lateness_p50_s", "lateness_p99_s", "lateness_max_s"):
        if not math.isfinite(rt[key]):
            fail(f"{name}: {key} = {rt[key]}")
    if not rt["lateness_p50_s"] <= rt["lateness_p99_s"] <= rt["lateness_max_s"]:
        fail(f"{name}: lateness percentiles out of order: {rt}")
    if not 0 <= rt["longest_miss_run"] <= rt["deadline_misses"] <= steps - 1:
        fail(f"{name}: misses {rt['deadline_misses']}, longest run {rt['longest_miss_run']}")
    paced = (steps - 1) * summary["step_s"] / factor if "step_s" in summary else (steps - 1) * 0.001 / factor
    lockstep_wall = summary["wall_per_step_s"] * steps
    if lockstep_wall < paced * 0.999:
        fail(f"{name}: the lockstep took {lockstep_wall:.3f} s, less than the paced {paced:.3f} s")
    print(f"{name}: {lockstep_wall:.3f} s for a paced {paced:.3f} s; misses {rt['deadline_misses']}, "
          f"p99 lateness {rt['lateness_p99_s'] * 1e6:.0f} us")


def main():
    proc, reference = run("unpaced", "--transport", "inproc")
    if proc.returncode != 0:
        fail(f"unpaced inproc run: exit {proc.returncode}\n{proc.stderr}")
    if "realtime" in reference:
        fail("an unpaced run records a realtime section")
    for transport, factor in (("inproc", 1.0), ("cyclone", 1.5)):  # 1.5: a fractional factor is kept exactly
        name = f"{transport}_x{factor:g}"
        proc, summary = run(name, "--transport", transport, f"--realtime={factor:g}")
        if proc.returncode != 0:
            fail(f"{name}: exit {proc.returncode}\n{proc.stderr}")
        for key in DIGESTS:
            if summary[key] != reference[key]:
                fail(f"{name}: {key} {summary[key]} differs from the unpaced {reference[key]}")
        check_paced(name, summary, factor)
        if "real time at" not in proc.stderr:
            fail(f"{name}: no real-time line in the launcher's output:\n{proc.stderr}")

    # Progress lines (one per 10 % when stderr is not a terminal) of a run
    # no machine can pace (1 us per step): the misses grow, never shrink,
    # and never exceed what summary.json records.
    proc, summary = run("progress_misses", "--transport", "inproc", "--realtime=1000", quiet=False)
    if proc.returncode != 0:
        fail(f"--realtime=1000 (continue): exit {proc.returncode}\n{proc.stderr}")
    import re
    counts = [int(m) for m in re.findall(r"RTF [0-9.]+x  ([0-9]+) deadline misses", proc.stderr)]
    if len(counts) < 5 or counts != sorted(counts) or counts[-1] == 0:
        fail(f"progress lines do not count growing deadline misses: {counts}\n{proc.stderr}")
    if counts[-1] > summary["realtime"]["deadline_misses"]:
        fail(f"the progress line shows {counts[-1]} misses, summary.json {summary['realtime']['deadline_misses']}")
    proc, _ = run("progress_unpaced", "--transport", "inproc", quiet=False)
    if proc.returncode != 0 or "RTF" not in proc.stderr or "deadline misses" in proc.stderr:
        fail(f"an unpaced run's progress lines: exit {proc.returncode}\n{proc.stderr}")
    print(f"progress lines of a paced run: deadline misses {counts}")

    proc, summary = run("impossible", "--transport", "cyclone", "--realtime=1000", "--overrun", "fail:1")
    if proc.returncode != 1:
        fail(f"--realtime=1000 --overrun fail:1 exited {proc.returncode}, expected 1\n{proc.stderr}")
    if "plant" not in proc.stderr or "not held" not in proc.stderr or "fail:1" not in proc.stderr:
        fail(f"the failed real-time run does not name the plant and the policy:\n{proc.stderr}")
    proc, _ = run("bad_factor", "--transport", "inproc", "--realtime=-1")
    if proc.returncode != 2 or "'-1'" not in proc.stderr:
        fail(f"--realtime=-1: exit {proc.returncode}, expected 2 naming '-1'\n{proc.stderr}")
    proc, _ = run("bad_policy", "--transport", "inproc", "--realtime", "--overrun", "stop")
    if proc.returncode != 2 or "'stop'" not in proc.stderr:
        fail(f"--overrun stop: exit {proc.returncode}, expected 2 naming 'stop'\n{proc.stderr}")
    # Bad network flags are bad input too (docs/hosts.md), named, nothing started.
    for flags, named in ((["--interface", "resbed-none0"], "no such interface 'resbed-none0'"),
                         (["--peer", "host-b"], "--peer 'host-b' is not an IPv4 address"),
                         (["--multicast", "sometimes"], "sometimes")):
        proc, summary = run("bad_network", "--transport", "cyclone", *flags)
        if proc.returncode != 2 or named not in proc.stderr or summary is not None:
            fail(f"{flags}: exit {proc.returncode}, expected 2 naming {named!r} with no summary\n{proc.stderr}")
    print("realtime: paced runs equal the unpaced digests; misses recorded; fail policy enforced")


if __name__ == "__main__":
    main()
