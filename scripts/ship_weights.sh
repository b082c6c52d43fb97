#!/usr/bin/env bash
# Makes weights that won their A/B (scripts/ab_weights.sh) the shipped default: one weights file, or the
# uniform average of several of one campaign (rotation_model_averager: the all-class ends of a cycle, oldest
# first), with the sigma calibration fitted on the validation pairs (r1000_val), written over
# model/weights/compact.pt (+ sidecar) through temporaries; then docs/accuracy.md is regenerated. The
# regression scenes read the new default: run the full label (scripts/test.sh full) and put their verdicts
# in plugin/README.md.
# With --overlap_specialist, those weights become model/weights/compact_overlap.pt, named in compact.pt's
# sidecar: the pairs whose shipped estimate turns by at most --max_predicted_angle_deg get the specialist's
# estimate (model/weights_sidecar.h). Its sigma is calibrated on the validation pairs routed to it. Without
# it, a compact_overlap.pt shipped before is removed. Weights whose priors would make the bridger's candidate
# vote decide wrong on simulated bridges of the A/B validation pairs (bridge_vote_calibrator
# --require_safe_default) are not shipped. --mirror_ensemble specialist (or both) ships the overlap
# specialist (or both networks) with the sidecar's mirror_ensemble (model/rotation_estimator.h: each pair
# also estimated on the mirrored crops), calibrated so; default none.
#   scripts/ship_weights.sh [--overlap_specialist SPECIALIST.pt --max_predicted_angle_deg DEG]
#     [--mirror_ensemble none|specialist|both] WEIGHTS.pt [MORE.pt ...]
set -euo pipefail
cd "$(dirname "$0")/.."
usage="usage: $0 [--overlap_specialist SPECIALIST.pt --max_predicted_angle_deg DEG] [--mirror_ensemble none|specialist|both]"`
  `" WEIGHTS.pt [MORE.pt ...]"
specialist="" max_angle="" mirror=none
while [[ $# -gt 0 && $1 == --* ]]; do
  [[ $# -ge 2 ]] || { echo "$usage" >&2; exit 2; }
  case $1 in
    --overlap_specialist) specialist=$2 ;;
    --max_predicted_angle_deg) max_angle=$2 ;;
    --mirror_ensemble) mirror=$2 ;;
    *) echo "$1: unknown option; $usage" >&2; exit 2 ;;
  esac
  shift 2
done
[[ $# -ge 1 ]] || { echo "$usage" >&2; exit 2; }
[[ -z $specialist && -z $max_angle ]] || [[ -n $specialist && -n $max_angle ]] ||
  { echo "--overlap_specialist and --max_predicted_angle_deg go together; $usage" >&2; exit 2; }
[[ $mirror =~ ^(none|specialist|both)$ ]] ||
  { echo "--mirror_ensemble $mirror: must be none, specialist or both" >&2; exit 2; }
[[ $mirror != specialist || -n $specialist ]] ||
  { echo "--mirror_ensemble specialist needs --overlap_specialist" >&2; exit 2; }
if [[ -n $max_angle ]]; then
  /usr/bin/python3 -c "import sys; a = float(sys.argv[1]); sys.exit(0 if 0 < a <= 180 else 1)" "$max_angle" 2>/dev/null ||
    { echo "--max_predicted_angle_deg $max_angle: must be a number in (0, 180]" >&2; exit 2; }
fi
val=${COLMAP_EXTENDED_CACHE:-/var/cache/colmap-extended}/data/pairs/r${ACCURACY_SCENES:-1000}_val/pairs.csv
val_ab=${val%_val/pairs.csv}_val_ab/pairs.csv
bin=build/plugin/colmap-extended
out=build/ship_weights
shipped=model/weights/compact.pt
shipped_specialist=model/weights/compact_overlap.pt
threads=${ACCURACY_THREADS:-2}
for manifest in "$val" "$val_ab"; do
  [[ -f $manifest ]] || { echo "$manifest: missing; run scripts/data/make_training_data.sh" >&2; exit 1; }
done
[[ -x $bin ]] || { echo "$bin: not built; run scripts/test.sh fast" >&2; exit 1; }
for w in "$@" ${specialist:+"$specialist"}; do
  [[ -f $w && -f $w.json ]] || { echo "$w: missing (or its .json sidecar)" >&2; exit 1; }
  ! grep -q '"overlap_specialist"' "$w.json" ||
    { echo "$w.json: names an overlap specialist; give the weights of each network on their own" >&2; exit 1; }
done
rm -rf "$out" && mkdir -p "$out"
candidate=$1
if [[ $# -gt 1 ]]; then
  candidate=$out/average.pt
  OMP_NUM_THREADS=$threads "$bin" rotation_model_averager --input_paths "$(IFS=,; echo "$*")" --output_path "$candidate"
fi
set_sidecar_field() {  # SOURCE.json TARGET.json KEY JSON_VALUE: SOURCE with KEY set, written to TARGET
  /usr/bin/python3 - "$@" <<'PY'
import json, sys
source, target, key, value = sys.argv[1:]
sidecar = json.load(open(source))
sidecar[key] = json.loads(value)
json.dump(sidecar, open(target, "w"), indent=2, ensure_ascii=False)
open(target, "a").write("\n")
PY
}
calibrate() {  # WEIGHTS MANIFEST NAME MIRROR(true|false): $out/NAME.pt (+ .json), with that mirror ensemble, calibrated on MANIFEST
  cp "$1" "$out/${3}_input.pt"
  set_sidecar_field "$1.json" "$out/${3}_input.pt.json" mirror_ensemble "$4"
  OMP_WAIT_POLICY=passive "$bin" rotation_model_evaluator --manifest "$2" --weights "$out/${3}_input.pt" \
    --num_threads "$threads" --calibrate 1 --calibrated_weights_path "$out/$3.pt" --output_path "$out/$3_calibration" \
    >/dev/null
}
calibrate "$candidate" "$val" calibrated "$([[ $mirror == both ]] && echo true || echo false)"
if [[ -n $specialist ]]; then
  # The validation pairs the shipped weights route (their estimate's angle, from the calibration run).
  /usr/bin/python3 - "$val" "$out/calibrated_calibration/predictions.csv" "$max_angle" "$out/routed_val.csv" <<'PY'
import csv, math, os, sys
manifest, predictions, max_angle, target = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
routed = {r["pair_id"] for r in csv.DictReader(open(predictions))
          if r["has_estimate"] == "1" and math.degrees(2 * math.acos(min(1.0, abs(float(r["qw"]))))) <= max_angle}
folder = os.path.dirname(os.path.abspath(manifest))
lines = [l for l in open(manifest) if not l.startswith("#")]
rows = list(csv.DictReader(lines))
with open(target, "w", newline="") as f:
    writer = csv.DictWriter(f, fieldnames=list(rows[0].keys()), lineterminator="\n")
    writer.writeheader()
    for row in rows:
        if row["pair_id"] in routed:
            row["image1"], row["image2"] = (os.path.join(folder, row[k]) for k in ("image1", "image2"))
            writer.writerow(row)
print(f"[ship_weights] {len(routed)} of {len(rows)} validation pairs routed to the overlap specialist")
PY
  calibrate "$specialist" "$out/routed_val.csv" specialist "$([[ $mirror == none ]] && echo false || echo true)"
  routing=$(/usr/bin/python3 -c 'import json, sys
print(json.dumps({"weights": sys.argv[1], "max_predicted_angle_deg": float(sys.argv[2])}))' \
    "$(basename "$shipped_specialist")" "$max_angle")
  set_sidecar_field "$out/calibrated.pt.json" "$out/calibrated.pt.json" overlap_specialist "$routing"
  # Beside the calibrated weights under the name their sidecar gives it, so that the pair runs from $out.
  cp "$out/specialist.pt" "$out/$(basename "$shipped_specialist")"
  cp "$out/specialist.pt.json" "$out/$(basename "$shipped_specialist").json"
fi
# The bridger must be able to trust what ships: simulated bridges of the A/B validation pairs
# (bridge_vote_calibrator) with no decisive vote wrong at its default weight, else nothing is written.
OMP_WAIT_POLICY=passive "$bin" rotation_model_evaluator --manifest "$val_ab" --weights "$out/calibrated.pt" \
  --num_threads "$threads" --output_path "$out/val_ab" >/dev/null
for classes in None Large,Small,None; do
  "$bin" bridge_vote_calibrator --manifest "$val_ab" --predictions "$out/val_ab/predictions.csv" --classes "$classes" \
    --require_safe_default 1 --output_path "$out/votes_${classes//,/_}.md" >/dev/null ||
    { echo "[ship_weights] not shipped: their priors mislead the candidate vote (tables: $out/votes_*.md)" >&2; exit 1; }
done
echo "[ship_weights] candidate vote on simulated bridges of $val_ab: no decisive vote wrong at the bridger's weight"
if [[ -n $specialist ]]; then
  cp "$out/specialist.pt" "$shipped_specialist.tmp" && cp "$out/specialist.pt.json" "$shipped_specialist.json.tmp"
  mv "$shipped_specialist.tmp" "$shipped_specialist" && mv "$shipped_specialist.json.tmp" "$shipped_specialist.json"
fi
cp "$out/calibrated.pt" "$shipped.tmp" && cp "$out/calibrated.pt.json" "$shipped.json.tmp"
mv "$shipped.tmp" "$shipped" && mv "$shipped.json.tmp" "$shipped.json"
[[ -n $specialist ]] || rm -f "$shipped_specialist" "$shipped_specialist.json"
echo "[ship_weights] $shipped (+ .json): $*, mirror ensemble: $mirror, calibrated on $val${specialist:+; overlap specialist"`
  `" $specialist as $shipped_specialist at <= $max_angle deg}"
bash scripts/accuracy_report.sh
