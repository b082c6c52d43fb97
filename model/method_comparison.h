// The rotation_model_evaluator command's job: the rotation network and comparison methods on the pairs of
// a manifest, as the seed paper's Table 1 (Markdown and CSV) and every pair's prediction. Comparison
// methods: sift (OpenCV SIFT + RANSAC), densecorrvol (Cai et al.'s network) and identity (a method that
// learned nothing). With `calibrate`, the network's sigma calibration is fitted on these pairs (use
// validation pairs) and written with a copy of the weights to `calibrated_weights_path`, once everything
// else has succeeded; the input weights are never changed.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/rotation_conventions.h"
#include "model/mixed_precision.h"
#include "model/network_input.h"
#include "model/pair_manifest.h"
#include "model/rotation_evaluation.h"

namespace colmapx {

inline constexpr const char* kComparisonMethodNames =
    "sift, densecorrvol, identity, true_pitch_zero_yaw, true_pitch_random_yaw, true_pitch_yaw_180";

struct MethodComparisonOptions {
  std::string weights;  // the network's; empty: the shipped weights
  bool network = true;  // false: comparison methods only
  // Comma-separated comparison methods: sift, densecorrvol, identity, and the reference rows
  // true_pitch_zero_yaw, true_pitch_random_yaw, true_pitch_yaw_180 (PredictReference).
  std::string comparison_methods;
  std::string densecorrvol_weights;      // empty: the shipped DenseCorrVol weights
  int max_pairs = 0;                     // evenly spaced over the manifest; 0: all
  double crop_fov_deg = kNetworkFovDeg;  // field of view of the manifest's crops (for SIFT's focal length)
  bool calibrate = false;
  std::string calibrated_weights_path;  // required with calibrate; must not be the input weights
  int num_threads = 2;                  // LibTorch threads; <= 0: all
  std::string precision = "fp32";       // the network's inference: fp32, or bf16 (mixed_precision.h)
  // > 0: a second network row, its estimates moved onto the crops' Manhattan frames within this many sigmas
  // (RotationEstimator::EnableManhattanSnap).
  double manhattan_snap_max_sigmas = 0.0;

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
  bool sigma_calibrated = false;                    // the network's sigma: calibrated, as its estimator applies it
  bool mirror_ensemble = false;                     // the network's estimator also estimates the mirrored crops
};

// The network's estimates; with manhattan_snap_max_sigmas > 0 also the same estimates moved onto the
// crops' Manhattan frames (RotationEstimator::EnableManhattanSnap), from one pass: {network, network +
// Manhattan snap}.
std::vector<MethodPredictions> PredictWithNetwork(const std::string& weights_path, const std::vector<PairRecord>& pairs,
                                                  Precision precision = Precision::kFloat32,
                                                  double manhattan_snap_max_sigmas = 0.0);
MethodPredictions PredictWithSift(const std::vector<PairRecord>& pairs, double crop_fov_deg);
MethodPredictions PredictWithDenseCorrVol(const std::string& weights_path, const std::vector<PairRecord>& pairs);
MethodPredictions PredictIdentity(const std::vector<PairRecord>& pairs);
// Reference rows from the manifest's own crop views (what a network that learned only part of the task
// would score): each crop's true pitch with a relative yaw of 0 ("true_pitch_zero_yaw", a network that
// learned the horizons and no yaw), of 180 deg ("true_pitch_yaw_180"), or uniformly random
// ("true_pitch_random_yaw", seeded).
bool IsReferenceMethod(const std::string& name);
// A name --baselines takes (kComparisonMethodNames).
bool IsComparisonMethod(const std::string& name);
MethodPredictions PredictReference(const std::string& name, const std::vector<PairRecord>& pairs, uint64_t seed = 1);

// `max_pairs` pairs evenly spaced over `pairs` (the manifest is sorted by class); all when max_pairs <= 0.
std::vector<PairRecord> EvenlySpacedPairs(const std::vector<PairRecord>& pairs, int max_pairs);

// The fewest pairs a sigma calibration is fitted on.
constexpr size_t kMinCalibrationPairs = 100;

// Writes table.md, table.csv and predictions.csv into `output_path` (created) and returns table.md's text.
// Throws std::invalid_argument for an unknown method, std::runtime_error naming a bad file.
std::string CompareRotationMethods(const std::string& manifest_path, const std::string& output_path,
                                   const MethodComparisonOptions& options);

}  // namespace colmapx
