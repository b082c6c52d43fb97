#!/usr/bin/env bash
# The main job on the bundled example: installs the dependencies (root), builds colmap-extended, renders
# the example scene (examples/README.md) and runs bridged_reconstructor on it with the shipped weights:
# stock COLMAP's models, ours, the images registered, the rotation error against the ground truth, and
# where the outputs and pictures are.
#   scripts/run_example.sh [room_turn|tripod] [OUTPUT_DIR]     (default: room_turn, build/example)
set -euo pipefail
cd "$(dirname "$0")/.."
scene_name=${1:-room_turn}
out=$(realpath -m "${2:-build/example}")

bash scripts/install_deps.sh
cmake -S . -B build -G Ninja >/dev/null
cmake --build build --target colmap-extended
bin=build/plugin/colmap-extended
export QT_QPA_PLATFORM=offscreen

scene=$out/$scene_name
python3 scripts/scenes/render_scene.py "$scene_name" "$scene"
params=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["camera_params"])' "$scene/scene.json")
workspace=$out/${scene_name}_workspace
rm -rf "$workspace"
log=$out/${scene_name}_bridged_reconstructor.log
echo "[example] bridged_reconstructor on $scene_name ($(ls "$scene/images" | wc -l) images; log: $log)"
if ! "$bin" bridged_reconstructor --image_path "$scene/images" --workspace_path "$workspace" \
    --camera_model PINHOLE --camera_params "$params" --ground_truth_path "$scene/ground_truth" >"$log" 2>&1; then
  tail -20 "$log"
  exit 1
fi
echo
cat "$workspace/summary.md"
echo
echo "[example] bridged model: $workspace/sparse/bridged   stock models: $workspace/sparse/stock"
echo "[example] pictures: $workspace/view_graph_before.png $workspace/view_graph_after.png"
echo "[example] summary: $workspace/summary.json   ground truth: $scene/ground_truth"
