// Group Manhattan frames from image frames in a group's coordinates, the candidates of a bridge between two
// groups, and the vote of the pairs across it: synthetic groups with a known rotation between them.
#include "priors/manhattan_bridge_candidates.h"

#include <random>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include "common/rotation_conventions.h"
#include "common/units.h"
#include "priors/manhattan_frame.h"
#include "tests/support/synthetic_line_segments.h"
#include "tests/support/synthetic_view_graph.h"

namespace colmapx {
namespace {

using testing::Perturb;

// A group of upright cameras turning about the vertical (world y down) in a room whose walls are the world
// axes; the group's coordinates are world coordinates rotated by group_from_world. Each image's frame has
// `noise_deg` of error and comes with an arbitrary cube symmetry.
std::vector<GroupImageFrame> MakeGroup(const Eigen::Matrix3d& group_from_world, int num_images, double noise_deg,
                                       ImageId first_id, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<GroupImageFrame> images;
  for (int k = 0; k < num_images; ++k) {
    const Eigen::Matrix3d cam_from_world = RelativeRotationFromYawPitchRoll(15.0 * k + seed, 2.0, 0.0);
    const Eigen::Matrix3d frame = Perturb(cam_from_world, DegToRad(noise_deg), &rng) * CubeRotations()[(k * 7) % 24];
    images.push_back({first_id + k, cam_from_world * group_from_world.transpose(), frame});
  }
  return images;
}

TEST(GroupManhattanFrame, AgreesWithTheWorldAxesUpToTheSymmetryAndFindsUp) {
  const Eigen::Matrix3d group_from_world = RelativeRotationFromYawPitchRoll(70.0, 20.0, 5.0);
  std::vector<GroupImageFrame> images = MakeGroup(group_from_world, 10, 1.0, 1, 1);
  images[3].cam_from_frame = RelativeRotationFromYawPitchRoll(25.0, 0.0, 0.0) * images[3].cam_from_frame;  // wrong
  const GroupManhattanFrame frame = CombineGroupManhattanFrames(images, GroupManhattanFrameOptions());
  ASSERT_TRUE(frame.found) << frame.failure;
  EXPECT_EQ(frame.num_images, 10);
  EXPECT_EQ(frame.num_agreeing, 9);
  EXPECT_LT(ManhattanFrameDistanceDeg(group_from_world, frame.group_from_frame), 1.0);
  ASSERT_TRUE(frame.has_up);
  EXPECT_LT((frame.up - group_from_world * Eigen::Vector3d(0, -1, 0)).norm(), 0.02);
  // The statistical sigma of 9 frames with 1 deg of noise is below the floor.
  EXPECT_DOUBLE_EQ(frame.sigma_deg, GroupManhattanFrameOptions().min_sigma_deg);
}

TEST(GroupManhattanFrame, ImagesThatDisagreeGiveNoFrame) {
  std::vector<GroupImageFrame> images = MakeGroup(Eigen::Matrix3d::Identity(), 4, 0.5, 1, 2);
  for (size_t k = 0; k < images.size(); ++k) {
    images[k].cam_from_frame = RelativeRotationFromYawPitchRoll(20.0 * k, 0, 0) * images[k].cam_from_frame;
  }
  const GroupManhattanFrame frame = CombineGroupManhattanFrames(images, GroupManhattanFrameOptions());
  EXPECT_FALSE(frame.found);
  EXPECT_EQ(frame.failure, "1 of the 4 images with a Manhattan frame agree on one");
  EXPECT_EQ(CombineGroupManhattanFrames({}, GroupManhattanFrameOptions()).failure, "no image with a Manhattan frame");
}

// Upright cameras turning in a room whose walls are the world axes, each seeing `per_direction` segments
// along each wall direction among `clutter` random ones; the group's coordinates are world coordinates
// rotated by group_from_world. Each image's own frame is estimated from its segments.
struct SegmentGroup {
  std::vector<std::vector<LineSegmentPlane>> segments;
  std::vector<ManhattanFrameEstimate> own;
  std::vector<GroupImageSegments> images;
};

SegmentGroup MakeSegmentGroup(const Eigen::Matrix3d& group_from_world, int num_images, int per_direction, int clutter) {
  SegmentGroup group;
  group.segments.reserve(num_images);  // the images point into it
  for (int k = 0; k < num_images; ++k) {
    const Eigen::Matrix3d cam_from_world = RelativeRotationFromYawPitchRoll(25.0 * k, 3.0, 0.0);
    group.segments.push_back(testing::SyntheticSegments(cam_from_world, per_direction, 0.3, clutter, 10 + k));
    group.own.push_back(EstimateManhattanFrame(group.segments.back(), ManhattanFrameOptions()));
    group.images.push_back({static_cast<ImageId>(k + 1), cam_from_world * group_from_world.transpose(),
                            &group.segments.back(), group.own.back().found, group.own.back().cam_from_frame});
  }
  return group;
}

GroupManhattanFrame FrameOf(const SegmentGroup& group) {
  return EstimateGroupManhattanFrame(group.images, ManhattanFrameOptions(), GroupManhattanFrameOptions());
}

TEST(GroupManhattanFrame, PooledSegmentsGiveAFrameWhereNoImageHasOne) {
  const Eigen::Matrix3d group_from_world = RelativeRotationFromYawPitchRoll(-35.0, 10.0, 4.0);
  // 3 structural segments a direction: below the 6 an image needs, so no image has a frame of its own.
  const SegmentGroup group = MakeSegmentGroup(group_from_world, 8, 3, 15);
  for (const ManhattanFrameEstimate& own : group.own) ASSERT_FALSE(own.found);
  const GroupManhattanFrame frame = FrameOf(group);
  ASSERT_TRUE(frame.found) << frame.failure;
  EXPECT_TRUE(frame.from_pooled_segments);
  EXPECT_EQ(frame.num_images, 0);
  EXPECT_LT(ManhattanFrameDistanceDeg(group_from_world, frame.group_from_frame), 0.5);
  ASSERT_TRUE(frame.has_up);
  EXPECT_LT((frame.up - group_from_world * Eigen::Vector3d(0, -1, 0)).norm(), 0.02);
  EXPECT_GE(frame.sigma_deg, GroupManhattanFrameOptions().min_sigma_deg);
}

TEST(GroupManhattanFrame, TheImagesOwnFramesFirstAndBothReasonsWhenNeitherFindsOne) {
  const Eigen::Matrix3d group_from_world = RelativeRotationFromYawPitchRoll(50.0, -5.0, 0.0);
  const SegmentGroup structured = MakeSegmentGroup(group_from_world, 4, 20, 30);
  for (const ManhattanFrameEstimate& own : structured.own) ASSERT_TRUE(own.found);
  const GroupManhattanFrame frame = FrameOf(structured);
  ASSERT_TRUE(frame.found) << frame.failure;
  EXPECT_FALSE(frame.from_pooled_segments);
  EXPECT_EQ(frame.num_agreeing, 4);
  EXPECT_LT(ManhattanFrameDistanceDeg(group_from_world, frame.group_from_frame), 0.5);

  const SegmentGroup clutter = MakeSegmentGroup(group_from_world, 2, 0, 40);
  const GroupManhattanFrame none = FrameOf(clutter);
  EXPECT_FALSE(none.found);
  EXPECT_EQ(none.failure.find("no image with a Manhattan frame; pooled segments of 2 images: "), 0u) << none.failure;
}

struct TwoGroups {
  Eigen::Matrix3d b_from_a;
  GroupManhattanFrame frame_a, frame_b;
  std::vector<GroupImageFrame> images_a, images_b;
};

TwoGroups MakeTwoGroups(double turn_deg) {
  TwoGroups groups;
  const Eigen::Matrix3d a_from_world = RelativeRotationFromYawPitchRoll(10.0, 30.0, -20.0);
  const Eigen::Matrix3d b_from_world = RelativeRotationFromYawPitchRoll(-50.0 + turn_deg, -15.0, 40.0);
  groups.b_from_a = b_from_world * a_from_world.transpose();
  groups.images_a = MakeGroup(a_from_world, 6, 0.5, 1, 3);
  groups.images_b = MakeGroup(b_from_world, 6, 0.5, 101, 4);
  groups.frame_a = CombineGroupManhattanFrames(groups.images_a, GroupManhattanFrameOptions());
  groups.frame_b = CombineGroupManhattanFrames(groups.images_b, GroupManhattanFrameOptions());
  return groups;
}

TEST(ManhattanBridgeCandidates, FourWithUpTwentyFourWithoutAndTheTruthAmongThem) {
  TwoGroups groups = MakeTwoGroups(0.0);
  ASSERT_TRUE(groups.frame_a.found && groups.frame_b.found);
  const std::vector<Eigen::Matrix3d> four = ManhattanBridgeCandidates(groups.frame_a, groups.frame_b);
  ASSERT_EQ(four.size(), 4u);
  double nearest = 180.0;
  for (const Eigen::Matrix3d& candidate : four)
    nearest = std::min(nearest, GeodesicErrorDeg(candidate, groups.b_from_a));
  EXPECT_LT(nearest, 1.0);
  groups.frame_a.has_up = false;
  EXPECT_EQ(ManhattanBridgeCandidates(groups.frame_a, groups.frame_b).size(), 24u);
}

std::vector<CrossPairRotation> PairsAcross(const TwoGroups& groups, const Eigen::Matrix3d& measured_b_from_a,
                                           double sigma_deg) {
  std::vector<CrossPairRotation> pairs;
  for (const GroupImageFrame& a : groups.images_a) {
    for (const GroupImageFrame& b : groups.images_b) {
      pairs.push_back({a.image_id, b.image_id, measured_b_from_a, DegToRad(sigma_deg), EdgeSource::kRotationPrior});
    }
  }
  return pairs;
}

double AngleToTruth(const CandidateVote& vote, const TwoGroups& groups) {
  return GeodesicErrorDeg(vote.candidates[vote.winner], groups.b_from_a);
}

TEST(CandidateVote, PreciseEvidenceChoosesTheTrueCandidate) {
  const TwoGroups groups = MakeTwoGroups(120.0);
  const auto candidates = ManhattanBridgeCandidates(groups.frame_a, groups.frame_b);
  // 8 deg off the truth, sigma 5 deg: 36 pairs over 6 images a side.
  const Eigen::Matrix3d measured = RelativeRotationFromYawPitchRoll(8.0, 0.0, 0.0) * groups.b_from_a;
  const CandidateVote vote =
      VoteOnBridgeCandidates(candidates, 1.0, PairsAcross(groups, measured, 5.0), CandidateVoteOptions());
  EXPECT_TRUE(vote.decisive);
  EXPECT_LT(AngleToTruth(vote, groups), 1.0);
  EXPECT_EQ(vote.votes[vote.winner], 36);
  EXPECT_EQ(vote.num_independent, 6.0);
  EXPECT_GT(vote.probability[vote.winner], 0.999);
}

TEST(CandidateVote, UninformativeEvidenceBetweenTwoCandidatesIsNotDecisive) {
  const TwoGroups groups = MakeTwoGroups(120.0);
  const auto candidates = ManhattanBridgeCandidates(groups.frame_a, groups.frame_b);
  // A turn with sigma 40 deg, as an untrained network: 30 deg about the vertical from the true candidate,
  // 60 from the next.
  const Eigen::Matrix3d measured =
      Eigen::AngleAxisd(DegToRad(30.0), groups.frame_b.up).toRotationMatrix() * groups.b_from_a;
  const CandidateVote vote =
      VoteOnBridgeCandidates(candidates, 1.0, PairsAcross(groups, measured, 40.0), CandidateVoteOptions());
  EXPECT_FALSE(vote.decisive);
  EXPECT_LT(AngleToTruth(vote, groups), 1.0);  // the nearest, but not by enough
  EXPECT_LT(vote.probability[vote.winner], CandidateVoteOptions().min_probability);
  double total = 0.0;
  for (const double p : vote.probability) total += p;
  EXPECT_NEAR(total, 1.0, 1e-12);
}

TEST(CandidateVote, OutlierPairsDoNotOutvoteTheRest) {
  const TwoGroups groups = MakeTwoGroups(90.0);
  const auto candidates = ManhattanBridgeCandidates(groups.frame_a, groups.frame_b);
  std::vector<CrossPairRotation> pairs =
      PairsAcross(groups, RelativeRotationFromYawPitchRoll(3.0, 0.0, 0.0) * groups.b_from_a, 5.0);
  for (size_t k = 0; k < pairs.size(); k += 4) {  // a quarter say 180 deg off, confidently
    pairs[k].b_from_a = RelativeRotationFromYawPitchRoll(180.0, 0.0, 0.0) * groups.b_from_a;
    pairs[k].sigma_rad = DegToRad(2.0);
  }
  const CandidateVote vote = VoteOnBridgeCandidates(candidates, 1.0, pairs, CandidateVoteOptions());
  EXPECT_TRUE(vote.decisive);
  EXPECT_LT(AngleToTruth(vote, groups), 1.0);
}

// The pairs across with the network's flag and the angle each pair's own estimate turns by.
std::vector<CrossPairRotation> NetworkPairsClaiming(std::vector<CrossPairRotation> pairs, double pair_angle_deg) {
  for (CrossPairRotation& pair : pairs) {
    pair.from_network = true;
    pair.pair_angle_deg = pair_angle_deg;
  }
  return pairs;
}

TEST(CandidateVote, NetworkPriorsThatClaimLittleOrNoOverlapCountWithTheirWeight) {
  const TwoGroups groups = MakeTwoGroups(120.0);
  const auto candidates = ManhattanBridgeCandidates(groups.frame_a, groups.frame_b);
  const std::vector<CrossPairRotation> pairs =
      PairsAcross(groups, RelativeRotationFromYawPitchRoll(8.0, 0.0, 0.0) * groups.b_from_a, 5.0);
  CandidateVoteOptions options;
  options.no_overlap_prior_weight = 1.0;
  const CandidateVote full = VoteOnBridgeCandidates(candidates, 1.0, NetworkPairsClaiming(pairs, 120.0), options);
  options.no_overlap_prior_weight = 0.3;
  const CandidateVote weighted = VoteOnBridgeCandidates(candidates, 1.0, NetworkPairsClaiming(pairs, 120.0), options);
  for (size_t c = 0; c < candidates.size(); ++c) {
    EXPECT_NEAR(weighted.log_likelihood[c], 0.3 * full.log_likelihood[c], 1e-9);
  }
  EXPECT_EQ(weighted.winner, full.winner);
  EXPECT_LT(weighted.probability[weighted.winner], full.probability[full.winner]);
  // Priors that claim small overlap (45-90 deg) count with their own weight; those that claim more, and
  // priors from elsewhere (imported, tests), in full.
  options.small_overlap_prior_weight = 0.8;
  const CandidateVote small = VoteOnBridgeCandidates(candidates, 1.0, NetworkPairsClaiming(pairs, 90.0), options);
  const CandidateVote large = VoteOnBridgeCandidates(candidates, 1.0, NetworkPairsClaiming(pairs, 44.0), options);
  const CandidateVote imported = VoteOnBridgeCandidates(candidates, 1.0, pairs, options);
  for (size_t c = 0; c < candidates.size(); ++c) {
    EXPECT_NEAR(small.log_likelihood[c], 0.8 * full.log_likelihood[c], 1e-9);
    EXPECT_NEAR(large.log_likelihood[c], full.log_likelihood[c], 1e-9);
    EXPECT_NEAR(imported.log_likelihood[c], full.log_likelihood[c], 1e-9);
  }
  options.no_overlap_prior_weight = 1.5;
  EXPECT_THROW(options.Check(), std::invalid_argument);
  options.no_overlap_prior_weight = 0.3;
  options.small_overlap_prior_weight = -0.1;
  EXPECT_THROW(options.Check(), std::invalid_argument);
}

}  // namespace
}  // namespace colmapx
