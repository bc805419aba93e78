"""A forged frame is visible with security off (issue 23 item 3,
docs/security.md "With security off"): an outsider on the run's domain (the
Forger test of test_transport_contract, a participant of the same backend)
writes a delivered frame to agent 1; agent 1 refuses it, as it comes from a
writer that is not its link's middlebox, and the run ends with exit 1
naming the topic and the foreign writer's GUID. A second writer that calls
itself the middlebox is refused too, naming both writers' GUIDs (which of the
two is the impostor a name cannot tell)."""
import os
import re
import subprocess

from mp_support import BIN, FLAGSHIP, case, fail, out_dir, resbed, summary

# 0.2 s of the flagship, time enough for the outsider to be discovered.
SHORT = ["--set", "duration=0.2", "--set", "lockstep.discovery_timeout=20"]
GUID = r"[0-9a-f]{2}(\.[0-9a-f]{2}){11}\|[0-9a-f.]+|[0-9a-f]{8}\.[0-9a-f]{8}\.[0-9a-f]{8}\|[0-9a-f]{8}"


def forged_run(transport, forger_name, domain):
    path = out_dir(f"forgery-{transport}-{forger_name}")
    env = dict(os.environ, RESBED_FORGER_DOMAIN=str(domain), RESBED_FORGER_BACKEND=transport,
               RESBED_FORGER_NAME=forger_name)
    forger = subprocess.Popen([os.path.join(BIN, "test_transport_contract"), "--gtest_filter=Forger.*"], env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        proc, _ = resbed("run", FLAGSHIP, "--transport", transport, "--domain", str(domain), "--out", path, "--quiet",
                         *SHORT, timeout=120)
    finally:
        forger.kill()
        forger_out = forger.communicate()[0]
    if "forger: wrote a delivered frame" not in forger_out:
        fail(f"{transport}: the forger did not write its frame:\n{forger_out[-2000:]}")
    return proc, path


@case(timeout=300)
def forgery_is_visible():
    for domain, transport in ((41, "cyclone"), (42, "fastdds")):
        for forger_name in ("rogue", "attacker"):
            proc, path = forged_run(transport, forger_name, domain)
            where = f"{transport}, forger '{forger_name}'"
            if proc.returncode != 1:
                fail(f"{where}: exit {proc.returncode}, not 1: {proc.stderr[-2000:]}")
            failure = str(summary(path).get("failure"))
            text = failure + proc.stderr
            if forger_name == "rogue":
                pattern = (rf"{transport}: topic 'resbed_frame_delivered_to_1': step \d+: "
                           rf"a sample from foreign writer ({GUID}) \(participant 'rogue', not 'attacker'\)")
            else:  # an impostor: both writers named, the impostor among them
                pattern = (rf"{transport}: topic 'resbed_frame_delivered_to_1': step \d+: a sample from a second "
                           rf"writer that calls itself 'attacker', ({GUID}); its first writer is ({GUID}): one of the "
                           rf"two is an impostor")
            if not re.search(pattern, text):
                fail(f"{where}: the failure does not name the topic and the writers' GUIDs as it should:\n"
                     f"summary: {failure}\nstderr: {proc.stderr[-2000:]}")
            print(f"{where}: exit 1: {re.search(pattern + '.*', text).group(0)[:300]}")
