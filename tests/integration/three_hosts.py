#!/usr/bin/python3
"""The multi-host test without a second machine (issue 14, docs/hosts.md).

Run as root: three_hosts.py [--multicast on|off]. It makes its own network
and mount namespace (unshare), three named network namespaces resbed-A,
resbed-B, resbed-C ("hosts") joined by veth pairs to a bridge, addresses in
10.77.0.0/24 and no route out, and runs tests/fixtures/hosts/
grid_three_hosts.yaml: plant and middlebox on A, agents 1-2 on B, 3-4 on C,
the launcher on the bridge (10.77.0.254). It checks that
 * the run's digests equal the single-host inproc run's;
 * the DDS traffic crossed every veth link (packet counters of each host's
   veth, both directions, and of every bridge port);
 * nothing left any host for another interface: an nftables counter of
   every UDP packet a host sends out of an interface other than lo and its
   veth stays 0, and each host has no interface but those two;
 * in the mixed-vendor run host C's processes start from its own `bin_dir`
   (a folder of wrappers that log their command line and exec the build's
   executables), the others from the launcher's folder.
Environment: RESBED_BIN (build/bin), RESBED_TMP (scratch directory).
"""
import json
import os
import shutil
import subprocess
import sys

BIN = os.environ.get("RESBED_BIN", "build/bin")
TMP = os.environ.get("RESBED_TMP", "/tmp/resbed-test-runs")
SCENARIO = "tests/fixtures/hosts/grid_three_hosts.yaml"
FLAGSHIP = "scenarios/grid_luenberger.yaml"
SHORT = ["--set", "duration=1", "--set", "attacks[0].intervals=[[0.3, 0.5]]"]
HOSTS = {"A": "10.77.0.1", "B": "10.77.0.2", "C": "10.77.0.3"}
LAUNCHER = "10.77.0.254"
# Digests that must agree with the single-host run.
DIGEST_KEYS = ["trace_digest", "true_state_digest", "attack_log_digest"]


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def sh(*cmd, check=True):
    proc = subprocess.run(list(cmd), capture_output=True, text=True)
    if check and proc.returncode != 0:
        fail(f"{' '.join(cmd)}: exit {proc.returncode}: {proc.stderr.strip()}")
    return proc.stdout


def make_hosts():
    """Inside this process's private namespaces: the bridge, the hosts, the links."""
    os.makedirs("/run/netns", exist_ok=True)
    sh("mount", "-t", "tmpfs", "resbed-netns", "/run/netns")
    sh("ip", "link", "set", "lo", "up")
    sh("ip", "link", "add", "br-resbed", "type", "bridge")
    sh("ip", "addr", "add", LAUNCHER + "/24", "dev", "br-resbed")
    sh("ip", "link", "set", "br-resbed", "up")
    for name, address in HOSTS.items():
        ns, veth, port = "resbed-" + name, "v" + name, "v" + name + "-br"
        sh("ip", "netns", "add", ns)
        sh("ip", "link", "add", veth, "type", "veth", "peer", "name", port)
        sh("ip", "link", "set", veth, "netns", ns)
        sh("ip", "link", "set", port, "master", "br-resbed", "up")
        sh("ip", "-n", ns, "addr", "add", address + "/24", "dev", veth)
        sh("ip", "-n", ns, "link", "set", veth, "up")
        sh("ip", "-n", ns, "link", "set", "lo", "up")
        # Count every UDP packet that leaves for an interface other than lo and the veth.
        nft = ["ip", "netns", "exec", ns, "nft"]
        sh(*nft, "add", "table", "inet", "resbed")
        sh(*nft, "add", "chain", "inet", "resbed", "out", "{ type filter hook output priority 0; }")
        sh(*nft, "add", "rule", "inet", "resbed", "out", "oifname", "!=", f'{{ "lo", "{veth}" }}',
           "meta", "l4proto", "udp", "counter")


def link_stats(ns, interface):
    out = sh(*(["ip", "-n", ns] if ns else ["ip"]), "-j", "-s", "link", "show", "dev", interface)
    stats = json.loads(out)[0]["stats64"]
    return stats["tx"]["packets"], stats["rx"]["packets"]


def interfaces_of(ns):
    return sorted(entry["ifname"] for entry in json.loads(sh("ip", "-n", ns, "-j", "link", "show")))


def stray_packets(ns):
    rules = json.loads(sh("ip", "netns", "exec", ns, "nft", "-j", "list", "table", "inet", "resbed"))
    for item in rules["nftables"]:
        rule = item.get("rule")
        if rule:
            for expr in rule["expr"]:
                if "counter" in expr:
                    return expr["counter"]["packets"]
    fail(f"{ns}: no counter rule found")


def summary_of(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        return json.load(f)


def run(args, out, what):
    cmd = [os.path.join(BIN, "resbed"), "run", *args, "--out", out, "--quiet"]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    if proc.returncode != 0:
        fail(f"{what}: exit {proc.returncode}\n{proc.stderr}")
    return summary_of(out)


def main():
    multicast = sys.argv[sys.argv.index("--multicast") + 1] if "--multicast" in sys.argv else "auto"
    if os.geteuid() != 0:
        print("three_hosts: needs root (network namespaces); skipped")
        sys.exit(77)
    if os.environ.get("RESBED_THREE_HOSTS_INSIDE") != "1":
        # Re-run inside private network and mount namespaces: nothing made
        # here is visible outside, and /run/netns is private to the test.
        env = dict(os.environ, RESBED_THREE_HOSTS_INSIDE="1")
        os.execvpe("unshare", ["unshare", "--net", "--mount", "--propagation", "private", sys.executable,
                               os.path.abspath(__file__), *sys.argv[1:]], env)
    make_hosts()
    root = os.path.join(TMP, "three_hosts_" + multicast)
    shutil.rmtree(root, ignore_errors=True)
    os.makedirs(root)

    # Star discovery (the default) announces by unicast only: the multicast
    # variant runs mesh discovery, so that multicast announcements between
    # hosts stay tested (docs/hosts.md "Discovery along the links").
    discovery = ["--set", "deployment.discovery=mesh"] if multicast == "on" else []
    reference = run([FLAGSHIP, "--transport", "inproc", *SHORT], os.path.join(root, "inproc"), "inproc reference")
    before = {name: link_stats("resbed-" + name, "v" + name) for name in HOSTS}
    split = run([SCENARIO, "--transport", "cyclone", "--multicast", multicast, *discovery, *SHORT],
                os.path.join(root, "split"),
                "three-host run (cyclone)")
    # Host C keeps its executables in a folder of its own (bin_dir).
    bin_c = os.path.join(root, "host-c-bin")
    os.makedirs(bin_c)
    started_c = os.path.join(root, "host-c-started.txt")
    for name in ("resbed-plant", "resbed-agent", "resbed-attacker"):
        wrapper = os.path.join(bin_c, name)
        with open(wrapper, "w") as f:
            f.write(f'#!/bin/sh\necho "{name} $*" >> {started_c}\nexec {os.path.abspath(BIN)}/{name} "$@"\n')
        os.chmod(wrapper, 0o755)
    scenario_c = os.path.join(root, "grid_three_hosts_bin_dir.yaml")
    with open(scenario_c, "w") as f:
        f.write(f"extends: {os.path.abspath(SCENARIO)}\nhosts:\n  C:\n    bin_dir: {bin_c}\n")
    mixed = run([scenario_c, "--transport", "mixed", "--multicast", multicast, *discovery, *SHORT],
                os.path.join(root, "mixed"),
                "three-host run (mixed, host C with its own bin_dir)")
    with open(started_c) as f:
        started = sorted(line.split()[0] + (" " + line.split("--id ")[1].split()[0] if "--id " in line else "")
                         for line in f)
    if started != ["resbed-agent 3", "resbed-agent 4"]:
        fail(f"host C's bin_dir started {started}, expected agents 3 and 4 only")
    for label, s in (("cyclone", split), ("mixed", mixed)):
        for key in DIGEST_KEYS:
            if s.get(key) != reference.get(key):
                fail(f"{label} three-host run: {key} {s.get(key)} differs from inproc {reference.get(key)}")

    # The traffic crossed every veth link, both ways; the bridge ports saw it.
    for name in HOSTS:
        ns, veth = "resbed-" + name, "v" + name
        tx, rx = link_stats(ns, veth)
        tx0, rx0 = before[name]
        if tx - tx0 < 500 or rx - rx0 < 500:
            fail(f"host {name}: {veth} carried {tx - tx0} packets out and {rx - rx0} in during the runs "
                 "(expected the DDS traffic of 2 runs x 1001 steps)")
        port_tx, port_rx = link_stats(None, veth + "-br")
        if port_tx < 500 or port_rx < 500:
            fail(f"bridge port {veth}-br: {port_tx} packets out, {port_rx} in")
        if interfaces_of(ns) != sorted(["lo", veth]):
            fail(f"host {name} has interfaces {interfaces_of(ns)}, expected lo and {veth}")
        stray = stray_packets(ns)
        if stray != 0:
            fail(f"host {name}: {stray} UDP packets left through an interface other than lo and {veth}")
        print(f"host {name}: {veth} {tx - tx0} packets out, {rx - rx0} in; 0 elsewhere")
    print(f"three hosts (multicast {multicast}): digests equal the inproc run: {reference['trace_digest']}")


if __name__ == "__main__":
    main()
