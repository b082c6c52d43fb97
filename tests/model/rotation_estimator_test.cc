// The estimator embeds each image once and reports symmetric estimates.
#include <filesystem>

#include <gtest/gtest.h>

#include "model/panorama_crops.h"
#include "model/panorama_pairs.h"
#include "model/rotation_estimator.h"
#include "model/rotation_weights.h"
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

}  // namespace
}  // namespace colmapx
