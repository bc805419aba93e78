#!/usr/bin/env bash
# The README's first command: install, build the four programs (not the
# tests: tools/run-tests.sh builds those), run the flagship scenario end to
# end over Cyclone DDS (arguments go to `resbed run`: another --transport,
# --out DIR, ...), then say where the outputs are and how to draw the report.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh programs
out=""
for ((i = 1; i <= $#; ++i)); do
  case "${!i}" in
    --out) next=$((i + 1)); out="${!next:-}" ;;
    --out=*) out="${!i#--out=}" ;;
  esac
done
args=("$@")
if [[ -z "$out" ]]; then
  out=runs/grid_luenberger
  args+=(--out "$out")
fi
status=0
build/bin/resbed run scenarios/grid_luenberger.yaml "${args[@]}" || status=$?
# Exit code 2: rejected before anything started, so there is nothing to show.
if ((status != 2)); then
  echo
  echo "Outputs: $out/ (summary.json, traces/, logs/)"
  echo "Report:  build/bin/resbed report $out"
fi
exit "$status"
