#!/usr/bin/python3
"""`resbed report SWEEP_DIR`: the distributions of a `resbed sweep` (docs/sweeps.md).

Called by tools/report.py when its only RUN_DIR is a sweep directory (it holds
sweep.json). Reads runs.csv and aggregate.csv and writes to OUT (default
SWEEP_DIR/report/):

* `dist_<metric>.png`: per metric, one box plot per grid cell (scenario and
  cell) with every run drawn over it as a point (a strip plot; the points
  are spread sideways by a fixed pattern, so the figure is reproducible);
  log y when every value is positive and they span more than a factor 100;
* `runs/`: the single-run report (tools/report.py) of one representative run
  per cell, the run whose mse_tail is the cell's median (the lower one for an
  even count), next to the distributions;
* `report.md`: the run counts, the failed runs with their failure, the
  aggregate table of the drawn metrics (n, mean, std, median, min, max, 95%
  interval of the mean) and the figures.

Metrics drawn: metrics.mse_tail, every metrics.mse_windows.*, and
sweep_wall_s, or those of --metrics. The sweep directory is read by
tools/runreader (sweep.py). numpy, matplotlib (Agg) and python3-yaml.
"""
import math
import os
import sys

from runreader.run import RunError
from runreader.sweep import Sweep


def number(text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def cell_name(row):
    return row["scenario"] + (f" / {row['cell']}" if row.get("cell") else "")


def default_metrics(columns):
    chosen = [c for c in columns if c == "metrics.mse_tail"]
    chosen += [c for c in columns if c.startswith("metrics.mse_windows.")]
    chosen += [c for c in columns if c == "sweep_wall_s"]
    return chosen


def safe(name):
    return "".join(c if c.isalnum() or c in "._-" else "_" for c in name)


def draw_distribution(plt, metric, cells, values, out_dir):
    fig, ax = plt.subplots(figsize=(max(6.0, 0.9 * len(cells) + 2), 4.2))
    data = [values[c] for c in cells]
    positions = list(range(1, len(cells) + 1))
    drawn = [(p, d) for p, d in zip(positions, data) if d]
    if drawn:
        ax.boxplot([d for _, d in drawn], positions=[p for p, _ in drawn], widths=0.5, showfliers=False)
    pattern = [0.0, -0.12, 0.12, -0.06, 0.06, -0.18, 0.18, -0.03, 0.03, -0.15, 0.15, -0.09, 0.09]
    for p, d in zip(positions, data):
        xs = [p + pattern[k % len(pattern)] for k in range(len(d))]
        ax.plot(xs, d, "o", markersize=3.5, alpha=0.6, color="tab:blue")
    flat = [v for d in data for v in d]
    if flat and min(flat) > 0 and max(flat) > 100 * min(flat):
        ax.set_yscale("log")
    ax.set_xticks(positions)
    ax.set_xticklabels([c if len(c) <= 40 else c[:37] + "..." for c in cells], rotation=30, ha="right", fontsize=7)
    ax.set_ylabel(metric)
    ax.set_title(f"{metric}: distribution over the seeds, per cell", fontsize=9)
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    name = f"dist_{safe(metric)}.png"
    fig.savefig(os.path.join(out_dir, name), dpi=110)
    plt.close(fig)
    return name


def fmt(v):
    return "-" if v is None else f"{v:.4g}"


def report_sweep(sweep_dir, out_dir=None, title=None, metrics=None, single_run_report=None):
    """Returns the exit code (0 written, 2 bad input, 3 numpy/matplotlib missing)."""
    try:
        sweep = Sweep(sweep_dir)
        rows, aggregate = sweep.table("runs.csv"), sweep.table("aggregate.csv")
    except RunError as exc:
        sys.stderr.write(f"report.py: {sweep_dir}: a sweep directory without its tables: {exc}\n")
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as exc:
        sys.stderr.write(f"report.py: {exc.name} is missing (apt-get install python3-matplotlib)\n")
        return 3
    columns = list(rows[0].keys()) if rows else []
    metrics = metrics or default_metrics(columns)
    out_dir = out_dir or os.path.join(sweep_dir, "report")
    os.makedirs(out_dir, exist_ok=True)
    cells = []
    for r in rows:
        if cell_name(r) not in cells:
            cells.append(cell_name(r))
    figures = []
    for metric in metrics:
        values = {c: [] for c in cells}
        for r in rows:
            v = number(r.get(metric))
            if r["status"] == "ok" and v is not None:
                values[cell_name(r)].append(v)
        if any(values.values()):
            figures.append((metric, draw_distribution(plt, metric, cells, values, out_dir)))
    # A representative run per cell: the median mse_tail.
    representatives = []
    for c in cells:
        ok = [r for r in rows if cell_name(r) == c and r["status"] == "ok"]
        ranked = sorted(ok, key=lambda r: (number(r.get("metrics.mse_tail")) is None,
                                           number(r.get("metrics.mse_tail")) or 0.0))
        if ranked:
            representatives.append((c, ranked[(len(ranked) - 1) // 2]))
    single = None
    if single_run_report and representatives:
        labels = ",".join(safe(f"{c}-seed{r['seed']}") for c, r in representatives)
        code = single_run_report([os.path.join(sweep_dir, r["dir"]) for _, r in representatives] +
                                 ["--out", os.path.join(out_dir, "runs"), "--labels", labels])
        single = "runs/report.md" if code == 0 else None
    status = {}
    for r in rows:
        status[r["status"]] = status.get(r["status"], 0) + 1
    L = [f"# {title or 'resbed sweep report'}", "",
         f"Sweep `{os.path.abspath(sweep_dir)}`: {len(rows)} runs in {len(cells)} cells; " +
         ", ".join(f"{n} {s}" for s, n in sorted(status.items())) + ".", ""]
    bad = [r for r in rows if r["status"] != "ok"]
    if bad:
        L += ["| failed or missing run | status | failure |", "|---|---|---|"]
        L += [f"| `{r['run']}` | {r['status']} | {r['failure']} |" for r in bad]
        L.append("")
    L += ["| cell | metric | n | mean | std | median | min | max | 95% interval of the mean |",
          "|---|---|---|---|---|---|---|---|---|"]
    for a in aggregate:
        if a["metric"] in metrics or a["metric"] == "success":
            lo, hi = number(a["ci95_low"]), number(a["ci95_high"])
            L.append(f"| {cell_name(a)} | {a['metric']} | {a['n']} | {fmt(number(a['mean']))} | {fmt(number(a['std']))} | "
                     f"{fmt(number(a['median']))} | {fmt(number(a['min']))} | {fmt(number(a['max']))} | "
                     f"{'-' if lo is None else f'[{lo:.4g}, {hi:.4g}]'} |")
    L.append("")
    for metric, name in figures:
        L += [f"![{metric}]({name})", ""]
    if single:
        L += ["Single runs (the median-mse_tail run of each cell): "
              + ", ".join(f"{c}: seed {r['seed']}" for c, r in representatives) + f" — [{single}]({single})", ""]
    with open(os.path.join(out_dir, "report.md"), "w") as f:
        f.write("\n".join(L) + "\n")
    sys.stdout.write(f"report.py: sweep report with {len(figures)} distribution figures in {out_dir}\n")
    return 0


if __name__ == "__main__":
    import argparse
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("sweep_dir")
    ap.add_argument("--out")
    ap.add_argument("--title")
    ap.add_argument("--metrics", help="comma-separated runs.csv columns to draw")
    a = ap.parse_args()
    sys.exit(report_sweep(a.sweep_dir, a.out, a.title, a.metrics.split(",") if a.metrics else None))
