"""Chapter 6 figures for `resbed report` (tools/report.py loads this file).

For a run on the plant `double_pendulum_group` with `containment_nussbaum`
followers and `containment_leader` leaders (summary.json `ch6`):
  ch6_plane    Figure 6.2 equivalent: the outputs y_i(t) of followers and
               leaders in the (y_1, y_2) plane, with the leaders' convex hull
               Z(t) (6.7) drawn at the start of the tail and at the last step;
  ch6_errors   Figure 6.3 equivalent: containment errors ||y_i - r_i|| with
               r = (W (x) I_2) Y (6.10), W from summary.json ch6;
  ch6_inputs   Figure 6.4 equivalent: the followers' commanded torques
               u_i,1, u_i,2 (their records), fault instants marked;
  ch6_events   the event instants (6.13) of every agent.
Fault instants (actuator_fault attacks) are the red dashed lines of
report.shade_attacks. Returns [] for runs of other chapters.
"""


def _ch6(run):
    """summary.json's ch6 section (kept as is by the report's checked summary)."""
    sec = (run.summary or {}).get("ch6")
    return sec if isinstance(sec, dict) and isinstance(sec.get("followers"), list) and sec["followers"] else None


def _is_ch6(run):
    return _ch6(run) is not None


def _truth(run, report):
    """(times, {follower: (y1, y2)}) from traces/true_state.csv columns f<i>.y1, f<i>.y2."""
    t = run.truth
    header, data = t.header, t.data
    out = {}
    for i in _ch6(run)["followers"]:
        a, b = "f%d.y1" % i, "f%d.y2" % i
        if a in header and b in header:
            out[i] = (data[:, header.index(a)], data[:, header.index(b)])
    return data[:, 1], out


def _leaders(run):
    out = {}
    for j in _ch6(run).get("leaders", []):
        if j in run.estimates and run.estimates[j].data.shape[1] >= 4:
            d = run.estimates[j].data
            out[j] = (d[:, 1], d[:, 2], d[:, 3])
    return out


def _hull(report, pts):
    """Convex hull (monotone chain) of a list of 2-D points, closed."""
    pts = sorted(set(pts))
    if len(pts) < 3:
        return pts
    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    h = lower[:-1] + upper[:-1]
    return h + [h[0]]


def _plane(run, out_dir, args, report):
    plt, np = report.plt, report.np
    t, ys = _truth(run, report)
    leaders = _leaders(run)
    fig, ax = plt.subplots(figsize=(7, 6))
    colors = report.agent_colors(sorted(list(ys) + list(leaders)))
    for j, (lt, a, b) in leaders.items():
        ax.plot(a, b, color=colors[j], lw=1.0, ls="--", label="leader %d" % j)
    for i, (a, b) in ys.items():
        ax.plot(a, b, color=colors[i], lw=1.2, label="follower %d" % i)
        ax.plot(a[:1], b[:1], "o", color=colors[i], ms=4)
    n = min([len(t)] + [len(v[0]) for v in leaders.values()])
    tail = _ch6(run).get("tail_start_s")
    marks = [n - 1]
    if tail is not None and n:
        k = int(np.searchsorted(leaders[min(leaders)][0][:n], tail)) if leaders else 0
        if 0 <= k < n - 1:
            marks.insert(0, k)
    for m, k in enumerate(marks):
        if not leaders or k < 0:
            continue
        h = _hull(report, [(float(v[1][k]), float(v[2][k])) for v in leaders.values()])
        if len(h) >= 2:
            hx, hy = zip(*h)
            ax.fill(hx, hy, color="0.5", alpha=0.15 if m < len(marks) - 1 else 0.3, lw=0.8,
                    label="hull Z(t) at t = %.2f s" % leaders[min(leaders)][0][k])
            for i, (a, b) in ys.items():
                if k < len(a):
                    ax.plot([a[k]], [b[k]], "s", color=colors[i], ms=5)
    ax.set_xlabel("y_1 [rad]")
    ax.set_ylabel("y_2 [rad]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(fontsize=7, loc="upper right")
    ax.set_title("%s: outputs and the leaders' hull (Figure 6.2)" % run.name)
    fig.tight_layout()
    report.save(fig, out_dir, "%s_ch6_plane.png" % run.fname, run, "outputs in the plane with the leaders' hull (Fig. 6.2)")


def _errors(run, out_dir, args, report):
    plt, np = report.plt, report.np
    t, ys = _truth(run, report)
    leaders = _leaders(run)
    W = np.array(_ch6(run).get("containment_weights") or [])
    fig, ax = plt.subplots(figsize=(8, 4))
    js = sorted(leaders)
    if W.size and js:
        n = min([len(t)] + [len(leaders[j][1]) for j in js])
        colors = report.agent_colors(sorted(ys))
        for i, (a, b) in ys.items():
            r1 = sum(W[i - 1, k] * leaders[j][1][:n] for k, j in enumerate(js))
            r2 = sum(W[i - 1, k] * leaders[j][2][:n] for k, j in enumerate(js))
            ax.plot(t[:n], np.hypot(a[:n] - r1, b[:n] - r2), color=colors[i], lw=1, label="follower %d" % i)
    report.shade_attacks(ax, run)
    ax.set_yscale("log")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("||y_i - r_i|| [rad]")
    ax.legend(fontsize=7)
    ax.set_title("%s: containment errors (Figure 6.3)" % run.name)
    fig.tight_layout()
    report.save(fig, out_dir, "%s_ch6_errors.png" % run.fname, run, "containment errors (Fig. 6.3)")


def _inputs(run, out_dir, args, report):
    plt = report.plt
    ids = [i for i in _ch6(run)["followers"] if i in run.estimates]
    fig, axes = plt.subplots(len(ids) or 1, 1, figsize=(8, 2.2 * max(1, len(ids))), sharex=True, squeeze=False)
    for row, i in enumerate(ids):
        d = run.estimates[i].data  # step, time, eta1 (2), z1 (2), u (2), beta (2), psi (2), event
        ax = axes[row][0]
        ax.plot(d[:, 1], d[:, 6], lw=0.8, label="u_%d,1" % i)
        ax.plot(d[:, 1], d[:, 7], lw=0.8, label="u_%d,2" % i)
        report.shade_attacks(ax, run, legend=row == 0)
        finite = d[:, 6:8][report.np.isfinite(d[:, 6:8])]
        if finite.size and abs(finite).max() > 1e3:  # a blow-up: show the growth over decades
            ax.set_yscale("symlog", linthresh=1.0)
        ax.set_ylabel("torque")
        ax.legend(fontsize=7, loc="upper right")
    axes[-1][0].set_xlabel("t [s]")
    fig.suptitle("%s: control inputs (Figure 6.4)" % run.name)
    fig.tight_layout()
    report.save(fig, out_dir, "%s_ch6_inputs.png" % run.fname, run, "control inputs (Fig. 6.4)")


def _events(run, out_dir, args, report):
    plt, np = report.plt, report.np
    ch6 = _ch6(run)
    ids = [i for i in ch6["followers"] + ch6.get("leaders", []) if i in run.estimates]
    fig, ax = plt.subplots(figsize=(8, 3))
    for i in ids:
        d = run.estimates[i].data
        ev = d[d[:, -1] > 0.5, 1]
        ax.plot(ev, np.full(ev.shape, i), "|", ms=8, label=None)
    report.shade_attacks(ax, run)
    ax.set_yticks(ids)
    ax.set_ylabel("agent")
    ax.set_xlabel("t [s]")
    ax.set_title("%s: event instants (6.13)" % run.name)
    fig.tight_layout()
    report.save(fig, out_dir, "%s_ch6_events.png" % run.fname, run, "event instants of every agent (6.13)")


def figures(run, report):
    if not _is_ch6(run) or run.truth is None:
        return []
    return [
        ("ch6_plane", lambda r, o, a: _plane(r, o, a, report)),
        ("ch6_errors", lambda r, o, a: _errors(r, o, a, report)),
        ("ch6_inputs", lambda r, o, a: _inputs(r, o, a, report)),
        ("ch6_events", lambda r, o, a: _events(r, o, a, report)),
    ]
