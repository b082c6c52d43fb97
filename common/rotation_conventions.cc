#include "common/rotation_conventions.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "common/units.h"

namespace colmapx {
namespace {

Eigen::Quaterniond ToEigen(const QuaternionWxyz& q) {
  const double norm = q.norm();
  if (!std::isfinite(norm) || norm == 0.0) {
    throw std::invalid_argument("quaternion must be finite and non-zero");
  }
  return Eigen::Quaterniond(q(0) / norm, q(1) / norm, q(2) / norm, q(3) / norm);
}

QuaternionWxyz FromEigen(const Eigen::Quaterniond& q) { return QuaternionWxyz(q.w(), q.x(), q.y(), q.z()); }

}  // namespace

Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& M) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

Eigen::Matrix3d RotationMatrixFromQuaternion(const QuaternionWxyz& q) { return ToEigen(q).toRotationMatrix(); }

QuaternionWxyz QuaternionFromRotationMatrix(const Eigen::Matrix3d& R) {
  return CanonicalQuaternion(FromEigen(Eigen::Quaterniond(R)));
}

QuaternionWxyz CanonicalQuaternion(const QuaternionWxyz& q) {
  const QuaternionWxyz unit = FromEigen(ToEigen(q));
  for (int i = 0; i < 4; ++i) {
    if (unit(i) != 0.0) return unit(i) > 0.0 ? unit : QuaternionWxyz(-unit);
  }
  return unit;
}

QuaternionWxyz InverseQuaternion(const QuaternionWxyz& q) { return FromEigen(ToEigen(q).conjugate()); }

QuaternionWxyz ComposeQuaternions(const QuaternionWxyz& q_a, const QuaternionWxyz& q_b) {
  return FromEigen(ToEigen(q_a) * ToEigen(q_b));
}

Eigen::Vector3d AngleAxisFromRotationMatrix(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd angle_axis(Eigen::Quaterniond(R).normalized());
  double angle = angle_axis.angle();
  Eigen::Vector3d axis = angle_axis.axis();
  if (angle > M_PI) {  // Eigen may return (2 pi - a, -axis)
    angle = 2.0 * M_PI - angle;
    axis = -axis;
  }
  return axis * angle;
}

Eigen::Matrix3d RotationMatrixFromAngleAxis(const Eigen::Vector3d& angle_axis) {
  const double angle = angle_axis.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, angle_axis / angle).toRotationMatrix();
}

Eigen::Vector3d CameraCenter(const Eigen::Matrix3d& cam_from_world_rotation,
                             const Eigen::Vector3d& cam_from_world_translation) {
  return -cam_from_world_rotation.transpose() * cam_from_world_translation;
}

Eigen::Matrix3d RelativeRotation(const Eigen::Matrix3d& cam1_from_world, const Eigen::Matrix3d& cam2_from_world) {
  return cam2_from_world * cam1_from_world.transpose();
}

QuaternionWxyz RelativeRotation(const QuaternionWxyz& cam1_from_world, const QuaternionWxyz& cam2_from_world) {
  return CanonicalQuaternion(FromEigen(ToEigen(cam2_from_world) * ToEigen(cam1_from_world).conjugate()));
}

double RotationAngleDeg(const Eigen::Matrix3d& R) { return GeodesicErrorDeg(R, Eigen::Matrix3d::Identity()); }

double OpticalAxisAngleDeg(const Eigen::Matrix3d& cam2_from_cam1) {
  return RadToDeg(std::acos(std::clamp(cam2_from_cam1(2, 2), -1.0, 1.0)));
}

double GeodesicErrorDeg(const Eigen::Matrix3d& R_pred, const Eigen::Matrix3d& R_gt) {
  const double cosine = ((R_pred.transpose() * R_gt).trace() - 1.0) / 2.0;
  return RadToDeg(std::acos(std::clamp(cosine, -1.0, 1.0)));
}

double GeodesicErrorDeg(const QuaternionWxyz& q_pred, const QuaternionWxyz& q_gt) {
  return GeodesicErrorDeg(RotationMatrixFromQuaternion(q_pred), RotationMatrixFromQuaternion(q_gt));
}

double SignInvariantQuaternionDistance(const QuaternionWxyz& a, const QuaternionWxyz& b) {
  const QuaternionWxyz a_unit = a.normalized();
  const QuaternionWxyz b_unit = b.normalized();
  return std::min((a_unit - b_unit).norm(), (a_unit + b_unit).norm());
}

bool IsSameRotation(const QuaternionWxyz& a, const QuaternionWxyz& b, double tolerance_deg) {
  return GeodesicErrorDeg(a, b) <= tolerance_deg;
}

YawTiltErrorDeg SplitErrorAboutUp(const QuaternionWxyz& q_pred, const QuaternionWxyz& q_gt,
                                  const Eigen::Vector3d& up_in_cam2) {
  const Eigen::Matrix3d error = RotationMatrixFromQuaternion(q_pred) * RotationMatrixFromQuaternion(q_gt).transpose();
  const QuaternionWxyz q = QuaternionFromRotationMatrix(error);  // w >= 0
  const Eigen::Vector3d up = up_in_cam2.normalized();
  const double along_up = q.tail<3>().dot(up);
  QuaternionWxyz twist(q(0), along_up * up(0), along_up * up(1), along_up * up(2));
  // Within 1e-4 deg of a half turn about an axis across the up, the twist is undetermined: none is taken.
  if (twist.norm() < 1e-6) twist = QuaternionWxyz(1, 0, 0, 0);
  twist.normalize();
  YawTiltErrorDeg split;
  split.yaw_deg = RadToDeg(2.0 * std::atan2(twist.tail<3>().norm(), twist(0)));
  split.tilt_deg = RotationAngleDeg(error * RotationMatrixFromQuaternion(twist).transpose());
  return split;
}

OverlapClass OverlapClassFromAngleDeg(double relative_rotation_angle_deg) {
  if (relative_rotation_angle_deg < 45.0) return OverlapClass::kLarge;
  if (relative_rotation_angle_deg <= 90.0) return OverlapClass::kSmall;
  return OverlapClass::kNone;
}

const char* OverlapClassName(OverlapClass overlap_class) {
  switch (overlap_class) {
    case OverlapClass::kLarge:
      return "Large";
    case OverlapClass::kSmall:
      return "Small";
    case OverlapClass::kNone:
      return "None";
  }
  return "?";
}

Eigen::Matrix3d CaiViewMatrix(double yaw_rad, double pitch_rad) {
  const Eigen::Matrix3d Rx = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d Ry = Eigen::AngleAxisd(-pitch_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return Ry * Rx;
}

Eigen::Matrix3d CaiRelativeRotation(double yaw1_rad, double pitch1_rad, double yaw2_rad, double pitch2_rad) {
  return CaiViewMatrix(yaw2_rad, pitch2_rad) * CaiViewMatrix(yaw1_rad, pitch1_rad).transpose();
}

Eigen::Matrix3d ColmapToCaiAxes() {
  Eigen::Matrix3d T;
  T << 0, -1, 0,  // up = -down
      1, 0, 0,    // right = right
      0, 0, 1;    // forward = forward
  return T;
}

Eigen::Matrix3d ColmapRotationFromCai(const Eigen::Matrix3d& R_cai) {
  const Eigen::Matrix3d T = ColmapToCaiAxes();
  return T.transpose() * R_cai * T;
}

Eigen::Matrix3d CaiRotationFromColmap(const Eigen::Matrix3d& R_colmap) {
  const Eigen::Matrix3d T = ColmapToCaiAxes();
  return T * R_colmap * T.transpose();
}

Eigen::Matrix3d PanoramaCropCamFromWorld(double yaw_rad, double pitch_rad) {
  return ColmapRotationFromCai(CaiViewMatrix(yaw_rad, pitch_rad));
}

QuaternionWxyz MirroredPairRotation(const QuaternionWxyz& cam2_from_cam1) {
  return cam2_from_cam1.cwiseProduct(Eigen::Map<const Eigen::Vector4d>(kMirroredPairQuaternionSigns));
}

// cam1_from_cam2 = Ry(yaw) * Rx(pitch) * Rz(roll) in COLMAP axes: Ry(yaw) turns z towards +x (right),
// Rx(pitch) turns z towards -y (up, y points down).
Eigen::Matrix3d RelativeRotationFromYawPitchRoll(double yaw_deg, double pitch_deg, double roll_deg) {
  const Eigen::Matrix3d cam1_from_cam2 = (Eigen::AngleAxisd(DegToRad(yaw_deg), Eigen::Vector3d::UnitY()) *
                                          Eigen::AngleAxisd(DegToRad(pitch_deg), Eigen::Vector3d::UnitX()) *
                                          Eigen::AngleAxisd(DegToRad(roll_deg), Eigen::Vector3d::UnitZ()))
                                             .toRotationMatrix();
  return cam1_from_cam2.transpose();
}

Eigen::Vector3d YawPitchRollDegFromRelativeRotation(const Eigen::Matrix3d& cam2_from_cam1) {
  const Eigen::Matrix3d M = cam2_from_cam1.transpose();  // Ry(a) Rx(b) Rz(c)
  const double b = std::asin(std::clamp(-M(1, 2), -1.0, 1.0));
  const double a = std::atan2(M(0, 2), M(2, 2));
  const double c = std::atan2(M(1, 0), M(1, 1));
  return RadToDeg(1.0) * Eigen::Vector3d(a, b, c);
}

}  // namespace colmapx
