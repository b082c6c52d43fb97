// The rotation_model_evaluator command's job: the rotation network and comparison methods on the pairs of
// a manifest, as the seed paper's Table 1 (Markdown and CSV) and every pair's prediction. Comparison
// methods: sift (OpenCV SIFT + RANSAC), densecorrvol (Cai et al.'s network) and identity (a method that
// learned nothing). With `calibrate`, the network's sigma calibration is fitted on these pairs (use
// validation pairs) and recorded in its weights' sidecar.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/rotation_conventions.h"
#include "model/network_input.h"
#include "model/pair_manifest.h"
#include "model/rotation_evaluation.h"

namespace colmapx {

struct MethodComparisonOptions {
  std::string weights;  // the network's; empty: the shipped weights
  bool network = true;  // false: comparison methods only
  // Comma-separated comparison methods: sift, densecorrvol, identity.
  std::string comparison_methods;
  std::string densecorrvol_weights;      // empty: the shipped DenseCorrVol weights
  int max_pairs = 0;                     // evenly spaced over the manifest; 0: all
  double crop_fov_deg = kNetworkFovDeg;  // field of view of the manifest's crops (for SIFT's focal length)
  bool calibrate = false;
  int num_threads = 2;  // LibTorch threads; <= 0: all

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

// The predictions of one method for every pair of a manifest.
struct MethodPredictions {
  std::string name;
  std::vector<EvaluatedPair> evaluated;
  std::vector<QuaternionWxyz> predictions;
  std::vector<double> sigma_deg, disagreement_deg;  // NaN where the method has none
  nlohmann::json sidecar;                           // the network's weights sidecar (null for the others)
};

MethodPredictions PredictWithNetwork(const std::string& weights_path, const std::vector<PairRecord>& pairs);
MethodPredictions PredictWithSift(const std::vector<PairRecord>& pairs, double crop_fov_deg);
MethodPredictions PredictWithDenseCorrVol(const std::string& weights_path, const std::vector<PairRecord>& pairs);
MethodPredictions PredictIdentity(const std::vector<PairRecord>& pairs);

// `max_pairs` pairs evenly spaced over `pairs` (the manifest is sorted by class); all when max_pairs <= 0.
std::vector<PairRecord> EvenlySpacedPairs(const std::vector<PairRecord>& pairs, int max_pairs);

// Writes table.md, table.csv and predictions.csv into `output_path` (created) and returns table.md's text.
// Throws std::invalid_argument for an unknown method, std::runtime_error naming a bad file.
std::string CompareRotationMethods(const std::string& manifest_path, const std::string& output_path,
                                   const MethodComparisonOptions& options);

}  // namespace colmapx
