#!/usr/bin/python3
"""resbed report: figures and tables of one or several run directories.

    /usr/bin/python3 tools/report.py RUN_DIR... [--out DIR] [--labels a,b,...]
                                     [--title T] [--json]
                                     [--error-scale log|linear]

Reads what `resbed run` leaves in a run directory (summary.json,
scenario.yaml, traces/*.csv) and writes PNG figures, report.md, report.html
and, with --json, report.json (docs/report.md describes every file).

The MSE is recomputed from the traces with the definition of
core/include/resbed/run_summary.hpp,
    mse(t_k) = (1/N) sum_i ||x(t_k) - xhat_i(t_k)||^2,
(x = plant state without the disturbance, xhat_i = first n_x entries of agent
i's estimate, rows compared until the first step on which a trace has no row)
and compared with summary.json; a disagreement is reported in the table.

Exit codes: 0 report written, 2 bad input (a path that is not a run
directory, bad options), 3 numpy/matplotlib missing.
Needs only the standard library, numpy and matplotlib (Agg backend).
"""
import argparse
import csv
import html
import io
import json
import math
import os
import re
import stat
import sys
import warnings

try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as exc:  # pragma: no cover - depends on the interpreter
    sys.stderr.write("report.py: needs numpy and matplotlib (%s); run it with /usr/bin/python3 "
                     "(Debian: apt-get install python3-numpy python3-matplotlib)\n" % exc)
    sys.exit(3)

# Internals columns with a dedicated figure (eps_hat and event have theirs
# too); every column no dedicated figure drew goes to the generic one.
# Signal/threshold pairs come from the roles the agents declare
# (summary.json agents[].internal_columns: a threshold names the signal it
# bounds, a flag the threshold whose figure it shades); these are the titles
# of the known pairs, and the pairs of run directories written before roles
# were recorded.
PAIR_TITLES = {
    "threshold": ("residue", "residue ||r_i|| vs threshold beta (alarm shaded)"),
    "varpi": ("trigger", "event trigger: ||mu_i||^2 vs threshold varpi (DoS mode shaded)"),
}
LEGACY_PAIRS = [("residue", "threshold", "alarm"), ("mu_sq", "varpi", "dos_mode")]


def pair_figures(run):
    """(figure suffix, signal, threshold, shading column, title) for every
    threshold column of the run's agents."""
    declared = []
    for a in run.summary.get("agents", []) or []:
        cols = a.get("internal_columns") if isinstance(a, dict) else None
        if isinstance(cols, list):
            declared.extend(c for c in cols if isinstance(c, dict) and isinstance(c.get("name"), str))
    pairs = []
    if declared:
        for c in declared:
            if c.get("role") != "threshold" or not isinstance(c.get("paired_with"), str):
                continue
            shade = next((f["name"] for f in declared if f.get("role") == "flag" and f.get("paired_with") == c["name"]), None)
            pairs.append((c["paired_with"], c["name"], shade))
    else:
        pairs = LEGACY_PAIRS
    out, seen = [], set()
    for signal, threshold, shade in pairs:
        if threshold in seen:
            continue
        seen.add(threshold)
        suffix, title = PAIR_TITLES.get(threshold, (threshold, "%s vs threshold %s%s" % (
            signal, threshold, " (%s shaded)" % shade if shade else "")))
        out.append((suffix, signal, threshold, shade, title))
    return out
AGENT_KEYS_FIRST = ["id", "transmissions", "periodic_equivalent", "min_inter_event_s", "blocked",
                    "epsilon_hat_final", "detection_times_s", "false_alarms"]
DIGEST_KEYS = ["trace_digest", "true_state_digest", "attack_log_digest"]


class InputError(Exception):
    """A path or option that makes the report impossible (exit code 2)."""


# --------------------------------------------------------------------------- formatting


def fmt(v):
    """%.4g for numbers, '-' for missing, lists comma-joined."""
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return "%.4g" % float(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(fmt(x) for x in v) + "]" if v else "[]"
    if isinstance(v, dict):
        return ", ".join("%s: %s" % (k, fmt(x)) for k, x in v.items())
    return str(v)


def md_cell(v):
    return fmt(v).replace("|", "\\|").replace("\n", " ")


def md_table(header, rows):
    out = ["| " + " | ".join(md_cell(h) for h in header) + " |",
           "|" + "|".join("---" for _ in header) + "|"]
    for r in rows:
        out.append("| " + " | ".join(md_cell(c) for c in r) + " |")
    return "\n".join(out)


def json_number(v):
    """JSON cannot hold nan/inf: they become null."""
    if isinstance(v, (float, np.floating)):
        return float(v) if math.isfinite(float(v)) else None
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, dict):
        return {k: json_number(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [json_number(x) for x in v]
    return v


def safe_name(label):
    return re.sub(r"[^A-Za-z0-9._-]+", "_", label).strip("_") or "run"


# --------------------------------------------------------------------------- reading
#
# A run directory may be anything (issue 15: a killed run, a full disk, a
# hand-edited or corrupted file). Every reader below returns its data or a
# problem that names the file, and never raises for bad content: a malformed
# directory becomes a row with its errors. Limits (docs/report.md):

MAX_JSON_BYTES = 16 << 20      # summary.json
MAX_YAML_BYTES = 16 << 20      # scenario.yaml
MAX_TRACE_BYTES = 256 << 20    # each traces/*.csv
MAX_JSON_DEPTH = 64            # nesting of summary.json (the run writes 4)
MAX_JSON_INT = 2 ** 63         # integers of summary.json are in (-2^63, 2^63)
MAX_AGENT_ID = 2 ** 31 - 1
MAX_SUBPLOTS = 32              # per figure; further coordinates/columns are not drawn
MAX_FIGURE_TEXT = 80           # characters of a name in a figure title or legend


class Unreadable(Exception):
    """A file of a run directory that cannot be used; the message names it."""


def read_text(path, rel, limit):
    """The text of the regular file `path` (shown as `rel`), or None if it
    does not exist. Raises Unreadable for a directory, a FIFO, a device, a
    file over `limit` bytes, an OS error, bytes that are not UTF-8 or a NUL
    byte. Special files are never opened, so a FIFO cannot block."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        if os.path.islink(path):
            raise Unreadable("%s is a dangling symbolic link" % rel)
        return None
    except OSError as exc:
        raise Unreadable("%s: cannot read: %s" % (rel, exc.strerror or exc))
    if stat.S_ISDIR(st.st_mode):
        raise Unreadable("%s is a directory, not a file" % rel)
    if not stat.S_ISREG(st.st_mode):
        raise Unreadable("%s is not a regular file (a FIFO, socket or device)" % rel)
    if st.st_size > limit:
        raise Unreadable("%s is %d bytes, more than the limit of %d" % (rel, st.st_size, limit))
    try:
        with open(path, "rb") as f:
            data = f.read(limit + 1)
    except OSError as exc:
        raise Unreadable("%s: cannot read: %s" % (rel, exc.strerror or exc))
    if len(data) > limit:
        raise Unreadable("%s is more than the limit of %d bytes" % (rel, limit))
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise Unreadable("%s:%d: not UTF-8 text (byte 0x%02x at offset %d)" % (rel, line, data[exc.start], exc.start))
    nul = text.find("\0")
    if nul >= 0:
        raise Unreadable("%s:%d: a NUL byte (offset %d)" % (rel, text.count("\n", 0, nul) + 1, nul))
    return text


def to_float(cell):
    """(value, why): a CSV cell as a float, and None or why it is not one:
    not a number, or a finite literal out of the double range (a huge
    integer), which is inf."""
    try:
        v = float(cell)
    except ValueError:
        return float("nan"), "is not a number"
    if math.isinf(v) and "inf" not in cell.lower():
        return v, "is out of the double range"
    return v, None


class Trace:
    """A numeric trace `step,time,<columns>...`: header (list) and data (rows
    x columns float array), plus the problems found reading it."""

    def __init__(self, header, data, problems):
        self.header, self.data, self.problems = header, data, problems

    def __iter__(self):  # header, data = trace
        return iter((self.header, self.data))

    def __getitem__(self, k):  # trace[0] is the header, trace[1] the data
        return (self.header, self.data)[k]


def csv_rows(text, rel):
    """The rows of a CSV text; Unreadable on a malformed file (a field over
    the csv module's limit, ...)."""
    try:
        return list(csv.reader(io.StringIO(text, newline="")))
    except csv.Error as exc:
        raise Unreadable("%s: not CSV: %s" % (rel, exc))


def read_csv(path, rel):
    """A Trace, or None if the file does not exist. Raises Unreadable when
    the file cannot be used at all (see read_text; empty; a header that does
    not start with step,time; no complete row). Cells that are not numbers
    become nan and rows with fewer cells than the header are skipped; both
    are listed in Trace.problems, except a short last row (the run was cut
    while writing it)."""
    text = read_text(path, rel, MAX_TRACE_BYTES)
    if text is None:
        return None
    rows = csv_rows(text, rel)
    if not rows:
        raise Unreadable("%s is empty" % rel)
    header = [h.strip() for h in rows[0]]
    if header[:2] != ["step", "time"]:
        raise Unreadable("%s: the header must start with step,time (got %s)" % (rel, ",".join(header[:4])[:80]))
    problems = []
    data = []
    short = []
    bad_cells = 0
    first_bad = None
    body = [(n + 2, cells) for n, cells in enumerate(rows[1:]) if cells]
    for k, (line, cells) in enumerate(body):
        if len(cells) < len(header):
            short.append(line)
            continue
        row = []
        for col, c in enumerate(cells[:len(header)]):
            v, why = to_float(c)
            if why:
                bad_cells += 1
                if first_bad is None:
                    first_bad = "%s:%d: column %s %s: %s" % (rel, line, header[col][:40], why, c[:40])
            row.append(v)
        data.append(row)
    if body and short and short[-1] == body[-1][0]:
        short.pop()  # a truncated last line: the run stopped while writing it
    if short:
        problems.append("%s:%d: %d row%s with fewer cells than the %d of the header, skipped"
                        % (rel, short[0], len(short), "" if len(short) == 1 else "s", len(header)))
    if bad_cells:
        problems.append("%s (%d such cell%s)" % (first_bad, bad_cells, "" if bad_cells == 1 else "s"))
    if body and not data:
        raise Unreadable("%s: no complete row (%d rows, all with fewer cells than the %d of the header)"
                         % (rel, len(body), len(header)))
    return Trace(header, np.array(data, dtype=float).reshape(len(data), len(header)), problems)


def read_text_csv(path, rel, required):
    """(list of dicts of strings, problems), or (None, []) if missing."""
    text = read_text(path, rel, MAX_TRACE_BYTES)
    if text is None:
        return None, []
    rows = csv_rows(text, rel)
    if not rows:
        raise Unreadable("%s is empty" % rel)
    header = [h.strip() for h in rows[0]]
    missing = [c for c in required if c not in header]
    if missing:
        raise Unreadable("%s: no column %s (header %s)" % (rel, ", ".join(missing), ",".join(header)[:80]))
    out, bad = [], None
    for n, cells in enumerate(rows[1:]):
        if not cells:
            continue
        rec = dict(zip(header, cells))
        for c in ("step", "time"):
            why = to_float(rec[c])[1] if c in rec else None
            if why and bad is None:
                bad = "%s:%d: %s %s: %s" % (rel, n + 2, c, why, rec[c][:40])
        out.append(rec)
    return out, [bad] if bad else []


def flow_depth(text):
    """Bracket nesting depth of a YAML flow value (quotes ignored), without
    recursion."""
    depth = best = 0
    for ch in text:
        if ch in "[{":
            depth += 1
            best = max(best, depth)
        elif ch in "]}":
            depth -= 1
    return best


def scalar(text):
    text = text.strip()
    if len(text) >= 2 and text[0] == text[-1] and text[0] in "\"'":
        return text[1:-1]
    if flow_depth(text) > MAX_JSON_DEPTH:
        raise ValueError("nested deeper than %d levels" % MAX_JSON_DEPTH)
    try:
        return json.loads(text)
    except (ValueError, RecursionError):
        return text


def finite(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def is_interval(w):
    return isinstance(w, list) and len(w) == 2 and all(finite(x) for x in w)


def parse_scenario_yaml(text, rel="scenario.yaml"):
    """(info, problems): the few keys the report needs from the resolved
    scenario.yaml written by `resbed run` (yaml-cpp's block style): name,
    duration, step, metrics.windows and the attacks (name, kind, intervals,
    from). No general YAML parser is needed (nor available without PyPI). A
    value of the wrong type is left out and named in problems."""
    info = {"name": None, "duration": None, "step": None, "windows": {}, "attacks": [], "agents": []}
    problems = []
    section = None
    sub = None
    attack = None

    def value_of(lineno, key, raw):
        try:
            return scalar(raw)
        except ValueError as exc:
            problems.append("%s:%d: %s: %s" % (rel, lineno, key, exc))
            return None

    for lineno, ln in enumerate(text.split("\n"), 1):
        if not ln.strip() or ln.lstrip().startswith("#"):
            continue
        indent = len(ln) - len(ln.lstrip(" "))
        body = ln.strip()
        if indent == 0:
            section, sub, attack = None, None, None
            key, _, value = body.partition(":")
            value = value.strip()
            if key in ("name", "duration", "step") and value:
                v = value_of(lineno, key, value)
                if key == "name":
                    info[key] = v if isinstance(v, str) else value
                elif finite(v) and v > 0:
                    info[key] = float(v)
                elif v is not None:
                    problems.append("%s:%d: %s: not a positive number: %s" % (rel, lineno, key, value[:40]))
            elif key in ("attacks", "metrics", "agents"):
                section = key
            continue
        if section == "agents":
            m = re.fullmatch(r"- id: *(\S+)", body)
            if m and indent <= 2:
                if re.fullmatch(r"\d{1,10}", m.group(1)) and 0 < int(m.group(1)) <= MAX_AGENT_ID:
                    info["agents"].append(int(m.group(1)))
                else:
                    problems.append("%s:%d: agents: id %s is not an agent id (1..%d)"
                                    % (rel, lineno, m.group(1)[:40], MAX_AGENT_ID))
            continue
        if section == "attacks":
            if body.startswith("- "):
                attack = {}
                info["attacks"].append(attack)
                body = body[2:].strip()
            if attack is None:
                continue
            key, _, value = body.partition(":")
            if key in ("name", "kind", "intervals", "from") and value.strip():
                v = value_of(lineno, "attacks." + key, value)
                if key in ("name", "kind"):
                    attack[key] = v if isinstance(v, str) else value.strip()
                elif key == "intervals":
                    if isinstance(v, list) and all(is_interval(w) for w in v):
                        attack[key] = v
                    elif v is not None:
                        problems.append("%s:%d: attacks.intervals: not a list of [start, end]: %s"
                                        % (rel, lineno, value.strip()[:40]))
                elif finite(v):
                    attack[key] = v
                elif v is not None:
                    problems.append("%s:%d: attacks.from: not a number: %s" % (rel, lineno, value.strip()[:40]))
        elif section == "metrics":
            key, _, value = body.partition(":")
            if indent <= 2:
                sub = key
            elif sub == "windows" and value.strip():
                w = value_of(lineno, "metrics.windows." + key, value)
                if is_interval(w):
                    info["windows"][key] = w
                elif w is not None:
                    problems.append("%s:%d: metrics.windows.%s: not [start, end]: %s"
                                    % (rel, lineno, key[:40], value.strip()[:40]))
    return info, problems


def json_depth(doc):
    """Nesting depth of a parsed JSON document, without recursion."""
    best, stack = 0, [(doc, 1)]
    while stack:
        v, d = stack.pop()
        if isinstance(v, (list, dict)):
            best = max(best, d)
            if d <= MAX_JSON_DEPTH:
                stack.extend((x, d + 1) for x in (v.values() if isinstance(v, dict) else v))
    return best


def clean_strings(v, where, problems):
    """v with every string (and key) that is not valid Unicode (a lone
    surrogate from a \\ud800 escape) made printable; depth <= MAX_JSON_DEPTH."""
    if isinstance(v, str):
        try:
            v.encode("utf-8")
            return v
        except UnicodeEncodeError:
            problems.append("summary.json: %s: a string that is not valid Unicode (lone surrogate)" % (where or "(root)"))
            return v.encode("utf-8", "backslashreplace").decode("utf-8")
    if isinstance(v, list):
        return [clean_strings(x, "%s[%d]" % (where, k), problems) for k, x in enumerate(v)]
    if isinstance(v, dict):
        return {clean_strings(k, where, problems): clean_strings(x, (where + "." if where else "") + str(k), problems)
                for k, x in v.items()}
    return v


def json_type(v):
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "boolean"
    if isinstance(v, (int, float)):
        return "number"
    if isinstance(v, str):
        return "string"
    return "array" if isinstance(v, list) else "object"


class SummaryChecker:
    """summary.json as report.py needs it: every key it reads has its type,
    every number is in range; what does not is dropped and named."""

    def __init__(self):
        self.problems = []

    def bad(self, where, what, v):
        shown = json.dumps(v)[:40] if json_depth(v) <= 2 else json_type(v)
        self.problems.append("summary.json: %s: %s, got %s" % (where, what, shown))

    def number(self, v, where, integer=False, minimum=None, null=False):
        """v if it is a number in range (an int if integer), else None."""
        if v is None and null:
            return None
        if isinstance(v, bool) or not isinstance(v, (int, float)) or (integer and not isinstance(v, int)):
            self.bad(where, "expected %s" % ("an integer" if integer else "a number"), v)
            return None
        if isinstance(v, int) and not -MAX_JSON_INT < v < MAX_JSON_INT:
            self.problems.append("summary.json: %s: integer of %d digits out of range" % (where, len(str(abs(v)))))
            return None
        if isinstance(v, float) and not math.isfinite(v) and not null:
            self.bad(where, "expected a finite number", v)
            return None
        if minimum is not None and v < minimum:
            self.bad(where, "expected a number >= %s" % minimum, v)
            return None
        return v

    def string(self, v, where):
        if isinstance(v, str):
            return v
        self.bad(where, "expected a string", v)
        return None

    def plain(self, v, where):
        """An extra value shown as is: a number in range, a string, a bool,
        null, or a list/object of those (numbers out of range dropped)."""
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            return self.number(v, where, null=True)
        if isinstance(v, list):
            return [self.plain(x, "%s[%d]" % (where, k)) for k, x in enumerate(v)]
        if isinstance(v, dict):
            return {k: self.plain(x, "%s.%s" % (where, k)) for k, x in v.items()}
        return v

    def check(self, doc):
        if not isinstance(doc, dict):
            self.problems.append("summary.json: expected a JSON object, got %s" % json_type(doc))
            return {}
        out = {}
        for key in ("scenario", "transport", "failure") + tuple(DIGEST_KEYS):
            if key in doc:
                v = self.string(doc[key], key)
                if v is not None:
                    out[key] = v
        if "success" in doc:
            if isinstance(doc["success"], bool):
                out["success"] = doc["success"]
            else:
                self.bad("success", "expected true or false", doc["success"])
        for key in ("steps_planned", "steps_completed"):
            if key in doc:
                v = self.number(doc[key], key, integer=True, minimum=0)
                if v is not None:
                    out[key] = v
        for key in ("sim_time_s", "step_s"):
            if key in doc:
                v = self.number(doc[key], key, minimum=0)
                if v is not None:
                    out[key] = v
        if "metrics" in doc:
            out["metrics"] = self.metrics(doc["metrics"])
        if "agents" in doc:
            out["agents"] = self.agents(doc["agents"])
        if "attacks" in doc:
            out["attacks"] = self.attacks(doc["attacks"])
        return out

    def metrics(self, m):
        if not isinstance(m, dict):
            self.bad("metrics", "expected an object", m)
            return {}
        out = {}
        for k, v in m.items():
            if k in ("mse_tail", "mse_mean", "mse_final"):
                out[k] = self.number(v, "metrics." + k, null=True)
            elif k == "mse_windows":
                if not isinstance(v, dict):
                    self.bad("metrics.mse_windows", "expected an object", v)
                    continue
                out[k] = {name: self.number(w, "metrics.mse_windows." + name, null=True) for name, w in v.items()}
            else:
                out[k] = self.plain(v, "metrics." + k)
        return out

    def agents(self, agents):
        if not isinstance(agents, list):
            self.bad("agents", "expected an array", agents)
            return []
        out = []
        for n, a in enumerate(agents):
            where = "agents[%d]" % n
            if not isinstance(a, dict):
                self.bad(where, "expected an object", a)
                continue
            i = self.number(a.get("id"), where + ".id", integer=True, minimum=1)
            if i is None:
                continue
            if i > MAX_AGENT_ID:
                self.bad(where + ".id", "expected an agent id <= %d" % MAX_AGENT_ID, i)
                continue
            rec = {"id": i}
            for k, v in a.items():
                if k == "id":
                    continue
                if k in ("transmissions", "periodic_equivalent", "blocked", "false_alarms"):
                    rec[k] = self.number(v, "%s.%s" % (where, k), integer=True, minimum=0, null=True)
                elif k in ("min_inter_event_s", "epsilon_hat_final"):
                    rec[k] = self.number(v, "%s.%s" % (where, k), null=True)
                elif k == "detection_times_s" and not isinstance(v, list) and v is not None:
                    self.bad(where + "." + k, "expected an array", v)
                else:
                    rec[k] = self.plain(v, "%s.%s" % (where, k))
            out.append(rec)
        return out

    def attacks(self, attacks):
        if not isinstance(attacks, list):
            self.bad("attacks", "expected an array", attacks)
            return []
        out = []
        for n, a in enumerate(attacks):
            where = "attacks[%d]" % n
            if not isinstance(a, dict):
                self.bad(where, "expected an object", a)
                continue
            rec = {"name": "?", "kind": "?", "active_windows": []}
            for k in ("name", "kind"):
                if k in a:
                    v = self.string(a[k], "%s.%s" % (where, k))
                    if v is not None:
                        rec[k] = v
            w = a.get("active_windows", [])
            if w is None:
                w = []
            if not isinstance(w, list):
                self.bad(where + ".active_windows", "expected an array", w)
                w = []
            for m, pair in enumerate(w):
                if not (isinstance(pair, list) and len(pair) == 2 and all(
                        isinstance(x, (int, float)) and not isinstance(x, bool) for x in pair)):
                    self.bad("%s.active_windows[%d]" % (where, m), "expected [start, end]", pair)
                    continue
                s = self.number(pair[0], "%s.active_windows[%d][0]" % (where, m))
                e = self.number(pair[1], "%s.active_windows[%d][1]" % (where, m))
                if s is not None and e is not None:
                    rec["active_windows"].append((float(s), float(e)))
            out.append(rec)
        return out


def read_summary(path):
    """(summary dict, problems); ({}, []) if the file does not exist."""
    try:
        text = read_text(path, "summary.json", MAX_JSON_BYTES)
    except Unreadable as exc:
        return {}, [str(exc)]
    if text is None:
        return {}, []
    constants = []

    def constant(name):  # NaN, Infinity, -Infinity: Python's json accepts them, JSON does not
        constants.append(name)
        return float(name.replace("Infinity", "inf"))

    try:
        doc = json.loads(text, parse_constant=constant)
    except RecursionError:
        return {}, ["summary.json: nested deeper than %d levels" % MAX_JSON_DEPTH]
    except ValueError as exc:  # includes json.JSONDecodeError and integers of > 4300 digits
        msg = str(exc)
        if "integer string conversion" in msg:
            msg = "an integer of more than 4300 digits"
        return {}, ["summary.json: not valid JSON: %s" % msg[:200]]
    if json_depth(doc) > MAX_JSON_DEPTH:
        return {}, ["summary.json: nested deeper than %d levels" % MAX_JSON_DEPTH]
    problems = ["summary.json: %s is not JSON (read as a number)" % c for c in sorted(set(constants))]
    doc = clean_strings(doc, "", problems)
    checker = SummaryChecker()
    summary = checker.check(doc)
    return summary, problems + checker.problems


def same_value(a, b):
    """a and b agree to a relative 1e-9 (nan equals nan, inf equals inf)."""
    a, b = float(a), float(b)
    if a == b or (math.isnan(a) and math.isnan(b)):
        return True
    return abs(a - b) <= 1e-9 * max(abs(a), abs(b)) + 1e-300


class Run:
    """Everything the report knows about one run directory."""

    def __init__(self, path, label):
        self.path = path
        self.label = label
        self.fname = safe_name(label)
        self.problems = []  # why the run is partial/failed, for the table
        self.figures = []   # (title, file name)
        self.drawn = set()  # internals columns a dedicated figure showed

        if not os.path.isdir(path):
            raise InputError("%s: no such directory" % path)
        traces = os.path.join(path, "traces")
        # lexists: a summary.json that is a directory, a FIFO or a dangling
        # link makes a (malformed) run directory, reported with its error.
        if not any(os.path.lexists(os.path.join(path, f)) for f in ("summary.json", "scenario.yaml", "traces")):
            raise InputError("%s is not a run directory (no summary.json, scenario.yaml or traces/; "
                             "expected the --out directory of `resbed run`)" % path)
        self._clear()
        try:
            self._load(path, traces)
        except Exception as exc:  # a bug of this script, not of the run: still a row, never a traceback
            self._clear()
            self.problems.append("unexpected error reading %s (%s: %s); please report it as a bug of tools/report.py"
                                 % (path, type(exc).__name__, str(exc)[:200]))

    def _clear(self):
        """The state of a run about which nothing is known."""
        self.summary, self.scenario = {}, {}
        self.name = os.path.basename(os.path.abspath(self.path))
        self.transport = None
        self.truth, self.nx, self.nd = None, 0, 0
        self.agent_ids, self.estimates, self.internals = [], {}, {}
        self.transmissions = None
        self.times, self.mse, self.err_sq = np.zeros(0), np.zeros(0), {}
        self.check = "no summary.json"

    def _read(self, reader, *args):
        """reader(*args), or None with the Unreadable message in problems."""
        try:
            return reader(*args)
        except Unreadable as exc:
            self.problems.append(str(exc))
            return None

    def _trace(self, traces, name):
        t = self._read(read_csv, os.path.join(traces, name), "traces/" + name)
        if t is not None:
            self.problems.extend(t.problems)
        return t

    def _load(self, path, traces):
        self.summary, problems = read_summary(os.path.join(path, "summary.json"))
        self.problems.extend(problems)
        if not os.path.lexists(os.path.join(path, "summary.json")):
            self.problems.append("no summary.json")
        text = self._read(read_text, os.path.join(path, "scenario.yaml"), "scenario.yaml", MAX_YAML_BYTES)
        if text is not None and not text.strip():
            self.problems.append("scenario.yaml is empty")
        elif text is not None:
            self.scenario, problems = parse_scenario_yaml(text)
            self.problems.extend(problems)
        elif os.path.lexists(os.path.join(path, "scenario.yaml")):
            pass  # unreadable: named by _read
        else:
            self.problems.append("no scenario.yaml")
        self.name = self.summary.get("scenario") or self.scenario.get("name") or os.path.basename(path)
        self.transport = self.summary.get("transport")
        if self.summary.get("success") is False:
            failure = self.summary.get("failure") or "unknown failure"
            self.problems.insert(0, "failed: %s" % (failure if len(failure) <= 500 else failure[:500] + "..."))

        # Traces.
        if os.path.lexists(traces) and not os.path.isdir(traces):
            self.problems.append("traces is not a directory")
            self._check_summary()
            return
        self.truth = self._trace(traces, "true_state.csv")
        if self.truth is None:
            if not os.path.lexists(os.path.join(traces, "true_state.csv")):
                self.problems.append("no traces/true_state.csv")
        else:
            header = self.truth.header
            self.nx = sum(1 for h in header if re.fullmatch(r"x\d+", h))
            self.nd = sum(1 for h in header if re.fullmatch(r"d\d+", h))
            expected = ["x%d" % (c + 1) for c in range(self.nx)]
            if self.nx == 0 and self.nd == 0 and len(header) > 2 and not any(h.startswith(("x", "d")) for h in header[2:]):
                pass  # a plant kind with its own state names (e.g. f1.y1): kept for chapter figures, no MSE
            elif self.nx == 0 or header[2:2 + self.nx] != expected:
                self.problems.append("traces/true_state.csv: expected the columns step,time,x1..x<n_x>,d1..., got %s"
                                     % ",".join(header)[:80])
                self.truth, self.nx, self.nd = None, 0, 0
        self.agent_ids = self._agent_ids(traces)
        for i in self.agent_ids:
            name = "estimate_agent_%d.csv" % i
            t = self._trace(traces, name)
            if t is not None:
                self.estimates[i] = t
            elif not os.path.lexists(os.path.join(traces, name)):
                self.problems.append("no traces/" + name)
        for i in self.agent_ids:
            t = self._trace(traces, "internals_agent_%d.csv" % i)
            if t is not None:
                self.internals[i] = t
        got = self._read(read_text_csv, os.path.join(traces, "transmissions.csv"), "traces/transmissions.csv",
                         ["step", "time", "kind", "from", "message"])
        if got is not None:
            self.transmissions, problems = got
            self.problems.extend(problems)
        self._compute_mse()
        self._check_summary()

    def _agent_ids(self, traces):
        ids = set(self.scenario.get("agents", []))
        for a in self.summary.get("agents", []):
            ids.add(a["id"])
        if os.path.isdir(traces):
            try:
                names = sorted(os.listdir(traces))
            except OSError as exc:
                self.problems.append("traces: cannot list: %s" % (exc.strerror or exc))
                names = []
            for f in names:
                m = re.fullmatch(r"(?:estimate|internals|measurements)_agent_(\d+)\.csv", f)
                if m and len(m.group(1)) <= 10 and 0 < int(m.group(1)) <= MAX_AGENT_ID:
                    ids.add(int(m.group(1)))
                elif m:
                    self.problems.append("traces/%s: agent id out of range (1..%d), ignored" % (f[:120], MAX_AGENT_ID))
        return sorted(ids)

    # ---- metrics

    def duration(self):
        d = self.scenario.get("duration")
        if isinstance(d, (int, float)):
            return float(d)
        if isinstance(self.summary.get("sim_time_s"), (int, float)):
            return float(self.summary["sim_time_s"])
        return float(self.times[-1]) if len(self.times) else None

    def _compute_mse(self):
        """mse(t_k) over the rows on which the truth and every agent have the
        same step (as core/src/run_summary.cpp: stop at the first row missing).
        Without some agent's estimate trace the MSE is undefined; the error
        norms of the agents that have one are still computed."""
        self.times = np.zeros(0)
        self.mse = np.zeros(0)
        self.err_sq = {}  # agent -> ||x - xhat_i||^2 on self.times
        if self.truth is None or not self.estimates or self.nx == 0:
            return
        th, td = self.truth
        rows = td.shape[0]
        longest = td.shape[0]
        limit = "traces/true_state.csv has %d rows" % rows
        for i in sorted(self.estimates):
            eh, ed = self.estimates[i]
            if ed.shape[1] - 2 < self.nx:
                self.problems.append("traces/estimate_agent_%d.csv has fewer than n_x = %d entries" % (i, self.nx))
                return
            longest = max(longest, ed.shape[0])
            n = min(ed.shape[0], td.shape[0])
            same = ed[:n, 0] == td[:n, 0]
            here = n if same.all() else int(np.argmin(same))
            if here < rows or (here == rows and ed.shape[0] < td.shape[0]):
                rows = here
                limit = ("traces/estimate_agent_%d.csv has %d rows" % (i, ed.shape[0]) if same.all() else
                         "traces/estimate_agent_%d.csv row %d is not the step of traces/true_state.csv" % (i, here + 1))
        x = td[:rows, 2:2 + self.nx]
        total = np.zeros(rows)
        with np.errstate(over="ignore", invalid="ignore"):  # inf/nan in a diverged run are data, not warnings
            for i in sorted(self.estimates):
                ed = self.estimates[i][1]
                e = np.sum((x - ed[:rows, 2:2 + self.nx]) ** 2, axis=1)
                self.err_sq[i] = e
                total = total + e
        self.times = td[:rows, 1]
        if rows < longest:
            self.problems.append("traces complete only up to row %d of %d (%s)" % (rows, longest, limit))
        if len(self.estimates) == len(self.agent_ids):
            self.mse = total / len(self.agent_ids)

    def mean_over(self, start, end):
        with np.errstate(over="ignore", invalid="ignore"):
            sel = (self.times >= start - 1e-12) & (self.times <= end + 1e-12)
            return float(np.mean(self.mse[sel])) if sel.any() else None

    def metrics(self):
        """mse_tail, mse_mean, mse_final, mse_windows from the traces."""
        out = {"mse_tail": None, "mse_mean": None, "mse_final": None, "mse_windows": {}}
        dur = self.duration()
        if len(self.mse) and dur is not None:
            out["mse_tail"] = self.mean_over(dur - dur / 3.0, dur)
            out["mse_mean"] = self.mean_over(0.0, dur)
            out["mse_final"] = float(self.mse[-1])
        windows = dict(self.scenario.get("windows", {}))
        for name in (self.summary.get("metrics", {}) or {}).get("mse_windows", {}) or {}:
            windows.setdefault(name, None)
        for name, w in windows.items():
            if w is not None and len(self.mse):
                out["mse_windows"][name] = self.mean_over(float(w[0]), float(w[1]))
            else:  # window not in scenario.yaml: only summary.json knows it
                out["mse_windows"][name] = (self.summary.get("metrics", {}).get("mse_windows", {}) or {}).get(name)
        return out

    def _check_summary(self):
        """Compare the recomputed metrics with summary.json."""
        self.check = "no summary.json"
        sm = self.summary.get("metrics")
        if not isinstance(sm, dict):
            return
        mine = self.metrics()
        bad = []
        pairs = [(k, mine[k], sm.get(k)) for k in ("mse_tail", "mse_mean", "mse_final")]
        pairs += [("mse_windows." + k, v, (sm.get("mse_windows") or {}).get(k)) for k, v in mine["mse_windows"].items()]
        for key, a, b in pairs:
            if a is None and b is None:
                continue
            if a is None or b is None or not same_value(a, b):
                bad.append("%s %s vs %s" % (key, fmt(a), fmt(b)))
        self.check = "ok" if not bad else "mismatch (traces vs summary.json): " + "; ".join(bad)

    def status(self):
        return "ok" if not self.problems else "; ".join(self.problems)

    # ---- attacks

    def attack_windows(self):
        """[(name, kind, [(start, end), ...])]: summary.json's active_windows
        (the middlebox's own account), else scenario.yaml intervals / from."""
        out = []
        attacks = self.summary.get("attacks")
        if attacks:
            return [(a["name"], a["kind"], list(a["active_windows"])) for a in attacks]
        dur = self.duration()
        for a in self.scenario.get("attacks", []):
            w = []
            if isinstance(a.get("intervals"), list):
                w = [(float(s), float(e)) for s, e in a["intervals"]]
            elif finite(a.get("from")) and dur is not None:
                w = [(float(a["from"]), dur)]
            out.append((a.get("name", "?"), a.get("kind", "?"), w))
        return out

    def time_span(self):
        """(first, last) finite time of the traces, or None."""
        ts = [t.data[:, 1] for t in [self.truth] + list(self.estimates.values()) + list(self.internals.values())
              if t is not None and t.data.shape[0]]
        ts = [t[np.isfinite(t)] for t in ts]
        ts = [t for t in ts if t.size]
        if not ts:
            return None
        return float(min(t.min() for t in ts)), float(max(t.max() for t in ts))

    # ---- agents

    def agent_records(self):
        recs = []
        by_id = {a.get("id"): a for a in self.summary.get("agents", []) or [] if isinstance(a, dict)}
        for i in self.agent_ids:
            rec = dict(by_id.get(i, {"id": i}))
            if "epsilon_hat_final" not in rec and i in self.internals:
                h, d = self.internals[i]
                if "eps_hat" in h and d.shape[0]:
                    rec["epsilon_hat_final"] = float(d[-1, h.index("eps_hat")])
            if i in self.err_sq and len(self.times):
                dur = self.duration()
                sel = self.times >= dur - dur / 3.0 - 1e-12
                rec["err_sq_tail"] = float(np.mean(self.err_sq[i][sel])) if sel.any() else None
                rec["err_final"] = float(math.sqrt(self.err_sq[i][-1]))
            recs.append(rec)
        return recs

    def row(self):
        """The run's row of the table (a dict; None where unknown)."""
        m = self.metrics()
        agents = self.agent_records()
        tx = [a.get("transmissions") for a in agents]
        pe = [a.get("periodic_equivalent") for a in agents]
        total = lambda xs: sum(xs) if xs and all(isinstance(x, (int, float)) for x in xs) else None
        row = {
            "label": self.label,
            "dir": self.path,
            "scenario": self.name,
            "transport": self.transport,
            "status": self.status(),
            "summary_check": self.check,
            "steps_completed": self.summary.get("steps_completed"),
            "steps_planned": self.summary.get("steps_planned"),
            "recorded_rows": int(len(self.mse)),
            "mse_tail": m["mse_tail"],
            "mse_mean": m["mse_mean"],
            "mse_final": m["mse_final"],
            "mse_windows": m["mse_windows"],
            "transmissions_total": total(tx),
            "periodic_equivalent_total": total(pe),
        }
        t, p = row["transmissions_total"], row["periodic_equivalent_total"]
        row["transmission_ratio"] = (t / p) if t is not None and p else None
        if any("blocked" in a for a in agents):
            row["blocked_total"] = total([a.get("blocked", 0) for a in agents])
        for key in ("epsilon_hat_final", "detection_times_s", "false_alarms"):
            if any(key in a for a in agents):
                row[key] = {str(a["id"]): a.get(key) for a in agents}
        known = ("mse_tail", "mse_mean", "mse_final", "mse_windows")
        row["other_metrics"] = {k: v for k, v in (self.summary.get("metrics") or {}).items()
                                if k not in known and (v is None or isinstance(v, (int, float, str, list)))}
        row["digests"] = {k: self.summary.get(k) for k in DIGEST_KEYS if k in self.summary}
        row["agents"] = agents
        return row


# --------------------------------------------------------------------------- figures


def txt(s):
    """A name from the run as literal text for a figure: '$' would start
    mathtext (and a malformed formula fails savefig), control characters are
    not drawable, and a long name is cut to MAX_FIGURE_TEXT characters."""
    s = "".join(c if c.isprintable() else "?" for c in str(s)[:MAX_FIGURE_TEXT + 1])
    if len(s) > MAX_FIGURE_TEXT:
        s = s[:MAX_FIGURE_TEXT - 3] + "..."
    return s.replace("$", r"\$")


def first(items, what):
    """At most MAX_SUBPLOTS items, and a title suffix if some were left out."""
    items = list(items)
    if len(items) <= MAX_SUBPLOTS:
        return items, ""
    return items[:MAX_SUBPLOTS], " (first %d of %d %s)" % (MAX_SUBPLOTS, len(items), what)


def shade_attacks(ax, run, legend=True):
    """Grey spans for DoS windows, red dashed lines at the onsets of the
    others, both clipped to the time span of the traces."""
    span = run.time_span()
    if span is None:
        return
    lo, hi = span
    used = set()
    for name, kind, windows in run.attack_windows():
        if kind == "dos":
            for s, e in windows:
                s, e = max(s, lo), min(e, hi)
                if s >= e:
                    continue
                ax.axvspan(s, e, color="0.6", alpha=0.25, lw=0, label=None if "dos" in used or not legend else "DoS")
                used.add("dos")
        else:
            for s, _ in [w for w in windows if lo <= w[0] <= hi][:50]:
                ax.axvline(s, color="tab:red", ls="--", lw=0.9,
                           label=None if "onset" in used or not legend else "attack onset")
                used.add("onset")


def save(fig, out_dir, fname, run, title):
    path = os.path.join(out_dir, fname)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    if run is not None:
        run.figures.append((title, fname))
    return fname


def agent_colors(ids):
    cmap = plt.get_cmap("tab10")
    return {i: cmap(k % 10) for k, i in enumerate(ids)}


def fig_states(run, out_dir):
    if run.truth is None or run.nx == 0:
        return
    th, td = run.truth
    colors = agent_colors(run.agent_ids)
    coords, more = first(range(run.nx), "state coordinates")
    fig, axes = plt.subplots(len(coords), 1, figsize=(9, 1.9 * len(coords) + 0.8), sharex=True, squeeze=False)
    for c in coords:
        ax = axes[c][0]
        ax.plot(td[:, 1], td[:, 2 + c], color="black", lw=1.8, label="x (true)")
        for i in run.agent_ids:
            if i in run.estimates and run.estimates[i][1].shape[1] > 2 + c:
                ed = run.estimates[i][1]
                ax.plot(ed[:, 1], ed[:, 2 + c], color=colors[i], lw=0.9, ls="--", label="agent %d" % i)
        shade_attacks(ax, run, legend=(c == 0))
        ax.set_ylabel("$x_{%d}$" % (c + 1))
        ax.grid(alpha=0.3)
    axes[0][0].legend(loc="upper right", fontsize=7, ncol=min(6, len(run.agent_ids) + 3))
    axes[-1][0].set_xlabel("time [s]")
    fig.suptitle("%s: states and estimates%s" % (txt(run.name), more))
    fig.tight_layout()
    save(fig, out_dir, "%s_states.png" % run.fname, run, "states and estimates")


def fig_error(run, out_dir, scale):
    if not run.err_sq:
        return
    colors = agent_colors(run.agent_ids)
    fig, ax = plt.subplots(figsize=(9, 4))
    for i in sorted(run.err_sq):
        e = np.sqrt(run.err_sq[i])
        if scale == "log":
            e = np.where(e > 0, e, np.nan)
        ax.plot(run.times, e, color=colors[i], lw=1, label="agent %d" % i)
    shade_attacks(ax, run)
    ax.set_yscale(scale)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(r"$\Vert x - \hat{x}_i \Vert$")
    ax.set_title("%s: estimation error norm per agent" % txt(run.name))
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    save(fig, out_dir, "%s_error_norm.png" % run.fname, run, "estimation error norm")


def internals_column(run, i, name):
    if i not in run.internals:
        return None, None
    h, d = run.internals[i]
    if name not in h:
        return None, None
    return d[:, 1], d[:, h.index(name)]


def spans_where(t, flag):
    """Contiguous [start, end] of flag > 0.5 (end = time of the next row)."""
    out = []
    on = None
    for k in range(len(t)):
        if flag[k] > 0.5 and on is None:
            on = t[k]
        elif flag[k] <= 0.5 and on is not None:
            out.append((on, t[k]))
            on = None
    if on is not None:
        out.append((on, t[-1]))
    return out


def fig_eps_hat(run, out_dir):
    ids = [i for i in run.agent_ids if internals_column(run, i, "eps_hat")[0] is not None]
    if not ids:
        return
    colors = agent_colors(run.agent_ids)
    fig, ax = plt.subplots(figsize=(9, 4))
    for i in ids:
        t, v = internals_column(run, i, "eps_hat")
        ax.plot(t, v, color=colors[i], lw=1.2, label=r"$\hat{\varepsilon}_%d$" % i)
    shade_attacks(ax, run)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(r"$\hat{\varepsilon}_i$")
    ax.set_title("%s: adaptive estimate of the attack bound" % txt(run.name))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    run.drawn.add("eps_hat")
    save(fig, out_dir, "%s_eps_hat.png" % run.fname, run, "adaptive estimate of the attack bound (eps_hat)")


def fig_pair(run, out_dir, suffix, signal, threshold, shade, title):
    ids = [i for i in run.agent_ids
           if internals_column(run, i, signal)[0] is not None or internals_column(run, i, threshold)[0] is not None]
    if not ids:
        return
    ids, more = first(ids, "agents")
    fig, axes = plt.subplots(len(ids), 1, figsize=(9, 1.9 * len(ids) + 0.8), sharex=True, squeeze=False)
    for k, i in enumerate(ids):
        ax = axes[k][0]
        t, v = internals_column(run, i, signal)
        if t is not None:
            ax.plot(t, v, color="tab:blue", lw=1, label=signal)
        t, v = internals_column(run, i, threshold)
        if t is not None:
            ax.plot(t, v, color="tab:orange", lw=1.2, ls="--", label=threshold)
        t, v = internals_column(run, i, shade) if shade else (None, None)
        if t is not None:
            for s, e in spans_where(t, v):
                ax.axvspan(s, e, color="tab:red", alpha=0.15, lw=0,
                           label=shade if (s, e) == spans_where(t, v)[0] else None)
        shade_attacks(ax, run, legend=(k == 0))
        ax.set_ylabel("agent %d" % i)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=7)
    axes[-1][0].set_xlabel("time [s]")
    fig.suptitle("%s: %s%s" % (txt(run.name), title, more))
    fig.tight_layout()
    run.drawn.update((signal, threshold, shade))
    save(fig, out_dir, "%s_%s.png" % (run.fname, suffix), run, title)


def estimate_sends(run):
    """agent -> times of its estimate samples in traces/transmissions.csv."""
    out = {}
    for r in run.transmissions or []:
        if r.get("kind") != "estimate" or r.get("message") == "ack":
            continue
        m = re.search(r"(\d+)$", r.get("from", ""))
        if not m:
            continue
        try:
            out.setdefault(int(m.group(1)), set()).add(float(r["time"]))
        except (TypeError, ValueError):
            continue
    return {i: np.array(sorted(v)) for i, v in out.items()}


def fig_events(run, out_dir):
    sends = estimate_sends(run)
    source = "transmissions.csv"
    if not sends:
        source = "internals 'event'"
        for i in run.agent_ids:
            t, v = internals_column(run, i, "event")
            if t is not None:
                sends[i] = t[v > 0.5]
                run.drawn.add("event")
    if not sends:
        return
    ids, more = first(sorted(sends), "agents")
    colors = agent_colors(run.agent_ids)
    fig, ax = plt.subplots(figsize=(9, 0.6 * len(ids) + 1.6))
    ax.eventplot([sends[i] for i in ids], lineoffsets=list(range(len(ids))), linelengths=0.8,
                 colors=[colors.get(i, "black") for i in ids], linewidths=0.6)
    shade_attacks(ax, run)
    ax.set_yticks(range(len(ids)))
    ax.set_yticklabels(["agent %d (%d)" % (i, len(sends[i])) for i in ids])
    ax.set_xlabel("time [s]")
    ax.set_title("%s: transmissions per agent (from %s)%s" % (txt(run.name), source, more))
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    save(fig, out_dir, "%s_events.png" % run.fname, run, "transmission events per agent")


def fig_other_internals(run, out_dir):
    names = []
    for i in run.agent_ids:
        if i in run.internals:
            for h in run.internals[i][0][2:]:
                if h not in run.drawn and h not in names:
                    names.append(h)
    if not names:
        return
    shown, more = first(names, "columns")
    colors = agent_colors(run.agent_ids)
    fig, axes = plt.subplots(len(shown), 1, figsize=(9, 1.8 * len(shown) + 0.8), sharex=True, squeeze=False)
    for k, name in enumerate(shown):
        ax = axes[k][0]
        for i in run.agent_ids:
            t, v = internals_column(run, i, name)
            if t is not None:
                ax.plot(t, v, color=colors[i], lw=1, label="agent %d" % i, drawstyle="steps-post")
        shade_attacks(ax, run, legend=False)
        ax.set_ylabel(txt(name), fontsize=8)
        ax.grid(alpha=0.3)
    axes[0][0].legend(loc="upper right", fontsize=7, ncol=min(6, len(run.agent_ids)))
    axes[-1][0].set_xlabel("time [s]")
    fig.suptitle("%s: other estimator internals%s" % (txt(run.name), more))
    fig.tight_layout()
    save(fig, out_dir, "%s_internals.png" % run.fname, run, "other estimator internals: " + ", ".join(shown) + more)


def fig_mse(runs, out_dir, title):
    plotted = [r for r in runs if len(r.mse)]
    if not plotted:
        return None
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for r in plotted:
        y = np.where(r.mse > 0, r.mse, np.nan)
        ax.plot(r.times, y, lw=1.1, label=txt("%s (%s)" % (r.label, r.name) if r.label != r.name else r.label))
    if len(plotted) == 1:
        shade_attacks(ax, plotted[0])
    ax.set_yscale("log")
    ax.set_xlabel("time [s]")
    ax.set_ylabel(r"MSE $=\frac{1}{N}\sum_i \Vert x - \hat{x}_i \Vert^2$")
    ax.set_title(title or "comparison of mean square errors")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return save(fig, out_dir, "mse_comparison.png", None, "MSE comparison")


# --------------------------------------------------------------------------- tables


def run_table(rows):
    windows = []
    for r in rows:
        for w in r["mse_windows"]:
            if w not in windows:
                windows.append(w)
    others = []
    for r in rows:
        for k in r["other_metrics"]:
            if k not in others:
                others.append(k)
    optional = [k for k in ("blocked_total", "epsilon_hat_final", "detection_times_s", "false_alarms")
                if any(k in r for r in rows)]
    header = (["run", "scenario", "transport", "status", "steps", "mse_tail", "mse_mean", "mse_final"]
              + ["mse[%s]" % w for w in windows]
              + ["transmissions", "periodic_equivalent", "ratio"] + optional + others
              + ["summary check"] + DIGEST_KEYS)
    body = []
    for r in rows:
        steps = r["steps_completed"]
        if r["steps_planned"] is not None and r["steps_planned"] != r["steps_completed"]:
            steps = "%s/%s" % (fmt(r["steps_completed"]), fmt(r["steps_planned"]))
        body.append([r["label"], r["scenario"], r["transport"], r["status"], steps,
                     r["mse_tail"], r["mse_mean"], r["mse_final"]]
                    + [r["mse_windows"].get(w) for w in windows]
                    + [r["transmissions_total"], r["periodic_equivalent_total"], r["transmission_ratio"]]
                    + [r.get(k) for k in optional] + [r["other_metrics"].get(k) for k in others]
                    + [r["summary_check"]] + [r["digests"].get(k) for k in DIGEST_KEYS])
    return header, body


def agent_table(agents):
    keys = [k for k in AGENT_KEYS_FIRST if any(k in a for a in agents)]
    for a in agents:
        for k, v in a.items():
            if k not in keys and not isinstance(v, dict) and k not in ("err_sq_tail", "err_final"):
                keys.append(k)
    header = keys + ["ratio", "tail mean ||e_i||^2", "final ||e_i||"]
    body = []
    for a in agents:
        t, p = a.get("transmissions"), a.get("periodic_equivalent")
        ratio = t / p if isinstance(t, (int, float)) and isinstance(p, (int, float)) and p else None
        body.append([a.get(k) for k in keys] + [ratio, a.get("err_sq_tail"), a.get("err_final")])
    return header, body


def write_markdown(path, title, runs, rows, mse_fig):
    out = ["# " + (title or "resbed report"), ""]
    out.append("Generated by tools/report.py from %s. Numbers %%.4g; the MSE columns are recomputed "
               "from the traces (MSE(t) = (1/N) sum_i ||x(t) - xhat_i(t)||^2; tail = last third of the "
               "run) and checked against summary.json in the column *summary check*." %
               ", ".join("`%s`" % r.path for r in runs))
    out.append("")
    out.append("## Runs")
    out.append("")
    h, b = run_table(rows)
    out.append(md_table(h, b))
    for run, row in zip(runs, rows):
        out.append("")
        out.append("## %s (%s)" % (run.label, run.name))
        out.append("")
        out.append("Run directory: `%s`; status: %s." % (run.path, row["status"]))
        attacks = run.attack_windows()
        if attacks:
            out.append("")
            out.append("Attacks: " + "; ".join(
                "%s (%s, %d window%s%s)" % (n, k, len(w), "" if len(w) == 1 else "s",
                                            ", first at %s s" % fmt(w[0][0]) if w else "")
                for n, k, w in attacks) + ".")
        if row["agents"]:
            out.append("")
            h, b = agent_table(row["agents"])
            out.append(md_table(h, b))
    out.append("")
    out.append("## Figures")
    out.append("")
    if mse_fig:
        out.append("![MSE comparison](%s)" % mse_fig)
        out.append("")
    for run in runs:
        for t, f in run.figures:
            out.append("![%s: %s](%s)" % (run.label, t, f))
            out.append("")
    write_text(path, "\n".join(out).rstrip() + "\n")


def write_html(path, title, runs, rows, mse_fig):
    esc = html.escape
    out = ["<!DOCTYPE html>", "<html><head><meta charset='utf-8'><title>%s</title>" % esc(title or "resbed report"),
           "<style>body{font-family:sans-serif;margin:1em}table{border-collapse:collapse;font-size:12px}"
           "td,th{border:1px solid #bbb;padding:2px 6px;text-align:right}img{max-width:100%}</style>",
           "</head><body>", "<h1>%s</h1>" % esc(title or "resbed report")]

    def table(h, b):
        s = ["<table><tr>" + "".join("<th>%s</th>" % esc(fmt(x)) for x in h) + "</tr>"]
        for r in b:
            s.append("<tr>" + "".join("<td>%s</td>" % esc(fmt(x)) for x in r) + "</tr>")
        s.append("</table>")
        return "\n".join(s)

    h, b = run_table(rows)
    out.append("<h2>Runs</h2>")
    out.append(table(h, b))
    for run, row in zip(runs, rows):
        out.append("<h2>%s (%s)</h2>" % (esc(run.label), esc(run.name)))
        if row["agents"]:
            out.append(table(*agent_table(row["agents"])))
    out.append("<h2>Figures</h2>")
    if mse_fig:
        out.append("<p><img src='%s' alt='MSE comparison'></p>" % esc(mse_fig))
    for run in runs:
        for t, f in run.figures:
            out.append("<p><img src='%s' alt='%s'></p>" % (esc(f), esc(run.label + ": " + t)))
    out.append("</body></html>")
    write_text(path, "\n".join(out) + "\n")


# --------------------------------------------------------------------------- main


class WriteError(Exception):
    """An output file that could not be written (exit code 1)."""


def write_text(path, text):
    """Writes text to path; every failure (ENOSPC, EIO, ...) is a WriteError
    naming the file. Names from the run that are not valid Unicode are
    written escaped."""
    try:
        with open(path, "w", encoding="utf-8", errors="backslashreplace") as f:
            f.write(text)
    except OSError as exc:
        raise WriteError("cannot write %s: %s" % (path, exc.strerror or exc))


CHAPTERS_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "chapters")


def chapter_figure_modules():
    """The chapters' figure plugins: every chapters/<ch>/report_figures.py. A
    plugin defines figures(run, report) -> [(file suffix, draw(run, out_dir,
    args))], where `report` is this module (save, shade_attacks,
    internals_column, plt, np, ... to draw with); it returns [] for a run of
    another chapter. A plugin that fails to load is reported, never fatal."""
    if hasattr(chapter_figure_modules, "cache"):
        return chapter_figure_modules.cache
    import importlib.util
    modules = []
    if os.path.isdir(CHAPTERS_DIR):
        for chapter in sorted(os.listdir(CHAPTERS_DIR)):
            path = os.path.join(CHAPTERS_DIR, chapter, "report_figures.py")
            if not os.path.isfile(path):
                continue
            try:
                spec = importlib.util.spec_from_file_location("resbed_%s_report_figures" % chapter, path)
                module = importlib.util.module_from_spec(spec)
                spec.loader.exec_module(module)
                modules.append((chapter, module))
            except Exception as exc:
                sys.stderr.write("report.py: %s not loaded (%s: %s)\n" % (path, type(exc).__name__, str(exc)[:200]))
    chapter_figure_modules.cache = modules
    return modules


def chapter_figures(run):
    out = []
    for chapter, module in chapter_figure_modules():
        try:
            out.extend(module.figures(run, sys.modules[__name__]))
        except Exception as exc:  # a plugin bug: the run says so, the report goes on
            run.problems.append("%s figures not drawn (%s: %s)" % (chapter, type(exc).__name__, str(exc)[:200]))
    return out


def figures_of(run):
    """(file suffix, draw(run, out_dir, args)) of every figure of a run; the
    signal/threshold pairs follow the roles its agents declare (pair_figures),
    and the chapters add theirs (chapter_figures)."""
    pairs = []
    try:
        pairs = pair_figures(run)
    except Exception as exc:  # a malformed summary: no pair figures, the run says why
        run.problems.append("no signal/threshold figures (%s: %s)" % (type(exc).__name__, str(exc)[:200]))
    return [
        ("states", lambda run, out, args: fig_states(run, out)),
        ("error_norm", lambda run, out, args: fig_error(run, out, args.error_scale)),
        ("eps_hat", lambda run, out, args: fig_eps_hat(run, out)),
    ] + [(suffix, lambda run, out, args, f=(suffix, signal, threshold, shade, title): fig_pair(run, out, *f))
         for suffix, signal, threshold, shade, title in pairs] + [
        ("events", lambda run, out, args: fig_events(run, out)),
    ] + chapter_figures(run) + [
        ("internals", lambda run, out, args: fig_other_internals(run, out)),
    ]


def draw(what, fname, run, draw_figure):
    """draw_figure(); a failure to write the PNG is a WriteError, any other
    failure (matplotlib on extreme data) a problem of the run, never a
    traceback."""
    try:
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore")  # tight_layout and log-scale notes on extreme data
            return draw_figure()
    except OSError as exc:
        raise WriteError("cannot write %s: %s" % (fname, exc.strerror or exc))
    except Exception as exc:
        plt.close("all")
        if run is not None:
            run.problems.append("%s not drawn (%s: %s)" % (fname, type(exc).__name__, str(exc)[:200]))
        else:
            sys.stderr.write("report.py: %s not drawn (%s: %s)\n" % (fname, type(exc).__name__, str(exc)[:200]))
        return None


def default_out(paths):
    """One run: RUN_DIR/report; several: report/ next to the first run."""
    first = os.path.abspath(paths[0])
    if len(paths) == 1:
        return os.path.join(first, "report")
    return os.path.join(os.path.dirname(first), "report")


def write_report(runs, out_dir, args):
    """Figures, report.md, report.html (and report.json); the files written."""
    for run in runs:
        for suffix, draw_figure in figures_of(run):
            draw(suffix, "%s_%s.png" % (run.fname, suffix), run, lambda: draw_figure(run, out_dir, args))
    mse_fig = draw("mse", "mse_comparison.png", None, lambda: fig_mse(runs, out_dir, args.title))
    rows = []
    for run in runs:
        try:
            rows.append(run.row())
        except Exception as exc:  # a bug of this script: the run still gets a row
            run.problems.append("unexpected error making the row of %s (%s: %s); please report it as a bug of "
                                "tools/report.py" % (run.path, type(exc).__name__, str(exc)[:200]))
            run._clear()
            rows.append(run.row())
    write_markdown(os.path.join(out_dir, "report.md"), args.title, runs, rows, mse_fig)
    write_html(os.path.join(out_dir, "report.html"), args.title, runs, rows, mse_fig)
    written = ["report.md", "report.html"] + ([mse_fig] if mse_fig else []) + [f for r in runs for _, f in r.figures]
    if args.json:
        doc = {
            "generator": "tools/report.py",
            "title": args.title,
            "out_dir": os.path.abspath(out_dir),
            "mse_figure": mse_fig,
            "runs": [dict(row, figures=[{"title": t, "file": f} for t, f in run.figures])
                     for run, row in zip(runs, rows)],
        }
        write_text(os.path.join(out_dir, "report.json"), json.dumps(json_number(doc), indent=2) + "\n")
        written.append("report.json")
    return written


def main(argv=None):
    p = argparse.ArgumentParser(prog="resbed report",
                                description="figures and tables of resbed run directories (docs/report.md)")
    p.add_argument("runs", nargs="+", metavar="RUN_DIR", help="output directories of `resbed run`")
    p.add_argument("--out", help="output directory (default: RUN_DIR/report for one run, "
                                 "report/ next to the first run for several)")
    p.add_argument("--labels", help="comma-separated run labels (default: the run directories' names)")
    p.add_argument("--title", help="title of report.md/report.html and of the MSE figure")
    p.add_argument("--json", action="store_true", help="also write the table as JSON to OUT/report.json")
    p.add_argument("--error-scale", choices=["log", "linear"], default="log",
                   help="y scale of the error norm figures (default log)")
    p.add_argument("--metrics", help="a sweep directory only: comma-separated runs.csv columns to draw "
                                     "(default mse_tail, the mse windows and the wall time; docs/sweeps.md)")
    for stream in (sys.stdout, sys.stderr):  # names that are not valid Unicode are printed escaped
        if hasattr(stream, "reconfigure"):
            stream.reconfigure(errors="backslashreplace")
    try:
        args = p.parse_args(argv)
    except SystemExit as exc:
        return 0 if exc.code == 0 else 2

    paths = [os.path.normpath(r) for r in args.runs]
    if len(paths) == 1 and os.path.isfile(os.path.join(paths[0], "sweep.json")):  # a `resbed sweep` directory
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import sweep_report
        return sweep_report.report_sweep(paths[0], args.out, args.title,
                                         args.metrics.split(",") if args.metrics else None, main)
    if args.labels is not None:
        labels = [x.strip() for x in args.labels.split(",")]
        if len(labels) != len(paths) or not all(labels):
            sys.stderr.write("report.py: --labels has %d non-empty entr%s for %d run director%s\n"
                             % (len([x for x in labels if x]), "y" if len(labels) == 1 else "ies",
                                len(paths), "y" if len(paths) == 1 else "ies"))
            return 2
    else:
        labels = [os.path.basename(os.path.abspath(x)) for x in paths]
    seen = {}
    for k, lab in enumerate(labels):  # unique file prefixes
        base = safe_name(lab)
        if base in seen:
            seen[base] += 1
            labels[k] = "%s_%d" % (lab, seen[base])
        else:
            seen[base] = 1

    runs = []
    for path, label in zip(paths, labels):
        try:
            runs.append(Run(path, label))
        except InputError as exc:
            sys.stderr.write("report.py: %s\n" % exc)
            return 2

    out_dir = args.out or default_out(paths)
    try:
        os.makedirs(out_dir, exist_ok=True)
        if not os.path.isdir(out_dir):
            raise NotADirectoryError(20, "not a directory")
    except OSError as exc:
        sys.stderr.write("report.py: --out %s: cannot create the output directory: %s\n" % (out_dir, exc.strerror or exc))
        return 2
    try:
        written = write_report(runs, out_dir, args)
    except WriteError as exc:
        sys.stderr.write("report.py: %s\n" % exc)
        return 1
    for run in runs:
        if run.problems:
            sys.stderr.write("report.py: %s: %s\n" % (run.label, run.status()))
    sys.stdout.write("report.py: wrote %d files to %s: %s\n" % (len(written), out_dir, ", ".join(written)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
