#!/usr/bin/env bash
# Whether a cascade's weights know more about the relative yaw of no-overlap pairs than they output
# (docs/training.md, "What the cascade knows about no-overlap yaw"): pair_feature_dump on the None pairs
# of the training and A/B validation splits, then scripts/none_yaw_probe.py's classifiers on them.
#   scripts/none_yaw_probe.sh [WEIGHTS.pt]   (default model/weights/compact.pt, the network alone without
#   its overlap specialist; one thread; prints a Markdown table)
set -euo pipefail
cd "$(dirname "$0")/.."
weights=${1:-model/weights/compact.pt}
pairs=${COLMAP_EXTENDED_CACHE:-/var/cache/colmap-extended}/data/pairs/r${ACCURACY_SCENES:-1000}
bin=build/tests/pair_feature_dump
out=build/none_yaw_probe
for manifest in "${pairs}_train/pairs.csv" "${pairs}_val_ab/pairs.csv"; do
  [[ -f $manifest ]] || { echo "$manifest: missing; run scripts/data/make_training_data.sh" >&2; exit 1; }
done
[[ -f $weights && -f $weights.json ]] || { echo "$weights: missing (or its .json sidecar)" >&2; exit 1; }
[[ -x $bin ]] || { echo "$bin: not built; run ninja -C build pair_feature_dump" >&2; exit 1; }
mkdir -p "$out"
for split in train val_ab; do
  OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive "$bin" "$weights" "${pairs}_$split/pairs.csv" None "$out/$split.npy"
done
OMP_NUM_THREADS=1 /usr/bin/python3 scripts/none_yaw_probe.py "${pairs}_train/pairs.csv" "$out/train.npy" \
  "${pairs}_val_ab/pairs.csv" "$out/val_ab.npy"
