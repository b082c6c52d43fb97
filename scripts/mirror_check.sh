#!/usr/bin/env bash
# Mirror test-time augmentation, measured on the validation split for the shipped weights of both networks:
# every pair is also estimated with both crops mirrored left-right, that rotation mirrored back
# (camera x flips: q -> (w, x, -y, -z)), and the two averaged. Prints each class's Med / % <= 10 / % <= 30
# as estimated now, mirrored, and averaged, and how far the two estimates lie apart. The mirrored copy of
# the split (crops and ground truth) is written under build/mirror_check; the split itself is only read.
#   scripts/mirror_check.sh [NUM_THREADS]   (default 1; prints a Markdown table)
set -euo pipefail
cd "$(dirname "$0")/.."
threads=${1:-1}
data=${COLMAP_EXTENDED_CACHE:-/var/cache/colmap-extended}/data/pairs
split=$data/r${ACCURACY_SCENES:-1000}_val
bin=build/plugin/colmap-extended
out=build/mirror_check
[[ -f $split/pairs.csv ]] || { echo "$split/pairs.csv: missing; run scripts/data/make_training_data.sh" >&2; exit 1; }
[[ -x $bin ]] || { echo "$bin: not built; run scripts/test.sh fast" >&2; exit 1; }
rm -rf "$out"
/usr/bin/python3 - "$split" "$out/mirrored" <<'PY'
import csv, sys
from pathlib import Path
from PIL import Image, ImageOps

split, mirrored = Path(sys.argv[1]), Path(sys.argv[2])
lines = (split / "pairs.csv").read_text().splitlines()
comments = [line for line in lines if line.startswith("#")]
rows = list(csv.DictReader(line for line in lines if not line.startswith("#")))
for row in rows:
    for key in ("image1", "image2"):
        (mirrored / row[key]).parent.mkdir(parents=True, exist_ok=True)
        ImageOps.mirror(Image.open(split / row[key])).save(mirrored / row[key])
    for key in ("yaw1_deg", "yaw2_deg", "qy", "qz"):
        row[key] = repr(-float(row[key]))
with open(mirrored / "pairs.csv", "w", newline="") as file:
    file.write("".join(line + "\n" for line in comments))
    writer = csv.DictWriter(file, fieldnames=list(rows[0].keys()), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
PY
for weights in model/weights/compact.pt model/weights/densecorrvol_compact.pt; do
  name=$(basename "$weights" .pt)
  for view in original:$split mirrored:$out/mirrored; do
    OMP_WAIT_POLICY=passive "$bin" rotation_model_evaluator --manifest "${view#*:}/pairs.csv" --weights "$weights" \
      --num_threads "$threads" --output_path "$out/$name/${view%%:*}" >/dev/null
  done
done
/usr/bin/python3 - "$split/pairs.csv" "$out" <<'PY'
import csv, math, statistics, sys
from pathlib import Path

truth_path, out = Path(sys.argv[1]), Path(sys.argv[2])
truth = {row["pair_id"]: row for row in csv.DictReader(l for l in open(truth_path) if not l.startswith("#"))}

def quaternion(row):
    return [float(row[key]) for key in ("qw", "qx", "qy", "qz")]

def angle_deg(a, b):  # q and -q are one rotation
    cosine = abs(sum(x * y for x, y in zip(a, b))) / math.sqrt(sum(x * x for x in a) * sum(y * y for y in b))
    return math.degrees(2 * math.acos(min(1.0, cosine)))

def summary(errors):
    within = lambda limit: 100 * sum(e <= limit for e in errors) / len(errors)
    return f"{statistics.median(errors):.2f} / {within(10):.1f} / {within(30):.1f}"

print("| weights | overlap | as estimated | mirrored | averaged | Med° between the two |")
print("|---|---|---|---|---|---:|")
for name in ("compact", "densecorrvol_compact"):
    load = lambda view: {r["pair_id"]: r for r in csv.DictReader(open(out / name / view / "predictions.csv"))}
    original, mirrored = load("original"), load("mirrored")
    by_class = {}
    for pair_id, row in original.items():
        a = quaternion(row)
        w, x, y, z = quaternion(mirrored[pair_id])
        b = [w, x, -y, -z]
        if sum(p * q for p, q in zip(a, b)) < 0:
            b = [-v for v in b]
        averaged = [p + q for p, q in zip(a, b)]
        t = quaternion(truth[pair_id])
        by_class.setdefault(truth[pair_id]["overlap"], []).append(
            (angle_deg(a, t), angle_deg(b, t), angle_deg(averaged, t), angle_deg(a, b)))
    for overlap in ("Large", "Small", "None"):
        rows = by_class[overlap]
        columns = [summary([r[k] for r in rows]) for k in range(3)]
        print(f"| {name} | {overlap} | {' | '.join(columns)} | {statistics.median(r[3] for r in rows):.2f} |")
PY
