"""One run directory, as `resbed run` (or `resbed reference`) writes it:

    summary.json        digests, links, agents' final stats, metrics, the chapter sections
    scenario.yaml       the resolved scenario
    traces/*.csv        true_state, estimate_agent_<i>, internals_agent_<i>, attack_log, ...

RunDir reads it for a results script: strictly (a file it needs that is
missing or malformed raises RunError naming the file, which the script
reports with exit 2). tools/report.py reads the same files tolerantly
(summary.check_summary, scenario_info: every problem a named line of the
report, never an exception).
"""
import math
import os

from . import files
from .files import Unreadable

TRACE_FILES = ("true_state.csv", "attack_log.csv", "transmissions.csv")


class RunError(Exception):
    """A run directory (or one of its files) that a results script cannot use."""


def is_run_dir(path):
    """A directory that holds any of summary.json, scenario.yaml, traces/
    (even a malformed one: lexists, so a FIFO or a dangling link counts)."""
    return os.path.isdir(path) and any(os.path.lexists(os.path.join(path, f))
                                       for f in ("summary.json", "scenario.yaml", "traces"))


def algorithm(agent):
    """The kind of an agent's algorithm in summary.json (key `algorithm`; runs
    written before the rename say `estimator`)."""
    return agent.get("algorithm", agent.get("estimator"))


def finite(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def is_interval(w):
    return isinstance(w, list) and len(w) == 2 and all(finite(x) for x in w)


def scenario_info(doc, rel="scenario.yaml"):
    """(info, problems): the keys a report needs from a resolved scenario
    (name, duration, step, metrics.windows, the attacks' name, kind,
    intervals, from, the agent ids). A value of the wrong type is left out
    and named in problems with its line."""
    info = {"name": None, "duration": None, "step": None, "windows": {}, "attacks": [], "agents": []}
    problems = []
    if not isinstance(doc, dict):
        return info, ["%s: expected a mapping at the top level" % rel]

    def where(m, key):
        line = m.line(key) if isinstance(m, files.LineMap) else None
        return "%s:%d" % (rel, line) if line else rel

    def shown(v):
        return str(v)[:40]

    if "name" in doc and doc["name"] is not None:
        info["name"] = str(doc["name"])
    for key in ("duration", "step"):
        v = doc.get(key)
        if v is None:
            continue
        if finite(v) and v > 0:
            info[key] = float(v)
        else:
            problems.append("%s: %s: not a positive number: %s" % (where(doc, key), key, shown(v)))
    agents = doc.get("agents")
    for a in agents if isinstance(agents, list) else []:
        if not isinstance(a, dict) or "id" not in a:
            continue
        i = a["id"]
        if isinstance(i, int) and not isinstance(i, bool) and 0 < i <= 2 ** 31 - 1:
            info["agents"].append(i)
        else:
            problems.append("%s: agents: id %s is not an agent id (1..%d)" % (where(a, "id"), shown(i), 2 ** 31 - 1))
    attacks = doc.get("attacks")
    for a in attacks if isinstance(attacks, list) else []:
        if not isinstance(a, dict):
            continue
        rec = {}
        for key in ("name", "kind"):
            if a.get(key) is not None:
                rec[key] = str(a[key])
        if "intervals" in a:
            v = a["intervals"]
            if isinstance(v, list) and all(is_interval(w) for w in v):
                rec["intervals"] = v
            else:
                problems.append("%s: attacks.intervals: not a list of [start, end]: %s" % (where(a, "intervals"), shown(v)))
        if "from" in a:
            if finite(a["from"]):
                rec["from"] = a["from"]
            else:
                problems.append("%s: attacks.from: not a number: %s" % (where(a, "from"), shown(a["from"])))
        info["attacks"].append(rec)
    metrics = doc.get("metrics")
    windows = metrics.get("windows") if isinstance(metrics, dict) else None
    for name, w in (windows.items() if isinstance(windows, dict) else []):
        if is_interval(w):
            info["windows"][str(name)] = w
        else:
            problems.append("%s: metrics.windows.%s: not [start, end]: %s" % (where(windows, name), str(name)[:40], shown(w)))
    return info, problems


class RunDir:
    """One run directory for a results script. The summary is read at once
    (RunError if it is missing or not JSON); the scenario and the traces when
    asked for."""

    def __init__(self, path):
        self.path = path
        if not os.path.isdir(path):
            raise RunError("%s: no such directory" % path)
        try:
            doc, _ = files.read_json(os.path.join(path, "summary.json"), os.path.join(path, "summary.json"))
        except Unreadable as exc:
            raise RunError(str(exc))
        if doc is None:
            raise RunError("%s: no summary.json (not the --out directory of `resbed run`)" % path)
        if not isinstance(doc, dict):
            raise RunError("%s/summary.json: expected a JSON object" % path)
        self.summary = doc
        self.name = doc.get("scenario") or os.path.basename(os.path.normpath(path))
        self._scenario = None

    def __repr__(self):
        return "RunDir(%r)" % self.path

    # ---- summary.json

    @property
    def success(self):
        return self.summary.get("success") is True

    @property
    def completed(self):
        """It succeeded and completed every planned step."""
        s = self.summary
        return self.success and s.get("steps_completed") == s.get("steps_planned")

    @property
    def failure(self):
        return self.summary.get("failure") or ""

    @property
    def mode(self):
        """"reference" for `resbed reference`, "sampled" for `resbed run`
        (runs written before the key existed are sampled)."""
        return self.summary.get("mode", "sampled")

    @property
    def step_s(self):
        return self.summary.get("step_s")

    @property
    def metrics(self):
        return self.summary.get("metrics") or {}

    @property
    def agents(self):
        return [a for a in self.summary.get("agents") or [] if isinstance(a, dict)]

    def agent(self, i):
        for a in self.agents:
            if a.get("id") == i:
                return a
        raise RunError("%s/summary.json: no agent %s" % (self.path, i))

    def section(self, name):
        """A chapter's summary section (e.g. `ch6`), {} if absent."""
        v = self.summary.get(name)
        return v if isinstance(v, dict) else {}

    def require_success(self):
        if not self.success:
            raise RunError("%s: the run failed: %s" % (self.path, self.failure))
        return self

    # ---- scenario.yaml, traces

    @property
    def scenario(self):
        """The resolved scenario (mappings are files.LineMap)."""
        if self._scenario is None:
            rel = os.path.join(self.path, "scenario.yaml")
            try:
                doc = files.read_yaml(rel, rel)
            except Unreadable as exc:
                raise RunError(str(exc))
            if not isinstance(doc, dict):
                raise RunError("%s: no scenario (missing or not a mapping)" % rel)
            self._scenario = doc
        return self._scenario

    def has_trace(self, name):
        return os.path.exists(os.path.join(self.path, "traces", name))

    def trace(self, name):
        """traces/<name> as a files.Trace; RunError if it is missing, cannot be
        read or has a malformed row."""
        rel = os.path.join(self.path, "traces", name)
        try:
            t = files.read_trace(rel, rel)
        except Unreadable as exc:
            raise RunError(str(exc))
        if t is None:
            raise RunError("%s: no such trace" % rel)
        if t.problems:
            raise RunError("; ".join(t.problems))
        return t

    def records(self, name, required=()):
        """traces/<name> (a CSV table of strings: attack_log.csv, ...) as a
        list of dicts; RunError if it is missing or malformed."""
        rel = os.path.join(self.path, "traces", name)
        try:
            rows, problems = files.read_records(rel, rel, required, numeric=())
        except Unreadable as exc:
            raise RunError(str(exc))
        if rows is None:
            raise RunError("%s: no such file" % rel)
        return rows


def find_runs(set_dir, names=None):
    """{scenario name: RunDir} of the run directories directly below set_dir
    (the --out of `resbed run A.yaml B.yaml ...`, one per scenario), in the
    order of `names` when given (absent names are left out), else sorted."""
    if not os.path.isdir(set_dir):
        raise RunError("%s: no such directory" % set_dir)
    runs = {}
    for entry in sorted(os.listdir(set_dir)):
        path = os.path.join(set_dir, entry)
        if os.path.isfile(os.path.join(path, "summary.json")):
            run = RunDir(path)
            runs.setdefault(run.name, run)
    if names is None:
        return runs
    return {n: runs[n] for n in names if n in runs}


def parse_seed_range(text):
    """'1-20', '3' or '1,5,9-11' -> the set of seeds (None for None/''): the
    syntax of `resbed sweep --seeds`."""
    if not text:
        return None
    seeds = set()
    for part in text.split(","):
        a, _, b = part.strip().partition("-")
        seeds.update(range(int(a), int(b or a) + 1))
    return seeds
