"""The fault cases (docs/failure-modes.md): a process killed, stopped or
interrupted while stepping, a full disk, concurrent runs, failures during
start-up, bad scenarios."""
import os
import signal
import subprocess
import sys
import time

from mp_support import (BIN, DRIVER, EVERY_STEP, FLAGSHIP, SHORT, case, check_trace_steps, expect_failure, fail,
                        find_process, leftover_processes, out_dir, resbed, start_long_run, summary)


@case()
def kill_agent():
    proc, path = start_long_run("kill-agent", extra=EVERY_STEP)
    os.kill(find_process(path, "resbed-agent", "--id 2"), signal.SIGKILL)
    expect_failure(proc, path, within=10, must_name="agent-2", every_step=True)


@case()
def interrupt():
    proc, path = start_long_run("interrupt", transport="fastdds", extra=EVERY_STEP)
    proc.send_signal(signal.SIGINT)
    expect_failure(proc, path, within=10, must_name="interrupted by SIGINT", every_step=True)


@case()
def kill_plant():
    """The plant killed while stepping: exit 1 naming it and its signal, the
    traces whole up to the last completed step, nothing left running."""
    proc, path = start_long_run("kill-plant", extra=EVERY_STEP)
    os.kill(find_process(path, "resbed-plant"), signal.SIGKILL)
    expect_failure(proc, path, within=10, must_name="plant (pid", every_step=True)
    s = summary(path)
    if "killed by SIGKILL" not in s["failure"]:
        fail(f"the failure does not name the signal: {s['failure']}")


@case()
def kill_attacker():
    proc, path = start_long_run("kill-attacker", transport="fastdds", extra=EVERY_STEP)
    os.kill(find_process(path, "resbed-attacker"), signal.SIGKILL)
    expect_failure(proc, path, within=10, must_name="attacker (pid", every_step=True)
    s = summary(path)
    if "killed by SIGKILL" not in s["failure"]:
        fail(f"the failure does not name the signal: {s['failure']}")


@case()
def stop_agent():
    """A SIGSTOPped agent: the step times out (lockstep.step_timeout = 3 s)
    naming the agent, and the stopped process goes too."""
    proc, path = start_long_run("stop-agent", extra=EVERY_STEP, step_timeout=3)
    os.kill(find_process(path, "resbed-agent", "--id 3"), signal.SIGSTOP)
    s, _ = expect_failure(proc, path, within=15, must_name="agent-3", every_step=True)
    if "no acknowledgement from agent-3" not in s["failure"]:
        fail(f"the failure does not name the silent agent: {s['failure']}")


@case()
def full_disk():
    """A run whose output folder fills up (an 8 MiB tmpfs mounted in this
    test's own mount namespace, inside its network namespace)."""
    if os.environ.get("RESBED_IN_MOUNT_NS") != "1":
        env = dict(os.environ, RESBED_IN_MOUNT_NS="1")
        code = subprocess.call(["unshare", "--mount", "--propagation", "private", sys.executable,
                                DRIVER, "full_disk"], env=env)
        sys.exit(code)
    mount = out_dir("full-disk")
    os.makedirs(mount)
    # 8 MiB: the run fills it in about a second, several progress intervals
    # (100 ms), so the coordinator has heard completed steps from every
    # process before the disk is full (1 MiB filled in 0.16 s on a fast
    # machine, before the first report: steps_completed 0).
    subprocess.check_call(["mount", "-t", "tmpfs", "-o", "size=8m", "tmpfs", mount])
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


@case()
def concurrent_runs():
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


@case()
def startup_failure():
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


@case(cost=20)
def bad_scenario():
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
