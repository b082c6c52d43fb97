// Training resumes from a checkpoint exactly where it stopped.
#include <filesystem>

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace colmapx
