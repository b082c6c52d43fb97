#!/usr/bin/env bash
# Training and inference ms/pair of the rotation networks in fp32 and bf16, NCHW and channels-last, with
# ratios against fp32 NCHW measured in the same run (docs/training.md): builds and prints the table.
#   scripts/bench_training_precision.sh [THREADS [BATCH [SPEC ...]]]   (default: 1 20 and four networks)
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja >/dev/null
cmake --build build --target bench_training_precision >/dev/null
OMP_WAIT_POLICY=passive build/tests/bench_training_precision "$@"
