#!/usr/bin/env bash
# The README's first command: install, build, run the flagship scenario end
# to end over Cyclone DDS (pass another --transport to change it).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
exec build/bin/resbed run scenarios/grid_luenberger.yaml --out runs/grid_luenberger "$@"
