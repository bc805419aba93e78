"""Outsiders (issue 23 items 3-4, docs/security.md "Outsiders"): a
rogue_participant (resbed-rogue, its own process on the run's domain, not in
the lockstep) forges a measurement frame to agent 1 and reads the
measurements. With security off its forgery is detected (the run stops
naming the topic and the rogue's writer GUID) and `expect: detected` makes
that the scenario's pass (exit 0); with security on it is rejected with each
of its three identities (digests equal to the clean run, nothing matched,
nothing read, the rejection in the run's DDS security log). The case prints
the outsider table; docs/security.md must hold the same rows."""
import json
import os
import re

from mp_support import (FLAGSHIP, case, check_authentication_restarts, fail, out_dir, require_table_in_doc, resbed,
                        summary)

ROGUE = "tests/fixtures/good/grid_rogue.yaml"
SHORT = ["--set", "duration=0.2", "--set", "lockstep.discovery_timeout=20"]
DIGESTS = ("trace_digest", "true_state_digest", "attack_log_digest")
GUID = r"[0-9a-f]{2}(\.[0-9a-f]{2}){11}\|[0-9a-f.]+|[0-9a-f]{8}\.[0-9a-f]{8}\.[0-9a-f]{8}\|[0-9a-f]{8}"


def run(scenario, transport, name, *extra):
    path = out_dir("rogue-" + name)
    proc, wall = resbed("run", scenario, "--transport", transport, "--out", path, "--quiet", *SHORT, *extra, timeout=240)
    return proc, path


def ground_truth(path):
    with open(os.path.join(path, "rogue", "outsider.json")) as f:
        return json.load(f)


def detected_row(transport):
    where = f"{transport}, security off"
    # Never tried again: the outsider's endpoints do not count as the run's
    # matches (docs/security.md "An outsider's endpoint is no match").
    proc, path = run(ROGUE, transport, f"{transport}-off")
    if proc.returncode != 0:
        fail(f"{where}: exit {proc.returncode}, not 0 (expect: detected): {proc.stderr[-2000:]}")
    s = summary(path)
    rogue = s["rogue_participants"][0]
    if not s["success"] or rogue["outcome"] != "detected" or rogue.get("topic") != "resbed_frame_delivered_to_1" \
            or not re.fullmatch(GUID, rogue.get("guid", "")):
        fail(f"{where}: the summary does not say detected with topic and GUID: {json.dumps(rogue)}")
    stop = s.get("stopped_by_detection", "")
    if "resbed_frame_delivered_to_1" not in stop or rogue["guid"] not in stop or "(participant 'rogue-outsider'" not in stop:
        fail(f"{where}: the run's stop does not name the topic and the rogue's GUID: {stop}")
    if s["steps_completed"] >= 201:
        fail(f"{where}: the run completed although its forgery was detected")
    truth = ground_truth(path)
    if truth["forge"]["frames_written"] < 1 or not truth["forge"]["readers_matched"]:
        fail(f"{where}: the rogue's ground truth shows no forged frame matched: {json.dumps(truth['forge'])}")
    read = truth["eavesdrop"]["samples_read"]
    print(f"{where}: exit 0, detected: {rogue['evidence'][:200]}; the passive reader read {read} samples undetected")
    return (transport, "none", "any (no plugins)",
            "forgery detected: the run stops naming topic and GUID (pass); eavesdropping reads every measurement")


def rejected_row(transport, identity, want):
    where = f"{transport}, encrypt, {identity}"
    # Fast DDS: the rogue joins once the run steps. Present during discovery,
    # an outsider that handshakes makes the Fast DDS 2.9.1 stall likely
    # (docs/security.md "An outsider during discovery"): not what this row tests.
    joins = ["--set", "attacks[1].joins=stepping"] if transport == "fastdds" else []
    # A Fast DDS attempt whose authentication never completed is started again by the launcher.
    proc, path = run(ROGUE, transport, f"{transport}-{identity}", "--security", "encrypt",
                     "--set", f"attacks[1].identity={identity}", "--set", "attacks[1].expect=rejected", *joins)
    if proc.returncode != 0:
        fail(f"{where}: exit {proc.returncode}, not 0 (expect: rejected): {proc.stderr[-2500:]}")
    check_authentication_restarts(where, path)
    s = summary(path)
    got = {k: s[k] for k in DIGESTS}
    if got != want:
        fail(f"{where}: digests {got} differ from the clean run's {want}")
    rogue = s["rogue_participants"][0]
    truth = ground_truth(path)
    if rogue["outcome"] != "rejected" or truth["forge"]["readers_matched"] or truth["eavesdrop"]["samples_read"] != 0 \
            or truth["eavesdrop"]["writers_matched"]:
        fail(f"{where}: not rejected: {json.dumps(rogue)}\nground truth: {json.dumps(truth)}")
    print(f"{where}: exit 0, digests equal, rejected: {rogue['evidence'][:300]}")
    # Which log line is the evidence may vary from run to run; that there is one does not (the verdict needs it).
    return (transport, "encrypt", identity + (" (joins: stepping)" if joins else ""),
            "rejected: digests of the clean run, no match, nothing read; the rejection on record")


@case(timeout=900, cost=80)
def rogue_participant_matrix():
    rows = []
    for transport in ("cyclone", "fastdds", "mixed"):
        rows.append(detected_row(transport))
    _, path = run(FLAGSHIP, "cyclone", "clean")
    clean = summary(path)
    if not clean["success"]:
        fail(f"the clean run failed: {clean.get('failure')}")
    want = {k: clean[k] for k in DIGESTS}
    for transport in ("cyclone", "fastdds"):
        for identity in ("foreign_ca", "none", "run_ca_unpermitted"):
            rows.append(rejected_row(transport, identity, want))
    proc, path = run(ROGUE, "mixed", "mixed-encrypt", "--security", "encrypt", "--set", "attacks[1].expect=rejected")
    if proc.returncode != 2 or "with --transport mixed is refused" not in proc.stderr:
        fail(f"mixed, encrypt: expected the refusal (exit 2), got {proc.returncode}: {proc.stderr[-2000:]}")
    rows.append(("mixed", "encrypt", "any", "refused before start (exit 2), as every secured mixed run"))
    proc, path = run(ROGUE, "inproc", "inproc")
    if proc.returncode != 2 or "inproc has no domain an outsider could join" not in proc.stderr:
        fail(f"inproc: expected exit 2, got {proc.returncode}: {proc.stderr[-2000:]}")
    rows.append(("inproc", "none", "any", "refused before start (exit 2): no domain to join"))

    require_table_in_doc(("transport", "security", "rogue identity", "result"), rows, "security.md", "outsider table")
