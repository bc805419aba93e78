#!/usr/bin/python3
"""resbed report: figures and tables of one or several run directories.

    /usr/bin/python3 tools/report.py RUN_DIR... [--out DIR] [--labels a,b,...]
                                     [--title T] [--json]
                                     [--error-scale log|linear]

Reads what `resbed run` leaves in a run directory (summary.json,
scenario.yaml, traces/*.csv) and writes PNG figures, report.md, report.html
and, with --json, report.json (docs/report.md describes every file). A sweep
directory (it holds sweep.json) goes to tools/sweep_report.py.

The MSE is recomputed from the traces with the definition of
core/include/resbed/run_summary.hpp,
    mse(t_k) = (1/N) sum_i ||x(t_k) - xhat_i(t_k)||^2,
(x = plant state without the disturbance, xhat_i = first n_x entries of agent
i's estimate, rows compared until the first step on which a trace has no row)
and compared with summary.json; a disagreement is reported in the table.

Layout: the files are read by runreader (tools/runreader/), the report's
view of a run is run_report/run.py, its figures run_report/figures.py, its
tables run_report/tables.py; each chapter adds figures in
chapters/<ch>/report_figures.py.

Exit codes: 0 report written, 2 bad input (a path that is not a run
directory, bad options), 1 an output file could not be written, 3
numpy/matplotlib/python3-yaml missing.
"""
import argparse
import json
import os
import sys
import warnings

try:
    import numpy as np
    from run_report import figures
    from run_report.figures import plt
    from run_report.run import InputError, Run
    from run_report.tables import WriteError, json_number, safe_name, write_html, write_markdown, write_text
    from runreader import chapters
except ImportError as exc:  # pragma: no cover - depends on the interpreter
    sys.stderr.write("report.py: needs numpy, matplotlib and python3-yaml (%s); run it with /usr/bin/python3 "
                     "(Debian: apt-get install python3-numpy python3-matplotlib python3-yaml)\n" % exc)
    sys.exit(3)


def chapter_figure_modules():
    """The chapters' figure plugins: every chapters/<ch>/report_figures.py. A
    plugin defines figures(run, report) -> [(file suffix, draw(run, out_dir,
    args))], where `report` is run_report.figures (save, shade_attacks,
    internals_column, plt, np, ... to draw with); it returns [] for a run of
    another chapter. A plugin that fails to load is reported, never fatal."""
    if hasattr(chapter_figure_modules, "cache"):
        return chapter_figure_modules.cache
    modules = []
    for chapter, path in chapters.chapter_files("report_figures.py"):
        try:
            modules.append((chapter, chapters.load_module("resbed_%s_report_figures" % chapter, path)))
        except Exception as exc:
            sys.stderr.write("report.py: %s not loaded (%s: %s)\n" % (path, type(exc).__name__, str(exc)[:200]))
    chapter_figure_modules.cache = modules
    return modules


def chapter_figures(run):
    out = []
    for chapter, module in chapter_figure_modules():
        try:
            out.extend(module.figures(run, figures))
        except Exception as exc:  # a plugin bug: the run says so, the report goes on
            run.problems.append("%s figures not drawn (%s: %s)" % (chapter, type(exc).__name__, str(exc)[:200]))
    return out


def figures_of(run):
    """(file suffix, draw(run, out_dir, args)) of every figure of a run; the
    signal/threshold pairs follow the roles its agents declare (pair_figures),
    and the chapters add theirs (chapter_figures)."""
    pairs = []
    try:
        pairs = figures.pair_figures(run)
    except Exception as exc:  # a malformed summary: no pair figures, the run says why
        run.problems.append("no signal/threshold figures (%s: %s)" % (type(exc).__name__, str(exc)[:200]))
    return [
        ("states", lambda run, out, args: figures.fig_states(run, out)),
        ("error_norm", lambda run, out, args: figures.fig_error(run, out, args.error_scale)),
        ("eps_hat", lambda run, out, args: figures.fig_eps_hat(run, out)),
    ] + [(suffix, lambda run, out, args, f=(suffix, signal, threshold, shade, title): figures.fig_pair(run, out, *f))
         for suffix, signal, threshold, shade, title in pairs] + [
        ("events", lambda run, out, args: figures.fig_events(run, out)),
    ] + chapter_figures(run) + [
        ("internals", lambda run, out, args: figures.fig_other_internals(run, out)),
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
    mse_fig = draw("mse", "mse_comparison.png", None, lambda: figures.fig_mse(runs, out_dir, args.title))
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
