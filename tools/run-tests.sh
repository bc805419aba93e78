#!/usr/bin/env bash
# The README's second command (and .ci/run): install, build, run every test,
# then the sanitizer subset: the four programs and the unit tests of
# RESBED_SANITIZER_UNIT_TESTS (cmake/ResbedProcess.cmake and each chapter's
# tests/tests.cmake: resbed_sanitizer_unit_tests) built under
# AddressSanitizer and UndefinedBehaviorSanitizer into build-asan/ (presets
# asan), and their tests, the fuzz corpus and mp_asan_smoke run there
# (docs/failure-modes.md). RESBED_SANITIZERS=0 skips the sanitizer pass.
# Both ctest passes run as many tests at once as there are cores: each test
# has its own network namespace (the test executables' emulator,
# tools/netns-run.sh, and the multi-process cases), scratch directory and
# TMPDIR (tests/test_main.cpp); the few that measure wall-clock pacing are
# RUN_SERIAL (tests/integration/CMakeLists.txt).
# Arguments go to the first ctest (for example -R or -L).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
(cd build && ctest --output-on-failure --timeout 900 -j "$(nproc)" "$@")
if [[ "${RESBED_SANITIZERS:-1}" == 1 ]]; then
  cmake --preset asan
  cmake --build --preset asan -j "$(nproc)"
  ctest --preset asan --timeout 900 -j "$(nproc)"
fi
