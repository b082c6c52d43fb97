#!/usr/bin/env bash
# Training pairs against validation pairs for weights files (default: both shipped networks): 200 pairs a
# class drawn (seeded) from the rendered training split, estimated as the validation split is, so that the
# gap between the two rows says whether a network underfits (train ~ val) or overfits (train << val).
#   scripts/fit_check.sh [WEIGHTS.pt ...]   (one thread; prints a Markdown table)
set -euo pipefail
cd "$(dirname "$0")/.."
data=${COLMAP_EXTENDED_CACHE:-/var/cache/colmap-extended}/data/pairs
scenes=${ACCURACY_SCENES:-1000}
bin=build/plugin/colmap-extended
out=build/fit_check
weights=("$@")
[[ ${#weights[@]} -gt 0 ]] || weights=(model/weights/compact.pt model/weights/densecorrvol_compact.pt)
for f in "$data/r${scenes}_train/pairs.csv" "$data/r${scenes}_val/pairs.csv"; do
  [[ -f $f ]] || { echo "$f: missing; run scripts/data/make_training_data.sh" >&2; exit 1; }
done
[[ -x $bin ]] || { echo "$bin: not built; run scripts/test.sh fast" >&2; exit 1; }
rm -rf "$out" && mkdir -p "$out"
/usr/bin/python3 - "$data/r${scenes}_train" "$out/train_sample.csv" <<'PY'
import csv, random, sys
from pathlib import Path

split, sample = Path(sys.argv[1]), Path(sys.argv[2])
lines = (split / "pairs.csv").read_text().splitlines()
rows = list(csv.DictReader(line for line in lines if not line.startswith("#")))
chosen = []
for overlap in ("Large", "Small", "None"):
    chosen += random.Random(0).sample([r for r in rows if r["overlap"] == overlap], 200)
for row in chosen:  # the sample lives elsewhere: its crops by absolute path
    row["image1"], row["image2"] = str(split / row["image1"]), str(split / row["image2"])
with open(sample, "w", newline="") as file:
    writer = csv.DictWriter(file, fieldnames=list(rows[0].keys()), lineterminator="\n")
    writer.writeheader()
    writer.writerows(chosen)
PY
echo "| weights | pairs | Large Med° / % ≤ 10° | Small | None (/ % ≤ 30°) |"
echo "|---|---|---|---|---|"
for w in "${weights[@]}"; do
  for split in train:$out/train_sample.csv val:$data/r${scenes}_val/pairs.csv; do
    result=$out/$(basename "$w" .pt)_${split%%:*}
    OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive "$bin" rotation_model_evaluator --manifest "${split#*:}" --weights "$w" \
      --num_threads 1 --output_path "$result" >/dev/null
    /usr/bin/python3 - "$result/table.csv" "$w" "${split%%:*}" <<'PY'
import csv, sys
rows = {r["overlap"]: r for r in csv.DictReader(open(sys.argv[1]))}
cell = lambda o: f'{float(rows[o]["median_deg"]):.2f} / {float(rows[o]["percent_within_10_deg"]):.1f}'
none = f'{cell("None")} / {float(rows["None"]["percent_within_30_deg"]):.1f}'
print(f"| `{sys.argv[2]}` | {sys.argv[3]} | {cell('Large')} | {cell('Small')} | {none} |")
PY
  done
done
