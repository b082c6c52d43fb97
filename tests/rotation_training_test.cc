// Training, evaluation and inference on real crops: resuming from a checkpoint continues exactly, the
// evaluator's table matches a hand-computed example, the sigma calibration recovers a known error model,
// SIFT + RANSAC recovers the rotation of an overlapping pair, and the estimator embeds each image once.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "model/network_input.h"
#include "model/panorama_crops.h"
#include "model/panorama_pairs.h"
#include "model/rotation_calibration.h"
#include "model/rotation_estimator.h"
#include "model/rotation_evaluation.h"
#include "model/rotation_training.h"
#include "model/rotation_weights.h"
#include "model/sift_rotation_baseline.h"
#include "tests/synthetic_crops.h"
#include "tests/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

TEST(RotationTraining, ResumingFromACheckpointContinuesExactly) {
  const fs::path folder = testing::ScratchFolder("training_resume");
  const PairDataset data = testing::SyntheticCropPairs(12, 64, 1);
  TrainingOptions options;
  options.batch_size = 4;
  options.steps = 6;
  options.checkpoint_every = 3;
  torch::manual_seed(0);
  RotationNetwork straight(testing::SmallCompactConfig());
  TrainRotationNetwork(straight, data, PairDataset(), options);

  torch::manual_seed(0);
  RotationNetwork interrupted(testing::SmallCompactConfig());
  options.checkpoint_dir = (folder / "checkpoints").string();
  options.steps = 3;
  TrainRotationNetwork(interrupted, data, PairDataset(), options);
  torch::manual_seed(99);  // a fresh process: different initialization, replaced by the checkpoint
  RotationNetwork resumed(testing::SmallCompactConfig());
  options.steps = 6;
  const TrainingResult result = TrainRotationNetwork(resumed, data, PairDataset(), options);
  EXPECT_EQ(result.first_step, 3);
  const auto expected = straight->named_parameters();
  for (const auto& parameter : resumed->named_parameters()) {
    EXPECT_TRUE(torch::allclose(parameter.value(), expected[parameter.key()], 1e-6, 1e-7)) << parameter.key();
  }
  EXPECT_TRUE(fs::exists(folder / "checkpoints/log.csv"));
}

TEST(RotationEvaluation, TableMatchesAHandComputedExample) {
  const std::vector<EvaluatedPair> pairs = {
      {OverlapClass::kLarge, true, 1.0}, {OverlapClass::kLarge, true, 3.0}, {OverlapClass::kLarge, true, 20.0},
      {OverlapClass::kNone, true, 100.0}, {OverlapClass::kNone, false, 0.0}};
  const std::vector<ErrorTableRow> rows = SummarizeErrors("m", pairs);
  ASSERT_EQ(rows.size(), 3u);  // Large, None, all (no Small pairs)
  EXPECT_EQ(rows[0].overlap, "Large");
  EXPECT_DOUBLE_EQ(rows[0].mean_deg, 8.0);
  EXPECT_DOUBLE_EQ(rows[0].median_deg, 3.0);
  EXPECT_NEAR(rows[0].percent_within_10_deg, 200.0 / 3.0, 1e-12);
  EXPECT_EQ(rows[1].num_pairs, 2);
  EXPECT_EQ(rows[1].num_estimated, 1);
  EXPECT_DOUBLE_EQ(rows[1].median_deg, 100.0);
  EXPECT_EQ(rows[2].overlap, "all");
  EXPECT_DOUBLE_EQ(rows[2].median_deg, 11.5);  // 1, 3, 20, 100
  EXPECT_DOUBLE_EQ(rows[2].mean_deg, 31.0);
  EXPECT_DOUBLE_EQ(rows[2].percent_within_10_deg, 50.0);
  EXPECT_NE(ErrorTableMarkdown(rows).find("| m | all | 5 | 80.0% | 31.00 | 11.50 | 50.0 |"), std::string::npos)
      << ErrorTableMarkdown(rows);
}

TEST(RotationCalibration, FittedSigmaMatchesObservedErrorsOfAKnownModel) {
  // Errors whose per-axis sigma is 0.5 * (d + 2): the fit must recover a flat reliability curve.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  std::vector<double> d, e;
  for (int k = 0; k < 4000; ++k) {
    const double disagreement = 20.0 * k / 4000.0, sigma = 0.5 * (disagreement + 2.0);
    d.push_back(disagreement);
    e.push_back(Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).norm() * sigma);
  }
  const SigmaCalibration calibration = FitSigmaCalibration(d, e);
  for (const ReliabilityBin& bin : ReliabilityCurve(calibration, d, e)) {
    EXPECT_NEAR(bin.observed_median_error_deg / bin.predicted_median_error_deg, 1.0, 0.15);
  }
  EXPECT_NEAR(calibration.SigmaDeg(10.0), 6.0, 1.0);
}

TEST(SiftBaseline, RecoversTheRotationOfAnOverlappingPairAndFailsOnBlankImages) {
  const cv::Mat panorama = testing::SyntheticPanorama(3, 1024);
  const CropView v1{10.0, 5.0}, v2{35.0, -5.0};
  const int size = 256;
  const SiftRotationEstimate estimate = EstimateRotationWithSift(RenderPerspectiveCrop(panorama, v1, size, 90.0),
                                                                 RenderPerspectiveCrop(panorama, v2, size, 90.0),
                                                                 CropFocalLengthPx(size, 90.0));
  ASSERT_TRUE(estimate.has_estimate);
  EXPECT_LT(GeodesicErrorDeg(estimate.cam2_from_cam1, CropPairRotation(v1, v2)), 1.0);
  const cv::Mat blank(size, size, CV_8UC3, cv::Scalar(90, 90, 90));
  EXPECT_FALSE(EstimateRotationWithSift(blank, blank, CropFocalLengthPx(size, 90.0)).has_estimate);
}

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
