#include "common/rotation_mean.h"

#include <stdexcept>

#include <gtest/gtest.h>

#include "common/units.h"

namespace colmapx {
namespace {

QuaternionWxyz RotationAbout(const Eigen::Vector3d& axis, double angle_deg) {
  return QuaternionFromRotationMatrix(RotationMatrixFromAngleAxis(axis.normalized() * DegToRad(angle_deg)));
}

TEST(RotationMean, OfTwoIsTheGeodesicMidpointWhateverTheirSigns) {
  const QuaternionWxyz a = RotationAbout({0, 1, 0}, 20.0), b = RotationAbout({0, 1, 0}, 80.0);
  for (const QuaternionWxyz& signed_b : {b, QuaternionWxyz(-b)}) {
    const QuaternionWxyz mean = MeanRotationQuaternion({a, signed_b});
    EXPECT_TRUE(IsSameRotation(mean, RotationAbout({0, 1, 0}, 50.0), 1e-9));
    EXPECT_GE(mean(0), 0.0);
    // For two members the root-mean-square angle is half the angle between them.
    EXPECT_NEAR(RootMeanSquareAngleDeg({a, signed_b}, mean), 30.0, 1e-9);
  }
}

TEST(RotationMean, OfRotationsSymmetricAboutACenterIsTheCenter) {
  const QuaternionWxyz center = RotationAbout({0.3, -1, 0.2}, 130.0);
  std::vector<QuaternionWxyz> members;
  for (const Eigen::Vector3d& axis : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1)}) {
    for (const double sign : {1.0, -1.0}) {
      members.push_back(ComposeQuaternions(center, RotationAbout(sign * axis, 10.0)));
    }
  }
  members[3] = -members[3];  // q and -q are one rotation
  const QuaternionWxyz mean = MeanRotationQuaternion(members);
  EXPECT_TRUE(IsSameRotation(mean, center, 1e-9));
  EXPECT_NEAR(RootMeanSquareAngleDeg(members, mean), 10.0, 1e-9);
}

TEST(RotationMean, OfNoRotationsIsAnError) {
  EXPECT_THROW(MeanRotationQuaternion({}), std::invalid_argument);
  EXPECT_EQ(RootMeanSquareAngleDeg({}, QuaternionWxyz(1, 0, 0, 0)), 0.0);
}

}  // namespace
}  // namespace colmapx
