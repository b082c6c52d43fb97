// The rotation view graph of a COLMAP workspace: images as nodes; edges from (a) the database's verified
// two-view geometries (relative pose from COLMAP's own two-view code: essential matrix, or homography
// decomposition for pure rotation), (b) the registered poses of each sparse model, (c) the
// rotation_priors table. Each edge keeps its source, sigma and inlier count.
#pragma once

#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "base/database.h"
#include "common/defaults.h"
#include "plugin/sfm/sparse_models.h"
#include "priors/relative_rotation_edge.h"

namespace colmapx {

struct ViewGraphOptions {
  // Verified pairs with fewer inliers are left out (Mapper.min_num_matches).
  int min_num_inliers = kMinNumVerifiedInliers;
  // Sigma of a two-view rotation: this at 100 inliers, growing as 1 / sqrt(inliers), never below the min.
  double two_view_sigma_deg_at_100_inliers = 0.5;
  double min_two_view_sigma_deg = 0.1;
  // Sigma of the relative rotation of two images registered in one model (after bundle adjustment).
  double model_sigma_deg = 0.05;
  // Sigma of a prior stored without sigma or covariance.
  double default_prior_sigma_deg = kDefaultPriorSigmaDeg;
  bool use_two_view_geometries = true;
  bool use_models = true;
  bool use_rotation_priors = true;
  // A network prior whose cameras' optical axes are less than half a field of view apart claims that the
  // images overlap by at least half, which matching can check. When matching tried the pair and could not
  // verify it, the images contradict the claim; when matching never tried it (sequential or vocabulary-tree
  // matching), nothing has checked it. Either way the prior is left out (ViewGraph::contradicted_priors): a
  // network that sees one repetitive texture as another is confidently wrong exactly there. Matching the
  // pair (matches_importer) lets a verified claim in as two-view geometry.
  bool drop_contradicted_priors = true;
  // Threads decomposing the two-view geometries (-1: all).
  int num_threads = -1;

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

// A network prior left out because matching contradicts the overlap it claims, or never checked it.
struct ContradictedPrior {
  ImageId image_id1 = 0;
  ImageId image_id2 = 0;
  double axis_angle_deg = 0.0;  // between the optical axes the prior implies
  double half_fov_deg = 0.0;    // half the narrower camera's horizontal field of view
  bool matching_tried = true;   // false: the database has no two-view geometry of the pair
  int num_inliers = 0;          // what matching verified (below ViewGraphOptions::min_num_inliers)
};

struct ViewGraph {
  std::map<ImageId, std::string> image_names;  // every image of the database
  std::vector<RelativeRotationEdge> edges;
  std::vector<ContradictedPrior> contradicted_priors;
  // cam_from_world of the registered images of the largest model: the frame results are expressed in.
  std::unordered_map<ImageId, Eigen::Matrix3d> reference_cam_from_world;
  std::vector<std::string> model_paths;
};

// Throws std::runtime_error naming the file and the problem: a prior naming an unknown image or holding
// a non-finite rotation. `models` are the workspace's sparse models (ReadModelsOfDatabase).
ViewGraph BuildViewGraph(const std::string& database_path, const std::vector<SparseModel>& models,
                         const ViewGraphOptions& options);

// Sigma of a two-view geometry edge with this many inliers, radians.
double TwoViewSigmaRad(int num_inliers, const ViewGraphOptions& options);

}  // namespace colmapx
