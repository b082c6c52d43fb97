#!/usr/bin/env bash
# The main job on the bundled example: installs the dependencies (root), builds colmap-extended, renders
# the room_turn scene (examples/README.md) and reconstructs it with stock COLMAP commands through
# colmap-extended, then explains the result with view_graph_analyzer.
#   scripts/run_example.sh [OUTPUT_DIR]     (default: build/example)
set -euo pipefail
cd "$(dirname "$0")/.."
out=$(realpath -m "${1:-build/example}")

bash scripts/install_deps.sh
cmake -S . -B build -G Ninja >/dev/null
cmake --build build --target colmap-extended
bin=build/plugin/colmap-extended
export QT_QPA_PLATFORM=offscreen

scene=$out/room_turn
python3 scripts/scenes/render_scene.py room_turn "$scene"
params=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["camera_params"])' "$scene/scene.json")
workspace=$out/workspace
rm -rf "$workspace" && mkdir -p "$workspace/sparse"
log=$workspace/colmap.log
echo "[example] feature extraction, exhaustive matching and mapping (log: $log)"
"$bin" feature_extractor --database_path "$workspace/database.db" --image_path "$scene/images" \
  --ImageReader.single_camera 1 --ImageReader.camera_model PINHOLE --ImageReader.camera_params "$params" \
  --SiftExtraction.use_gpu 0 >"$log" 2>&1
"$bin" exhaustive_matcher --database_path "$workspace/database.db" --SiftMatching.use_gpu 0 >>"$log" 2>&1
"$bin" mapper --database_path "$workspace/database.db" --image_path "$scene/images" \
  --output_path "$workspace/sparse" >>"$log" 2>&1

"$bin" view_graph_analyzer --database_path "$workspace/database.db" --input_path "$workspace/sparse" \
  --output_path "$workspace/view_graph.json"
models=$(find "$workspace/sparse" -mindepth 1 -maxdepth 1 -type d | wc -l)
echo
echo "[example] stock COLMAP mapping of room_turn ($(ls "$scene/images" | wc -l) images): $models model(s)"
echo "[example] models: $workspace/sparse   report: $workspace/view_graph.json   ground truth: $scene/ground_truth"
