#include "tests/support/synthetic_view_graph.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "common/rotation_conventions.h"
#include "common/units.h"

namespace colmapx::testing {

Eigen::Matrix3d RandomRotation(std::mt19937* rng) {
  std::normal_distribution<double> normal;
  return RotationMatrixFromQuaternion(QuaternionWxyz(normal(*rng), normal(*rng), normal(*rng), normal(*rng)));
}

Eigen::Matrix3d Perturb(const Eigen::Matrix3d& R, double sigma_rad, std::mt19937* rng) {
  std::normal_distribution<double> normal(0.0, sigma_rad);
  return RotationMatrixFromAngleAxis(Eigen::Vector3d(normal(*rng), normal(*rng), normal(*rng))) * R;
}

SyntheticGraph MakeGraph(int n, int degree, double noise_deg, double outlier_ratio, unsigned seed, ImageId first_id) {
  std::mt19937 rng(seed);
  SyntheticGraph graph;
  for (int i = 0; i < n; ++i) graph.truth[first_id + i] = RandomRotation(&rng);
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::uniform_real_distribution<double> uniform;
  std::set<std::pair<int, int>> used;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < degree / 2; ++k) {
      const int j = k == 0 ? (i + 1) % n : pick(rng);
      if (j == i || used.count({std::min(i, j), std::max(i, j)})) continue;
      used.insert({std::min(i, j), std::max(i, j)});
      RelativeRotationEdge edge;
      edge.image_id1 = first_id + i;
      edge.image_id2 = first_id + j;
      edge.sigma_rad = DegToRad(noise_deg);
      const bool outlier = uniform(rng) < outlier_ratio;
      const Eigen::Matrix3d true_relative = RelativeRotation(graph.truth[edge.image_id1], graph.truth[edge.image_id2]);
      edge.cam2_from_cam1 = outlier ? RandomRotation(&rng) : Perturb(true_relative, edge.sigma_rad, &rng);
      graph.edges.push_back(edge);
      graph.is_outlier.push_back(outlier);
    }
  }
  return graph;
}

std::vector<double> AlignedErrorsDeg(const std::unordered_map<ImageId, Eigen::Matrix3d>& estimate,
                                     const std::unordered_map<ImageId, Eigen::Matrix3d>& truth) {
  // estimate_i = truth_i * G for one gauge rotation G.
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const auto& [id, R] : estimate) sum += truth.at(id).transpose() * R;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d G = svd.matrixU() * D * svd.matrixV().transpose();
  std::vector<double> errors;
  for (const auto& [id, R] : estimate) errors.push_back(GeodesicErrorDeg(R, truth.at(id) * G));
  std::sort(errors.begin(), errors.end());
  return errors;
}

}  // namespace colmapx::testing
