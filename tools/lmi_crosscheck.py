#!/usr/bin/python3
"""Cross-check of resbed's LMI designs (CSDP) with an independent solver, CVXOPT.

For each design case, `resbed design SCENARIO --export-sdp FILE` writes the SDP
it solved (minimise c^T z + c0 s.t. G_b0 + sum_j z_j G_bj >= margin_b I) plus
the variable layout and the closed-loop ingredients. This script solves the
same SDP with CVXOPT's conelp, and compares
  * the optimum (relative difference <= --rtol, default 1e-6),
  * the closed loop of each solver's gains: max Re lambda(A_cl) <= -alpha,
    with A_cl = A0 - P^-1 Q Cbar (+ P^-1 R T when L is designed).
For the event_resilient kind (Theorem 4.5.1, chapter 4) the export also holds
y = y0 + N z (the equality (4.24) is eliminated) and Atil, Ctil, Ltil; the
closed loop is A_cl = Atil - P^-1 Q Ctil + P^-1 R Ltil, required Hurwitz.
--kind selects the case list: luenberger (default, scenario with a luenberger
design: section) or event_resilient (scenario with an event_resilient one).
Exit 0 all agree, 1 a disagreement, 77 CVXOPT is not installed (CTest: skipped).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

CASES = [
    ("decay, L fixed", []),
    ("decay, L designed", ["design.design_L=true", "design.decay=1.0"]),
    ("hinf, L fixed", ["design.kind=luenberger_hinf", "design.decay=0"]),
]

# Theorem 4.5.1 (chapter 4) on a scenario with an event_resilient design: section.
EVENT_RESILIENT_CASES = [
    ("ch4, thesis W_i", []),
    ("ch4, W_i designed", ["design.design_W=true", "design.W=null"]),
]

CASE_LISTS = {"luenberger": CASES, "event_resilient": EVENT_RESILIENT_CASES}


def load_cvxopt():
    try:
        import cvxopt  # noqa: F401
        from cvxopt import solvers  # noqa: F401
        return True
    except ImportError:
        return False


def run_design(resbed, scenario, sets, workdir, tag):
    sdp = os.path.join(workdir, tag + ".sdp.json")
    out = os.path.join(workdir, tag + ".gains.yaml")
    cmd = [resbed, "design", scenario, "--out", out, "--export-sdp", sdp]
    for s in sets:
        cmd += ["--set", s]
    t0 = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        raise RuntimeError("resbed design failed (%d): %s%s" % (r.returncode, r.stdout, r.stderr))
    with open(sdp) as f:
        return json.load(f), wall


def solve_cvxopt(sdp, tol=1e-8):
    """CVXOPT conelp on the exported SDP; retries with a 10x looser tolerance
    if conelp breaks down (it divides by zero at very tight tolerances)."""
    try:
        return _solve_cvxopt(sdp, tol)
    except (ZeroDivisionError, ArithmeticError, ValueError):
        return _solve_cvxopt(sdp, 10 * tol)


def _solve_cvxopt(sdp, tol):
    from cvxopt import matrix, spmatrix, solvers
    nz = sdp["nz"]
    c = matrix(sdp["c"], (nz, 1), "d")
    Gs, hs = [], []
    for b in sdp["blocks"]:
        s = b["size"]
        vals, rows, cols = [], [], []
        for z, i, j, v in b["coef"]:
            vals.append(-v)
            rows.append(i + j * s)
            cols.append(z)
        Gs.append(spmatrix(vals, rows, cols, (s * s, nz)))
        h = matrix(0.0, (s, s))
        for i in range(s):
            for j in range(s):
                h[i, j] = b["g0"][i][j] - (b["margin"] if i == j else 0.0)
        hs.append(h)
    solvers.options.update({"show_progress": False, "abstol": tol, "reltol": tol, "feastol": tol, "maxiters": 200})
    t0 = time.perf_counter()
    sol = solvers.sdp(c, Gs=Gs, hs=hs)
    seconds = time.perf_counter() - t0
    z = [sol["x"][k] for k in range(nz)] if sol["x"] is not None else None
    obj = (sum(sdp["c"][k] * z[k] for k in range(nz)) + sdp["c0"]) if z else float("nan")
    return sol["status"], obj, z, seconds


def spectral_abscissa(sdp, z):
    import numpy as np
    if sdp.get("kind") == "event_resilient":
        return _spectral_abscissa_er(sdp, z)
    def var(name):
        v = sdp["variables"][name]
        M = np.zeros((v["rows"], v["cols"]))
        for r, c, k in v["layout"]:
            M[r, c] = z[k]
            if v["symmetric"]:
                M[c, r] = z[k]
        return M
    P, Q = var("P"), var("Q")
    A0 = np.array(sdp["closed_loop"]["A0"])
    Cbar = np.array(sdp["closed_loop"]["Cbar"])
    Acl = A0 - np.linalg.solve(P, Q) @ Cbar
    if "R" in sdp["variables"]:
        Acl = Acl + np.linalg.solve(P, var("R")) @ np.array(sdp["closed_loop"]["T"])
    return float(np.max(np.linalg.eigvals(Acl).real))


def _spectral_abscissa_er(sdp, z):
    """A_cl = Atil - P^-1 Q Ctil + P^-1 R Ltil, P = diag(P1, P2), Q = [Q1; Q2], R = [R1; R2], y = y0 + N z."""
    import numpy as np
    y = np.array(sdp["y0"], dtype=float)
    for r, c, v in sdp["N"]:
        y[r] += v * z[c]
    def var(name):
        v = sdp["variables"][name]
        M = np.zeros((v["rows"], v["cols"]))
        for r, c, k in v["layout"]:
            M[r, c] = y[k]
            if v["symmetric"]:
                M[c, r] = y[k]
        return M
    P1, P2 = var("P1"), var("P2")
    P = np.block([[P1, np.zeros((P1.shape[0], P2.shape[1]))], [np.zeros((P2.shape[0], P1.shape[1])), P2]])
    Q = np.vstack([var("Q1"), var("Q2")])
    R = np.vstack([var("R1"), var("R2")])
    cl = sdp["closed_loop"]
    Acl = np.array(cl["Atil"]) - np.linalg.solve(P, Q) @ np.array(cl["Ctil"]) + np.linalg.solve(P, R) @ np.array(cl["Ltil"])
    return float(np.max(np.linalg.eigvals(Acl).real))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resbed", required=True, help="the resbed executable")
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--rtol", type=float, default=1e-6)
    ap.add_argument("--kind", choices=sorted(CASE_LISTS), default="luenberger")
    args = ap.parse_args()
    if not load_cvxopt():
        print("SKIPPED: CVXOPT (python3-cvxopt) is not available for %s; the LMI cross-check did not run" % sys.executable)
        return 77
    failures = 0
    with tempfile.TemporaryDirectory() as wd:
        for k, (label, sets) in enumerate(CASE_LISTS[args.kind]):
            sdp, _ = run_design(args.resbed, args.scenario, sets, wd, "case%d" % k)
            status, obj, z, secs = solve_cvxopt(sdp)
            ref = sdp["csdp"]["objective"]
            rel = abs(obj - ref) / max(1.0, abs(ref))
            alpha = sdp["decay"]
            sa_cvx = spectral_abscissa(sdp, z) if z else float("nan")
            sa_csdp = sdp["csdp"]["max_real_eigenvalue"]
            if alpha > 0:
                ok_cl = sa_cvx <= -alpha + 1e-7 and sa_csdp <= -alpha + 1e-9
            else:  # event_resilient: Hurwitz; luenberger_hinf: alpha = 0
                ok_cl = sa_cvx < 0 and sa_csdp < 0
            ok = status == "optimal" and rel <= args.rtol and ok_cl
            failures += not ok
            print("%-20s CSDP %s obj %.9g (%.3f s) | CVXOPT %s obj %.9g (%.3f s) | rel diff %.1e | "
                  "max Re lambda: CSDP %.6f, CVXOPT %.6f (need <= %g) | %s"
                  % (label, sdp["csdp"]["status"], ref, sdp["csdp"]["seconds"], status, obj, secs, rel,
                     sa_csdp, sa_cvx, -alpha, "OK" if ok else "MISMATCH"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
