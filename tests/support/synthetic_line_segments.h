// Synthetic line segments with a known Manhattan frame, as interpretation planes, for the frame tests.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "priors/manhattan_frame.h"

namespace colmapx::testing {

// The plane through the camera centre and a segment along `direction` through `point` (camera axes).
LineSegmentPlane SegmentPlane(const Eigen::Vector3d& point, const Eigen::Vector3d& direction, double length_px);

// `per_direction` segments (100 px) along each column of cam_from_frame at random points in front of the
// camera, rotated by `noise_deg`, plus `clutter` random segments (30 px).
std::vector<LineSegmentPlane> SyntheticSegments(const Eigen::Matrix3d& cam_from_frame, int per_direction,
                                                double noise_deg, int clutter, unsigned seed);

}  // namespace colmapx::testing
