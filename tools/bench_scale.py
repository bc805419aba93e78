#!/usr/bin/python3
"""Step cost and start-up time against the number of agents, side by side in
one run (issue 29, docs/performance.md "Scale").

For every N of --agents, tools/generate_scenario.py writes a ring of N
agents (N generators, one Luenberger estimator each, its DoS and FDI set);
each is run on every transport of --transports, round after round
(--repeat), interleaved (N = 4 inproc, N = 4 cyclone, N = 16 inproc, ...),
so a noisy shared machine affects all cells alike. A transport may carry a
process layout (docs/hosts.md "Process groups"): `cyclone:k=16:m=2` runs
Cyclone with deployment.agents_per_process 16 and deployment.middleboxes 2;
and an estimator scheme of the generator (its --scheme): `inproc:s=local`
runs the ring whose agents estimate their own state only (local_luenberger)
instead of the whole state (s=whole, the default).
Every DDS run gets a
fresh private network namespace whose only interface is lo (unshare --net,
root). Reported per cell, medians over the rounds:
  step     summary.json wall_per_step_s (the lockstep alone)
  startup  summary.json wall_startup_s (spawn + discovery barrier)
  ratio    the cell's step over the inproc step of the same N and scheme
  load     the 1-minute load average when the cell's last run ended
and the digest, which must be the same on every transport of an N and a
scheme (a differing one is flagged). A run that fails is a row with its reason.

usage: /usr/bin/python3 tools/bench_scale.py [--agents 4,16,64,128] [--transports inproc,cyclone,cyclone:k=16:m=2]
         [--seconds 1] [--repeat 1] [--bin build/bin] [--out /tmp/resbed-bench-scale]
"""
import argparse
import json
import os
import shlex
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def namespace_command(argv):
    script = "ip link set lo up && ip link set lo multicast on && exec " + " ".join(shlex.quote(a) for a in argv)
    return ["unshare", "--net", "sh", "-c", script]


def layout_of(cell):
    """'cyclone:k=16:m=2' -> ('cyclone', ['--agents-per-process', '16', '--set', 'deployment.middleboxes=2'])."""
    transport, *options = cell.split(":")
    extra = []
    for option in options:
        key, _, value = option.partition("=")
        if key == "k":
            extra += ["--agents-per-process", value]
        elif key == "m":
            extra += ["--set", f"deployment.middleboxes={value}"]
        elif key != "s":
            raise SystemExit(f"bench_scale.py: --transports: unknown layout option '{option}' in '{cell}' (k=K, m=M, s=SCHEME)")
    return transport, extra


def scheme_of(cell):
    """'inproc:s=local' -> 'local'; no s= option: 'whole'."""
    for option in cell.split(":")[1:]:
        key, _, value = option.partition("=")
        if key == "s":
            if value not in ("whole", "local"):
                raise SystemExit(f"bench_scale.py: --transports: scheme '{value}' in '{cell}' is not whole or local")
            return value
    return "whole"


def inproc_cell(scheme):
    return "inproc" if scheme == "whole" else f"inproc:s={scheme}"


def run(bin_dir, scenario, cell, out, timeout):
    transport, extra = layout_of(cell)
    argv = [os.path.join(bin_dir, "resbed"), "run", scenario, "--transport", transport, "--out", out, "--quiet", *extra]
    command = argv if transport == "inproc" else namespace_command(argv)
    try:
        proc = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"error": f"no end within {timeout} s"}
    if proc.returncode != 0:
        return {"error": (proc.stderr.strip().splitlines() or [f"exit {proc.returncode}"])[0][:160]}
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    return {"step": s["wall_per_step_s"], "startup": s.get("wall_startup_s"), "digest": s["trace_digest"],
            "load": os.getloadavg()[0]}


def us(seconds):
    return f"{seconds * 1e6:.0f} us"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--agents", default="4,16,64,128")
    parser.add_argument("--transports", default="inproc,cyclone",
                        help="cells: a transport, optionally with :k=K (agents per process) and :m=M (middleboxes)")
    parser.add_argument("--seconds", type=float, default=1.0, help="simulated time per run [s] (h = 1 ms)")
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--limit", action="append", default=[], metavar="CELL=N",
                        help="run CELL only up to N agents (e.g. cyclone=16: one agent per process stalls beyond); repeatable")
    parser.add_argument("--bin", default="build/bin")
    parser.add_argument("--out", default="/tmp/resbed-bench-scale")
    parser.add_argument("--timeout", type=float, default=1800, help="per run [s]")
    a = parser.parse_args()
    sizes = [int(n) for n in a.agents.split(",")]
    transports = a.transports.split(",")
    limits = {}
    for limit in a.limit:
        cell, _, n = limit.rpartition("=")
        limits[cell] = int(n)
    os.makedirs(a.out, exist_ok=True)
    scenarios = {}
    for n in sizes:
        for scheme in sorted({scheme_of(t) for t in transports}):
            path = os.path.join(a.out, f"ring{n}.yaml" if scheme == "whole" else f"ring{n}-{scheme}.yaml")
            subprocess.run([sys.executable, os.path.join(HERE, "generate_scenario.py"), "ring", "--agents", str(n),
                            "--duration", str(a.seconds), "--scheme", scheme, "--out", path], check=True)
            scenarios[(n, scheme)] = path
    results = {}
    for round_ in range(a.repeat):
        for n in sizes:
            for t in transports:
                if n > limits.get(t, n):
                    results.setdefault((n, t), []).append({"error": f"not run (--limit {t}={limits[t]})",
                                                           "load": os.getloadavg()[0]})
                    continue
                r = run(a.bin, scenarios[(n, scheme_of(t))], t, os.path.join(a.out, f"ring{n}-{t.replace(':', '-')}"), a.timeout)
                if "load" not in r:
                    r["load"] = os.getloadavg()[0]
                results.setdefault((n, t), []).append(r)
                print(f"round {round_ + 1}: N = {n} {t}: {r}", file=sys.stderr, flush=True)

    print("| N | transport | step | startup | step / inproc step | load | digest |")
    print("|---|---|---|---|---|---|---|")
    for n in sizes:
        ok = {t: [r for r in results[(n, t)] if "error" not in r] for t in transports}
        for t in transports:
            base = ok.get(inproc_cell(scheme_of(t)))
            inproc = statistics.median(r["step"] for r in base) if base else None
            digests = {r["digest"] for u in transports if scheme_of(u) == scheme_of(t) for r in ok[u]}
            if not ok[t]:
                error = results[(n, t)][0]["error"]
                shown = error if error.startswith("not run") else "failed: " + error
                print(f"| {n} | {t} | {shown} | | | {results[(n, t)][-1]['load']:.1f} | |")
                continue
            step = statistics.median(r["step"] for r in ok[t])
            startups = [r["startup"] for r in ok[t] if r["startup"] is not None]
            startup = f"{statistics.median(startups):.2f} s" if startups else "-"
            ratio = f"{step / inproc:.1f}x" if inproc else "-"
            digest = ok[t][0]["digest"] + ("" if len(digests) == 1 else " **differs**")
            print(f"| {n} | {t} | {us(step)} | {startup} | {ratio} | {ok[t][-1]['load']:.1f} | {digest} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
