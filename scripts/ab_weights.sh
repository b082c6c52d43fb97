#!/usr/bin/env bash
# The A/B that decides which weights ship: every weights file estimated (the estimator's form: both orders
# averaged) on the A/B validation pairs (r1000_val_ab: 1000 pairs a class of the validation scenes against
# the 200 of the trainer's r1000_val, whose medians cannot tell two stages of one campaign apart), and each
# one after the first compared with the first: the difference of its Med° and % <= 10° per class, with a
# 90 % interval from resampling the validation scenes (pairs of one scene are not independent). An
# interval that holds 0 is no difference. Then, per weights file, whether the bridger's candidate vote can
# trust its priors: bridge_vote_calibrator's simulated bridges of the same pairs (no-overlap pairs, and
# all classes), the largest weight of no-overlap priors at which no decisive vote is wrong against the
# bridger's --Bridging.no_overlap_prior_weight. Weights below it merge scenes wrong: do not ship them.
#   scripts/ab_weights.sh BASELINE.pt CANDIDATE.pt [MORE.pt ...]   (one thread; prints a Markdown table)
set -euo pipefail
cd "$(dirname "$0")/.."
[[ $# -ge 2 ]] || { echo "usage: $0 BASELINE.pt CANDIDATE.pt [MORE.pt ...]" >&2; exit 2; }
split=${COLMAP_EXTENDED_CACHE:-/var/cache/colmap-extended}/data/pairs/r${ACCURACY_SCENES:-1000}_val_ab
bin=build/plugin/colmap-extended
out=build/ab_weights
[[ -f $split/pairs.csv ]] || { echo "$split/pairs.csv: missing; run scripts/data/make_training_data.sh" >&2; exit 1; }
[[ -x $bin ]] || { echo "$bin: not built; run scripts/test.sh fast" >&2; exit 1; }
for w in "$@"; do
  [[ -f $w && -f $w.json ]] || { echo "$w: missing (or its .json sidecar)" >&2; exit 1; }
done
rm -rf "$out" && mkdir -p "$out"
results=()
for i in $(seq 1 $#); do
  w=${!i}
  OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive "$bin" rotation_model_evaluator --manifest "$split/pairs.csv" \
    --weights "$w" --num_threads 1 --output_path "$out/$i" >/dev/null
  results+=("$w=$out/$i/predictions.csv")
done
/usr/bin/python3 - "$split/pairs.csv" "${results[@]}" <<'PY'
import csv, sys
import numpy as np

CLASSES = ("Large", "Small", "None")
truth_path, runs = sys.argv[1], [arg.split("=", 1) for arg in sys.argv[2:]]
truth = {r["pair_id"]: r for r in csv.DictReader(l for l in open(truth_path) if not l.startswith("#"))}

def errors(path):
    rows = [r for r in csv.DictReader(open(path)) if r["has_estimate"] == "1"]
    if len(rows) != len(truth):
        sys.exit(f"{path}: {len(rows)} estimates for {len(truth)} pairs")
    return {r["pair_id"]: float(r["error_deg"]) for r in rows}

def scene(pair_id):  # panorama s00123_v1 -> scene s00123
    return truth[pair_id]["panorama_id"].rsplit("_v", 1)[0]

measures = {"Med°": np.median, "% ≤ 10°": lambda e: 100 * np.mean(e <= 10)}
per_run = [(name, errors(path)) for name, path in runs]
rng = np.random.default_rng(0)
draws = {}
for overlap in CLASSES:
    ids = [p for p in truth if truth[p]["overlap"] == overlap]
    scenes = sorted({scene(p) for p in ids})
    members = {s: [i for i, p in enumerate(ids) if scene(p) == s] for s in scenes}
    draws[overlap] = [np.concatenate([members[scenes[k]] for k in rng.integers(len(scenes), size=len(scenes))])
                      for _ in range(1000)]

def cell(e):
    return f"{np.median(e):.2f} / {100 * np.mean(e <= 10):.1f} / {100 * np.mean(e <= 30):.1f}"

print(f"Pairs: {truth_path} ({len(truth)}); Med° / % ≤ 10° / % ≤ 30°, and each row against the first "
      "(difference, 90 % interval over resampled scenes)\n")
print("| weights | " + " | ".join(CLASSES) + " | " +
      " | ".join(f"{o} Δ{m}" for o in CLASSES for m in measures) + " |")
print("|---|" + "---|" * (len(CLASSES) * (1 + len(measures))))
base = per_run[0][1]
for index, (name, errs) in enumerate(per_run):
    cells = []
    deltas = []
    for overlap in CLASSES:
        ids = [p for p in truth if truth[p]["overlap"] == overlap]
        mine, theirs = np.array([errs[p] for p in ids]), np.array([base[p] for p in ids])
        cells.append(cell(mine))
        for measure in measures.values():
            if index == 0:
                deltas.append("—")
                continue
            delta = measure(mine) - measure(theirs)
            boot = [measure(mine[d]) - measure(theirs[d]) for d in draws[overlap]]
            low, high = np.percentile(boot, [5, 95])
            deltas.append(f"{delta:+.2f} [{low:+.2f}, {high:+.2f}]")
    print(f"| `{name}` | " + " | ".join(cells) + " | " + " | ".join(deltas) + " |")
PY
echo
echo "Candidate vote on simulated bridges of these pairs (bridge_vote_calibrator; plugin/README.md):"
for i in $(seq 1 $#); do
  for classes in None Large,Small,None; do
    verdict=$("$bin" bridge_vote_calibrator --manifest "$split/pairs.csv" --predictions "$out/$i/predictions.csv" \
      --classes "$classes" --output_path "$out/$i/votes_${classes//,/_}.md" | tail -1)
    echo "- \`${!i}\`, $classes pairs: $verdict"
  done
done
