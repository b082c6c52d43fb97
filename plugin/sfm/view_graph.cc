#include "plugin/sfm/view_graph.h"

#include <algorithm>
#include <cmath>

#include "base/database.h"
#include "common/defaults.h"
#include "common/option_checks.h"
#include "common/rotation_conventions.h"
#include "common/threads.h"
#include "common/units.h"
#include "plugin/sfm/colmap_database.h"
#include "plugin/sfm/stored_rotation_priors.h"
#include "plugin/sfm/verified_pairs.h"

namespace colmapx {
namespace {

bool HasPose(const colmap::TwoViewGeometry& geometry) {
  // 3.8 stores zeros when matching ran without compute_relative_pose (3.9+: identity and t = 0).
  return geometry.qvec.norm() > 0.5 && !(geometry.qvec.tail<3>().norm() == 0.0 && geometry.tvec.norm() == 0.0);
}

// COLMAP picks the decomposition of E (or H) with the most correspondences in front of both cameras. The
// candidate rotations come from the matrix alone and only the choice among them uses the correspondences,
// which a few well-spread ones make as surely as all: at most this many, evenly strided, instead of every
// inlier triangulated for every candidate.
constexpr size_t kMaxCheiralityInliers = 32;

colmap::FeatureMatches EvenlySpacedMatches(const colmap::FeatureMatches& matches, size_t max_count) {
  if (matches.size() <= max_count) return matches;
  colmap::FeatureMatches spaced;
  for (size_t k = 0; k < max_count; ++k) spaced.push_back(matches[k * matches.size() / max_count]);
  return spaced;
}

struct TwoViewCandidate {
  RelativeRotationEdge edge;
  colmap::TwoViewGeometry geometry;
};

// The verified pairs with a metric rotation, and the keypoints of their images (read once, sequentially:
// one database connection).
std::vector<TwoViewCandidate> ReadTwoViewCandidates(
    const colmap::Database& database, const ViewGraphOptions& options,
    std::unordered_map<ImageId, std::vector<Eigen::Vector2d>>* keypoints) {
  std::vector<colmap::image_pair_t> pair_ids;
  std::vector<colmap::TwoViewGeometry> geometries;
  database.ReadTwoViewGeometries(&pair_ids, &geometries);
  std::vector<TwoViewCandidate> candidates;
  for (size_t k = 0; k < pair_ids.size(); ++k) {
    TwoViewCandidate candidate{{}, std::move(geometries[k])};
    RelativeRotationEdge& edge = candidate.edge;
    colmap::Database::PairIdToImagePair(pair_ids[k], &edge.image_id1, &edge.image_id2);
    edge.num_inliers = static_cast<int>(candidate.geometry.inlier_matches.size());
    if (!IsVerifiedPair({edge.image_id1, edge.image_id2, edge.num_inliers, candidate.geometry.config},
                        options.min_num_inliers) ||
        !HasMetricRotation(candidate.geometry.config)) {
      continue;
    }
    if (!HasPose(candidate.geometry)) {
      for (const ImageId id : {edge.image_id1, edge.image_id2}) {
        if (keypoints->count(id)) continue;
        std::vector<Eigen::Vector2d>& points = (*keypoints)[id];
        for (const colmap::FeatureKeypoint& keypoint : database.ReadKeypoints(id)) {
          points.emplace_back(keypoint.x, keypoint.y);
        }
      }
      candidate.geometry.inlier_matches = EvenlySpacedMatches(candidate.geometry.inlier_matches, kMaxCheiralityInliers);
    }
    candidates.push_back(std::move(candidate));
  }
  return candidates;
}

void AddTwoViewEdges(const colmap::Database& database, const std::map<ImageId, colmap::Image>& images,
                     const ViewGraphOptions& options, ViewGraph* graph) {
  std::unordered_map<ImageId, std::vector<Eigen::Vector2d>> keypoints;
  std::vector<TwoViewCandidate> candidates = ReadTwoViewCandidates(database, options, &keypoints);
  std::unordered_map<colmap::camera_t, colmap::Camera> cameras;
  for (const auto& [id, image] : images) {
    if (!cameras.count(image.CameraId())) cameras.emplace(image.CameraId(), database.ReadCamera(image.CameraId()));
  }
  // The rotation of each pair: the stored pose, or COLMAP's decomposition of E or H (in parallel).
  std::vector<char> has_rotation(candidates.size(), 0);
  ParallelFor(candidates.size(), options.num_threads, [&](size_t k) {
    TwoViewCandidate& candidate = candidates[k];
    const ImageId id1 = candidate.edge.image_id1, id2 = candidate.edge.image_id2;
    if (!HasPose(candidate.geometry) &&
        !candidate.geometry.EstimateRelativePose(cameras.at(images.at(id1).CameraId()), keypoints.at(id1),
                                                 cameras.at(images.at(id2).CameraId()), keypoints.at(id2))) {
      return;
    }
    candidate.edge.cam2_from_cam1 = RotationMatrixFromQuaternion(candidate.geometry.qvec);
    has_rotation[k] = 1;
  });
  for (size_t k = 0; k < candidates.size(); ++k) {
    if (!has_rotation[k]) continue;
    RelativeRotationEdge edge = candidates[k].edge;
    edge.sigma_rad = TwoViewSigmaRad(edge.num_inliers, options);
    edge.source = EdgeSource::kTwoViewGeometry;
    graph->edges.push_back(edge);
  }
}

void AddModelEdges(const std::vector<SparseModel>& models, const ViewGraphOptions& options, ViewGraph* graph) {
  for (const SparseModel& model : models) {
    // A star from the model's first image fixes every relative rotation inside the model.
    const auto& ids = model.registered_image_ids;
    for (size_t k = 1; k < ids.size(); ++k) {
      RelativeRotationEdge edge;
      edge.image_id1 = ids.front();
      edge.image_id2 = ids[k];
      edge.cam2_from_cam1 = RelativeRotation(model.reconstruction.Image(ids.front()).RotationMatrix(),
                                             model.reconstruction.Image(ids[k]).RotationMatrix());
      edge.sigma_rad = DegToRad(options.model_sigma_deg);
      edge.source = EdgeSource::kModel;
      graph->edges.push_back(edge);
    }
  }
}

double HorizontalFovDeg(const colmap::Camera& camera) {
  return RadToDeg(2.0 * std::atan(camera.Width() / (2.0 * camera.FocalLengthX())));
}

// The network priors whose claimed overlap matching contradicts or never checked
// (ViewGraphOptions::drop_contradicted_priors), by pair.
std::map<std::pair<ImageId, ImageId>, ContradictedPrior> ContradictedNetworkPriors(
    const colmap::Database& database, const std::string& database_path, const std::map<ImageId, colmap::Image>& images,
    const std::vector<StoredRotationPrior>& priors, const ViewGraphOptions& options) {
  std::map<std::pair<ImageId, ImageId>, TwoViewPair> matched;  // every pair matching tried
  for (const TwoViewPair& pair : ReadTwoViewPairs(database_path)) {
    matched[std::minmax(pair.image_id1, pair.image_id2)] = pair;
  }
  std::map<std::pair<ImageId, ImageId>, ContradictedPrior> contradicted;
  for (const StoredRotationPrior& prior : priors) {
    if (prior.source.rfind(kNetworkPriorSourcePrefix, 0) != 0) continue;
    const auto match = matched.find(std::minmax(prior.image_id1, prior.image_id2));
    const bool matching_tried = match != matched.end();
    if (matching_tried && IsVerifiedPair(match->second, options.min_num_inliers)) continue;
    const double axis_angle_deg = OpticalAxisAngleDeg(RotationMatrixFromQuaternion(prior.cam2_from_cam1));
    const double half_fov_deg =
        0.5 * std::min(HorizontalFovDeg(database.ReadCamera(images.at(prior.image_id1).CameraId())),
                       HorizontalFovDeg(database.ReadCamera(images.at(prior.image_id2).CameraId())));
    if (axis_angle_deg < half_fov_deg) {
      contradicted[std::minmax(prior.image_id1, prior.image_id2)] = {
          prior.image_id1, prior.image_id2, axis_angle_deg, half_fov_deg, matching_tried,
          matching_tried ? match->second.num_inliers : 0};
    }
  }
  return contradicted;
}

void AddPriorEdges(const colmap::Database& database, const std::string& database_path,
                   const std::map<ImageId, colmap::Image>& images, const ViewGraphOptions& options, ViewGraph* graph) {
  const std::vector<StoredRotationPrior> priors = ReadStoredRotationPriors(database, database_path);
  const auto contradicted = options.drop_contradicted_priors
                                ? ContradictedNetworkPriors(database, database_path, images, priors, options)
                                : std::map<std::pair<ImageId, ImageId>, ContradictedPrior>();
  for (const StoredRotationPrior& prior : priors) {
    const auto it = contradicted.find(std::minmax(prior.image_id1, prior.image_id2));
    if (it != contradicted.end()) {
      graph->contradicted_priors.push_back(it->second);
      continue;
    }
    RelativeRotationEdge edge;
    edge.image_id1 = prior.image_id1;
    edge.image_id2 = prior.image_id2;
    edge.cam2_from_cam1 = RotationMatrixFromQuaternion(prior.cam2_from_cam1);
    edge.sigma_rad = std::isnan(prior.sigma_rad) ? DegToRad(options.default_prior_sigma_deg) : prior.sigma_rad;
    edge.source = EdgeSource::kRotationPrior;
    edge.from_network = prior.source.rfind(kNetworkPriorSourcePrefix, 0) == 0;
    graph->edges.push_back(edge);
  }
}

}  // namespace

double TwoViewSigmaRad(int num_inliers, const ViewGraphOptions& options) {
  const double sigma_deg = options.two_view_sigma_deg_at_100_inliers * std::sqrt(100.0 / std::max(num_inliers, 1));
  return DegToRad(std::max(sigma_deg, options.min_two_view_sigma_deg));
}

ViewGraph BuildViewGraph(const std::string& database_path, const std::vector<SparseModel>& models,
                         const ViewGraphOptions& options) {
  ViewGraph graph;
  const colmap::Database database = OpenDatabaseForReading(database_path);
  std::map<ImageId, colmap::Image> images;
  for (const colmap::Image& image : database.ReadAllImages()) {
    images.emplace(image.ImageId(), image);
    graph.image_names[image.ImageId()] = image.Name();
  }
  if (options.use_two_view_geometries) AddTwoViewEdges(database, images, options, &graph);
  if (options.use_models) AddModelEdges(models, options, &graph);
  if (options.use_rotation_priors) AddPriorEdges(database, database_path, images, options, &graph);

  const SparseModel* largest = nullptr;
  for (const SparseModel& model : models) {
    graph.model_paths.push_back(model.path);
    if (!largest || model.registered_image_ids.size() > largest->registered_image_ids.size()) largest = &model;
  }
  if (largest) {
    for (const ImageId id : largest->registered_image_ids) {
      graph.reference_cam_from_world[id] = largest->reconstruction.Image(id).RotationMatrix();
    }
  }
  return graph;
}

void ViewGraphOptions::Check() const {
  CheckOptionNonNegative("ViewGraph.min_num_inliers", min_num_inliers);
  CheckOptionPositive("ViewGraph.two_view_sigma_deg_at_100_inliers", two_view_sigma_deg_at_100_inliers);
  CheckOptionPositive("ViewGraph.min_two_view_sigma_deg", min_two_view_sigma_deg);
  CheckOptionPositive("ViewGraph.model_sigma_deg", model_sigma_deg);
  CheckOptionPositive("ViewGraph.default_prior_sigma_deg", default_prior_sigma_deg);
}

}  // namespace colmapx
