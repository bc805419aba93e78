#!/usr/bin/env bash
# Installs what is missing and builds resbed into build/ with every core.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake --preset default
cmake --build build -j "$(nproc)"
