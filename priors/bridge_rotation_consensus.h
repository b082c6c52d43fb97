// The rotation between two rigid groups of cameras (two sparse models, or a model and the part already
// bridged) from every image pair across them. Pair (i in A, j in B) with a measured relative rotation
// R_ji (cam_j_from_cam_i: a rotation prior, or a verified two-view geometry) gives one estimate of
// b_from_a = R_j^T * R_ji * R_i through the groups' own poses (R_i: cam_i_from_a, R_j: cam_j_from_b).
// The estimates are combined robustly on SO(3) (a geodesic median, then IRLS with a Cauchy weight in units
// of each pair's sigma); the result carries a sigma that does not pretend pairs sharing images are
// independent, the inliers and the images behind them on each side.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "priors/relative_rotation_edge.h"

namespace colmapx {

struct CrossPairRotation {
  ImageId image_a = 0;  // the pair's image in group A
  ImageId image_b = 0;  // ... and in group B
  Eigen::Matrix3d b_from_a = Eigen::Matrix3d::Identity();
  double sigma_rad = 0.0;  // the measurement's sigma
  EdgeSource source = EdgeSource::kRotationPrior;
  bool from_network = false;    // a rotation prior the rotation network estimated ...
  double pair_angle_deg = 0.0;  // ... and the angle its cam2_from_cam1 turns by: the overlap it claims
};

struct BridgeRotationConsensusOptions {
  // A pair is an inlier when its estimate is within this many of its own sigmas of the consensus.
  double inlier_sigma_multiple = 3.0;
  // Cauchy scale of the IRLS weights, in units of each pair's sigma.
  double robust_scale_sigmas = 2.0;
  int max_num_iterations = 100;

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

struct BridgeRotationConsensus {
  Eigen::Matrix3d b_from_a = Eigen::Matrix3d::Identity();
  // Per axis, like the pairs' sigmas (the angle's RMS is sqrt(3) times it; 95 % of angles are below
  // 2.8 times it). max(statistical, spread): what the pairs' own sigmas allow, counting only as many
  // independent measurements as there are distinct images on the thinner side, and what their scatter
  // shows.
  double sigma_deg = 180.0;
  double statistical_sigma_deg = 180.0;
  double spread_sigma_deg = 0.0;
  int num_pairs = 0;
  int num_inliers = 0;
  int num_images_a = 0;  // distinct images of A among the inliers
  int num_images_b = 0;
  std::vector<double> residual_deg;  // per pair: angle between its estimate and the consensus
  std::vector<bool> is_inlier;

  double inlier_fraction() const { return num_pairs == 0 ? 0.0 : static_cast<double>(num_inliers) / num_pairs; }
};

// Throws std::invalid_argument for an empty list, a non-rotation or a non-positive sigma.
BridgeRotationConsensus CombineCrossPairRotations(const std::vector<CrossPairRotation>& pairs,
                                                  const BridgeRotationConsensusOptions& options);

// Re-measures every pair against `b_from_a` (the consensus's, or another rotation chosen for the bridge):
// residual_deg, is_inlier (within inlier_sigma_multiple of the pair's sigma), num_inliers and the distinct
// images behind the inliers. The sigmas are left as they are.
void ClassifyCrossPairs(const std::vector<CrossPairRotation>& pairs, const Eigen::Matrix3d& b_from_a,
                        double inlier_sigma_multiple, BridgeRotationConsensus* consensus);

// The estimate of b_from_a of one pair: R_j^T * R_ji * R_i.
Eigen::Matrix3d ModelToModelRotation(const Eigen::Matrix3d& cam_a_from_a, const Eigen::Matrix3d& cam_b_from_cam_a,
                                     const Eigen::Matrix3d& cam_b_from_b);

}  // namespace colmapx
