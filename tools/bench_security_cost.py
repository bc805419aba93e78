#!/usr/bin/python3
"""What DDS Security costs per lockstep step: the flagship with `--security
sign` and `encrypt` against `none`, per vendor, side by side in one run
(docs/performance.md, docs/security.md).

Runs the flagship for --seconds of simulated time on each vendor in each
mode, the modes alternating, --repeat times; every run in its own fresh
network namespace (bench_step_cost.namespace_command). Reports the median
wall time per step (summary.json `wall_per_step_s`: the lockstep alone,
handshakes and discovery excluded), its ratio to `none` on the same vendor,
the median wall time of the whole run (handshakes included), and whether
every run's trace digest is the unsecured one's. Prints a Markdown table.

usage: /usr/bin/python3 tools/bench_security_cost.py [--bin build/bin] [--seconds 3] [--repeat 3]
         [--transports cyclone,fastdds]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_step_cost import namespace_command  # noqa: E402

FLAGSHIP = "scenarios/grid_luenberger.yaml"
MODES = ("none", "sign", "encrypt")


def run(bin_dir, transport, mode, seconds, out):
    argv = [os.path.join(bin_dir, "resbed"), "run", FLAGSHIP, "--transport", transport, "--security", mode,
            "--out", out, "--quiet", "--set", f"duration={seconds}"]
    proc = subprocess.run(namespace_command(argv), capture_output=True, text=True, timeout=3600)
    if proc.returncode != 0:
        lines = proc.stderr.strip().splitlines()
        # The launcher's "run failed ..." line, not its closing "outputs in ...".
        failed = [line for line in lines if "run failed" in line]
        return {"error": (failed or lines or ["exit %d" % proc.returncode])[-1]}
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    return {"per_step": s["wall_per_step_s"], "wall": s["wall_time_s"], "digest": s["trace_digest"]}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", default="build/bin")
    parser.add_argument("--seconds", default="3", help="simulated seconds of the flagship per run")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--transports", default="cyclone,fastdds")
    args = parser.parse_args()
    transports = args.transports.split(",")
    results = {(t, m): [] for t in transports for m in MODES}
    with tempfile.TemporaryDirectory(prefix="resbed-security-cost-") as tmp:
        for r in range(args.repeat):
            for t in transports:
                for m in MODES:
                    out = os.path.join(tmp, f"{t}-{m}-{r}")
                    result = run(args.bin, t, m, args.seconds, out)
                    results[(t, m)].append(result)
                    print(f"# {t} {m} #{r + 1}: {result}", file=sys.stderr)
    digests = {res["digest"] for rs in results.values() for res in rs if "digest" in res}
    print(f"Flagship, {args.seconds} s simulated ({int(float(args.seconds) * 1000) + 1} steps), "
          f"median of {args.repeat} alternating runs per cell; "
          f"trace digests: {'all equal (' + next(iter(digests)) + ')' if len(digests) == 1 else 'DIFFER: ' + str(digests)}")
    print()
    print("| vendor | security | step (median) | vs none | whole run wall (median) | failed runs |")
    print("|---|---|---|---|---|---|")
    for t in transports:
        base = None
        for m in MODES:
            rs = results[(t, m)]
            steps = [x["per_step"] for x in rs if "per_step" in x]
            walls = [x["wall"] for x in rs if "wall" in x]
            step = statistics.median(steps) if steps else None
            if m == "none":
                base = step
            ratio = "—" if step is None or not base else f"{step / base:.2f}x"
            print(f"| {t} | {m} | {'—' if step is None else f'{step * 1e6:.0f} us'} | {ratio} | "
                  f"{'—' if not walls else f'{statistics.median(walls):.1f} s'} | "
                  f"{sum(1 for x in rs if 'error' in x)} of {len(rs)} |")
    return 0 if len(digests) == 1 and all("digest" in x for rs in results.values() for x in rs) else 1


if __name__ == "__main__":
    sys.exit(main())
