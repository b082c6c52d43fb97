#include "plugin/sfm/weak_match_bridging.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/option_checks.h"
#include "common/statistics.h"
#include "plugin/sfm/colmap_database.h"

namespace colmapx {
namespace {

constexpr double kPointsBothSidesConfidence = 0.8;
constexpr double kPointsOneSideConfidence = 0.6;

struct CandidatePair {
  ImageId candidate = 0;
  const PlacedModelFrame* anchor_frame = nullptr;
  ImageId anchor = 0;
  colmap::FeatureMatches matches;  // point2D_idx1: candidate image, point2D_idx2: anchor image
};

Eigen::Vector3d Ray(const colmap::Camera& camera, const Eigen::Vector2d& pixel) {
  return camera.ImageToWorld(pixel).homogeneous();
}

// The candidate and anchor images' rotations in the bridged frame.
Eigen::Matrix3d BridgedRotation(const colmap::Image& image, const Eigen::Matrix3d& model_rotation) {
  return image.RotationMatrix() * model_rotation.transpose();
}

Eigen::Vector3d BridgedCenter(const colmap::Image& image, const PlacedModelFrame& frame) {
  return frame.scale * frame.rotation * image.ProjectionCenter() + frame.offset;
}

WeakMatchBridge TryPair(const CandidatePair& pair, const SparseModel& candidate,
                        const Eigen::Matrix3d& candidate_rotation, double fallback_scale,
                        const WeakMatchOptions& options) {
  WeakMatchBridge bridge;
  const colmap::Reconstruction& model_i = candidate.reconstruction;
  const colmap::Reconstruction& model_j = pair.anchor_frame->model->reconstruction;
  const colmap::Image& image_i = model_i.Image(pair.candidate);
  const colmap::Image& image_j = model_j.Image(pair.anchor);
  const colmap::Camera& camera_i = model_i.Camera(image_i.CameraId());
  const colmap::Camera& camera_j = model_j.Camera(image_j.CameraId());
  std::vector<RayPair> rays;
  for (const colmap::FeatureMatch& match : pair.matches) {
    if (match.point2D_idx1 >= image_i.NumPoints2D() || match.point2D_idx2 >= image_j.NumPoints2D()) continue;
    rays.push_back({Ray(camera_i, image_i.Point2D(match.point2D_idx1).XY()),
                    Ray(camera_j, image_j.Point2D(match.point2D_idx2).XY())});
  }
  const Eigen::Matrix3d R_i = BridgedRotation(image_i, candidate_rotation),
                        R_j = BridgedRotation(image_j, pair.anchor_frame->rotation);
  const KnownRotationTranslation translation = EstimateKnownRotationTranslation(R_i, R_j, rays, options.translation);
  if (!translation.found) return bridge;
  const Eigen::Vector3d center_j = BridgedCenter(image_j, *pair.anchor_frame);
  // Baseline length: true depths of the anchor model's points in camera j over the unit-baseline depths.
  std::vector<double> lengths, scales;
  for (size_t k = 0; k < translation.inliers.size(); ++k) {
    const colmap::FeatureMatch& match = pair.matches[translation.inliers[k]];
    const colmap::Point2D& point_j = image_j.Point2D(match.point2D_idx2);
    if (point_j.HasPoint3D()) {
      const Eigen::Vector3d world =
          pair.anchor_frame->scale * pair.anchor_frame->rotation * model_j.Point3D(point_j.Point3DId()).XYZ() +
          pair.anchor_frame->offset;
      lengths.push_back((R_j * (world - center_j)).z() / translation.depth_j[k]);
    }
  }
  bridge.num_anchor_points = static_cast<int>(lengths.size());
  const double length = lengths.empty() ? std::nan("") : Median(lengths);
  // Model scale: the candidate's own points seen by the inliers, depth in the bridged frame over model depth.
  for (size_t k = 0; k < translation.inliers.size(); ++k) {
    const colmap::FeatureMatch& match = pair.matches[translation.inliers[k]];
    const colmap::Point2D& point_i = image_i.Point2D(match.point2D_idx1);
    if (!point_i.HasPoint3D()) continue;
    const double model_depth =
        (image_i.RotationMatrix() * model_i.Point3D(point_i.Point3DId()).XYZ() + image_i.Tvec()).z();
    if (model_depth > 0) scales.push_back(translation.depth_i[k] / model_depth);  // times the length, below
  }
  bridge.num_candidate_points = static_cast<int>(scales.size());
  double scale = fallback_scale, baseline_length = length;
  if (std::isfinite(length) && !scales.empty()) {
    scale = length * Median(scales);
  } else if (!scales.empty() && std::isfinite(fallback_scale)) {
    baseline_length = fallback_scale / Median(scales);  // the fallback scale fixes the length instead
  }
  if (!std::isfinite(baseline_length) || !std::isfinite(scale) || baseline_length <= 0 || scale <= 0) return bridge;
  const Eigen::Vector3d center_i = center_j + baseline_length * R_j.transpose() * translation.translation_j;
  bridge.found = true;
  bridge.candidate_image = pair.candidate;
  bridge.anchor_image = pair.anchor;
  bridge.num_matches = static_cast<int>(pair.matches.size());
  bridge.num_inliers = static_cast<int>(translation.inliers.size());
  bridge.frame = {&candidate, candidate_rotation, scale,
                  center_i - scale * candidate_rotation * image_i.ProjectionCenter()};
  bridge.confidence = std::isfinite(length) && !scales.empty() ? kPointsBothSidesConfidence : kPointsOneSideConfidence;
  return bridge;
}

}  // namespace

MatchCounts ReadMatchCounts(const std::string& database_path) {
  MatchCounts counts;
  ForEachRow(database_path, "matches", "SELECT pair_id, rows FROM matches;", [&](sqlite3_stmt* row) {
    counts[static_cast<colmap::image_pair_t>(sqlite3_column_int64(row, 0))] = sqlite3_column_int(row, 1);
  });
  return counts;
}

WeakMatchBridge FindWeakMatchBridge(const colmap::Database& database, const MatchCounts& match_counts,
                                    const SparseModel& candidate, const Eigen::Matrix3d& candidate_rotation,
                                    double fallback_scale, const std::vector<PlacedModelFrame>& placed,
                                    const WeakMatchOptions& options) {
  std::unordered_map<ImageId, const PlacedModelFrame*> anchor_frame;  // an image in two models: its first
  for (const PlacedModelFrame& frame : placed) {
    for (const ImageId j : frame.model->registered_image_ids) anchor_frame.emplace(j, &frame);
  }
  const auto in_candidate = [&](ImageId id) {
    return std::binary_search(candidate.registered_image_ids.begin(), candidate.registered_image_ids.end(), id);
  };
  std::vector<std::pair<ImageId, ImageId>> tried;  // (candidate image, anchor image)
  for (const auto& [pair_id, count] : match_counts) {
    if (count < options.min_matches) continue;
    ImageId a = 0, b = 0;
    colmap::Database::PairIdToImagePair(pair_id, &a, &b);
    for (const auto& [i, j] : {std::make_pair(a, b), std::make_pair(b, a)}) {
      if (in_candidate(i) && !in_candidate(j) && anchor_frame.count(j)) tried.emplace_back(i, j);
    }
  }
  std::sort(tried.begin(), tried.end());
  std::vector<CandidatePair> pairs;
  for (const auto& [i, j] : tried) {
    pairs.push_back({i, anchor_frame.at(j), j, database.ReadMatches(i, j)});  // oriented (i, j)
  }
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const auto& a, const auto& b) { return a.matches.size() > b.matches.size(); });
  if (static_cast<int>(pairs.size()) > options.max_pairs_tried) pairs.resize(options.max_pairs_tried);
  WeakMatchBridge best;
  for (const CandidatePair& pair : pairs) {
    WeakMatchBridge bridge = TryPair(pair, candidate, candidate_rotation, fallback_scale, options);
    if (bridge.found && (!best.found || bridge.num_inliers > best.num_inliers)) best = bridge;
  }
  return best;
}

void WeakMatchOptions::Check() const {
  CheckOptionInRange("Bridging.min_weak_matches", min_matches, 2, std::numeric_limits<int>::max());
  CheckOptionPositive("Bridging.weak_match_max_pairs_tried", max_pairs_tried);
  translation.Check();
}

}  // namespace colmapx
