#!/usr/bin/env bash
# The README's second command (and .ci/run): install, build, run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
cd build
ctest --output-on-failure --timeout 900 "$@"
