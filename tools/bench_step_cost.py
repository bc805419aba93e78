#!/usr/bin/python3
"""What one lockstep step costs, against the raw DDS round trip, in one run.

Measures, on this machine and in one go (so the ratios are fair):
  1. the Cyclone DDS round-trip floor: `ddsperf ping` / `ddsperf pong`, two
     processes, 12-byte samples (median and mean round trip);
  2. the flagship scenario (7 processes) on every transport: wall time per
     step of the lockstep itself (summary.json `wall_per_step_s`, barrier
     and shutdown excluded).
Run it inside a private network namespace (tools/netns-run.sh) on an
otherwise idle machine. Prints a Markdown table for docs/performance.md.

usage: tools/netns-run.sh /usr/bin/python3 tools/bench_step_cost.py [BIN_DIR] [SIM_SECONDS]
"""
import json
import os
import re
import subprocess
import sys
import tempfile

BIN = sys.argv[1] if len(sys.argv) > 1 else "build/bin"
SECONDS = sys.argv[2] if len(sys.argv) > 2 else "5"


def ddsperf_floor(seconds=5):
    pong = subprocess.Popen(["ddsperf", "-D", str(seconds + 2), "pong"], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    ping = subprocess.run(["ddsperf", "-D", str(seconds), "ping"], capture_output=True, text=True)
    pong.wait()
    lines = [l for l in ping.stdout.splitlines() if " size 12 " in l and "mean" in l]
    if not lines:
        raise SystemExit("ddsperf printed no latency line:\n" + ping.stdout + ping.stderr)
    last = lines[-1]
    mean = float(re.search(r"mean ([0-9.]+)us", last).group(1))
    median = float(re.search(r"50% ([0-9.]+)us", last).group(1))
    return median * 1e-6, mean * 1e-6


def step_cost(transport, out):
    cmd = [os.path.join(BIN, "resbed"), "run", "scenarios/grid_luenberger.yaml", "--transport", transport,
           "--out", out, "--quiet", "--set", f"duration={SECONDS}"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise SystemExit(f"{transport} run failed: {proc.stderr}")
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    return s["wall_per_step_s"], s["real_time_factor"], s["trace_digest"]


def main():
    median_rtt, mean_rtt = ddsperf_floor()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for transport in ["inproc", "cyclone", "fastdds", "mixed"]:
            per_step, rtf, digest = step_cost(transport, os.path.join(tmp, transport))
            rows.append((transport, per_step, rtf, digest))
    print(f"ddsperf round trip (Cyclone, 12 B): median {median_rtt * 1e6:.1f} us, mean {mean_rtt * 1e6:.1f} us\n")
    print("| transport | wall per step | real-time factor | step / median DDS round trip | trace digest |")
    print("|---|---|---|---|---|")
    for transport, per_step, rtf, digest in rows:
        print(f"| {transport} | {per_step * 1e6:.0f} us | {rtf:.2f}x | {per_step / median_rtt:.0f} | {digest} |")


if __name__ == "__main__":
    main()
