"""DDS Security (issue 23, docs/security.md): secured runs on each vendor give
the unsecured run's digests, their keys are private, and the combinations
that cannot work are refused with exit 2 before anything starts. The case
prints the combinations table; docs/security.md must hold the same rows."""
import json
import os
import re
import signal
import stat
import subprocess

from mp_support import (BIN, FLAGSHIP, case, check_authentication_restarts, fail, out_dir, require_table_in_doc, resbed,
                        summary)

# 0.2 s of the flagship (201 steps): enough for every process to take part.
SECURE_SHORT = ["--set", "duration=0.2", "--set", "lockstep.discovery_timeout=20"]
DIGESTS = ("trace_digest", "true_state_digest", "attack_log_digest")


def run(transport, security, name, *extra, env=None):
    path = out_dir("security-" + name)
    proc, wall = resbed("run", FLAGSHIP, "--transport", transport, "--security", security, "--out", path, "--quiet",
                        *SECURE_SHORT, *extra, timeout=300, env=env)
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


def plant_command(stderr):
    """The plant's command line that `resbed run --no-spawn` printed."""
    for line in stderr.splitlines():
        if line.startswith("resbed: start plant: "):
            return line[len("resbed: start plant: "):].split()
    fail(f"--no-spawn printed no command for the plant:\n{stderr[-2000:]}")


def signed_permissions(path, xml):
    """`xml` signed by the run's permissions CA, as resbed signs it (S/MIME, clear text)."""
    sec = os.path.join(path, "security")
    unsigned = os.path.join(path, "permissions-changed.xml")
    with open(unsigned, "w") as f:
        f.write(xml)
    out = os.path.join(sec, "plant", "permissions.p7s")
    proc = subprocess.run(["openssl", "smime", "-sign", "-text", "-md", "sha256", "-in", unsigned, "-out", out,
                           "-signer", os.path.join(sec, "identity_ca.pem"),
                           "-inkey", os.path.join(sec, "identity_ca_key.pem")], capture_output=True, text=True)
    if proc.returncode != 0:
        fail(f"openssl smime -sign failed: {proc.stderr}")


@case(timeout=120, cost=12)
def security_bad_documents():
    """Issue 23 item 4: a tampered governance document and permissions past their not_after are refused when the
    process starts, by name and with exit 2, before DDS starts: the run's own material (`resbed run --no-spawn`
    makes it and prints the commands), changed as an adversary or an old run directory would, then the plant
    started by its printed command. The unchanged documents are the control: that plant starts and waits for its
    peers (exit 1 after the discovery timeout, not 2)."""
    for transport in ("cyclone", "fastdds"):
        path = out_dir(f"security-documents-{transport}")
        proc, _ = resbed("run", FLAGSHIP, "--transport", transport, "--security", "sign", "--no-spawn", "--out", path,
                         "--quiet", "--set", "duration=0.2", "--set", "lockstep.discovery_timeout=1", timeout=60)
        command = plant_command(proc.stderr)

        def start_plant(what):
            # A node logs to stdout; both streams, as its log file would hold them.
            started = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=60)
            started.stderr = started.stdout
            print(f"{transport}, {what}: exit {started.returncode}: "
                  f"{(started.stdout.strip().splitlines() or [''])[-1][:300]}")
            return started

        control = start_plant("the documents as made")
        if control.returncode != 1 or "timed out" not in control.stderr:
            fail(f"{transport}: the plant with its own documents did not start and wait (exit {control.returncode}):"
                 f" {control.stderr[-1500:]}")
        governance = os.path.join(path, "security", "governance.p7s")
        with open(governance) as f:
            signed = f.read()
        if "<enable_join_access_control>true" not in signed:
            fail(f"{transport}: {governance} does not hold the join access control it should")
        with open(governance, "w") as f:
            f.write(signed.replace("<enable_join_access_control>true", "<enable_join_access_control>false", 1))
        tampered = start_plant("governance changed after signing")
        if tampered.returncode != 2 or "governance.p7s: its signature does not verify against" not in tampered.stderr:
            fail(f"{transport}: a changed governance document was not refused by name with exit 2 "
                 f"(exit {tampered.returncode}): {tampered.stderr[-1500:]}")
        with open(governance, "w") as f:
            f.write(signed)
        permissions = os.path.join(path, "security", "plant", "permissions.p7s")
        with open(permissions) as f:
            text = f.read()
        xml = text[text.index("<?xml"):text.index("</dds>") + len("</dds>")] + "\n"
        xml = re.sub(r"<not_before>[^<]*</not_before><not_after>[^<]*</not_after>",
                     "<not_before>2025-01-01T00:00:00</not_before><not_after>2026-01-01T00:00:00</not_after>", xml)
        signed_permissions(path, xml)
        expired = start_plant("permissions past not_after, signed by the run's CA")
        if expired.returncode != 2 or "plant/permissions.p7s: the grant for CN=plant expired at" not in expired.stderr:
            fail(f"{transport}: permissions past their not_after were not refused by name with exit 2 "
                 f"(exit {expired.returncode}): {expired.stderr[-1500:]}")


@case(timeout=300, cost=30)
def security_restart():
    """The launcher starts a secured Fast DDS run again when its discovery ends in the handshake stall
    (docs/security.md "Fast DDS: a handshake that never completes"), made to happen on purpose: agent-2 fails its
    first discovery as the backend does when its handshake with the attacker stalls
    (RESBED_TEST_AUTHENTICATION_STALL, core/include/resbed/fault_injection.hpp). The run completes on its second
    attempt with the unsecured run's digests, the first attempt's outputs in attempts/1/ and the restart in
    summary.json; with security.authentication_attempts 1 the same run fails (the control); a SIGINT while the
    launcher restarts ends the run there (it does not go on to complete the second attempt)."""
    _, path, _ = run("fastdds", "none", "restart-reference")
    want = {k: summary(path)[k] for k in DIGESTS}
    flag = os.path.join(out_dir("security-restart-flag"), "played")
    os.makedirs(os.path.dirname(flag))
    env = dict(os.environ, RESBED_TEST_AUTHENTICATION_STALL=f"agent-2:attacker:{flag}")
    proc, path, _ = run("fastdds", "sign", "restart", env=env)
    if proc.returncode != 0 or "resbed: attempt 1 of 4: discovery ended: DDS Security authentication never " \
                               "completed with attacker" not in proc.stderr:
        fail(f"the stalled first attempt was not started again (exit {proc.returncode}): {proc.stderr[-2000:]}")
    s = summary(path)
    got = {k: s[k] for k in DIGESTS}
    if got != want:
        fail(f"the run started again has digests {got}, not the unsecured run's {want}")
    first = s["authentication_restarts"][0]
    kept_log = os.path.join(path, "attempts", "1", "logs", "agent-2.log")
    if first["never_authenticated"] != ["attacker"] or "played by RESBED_TEST_AUTHENTICATION_STALL" not in \
            first["failure"] or kept_log not in first["failure"] or not os.path.isfile(kept_log):
        fail(f"the restart's record does not name the peer, the failure and the kept log: {json.dumps(first)}")
    with open(kept_log) as f:
        if "authentication never completed with: attacker" not in f.read():
            fail(f"{kept_log} does not hold the first attempt's failure")
    check_authentication_restarts("fastdds sign, stalled once", path)
    if s["authentication_attempts_used"] != len(s["authentication_restarts"]) + 1:
        fail(f"authentication_attempts_used {s['authentication_attempts_used']} does not count the attempts")
    print(f"stalled once: exit 0 after {s['authentication_attempts_used']} attempts, digests equal, first attempt's "
          f"outputs in attempts/1")

    os.remove(flag)
    proc, path, _ = run("fastdds", "sign", "restart-off", "--set", "security.authentication_attempts=1", env=env)
    if proc.returncode != 1 or "authentication never completed with: attacker" not in summary(path).get("failure", "") \
            or os.path.exists(os.path.join(path, "attempts")):
        fail(f"with authentication_attempts 1 the stalled run should fail as it is (exit {proc.returncode}): "
             f"{proc.stderr[-1500:]}")
    print("authentication_attempts 1: exit 1, the stall is the run's failure, nothing started again")

    # Stalled once again; SIGINT as soon as the restart is announced, while the launcher closes its participant
    # and moves the outputs: the run must end there, not complete its second attempt.
    os.remove(flag)
    path = out_dir("security-restart-interrupted")
    launcher = subprocess.Popen([os.path.join(BIN, "resbed"), "run", FLAGSHIP, "--transport", "fastdds", "--security",
                                 "sign", "--out", path, "--quiet", *SECURE_SHORT],
                                env=env, stderr=subprocess.PIPE, text=True)
    seen = []
    for line in launcher.stderr:
        seen.append(line)
        if line.startswith("resbed: attempt 1 of 4:"):
            launcher.send_signal(signal.SIGINT)
            break
    rest = launcher.communicate(timeout=60)[1]
    s = summary(path)
    if launcher.returncode != 1 or "interrupted by SIGINT" not in s.get("failure", "") or s["steps_completed"] != 0:
        fail(f"SIGINT during the restart did not end the run (exit {launcher.returncode}, "
             f"{s['steps_completed']} steps): {(''.join(seen) + rest)[-2000:]}")
    print(f"SIGINT during the restart: exit 1, no step: {s.get('failure', '')[:200]}")
