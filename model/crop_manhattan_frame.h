// The Manhattan frame of a network crop (priors/manhattan_frame.h) and what two of them say about a pair.
// In a scene built along three orthogonal directions (rooms, corridors, streets), two upright crops' frames
// leave four relative rotations, a quarter turn about the vertical apart, whether or not the crops
// overlap (priors/manhattan_bridge_candidates.h, with each crop a group of one image). A network estimate
// within 45 deg of yaw of the truth picks the right one, and the frames make it as precise as their lines.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "priors/manhattan_bridge_candidates.h"
#include "priors/manhattan_frame.h"

namespace colmapx {

// The crop's line segments (OpenCV's LSD) of at least `min_length_px`, as interpretation planes through the
// crop's pinhole camera (square, `fov_deg`, pixel centres as panorama_crops.h makes them).
std::vector<LineSegmentPlane> CropLineSegmentPlanes(const cv::Mat& crop_bgr, double fov_deg, double min_length_px,
                                                     double lsd_scale);

struct CropManhattanFrameOptions {
  double min_segment_length_px = 6.0;
  // LSD's scale: a 128-pixel crop upsampled 1.5x gives frames 1.4 deg from the truth at the median
  // against 1.9 deg at LSD's default 0.8, and 18 % of them more than 5 deg off against 26 % (validation
  // crops of the rendered rooms).
  double lsd_scale = 1.5;
  ManhattanFrameOptions frame = [] {
    ManhattanFrameOptions options;
    options.max_vertical_tilt_deg = 50.0;  // the crops' pitch reaches 45 deg outdoors
    options.min_segments_per_direction = 4;
    return options;
  }();

  void Check() const;
};

// The crop's frame as a group of one image (group = camera); found == false, with the failure, when its
// segments show none.
GroupManhattanFrame CropManhattanFrame(const cv::Mat& crop_bgr, double fov_deg, const CropManhattanFrameOptions& options);

// Beyond this angle from an estimate a candidate is no longer the only one that near: they lie a quarter
// turn apart.
inline constexpr double kMaxManhattanSnapDeg = 45.0;

struct ManhattanSnap {
  Eigen::Matrix3d cam2_from_cam1 = Eigen::Matrix3d::Identity();  // the candidate nearest to the estimate
  double angle_to_estimate_deg = 0.0;
};

// Of the relative rotations the two crops' frames allow, the one nearest (geodesic) to `cam2_from_cam1`;
// nothing when either crop has no frame.
std::optional<ManhattanSnap> SnapToManhattanFrames(const Eigen::Matrix3d& cam2_from_cam1,
                                                   const GroupManhattanFrame& frame1,
                                                   const GroupManhattanFrame& frame2);

}  // namespace colmapx
