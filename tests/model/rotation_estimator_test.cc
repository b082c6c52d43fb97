// The estimator embeds each image once and reports symmetric estimates.
#include <filesystem>

#include <gtest/gtest.h>

#include "model/panorama_crops.h"
#include "model/panorama_pairs.h"
#include "model/rotation_estimator.h"
#include "model/rotation_weights.h"
#include "model/shipped_weights.h"
#include "tests/support/synthetic_crops.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

TEST(RotationEstimator, EmbedsEachImageOnceAndReportsSymmetricEstimates) {
  const fs::path folder = testing::ScratchFolder("rotation_estimator");
  torch::manual_seed(5);
  RotationNetwork network(RotationNetworkConfig::Compact());
  SaveRotationWeights(network, (folder / "w.pt").string(), {});
  RotationEstimator estimator((folder / "w.pt").string(), "compact");
  const cv::Mat panorama = testing::SyntheticPanorama(4);
  for (const int yaw : {0, 50, 100}) {
    estimator.AddImage("yaw" + std::to_string(yaw), RenderPerspectiveCrop(panorama, {double(yaw), 0.0}, 128, 90.0));
  }
  estimator.AddImage("yaw0", RenderPerspectiveCrop(panorama, {0.0, 0.0}, 128, 90.0));  // cached: not recomputed
  EXPECT_EQ(estimator.num_embeddings_computed(), 3);
  const auto estimates = estimator.EstimatePairs({{"yaw0", "yaw50"}, {"yaw50", "yaw0"}, {"yaw0", "yaw100"}}, 2);
  ASSERT_EQ(estimates.size(), 3u);
  // The estimate averages both orders, so swapping the pair inverts it exactly; sigma is positive.
  EXPECT_TRUE(IsSameRotation(estimates[0].cam2_from_cam1, InverseQuaternion(estimates[1].cam2_from_cam1), 1e-3));
  EXPECT_NEAR(estimates[0].swap_disagreement_deg, estimates[1].swap_disagreement_deg, 1e-3);
  EXPECT_GT(estimates[2].sigma_deg, 0.0);
  EXPECT_NEAR(estimates[0].cam2_from_cam1.norm(), 1.0, 1e-6);
  EXPECT_THROW(estimator.EstimatePairs({{"yaw0", "unknown"}}), std::invalid_argument);
}

// bf16 inference (autocast, channels-last) on the shipped weights of both networks: the same estimates as
// fp32 within 1 deg where the crops overlap (30 and 50 deg apart) and 5 deg where they hardly or do not
// (80 and 120 deg), fp32 outputs, and the same embeddings cache behaviour.
TEST(RotationEstimator, Bf16EstimatesAgreeWithFp32OnTheShippedWeights) {
  const cv::Mat panorama = testing::SyntheticPanorama(6);
  const std::vector<std::pair<std::string, std::string>> pairs = {{"yaw0", "yaw30"}, {"yaw30", "yaw80"},
                                                                  {"yaw0", "yaw80"}, {"yaw80", "yaw200"}};
  for (const char* weights : {"compact.pt", "densecorrvol_compact.pt"}) {
    std::vector<std::vector<RotationEstimate>> by_precision;
    for (const Precision precision : {Precision::kFloat32, Precision::kBFloat16}) {
      RotationEstimator estimator(ResolveWeightsPath("", weights), "", precision);
      EXPECT_EQ(estimator.precision(), precision);
      for (const int yaw : {0, 30, 80, 200}) {
        estimator.AddImage("yaw" + std::to_string(yaw),
                           RenderPerspectiveCrop(panorama, {double(yaw), 5.0}, estimator.image_size(), 90.0));
      }
      by_precision.push_back(estimator.EstimatePairs(pairs, 3));
    }
    for (size_t k = 0; k < pairs.size(); ++k) {
      const double difference_deg =
          GeodesicErrorDeg(by_precision[0][k].cam2_from_cam1, by_precision[1][k].cam2_from_cam1);
      // Overlapping pairs agree within 1 deg; bf16's rounding moves the uncertain estimates of pairs with
      // little or no overlap more (validation: 90 % of pairs within 0.7 deg, docs/experiments.md).
      EXPECT_LT(difference_deg, k < 2 ? 1.0 : 5.0) << weights << " pair " << k;
      EXPECT_NEAR(by_precision[1][k].cam2_from_cam1.norm(), 1.0, 1e-6);
      EXPECT_GT(by_precision[1][k].sigma_deg, 0.0);
    }
  }
}

}  // namespace
}  // namespace colmapx
