#!/bin/sh
# Reproduce thesis section 4.6 with every comparison (chapters/ch4/RESULTS.md):
#   chapters/ch4/reproduce-ch4.sh [TRANSPORT] [OUT]     (default: cyclone, runs/ch4)
# Runs the eleven scenarios/ch4_*.yaml in one `resbed run`, draws the figures
# with `resbed report`, and writes the acceptance checks and the claims table
# with chapters/ch4/ch4_results.py (OUT/results-ch4.md). Needs a built tree (tools/build.sh).
set -eu
cd "$(dirname "$0")/../.."
transport=${1:-cyclone}
out=${2:-runs/ch4}
build/bin/resbed run scenarios/ch4_*.yaml --transport "$transport" --out "$out" --quiet
build/bin/resbed report "$out"/ch4_power_grid "$out"/ch4_no_disturbance_rejection "$out"/ch4_no_attack_compensation \
  "$out"/ch4_periodic "$out"/ch4_variant_tuned "$out"/ch4_variant_tuned_no_disturbance_rejection \
  "$out"/ch4_diagnostic_oracle --out "$out"/report
/usr/bin/python3 chapters/ch4/ch4_results.py "$out" --markdown "$out"/results-ch4.md --check
