"""Bounded, validated reading of the files of a run directory.

A run directory may be anything: a killed run, a full disk, a hand-edited or
corrupted file. Every reader returns its data or raises Unreadable with a
message that names the file (`rel`, the path shown to the user), and never
hangs on a FIFO or a device. Limits (docs/report.md):
"""
import csv
import io
import json
import math
import os
import re
import stat

import numpy as np
import yaml  # python3-yaml

MAX_JSON_BYTES = 16 << 20      # summary.json, sweep.json, runs.json
MAX_YAML_BYTES = 16 << 20      # scenario.yaml
MAX_TRACE_BYTES = 256 << 20    # each traces/*.csv, runs.csv, aggregate.csv
MAX_JSON_DEPTH = 64            # nesting of a JSON or YAML document (summary.json has 4)


class Unreadable(Exception):
    """A file that cannot be used; the message names it."""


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


def csv_rows(text, rel):
    """The rows of a CSV text; Unreadable on a malformed file (a field over
    the csv module's limit, ...)."""
    try:
        return list(csv.reader(io.StringIO(text, newline="")))
    except csv.Error as exc:
        raise Unreadable("%s: not CSV: %s" % (rel, exc))


class Trace:
    """A numeric trace `step,time,<columns>...`: header (list) and data (rows
    x columns float array), plus the problems found reading it."""

    def __init__(self, header, data, problems):
        self.header, self.data, self.problems = header, data, problems

    def __iter__(self):  # header, data = trace
        return iter((self.header, self.data))

    def __getitem__(self, k):  # trace[0] is the header, trace[1] the data
        return (self.header, self.data)[k]

    def has(self, name):
        return name in self.header

    def column(self, name):
        """The column `name` as a float array; KeyError naming it if absent."""
        if name not in self.header:
            raise KeyError("no column %s (header %s)" % (name, ",".join(self.header)[:120]))
        return self.data[:, self.header.index(name)]

    @property
    def times(self):
        return self.data[:, 1]

    def records(self):
        """The rows as dicts {column: float}, for code that reads row by row."""
        return [dict(zip(self.header, row)) for row in self.data.tolist()]


def read_trace(path, rel):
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
    for line, cells in body:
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


def read_records(path, rel, required=(), numeric=("step", "time")):
    """(list of dicts of strings, problems) of a CSV table with a header
    (traces/attack_log.csv, transmissions.csv, runs.csv, aggregate.csv), or
    (None, []) if the file does not exist. Unreadable without a column of
    `required`; the first cell of a `numeric` column that is not a number
    is a problem."""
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
        for c in numeric:
            why = to_float(rec[c])[1] if c in rec else None
            if why and bad is None:
                bad = "%s:%d: %s %s: %s" % (rel, n + 2, c, why, rec[c][:40])
        out.append(rec)
    return out, [bad] if bad else []


# --------------------------------------------------------------------------- JSON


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


def parse_json(text, rel):
    """(document, problems) of a JSON text: Unreadable if it is not JSON or
    nested deeper than MAX_JSON_DEPTH; NaN/Infinity (which Python reads but
    JSON does not have) are read as numbers and named in problems."""
    constants = []

    def constant(name):
        constants.append(name)
        return float(name.replace("Infinity", "inf"))

    try:
        doc = json.loads(text, parse_constant=constant)
    except RecursionError:
        raise Unreadable("%s: nested deeper than %d levels" % (rel, MAX_JSON_DEPTH))
    except ValueError as exc:  # includes json.JSONDecodeError and integers of > 4300 digits
        msg = str(exc)
        if "integer string conversion" in msg:
            msg = "an integer of more than 4300 digits"
        raise Unreadable("%s: not valid JSON: %s" % (rel, msg[:200]))
    if json_depth(doc) > MAX_JSON_DEPTH:
        raise Unreadable("%s: nested deeper than %d levels" % (rel, MAX_JSON_DEPTH))
    return doc, ["%s: %s is not JSON (read as a number)" % (rel, c) for c in sorted(set(constants))]


def read_json(path, rel, limit=MAX_JSON_BYTES):
    """(document, problems), or (None, []) if the file does not exist."""
    text = read_text(path, rel, limit)
    if text is None:
        return None, []
    return parse_json(text, rel)


# --------------------------------------------------------------------------- YAML


class LineMap(dict):
    """A YAML mapping that knows the line of each of its keys (`line(key)`)."""

    lines = None

    def line(self, key):
        return (self.lines or {}).get(key)


class ScenarioLoader(yaml.SafeLoader):
    """yaml.SafeLoader with two differences: numbers with an exponent but no
    dot (yaml-cpp writes 1e-05) are floats, as in YAML 1.2 and yaml-cpp,
    not strings; and every mapping is a LineMap."""


ScenarioLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"), list("-+0123456789"))


def _construct_line_map(loader, node):
    data = LineMap()
    yield data
    data.update(loader.construct_mapping(node))
    data.lines = {}
    for key_node, _ in node.value:
        try:
            data.lines[loader.construct_object(key_node)] = key_node.start_mark.line + 1
        except TypeError:  # an unhashable key: construct_mapping has rejected it already
            pass


ScenarioLoader.add_constructor("tag:yaml.org,2002:map", _construct_line_map)


def flow_depth(text):
    """Bracket nesting depth of a YAML text (quotes not parsed), without
    recursion: an upper bound of its flow nesting."""
    depth = best = 0
    for ch in text:
        if ch in "[{":
            depth += 1
            best = max(best, depth)
        elif ch in "]}":
            depth -= 1
    return best


def parse_yaml(text, rel):
    """The document of a YAML text (mappings are LineMaps). Unreadable with
    `rel:line: reason` on a syntax error, a value the constructors reject (an
    integer of more than 4300 digits) or nesting deeper than MAX_JSON_DEPTH."""
    if flow_depth(text) > MAX_JSON_DEPTH:
        raise Unreadable("%s: nested deeper than %d levels" % (rel, MAX_JSON_DEPTH))
    try:
        return yaml.load(text, Loader=ScenarioLoader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = "%s:%d" % (rel, mark.line + 1) if mark else rel
        raise Unreadable("%s: not YAML: %s" % (where, (exc.problem or exc.context or "syntax error")[:200]))
    except RecursionError:
        raise Unreadable("%s: nested deeper than Python's recursion limit" % rel)
    except (yaml.YAMLError, ValueError, TypeError) as exc:
        raise Unreadable("%s: not usable YAML: %s" % (rel, str(exc)[:200]))


def read_yaml(path, rel, limit=MAX_YAML_BYTES):
    """The YAML document of a file, or None if it does not exist."""
    text = read_text(path, rel, limit)
    if text is None:
        return None
    if not text.strip():
        raise Unreadable("%s is empty" % rel)
    return parse_yaml(text, rel)
