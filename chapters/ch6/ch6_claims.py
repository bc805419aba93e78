"""Chapter 6's verdicts, computed from run summaries (chapters/ch6/ch6_results.py
prints them, ch6_selftest.py shows that each can fail).

A run's outcome (outcome()) is one of
  completed   it succeeded and ran every planned step;
  numeric     it failed with a failure text that names the agent, the time t
              and the quantity (`agent 1 (containment_nussbaum) at t = 2.93801 s:
              CVODE trial state eta1_1 is inf (numeric blow-up ...)`, or `beta1 =
              ... exceeds beta_limit`): the controller's own, named numeric failure;
  crash       a process died (killed by a signal, exited without such a text),
              went silent (no acknowledgement, a timeout), or anything else.
A crash is never a pass: the checks that accept a failure accept only a
named numeric one.

Runs are summaries (dicts of summary.json) keyed by scenario name; a
reference run (`resbed reference`, "mode": "reference") of the same scenario
is kept apart from the sampled one.
"""
import math
import re

from runreader.results import Check

LITERAL = "ch6_containment"
LABELS = {
    "ch6_containment": "section 6.5 as printed (faults, events, Nussbaum)",
    "ch6_no_faults": "as printed, without faults",
    "ch6_no_reversals": "as printed, only the faults with delta > 0 (0.7, 0.3, 0.5)",
    "ch6_continuous": "as printed, continuous communication",
    "ch6_continuous_no_faults": "continuous communication, without faults",
    "ch6_fixed_sign": "ablation: Nussbaum gain replaced by +1 (faults)",
    "ch6_fixed_minus": "ablation: gain replaced by -1, the true pre-fault direction (faults)",
    "ch6_fixed_minus_no_faults": "ablation: gain replaced by -1, without faults",
    "ch6_double_reversal": "not in the thesis: both actuators of follower 2 reversed at 10 s",
    "ch6_sigma5": "VARIANT sigma = 5 (faults)",
    "ch6_sigma5_no_faults": "VARIANT sigma = 5, without faults",
}
ORDER = list(LABELS)
ABLATIONS = [n for n, label in LABELS.items() if label.startswith("ablation")]
CHECKED = ["ch6_no_faults", "ch6_sigma5_no_faults", "ch6_no_reversals"]
HULL_VARIANT = "ch6_sigma5_no_faults"
U_MAX = 1e3          # torque units: 45x the largest |u| of the no-fault run at sigma = 1 (22)
EVENT_FRACTION = 0.1  # events must save at least 90 % of continuous communication
RESIDUAL = 0.5        # rad: half the leaders' unit amplitude
IN_HULL = 0.8         # fraction of the tail
BETA_TOL = 1e-3       # R1: beta_{i,1} at the end within this of -pi (the invariant (6.28) for delta = -1)
R1_FOLLOWERS = (1, 3)  # the followers whose first actuator is reversed in section 6.5
# An integration of the continuous closed loop of ch6_containment written outside this
# repository (the same equations term by term, Radau IIA): the peak of |z_{i,1,1}| of the
# reversed followers and the tail containment errors of followers 1-3. A reference run of
# ch6_containment must agree within these tolerances, fixed before any run of ours.
INDEPENDENT_PEAK_Z1 = 117.44      # rad, followers 1 and 3 (where H_1 = 0 at beta = -2.9843)
INDEPENDENT_PEAK_TOL = 0.01       # relative
INDEPENDENT_TAIL = (0.336, 0.347, 0.249)  # rad, followers 1, 2, 3
INDEPENDENT_TAIL_TOL = 0.10       # relative


# --------------------------------------------------------------------------- one run


def mode(s):
    return s.get("mode", "sampled")


def completed(s):
    return s.get("success") is True and s.get("steps_completed") == s.get("steps_planned")


def followers(s):
    ids = (s.get("ch6") or {}).get("followers", [1, 2, 3])
    return [a for a in s.get("agents", []) if a.get("id") in ids]


def leaders(s):
    ids = (s.get("ch6") or {}).get("leaders", [4, 5, 6])
    return [a for a in s.get("agents", []) if a.get("id") in ids]


def follower(s, i):
    return next((a for a in followers(s) if a.get("id") == i), {})


def fraction(s, who):
    return ((s.get("ch6") or {}).get("transmissions_fraction") or {}).get(who)


def deltas(s):
    return [f.get("delta") for f in (s.get("ch6") or {}).get("faults", [])]


def has_reversal(s):
    return any(d is not None and d < 0 for d in deltas(s))


CRASH_RE = re.compile(r"was killed by|killed by signal|no acknowledgement from|timed out|went silent|"
                      r"did not answer|lost contact|interrupted by", re.I)
AGENT_RE = re.compile(r"agent (\d+) \([a-z_]+\)")
TIME_RE = re.compile(r"at t(?:_k)? = ([-+0-9.eE]+) s")
# The quantity a failure names: `<what> <name> is inf|nan|not finite` (a state, a CVODE
# trial state, d/dt of one), beta over beta_limit, or CVODE's failure with the largest state.
QUANTITY_RES = [re.compile(r"\b([A-Za-z_][\w.]*) is (?:not finite|[-+]?(?:inf|nan)\b)"),
                re.compile(r"\b(beta\d+) = [^ ]+ exceeds beta_limit"),
                re.compile(r"CVODE: CVode returned -?\d+ \((CV_[A-Z_]+)\).*largest state ([A-Za-z_][\w.]*) = ")]
U_RE = re.compile(r"\bu = \[([^\]]*)\]")


class Outcome:
    """kind: completed | numeric | crash; for a numeric failure the agent, t and
    the quantity it names; t_end the time the run ended; u_at_failure the
    largest |u| the failure text reports (the failing step's input)."""

    def __init__(self, kind, t_end, agent=None, t=None, quantity=None, text="", u_at_failure=None):
        self.kind, self.t_end, self.agent, self.t, self.quantity = kind, t_end, agent, t, quantity
        self.text, self.u_at_failure = text, u_at_failure

    def describe(self):
        if self.kind == "completed":
            return "completes (%.0f s)" % self.t_end
        if self.kind == "numeric":
            return "numeric failure at t = %.4g s: agent %s, %s" % (self.t, self.agent, self.quantity)
        return "crash at %.3f s: %s" % (self.t_end, self.text[:120])


def end_time(s):
    """t at which the run ended: the failing step's t_k (steps 0..k-1 completed), or the end."""
    if completed(s):
        return s.get("sim_time_s", (s.get("steps_completed", 1) - 1) * s.get("step_s", 0.0))
    return s.get("steps_completed", 0) * s.get("step_s", 0.0)


def outcome(s):
    t_end = end_time(s)
    if completed(s):
        return Outcome("completed", t_end)
    text = s.get("failure") or ""
    agent, t = AGENT_RE.search(text), TIME_RE.search(text)
    quantity = next((" ".join(m.groups()[::-1]) if len(m.groups()) > 1 else m.group(1)
                     for m in (rx.search(text) for rx in QUANTITY_RES) if m), None)
    u = U_RE.search(text)
    u_max = None
    if u:
        try:
            u_max = max(abs(float(v)) for v in u.group(1).replace(",", " ").split())
        except ValueError:
            u_max = None
    if CRASH_RE.search(text) or not (agent and t and quantity):
        return Outcome("crash", t_end, text=text)
    return Outcome("numeric", t_end, int(agent.group(1)), float(t.group(1)), quantity, text, u_max)


def max_u(s):
    """The largest |u| the followers' final stats record (None: lost with a failed agent)."""
    us = [a.get("max_abs_u") for a in followers(s)]
    return max(us) if us and all(u is not None for u in us) else None


def zeno_ok(a, h):
    """min inter-event >= the estimated Lemma 6.3.1 bound and > h (event rule
    only). h is the step of a sampled run (an event can only fall on a sample
    instant: two in consecutive steps is accumulation at that resolution);
    None for a reference run, whose events are located in continuous time:
    there the bound alone decides, and a zero interval fails."""
    if a.get("communication") != "event":
        return True
    m, b = a.get("min_inter_event_s"), a.get("inter_event_bound_estimated_s")
    if m is None:  # fewer than two events: nothing to accumulate
        return True
    floor = h * 1.5 if h is not None else 0.0
    return m > floor and (b is None or m >= b)


def event_resolution(s):
    """The h zeno_ok judges a run's events at (None: a reference run)."""
    return None if mode(s) == "reference" else s.get("step_s", 1e-3)


def per(agents, key, digits=3):
    return " / ".join(fmt(a.get(key), digits) for a in agents)


def fmt(v, digits=3):
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, list):
        return "[" + ", ".join(fmt(x, digits) for x in v) + "]"
    if not math.isfinite(v):
        return str(v)
    if v != 0 and (abs(v) < 1e-2 or abs(v) >= 1e4):
        return "%.2e" % v
    return "%.*g" % (digits, v)


# --------------------------------------------------------------------------- acceptance checks


def acceptance(runs, references=None, steps=None):
    """The acceptance checks (Checks with run = the scenario): runs = sampled
    runs {name: summary}, references = reference runs, steps = [(h, summary)]
    of the step sweep."""
    out = []
    s = runs.get(LITERAL)
    if s is None:
        if runs:  # a set of sampled runs was given: it must hold the printed one
            out.append(Check("run present", False, "no run", run=LITERAL))
    elif not completed(s):
        o = outcome(s)
        out.append(Check("ends in a named numeric failure of an agent (agent, t, quantity), not a crash",
                         o.kind == "numeric", o.describe(), run=LITERAL))
    for name, s in runs.items():
        if not completed(s):
            continue
        fs = followers(s)
        umax = max((a.get("max_abs_u") if a.get("max_abs_u") is not None else math.inf) for a in fs) if fs else math.inf
        out.append(Check("signals bounded: max |u| < %g" % U_MAX, umax < U_MAX, "max |u| = %s" % fmt(umax), run=name))
        if all(a.get("communication") == "event" for a in fs):
            fr = fraction(s, "followers")
            out.append(Check("follower transmissions < %g of continuous" % EVENT_FRACTION,
                             fr is not None and fr < EVENT_FRACTION, "fraction = %s" % fmt(fr), run=name))
        bad = [a["id"] for a in s.get("agents", []) if not zeno_ok(a, event_resolution(s))]
        out.append(Check("no Zeno: min inter-event >= estimated bound and > h", not bad,
                         "violated by %s" % bad if bad else "every agent", run=name))
    for name in CHECKED:
        s = runs.get(name)
        if s is None:
            if runs:
                out.append(Check("run present", False, "no run", run=name))
            continue
        out.append(Check("completes", completed(s), outcome(s).describe(), run=name))
        errs = [a.get("containment_error_tail") for a in followers(s)]
        ok = completed(s) and errs and all(e is not None and e < RESIDUAL for e in errs)
        out.append(Check("tail containment error < %g rad" % RESIDUAL, bool(ok), per(followers(s), "containment_error_tail"),
                         run=name))
    s = runs.get(HULL_VARIANT)
    if s is not None:
        fr = [a.get("in_hull_fraction_tail") for a in followers(s)]
        ok = completed(s) and fr and all(f is not None and f >= IN_HULL for f in fr)
        out.append(Check("every follower in the hull >= %g of the tail" % IN_HULL, bool(ok),
                         per(followers(s), "in_hull_fraction_tail", 2), run=HULL_VARIANT))
    for name, s in (references or {}).items():
        o = outcome(s)
        z = [v for a in followers(s) for v in (a.get("max_abs_z1") or [])]
        ok = o.kind == "completed" and bool(z) and all(v is not None and math.isfinite(v) for v in z)
        out.append(Check("reference: completes with finite max |z_i,1|", ok,
                         "%s; max |z_i,1| %s" % (o.describe(), per(followers(s), "max_abs_z1")), run=name + " (reference)"))
        if o.kind == "completed":
            bad = [a["id"] for a in s.get("agents", []) if not zeno_ok(a, None)]
            out.append(Check("reference: no Zeno: min inter-event > 0 and >= estimated bound", not bad,
                             "violated by %s" % bad if bad else "every agent", run=name + " (reference)"))
        if name == LITERAL:
            out.append(independent_agreement(s))
    if steps:
        crashed = ["h = %g: %s" % (h, outcome(s).describe()) for h, s in steps if outcome(s).kind == "crash"]
        out.append(Check("step sweep: every run completes or ends in a named numeric failure, never a crash",
                         not crashed, "; ".join(crashed) or "%d runs" % len(steps), run=LITERAL + " over h"))
    return out


def independent_agreement(s):
    """The reference run of ch6_containment against the independent integration:
    the reversed followers' peak |z_{i,1,1}| within INDEPENDENT_PEAK_TOL of
    INDEPENDENT_PEAK_Z1, every follower's tail containment error within
    INDEPENDENT_TAIL_TOL of INDEPENDENT_TAIL."""
    parts, ok = [], completed(s)
    for i in R1_FOLLOWERS:
        z = (follower(s, i).get("max_abs_z1") or [None])[0]
        good = z is not None and math.isfinite(z) and abs(z - INDEPENDENT_PEAK_Z1) <= INDEPENDENT_PEAK_TOL * INDEPENDENT_PEAK_Z1
        ok = ok and good
        parts.append("F%d peak %s (%s)" % (i, fmt(z, 6), "ok" if good else "off"))
    for i, want in enumerate(INDEPENDENT_TAIL, start=1):
        e = follower(s, i).get("containment_error_tail")
        good = e is not None and abs(e - want) <= INDEPENDENT_TAIL_TOL * want
        ok = ok and good
        parts.append("F%d tail %s vs %g (%s)" % (i, fmt(e, 4), want, "ok" if good else "off"))
    return Check("reference: agrees with the independent integration (peak |z_i,1,1| within %g%% of %g rad, "
                 "tail errors within %g%% of %s rad)" % (100 * INDEPENDENT_PEAK_TOL, INDEPENDENT_PEAK_Z1,
                                                         100 * INDEPENDENT_TAIL_TOL, " / ".join(map(str, INDEPENDENT_TAIL))),
                 bool(ok), "; ".join(parts), run=LITERAL + " (reference)")


# --------------------------------------------------------------------------- claims


def r1(references):
    """(R1) In continuous time (the reference run of ch6_containment) the
    reversal is survived: it completes, followers 1 and 3 end with
    beta_{i,1} within BETA_TOL of -pi, and their max |z_{i,1,1}| is finite."""
    s = (references or {}).get(LITERAL)
    name = "R1: in continuous time the reversal is survived (Theorem 6.4.1; reference run of ch6_containment)"
    if s is None:
        return Check(name, None, "no reference run (`resbed reference scenarios/ch6_containment.yaml`)", cid="R1",
                     unit="not decided")
    o = outcome(s)
    parts, ok = [o.describe()], o.kind == "completed"
    for i in R1_FOLLOWERS:
        a = follower(s, i)
        beta = (a.get("beta_final_j") or [None])[0]
        z = (a.get("max_abs_z1") or [None])[0]
        good = beta is not None and abs(beta + math.pi) <= BETA_TOL and z is not None and math.isfinite(z)
        ok = ok and good
        parts.append("follower %d: beta_%d,1 = %s (−π %s %g), max |z_%d,1,1| = %s rad, max |u| = %s" % (
            i, i, "%.7f" % beta if beta is not None else "—", "within" if good else "NOT within", BETA_TOL, i,
            fmt(z, 5), fmt(a.get("max_abs_u"))))
    tails = per(followers(s), "containment_error_tail")
    parts.append("tail containment errors %s rad" % tails)
    return Check(name, ok, "; ".join(parts), cid="R1", unit="holds" if ok else "does not hold")


def step_rows(steps):
    """[(h, Outcome, max |u|)] of the step sweep, largest h first."""
    rows = []
    for h, s in sorted(steps, key=lambda x: -x[0]):
        o = outcome(s)
        u = max_u(s)
        rows.append((h, o, u if u is not None else o.u_at_failure))
    return rows


def r2(steps):
    """(R2) The sampled implementation at step h survives the reversal (or not)."""
    name = "R2: the sampled implementation (plant and agents at step h) survives the reversal"
    if not steps:
        return Check(name, None, "no step sweep (`resbed sweep scenarios/ch6_containment.yaml --grid step=...`)",
                     cid="R2", unit="not decided")
    rows = step_rows(steps)
    survived = [h for h, o, _ in rows if o.kind == "completed"]
    failed = [h for h, o, _ in rows if o.kind != "completed"]
    text = "; ".join("h = %g s: %s%s" % (h, o.describe(), ", max |u| %s" % fmt(u) if u is not None else "")
                     for h, o, u in rows)
    if not failed:
        verdict = "holds at every h swept"
    elif not survived:
        verdict = "does not hold at h = %s" % ", ".join("%g" % h for h in failed)
    else:
        verdict = "holds at h = %s, not at h = %s" % (", ".join("%g" % h for h in survived),
                                                      ", ".join("%g" % h for h in failed))
    return Check(name, not failed, text, cid="R2", unit=verdict)


def printed(runs, references):
    """The as-printed run a claim is judged on: the reference run when there
    is one (the theorem is about the continuous closed loop), else the sampled."""
    ref = (references or {}).get(LITERAL)
    return (ref, "reference") if ref is not None else (runs.get(LITERAL), "sampled")


def in_hull(s):
    return s is not None and completed(s) and bool(followers(s)) and all(
        (a.get("in_hull_fraction_tail") or 0) >= IN_HULL for a in followers(s))


def residual(s):
    return s is not None and completed(s) and bool(followers(s)) and all(
        a.get("containment_error_tail") is not None and a["containment_error_tail"] < RESIDUAL for a in followers(s))


def state(s, what):
    if s is None:
        return "no run"
    if not completed(s):
        return outcome(s).describe()
    return what(s)


def claims(runs, references=None, steps=None):
    """Every claim of section 6.5 as a Check (name = the claim; unit = the
    verdict's text), computed from the runs."""
    refs = references or {}
    lit, lit_mode = printed(runs, refs)
    nf, s5, nr = runs.get("ch6_no_faults"), runs.get(HULL_VARIANT), runs.get("ch6_no_reversals")
    out = [r1(refs), r2(steps)]

    hull = lambda s: "in hull %s" % per(followers(s), "in_hull_fraction_tail", 2)
    ev = "as printed (%s): %s; without faults (σ = 1): %s; VARIANT σ = 5 without faults: %s" % (
        lit_mode, state(lit, hull), state(nf, hull), state(s5, hull))
    if in_hull(lit):
        verdict = "holds"
    elif in_hull(s5):
        verdict = "holds only with the VARIANT σ = 5"
    else:
        verdict = "does not hold"
    out.append(Check("Followers enter the leaders' hull Z(t) (Fig. 6.2)", in_hull(lit), ev, cid="C1", unit=verdict))

    err = lambda s: "tail max ‖y_i − r_i‖ %s" % per(followers(s), "containment_error_tail")
    ev = "as printed (%s): %s; no faults: %s; δ > 0 faults only: %s; VARIANT σ = 5: %s" % (
        lit_mode, state(lit, err), state(nf, err), state(nr, err), state(s5, err))
    if residual(lit):
        verdict = "holds"
    elif residual(nr) or residual(nf):
        verdict = "holds without reversals, not with the printed faults"
    else:
        verdict = "does not hold"
    out.append(Check("Containment errors converge to a small residual set (Fig. 6.3)", residual(lit), ev, cid="C2",
                     unit=verdict))

    sampled_rev = [(n, s) for n, s in runs.items() if n not in ABLATIONS and has_reversal(s)]
    outcomes = [(n, outcome(s)) for n, s in sampled_rev]
    failed = ["%s (%s)" % (n, o.describe()) for n, o in outcomes if o.kind != "completed"]
    ref_rev = [(n, s) for n, s in refs.items() if has_reversal(s)]
    ref_ok = [n for n, s in ref_rev if completed(s) and all(
        v is not None and math.isfinite(v) for a in followers(s) for v in (a.get("max_abs_z1") or []) + [a.get("max_abs_u")])]
    ev = "sampled runs with a reversal: %d of %d fail%s; reference runs with a reversal: %d of %d complete with finite signals" % (
        len(failed), len(sampled_rev), (": " + ", ".join(failed)) if failed else "", len(ref_ok), len(ref_rev))
    ok = bool(sampled_rev or ref_rev) and not failed and len(ref_ok) == len(ref_rev)
    if not sampled_rev and not ref_rev:
        verdict = "not decided (no run with a reversal)"
        ok = None
    elif ok:
        verdict = "holds" if sampled_rev else "holds in continuous time (no sampled run with a reversal given)"
    elif ref_rev and len(ref_ok) == len(ref_rev):
        verdict = "holds in continuous time, not in the sampled implementation"
    elif not ref_rev:
        verdict = "does not hold in the sampled implementation (no reference run)"
    else:
        verdict = "does not hold"
    out.append(Check("All signals bounded under unknown-direction faults (Fig. 6.4)", ok, ev, cid="C3", unit=verdict))

    # Events and Zeno: every completed run under the event rule, sampled and reference.
    event_runs = [(n, s) for n, s in list(runs.items()) + [(n + " (reference)", s) for n, s in refs.items()]
                  if completed(s) and followers(s) and all(a.get("communication") == "event" for a in followers(s))]
    ev = "; ".join("%s: followers %s, leaders %s of continuous" % (n, fmt(fraction(s, "followers")),
                                                                   fmt(fraction(s, "leaders"))) for n, s in event_runs)
    ok = all(fraction(s, w) is not None and fraction(s, w) < EVENT_FRACTION for _, s in event_runs
             for w in ("followers", "leaders")) if event_runs else None
    out.append(Check("Event-triggered instead of continuous communication (< %g of the steps)" % EVENT_FRACTION, ok,
                     ev or "no completed run under the event rule", cid="C4",
                     unit="not decided" if ok is None else ("holds" if ok else "does not hold")))

    ev = "; ".join("%s: min inter-event %s vs bound %s s" % (n, per(s.get("agents", []), "min_inter_event_s"),
                                                              per(s.get("agents", []), "inter_event_bound_estimated_s"))
                   for n, s in event_runs)
    bad = ["%s agent %s" % (n, a["id"]) for n, s in event_runs for a in s.get("agents", [])
           if not zeno_ok(a, event_resolution(s))]
    ok = (not bad) if event_runs else None
    out.append(Check("No Zeno behaviour (Lemma 6.3.1; the bound λ²/(σ² ι̂) estimated from each run)", ok,
                     (ev + ("; violated by " + ", ".join(bad) if bad else "")) if event_runs
                     else "no completed run under the event rule",
                     cid="C5", unit="not decided" if ok is None else ("holds" if ok else "does not hold")))

    fp, fm = runs.get("ch6_fixed_sign"), runs.get("ch6_fixed_minus_no_faults")
    ev = "fixed +1 (faults): %s; fixed −1 (the true sign), no faults: %s; Nussbaum, no faults: %s" % (
        state(fp, err), state(fm, err), state(nf, err))
    ok = None if fp is None or nf is None else (outcome(fp).kind == "numeric" and completed(nf))
    out.append(Check("The Nussbaum gain finds the unknown control direction (ablation: fixed +1 fails, Nussbaum does not)",
                     ok, ev, cid="C6", unit="not decided" if ok is None else ("holds" if ok else "does not hold")))
    return out
