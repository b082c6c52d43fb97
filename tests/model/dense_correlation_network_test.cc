// The DenseCorrVol baseline: Cai et al.'s shapes, labels and decoding against the crop geometry, the
// weights format, and that it learns (a few pairs) through the shared training loop.
#include "model/dense_correlation_network.h"

#include <random>

#include <gtest/gtest.h>

#include "model/network_input.h"
#include "model/panorama_crops.h"
#include "model/panorama_pairs.h"
#include "model/parameter_transfer.h"
#include "model/quaternion_rows.h"
#include "model/rotation_estimator.h"
#include "model/rotation_training.h"
#include "model/rotation_weights.h"
#include "tests/support/synthetic_crops.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

using testing::CountParameters;

TEST(DenseCorrVol, PaperPresetHasCaisShapes) {
  torch::manual_seed(0);
  DenseCorrVolNetwork network(DenseCorrVolConfig::Paper());
  // Reference notes, section 4.2: about 1.80 M parameters per head (in 1024 x 32 x 32, flatten 1024).
  EXPECT_NEAR(CountParameters(*network->pitch1) / 1e6, 1.80, 0.02);
  EXPECT_EQ(network->pitch1->hidden->options.in_features(), 1024);
  network->eval();
  torch::NoGradGuard no_grad;
  EXPECT_EQ(network(torch::randn({2, 3, 128, 128}), torch::randn({2, 3, 128, 128})).sizes(),
            torch::IntArrayRef({2, 3, 360}));
}

TEST(DenseCorrVol, WeightsRoundTripAndAreNotTakenForTheRotationNetwork) {
  torch::manual_seed(1);
  DenseCorrVolNetwork network(DenseCorrVolConfig::Compact());
  const std::string path = (testing::ScratchFolder("densecorrvol_weights") / "dcv.pt").string();
  SaveDenseCorrVolWeights(network, path, {{"training_command", "test"}});
  LoadedDenseCorrVol loaded = LoadDenseCorrVolWeights(path);
  network->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor a = torch::randn({1, 3, 128, 128}), b = torch::randn({1, 3, 128, 128});
  EXPECT_TRUE(torch::equal(network(a, b), loaded.network(a, b)));
  try {
    LoadRotationWeights(path);
    FAIL() << "DenseCorrVol weights loaded as a rotation network";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("dcv.pt.json: not a colmap-extended rotation network"), std::string::npos)
        << error.what();
  }
}

TEST(DenseCorrVol, TrainingLoopFitsAFewPairs) {
  torch::manual_seed(2);
  torch::set_num_threads(1);
  const PairDataset data = testing::SyntheticCropPairs(4, 64, 11);
  DenseCorrVolConfig config = DenseCorrVolConfig::Compact();
  config.backbone.image_size = 64;  // 4 x 4 features: a 16-channel volume
  DenseCorrVolTrainee model{DenseCorrVolNetwork(config)};
  TrainingOptions options;
  options.steps = 60;
  options.batch_size = 4;
  options.learning_rate = 1e-3;
  options.swap_augmentation = false;
  const double before = model
                            .Loss(NormalizeForNetwork(data.images1), NormalizeForNetwork(data.images2),
                                  data.cam2_from_cam1, data.views_deg)
                            .item<double>();
  TrainNetwork(model, data, PairDataset(), options);
  model.Module().train();
  const double after = model
                           .Loss(NormalizeForNetwork(data.images1), NormalizeForNetwork(data.images2),
                                 data.cam2_from_cam1, data.views_deg)
                           .item<double>();
  // Three 360-way cross-entropies start near 3 ln 360 = 17.7; memorizing 4 pairs drives them far down.
  EXPECT_GT(before, 14.0);
  EXPECT_LT(after, 0.5 * before);
}

// The SfM side runs DenseCorrVol weights through the same RotationEstimator: backbone features cached per
// image, correlation volume and heads per pair, both orders. Its numbers must be the network's own.
TEST(DenseCorrVol, RotationEstimatorRunsItFromCachedFeatures) {
  torch::manual_seed(3);
  torch::set_num_threads(1);
  DenseCorrVolNetwork network(DenseCorrVolConfig::Compact());
  const std::string path = (testing::ScratchFolder("densecorrvol_estimator") / "dcv.pt").string();
  SaveDenseCorrVolWeights(network, path, {});
  network->eval();
  RotationEstimator estimator(path);
  EXPECT_EQ(estimator.image_size(), 128);
  EXPECT_EQ(estimator.weights_id().rfind("densecorrvol-compact:", 0), 0u) << estimator.weights_id();

  const cv::Mat panorama = testing::SyntheticPanorama(6);
  const std::vector<CropView> views = {{0.0, 0.0}, {60.0, 10.0}, {150.0, -20.0}};
  std::vector<torch::Tensor> inputs;
  for (size_t k = 0; k < views.size(); ++k) {
    const cv::Mat crop = RenderPerspectiveCrop(panorama, views[k], 128, 90.0);
    estimator.AddImage("v" + std::to_string(k), crop);
    inputs.push_back(NormalizeForNetwork(RgbTensorFromImage(crop).unsqueeze(0)));
  }
  const auto estimates = estimator.EstimatePairs({{"v0", "v1"}, {"v1", "v2"}, {"v2", "v0"}}, 2);
  ASSERT_EQ(estimates.size(), 3u);
  torch::NoGradGuard no_grad;
  const std::vector<std::pair<int, int>> pairs = {{0, 1}, {1, 2}, {2, 0}};
  for (size_t k = 0; k < pairs.size(); ++k) {
    const torch::Tensor a = inputs[pairs[k].first], b = inputs[pairs[k].second];
    // Embed + PairLogits is the network's forward (one Siamese pass over both images).
    EXPECT_TRUE(torch::allclose(network->PairLogits(network->Embed(a), network->Embed(b)), network(a, b), 1e-4, 1e-4));
    const QuaternionWxyz forward = QuaternionOfRow(DecodeYawPitchBins(network(a, b)), 0);
    const QuaternionWxyz backward_inverse = InverseQuaternion(QuaternionOfRow(DecodeYawPitchBins(network(b, a)), 0));
    const double disagreement = GeodesicErrorDeg(forward, backward_inverse);
    EXPECT_NEAR(estimates[k].swap_disagreement_deg, disagreement, 1e-3) << "pair " << k;
    EXPECT_NEAR(GeodesicErrorDeg(estimates[k].cam2_from_cam1, forward), disagreement / 2.0, 1e-3) << "pair " << k;
    EXPECT_GT(estimates[k].sigma_deg, 0.0);
  }
}

// rotation_model_trainer --init_backbone_weights: DenseCorrVol's trained backbone starts the cascaded
// network's; the two differ only in the output convolution's width (32 vs 96 channels).
TEST(DenseCorrVol, BackboneTransfersToTheCascadedNetworkButTheOutputConvolution) {
  torch::manual_seed(4);
  DenseCorrVolNetwork source(DenseCorrVolConfig::Compact());
  RotationNetwork target(RotationNetworkConfig::Compact());
  const TransferCount count = CopyMatchingTensors(*source->backbone, *target->backbone);
  EXPECT_GT(count.copied, 20);
  EXPECT_GT(count.skipped, 0);
  const auto source_parameters = source->backbone->named_parameters();
  for (const auto& item : target->backbone->named_parameters()) {
    const bool output_convolution = item.key().rfind("outconv.", 0) == 0;
    EXPECT_EQ(torch::equal(item.value(), source_parameters[item.key()]), !output_convolution) << item.key();
  }
  // The strict whole-module copy refuses the mismatch and names the tensor.
  try {
    CopyParametersAndBuffers(*source->backbone, *target->backbone);
    FAIL() << "copied a backbone of another width";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("outconv."), std::string::npos) << error.what();
  }
}

TEST(DenseCorrVol, ConfigCheckRefusesHeadsThatCannotBeBuilt) {
  DenseCorrVolConfig config = DenseCorrVolConfig::Compact();
  EXPECT_NO_THROW(config.Check());
  config.angle_bins = 1;
  EXPECT_THROW(config.Check(), std::invalid_argument);
  config = DenseCorrVolConfig::Compact();
  config.backbone.image_size = 100;  // not a multiple of 16
  EXPECT_THROW(DenseCorrVolNetwork{config}, std::invalid_argument);
}

}  // namespace
}  // namespace colmapx
