// The SIFT + RANSAC baseline of the seed paper's Table 1 (OpenCV): rotation from the homography (pure
// rotation, the panorama-crop case) or the essential matrix, with the known crop intrinsics. Pairs with too
// few matches get no estimate; the evaluator counts them as failures.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "common/rotation_conventions.h"

namespace colmapx {

struct SiftRotationEstimate {
  bool has_estimate = false;
  QuaternionWxyz cam2_from_cam1 = QuaternionWxyz(1, 0, 0, 0);
  int num_matches = 0;  // after the ratio test
  int num_inliers = 0;
  std::string model;  // "homography" or "essential"
};

struct SiftRotationOptions {
  double ratio = 0.8;
  int min_inliers = 8;
  double max_reprojection_px = 2.0;

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

// Square images of the same size with principal point at the centre and `focal_px`.
SiftRotationEstimate EstimateRotationWithSift(const cv::Mat& bgr1, const cv::Mat& bgr2, double focal_px,
                                              const SiftRotationOptions& options = SiftRotationOptions());

}  // namespace colmapx
