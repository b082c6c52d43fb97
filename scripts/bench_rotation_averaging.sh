#!/usr/bin/env bash
# Rotation averaging benchmark (ours vs chordal L2 in the same run): builds and prints the table.
#   scripts/bench_rotation_averaging.sh [NUM_CAMERAS ...]     (default: 1000 10000)
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja >/dev/null
cmake --build build --target bench_rotation_averaging >/dev/null
build/tests/bench_rotation_averaging "$@"
