"""What every chapter's results script (chapters/chN/chN_results.py) shares:

* Check: an acceptance check or a claim, with its verdict and evidence;
* seed_table: a check over many seeds, "holds in k of n, median, range";
* md_table / cell: Markdown tables;
* RESULTS.md blocks: `--write-results` replaces the generated blocks of the
  chapter's RESULTS.md (the prose around them is kept; a table is never
  pasted by hand);
* the command line they share (`--markdown`, `--check`, `--write-results`)
  and how a script ends (exit 0, 1 when --check fails, 2 on bad input).
"""
import math
import os
import re
import statistics
import sys

from .run import RunError


class Check:
    """An acceptance check or a claim. `ok` is its verdict (True, False, or
    None: not decided, e.g. the runs it needs are absent); `value` the
    measured evidence as text; `metric` a number for seed tables (the
    distance to the threshold, a ratio, ...) with its `unit`; `run` the
    scenario it is about, `cid` a short id (A1, R2)."""

    def __init__(self, name, ok, value="", metric=None, unit="", run=None, cid=None):
        self.name, self.ok, self.value = name, ok, value
        self.metric, self.unit, self.run, self.cid = metric, unit, run, cid

    def __repr__(self):
        return "Check(%r, %r, %r)" % (self.cid or self.name, self.ok, self.value)

    @property
    def verdict(self):
        return "yes" if self.ok else ("—" if self.ok is None else "**no**")

    @property
    def result(self):
        return "pass" if self.ok else ("not run" if self.ok is None else "**FAIL**")


def failed(checks):
    """The checks that do not pass (a check that could not be decided fails)."""
    return [c for c in checks if not c.ok]


def cell(text):
    """A Markdown table cell: | escaped (an escaped one kept), no line breaks."""
    return re.sub(r"(?<!\\)\|", r"\\|", str(text)).replace("\n", " ")


def md_table(header, rows):
    """Markdown table lines; cells are escaped."""
    out = ["| " + " | ".join(cell(h) for h in header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(cell(c) for c in r) + " |" for r in rows]
    return out


def fmt_metric(x):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    if isinstance(x, float) and math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return f"{x:.3g}"


def seed_table(results, title_column="acceptance check"):
    """results: {check name: [(seed, Check), ...]} -> (Markdown lines, the
    names that fail in some seed with those seeds). One row per check: in how
    many seeds it holds, its metric's unit, median and range."""
    lines = md_table([title_column, "holds in", "metric", "median", "range"], [])
    failing = []
    for name, res in results.items():
        held = sum(1 for _, c in res if c.ok)
        metrics = [c.metric for _, c in res if c.metric is not None and not math.isnan(c.metric)]
        med = statistics.median(metrics) if metrics else None
        lo, hi = (min(metrics), max(metrics)) if metrics else (None, None)
        lines.append("| %s | %d/%d | %s | %s | [%s, %s] |" % (cell(name), held, len(res), cell(res[0][1].unit),
                                                           fmt_metric(med), fmt_metric(lo), fmt_metric(hi)))
        if held < len(res):
            failing.append((name, [seed for seed, c in res if not c.ok]))
    return lines, failing


def sweep_sets(sweep, role_of, seeds=None):
    """{cell: [(seed, members, why)]}: per grid cell (in plan order) and seed
    the runs of one set, opened: members = {role: RunDir}, with role_of(scenario
    name) -> role (None: not in a set). `why` says why the set cannot be
    evaluated (a member failed or was not run), else None."""
    groups = {}
    for r in sweep.runs(seeds):
        role = role_of(r.scenario)
        if role:
            groups.setdefault(r.cell, {}).setdefault(r.seed, {})[role] = r
    out = {}
    for cell, by_seed in groups.items():
        for seed in sorted(by_seed, key=lambda s: (not isinstance(s, int), s if isinstance(s, int) else str(s))):
            members, why = {}, None
            for role, r in by_seed[seed].items():
                if r.status != "ok":
                    why = "%s: %s: %s" % (r.dir, r.status, r.failure)
                    break
                try:
                    members[role] = r.open()
                except RunError as exc:
                    why = str(exc)
                    break
            out.setdefault(cell, []).append((seed, members, why))
    return out


# --------------------------------------------------------------------------- RESULTS.md

BEGIN = "<!-- BEGIN generated: %s"
END = "<!-- END generated: %s -->"


def block_re(key):
    return re.compile(r"^(<!-- BEGIN generated: %s\b[^\n]*-->\n)(.*?)^(<!-- END generated: %s -->)"
                      % (re.escape(key), re.escape(key)), re.S | re.M)


def block_keys(text):
    return re.findall(r"^<!-- BEGIN generated: ([A-Za-z][\w.-]*)", text, re.M)


def read_block(text, key):
    """The generated text of block `key`, or None."""
    m = block_re(key).search(text)
    return m.group(2) if m else None


def replace_blocks(text, blocks, generator):
    """text with the body of every block in `blocks` ({key: text}) replaced;
    RunError naming a key whose markers are missing."""
    for key, body in blocks.items():
        rx = block_re(key)
        if not rx.search(text):
            raise RunError("no block %r in the results file (expected a line '%s (%s) -->' and '%s')"
                           % (key, BEGIN % key, generator, END % key))
        head = "%s (%s; do not edit) -->\n" % (BEGIN % key, generator)
        text = rx.sub(lambda m: head + body.rstrip("\n") + "\n" + m.group(3), text, count=1)
    return text


def write_results(path, blocks, generator):
    """Replaces the blocks of the file `path` whose inputs were given (the
    others are kept as they are) and reports which on stderr."""
    with open(path) as f:
        text = f.read()
    new = replace_blocks(text, blocks, generator)
    with open(path, "w") as f:
        f.write(new)
    kept = [k for k in block_keys(text) if k not in blocks]
    shown = os.path.relpath(path)
    sys.stderr.write("%s: wrote %s%s\n" % (path if shown.startswith("..") else shown, ", ".join(blocks) or "no block",
                                           "; kept (no input given): " + ", ".join(kept) if kept else ""))


def claims_block(claims):
    """The `claims` block every chapter's RESULTS.md has, which
    tools/results_index.py collects into docs/results.md: one row per claim of
    the thesis (claim Checks, claim_row) with its verdict and evidence."""
    return "\n".join(md_table(["claim", "verdict", "evidence"], [claim_row(c) for c in claims])) + "\n"


def claim_row(c):
    """[claim, verdict, evidence] of a claim Check: ok True -> holds, False ->
    does not hold, None -> not decided; a `unit` overrides the verdict text
    (e.g. "holds only with the VARIANT")."""
    verdict = c.unit or ("holds" if c.ok else ("not decided" if c.ok is None else "does not hold"))
    return [c.name, verdict, c.value]


# --------------------------------------------------------------------------- the command line


def add_output_arguments(ap, results_file):
    ap.add_argument("--markdown", help="also write the Markdown to this file")
    ap.add_argument("--check", action="store_true", help="exit 1 if an acceptance check fails")
    ap.add_argument("--write-results", nargs="?", const=results_file, metavar="FILE",
                    help="replace the generated blocks of the chapter's results file (default %s) whose inputs "
                         "are given; the other blocks and the prose are kept" % os.path.relpath(results_file))


def finish(prog, text, failures, args):
    """Prints text (and writes --markdown); returns the exit code: 1 when
    --check and some check failed (named on stderr), else 0."""
    sys.stdout.write(text if text.endswith("\n") else text + "\n")
    if getattr(args, "markdown", None):
        with open(args.markdown, "w") as f:
            f.write(text if text.endswith("\n") else text + "\n")
    if getattr(args, "check", False) and failures:
        sys.stderr.write("%s: acceptance checks failed: %s\n" % (prog, "; ".join(failures)))
        return 1
    return 0


def main_guard(prog, fn):
    """fn() -> exit code; a RunError or OSError (bad input) is exit 2 with
    its message."""
    try:
        return fn()
    except (RunError, OSError) as exc:
        sys.stderr.write("%s: %s\n" % (prog, exc))
        return 2
