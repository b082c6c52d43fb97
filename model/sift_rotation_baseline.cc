#include "model/sift_rotation_baseline.h"

#include <limits>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "common/option_checks.h"

namespace colmapx {

SiftRotationEstimate EstimateRotationWithSift(const cv::Mat& bgr1, const cv::Mat& bgr2, double focal_px,
                                              const SiftRotationOptions& options) {
  SiftRotationEstimate estimate;
  cv::Mat gray1, gray2;
  cv::cvtColor(bgr1, gray1, cv::COLOR_BGR2GRAY);
  cv::cvtColor(bgr2, gray2, cv::COLOR_BGR2GRAY);
  const cv::Ptr<cv::SIFT> sift = cv::SIFT::create();
  std::vector<cv::KeyPoint> keypoints1, keypoints2;
  cv::Mat descriptors1, descriptors2;
  sift->detectAndCompute(gray1, cv::noArray(), keypoints1, descriptors1);
  sift->detectAndCompute(gray2, cv::noArray(), keypoints2, descriptors2);
  if (keypoints1.size() < 2 || keypoints2.size() < 2) return estimate;
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(cv::NORM_L2).knnMatch(descriptors1, descriptors2, knn, 2);
  std::vector<cv::Point2d> points1, points2;
  for (const auto& candidates : knn) {
    if (candidates.size() == 2 && candidates[0].distance < options.ratio * candidates[1].distance) {
      points1.push_back(keypoints1[candidates[0].queryIdx].pt);
      points2.push_back(keypoints2[candidates[0].trainIdx].pt);
    }
  }
  estimate.num_matches = static_cast<int>(points1.size());
  if (estimate.num_matches < options.min_inliers) return estimate;
  // OpenCV pixel centres are at integers: the principal point of an S-pixel image is (S - 1) / 2.
  const cv::Matx33d K(focal_px, 0, 0.5 * (bgr1.cols - 1), 0, focal_px, 0.5 * (bgr1.rows - 1), 0, 0, 1);
  Eigen::Matrix3d K_eigen;
  cv::cv2eigen(cv::Mat(K), K_eigen);

  cv::Mat homography_mask, essential_mask;
  const cv::Mat H = cv::findHomography(points1, points2, cv::RANSAC, options.max_reprojection_px, homography_mask);
  const int homography_inliers = H.empty() ? 0 : cv::countNonZero(homography_mask);
  const cv::Mat E =
      cv::findEssentialMat(points1, points2, K, cv::RANSAC, 0.999, options.max_reprojection_px / 2, essential_mask);
  int essential_inliers = 0;
  cv::Mat R_essential, t;
  if (E.rows == 3 && E.cols == 3) {
    essential_inliers = cv::recoverPose(E, points1, points2, K, R_essential, t, essential_mask);
  }
  Eigen::Matrix3d R;
  // A pure rotation (and a planar scene) is explained by a homography as well as by E; prefer it then.
  if (homography_inliers >= options.min_inliers && homography_inliers >= 0.8 * essential_inliers) {
    Eigen::Matrix3d H_eigen;
    cv::cv2eigen(H, H_eigen);
    // H = lambda K R K^-1 with lambda of either sign: make the determinant positive first.
    Eigen::Matrix3d rotation_up_to_scale = K_eigen.inverse() * H_eigen * K_eigen;
    if (rotation_up_to_scale.determinant() < 0) rotation_up_to_scale = -rotation_up_to_scale;
    R = NearestRotation(rotation_up_to_scale);
    estimate.num_inliers = homography_inliers;
    estimate.model = "homography";
  } else if (essential_inliers >= options.min_inliers) {
    cv::cv2eigen(R_essential, R);
    estimate.num_inliers = essential_inliers;
    estimate.model = "essential";
  } else {
    return estimate;
  }
  estimate.has_estimate = true;
  estimate.cam2_from_cam1 = QuaternionFromRotationMatrix(R);  // x2 = R x1: cam2_from_cam1
  return estimate;
}

void SiftRotationOptions::Check() const {
  CheckOptionInRange("sift_ratio", ratio, 0.0, 1.0);
  CheckOptionInRange("sift_min_inliers", min_inliers, 5, std::numeric_limits<int>::max());
  CheckOptionPositive("sift_max_reprojection_px", max_reprojection_px);
}

}  // namespace colmapx
