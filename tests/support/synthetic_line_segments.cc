#include "tests/support/synthetic_line_segments.h"

#include <random>

#include <Eigen/Geometry>

#include "common/rotation_conventions.h"
#include "common/units.h"

namespace colmapx::testing {

LineSegmentPlane SegmentPlane(const Eigen::Vector3d& point, const Eigen::Vector3d& direction, double length_px) {
  return {point.cross(point + direction).normalized(), length_px};
}

std::vector<LineSegmentPlane> SyntheticSegments(const Eigen::Matrix3d& cam_from_frame, int per_direction,
                                                double noise_deg, int clutter, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, DegToRad(noise_deg));
  std::vector<LineSegmentPlane> segments;
  for (int axis = 0; axis < 3; ++axis) {
    for (int k = 0; k < per_direction; ++k) {
      const Eigen::Vector3d point(uniform(rng), uniform(rng), 3.0 + uniform(rng));
      const Eigen::Vector3d perturbed =
          RotationMatrixFromAngleAxis(Eigen::Vector3d(noise(rng), noise(rng), noise(rng))) * cam_from_frame.col(axis);
      segments.push_back(SegmentPlane(point, perturbed, 100.0));
    }
  }
  for (int k = 0; k < clutter; ++k) {
    const Eigen::Vector3d point(uniform(rng), uniform(rng), 3.0 + uniform(rng));
    segments.push_back(SegmentPlane(point, Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng)), 30.0));
  }
  return segments;
}

}  // namespace colmapx::testing
