#!/usr/bin/env bash
# Installs the dependencies (root), configures, builds and runs the tests of one CTest label.
#   scripts/test.sh [full|fast]     (default: full; `fast` runs in about a minute once built)
set -euo pipefail
label=${1:-full}
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -G Ninja
cmake --build build
ctest --test-dir build -L "$label" --output-on-failure -j "$(nproc)"
