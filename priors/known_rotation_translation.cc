#include "priors/known_rotation_translation.h"

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Dense>

#include "common/option_checks.h"
#include "common/units.h"

namespace colmapx {
namespace {

// Depths along the rays (lambda_i, lambda_j) with lambda_j x_j - lambda_i R x_i = t, least squares.
Eigen::Vector2d RayLengths(const Eigen::Vector3d& rotated_ray_i, const Eigen::Vector3d& ray_j,
                           const Eigen::Vector3d& t) {
  Eigen::Matrix<double, 3, 2> M;
  M.col(0) = -rotated_ray_i;
  M.col(1) = ray_j;
  return M.colPivHouseholderQr().solve(t);
}

std::vector<int> Inliers(const std::vector<Eigen::Vector3d>& normals, const Eigen::Vector3d& t, double threshold) {
  std::vector<int> inliers;
  for (size_t k = 0; k < normals.size(); ++k) {
    const double norm = normals[k].norm();
    if (norm > 0.0 && std::abs(normals[k].dot(t)) / norm < threshold) inliers.push_back(static_cast<int>(k));
  }
  return inliers;
}

}  // namespace

KnownRotationTranslation EstimateKnownRotationTranslation(const Eigen::Matrix3d& cam_from_world_i,
                                                          const Eigen::Matrix3d& cam_from_world_j,
                                                          const std::vector<RayPair>& pairs,
                                                          const KnownRotationTranslationOptions& options) {
  KnownRotationTranslation result;
  if (pairs.size() < 2) return result;
  const Eigen::Matrix3d R = cam_from_world_j * cam_from_world_i.transpose();
  std::vector<Eigen::Vector3d> rotated_i, normals;
  for (const RayPair& pair : pairs) {
    rotated_i.push_back((R * pair.ray_i).normalized());
    normals.push_back(rotated_i.back().cross(pair.ray_j.normalized()));
  }
  std::mt19937_64 random(options.seed);
  std::uniform_int_distribution<size_t> pick(0, pairs.size() - 1);
  std::vector<int> best;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    const size_t a = pick(random), b = pick(random);
    const Eigen::Vector3d t = normals[a].cross(normals[b]);
    if (a == b || t.norm() < 1e-12) continue;
    std::vector<int> inliers = Inliers(normals, t.normalized(), std::sin(DegToRad(options.max_epipolar_error_deg)));
    if (inliers.size() > best.size()) best = std::move(inliers);
  }
  if (static_cast<int>(best.size()) < options.min_inliers) return result;
  // Refit: t spans the null space of the inliers' normals (scaled to unit rows).
  Eigen::MatrixXd N(best.size(), 3);
  for (size_t k = 0; k < best.size(); ++k) N.row(k) = normals[best[k]].normalized().transpose();
  Eigen::Vector3d t = Eigen::JacobiSVD<Eigen::MatrixXd>(N, Eigen::ComputeFullV).matrixV().col(2);
  best = Inliers(normals, t, std::sin(DegToRad(options.max_epipolar_error_deg)));
  if (static_cast<int>(best.size()) < options.min_inliers) return result;
  // Cheirality: the sign for which more points lie in front of both cameras.
  int in_front = 0;
  for (const int k : best) {
    const Eigen::Vector2d lengths = RayLengths(rotated_i[k], pairs[k].ray_j.normalized(), t);
    in_front += (lengths(0) > 0 && lengths(1) > 0) - (lengths(0) < 0 && lengths(1) < 0);
  }
  if (in_front < 0) t = -t;
  for (const int k : best) {
    const Eigen::Vector2d lengths = RayLengths(rotated_i[k], pairs[k].ray_j.normalized(), t);
    if (lengths(0) <= 0 || lengths(1) <= 0) continue;
    result.inliers.push_back(k);
    // z in camera i: the ray's unit vector in camera i scaled by its length; the same for j.
    result.depth_i.push_back(lengths(0) * pairs[k].ray_i.normalized().z());
    result.depth_j.push_back(lengths(1) * pairs[k].ray_j.normalized().z());
  }
  result.found = static_cast<int>(result.inliers.size()) >= options.min_inliers;
  result.translation_j = t;
  return result;
}

void KnownRotationTranslationOptions::Check() const {
  CheckOptionInRange("Bridging.weak_match_max_error_deg", max_epipolar_error_deg, 0.0, 90.0);
  CheckOptionPositive("Bridging.weak_match_max_error_deg", max_epipolar_error_deg);
  CheckOptionInRange("Bridging.weak_match_min_inliers", min_inliers, 2, std::numeric_limits<int>::max());
  CheckOptionPositive("Bridging.weak_match_max_iterations", max_iterations);
}

}  // namespace colmapx
