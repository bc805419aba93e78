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
import json
import math
import os
import re
import sys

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


def read_csv(path):
    """(header, data) with data a 2-D float array (rows x columns), or None if
    the file is missing or has no header. Cells that do not parse are nan; a
    truncated last line (fewer cells) is dropped."""
    if not os.path.isfile(path):
        return None
    with open(path, newline="") as f:
        reader = csv.reader(f)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            return None
        rows = []
        for cells in reader:
            if not cells:
                continue
            if len(cells) < len(header):
                continue
            row = []
            for c in cells[:len(header)]:
                try:
                    row.append(float(c))
                except ValueError:
                    row.append(float("nan"))
            rows.append(row)
    data = np.array(rows, dtype=float).reshape(len(rows), len(header))
    return header, data


def read_text_csv(path):
    """List of dicts (strings), or None if missing."""
    if not os.path.isfile(path):
        return None
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def scalar(text):
    text = text.strip()
    if len(text) >= 2 and text[0] == text[-1] and text[0] in "\"'":
        return text[1:-1]
    try:
        return json.loads(text)
    except ValueError:
        return text


def parse_scenario_yaml(path):
    """The few keys the report needs from the resolved scenario.yaml written
    by `resbed run` (yaml-cpp's block style): name, duration, step,
    metrics.windows and the attacks (name, kind, intervals, from). No general
    YAML parser is needed (nor available without PyPI)."""
    info = {"name": None, "duration": None, "step": None, "windows": {}, "attacks": [], "agents": []}
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        lines = [ln.rstrip("\n") for ln in f]
    section = None
    sub = None
    attack = None
    for ln in lines:
        if not ln.strip() or ln.lstrip().startswith("#"):
            continue
        indent = len(ln) - len(ln.lstrip(" "))
        body = ln.strip()
        if indent == 0:
            section, sub, attack = None, None, None
            key, _, value = body.partition(":")
            value = value.strip()
            if key in ("name", "duration", "step") and value:
                info[key] = scalar(value)
            elif key in ("attacks", "metrics", "agents"):
                section = key
            continue
        if section == "agents":
            m = re.fullmatch(r"- id: *(\d+)", body)
            if m and indent <= 2:
                info["agents"].append(int(m.group(1)))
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
                attack[key] = scalar(value)
        elif section == "metrics":
            key, _, value = body.partition(":")
            if indent <= 2:
                sub = key
            elif sub == "windows" and value.strip():
                w = scalar(value)
                if isinstance(w, list) and len(w) == 2:
                    info["windows"][key] = w
    return info


def read_json(path):
    if not os.path.isfile(path):
        return None, None
    try:
        with open(path) as f:
            return json.load(f), None
    except (ValueError, OSError) as exc:
        return None, "unreadable %s (%s)" % (os.path.basename(path), exc)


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
        has_summary = os.path.isfile(os.path.join(path, "summary.json"))
        has_scenario = os.path.isfile(os.path.join(path, "scenario.yaml"))
        traces = os.path.join(path, "traces")
        if not (has_summary or has_scenario or os.path.isdir(traces)):
            raise InputError("%s is not a run directory (no summary.json, scenario.yaml or traces/; "
                             "expected the --out directory of `resbed run`)" % path)

        self.summary, err = read_json(os.path.join(path, "summary.json"))
        if err:
            self.problems.append(err)
        elif self.summary is None:
            self.problems.append("no summary.json")
        self.summary = self.summary or {}
        self.scenario = parse_scenario_yaml(os.path.join(path, "scenario.yaml")) or {}
        if not self.scenario:
            self.problems.append("no scenario.yaml")
        self.name = self.summary.get("scenario") or self.scenario.get("name") or os.path.basename(path)
        self.transport = self.summary.get("transport")
        if self.summary and self.summary.get("success") is False:
            self.problems.insert(0, "failed: %s" % (self.summary.get("failure") or "unknown failure"))

        # Traces.
        self.truth = read_csv(os.path.join(traces, "true_state.csv"))
        if self.truth is None:
            self.problems.append("no traces/true_state.csv")
            self.nx, self.nd = 0, 0
        else:
            header = self.truth[0]
            self.nx = sum(1 for h in header if re.fullmatch(r"x\d+", h))
            self.nd = sum(1 for h in header if re.fullmatch(r"d\d+", h))
        self.agent_ids = self._agent_ids(traces)
        self.estimates = {}
        for i in self.agent_ids:
            t = read_csv(os.path.join(traces, "estimate_agent_%d.csv" % i))
            if t is None:
                self.problems.append("no traces/estimate_agent_%d.csv" % i)
            else:
                self.estimates[i] = t
        self.internals = {}
        for i in self.agent_ids:
            t = read_csv(os.path.join(traces, "internals_agent_%d.csv" % i))
            if t is not None:
                self.internals[i] = t
        self.transmissions = read_text_csv(os.path.join(traces, "transmissions.csv"))
        self._compute_mse()
        self._check_summary()

    def _agent_ids(self, traces):
        ids = set(self.scenario.get("agents", []))
        for a in self.summary.get("agents", []) or []:
            if isinstance(a, dict) and isinstance(a.get("id"), int):
                ids.add(a["id"])
        if os.path.isdir(traces):
            for f in os.listdir(traces):
                m = re.fullmatch(r"(?:estimate|internals|measurements)_agent_(\d+)\.csv", f)
                if m:
                    ids.add(int(m.group(1)))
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
        for i in sorted(self.estimates):
            eh, ed = self.estimates[i]
            if ed.shape[1] - 2 < self.nx:
                self.problems.append("estimate_agent_%d.csv has fewer than n_x = %d entries" % (i, self.nx))
                return
            n = min(ed.shape[0], td.shape[0])
            same = ed[:n, 0] == td[:n, 0]
            rows = min(rows, n if same.all() else int(np.argmin(same)))
        x = td[:rows, 2:2 + self.nx]
        total = np.zeros(rows)
        for i in sorted(self.estimates):
            ed = self.estimates[i][1]
            e = np.sum((x - ed[:rows, 2:2 + self.nx]) ** 2, axis=1)
            self.err_sq[i] = e
            total = total + e
        self.times = td[:rows, 1]
        if rows < td.shape[0]:
            self.problems.append("traces complete only up to row %d of %d" % (rows, td.shape[0]))
        if len(self.estimates) == len(self.agent_ids):
            self.mse = total / len(self.agent_ids)

    def mean_over(self, start, end):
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
            if a is None or b is None or abs(a - b) > 1e-9 * max(abs(a), abs(b)) + 1e-300:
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
        if isinstance(attacks, list) and attacks:
            for a in attacks:
                w = [(float(s), float(e)) for s, e in a.get("active_windows", []) or []]
                out.append((a.get("name", "?"), a.get("kind", "?"), w))
            return out
        dur = self.duration()
        for a in self.scenario.get("attacks", []):
            w = []
            if isinstance(a.get("intervals"), list):
                w = [(float(s), float(e)) for s, e in a["intervals"]]
            elif isinstance(a.get("from"), (int, float)) and dur is not None:
                w = [(float(a["from"]), dur)]
            out.append((a.get("name", "?"), a.get("kind", "?"), w))
        return out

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


def shade_attacks(ax, run, legend=True):
    """Grey spans for DoS windows, red dashed lines at the onsets of the others."""
    used = set()
    for name, kind, windows in run.attack_windows():
        if kind == "dos":
            for s, e in windows:
                ax.axvspan(s, e, color="0.6", alpha=0.25, lw=0, label=None if "dos" in used or not legend else "DoS")
                used.add("dos")
        else:
            for s, _ in windows[:50]:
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
    fig, axes = plt.subplots(run.nx, 1, figsize=(9, 1.9 * run.nx + 0.8), sharex=True, squeeze=False)
    for c in range(run.nx):
        ax = axes[c][0]
        ax.plot(td[:, 1], td[:, 2 + c], color="black", lw=1.8, label="x (true)")
        for i in run.agent_ids:
            if i in run.estimates:
                ed = run.estimates[i][1]
                ax.plot(ed[:, 1], ed[:, 2 + c], color=colors[i], lw=0.9, ls="--", label="agent %d" % i)
        shade_attacks(ax, run, legend=(c == 0))
        ax.set_ylabel("$x_{%d}$" % (c + 1))
        ax.grid(alpha=0.3)
    axes[0][0].legend(loc="upper right", fontsize=7, ncol=min(6, len(run.agent_ids) + 3))
    axes[-1][0].set_xlabel("time [s]")
    fig.suptitle("%s: states and estimates" % run.name)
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
    ax.set_title("%s: estimation error norm per agent" % run.name)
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
    ax.set_title("%s: adaptive estimate of the attack bound" % run.name)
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
    fig.suptitle("%s: %s" % (run.name, title))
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
    ids = sorted(sends)
    colors = agent_colors(run.agent_ids)
    fig, ax = plt.subplots(figsize=(9, 0.6 * len(ids) + 1.6))
    ax.eventplot([sends[i] for i in ids], lineoffsets=list(range(len(ids))), linelengths=0.8,
                 colors=[colors.get(i, "black") for i in ids], linewidths=0.6)
    shade_attacks(ax, run)
    ax.set_yticks(range(len(ids)))
    ax.set_yticklabels(["agent %d (%d)" % (i, len(sends[i])) for i in ids])
    ax.set_xlabel("time [s]")
    ax.set_title("%s: transmissions per agent (from %s)" % (run.name, source))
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
    colors = agent_colors(run.agent_ids)
    fig, axes = plt.subplots(len(names), 1, figsize=(9, 1.8 * len(names) + 0.8), sharex=True, squeeze=False)
    for k, name in enumerate(names):
        ax = axes[k][0]
        for i in run.agent_ids:
            t, v = internals_column(run, i, name)
            if t is not None:
                ax.plot(t, v, color=colors[i], lw=1, label="agent %d" % i, drawstyle="steps-post")
        shade_attacks(ax, run, legend=False)
        ax.set_ylabel(name, fontsize=8)
        ax.grid(alpha=0.3)
    axes[0][0].legend(loc="upper right", fontsize=7, ncol=min(6, len(run.agent_ids)))
    axes[-1][0].set_xlabel("time [s]")
    fig.suptitle("%s: other estimator internals" % run.name)
    fig.tight_layout()
    save(fig, out_dir, "%s_internals.png" % run.fname, run, "other estimator internals: " + ", ".join(names))


def fig_mse(runs, out_dir, title):
    plotted = [r for r in runs if len(r.mse)]
    if not plotted:
        return None
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for r in plotted:
        y = np.where(r.mse > 0, r.mse, np.nan)
        ax.plot(r.times, y, lw=1.1, label="%s (%s)" % (r.label, r.name) if r.label != r.name else r.label)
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
    with open(path, "w") as f:
        f.write("\n".join(out).rstrip() + "\n")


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
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


# --------------------------------------------------------------------------- main


def default_out(paths):
    """One run: RUN_DIR/report; several: report/ next to the first run."""
    first = os.path.abspath(paths[0])
    if len(paths) == 1:
        return os.path.join(first, "report")
    return os.path.join(os.path.dirname(first), "report")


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
    try:
        args = p.parse_args(argv)
    except SystemExit as exc:
        return 0 if exc.code == 0 else 2

    paths = [os.path.normpath(r) for r in args.runs]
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
    os.makedirs(out_dir, exist_ok=True)
    for run in runs:
        fig_states(run, out_dir)
        fig_error(run, out_dir, args.error_scale)
        fig_eps_hat(run, out_dir)
        for suffix, signal, threshold, shade, title in pair_figures(run):
            fig_pair(run, out_dir, suffix, signal, threshold, shade, title)
        fig_events(run, out_dir)
        fig_other_internals(run, out_dir)
    mse_fig = fig_mse(runs, out_dir, args.title)
    rows = [run.row() for run in runs]
    write_markdown(os.path.join(out_dir, "report.md"), args.title, runs, rows, mse_fig)
    write_html(os.path.join(out_dir, "report.html"), args.title, runs, rows, mse_fig)
    written = ["report.md", "report.html"] + ([mse_fig] if mse_fig else []) + [f for r in runs for _, f in r.figures]
    if args.json:
        json_path = os.path.join(out_dir, "report.json")
        doc = {
            "generator": "tools/report.py",
            "title": args.title,
            "out_dir": os.path.abspath(out_dir),
            "mse_figure": mse_fig,
            "runs": [dict(row, figures=[{"title": t, "file": f} for t, f in run.figures])
                     for run, row in zip(runs, rows)],
        }
        with open(json_path, "w") as f:
            json.dump(json_number(doc), f, indent=2)
            f.write("\n")
        written.append("report.json")
    for run in runs:
        if run.problems:
            sys.stderr.write("report.py: %s: %s\n" % (run.label, run.status()))
    sys.stdout.write("report.py: wrote %d files to %s: %s\n" % (len(written), out_dir, ", ".join(written)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
