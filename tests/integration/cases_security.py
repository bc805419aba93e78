"""DDS Security (issue 23, docs/security.md): secured runs on each vendor give
the unsecured run's digests, their keys are private, and the combinations
that cannot work are refused with exit 2 before anything starts. The case
prints the combinations table; docs/security.md must hold the same rows."""
import os
import stat

from mp_support import (FLAGSHIP, case, check_authentication_restarts, fail, out_dir, require_table_in_doc, resbed,
                        summary)

# 0.2 s of the flagship (201 steps): enough for every process to take part.
SECURE_SHORT = ["--set", "duration=0.2", "--set", "lockstep.discovery_timeout=20"]
DIGESTS = ("trace_digest", "true_state_digest", "attack_log_digest")


def run(transport, security, name):
    path = out_dir("security-" + name)
    proc, wall = resbed("run", FLAGSHIP, "--transport", transport, "--security", security, "--out", path, "--quiet",
                        *SECURE_SHORT, timeout=300)
    return proc, path, wall


@case(timeout=600, cost=70)
def security_combinations():
    rows = []
    _, path, _ = run("cyclone", "none", "reference")
    reference = summary(path)
    if not reference["success"]:
        fail(f"the unsecured reference run failed: {reference.get('failure')}")
    want = {k: reference[k] for k in DIGESTS}
    rows.append(("cyclone", "none", "runs, the reference digests"))
    for transport in ("cyclone", "fastdds"):
        for security in ("sign", "encrypt"):
            # A Fast DDS attempt whose authentication never completed is started again by the launcher
            # (docs/security.md "Fast DDS: a handshake that never completes").
            proc, path, wall = run(transport, security, f"{transport}-{security}")
            if proc.returncode != 0:
                fail(f"{transport} {security}: exit {proc.returncode}: {proc.stderr[-2000:]}")
            check_authentication_restarts(f"{transport} {security}", path)
            got = {k: summary(path)[k] for k in DIGESTS}
            if got != want:
                fail(f"{transport} {security}: digests {got} differ from the unsecured run's {want}")
            sec = os.path.join(path, "security")
            for name in ("coordinator", "plant", "attacker", "agent-1", "agent-4"):
                key = os.path.join(sec, name, "key.pem")
                if stat.S_IMODE(os.stat(key).st_mode) != 0o600:
                    fail(f"{transport} {security}: {key} has mode {oct(os.stat(key).st_mode)}, not 0600")
            rows.append((transport, security, "runs, digests equal to the unsecured run"))
            print(f"{transport} {security}: {wall:.1f} s wall, digests equal to the unsecured run")
    for security in ("sign", "encrypt"):
        proc, path, _ = run("mixed", security, f"mixed-{security}")
        if proc.returncode != 2 or "security.mode: " + security + " with --transport mixed is refused" not in proc.stderr:
            fail(f"mixed {security}: expected exit 2 refusing it, got {proc.returncode}: {proc.stderr[-2000:]}")
        if os.path.exists(os.path.join(path, "logs")) and os.listdir(os.path.join(path, "logs")):
            fail(f"mixed {security}: processes were started before the refusal")
        rows.append(("mixed", security, "refused before start (exit 2): DH+MODP, see below"))
    proc, _, _ = run("inproc", "sign", "inproc-sign")
    if proc.returncode != 2 or "inproc has no DDS to secure" not in proc.stderr:
        fail(f"inproc sign: expected exit 2, got {proc.returncode}: {proc.stderr[-2000:]}")
    rows.append(("inproc", "sign, encrypt", "refused before start (exit 2): no DDS"))

    require_table_in_doc(("transport", "security", "result"), rows, "security.md", "combinations table")
