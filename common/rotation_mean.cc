#include "common/rotation_mean.h"

#include <cmath>
#include <stdexcept>

namespace colmapx {

QuaternionWxyz MeanRotationQuaternion(const std::vector<QuaternionWxyz>& quaternions) {
  if (quaternions.empty()) throw std::invalid_argument("the mean of no rotations");
  const QuaternionWxyz first = quaternions.front().normalized();
  QuaternionWxyz sum = QuaternionWxyz::Zero();
  for (const QuaternionWxyz& q : quaternions) {
    const QuaternionWxyz unit = q.normalized();
    sum += unit.dot(first) < 0.0 ? QuaternionWxyz(-unit) : unit;
  }
  return CanonicalQuaternion(sum);
}

double RootMeanSquareAngleDeg(const std::vector<QuaternionWxyz>& quaternions, const QuaternionWxyz& center) {
  if (quaternions.empty()) return 0.0;
  double sum_squared = 0.0;
  for (const QuaternionWxyz& q : quaternions) sum_squared += std::pow(GeodesicErrorDeg(q, center), 2);
  return std::sqrt(sum_squared / quaternions.size());
}

}  // namespace colmapx
