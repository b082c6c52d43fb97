#!/usr/bin/env bash
# The plugin's stages on a synthetic workspace against the stock mapper on the same database, in one run:
# builds and prints the table (wall time, peak memory, share of the mapper's time per stage).
#   scripts/bench_workspace_stages.sh [NUM_IMAGES [NUM_WALKS]]     (default: 1000 5)
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja >/dev/null
cmake --build build --target bench_workspace_stages >/dev/null
build/tests/bench_workspace_stages "$@"
