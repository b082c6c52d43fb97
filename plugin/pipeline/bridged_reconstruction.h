// bridged_reconstructor: an image folder -> one model. COLMAP's stock stages (feature extraction,
// exhaustive matching, incremental mapping) into WORKSPACE/database.db and WORKSPACE/sparse/stock, then
// ours: rotation priors from the network for the pairs the stock models leave apart
// (rotation_prior_estimation.h), rotation averaging, bridging, triangulation and the prior-aware bundle
// adjustment (bridged_model_refinement.h) into WORKSPACE/sparse/bridged. Writes WORKSPACE/summary.json and
// summary.md (bridged_reconstruction_summary.h; the first line says whether everything was bridged, and
// why not), view_graph_before.png / view_graph_after.png and cameras_top_down.png (every camera seen from
// above: stock models, the bridged model, the ground truth when given).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "plugin/sfm/model_bridging.h"
#include "plugin/sfm/prior_pair_selection.h"
#include "plugin/sfm/rotation_prior_estimation.h"
#include "util/option_manager.h"

namespace colmapx {

struct BridgedReconstructionOptions {
  // Shorthands, as automatic_reconstructor has them: when set they replace ImageReader.camera_model,
  // ImageReader.camera_params and the stock stages' num_threads.
  std::string camera_model;
  std::string camera_params;
  int num_threads = 0;            // 0: each stage's own; -1: all
  std::string ground_truth_path;  // a sparse model to report rotation errors against; empty: none
  PriorPairSelectionOptions pair_selection;
  RotationPriorEstimationOptions prior_estimation;
  ModelBridgingOptions bridging;

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

struct BridgedReconstruction {
  nlohmann::json summary;
  std::string summary_markdown;
  std::vector<std::string> outputs;  // the bridged model, summary.md and the pictures
};

// `stock_options`: COLMAP's ImageReader, SiftExtraction, SiftMatching, ExhaustiveMatching, Mapper and
// BundleAdjustment sections. The workspace must not hold a database yet. Throws std::runtime_error naming
// the stage or file that failed.
BridgedReconstruction RunBridgedReconstruction(const std::string& image_path, const std::string& workspace_path,
                                               const colmap::OptionManager& stock_options,
                                               const BridgedReconstructionOptions& options);

}  // namespace colmapx
