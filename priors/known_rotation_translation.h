// The direction between two cameras whose rotations are known, from as few as two correspondences: with
// R = R_j R_i^T fixed, the epipolar constraint x_j^T [t]x R x_i = 0 is linear in t, so every match
// says t is orthogonal to n = (R x_i) x x_j. A 2-point RANSAC, a least-squares refit on the inliers and the
// sign from cheirality give t up to its length; the inliers' depths for a unit baseline come with it, so
// that known 3-D points can fix the length (weak-match bridging, model_bridging.h).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace colmapx {

struct RayPair {
  Eigen::Vector3d ray_i, ray_j;  // viewing rays in camera i's and camera j's frames (any length)
};

struct KnownRotationTranslationOptions {
  // Angle of a ray pair's distance to coplanarity with t (|n . t| / |n| is its sine) below which the pair
  // is an inlier, degrees.
  double max_epipolar_error_deg = 0.573;
  int min_inliers = 6;
  int max_iterations = 500;
  uint64_t seed = 1;

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

struct KnownRotationTranslation {
  bool found = false;
  // Unit t with x_j = R x_i + t for camera coordinates: t = R_j (C_i - C_j) / |C_i - C_j|.
  Eigen::Vector3d translation_j;
  std::vector<int> inliers;
  // Per inlier, the depths (z) of its point in camera i and camera j for |C_i - C_j| = 1.
  std::vector<double> depth_i, depth_j;
};

// cam_from_world_i, cam_from_world_j: the two cameras' world->camera rotations.
KnownRotationTranslation EstimateKnownRotationTranslation(const Eigen::Matrix3d& cam_from_world_i,
                                                          const Eigen::Matrix3d& cam_from_world_j,
                                                          const std::vector<RayPair>& pairs,
                                                          const KnownRotationTranslationOptions& options);

}  // namespace colmapx
