#!/usr/bin/env bash
# The regression scenes' bridging decisions with other weights, in about a minute instead of a full test
# run: before weights ship (docs/training.md, "Shipping"). Reads the workspaces a full run leaves
# (SCRATCH/bridged_reconstructor_*: the database with features and matches, the stock models, the
# summary naming the images), copies each database to build/scene_check, replaces its network priors by
# those of WEIGHTS (rotation_prior_estimator), reruns model_bridger with its defaults, and prints per part:
# the decision, the best two Manhattan candidates' probabilities, the new priors' error against the
# ground truth, for a bridged scene the largest relative-rotation error of the bridged model, and the same
# with --Bridging.min_candidate_probability 0: whether the best candidates are right (a wrong one near the
# rule is a near miss).
# The workspaces are only read.
#   scripts/scene_check.sh WEIGHTS.pt [SCRATCH]   (SCRATCH: build/test_scratch)
set -euo pipefail
cd "$(dirname "$0")/.."
[[ $# -ge 1 && $# -le 2 ]] || { echo "usage: $0 WEIGHTS.pt [SCRATCH]" >&2; exit 2; }
weights=$1 scratch=${2:-build/test_scratch}
bin=build/plugin/colmap-extended
out=build/scene_check
[[ -f $weights && -f $weights.json ]] || { echo "$weights: missing (or its .json sidecar)" >&2; exit 1; }
[[ -x $bin ]] || { echo "$bin: not built; run scripts/test.sh fast" >&2; exit 1; }
command -v colmap >/dev/null || { echo "colmap: the Debian binary is needed to read the bridged models" >&2; exit 1; }
scenes=()
for ws in "$scratch"/bridged_reconstructor_*; do
  [[ -f $ws/summary.json && -f $ws/database.db && -d $ws/sparse/stock ]] && scenes+=("$ws")
done
[[ ${#scenes[@]} -gt 0 ]] ||
  { echo "$scratch: no bridged_reconstructor workspaces; run the full label once (scripts/test.sh full)" >&2; exit 1; }
rm -rf "$out" && mkdir -p "$out"
echo "Weights: $weights; workspaces: $scratch"
echo
echo "| scene | stock model | decision | best p | runner-up p | priors vs truth: pairs, median / max° | bridged model: max relative error° | best candidates merged at any p: max error° |"
echo "|---|---|---|---:|---:|---|---:|---:|"
for ws in "${scenes[@]}"; do
  scene=${ws##*/bridged_reconstructor_} work=$out/$scene
  mkdir -p "$work"
  images=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["image_path"])' "$ws/summary.json")
  sqlite3 "$ws/database.db" ".backup $work/database.db"
  sqlite3 "$work/database.db" "DELETE FROM rotation_priors WHERE source LIKE 'rotation_network:%'"
  OMP_NUM_THREADS=${OMP_NUM_THREADS:-1} "$bin" rotation_prior_estimator --database_path "$work/database.db" \
    --image_path "$images" --input_path "$ws/sparse/stock" --weights "$weights" >"$work/estimator.log" 2>&1 ||
    { echo "$scene: rotation_prior_estimator failed; see $work/estimator.log" >&2; exit 1; }
  "$bin" model_bridger --database_path "$work/database.db" --image_path "$images" --input_path "$ws/sparse/stock" \
    --output_path "$work/bridged" >"$work/bridger.log" 2>&1 ||
    { echo "$scene: model_bridger failed; see $work/bridger.log" >&2; exit 1; }
  # The same with any candidate probability accepted: is the best candidate right or wrong?
  "$bin" model_bridger --database_path "$work/database.db" --image_path "$images" --input_path "$ws/sparse/stock" \
    --output_path "$work/forced" --Bridging.min_candidate_probability 0 >"$work/forced.log" 2>&1 ||
    { echo "$scene: model_bridger failed; see $work/forced.log" >&2; exit 1; }
  for model in bridged forced; do
    mkdir -p "$work/${model}_txt"
    colmap model_converter --input_path "$work/$model" --output_path "$work/${model}_txt" --output_type TXT >/dev/null 2>&1
  done
  /usr/bin/python3 - "$scene" "$work" "$(dirname "$images")/ground_truth/images.txt" <<'PY'
import itertools, json, os, sqlite3, sys
import numpy as np

scene, work, truth_path = sys.argv[1:4]

def rotation(w, x, y, z):
    q = np.array([w, x, y, z]) / np.linalg.norm([w, x, y, z])
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])

def angle_deg(R):
    return np.degrees(np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1)))

def read_images_txt(path):  # name -> world-to-camera rotation
    lines = [l for l in open(path) if not l.startswith("#")]  # an image line, then its (maybe empty) points line
    return {p[9]: rotation(*map(float, p[1:5])) for p in (l.split() for l in lines[::2]) if len(p) >= 10}

truth = read_images_txt(truth_path)
db = sqlite3.connect(os.path.join(work, "database.db"))
names = dict(db.execute("SELECT image_id, name FROM images"))
errors = [angle_deg(rotation(w, x, y, z).T @ truth[names[i2]] @ truth[names[i1]].T)
          for i1, i2, w, x, y, z in db.execute(
              "SELECT image_id1, image_id2, qw, qx, qy, qz FROM rotation_priors WHERE source LIKE 'rotation_network:%'")]
priors = f"{len(errors)}, {np.median(errors):.1f} / {max(errors):.1f}" if errors else "0"
def largest_error(model):  # of any relative rotation in the bridged model, when it bridged anything
    decisions = json.load(open(os.path.join(work, model, "bridges.json"))).get("decisions", [])
    path = os.path.join(work, model + "_txt", "images.txt")
    if not any(d.get("decision") == "bridged" for d in decisions) or not os.path.exists(path):
        return decisions, "—"
    estimate = read_images_txt(path)
    common = sorted(set(estimate) & set(truth))
    worst = max(angle_deg((estimate[b] @ estimate[a].T).T @ truth[b] @ truth[a].T)
                for a, b in itertools.combinations(common, 2))
    return decisions, f"{worst:.2f} ({len(common)} images)"

decisions, bridged_error = largest_error("bridged")
forced_error = largest_error("forced")[1]
for decision in decisions:
    if decision.get("decision") == "reference":
        continue
    p = sorted((c["probability"] for c in decision.get("manhattan", {}).get("candidates", [])), reverse=True)
    best, runner_up = (f"{p[0]:.4f}" if p else "—"), (f"{p[1]:.4f}" if len(p) > 1 else "—")
    print(f"| {scene} | {os.path.basename(decision.get('what', ''))} | {decision.get('decision')} | {best} | {runner_up} | {priors} | {bridged_error} | {forced_error} |")
PY
done
