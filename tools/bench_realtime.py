#!/usr/bin/python3
"""The highest real-time factor each transport holds (issue 14, docs/performance.md).

bench_realtime.py BIN_DIR [--seconds S] [--factors 1,2,4,8,16]: runs the
flagship (S seconds simulated) and ch4_power_grid (S seconds) with
`--realtime=F` on every transport, each run in a fresh private network
namespace, and prints per run the deadline misses, the longest run of
misses and the p99/max lateness, and per scenario and transport the highest
factor with no deadline miss. Noisy VMs: run it on an idle machine and
compare within one run.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys

SCENARIOS = {"flagship": "scenarios/grid_luenberger.yaml", "ch4": "scenarios/ch4_power_grid.yaml"}
TRANSPORTS = ["inproc", "cyclone", "fastdds", "mixed"]


def run(bin_dir, scenario, transport, factor, seconds, out):
    shutil.rmtree(out, ignore_errors=True)
    cmd = [os.path.join(bin_dir, "resbed"), "run", scenario, "--transport", transport, "--set", f"duration={seconds}",
           f"--realtime={factor}", "--out", out, "--quiet"]
    if transport != "inproc":
        cmd = ["tools/netns-run.sh", *cmd]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=3600)
    if proc.returncode != 0:
        return None
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)["realtime"]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("bin_dir")
    parser.add_argument("--seconds", type=float, default=5.0)
    parser.add_argument("--factors", default="1,2,4,8,16")
    parser.add_argument("--scenarios", default="flagship,ch4")
    parser.add_argument("--out", default="/tmp/resbed-bench-realtime")
    args = parser.parse_args()
    factors = [float(f) for f in args.factors.split(",")]
    print("| scenario | transport | factor | misses | longest run | p99 lateness [us] | max lateness [us] |")
    print("|---|---|---|---|---|---|---|")
    best = {}
    for name in args.scenarios.split(","):
        for transport in TRANSPORTS:
            for factor in factors:
                rt = run(args.bin_dir, SCENARIOS[name], transport, factor, args.seconds,
                         os.path.join(args.out, f"{name}-{transport}-{factor:g}"))
                if rt is None:
                    print(f"| {name} | {transport} | {factor:g} | run failed | | | |")
                    continue
                print(f"| {name} | {transport} | {factor:g} | {rt['deadline_misses']} | {rt['longest_miss_run']} | "
                      f"{rt['lateness_p99_s'] * 1e6:.0f} | {rt['lateness_max_s'] * 1e6:.0f} |", flush=True)
                if rt["deadline_misses"] == 0:
                    best[(name, transport)] = max(best.get((name, transport), 0), factor)
    print()
    print("| scenario | transport | highest factor without a deadline miss |")
    print("|---|---|---|")
    for name in args.scenarios.split(","):
        for transport in TRANSPORTS:
            held = best.get((name, transport))
            print(f"| {name} | {transport} | {f'{held:g}x' if held else f'below {factors[0]:g}x'} |")


if __name__ == "__main__":
    sys.exit(main())
