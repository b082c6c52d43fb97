// The model-to-model rotation of a bridge from synthetic cross pairs with known truth, noise and outliers.
#include "priors/bridge_rotation_consensus.h"

#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "common/rotation_conventions.h"
#include "common/units.h"
#include "tests/support/synthetic_view_graph.h"

namespace colmapx {
namespace {

using testing::Perturb;
using testing::RandomRotation;

// Two groups of `images_per_side` cameras with random orientations in their own frames, b_from_a known;
// one pair per (i, j) whose measured cam_j_from_cam_i has `noise_deg` of noise, a share `outliers` random.
struct SyntheticBridge {
  Eigen::Matrix3d b_from_a;
  std::vector<CrossPairRotation> pairs;
  std::vector<bool> is_outlier;
};

SyntheticBridge MakeBridge(int images_per_side, double noise_deg, double sigma_deg, double outliers, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform;
  SyntheticBridge bridge;
  bridge.b_from_a = RandomRotation(&rng);
  std::vector<Eigen::Matrix3d> cam_from_a, cam_from_b;
  for (int k = 0; k < images_per_side; ++k) {
    cam_from_a.push_back(RandomRotation(&rng));
    cam_from_b.push_back(RandomRotation(&rng));
  }
  for (int i = 0; i < images_per_side; ++i) {
    for (int j = 0; j < images_per_side; ++j) {
      // cam_j in A's frame is cam_from_b[j] * b_from_a.
      const Eigen::Matrix3d truth = RelativeRotation(cam_from_a[i], cam_from_b[j] * bridge.b_from_a);
      Eigen::Matrix3d measured = Perturb(truth, DegToRad(noise_deg), &rng);
      bridge.is_outlier.push_back(uniform(rng) < outliers);
      if (bridge.is_outlier.back()) measured = RandomRotation(&rng);
      bridge.pairs.push_back({static_cast<ImageId>(i + 1), static_cast<ImageId>(100 + j),
                              ModelToModelRotation(cam_from_a[i], measured, cam_from_b[j]), DegToRad(sigma_deg),
                              EdgeSource::kRotationPrior});
    }
  }
  return bridge;
}

TEST(BridgeRotationConsensus, ExactPairsGiveTheTruthAndSigmaOfTheIndependentImages) {
  const SyntheticBridge bridge = MakeBridge(3, 0.0, 5.0, 0.0, 1);
  const BridgeRotationConsensus consensus = CombineCrossPairRotations(bridge.pairs, {});
  EXPECT_LT(GeodesicErrorDeg(consensus.b_from_a, bridge.b_from_a), 1e-4);
  EXPECT_EQ(consensus.num_pairs, 9);
  EXPECT_EQ(consensus.num_inliers, 9);
  EXPECT_EQ(consensus.num_images_a, 3);
  EXPECT_EQ(consensus.num_images_b, 3);
  // Nine pairs over three images a side are three independent measurements, not nine.
  EXPECT_NEAR(consensus.statistical_sigma_deg, 5.0 / std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(consensus.sigma_deg, consensus.statistical_sigma_deg, 1e-9);
}

TEST(BridgeRotationConsensus, NoiseAndOutliersAreSeparated) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const SyntheticBridge bridge = MakeBridge(5, 5.0, 5.0, 0.2, seed);
    const BridgeRotationConsensus consensus = CombineCrossPairRotations(bridge.pairs, {});
    EXPECT_LT(GeodesicErrorDeg(consensus.b_from_a, bridge.b_from_a), 4.0) << "seed " << seed;
    // Every random rotation is rejected (one lands within 15 deg of the truth with probability ~0.1 %);
    // of the noisy pairs, only the tail beyond 3 sigma (about 3 %) may be.
    int rejected_inliers = 0;
    for (size_t k = 0; k < bridge.pairs.size(); ++k) {
      if (bridge.is_outlier[k]) {
        EXPECT_FALSE(consensus.is_inlier[k]) << "seed " << seed << " pair " << k;
      }
      rejected_inliers += !bridge.is_outlier[k] && !consensus.is_inlier[k];
    }
    EXPECT_LE(rejected_inliers, 3) << "seed " << seed;
    EXPECT_LT(consensus.sigma_deg, 3.5) << "seed " << seed;  // Bridging.max_rotation_sigma_deg
  }
}

TEST(BridgeRotationConsensus, SigmaIsNeverOverconfident) {
  // Mean squared angle against 3 sigma^2 (per-axis sigma) over many bridges, with and without shared
  // errors: when the pairs' errors come from their images (one error per image, as a network's would),
  // counting distinct images keeps the sigma honest; with independent pairs it is conservative.
  for (const bool shared_errors : {false, true}) {
    double squared_error = 0.0, squared_sigma = 0.0;
    for (unsigned seed = 1; seed <= 200; ++seed) {
      SyntheticBridge bridge = MakeBridge(4, shared_errors ? 0.0 : 5.0, 5.0, 0.0, seed);
      if (shared_errors) {
        std::mt19937 rng(1000 + seed);
        std::vector<Eigen::Matrix3d> error_of_image_a;
        for (int i = 0; i < 4; ++i)
          error_of_image_a.push_back(Perturb(Eigen::Matrix3d::Identity(), DegToRad(5.0), &rng));
        for (CrossPairRotation& pair : bridge.pairs) pair.b_from_a = pair.b_from_a * error_of_image_a[pair.image_a - 1];
      }
      const BridgeRotationConsensus consensus = CombineCrossPairRotations(bridge.pairs, {});
      squared_error += std::pow(GeodesicErrorDeg(consensus.b_from_a, bridge.b_from_a), 2);
      squared_sigma += 3.0 * std::pow(consensus.sigma_deg, 2);
    }
    EXPECT_LT(squared_error, 1.3 * squared_sigma) << (shared_errors ? "errors shared per image" : "independent");
    std::cout << (shared_errors ? "errors shared per image" : "independent pairs")
              << ": mean squared error / 3 sigma^2 = " << squared_error / squared_sigma << "\n";
  }
}

TEST(BridgeRotationConsensus, PairsThatDisagreeGiveALargeSigmaOrFewInliers) {
  // Every pair measured as "no rotation" with sigma 40 deg while the cameras face random directions:
  // the estimates scatter over SO(3).
  std::mt19937 rng(3);
  std::vector<CrossPairRotation> pairs;
  for (int k = 0; k < 16; ++k) {
    pairs.push_back({static_cast<ImageId>(k % 4 + 1), static_cast<ImageId>(k / 4 + 100),
                     ModelToModelRotation(RandomRotation(&rng), Eigen::Matrix3d::Identity(), RandomRotation(&rng)),
                     DegToRad(40.0), EdgeSource::kRotationPrior});
  }
  const BridgeRotationConsensus consensus = CombineCrossPairRotations(pairs, {});
  EXPECT_TRUE(consensus.sigma_deg > 20.0 || consensus.inlier_fraction() < 0.5)
      << consensus.sigma_deg << " " << consensus.inlier_fraction();
}

TEST(BridgeRotationConsensus, ManyPairsThroughOneImageCountOnce) {
  SyntheticBridge bridge = MakeBridge(6, 0.0, 10.0, 0.0, 4);
  std::vector<CrossPairRotation> through_one_image;
  for (const CrossPairRotation& pair : bridge.pairs) {
    if (pair.image_a == 1) through_one_image.push_back(pair);
  }
  const BridgeRotationConsensus consensus = CombineCrossPairRotations(through_one_image, {});
  EXPECT_EQ(consensus.num_images_a, 1);
  EXPECT_EQ(consensus.num_images_b, 6);
  EXPECT_NEAR(consensus.sigma_deg, 10.0, 1e-9);
}

TEST(BridgeRotationConsensus, CertainPairsOutweighUncertainOnes) {
  SyntheticBridge certain = MakeBridge(2, 0.5, 0.5, 0.0, 5);
  // Uncertain pairs biased by 25 deg (e.g. a network's guess), within their own 3 sigma.
  std::mt19937 rng(6);
  for (int k = 0; k < 8; ++k) {
    certain.pairs.push_back({static_cast<ImageId>(10 + k), static_cast<ImageId>(200 + k),
                             certain.b_from_a * RotationMatrixFromAngleAxis(Eigen::Vector3d(0, DegToRad(25.0), 0)),
                             DegToRad(40.0), EdgeSource::kRotationPrior});
  }
  const BridgeRotationConsensus consensus = CombineCrossPairRotations(certain.pairs, {});
  EXPECT_LT(GeodesicErrorDeg(consensus.b_from_a, certain.b_from_a), 1.0);
}

TEST(BridgeRotationConsensus, BadInputIsRefused) {
  EXPECT_THROW(CombineCrossPairRotations({}, {}), std::invalid_argument);
  CrossPairRotation pair{1, 2, Eigen::Matrix3d::Identity(), 0.0, EdgeSource::kRotationPrior};
  EXPECT_THROW(CombineCrossPairRotations({pair}, {}), std::invalid_argument);
  pair.sigma_rad = 0.1;
  pair.b_from_a = 2.0 * Eigen::Matrix3d::Identity();
  EXPECT_THROW(CombineCrossPairRotations({pair}, {}), std::invalid_argument);
  BridgeRotationConsensusOptions options;
  options.inlier_sigma_multiple = 0.0;
  EXPECT_THROW(options.Check(), std::invalid_argument);
}

}  // namespace
}  // namespace colmapx
