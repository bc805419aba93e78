#!/bin/sh
# The multi-seed tables of docs/results.md (docs/sweeps.md):
#   tools/multi-seed-results.sh [OUT]          (default runs/sweeps; resumable: rerun to finish or extend)
# 1. chapter 3 as committed (method, baseline, variant), seeds 1-40 (1-20 set the margins, 21-40 hold out);
# 2. chapter 4 with a random DoS pattern per seed (the eleven ch4_random_dos_*), seeds 1-20;
# 3. chapter 3 over a grid of attacks (sensors x bias x onset), seeds 1-20;
# then the tables of chapters/ch3/ch3_results.py --sweep and chapters/ch4/ch4_results.py --sweep
# (OUT/*.md). inproc, 2 runs at a time. Needs a built tree (tools/build.sh).
set -eu
cd "$(dirname "$0")/.."
out=${1:-runs/sweeps}
resbed=build/bin/resbed
mkdir -p "$out"
$resbed sweep scenarios/ch3_fdi.yaml scenarios/ch3_hinf_baseline.yaml scenarios/ch3_variant_alarm_hold.yaml \
  --seeds 1-40 --transport inproc --jobs 2 --out "$out"/ch3-set || true
$resbed sweep scenarios/ch4_random_dos_*.yaml --seeds 1-20 --transport inproc --jobs 2 --out "$out"/ch4-random-dos || true
$resbed sweep scenarios/ch3_sweep_fdi.yaml scenarios/ch3_sweep_hinf_baseline.yaml --seeds 1-20 \
  --grid 'attacks[0].links=["measurement:plant->1"],["measurement:plant->2","measurement:plant->3","measurement:plant->4"]' \
  --grid attacks[0].bias=2,5,10 --grid attacks[0].from=20,35 --transport inproc --jobs 2 --out "$out"/ch3-grid || true
/usr/bin/python3 chapters/ch3/ch3_results.py --sweep "$out"/ch3-set --seeds 1-20 --markdown "$out"/ch3-seeds-1-20.md > /dev/null || true
/usr/bin/python3 chapters/ch3/ch3_results.py --sweep "$out"/ch3-set --seeds 21-40 --markdown "$out"/ch3-seeds-21-40.md > /dev/null || true
/usr/bin/python3 chapters/ch3/ch3_results.py --sweep "$out"/ch3-set --markdown "$out"/ch3-seeds.md > /dev/null || true
/usr/bin/python3 chapters/ch3/ch3_results.py --sweep "$out"/ch3-grid --compact --markdown "$out"/ch3-grid.md > /dev/null || true
/usr/bin/python3 chapters/ch4/ch4_results.py --sweep "$out"/ch4-random-dos --markdown "$out"/ch4-random-dos.md > /dev/null || true
echo "tables in $out/*.md"
