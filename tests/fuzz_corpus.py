#!/usr/bin/python3
"""Fuzz regression corpus of issue 15: every entry of tests/fixtures/fuzz/ must end
in exit 0, 1 or 2 with a message, within bounded time and memory.

    /usr/bin/python3 tests/fuzz_corpus.py --resbed BUILD/bin/resbed [--corpus DIR]
        [--seconds S] [--memory-mib M] [--only NAME,...] [--robustness-only] [--verbose]

An entry is a descriptor NAME.json in the corpus directory (every other file
there is data that descriptors name):

    {
      "issue": "15.2",                          the item of the issue it reproduces (15.N, 24.N)
      "description": "...",                     what it is, and what the baseline did
      "command": "run",                         run (default), design, sweep or reference
      "scenario": "self_alias.yaml",            relative to the corpus directory, or a macro path
      "set": ["description=&s [1, *s]"],        --set overrides
      "args": ["--realtime=0x10"],              further arguments, after the others
      "out": "{{tmp}}/out",                     the --out of run and sweep (default {{tmp}}/out)
      "env": {"HOME": "{{tmp}}/home"},          environment variables of the command
      "files": {"x.yaml": "text"},              written to {{tmp}} first (folders in a name are made)
      "special": {"fifo": ["a"], "dir": ["b"]}, FIFOs and directories made in {{tmp}} first
      "seconds": 20, "memory_mib": 1024,        limits of this entry (default --seconds, --memory-mib)
      "expect": {"exit": 2,                     the target outcome: exit code (or a list of them),
                 "file": "self_alias\\.yaml",   a line FILE:LINE: KEY: reason on stderr whose FILE
                 "key": ".+",                   and KEY match these regular expressions,
                 "message": "regex",            optional: a regex stderr must contain,
                 "not_message": "regex",        optional: a regex stderr must not contain,
                 "present": ["{{tmp}}/x"],      optional: paths that must exist afterwards,
                 "absent": ["{{tmp}}/y"]}       optional: paths that must not
    }

Macros, expanded in "scenario", "set" and "files", and in a corpus scenario
file that contains one (it is then run from an expanded copy in {{tmp}}):
{{tmp}} (the entry's own temporary directory), {{corpus}}, {{fixtures}}
(tests/fixtures), {{repo}} (the source tree), {{repeat:TEXT:N}} (TEXT N times),
{{range:A:B}} (A,A+1,...,B).

An entry runs as

    resbed run SCENARIO --transport inproc --out OUT [--set ...] [ARGS]
    resbed design SCENARIO --out {{tmp}}/gains.yaml [--set ...] [ARGS]
    resbed sweep SCENARIO --transport inproc --out OUT [--set ...] [ARGS]
    resbed reference SCENARIO --out OUT --quiet [--set ...] [ARGS]

from {{tmp}}, in its own process group, with RLIMIT_AS (memory_mib; for a
resbed built with AddressSanitizer the sanitizer's hard_rss_limit_mb instead,
see tools/fuzz_scenario.py) and a wall-time limit (seconds; the group is
killed at the limit), stdin from /dev/null. Verdicts:

    ok          the expected outcome
    VIOLATION   a sanitizer report, a signal, an uncaught C++ exception ("terminate called"),
                memory exhaustion (std::bad_alloc, ... under the limit), a hang
                (killed at the time limit), a Python traceback, exit 1/2 without
                a message, or any other exit code. Never acceptable.
    MISMATCH    exit 0, 1 or 2 with a message, but not the expected exit code or
                FILE:LINE: KEY line (with --robustness-only: counted as ok).

The table lists every entry; the exit code is 0 when every entry is ok, 1 on
any VIOLATION or MISMATCH, 2 on bad usage or a malformed descriptor. Entries
found by tools/fuzz_scenario.py (finding_NNN.json/.yaml) are added by copying
them here.

From CTest (to be added in tests/CMakeLists.txt once the C++ fixes land; the
baseline fails it):

    add_test(NAME fuzz_corpus
             COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/fuzz_corpus.py
                     --resbed $<TARGET_FILE:resbed>)
    set_tests_properties(fuzz_corpus PROPERTIES TIMEOUT 900 LABELS "unit;fuzz")

The worst case is the sum of the entries' limits (about 20 s each); a fixed
build takes a few seconds in all. Standard library only (/usr/bin/python3).
"""
import argparse
import glob
import json
import os
import re
import shutil
import stat
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(REPO, "tools"))
from limited_run import FINE, PROGRESS_RE, classify, first_line, run_limited  # noqa: E402

KNOWN_KEYS = {"issue", "description", "command", "scenario", "set", "args", "out", "env", "files", "special", "seconds",
              "memory_mib", "expect", "found"}


class BadEntry(Exception):
    """A malformed descriptor (exit code 2)."""


def expand(text, macros):
    text = re.sub(r"\{\{repeat:(.*?):(\d+)\}\}", lambda m: m.group(1) * int(m.group(2)), text, flags=re.S)
    text = re.sub(r"\{\{range:(\d+):(\d+)\}\}",
                  lambda m: ",".join(str(i) for i in range(int(m.group(1)), int(m.group(2)) + 1)), text)
    for k, v in macros.items():
        text = text.replace("{{%s}}" % k, v)
    return text


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            d = json.load(f)
    except (OSError, ValueError) as exc:
        raise BadEntry("%s: %s" % (os.path.basename(path), exc))
    if not isinstance(d, dict):
        raise BadEntry("%s: not a JSON object" % os.path.basename(path))
    unknown = set(d) - KNOWN_KEYS
    if unknown:
        raise BadEntry("%s: unknown keys %s" % (os.path.basename(path), ", ".join(sorted(unknown))))
    if not isinstance(d.get("scenario"), str) or not isinstance(d.get("expect"), dict):
        raise BadEntry("%s: needs \"scenario\" (a string) and \"expect\" (an object)" % os.path.basename(path))
    if d.get("command", "run") not in ("run", "design", "sweep", "reference"):
        raise BadEntry("%s: command must be run, design, sweep or reference" % os.path.basename(path))
    for key in ("set", "args"):
        if not isinstance(d.get(key, []), list):
            raise BadEntry("%s: %s must be a list" % (os.path.basename(path), key))
    exp = d["expect"]
    for key in ("file", "key", "message", "not_message"):
        if key in exp:
            try:
                re.compile(exp[key])
            except re.error as exc:
                raise BadEntry("%s: expect.%s: %s" % (os.path.basename(path), key, exc))
    return d


def prepare(entry, corpus, tmp, macros):
    """Creates the entry's files in tmp; returns the argv."""
    for name, text in (entry.get("files") or {}).items():
        os.makedirs(os.path.dirname(os.path.join(tmp, name)), exist_ok=True)
        with open(os.path.join(tmp, name), "wb") as f:
            f.write(expand(text, macros).encode("utf-8", "surrogateescape"))
    special = entry.get("special") or {}
    for name in special.get("fifo", []):
        os.mkfifo(os.path.join(tmp, name))
    for name in special.get("dir", []):
        os.makedirs(os.path.join(tmp, name))
    for name, text in (special.get("files") or {}).items():
        with open(os.path.join(tmp, name), "w") as f:
            f.write(expand(text, macros))
    scenario = expand(entry["scenario"], macros)
    if not os.path.isabs(scenario):
        scenario = os.path.normpath(os.path.join(corpus, scenario))
        try:
            st = os.stat(scenario)
        except OSError:
            raise BadEntry("scenario %s does not exist" % scenario)
        if stat.S_ISREG(st.st_mode):
            with open(scenario, "rb") as f:
                data = f.read()
            if b"{{" in data:  # macros: run an expanded copy
                scenario = os.path.join(tmp, os.path.basename(scenario))
                with open(scenario, "wb") as f:
                    f.write(expand(data.decode("utf-8", "surrogateescape"), macros).encode("utf-8", "surrogateescape"))
    overrides = [expand(s, macros) for s in entry.get("set", [])]
    out = expand(entry.get("out", "{{tmp}}/out"), macros)
    command = entry.get("command", "run")
    if command == "design":
        argv = ["design", scenario, "--out", os.path.join(tmp, "gains.yaml")]
    elif command == "reference":  # one process, no transport
        argv = ["reference", scenario, "--out", out, "--quiet"]
    else:
        argv = [command, scenario, "--transport", "inproc", "--out", out]
    for o in overrides:
        argv += ["--set", o]
    argv += [expand(a, macros) for a in entry.get("args", [])]
    return argv


def environment(entry, macros):
    """The command's environment: ours with the entry's "env" (None: ours)."""
    if not entry.get("env"):
        return None
    env = dict(os.environ)
    env.update({k: expand(v, macros) for k, v in entry["env"].items()})
    return env


MESSAGE_LINE = r"(?m)^(?:resbed(?: design)?: )?(?:.*/)?(?:{file}):(\d+): (?:{key}): \S"


def judge(entry, out, memory_mib, robustness_only, macros):
    """(verdict, why)."""
    cls, detail = classify(out, memory_mib)
    if cls != FINE:
        return "VIOLATION", "%s: %s" % (cls, detail)
    if robustness_only:
        return "ok", detail
    exp = entry["expect"]
    codes = exp.get("exit", 2)
    codes = codes if isinstance(codes, list) else [codes]
    err = out.stderr.decode("utf-8", "backslashreplace")
    if out.code not in codes:
        return "MISMATCH", "exit %d, expected %s" % (out.code, " or ".join(map(str, codes)))
    if out.code != 0 and ("file" in exp or "key" in exp):
        pattern = MESSAGE_LINE.format(file=exp.get("file", ".+"), key=exp.get("key", ".+"))
        if not re.search(pattern, err):
            return "MISMATCH", "no line FILE:LINE: KEY: with FILE ~ /%s/ and KEY ~ /%s/" % (
                exp.get("file", ".+"), exp.get("key", ".+"))
    if "message" in exp and not re.search(exp["message"], err):
        return "MISMATCH", "stderr lacks /%s/" % exp["message"]
    if "not_message" in exp and re.search(exp["not_message"], err):
        return "MISMATCH", "stderr has /%s/" % exp["not_message"]
    for path in exp.get("present", []):
        if not os.path.lexists(expand(path, macros)):
            return "MISMATCH", "%s does not exist" % expand(path, macros)
    for path in exp.get("absent", []):
        if os.path.lexists(expand(path, macros)):
            return "MISMATCH", "%s exists" % expand(path, macros)
    return "ok", detail


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog="\n\n".join(__doc__.split("\n\n")[1:]))
    p.add_argument("--resbed", required=True, help="the resbed launcher to test")
    p.add_argument("--corpus", default=os.path.join(HERE, "fixtures", "fuzz"), help="corpus directory (default tests/fixtures/fuzz)")
    p.add_argument("--seconds", type=float, default=20.0, help="default wall-time limit of an entry (default 20)")
    p.add_argument("--memory-mib", type=int, default=1024, help="default RLIMIT_AS of an entry in MiB (default 1024)")
    p.add_argument("--only", help="comma-separated entry names")
    p.add_argument("--robustness-only", action="store_true",
                   help="check only exit 0/1/2 with a message (no signal, exception, hang, memory exhaustion)")
    p.add_argument("--verbose", action="store_true", help="print the stderr of every entry that is not ok")
    try:
        args = p.parse_args(argv)
    except SystemExit as exc:
        return 0 if exc.code == 0 else 2
    resbed = os.path.abspath(args.resbed)
    if not os.access(resbed, os.X_OK):
        sys.stderr.write("fuzz_corpus.py: --resbed %s is not an executable\n" % resbed)
        return 2
    corpus = os.path.abspath(args.corpus)
    names = sorted(os.path.basename(f)[:-5] for f in glob.glob(os.path.join(corpus, "*.json")))
    if args.only:
        wanted = [n.strip() for n in args.only.split(",") if n.strip()]
        missing = [n for n in wanted if n not in names]
        if missing:
            sys.stderr.write("fuzz_corpus.py: no entry %s in %s\n" % (", ".join(missing), corpus))
            return 2
        names = wanted
    if not names:
        sys.stderr.write("fuzz_corpus.py: no *.json entries in %s\n" % corpus)
        return 2
    try:
        entries = {n: load(os.path.join(corpus, n + ".json")) for n in names}
    except BadEntry as exc:
        sys.stderr.write("fuzz_corpus.py: %s\n" % exc)
        return 2

    rows = []
    bad = 0
    print("fuzz corpus %s: %d entries against %s" % (corpus, len(names), resbed))
    header = ("entry", "issue", "cmd", "observed", "s", "MiB", "verdict", "why / first line of stderr")
    fmt = "%-28s %-5s %-9s %-22s %5s %5s %-9s %s"
    print(fmt % header)
    for name in names:
        e = entries[name]
        seconds = float(e.get("seconds", args.seconds))
        memory = int(e.get("memory_mib", args.memory_mib))
        with tempfile.TemporaryDirectory(prefix="resbed-fuzz-corpus-") as tmp:
            macros = {"tmp": tmp, "corpus": corpus, "fixtures": os.path.dirname(corpus), "repo": REPO}
            try:
                cmd = prepare(e, corpus, tmp, macros)
            except (BadEntry, OSError) as exc:
                sys.stderr.write("fuzz_corpus.py: %s: %s\n" % (name, exc))
                return 2
            out = run_limited([resbed] + cmd, tmp, seconds, memory, env=environment(e, macros))
            verdict, why = judge(e, out, memory, args.robustness_only, macros)  # before tmp goes: present/absent
        if verdict != "ok":
            bad += 1
        msg = why if verdict != "ok" else first_line(out.stderr, 70)
        if verdict != "ok":
            msg += " | " + (first_line(out.stderr, 90) or "(no stderr)")
        print(fmt % (name[:28], e.get("issue", "")[:5], e.get("command", "run"), out.describe()[:22],
                     "%.1f" % out.seconds, out.maxrss_kib // 1024, verdict, msg))
        if args.verbose and verdict != "ok":
            lines = [ln for ln in out.stderr.decode("utf-8", "backslashreplace").splitlines()
                     if not PROGRESS_RE.search(ln.encode("utf-8", "surrogateescape"))]
            for line in lines[:6]:
                print("        | " + line[:200])
        rows.append((name, verdict))
    print("%d of %d entries ok, %d violation(s), %d mismatch(es)" % (
        len(rows) - bad, len(rows), sum(v == "VIOLATION" for _, v in rows), sum(v == "MISMATCH" for _, v in rows)))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
