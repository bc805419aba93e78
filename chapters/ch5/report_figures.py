"""Chapter 5's figures for `resbed report` (tools/report.py loads this file).

For a run whose summary has chapter-5 metrics (a `secure_kfilter` agent):
  ch5_estimates   Figure 5.2 / 5.5 equivalent: x1 with x̂1 and y_η, x2 with x̂2;
  ch5_monitoring  Figure 5.3 / 5.6 equivalent: ψ and ϖ (log scale) with the
                  switching instants marked, and the mode index η below it;
  ch5_tracking    Figure 5.7 equivalent (control law on): x1d, x1, x̂1 and
                  |x1 − x1d|;
  ch5_input       the agent's input u.
The attacks are marked by report.shade_attacks (onset lines); the attacked
encoders and the final mode are named in the titles.
"""


def _metrics(run):
    return (run.summary or {}).get("metrics", {}) or {}


def _agent(run):
    return _metrics(run).get("ch5_agent")


def _g(v):
    return "%.3g" % v if isinstance(v, (int, float)) and not isinstance(v, bool) else str(v)


def _fmt_set(ids):
    return "{" + ",".join(str(i) for i in ids) + "}" if ids else "{}"


def _attack_note(run):
    m = _metrics(run)
    attacked = m.get("attacked_sensors") or []
    dropped = m.get("final_excluded_sensors") or []
    note = "attacked %s, final mode drops %s" % (_fmt_set(attacked), _fmt_set(dropped))
    if m.get("monitoring_reads_true_state"):
        note += " [DIAGNOSTIC: reads the true x1]"
    return note


def _switch_lines(ax, run, report):
    for k, t in enumerate(_metrics(run).get("switch_times_s") or []):
        ax.axvline(t, color="tab:purple", lw=0.8, ls=":", label="switching" if k == 0 else None)


def figures(run, report):
    i = _agent(run)
    if i is None or i not in run.estimates:
        return []
    out = [("ch5_estimates", lambda run, out_dir, args: _estimates(run, out_dir, report, i)),
           ("ch5_input", lambda run, out_dir, args: _input(run, out_dir, report, i))]
    if i in run.internals:
        out.append(("ch5_monitoring", lambda run, out_dir, args: _monitoring(run, out_dir, report, i)))
    if (_metrics(run).get("control_law") or "open_loop") != "open_loop":
        out.append(("ch5_tracking", lambda run, out_dir, args: _tracking(run, out_dir, report, i)))
    return out


def _estimates(run, out_dir, report, i):
    plt = report.plt
    eh, ed = run.estimates[i]
    fig, axes = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
    if run.truth is not None:
        th, td = run.truth
        axes[0].plot(td[:, 1], td[:, 2], color="black", lw=1.6, label="$x_1$ (true)")
        axes[1].plot(td[:, 1], td[:, 3], color="black", lw=1.6, label="$x_2$ (true)")
    axes[0].plot(ed[:, 1], ed[:, 2], color="tab:blue", lw=0.9, ls="--", label=r"$\hat{x}_1$")
    axes[0].plot(ed[:, 1], ed[:, 5], color="tab:orange", lw=0.7, alpha=0.7, label=r"$y_\eta$")
    axes[1].plot(ed[:, 1], ed[:, 3], color="tab:blue", lw=0.9, ls="--", label=r"$\hat{x}_2$")
    for ax in axes:
        report.shade_attacks(ax, run, legend=False)
        _switch_lines(ax, run, report)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=7)
    axes[0].set_ylabel("angle [rad]")
    axes[1].set_ylabel("velocity [rad/s]")
    axes[1].set_xlabel("time [s]")
    fig.suptitle("%s: states and estimates (Fig. 5.2/5.5); %s" % (run.name, _attack_note(run)), fontsize=9)
    fig.tight_layout()
    report.save(fig, out_dir, "%s_ch5_estimates.png" % run.fname, run, "chapter 5: states and estimates")


def _monitoring(run, out_dir, report, i):
    plt, np = report.plt, report.np
    t, psi = report.internals_column(run, i, "psi")
    _, varpi = report.internals_column(run, i, "varpi")
    _, eta = report.internals_column(run, i, "eta")
    if t is None or psi is None or varpi is None:
        return
    fig, axes = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    ax = axes[0]
    ax.plot(t, np.where(psi > 0, psi, np.nan), color="tab:red", lw=1, label=r"$\psi$")
    ax.plot(t, np.where(varpi > 0, varpi, np.nan), color="tab:blue", lw=0.8, label=r"$\varpi$")
    ax.set_yscale("log")
    _switch_lines(ax, run, report)
    report.shade_attacks(ax, run, legend=False)
    ax.grid(alpha=0.3, which="both")
    ax.legend(loc="upper right", fontsize=7)
    ax.set_ylabel(r"[rad$^2$]")
    if eta is not None:
        axes[1].step(t, eta, where="post", color="tab:green", lw=1)
        axes[1].set_ylabel(r"mode $\eta$")
        axes[1].grid(alpha=0.3)
    axes[1].set_xlabel("time [s]")
    m = _metrics(run)
    fig.suptitle("%s: monitoring %s, %s switchings (Fig. 5.3/5.6); %s" % (
        run.name, m.get("monitoring"), m.get("switch_count"), _attack_note(run)), fontsize=9)
    fig.tight_layout()
    report.save(fig, out_dir, "%s_ch5_monitoring.png" % run.fname, run, "chapter 5: psi, varpi and the mode")
    run.drawn.update({"psi", "varpi", "eta", "switched"})


def _tracking(run, out_dir, report, i):
    plt, np = report.plt, report.np
    eh, ed = run.estimates[i]
    fig, axes = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
    axes[0].plot(ed[:, 1], ed[:, 6], color="tab:green", lw=1.2, label="$x_{1d}$")
    axes[0].plot(ed[:, 1], ed[:, 2], color="tab:blue", lw=0.9, ls="--", label=r"$\hat{x}_1$")
    if run.truth is not None:
        th, td = run.truth
        axes[0].plot(td[:, 1], td[:, 2], color="black", lw=1, label="$x_1$")
        n = min(len(td), len(ed))
        if n and np.array_equal(td[:n, 0], ed[:n, 0]):
            err = np.abs(td[:n, 2] - ed[:n, 6])
            axes[1].plot(td[:n, 1], np.where(err > 0, err, np.nan), color="black", lw=0.9)
            axes[1].set_yscale("log")
    axes[1].set_ylabel(r"$|x_1 - x_{1d}|$ [rad]")
    axes[0].set_ylabel("angle [rad]")
    for ax in axes:
        report.shade_attacks(ax, run, legend=False)
        _switch_lines(ax, run, report)
        ax.grid(alpha=0.3, which="both")
    axes[0].legend(loc="upper right", fontsize=7)
    axes[1].set_xlabel("time [s]")
    m = _metrics(run)
    fig.suptitle("%s: tracking (Fig. 5.7), tail |x1 - x1d| = %s; %s" % (
        run.name, _g(m.get("tracking_error_tail")), _attack_note(run)), fontsize=9)
    fig.tight_layout()
    report.save(fig, out_dir, "%s_ch5_tracking.png" % run.fname, run, "chapter 5: tracking")


def _input(run, out_dir, report, i):
    plt = report.plt
    eh, ed = run.estimates[i]
    fig, ax = plt.subplots(figsize=(9, 3.2))
    ax.plot(ed[:, 1], ed[:, 4], color="tab:brown", lw=0.8)
    _switch_lines(ax, run, report)
    report.shade_attacks(ax, run, legend=False)
    ax.set_ylabel("u [N m]")
    ax.set_xlabel("time [s]")
    ax.grid(alpha=0.3)
    m = _metrics(run)
    ax.set_title("%s: input (%s), max |u| = %s N m" % (run.name, m.get("control_law"), _g(m.get("max_abs_u"))), fontsize=9)
    fig.tight_layout()
    report.save(fig, out_dir, "%s_ch5_input.png" % run.fname, run, "chapter 5: input u")
