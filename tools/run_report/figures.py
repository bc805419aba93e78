"""Figures of `resbed report` (matplotlib, Agg), and the drawing API that
the chapters' figure plugins (chapters/<ch>/report_figures.py) receive as
`report`: plt, np, save, shade_attacks, internals_column, agent_colors,
read_trace."""
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from runreader.files import read_trace  # noqa: E402,F401  (for the chapters' plugins)

MAX_SUBPLOTS = 32              # per figure; further coordinates/columns are not drawn
MAX_FIGURE_TEXT = 80           # characters of a name in a figure title or legend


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

