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

The runner under limits and its classification are tools/limited_run.py, the
mutations tools/fuzz_mutations.py.

Exit code: 0 no finding, 1 findings (listed), 2 bad usage.
Standard library only (/usr/bin/python3).
"""
import argparse
import glob
import json
import os
import random
import re
import shutil
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
from fuzz_mutations import Mutator, random_overrides  # noqa: E402
from limited_run import FINE, Outcome, classify, first_line, run_limited  # noqa: E402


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
