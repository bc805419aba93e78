#!/usr/bin/python3
"""Fuzzing harness of the scenario loader, `--set` and `resbed design` (issue 15).

    /usr/bin/python3 tools/fuzz_scenario.py --resbed BUILD/bin/resbed
        [--seed N] [--runs N] [--time-budget S] [--out DIR]
        [--timeout S] [--memory-mib M] [--modes file,set,design]
        [--step-grace S] [--no-minimize] [--minimize-budget S] [--source-dir DIR]

Each run takes one committed scenario (scenarios/*.yaml, tests/fixtures/good/*.yaml
under --source-dir, default the repository of this script), mutates it at the
YAML level (delete, duplicate and retype keys; huge and tiny numbers, NaN and
inf; deep nesting; anchors and aliases, self-referencing ones and alias bombs;
long strings; invalid UTF-8; NUL bytes; tags such as !!str; huge matrices
through {eye: N}; extends:/gains_file: to special files), or adds malformed
`--set` overrides, and runs

    resbed run MUTANT --transport inproc --out DIR [--set ...]    (modes file, set)
    resbed design MUTANT --out FILE [--set ...]                   (mode design)

in its own process group under an address-space limit (RLIMIT_AS,
--memory-mib, set in a preexec_fn) and a wall-time limit (--timeout). A
resbed built with AddressSanitizer (the asan preset) reserves terabytes of
address space for its shadow memory, so it runs instead under the
sanitizer's own resident-memory cap (ASAN_OPTIONS hard_rss_limit_mb, three
times --memory-mib for the shadow and the quarantine; allocator_may_return_null=1
so that an allocation too large still throws std::bad_alloc as it does
under RLIMIT_AS). Every outcome is classified:

    fine      exit 0; exit 1 or 2 with a message on stderr; a valid run still
              stepping after --step-grace seconds (stopped: the loader is done)
    finding   a signal (SIGSEGV, SIGABRT, ...); an uncaught C++ exception
              ("terminate called"); memory exhaustion (std::bad_alloc, out of
              memory, or killed at the limit); a hang (the wall-time limit
              reached before the first step); exit 1/2 without a message; any
              other exit code; a Python traceback; a sanitizer report
              (AddressSanitizer, LeakSanitizer, UndefinedBehaviorSanitizer)

A finding is minimised by delta debugging (ddmin over the top-level blocks,
then the lines of the mutant, then its overrides) while its class stays the
same, and written to --out as a corpus entry of tests/fixtures/fuzz/ (a
finding_NNN.yaml scenario whose paths are {{repo}} macros and a
finding_NNN.json descriptor, see tests/fuzz_corpus.py --help); copy both there
to keep the bug fixed. --out also gets findings.json (every finding) and the
table printed at the end.

Deterministic: the mutants of a seed are always the same (the outcomes may
still vary with the machine's speed near the time limit). The run count
(--runs) and the time budget (--time-budget) both bound a session; the default
(200 runs, 300 s) is a smoke run, a developer runs longer:

    /usr/bin/python3 tools/fuzz_scenario.py --resbed build/bin/resbed --runs 100000 --time-budget 3600 --seed 7

Exit code: 0 no finding, 1 findings (listed), 2 bad usage.
Standard library only (/usr/bin/python3).
"""
import argparse
import functools
import glob
import json
import os
import random
import re
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)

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


# --------------------------------------------------------------------------- YAML-level mutations (text based:
# no YAML library in the standard library, and the mutants must be allowed to
# be invalid YAML anyway)

KEY_LINE = re.compile(rb"^(?P<indent> *)(?P<dash>(?:- +)*)(?P<key>[A-Za-z_][A-Za-z0-9_]*|\"[^\"]*\"|'[^']*'): ?(?P<value>.*?)(?P<comment> +#.*)?$")
NUMBER = re.compile(rb"(?<![\w.])-?(?:\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?)(?![\w.])")
MATRIX_KEYS = {b"A", b"B", b"C", b"D", b"S", b"F", b"E", b"K", b"L", b"G", b"M", b"J", b"W", b"H", b"P", b"Q", b"R",
               b"adjacency", b"laplacian", b"D1", b"D2", b"Theta", b"x0", b"d0", b"z0", b"nominal"}
HUGE_NUMBERS = [b"1e308", b"-1e308", b"1.8e308", b"1e-320", b"4.9e-324", b"0", b"-0", b"-1", b"2147483648",
                b"4294967296", b"9223372036854775808", b"18446744073709551616", b"99999999999999999999",
                b"1" + b"0" * 400, b"0.1e99999", b"0x7fffffff", b"1_000", b"+5", b"007", b"1e", b"- 1"]
NAN_INF = [b".nan", b".NaN", b"nan", b".inf", b"-.inf", b"inf", b"-inf", b"+.inf", b"Infinity"]
TAGS = [b"!!str", b"!!int", b"!!float", b"!!bool", b"!!null", b"!!binary", b"!!map", b"!!seq", b"!!timestamp",
        b"!custom", b"!<tag:yaml.org,2002:str>", b"!!python/object:os.system", b"!"]
RETYPE_VALUES = [b"text", b"'0.5'", b"\"1\"", b"[1, 2]", b"{a: 1}", b"true", b"no", b"null", b"~", b"", b"[]", b"{}",
                 b"[[1, 2], [3]]", b"[[]]", b"-", b"|\n  block", b">-", b"? a", b"*undefined_alias", b"&anchor_only"]
MATRIX_VALUES = [b"{eye: 20000}", b"{eye: 100000}", b"{eye: 2147483648}", b"{eye: -1}", b"{eye: 0}", b"{eye: 2.5}",
                 b"{eye: 1e308}", b"{zeros: [100000, 100000]}", b"{zeros: [1, 4294967297]}", b"{zeros: [-1, 2]}",
                 b"{eye: 3, scale: 1e308}", b"{eye: 3, scale: .nan}", b"{diag: []}", b"{eye: 3, zeros: 3}",
                 b"{diag: [" + b", ".join([b"1"] * 5000) + b"]}", b"[" + b", ".join([b"[1]"] * 3000) + b"]"]


def alias_bomb(levels=9, width=9):
    """The "billion laughs" YAML: `levels` anchors, each a list of `width`
    aliases of the previous one (width^levels leaves in ~45*levels bytes)."""
    lines = [b"a0: &a0 [" + b",".join([b"x"] * width) + b"]"]
    for k in range(1, levels):
        lines.append(b"a%d: &a%d [" % (k, k) + b",".join([b"*a%d" % (k - 1)] * width) + b"]")
    return b"\n".join(lines) + b"\n"


def deep(n, kind):
    if kind == "list":
        return b"[" * n + b"]" * n
    return b"{a: " * n + b"1" + b"}" * n


def key_lines(lines):
    """Indices of the lines that hold a `key:`."""
    return [i for i, ln in enumerate(lines) if KEY_LINE.match(ln.rstrip(b"\r\n"))]


def block_end(lines, i):
    """End (exclusive) of the block of line i: the following lines indented
    deeper (or blank)."""
    ind = _indent(lines[i])
    j = i + 1
    while j < len(lines) and (not lines[j].strip() or _indent(lines[j]) > ind):
        j += 1
    return j


def _indent(line):
    m = re.match(rb"^( *)(- +)*", line)
    return len(m.group(0)) if m else 0


def set_value(line, value):
    """line with its value replaced (keeping indentation, dashes and key)."""
    m = KEY_LINE.match(line.rstrip(b"\r\n"))
    if not m:
        return line
    return m.group("indent") + m.group("dash") + m.group("key") + b": " + value + b"\n"


def key_paths(text):
    """[(line index, dotted --set path)] of the block-style keys of a YAML
    text (approximate: flow collections are not entered)."""
    stack = []  # (column of the children's keys, path); a list item's column is its key column - 0.5
    counters = {}
    out = []
    for i, ln in enumerate(text.split(b"\n")):
        m = KEY_LINE.match(ln)
        if not m or ln.lstrip().startswith(b"#"):
            continue
        col = len(m.group("indent")) + len(m.group("dash"))
        if m.group("dash"):
            while stack and stack[-1][0] >= col - 0.5:
                stack.pop()
            parent = stack[-1][1] if stack else ""
            n = counters.get(parent, -1) + 1
            counters[parent] = n
            stack.append((col - 0.5, "%s[%d]" % (parent, n)))
        else:
            while stack and stack[-1][0] >= col:
                stack.pop()
        parent = stack[-1][1] if stack else ""
        key = m.group("key").decode("utf-8", "replace").strip("\"'")
        path = parent + "." + key if parent else key
        out.append((i, path))
        if not m.group("value").strip():
            stack.append((col, path))
            counters.pop(path, None)
    return out


class Mutator:
    """Seeded YAML-level mutations of a scenario text (bytes)."""

    def __init__(self, rng, special):
        self.rng = rng
        self.special = special  # name -> absolute path of the special files of the work directory
        self.ops = [self.delete_key, self.duplicate_key, self.retype, self.number, self.nan_inf, self.deep,
                    self.alias, self.self_alias, self.alias_bomb, self.long_string, self.bad_utf8, self.nul,
                    self.tag, self.matrix, self.path, self.truncate, self.indent, self.swap_lines]

    def mutate(self, text):
        """(mutant, [descriptions]) with 1 to 3 mutations applied."""
        done = []
        for _ in range(self.rng.choice([1, 1, 1, 2, 3])):
            for _attempt in range(8):
                op = self.rng.choice(self.ops)
                got = op(text)
                if got is not None:
                    text, what = got
                    done.append(what)
                    break
        return text, done

    def _pick_key(self, lines, pred=None):
        idx = [i for i in key_lines(lines) if pred is None or pred(KEY_LINE.match(lines[i].rstrip(b"\r\n")))]
        return self.rng.choice(idx) if idx else None

    def _lines(self, text):
        return text.splitlines(keepends=True)

    def _with_value(self, text, value, what, pred=None):
        lines = self._lines(text)
        i = self._pick_key(lines, pred)
        if i is None:
            return None
        key = KEY_LINE.match(lines[i].rstrip(b"\r\n")).group("key").decode("utf-8", "replace")
        end = block_end(lines, i)
        lines[i:end] = [set_value(lines[i], value)]
        return b"".join(lines), "%s at line %d (%s)" % (what, i + 1, key)

    def delete_key(self, text):
        lines = self._lines(text)
        i = self._pick_key(lines)
        if i is None:
            return None
        end = block_end(lines, i)
        del lines[i:end]
        return b"".join(lines), "delete key at line %d" % (i + 1)

    def duplicate_key(self, text):
        lines = self._lines(text)
        i = self._pick_key(lines)
        if i is None:
            return None
        end = block_end(lines, i)
        lines[end:end] = lines[i:end]
        return b"".join(lines), "duplicate key at line %d" % (i + 1)

    def retype(self, text):
        return self._with_value(text, self.rng.choice(RETYPE_VALUES), "retype")

    def _numbers(self, text):
        return [m for m in NUMBER.finditer(text)
                if not text[:m.start()].rsplit(b"\n", 1)[-1].lstrip().startswith(b"#")]

    def number(self, text):
        nums = self._numbers(text)
        if not nums:
            return None
        m = self.rng.choice(nums)
        v = self.rng.choice(HUGE_NUMBERS)
        return text[:m.start()] + v + text[m.end():], "number %s -> %s" % (m.group(0).decode(), v.decode()[:20])

    def nan_inf(self, text):
        nums = self._numbers(text)
        if not nums:
            return None
        m = self.rng.choice(nums)
        v = self.rng.choice(NAN_INF)
        return text[:m.start()] + v + text[m.end():], "number %s -> %s" % (m.group(0).decode(), v.decode())

    def deep(self, text):
        n = self.rng.choice([63, 64, 65, 200, 1000, 10000, 100000])
        return self._with_value(text, deep(n, self.rng.choice(["list", "map"])), "nesting %d deep" % n)

    def alias(self, text):
        """An anchor on one value, aliased from another key (or a merge key)."""
        lines = self._lines(text)
        idx = [i for i in key_lines(lines) if KEY_LINE.match(lines[i].rstrip(b"\r\n")).group("value").strip()]
        if len(idx) < 2:
            return None
        a, b = self.rng.sample(idx, 2)
        ma = KEY_LINE.match(lines[a].rstrip(b"\r\n"))
        lines[a] = set_value(lines[a], b"&fz " + ma.group("value"))
        if self.rng.random() < 0.2:
            lines[b] = set_value(lines[b], b"*fz_undefined")
        elif self.rng.random() < 0.2:
            lines.insert(b, b" " * _indent(lines[b]) + b"<<: *fz\n")
        else:
            lines[b] = set_value(lines[b], b"*fz")
        return b"".join(lines), "alias line %d -> line %d" % (a + 1, b + 1)

    def self_alias(self, text):
        v = self.rng.choice([b"&s [1, *s]", b"&s {a: *s}", b"&s [[*s]]", b"&s [*s, *s, *s]"])
        return self._with_value(text, v, "self-referencing alias")

    def alias_bomb(self, text):
        levels = self.rng.choice([4, 6, 8, 9, 10])
        bomb = alias_bomb(levels)
        last = b"*a%d" % (levels - 1)
        got = self._with_value(text, last, "alias bomb 9^%d" % levels)
        if got is None:
            return None
        return bomb + got[0], got[1]

    def long_string(self, text):
        n = self.rng.choice([256, 4097, 30000, 100000, 1 << 20])
        c = self.rng.choice([b"x", b"*", b"(", b"\\\\", b"a-"])
        body = (c * n)[:n]
        lines = self._lines(text)
        links = [i for i, ln in enumerate(lines) if b"links:" in ln or b"name:" in ln]
        if links and self.rng.random() < 0.5:  # link selectors and names go through std::regex / identifiers
            i = self.rng.choice(links)
            prefix = self.rng.choice([b"measurement:", b"estimate:", b"actuation:", b""])
            lines[i] = set_value(lines[i], b"[\"" + prefix + body + b"\"]" if b"links" in lines[i] else b"\"" + body + b"\"")
            return b"".join(lines), "string of %d characters at line %d" % (n, i + 1)
        return self._with_value(text, b"\"" + body + b"\"", "string of %d characters" % n)

    def bad_utf8(self, text):
        junk = self.rng.choice([b"\xff", b"\xfe\xff", b"\xc3\x28", b"\xed\xa0\x80", b"\xf5\x80\x80\x80", b"\xc0\xaf",
                                b"\x80"])
        lines = self._lines(text)
        i = self._pick_key(lines)
        if i is None:
            return None
        m = KEY_LINE.match(lines[i].rstrip(b"\r\n"))
        where = self.rng.choice(["key", "value"])
        if where == "key":
            lines[i] = m.group("indent") + m.group("dash") + m.group("key") + junk + b": " + m.group("value") + b"\n"
        else:
            lines[i] = set_value(lines[i], m.group("value") + junk)
        return b"".join(lines), "invalid UTF-8 in the %s at line %d" % (where, i + 1)

    def nul(self, text):
        if self.rng.random() < 0.5:
            at = self.rng.randrange(len(text) + 1)
            return text[:at] + b"\x00" + text[at:], "NUL byte at offset %d" % at
        return self._with_value(text, b"\"a\\0b\"", "\\0 escape in a double-quoted value")

    def tag(self, text):
        lines = self._lines(text)
        i = self._pick_key(lines, lambda m: m.group("value").strip())
        if i is None:
            return None
        t = self.rng.choice(TAGS)
        m = KEY_LINE.match(lines[i].rstrip(b"\r\n"))
        lines[i] = set_value(lines[i], t + b" " + m.group("value"))
        return b"".join(lines), "tag %s at line %d" % (t.decode(), i + 1)

    def matrix(self, text):
        v = self.rng.choice(MATRIX_VALUES)
        return self._with_value(text, v, "matrix %s" % v.decode()[:30], lambda m: m.group("key") in MATRIX_KEYS)

    def path(self, text):
        target = self.rng.choice(["/dev/zero", "/dev/null", self.special["fifo"], self.special["dir"], "/",
                                  self.special["nonmap"], self.special["empty"], "a" * 300 + ".yaml",
                                  "\"x\\0y.yaml\"", "/proc/self/mem", "missing.yaml", "/etc/passwd",
                                  "\"" + "../" * 2000 + "x.yaml\"", self.special["self"]])
        key = self.rng.choice([b"extends", b"gains_file"])
        lines = self._lines(text)
        idx = [i for i in key_lines(lines) if KEY_LINE.match(lines[i].rstrip(b"\r\n")).group("key") == key]
        value = target.encode()
        if idx:
            lines[idx[0]] = set_value(lines[idx[0]], value)
        else:
            lines.insert(0, key + b": " + value + b"\n")
        return b"".join(lines), "%s: %s" % (key.decode(), target[:40])

    def truncate(self, text):
        if not text:
            return None
        at = self.rng.randrange(len(text))
        return text[:at], "truncated at byte %d" % at

    def indent(self, text):
        lines = self._lines(text)
        i = self._pick_key(lines)
        if i is None:
            return None
        d = self.rng.choice([-2, -1, 1, 2, 3])
        lines[i] = (b" " * d + lines[i]) if d > 0 else lines[i][min(-d, _indent(lines[i])):]
        return b"".join(lines), "indent %+d at line %d" % (d, i + 1)

    def swap_lines(self, text):
        lines = self._lines(text)
        if len(lines) < 2:
            return None
        a, b = self.rng.sample(range(len(lines)), 2)
        lines[a], lines[b] = lines[b], lines[a]
        return b"".join(lines), "swap lines %d and %d" % (a + 1, b + 1)


OVERRIDE_VALUES = [b"1e308", b"-1e308", b"1e-320", b".nan", b".inf", b"-1", b"0", b"99999999999999999999",
                   b"2147483648", b"&s [1, *s]", b"{eye: 100000}", b"{eye: 20000}", b"{zeros: [100000, 100000]}",
                   b"!!str 0.5", b"[", b"{", b"]", b"'", b"\"", b"*undefined", b"[[1, 2], [3]]", b"x" * 30000,
                   b"[" * 5000 + b"]" * 5000, b"{a: " * 2000 + b"1" + b"}" * 2000, b"", b"~", b"|", b"- a\n- b",
                   b"a: b: c", b"\xff\xfe", b"[\"measurement:" + b"x" * 30000 + b"\"]"]
BROKEN_OVERRIDES = ["noequals", "=5", "a..b=1", ".=1", "agents[=1", "agents[]=1", "agents[99999999999999999999].id=1",
                    "agents[-1].id=1", "agents.99999999999.id=1", "agents[1e3].id=1", "agents[0x10].id=1",
                    "attacks[0].links=[\"actuation:1->plant#2147483648\"]",
                    "attacks[0].links=[\"measurement:plant->99999999999\"]",
                    "attacks[0].links=[\"estimate:4294967296->1\"]",
                    "plant.A={eye: 100000}", "duration=&s [1, *s]", "lockstep.step_timeout=1e308",
                    "lockstep.step_timeout=1e10", "lockstep.step_timeout=-1", "lockstep.discovery_timeout=1e308",
                    "seed=18446744073709551616", "seed=-1", "step=1e-300", "duration=1e300",
                    "recording.every=4294967296", "a" + ".a" * 20000 + "=1", "agents[" + "9" * 5000 + "]=1",
                    "gains_file=/dev/zero", "extends=/dev/zero", "name=\xff"]


def random_overrides(rng, text):
    """1 to 3 --set overrides: a real key path with a hostile value, or a
    malformed override."""
    paths = [p for _, p in key_paths(text)] or ["duration"]
    out = []
    for _ in range(rng.choice([1, 1, 2, 3])):
        if rng.random() < 0.4:
            out.append(rng.choice(BROKEN_OVERRIDES))
        else:
            v = rng.choice(OVERRIDE_VALUES).decode("utf-8", "surrogateescape")
            out.append("%s=%s" % (rng.choice(paths), v))
    return out


# --------------------------------------------------------------------------- minimisation


def ddmin(items, still_fails, budget):
    """Zeller's delta debugging: a 1-minimal sublist of items for which
    still_fails(sublist) holds (items itself must fail). budget() -> False
    stops early with the smallest found so far."""
    n = 2
    while len(items) >= 2 and budget():
        chunk = max(1, len(items) // n)
        subsets = [items[i:i + chunk] for i in range(0, len(items), chunk)]
        reduced = False
        for k in range(len(subsets)):
            if not budget():
                return items
            complement = [x for j, s in enumerate(subsets) if j != k for x in s]
            if complement and still_fails(complement):
                items, n, reduced = complement, max(n - 1, 2), True
                break
        if not reduced:
            if n >= len(items):
                break
            n = min(len(items), 2 * n)
    return items


def top_blocks(text):
    """The text as a list of top-level blocks (a key line at indent 0 and
    its children; leading comments stay with the next block)."""
    blocks, cur = [], []
    for ln in text.splitlines(keepends=True):
        if cur and ln[:1] not in (b" ", b"\t", b"\n", b"\r", b"#", b"-", b"") and any(
                not c.lstrip().startswith(b"#") for c in cur):
            blocks.append(b"".join(cur))
            cur = []
        cur.append(ln)
    if cur:
        blocks.append(b"".join(cur))
    return blocks


def shape(text, overrides):
    """A minimised reproducer with names, numbers, comments and long runs
    abstracted: two findings of one shape are taken for one bug (e.g. a
    self-referencing alias under any key, any index beyond 2^64)."""
    t = text + b"\n" + b"\n".join(o.encode("utf-8", "surrogateescape") for o in overrides)
    t = re.sub(rb"(?m)#.*$", b"", t)
    t = re.sub(rb"[A-Za-z_][A-Za-z0-9_]*", b"k", t)
    t = re.sub(rb"\d+(?:\.\d+)?(?:[eE][-+]?\d+)?", b"0", t)
    t = re.sub(rb"\s+", b" ", t).strip()
    t = re.sub(rb"(.{1,3}?)\1{7,}", rb"\1\1\1...", t)
    return t[:400]


# --------------------------------------------------------------------------- the session


class Session:
    def __init__(self, args):
        self.args = args
        self.rng = random.Random(args.seed)
        self.start = time.monotonic()
        self.work = tempfile.mkdtemp(prefix="resbed-fuzz-")
        self.findings = []
        self.counts = {}
        self.runs = 0
        self.seen = set()
        self.reproducers = {}  # (mode, class, detail, shape of the minimised reproducer) -> finding id
        self._copy_sources()
        self.special = self._special_files()
        self.mutator = Mutator(self.rng, self.special)

    def _copy_sources(self):
        """Copies of scenarios/ (with gains/) and tests/fixtures/good/: a mutant
        is written beside its source, so that relative extends:/gains_file:
        still resolve, without touching the repository."""
        src = self.args.source_dir
        self.sources = []
        for rel in ("scenarios", os.path.join("tests", "fixtures", "good")):
            if not os.path.isdir(os.path.join(src, rel)):
                continue
            shutil.copytree(os.path.join(src, rel), os.path.join(self.work, "src", rel), symlinks=True)
            for f in sorted(glob.glob(os.path.join(src, rel, "*.yaml"))):
                self.sources.append(os.path.join(rel, os.path.basename(f)))
        if not self.sources:
            raise SystemExit("fuzz_scenario.py: no scenarios under %s (scenarios/*.yaml, tests/fixtures/good/*.yaml)" % src)
        self.design_sources = [s for s in self.sources
                               if re.search(rb"(?m)^design:", open(os.path.join(src, s), "rb").read())]

    def _special_files(self):
        sp = os.path.join(self.work, "special")
        os.makedirs(os.path.join(sp, "dir"))
        os.mkfifo(os.path.join(sp, "fifo"))
        with open(os.path.join(sp, "nonmap.yaml"), "w") as f:
            f.write("- 1\n- 2\n")
        open(os.path.join(sp, "empty.yaml"), "w").close()
        return {"fifo": os.path.join(sp, "fifo"), "dir": os.path.join(sp, "dir"),
                "nonmap": os.path.join(sp, "nonmap.yaml"), "empty": os.path.join(sp, "empty.yaml"),
                "self": "__mutant__.yaml"}

    def time_left(self):
        return self.args.time_budget - (time.monotonic() - self.start)

    def execute(self, mode, source, text, overrides):
        """Writes the mutant beside its source and runs it; (class, detail, outcome)."""
        folder = os.path.join(self.work, "src", os.path.dirname(source))
        path = os.path.join(folder, "__mutant__.yaml")
        with open(path, "wb") as f:
            f.write(text)
        out_dir = os.path.join(self.work, "out")
        shutil.rmtree(out_dir, ignore_errors=True)
        if mode == "design":
            argv = [self.args.resbed, "design", path, "--out", os.path.join(self.work, "gains.yaml")]
        else:
            argv = [self.args.resbed, "run", path, "--transport", "inproc", "--out", out_dir]
        for o in overrides:
            argv += ["--set", o]
        argv = [a.encode("utf-8", "surrogateescape") if isinstance(a, str) else a for a in argv]
        try:
            out = run_limited(argv, folder, self.args.timeout, self.args.memory_mib, step_grace=self.args.step_grace)
        except ValueError as exc:  # an argument with a NUL byte cannot be passed
            out = Outcome()
            out.code, out.stderr = 2, ("harness: %s" % exc).encode()
        cls, detail = classify(out, self.args.memory_mib)
        return cls, detail, out

    def one_run(self):
        modes = self.args.modes
        mode = self.rng.choice(modes)
        if mode == "design" and not self.design_sources:
            mode = "file"
        source = self.rng.choice(self.design_sources if mode == "design" else self.sources)
        text = open(os.path.join(self.args.source_dir, source), "rb").read()
        overrides, what = [], []
        if mode in ("file", "design") and (mode == "file" or self.rng.random() < 0.7):
            text, what = self.mutator.mutate(text)
        if mode == "set" or (mode == "design" and not what):
            overrides = random_overrides(self.rng, text)
            what = ["--set " + o[:60] for o in overrides]
        cls, detail, out = self.execute(mode, source, text, overrides)
        self.runs += 1
        self.counts[(cls, detail if cls != FINE else detail.split(",")[0])] = self.counts.get(
            (cls, detail if cls != FINE else detail.split(",")[0]), 0) + 1
        if self.args.verbose:
            print("run %4d %-6s %-45s %-18s %s | %s" % (self.runs, mode, source, cls, detail, "; ".join(what)[:100]))
        if cls != FINE:
            self.finding(mode, source, text, overrides, what, cls, detail, out)

    def finding(self, mode, source, text, overrides, what, cls, detail, out):
        key = (cls, detail, tuple(sorted(w.split(" at ")[0].split(" ")[0] for w in what)))
        rec = {"run": self.runs, "mode": mode, "source": source, "mutations": what, "class": cls, "detail": detail,
               "outcome": out.describe(), "seconds": round(out.seconds, 2), "maxrss_mib": out.maxrss_kib // 1024,
               "message": first_line(out.stderr), "overrides": overrides}
        if key in self.seen or len([f for f in self.findings if "reproducer" in f]) >= self.args.max_findings:
            rec["duplicate_of"] = next((f["id"] for f in self.findings if f.get("key") == list(map(str, key))), None)
            rec["id"] = "%03d" % (len(self.findings) + 1)
            self.findings.append(rec)
            return
        self.seen.add(key)
        rec["key"] = list(map(str, key))
        rec["id"] = "%03d" % (len(self.findings) + 1)
        if not self.args.no_minimize:
            text, overrides = self.minimise(mode, source, text, overrides, cls, detail)
            rec["minimised_bytes"] = len(text)
        rec["overrides"] = overrides
        sig = (mode, cls, detail, shape(text, overrides))
        if sig in self.reproducers:  # minimised to the shape of a reproducer already written
            rec["duplicate_of"] = self.reproducers[sig]
            self.findings.append(rec)
            return
        self.reproducers[sig] = rec["id"]
        rec["reproducer"] = self.write_reproducer(rec, mode, source, text, overrides)
        self.findings.append(rec)

    def minimise(self, mode, source, text, overrides, cls, detail):
        deadline = time.monotonic() + self.args.minimize_budget
        budget = lambda: time.monotonic() < deadline and self.time_left() > 0

        def same(t, o):
            c, d, _ = self.execute(mode, source, t, o)
            return c == cls and d == detail

        if text:
            blocks = ddmin(top_blocks(text), lambda bs: same(b"".join(bs), overrides), budget)
            text = b"".join(blocks)
            lines = ddmin(text.splitlines(keepends=True), lambda ls: same(b"".join(ls), overrides), budget)
            text = b"".join(lines)
        if len(overrides) > 1:
            overrides = ddmin(overrides, lambda o: same(text, o), budget)
        return text, overrides

    def write_reproducer(self, rec, mode, source, text, overrides):
        """finding_NNN.yaml and finding_NNN.json in --out, in the format of
        tests/fixtures/fuzz/ (paths rewritten to {{repo}}/{{tmp}} macros)."""
        os.makedirs(self.args.out, exist_ok=True)
        name = "finding_%s" % rec["id"]
        folder = os.path.dirname(source)
        special = {"fifo": [], "dir": [], "files": {}}
        fixed = text
        for key, p in self.special.items():
            if key == "self":
                continue
            macro = ("{{tmp}}/" + os.path.basename(p)).encode()
            if p.encode() in fixed:
                fixed = fixed.replace(p.encode(), macro)
                if key in ("fifo", "dir"):
                    special[key].append(os.path.basename(p))
                else:
                    special["files"][os.path.basename(p)] = open(p).read()
        fixed = fixed.replace(b"__mutant__.yaml", name.encode() + b".yaml")

        def absolute(m):  # a relative extends:/gains_file: resolves beside the original source
            value = m.group(2).split(b" #")[0].strip()
            if not value or value.startswith((b"/", b"{{", b"\"", b"'", b"&", b"*", b"!", b"[", b"{")):
                return m.group(0)
            return m.group(1) + b"{{repo}}/" + folder.encode() + b"/" + value
        fixed = re.sub(rb"(?m)^( *(?:extends|gains_file): *)(.*)$", absolute, fixed)
        with open(os.path.join(self.args.out, name + ".yaml"), "wb") as f:
            f.write(fixed)
        desc = {
            "description": "fuzz_scenario.py seed %d run %d (%s of %s): %s -> %s: %s"
                           % (self.args.seed, rec["run"], mode, source, "; ".join(rec["mutations"])[:300],
                              rec["class"], rec["detail"]),
            "issue": "15",
            "command": "design" if mode == "design" else "run",
            "scenario": name + ".yaml",
            "set": overrides,
            "expect": {"exit": 2, "file": ".+", "key": ".+"},
            "found": {"class": rec["class"], "detail": rec["detail"], "message": rec["message"]},
        }
        if special["fifo"] or special["dir"] or special["files"]:
            desc["special"] = {k: v for k, v in special.items() if v}
        with open(os.path.join(self.args.out, name + ".json"), "w") as f:
            json.dump(desc, f, indent=2)  # ASCII: an override's invalid UTF-8 is kept as \udcXX
            f.write("\n")
        return name

    def report(self):
        print("fuzz_scenario.py: seed %d, %d runs in %.0f s against %s" % (self.args.seed, self.runs,
                                                                           time.monotonic() - self.start, self.args.resbed))
        print("%-20s %-55s %s" % ("class", "detail", "runs"))
        for (cls, detail), n in sorted(self.counts.items(), key=lambda kv: (kv[0][0] == FINE, -kv[1])):
            print("%-20s %-55s %d" % (cls, detail[:55], n))
        if self.findings:
            print("\nfindings (%d; reproducers in %s):" % (len(self.findings), self.args.out))
            print("%-4s %-6s %-42s %-18s %-28s %s" % ("id", "mode", "source", "class", "detail", "mutations / reproducer"))
            for f in self.findings:
                print("%-4s %-6s %-42s %-18s %-28s %s" % (
                    f["id"], f["mode"], f["source"][-42:], f["class"], f["detail"][:28],
                    f.get("reproducer") or "duplicate of %s: %s" % (f.get("duplicate_of"), "; ".join(f["mutations"])[:60])))
        os.makedirs(self.args.out, exist_ok=True)
        with open(os.path.join(self.args.out, "findings.json"), "w") as f:
            json.dump({"seed": self.args.seed, "runs": self.runs, "resbed": self.args.resbed,
                       "counts": [{"class": c, "detail": d, "runs": n} for (c, d), n in sorted(self.counts.items())],
                       "findings": self.findings}, f, indent=2, default=str)
            f.write("\n")

    def close(self):
        shutil.rmtree(self.work, ignore_errors=True)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog="\n\n".join(__doc__.split("\n\n")[1:]))
    p.add_argument("--resbed", required=True, help="the resbed launcher to fuzz (any build)")
    p.add_argument("--seed", type=int, default=15, help="seed of the mutations (default 15)")
    p.add_argument("--runs", type=int, default=200, help="at most this many mutants (default 200)")
    p.add_argument("--time-budget", type=float, default=300.0, help="seconds for the whole session, minimisation "
                                                                    "included (default 300)")
    p.add_argument("--timeout", type=float, default=10.0, help="wall-time limit of one command in s (default 10)")
    p.add_argument("--memory-mib", type=int, default=1024, help="RLIMIT_AS of one command in MiB (default 1024)")
    p.add_argument("--step-grace", type=float, default=1.0,
                   help="stop a valid run this many s after its first step (default 1; the loader is done by then)")
    p.add_argument("--modes", default="file,set,design",
                   help="comma-separated: file (mutated scenario), set (--set overrides), design (resbed design)")
    p.add_argument("--out", default="fuzz-findings", help="directory of the reproducers (default ./fuzz-findings)")
    p.add_argument("--max-findings", type=int, default=20, help="minimise and write at most this many distinct findings")
    p.add_argument("--no-minimize", action="store_true", help="write the findings as found")
    p.add_argument("--minimize-budget", type=float, default=30.0, help="seconds of minimisation per finding (default 30)")
    p.add_argument("--source-dir", default=REPO, help="repository whose scenarios are mutated (default: this one)")
    p.add_argument("--verbose", action="store_true", help="one line per run")
    try:
        args = p.parse_args(argv)
    except SystemExit as exc:
        return 0 if exc.code == 0 else 2
    args.modes = [m.strip() for m in args.modes.split(",") if m.strip()]
    if not args.modes or any(m not in ("file", "set", "design") for m in args.modes):
        sys.stderr.write("fuzz_scenario.py: --modes takes file, set and/or design\n")
        return 2
    args.resbed = os.path.abspath(args.resbed)
    if not os.access(args.resbed, os.X_OK):
        sys.stderr.write("fuzz_scenario.py: --resbed %s is not an executable\n" % args.resbed)
        return 2
    args.out = os.path.abspath(args.out)
    session = Session(args)
    try:
        while session.runs < args.runs and session.time_left() > 0:
            session.one_run()
    except KeyboardInterrupt:
        print("fuzz_scenario.py: interrupted")
    finally:
        session.report()
        session.close()
    return 1 if session.findings else 0


if __name__ == "__main__":
    sys.exit(main())
