"""Multi-process cases of the flagship scenario (scenarios/grid_luenberger.yaml):
bit-identity on every transport and across repetitions, processes started by
hand, packet loss, and the sanitizer smoke run."""
import os
import shlex
import shutil
import subprocess
import tempfile
import time

from limited_run import FINE, SANITIZER_RE, classify, is_sanitized, run_limited
from mp_support import BIN, FLAGSHIP, SHORT, case, check_committed, fail, out_dir, resbed, run_ok, summary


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


@case(timeout=1500, cost=80)
def flagship_transports():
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


@case()
def repeat_identical():
    a = run_ok("cyclone", "repeat-a")
    b = run_ok("cyclone", "repeat-b")
    if a["trace_digest"] != b["trace_digest"] or a["true_state_digest"] != b["true_state_digest"]:
        fail(f"repeated runs differ: {a['trace_digest']} vs {b['trace_digest']}")
    c = run_ok("cyclone", "repeat-seed", ["--set", "seed=2"])
    if c["true_state_digest"] == a["true_state_digest"]:
        fail("a different seed gave the same plant noise")


@case()
def by_hand():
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


def lossy_command(argv, percent):
    """argv in a fresh network namespace (lo only, multicast on) that drops
    `percent` % of every incoming UDP packet (nftables; netem is not
    available on these kernels). The DDS repair must make up for it."""
    script = ("ip link set lo up && ip link set lo multicast on && nft add table inet loss"
              " && nft add chain inet loss in '{ type filter hook input priority 0; }'"
              f" && nft add rule inet loss in udp dport != 0 numgen random mod 100 '<' {int(percent)} drop"
              " && exec " + " ".join(shlex.quote(a) for a in argv))
    return ["unshare", "--net", "sh", "-c", script]


@case(cost=21)
def loss():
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


@case(labels=("multiprocess", "sanitizer"))
def asan_smoke():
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
