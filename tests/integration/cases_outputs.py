"""The cases of the output contract (docs/failure-modes.md): one writer per
output directory, a paced run interrupted, a stopped plant, a sweep on a
full disk, and what a run directory may be."""
import os
import signal
import subprocess
import sys
import time

from mp_support import (BIN, DRIVER, EVERY_STEP, FLAGSHIP, SHORT, case, expect_failure, fail, leftover_processes,
                        out_dir, read_runs_csv, resbed, start_long_run, summary, trace_steps)

CH3_FDI = "scenarios/ch3_fdi.yaml"


def tmpfs_in_own_mount_namespace(case_name, name, size):
    """Runs the case again in a private mount namespace (inside the test's
    network namespace), where a tmpfs of `size` is mounted on out_dir(name);
    returns its path there. The caller unmounts it."""
    if os.environ.get("RESBED_IN_MOUNT_NS") != "1":
        env = dict(os.environ, RESBED_IN_MOUNT_NS="1")
        sys.exit(subprocess.call(["unshare", "--mount", "--propagation", "private", sys.executable,
                                  DRIVER, case_name], env=env))
    mount = out_dir(name)
    os.makedirs(mount)
    subprocess.check_call(["mount", "-t", "tmpfs", "-o", "size=" + size, "tmpfs", mount])
    return mount


def wait_for(predicate, what, seconds=60):
    """Waits (polling: the test watches files another process writes) until predicate() holds."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.05)
    fail(f"{what} did not happen within {seconds} s")


@case()
def concurrent_outputs():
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
    args = ["sweep", CH3_FDI, "--seeds", "1-2", "--transport", "inproc", "--out", sweep_dir, "--quiet"]  # 100 s each
    sweep = subprocess.Popen([os.path.join(BIN, "resbed"), *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True)
    run_dir = os.path.join(sweep_dir, "runs", "ch3_fdi", "seed-1")
    wait_for(lambda: os.path.exists(os.path.join(run_dir, "traces", "true_state.csv")), "the sweep's first run")
    proc, _ = resbed("sweep", CH3_FDI, "--seeds", "1-2", "--transport", "inproc", "--set", "duration=10",
                     "--out", sweep_dir, "--quiet", timeout=60)
    if proc.returncode != 2 or f"(pid {sweep.pid}, started " not in proc.stderr:
        fail(f"a second sweep into a running sweep's --out: exit {proc.returncode}: {proc.stderr}")
    proc, _ = resbed("run", CH3_FDI, "--transport", "inproc", "--out", run_dir, "--quiet", "--set", "duration=10",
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


@case(serial=True)
def interrupt_realtime():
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


@case(cost=45)
def stop_plant():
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


@case()
def full_disk_sweep():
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


@case()
def output_directories():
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
