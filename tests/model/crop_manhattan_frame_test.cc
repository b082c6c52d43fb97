#include "model/crop_manhattan_frame.h"

#include <cmath>

#include <gtest/gtest.h>

#include "common/rotation_conventions.h"
#include "common/units.h"
#include "model/panorama_crops.h"
#include "model/panorama_pairs.h"
#include "tests/support/synthetic_crops.h"

namespace colmapx {
namespace {

const cv::Mat& Room() {
  static const cv::Mat room = testing::BoxRoomPanorama();
  return room;
}

GroupManhattanFrame FrameOf(const CropView& view) {
  return CropManhattanFrame(RenderPerspectiveCrop(Room(), view, 128, 90.0), 90.0, CropManhattanFrameOptions());
}

// The room's walls are the panorama's axes: a crop's true frame is its cam_from_panorama rotation.
TEST(CropManhattanFrame, CropsOfABoxRoomHaveTheirTrueFrameWithUpAsTheVertical) {
  for (const CropView view : {CropView{0, 0}, CropView{37, 20}, CropView{115, -25}, CropView{-160, 10},
                              CropView{-62, -5}}) {
    const GroupManhattanFrame frame = FrameOf(view);
    ASSERT_TRUE(frame.found) << view.yaw_deg << ", " << view.pitch_deg << ": " << frame.failure;
    EXPECT_LT(ManhattanFrameDistanceDeg(frame.group_from_frame, CropCamFromPanorama(view)), 1.5)
        << view.yaw_deg << ", " << view.pitch_deg;
    ASSERT_TRUE(frame.has_up);
    EXPECT_GT(frame.up.dot(CropUpInCamera(view)), std::cos(DegToRad(1.5)));
  }
}

TEST(CropManhattanFrame, AUniformCropHasNoFrameAndSaysWhy) {
  const GroupManhattanFrame frame =
      CropManhattanFrame(cv::Mat(128, 128, CV_8UC3, cv::Scalar(90, 100, 110)), 90.0, CropManhattanFrameOptions());
  EXPECT_FALSE(frame.found);
  EXPECT_FALSE(frame.failure.empty());
}

TEST(CropManhattanFrame, BadOptionsAreRefused) {
  CropManhattanFrameOptions options;
  options.lsd_scale = 0;
  EXPECT_THROW(options.Check(), std::invalid_argument);
  options = CropManhattanFrameOptions();
  options.min_segment_length_px = -1;
  EXPECT_THROW(options.Check(), std::invalid_argument);
}

// Two crops 150 deg apart (no overlap): an estimate within 45 deg of yaw of the truth snaps onto it; one
// beyond 45 deg snaps a quarter turn away, as the frames cannot tell.
TEST(ManhattanSnap, ANoOverlapEstimateWithin45DegOfYawSnapsOntoTheTruth) {
  const CropView view1{-20, 10}, view2{130, -15};
  const GroupManhattanFrame frame1 = FrameOf(view1), frame2 = FrameOf(view2);
  ASSERT_TRUE(frame1.found && frame2.found);
  const Eigen::Matrix3d truth = RotationMatrixFromQuaternion(CropPairRotation(view1, view2));
  for (const double yaw_error : {-35.0, -10.0, 0.0, 20.0, 40.0}) {
    const Eigen::Matrix3d estimate =
        RotationMatrixFromQuaternion(CropPairRotation(view1, {view2.yaw_deg + yaw_error, view2.pitch_deg + 4.0}));
    const std::optional<ManhattanSnap> snap = SnapToManhattanFrames(estimate, frame1, frame2);
    ASSERT_TRUE(snap);
    EXPECT_LT(GeodesicErrorDeg(snap->cam2_from_cam1, truth), 2.0) << yaw_error;
    EXPECT_NEAR(snap->angle_to_estimate_deg, GeodesicErrorDeg(estimate, snap->cam2_from_cam1), 1e-9);
  }
  const Eigen::Matrix3d far_off =
      RotationMatrixFromQuaternion(CropPairRotation(view1, {view2.yaw_deg + 70.0, view2.pitch_deg}));
  const std::optional<ManhattanSnap> wrong = SnapToManhattanFrames(far_off, frame1, frame2);
  ASSERT_TRUE(wrong);
  EXPECT_NEAR(GeodesicErrorDeg(wrong->cam2_from_cam1, truth), 90.0, 3.0);
}

TEST(ManhattanSnap, NothingWhenACropHasNoFrame) {
  const GroupManhattanFrame none;
  EXPECT_FALSE(SnapToManhattanFrames(Eigen::Matrix3d::Identity(), FrameOf({0, 0}), none));
  EXPECT_FALSE(SnapToManhattanFrames(Eigen::Matrix3d::Identity(), none, FrameOf({0, 0})));
}

}  // namespace
}  // namespace colmapx
