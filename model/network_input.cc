#include "model/network_input.h"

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

cv::Mat NetworkCropOfImage(const cv::Mat& bgr, int size, double fov_deg, double focal_px) {
  int side = std::min(bgr.cols, bgr.rows);
  if (focal_px > 0.0) {
    const double wanted = 2.0 * focal_px * std::tan(0.5 * fov_deg * M_PI / 180.0);
    if (wanted > side + 1.0) {
      throw std::invalid_argument("the image covers less than the network's " + std::to_string(fov_deg) +
                                  " deg field of view (focal length " + std::to_string(focal_px) + " px, " +
                                  std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) + " pixels)");
    }
    side = std::min(side, static_cast<int>(std::lround(wanted)));
  }
  const cv::Rect centre((bgr.cols - side) / 2, (bgr.rows - side) / 2, side, side);
  cv::Mat crop;
  cv::resize(bgr(centre), crop, cv::Size(size, size), 0, 0, side > size ? cv::INTER_AREA : cv::INTER_LINEAR);
  return crop;
}

}  // namespace colmapx
