#include "priors/bridge_rotation_consensus.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include <Eigen/LU>

#include "common/option_checks.h"
#include "common/rotation_conventions.h"
#include "common/units.h"

namespace colmapx {
namespace {

// The tangent vector v with to = from * Exp(v).
Eigen::Vector3d LogBetween(const Eigen::Matrix3d& from, const Eigen::Matrix3d& to) {
  return AngleAxisFromRotationMatrix(from.transpose() * to);
}

double CauchyCost(double angle_rad, double scale_rad) {
  const double u = angle_rad / scale_rad;
  return std::log1p(u * u);
}

// The estimate with the least robust cost against all others: a start that one outlier cannot move.
Eigen::Matrix3d RobustMedoid(const std::vector<CrossPairRotation>& pairs, double robust_scale_sigmas) {
  size_t best = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < pairs.size(); ++k) {
    double cost = 0.0;
    for (const CrossPairRotation& other : pairs) {
      cost += CauchyCost(LogBetween(pairs[k].b_from_a, other.b_from_a).norm(), robust_scale_sigmas * other.sigma_rad);
    }
    if (cost < best_cost) {
      best_cost = cost;
      best = k;
    }
  }
  return pairs[best].b_from_a;
}

void CheckPairs(const std::vector<CrossPairRotation>& pairs) {
  if (pairs.empty()) throw std::invalid_argument("no image pair across the bridge");
  for (const CrossPairRotation& pair : pairs) {
    const Eigen::Matrix3d& R = pair.b_from_a;
    if (!R.allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0) {
      throw std::invalid_argument("the pair of images " + std::to_string(pair.image_a) + " and " +
                                  std::to_string(pair.image_b) + " has no rotation");
    }
    if (!(std::isfinite(pair.sigma_rad) && pair.sigma_rad > 0)) {
      throw std::invalid_argument("the pair of images " + std::to_string(pair.image_a) + " and " +
                                  std::to_string(pair.image_b) + " has a non-positive sigma");
    }
  }
}

}  // namespace

void BridgeRotationConsensusOptions::Check() const {
  CheckOptionPositive("Bridging.consensus_inlier_sigma_multiple", inlier_sigma_multiple);
  CheckOptionPositive("Bridging.consensus_robust_scale_sigmas", robust_scale_sigmas);
  CheckOptionPositive("Bridging.consensus_max_num_iterations", max_num_iterations);
}

Eigen::Matrix3d ModelToModelRotation(const Eigen::Matrix3d& cam_a_from_a, const Eigen::Matrix3d& cam_b_from_cam_a,
                                     const Eigen::Matrix3d& cam_b_from_b) {
  return cam_b_from_b.transpose() * cam_b_from_cam_a * cam_a_from_a;
}

void ClassifyCrossPairs(const std::vector<CrossPairRotation>& pairs, const Eigen::Matrix3d& b_from_a,
                        double inlier_sigma_multiple, BridgeRotationConsensus* consensus) {
  std::set<ImageId> images_a, images_b;
  consensus->residual_deg.assign(pairs.size(), 0.0);
  consensus->is_inlier.assign(pairs.size(), false);
  consensus->num_inliers = 0;
  for (size_t k = 0; k < pairs.size(); ++k) {
    const double residual = LogBetween(b_from_a, pairs[k].b_from_a).norm();
    consensus->residual_deg[k] = RadToDeg(residual);
    consensus->is_inlier[k] = residual <= inlier_sigma_multiple * pairs[k].sigma_rad;
    if (!consensus->is_inlier[k]) continue;
    ++consensus->num_inliers;
    images_a.insert(pairs[k].image_a);
    images_b.insert(pairs[k].image_b);
  }
  consensus->num_images_a = static_cast<int>(images_a.size());
  consensus->num_images_b = static_cast<int>(images_b.size());
}

BridgeRotationConsensus CombineCrossPairRotations(const std::vector<CrossPairRotation>& pairs,
                                                  const BridgeRotationConsensusOptions& options) {
  CheckPairs(pairs);
  BridgeRotationConsensus consensus;
  consensus.num_pairs = static_cast<int>(pairs.size());
  Eigen::Matrix3d R = RobustMedoid(pairs, options.robust_scale_sigmas);
  for (int iteration = 0; iteration < options.max_num_iterations; ++iteration) {
    Eigen::Vector3d weighted_sum = Eigen::Vector3d::Zero();
    double weight_sum = 0.0;
    for (const CrossPairRotation& pair : pairs) {
      const Eigen::Vector3d v = LogBetween(R, pair.b_from_a);
      const double u = v.norm() / (options.robust_scale_sigmas * pair.sigma_rad);
      const double weight = 1.0 / (pair.sigma_rad * pair.sigma_rad * (1.0 + u * u));
      weighted_sum += weight * v;
      weight_sum += weight;
    }
    const Eigen::Vector3d step = weighted_sum / weight_sum;
    R = R * RotationMatrixFromAngleAxis(step);
    if (step.norm() < 1e-12) break;
  }
  consensus.b_from_a = NearestRotation(R);

  ClassifyCrossPairs(pairs, consensus.b_from_a, options.inlier_sigma_multiple, &consensus);
  if (consensus.num_inliers == 0) return consensus;
  double inverse_variance_sum = 0.0, squared_residual_sum = 0.0;
  for (size_t k = 0; k < pairs.size(); ++k) {
    if (!consensus.is_inlier[k]) continue;
    const double residual = DegToRad(consensus.residual_deg[k]);
    inverse_variance_sum += 1.0 / (pairs[k].sigma_rad * pairs[k].sigma_rad);
    squared_residual_sum += residual * residual;
  }
  // Pairs that share an image share its errors: count as many independent measurements as the thinner
  // side has images.
  const double independent = std::min(consensus.num_images_a, consensus.num_images_b);
  const double effective_information = inverse_variance_sum * independent / consensus.num_inliers;
  consensus.statistical_sigma_deg = RadToDeg(1.0 / std::sqrt(effective_information));
  // Per axis, as the pairs' sigmas: an isotropic error of sigma per axis has a mean squared angle of 3 sigma^2.
  consensus.spread_sigma_deg = RadToDeg(std::sqrt(squared_residual_sum / (3.0 * consensus.num_inliers) / independent));
  consensus.sigma_deg = std::max(consensus.statistical_sigma_deg, consensus.spread_sigma_deg);
  return consensus;
}

}  // namespace colmapx
