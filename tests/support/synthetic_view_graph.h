// Synthetic view graphs with known rotations, noise and outliers, for tests and benchmarks.
#pragma once

#include <random>
#include <unordered_map>
#include <vector>

#include "priors/relative_rotation_edge.h"

namespace colmapx::testing {

struct SyntheticGraph {
  std::unordered_map<ImageId, Eigen::Matrix3d> truth;  // cam_from_world
  std::vector<RelativeRotationEdge> edges;
  std::vector<bool> is_outlier;
};

Eigen::Matrix3d RandomRotation(std::mt19937* rng);
// Exp(n) * R with n ~ N(0, sigma^2 I).
Eigen::Matrix3d Perturb(const Eigen::Matrix3d& R, double sigma_rad, std::mt19937* rng);

// Images first_id .. first_id + n - 1, each linked to about `degree` others (a ring keeps the graph
// connected, the rest are random), edge noise sigma = noise_deg, a share of edges replaced by random
// rotations.
SyntheticGraph MakeGraph(int n, int degree, double noise_deg, double outlier_ratio, unsigned seed,
                         ImageId first_id = 1);

// Per-image errors (sorted, degrees) after removing the gauge: the chordal mean of truth^T * estimate.
std::vector<double> AlignedErrorsDeg(const std::unordered_map<ImageId, Eigen::Matrix3d>& estimate,
                                     const std::unordered_map<ImageId, Eigen::Matrix3d>& truth);

}  // namespace colmapx::testing
