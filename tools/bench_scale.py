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
instead of the whole state (s=whole, the default); and a discovery mode
(docs/hosts.md "Discovery along the links"): `cyclone:d=mesh` runs with
deployment.discovery mesh instead of the default star.
Every DDS run gets a
fresh private network namespace whose only interface is lo (unshare --net,
root). Reported per cell, medians over the rounds:
  step     summary.json wall_per_step_s (the lockstep alone)
  startup  summary.json wall_startup_s (spawn + discovery barrier)
  ratio    the cell's step over the inproc step of the same N and scheme
  load     the 1-minute load average when the cell's last run ended
  cpu      user + system CPU of the whole run (every process), seconds
  runs     runs that completed of those made (the medians are over those)
and the digest, which must be the same on every transport of an N and a
scheme (a differing one is flagged). A run that fails is a row with its reason.
After the table, per cell: how step and startup grow from the smallest to
the largest N whose every run completed, as a factor and as the exponent p
of N^p.

--baseline-bin DIR runs every cell with a second build too (e.g. a worktree
of the commit before a change), right before the same cell of --bin, and
adds its step and the ratio of the two, so a speed-up is shown in one run.

usage: /usr/bin/python3 tools/bench_scale.py [--agents 4,16,64,128] [--transports inproc,cyclone,cyclone:k=16:m=2]
         [--seconds 1] [--repeat 1] [--bin build/bin] [--baseline-bin DIR] [--out /tmp/resbed-bench-scale]
"""
import argparse
import json
import math
import os
import resource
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
        elif key == "d":
            if value not in ("star", "mesh"):
                raise SystemExit(f"bench_scale.py: --transports: discovery '{value}' in '{cell}' is not star or mesh")
            extra += ["--set", f"deployment.discovery={value}"]
        elif key != "s":
            raise SystemExit(f"bench_scale.py: --transports: unknown layout option '{option}' in '{cell}' "
                             "(k=K, m=M, s=SCHEME, d=DISCOVERY)")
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
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    try:
        proc = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"error": f"no end within {timeout} s"}
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if proc.returncode != 0:
        return {"error": (proc.stderr.strip().splitlines() or [f"exit {proc.returncode}"])[0][:160]}
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    return {"step": s["wall_per_step_s"], "startup": s.get("wall_startup_s"), "digest": s["trace_digest"],
            "load": os.getloadavg()[0], "cpu": cpu}


def us(seconds):
    return f"{seconds * 1e6:.0f} us"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--agents", default="4,16,64,128")
    parser.add_argument("--transports", default="inproc,cyclone",
                        help="cells: a transport, optionally with :k=K (agents per process), :m=M (middleboxes), "
                             ":s=whole|local (scheme) and :d=star|mesh (deployment.discovery)")
    parser.add_argument("--seconds", type=float, default=1.0, help="simulated time per run [s] (h = 1 ms)")
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--limit", action="append", default=[], metavar="CELL=N",
                        help="run CELL only up to N agents (e.g. cyclone=16: one agent per process stalls beyond); repeatable")
    parser.add_argument("--bin", default="build/bin")
    parser.add_argument("--baseline-bin", help="a second build's bin directory, run right before --bin in every cell")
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
    builds = [("baseline", a.baseline_bin)] if a.baseline_bin else []
    builds.append(("current", a.bin))
    results = {}  # (n, transport, build) -> runs
    for round_ in range(a.repeat):
        for n in sizes:
            for t in transports:
                for build, bin_dir in builds:
                    key = (n, t, build)
                    if n > limits.get(t, n):
                        results.setdefault(key, []).append({"error": f"not run (--limit {t}={limits[t]})",
                                                            "load": os.getloadavg()[0]})
                        continue
                    out = os.path.join(a.out, f"ring{n}-{t.replace(':', '-')}-{build}")
                    r = run(bin_dir, scenarios[(n, scheme_of(t))], t, out, a.timeout)
                    if "load" not in r:
                        r["load"] = os.getloadavg()[0]
                    results.setdefault(key, []).append(r)
                    print(f"round {round_ + 1}: N = {n} {t} ({build}): {r}", file=sys.stderr, flush=True)

    def completed(n, t, build="current"):
        return [r for r in results[(n, t, build)] if "error" not in r]

    def median(runs, field):
        values = [r[field] for r in runs if r.get(field) is not None]
        return statistics.median(values) if values else None

    baseline = bool(a.baseline_bin)
    header = "| N | transport | runs | step | startup | cpu | step / inproc step | load | digest |"
    if baseline:
        header = ("| N | transport | runs | baseline runs | step | baseline step | step / baseline step | startup | "
                  "baseline startup | cpu | baseline cpu | step / inproc step | load | digest |")
    print(header)
    print("|" + "---|" * (header.count("|") - 1))
    for n in sizes:
        for t in transports:
            ok = completed(n, t)
            base = completed(n, inproc_cell(scheme_of(t))) if inproc_cell(scheme_of(t)) in transports else []
            inproc = median(base, "step")
            digests = {r["digest"] for u in transports if scheme_of(u) == scheme_of(t)
                       for build, _ in builds for r in completed(n, u, build)}
            load = results[(n, t, "current")][-1]["load"]
            runs = f"{len(ok)} of {len(results[(n, t, 'current')])}"
            if baseline:
                runs += f" | {len(completed(n, t, 'baseline'))} of {len(results[(n, t, 'baseline')])}"
            before = completed(n, t, "baseline") if baseline else []
            if baseline:
                if before:
                    b_step, b_startup, b_cpu = (median(before, f) for f in ("step", "startup", "cpu"))
                    b_cells = [us(b_step), f"{b_startup:.2f} s" if b_startup is not None else "-", f"{b_cpu:.1f} s"]
                else:
                    error = results[(n, t, "baseline")][0]["error"]
                    b_cells = [error if error.startswith("not run") else "failed: " + error, "", ""]
            if not ok:
                error = results[(n, t, "current")][0]["error"]
                shown = error if error.startswith("not run") else "failed: " + error
                if baseline:
                    print(f"| {n} | {t} | {runs} | {shown} | {b_cells[0]} | | | {b_cells[1]} | | {b_cells[2]} | | {load:.1f} | |")
                else:
                    print(f"| {n} | {t} | {runs} | {shown} | | | | {load:.1f} | |")
                continue
            step, startup, cpu = (median(ok, f) for f in ("step", "startup", "cpu"))
            startup_cell = f"{startup:.2f} s" if startup is not None else "-"
            ratio = f"{step / inproc:.1f}x" if inproc else "-"
            digest = ok[0]["digest"] + ("" if len(digests) == 1 else " **differs**")
            if baseline:
                speedup = f"{step / median(before, 'step'):.2f}" if before else "-"
                print(f"| {n} | {t} | {runs} | {us(step)} | {b_cells[0]} | {speedup} | {startup_cell} | {b_cells[1]} | "
                      f"{cpu:.1f} s | {b_cells[2]} | {ratio} | {load:.1f} | {digest} |")
            else:
                print(f"| {n} | {t} | {runs} | {us(step)} | {startup_cell} | {cpu:.1f} s | {ratio} | {load:.1f} | {digest} |")

    print()
    print("Growth from the smallest to the largest N whose every run completed (factor, and p of N^p):")
    print()
    print("| transport | build | N | step | startup |")
    print("|---|---|---|---|---|")
    for t in transports:
        for build, _ in builds:
            # Only sizes where every run completed: a median of the survivors
            # of a cell that failed sometimes would hide the failures.
            done = [n for n in sizes if completed(n, t, build) and
                    len(completed(n, t, build)) == len(results[(n, t, build)])]
            if len(done) < 2:
                continue
            lo, hi = done[0], done[-1]

            def growth(field):
                x, y = median(completed(lo, t, build), field), median(completed(hi, t, build), field)
                if not x or not y:
                    return "-"
                return f"{y / x:.1f}x (p = {math.log(y / x) / math.log(hi / lo):.2f})"

            print(f"| {t} | {build} | {lo} -> {hi} ({hi / lo:.0f}x) | {growth('step')} | {growth('startup')} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
