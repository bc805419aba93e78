#!/usr/bin/python3
"""What one lockstep step costs, before and after, with and without packet
loss, against the raw DDS round trip, all in one run.

Measures, on this machine and in one go (so the ratios compare like with like):
  1. the Cyclone DDS round-trip floor: `ddsperf ping` / `ddsperf pong`, two
     processes, 12-byte samples (median and mean), in a fresh namespace;
  2. the flagship scenario (7 processes) on every transport, for the old
     binaries (--old, e.g. the 7311179 build) and the new ones (--new), run
     alternately --repeat times: the lockstep's wall time per step
     (summary.json `wall_per_step_s`, barrier and shutdown excluded), median;
  3. the same with random loss of every UDP packet (--loss 5,20: nftables in
     the run's own network namespace, see loss_namespace_command()), and the
     ratio to the loss-free run of the same binaries;
  4. optionally (--ch4 SECONDS) ch4_power_grid on Cyclone, old against new,
     --ch4-repeat alternating runs of each (median; default 1).
Every run gets a fresh private network namespace whose only interface is
lo (unshare --net, root), so DDS traffic and the loss rule stay inside it.
Prints Markdown tables for docs/performance.md; every row names its trace
digest, and a digest that differs between old and new is flagged.

usage: /usr/bin/python3 tools/bench_step_cost.py --new build/bin --old /path/to/7311179/build/bin
         [--seconds 5] [--repeat 3] [--transports inproc,cyclone,fastdds,mixed]
         [--loss 5,20] [--old-loss-seconds 0.5] [--ch4 30] [--ch4-repeat 3] [--pinned]
"""
import argparse
import json
import os
import re
import shlex
import statistics
import subprocess
import sys
import tempfile

FLAGSHIP = "scenarios/grid_luenberger.yaml"
CH4 = "scenarios/ch4_power_grid.yaml"


def namespace_command(argv, loss_percent=0, pinned=False):
    """argv run in a fresh network namespace with lo up (multicast on) and,
    if loss_percent > 0, an nftables rule that drops that share of every
    incoming UDP packet (netem is not available on these kernels)."""
    script = "ip link set lo up && ip link set lo multicast on"
    if loss_percent > 0:
        script += (" && nft add table inet loss"
                   " && nft add chain inet loss in '{ type filter hook input priority 0; }'"
                   f" && nft add rule inet loss in udp dport != 0 numgen random mod 100 '<' {int(loss_percent)} drop")
    prefix = "taskset -c 0 " if pinned else ""
    script += " && exec " + prefix + " ".join(shlex.quote(a) for a in argv)
    return ["unshare", "--net", "sh", "-c", script]


def ddsperf_floor(seconds=5):
    cmd = (f"ddsperf -D {seconds + 2} pong >/dev/null 2>&1 & "
           f"ddsperf -D {seconds} ping; wait")
    proc = subprocess.run(namespace_command(["sh", "-c", cmd]), capture_output=True, text=True)
    lines = [l for l in proc.stdout.splitlines() if " size 12 " in l and "mean" in l]
    if not lines:
        raise SystemExit("ddsperf printed no latency line:\n" + proc.stdout + proc.stderr)
    last = lines[-1]
    mean = float(re.search(r"mean ([0-9.]+)us", last).group(1))
    median = float(re.search(r"50% ([0-9.]+)us", last).group(1))
    return median * 1e-6, mean * 1e-6


def run(bin_dir, scenario, transport, seconds, out, loss=0, pinned=False, timeout=3600):
    argv = [os.path.join(bin_dir, "resbed"), "run", scenario, "--transport", transport, "--out", out, "--quiet"]
    if seconds is not None:
        argv += ["--set", f"duration={seconds}"]
    proc = subprocess.run(namespace_command(argv, loss, pinned), capture_output=True, text=True, timeout=timeout)
    if proc.returncode != 0:
        return {"error": proc.stderr.strip().splitlines()[-1:] or ["exit %d" % proc.returncode]}
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    return {"per_step": s["wall_per_step_s"], "wall": s["wall_time_s"], "digest": s["trace_digest"],
            "steps": s["steps_completed"]}


def median_of(results, key):
    values = [r[key] for r in results if key in r]
    return statistics.median(values) if values else None


def fmt_us(seconds):
    return "—" if seconds is None else f"{seconds * 1e6:.0f} us"


def fmt_ratio(a, b):
    return "—" if a is None or b is None or b == 0 else f"{a / b:.1f}x"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--new", default="build/bin", help="bin dir of the code under test")
    parser.add_argument("--old", help="bin dir of the baseline (e.g. a build of 7311179)")
    parser.add_argument("--seconds", default="5", help="simulated seconds of the flagship per run")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--transports", default="inproc,cyclone,fastdds,mixed")
    parser.add_argument("--loss", default="5,20", help="loss rates in percent (DDS transports only)")
    parser.add_argument("--loss-transports", default="cyclone,fastdds")
    parser.add_argument("--old-loss-seconds", default="0.5",
                        help="simulated seconds of the baseline's lossy runs (it is ~40x slower under loss)")
    parser.add_argument("--ch4", help="also run ch4_power_grid for this many simulated seconds on Cyclone")
    parser.add_argument("--ch4-repeat", type=int, default=1,
                        help="alternating old/new ch4_power_grid runs (the table gives the medians)")
    parser.add_argument("--pinned", action="store_true", help="also run the new code pinned to one core (taskset -c 0)")
    args = parser.parse_args()
    if os.geteuid() != 0:
        raise SystemExit("bench_step_cost.py needs root for unshare --net (and nft for the loss runs)")

    median_rtt, mean_rtt = ddsperf_floor()
    sides = [("new", args.new)] + ([("old", args.old)] if args.old else [])
    transports = args.transports.split(",")
    losses = [int(x) for x in args.loss.split(",") if x]
    table = {}  # (side, transport, loss, pinned) -> [results]
    with tempfile.TemporaryDirectory() as tmp:
        def once(side, bin_dir, transport, loss, seconds, pinned=False, scenario=FLAGSHIP):
            out = os.path.join(tmp, f"{side}-{transport}-{loss}-{pinned}-{len(table)}")
            r = run(bin_dir, scenario, transport, seconds, out, loss, pinned)
            table.setdefault((side, transport, loss, pinned, scenario), []).append(r)
            print(f"# {side} {scenario} {transport} loss {loss}%{' pinned' if pinned else ''}: {r}", file=sys.stderr)

        for _ in range(args.repeat):
            for transport in transports:
                for side, bin_dir in sides:
                    once(side, bin_dir, transport, 0, args.seconds)
                if args.pinned:
                    once("new", args.new, transport, 0, args.seconds, pinned=True)
        for loss in losses:
            for transport in args.loss_transports.split(","):
                once("new", args.new, transport, loss, args.seconds)
                if args.old:
                    once("old", args.old, transport, loss, args.old_loss_seconds)
        if args.ch4:
            for _ in range(args.ch4_repeat):
                for side, bin_dir in sides:
                    once(side, bin_dir, "cyclone", 0, args.ch4, scenario=CH4)

    def cell(side, transport, loss=0, pinned=False, scenario=FLAGSHIP, key="per_step"):
        return median_of(table.get((side, transport, loss, pinned, scenario), []), key)

    def digests(side, transport, loss=0, pinned=False, scenario=FLAGSHIP):
        return {r["digest"] for r in table.get((side, transport, loss, pinned, scenario), []) if "digest" in r}

    def errors(side, transport, loss=0, pinned=False, scenario=FLAGSHIP):
        return [r["error"] for r in table.get((side, transport, loss, pinned, scenario), []) if "error" in r]

    print(f"ddsperf round trip (Cyclone, 12 B, same run): median {median_rtt * 1e6:.1f} us, mean {mean_rtt * 1e6:.1f} us\n")
    print(f"Flagship, {args.seconds} s simulated, median of {args.repeat} alternating runs per cell:\n")
    print("| transport | old step | new step | speed-up | new step / DDS round trip | new real-time factor | digest |")
    print("|---|---|---|---|---|---|---|")
    all_digests = set()
    for transport in transports:
        old, new = cell("old", transport), cell("new", transport)
        d = digests("new", transport) | digests("old", transport)
        all_digests |= d
        rtf = "—" if new is None else f"{0.001 / new:.1f}x"
        mark = ", ".join(sorted(d)) + (" DIFFER" if len(d) > 1 else "")
        errs = errors("new", transport) + errors("old", transport)
        print(f"| {transport} | {fmt_us(old)} | {fmt_us(new)} | {fmt_ratio(old, new)} | "
              f"{'—' if new is None else f'{new / median_rtt:.0f}'} | {rtf} | {mark}{' ERRORS ' + str(errs) if errs else ''} |")
        if args.pinned:
            pinned = cell("new", transport, pinned=True)
            print(f"| {transport} pinned (taskset -c 0) | | {fmt_us(pinned)} | {fmt_ratio(old, pinned)} | "
                  f"{'—' if pinned is None else f'{pinned / median_rtt:.0f}'} | | {', '.join(sorted(digests('new', transport, pinned=True)))} |")
    if len(all_digests) > 1:
        print(f"\nWARNING: the flagship runs gave {len(all_digests)} different digests: {sorted(all_digests)}")

    if losses:
        print(f"\nRandom loss of every UDP packet (nftables), new code {args.seconds} s, "
              f"old code {args.old_loss_seconds} s simulated; ratio = step under loss / loss-free step of the same code:\n")
        print("| transport | loss | new step | new ratio to 0% | old step | old ratio to 0% | digest |")
        print("|---|---|---|---|---|---|---|")
        for transport in args.loss_transports.split(","):
            for loss in losses:
                new, old = cell("new", transport, loss), cell("old", transport, loss)
                errs = errors("new", transport, loss) + errors("old", transport, loss)
                d = digests("new", transport, loss)
                print(f"| {transport} | {loss}% | {fmt_us(new)} | {fmt_ratio(new, cell('new', transport))} | "
                      f"{fmt_us(old)} | {fmt_ratio(old, cell('old', transport))} | {', '.join(sorted(d))}"
                      f"{' ERRORS ' + str(errs) if errs else ''} |")

    if args.ch4:
        print(f"\nch4_power_grid on Cyclone, {args.ch4} s simulated, median of {args.ch4_repeat} alternating runs:\n")
        print("| | old wall | new wall | speed-up | old step | new step | digest |")
        print("|---|---|---|---|---|---|---|")
        ow, nw = cell("old", "cyclone", scenario=CH4, key="wall"), cell("new", "cyclone", scenario=CH4, key="wall")
        os_, ns = cell("old", "cyclone", scenario=CH4), cell("new", "cyclone", scenario=CH4)
        d = digests("old", "cyclone", scenario=CH4) | digests("new", "cyclone", scenario=CH4)
        print(f"| ch4_power_grid | {'—' if ow is None else f'{ow:.1f} s'} | {'—' if nw is None else f'{nw:.1f} s'} | "
              f"{fmt_ratio(ow, nw)} | {fmt_us(os_)} | {fmt_us(ns)} | {', '.join(sorted(d))}{' DIFFER' if len(d) > 1 else ''} |")


if __name__ == "__main__":
    main()
