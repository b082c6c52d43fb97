// The evaluator's pieces that need no network: the identity method's error is each pair's own angle, the
// pairs spread evenly over the classes, and the options are checked.
#include <gtest/gtest.h>

#include "common/rotation_conventions.h"
#include "model/method_comparison.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

TEST(MethodComparison, IdentityErrorIsThePairsAngleAndPairsSpreadEvenly) {
  std::vector<PairRecord> pairs;
  for (int k = 0; k < 10; ++k) {
    PairRecord pair;
    pair.pair_id = "p" + std::to_string(k);
    pair.cam2_from_cam1 = QuaternionFromRotationMatrix(RelativeRotationFromYawPitchRoll(10.0 * k, 0, 0));
    pair.overlap = OverlapClassFromAngleDeg(10.0 * k);
    pairs.push_back(pair);
  }
  const MethodPredictions identity = PredictIdentity(pairs);
  ASSERT_EQ(identity.evaluated.size(), pairs.size());
  for (size_t k = 0; k < pairs.size(); ++k) EXPECT_NEAR(identity.evaluated[k].error_deg, 10.0 * k, 1e-9);
  const std::vector<PairRecord> spread = EvenlySpacedPairs(pairs, 4);
  ASSERT_EQ(spread.size(), 4u);
  EXPECT_EQ(spread[0].pair_id, "p0");
  EXPECT_EQ(spread[3].pair_id, "p7");
  EXPECT_EQ(EvenlySpacedPairs(pairs, 0).size(), pairs.size());
}

TEST(MethodComparison, OptionsCheck) {
  MethodComparisonOptions options;
  EXPECT_NO_THROW(options.Check());
  options.network = false;
  testing::ExpectErrorMentions([&] { options.Check(); }, {"nothing to evaluate"});
  options.comparison_methods = "identity";
  EXPECT_NO_THROW(options.Check());
  options.calibrate = true;
  testing::ExpectErrorMentions([&] { options.Check(); }, {"--calibrate"});
}

}  // namespace
}  // namespace colmapx
