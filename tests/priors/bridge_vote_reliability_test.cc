// The candidate vote's reliability on simulated bridges: scenes whose priors are known to be right or
// wrong, so that every count of right, wrong and decisive votes is known in advance.
#include "priors/bridge_vote_reliability.h"

#include <cmath>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include "common/rotation_conventions.h"
#include "common/units.h"

namespace colmapx {
namespace {

const Eigen::Vector3d kUp(0.0, -1.0, 0.0);

// `num_pairs` network priors that claim no overlap, each `b_from_a` with sigma 5 deg.
SimulatedBridgeScene Scene(const std::string& name, const Eigen::Matrix3d& b_from_a, int num_pairs) {
  SimulatedBridgeScene scene{name, {}};
  for (int k = 0; k < num_pairs; ++k) {
    CrossPairRotation pair;
    pair.b_from_a = b_from_a;
    pair.sigma_rad = DegToRad(5.0);
    pair.from_network = true;
    pair.pair_angle_deg = 120.0;
    scene.pairs.push_back(pair);
  }
  return scene;
}

VoteReliabilityOptions Options(double weight) {
  VoteReliabilityOptions options;
  options.candidates = QuarterTurnsAbout(kUp);
  options.vote.no_overlap_prior_weight = weight;
  return options;
}

TEST(QuarterTurns, AreTheFourTurnsAboutUp) {
  const std::vector<Eigen::Matrix3d> turns = QuarterTurnsAbout(kUp);
  ASSERT_EQ(turns.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(RotationAngleDeg(turns[k]), k == 3 ? 90.0 : 90.0 * k, 1e-9);
    EXPECT_LT((turns[k] * kUp - kUp).norm(), 1e-12);
  }
}

TEST(VoteReliability, CountsRightWrongAndDecisiveVotesOfEverySubset) {
  const Eigen::Matrix3d wrong = QuarterTurnsAbout(kUp)[1];
  const std::vector<SimulatedBridgeScene> scenes = {Scene("right", Eigen::Matrix3d::Identity(), 3),
                                                    Scene("wrong", wrong, 3)};
  // Each pair is 4.6 nats (log 1 / outlier probability) against every other candidate: two pairs at
  // weight 1 reach p 0.999, three at weight 0.3 do not.
  const VoteReliability full = MeasureVoteReliability(scenes, Options(1.0));
  EXPECT_EQ(full.num_votes, 14);  // 7 subsets of 3 pairs per scene
  EXPECT_EQ(full.num_decisive, 8);
  EXPECT_EQ(full.num_decisive_wrong, 4);
  ASSERT_EQ(full.by_pairs.size(), 5u);
  EXPECT_EQ(full.by_pairs[0].votes, 6);
  EXPECT_DOUBLE_EQ(full.by_pairs[0].right_fraction, 0.5);
  EXPECT_EQ(full.by_pairs[2].votes, 2);
  EXPECT_EQ(full.by_pairs[3].votes, 0);
  int binned = 0;
  for (const VoteReliabilityRow& row : full.by_probability) binned += row.votes;
  EXPECT_EQ(binned, 14);
  EXPECT_EQ(full.by_probability.back().votes, 8);
  EXPECT_DOUBLE_EQ(full.by_probability.back().right_fraction, 0.5);

  const VoteReliability weighted = MeasureVoteReliability(scenes, Options(0.3));
  EXPECT_EQ(weighted.num_decisive, 0);
  EXPECT_EQ(weighted.num_decisive_wrong, 0);
  // Less sure of the truth where it is right, less sure of the wrong candidate where it is not: the loss
  // on the wrong scene falls by more than it rises on the right one.
  EXPECT_LT(weighted.log_loss, full.log_loss);
  EXPECT_TRUE(std::isfinite(full.log_loss));

  const std::string markdown = VoteReliabilityMarkdown({full, weighted});
  EXPECT_NE(markdown.find("| weight 1.00 | weight 0.30 |"), std::string::npos) << markdown;
  EXPECT_NE(markdown.find("**4 of 8**"), std::string::npos) << markdown;
  EXPECT_NE(markdown.find("**0 of 0**"), std::string::npos) << markdown;
}

TEST(VoteReliability, BadOptionsAndEmptyScenesAreRefused) {
  const std::vector<SimulatedBridgeScene> scenes = {Scene("right", Eigen::Matrix3d::Identity(), 2)};
  VoteReliabilityOptions options = Options(1.0);
  options.max_pairs = 0;
  EXPECT_THROW(MeasureVoteReliability(scenes, options), std::invalid_argument);
  options = Options(1.0);
  options.candidates.resize(1);
  EXPECT_THROW(MeasureVoteReliability(scenes, options), std::invalid_argument);
  EXPECT_THROW(MeasureVoteReliability({Scene("empty", Eigen::Matrix3d::Identity(), 0)}, Options(1.0)),
               std::invalid_argument);
  EXPECT_THROW(MeasureVoteReliability({Scene("large", Eigen::Matrix3d::Identity(), 21)}, Options(1.0)),
               std::invalid_argument);
}

}  // namespace
}  // namespace colmapx
