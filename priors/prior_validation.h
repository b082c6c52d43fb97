// The one definition of a valid relative-rotation prior, used by everything that reads or writes priors:
// the exchange formats' readers and writers (the importer and the exporter), the network's estimator and
// the view graph that the averager and the bridging use.
//   rotation  a quaternion with finite entries and a finite, non-zero norm (normalised here), or a proper
//             rotation matrix (finite, orthonormal within 1e-3 per entry — printed files round — and
//             determinant +1; projected onto SO(3) here);
//   sigma     finite and > 0 (radians), or absent (NaN): the reader of the prior then uses its documented
//             default, kDefaultPriorSigmaDeg.
#pragma once

#include <string>

#include <Eigen/Core>

#include "common/rotation_conventions.h"

namespace colmapx {

// The unit quaternion of a valid input; throws std::invalid_argument saying what is wrong.
QuaternionWxyz ValidPriorQuaternion(const QuaternionWxyz& q);
// The rotation's quaternion; throws std::invalid_argument for a non-finite, non-orthonormal or reflecting
// matrix (an all-zero matrix included).
QuaternionWxyz ValidPriorRotationMatrix(const Eigen::Matrix3d& R);
// The sigma itself (NaN: absent); throws std::invalid_argument for a zero, negative or infinite one.
double ValidPriorSigmaRad(double sigma_rad);
// A valid sigma, or the documented default when absent.
double PriorSigmaOrDefaultRad(double sigma_rad);

}  // namespace colmapx
