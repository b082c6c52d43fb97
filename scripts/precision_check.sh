#!/usr/bin/env bash
# bf16 inference against fp32 on the validation split, for the shipped weights of both networks: each
# class's (and the whole split's) median error and % <= 10 deg with each precision, and how far each pair's bf16 rotation is from
# its fp32 rotation (median, 90 %, max). The evaluator runs the network as the SfM side does (both orders
# averaged), with the settings of every network command (AVX512 kernels where the CPU has them).
#   scripts/precision_check.sh [NUM_THREADS]   (default 1; prints a Markdown table)
set -euo pipefail
cd "$(dirname "$0")/.."
threads=${1:-1}
data=${COLMAP_EXTENDED_CACHE:-/var/cache/colmap-extended}/data/pairs
manifest=$data/r${ACCURACY_SCENES:-1000}_val/pairs.csv
bin=build/plugin/colmap-extended
out=build/precision_check
[[ -f $manifest ]] || { echo "$manifest: missing; run scripts/data/make_training_data.sh" >&2; exit 1; }
[[ -x $bin ]] || { echo "$bin: not built; run scripts/test.sh fast" >&2; exit 1; }
rm -rf "$out"
for weights in model/weights/compact.pt model/weights/densecorrvol_compact.pt; do
  name=$(basename "$weights" .pt)
  for precision in fp32 bf16; do
    start=$(date +%s%N)
    OMP_WAIT_POLICY=passive "$bin" rotation_model_evaluator --manifest "$manifest" --weights "$weights" \
      --precision "$precision" --num_threads "$threads" --output_path "$out/$name/$precision" >/dev/null
    echo $(( ($(date +%s%N) - start) / 1000000 )) >"$out/$name/$precision/milliseconds"
  done
done
/usr/bin/python3 - "$out" <<'PY'
import csv, math, statistics, sys
from pathlib import Path

out = Path(sys.argv[1])

def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))

def angle_between(a, b):  # q and -q are one rotation
    dot = abs(sum(float(a[k]) * float(b[k]) for k in ("qw", "qx", "qy", "qz")))
    return math.degrees(2 * math.acos(min(1.0, dot)))

print("| weights | class | median error fp32 -> bf16 | change | % <= 10 deg fp32 -> bf16 | "
      "bf16 rotation vs fp32: median / 90 % / max | evaluator s fp32 -> bf16 |")
print("|---|---|---|---:|---|---|---|")
for folder in sorted(out.iterdir()):
    tables = {p: {r["overlap"]: r for r in rows(folder / p / "table.csv")} for p in ("fp32", "bf16")}
    predictions = {p: {r["pair_id"]: r for r in rows(folder / p / "predictions.csv")} for p in ("fp32", "bf16")}
    differences = sorted(angle_between(predictions["fp32"][pair], predictions["bf16"][pair])
                         for pair in predictions["fp32"] if predictions["fp32"][pair]["has_estimate"] == "1")
    spread = "%.3f / %.3f / %.2f deg" % (statistics.median(differences),
                                          differences[int(0.9 * (len(differences) - 1))], differences[-1])
    seconds = " -> ".join("%.1f" % (int((folder / p / "milliseconds").read_text()) / 1000) for p in ("fp32", "bf16"))
    for i, overlap in enumerate(("Large", "Small", "None", "all")):
        a, b = tables["fp32"][overlap], tables["bf16"][overlap]
        ma, mb = float(a["median_deg"]), float(b["median_deg"])
        print("| %s | %s | %.3f -> %.3f | %+.3f | %s -> %s | %s | %s |" % (
            folder.name if i == 0 else "", overlap, ma, mb, mb - ma, a["percent_within_10_deg"],
            b["percent_within_10_deg"], spread if i == 0 else "", seconds if i == 0 else ""))
PY
