// Training resumes from a checkpoint exactly where it stopped; the learning-rate schedule; bf16 autocast
// and channels-last against fp32.
#include <cmath>
#include <filesystem>
#include <numeric>

#include <gtest/gtest.h>

#include "model/mixed_precision.h"
#include "model/network_input.h"
#include "model/quaternion_loss.h"
#include "model/rotation_training.h"
#include "model/rotation_weights.h"
#include "tests/support/synthetic_crops.h"
#include "tests/support/test_support.h"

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

TEST(RotationTraining, NonePairsAreThoseTurnedByMoreThanNinetyDegrees) {
  std::vector<float> rows;
  for (const double angle_deg : {30.0, 89.0, 91.0, 179.0}) {
    const double half = angle_deg * M_PI / 360.0;
    rows.insert(rows.end(), {static_cast<float>(std::cos(half)), 0.f, static_cast<float>(std::sin(half)), 0.f});
  }
  const torch::Tensor q = torch::tensor(rows).view({4, 4});
  const torch::Tensor expected = torch::tensor({false, false, true, true});
  EXPECT_TRUE(torch::equal(IsNoneOverlap(q), expected));
  EXPECT_TRUE(torch::equal(IsNoneOverlap(-q), expected));  // q and -q are one rotation
}

TEST(RotationTraining, LearningRateWarmsUpStaysFlatThenDecays) {
  TrainingOptions options;
  options.learning_rate = 1e-3;
  options.steps = 101;
  options.warmup_steps = 10;
  options.decay_start_fraction = 0.5;
  options.final_lr_fraction = 0.01;
  EXPECT_DOUBLE_EQ(LearningRateAt(options, 0), 1e-4);
  EXPECT_DOUBLE_EQ(LearningRateAt(options, 9), 1e-3);
  EXPECT_DOUBLE_EQ(LearningRateAt(options, 30), 1e-3);
  EXPECT_DOUBLE_EQ(LearningRateAt(options, 50), 1e-3);  // decay starts at 50.5
  EXPECT_NEAR(LearningRateAt(options, 75), 1e-3 * (1 - 0.99 * 24.5 / 49.5), 1e-12);
  EXPECT_NEAR(LearningRateAt(options, 100), 1e-5, 1e-15);
  // The defaults: constant; final_lr_fraction alone decays linearly from step 0 (the earlier schedule).
  TrainingOptions linear;
  linear.steps = 11;
  EXPECT_DOUBLE_EQ(LearningRateAt(linear, 10), linear.learning_rate);
  linear.final_lr_fraction = 0.5;
  EXPECT_DOUBLE_EQ(LearningRateAt(linear, 5), 0.75 * linear.learning_rate);
  options.precision = "fp16";
  testing::ExpectErrorMentions([&] { options.Check(); }, {"fp16"});
}

// Mean geodesic angle in degrees between two batches of quaternions.
double MeanAngleDeg(const torch::Tensor& a, const torch::Tensor& b) {
  const std::vector<double> angles = GeodesicErrorsDeg(a, b);
  return std::accumulate(angles.begin(), angles.end(), 0.0) / angles.size();
}

TEST(RotationTraining, Bf16ChannelsLastForwardAgreesWithFp32) {
  torch::manual_seed(4);
  const PairDataset data = testing::SyntheticCropPairs(8, 64, 4);
  RotationNetwork network(testing::SmallCompactConfig());
  network->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor images1 = NormalizeForNetwork(data.images1), images2 = NormalizeForNetwork(data.images2);
  const torch::Tensor fp32 = network(images1, images2);
  ToChannelsLast(*network);
  const torch::Tensor channels_last = network(InMemoryFormat(images1, true), InMemoryFormat(images2, true));
  torch::Tensor bf16;
  {
    const AutocastGuard autocast(Precision::kBFloat16);
    bf16 = network(InMemoryFormat(images1, true), InMemoryFormat(images2, true));
  }
  EXPECT_EQ(bf16.scalar_type(), torch::kFloat32);  // the normalization at the end runs in fp32
  EXPECT_LT(MeanAngleDeg(channels_last, fp32), 1e-3);
  // bf16 keeps 8 bits of mantissa: a few tenths of a degree on an untrained network's output.
  const double bf16_deg = MeanAngleDeg(bf16, fp32);
  EXPECT_GT(bf16_deg, 0.0);  // autocast did run in bf16
  EXPECT_LT(bf16_deg, 2.0);
  // Outside the guard: fp32 again.
  EXPECT_LT(MeanAngleDeg(network(images1, images2), fp32), 1e-3);
}

TEST(RotationTraining, Bf16TrainingLowersTheLossWithFp32Weights) {
  torch::manual_seed(5);
  const PairDataset data = testing::SyntheticCropPairs(8, 64, 5);
  RotationNetwork network(testing::SmallCompactConfig());
  TrainingOptions options;
  options.batch_size = 8;
  options.steps = 40;
  options.learning_rate = 1e-3;
  options.swap_augmentation = false;
  options.precision = "bf16";
  options.channels_last = true;
  options.appearance_augmentation = true;
  const double initial_loss = [&] {
    torch::NoGradGuard no_grad;
    return SignInvariantQuaternionLoss(PredictPairs(network, data), data.cam2_from_cam1).item<double>();
  }();
  const TrainingResult result = TrainRotationNetwork(network, data, PairDataset(), options);
  for (const auto& parameter : network->parameters()) EXPECT_EQ(parameter.scalar_type(), torch::kFloat32);
  EXPECT_TRUE(network->backbone->parameters()[0].is_contiguous(torch::MemoryFormat::ChannelsLast));
  EXPECT_LT(result.last_train_loss, 0.7 * initial_loss);
}

}  // namespace
}  // namespace colmapx
