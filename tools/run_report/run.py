"""One run directory as `resbed report` sees it: every problem of the
directory is a line of its status, never an exception (the reading is
runreader's); the MSE is recomputed from the traces and checked against
summary.json (core/include/resbed/run_summary.hpp)."""
import math
import os
import re

import numpy as np

from runreader import files
from runreader.files import Unreadable
from runreader.run import finite, is_run_dir, scenario_info
from runreader.summary import DIGEST_KEYS, MAX_AGENT_ID, read_checked_summary

from .tables import fmt, safe_name


class InputError(Exception):
    """A path or option that makes the report impossible (exit code 2)."""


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
        # A summary.json that is a directory, a FIFO or a dangling link makes
        # a (malformed) run directory, reported with its error.
        if not is_run_dir(path):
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
        t = self._read(files.read_trace, os.path.join(traces, name), "traces/" + name)
        if t is not None:
            self.problems.extend(t.problems)
        return t

    def _load(self, path, traces):
        self.summary, problems = read_checked_summary(os.path.join(path, "summary.json"))
        self.problems.extend(problems)
        if not os.path.lexists(os.path.join(path, "summary.json")):
            self.problems.append("no summary.json")
        doc = self._read(files.read_yaml, os.path.join(path, "scenario.yaml"), "scenario.yaml")
        if doc is not None:
            self.scenario, problems = scenario_info(doc)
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
        got = self._read(files.read_records, os.path.join(traces, "transmissions.csv"), "traces/transmissions.csv",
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

