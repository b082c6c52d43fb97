#include "model/panorama_crops.h"

#include <cmath>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "common/rotation_conventions.h"
#include "common/units.h"

namespace colmapx {
namespace {

constexpr int kBorder = 2;  // wrapped / replicated pixels around the panorama for interpolation

}  // namespace

double CropFocalLengthPx(int size, double fov_deg) { return 0.5 * size / std::tan(0.5 * DegToRad(fov_deg)); }

Eigen::Vector2d PanoramaPixelOfDirection(const Eigen::Vector3d& direction, int panorama_width, int panorama_height) {
  const double longitude = std::atan2(direction.x(), direction.z());
  const double latitude = std::atan2(-direction.y(), std::hypot(direction.x(), direction.z()));
  return {(longitude / (2.0 * M_PI) + 0.5) * panorama_width - 0.5, (0.5 - latitude / M_PI) * panorama_height - 0.5};
}

Eigen::Vector3d PanoramaDirectionOfPixel(double column, double row, int panorama_width, int panorama_height) {
  const double longitude = ((column + 0.5) / panorama_width - 0.5) * 2.0 * M_PI;
  const double latitude = (0.5 - (row + 0.5) / panorama_height) * M_PI;
  return {std::cos(latitude) * std::sin(longitude), -std::sin(latitude), std::cos(latitude) * std::cos(longitude)};
}

Eigen::Matrix3d CropCamFromPanorama(const CropView& view) {
  return PanoramaCropCamFromWorld(DegToRad(view.yaw_deg), DegToRad(view.pitch_deg));
}

Eigen::Vector3d CropPixelDirection(const CropView& view, double column, double row, int size, double fov_deg) {
  const double focal = CropFocalLengthPx(size, fov_deg);
  const Eigen::Vector3d in_camera((column + 0.5 - 0.5 * size) / focal, (row + 0.5 - 0.5 * size) / focal, 1.0);
  return (CropCamFromPanorama(view).transpose() * in_camera).normalized();
}

cv::Mat RenderPerspectiveCrop(const cv::Mat& panorama, const CropView& view, int size, double fov_deg) {
  cv::Mat source = panorama;
  const int matched_width = static_cast<int>(std::lround(size * 360.0 / fov_deg));
  if (panorama.cols > 3 * matched_width / 2) {
    cv::resize(panorama, source, cv::Size(matched_width, matched_width / 2), 0, 0, cv::INTER_AREA);
  }
  cv::Mat padded;
  cv::copyMakeBorder(source, padded, 0, 0, kBorder, kBorder, cv::BORDER_WRAP);
  cv::copyMakeBorder(padded, padded, kBorder, kBorder, 0, 0, cv::BORDER_REPLICATE);
  cv::Mat map_x(size, size, CV_32F), map_y(size, size, CV_32F);
  for (int row = 0; row < size; ++row) {
    for (int column = 0; column < size; ++column) {
      const Eigen::Vector2d pixel =
          PanoramaPixelOfDirection(CropPixelDirection(view, column, row, size, fov_deg), source.cols, source.rows);
      map_x.at<float>(row, column) = static_cast<float>(pixel.x() + kBorder);
      map_y.at<float>(row, column) = static_cast<float>(std::clamp(pixel.y(), 0.0, source.rows - 1.0) + kBorder);
    }
  }
  cv::Mat crop;
  cv::remap(padded, crop, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return crop;
}

}  // namespace colmapx
