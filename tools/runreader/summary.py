"""summary.json checked key by key.

`check_summary(doc)` keeps every key a reader relies on only when it has its
type and range, and names what it drops; `read_checked_summary(path)` reads
and checks the file of a run directory. A malformed summary is a list of
problems, never an exception (tools/report.py makes a row of them).
"""
import json
import math

from .files import MAX_JSON_BYTES, Unreadable, json_depth, parse_json, read_text

DIGEST_KEYS = ["trace_digest", "true_state_digest", "attack_log_digest"]
MAX_JSON_INT = 2 ** 63         # integers of summary.json are in (-2^63, 2^63)
MAX_AGENT_ID = 2 ** 31 - 1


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


CHECKED_KEYS = ("scenario", "transport", "failure", "success", "steps_planned", "steps_completed", "sim_time_s",
                "step_s", "metrics", "agents", "attacks") + tuple(DIGEST_KEYS)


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
        for key, v in doc.items():  # the rest (a chapter's section, mode, derived seeds, ...): kept as is,
            if key not in out and key not in CHECKED_KEYS:  # unchecked; whoever reads one checks its types
                out[key] = v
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


def check_summary(doc):
    """(summary, problems) of a parsed summary.json document."""
    problems = []
    doc = clean_strings(doc, "", problems)
    checker = SummaryChecker()
    summary = checker.check(doc)
    return summary, problems + checker.problems


def read_checked_summary(path):
    """(summary dict, problems) of the file `path` (shown as summary.json);
    ({}, []) if it does not exist."""
    try:
        text = read_text(path, "summary.json", MAX_JSON_BYTES)
        if text is None:
            return {}, []
        doc, problems = parse_json(text, "summary.json")
    except Unreadable as exc:
        return {}, [str(exc)]
    summary, more = check_summary(doc)
    return summary, problems + more
