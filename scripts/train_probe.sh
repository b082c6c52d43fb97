#!/usr/bin/env bash
# A probe of whether a rotation network learns to match: it trains on pairs of level crops (pitch 0, so
# the relative rotation is a yaw) of panoramas of random blobs (scripts/data/make_blob_panoramas.py), which
# have no horizon: one crop says nothing about the pair, and only matching the two lowers the loss
# (docs/training.md, "A probe without a horizon"). Large pairs (yaw < 45 deg), lr 5e-4 flat
# after 100 warm-up steps, batch 20, bf16 + channels-last, one thread; validation on 300 pairs (150 Large,
# 150 Small) of 20 held-out panoramas every 250 steps (the cascade's lines also say how often its
# attention lands on the true match). The data take about a minute and are made on first use.
#   scripts/train_probe.sh NAME STEPS [rotation_model_trainer options, e.g. --architecture densecorrvol]
# Writes ${COLMAP_EXTENDED_CACHE:-/var/cache/colmap-extended}/probe/runs/NAME/ (train.log, out.pt);
# re-running the same command resumes the run.
set -euo pipefail
cd "$(dirname "$0")/.."
[[ $# -ge 2 && $1 =~ ^[A-Za-z0-9_.-]+$ && $2 =~ ^[1-9][0-9]*$ ]] ||
  { echo "usage: $0 NAME STEPS [trainer options]   (NAME: letters, digits, _ . -)" >&2; exit 2; }
name=$1 steps=$2; shift 2
X=${COLMAPX_BINARY:-build/plugin/colmap-extended}
[[ -x $X ]] || { echo "$X: not built; run scripts/test.sh fast (or set COLMAPX_BINARY)" >&2; exit 1; }
D=${COLMAP_EXTENDED_CACHE:-/var/cache/colmap-extended}/probe
B=$D/blobs; P=$D/pairs; R=$D/runs/$name

[[ -f $B/panoramas.csv ]] || /usr/bin/python3 scripts/data/make_blob_panoramas.py "$B" --count 200 --train 180
for split in train val; do
  [[ $split == train ]] && count=3000 || count=200
  [[ -f $P/$split/pairs.csv ]] ||
    "$X" panorama_pair_generator --input_path "$B/panoramas.csv" --output_path "$P/$split" --split "$split" \
      --num_large "$count" --num_small "$count" --num_none 0 --max_pitch_deg 0.01 | grep -v " pairs$"
done
mkdir -p "$R"
# The probe's settings, each unless the command line gives it (an option may be given once only).
defaults=(--preset compact --overlap_classes Large --steps "$steps" --learning_rate 5e-4 --warmup_steps 100
  --precision bf16 --channels_last 1 --checkpoint_every 250 --validate_every 250 --log_every 50 --num_threads 1)
options=()
for ((k = 0; k < ${#defaults[@]}; k += 2)); do
  [[ " $* " == *" ${defaults[k]} "* ]] || options+=("${defaults[k]}" "${defaults[k + 1]}")
done
echo "[train_probe] $name: $steps steps (log: $R/train.log)"
OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive nice -n 5 "$X" rotation_model_trainer "${options[@]}" "$@" \
  --train_manifest "$P/train/pairs.csv" --val_manifest "$P/val/pairs.csv" --output_path "$R/out.pt" \
  >>"$R/train.log" 2>&1
grep "val loss" "$R/train.log" | tail -3
