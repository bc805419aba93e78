#!/usr/bin/python3
"""Runs every committed scenario (or the given ones) on a transport and
prints their digests as JSON, to check that a change keeps every run
bit-identical.

  tools/scenario_digests.py --compare                      # against the committed digests
  tools/scenario_digests.py --transport inproc --out /tmp/before.json
  tools/scenario_digests.py --transport cyclone --compare /tmp/before.json
  tools/scenario_digests.py scenarios/ch6_*.yaml --record  # a change that means to change them

The committed digests are each chapter's chapters/<ch>/tests/digests.json and,
for the scenarios of no chapter, tests/integration/digests.json
(tools/runreader/chapters.py); the multi-process tests check full-length runs
against them. --record writes the digests of the runs into the file that
holds each scenario (a new scenario chN_* goes to chapter chN's file); a
failed run is not recorded. Run DDS transports inside a private network
namespace (tools/netns-run.sh). Exit codes: 0 all runs done (and, with
--compare, every digest equal), 1 a run failed or a digest differs, 2 bad
arguments.
"""
import argparse
import glob
import json
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from runreader.chapters import committed_digests, digests_file_for  # noqa: E402

DIGESTS = ("trace_digest", "true_state_digest", "attack_log_digest")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(here)
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scenarios", nargs="*", help="scenario files (default: scenarios/*.yaml)")
    parser.add_argument("--resbed", default=os.path.join(root, "build", "bin", "resbed"))
    parser.add_argument("--transport", default="inproc")
    parser.add_argument("--set", action="append", default=[], help="override passed to every run")
    parser.add_argument("--out", help="write the digests here (JSON)")
    parser.add_argument("--compare", nargs="?", const="committed", metavar="FILE",
                        help="digests JSON to compare against (without FILE: the committed digests)")
    parser.add_argument("--record", action="store_true",
                        help="write the digests into the committed digests files (the change means to change them)")
    args = parser.parse_args()
    scenarios = args.scenarios or sorted(glob.glob(os.path.join(root, "scenarios", "*.yaml")))
    work = tempfile.mkdtemp(prefix="resbed-digests-")
    results, failed = {}, False
    try:
        for path in scenarios:
            name = os.path.splitext(os.path.basename(path))[0]
            out = os.path.join(work, name)
            cmd = [args.resbed, "run", path, "--transport", args.transport, "--out", out, "--quiet"]
            for s in args.set:
                cmd += ["--set", s]
            proc = subprocess.run(cmd, capture_output=True, text=True)
            if proc.returncode != 0:
                print(f"{name}: exit {proc.returncode}: {proc.stderr.strip()}", file=sys.stderr)
                results[name] = {"error": proc.returncode}
                failed = True
                continue
            with open(os.path.join(out, "summary.json")) as f:
                summary = json.load(f)
            results[name] = {key: summary[key] for key in DIGESTS}
            print(f"{name}: " + " ".join(results[name][k] for k in DIGESTS), file=sys.stderr)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    if args.out:
        with open(args.out, "w") as f:
            json.dump(results, f, indent=2, sort_keys=True)
            f.write("\n")
    else:
        print(json.dumps(results, indent=2, sort_keys=True))
    if args.record:
        for name, digests in results.items():
            if "error" in digests:
                continue
            path = digests_file_for(name)
            doc = json.load(open(path)) if os.path.exists(path) else {}
            doc[name] = digests
            with open(path, "w") as f:
                json.dump(doc, f, indent=2, sort_keys=True)
                f.write("\n")
            print(f"{name}: recorded in {os.path.relpath(path, root)}", file=sys.stderr)
    if args.compare:
        if args.compare == "committed":
            before = committed_digests()
        else:
            with open(args.compare) as f:
                before = json.load(f)
        compared, differs = 0, []
        for name, digests in results.items():
            if "error" in digests:
                continue
            if name not in before:
                print(f"{name}: not in {args.compare}", file=sys.stderr)
                continue
            compared += 1
            if digests != before[name]:
                print(f"DIFFERS {name}: {before[name]} -> {digests}", file=sys.stderr)
                differs.append(name)
        errors = sorted(n for n, d in results.items() if "error" in d)
        print(f"{compared - len(differs)} of {compared} digests equal to {args.compare}"
              + (f"; differ: {', '.join(differs)}" if differs else "")
              + (f"; {len(errors)} runs exited non-zero (no digests): {', '.join(errors)}" if errors else ""),
              file=sys.stderr)
        failed = failed or bool(differs)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
