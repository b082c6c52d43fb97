#!/usr/bin/env bash
# Rotation network speed on this CPU (train step, full forward, cached-embedding pair head, masked
# encoder form, all-pairs job with and without the embedding cache), then the paper network in LibTorch
# against PyTorch-Python eager (Debian python3-torch) with the same weights and inputs: builds and prints
# the tables.
#   scripts/bench_rotation_network.sh [THREADS [BATCH [PRESET ...]]]     (default: 2 20 compact)
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja >/dev/null
cmake --build build --target bench_rotation_network bench_python_comparison >/dev/null
build/tests/bench_rotation_network "$@"
build/tests/bench_python_comparison scripts/rotation_network_eager.py "${1:-2}" paper 2
