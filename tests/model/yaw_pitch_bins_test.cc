// The gravity-factored output: labels, sub-bin decoding and the rotation rebuilt from the three angles
// against the crop generator's ground truth, and the cascade's yaw_pitch_bins head.
#include "model/yaw_pitch_bins.h"

#include <random>

#include <gtest/gtest.h>

#include "common/units.h"
#include "model/network_input.h"
#include "model/panorama_pairs.h"
#include "model/quaternion_rows.h"
#include "model/rotation_network.h"
#include "model/rotation_training.h"
#include "tests/support/synthetic_crops.h"

namespace colmapx {
namespace {

torch::Tensor ViewsTensor(const CropView& view1, const CropView& view2) {
  return torch::tensor({view1.yaw_deg, view1.pitch_deg, view2.yaw_deg, view2.pitch_deg}, torch::kDouble).view({1, 4});
}

double WrappedDifferenceDeg(double a, double b) { return std::remainder(a - b, 360.0); }

TEST(YawPitchBins, LabelsDecodeToTheCropGeneratorsGroundTruthWithinHalfABin) {
  std::mt19937_64 random(3);
  for (const int bins : {72, 360}) {
    const double bin_deg = 360.0 / bins;
    for (const OverlapClass overlap : {OverlapClass::kLarge, OverlapClass::kSmall, OverlapClass::kNone}) {
      for (int k = 0; k < 30; ++k) {
        const auto [view1, view2] = SampleViewPair(overlap, 45.0, random);
        const torch::Tensor labels = YawPitchBinLabels(ViewsTensor(view1, view2), bins);
        // One-hot logits on the labels: the decoded angles are the bins' centres.
        const torch::Tensor logits = torch::zeros({1, 3, bins}).scatter_(2, labels.view({1, 3, 1}), 10.0);
        const torch::Tensor angles = DecodeYawPitchAnglesDeg(logits);
        EXPECT_LE(std::abs(WrappedDifferenceDeg(angles[0][0].item<double>(), view2.yaw_deg - view1.yaw_deg)),
                  bin_deg / 2 + 1e-9);
        EXPECT_LE(std::abs(angles[0][1].item<double>() - view1.pitch_deg), bin_deg / 2 + 1e-9);
        EXPECT_LE(std::abs(angles[0][2].item<double>() - view2.pitch_deg), bin_deg / 2 + 1e-9);
        // P2 Y(dyaw) P1^T against the generator's R2 R1^T of the two crops: three half-bin errors at most.
        const Eigen::Matrix3d truth =
            RelativeRotation(PanoramaCropCamFromWorld(DegToRad(view1.yaw_deg), DegToRad(view1.pitch_deg)),
                             PanoramaCropCamFromWorld(DegToRad(view2.yaw_deg), DegToRad(view2.pitch_deg)));
        EXPECT_LT(GeodesicErrorDeg(QuaternionOfRow(DecodeYawPitchBins(logits), 0), QuaternionFromRotationMatrix(truth)),
                  1.5 * bin_deg);
      }
    }
  }
}

TEST(YawPitchBins, ExactAnglesDecodeExactlyAndTheRefinementWrapsAround) {
  const int bins = 72;  // 5 deg
  // Two equal neighbouring bins decode to their common edge; the window wraps at +-180.
  torch::Tensor logits = torch::full({1, 3, bins}, -20.0);
  logits[0][0][40] = 5.0;
  logits[0][0][41] = 5.0;  // edge between 40 and 41: 41 * 5 - 180 = 25 deg
  logits[0][1][0] = 5.0;
  logits[0][1][bins - 1] = 5.0;  // the edge at -180 = 180
  logits[0][2][36] = 5.0;        // centre of bin 36: 2.5 deg
  const torch::Tensor angles = DecodeYawPitchAnglesDeg(logits);
  EXPECT_NEAR(angles[0][0].item<double>(), 25.0, 1e-6);
  EXPECT_NEAR(std::abs(WrappedDifferenceDeg(angles[0][1].item<double>(), 180.0)), 0.0, 1e-6);
  EXPECT_NEAR(angles[0][2].item<double>(), 2.5, 1e-6);
  // Bin edges of the labels: -180 is bin 0, 179 is the last bin, a yaw difference of +190 wraps to -170.
  const torch::Tensor edges = YawPitchBinLabels(torch::tensor({{0.0, -180.0, 190.0, 179.0}}), bins);
  EXPECT_EQ(edges[0][0].item<int64_t>(), 2);
  EXPECT_EQ(edges[0][1].item<int64_t>(), 0);
  EXPECT_EQ(edges[0][2].item<int64_t>(), bins - 1);
}

TEST(YawPitchBins, TheCascadesBinnedHeadOutputsLogitsAndDecodesToUnitQuaternions) {
  torch::manual_seed(0);
  RotationNetworkConfig config = testing::SmallCompactConfig();
  config.head = "yaw_pitch_bins";
  config.angle_bins = 36;
  RotationNetwork network(config);
  network->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor images1 = torch::randn({3, 3, 64, 64}), images2 = torch::randn({3, 3, 64, 64});
  const torch::Tensor logits = network->ForwardOutput(images1, images2);
  EXPECT_EQ(logits.sizes(), torch::IntArrayRef({3, 3, 36}));
  const torch::Tensor q = network(images1, images2);
  EXPECT_EQ(q.sizes(), torch::IntArrayRef({3, 4}));
  EXPECT_TRUE(torch::allclose(q.norm(2, 1), torch::ones({3}), 1e-5, 1e-5));
  EXPECT_TRUE(torch::allclose(q, DecodeYawPitchBins(logits)));
  // The config round-trips through the sidecar's JSON, and a bad head is named.
  EXPECT_EQ(RotationNetworkConfig::FromJson(config.ToJson()).head, "yaw_pitch_bins");
  config.head = "euler";
  EXPECT_THROW(
      {
        try {
          config.Check();
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("euler"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
}

// Gaussian targets make the loss ordinal: with one-hot bins a prediction one bin off costs as much as one
// half a turn off; with sigma 10 degrees it costs less, and the loss is least for the true bin. With the
// angles at bin centres, a tiny sigma is the one-hot loss.
TEST(YawPitchBins, GaussianTargetsCostLessForANearMissThanForAFarOne) {
  const int bins = 72;
  const torch::Tensor views = ViewsTensor(CropView{10.0, 2.5}, CropView{62.5, -7.5});
  const torch::Tensor labels = YawPitchBinLabels(views, bins);
  const auto peaked_at = [&](int64_t shift) {
    const torch::Tensor at = torch::remainder(labels + shift, bins).view({1, 3, 1});
    return torch::zeros({1, 3, bins}).scatter_(2, at, 8.0);
  };
  const auto loss = [&](int64_t shift, double sigma) {
    return YawPitchBinsLoss(peaked_at(shift), views, sigma).item<double>();
  };
  EXPECT_NEAR(loss(1, 0), loss(36, 0), 1e-5);
  EXPECT_LT(loss(0, 10.0), loss(1, 10.0));
  EXPECT_LT(loss(1, 10.0), loss(3, 10.0));
  EXPECT_LT(loss(3, 10.0), loss(36, 10.0));
  for (const int64_t shift : {0, 1, 36}) EXPECT_NEAR(loss(shift, 0.01), loss(shift, 0), 1e-4) << shift;
}

TEST(YawPitchBins, TheCascadeWithBinsLearnsAFewPairs) {
  torch::manual_seed(0);
  const PairDataset data = testing::SyntheticCropPairs(8, 64, 2);
  RotationNetworkConfig config = testing::SmallCompactConfig();
  config.head = "yaw_pitch_bins";
  config.angle_bins = 72;
  RotationNetwork network(config);
  TrainingOptions options;
  options.batch_size = 8;
  options.steps = 60;
  options.learning_rate = 1e-3;
  options.swap_augmentation = false;
  CascadedAttentionTrainee trainee(network);
  torch::Tensor first_loss;
  {
    torch::NoGradGuard no_grad;
    network->eval();
    first_loss = trainee.Loss(NormalizeForNetwork(data.images1), NormalizeForNetwork(data.images2), data.cam2_from_cam1,
                              data.views_deg);
  }
  const TrainingResult result = TrainNetwork(trainee, data, PairDataset(), options);
  EXPECT_LT(result.last_train_loss, 0.5 * first_loss.item<double>());
}

}  // namespace
}  // namespace colmapx
