#include "model/network_input.h"
#include "common/units.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace colmapx {

torch::Tensor RgbTensorFromImage(const cv::Mat& bgr) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return torch::from_blob(rgb.data, {rgb.rows, rgb.cols, 3}, torch::kUInt8).permute({2, 0, 1}).clone();
}

torch::Tensor NormalizeForNetwork(const torch::Tensor& rgb_uint8) {
  static const torch::Tensor mean = torch::tensor({0.485f, 0.456f, 0.406f}).view({1, 3, 1, 1});
  static const torch::Tensor std = torch::tensor({0.229f, 0.224f, 0.225f}).view({1, 3, 1, 1});
  return (rgb_uint8.to(torch::kFloat32) / 255.0f - mean) / std;
}

namespace {

// The side of the centred square of the original image that becomes the crop.
int CropSquareSide(const cv::Size& image_size, double fov_deg, double focal_px) {
  if (!(fov_deg > 0.0 && fov_deg < 180.0)) {
    throw std::invalid_argument("field of view " + std::to_string(fov_deg) + " deg: must be in (0, 180)");
  }
  if (!(focal_px > 0.0)) return std::min(image_size.width, image_size.height);
  return static_cast<int>(std::lround(2.0 * focal_px * std::tan(0.5 * DegToRad(fov_deg))));
}

}  // namespace

cv::Point2d NetworkCropPixel(const cv::Size& image_size, int size, double fov_deg, double focal_px, double column,
                             double row) {
  const double scale = static_cast<double>(size) / CropSquareSide(image_size, fov_deg, focal_px);
  return {0.5 * size + (column - 0.5 * image_size.width) * scale, 0.5 * size + (row - 0.5 * image_size.height) * scale};
}

cv::Mat NetworkCropOfImage(const cv::Mat& bgr, int size, double fov_deg, double focal_px) {
  const int shorter = std::min(bgr.cols, bgr.rows);
  const int side = CropSquareSide(bgr.size(), fov_deg, focal_px);
  cv::Mat square;
  if (side <= shorter) {
    square = bgr(cv::Rect((bgr.cols - side) / 2, (bgr.rows - side) / 2, side, side));
  } else {
    square = cv::Mat(side, side, CV_8UC3, cv::Scalar(0, 0, 0));
    const int width = std::min(side, bgr.cols), height = std::min(side, bgr.rows);
    bgr(cv::Rect((bgr.cols - width) / 2, (bgr.rows - height) / 2, width, height))
        .copyTo(square(cv::Rect((side - width) / 2, (side - height) / 2, width, height)));
  }
  cv::Mat crop;
  cv::resize(square, crop, cv::Size(size, size), 0, 0, side > size ? cv::INTER_AREA : cv::INTER_LINEAR);
  return crop;
}

}  // namespace colmapx
