// The direction between two cameras of known rotation from two correspondences, with its sign.
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "common/units.h"
#include "priors/known_rotation_translation.h"

namespace colmapx {
namespace {

Eigen::Matrix3d Yaw(double degrees) {
  return Eigen::AngleAxisd(DegToRad(degrees), Eigen::Vector3d::UnitY()).toRotationMatrix().transpose();
}

TEST(KnownRotationTranslation, TwoCorrespondencesFixTheDirectionAndCheiralityItsSign) {
  const Eigen::Matrix3d R_i = Yaw(10.0), R_j = Yaw(-35.0);
  const Eigen::Vector3d C_i(0.5, 0.1, -0.2), C_j(-1.0, 0.0, 0.4);
  std::vector<RayPair> pairs;
  for (const Eigen::Vector3d& X :
       {Eigen::Vector3d(0, 0, 5), Eigen::Vector3d(1, 1, 6), Eigen::Vector3d(-1, 0.5, 4), Eigen::Vector3d(0.3, -0.8, 7),
        Eigen::Vector3d(2, 0.2, 5.5), Eigen::Vector3d(-0.5, -0.5, 6)}) {
    pairs.push_back({R_i * (X - C_i), R_j * (X - C_j)});
  }
  KnownRotationTranslationOptions options;
  options.min_inliers = 2;
  const KnownRotationTranslation translation = EstimateKnownRotationTranslation(R_i, R_j, pairs, options);
  ASSERT_TRUE(translation.found);
  const Eigen::Vector3d expected = (R_j * (C_i - C_j)).normalized();
  EXPECT_LT((translation.translation_j - expected).norm(), 1e-9);  // the sign too: not -expected
  ASSERT_EQ(translation.inliers.size(), pairs.size());
  // Unit-baseline depths scale to the true ones by the baseline length.
  const double length = (C_i - C_j).norm();
  EXPECT_NEAR(translation.depth_j[0] * length, pairs[0].ray_j.z(), 1e-9);
  EXPECT_NEAR(translation.depth_i[0] * length, pairs[0].ray_i.z(), 1e-9);
}

}  // namespace
}  // namespace colmapx
