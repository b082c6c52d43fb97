#!/usr/bin/env bash
# Makes weights that won their A/B (scripts/ab_weights.sh) the shipped default: one weights file, or the
# uniform average of several of one campaign (rotation_model_averager: the all-class ends of a cycle, oldest
# first), with the sigma calibration fitted on the validation pairs (r1000_val), written over
# model/weights/compact.pt (+ sidecar) through temporaries; then docs/accuracy.md is regenerated. The
# regression scenes read the new default: run the full label (scripts/test.sh full) and put their verdicts
# in plugin/README.md.
#   scripts/ship_weights.sh WEIGHTS.pt [MORE.pt ...]
set -euo pipefail
cd "$(dirname "$0")/.."
[[ $# -ge 1 ]] || { echo "usage: $0 WEIGHTS.pt [MORE.pt ...]" >&2; exit 2; }
val=${COLMAP_EXTENDED_CACHE:-/var/cache/colmap-extended}/data/pairs/r${ACCURACY_SCENES:-1000}_val/pairs.csv
bin=build/plugin/colmap-extended
out=build/ship_weights
shipped=model/weights/compact.pt
threads=${ACCURACY_THREADS:-2}
[[ -f $val ]] || { echo "$val: missing; run scripts/data/make_training_data.sh" >&2; exit 1; }
[[ -x $bin ]] || { echo "$bin: not built; run scripts/test.sh fast" >&2; exit 1; }
for w in "$@"; do
  [[ -f $w && -f $w.json ]] || { echo "$w: missing (or its .json sidecar)" >&2; exit 1; }
done
rm -rf "$out" && mkdir -p "$out"
candidate=$1
if [[ $# -gt 1 ]]; then
  candidate=$out/average.pt
  OMP_NUM_THREADS=$threads "$bin" rotation_model_averager --input_paths "$(IFS=,; echo "$*")" --output_path "$candidate"
fi
OMP_WAIT_POLICY=passive "$bin" rotation_model_evaluator --manifest "$val" --weights "$candidate" --num_threads "$threads" \
  --calibrate 1 --calibrated_weights_path "$out/calibrated.pt" --output_path "$out/calibration" >/dev/null
cp "$out/calibrated.pt" "$shipped.tmp" && cp "$out/calibrated.pt.json" "$shipped.json.tmp"
mv "$shipped.tmp" "$shipped" && mv "$shipped.json.tmp" "$shipped.json"
echo "[ship_weights] $shipped (+ .json): $*, calibrated on $val"
bash scripts/accuracy_report.sh
