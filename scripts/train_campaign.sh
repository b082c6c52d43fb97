#!/usr/bin/env bash
# The training campaign of the rotation networks, continued from the weights committed in the repository:
# every run is one stage that starts from model/weights/campaign/NETWORK.pt (weights only: Adam re-warms),
# trains STEPS steps of batch 20 and, when it ends, replaces those weights and appends its validation
# curve to docs/training/NETWORK.csv, with the sigma calibration fitted on the validation pairs in
# the sidecar (commit both). A fresh clone continues the campaign with the same
# command once the data exist (scripts/data/make_training_data.sh). Interrupted, the same command resumes
# the stage from its last checkpoint (in the machine's cache); `publish` ends the stage at that
# checkpoint instead, so that what it learned can be committed.
#   scripts/train_campaign.sh NETWORK STEPS [THREADS]   (default 1 thread; runs in the foreground)
#   scripts/train_campaign.sh NETWORK publish
# NETWORK: cascade_bins (compact, yaw/pitch bins), cascade_quaternion (compact, the paper's quaternion
# head), cascade_match (cascade_quaternion that also hands each token where its attention lands, with
# identity-initialized query/key projections: docs/training.md, "A probe without a horizon"),
# cascade_match16 (cascade_match at 16 x 16 tokens: one upsampling stage of the backbone),
# cascade_match_bins (cascade_match with the yaw/pitch bins head), cascade_match_wide (cascade_match with
# twice the width after the backbone: d 192, feed-forward and head widths doubled),
# cascade_match_dcv_backbone (cascade_match whose first stage starts its backbone from DenseCorrVol's
# committed weights, all but the narrower output convolution), densecorrvol (compact). The first stage of a
# network trains on Large + Small pairs only (overlap first, as Cai et al.); later stages on all classes.
# Learning rate 5e-4, 200 warm-up steps, flat for half the stage, then a linear decay to 5 %; appearance and
# swap augmentation; bf16 autocast with channels-last tensors.
# Environment: CAMPAIGN_SCENES (default 1000: the data set the stage trains on), CAMPAIGN_VAL_SCENES (the
# data set whose validation split it is measured and calibrated on; default 1000, so that every stage's
# curve is measured on the same pairs; make_training_data.sh N makes both), CAMPAIGN_CLASSES (the stage's
# overlap classes, e.g. Large,Small or all), CAMPAIGN_NONE_SHARE (None pairs left out until they are this
# share of the training pairs, e.g. 0.15; default: all, a third), CAMPAIGN_NONE_TRAIN_MATCHING (0: the None
# pairs train the cascade only after Decoder-0; default 1), CAMPAIGN_BIN_LABEL_SIGMA (bins heads: Gaussian
# targets of this width in degrees; default 0, one-hot), CAMPAIGN_MIRROR (1: mirror augmentation, both crops
# of a sample mirrored left-right with probability 1/2; default 0), CAMPAIGN_LR (default 5e-4),
# CAMPAIGN_VARIANT (a name: the stage runs in its own folder and is not published when it ends, so that
# variants of one stage can run side by side and the better one on validation be published with
# `CAMPAIGN_VARIANT=NAME train_campaign.sh NETWORK publish`).
set -euo pipefail
cd "$(dirname "$0")/.."
usage() {
  echo "usage: $0 NETWORK STEPS|publish [THREADS] (NETWORK: cascade_bins, cascade_quaternion, cascade_match," \
    "cascade_match16, cascade_match_bins, cascade_match_wide, cascade_match_dcv_backbone, densecorrvol)" >&2
  exit 2
}
[[ $# -ge 2 ]] || usage
network=$1 steps=$2 threads=${3:-1}
case $network in
  cascade_bins) model=(--architecture cascaded_attention --preset compact:head=yaw_pitch_bins,angle_bins=72) ;;
  cascade_quaternion) model=(--architecture cascaded_attention --preset compact) ;;
  cascade_match | cascade_match_dcv_backbone) model=(--architecture cascaded_attention
    --preset compact:match_displacement=true,attention_init=identity) ;;
  cascade_match16) model=(--architecture cascaded_attention
    --preset compact:match_displacement=true,attention_init=identity,upsampling_stages=1) ;;
  cascade_match_bins) model=(--architecture cascaded_attention
    --preset compact:match_displacement=true,attention_init=identity,head=yaw_pitch_bins,angle_bins=72) ;;
  cascade_match_wide) model=(--architecture cascaded_attention
    --preset compact:match_displacement=true,attention_init=identity,model_dim=192,decoder_ffn_dim=384,`
      `encoder_ffn_dim=576,head_hidden_dim=192) ;;
  densecorrvol) model=(--architecture densecorrvol --preset compact) ;;
  *) usage ;;
esac
[[ $steps == publish || $steps =~ ^[1-9][0-9]*$ ]] || usage
[[ $threads =~ ^[1-9][0-9]*$ ]] || usage
X=${COLMAPX_BINARY:-build/plugin/colmap-extended}
C=${COLMAP_EXTENDED_CACHE:-/var/cache/colmap-extended}
P=$C/data/pairs
scenes=${CAMPAIGN_SCENES:-1000}
val_scenes=${CAMPAIGN_VAL_SCENES:-1000}
weights=model/weights/campaign/$network.pt
curve=docs/training/$network.csv
[[ -x $X ]] || { echo "$X: not built; run scripts/test.sh fast" >&2; exit 1; }
[[ $scenes =~ ^[1-9][0-9]*$ && $val_scenes =~ ^[1-9][0-9]*$ ]] ||
  { echo "CAMPAIGN_SCENES '$scenes', CAMPAIGN_VAL_SCENES '$val_scenes': positive numbers" >&2; exit 2; }
for data in "$scenes r${scenes}_train" "$val_scenes r${val_scenes}_val" "$scenes real_train"; do
  f=$P/${data#* }/pairs.csv
  [[ -f $f ]] || { echo "$f: missing; run scripts/data/make_training_data.sh ${data% *}" >&2; exit 1; }
done

# The stage number: one more than the stages the committed weights have seen.
stage=1
if [[ -f $weights.json ]]; then
  stage=$(( $(/usr/bin/python3 -c 'import json,sys; print(len(json.load(open(sys.argv[1]))["training_stages"]))' "$weights.json") + 1 ))
fi
variant=${CAMPAIGN_VARIANT:-}
[[ $variant =~ ^[A-Za-z0-9_.-]*$ ]] || { echo "CAMPAIGN_VARIANT '$variant': letters, digits, _ . - only" >&2; exit 2; }
T=$C/training/campaign/$network/stage$stage${variant:+-$variant}
mkdir -p "$T"

publish() {  # weights file of the stage's end -> the committed weights and curve
  local from=$1
  /usr/bin/python3 scripts/training_curve.py append "$T/out.pt.checkpoints/log.csv" "$curve" --stage "$stage" --batch 20
  cp "$from" "$weights.tmp" && mv "$weights.tmp" "$weights"
  cp "$from.json" "$weights.json.tmp" && mv "$weights.json.tmp" "$weights.json"
  # The sigma calibration of the new weights (rotation_estimator.h), fitted on the validation pairs.
  rm -rf "$T/calibration"
  OMP_WAIT_POLICY=passive "$X" rotation_model_evaluator --manifest "$P/r${val_scenes}_val/pairs.csv" --weights "$weights" \
    --num_threads "$threads" --calibrate 1 --calibrated_weights_path "$T/calibrated.pt" \
    --output_path "$T/calibration" >/dev/null
  mv "$T/calibrated.pt.json" "$weights.json"
  /usr/bin/python3 scripts/training_curve.py plot "$curve" "${curve%.csv}.png"
  echo "[train_campaign] $network stage $stage published: $weights, $curve; commit them"
}

if [[ $steps == publish ]]; then
  if [[ -f $T/out.pt && -f $T/out.pt.json ]]; then  # a variant that ran to its end
    publish "$T/out.pt"
    exit 0
  fi
  [[ -f $T/out.pt.checkpoints/last.pt ]] || { echo "$T: no checkpoint of stage $stage to publish" >&2; exit 1; }
  # The checkpoint's sidecar records this stage as planned; the steps it ran are its "step".
  /usr/bin/python3 - "$T/out.pt.checkpoints/last.pt.json" <<'PY'
import json, sys
path = sys.argv[1]
sidecar = json.load(open(path))
sidecar["training_stages"][-1]["steps_used"] = sidecar["step"]
json.dump(sidecar, open(path, "w"), indent=2)
PY
  publish "$T/out.pt.checkpoints/last.pt"
  exit 0
fi

init=()
[[ -f $weights ]] && init=(--init_weights "$weights")
if [[ $network == cascade_match_dcv_backbone && $stage == 1 ]]; then
  # A copy in the stage's folder, made once, so that a resumed stage reads the backbone it started from.
  if [[ ! -f $T/backbone.pt.json ]]; then
    cp model/weights/campaign/densecorrvol.pt "$T/backbone.pt"
    cp model/weights/campaign/densecorrvol.pt.json "$T/backbone.pt.json.tmp" && mv "$T/backbone.pt.json.tmp" "$T/backbone.pt.json"
  fi
  init=(--init_backbone_weights "$T/backbone.pt")
fi
classes=all
[[ $stage == 1 ]] && classes=Large,Small
classes=${CAMPAIGN_CLASSES:-$classes}
lr=${CAMPAIGN_LR:-5e-4}
none_share=${CAMPAIGN_NONE_SHARE:--1}
none_matching=${CAMPAIGN_NONE_TRAIN_MATCHING:-1}
label_sigma=${CAMPAIGN_BIN_LABEL_SIGMA:-0}
mirror=${CAMPAIGN_MIRROR:-0}
echo "[train_campaign] $network stage $stage${variant:+ ($variant)}: $steps steps on $classes pairs of r${scenes}_train (None share $none_share, None pairs train matching $none_matching, bin label sigma $label_sigma, mirror $mirror), lr $lr (log: $T/train.log)"
OMP_NUM_THREADS=$threads OMP_WAIT_POLICY=passive nice -n 5 "$X" rotation_model_trainer "${model[@]}" "${init[@]}" \
  --train_manifest "$P/r${scenes}_train/pairs.csv,$P/real_train/pairs.csv" \
  --val_manifest "$P/r${val_scenes}_val/pairs.csv" --max_val_pairs 600 \
  --overlap_classes "$classes" --none_share "$none_share" \
  --none_pairs_train_matching "$none_matching" --bin_label_sigma_deg "$label_sigma" \
  --steps "$steps" --learning_rate "$lr" --warmup_steps 200 \
  --decay_start_fraction 0.5 --final_lr_fraction 0.05 --appearance_augmentation 1 --mirror_augmentation "$mirror" \
  --precision bf16 --channels_last 1 --checkpoint_every 250 --validate_every 500 --log_every 50 --seed "$stage" \
  --num_threads "$threads" --output_path "$T/out.pt" >>"$T/train.log" 2>&1
if [[ -n $variant ]]; then
  echo "[train_campaign] $network stage $stage ($variant) ended: $T/out.pt; publish it with CAMPAIGN_VARIANT=$variant $0 $network publish"
  exit 0
fi
publish "$T/out.pt"
