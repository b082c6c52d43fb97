// Manhattan frames from synthetic line segments with a known frame: segments along the three directions
// seen by a camera, with angular noise and clutter, as interpretation planes.
#include "priors/manhattan_frame.h"

#include <set>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <gtest/gtest.h>

#include "common/rotation_conventions.h"
#include "common/units.h"
#include "tests/support/synthetic_line_segments.h"

namespace colmapx {
namespace {

using testing::SegmentPlane;
using testing::SyntheticSegments;

// An upright camera: pitch and heading about the room's axes (frame x east, y down, z north).
Eigen::Matrix3d UprightCamera(double heading_deg, double pitch_deg) {
  return RelativeRotationFromYawPitchRoll(heading_deg, pitch_deg, 0.0);
}

TEST(ManhattanFrame, CubeRotationsAreTheTwentyFourDistinctAxisRotations) {
  std::set<std::vector<int>> distinct;
  for (const Eigen::Matrix3d& S : CubeRotations()) {
    EXPECT_NEAR(S.determinant(), 1.0, 1e-12);
    EXPECT_TRUE((S.transpose() * S).isIdentity(1e-12));
    distinct.insert({static_cast<int>(S(0, 0)), static_cast<int>(S(0, 1)), static_cast<int>(S(0, 2)),
                     static_cast<int>(S(1, 0)), static_cast<int>(S(1, 1)), static_cast<int>(S(1, 2))});
  }
  EXPECT_EQ(distinct.size(), 24u);
  EXPECT_TRUE(CubeRotations()[0].isIdentity());
}

TEST(ManhattanFrame, DistanceIgnoresTheCubeSymmetryOnly) {
  const Eigen::Matrix3d frame = UprightCamera(17.0, 4.0);
  for (const Eigen::Matrix3d& S : CubeRotations()) EXPECT_NEAR(ManhattanFrameDistanceDeg(frame, frame * S), 0.0, 1e-6);
  // Turns about one of the frame's own directions: 60 deg is 30 deg from the next equivalent form.
  EXPECT_NEAR(ManhattanFrameDistanceDeg(frame, frame * RelativeRotationFromYawPitchRoll(30.0, 0.0, 0.0)), 30.0, 1e-6);
  EXPECT_NEAR(ManhattanFrameDistanceDeg(frame, frame * RelativeRotationFromYawPitchRoll(60.0, 0.0, 0.0)), 30.0, 1e-6);
}

TEST(ManhattanFrame, RecoversTheFrameOfNoisySegmentsWithClutter) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Eigen::Matrix3d truth = UprightCamera(37.0 * seed, 3.0 * seed - 8.0);
    const ManhattanFrameEstimate estimate =
        EstimateManhattanFrame(SyntheticSegments(truth, 20, 0.3, 60, seed), ManhattanFrameOptions());
    ASSERT_TRUE(estimate.found) << estimate.failure;
    EXPECT_LT(ManhattanFrameDistanceDeg(truth, estimate.cam_from_frame), 0.5) << "seed " << seed;
    for (const int count : estimate.num_segments) EXPECT_GE(count, 15);
  }
}

TEST(ManhattanFrame, LongSegmentsOutvoteManyShortOnes) {
  const Eigen::Matrix3d truth = UprightCamera(20.0, 0.0);
  std::vector<LineSegmentPlane> segments = SyntheticSegments(truth, 12, 0.2, 0, 3);
  // Three times as many short segments of a second, 12 deg turned, box (a poster in its own perspective).
  for (LineSegmentPlane segment :
       SyntheticSegments(RelativeRotationFromYawPitchRoll(12.0, 0.0, 0.0) * truth, 36, 0.2, 0, 4)) {
    segment.length_px = 8.0;
    segments.push_back(segment);
  }
  const ManhattanFrameEstimate estimate = EstimateManhattanFrame(segments, ManhattanFrameOptions());
  ASSERT_TRUE(estimate.found) << estimate.failure;
  EXPECT_LT(ManhattanFrameDistanceDeg(truth, estimate.cam_from_frame), 0.5);
}

TEST(ManhattanFrame, SaysWhyWithoutEnoughStructure) {
  const ManhattanFrameEstimate two = EstimateManhattanFrame(
      {SegmentPlane({0, 0, 3}, {1, 0, 0}, 50), SegmentPlane({0, 1, 3}, {1, 0, 0}, 50)}, ManhattanFrameOptions());
  EXPECT_FALSE(two.found);
  EXPECT_EQ(two.failure, "only 2 line segments");
  // Segments along one direction only: no second direction.
  const ManhattanFrameEstimate one_direction =
      EstimateManhattanFrame(SyntheticSegments(UprightCamera(0, 0), 20, 0.1, 0, 1), [] {
        ManhattanFrameOptions options;
        options.min_segments_per_direction = 25;
        return options;
      }());
  EXPECT_FALSE(one_direction.found);
  EXPECT_NE(one_direction.failure.find("too few line segments along a second direction"), std::string::npos);
}

TEST(ManhattanFrame, TheUprightPriorRejectsATiltedFrame) {
  const Eigen::Matrix3d tilted = RelativeRotationFromYawPitchRoll(0.0, 0.0, 45.0) *
                                 RelativeRotationFromYawPitchRoll(0.0, 40.0, 0.0) * UprightCamera(45.0, 0.0);
  const std::vector<LineSegmentPlane> segments = SyntheticSegments(tilted, 20, 0.1, 0, 2);
  EXPECT_FALSE(EstimateManhattanFrame(segments, ManhattanFrameOptions()).found);
  ManhattanFrameOptions no_prior;
  no_prior.max_vertical_tilt_deg = 90.0;
  const ManhattanFrameEstimate estimate = EstimateManhattanFrame(segments, no_prior);
  ASSERT_TRUE(estimate.found) << estimate.failure;
  EXPECT_LT(ManhattanFrameDistanceDeg(tilted, estimate.cam_from_frame), 0.5);
}

TEST(ManhattanFrame, OptionsAreChecked) {
  ManhattanFrameOptions options;
  options.inlier_angle_deg = 0.0;
  EXPECT_THROW(options.Check(), std::invalid_argument);
  options = ManhattanFrameOptions();
  options.max_vertical_tilt_deg = 91.0;
  EXPECT_THROW(options.Check(), std::invalid_argument);
}

}  // namespace
}  // namespace colmapx
