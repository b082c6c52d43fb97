// Global rotation averaging over a view graph with per-edge uncertainties:
//   1. maximum-spanning-tree initialization (most certain edges first), one tree per component;
//   2. robust linearized stages on the sigma-weighted system (sparse Cholesky on small graphs, matrix-free
//      conjugate gradients on large ones): an L1 stage (IRLS on |r| / sigma) and a Geman-McClure stage;
//   3. outlier rejection (residual above max(max_edge_error_deg, outlier_sigma_multiple * sigma)) and a
//      second Geman-McClure pass on the inliers, from the first pass's rotations;
//   4. a Ceres refinement of log(R_j R_i^T R_ij^T) / sigma with a Cauchy loss, on the final inliers.
// Each connected component keeps one gauge image fixed (identity, or its given initial rotation).
#pragma once

#include <unordered_map>
#include <vector>

#include "priors/connected_components.h"
#include "priors/relative_rotation_edge.h"

namespace colmapx {

struct RotationAveragingOptions {
  int max_num_l1_iterations = 10;      // IRLS iterations of the L1 stage
  int max_num_robust_iterations = 30;  // IRLS iterations of the Geman-McClure stage
  double robust_scale_sigmas = 3.0;    // Geman-McClure scale, in units of each edge's sigma
  double step_convergence_rad = 1e-6;  // a stage stops when the mean rotation update is below this
  bool refine_with_ceres = true;
  double ceres_loss_scale_sigmas = 3.0;  // Cauchy scale, in units of each edge's sigma
  int ceres_max_num_iterations = 100;
  double max_edge_error_deg = 5.0;  // an edge is an outlier above max(this, multiple * sigma)
  double outlier_sigma_multiple = 4.0;
  int num_threads = 1;
  // Above this many images the linear systems are solved iteratively (CG; CGNR in Ceres).
  int max_direct_solver_images = 300;

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

struct RotationAveragingResult {
  // cam_from_world rotation of every image that any edge touches.
  std::unordered_map<ImageId, Eigen::Matrix3d> cam_from_world;
  // Per input edge: the final residual angle between R_j R_i^T and the measurement, degrees, and whether
  // the edge was kept.
  std::vector<double> edge_residual_deg;
  std::vector<bool> edge_is_inlier;
  // Components of the inlier edges; rotations in different components share no frame.
  ConnectedComponents components;
  std::vector<ImageId> gauge_image_ids;  // one per component
};

// Throws std::invalid_argument for a non-rotation measurement, a non-positive or non-finite sigma, or an
// edge from an image to itself. `initial_cam_from_world` (optional) fixes the gauge: in each component
// that contains one of its images, the first such image keeps the given rotation.
RotationAveragingResult AverageRotations(
    const std::vector<RelativeRotationEdge>& edges, const RotationAveragingOptions& options,
    const std::unordered_map<ImageId, Eigen::Matrix3d>& initial_cam_from_world = {});

// cam_from_world from a maximum spanning tree of each component (used by AverageRotations).
std::unordered_map<ImageId, Eigen::Matrix3d> InitializeRotationsFromSpanningTree(
    const std::vector<RelativeRotationEdge>& edges, const ConnectedComponents& components,
    const std::unordered_map<ImageId, Eigen::Matrix3d>& initial_cam_from_world, std::vector<ImageId>* gauge_image_ids);

// The classic chordal L2 solution (relaxation over 3x3 matrices, rows weighted by 1 / sigma, projected to
// SO(3)); no robustness. A baseline for benchmarks and tests.
std::unordered_map<ImageId, Eigen::Matrix3d> ChordalL2Rotations(const std::vector<RelativeRotationEdge>& edges,
                                                                int max_direct_solver_images = 300);

// Residual angle of one edge for the given rotations, degrees.
double EdgeResidualDeg(const RelativeRotationEdge& edge,
                       const std::unordered_map<ImageId, Eigen::Matrix3d>& cam_from_world);

}  // namespace colmapx
