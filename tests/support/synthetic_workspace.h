// A synthetic COLMAP workspace of any size, for the stage benchmark: cameras walking along walls of points,
// in several walks that share no matches (the stock mapper leaves one model per walk), with the database a
// feature matcher would have written (keypoints, raw matches with outliers, verified two-view geometries with
// E and F but no stored pose, as COLMAP 3.8's matchers leave them) and an image file per camera.
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include <Eigen/Core>

#include "base/reconstruction.h"
#include "priors/relative_rotation_edge.h"

namespace colmapx::testing {

struct SyntheticWorkspaceOptions {
  int num_images = 1000;
  int num_walks = 5;              // disconnected parts: no image pair across two walks is matched
  int match_window = 8;           // each image is matched with the next this many images of its walk
  double step_m = 0.25;           // camera spacing along a walk
  double points_per_m2 = 6.0;     // on the wall each walk faces, 3-6 m away
  int clutter_keypoints = 150;    // unmatched keypoints per image besides the wall's projections
  double outlier_match_ratio = 0.15;  // raw matches that verification rejects
  unsigned seed = 1;
};

struct SyntheticWorkspace {
  std::filesystem::path database, images;
  std::map<ImageId, Eigen::Matrix3d> cam_from_world;  // the ground truth
  int num_points = 0;
  int num_verified_pairs = 0;
  double mean_inliers = 0.0;
};

// Writes `folder`/database.db and `folder`/images/*.jpg (replacing what is there).
SyntheticWorkspace MakeSyntheticWorkspace(const std::filesystem::path& folder, const SyntheticWorkspaceOptions& options);

// The largest rotation error of a model's registered images against the truth, each image's rotation taken
// relative to the model's first registered image, degrees.
double WorstRotationErrorDeg(const colmap::Reconstruction& reconstruction, const SyntheticWorkspace& workspace);

}  // namespace colmapx::testing
