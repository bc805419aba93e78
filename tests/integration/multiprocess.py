#!/usr/bin/python3
"""Multi-process tests of resbed: every case spawns the real binaries.

Run one case: multiprocess.py CASE (ctest runs each inside its own network
namespace through tools/netns-run.sh). Environment: RESBED_BIN (build/bin),
RESBED_TMP (scratch directory for run outputs).
"""
import json
import math
import os
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from fuzz_scenario import FINE, SANITIZER_RE, classify, is_sanitized, run_limited  # noqa: E402

BIN = os.environ.get("RESBED_BIN", "build/bin")
TMP = os.environ.get("RESBED_TMP", "/tmp/resbed-test-runs")
FLAGSHIP = "scenarios/grid_luenberger.yaml"
CH4 = "scenarios/ch4_power_grid.yaml"
# Section 4.6 and every comparison (docs/results.md): the thesis as printed,
# its ablations, the labelled variants with theirs, and the oracle diagnostic.
CH4_SET = ["scenarios/" + name + ".yaml" for name in [
    "ch4_power_grid", "ch4_no_disturbance_rejection", "ch4_no_attack_compensation", "ch4_periodic",
    "ch4_variant_compensation_sign", "ch4_variant_no_disturbance_rejection", "ch4_variant_periodic",
    "ch4_variant_tuned", "ch4_variant_tuned_no_disturbance_rejection", "ch4_variant_tuned_periodic",
    "ch4_diagnostic_oracle"]]
# A shortened chapter-4 run: the DoS intervals H_j up to 4 s, the deception from 2 s.
CH4_SHORT = ["--set", "duration=4", "--set", "attacks[1].from=2"]
# A shortened flagship whose DoS window lies inside the run.
SHORT = ["--set", "duration=3", "--set", "attacks[0].intervals=[[1.0, 1.5]]"]


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


# The digests every committed scenario gave when this file was last written
# (tools/scenario_digests.py --out): a full-length run that gives others has
# changed the results. A change that means to change them rewrites the file
# and says so in its commit.
COMMITTED_DIGESTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "committed_digests.json")


def check_committed(name, s):
    """The full-length run of committed scenario `name` gives its committed digests."""
    with open(COMMITTED_DIGESTS) as f:
        want = json.load(f).get(name)
    if want is None:
        fail(f"{name} has no entry in {COMMITTED_DIGESTS}")
    got = {k: s[k] for k in want}
    if got != want:
        fail(f"{name}: digests {got} differ from the committed {want}")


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


def check_flagship(transport, s):
    """The flagship's own promises: convergence despite the DoS window, the
    window applied exactly, and (1.3) sending every step."""
    mse = s["metrics"]
    if not (mse["mse_tail"] < 1e-3 and mse["mse_mean"] > 100 * mse["mse_tail"]):
        fail(f"{transport}: estimates do not converge: {mse}")
    dos = [l for l in s["links"] if l["dropped"] or l["acks_dropped"]]
    if len(dos) != 1 or (dos[0]["from"], dos[0]["to"], dos[0]["kind"], dos[0]["dropped"]) != (
            "agent-1", "agent-2", "estimate", 5000):
        fail(f"{transport}: the DoS window [10, 15) s on 1->2 did not drop exactly 5000 estimates: {dos}")
    for agent in s["agents"]:
        if agent["transmissions"] != s["steps_planned"] or abs(agent["min_inter_event_s"] - 0.001) > 1e-15:
            fail(f"{transport}: periodic estimator (1.3) should send every step: {agent}")


def case_flagship_transports():
    """The flagship as shipped (30 s at 1 ms) on every transport: it converges
    despite the DoS, and all four give bit-identical traces."""
    digests = {}
    for transport in ["inproc", "cyclone", "fastdds", "mixed"]:
        path = out_dir("flagship-" + transport)
        proc, wall = resbed("run", FLAGSHIP, "--transport", transport, "--out", path, "--quiet", timeout=900)
        if proc.returncode != 0:
            fail(f"{transport}: flagship exited {proc.returncode}: {proc.stderr}")
        s = summary(path)
        if not s["success"] or s["steps_completed"] != s["steps_planned"]:
            fail(f"{transport}: flagship incomplete: {s}")
        check_flagship(transport, s)
        check_committed("grid_luenberger", s)
        digests[transport] = (s["trace_digest"], s["true_state_digest"], s["attack_log_digest"])
        print(f"{transport}: {s['steps_completed']} steps in {wall:.1f} s, mse_tail {s['metrics']['mse_tail']:.3g}, "
              f"digest {s['trace_digest']}")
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


def start_long_run(name, transport="cyclone", extra=(), env=None, step_timeout=10):
    """A 600 s flagship run, returned once it is stepping. The step timeout
    is generous (a loaded machine must not fail a run), except where a test
    waits for it."""
    path = out_dir(name)
    cmd = [os.path.join(BIN, "resbed"), "run", FLAGSHIP, "--transport", transport, "--out", path, "--quiet",
           "--set", "duration=600", "--set", f"lockstep.step_timeout={step_timeout}", *extra]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    # Wait until the run is really stepping (the true-state trace grows).
    trace = os.path.join(path, "traces", "true_state.csv")
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        if os.path.exists(trace) and os.path.getsize(trace) > 20000:
            # Five progress intervals (100 ms each): the coordinator has
            # heard every process report completed steps, so a process
            # killed now leaves a known number of them (steps_completed > 0).
            time.sleep(0.5)
            return proc, path
        if proc.poll() is not None:
            fail(f"run ended early: {proc.communicate()}")
        time.sleep(0.1)
    proc.kill()
    fail("run did not start stepping within 60 s")


def trace_steps(path):
    """{trace file: (last step, ends with a newline)} of a run directory."""
    steps = {}
    traces = os.path.join(path, "traces")
    for name in sorted(os.listdir(traces)):
        if not name.endswith(".csv"):
            continue
        with open(os.path.join(traces, name), "rb") as f:
            data = f.read()
        rows = data.split(b"\n")
        whole = data.endswith(b"\n")
        body = [r for r in rows[1:] if r]
        steps[name] = (int(body[-1].split(b",")[0]) if body else -1, whole)
    return steps


def check_trace_steps(path, completed, exact=("true_state.csv", "estimate_agent_"), require=True):
    """Every trace ends with a whole row of a completed step (no row of the
    unfinished one, no row cut short); the plant's and the agents' traces
    (recorded every step) end exactly at the last completed step."""
    steps = trace_steps(path)
    if not steps and require:
        fail("no traces")
    for name, (last, whole) in steps.items():
        if not whole:
            fail(f"{name} ends with a row cut short")
        if last >= completed:
            fail(f"{name} holds a row of step {last}, but only {completed} steps completed")
        if any(name.startswith(e) for e in exact) and last != completed - 1:
            fail(f"{name} ends at step {last}, expected the last completed step {completed - 1}")
    return steps


def expect_failure(proc, path, within, must_name, every_step=False):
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
    if s["success"] or s["steps_completed"] == 0 or must_name not in s.get("failure", ""):
        fail(f"summary does not record the failure: {s}")
    with open(os.path.join(path, "traces", "true_state.csv")) as f:
        rows = sum(1 for _ in f) - 1
    if rows < 1:
        fail("true-state trace lost")
    if every_step:
        check_trace_steps(path, s["steps_completed"])
    print(f"exit 1 after {took:.1f} s naming {must_name}; {s['steps_completed']} steps completed, "
          f"{rows} true-state rows kept; message: {stderr.strip().splitlines()[0]}")
    return s, stderr


def case_kill_agent():
    proc, path = start_long_run("kill-agent", extra=EVERY_STEP)
    os.kill(find_process(path, "resbed-agent", "--id 2"), signal.SIGKILL)
    expect_failure(proc, path, within=10, must_name="agent-2", every_step=True)


def case_interrupt():
    proc, path = start_long_run("interrupt", transport="fastdds", extra=EVERY_STEP)
    proc.send_signal(signal.SIGINT)
    expect_failure(proc, path, within=10, must_name="interrupted by SIGINT", every_step=True)


# ---------------------------------------------------------------- fault tests (issue 15, docs/failure-modes.md)

EVERY_STEP = ["--set", "recording.every=1"]


def find_process(path, binary, marker=""):
    """The pid of the run's process `binary` (resbed-plant, ...) whose command line holds `marker`."""
    found = [pid for pid, cmd in leftover_processes(path) if binary in cmd and marker in cmd]
    if len(found) != 1:
        fail(f"cannot find {binary} {marker}: {leftover_processes(path)}")
    return int(found[0])


def case_kill_plant():
    """The plant killed while stepping: exit 1 naming it and its signal, the
    traces whole up to the last completed step, nothing left running."""
    proc, path = start_long_run("kill-plant", extra=EVERY_STEP)
    os.kill(find_process(path, "resbed-plant"), signal.SIGKILL)
    expect_failure(proc, path, within=10, must_name="plant (pid", every_step=True)
    s = summary(path)
    if "killed by SIGKILL" not in s["failure"]:
        fail(f"the failure does not name the signal: {s['failure']}")


def case_kill_attacker():
    proc, path = start_long_run("kill-attacker", transport="fastdds", extra=EVERY_STEP)
    os.kill(find_process(path, "resbed-attacker"), signal.SIGKILL)
    expect_failure(proc, path, within=10, must_name="attacker (pid", every_step=True)
    s = summary(path)
    if "killed by SIGKILL" not in s["failure"]:
        fail(f"the failure does not name the signal: {s['failure']}")


def case_stop_agent():
    """A SIGSTOPped agent: the step times out (lockstep.step_timeout = 3 s)
    naming the agent, and the stopped process goes too."""
    proc, path = start_long_run("stop-agent", extra=EVERY_STEP, step_timeout=3)
    os.kill(find_process(path, "resbed-agent", "--id 3"), signal.SIGSTOP)
    s, _ = expect_failure(proc, path, within=15, must_name="agent-3", every_step=True)
    if "no acknowledgement from agent-3" not in s["failure"]:
        fail(f"the failure does not name the silent agent: {s['failure']}")


def tmpfs_in_own_mount_namespace(case, name, size):
    """Runs `case` again in a private mount namespace (inside the test's
    network namespace), where a tmpfs of `size` is mounted on out_dir(name);
    returns its path there. The caller unmounts it."""
    if os.environ.get("RESBED_IN_MOUNT_NS") != "1":
        env = dict(os.environ, RESBED_IN_MOUNT_NS="1")
        sys.exit(subprocess.call(["unshare", "--mount", "--propagation", "private", sys.executable,
                                  os.path.abspath(__file__), case], env=env))
    mount = out_dir(name)
    os.makedirs(mount)
    subprocess.check_call(["mount", "-t", "tmpfs", "-o", "size=" + size, "tmpfs", mount])
    return mount


def case_full_disk():
    """A run whose output folder fills up (an 8 MiB tmpfs mounted in this
    test's own mount namespace, inside its network namespace)."""
    # 8 MiB: the run fills it in about a second, several progress intervals
    # (100 ms), so the coordinator has heard completed steps from every
    # process before the disk is full (1 MiB filled in 0.16 s on a fast
    # machine, before the first report: steps_completed 0).
    mount = tmpfs_in_own_mount_namespace("full_disk", "full-disk", "8m")
    try:
        path = os.path.join(mount, "run")
        started = time.monotonic()
        proc, _ = resbed("run", FLAGSHIP, "--transport", "cyclone", "--out", path, "--quiet", "--set", "duration=600",
                         *EVERY_STEP, timeout=120)
        took = time.monotonic() - started
        if proc.returncode != 1:
            fail(f"expected exit 1 on a full disk, got {proc.returncode}: {proc.stderr}")
        if "done" in proc.stderr or "digest" in proc.stderr:
            fail(f"a full disk reported success: {proc.stderr}")
        if "write failed: No space left on device" not in proc.stderr or ".csv" not in proc.stderr:
            fail(f"the message does not name the trace and the OS error: {proc.stderr}")
        time.sleep(0.5)
        if leftover_processes(path):
            fail(f"processes outlived the launcher: {leftover_processes(path)}")
        # The space reserved at the start holds the summary (written atomically: no .tmp left).
        s = summary(path)
        if s["success"] or "No space left on device" not in s["failure"] or s["steps_completed"] == 0:
            fail(f"summary does not record the failure: {s}")
        if os.path.exists(os.path.join(path, "summary.json.tmp")):
            fail("summary.json.tmp left behind")
        check_trace_steps(path, s["steps_completed"])
        print(f"full disk: exit 1 after {took:.1f} s, {s['steps_completed']} steps kept whole; "
              f"message: {proc.stderr.strip().splitlines()[0]}")
    finally:
        subprocess.call(["umount", "-l", mount])


def lock_file(lock_dir, domain):
    netns = os.readlink("/proc/self/ns/net").split("[")[1].rstrip("]")
    return os.path.join(lock_dir, "resbed", f"domain-{domain}.net-{netns}.lock")


def case_concurrent_runs():
    """Two runs on one machine never share a DDS domain: a --domain that is
    taken is rejected before anything starts (naming the run that holds it);
    without --domain a run takes a free id; with none free it says so."""
    import fcntl
    lock_dir = out_dir("concurrent-locks")
    os.makedirs(lock_dir)
    env = dict(os.environ, XDG_RUNTIME_DIR=lock_dir)
    first, first_path = start_long_run("concurrent-a", extra=["--domain", "41", *EVERY_STEP], env=env)
    second_path = out_dir("concurrent-b")
    proc = subprocess.run([os.path.join(BIN, "resbed"), "run", FLAGSHIP, "--out", second_path, "--quiet",
                           "--domain", "41", *SHORT], capture_output=True, text=True, env=env, timeout=60)
    if proc.returncode != 2 or f"domain 41 is in use by another resbed run (pid {first.pid})" not in proc.stderr:
        fail(f"a taken --domain was not rejected naming its run: {proc.returncode} {proc.stderr}")
    if os.path.exists(second_path) or leftover_processes(second_path):
        fail("the rejected run started something")
    # Hold every id but 77: a run without --domain must take 77, beside the first run.
    held = []
    for domain in range(1, 233):
        if domain in (41, 77):
            continue
        f = open(lock_file(lock_dir, domain), "a+")
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        held.append(f)
    third_path = out_dir("concurrent-c")
    proc = subprocess.run([os.path.join(BIN, "resbed"), "run", FLAGSHIP, "--out", third_path, "--quiet", *SHORT],
                          capture_output=True, text=True, env=env, timeout=300)
    if proc.returncode != 0 or summary(third_path)["domain_id"] != 77:
        fail(f"the run without --domain did not take the free id 77: {proc.returncode} {proc.stderr}")
    # No id free at all: said so, nothing started.
    f = open(lock_file(lock_dir, 77), "a+")
    fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    held.append(f)
    fourth_path = out_dir("concurrent-d")
    proc = subprocess.run([os.path.join(BIN, "resbed"), "run", FLAGSHIP, "--out", fourth_path, "--quiet", *SHORT],
                          capture_output=True, text=True, env=env, timeout=60)
    if proc.returncode != 1 or "no free DDS domain" not in proc.stderr or os.path.exists(fourth_path):
        fail(f"a run without a free domain: {proc.returncode} {proc.stderr}")
    for f in held:
        f.close()
    # The first run went on undisturbed until it is stopped.
    first.send_signal(signal.SIGINT)
    s, _ = expect_failure(first, first_path, within=10, must_name="interrupted by SIGINT", every_step=True)
    if s["domain_id"] != 41:
        fail(f"the first run did not keep domain 41: {s['domain_id']}")
    print("taken domain rejected naming pid", first.pid, "; free id 77 taken; no free id reported")


STARTUP_LIMIT_S = 30  # far below the discovery timeout of 120 s these runs are given


def case_startup_failure():
    """Failures before the first step end the run at once, not after the
    discovery timeout: an agent killed during discovery, SIGINT while a
    stopped agent holds discovery up, every agent exiting at start-up, and
    SIGINT while designing."""
    for name, action in [("startup-kill", "kill"), ("startup-interrupt", "interrupt")]:
        path = out_dir(name)
        cmd = [os.path.join(BIN, "resbed"), "run", FLAGSHIP, "--transport", "cyclone", "--out", path, "--quiet",
               "--set", "lockstep.discovery_timeout=120", *SHORT]
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        victim = None
        deadline = time.monotonic() + 30
        while victim is None and time.monotonic() < deadline:
            found = [pid for pid, c in leftover_processes(path) if "resbed-agent" in c and "--id 1" in c]
            if found:
                victim = int(found[0])
            time.sleep(0.005)
        if victim is None:
            proc.kill()
            fail(f"{name}: agent 1 never started")
        os.kill(victim, signal.SIGKILL if action == "kill" else signal.SIGSTOP)
        started = time.monotonic()
        if action == "interrupt":
            time.sleep(0.3)
            proc.send_signal(signal.SIGINT)
        _, stderr = proc.communicate(timeout=60)
        took = time.monotonic() - started
        must = "agent-1 (pid" if action == "kill" else "interrupted by SIGINT"
        # The discovery timeout is 120 s: waiting for it is the failure. 30 s
        # leaves room for a loaded machine (start-up of six DDS processes).
        if proc.returncode != 1 or must not in stderr or took > STARTUP_LIMIT_S:
            fail(f"{name}: exit {proc.returncode} after {took:.1f} s: {stderr}")
        time.sleep(0.5)
        if leftover_processes(path):
            fail(f"{name}: processes outlived the launcher: {leftover_processes(path)}")
        s = summary(path)
        if s["success"] or must not in s["failure"]:
            fail(f"{name}: summary does not record the failure: {s}")
        check_trace_steps(path, s["steps_completed"], exact=(), require=False)
        print(f"{name}: exit 1 after {took:.1f} s; {stderr.strip().splitlines()[0]}")
    # Every agent exits at once (chapter 3 without its designed gains): the
    # first one's message, at once.
    work = out_dir("startup-no-gains")
    os.makedirs(work)
    copy = os.path.join(work, "ch3_no_gains.yaml")
    with open("scenarios/ch3_fdi.yaml") as f:
        lines = [l for l in f if not l.startswith("gains_file:")]
    with open(copy, "w") as f:
        f.writelines(lines)
    path = os.path.join(work, "run")
    proc, took = resbed("run", copy, "--transport", "cyclone", "--out", path, "--quiet",
                        "--set", "lockstep.discovery_timeout=120", timeout=120)
    if proc.returncode != 1 or "no designed gains/threshold" not in proc.stderr or took > STARTUP_LIMIT_S:
        fail(f"agents failing at start-up: exit {proc.returncode} after {took:.1f} s: {proc.stderr}")
    time.sleep(0.5)
    if leftover_processes(path):
        fail(f"processes outlived the launcher: {leftover_processes(path)}")
    print(f"agents without gains: exit 1 after {took:.1f} s; {proc.stderr.strip().splitlines()[0]}")
    # SIGINT while designing (before any process exists): the program ends
    # at once, writes no gains file, and leaves no temporary file. The
    # chapter 4 design takes well under a second on a fast machine, so the
    # process is frozen (SIGSTOP) as soon as its main() has begun, the
    # SIGINT is queued while it cannot run, and SIGCONT lets it go on: the
    # signal then always arrives before the design is done.
    work = out_dir("startup-design-interrupt")
    os.makedirs(work)
    gains = os.path.join(work, "gains.yaml")
    proc = subprocess.Popen([os.path.join(BIN, "resbed"), "design", "scenarios/ch4_power_grid.yaml", "--out", gains],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # main() has begun once SIGINT is blocked (SigBlk of /proc/PID/status);
    # before that the signal's default action applies to any program.
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and proc.poll() is None:
        with open(f"/proc/{proc.pid}/status") as f:
            blocked = [int(l.split()[1], 16) for l in f if l.startswith("SigBlk:")]
        if blocked and blocked[0] & (1 << (signal.SIGINT - 1)):
            proc.send_signal(signal.SIGSTOP)
            break
        time.sleep(0.001)
    if proc.poll() is not None:
        fail(f"the design ended before the signal: {proc.returncode} {proc.stderr.read()}")
    proc.send_signal(signal.SIGINT)
    started = time.monotonic()
    proc.send_signal(signal.SIGCONT)
    _, stderr = proc.communicate(timeout=60)
    took = time.monotonic() - started
    if proc.returncode != 1 or "resbed: interrupted by SIGINT" not in stderr or took > 5:
        fail(f"SIGINT while designing: exit {proc.returncode} after {took:.1f} s: {stderr}")
    if os.listdir(work):
        fail(f"SIGINT while designing left files: {os.listdir(work)}")
    print(f"SIGINT while designing: exit 1 after {took:.2f} s; {stderr.strip()}")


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


def check_sanitizer_pass():
    """In the sanitizer pass (RESBED_SANITIZED=1, set by the test preset
    asan): the four programs carry AddressSanitizer, and the canary's
    deliberate defects are reported and fail (so a clean pass means
    something). Returns whether it checked."""
    if os.environ.get("RESBED_SANITIZED") != "1":
        return False
    for program in ["resbed", "resbed-plant", "resbed-agent", "resbed-attacker"]:
        if not is_sanitized(os.path.join(BIN, program)):
            fail(f"{program} in {BIN} is not built with AddressSanitizer")
    canary = os.path.join(BIN, "sanitizer_canary")
    for option, report in [("--heap-overflow", "ERROR: AddressSanitizer: heap-buffer-overflow"),
                           ("--signed-overflow", "runtime error: signed integer overflow")]:
        proc = subprocess.run([canary, option], capture_output=True, text=True, timeout=60)
        if proc.returncode == 0 or report not in proc.stderr:
            fail(f"sanitizer_canary {option}: exit {proc.returncode} without '{report}': {proc.stderr[-2000:]}")
    proc = subprocess.run([canary, "--clean"], capture_output=True, text=True, timeout=60)
    if proc.returncode != 0 or SANITIZER_RE.search(proc.stderr.encode()):
        fail(f"sanitizer_canary --clean: exit {proc.returncode}: {proc.stderr[-2000:]}")
    # The fuzz harness (tools/fuzz_scenario.py, tests/fuzz_corpus.py) runs a
    # sanitized program under its RSS cap instead of RLIMIT_AS and calls a
    # report a finding.
    with tempfile.TemporaryDirectory() as cwd:
        for option, expected in [("--heap-overflow", "sanitizer"), ("--clean", FINE)]:
            verdict, detail = classify(run_limited([canary, option], cwd, 60, 1024), 1024)
            if verdict != expected:
                fail(f"fuzz harness on sanitizer_canary {option}: {verdict} ({detail}), expected {expected}")
    print("sanitized programs; the canary's heap overflow and signed overflow are reported and fail, "
          "also through the fuzz harness")
    return True


def case_asan_smoke():
    """The short multi-process run of the sanitizer build (tools/run-tests.sh):
    the flagship for 1 s on both vendors at once (mixed) and in-process, equal
    digests, and no sanitizer report in any log or on stderr. In the
    sanitizer pass also check_sanitizer_pass()."""
    if not check_sanitizer_pass():
        print("default build (RESBED_SANITIZED unset): the runs only")
    digests = {}
    for transport in ["mixed", "inproc"]:
        path = out_dir("asan-smoke-" + transport)
        proc, wall = resbed("run", FLAGSHIP, "--transport", transport, "--out", path, "--quiet",
                            "--set", "duration=1", "--set", "attacks[0].intervals=[[0.2, 0.5]]")
        logs = proc.stderr
        for name in os.listdir(os.path.join(path, "logs")):
            with open(os.path.join(path, "logs", name), errors="replace") as f:
                logs += f.read()
        found = SANITIZER_RE.findall(logs.encode(errors="replace"))
        if proc.returncode != 0 or found:
            fail(f"{transport}: exit {proc.returncode}, sanitizer reports {found}: {logs[-4000:]}")
        s = summary(path)
        digests[transport] = (s["trace_digest"], s["true_state_digest"], s["attack_log_digest"])
        print(f"{transport}: {s['steps_completed']} steps in {wall:.1f} s, no sanitizer report")
    if len(set(digests.values())) != 1:
        fail(f"digests differ: {digests}")


GALLERY = "scenarios/attack_gallery.yaml"


def read_csv(path):
    import csv
    with open(path) as f:
        return list(csv.DictReader(f))


def in_windows(k, h, windows):
    """DosSchedule::active_at_step: start - tol <= k h < end - tol."""
    t, tol = k * h, 1e-9 * h
    return any(s - tol <= t < e - tol for s, e in windows)


def declared_windows(attack, duration, h, reported):
    """The windows of an attack computed from its declaration (random: as reported)."""
    if "intervals" in attack:
        return [tuple(w) for w in attack["intervals"]]
    if "from" in attack:
        return [(attack["from"], duration + h)]
    if "periodic" in attack:
        p = attack["periodic"]
        end = p.get("end", duration + h)
        out, j = [], 0
        while p.get("start", 0) + p.get("phase", 0) + j * p["period"] < end:
            s = p.get("start", 0) + p.get("phase", 0) + j * p["period"]
            out.append((s, min(s + p["on_time"], end)))
            j += 1
        return out
    if "random" in attack:
        return [tuple(w) for w in reported]
    return [(0.0, duration + h)]


def expected_measurements(sc, true_rows, summary_attacks):
    """An independent model of the middlebox on the measurement links: the
    plant's samples y = C x + D d from the true state, then the declared
    attacks in declaration order, then the receiver's choice (per delivery
    step the latest-written sample of a channel wins; else the value is held).
    Returns {agent: [(delivered flags, values per channel) per step]}."""
    h, duration = sc["step"], sc["duration"]
    reported = {a["name"]: a["active_windows"] for a in summary_attacks}
    attacks = sc["attacks"]
    windows = {a["name"]: declared_windows(a, duration, h, reported[a["name"]]) for a in attacks}
    for a in attacks:
        if a["kind"] == "dos" and a.get("probability", 1) != 1 and any(l.startswith("measurement") for l in a["links"]):
            fail("the model cannot predict Bernoulli drops on measurement links")
    recorded = {}
    out = {}
    for sensor in sc["plant"]["sensors"]:
        i = sensor["agent"]
        link = f"measurement:plant->{i}"
        delivered = {}  # delivery step -> channel -> (written step, values)
        for k, row in enumerate(true_rows):
            x = [float(row[f"x{j + 1}"]) for j in range(4)]
            d = [float(row[f"d{j + 1}"]) for j in range(4)]
            t = k * h
            for c, ch in enumerate(sensor["channels"]):
                y = [sum(C[j] * x[j] for j in range(4)) + sum(D[j] * d[j] for j in range(4))
                     for C, D in zip(ch["C"], ch["D"])]
                step_to, dropped = k, False
                for a in attacks:
                    if link not in a["links"] or ("channels" in a and c not in a["channels"]):
                        continue
                    kind, name = a["kind"], a["name"]
                    if kind == "replay":
                        r0, r1 = round(a["record"][0] / h), round(a["record"][1] / h)
                        p0 = round(a["play_at"] / h)
                        if r0 <= k < r1:
                            recorded[(name, i, c, k - r0)] = list(y)
                        elif p0 <= k < p0 + (r1 - r0) and (name, i, c, k - p0) in recorded:
                            y = list(recorded[(name, i, c, k - p0)])
                        continue
                    if not in_windows(k, h, windows[name]):
                        continue
                    if kind == "dos":
                        dropped = True
                        break
                    if kind in ("fdi", "sparse"):
                        if "bias" in a:
                            y = [v + a["bias"] for v in y]
                        elif "scale" in a:
                            y = [a["scale"] * v for v in y]
                        elif "value" in a:
                            y = [float(a["value"]) for v in y]
                        else:
                            f = eval(a["signal"].replace("^", "**"), {"sin": math.sin, "cos": math.cos, "pi": math.pi,
                                                                      "exp": math.exp, "t": t})
                            y = [v + f for v in y]
                    elif kind == "delay":
                        step_to += a["steps"]
                if not dropped:
                    prev = delivered.setdefault(step_to, {}).get(c)
                    if prev is None or prev[0] < k:
                        delivered[step_to][c] = (k, y)
        held = [None] * len(sensor["channels"])
        rows = []
        for k in range(len(true_rows)):
            flags = []
            for c in range(len(sensor["channels"])):
                got = delivered.get(k, {}).get(c)
                flags.append(got is not None)
                if got is not None:
                    held[c] = got[1]
            rows.append((flags, [list(v) for v in held]))
        out[i] = rows
    return out


def case_attack_gallery():
    """Every attack kind in the multi-process testbed on both vendors (and
    inproc, mixed): the same attack log; delivered measurements equal the plant's samples plus exactly
    the declared attacks; the summary's counts equal the attack log's."""
    import yaml
    runs = {}
    for transport in ["cyclone", "fastdds"]:
        path = out_dir("gallery-" + transport)
        proc, wall = resbed("run", GALLERY, "--transport", transport, "--out", path, "--quiet")
        if proc.returncode != 0:
            fail(f"{transport} gallery run exited {proc.returncode}: {proc.stderr}")
        s = summary(path)
        if not s["success"] or s["steps_completed"] != s["steps_planned"]:
            fail(f"{transport} gallery run incomplete")
        runs[transport] = (path, s)
        print(f"{transport}: {s['steps_completed']} steps in {wall:.1f} s, attack_log_digest {s['attack_log_digest']}")
    (path, s), (_, s2) = runs["cyclone"], runs["fastdds"]
    check_committed("attack_gallery", s)
    for key in ["attack_log_digest", "trace_digest", "true_state_digest"]:
        if s[key] != s2[key]:
            fail(f"{key} differs between cyclone and fastdds: {s[key]} vs {s2[key]}")
    if s["attacks"] != s2["attacks"]:
        fail("summary attacks differ between cyclone and fastdds")
    for transport in ["inproc", "mixed"]:
        other = out_dir("gallery-" + transport)
        proc, _ = resbed("run", GALLERY, "--transport", transport, "--out", other, "--quiet")
        if proc.returncode != 0:
            fail(f"{transport} gallery run exited {proc.returncode}: {proc.stderr}")
        o = summary(other)
        if (o["attack_log_digest"], o["trace_digest"], o["attacks"]) != (s["attack_log_digest"], s["trace_digest"], s["attacks"]):
            fail(f"{transport} gallery run differs from cyclone: {o['attack_log_digest']} vs {s['attack_log_digest']}")
        print(f"{transport}: attack_log_digest {o['attack_log_digest']}")

    with open(os.path.join(path, "scenario.yaml")) as f:
        sc = yaml.safe_load(f)
    h = sc["step"]
    log = read_csv(os.path.join(path, "traces", "attack_log.csv"))
    kinds = {a["kind"] for a in s["attacks"]}
    if kinds != {"dos", "fdi", "sparse", "replay", "actuator_fault", "delay"}:
        fail(f"the gallery does not run every kind: {kinds}")

    # Summary counts == attack log counts, per attack and per link.
    for a in s["attacks"]:
        rows = [r for r in log if r["attack"] == a["name"]]
        counts = {act: sum(1 for r in rows if r["action"] == act) for act in ["dropped", "altered", "replayed", "delayed"]}
        want = {"dropped": a["dropped"], "altered": a["altered"] - a["replayed"], "replayed": a["replayed"],
                "delayed": a["delayed"]}
        if counts != want:
            fail(f"{a['name']}: summary {want} but attack log {counts}")
        if sum(counts.values()) == 0:
            fail(f"{a['name']} never acted")
        if any(r["kind"] != a["kind"] for r in rows):
            fail(f"{a['name']}: wrong kind in the log")
    for l in s["links"]:
        kind, frm, to = l["kind"], l["from"], l["to"]
        rows = [r for r in log if (r["link"], r["from"], r["to"]) == (kind, frm, to)]
        drops = sum(1 for r in rows if r["action"] == "dropped")
        if drops != l["dropped"] + l["acks_dropped"]:
            fail(f"link {kind} {frm}->{to}: {drops} drops logged, summary {l['dropped']} + {l['acks_dropped']} acks")
        altered = {(r["step"], r["channel"], r["ack"]) for r in rows if r["action"] in ("altered", "replayed")}
        if len(altered) != l["altered"]:
            fail(f"link {kind} {frm}->{to}: {len(altered)} altered samples logged, summary {l['altered']}")

    # Explicit DoS windows [0.5, 0.8) and [2.0, 2.1) on 1->2: exactly 400 estimates.
    link12 = [l for l in s["links"] if (l["kind"], l["from"], l["to"]) == ("estimate", "agent-1", "agent-2")][0]
    if link12["dropped"] != 400:
        fail(f"dos_intervals dropped {link12['dropped']} estimates on 1->2, expected 400")
    # Bernoulli p = 0.3 over 1000 steps on 2->3.
    bern = [a for a in s["attacks"] if a["name"] == "dos_bernoulli"][0]
    data = sum(1 for r in log if r["attack"] == "dos_bernoulli" and r["ack"] == "0")
    if not 230 <= data <= 370:
        fail(f"dos_bernoulli dropped {data} of 1000 estimates (p = 0.3)")
    # Random DoS windows within the declared bounds.
    rnd = [a for a in s["attacks"] if a["name"] == "dos_random"][0]["active_windows"]
    spec = [a for a in sc["attacks"] if a["name"] == "dos_random"][0]["random"]
    prev = spec["start"]
    for j, (a, b) in enumerate(rnd):
        if not (spec["min_gap"] - 1e-12 <= a - prev <= spec["max_gap"] + 1e-12) or b > spec["end"] or \
                (j + 1 < len(rnd) and not spec["min_duration"] - 1e-12 <= b - a <= spec["max_duration"] + 1e-12):
            fail(f"dos_random window {j} [{a}, {b}] violates its bounds {spec}")
        prev = b
    # Estimate-link FDI: delivered - original = 2 + sin(pi t + 0.2) exactly where declared.
    for r in log:
        if r["attack"] == "fdi_signal":
            t = float(r["time"])
            f = 2 + math.sin(math.pi * t + 0.2)
            for o, dv in zip(r["original"].split(), r["delivered"].split()):
                if abs(float(dv) - float(o) - f) > 1e-12 * (1 + abs(float(o))):
                    fail(f"fdi_signal at t = {t}: {o} -> {dv}, expected + {f}")
            if t < 2.0 - 1e-12:
                fail(f"fdi_signal acted before 2 s: {r}")
    # Actuator fault: u = 0.2 becomes -0.2 from step 1000 on, every step.
    fault = [r for r in log if r["attack"] == "actuator_reversal"]
    if [int(r["step"]) for r in fault] != list(range(1000, s["steps_planned"])) or \
            any((float(r["original"]), float(r["delivered"])) != (0.2, -0.2) for r in fault):
        fail("actuator_reversal is not u -> -u from t = 1 s")
    # Delay: delivery step = step + 1 (estimates) or step (measurements) + 50.
    for r in log:
        if r["action"] == "delayed":
            base = int(r["step"]) + (0 if r["link"] == "measurement" else 1)
            if int(r["delivery_step"]) != base + 50:
                fail(f"delay: {r}")

    # Delivered measurements == plant samples + exactly the declared attacks.
    true_rows = read_csv(os.path.join(path, "traces", "true_state.csv"))
    if len(true_rows) != s["steps_planned"]:
        fail("the gallery must record every step")
    expected = expected_measurements(sc, true_rows, s["attacks"])
    for i, rows in expected.items():
        trace = read_csv(os.path.join(path, "traces", f"measurements_agent_{i}.csv"))
        attacked_steps = 0
        plain = expected_measurements({**sc, "attacks": []}, true_rows, s["attacks"])[i]
        for k, (flags, held) in enumerate(rows):
            row = trace[k]
            for c, (flag, values) in enumerate(zip(flags, held)):
                if row[f"delivered_c{c}"] != ("1" if flag else "0"):
                    fail(f"agent {i} step {k} channel {c}: delivered flag {row[f'delivered_c{c}']}, expected {flag}")
                for r, v in enumerate(values or []):
                    got = float(row[f"y_c{c}_{r + 1}"])
                    if abs(got - v) > 1e-12 * (1 + abs(v)):
                        fail(f"agent {i} step {k} channel {c} row {r + 1}: delivered {got}, expected {v}")
            if held != plain[k][1] or flags != plain[k][0]:
                attacked_steps += 1
        print(f"agent {i}: {len(rows)} steps match the model, {attacked_steps} of them attacked")
        if attacked_steps == 0:
            fail(f"agent {i}: no measurement attack had any effect")
    print(f"gallery: {len(s['attacks'])} attacks, {len(log)} log rows, identical on cyclone and fastdds")


def case_ch4_transports():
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


def case_ch4_set():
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


CH3 = ["scenarios/ch3_fdi.yaml", "scenarios/ch3_hinf_baseline.yaml", "scenarios/ch3_variant_alarm_hold.yaml"]
# Shortened chapter 3: 30 s, sensors 2-4 attacked from 22 s, sensor 1 from 26 s.
CH3_SHORT = ["--set", "duration=30", "--set", "attacks[0].from=22", "--set", "attacks[1].from=26"]


def mutated_set(set_dir, name, mutate):
    """A copy of a result set whose run `name` is copied and changed by mutate(run_dir);
    the other runs are symbolic links."""
    path = out_dir(os.path.basename(set_dir) + "-mutated")
    os.makedirs(path)
    for run in os.listdir(set_dir):
        if run == name:
            shutil.copytree(os.path.join(set_dir, run), os.path.join(path, run))
            mutate(os.path.join(path, run))
        elif os.path.isdir(os.path.join(set_dir, run)):
            os.symlink(os.path.abspath(os.path.join(set_dir, run)), os.path.join(path, run))
    return path


def edit_summary(change):
    def mutate(run_dir):
        p = os.path.join(run_dir, "summary.json")
        with open(p) as f:
            s = json.load(f)
        change(s)
        with open(p, "w") as f:
            json.dump(s, f)
    return mutate


def expect_check_fails(script, set_dir, code, must_name):
    proc = subprocess.run(["/usr/bin/python3", script, set_dir, "--check"], capture_output=True, text=True)
    if proc.returncode != code or must_name not in proc.stderr:
        fail(f"{script} on a mutated set: exit {proc.returncode} (expected {code}), stderr does not name "
             f"'{must_name}': {proc.stderr}")
    print(f"mutated set: {script} exits {code}: {proc.stderr.strip()[:160]}")


def case_ch3_transports():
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


def case_ch3_set():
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


def case_design_on_the_fly():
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


def lossy_command(argv, percent):
    """argv in a fresh network namespace (lo only, multicast on) that drops
    `percent` % of every incoming UDP packet (nftables; netem is not
    available on these kernels). The DDS repair must make up for it."""
    script = ("ip link set lo up && ip link set lo multicast on && nft add table inet loss"
              " && nft add chain inet loss in '{ type filter hook input priority 0; }'"
              f" && nft add rule inet loss in udp dport != 0 numgen random mod 100 '<' {int(percent)} drop"
              " && exec " + " ".join(shlex.quote(a) for a in argv))
    return ["unshare", "--net", "sh", "-c", script]


def case_loss():
    """A short flagship with 5% of every UDP packet dropped, on Cyclone and on
    Fast DDS: reliable repair makes every run complete with the digests and the
    per-link accounting of the loss-free inproc run (behaviour, not time)."""
    if shutil.which("nft") is None:
        fail("nft not found (tools/install-deps.sh installs nftables)")
    ref = run_ok("inproc", "loss-inproc")
    keys = ("trace_digest", "true_state_digest", "attack_log_digest")
    for transport in ["cyclone", "fastdds"]:
        path = out_dir("loss-" + transport)
        argv = [os.path.join(BIN, "resbed"), "run", FLAGSHIP, "--transport", transport, "--out", path, "--quiet", *SHORT]
        started = time.monotonic()
        proc = subprocess.run(lossy_command(argv, 5), capture_output=True, text=True, timeout=600)
        wall = time.monotonic() - started
        if proc.returncode != 0:
            fail(f"{transport} at 5% loss exited {proc.returncode}: {proc.stderr}")
        s = summary(path)
        if not s["success"] or s["steps_completed"] != s["steps_planned"]:
            fail(f"{transport} at 5% loss incomplete: {s}")
        got, want = {k: s[k] for k in keys}, {k: ref[k] for k in keys}
        if got != want:
            fail(f"{transport} at 5% loss: digests {got} differ from inproc {want}")
        if s["links"] != ref["links"]:
            fail(f"{transport} at 5% loss: link accounting differs from inproc: {s['links']} vs {ref['links']}")
        print(f"{transport} at 5% UDP loss: {s['steps_completed']} steps in {wall:.1f} s, digests and links equal inproc")


def read_runs_csv(path):
    import csv
    with open(os.path.join(path, "runs.csv"), newline="") as f:
        return list(csv.DictReader(f))


def timing_free(rows):
    """runs.csv rows without the columns that measure wall time (everything else is deterministic)."""
    return [{k: v for k, v in r.items() if "wall" not in k and k != "real_time_factor"} for r in rows]


def case_sweep():
    """resbed sweep: a 4-run sweep of the full-length chapter-3 method on cyclone with --jobs 2,
    each run in its own domain and network namespace; the thesis seed gives the committed (inproc)
    digests; runs.csv/aggregate.csv agree with the runs' summaries; a second call skips every run;
    the --dry-run command lines run by GNU parallel give the same tables as --jobs 2; a failed run
    is a row; an interrupted sweep resumes."""
    import csv
    # 1. Full length on a DDS transport, two at a time.
    path = out_dir("sweep-ch3")
    args = ["sweep", CH3[0], "--seeds", "36,1-3", "--transport", "cyclone", "--jobs", "2", "--out", path]
    proc, wall = resbed(*args, timeout=900)
    if proc.returncode != 0:
        fail(f"sweep exited {proc.returncode}: {proc.stderr}")
    print(f"4-run full-length ch3 sweep on cyclone, --jobs 2: {wall:.1f} s")
    if "4/4 runs" not in proc.stderr or "ETA" not in proc.stderr:
        fail(f"no progress with runs done and ETA: {proc.stderr}")
    rows = read_runs_csv(path)
    if [r["seed"] for r in rows] != ["36", "1", "2", "3"] or any(r["status"] != "ok" for r in rows):
        fail(f"runs.csv: {[(r['seed'], r['status'], r['failure']) for r in rows]}")
    domains = [int(r["domain"]) for r in rows]
    if len(set(domains)) != 4:
        fail(f"runs shared DDS domains: {domains}")
    summaries = [summary(os.path.join(path, r["dir"])) for r in rows]
    for r, s in zip(rows, summaries):
        if s["domain_id"] != int(r["domain"]) or s["transport"] != "cyclone" or s["seed"] != int(r["seed"]):
            fail(f"{r['run']}: summary says domain {s['domain_id']}, transport {s['transport']}, seed {s['seed']}")
        if r["trace_digest"] != s["trace_digest"] or float(r["metrics.mse_tail"]) != s["metrics"]["mse_tail"]:
            fail(f"{r['run']}: runs.csv does not hold the run's summary")
    check_committed("ch3_fdi", summaries[0])  # full length, cyclone == the committed inproc digests
    if len({s["true_state_digest"] for s in summaries}) != 4:
        fail("different seeds gave the same plant noise")
    with open(os.path.join(path, "aggregate.csv"), newline="") as f:
        agg = {r["metric"]: r for r in csv.DictReader(f)}
    tails = [s["metrics"]["mse_tail"] for s in summaries]
    mean = sum(tails) / 4
    std = math.sqrt(sum((t - mean) ** 2 for t in tails) / 3)
    half = 3.182446305284263 * std / 2  # t_{0.975,3} * std / sqrt(4)
    a = agg["metrics.mse_tail"]
    for key, want in [("n", 4), ("mean", mean), ("std", std), ("min", min(tails)), ("max", max(tails)),
                      ("median", sorted(tails)[1] / 2 + sorted(tails)[2] / 2), ("ci95_low", mean - half),
                      ("ci95_high", mean + half)]:
        if abs(float(a[key]) - want) > 1e-9 * (1 + abs(want)):
            fail(f"aggregate.csv mse_tail {key} = {a[key]}, computed from the summaries {want}")
    if float(agg["success"]["mean"]) != 1.0:
        fail(f"success rate {agg['success']['mean']}")
    # resbed report SWEEP_DIR: the distributions per cell, the aggregate table, the median run's report.
    proc, _ = resbed("report", path)
    rep = os.path.join(path, "report")
    figures = ["dist_metrics.mse_tail.png", "dist_metrics.mse_windows.pre_attack.png", "dist_sweep_wall_s.png"]
    if proc.returncode != 0 or not all(os.path.getsize(os.path.join(rep, f)) > 1000 for f in figures):
        fail(f"resbed report of the sweep: {proc.returncode} {proc.stderr}; {os.listdir(rep) if os.path.isdir(rep) else None}")
    with open(os.path.join(rep, "report.md")) as f:
        text = f.read()
    median_seed = sorted(zip(tails, [r["seed"] for r in rows]))[1][1]  # the lower middle of 4
    if "| ch3_fdi | metrics.mse_tail | 4 |" not in text:
        fail("report.md lacks the aggregate row of mse_tail")
    if f"ch3_fdi: seed {median_seed}" not in text or not os.path.exists(os.path.join(rep, "runs", "report.md")):
        fail(f"report.md does not give the median run (seed {median_seed}): {text[-400:]}")
    # 2. A second call skips every completed run.
    stamps = [os.path.getmtime(os.path.join(path, r["dir"], "summary.json")) for r in rows]
    proc, _ = resbed(*args, timeout=120)
    if proc.returncode != 0 or "4 ok (4 complete before this call)" not in proc.stderr:
        fail(f"second call did not skip the completed runs: {proc.returncode} {proc.stderr}")
    if stamps != [os.path.getmtime(os.path.join(path, r["dir"], "summary.json")) for r in rows]:
        fail("the second call ran a completed run again")

    # 3. --dry-run through GNU parallel == --jobs 2 (a shortened sweep).
    short = ["--set", "duration=30", "--set", "attacks[0].from=22", "--set", "attacks[1].from=26"]
    grid = ["sweep", CH3[0], CH3[1], "--seeds", "4-5", "--transport", "cyclone", *short]
    by_jobs, by_parallel = out_dir("sweep-jobs"), out_dir("sweep-parallel")
    proc, _ = resbed(*grid, "--jobs", "2", "--out", by_jobs)
    if proc.returncode != 0:
        fail(f"--jobs 2 sweep exited {proc.returncode}: {proc.stderr}")
    proc, _ = resbed(*grid, "--out", by_parallel, "--dry-run")
    commands = proc.stdout.splitlines()
    if proc.returncode != 0 or len(commands) != 4 or not all("--domain" in c and " run " in c for c in commands):
        fail(f"--dry-run printed {commands}: {proc.stderr}")
    par = subprocess.run(["parallel", "--will-cite", "-j", "2"], input=proc.stdout, capture_output=True, text=True,
                         timeout=600)
    if par.returncode != 0:
        fail(f"GNU parallel exited {par.returncode}: {par.stderr}")
    proc, _ = resbed(*grid, "--out", by_parallel, "--collect")
    if proc.returncode != 0 or "4 ok (4 complete before this call)" not in proc.stderr:
        fail(f"--collect after GNU parallel: {proc.returncode} {proc.stderr}")
    if timing_free(read_runs_csv(by_jobs)) != timing_free(read_runs_csv(by_parallel)):
        fail("the runs of GNU parallel differ from those of --jobs 2")
    with open(os.path.join(by_jobs, "aggregate.csv")) as f1, open(os.path.join(by_parallel, "aggregate.csv")) as f2:
        strip = lambda rows: [r for r in rows if "wall" not in r and "real_time_factor" not in r]
        if strip(f1.read().splitlines()) != strip(f2.read().splitlines()):
            fail("aggregate.csv of GNU parallel differs from --jobs 2")
    print("GNU parallel ran the 4 printed command lines; runs.csv and aggregate.csv equal those of --jobs 2")

    # 4. A failed run is a row with its failure; the others still run.
    work = out_dir("sweep-failure")
    os.makedirs(work)
    nogains = os.path.join(work, "ch3_nogains.yaml")
    with open(CH3[0]) as f:
        text = f.read()
    with open(nogains, "w") as f:
        f.write("\n".join(l for l in text.splitlines() if not l.startswith("gains_file:"))
                .replace("name: ch3_fdi", "name: ch3_nogains"))
    proc, _ = resbed("sweep", CH3[0], nogains, "--seeds", "1", "--transport", "inproc", "--set", "duration=2",
                     "--out", os.path.join(work, "sweep"), "--jobs", "2")
    rows = {r["scenario"]: r for r in read_runs_csv(os.path.join(work, "sweep"))}
    if proc.returncode != 1 or rows["ch3_fdi"]["status"] != "ok" or rows["ch3_nogains"]["status"] != "failed" or \
            "no designed gains" not in rows["ch3_nogains"]["failure"]:
        fail(f"failed run: exit {proc.returncode}, rows {rows}")
    print("failed run row:", rows["ch3_nogains"]["failure"])

    # 5. Interrupted, then resumed.
    inter = out_dir("sweep-interrupt")
    cmd = [os.path.join(BIN, "resbed"), "sweep", CH3[0], "--seeds", "1-4", "--transport", "inproc",
           "--set", "duration=20", "--jobs", "1", "--out", inter]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not os.path.exists(os.path.join(inter, "runs/ch3_fdi/seed-2/launcher.log")):
        time.sleep(0.1)
    p.send_signal(signal.SIGINT)
    try:
        _, err = p.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        p.kill()
        fail("the interrupted sweep did not end")
    states = [r["status"] for r in read_runs_csv(inter)]
    if p.returncode != 1 or states[0] != "ok" or "not run" not in states or "ok" in states[2:]:
        fail(f"interrupted sweep: exit {p.returncode}, states {states}: {err}")
    proc, _ = resbed(*cmd[1:])
    if proc.returncode != 0 or "1 already complete, 3 to run" not in proc.stderr:
        fail(f"resumed sweep: {proc.returncode} {proc.stderr}")
    print("interrupted after the first run:", states, "; resumed: 3 runs to go, all ok")


def case_full_length_dds():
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


# Chapter 5 (chapters/ch5): shortened runs. 0.5 s covers the first switching
# (0.29-0.30 s); 2.5 s covers the identification of encoders 2 and 4 (1.39 s
# open loop, 1.47 s closed loop, docs/results.md).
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


def case_ch5_transports():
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


def case_ch5_results():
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

# Chapter 6 (scenarios/ch6_containment.yaml): 1.5 s contains the reversal
# delta_{1,1} = -1 at 1 s and 0.5 s of the loop after it; the run as printed
# fails at 2.938 s with a SolverError of agent 1 (docs/results.md, chapter 6).
CH6 = "scenarios/ch6_containment.yaml"
CH6_SHORT = ["--set", "duration=1.5"]


def case_ch6_transports():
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


def case_ch6_failure():
    """Section 6.5 as printed over Cyclone DDS: the eight processes run until
    follower 1's controller fails after the reversal delta_{1,1} = -1 at 1 s;
    the launcher exits 1 naming agent 1 and the quantity, over the same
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
        if transport != "inproc":  # a DDS run names the process; its log has the agent's error
            if "agent-1" not in text:
                fail(f"{transport}: the failure does not name agent-1: {text[-2000:]}")
            with open(os.path.join(path, "logs", "agent-1.log")) as f:
                text = f.read()
        for word in ["agent 1", "beta", "numeric blow-up"]:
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


# ---------------------------------------------------------------- issue 24 (docs/failure-modes.md)


def wait_for(predicate, what, seconds=60):
    """Waits (polling: the test watches files another process writes) until predicate() holds."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.05)
    fail(f"{what} did not happen within {seconds} s")


def case_concurrent_outputs():
    """An output directory has one writer at a time (issue 24.1, 24.2): a second
    run, reference or sweep into the --out of a running one exits 2 naming the holder
    (pid, command line, start time) and writes nothing; the first one is
    undisturbed; once it has ended, the directory is reused."""
    # Two runs, inproc (no DDS domain to keep them apart).
    first, path = start_long_run("same-out", transport="inproc", extra=EVERY_STEP)
    before = trace_steps(path)
    proc, _ = resbed("run", FLAGSHIP, "--transport", "inproc", "--out", path, "--quiet", "--set", "seed=2",
                     "--set", "duration=1", timeout=60)
    holder = f"is being written by another resbed (pid {first.pid}, started "
    if proc.returncode != 2 or holder not in proc.stderr or "--set duration=600" not in proc.stderr:
        fail(f"a second run into a running run's --out: exit {proc.returncode}: {proc.stderr}")
    # resbed reference takes the same claim (prepare_run_directory, run_command.hpp).
    proc, _ = resbed("reference", "scenarios/ch5_simulation.yaml", "--out", path, "--quiet", "--set", "duration=0.01",
                     timeout=60)
    if proc.returncode != 2 or holder not in proc.stderr:
        fail(f"a reference into a running run's --out: exit {proc.returncode}: {proc.stderr}")
    after = trace_steps(path)
    if any(after[name][0] < before[name][0] for name in before):
        fail(f"the second run touched the first one's traces: {before} -> {after}")
    first.send_signal(signal.SIGINT)
    s, _ = expect_failure(first, path, within=10, must_name="interrupted by SIGINT", every_step=True)
    if s["seed"] != 1:
        fail(f"the first run's summary holds another run's seed: {s['seed']}")
    proc, _ = resbed("run", FLAGSHIP, "--transport", "inproc", "--out", path, "--quiet", "--set", "seed=2",
                     "--set", "duration=1", timeout=120)
    if proc.returncode != 0 or summary(path)["seed"] != 2 or summary(path)["steps_planned"] != 1001:
        fail(f"the run directory was not reused once its writer ended: {proc.returncode} {proc.stderr}")
    print(f"second run and a reference refused naming pid {first.pid}; the directory reused afterwards")

    # Two sweeps: the second is refused; a run into the running sweep's run directory too.
    sweep_dir = out_dir("same-sweep")
    args = ["sweep", CH3[0], "--seeds", "1-2", "--transport", "inproc", "--out", sweep_dir, "--quiet"]  # 100 s each
    sweep = subprocess.Popen([os.path.join(BIN, "resbed"), *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True)
    run_dir = os.path.join(sweep_dir, "runs", "ch3_fdi", "seed-1")
    wait_for(lambda: os.path.exists(os.path.join(run_dir, "traces", "true_state.csv")), "the sweep's first run")
    proc, _ = resbed("sweep", CH3[0], "--seeds", "1-2", "--transport", "inproc", "--set", "duration=10",
                     "--out", sweep_dir, "--quiet", timeout=60)
    if proc.returncode != 2 or f"(pid {sweep.pid}, started " not in proc.stderr:
        fail(f"a second sweep into a running sweep's --out: exit {proc.returncode}: {proc.stderr}")
    proc, _ = resbed("run", CH3[0], "--transport", "inproc", "--out", run_dir, "--quiet", "--set", "duration=10",
                     timeout=60)
    if proc.returncode != 2 or "is being written by another resbed" not in proc.stderr:
        fail(f"a run into a running sweep run's directory: exit {proc.returncode}: {proc.stderr}")
    _, err = sweep.communicate(timeout=300)
    if sweep.returncode != 0:
        fail(f"the first sweep was disturbed: exit {sweep.returncode}: {err}")
    rows = read_runs_csv(sweep_dir)
    if [r["steps_planned"] for r in rows] != ["10001", "10001"] or any(r["status"] != "ok" for r in rows):
        fail(f"runs.csv holds another sweep's runs: {[(r['run'], r['status'], r['steps_planned']) for r in rows]}")
    proc, _ = resbed(*args, timeout=60)
    if proc.returncode != 0 or "2 ok (2 complete before this call)" not in proc.stderr:
        fail(f"resuming the sweep: {proc.returncode} {proc.stderr}")
    print("second sweep and a run into a running sweep refused, naming the holder; the sweep's rows are its own")


def case_interrupt_realtime():
    """SIGTERM and SIGINT end a paced run within seconds while the plant waits
    for the release of its next step (issue 24.7): here a paced step takes
    30 s (the baseline slept through it, and at --realtime=1e-9 for ever)."""
    factor = "%.10g" % (0.001 / 30)  # h = 1 ms: 30 s per step
    for transport, signo in (("inproc", signal.SIGTERM), ("cyclone", signal.SIGINT), ("fastdds", signal.SIGTERM)):
        path = out_dir("interrupt-realtime-" + transport)
        cmd = [os.path.join(BIN, "resbed"), "run", FLAGSHIP, "--transport", transport, "--out", path, "--quiet",
               "--set", "lockstep.step_timeout=120", f"--realtime={factor}"]
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        trace = os.path.join(path, "traces", "true_state.csv")
        # The plant opens its trace after the barrier; step 0 is released at
        # once, step 1 30 s later: 2 s on, the plant waits for that release.
        wait_for(lambda: os.path.exists(trace) or proc.poll() is not None, f"{transport}: the paced run's start")
        time.sleep(2.0)
        if proc.poll() is not None:
            fail(f"{transport}: the paced run ended early: {proc.communicate()}")
        started = time.monotonic()
        proc.send_signal(signo)
        try:
            _, stderr = proc.communicate(timeout=25)
        except subprocess.TimeoutExpired:
            proc.kill()
            fail(f"{transport}: {signal.Signals(signo).name} did not end the paced run within 25 s")
        took = time.monotonic() - started
        name = signal.Signals(signo).name
        if proc.returncode != 1 or f"interrupted by {name}" not in stderr or took > 10:
            fail(f"{transport}: exit {proc.returncode} after {took:.1f} s: {stderr}")
        time.sleep(0.5)
        if leftover_processes(path):
            fail(f"{transport}: processes outlived the launcher: {leftover_processes(path)}")
        s = summary(path)
        if s["success"] or f"interrupted by {name}" not in s["failure"]:
            fail(f"{transport}: the summary does not record the interruption: {s}")
        print(f"{transport}: {name} during a 30 s pacing wait: exit 1 after {took:.1f} s")


def case_stop_plant():
    """A plant stopped (SIGSTOP) before step 0 is named, not an agent that
    waited for it (issue 24.10)."""
    for transport in ("cyclone", "fastdds"):
        path = out_dir("stop-plant-" + transport)
        cmd = [os.path.join(BIN, "resbed"), "run", FLAGSHIP, "--transport", transport, "--out", path, "--quiet",
               "--set", "lockstep.step_timeout=3", "--set", "lockstep.discovery_timeout=20", *SHORT]
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        plant = []
        wait_for(lambda: plant.extend(int(p) for p, c in leftover_processes(path) if "resbed-plant" in c) or plant,
                 f"{transport}: the plant process", seconds=30)
        os.kill(plant[0], signal.SIGSTOP)
        started = time.monotonic()
        _, stderr = proc.communicate(timeout=120)
        took = time.monotonic() - started
        s = summary(path)
        # The plant first; an agent that waited for it is not the cause (the
        # baseline said: agent-2 (pid P) exited with code 1: ... timed out).
        if proc.returncode != 1 or s["success"] or not s["failure"].startswith(f"plant (pid {plant[0]}) was stopped"):
            fail(f"{transport}: exit {proc.returncode} after {took:.1f} s, not naming the plant first: {stderr}")
        time.sleep(0.5)
        if leftover_processes(path):
            fail(f"{transport}: processes outlived the launcher: {leftover_processes(path)}")
        print(f"{transport}: stopped plant named after {took:.1f} s: {stderr.strip().splitlines()[0]}")


def case_full_disk_sweep():
    """A sweep on a full disk: every failed run says why, also a run that
    could write neither its summary nor its launcher.log (issue 24.11). A
    12 KiB tmpfs (three pages) holds the sweep's marker and plan and a run's
    marker; the run then cannot write its scenario.yaml, and its message
    cannot go into its launcher.log: it reaches the sweep through the pipe."""
    mount = tmpfs_in_own_mount_namespace("full_disk_sweep", "full-disk-sweep", "12k")
    try:
        sweep_dir = os.path.join(mount, "sweep")
        proc, _ = resbed("sweep", FLAGSHIP, "--seeds", "1-2", "--transport", "inproc", "--out", sweep_dir, "--quiet",
                         timeout=120)
        if proc.returncode != 1:
            fail(f"expected exit 1 on a full disk, got {proc.returncode}: {proc.stderr}")
        lines = [l for l in proc.stderr.splitlines() if " FAILED in " in l]
        if len(lines) != 2:
            fail(f"expected 2 failed runs: {proc.stderr}")
        for line in lines:
            reason = line.split(" FAILED in ", 1)[1].split(": ", 1)[1]
            if "cannot prepare" not in reason or "scenario.yaml: write failed: No space left on device" not in reason:
                fail(f"a failed run without its reason: {line!r}\n{proc.stderr}")
        log = os.path.join(sweep_dir, "runs", "grid_luenberger", "seed-1", "launcher.log")
        if os.path.getsize(log) != 0:
            fail(f"the run's launcher.log was written after all ({os.path.getsize(log)} bytes): the test proves nothing")
        if "runs.csv: write failed: No space left on device" not in proc.stderr:
            fail(f"the tables' write failure is not reported: {proc.stderr}")
        print("full disk: empty launcher.log, the runs' reasons from their own output:", *lines, sep="\n  ")
    finally:
        subprocess.call(["umount", "-l", mount])


def case_output_directories():
    """Nothing outside a run directory is ever deleted (issue 24.8): a host's
    out_dir that is not a run directory is refused by that host before any
    process starts, and left as it was; a marked one is emptied and reused."""
    work = out_dir("output-directories")
    os.makedirs(os.path.join(work, "data", "traces"))
    with open(os.path.join(work, "data", "traces", "measured.csv"), "w") as f:
        f.write("1,2\n")
    with open(FLAGSHIP) as f:
        text = f.read()
    scenario = os.path.join(work, "hosted.yaml")

    def write_scenario(host_dir):
        with open(scenario, "w") as f:
            f.write(text.replace("name: grid_luenberger", "name: hosted") + f"""
hosts:
  A:
    address: 127.0.0.1
    spawn: "{{cmd}}"
    copy: "cp -r {{remote}}/. {{local}}"
    out_dir: {host_dir}
    processes: [plant]
""")
    write_scenario(os.path.join(work, "data"))
    path = os.path.join(work, "run")
    proc, _ = resbed("run", scenario, "--transport", "cyclone", "--out", path, "--quiet", *SHORT, timeout=60)
    if proc.returncode != 2 or "hosts.A.out_dir: host A refused" not in proc.stderr or \
            "is not empty and is not a resbed run directory" not in proc.stderr:
        fail(f"a host's out_dir that is no run directory: exit {proc.returncode}: {proc.stderr}")
    if not os.path.exists(os.path.join(work, "data", "traces", "measured.csv")) or leftover_processes(path):
        fail("the refused out_dir was touched, or a process started")
    host_dir = os.path.join(work, "host-A")
    write_scenario(host_dir)
    for attempt in ("first", "again"):
        proc, _ = resbed("run", scenario, "--transport", "cyclone", "--out", path, "--quiet", *SHORT, timeout=300)
        if proc.returncode != 0:
            fail(f"{attempt} run with a host out_dir: exit {proc.returncode}: {proc.stderr}")
        if not os.path.isfile(os.path.join(host_dir, ".resbed-run")) or not summary(path)["success"]:
            fail(f"{attempt}: the host's out_dir is not a marked run directory, or the run failed")
    print("a host's foreign out_dir refused and kept; a new one marked, used and reused")


if __name__ == "__main__":
    cases = {name[5:]: fn for name, fn in globals().items() if name.startswith("case_")}
    if len(sys.argv) != 2 or sys.argv[1] not in cases:
        print("usage: multiprocess.py " + "|".join(sorted(cases)))
        sys.exit(2)
    cases[sys.argv[1]]()
    print("PASS")
