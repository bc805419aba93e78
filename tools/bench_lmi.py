#!/usr/bin/python3
"""Benchmark of resbed's LMI designs: CSDP (inside `resbed design`) against
CVXOPT conelp on the very same SDP, same machine, same run.

Times are the solver calls only (CSDP's easy_sdp as measured by resbed,
CVXOPT's solvers.sdp as measured here), median of --repeat runs; the
`resbed design` wall time (scenario load, problem build, solve, verification,
YAML) is reported too (for the chapter 3 rows: one design's wall time split
over the SDPs it solves). Prints a Markdown table (docs/performance.md).
Exit code 1 when any optimum differs from CVXOPT's by more than 1e-6
(relative), 77 without CVXOPT: CTest lmi_crosscheck_cvxopt_ch3 runs it with
--repeat 1 on the chapter 3 designs.
"""
import argparse
import os
import platform
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lmi_crosscheck as xc  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resbed", required=True)
    ap.add_argument("--scenario", help="scenario with a luenberger design: section (the flagship designs)")
    ap.add_argument("--ch4-scenario", help="scenario with an event_resilient design: section (chapter 4, Theorem 4.5.1)")
    ap.add_argument("--ch3-scenario", action="append", default=[],
                    help="scenario with a ch3_* design: section (chapter 3, Theorems 3.3.1/3.4.1/3.5.1); repeatable")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    if not xc.load_cvxopt():
        print("SKIPPED: CVXOPT is not available for %s" % sys.executable)
        return 77
    import cvxopt
    print("machine: %s, %s, python %s, cvxopt %s, %d CPUs" % (platform.node(), platform.processor() or platform.machine(),
                                                              platform.python_version(), cvxopt.__version__, os.cpu_count()))
    print()
    print("| problem | unknowns | LMI blocks (largest) | CSDP [s] | CVXOPT conelp [s] | speed-up | optimum CSDP | optimum CVXOPT | rel. diff | `resbed design` wall [s] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    worst = 0.0
    with tempfile.TemporaryDirectory() as wd:
        cases = [("flagship " + label, args.scenario, sets) for label, sets in xc.CASES] if args.scenario else []
        if args.ch4_scenario:
            cases += [(label, args.ch4_scenario, sets) for label, sets in xc.EVENT_RESILIENT_CASES]
        for j, scenario in enumerate(args.ch3_scenario):
            # One resbed design solves several SDPs (the gamma^2 / epsilon minimisations); each is a row.
            runs = [xc.run_design(args.resbed, scenario, [], wd, "c%d_%d" % (j, r)) for r in range(args.repeat)]
            for p, first in enumerate(runs[0][0]["problems"]):
                csdp_t = [run[0]["problems"][p]["csdp"]["seconds"] for run in runs]
                cvx = [xc.solve_cvxopt(run[0]["problems"][p]) for run in runs]
                obj = cvx[-1][1]
                ref = first["csdp"]["objective"]
                rel = abs(obj - ref) / max(1.0, abs(ref))
                worst = max(worst, rel)
                c, v = statistics.median(csdp_t), statistics.median(x[3] for x in cvx)
                blocks = first["blocks"]
                print("| %s | %d | %d (%d) | %.4f | %.4f | %.1fx | %.9g | %.9g | %.1e | %.3f |"
                      % (first["label"] + " (" + os.path.basename(scenario) + ")", first["nz"], len(blocks),
                         max(b["size"] for b in blocks), c, v, v / c, ref, obj, rel,
                         statistics.median(run[1] for run in runs) / len(runs[0][0]["problems"])))
        for k, (label, scenario, sets) in enumerate(cases):
            csdp_t, cvx_t, wall_t = [], [], []
            for r in range(args.repeat):
                sdp, wall = xc.run_design(args.resbed, scenario, sets, wd, "b%d_%d" % (k, r))
                status, obj, _, secs = xc.solve_cvxopt(sdp)
                csdp_t.append(sdp["csdp"]["seconds"])
                cvx_t.append(secs)
                wall_t.append(wall)
            ref = sdp["csdp"]["objective"]
            rel = abs(obj - ref) / max(1.0, abs(ref))
            worst = max(worst, rel)
            c, v = statistics.median(csdp_t), statistics.median(cvx_t)
            blocks = sdp["blocks"]
            print("| %s | %d | %d (%d) | %.3f | %.3f | %.1fx | %.9g | %.9g | %.1e | %.3f |"
                  % (label, sdp["nz"], len(blocks), max(b["size"] for b in blocks), c, v, v / c, ref, obj, rel,
                     statistics.median(wall_t)))
    return 0 if worst <= 1e-6 else 1


if __name__ == "__main__":
    sys.exit(main())
