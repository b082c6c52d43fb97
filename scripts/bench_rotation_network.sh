#!/usr/bin/env bash
# Rotation network speed on this CPU (train step, full forward, cached-embedding pair head, masked
# encoder form): builds and prints the table.
#   scripts/bench_rotation_network.sh [THREADS [BATCH [PRESET ...]]]     (default: 2 20 compact)
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja >/dev/null
cmake --build build --target bench_rotation_network >/dev/null
build/tests/bench_rotation_network "$@"
