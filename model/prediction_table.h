// Reads the predictions.csv that rotation_model_evaluator writes (method_comparison.h): one row per method
// and pair, with the estimate and its sigma.
#pragma once

#include <string>
#include <vector>

#include "common/rotation_conventions.h"

namespace colmapx {

struct PairPrediction {
  std::string method;
  std::string pair_id;
  bool has_estimate = false;
  QuaternionWxyz cam2_from_cam1 = QuaternionWxyz(1, 0, 0, 0);
  double sigma_deg = 0.0;  // NaN where the method has none
};

// Throws std::runtime_error naming the file and line for a missing column or a malformed value.
std::vector<PairPrediction> ReadPredictionTable(const std::string& path);

}  // namespace colmapx
