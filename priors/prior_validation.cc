#include "priors/prior_validation.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/LU>

#include "common/defaults.h"
#include "common/units.h"

namespace colmapx {
namespace {

template <typename Matrix>
std::string Describe(const Matrix& values) {
  std::ostringstream out;
  out << "(";
  for (int k = 0; k < values.size(); ++k) out << (k ? ", " : "") << values(k);
  out << ")";
  return out.str();
}

}  // namespace

QuaternionWxyz ValidPriorQuaternion(const QuaternionWxyz& q) {
  if (!q.allFinite()) throw std::invalid_argument("quaternion " + Describe(q) + " is not finite");
  const double norm = q.norm();
  if (!std::isfinite(norm)) throw std::invalid_argument("quaternion " + Describe(q) + " overflows");
  if (norm < 1e-12) throw std::invalid_argument("quaternion " + Describe(q) + " is zero");
  return q / norm;
}

QuaternionWxyz ValidPriorRotationMatrix(const Eigen::Matrix3d& R) {
  if (!R.allFinite()) throw std::invalid_argument("rotation matrix " + Describe(R) + " is not finite");
  const double orthonormality_error = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthonormality_error > 1e-3) {
    throw std::invalid_argument("rotation matrix " + Describe(R) + " is not orthonormal");
  }
  if (R.determinant() < 0) throw std::invalid_argument("rotation matrix " + Describe(R) + " is a reflection");
  return QuaternionFromRotationMatrix(NearestRotation(R));
}

double ValidPriorSigmaRad(double sigma_rad) {
  if (std::isnan(sigma_rad)) return sigma_rad;
  if (!(std::isfinite(sigma_rad) && sigma_rad > 0.0)) {
    std::ostringstream what;
    what << "sigma " << sigma_rad << " rad must be finite and positive (or absent)";
    throw std::invalid_argument(what.str());
  }
  return sigma_rad;
}

double PriorSigmaOrDefaultRad(double sigma_rad) {
  const double sigma = ValidPriorSigmaRad(sigma_rad);
  return std::isnan(sigma) ? DegToRad(kDefaultPriorSigmaDeg) : sigma;
}

}  // namespace colmapx
