// The crop generator against independent geometry: the crop centre looks along the yaw/pitch direction, a
// crop pixel samples the panorama pixel of its ray, and the ground truth relative rotation maps the bearing
// of a rendered marker in crop 1 onto its bearing in crop 2.
#include "model/panorama_crops.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "common/units.h"
#include "model/panorama_pairs.h"

namespace colmapx {
namespace {

// Yaw > 0 turns right (+x), pitch > 0 looks up (-y) in the panorama frame (x right, y down, z forward).
Eigen::Vector3d ExpectedViewingDirection(double yaw_deg, double pitch_deg) {
  const double yaw = DegToRad(yaw_deg), pitch = DegToRad(pitch_deg);
  return {std::sin(yaw) * std::cos(pitch), -std::sin(pitch), std::cos(yaw) * std::cos(pitch)};
}

TEST(PanoramaCrops, CropCentreLooksAlongYawAndPitch) {
  for (const CropView view : {CropView{0, 0}, CropView{90, 0}, CropView{-135, 20}, CropView{30, -40}}) {
    // The centre of a 128-pixel crop lies between pixels 63 and 64.
    const Eigen::Vector3d centre = CropPixelDirection(view, 63.5, 63.5, 128, 90.0);
    EXPECT_LT((centre - ExpectedViewingDirection(view.yaw_deg, view.pitch_deg)).norm(), 1e-9);
    // The right edge of a 90 deg crop is 45 deg to the right of the centre, at the horizon for pitch 0.
    if (view.pitch_deg == 0) {
      const Eigen::Vector3d right_edge = CropPixelDirection(view, 127.5, 63.5, 128, 90.0);
      EXPECT_LT((right_edge - ExpectedViewingDirection(view.yaw_deg + 45, 0)).norm(), 1e-9);
    }
  }
}

TEST(PanoramaCrops, DirectionsMapToEquirectangularPixels) {
  const int w = 512, h = 256;
  EXPECT_LT((PanoramaPixelOfDirection({0, 0, 1}, w, h) - Eigen::Vector2d(255.5, 127.5)).norm(), 1e-9);
  EXPECT_LT((PanoramaPixelOfDirection({1, 0, 0}, w, h) - Eigen::Vector2d(383.5, 127.5)).norm(), 1e-9);      // right
  EXPECT_LT((PanoramaPixelOfDirection({0, -1, 1e-12}, w, h) - Eigen::Vector2d(255.5, -0.5)).norm(), 1e-6);  // up
}

TEST(PanoramaCrops, CropPixelSamplesThePanoramaPixelOfItsRay) {
  // Every panorama pixel has its own colour: (column % 256, row, column / 256 * 100).
  const int w = 512, h = 256;
  cv::Mat panorama(h, w, CV_8UC3);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) panorama.at<cv::Vec3b>(r, c) = cv::Vec3b(c % 256, r, (c / 256) * 100);
  const CropView view{-60.0, 15.0};
  const cv::Mat crop = RenderPerspectiveCrop(panorama, view, 128, 90.0);
  for (const auto& [col, row] : {std::pair{10, 20}, std::pair{64, 64}, std::pair{120, 100}}) {
    const Eigen::Vector2d pixel = PanoramaPixelOfDirection(CropPixelDirection(view, col, row, 128, 90.0), w, h);
    const cv::Vec3b colour = crop.at<cv::Vec3b>(row, col);
    // Bilinear interpolation between neighbours of one colour ramp: within one step of the nearest pixel.
    EXPECT_NEAR(colour[0] + 256 * (colour[2] / 100), pixel.x(), 1.0);
    EXPECT_NEAR(colour[1], pixel.y(), 1.0);
  }
}

// Centroid (column, row) of the bright pixels of a crop.
Eigen::Vector2d BrightCentroid(const cv::Mat& crop) {
  cv::Mat gray;
  cv::cvtColor(crop, gray, cv::COLOR_BGR2GRAY);
  const cv::Moments m = cv::moments(gray > 128, /*binaryImage=*/true);
  EXPECT_GT(m.m00, 0.0);
  return {m.m10 / m.m00, m.m01 / m.m00};
}

TEST(PanoramaCrops, GroundTruthMapsAMarkerBearingFromCropOneToCropTwo) {
  // A dark panorama with one bright disc around a known direction.
  const int w = 2048, h = 1024;
  const Eigen::Vector3d marker = ExpectedViewingDirection(25.0, 10.0);
  cv::Mat panorama(h, w, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const double longitude = ((c + 0.5) / w - 0.5) * 2 * M_PI, latitude = (0.5 - (r + 0.5) / h) * M_PI;
      const Eigen::Vector3d d(std::sin(longitude) * std::cos(latitude), -std::sin(latitude),
                              std::cos(longitude) * std::cos(latitude));
      if (d.dot(marker) > std::cos(DegToRad(0.8))) panorama.at<cv::Vec3b>(r, c) = cv::Vec3b(255, 255, 255);
    }
  }
  const CropView view1{0.0, 0.0}, view2{40.0, 20.0};
  const int size = 512;  // fine pixels for a precise centroid
  const double focal = CropFocalLengthPx(size, 90.0);
  const auto bearing = [&](const cv::Mat& crop) {
    const Eigen::Vector2d p = BrightCentroid(crop);
    return Eigen::Vector3d((p.x() + 0.5 - 0.5 * size) / focal, (p.y() + 0.5 - 0.5 * size) / focal, 1).normalized();
  };
  const Eigen::Vector3d b1 = bearing(RenderPerspectiveCrop(panorama, view1, size, 90.0));
  const Eigen::Vector3d b2 = bearing(RenderPerspectiveCrop(panorama, view2, size, 90.0));
  const Eigen::Matrix3d cam2_from_cam1 = RotationMatrixFromQuaternion(CropPairRotation(view1, view2));
  EXPECT_LT(RadToDeg(std::acos(std::min(1.0, (cam2_from_cam1 * b1).dot(b2)))), 0.1);
  // And the inverse does not: the test can tell the direction of the rotation.
  EXPECT_GT(RadToDeg(std::acos(std::min(1.0, (cam2_from_cam1.transpose() * b1).dot(b2)))), 10.0);
}

}  // namespace
}  // namespace colmapx
