#!/usr/bin/python3
"""Benchmark of resbed's LMI designs: CSDP (inside `resbed design`) against
CVXOPT conelp on the very same SDP, same machine, same run.

Times are the solver calls only (CSDP's easy_sdp as measured by resbed,
CVXOPT's solvers.sdp as measured here), median of --repeat runs; the
`resbed design` wall time (scenario load, problem build, solve, verification,
YAML) is reported too. Prints a Markdown table (docs/performance.md).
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
    ap.add_argument("--scenario", required=True, help="scenario with a luenberger design: section (chapter 3 problems)")
    ap.add_argument("--ch4-scenario", help="scenario with an event_resilient design: section (chapter 4, Theorem 4.5.1)")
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
        cases = [("flagship " + label, args.scenario, sets) for label, sets in xc.CASES]
        if args.ch4_scenario:
            cases += [(label, args.ch4_scenario, sets) for label, sets in xc.EVENT_RESILIENT_CASES]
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
