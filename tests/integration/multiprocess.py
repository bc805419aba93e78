#!/usr/bin/python3
"""Multi-process tests of resbed: every case spawns the real binaries.

Run one case: multiprocess.py CASE (ctest runs each inside its own network
namespace through tools/netns-run.sh). Environment: RESBED_BIN (build/bin),
RESBED_TMP (scratch directory for run outputs).
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import time

BIN = os.environ.get("RESBED_BIN", "build/bin")
TMP = os.environ.get("RESBED_TMP", "/tmp/resbed-test-runs")
FLAGSHIP = "scenarios/grid_luenberger.yaml"
# A shortened flagship whose DoS window lies inside the run.
SHORT = ["--set", "duration=3", "--set", "attacks[0].intervals=[[1.0, 1.5]]"]


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def out_dir(name):
    path = os.path.join(TMP, name)
    shutil.rmtree(path, ignore_errors=True)
    return path


def resbed(*args, timeout=600):
    cmd = [os.path.join(BIN, "resbed"), *args]
    started = time.monotonic()
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    return proc, time.monotonic() - started


def leftover_processes(marker):
    """Pids of resbed processes whose command line mentions `marker`."""
    pids = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit() or int(pid) == os.getpid():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                cmdline = f.read().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        if "resbed-" in cmdline and marker in cmdline:
            pids.append((pid, cmdline))
    return pids


def summary(path):
    with open(os.path.join(path, "summary.json")) as f:
        return json.load(f)


def run_ok(transport, name, extra=()):
    path = out_dir(name)
    proc, wall = resbed("run", FLAGSHIP, "--transport", transport, "--out", path, "--quiet", *SHORT, *extra)
    if proc.returncode != 0:
        fail(f"{transport} run exited {proc.returncode}: {proc.stderr}")
    s = summary(path)
    if not s["success"] or s["steps_completed"] != s["steps_planned"]:
        fail(f"{transport} run incomplete: {s}")
    print(f"{transport}: {s['steps_completed']} steps in {wall:.1f} s, digest {s['trace_digest']}, "
          f"mse_tail {s['metrics']['mse_tail']}")
    return s


def case_transports_identical():
    digests = {}
    for transport in ["inproc", "cyclone", "fastdds", "mixed"]:
        s = run_ok(transport, "transports-" + transport)
        digests[transport] = (s["trace_digest"], s["true_state_digest"], s["attack_log_digest"])
        link = [l for l in s["links"] if l["kind"] == "estimate" and l["from"] == "agent-1" and l["to"] == "agent-2"]
        if len(link) != 1:
            fail(f"{transport}: no estimate link agent-1 -> agent-2 in summary: {s['links']}")
        # [1.0, 1.5) at 1 ms: 500 steps dropped on 1->2, and the acks back.
        if link[0]["dropped"] != 500 or link[0]["acks_dropped"] == 0:
            fail(f"{transport}: DoS window not applied as declared: {link[0]}")
        others = [l for l in s["links"] if l is not link[0]]
        if any(l["dropped"] for l in others):
            fail(f"{transport}: drops on links outside the attack: {others}")
    if len(set(digests.values())) != 1:
        fail(f"traces differ between transports: {digests}")
    print("identical digests on all transports:", digests["inproc"])


def case_repeat_identical():
    a = run_ok("cyclone", "repeat-a")
    b = run_ok("cyclone", "repeat-b")
    if a["trace_digest"] != b["trace_digest"] or a["true_state_digest"] != b["true_state_digest"]:
        fail(f"repeated runs differ: {a['trace_digest']} vs {b['trace_digest']}")
    c = run_ok("cyclone", "repeat-seed", ["--set", "seed=2"])
    if c["true_state_digest"] == a["true_state_digest"]:
        fail("a different seed gave the same plant noise")


def case_flagship_converges():
    """The full flagship (30 s, 1 ms) in process: the estimates converge despite the DoS."""
    path = out_dir("flagship")
    proc, wall = resbed("run", FLAGSHIP, "--transport", "inproc", "--out", path, "--quiet")
    if proc.returncode != 0:
        fail(f"flagship exited {proc.returncode}: {proc.stderr}")
    s = summary(path)
    mse = s["metrics"]
    if not (mse["mse_tail"] < 1e-3 and mse["mse_mean"] > 100 * mse["mse_tail"]):
        fail(f"estimates do not converge: {mse}")
    dos = [l for l in s["links"] if l["dropped"]]
    if len(dos) != 1 or (dos[0]["from"], dos[0]["to"], dos[0]["dropped"]) != ("agent-1", "agent-2", 5000):
        fail(f"the DoS window [10, 15) s on 1->2 did not drop exactly 5000 estimates: {dos}")
    for agent in s["agents"]:
        if agent["transmissions"] != s["steps_planned"] or abs(agent["min_inter_event_s"] - 0.001) > 1e-15:
            fail(f"periodic estimator (1.3) should send every step: {agent}")
    print(f"flagship: mse_tail {mse['mse_tail']:.3g} (mse_mean {mse['mse_mean']:.3g}) in {wall:.1f} s")


def case_by_hand():
    """Processes started by hand (as on several hosts) with the command lines
    `resbed run --no-spawn` prints give the same traces as a spawned run."""
    spawned = run_ok("cyclone", "by-hand-reference")
    path = out_dir("by-hand")
    cmd = [os.path.join(BIN, "resbed"), "run", FLAGSHIP, "--transport", "cyclone", "--out", path, "--quiet",
           "--no-spawn", "--domain", "9", *SHORT]
    launcher = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    children = []
    for line in launcher.stderr:
        if line.startswith("resbed: start "):
            command = line.split(": ", 2)[2].split()
            children.append(subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        if len(children) == 6:  # plant, attacker, 4 agents
            break
    rest = launcher.stderr.read()
    launcher.wait(timeout=120)
    codes = [c.wait(timeout=30) for c in children]
    if launcher.returncode != 0 or any(codes):
        fail(f"by-hand run failed: launcher {launcher.returncode}, children {codes}: {rest}")
    s = summary(path)
    if s["trace_digest"] != spawned["trace_digest"]:
        fail(f"by-hand run differs from the spawned run: {s['trace_digest']} vs {spawned['trace_digest']}")
    print(f"{len(children)} processes started by hand; digest {s['trace_digest']} equals the spawned run")


def start_long_run(name, transport="cyclone", extra=()):
    path = out_dir(name)
    cmd = [os.path.join(BIN, "resbed"), "run", FLAGSHIP, "--transport", transport, "--out", path, "--quiet",
           "--set", "duration=600", "--set", "lockstep.step_timeout=3", *extra]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # Wait until the run is really stepping (the true-state trace grows).
    trace = os.path.join(path, "traces", "true_state.csv")
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        if os.path.exists(trace) and os.path.getsize(trace) > 20000:
            return proc, path
        if proc.poll() is not None:
            fail(f"run ended early: {proc.communicate()}")
        time.sleep(0.1)
    proc.kill()
    fail("run did not start stepping within 60 s")


def expect_failure(proc, path, within, must_name):
    started = time.monotonic()
    try:
        _, stderr = proc.communicate(timeout=within + 10)
    except subprocess.TimeoutExpired:
        proc.kill()
        fail(f"launcher did not exit within {within + 10} s")
    took = time.monotonic() - started
    if proc.returncode != 1:
        fail(f"expected exit 1, got {proc.returncode}: {stderr}")
    if took > within:
        fail(f"launcher took {took:.1f} s to exit (limit {within} s)")
    if must_name not in stderr:
        fail(f"error does not name {must_name}: {stderr}")
    time.sleep(0.5)
    left = leftover_processes(path)
    if left:
        for pid, _ in left:
            os.kill(int(pid), signal.SIGKILL)
        fail(f"processes outlived the launcher: {left}")
    s = summary(path)
    if s["success"] or s["steps_completed"] == 0:
        fail(f"summary does not record the failure: {s}")
    with open(os.path.join(path, "traces", "true_state.csv")) as f:
        rows = sum(1 for _ in f) - 1
    if rows < 1:
        fail("true-state trace lost")
    print(f"exit 1 after {took:.1f} s naming {must_name}; {s['steps_completed']} steps completed, "
          f"{rows} true-state rows kept; message: {stderr.strip().splitlines()[0]}")


def case_kill_agent():
    proc, path = start_long_run("kill-agent")
    victims = [pid for pid, cmd in leftover_processes(path) if "resbed-agent" in cmd and "--id 2" in cmd]
    if len(victims) != 1:
        fail(f"cannot find agent 2: {leftover_processes(path)}")
    os.kill(int(victims[0]), signal.SIGKILL)
    expect_failure(proc, path, within=10, must_name="agent-2")


def case_hang_agent():
    proc, path = start_long_run("hang-agent")
    victims = [pid for pid, cmd in leftover_processes(path) if "resbed-agent" in cmd and "--id 3" in cmd]
    if len(victims) != 1:
        fail(f"cannot find agent 3: {leftover_processes(path)}")
    os.kill(int(victims[0]), signal.SIGSTOP)  # alive but silent
    expect_failure(proc, path, within=20, must_name="agent-3")


def case_interrupt():
    proc, path = start_long_run("interrupt", transport="fastdds")
    proc.send_signal(signal.SIGINT)
    expect_failure(proc, path, within=10, must_name="interrupted")


def case_bad_scenario():
    fixtures = "tests/fixtures/bad"
    bad = sorted(os.listdir(fixtures))
    if not bad:
        fail("no bad fixtures")
    path = out_dir("bad-scenario")
    for name in bad:
        proc, _ = resbed("run", os.path.join(fixtures, name), "--out", path, "--quiet", timeout=30)
        if proc.returncode != 2:
            fail(f"{name}: expected exit 2, got {proc.returncode}: {proc.stderr}")
        if name not in proc.stderr or ":" not in proc.stderr:
            fail(f"{name}: error does not name the file: {proc.stderr}")
        if os.path.exists(path):
            fail(f"{name}: the launcher created {path} for a bad scenario")
        if leftover_processes(path):
            fail(f"{name}: a process was spawned")
    proc, _ = resbed("run", FLAGSHIP, "--out", path, "--quiet", "--set", "duration=-1", timeout=30)
    if proc.returncode != 2 or "duration" not in proc.stderr:
        fail(f"bad override not rejected: {proc.returncode} {proc.stderr}")
    print(f"{len(bad)} bad fixtures and a bad override rejected with exit 2, nothing started")


if __name__ == "__main__":
    cases = {name[5:]: fn for name, fn in globals().items() if name.startswith("case_")}
    if len(sys.argv) != 2 or sys.argv[1] not in cases:
        print("usage: multiprocess.py " + "|".join(sorted(cases)))
        sys.exit(2)
    cases[sys.argv[1]]()
    print("PASS")
