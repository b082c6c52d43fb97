#!/usr/bin/env bash
# LibTorch's CPU dropout against the project's (model/fast_dropout.h), forward and backward, with ratios
# measured in the same run (docs/training.md): builds and prints the table.
#   scripts/bench_dropout.sh [THREADS]   (default 1)
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja >/dev/null
cmake --build build --target bench_dropout >/dev/null
OMP_WAIT_POLICY=passive build/tests/bench_dropout "$@"
