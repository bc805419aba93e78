"""What the multi-process cases share (tests/integration/multiprocess.py runs
them): the case registry, running `resbed`, the run directories of a case,
the committed digests, and the helpers of the fault and results cases.

Environment: RESBED_BIN (build/bin), RESBED_TMP (scratch directory for run
outputs). A case is a function decorated with @case(); its name is the
function's, and CTest runs it as mp_<name>.
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tools"))
from runreader.chapters import committed_digests  # noqa: E402

DRIVER = os.path.join(HERE, "multiprocess.py")
BIN = os.environ.get("RESBED_BIN", "build/bin")
TMP = os.environ.get("RESBED_TMP", "/tmp/resbed-test-runs")
FLAGSHIP = "scenarios/grid_luenberger.yaml"
# A shortened flagship whose DoS window lies inside the run.
SHORT = ["--set", "duration=3", "--set", "attacks[0].intervals=[[1.0, 1.5]]"]
EVERY_STEP = ["--set", "recording.every=1"]

CASES = {}  # name -> (function, timeout [s], labels)


def case(timeout=600, labels=("multiprocess",), serial=False, cost=10):
    """Registers a multi-process case: CTest test mp_<function name> with this
    timeout and these labels (multiprocess.py --list). `serial`: the case
    measures wall-clock behaviour (pacing, deadlines) and gets CTest's
    RUN_SERIAL, so the parallel suite (tools/run-tests.sh runs ctest -j) never
    shares the cores with it. `cost`: about the seconds the case takes on the
    2-core CI machine, CTest's COST: a clean clone has no timings of earlier
    runs, and CTest starts the costliest tests first, so the parallel suite
    does not end with one long case on one core while the other idles."""
    def register(fn):
        if fn.__name__ in CASES:
            raise ValueError("two multi-process cases named %s (%s, %s)" % (
                fn.__name__, CASES[fn.__name__][0].__module__, fn.__module__))
        CASES[fn.__name__] = (fn, timeout, tuple(labels), serial, cost)
        return fn
    return register


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def require_table_in_doc(header, rows, doc_name, what):
    """Prints the markdown table of `rows` (tuples, one cell each) under the column names `header` and fails
    unless docs/`doc_name` holds every line of it (a table a test produces, which the docs must quote)."""
    table = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    table += ["| " + " | ".join(row) + " |" for row in rows]
    print("\n".join(table))
    with open(os.path.join(ROOT, "docs", doc_name)) as f:
        doc = f.read()
    missing = [line for line in table if line not in doc]
    if missing:
        fail(f"docs/{doc_name} lacks these rows of the {what}:\n" + "\n".join(missing))


# security.authentication_attempts unless a scenario says otherwise (core/include/resbed/security.hpp).
AUTHENTICATION_ATTEMPTS = 4


def check_authentication_restarts(where, path, attempts=AUTHENTICATION_ATTEMPTS):
    """A secured run's summary lists the attempts the launcher started again because an authentication
    never completed (docs/security.md "Fast DDS: a handshake that never completes"). Fails unless each
    names the participants and kept its logs, and there were fewer than `attempts`; prints each; returns
    how many there were."""
    s = summary(path)
    restarts = s.get("authentication_restarts", [])
    if len(restarts) >= attempts:
        fail(f"{where}: {len(restarts)} attempts started again, more than security.authentication_attempts allows")
    for k, r in enumerate(restarts, start=1):
        kept = os.path.join(path, r.get("outputs", ""))
        if r.get("attempt") != k or not r.get("never_authenticated") or r.get("outputs") != f"attempts/{k}" \
                or not os.path.isfile(os.path.join(kept, "logs", "plant.log")):
            fail(f"{where}: attempt started again without its names or its logs: {json.dumps(r)}")
        print(f"{where}: attempt {k} started again: authentication never completed with "
              f"{', '.join(r['never_authenticated'])}")
    return len(restarts)


def check_committed(name, s):
    """The full-length run of committed scenario `name` gives its committed
    digests (chapters/<ch>/tests/digests.json, tests/integration/digests.json:
    tools/scenario_digests.py --record wrote them). A change that means to
    change them records them again and says so in its commit."""
    want = committed_digests().get(name)
    if want is None:
        fail(f"{name} has no committed digests (chapters/*/tests/digests.json, tests/integration/digests.json)")
    got = {k: s[k] for k in want}
    if got != want:
        fail(f"{name}: digests {got} differ from the committed {want}")


def out_dir(name):
    path = os.path.join(TMP, name)
    shutil.rmtree(path, ignore_errors=True)
    return path


def resbed(*args, timeout=600, env=None):
    cmd = [os.path.join(BIN, "resbed"), *args]
    started = time.monotonic()
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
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


def read_runs_csv(path):
    """The rows of a sweep directory's runs.csv, as dicts."""
    import csv
    with open(os.path.join(path, "runs.csv"), newline="") as f:
        return list(csv.DictReader(f))


def read_csv(path):
    import csv
    with open(path) as f:
        return list(csv.DictReader(f))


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


def find_process(path, binary, marker=""):
    """The pid of the run's process `binary` (resbed-plant, ...) whose command line holds `marker`."""
    found = [pid for pid, cmd in leftover_processes(path) if binary in cmd and marker in cmd]
    if len(found) != 1:
        fail(f"cannot find {binary} {marker}: {leftover_processes(path)}")
    return int(found[0])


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
