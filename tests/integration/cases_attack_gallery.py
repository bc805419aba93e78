"""The adversary library in the multi-process testbed (scenarios/attack_gallery.yaml):
every attack kind on both vendors, the delivered measurements against an
independent model of the middlebox."""
import math
import os

from mp_support import case, check_committed, fail, out_dir, read_csv, resbed, summary


GALLERY = "scenarios/attack_gallery.yaml"


def in_windows(k, h, windows):
    """DosSchedule::active_at_step: start - tol <= k h < end - tol."""
    t, tol = k * h, 1e-9 * h
    return any(s - tol <= t < e - tol for s, e in windows)


def declared_windows(attack, duration, h, reported):
    """The windows of an attack computed from its declaration (random: as reported)."""
    if "intervals" in attack:
        return [tuple(w) for w in attack["intervals"]]
    if "from" in attack:
        return [(attack["from"], duration + h)]
    if "periodic" in attack:
        p = attack["periodic"]
        end = p.get("end", duration + h)
        out, j = [], 0
        while p.get("start", 0) + p.get("phase", 0) + j * p["period"] < end:
            s = p.get("start", 0) + p.get("phase", 0) + j * p["period"]
            out.append((s, min(s + p["on_time"], end)))
            j += 1
        return out
    if "random" in attack:
        return [tuple(w) for w in reported]
    return [(0.0, duration + h)]


def expected_measurements(sc, true_rows, summary_attacks):
    """An independent model of the middlebox on the measurement links: the
    plant's samples y = C x + D d from the true state, then the declared
    attacks in declaration order, then the receiver's choice (per delivery
    step the latest-written sample of a channel wins; else the value is held).
    Returns {agent: [(delivered flags, values per channel) per step]}."""
    h, duration = sc["step"], sc["duration"]
    reported = {a["name"]: a["active_windows"] for a in summary_attacks}
    attacks = sc["attacks"]
    windows = {a["name"]: declared_windows(a, duration, h, reported[a["name"]]) for a in attacks}
    for a in attacks:
        if a["kind"] == "dos" and a.get("probability", 1) != 1 and any(l.startswith("measurement") for l in a["links"]):
            fail("the model cannot predict Bernoulli drops on measurement links")
    recorded = {}
    out = {}
    for sensor in sc["plant"]["sensors"]:
        i = sensor["agent"]
        link = f"measurement:plant->{i}"
        delivered = {}  # delivery step -> channel -> (written step, values)
        for k, row in enumerate(true_rows):
            x = [float(row[f"x{j + 1}"]) for j in range(4)]
            d = [float(row[f"d{j + 1}"]) for j in range(4)]
            t = k * h
            for c, ch in enumerate(sensor["channels"]):
                y = [sum(C[j] * x[j] for j in range(4)) + sum(D[j] * d[j] for j in range(4))
                     for C, D in zip(ch["C"], ch["D"])]
                step_to, dropped = k, False
                for a in attacks:
                    if link not in a["links"] or ("channels" in a and c not in a["channels"]):
                        continue
                    kind, name = a["kind"], a["name"]
                    if kind == "replay":
                        r0, r1 = round(a["record"][0] / h), round(a["record"][1] / h)
                        p0 = round(a["play_at"] / h)
                        if r0 <= k < r1:
                            recorded[(name, i, c, k - r0)] = list(y)
                        elif p0 <= k < p0 + (r1 - r0) and (name, i, c, k - p0) in recorded:
                            y = list(recorded[(name, i, c, k - p0)])
                        continue
                    if not in_windows(k, h, windows[name]):
                        continue
                    if kind == "dos":
                        dropped = True
                        break
                    if kind in ("fdi", "sparse"):
                        if "bias" in a:
                            y = [v + a["bias"] for v in y]
                        elif "scale" in a:
                            y = [a["scale"] * v for v in y]
                        elif "value" in a:
                            y = [float(a["value"]) for v in y]
                        else:
                            f = eval(a["signal"].replace("^", "**"), {"sin": math.sin, "cos": math.cos, "pi": math.pi,
                                                                      "exp": math.exp, "t": t})
                            y = [v + f for v in y]
                    elif kind == "delay":
                        step_to += a["steps"]
                if not dropped:
                    prev = delivered.setdefault(step_to, {}).get(c)
                    if prev is None or prev[0] < k:
                        delivered[step_to][c] = (k, y)
        held = [None] * len(sensor["channels"])
        rows = []
        for k in range(len(true_rows)):
            flags = []
            for c in range(len(sensor["channels"])):
                got = delivered.get(k, {}).get(c)
                flags.append(got is not None)
                if got is not None:
                    held[c] = got[1]
            rows.append((flags, [list(v) for v in held]))
        out[i] = rows
    return out


@case()
def attack_gallery():
    """Every attack kind in the multi-process testbed on both vendors (and
    inproc, mixed): the same attack log; delivered measurements equal the plant's samples plus exactly
    the declared attacks; the summary's counts equal the attack log's."""
    import yaml
    runs = {}
    for transport in ["cyclone", "fastdds"]:
        path = out_dir("gallery-" + transport)
        proc, wall = resbed("run", GALLERY, "--transport", transport, "--out", path, "--quiet")
        if proc.returncode != 0:
            fail(f"{transport} gallery run exited {proc.returncode}: {proc.stderr}")
        s = summary(path)
        if not s["success"] or s["steps_completed"] != s["steps_planned"]:
            fail(f"{transport} gallery run incomplete")
        runs[transport] = (path, s)
        print(f"{transport}: {s['steps_completed']} steps in {wall:.1f} s, attack_log_digest {s['attack_log_digest']}")
    (path, s), (_, s2) = runs["cyclone"], runs["fastdds"]
    check_committed("attack_gallery", s)
    for key in ["attack_log_digest", "trace_digest", "true_state_digest"]:
        if s[key] != s2[key]:
            fail(f"{key} differs between cyclone and fastdds: {s[key]} vs {s2[key]}")
    if s["attacks"] != s2["attacks"]:
        fail("summary attacks differ between cyclone and fastdds")
    for transport in ["inproc", "mixed"]:
        other = out_dir("gallery-" + transport)
        proc, _ = resbed("run", GALLERY, "--transport", transport, "--out", other, "--quiet")
        if proc.returncode != 0:
            fail(f"{transport} gallery run exited {proc.returncode}: {proc.stderr}")
        o = summary(other)
        if (o["attack_log_digest"], o["trace_digest"], o["attacks"]) != (s["attack_log_digest"], s["trace_digest"], s["attacks"]):
            fail(f"{transport} gallery run differs from cyclone: {o['attack_log_digest']} vs {s['attack_log_digest']}")
        print(f"{transport}: attack_log_digest {o['attack_log_digest']}")

    with open(os.path.join(path, "scenario.yaml")) as f:
        sc = yaml.safe_load(f)
    h = sc["step"]
    log = read_csv(os.path.join(path, "traces", "attack_log.csv"))
    kinds = {a["kind"] for a in s["attacks"]}
    if kinds != {"dos", "fdi", "sparse", "replay", "actuator_fault", "delay"}:
        fail(f"the gallery does not run every kind: {kinds}")

    # Summary counts == attack log counts, per attack and per link.
    for a in s["attacks"]:
        rows = [r for r in log if r["attack"] == a["name"]]
        counts = {act: sum(1 for r in rows if r["action"] == act) for act in ["dropped", "altered", "replayed", "delayed"]}
        want = {"dropped": a["dropped"], "altered": a["altered"] - a["replayed"], "replayed": a["replayed"],
                "delayed": a["delayed"]}
        if counts != want:
            fail(f"{a['name']}: summary {want} but attack log {counts}")
        if sum(counts.values()) == 0:
            fail(f"{a['name']} never acted")
        if any(r["kind"] != a["kind"] for r in rows):
            fail(f"{a['name']}: wrong kind in the log")
    for l in s["links"]:
        kind, frm, to = l["kind"], l["from"], l["to"]
        rows = [r for r in log if (r["link"], r["from"], r["to"]) == (kind, frm, to)]
        drops = sum(1 for r in rows if r["action"] == "dropped")
        if drops != l["dropped"] + l["acks_dropped"]:
            fail(f"link {kind} {frm}->{to}: {drops} drops logged, summary {l['dropped']} + {l['acks_dropped']} acks")
        altered = {(r["step"], r["channel"], r["ack"]) for r in rows if r["action"] in ("altered", "replayed")}
        if len(altered) != l["altered"]:
            fail(f"link {kind} {frm}->{to}: {len(altered)} altered samples logged, summary {l['altered']}")

    # Explicit DoS windows [0.5, 0.8) and [2.0, 2.1) on 1->2: exactly 400 estimates.
    link12 = [l for l in s["links"] if (l["kind"], l["from"], l["to"]) == ("estimate", "agent-1", "agent-2")][0]
    if link12["dropped"] != 400:
        fail(f"dos_intervals dropped {link12['dropped']} estimates on 1->2, expected 400")
    # Bernoulli p = 0.3 over 1000 steps on 2->3.
    bern = [a for a in s["attacks"] if a["name"] == "dos_bernoulli"][0]
    data = sum(1 for r in log if r["attack"] == "dos_bernoulli" and r["ack"] == "0")
    if not 230 <= data <= 370:
        fail(f"dos_bernoulli dropped {data} of 1000 estimates (p = 0.3)")
    # Random DoS windows within the declared bounds.
    rnd = [a for a in s["attacks"] if a["name"] == "dos_random"][0]["active_windows"]
    spec = [a for a in sc["attacks"] if a["name"] == "dos_random"][0]["random"]
    prev = spec["start"]
    for j, (a, b) in enumerate(rnd):
        if not (spec["min_gap"] - 1e-12 <= a - prev <= spec["max_gap"] + 1e-12) or b > spec["end"] or \
                (j + 1 < len(rnd) and not spec["min_duration"] - 1e-12 <= b - a <= spec["max_duration"] + 1e-12):
            fail(f"dos_random window {j} [{a}, {b}] violates its bounds {spec}")
        prev = b
    # Estimate-link FDI: delivered - original = 2 + sin(pi t + 0.2) exactly where declared.
    for r in log:
        if r["attack"] == "fdi_signal":
            t = float(r["time"])
            f = 2 + math.sin(math.pi * t + 0.2)
            for o, dv in zip(r["original"].split(), r["delivered"].split()):
                if abs(float(dv) - float(o) - f) > 1e-12 * (1 + abs(float(o))):
                    fail(f"fdi_signal at t = {t}: {o} -> {dv}, expected + {f}")
            if t < 2.0 - 1e-12:
                fail(f"fdi_signal acted before 2 s: {r}")
    # Actuator fault: u = 0.2 becomes -0.2 from step 1000 on, every step.
    fault = [r for r in log if r["attack"] == "actuator_reversal"]
    if [int(r["step"]) for r in fault] != list(range(1000, s["steps_planned"])) or \
            any((float(r["original"]), float(r["delivered"])) != (0.2, -0.2) for r in fault):
        fail("actuator_reversal is not u -> -u from t = 1 s")
    # Delay: delivery step = step + 1 (estimates) or step (measurements) + 50.
    for r in log:
        if r["action"] == "delayed":
            base = int(r["step"]) + (0 if r["link"] == "measurement" else 1)
            if int(r["delivery_step"]) != base + 50:
                fail(f"delay: {r}")

    # Delivered measurements == plant samples + exactly the declared attacks.
    true_rows = read_csv(os.path.join(path, "traces", "true_state.csv"))
    if len(true_rows) != s["steps_planned"]:
        fail("the gallery must record every step")
    expected = expected_measurements(sc, true_rows, s["attacks"])
    for i, rows in expected.items():
        trace = read_csv(os.path.join(path, "traces", f"measurements_agent_{i}.csv"))
        attacked_steps = 0
        plain = expected_measurements({**sc, "attacks": []}, true_rows, s["attacks"])[i]
        for k, (flags, held) in enumerate(rows):
            row = trace[k]
            for c, (flag, values) in enumerate(zip(flags, held)):
                if row[f"delivered_c{c}"] != ("1" if flag else "0"):
                    fail(f"agent {i} step {k} channel {c}: delivered flag {row[f'delivered_c{c}']}, expected {flag}")
                for r, v in enumerate(values or []):
                    got = float(row[f"y_c{c}_{r + 1}"])
                    if abs(got - v) > 1e-12 * (1 + abs(v)):
                        fail(f"agent {i} step {k} channel {c} row {r + 1}: delivered {got}, expected {v}")
            if held != plain[k][1] or flags != plain[k][0]:
                attacked_steps += 1
        print(f"agent {i}: {len(rows)} steps match the model, {attacked_steps} of them attacked")
        if attacked_steps == 0:
            fail(f"agent {i}: no measurement attack had any effect")
    print(f"gallery: {len(s['attacks'])} attacks, {len(log)} log rows, identical on cyclone and fastdds")
