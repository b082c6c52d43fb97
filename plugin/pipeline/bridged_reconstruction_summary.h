// What bridged_reconstructor reports: models before and after, images registered, each bridge and how it
// was placed, the time of every stage, and the rotation error against a ground-truth model when given.
#pragma once

#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/reconstruction.h"
#include "plugin/sfm/model_bridging.h"
#include "plugin/sfm/sparse_models.h"

namespace colmapx {

struct StageTiming {
  std::string name;
  double seconds = 0.0;
  int exit_code = 0;
  bool stock = true;  // a stock COLMAP stage (the baseline pipeline ends after mapper)
};

// The index of the model of every image the models register (the first model for an image in two).
std::map<ImageId, int> ModelOfImage(const std::vector<SparseModel>& models);

// Relative-rotation errors (gauge-free) of every image pair against a ground-truth model, split into pairs
// inside one of the bridging's camera groups (a stock model, or images that verified geometry joins) and
// pairs across bridges; and the errors of the rotation priors the view graph kept, with their median sigma
// (whether a refused bridge's priors were wrong, and whether their sigma said so).
nlohmann::json RotationErrorsAgainst(const colmap::Reconstruction& reconstruction, const ViewGraph& graph,
                                     const std::string& ground_truth_path,
                                     const std::unordered_map<ImageId, int>& group_of_image);

nlohmann::json BuildReconstructionSummary(const std::string& image_path, size_t num_images,
                                          const std::vector<SparseModel>& stock_models, const BridgingResult& bridging,
                                          const std::string& bridged_path, const std::vector<StageTiming>& stages);

std::string SummaryMarkdown(const nlohmann::json& summary);

}  // namespace colmapx
