// Bridging method 2: a model placed through a few matches with the already placed part (too few or too
// weak for the mapper to join them). The rotation is known from the averaging, so the direction between
// a candidate image and an anchor image needs only two correspondences (known_rotation_translation.h).
// Its length comes from the anchor model's 3-D points seen by the matched features, and the model's scale
// from its own points seen by them ("shared points"); where one side has no such points, the model's scale
// falls back to the ratio of median scene depths (as the co-located bridge).
#pragma once

#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "base/database.h"
#include "plugin/sfm/sparse_models.h"
#include "priors/known_rotation_translation.h"

namespace colmapx {

// A model in the bridged frame: x_bridged = scale * rotation * x_model + offset.
struct PlacedModelFrame {
  const SparseModel* model = nullptr;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double scale = 1.0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
};

struct WeakMatchOptions {
  int min_matches = 8;       // raw feature matches of an image pair to try it
  int max_pairs_tried = 10;  // the pairs with most matches
  KnownRotationTranslationOptions translation;

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

struct WeakMatchBridge {
  bool found = false;
  ImageId candidate_image = 0, anchor_image = 0;
  int num_matches = 0, num_inliers = 0;
  int num_anchor_points = 0, num_candidate_points = 0;  // inliers whose feature has a 3-D point
  PlacedModelFrame frame;                               // where the candidate model goes
  double confidence = 0.0;
};

// The number of raw matches of every image pair in the database's matches table, by pair id (the rows column
// alone: no match is read). Throws std::runtime_error naming the database.
using MatchCounts = std::unordered_map<colmap::image_pair_t, int>;
MatchCounts ReadMatchCounts(const std::string& database_path);

// Tries every image pair (candidate model image, placed model image) with enough raw matches in the
// database (`match_counts`: which pairs to read, without a query per pair) and returns the one with most
// inliers whose baseline length could be measured.
// `candidate_rotation` is the candidate model's rotation into the bridged frame, `fallback_scale` its scale when
// its own points cannot fix it.
WeakMatchBridge FindWeakMatchBridge(const colmap::Database& database, const MatchCounts& match_counts,
                                    const SparseModel& candidate, const Eigen::Matrix3d& candidate_rotation,
                                    double fallback_scale,
                                    const std::vector<PlacedModelFrame>& placed, const WeakMatchOptions& options);

}  // namespace colmapx
