#include "plugin/sfm/view_graph.h"

#include <algorithm>
#include <cmath>

#include "base/database.h"
#include "common/defaults.h"
#include "common/option_checks.h"
#include "common/rotation_conventions.h"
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

// Keypoint positions per image, read from the database once.
class KeypointCache {
 public:
  explicit KeypointCache(const colmap::Database& database) : database_(database) {}
  const std::vector<Eigen::Vector2d>& Points(ImageId image_id) {
    auto it = points_.find(image_id);
    if (it == points_.end()) {
      std::vector<Eigen::Vector2d> points;
      for (const colmap::FeatureKeypoint& keypoint : database_.ReadKeypoints(image_id)) {
        points.emplace_back(keypoint.x, keypoint.y);
      }
      it = points_.emplace(image_id, std::move(points)).first;
    }
    return it->second;
  }

 private:
  const colmap::Database& database_;
  std::unordered_map<ImageId, std::vector<Eigen::Vector2d>> points_;
};

// The rotation of a verified pair, from the stored pose or from COLMAP's decomposition of E or H.
bool TwoViewRotation(colmap::TwoViewGeometry geometry, const colmap::Database& database, KeypointCache* keypoints,
                     const colmap::Image& image1, const colmap::Image& image2, Eigen::Matrix3d* cam2_from_cam1) {
  if (!HasPose(geometry) &&
      !geometry.EstimateRelativePose(database.ReadCamera(image1.CameraId()), keypoints->Points(image1.ImageId()),
                                     database.ReadCamera(image2.CameraId()), keypoints->Points(image2.ImageId()))) {
    return false;
  }
  *cam2_from_cam1 = RotationMatrixFromQuaternion(geometry.qvec);
  return true;
}

void AddTwoViewEdges(const colmap::Database& database, const std::map<ImageId, colmap::Image>& images,
                     const ViewGraphOptions& options, ViewGraph* graph) {
  std::vector<colmap::image_pair_t> pair_ids;
  std::vector<colmap::TwoViewGeometry> geometries;
  database.ReadTwoViewGeometries(&pair_ids, &geometries);
  KeypointCache keypoints(database);
  for (size_t k = 0; k < pair_ids.size(); ++k) {
    const colmap::TwoViewGeometry& geometry = geometries[k];
    const int num_inliers = static_cast<int>(geometry.inlier_matches.size());
    RelativeRotationEdge edge;
    colmap::Database::PairIdToImagePair(pair_ids[k], &edge.image_id1, &edge.image_id2);
    if (!IsVerifiedPair({edge.image_id1, edge.image_id2, num_inliers, geometry.config}, options.min_num_inliers) ||
        !HasMetricRotation(geometry.config)) {
      continue;
    }
    if (!TwoViewRotation(geometry, database, &keypoints, images.at(edge.image_id1), images.at(edge.image_id2),
                         &edge.cam2_from_cam1)) {
      continue;
    }
    edge.num_inliers = num_inliers;
    edge.sigma_rad = TwoViewSigmaRad(num_inliers, options);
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

// The network priors that matching contradicts (ViewGraphOptions::drop_contradicted_priors), by pair.
std::map<std::pair<ImageId, ImageId>, ContradictedPrior> ContradictedNetworkPriors(
    const colmap::Database& database, const std::string& database_path, const std::map<ImageId, colmap::Image>& images,
    const std::vector<StoredRotationPrior>& priors, const ViewGraphOptions& options) {
  std::map<std::pair<ImageId, ImageId>, int> failed_matches;  // pairs matching tried and did not verify
  for (const TwoViewPair& pair : ReadTwoViewPairs(database_path)) {
    if (!IsVerifiedPair(pair, options.min_num_inliers)) {
      failed_matches[std::minmax(pair.image_id1, pair.image_id2)] = pair.num_inliers;
    }
  }
  std::map<std::pair<ImageId, ImageId>, ContradictedPrior> contradicted;
  for (const StoredRotationPrior& prior : priors) {
    if (prior.source.rfind(kNetworkPriorSourcePrefix, 0) != 0) continue;
    const auto failed = failed_matches.find(std::minmax(prior.image_id1, prior.image_id2));
    if (failed == failed_matches.end()) continue;
    // Camera 2's optical axis in camera 1's frame is R^T e_z: its angle to e_z is acos(R(2, 2)).
    const double axis_angle_deg =
        RadToDeg(std::acos(std::clamp(RotationMatrixFromQuaternion(prior.cam2_from_cam1)(2, 2), -1.0, 1.0)));
    const double half_fov_deg =
        0.5 * std::min(HorizontalFovDeg(database.ReadCamera(images.at(prior.image_id1).CameraId())),
                       HorizontalFovDeg(database.ReadCamera(images.at(prior.image_id2).CameraId())));
    if (axis_angle_deg < half_fov_deg) {
      contradicted[std::minmax(prior.image_id1, prior.image_id2)] = {prior.image_id1, prior.image_id2, axis_angle_deg,
                                                                     half_fov_deg, failed->second};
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
