#include "common/rotation_conventions.h"
#include "common/units.h"

#include <cmath>
#include <random>
#include <tuple>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

namespace colmapx {
namespace {

constexpr double kDeg = DegToRad(1.0);

Eigen::Matrix3d RandomRotation(std::mt19937* rng) {
  std::normal_distribution<double> normal;
  const QuaternionWxyz q(normal(*rng), normal(*rng), normal(*rng), normal(*rng));
  return RotationMatrixFromQuaternion(q);
}

void ExpectMatrixNear(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, double tolerance = 1e-12) {
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), tolerance) << "\n" << a << "\nvs\n" << b;
}

TEST(RotationConventions, QuaternionIsHamiltonWxyz) {
  // A camera looking north (world Y) with Z up: the documented example of the test scenes.
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  const QuaternionWxyz q = QuaternionFromRotationMatrix(R);
  EXPECT_NEAR(q(0), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(q(1), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(q(2), 0.0, 1e-12);
  EXPECT_NEAR(q(3), 0.0, 1e-12);
  ExpectMatrixNear(RotationMatrixFromQuaternion(q), R);
  // Hamilton: i*j = k.
  const QuaternionWxyz k = ComposeQuaternions(QuaternionWxyz(0, 1, 0, 0), QuaternionWxyz(0, 0, 1, 0));
  EXPECT_LT((k - QuaternionWxyz(0, 0, 0, 1)).norm(), 1e-12);
}

TEST(RotationConventions, RoundTripsAndCanonicalSign) {
  std::mt19937 rng(7);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Matrix3d R = RandomRotation(&rng);
    const QuaternionWxyz q = QuaternionFromRotationMatrix(R);
    EXPECT_GE(q(0), 0.0);
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
    ExpectMatrixNear(RotationMatrixFromQuaternion(q), R);
    ExpectMatrixNear(RotationMatrixFromQuaternion(-q), R);
    ExpectMatrixNear(RotationMatrixFromAngleAxis(AngleAxisFromRotationMatrix(R)), R, 1e-9);
    EXPECT_LE(AngleAxisFromRotationMatrix(R).norm(), M_PI + 1e-12);
    EXPECT_LT((CanonicalQuaternion(-3.0 * q) - q).norm(), 1e-12);
  }
  ExpectMatrixNear(RotationMatrixFromAngleAxis(Eigen::Vector3d::Zero()), Eigen::Matrix3d::Identity());
  EXPECT_THROW(RotationMatrixFromQuaternion(QuaternionWxyz::Zero()), std::invalid_argument);
  EXPECT_THROW(RotationMatrixFromQuaternion(QuaternionWxyz(NAN, 0, 0, 0)), std::invalid_argument);
}

TEST(RotationConventions, RelativeRotationMapsCamera1ToCamera2) {
  std::mt19937 rng(11);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Matrix3d R1 = RandomRotation(&rng), R2 = RandomRotation(&rng);
    const Eigen::Vector3d t1 = Eigen::Vector3d::Random(), t2 = Eigen::Vector3d::Random();
    const Eigen::Vector3d X = Eigen::Vector3d::Random();
    const Eigen::Vector3d x1 = R1 * X + t1, x2 = R2 * X + t2;
    const Eigen::Matrix3d R_rel = RelativeRotation(R1, R2);
    EXPECT_LT((R_rel * (x1 - t1) - (x2 - t2)).norm(), 1e-12);
    const QuaternionWxyz q_rel = RelativeRotation(QuaternionFromRotationMatrix(R1), QuaternionFromRotationMatrix(R2));
    ExpectMatrixNear(RotationMatrixFromQuaternion(q_rel), R_rel);
    EXPECT_LT((R1 * CameraCenter(R1, t1) + t1).norm(), 1e-12);
  }
}

TEST(RotationConventions, GeodesicErrorIsSignInvariantAndClamped) {
  const Eigen::Matrix3d Rz30 = RotationMatrixFromAngleAxis(Eigen::Vector3d(0, 0, 30 * kDeg));
  EXPECT_NEAR(GeodesicErrorDeg(Rz30, Eigen::Matrix3d::Identity()), 30.0, 1e-9);
  EXPECT_NEAR(RotationAngleDeg(RotationMatrixFromAngleAxis(Eigen::Vector3d(M_PI, 0, 0))), 180.0, 1e-9);
  const QuaternionWxyz q = QuaternionFromRotationMatrix(Rz30);
  EXPECT_NEAR(GeodesicErrorDeg(q, -q), 0.0, 1e-6);
  EXPECT_NEAR(SignInvariantQuaternionDistance(q, -q), 0.0, 1e-15);
  EXPECT_NEAR(SignInvariantQuaternionDistance(q, 2.0 * q), 0.0, 1e-15);
  EXPECT_TRUE(IsSameRotation(q, -q, 1e-6));
  EXPECT_FALSE(IsSameRotation(q, QuaternionWxyz(1, 0, 0, 0), 29.0));
  // A cosine a rounding error above 1 must not give NaN.
  const Eigen::Matrix3d scaled = Eigen::Matrix3d::Identity() * (1.0 + 1e-12);
  EXPECT_EQ(GeodesicErrorDeg(scaled, Eigen::Matrix3d::Identity()), 0.0);
}

TEST(RotationConventions, ErrorSplitsIntoYawAboutUpAndTilt) {
  std::mt19937 rng(5);
  const Eigen::Vector3d up = Eigen::Vector3d(0.1, -0.9, 0.35).normalized();  // a pitched, slightly rolled camera
  const Eigen::Vector3d across = up.cross(Eigen::Vector3d::UnitZ()).normalized();
  const auto turn = [](const Eigen::Vector3d& axis, double deg) {
    return RotationMatrixFromAngleAxis(axis.normalized() * deg * kDeg);
  };
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d truth = RandomRotation(&rng);
    const QuaternionWxyz q_gt = QuaternionFromRotationMatrix(truth);
    const auto split = [&](const Eigen::Matrix3d& error) {
      return SplitErrorAboutUp(QuaternionFromRotationMatrix(error * truth), q_gt, up);
    };
    const YawTiltErrorDeg yaw_only = split(turn(up, 37.0));
    EXPECT_NEAR(yaw_only.yaw_deg, 37.0, 1e-6);
    EXPECT_NEAR(yaw_only.tilt_deg, 0.0, 1e-5);
    const YawTiltErrorDeg tilt_only = split(turn(across, 8.0));
    EXPECT_NEAR(tilt_only.yaw_deg, 0.0, 1e-6);
    EXPECT_NEAR(tilt_only.tilt_deg, 8.0, 1e-6);
    // A tilt after a yaw error: each part found, whatever the sign of either quaternion.
    const Eigen::Matrix3d both = turn(across.cross(up) + 0.5 * across, 6.0) * turn(up, -150.0);
    const YawTiltErrorDeg both_split = split(both);
    EXPECT_NEAR(both_split.yaw_deg, 150.0, 1e-6);
    EXPECT_NEAR(both_split.tilt_deg, 6.0, 1e-6);
    const YawTiltErrorDeg flipped = SplitErrorAboutUp(-QuaternionFromRotationMatrix(both * truth), -q_gt, up);
    EXPECT_NEAR(flipped.yaw_deg, 150.0, 1e-6);
    EXPECT_NEAR(flipped.tilt_deg, 6.0, 1e-6);
  }
  // A half turn about an axis across the up: all tilt.
  const YawTiltErrorDeg half_turn = SplitErrorAboutUp(
      QuaternionFromRotationMatrix(turn(across, 180.0)), QuaternionWxyz(1, 0, 0, 0), up);
  EXPECT_NEAR(half_turn.yaw_deg, 0.0, 1e-6);
  EXPECT_NEAR(half_turn.tilt_deg, 180.0, 1e-6);
}

TEST(RotationConventions, OverlapClassBoundaries) {
  EXPECT_EQ(OverlapClassFromAngleDeg(0.0), OverlapClass::kLarge);
  EXPECT_EQ(OverlapClassFromAngleDeg(44.999), OverlapClass::kLarge);
  EXPECT_EQ(OverlapClassFromAngleDeg(45.0), OverlapClass::kSmall);
  EXPECT_EQ(OverlapClassFromAngleDeg(90.0), OverlapClass::kSmall);
  EXPECT_EQ(OverlapClassFromAngleDeg(90.001), OverlapClass::kNone);
  EXPECT_STREQ(OverlapClassName(OverlapClass::kNone), "None");
}

TEST(RotationConventions, CaiViewMatrixMatchesTheirFormula) {
  // Their closed form: a = yaw, b = -pitch,
  // [[cos b, sin a sin b, cos a sin b], [0, cos a, -sin a], [-sin b, sin a cos b, cos a cos b]].
  const double a = 0.7, b = -(-0.3);
  Eigen::Matrix3d expected;
  expected << std::cos(b), std::sin(a) * std::sin(b), std::cos(a) * std::sin(b),  //
      0, std::cos(a), -std::sin(a),                                               //
      -std::sin(b), std::sin(a) * std::cos(b), std::cos(a) * std::cos(b);
  ExpectMatrixNear(CaiViewMatrix(0.7, -0.3), expected);
}

TEST(RotationConventions, CaiGroundTruthInColmapAxes) {
  // Yaw +90: camera 2 looks along camera 1's right (+x in COLMAP camera axes).
  const Eigen::Matrix3d yaw90 = ColmapRotationFromCai(CaiRelativeRotation(0, 0, 90 * kDeg, 0));
  EXPECT_LT((yaw90 * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  // Pitch +90: camera 2 looks along camera 1's up (-y in COLMAP camera axes).
  const Eigen::Matrix3d pitch90 = ColmapRotationFromCai(CaiRelativeRotation(0, 0, 0, 90 * kDeg));
  EXPECT_LT((pitch90 * -Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(), 1e-12);

  std::mt19937 rng(3);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI), pitch(-M_PI / 4, M_PI / 4);
  for (int i = 0; i < 100; ++i) {
    const double y1 = yaw(rng), p1 = pitch(rng), y2 = yaw(rng), p2 = pitch(rng);
    const Eigen::Matrix3d R1 = PanoramaCropCamFromWorld(y1, p1), R2 = PanoramaCropCamFromWorld(y2, p2);
    // A crop's viewing direction in the COLMAP world (x right, y down, z forward at yaw = pitch = 0).
    const Eigen::Vector3d forward(std::sin(y1) * std::cos(p1), -std::sin(p1), std::cos(y1) * std::cos(p1));
    EXPECT_LT((R1.transpose() * Eigen::Vector3d::UnitZ() - forward).norm(), 1e-12);
    // Their ground truth, permuted, is our relative rotation; the geodesic angle needs no permutation.
    const Eigen::Matrix3d R_cai = CaiRelativeRotation(y1, p1, y2, p2);
    ExpectMatrixNear(ColmapRotationFromCai(R_cai), RelativeRotation(R1, R2));
    ExpectMatrixNear(CaiRotationFromColmap(ColmapRotationFromCai(R_cai)), R_cai);
    EXPECT_NEAR(RotationAngleDeg(R_cai), RotationAngleDeg(RelativeRotation(R1, R2)), 1e-6);
    EXPECT_NEAR(ColmapToCaiAxes().determinant(), 1.0, 1e-15);
  }
}

TEST(RotationConventions, YawPitchRollOfACropPairAreTheSecondCropsAngles) {
  for (const auto& [yaw, pitch] : {std::pair{30.0, 0.0}, std::pair{-120.0, 20.0}, std::pair{75.0, -35.0}}) {
    const Eigen::Matrix3d relative =
        RelativeRotation(PanoramaCropCamFromWorld(0.0, 0.0), PanoramaCropCamFromWorld(DegToRad(yaw), DegToRad(pitch)));
    const Eigen::Vector3d ypr = YawPitchRollDegFromRelativeRotation(relative);
    EXPECT_NEAR(ypr(0), yaw, 1e-9);
    EXPECT_NEAR(ypr(1), pitch, 1e-9);
    EXPECT_NEAR(ypr(2), 0.0, 1e-9);
  }
  const Eigen::Matrix3d R = RelativeRotationFromYawPitchRoll(40.0, -10.0, 25.0);
  const Eigen::Vector3d ypr = YawPitchRollDegFromRelativeRotation(R);
  EXPECT_LT((ypr - Eigen::Vector3d(40.0, -10.0, 25.0)).norm(), 1e-9);
}

TEST(RotationConventions, MirroredPairRotationIsTheRelativeRotationOfTheMirroredCrops) {
  const Eigen::Matrix3d mirror = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  std::mt19937 rng(11);
  for (int i = 0; i < 10; ++i) {
    const Eigen::Matrix3d R = RandomRotation(&rng);
    ExpectMatrixNear(RotationMatrixFromQuaternion(MirroredPairRotation(QuaternionFromRotationMatrix(R))),
                     mirror * R * mirror, 1e-12);
  }
  // Panorama crops: mirrored, a crop at yaw y looks where the crop at -y looked; pitch stays.
  for (const auto& [y1, p1, y2, p2] : {std::tuple{-40.0, 10.0, 25.0, -15.0}, std::tuple{170.0, 30.0, -95.0, 0.0}}) {
    const QuaternionWxyz relative = QuaternionFromRotationMatrix(RelativeRotation(
        PanoramaCropCamFromWorld(y1 * kDeg, p1 * kDeg), PanoramaCropCamFromWorld(y2 * kDeg, p2 * kDeg)));
    const QuaternionWxyz mirrored = QuaternionFromRotationMatrix(RelativeRotation(
        PanoramaCropCamFromWorld(-y1 * kDeg, p1 * kDeg), PanoramaCropCamFromWorld(-y2 * kDeg, p2 * kDeg)));
    EXPECT_TRUE(IsSameRotation(MirroredPairRotation(relative), mirrored, 1e-9));
  }
}

}  // namespace
}  // namespace colmapx
