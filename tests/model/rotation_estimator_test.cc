// The estimator embeds each image once and reports symmetric estimates.
#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "common/rotation_conventions.h"
#include "model/crop_manhattan_frame.h"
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

// With the Manhattan snap (the shipped weights), the network's estimate is kept beside the snapped one and
// equals what the estimator gives without the snap; a snapped estimate is the candidate of the two crops'
// frames nearest to it, within the cap; the rest are the network's. The snap is enabled before the first
// image or not at all.
TEST(RotationEstimator, ManhattanSnapMovesEstimatesOntoTheCropsFramesAndKeepsTheNetworks) {
  RotationEstimator plain(ResolveWeightsPath(""));
  RotationEstimator snapping(ResolveWeightsPath(""));
  EXPECT_THROW(snapping.EnableManhattanSnap(0.0), std::invalid_argument);
  snapping.EnableManhattanSnap(1e6);  // only the 45 deg cap
  const cv::Mat room = testing::BoxRoomPanorama();
  const std::vector<CropView> views = {{0, 0}, {25, 10}, {-30, -10}, {140, 5}, {-120, 15}, {80, -20}};
  std::vector<std::pair<std::string, std::string>> pairs;
  for (size_t k = 0; k < views.size(); ++k) {
    const cv::Mat crop = RenderPerspectiveCrop(room, views[k], 128, 90.0);
    plain.AddImage(std::to_string(k), crop);
    snapping.AddImage(std::to_string(k), crop);
    for (size_t j = 0; j < k; ++j) pairs.emplace_back(std::to_string(j), std::to_string(k));
  }
  EXPECT_THROW(snapping.EnableManhattanSnap(5.0), std::logic_error);
  const std::vector<RotationEstimate> expected = plain.EstimatePairs(pairs);
  const std::vector<RotationEstimate> estimates = snapping.EstimatePairs(pairs);
  int num_snapped = 0;
  for (size_t p = 0; p < pairs.size(); ++p) {
    EXPECT_TRUE(IsSameRotation(estimates[p].network_cam2_from_cam1, expected[p].cam2_from_cam1, 1e-3));
    EXPECT_EQ(estimates[p].sigma_deg, expected[p].sigma_deg);
    const Eigen::Matrix3d network_estimate = RotationMatrixFromQuaternion(expected[p].cam2_from_cam1);
    const auto frame = [&](const std::string& key) {
      return CropManhattanFrame(RenderPerspectiveCrop(room, views[std::stoi(key)], 128, 90.0), 90.0,
                                CropManhattanFrameOptions());
    };
    const std::optional<ManhattanSnap> snap =
        SnapToManhattanFrames(network_estimate, frame(pairs[p].first), frame(pairs[p].second));
    ASSERT_TRUE(snap);
    const bool within_cap = snap->angle_to_estimate_deg <= kMaxManhattanSnapDeg;
    EXPECT_EQ(estimates[p].snapped_to_manhattan_frames, within_cap);
    const Eigen::Matrix3d expected_rotation = within_cap ? snap->cam2_from_cam1 : network_estimate;
    EXPECT_LT(GeodesicErrorDeg(RotationMatrixFromQuaternion(estimates[p].cam2_from_cam1), expected_rotation), 1e-4);
    num_snapped += within_cap;
  }
  EXPECT_GT(num_snapped, 0);
}

// With the sidecar's mirror_ensemble, mirroring both crops mirrors the estimate (the four members are the
// same ones, mirrored), each image counts as embedded once, and the estimate lies between the plain
// estimates of the crops and of the mirrored crops (mirrored back). A sigma calibration fitted without the
// ensemble is not applied to it; a mirror_ensemble that is not a boolean is a named error.
TEST(RotationEstimator, MirrorEnsembleMirrorsWithTheCropsAndJoinsBothEstimates) {
  const fs::path folder = testing::ScratchFolder("rotation_estimator_mirror_ensemble");
  torch::manual_seed(7);
  RotationNetwork network(RotationNetworkConfig::Compact());
  SaveRotationWeights(network, (folder / "plain.pt").string(), {});
  nlohmann::json sidecar = ReadWeightsSidecar(SidecarPath((folder / "plain.pt").string())).json;
  sidecar["mirror_ensemble"] = true;
  sidecar["sigma_calibration"] = {{"scale", 2.0}, {"offset_deg", 1.0}, {"calibrated", true}, {"mirror_ensemble", true}};
  fs::copy_file(folder / "plain.pt", folder / "mirror.pt");
  WriteRotationSidecar((folder / "mirror.pt").string(), sidecar);

  const cv::Mat panorama = testing::SyntheticPanorama(3);
  const auto add_crops = [&](RotationEstimator& estimator) {
    for (const int yaw : {0, 60, 150}) {
      const cv::Mat crop = RenderPerspectiveCrop(panorama, {double(yaw), 10.0}, 128, 90.0);
      cv::Mat mirrored;
      cv::flip(crop, mirrored, 1);
      estimator.AddImage("yaw" + std::to_string(yaw), crop);
      estimator.AddImage("mirrored" + std::to_string(yaw), mirrored);
    }
  };
  const std::vector<std::pair<std::string, std::string>> pairs = {
      {"yaw0", "yaw60"}, {"yaw60", "yaw150"}, {"mirrored0", "mirrored60"}, {"mirrored60", "mirrored150"}};
  RotationEstimator plain((folder / "plain.pt").string()), mirror((folder / "mirror.pt").string());
  add_crops(plain);
  add_crops(mirror);
  EXPECT_EQ(mirror.num_embeddings_computed(), 6);
  EXPECT_TRUE(mirror.calibration().calibrated);
  const std::vector<RotationEstimate> by_plain = plain.EstimatePairs(pairs), by_mirror = mirror.EstimatePairs(pairs);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_TRUE(IsSameRotation(by_mirror[k].cam2_from_cam1, MirroredPairRotation(by_mirror[k + 2].cam2_from_cam1),
                               1e-3))
        << "pair " << k;
    EXPECT_NEAR(by_mirror[k].swap_disagreement_deg, by_mirror[k + 2].swap_disagreement_deg, 1e-3);
    EXPECT_NEAR(by_mirror[k].sigma_deg, 2.0 * (by_mirror[k].swap_disagreement_deg + 1.0), 1e-9);
    const QuaternionWxyz& crops = by_plain[k].cam2_from_cam1;
    const QuaternionWxyz mirrored_back = MirroredPairRotation(by_plain[k + 2].cam2_from_cam1);
    const double apart_deg = GeodesicErrorDeg(crops, mirrored_back);
    ASSERT_GT(apart_deg, 1e-2) << "an untrained network should not be mirror-symmetric";
    EXPECT_LE(GeodesicErrorDeg(by_mirror[k].cam2_from_cam1, crops), apart_deg + 1e-6) << "pair " << k;
    EXPECT_LE(GeodesicErrorDeg(by_mirror[k].cam2_from_cam1, mirrored_back), apart_deg + 1e-6) << "pair " << k;
    EXPECT_GE(by_mirror[k].swap_disagreement_deg, 0.5 * apart_deg - 1e-6) << "pair " << k;
  }

  sidecar["sigma_calibration"]["mirror_ensemble"] = false;
  WriteRotationSidecar((folder / "mirror.pt").string(), sidecar);
  EXPECT_FALSE(RotationEstimator((folder / "mirror.pt").string()).calibration().calibrated);
  sidecar["mirror_ensemble"] = "yes";
  WriteRotationSidecar((folder / "mirror.pt").string(), sidecar);
  testing::ExpectErrorMentions([&] { RotationEstimator((folder / "mirror.pt").string()); },
                               {"mirror.pt.json", "mirror_ensemble must be true or false"});
}

// With an overlap specialist named in the sidecar, each pair whose estimate turns by at most its angle gets
// the specialist's estimate and sigma, every other pair the generalist's, exactly as each network alone gives
// them. The shipped weights of both networks (the cascade as generalist), the angle between the generalist's
// estimated angles so that both branches run.
TEST(RotationEstimator, PairsItFindsOverlappingGetTheOverlapSpecialistsEstimate) {
  const fs::path folder = testing::ScratchFolder("rotation_estimator_overlap_specialist");
  for (const auto& [shipped, copy] : std::vector<std::pair<std::string, std::string>>{
           {"compact.pt", "generalist.pt"}, {"densecorrvol_compact.pt", "specialist.pt"}}) {
    const std::string path = ResolveWeightsPath("", shipped);
    nlohmann::json sidecar = ReadWeightsSidecar(SidecarPath(path)).json;
    sidecar.erase("overlap_specialist");
    fs::copy_file(path, folder / copy);
    WriteRotationSidecar((folder / copy).string(), sidecar);
  }
  const cv::Mat panorama = testing::SyntheticPanorama(4);
  const std::vector<std::pair<std::string, std::string>> pairs = {{"yaw0", "yaw40"},  {"yaw40", "yaw90"},
                                                                  {"yaw0", "yaw150"}, {"yaw90", "yaw250"},
                                                                  {"yaw150", "yaw0"}, {"yaw250", "yaw40"}};
  const auto estimate = [&](const fs::path& weights) {
    RotationEstimator estimator(weights.string());
    for (const int yaw : {0, 40, 90, 150, 250}) {
      estimator.AddImage("yaw" + std::to_string(yaw), RenderPerspectiveCrop(panorama, {double(yaw), 0.0}, 128, 90.0));
    }
    return estimator.EstimatePairs(pairs, 4);
  };
  const std::vector<RotationEstimate> generalist = estimate(folder / "generalist.pt");
  const std::vector<RotationEstimate> specialist = estimate(folder / "specialist.pt");
  std::vector<double> angles;
  for (const RotationEstimate& e : generalist)
    angles.push_back(RotationAngleDeg(RotationMatrixFromQuaternion(e.cam2_from_cam1)));
  std::vector<double> sorted = angles;
  std::sort(sorted.begin(), sorted.end());
  ASSERT_GT(sorted[3] - sorted[2], 1e-3) << "the generalist's estimates must turn by different angles";
  const double max_angle_deg = 0.5 * (sorted[2] + sorted[3]);

  fs::copy_file(folder / "generalist.pt", folder / "routed.pt");
  nlohmann::json sidecar = ReadWeightsSidecar(SidecarPath((folder / "generalist.pt").string())).json;
  sidecar["overlap_specialist"] = {{"weights", "specialist.pt"}, {"max_predicted_angle_deg", max_angle_deg}};
  WriteRotationSidecar((folder / "routed.pt").string(), sidecar);
  RotationEstimator routed_estimator((folder / "routed.pt").string());
  ASSERT_NE(routed_estimator.overlap_specialist(), nullptr);
  EXPECT_NE(routed_estimator.weights_id().find("+overlap:densecorrvol-compact:"), std::string::npos)
      << routed_estimator.weights_id();
  const std::vector<RotationEstimate> routed = estimate(folder / "routed.pt");
  for (size_t k = 0; k < pairs.size(); ++k) {
    const bool to_specialist = angles[k] <= max_angle_deg;
    const RotationEstimate& expected = to_specialist ? specialist[k] : generalist[k];
    EXPECT_EQ(routed[k].from_overlap_specialist, to_specialist) << "pair " << k;
    EXPECT_TRUE(IsSameRotation(routed[k].cam2_from_cam1, expected.cam2_from_cam1, 1e-4)) << "pair " << k;
    EXPECT_NEAR(routed[k].sigma_deg, expected.sigma_deg, 1e-4) << "pair " << k;
  }

  // A specialist that is missing, or that names one of its own, is a named error.
  sidecar["overlap_specialist"]["weights"] = "gone.pt";
  WriteRotationSidecar((folder / "routed.pt").string(), sidecar);
  testing::ExpectErrorMentions([&] { RotationEstimator((folder / "routed.pt").string()); },
                               {"routed.pt.json", "gone.pt", "missing"});
  sidecar["overlap_specialist"]["weights"] = "routed.pt";
  WriteRotationSidecar((folder / "routed.pt").string(), sidecar);
  testing::ExpectErrorMentions([&] { RotationEstimator((folder / "routed.pt").string()); },
                               {"names a specialist of its own"});
}

// bf16 inference (autocast, channels-last) on the shipped weights of both networks: the same estimates as
// fp32 within 1 deg where the crops overlap (30 and 50 deg apart) and 5 deg where they hardly or do not
// (80 and 120 deg), fp32 outputs, and the same embeddings cache behaviour.
TEST(RotationEstimator, Bf16EstimatesAgreeWithFp32OnTheShippedWeights) {
  const cv::Mat panorama = testing::SyntheticPanorama(6);
  const std::vector<std::pair<std::string, std::string>> pairs = {
      {"yaw0", "yaw30"}, {"yaw30", "yaw80"}, {"yaw0", "yaw80"}, {"yaw80", "yaw200"}};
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
