#include "tests/support/ground_truth_priors.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include "base/database.h"
#include "common/rotation_conventions.h"
#include "common/units.h"
#include "tests/support/synthetic_view_graph.h"

namespace colmapx::testing {

int WriteGroundTruthPriors(const std::string& database_path, const colmap::Reconstruction& ground_truth,
                           const std::vector<std::pair<std::string, std::string>>& name_pairs,
                           const GroundTruthPriorOptions& options) {
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> uniform;
  colmap::Database database(database_path);
  colmap::DatabaseTransaction transaction(&database);
  int num_outliers = 0;
  for (const auto& [name1, name2] : name_pairs) {
    const colmap::Image* image1 = ground_truth.FindImageWithName(name1);
    const colmap::Image* image2 = ground_truth.FindImageWithName(name2);
    if (!image1 || !image2) throw std::invalid_argument("no ground truth for " + name1 + " or " + name2);
    const Eigen::Matrix3d R1 = image1->RotationMatrix();
    const Eigen::Matrix3d R2 = image2->RotationMatrix();
    Eigen::Matrix3d measured = Perturb(RelativeRotation(R1, R2), DegToRad(options.noise_deg), &rng);
    if (uniform(rng) < options.outlier_ratio) {
      measured = RandomRotation(&rng);
      ++num_outliers;
    }
    colmap::RotationPrior prior;
    prior.qvec = QuaternionFromRotationMatrix(measured);
    prior.sigma = DegToRad(options.reported_sigma_deg);
    prior.source = "test-only:ground-truth";
    database.WriteRotationPrior(database.ReadImageWithName(name1).ImageId(),
                                database.ReadImageWithName(name2).ImageId(), prior);
  }
  return num_outliers;
}

}  // namespace colmapx::testing
