#include "model/attention_correspondence.h"

#include <cstdlib>

#include <gtest/gtest.h>

#include "common/rotation_conventions.h"
#include "model/panorama_pairs.h"
#include "tests/support/synthetic_crops.h"

namespace colmapx {
namespace {

constexpr int kSide = 8, kImageSize = 128;

Eigen::Matrix3d PairRotation(const CropView& view1, const CropView& view2) {
  return RotationMatrixFromQuaternion(CropPairRotation(view1, view2));
}

TEST(AttentionCorrespondence, WithoutRotationEveryTokenCorrespondsToItself) {
  for (int k = 0; k < kSide * kSide; ++k) {
    EXPECT_EQ(CorrespondingToken(Eigen::Matrix3d::Identity(), k, kSide, kImageSize, 90.0), k);
  }
}

TEST(AttentionCorrespondence, TurningTheSecondCameraRightMovesTheContentLeft) {
  // 22.5 deg is two tokens' width at the centre of a 90 deg, 8-token crop.
  const Eigen::Matrix3d turn = PairRotation({10.0, 0.0}, {32.5, 0.0});
  const int row = 3, column = 5;
  const int target = CorrespondingToken(turn, row * kSide + column, kSide, kImageSize, 90.0);
  EXPECT_EQ(target / kSide, row);
  EXPECT_EQ(target % kSide, column - 2);
  // Looking up moves the content down.
  const int below = CorrespondingToken(PairRotation({0.0, 0.0}, {0.0, 22.5}), row * kSide + 4, kSide, kImageSize, 90.0);
  EXPECT_EQ(below % kSide, 4);
  EXPECT_EQ(below / kSide, row + 2);
}

TEST(AttentionCorrespondence, TheInverseRotationLeadsNearlyBackAndNoOverlapLeadsNowhere) {
  const Eigen::Matrix3d turn = PairRotation({0.0, -5.0}, {20.0, 10.0});
  for (int row = 2; row < 6; ++row) {
    for (int column = 2; column < 6; ++column) {
      const int k = row * kSide + column;
      const int there = CorrespondingToken(turn, k, kSide, kImageSize, 90.0);
      ASSERT_GE(there, 0);
      // Back from the centre of the token it lands in: within one token of where it started.
      const int back = CorrespondingToken(turn.transpose(), there, kSide, kImageSize, 90.0);
      EXPECT_LE(std::abs(back / kSide - row), 1) << k;
      EXPECT_LE(std::abs(back % kSide - column), 1) << k;
    }
  }
  const Eigen::Matrix3d away = PairRotation({0.0, 0.0}, {120.0, 0.0});
  for (int k = 0; k < kSide * kSide; ++k) EXPECT_EQ(CorrespondingToken(away, k, kSide, kImageSize, 90.0), -1);
}

TEST(AttentionCorrespondence, MeasuresEveryStageOfTheCascade) {
  torch::manual_seed(0);
  const PairDataset data = testing::SyntheticCropPairs(6, 64, 3);
  RotationNetwork network(testing::SmallCompactConfig());
  const std::vector<AttentionCorrespondence> stages = MeasureAttentionCorrespondence(network, data);
  ASSERT_EQ(stages.size(), 1u + network->config.encoder_layers);
  EXPECT_EQ(stages[0].stage, "decoder0");
  EXPECT_EQ(stages[1].stage, "encoder1");
  for (const AttentionCorrespondence& stage : stages) {
    EXPECT_GT(stage.num_tokens, 0);  // the Large and Small pairs overlap
    EXPECT_GT(stage.chance_fraction, 0.0);
    EXPECT_LE(stage.chance_fraction, 1.0);
    EXPECT_GE(stage.mass_near, 0.0);
    EXPECT_LE(stage.mass_near, 1.0 + 1e-9);
    EXPECT_GT(stage.normalized_entropy, 0.0);
    EXPECT_LE(stage.normalized_entropy, 1.0 + 1e-9);
  }
}

}  // namespace
}  // namespace colmapx
