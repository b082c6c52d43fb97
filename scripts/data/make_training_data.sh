#!/usr/bin/env bash
# The rotation network's training, validation and test data from a clean clone, in about 15 minutes on 2
# cores for 1000 scenes (scripts/data/README.md): rendered panoramas of SCENES procedural scenes (two
# viewpoints each), the real panoramas, and their crop pairs by split. Resumable: finished panoramas and
# pair folders are kept, so re-running the same command continues.
#   scripts/data/make_training_data.sh [SCENES]     (default 1000)
# Writes under ${COLMAP_EXTENDED_CACHE:-/var/cache/colmap-extended}/data:
#   rendered/panoramas_SCENES.csv, real/panoramas.csv, and pairs/
#   r${SCENES}_train (6000 pairs per overlap class), r${SCENES}_val (200: the trainer's curves),
#   r${SCENES}_val_ab (1000 of the same scenes: scripts/ab_weights.sh), r${SCENES}_test and _test_T (about 333),
#   real_train (600), real_val (100), real_test (about 333).
set -euo pipefail
cd "$(dirname "$0")/../.."
scenes=${1:-1000}
[[ $scenes =~ ^[1-9][0-9]*$ ]] || { echo "usage: $0 [SCENES]   (a positive number, not '$scenes')" >&2; exit 2; }
X=${COLMAPX_BINARY:-build/plugin/colmap-extended}
[[ -x $X ]] || { echo "$X: not built; run scripts/test.sh fast (or set COLMAPX_BINARY)" >&2; exit 1; }
D=${COLMAP_EXTENDED_CACHE:-/var/cache/colmap-extended}/data
R=$D/rendered; P=$D/pairs
mkdir -p "$P"
start=$SECONDS
log() { echo "[make_training_data $((SECONDS - start)) s] $*"; }

# Debian's python3 (python3-pil downscales the textures), whatever python3 comes first on PATH.
log "rendering $scenes scenes"
# POV-Ray sometimes fails to start its worker threads on a loaded machine ("Timed out waiting for worker
# thread startup"); finished panoramas are kept, so a second and third pass only redo what failed.
for attempt in 1 2 3; do
  if /usr/bin/python3 scripts/data/render_panoramas.py "$R" --scenes "$scenes" --views 2 |
    { grep -v "^\[render_panoramas\] [0-9]*/" || true; }; then
    break
  fi
  [[ $attempt == 3 ]] && { echo "rendering failed three times; see the errors above" >&2; exit 1; }
  log "rendering failed (pass $attempt); rendering what is missing again"
done
cp "$R/panoramas.csv" "$R/panoramas_$scenes.csv"
log "real panoramas"
[[ -f $D/real/panoramas.csv ]] || bash scripts/data/prepare_real_panoramas.sh "$D/real"

pairs() {  # folder, panorama list, split, pairs per class, [more generator options]
  local folder=$1 list=$2 split=$3 count=$4; shift 4
  [[ -f $P/$folder/pairs.csv ]] && { log "$folder: done"; return; }
  log "$folder"
  "$X" panorama_pair_generator --input_path "$list" --output_path "$P/$folder" --split "$split" \
    --num_large "$count" --num_small "$count" --num_none "$count" "$@" | grep -v " pairs$"
}
pairs "r${scenes}_train" "$R/panoramas_$scenes.csv" train 6000
pairs "r${scenes}_val" "$R/panoramas_$scenes.csv" val 200
pairs "r${scenes}_val_ab" "$R/panoramas_$scenes.csv" val 1000 --seed 2
pairs "r${scenes}_test" "$R/panoramas_$scenes.csv" test 333
pairs "r${scenes}_test_T" "$R/panoramas_$scenes.csv" test 333 --translation 1
pairs real_train "$D/real/panoramas.csv" train 600
pairs real_val "$D/real/panoramas.csv" val 100
pairs real_test "$D/real/panoramas.csv" test 333
log "done: $P"
