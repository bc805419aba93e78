#!/usr/bin/env bash
# The README's second command (and .ci/run): install, build, run every test.
# RESBED_ASAN=1 also builds the sanitizer preset (ASan+UBSan, build-asan/)
# and runs its test preset: the unit tests, the fuzz corpus and
# mp_asan_smoke (CMakePresets.json, docs/failure-modes.md).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
(cd build && ctest --output-on-failure --timeout 900 "$@")
if [[ "${RESBED_ASAN:-0}" == 1 ]]; then
  cmake --preset asan
  cmake --build build-asan -j "$(nproc)"
  ctest --preset asan --timeout 900
fi
