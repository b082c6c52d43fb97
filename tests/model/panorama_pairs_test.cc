// Sampled crop pairs fall in their overlap class, and the dataset split is stable.
#include <random>

#include <gtest/gtest.h>

#include "common/rotation_conventions.h"
#include "model/panorama_pairs.h"

namespace colmapx {
namespace {

TEST(PanoramaPairs, SampledPairsFallInTheirClassAndSplitsAreStable) {
  std::mt19937_64 rng(3);
  for (const OverlapClass c : {OverlapClass::kLarge, OverlapClass::kSmall, OverlapClass::kNone}) {
    for (int k = 0; k < 20; ++k) {
      const auto [v1, v2] = SampleViewPair(c, 30.0, rng);
      EXPECT_LE(std::abs(v1.pitch_deg), 30.0);
      EXPECT_EQ(OverlapClassFromAngleDeg(RotationAngleDeg(RotationMatrixFromQuaternion(CropPairRotation(v1, v2)))), c);
    }
  }
  EXPECT_EQ(DatasetSplitOf("s00017"), DatasetSplitOf("s00017"));
  int test = 0, val = 0;
  for (int k = 0; k < 1000; ++k) {
    const std::string split = DatasetSplitOf("scene" + std::to_string(k));
    test += split == "test";
    val += split == "val";
  }
  EXPECT_NEAR(test, 100, 35);
  EXPECT_NEAR(val, 100, 35);
}

}  // namespace
}  // namespace colmapx
