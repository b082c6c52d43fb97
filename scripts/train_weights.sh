#!/usr/bin/env bash
# Reproduces the shipped weights of session 3 from the data of scripts/data/README.md: the compact
# cascaded-attention network (model/weights/compact.pt, a third stage on all overlap classes on top of the
# session-2 weights) and the DenseCorrVol baseline with the same data and as many steps in total
# (model/weights/densecorrvol_compact.pt, two stages as Cai et al.: Large/Small, then all classes).
# Every stage checkpoints and resumes: re-run the same command after an interruption. Runs in the
# foreground; start it with nohup ... & for a background job (progress in each stage's log).
#   scripts/train_weights.sh [THREADS [densecorrvol|compact|all]]   (default 1 thread, all; the two
#   models can train side by side, one thread each)
set -euo pipefail
cd "$(dirname "$0")/.."
threads=${1:-1}
which=${2:-all}
X=${COLMAPX_BINARY:-build/plugin/colmap-extended}
D=${COLMAP_EXTENDED_CACHE:-/var/cache/colmap-extended}/data/pairs
T=${COLMAP_EXTENDED_CACHE:-/var/cache/colmap-extended}/training/session3
mkdir -p "$T"
train="$D/rendered_train/pairs.csv,$D/real_train/pairs.csv"
val="$D/rendered_val/pairs.csv,$D/real_val/pairs.csv"
common=(--train_manifest "$train" --val_manifest "$val" --max_val_pairs 300 --checkpoint_every 250
        --validate_every 250 --log_every 50 --num_threads "$threads")

stage() {  # name, then trainer options; skipped when its weights exist
  local name=$1; shift
  [[ -f $T/$name.pt ]] && { echo "[train_weights] $name: done"; return; }
  echo "[train_weights] $name: training (log: $T/$name.log)"
  OMP_NUM_THREADS=$threads nice -n 5 "$X" rotation_model_trainer "$@" "${common[@]}" --output_path "$T/$name.pt" \
    >>"$T/$name.log" 2>&1
}

if [[ $which == all || $which == densecorrvol ]]; then
# DenseCorrVol: 2000 steps on overlapping pairs at the paper's lr, then 2000 on all pairs, decaying.
stage densecorrvol_stage1 --architecture densecorrvol --preset compact --overlap_classes Large,Small --steps 2000
stage densecorrvol_stage2 --architecture densecorrvol --preset compact --init_weights "$T/densecorrvol_stage1.pt" \
  --steps 2000 --learning_rate 1e-4 --final_lr_fraction 0.1 --seed 2
fi
if [[ $which == all || $which == compact ]]; then
# Cascaded attention: the session-2 weights (2000 steps on Large/Small; commit d7735ea) + 2000 steps on all pairs.
if [[ ! -f $T/compact_session2.pt.json ]]; then
  git show d7735ea:model/weights/compact.pt >"$T/compact_session2.pt"
  git show d7735ea:model/weights/compact.pt.json >"$T/compact_session2.pt.json"
fi
stage compact_stage3 --architecture cascaded_attention --preset compact --init_weights "$T/compact_session2.pt" \
  --steps 2000 --learning_rate 1e-4 --final_lr_fraction 0.1 --seed 3
fi
echo "[train_weights] $which: stages done in $T"
