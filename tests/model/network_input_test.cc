// The network's crop of an image of any size: the centred square of the network's field of view when the
// focal length is known, the central square otherwise, and where a pixel of the image lands in it.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "model/network_input.h"

namespace colmapx {
namespace {

// A 640 x 480 image, black but for a white dot at (column, row).
cv::Mat ImageWithDot(int column, int row) {
  cv::Mat image(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::circle(image, cv::Point(column, row), 3, cv::Scalar(255, 255, 255), cv::FILLED);
  return image;
}

cv::Point2d BrightestPixel(const cv::Mat& crop) {
  cv::Mat gray;
  cv::cvtColor(crop, gray, cv::COLOR_BGR2GRAY);
  cv::Point location;
  cv::minMaxLoc(gray, nullptr, nullptr, nullptr, &location);
  return location;
}

TEST(NetworkInput, KnownFocalLengthCropsTheNetworksFieldOfView) {
  // f = 200 px: a 90 deg field of view is 400 px wide, centred.
  const cv::Mat image = ImageWithDot(520, 240);
  const cv::Mat crop = NetworkCropOfImage(image, 128, 90.0, 200.0);
  ASSERT_EQ(crop.size(), cv::Size(128, 128));
  const cv::Point2d expected = NetworkCropPixel(image.size(), 128, 90.0, 200.0, 520, 240);
  EXPECT_NEAR(expected.x, 64 + 200 * 128.0 / 400, 1e-9);
  EXPECT_NEAR(expected.y, 64, 1e-9);
  EXPECT_LE(cv::norm(BrightestPixel(crop) - expected), 2.0);
}

TEST(NetworkInput, UnknownFocalLengthTakesTheCentralSquareAndWideFieldsArePadded) {
  const cv::Mat image = ImageWithDot(120, 100);
  const cv::Point2d expected = NetworkCropPixel(image.size(), 128, 90.0, 0.0, 120, 100);
  EXPECT_NEAR(expected.x, 64 + (120 - 320) * 128.0 / 480, 1e-9);
  EXPECT_LE(cv::norm(BrightestPixel(NetworkCropOfImage(image, 128, 90.0, 0.0)) - expected), 2.0);
  // f = 100 px: 90 deg are 200 px, narrower than the image's 480; f = 400: 800 px, padded with black.
  const cv::Mat padded = NetworkCropOfImage(cv::Mat(480, 640, CV_8UC3, cv::Scalar(255, 255, 255)), 128, 90.0, 400.0);
  EXPECT_EQ(padded.at<cv::Vec3b>(64, 64), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(padded.at<cv::Vec3b>(2, 64), cv::Vec3b(0, 0, 0));
  EXPECT_THROW(NetworkCropOfImage(image, 128, 0.0, 200.0), std::invalid_argument);
  EXPECT_THROW(NetworkCropOfImage(image, 128, 180.0, 200.0), std::invalid_argument);
}

}  // namespace
}  // namespace colmapx
