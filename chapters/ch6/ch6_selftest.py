"""`ch6_results.py --self-test`: a check or a verdict that cannot change is a
defect. On synthetic summaries with the shape of real ones (a sampled set, a
reference run of ch6_containment, a sweep over the step h, a grid sweep) it
requires that

* the failure texts of real runs are classified as they are (a named numeric
  failure inproc and over DDS; a killed, silent or unexplained process a crash);
* the unmutated set passes every acceptance check, and each acceptance
  check fails on its own mutation;
* each claim's verdict (R1, R2, C1-C6) flips on its own mutation;
* a reference run given alone passes its own checks (no sampled run is
  required of it) and decides the claims it is evidence for;
* a reference run directory inside the set is kept apart from the sampled
  run of the same scenario, and the tail inputs come from its traces;
* the grid checks pass on a synthetic sweep directory and fail on each mutation.
"""
import copy
import json
import math
import os
import tempfile

import ch6_results
from ch6_claims import CHECKED, HULL_VARIANT, LITERAL, acceptance, claims, outcome

NUMERIC_INPROC = ("agent-1 failed: agent 1 (containment_nussbaum) while integrating [2.938, 2.939] s: agent 1 "
                  "(containment_nussbaum) at t = 2.93801 s: CVODE trial state eta1_1 is inf (numeric blow-up; the "
                  "Nussbaum gains grow like e^{beta^2}) [agent 1 (containment_nussbaum) at t_k = 2.938 s: beta = "
                  "[-0.93, -0.41], u = [1.8e+18, -3.2], largest state z1_1 = 476]")
NUMERIC_DDS = "agent-1 (pid 4242) exited with code 1: " + NUMERIC_INPROC[len("agent-1 failed: "):] + " (see RUN/logs)"
BETA_LIMIT = ("agent-2 failed: agent 2 (containment_nussbaum) at t = 10.528 s: beta1 = -20.1 exceeds beta_limit 20 "
              "(Nussbaum gain ~ e^{beta^2} = 1e175)")
CVODE_FAILURE = ("agent-2 failed: agent 2 (containment_nussbaum) while integrating [0.263, 0.264] s: CVODE: CVode "
                 "returned -4 (CV_CONV_FAILURE): CVODE::CVode: At t = 0.263 and h = 4.30406e-76, the corrector "
                 "convergence test failed repeatedly or with |h| = hmin. [agent 2 (containment_nussbaum) at t_k = "
                 "0.263 s: beta = [0, 0], u = [5.17117e+151, 8.81336e+130], largest state Omega_hat2_5 = -6.86196e+92]")
DERIVATIVE = ("agent-1 failed: agent 1 (containment_nussbaum) while integrating [4.99, 4.991] s: agent 1 "
              "(containment_nussbaum) at t = 4.99 s: d/dt theta_hat1_1 is -nan (numeric blow-up; the Nussbaum gains "
              "grow like e^{beta^2}) [agent 1 (containment_nussbaum) at t_k = 4.99 s: beta = [-0.77995, -0.37435], "
              "u = [3.24527e+31, 3.44052e+30], largest state Omega_hat2_5 = 1.29192e+19]")
TOO_MUCH_WORK = ("agent-1 failed: agent 1 (containment_nussbaum) while integrating [2.938, 2.939] s: CVODE: CVode "
                 "returned -1 (CV_TOO_MUCH_WORK): CVODE::CVode: At t = 2.938, mxstep steps taken before reaching tout. "
                 "[agent 1 (containment_nussbaum) at t_k = 2.938 s: beta = [-0.92888, -0.199249], u = [1.67967e+18, "
                 "9.37962e+15], largest state Omega_hat1_5 = 2.23112e+10]")
REPEATED_RHS = ("agent-1 failed: agent 1 (containment_nussbaum) while integrating [4.992, 4.993] s: CVODE: CVode returned "
                "-10 (CV_REPTD_RHSFUNC_ERR): CVODE::CVode: At t = 4.992 repeated recoverable right-hand side function "
                "errors.; last recoverable right-hand-side failure: agent 1 (containment_nussbaum) at t = 4.992 s: d/dt "
                "Omega_hat1_1 is -inf (numeric blow-up; the Nussbaum gains grow like e^{beta^2}) [agent 1 "
                "(containment_nussbaum) at t_k = 4.992 s: beta = [-0.783861, -0.366056], u = [-1.21772e+24, -1.225e+23], "
                "largest state Omega_hat2_5 = 1.45071e+14]")
CRASHES = ["agent-1 (pid 4242) was killed by SIGSEGV",
           "agent-1 (pid 4242) exited with code 1",
           "no acknowledgement from agent-3 within 10 s",
           "agent-1 failed: agent 1 (containment_nussbaum) at t = 2.9 s: something went wrong",
           "plant: trace value is nan",
           ""]


def agent(i, follower, tx=350, err=0.3, hull=0.0, m=0.1, b=0.05):
    a = {"id": i, "transmissions": tx, "continuous_equivalent": 60001, "communication": "event",
         "min_inter_event_s": m, "inter_event_bound_estimated_s": b}
    if follower:
        a.update({"containment_error_tail": err, "in_hull_fraction_tail": hull, "time_to_enter_hull_s": None,
                  "max_abs_u": 22.0, "beta_min_j": [-0.4, -0.4], "beta_max_j": [0.0, 0.0],
                  "max_abs_z1": [0.9, 0.8], "beta_final_j": [-0.4, -0.3]})
    return a


def run(success=True, steps=60001, failure=None, faults=(), hull=0.0, mode=None, step=0.001):
    s = {"scenario": "x", "success": success, "steps_completed": steps, "steps_planned": 60001, "step_s": step,
         "sim_time_s": 60.0,
         "ch6": {"followers": [1, 2, 3], "leaders": [4, 5, 6], "faults": [dict(f) for f in faults],
                 "transmissions_fraction": {"followers": 0.006, "leaders": 0.007}},
         "agents": [agent(i, i <= 3, hull=hull) for i in range(1, 7)]}
    if failure is not None:
        s["failure"] = failure
    if mode:
        s["mode"] = mode
    return s


REVERSALS = [{"agent": 1, "delta": -1, "from_s": 1.0, "elements": [0]}, {"agent": 3, "delta": -1, "from_s": 2.0, "elements": [0]},
             {"agent": 2, "delta": 0.3, "from_s": 1.5, "elements": [1]}]
LOE = [{"agent": 2, "delta": 0.3, "from_s": 1.5, "elements": [1]}]


def synthetic():
    """(runs, references, steps): a passing set."""
    runs = {n: run() for n in CHECKED}
    runs["ch6_no_reversals"]["ch6"]["faults"] = [dict(f) for f in LOE]
    runs[HULL_VARIANT] = run(hull=1.0)
    runs[LITERAL] = run(False, 2938, NUMERIC_INPROC, REVERSALS)
    runs["ch6_fixed_sign"] = run(False, 263, BETA_LIMIT.replace("10.528", "0.263"), REVERSALS)
    ref = run(faults=REVERSALS, mode="reference")
    for a, tail in zip(ref["agents"][:3], (0.3354, 0.3359, 0.2509)):
        a.update({"max_abs_z1": [117.4446, 3.1], "beta_final_j": [-math.pi + 2e-4, -0.2], "max_abs_u": 4.6e13,
                  "containment_error_tail": tail})
    ref["agents"][4].update(min_inter_event_s=5e-4, inter_event_bound_estimated_s=1e-4)  # finer than a step: fine here
    steps = [(1e-3, run(False, 2938, NUMERIC_INPROC, REVERSALS)),
             (1e-4, run(False, 29380, NUMERIC_INPROC, REVERSALS, step=1e-4)),
             (1e-5, run(True, 60001, None, REVERSALS, step=1e-5))]
    return runs, {LITERAL: ref}, steps


def edit(fn):
    def mutate(data):
        fn(*data)
    mutate.__name__ = fn.__name__
    return mutate


# (the check that must fail: its run and the start of its name, the mutation)
@edit
def crash_literal(r, ref, st): r[LITERAL]["failure"] = CRASHES[0]
@edit
def unnamed_literal(r, ref, st): r[LITERAL]["failure"] = CRASHES[3]
@edit
def unbounded_u(r, ref, st): r["ch6_no_faults"]["agents"][0]["max_abs_u"] = 5e3
@edit
def lost_u(r, ref, st): r["ch6_no_faults"]["agents"][1]["max_abs_u"] = None
@edit
def many_tx(r, ref, st): r["ch6_no_faults"]["ch6"]["transmissions_fraction"]["followers"] = 1.0
@edit
def zeno_step(r, ref, st): r["ch6_no_faults"]["agents"][4]["min_inter_event_s"] = 0.001
@edit
def zeno_bound(r, ref, st): r["ch6_no_faults"]["agents"][1]["min_inter_event_s"] = 0.04
@edit
def incomplete(r, ref, st): r["ch6_no_faults"].update(steps_completed=100, success=False, failure=NUMERIC_INPROC)
@edit
def residual(r, ref, st): r["ch6_no_reversals"]["agents"][2]["containment_error_tail"] = 0.9
@edit
def out_of_hull(r, ref, st): r[HULL_VARIANT]["agents"][0]["in_hull_fraction_tail"] = 0.5
@edit
def missing(r, ref, st): del r[HULL_VARIANT]
@edit
def reference_fails(r, ref, st): ref[LITERAL].update(success=False, steps_completed=2940, failure=NUMERIC_INPROC)
@edit
def reference_inf(r, ref, st): ref[LITERAL]["agents"][0]["max_abs_z1"] = [float("inf"), 3.1]
@edit
def step_crash(r, ref, st): st[1][1]["failure"] = CRASHES[2]
@edit
def reference_zeno(r, ref, st): ref[LITERAL]["agents"][4]["min_inter_event_s"] = 0.0
@edit
def reference_below_bound(r, ref, st): ref[LITERAL]["agents"][1]["min_inter_event_s"] = 0.04
@edit
def reference_peak_off(r, ref, st): ref[LITERAL]["agents"][2]["max_abs_z1"] = [119.0, 3.1]
@edit
def reference_tail_off(r, ref, st): ref[LITERAL]["agents"][1]["containment_error_tail"] = 0.30


CHECK_MUTATIONS = [
    (LITERAL, "ends in a named numeric failure", crash_literal),
    (LITERAL, "ends in a named numeric failure", unnamed_literal),
    ("ch6_no_faults", "signals bounded", unbounded_u),
    ("ch6_no_faults", "signals bounded", lost_u),
    ("ch6_no_faults", "follower transmissions", many_tx),
    ("ch6_no_faults", "no Zeno", zeno_step),
    ("ch6_no_faults", "no Zeno", zeno_bound),
    ("ch6_no_faults", "completes", incomplete),
    ("ch6_no_reversals", "tail containment error", residual),
    (HULL_VARIANT, "every follower in the hull", out_of_hull),
    (HULL_VARIANT, "run present", missing),
    (LITERAL + " (reference)", "reference: completes", reference_fails),
    (LITERAL + " (reference)", "reference: completes", reference_inf),
    (LITERAL + " over h", "step sweep", step_crash),
    (LITERAL + " (reference)", "reference: no Zeno", reference_zeno),
    (LITERAL + " (reference)", "reference: no Zeno", reference_below_bound),
    (LITERAL + " (reference)", "reference: agrees with the independent", reference_peak_off),
    (LITERAL + " (reference)", "reference: agrees with the independent", reference_tail_off),
]


# (claim id, mutation): each flips that claim's verdict.
@edit
def beta_off(r, ref, st): ref[LITERAL]["agents"][2]["beta_final_j"] = [-math.pi + 5e-3, -0.2]
@edit
def all_steps_survive(r, ref, st): [s.update(success=True, steps_completed=60001) for _, s in st]
@edit
def reference_in_hull(r, ref, st): [a.update(in_hull_fraction_tail=1.0) for a in ref[LITERAL]["agents"][:3]]
@edit
def reference_residual(r, ref, st): ref[LITERAL]["agents"][1]["containment_error_tail"] = 0.9
@edit
def sampled_survives(r, ref, st): [r[n].update(success=True, steps_completed=60001) for n in (LITERAL, "ch6_fixed_sign")]
@edit
def leaders_tx(r, ref, st): r["ch6_no_reversals"]["ch6"]["transmissions_fraction"]["leaders"] = 0.5
@edit
def fixed_sign_crash(r, ref, st): r["ch6_fixed_sign"]["failure"] = CRASHES[1]


CLAIM_MUTATIONS = [("R1", beta_off), ("R1", reference_fails), ("R2", all_steps_survive), ("C1", reference_in_hull),
                   ("C2", reference_residual), ("C3", sampled_survives), ("C4", leaders_tx), ("C5", zeno_step), ("C5", reference_zeno),
                   ("C6", fixed_sign_crash)]


def classification_misses():
    misses = []
    for text, want in [(NUMERIC_INPROC, ("numeric", 1, "eta1_1")), (NUMERIC_DDS, ("numeric", 1, "eta1_1")),
                       (BETA_LIMIT, ("numeric", 2, "beta1")),
                       (CVODE_FAILURE, ("numeric", 2, "Omega_hat2_5 CV_CONV_FAILURE")),
                       (DERIVATIVE, ("numeric", 1, "theta_hat1_1")),
                       (TOO_MUCH_WORK, ("numeric", 1, "Omega_hat1_5 CV_TOO_MUCH_WORK")),
                       (REPEATED_RHS, ("numeric", 1, "Omega_hat1_1"))] + [(c, ("crash", None, None)) for c in CRASHES]:
        o = outcome({"success": False, "steps_completed": 10, "steps_planned": 20, "step_s": 0.001, "failure": text})
        if (o.kind, o.agent, o.quantity) != want:
            misses.append("outcome of %r: %s" % (text[:60], (o.kind, o.agent, o.quantity)))
    o = outcome({"success": False, "steps_completed": 2938, "steps_planned": 60001, "step_s": 0.001, "failure": NUMERIC_INPROC})
    if o.t != 2.93801 or o.u_at_failure != 1.8e18:
        misses.append("numeric failure: t %s, u %s" % (o.t, o.u_at_failure))
    return misses


def tail_input_misses():
    """tail_inputs reads u_bar_i,j from a follower's record over the tail only,
    and a reference directory among the sampled runs is found and kept apart."""
    misses = []
    with tempfile.TemporaryDirectory() as d:
        ref = run(faults=REVERSALS, mode="reference")
        ref["scenario"] = LITERAL
        ref["ch6"]["tail_start_s"] = 1.0
        sampled = run(False, 2938, NUMERIC_INPROC, REVERSALS)
        sampled["scenario"] = LITERAL
        for sub, summary in (("ch6_containment-reference", ref), ("ch6_containment", sampled)):
            os.makedirs(os.path.join(d, sub, "traces"))
            with open(os.path.join(d, sub, "summary.json"), "w") as f:
                json.dump(summary, f)
        rows = [(0.0, 100.0, 7.0), (1.0, -5.0, 0.5), (2.0, 3.0, -0.25), (3.0, 4.0, 1.0)]
        with open(os.path.join(d, "ch6_containment-reference", "traces", "estimate_agent_1.csv"), "w") as f:
            f.write("step,time," + ",".join("z%d" % k for k in range(1, 12)) + "\n")
            for k, (t, u1, u2) in enumerate(rows):
                f.write("%d,%g,0,0,0,0,%g,%g,0,0,0,0,0\n" % (k, t, u1, u2))
        found = {}
        runs, refs = ch6_results.load(d, (), found)
        if sorted(runs) != [LITERAL] or sorted(refs) != [LITERAL] or refs[LITERAL].get("mode") != "reference":
            misses.append("load: sampled %s, reference %s" % (sorted(runs), sorted(refs)))
        tails = ch6_results.tail_inputs(found[LITERAL], refs[LITERAL]) if LITERAL in found else {}
        want = {1: [(5.0, 4.0), (1.0, 0.5)]}
        if tails != want:
            misses.append("tail_inputs: %s, want %s" % (tails, want))
    print("self-test: reference directory and tail inputs: %s" % ("ok" if not misses else "MISSED"))
    return misses


def grid_misses():
    """The grid checks pass on a synthetic sweep directory and fail on each mutation."""
    def cell(delta, success, steps, failure="", umax=22.0):
        r = run(success, steps, failure or None, [{"agent": 1, "delta": delta, "from_s": 1.0, "elements": [0]}])
        r["agents"][0]["max_abs_u"] = umax
        return r
    good = [cell(-1, False, 2938, NUMERIC_INPROC), cell(0.5, True, 60001)]
    mutations = [None, ("loe_fails", lambda c: c.__setitem__(1, cell(0.5, False, 100, NUMERIC_INPROC))),
                 ("loe_unbounded", lambda c: c.__setitem__(1, cell(0.5, True, 60001, umax=5e3))),
                 ("crash", lambda c: c.__setitem__(0, cell(-1, False, 2938, CRASHES[0]))),
                 ("unexplained", lambda c: c.__setitem__(0, cell(-1, False, 2938, CRASHES[4]))),
                 ("not_run", lambda c: c.__setitem__(1, None))]
    misses = []
    for m in mutations:
        cells = copy.deepcopy(good)
        if m:
            m[1](cells)
        with tempfile.TemporaryDirectory() as d:
            plan = []
            for i, c in enumerate(cells):
                plan.append({"id": "ch6_containment/c%d/seed-6" % i, "dir": "runs/c%d" % i,
                             "overrides": ["seed=6", "attacks[0].delta=%s" % good[i]["ch6"]["faults"][0]["delta"]]})
                os.makedirs(os.path.join(d, "runs/c%d" % i))
                if c is not None:
                    with open(os.path.join(d, "runs/c%d" % i, "summary.json"), "w") as f:
                        json.dump(c, f)
            with open(os.path.join(d, "sweep.json"), "w") as f:
                json.dump({"grid": [{"key": "attacks[0].delta"}], "overrides": [], "runs": plan}, f)
            _, ok = ch6_results.grid_report(d)
        name = m[0] if m else "unmutated grid"
        if ok != (m is None):
            misses.append("grid %s: ok = %s" % (name, ok))
        print("self-test: grid %s: %s" % (name, "ok" if ok == (m is None) else "MISSED"))
    return misses


def self_test():
    misses = classification_misses()
    base = synthetic()
    failing = [c for c in acceptance(*base) if not c.ok]
    if failing:
        misses.append("the synthetic set should pass: %s" % failing)
    for target_run, target, mutate in CHECK_MUTATIONS:
        data = copy.deepcopy(base)
        mutate(data)
        hit = [c for c in acceptance(*data) if not c.ok and c.run == target_run and c.name.startswith(target)]
        print("self-test: %s: %s" % (mutate.__name__, "fails '%s' of %s" % (target, target_run) if hit else "MISSED"))
        if not hit:
            misses.append(mutate.__name__)
    before = {c.cid: c.ok for c in claims(*base)}
    for cid, mutate in CLAIM_MUTATIONS:
        data = copy.deepcopy(base)
        mutate(data)
        after = {c.cid: c.ok for c in claims(*data)}
        flipped = after[cid] != before[cid] and after[cid] is not None
        print("self-test: claim %s (%s): %s -> %s%s" % (cid, mutate.__name__, before[cid], after[cid],
                                                       "" if flipped else " MISSED"))
        if not flipped:
            misses.append("claim %s" % cid)
    unflipped = sorted(set(before) - {cid for cid, _ in CLAIM_MUTATIONS})
    if unflipped:
        misses.append("claims without a mutation: %s" % unflipped)
    none = claims({}, {}, None)
    if any(c.ok is not None for c in none if c.cid in ("R1", "R2", "C4", "C5", "C6")):
        misses.append("a claim without its runs must be undecided, not a verdict")
    _, refs, _ = synthetic()
    alone = [c for c in acceptance({}, refs, None) if not c.ok]
    if alone:
        misses.append("a reference run alone should pass its own checks: %s" % alone)
    decided = {c.cid: c.ok for c in claims({}, refs, None)}
    if decided["R1"] is not True or decided["C2"] is not True or decided["C4"] is not True or decided["C5"] is not True:
        misses.append("a reference run alone decides R1, C2, C4 and C5: %s" % decided)
    misses += tail_input_misses()
    misses += grid_misses()
    print("self-test: %s" % ("every check and verdict flips on its mutation" if not misses else "MISSED: " + "; ".join(misses)))
    return 1 if misses else 0
