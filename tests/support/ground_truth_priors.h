// TEST-ONLY prior source: relative rotations taken from a scene's ground truth, perturbed with known noise
// and a share replaced by random rotations, written into a database's rotation_priors table. It stands in
// for the network until trained weights exist; it is not part of the colmap-extended command line.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "base/reconstruction.h"

namespace colmapx::testing {

struct GroundTruthPriorOptions {
  double noise_deg = 5.0;           // each prior is Exp(n) * R_true with n ~ N(0, noise^2 I)
  double reported_sigma_deg = 5.0;  // the sigma written with the prior
  double outlier_ratio = 0.0;       // share of priors replaced by a random rotation
  unsigned seed = 1;
};

// Writes one prior per pair of image names (cam2_from_cam1 for the given order) in one transaction, with
// source "test-only:ground-truth". Returns how many were outliers.
int WriteGroundTruthPriors(const std::string& database_path, const colmap::Reconstruction& ground_truth,
                           const std::vector<std::pair<std::string, std::string>>& name_pairs,
                           const GroundTruthPriorOptions& options);

}  // namespace colmapx::testing
