#include "model/crop_manhattan_frame.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "common/rotation_conventions.h"
#include "model/panorama_crops.h"

namespace colmapx {

std::vector<LineSegmentPlane> CropLineSegmentPlanes(const cv::Mat& crop_bgr, double fov_deg, double min_length_px,
                                                     double lsd_scale) {
  cv::Mat grey;
  cv::cvtColor(crop_bgr, grey, cv::COLOR_BGR2GRAY);
  std::vector<cv::Vec4f> lines;
  cv::createLineSegmentDetector(cv::LSD_REFINE_STD, lsd_scale)->detect(grey, lines);
  const double focal = CropFocalLengthPx(crop_bgr.cols, fov_deg);
  const auto ray = [&](double x, double y) {
    return Eigen::Vector3d((x + 0.5 - 0.5 * crop_bgr.cols) / focal, (y + 0.5 - 0.5 * crop_bgr.rows) / focal, 1.0);
  };
  std::vector<LineSegmentPlane> planes;
  for (const cv::Vec4f& line : lines) {
    const double length = std::hypot(line[2] - line[0], line[3] - line[1]);
    if (length < min_length_px) continue;
    const Eigen::Vector3d normal = ray(line[0], line[1]).cross(ray(line[2], line[3]));
    if (!(normal.norm() > 0)) continue;
    planes.push_back({normal.normalized(), length});
  }
  return planes;
}

void CropManhattanFrameOptions::Check() const {
  if (!(min_segment_length_px > 0)) throw std::invalid_argument("min_segment_length_px must be > 0");
  if (!(lsd_scale > 0)) throw std::invalid_argument("lsd_scale must be > 0");
  frame.Check();
}

GroupManhattanFrame CropManhattanFrame(const cv::Mat& crop_bgr, double fov_deg,
                                       const CropManhattanFrameOptions& options) {
  const std::vector<LineSegmentPlane> segments =
      CropLineSegmentPlanes(crop_bgr, fov_deg, options.min_segment_length_px, options.lsd_scale);
  const ManhattanFrameEstimate estimate = EstimateManhattanFrame(segments, options.frame);
  if (!estimate.found) {
    GroupManhattanFrame none;
    none.failure = estimate.failure;
    return none;
  }
  GroupManhattanFrameOptions group_options;
  group_options.min_agreeing_images = 1;
  group_options.max_up_angle_deg = options.frame.max_vertical_tilt_deg;
  return CombineGroupManhattanFrames({GroupImageFrame{0, Eigen::Matrix3d::Identity(), estimate.cam_from_frame}},
                                     group_options);
}

std::optional<ManhattanSnap> SnapToManhattanFrames(const Eigen::Matrix3d& cam2_from_cam1,
                                                   const GroupManhattanFrame& frame1,
                                                   const GroupManhattanFrame& frame2) {
  if (!frame1.found || !frame2.found) return std::nullopt;
  std::optional<ManhattanSnap> nearest;
  for (const Eigen::Matrix3d& candidate : ManhattanBridgeCandidates(frame1, frame2)) {
    const double angle = GeodesicErrorDeg(candidate, cam2_from_cam1);
    if (!nearest || angle < nearest->angle_to_estimate_deg) nearest = ManhattanSnap{candidate, angle};
  }
  return nearest;
}

}  // namespace colmapx
