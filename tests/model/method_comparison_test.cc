// The evaluator's pieces that need no network: the identity method's error is each pair's own angle, the
// pairs spread evenly over the classes, and the options are checked.
#include <random>

#include <gtest/gtest.h>

#include "common/rotation_conventions.h"
#include "model/method_comparison.h"
#include "model/panorama_pairs.h"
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

TEST(MethodComparison, ReferenceRowsUseTheCropsTruePitches) {
  std::vector<PairRecord> pairs;
  std::mt19937_64 random(7);
  for (int k = 0; k < 200; ++k) {
    PairRecord pair;
    pair.pair_id = "p" + std::to_string(k);
    std::tie(pair.view1, pair.view2) = SampleViewPair(OverlapClass::kNone, 30.0, random);
    pair.cam2_from_cam1 = CropPairRotation(pair.view1, pair.view2);
    pair.overlap = OverlapClass::kNone;
    pairs.push_back(pair);
  }
  const auto median_error = [&](const std::string& name) {
    return SummarizeErrors(name, PredictReference(name, pairs).evaluated)[0].median_deg;
  };
  // Each row errs by about its yaw error (the pitches are the truth).
  EXPECT_GT(median_error("true_pitch_zero_yaw"), 90.0);  // None pairs are mostly a large turn of yaw
  EXPECT_LT(median_error("true_pitch_yaw_180"), 90.0);
  EXPECT_NEAR(median_error("true_pitch_random_yaw"), 90.0, 15.0);
  EXPECT_THROW(PredictReference("true_pitch_yaw_90", pairs), std::invalid_argument);
  // With the true pitches, the whole error is relative yaw; "no rotation" also gets the pitches wrong.
  for (const std::string name : {"true_pitch_zero_yaw", "true_pitch_random_yaw", "true_pitch_yaw_180"}) {
    for (const EvaluatedPair& pair : PredictReference(name, pairs).evaluated) {
      EXPECT_NEAR(pair.yaw_tilt.tilt_deg, 0.0, 1e-5) << name;
      EXPECT_NEAR(pair.yaw_tilt.yaw_deg, pair.error_deg, 1e-5) << name;
    }
  }
  const ErrorTableRow identity = SummarizeErrors("identity", PredictIdentity(pairs).evaluated)[0];
  EXPECT_GT(identity.median_tilt_error_deg, 5.0);
  EXPECT_GT(identity.median_yaw_error_deg, 90.0);
}

TEST(MethodComparison, OptionsCheck) {
  MethodComparisonOptions options;
  EXPECT_NO_THROW(options.Check());
  options.network = false;
  testing::ExpectErrorMentions([&] { options.Check(); }, {"nothing to evaluate"});
  options.comparison_methods = "identity,sifft";
  testing::ExpectErrorMentions([&] { options.Check(); }, {"sifft", "true_pitch_zero_yaw"});
  options.comparison_methods = "identity,true_pitch_random_yaw";
  EXPECT_NO_THROW(options.Check());
  options.calibrate = true;
  testing::ExpectErrorMentions([&] { options.Check(); }, {"--calibrate"});
  options.network = true;
  testing::ExpectErrorMentions([&] { options.Check(); }, {"--calibrated_weights_path"});
  options.calibrated_weights_path = "calibrated.pt";
  EXPECT_NO_THROW(options.Check());
  options.calibrate = false;
  testing::ExpectErrorMentions([&] { options.Check(); }, {"--calibrated_weights_path", "--calibrate 1"});
  options.calibrated_weights_path.clear();
  options.manhattan_snap_max_sigmas = -1.0;
  testing::ExpectErrorMentions([&] { options.Check(); }, {"manhattan_snap_max_sigmas"});
  options.manhattan_snap_max_sigmas = 5.0;
  EXPECT_NO_THROW(options.Check());
  options.network = false;
  testing::ExpectErrorMentions([&] { options.Check(); }, {"--manhattan_snap_max_sigmas", "--network 1"});
}

}  // namespace
}  // namespace colmapx
