#!/usr/bin/env bash
# Reproduces the first DenseCorrVol baseline (docs/experiments.md; the shipped weights are now the
# training campaign's, scripts/train_campaign.sh) with the data and budget of the first shipped
# cascaded-attention weights: the pairs of the first 240 rendered scenes (scripts/data/README.md, "first
# training set"), Large + Small pairs only, 1000 steps at lr 5e-4, then 1000 steps from 1e-4 decaying
# linearly to half — 40k pair-steps each. Every stage checkpoints and resumes: re-run the same command
# after an interruption. Runs in the foreground; start it with nohup ... & for a background job (progress
# in each stage's log).
#   scripts/train_weights.sh [THREADS]     (default 1 thread)
set -euo pipefail
cd "$(dirname "$0")/.."
threads=${1:-1}
X=${COLMAPX_BINARY:-build/plugin/colmap-extended}
D=${COLMAP_EXTENDED_CACHE:-/var/cache/colmap-extended}/data/pairs
T=${COLMAP_EXTENDED_CACHE:-/var/cache/colmap-extended}/training/densecorrvol
mkdir -p "$T"
common=(--architecture densecorrvol --preset compact --train_manifest "$D/rendered_train_240/pairs.csv"
        --val_manifest "$D/rendered_val_240/pairs.csv" --overlap_classes Large,Small --max_val_pairs 300
        --checkpoint_every 250 --validate_every 250 --log_every 50 --num_threads "$threads")

stage() {  # name, then trainer options; skipped when its weights exist
  local name=$1; shift
  [[ -f $T/$name.pt ]] && { echo "[train_weights] $name: done"; return; }
  echo "[train_weights] $name: training (log: $T/$name.log)"
  OMP_NUM_THREADS=$threads nice -n 5 "$X" rotation_model_trainer "${common[@]}" "$@" --output_path "$T/$name.pt" \
    >>"$T/$name.log" 2>&1
}

stage stage1 --steps 1000
stage stage2 --init_weights "$T/stage1.pt" --steps 1000 --learning_rate 1e-4 --final_lr_fraction 0.5 --seed 2
echo "[train_weights] stages done: $T/stage2.pt (+ .json)"
