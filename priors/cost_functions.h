// Ceres cost functions of priors/ (all of them live here).
#pragma once

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <Eigen/Geometry>

namespace colmapx {

// Relative-rotation residual log(R_j R_i^T R_ij^T) / sigma (angle-axis, 3 values), on two cam_from_world
// quaternions stored as Eigen coefficients (x, y, z, w) with ceres::EigenQuaternionManifold.
class RelativeRotationCost {
 public:
  RelativeRotationCost(const Eigen::Matrix3d& cam2_from_cam1, double sigma_rad)
      : measured_inverse_(Eigen::Quaterniond(cam2_from_cam1).conjugate()), inverse_sigma_(1.0 / sigma_rad) {}

  static ceres::CostFunction* Create(const Eigen::Matrix3d& cam2_from_cam1, double sigma_rad) {
    return new ceres::AutoDiffCostFunction<RelativeRotationCost, 3, 4, 4>(
        new RelativeRotationCost(cam2_from_cam1, sigma_rad));
  }

  template <typename T>
  bool operator()(const T* cam1_from_world, const T* cam2_from_world, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q1(cam1_from_world);
    const Eigen::Map<const Eigen::Quaternion<T>> q2(cam2_from_world);
    const Eigen::Quaternion<T> error = q2 * q1.conjugate() * measured_inverse_.cast<T>();
    const T wxyz[4] = {error.w(), error.x(), error.y(), error.z()};
    ceres::QuaternionToAngleAxis(wxyz, residual);
    for (int k = 0; k < 3; ++k) residual[k] *= T(inverse_sigma_);
    return true;
  }

 private:
  Eigen::Quaterniond measured_inverse_;
  double inverse_sigma_;
};

}  // namespace colmapx
