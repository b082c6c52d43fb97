#include "plugin/sfm/camera_layout_drawing.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

namespace colmapx {
namespace {

constexpr int kPanelSize = 520;
constexpr int kMargin = 50;

cv::Scalar PartColour(int part) {
  static const cv::Scalar palette[] = {{180, 119, 31},  {14, 127, 255}, {44, 160, 44},   {40, 39, 214},
                                       {189, 103, 148}, {75, 86, 140},  {194, 119, 227}, {34, 189, 188}};
  return part < 0 ? cv::Scalar(160, 160, 160) : palette[part % 8];
}

// The page's axes in world coordinates: right, forward (up the page) and the viewer's up.
struct PageFrame {
  Eigen::Vector3d right, forward, up;
};

PageFrame FrameOf(const CameraLayout& layout) {
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  for (const Eigen::Matrix3d& R : layout.cam_from_world) up -= R.row(1).transpose();  // image y points down
  up = up.norm() > 1e-9 ? up.normalized() : Eigen::Vector3d::UnitZ();
  const int first_part = *std::min_element(layout.parts.begin(), layout.parts.end(),
                                           [](int a, int b) { return (a < 0 ? 1 << 30 : a) < (b < 0 ? 1 << 30 : b); });
  Eigen::Vector3d forward = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < layout.cam_from_world.size(); ++k) {
    if (layout.parts[k] == first_part) forward += layout.cam_from_world[k].row(2).transpose();
  }
  forward -= forward.dot(up) * up;
  if (forward.norm() < 1e-9) forward = up.unitOrthogonal();
  forward.normalize();
  return {forward.cross(up), forward, up};
}

void DrawPanel(const CameraLayout& layout, cv::Mat panel) {
  cv::putText(panel, layout.title, {15, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  if (layout.centers.empty()) {
    cv::putText(panel, "no cameras", {15, kPanelSize / 2}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(90, 90, 90), 1,
                cv::LINE_AA);
    return;
  }
  const PageFrame page = FrameOf(layout);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& c : layout.centers) mean += c;
  mean /= layout.centers.size();
  std::vector<cv::Point2d> flat;
  double extent = 0.0;
  for (const Eigen::Vector3d& c : layout.centers) {
    flat.emplace_back((c - mean).dot(page.right), (c - mean).dot(page.forward));
    extent = std::max({extent, std::abs(flat.back().x), std::abs(flat.back().y)});
  }
  const double half = kPanelSize / 2.0 - kMargin;
  const double scale = extent > 1e-9 ? half / extent : 1.0;
  const double arrow = extent > 1e-9 ? 0.25 * half : 0.8 * half;  // co-located cameras: rays from one point
  const cv::Point2d centre(kPanelSize / 2.0, kPanelSize / 2.0 + 10);
  for (size_t k = 0; k < flat.size(); ++k) {
    const cv::Point2d at = centre + cv::Point2d(flat[k].x, -flat[k].y) * scale;
    const Eigen::Vector3d view = layout.cam_from_world[k].row(2).transpose();
    const cv::Point2d direction(view.dot(page.right), -view.dot(page.forward));
    const cv::Scalar colour = PartColour(layout.parts[k]);
    cv::line(panel, at, at + direction * arrow, colour, 2, cv::LINE_AA);
    cv::circle(panel, at, 5, colour, cv::FILLED, cv::LINE_AA);
    cv::circle(panel, at, 5, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  }
}

}  // namespace

cv::Mat DrawCameraLayouts(const std::vector<CameraLayout>& layouts) {
  const int panels = std::max<int>(1, layouts.size());
  cv::Mat image(kPanelSize + 30, panels * kPanelSize, CV_8UC3, cv::Scalar(255, 255, 255));
  for (size_t k = 0; k < layouts.size(); ++k) {
    DrawPanel(layouts[k], image(cv::Rect(static_cast<int>(k) * kPanelSize, 0, kPanelSize, kPanelSize)));
    if (k > 0) {
      cv::line(image, {static_cast<int>(k) * kPanelSize, 0}, {static_cast<int>(k) * kPanelSize, kPanelSize},
               cv::Scalar(200, 200, 200), 1);
    }
  }
  cv::putText(image,
              "seen from above; dot: camera centre, line: viewing direction; colour: part (stock model or group)",
              {15, kPanelSize + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return image;
}

}  // namespace colmapx
