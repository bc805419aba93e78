#!/usr/bin/env bash
# Installs what is missing and builds resbed into build/ with every core:
# the targets given (tools/run-flagship.sh: `programs`, the four programs and
# what they link), or everything, the tests included, without arguments.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake --preset default
targets=()
if (($# > 0)); then targets=(--target "$@"); fi
cmake --build build -j "$(nproc)" "${targets[@]}"
