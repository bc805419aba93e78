"""Reading what resbed writes: run directories, sweep directories, and each
chapter's Python plugins (docs/report.md, docs/sweeps.md).

    files     bounded, validated reading of text, JSON, CSV and YAML
    summary   summary.json checked key by key (a bad value is a named problem)
    run       RunDir: one run directory (summary, scenario, traces, tables)
    sweep     Sweep: one `resbed sweep` directory (plan, runs, cells)
    results   what every chapter's results script shares: checks, claim
              tables, seed tables, RESULTS.md blocks, the command line
    chapters  discovery of chapters/*/ plugins (figures, multi-process
              cases, committed digests)

tools/report.py, tools/sweep_report.py and chapters/chN/chN_results.py use
it; it needs the standard library, numpy and python3-yaml (/usr/bin/python3).
"""
