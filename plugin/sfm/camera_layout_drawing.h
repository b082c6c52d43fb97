// Top-down pictures of camera layouts, side by side: every camera centre with its viewing direction,
// coloured by its part (stock model or camera group; grey: none). Each panel is seen from above its own
// cameras' mean "up" (against their image y axes) and turned so that the first part looks up the page,
// so that a bridged model and the ground truth can be compared at a glance: a wrong bridge turns the
// second part's cameras away from where the truth has them.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace colmapx {

struct CameraLayout {
  std::string title;
  std::vector<Eigen::Matrix3d> cam_from_world;
  std::vector<Eigen::Vector3d> centers;
  std::vector<int> parts;  // per camera; -1: no part
};

cv::Mat DrawCameraLayouts(const std::vector<CameraLayout>& layouts);

}  // namespace colmapx
