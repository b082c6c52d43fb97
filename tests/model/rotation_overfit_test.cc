// A compact model overfits 16 pairs to a median error below 2 deg in a fixed number of steps, and on the
// overfit model swapping the inputs gives (approximately) the inverse rotation. About two minutes: full label.
#include <gtest/gtest.h>

#include "model/memory_reuse.h"
#include "model/quaternion_rows.h"
#include "model/rotation_training.h"
#include "tests/support/synthetic_crops.h"

namespace colmapx {
namespace {

// As rotation_model_trainer trains (model/memory_reuse.h).
const bool kFreedMemoryKept = (KeepFreedMemoryForReuse(), true);

using testing::SmallCompactConfig;
using testing::SyntheticCropPairs;

TEST(RotationTraining, CompactModelOverfitsSixteenPairsAndSwapGivesTheInverse) {
  torch::manual_seed(0);
  const PairDataset data = SyntheticCropPairs(16, 64, 2);
  RotationNetwork network(SmallCompactConfig());
  TrainingOptions options;
  options.batch_size = 16;
  options.steps = 500;
  options.learning_rate = 1e-3;
  options.final_lr_fraction = 0.05;
  options.swap_augmentation = true;
  TrainRotationNetwork(network, data, PairDataset(), options);
  std::vector<double> errors = GeodesicErrorsDeg(PredictPairs(network, data), data.cam2_from_cam1);
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 2.0);

  PairDataset swapped = data;
  std::swap(swapped.images1, swapped.images2);
  const torch::Tensor forward = PredictPairs(network, data), backward = PredictPairs(network, swapped);
  const std::vector<QuaternionWxyz> q12 = QuaternionsOfRows(forward), q21 = QuaternionsOfRows(backward);
  std::vector<double> disagreement;
  for (size_t k = 0; k < q12.size(); ++k) disagreement.push_back(GeodesicErrorDeg(q12[k], InverseQuaternion(q21[k])));
  std::sort(disagreement.begin(), disagreement.end());
  EXPECT_LT(disagreement[disagreement.size() / 2], 4.0);
}

}  // namespace
}  // namespace colmapx
