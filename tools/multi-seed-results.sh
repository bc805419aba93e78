#!/bin/sh
# The runs behind the multi-seed tables of chapters/chN/RESULTS.md (docs/sweeps.md):
#   tools/multi-seed-results.sh [OUT]          (default runs/sweeps; resumable: rerun to finish or extend)
# 1. chapter 3 as committed (method, baseline, variant), seeds 1-40 (1-20 set the margins, 21-40 hold out);
# 2. chapter 4 with a random DoS pattern per seed (the eleven ch4_random_dos_*), seeds 1-20;
# 3. chapter 3 over a grid of attacks (sensors x bias x onset), seeds 1-20;
# 4. chapter 5, the six scenarios behind its claims and checks, seeds 1-20;
# 5. chapter 6 (deterministic: a seed changes nothing) over a grid of fault
#    patterns (onset x delta of one fault on follower 1) and initial states, 10 s;
# then the tables of chapters/chN/chN_results.py --sweep / --grid-sweep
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
$resbed sweep scenarios/ch5_simulation.yaml scenarios/ch5_experiment1.yaml scenarios/ch5_experiment2.yaml \
  scenarios/ch5_experiment2_attacked.yaml scenarios/ch5_experiment2_attacked_printed_floor.yaml \
  scenarios/ch5_simulation_printed_floor.yaml --seeds 1-20 --transport inproc --jobs 2 --out "$out"/ch5 || true
$resbed sweep scenarios/ch6_containment.yaml --set duration=10 \
  --set 'attacks=[{name: reversal, kind: actuator_fault, links: ["actuation:1->plant#0"], elements: [0], from: 1, delta: -1}]' \
  --grid 'attacks[0].from=0.5,1,2,4' --grid 'attacks[0].delta=-1,-0.5,-0.1,0.5' \
  --grid 'plant.bodies[0].x0=[0.1,0.4,0,0],[-0.4,0.1,0,0]' --seeds 6 --transport inproc --jobs 2 --out "$out"/ch6-grid || true
/usr/bin/python3 chapters/ch3/ch3_results.py --sweep "$out"/ch3-set --seeds 1-20 --markdown "$out"/ch3-seeds-1-20.md > /dev/null || true
/usr/bin/python3 chapters/ch3/ch3_results.py --sweep "$out"/ch3-set --seeds 21-40 --markdown "$out"/ch3-seeds-21-40.md > /dev/null || true
/usr/bin/python3 chapters/ch3/ch3_results.py --sweep "$out"/ch3-set --markdown "$out"/ch3-seeds.md > /dev/null || true
/usr/bin/python3 chapters/ch3/ch3_results.py --sweep "$out"/ch3-grid --compact --markdown "$out"/ch3-grid.md > /dev/null || true
/usr/bin/python3 chapters/ch4/ch4_results.py --sweep "$out"/ch4-random-dos --markdown "$out"/ch4-random-dos.md > /dev/null || true
/usr/bin/python3 chapters/ch5/ch5_results.py --sweep "$out"/ch5 --markdown "$out"/ch5-seeds.md > /dev/null || true
/usr/bin/python3 chapters/ch6/ch6_results.py --grid-sweep "$out"/ch6-grid --markdown "$out"/ch6-grid.md > /dev/null || true
echo "tables in $out/*.md; the chapters' RESULTS.md are written from these runs by chapters/chN/chN_results.py ... --write-results (the commands are at the top of each page)"
