// The one place that owns the project's rotation conventions. Everything else calls these functions
// instead of re-deriving them.
//
// - Poses are COLMAP's: world->camera, x_cam = R * x_world + t; camera centre C = -R^T t.
//   Camera axes x right, y down, z forward.
// - Quaternions are Hamilton, stored (w, x, y, z) like COLMAP's qvec. q and -q are the same rotation:
//   comparisons and distances here are sign-invariant.
// - A relative rotation is R_rel = R2 * R1^T: it maps camera-1 coordinates to camera-2 coordinates, the
//   same as COLMAP's cam2_from_cam1 of two-view geometries and of the rotation_priors table.
// - Cai et al. (DenseCorrVol, and the cascaded-attention paper that reuses their data) describe a crop
//   by yaw x and pitch y in radians and use M(x, y) = Ry(-y) * Rx(x) in axes x up, y right, z forward;
//   their ground truth M(x2, y2) * M(x1, y1)^T is a relative rotation in the sense above, in their axes.
//   One fixed permutation T (COLMAP camera axes -> Cai axes) converts: R_colmap = T^T * R_cai * T.
// - Overlap classes by the geodesic angle of the ground-truth relative rotation: Large < 45 deg,
//   Small 45-90 deg (both ends included), None > 90 deg.
#pragma once

#include <Eigen/Core>

namespace colmapx {

// Hamilton quaternion (w, x, y, z).
using QuaternionWxyz = Eigen::Vector4d;

// --- quaternion / matrix / angle-axis ------------------------------------------------------------------
// Normalizes q first. Fails (std::invalid_argument) on a zero or non-finite quaternion.
Eigen::Matrix3d RotationMatrixFromQuaternion(const QuaternionWxyz& q);
// The unit quaternion with w >= 0 (the canonical one of the pair q, -q).
QuaternionWxyz QuaternionFromRotationMatrix(const Eigen::Matrix3d& R);
// Normalized, and the sign chosen so that w >= 0 (for w == 0 the first non-zero component is positive).
QuaternionWxyz CanonicalQuaternion(const QuaternionWxyz& q);
QuaternionWxyz InverseQuaternion(const QuaternionWxyz& q);
// q_a * q_b, i.e. the rotation R(q_a) * R(q_b).
QuaternionWxyz ComposeQuaternions(const QuaternionWxyz& q_a, const QuaternionWxyz& q_b);
// Rotation vector (axis * angle), angle in [0, pi], radians.
Eigen::Vector3d AngleAxisFromRotationMatrix(const Eigen::Matrix3d& R);
Eigen::Matrix3d RotationMatrixFromAngleAxis(const Eigen::Vector3d& angle_axis);
// The rotation nearest to M in the Frobenius norm (SVD; the smallest singular direction flipped when
// det(U V^T) < 0). For a matrix known only up to sign (a homography), fix the sign before calling.
Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& M);

// --- poses and relative rotations ----------------------------------------------------------------------
// C = -R^T t for a world->camera pose (R, t).
Eigen::Vector3d CameraCenter(const Eigen::Matrix3d& cam_from_world_rotation,
                             const Eigen::Vector3d& cam_from_world_translation);
// R2 * R1^T: cam2_from_cam1 for world->camera rotations R1, R2.
Eigen::Matrix3d RelativeRotation(const Eigen::Matrix3d& cam1_from_world, const Eigen::Matrix3d& cam2_from_world);
QuaternionWxyz RelativeRotation(const QuaternionWxyz& cam1_from_world, const QuaternionWxyz& cam2_from_world);

// --- comparison and error --------------------------------------------------------------------------------
// Rotation angle of R in degrees, in [0, 180].
double RotationAngleDeg(const Eigen::Matrix3d& R);
// The angle between the two cameras' optical axes, in degrees: camera 2's axis in camera 1's frame is
// R^T e_z, so its angle to e_z is acos(R(2, 2)).
double OpticalAxisAngleDeg(const Eigen::Matrix3d& cam2_from_cam1);
// acos((tr(R_pred^T R_gt) - 1) / 2) in degrees, the cosine clamped to [-1, 1].
double GeodesicErrorDeg(const Eigen::Matrix3d& R_pred, const Eigen::Matrix3d& R_gt);
double GeodesicErrorDeg(const QuaternionWxyz& q_pred, const QuaternionWxyz& q_gt);
// min(|a - b|, |a + b|) of the normalized quaternions: 0 for q and -q.
double SignInvariantQuaternionDistance(const QuaternionWxyz& a, const QuaternionWxyz& b);
bool IsSameRotation(const QuaternionWxyz& a, const QuaternionWxyz& b, double tolerance_deg);
// The error of a predicted cam2_from_cam1 split into its turn about camera 2's world-up direction (a unit
// vector in camera 2's frame: the relative-yaw error) and the turn left after it (tilt: pitch and roll),
// by the twist-swing decomposition of R_pred * R_gt^T; both in [0, 180] degrees, the same for q and -q.
struct YawTiltErrorDeg {
  double yaw_deg = 0.0;
  double tilt_deg = 0.0;
};
YawTiltErrorDeg SplitErrorAboutUp(const QuaternionWxyz& q_pred, const QuaternionWxyz& q_gt,
                                  const Eigen::Vector3d& up_in_cam2);

enum class OverlapClass { kLarge, kSmall, kNone };
OverlapClass OverlapClassFromAngleDeg(double relative_rotation_angle_deg);
const char* OverlapClassName(OverlapClass overlap_class);

// --- Cai et al.'s crop parameterization ------------------------------------------------------------------
// M(yaw, pitch) = Ry(-pitch) * Rx(yaw) in Cai's axes (x up, y right, z forward): yaw > 0 turns right,
// pitch > 0 looks up. World->camera.
Eigen::Matrix3d CaiViewMatrix(double yaw_rad, double pitch_rad);
// Their ground truth M(yaw2, pitch2) * M(yaw1, pitch1)^T, in their axes.
Eigen::Matrix3d CaiRelativeRotation(double yaw1_rad, double pitch1_rad, double yaw2_rad, double pitch2_rad);
// T: COLMAP camera coordinates (x right, y down, z forward) -> Cai's (x up, y right, z forward).
Eigen::Matrix3d ColmapToCaiAxes();
Eigen::Matrix3d ColmapRotationFromCai(const Eigen::Matrix3d& R_cai);
Eigen::Matrix3d CaiRotationFromColmap(const Eigen::Matrix3d& R_colmap);
// A relative rotation cam2_from_cam1 as the turn of camera 2 against camera 1, in degrees: yaw (> 0 turns
// right), then pitch (> 0 looks up), then roll about the new optical axis; for two panorama crops of
// roll 0 and pitch 0 for the first, these are the second crop's yaw and pitch. Inverse of
// RelativeRotationFromYawPitchRoll.
Eigen::Vector3d YawPitchRollDegFromRelativeRotation(const Eigen::Matrix3d& cam2_from_cam1);
Eigen::Matrix3d RelativeRotationFromYawPitchRoll(double yaw_deg, double pitch_deg, double roll_deg);
// World->camera rotation of a panorama crop in COLMAP axes, with the world frame = the camera frame of
// the crop at yaw = pitch = 0 (x right, y down, z forward).
Eigen::Matrix3d PanoramaCropCamFromWorld(double yaw_rad, double pitch_rad);
// A pair with both crops mirrored left-right (camera x negated, M = diag(-1, 1, 1)) is a pair of the
// mirrored scene with relative rotation M * R * M: the quaternion (w, x, y, z) becomes (w, x, -y, -z).
// A panorama crop's yaw becomes -yaw, its pitch stays.
inline constexpr double kMirroredPairQuaternionSigns[4] = {1.0, 1.0, -1.0, -1.0};
QuaternionWxyz MirroredPairRotation(const QuaternionWxyz& cam2_from_cam1);

}  // namespace colmapx
