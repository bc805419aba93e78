"""Running one command under limits, and what its outcome means (tools/fuzz_scenario.py,
tests/fuzz_corpus.py and the sanitizer smoke case use it).

run_limited() runs argv in its own process group under an address-space
limit (RLIMIT_AS) or, for a program built with AddressSanitizer, the
sanitizer's resident-memory cap, a file-size limit and a wall-time limit,
and stops a valid run once it is stepping; classify() calls the outcome
fine or a finding (a signal, an uncaught exception, memory exhaustion, a
hang, a sanitizer report, exit 1/2 without a message, ...). Standard library only.
"""
import functools
import os
import re
import resource
import signal
import subprocess
import tempfile
import time

# --------------------------------------------------------------------------- running one command under limits

PROGRESS_RE = re.compile(rb"\[[#.]{8,}\]\s+[\d.]+%")  # the launcher's progress line: the run is stepping
MEMORY_RE = re.compile(rb"bad_alloc|out of memory|Cannot allocate memory|std::length_error|rss limit exhausted", re.I)
SANITIZER_RE = re.compile(rb"ERROR: (?:AddressSanitizer|LeakSanitizer)|runtime error:|"
                          rb"SUMMARY: (?:AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer)")
TERMINATE_RE = re.compile(rb"terminate called|what\(\):")
OUTPUT_CAP = 1 << 16  # bytes of stdout/stderr kept per run


class Outcome:
    """What one command did: exit code or signal, output, time, memory."""

    def __init__(self):
        self.code = None        # exit code, or None if killed by a signal
        self.signal = None      # signal number
        self.timed_out = False  # the harness killed it at the wall-time limit
        self.stepping = False   # the run had started its steps (progress line seen)
        self.stopped = False    # the harness stopped a stepping run after --step-grace
        self.stdout = b""
        self.stderr = b""
        self.seconds = 0.0
        self.maxrss_kib = 0

    def describe(self):
        if self.stopped:
            return "stopped while stepping"
        if self.timed_out:
            return "killed at the time limit"
        if self.signal is not None:
            return "signal %s" % signal_name(self.signal)
        return "exit %d" % self.code


def signal_name(num):
    try:
        return signal.Signals(num).name
    except ValueError:
        return str(num)


@functools.lru_cache(maxsize=None)
def is_sanitized(binary):
    """True when the executable carries AddressSanitizer (its runtime's entry
    point is named in the file, linked dynamically or statically); read once
    per path."""
    try:
        with open(binary, "rb") as f:
            return b"__asan_init" in f.read()
    except OSError:
        return False


def sanitizer_env(env, memory_mib):
    """env (or os.environ) with ASAN_OPTIONS extended by the resident-memory
    cap that replaces RLIMIT_AS under AddressSanitizer."""
    env = dict(os.environ if env is None else env)
    caps = "allocator_may_return_null=1"
    if memory_mib:
        caps += ":hard_rss_limit_mb=%d" % (3 * memory_mib)
    env["ASAN_OPTIONS"] = (env["ASAN_OPTIONS"] + ":" if env.get("ASAN_OPTIONS") else "") + caps
    return env


def _limits(memory_mib, file_mib, address_space=True):
    def apply():
        if memory_mib and address_space:
            lim = memory_mib << 20
            resource.setrlimit(resource.RLIMIT_AS, (lim, lim))
        if file_mib:
            lim = file_mib << 20
            resource.setrlimit(resource.RLIMIT_FSIZE, (lim, lim))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))  # no core files from the crashes we look for
    return apply


def _tail(path):
    try:
        with open(path, "rb") as f:
            data = f.read(OUTPUT_CAP + 1)
    except OSError:
        return b""
    return data[:OUTPUT_CAP] + (b"\n[... output cut ...]\n" if len(data) > OUTPUT_CAP else b"")


class ProgressScan:
    """Watches a growing stderr file for the launcher's progress line,
    reading only what is new (the line may follow a label of megabytes)."""

    def __init__(self, path):
        self.path, self.offset, self.carry, self.found = path, 0, b"", False

    def seen(self):
        if self.found:
            return True
        try:
            with open(self.path, "rb") as f:
                f.seek(self.offset)
                while not self.found:
                    data = f.read(1 << 20)
                    if not data:
                        break
                    self.offset += len(data)
                    chunk = self.carry + data
                    self.found = bool(PROGRESS_RE.search(chunk))
                    self.carry = chunk[-64:]
        except OSError:
            pass
        return self.found


def run_limited(argv, cwd, seconds, memory_mib, file_mib=1024, step_grace=None, env=None):
    """Runs argv in its own session (process group) with RLIMIT_AS =
    memory_mib MiB (under AddressSanitizer: hard_rss_limit_mb, see
    sanitizer_env) and RLIMIT_FSIZE = file_mib MiB, stdin from /dev/null,
    output to files (so that a chatty child cannot fill our memory). Kills
    the group with SIGKILL at `seconds`, or `step_grace` seconds after the
    launcher's first progress line when step_grace is not None. Returns an
    Outcome (with the peak RSS from wait4)."""
    out = Outcome()
    sanitized = is_sanitized(argv[0])
    if sanitized:
        env = sanitizer_env(env, memory_mib)
    with tempfile.TemporaryDirectory(prefix="resbed-fuzz-io-") as io_dir:
        so_path, se_path = os.path.join(io_dir, "stdout"), os.path.join(io_dir, "stderr")
        with open(so_path, "wb") as so, open(se_path, "wb") as se, open(os.devnull, "rb") as devnull:
            start = time.monotonic()
            proc = subprocess.Popen(argv, cwd=cwd, stdin=devnull, stdout=so, stderr=se, env=env,
                                    start_new_session=True,
                                    preexec_fn=_limits(memory_mib, file_mib, address_space=not sanitized))
            stepping_since = None
            status = rusage = None
            scan = ProgressScan(se_path)
            while True:
                pid, status, rusage = os.wait4(proc.pid, os.WNOHANG)
                if pid:
                    break
                now = time.monotonic()
                if step_grace is not None and stepping_since is None and scan.seen():
                    stepping_since = now
                    out.stepping = True
                if now - start > seconds or (stepping_since is not None and now - stepping_since > step_grace):
                    out.timed_out = now - start > seconds and stepping_since is None
                    out.stopped = not out.timed_out
                    _kill_group(proc.pid)
                    _, status, rusage = os.wait4(proc.pid, 0)
                    break
                time.sleep(0.01 if now - start < 1 else 0.05)
            out.seconds = time.monotonic() - start
            proc.returncode = os.waitstatus_to_exitcode(status)  # reaped by wait4: tell Popen
            _kill_group(proc.pid)  # anything the command left behind in its group
        out.stdout, out.stderr = _tail(so_path), _tail(se_path)
        if not out.stepping and scan.seen():
            out.stepping = True
    if os.WIFSIGNALED(status):
        out.signal = os.WTERMSIG(status)
    else:
        out.code = os.WEXITSTATUS(status)
    out.maxrss_kib = rusage.ru_maxrss if rusage else 0
    return out


def _kill_group(pgid):
    try:
        os.killpg(pgid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


FINE = "fine"


def classify(out, memory_mib):
    """(class, detail). class FINE for the outcomes the issue allows, else
    one of: sanitizer, signal, uncaught-exception, memory, hang,
    silent-exit, bad-exit-code, traceback."""
    err = out.stderr
    report = SANITIZER_RE.search(err)
    if report:
        return "sanitizer", err[report.start():].split(b"\n", 1)[0].decode("utf-8", "replace")[:200]
    if out.stopped:
        return FINE, "valid run, stopped while stepping"
    if MEMORY_RE.search(err) or (out.signal == signal.SIGKILL and not out.timed_out):
        m = MEMORY_RE.search(err)
        return "memory", (m.group(0).decode() if m else "killed") + " under a %d MiB limit" % memory_mib
    if out.timed_out:
        return "hang", "no exit and no step within the time limit"
    if TERMINATE_RE.search(err):
        m = re.search(rb"instance of '([^']+)'", err)
        return "uncaught-exception", m.group(1).decode("utf-8", "replace") if m else "terminate called"
    if b"Traceback (most recent call last)" in err:
        return "traceback", "Python traceback"
    if out.signal is not None:
        return "signal", signal_name(out.signal)
    if out.code == 0:
        return FINE, "exit 0"
    if out.code in (1, 2):
        if not err.strip():
            return "silent-exit", "exit %d without a message" % out.code
        return FINE, "exit %d with a message" % out.code
    return "bad-exit-code", "exit %d" % out.code


def first_line(data, limit=160):
    """The first line of output that is not the launcher's progress display."""
    for line in data.decode("utf-8", "backslashreplace").splitlines():
        if line.strip() and not PROGRESS_RE.search(line.encode("utf-8", "surrogateescape")):
            return line.strip()[:limit]
    return ""

