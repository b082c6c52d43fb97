// The mean of a few estimates of one rotation (an ensemble's members) and their spread about it. q and -q
// are one rotation: each quaternion is signed to agree with the first before they are summed.
#pragma once

#include <vector>

#include "common/rotation_conventions.h"

namespace colmapx {

// The normalized sum of the unit quaternions, each signed to agree with the first (for two, the geodesic
// midpoint), canonical (w >= 0). Meant for members within 90 deg of each other. Throws
// std::invalid_argument for none.
QuaternionWxyz MeanRotationQuaternion(const std::vector<QuaternionWxyz>& quaternions);

// The root-mean-square geodesic angle of the rotations to `center`, in degrees (0 for none).
double RootMeanSquareAngleDeg(const std::vector<QuaternionWxyz>& quaternions, const QuaternionWxyz& center);

}  // namespace colmapx
