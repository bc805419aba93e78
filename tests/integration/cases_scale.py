"""Runs that grow (issue 29): a generated grid of more agents than the former
fixed limit of 32 DDS participants starts and gives the inproc digests, and
a run whose ports would leave the UDP range at its domain is refused before
anything starts."""
import os
import subprocess
import sys

from mp_support import BIN, ROOT, case, fail, out_dir, read_csv, resbed, summary

GENERATOR = os.path.join(ROOT, "tools", "generate_scenario.py")


def generated(shape, agents, *options):
    """The scenario tools/generate_scenario.py writes, as a file of the case's scratch directory."""
    folder = out_dir(f"scale-{shape}{agents}-scenario")
    os.makedirs(folder)
    path = os.path.join(folder, f"{shape}{agents}.yaml")
    subprocess.run([sys.executable, GENERATOR, shape, "--agents", str(agents), "--out", path, *options], check=True)
    return path


@case(timeout=400, serial=True)  # 43 processes: alone, so the parallel suite does not stall its steps
def scale_forty_agents():
    """40 agents (43 DDS participants, more than the former fixed 32) start over Cyclone; a
    generated ring with DoS and FDI gives the same digests as inproc."""
    scenario = generated("ring", 40, "--duration", "0.05", "--dos-fraction", "0.05", "--fdi-fraction", "0.05")
    digests = {}
    for transport in ("inproc", "cyclone"):
        path = out_dir(f"scale-ring40-{transport}")
        # A generous discovery timeout: 43 processes on 2 shared cores (docs/performance.md "Scale").
        proc, wall = resbed("run", scenario, "--transport", transport, "--out", path, "--quiet",
                            "--set", "lockstep.discovery_timeout=150", timeout=300)
        if proc.returncode != 0:
            fail(f"ring of 40 on {transport}: exit {proc.returncode}: {proc.stderr}")
        s = summary(path)
        if s["steps_completed"] != s["steps_planned"] or len(s["agents"]) != 40:
            fail(f"ring of 40 on {transport} incomplete: {s['steps_completed']} of {s['steps_planned']} steps")
        dropped = sum(a["dropped"] for a in s["attacks"] if a["kind"] == "dos")
        altered = sum(a["altered"] for a in s["attacks"] if a["kind"] == "fdi")
        if dropped == 0 or altered == 0:
            fail(f"the generated ring's DoS dropped {dropped} and its FDI altered {altered} transmissions")
        digests[transport] = {k: s[k] for k in ("trace_digest", "true_state_digest", "attack_log_digest")}
        print(f"ring of 40 on {transport}: {wall:.1f} s wall (discovery included), digest {s['trace_digest']}")
    if digests["cyclone"] != digests["inproc"]:
        fail(f"cyclone and inproc differ: {digests}")


def discovered(path, process):
    """The participants a process's log says it discovered (node_main's "discovered K participants: ...")."""
    with open(os.path.join(path, "logs", f"{process}.log")) as f:
        lines = [line for line in f if "] discovered " in line]
    if len(lines) != 1:
        fail(f"{path}: logs/{process}.log has {len(lines)} 'discovered' lines, expected one")
    names = lines[0].split(" participants: ", 1)[1].strip()
    return sorted(names.split(", ")) if names else []


@case(timeout=180, cost=20)
def discovery_star():
    """Discovery along the run's links (deployment.discovery, discovery_plan.hpp): with two
    middleboxes, six agents and the plant discover only the coordinator and the middleboxes, which
    discover everyone, over cyclone, fastdds and mixed; with discovery mesh an agent discovers
    everyone; every run gives the inproc digests."""
    scenario = generated("ring", 6, "--duration", "0.05", "--dos-fraction", "0.2", "--fdi-fraction", "0.34")
    hubs = ["attacker", "attacker-2", "coordinator"]
    leaves = ["plant"] + [f"agent-{i}" for i in range(1, 7)]
    everyone = sorted(hubs + leaves)
    reference = None
    for transport, mode in (("inproc", "star"), ("cyclone", "star"), ("fastdds", "star"), ("mixed", "star"),
                            ("cyclone", "mesh"), ("fastdds", "mesh")):
        path = out_dir(f"discovery-{transport}-{mode}")
        proc, wall = resbed("run", scenario, "--transport", transport, "--set", "deployment.middleboxes=2",
                            "--set", f"deployment.discovery={mode}", "--out", path, "--quiet", timeout=120)
        if proc.returncode != 0:
            fail(f"{mode} on {transport}: exit {proc.returncode}: {proc.stderr}")
        s = summary(path)
        digests = digests_of(s)
        if reference is None:
            reference = digests
        elif digests != reference:
            fail(f"{mode} on {transport} differs from inproc: {digests} vs {reference}")
        if transport == "inproc":
            continue
        for process in leaves + hubs[:2]:
            want = [name for name in everyone if name != process]
            if mode == "star" and process in leaves:
                want = hubs
            got = discovered(path, process)
            if got != want:
                fail(f"{mode} on {transport}: {process} discovered {got}, expected {want}")
        print(f"{mode} on {transport}: {wall:.1f} s wall, the discoveries as planned, digest {s['trace_digest']}")


@case(timeout=120)
def scale_port_limit():
    """A run whose participants' RTPS ports would pass 65535 at its domain is refused (exit 2,
    nothing started) naming the limit and the highest domain that fits; so is a process started
    by hand with that domain."""
    scenario = generated("ring", 64)
    path = out_dir("scale-port-limit")
    proc, _ = resbed("run", scenario, "--transport", "cyclone", "--domain", "232", "--out", path, "--quiet",
                     timeout=60)
    want = "67 DDS participants (indices 0..74 with headroom) need UDP ports up to 65559 in domain 232, above 65535"
    if proc.returncode != 2 or want not in proc.stderr or "use --domain 231 or lower" not in proc.stderr:
        fail(f"--domain 232 with 64 agents: exit {proc.returncode}: {proc.stderr}")
    if os.path.exists(os.path.join(path, "logs")):
        fail("a refused run started processes (it has logs/)")
    agent = subprocess.run([os.path.join(BIN, "resbed-agent"), "--scenario", scenario, "--out", path, "--transport",
                            "cyclone", "--domain", "232", "--id", "1"], capture_output=True, text=True, timeout=60)
    output = agent.stdout + agent.stderr
    if agent.returncode != 2 or want not in output:
        fail(f"resbed-agent --domain 232 by hand: exit {agent.returncode}: {output}")


def digests_of(s):
    return {k: s[k] for k in ("trace_digest", "true_state_digest", "attack_log_digest")}


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()


@case(timeout=300)
def grouped_agents():
    """Agents hosted several to a process and a split middlebox (deployment.agents_per_process,
    deployment.middleboxes; docs/hosts.md): six agents in processes of three with two
    middleboxes over cyclone, fastdds and mixed, and in processes of four with three middleboxes
    on inproc (uneven shares), give the digests and the ground truth (attack_log.csv and
    transmissions.csv byte for byte) of one process per node; each hosted agent keeps its own
    traces and stats, each process one log; a hosted agent that fails is named with its process."""
    scenario = generated("ring", 6, "--duration", "0.05", "--dos-fraction", "0.2", "--fdi-fraction", "0.34")
    runs = {}
    for transport, k, m in (("inproc", 1, 1), ("inproc", 4, 3), ("cyclone", 3, 2), ("fastdds", 3, 2), ("mixed", 3, 2)):
        path = out_dir(f"grouped-{transport}-k{k}-m{m}")
        proc, wall = resbed("run", scenario, "--transport", transport, "--agents-per-process", str(k),
                            "--set", f"deployment.middleboxes={m}", "--out", path, "--quiet", timeout=120)
        if proc.returncode != 0:
            fail(f"K = {k}, M = {m} on {transport}: exit {proc.returncode}: {proc.stderr}")
        s = summary(path)
        if s["steps_completed"] != s["steps_planned"] or len(s["agents"]) != 6:
            fail(f"K = {k}, M = {m} on {transport} incomplete: {s['steps_completed']} of {s['steps_planned']} steps")
        for i in range(1, 7):
            for name in (f"traces/estimate_agent_{i}.csv", f"stats/agent-{i}.json"):
                if not os.path.exists(os.path.join(path, name)):
                    fail(f"K = {k}, M = {m} on {transport}: no {name}")
        if transport != "inproc":
            logs = sorted(os.listdir(os.path.join(path, "logs")))
            want = ["agents-1-3.log", "agents-4-6.log", "attacker-2.log", "attacker.log", "plant.log"]
            if logs != want:
                fail(f"K = {k}, M = {m} on {transport}: logs {logs}, expected one per process {want}")
        if any(name.startswith(("attack_log.part", "transmissions.part")) for name in os.listdir(os.path.join(path, "traces"))):
            fail(f"K = {k}, M = {m} on {transport}: the middleboxes' parts were left in traces/")
        runs[(transport, k, m)] = (path, digests_of(s), s["links"], s["attacks"])
        print(f"K = {k}, M = {m} on {transport}: {wall:.1f} s wall, digest {s['trace_digest']}")
    reference_path, reference, links, attacks = runs[("inproc", 1, 1)]
    if reference["attack_log_digest"] is None or not any(a["dropped"] for a in attacks):
        fail("the generated ring has no attack action to compare")
    for (transport, k, m), (path, digests, run_links, run_attacks) in runs.items():
        if digests != reference:
            fail(f"K = {k}, M = {m} on {transport} differs from one process per node: {digests} vs {reference}")
        if run_links != links or run_attacks != attacks:
            fail(f"K = {k}, M = {m} on {transport}: the merged link and attack counts differ from one middlebox")
        for name in ("attack_log.csv", "transmissions.csv"):
            if read_bytes(os.path.join(path, "traces", name)) != read_bytes(os.path.join(reference_path, "traces", name)):
                fail(f"K = {k}, M = {m} on {transport}: traces/{name} differs from one middlebox")

    # Agent 2's sensor and the estimates sent to it scaled by 1e300: what it transmits overflows at step 2.
    folder = os.path.dirname(scenario)
    failing = os.path.join(folder, "ring6_overflow.yaml")
    with open(failing, "w") as f:
        f.write(f"extends: {os.path.basename(scenario)}\n"
                "attacks:\n"
                "  - {name: overflow, kind: fdi, links: ['measurement:plant->2', 'estimate:1->2', 'estimate:3->2'],"
                " scale: 1.0e300}\n")
    for transport in ("inproc", "cyclone"):
        path = out_dir(f"grouped-overflow-{transport}")
        proc, _ = resbed("run", failing, "--transport", transport, "--agents-per-process", "3", "--out", path,
                         "--quiet", timeout=120)
        if proc.returncode != 1 or "agent-2 (in process agents-1-3) failed" not in proc.stderr:
            fail(f"a failing hosted agent on {transport}: exit {proc.returncode}: {proc.stderr}")


def own_state_errors(path, agents):
    """Per recorded row, the largest |xhat_i - x_i| over the agents of a local-scheme run
    (agent i's trace is its own generator's estimate, true_state.csv's x_i the truth)."""
    truth = read_csv(os.path.join(path, "traces", "true_state.csv"))
    estimates = [read_csv(os.path.join(path, "traces", f"estimate_agent_{i}.csv")) for i in range(1, agents + 1)]
    if any(len(e) != len(truth) for e in estimates):
        fail(f"{path}: the agents' traces and true_state.csv have different row counts")
    return [max(abs(float(estimates[i - 1][r]["z1"]) - float(truth[r][f"x{i}"])) for i in range(1, agents + 1))
            for r in range(len(truth))]


@case(timeout=120, cost=3)
def scale_local_scheme():
    """A generated ring of 12 whose agents estimate only their own generator's state
    (--scheme local: agent kind local_luenberger, each agent's work set by its 2 neighbours)
    validates, runs inproc to the end under DoS on 10% of its links, and every agent's
    estimation error falls from 5 to below 0.01 in 1 s; with a destabilising gain the same
    check reports the divergence (the bound is not met by any run)."""
    bound = 1e-2
    errors = {}
    for gain in (20, -30):
        folder = out_dir(f"scale-ring12-local-gain{gain}")
        os.makedirs(folder)
        scenario = os.path.join(folder, "ring12-local.yaml")
        subprocess.run([sys.executable, GENERATOR, "ring", "--agents", "12", "--scheme", "local", "--gain", str(gain),
                        "--dos-fraction", "0.1", "--fdi-fraction", "0", "--out", scenario], check=True)
        path = os.path.join(folder, "run")
        proc, _ = resbed("run", scenario, "--transport", "inproc", "--out", path, "--quiet", timeout=60)
        if proc.returncode != 0:
            fail(f"local ring of 12, gain {gain}: exit {proc.returncode}: {proc.stderr}")
        s = summary(path)
        if s["steps_completed"] != s["steps_planned"] or len(s["agents"]) != 12:
            fail(f"local ring of 12 incomplete: {s['steps_completed']} of {s['steps_planned']} steps")
        if sum(a["dropped"] for a in s["attacks"] if a["kind"] == "dos") == 0:
            fail("the local ring's DoS dropped nothing")
        errors[gain] = own_state_errors(path, 12)
        print(f"gain {gain}: largest own-state error {errors[gain][0]:.3g} at t = 0, {errors[gain][-1]:.3g} at the end")
    if not errors[20][0] > 1.0 or not errors[20][-1] < bound:
        fail(f"the local scheme did not converge: error {errors[20][0]:.3g} at t = 0, {errors[20][-1]:.3g} at the end "
             f"(bound {bound})")
    if not errors[-30][-1] > 1.0:
        fail(f"a destabilising gain gives {errors[-30][-1]:.3g} at the end: the check cannot tell divergence apart")
