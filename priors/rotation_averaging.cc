#include "priors/rotation_averaging.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include <glog/logging.h>
#include <Eigen/Geometry>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SVD>
#include <Eigen/SparseCholesky>

#include "common/option_checks.h"
#include "common/rotation_conventions.h"
#include "common/threads.h"
#include "common/units.h"
#include "priors/cost_functions.h"

namespace colmapx {
namespace {

using Rotations = std::unordered_map<ImageId, Eigen::Matrix3d>;

void ValidateEdges(const std::vector<RelativeRotationEdge>& edges) {
  for (size_t e = 0; e < edges.size(); ++e) {
    const RelativeRotationEdge& edge = edges[e];
    const std::string name = "edge " + std::to_string(e) + " (images " + std::to_string(edge.image_id1) + ", " +
                             std::to_string(edge.image_id2) + ")";
    if (edge.image_id1 == edge.image_id2) throw std::invalid_argument(name + " joins an image to itself");
    const Eigen::Matrix3d& R = edge.cam2_from_cam1;
    if (!R.allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0.0) {
      throw std::invalid_argument(name + ": measurement is not a rotation");
    }
    if (!(std::isfinite(edge.sigma_rad) && edge.sigma_rad > 0.0)) {
      throw std::invalid_argument(name + ": sigma must be positive and finite");
    }
  }
}

// Sparse Cholesky while the fill-in stays affordable, else conjugate gradients: view graphs with many
// long-range edges make the Cholesky factor nearly dense, but also make CG converge in few iterations.
Eigen::MatrixXd SolveNormalEquations(const Eigen::SparseMatrix<double>& H, const Eigen::MatrixXd& rhs,
                                     int max_direct_images) {
  if (H.rows() <= 3 * max_direct_images) {
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(H);
    if (solver.info() != Eigen::Success) throw std::runtime_error("rotation averaging: factorization failed");
    return solver.solve(rhs);
  }
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> solver(H);
  solver.setTolerance(1e-10);
  solver.setMaxIterations(5000);
  Eigen::MatrixXd solution(rhs.rows(), rhs.cols());
  for (int c = 0; c < rhs.cols(); ++c) solution.col(c) = solver.solve(rhs.col(c));
  return solution;
}

// The linearized system of one step, d_j - Q_e d_i = b_e over the active edges with weights w_e, in
// index form: i / j are the free indices of the edge's images (-1 for a gauge).
struct LinearizedEdge {
  int i = -1, j = -1;
  double w = 0.0;
  Eigen::Matrix3d Q;
  Eigen::Vector3d b;
};

// Normal equations assembled into a sparse matrix and factored: exact, for small graphs (and chains, on
// which conjugate gradients converge slowly).
Eigen::VectorXd SolveDirect(const std::vector<LinearizedEdge>& system, const Eigen::VectorXd& gradient, int n) {
  std::vector<Eigen::Triplet<double>> triplets;
  const auto add_block = [&](int row, int col, const Eigen::Matrix3d& block) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) triplets.emplace_back(3 * row + r, 3 * col + c, block(r, c));
  };
  for (const LinearizedEdge& edge : system) {
    if (edge.i >= 0) add_block(edge.i, edge.i, edge.w * Eigen::Matrix3d::Identity());
    if (edge.j >= 0) add_block(edge.j, edge.j, edge.w * Eigen::Matrix3d::Identity());
    if (edge.i >= 0 && edge.j >= 0) {
      add_block(edge.i, edge.j, -edge.w * edge.Q.transpose());
      add_block(edge.j, edge.i, -edge.w * edge.Q);
    }
  }
  for (int k = 0; k < 3 * n; ++k) triplets.emplace_back(k, k, 1e-12);  // keeps isolated blocks solvable
  Eigen::SparseMatrix<double> H(3 * n, 3 * n);
  H.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(H);
  if (solver.info() != Eigen::Success) throw std::runtime_error("rotation averaging: factorization failed");
  return solver.solve(gradient);
}

// The same normal equations by conjugate gradients without assembling them: H x is accumulated edge by edge
// (two 3x3 products each), preconditioned by H's diagonal blocks, which are (sum of w) I. Assembling H
// (36 entries per edge, sorted) cost far more than the solve on large graphs.
Eigen::VectorXd SolveMatrixFree(const std::vector<LinearizedEdge>& system, const Eigen::VectorXd& gradient, int n,
                                double relative_tolerance) {
  Eigen::VectorXd diagonal = Eigen::VectorXd::Constant(n, 1e-12);
  for (const LinearizedEdge& edge : system) {
    if (edge.i >= 0) diagonal[edge.i] += edge.w;
    if (edge.j >= 0) diagonal[edge.j] += edge.w;
  }
  const auto multiply = [&](const Eigen::VectorXd& x, Eigen::VectorXd* y) {
    for (int k = 0; k < n; ++k) y->segment<3>(3 * k) = diagonal[k] * x.segment<3>(3 * k);
    for (const LinearizedEdge& edge : system) {
      if (edge.i < 0 || edge.j < 0) continue;
      y->segment<3>(3 * edge.i).noalias() -= edge.w * (edge.Q.transpose() * x.segment<3>(3 * edge.j));
      y->segment<3>(3 * edge.j).noalias() -= edge.w * (edge.Q * x.segment<3>(3 * edge.i));
    }
  };
  const auto precondition = [&](const Eigen::VectorXd& r, Eigen::VectorXd* z) {
    for (int k = 0; k < n; ++k) z->segment<3>(3 * k) = r.segment<3>(3 * k) / diagonal[k];
  };
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3 * n), r = gradient, z(3 * n), p(3 * n), Hp(3 * n);
  precondition(r, &z);
  p = z;
  double rz = r.dot(z);
  const double tolerance = relative_tolerance * gradient.norm();
  for (int iteration = 0; iteration < 5000 && r.norm() > tolerance; ++iteration) {
    multiply(p, &Hp);
    const double alpha = rz / p.dot(Hp);
    x += alpha * p;
    r -= alpha * Hp;
    precondition(r, &z);
    const double rz_next = r.dot(z);
    p = z + (rz_next / rz) * p;
    rz = rz_next;
  }
  return x;
}

// The active edges of a pass over dense image indices, and each image's index among the free ones (-1 for
// a gauge): the stages below run on these instead of maps keyed by image id.
struct DenseGraph {
  struct Edge {
    int image1 = 0, image2 = 0;
    const Eigen::Matrix3d* cam2_from_cam1 = nullptr;
    double sigma_rad = 0.0;
  };
  std::vector<Edge> edges;
  std::vector<int> free_of;
  int num_free = 0;
};

// Iteratively reweighted least squares with weight(normalized residual) / sigma^2. Each iteration is one
// Gauss-Newton step of sum_e w_e |log(R_j R_i^T R_ij^T)|^2 with left updates R <- Exp(d) R:
// d_j - Q d_i = -log(M), Q = R_j R_i^T; the stage ends when the mean |d| over free images is below
// step_convergence_rad. `cg_tolerance`: relative residual at which conjugate gradients stop.
void ReweightedStage(const DenseGraph& graph, int max_iterations, const RotationAveragingOptions& options,
                     const std::function<double(double)>& weight_of_normalized, double cg_tolerance,
                     std::vector<Eigen::Matrix3d>* rotations) {
  const int n = graph.num_free;
  if (n == 0) return;
  std::vector<LinearizedEdge> system(graph.edges.size());
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    Eigen::VectorXd gradient = Eigen::VectorXd::Zero(3 * n);
    for (size_t k = 0; k < graph.edges.size(); ++k) {
      const DenseGraph::Edge& edge = graph.edges[k];
      LinearizedEdge& linear = system[k];
      linear.Q = (*rotations)[edge.image2] * (*rotations)[edge.image1].transpose();
      linear.b = -AngleAxisFromRotationMatrix(linear.Q * edge.cam2_from_cam1->transpose());
      linear.w = weight_of_normalized(linear.b.norm() / edge.sigma_rad) / (edge.sigma_rad * edge.sigma_rad);
      linear.i = graph.free_of[edge.image1];
      linear.j = graph.free_of[edge.image2];
      if (linear.i >= 0) gradient.segment<3>(3 * linear.i) -= linear.w * linear.Q.transpose() * linear.b;
      if (linear.j >= 0) gradient.segment<3>(3 * linear.j) += linear.w * linear.b;
    }
    const Eigen::VectorXd step = n <= options.max_direct_solver_images
                                     ? SolveDirect(system, gradient, n)
                                     : SolveMatrixFree(system, gradient, n, cg_tolerance);
    double total = 0.0;
    for (size_t image = 0; image < rotations->size(); ++image) {
      const int index = graph.free_of[image];
      if (index < 0) continue;
      const Eigen::Vector3d d = step.segment<3>(3 * index);
      total += d.norm();
      (*rotations)[image] = RotationMatrixFromAngleAxis(d) * (*rotations)[image];
    }
    if (total / n < options.step_convergence_rad) break;
  }
}

void RefineWithCeres(const std::vector<RelativeRotationEdge>& edges, const std::vector<size_t>& active,
                     const std::vector<ImageId>& gauges, const RotationAveragingOptions& options,
                     Rotations* rotations) {
  std::unordered_map<ImageId, Eigen::Vector4d> quaternions;  // Eigen coefficient order x, y, z, w
  for (const auto& [id, R] : *rotations) quaternions[id] = Eigen::Quaterniond(R).coeffs();
  ceres::Problem problem;
  for (const size_t e : active) {
    const RelativeRotationEdge& edge = edges[e];
    problem.AddResidualBlock(RelativeRotationCost::Create(edge.cam2_from_cam1, edge.sigma_rad),
                             new ceres::CauchyLoss(options.ceres_loss_scale_sigmas),
                             quaternions.at(edge.image_id1).data(), quaternions.at(edge.image_id2).data());
  }
  for (auto& [id, q] : quaternions) {
    if (!problem.HasParameterBlock(q.data())) continue;
    problem.SetManifold(q.data(), new ceres::EigenQuaternionManifold);
  }
  for (const ImageId gauge : gauges) {
    if (problem.HasParameterBlock(quaternions.at(gauge).data())) {
      problem.SetParameterBlockConstant(quaternions.at(gauge).data());
    }
  }
  ceres::Solver::Options solver_options;
  const bool direct = static_cast<int>(rotations->size()) <= options.max_direct_solver_images;
  solver_options.linear_solver_type = direct ? ceres::SPARSE_NORMAL_CHOLESKY : ceres::CGNR;
  solver_options.max_num_iterations = options.ceres_max_num_iterations;
  solver_options.num_threads = EffectiveNumThreads(options.num_threads);
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  {
    // Ceres prints CHOLMOD's analysis at VLOG(2), which COLMAP's command line turns on by default.
    const int verbosity = FLAGS_v;
    FLAGS_v = std::min(verbosity, 1);
    ceres::Solve(solver_options, &problem, &summary);
    FLAGS_v = verbosity;
  }
  for (auto& [id, q] : quaternions) rotations->at(id) = Eigen::Quaterniond(q).normalized().toRotationMatrix();
}

// One pass of the linearized stages on the active edges. Without `warm_start`: components, spanning tree,
// L1, Geman-McClure. With it (the previous pass's rotations, outliers since removed): Geman-McClure from
// there, the gauges kept where their component still holds them.
Rotations SolvePass(const std::vector<RelativeRotationEdge>& edges, const std::vector<size_t>& active,
                    const std::vector<ImageId>& images, const RotationAveragingOptions& options,
                    const Rotations& initial, const Rotations* warm_start, ConnectedComponents* components,
                    std::vector<ImageId>* gauges) {
  std::vector<std::pair<ImageId, ImageId>> links;
  std::vector<RelativeRotationEdge> active_edges;
  for (const size_t e : active) {
    links.emplace_back(edges[e].image_id1, edges[e].image_id2);
    active_edges.push_back(edges[e]);
  }
  *components = FindConnectedComponents(images, links);
  Rotations rotations;
  if (warm_start) {
    // A component that lost its gauge to the outlier rejection gets a new one; its warm rotations are
    // carried into that gauge's frame (cam_from_world * G), so that a given initial rotation still holds.
    Rotations gauge_rotations = initial;
    for (const ImageId gauge : *gauges) gauge_rotations.emplace(gauge, warm_start->at(gauge));
    const Rotations tree = InitializeRotationsFromSpanningTree(active_edges, *components, gauge_rotations, gauges);
    rotations = *warm_start;
    for (const ImageId gauge : *gauges) {
      const Eigen::Matrix3d G = warm_start->at(gauge).transpose() * tree.at(gauge);
      for (const ImageId id : components->components[components->component_of.at(gauge)]) {
        rotations.at(id) = warm_start->at(id) * G;
      }
    }
  } else {
    rotations = InitializeRotationsFromSpanningTree(active_edges, *components, initial, gauges);
  }

  // `images` is sorted: an image's dense index is its position there.
  const auto dense = [&](ImageId id) {
    return static_cast<int>(std::lower_bound(images.begin(), images.end(), id) - images.begin());
  };
  DenseGraph graph;
  graph.free_of.assign(images.size(), 0);
  for (const ImageId gauge : *gauges) graph.free_of[dense(gauge)] = -1;
  for (int& index : graph.free_of) index = index < 0 ? -1 : graph.num_free++;
  for (const size_t e : active) {
    graph.edges.push_back({dense(edges[e].image_id1), dense(edges[e].image_id2), &edges[e].cam2_from_cam1,
                           edges[e].sigma_rad});
  }
  std::vector<Eigen::Matrix3d> dense_rotations;
  for (const ImageId id : images) dense_rotations.push_back(rotations.at(id));

  // The L1 stage's weights span orders of magnitude, and its steps only need to head the right way: a
  // loose tolerance there, a tight one where the robust stage converges.
  if (!warm_start) {
    ReweightedStage(
        graph, options.max_num_l1_iterations, options, [](double r) { return 1.0 / std::max(r, 1e-2); }, 1e-3,
        &dense_rotations);
  }
  const double c2 = options.robust_scale_sigmas * options.robust_scale_sigmas;
  ReweightedStage(
      graph, options.max_num_robust_iterations, options, [c2](double r) { return std::pow(c2 / (c2 + r * r), 2); },
      1e-8, &dense_rotations);
  for (size_t k = 0; k < images.size(); ++k) rotations.at(images[k]) = dense_rotations[k];
  return rotations;
}

}  // namespace

const char* EdgeSourceName(EdgeSource source) {
  switch (source) {
    case EdgeSource::kTwoViewGeometry:
      return "two_view_geometry";
    case EdgeSource::kModel:
      return "model";
    case EdgeSource::kRotationPrior:
      return "rotation_prior";
  }
  return "?";
}

double EdgeResidualDeg(const RelativeRotationEdge& edge, const Rotations& cam_from_world) {
  return GeodesicErrorDeg(RelativeRotation(cam_from_world.at(edge.image_id1), cam_from_world.at(edge.image_id2)),
                          edge.cam2_from_cam1);
}

RotationAveragingResult AverageRotations(const std::vector<RelativeRotationEdge>& edges,
                                         const RotationAveragingOptions& options,
                                         const Rotations& initial_cam_from_world) {
  ValidateEdges(edges);
  std::vector<ImageId> images;
  for (const RelativeRotationEdge& edge : edges) {
    images.push_back(edge.image_id1);
    images.push_back(edge.image_id2);
  }
  std::sort(images.begin(), images.end());
  images.erase(std::unique(images.begin(), images.end()), images.end());

  std::vector<size_t> active(edges.size());
  std::iota(active.begin(), active.end(), 0);
  RotationAveragingResult result;
  for (int pass = 0; pass < 2; ++pass) {
    const Rotations previous = std::move(result.cam_from_world);
    result.cam_from_world = SolvePass(edges, active, images, options, initial_cam_from_world,
                                      pass == 0 ? nullptr : &previous, &result.components, &result.gauge_image_ids);
    std::vector<size_t> inliers;
    for (const size_t e : active) {
      const double threshold =
          std::max(options.max_edge_error_deg, RadToDeg(options.outlier_sigma_multiple * edges[e].sigma_rad));
      if (EdgeResidualDeg(edges[e], result.cam_from_world) <= threshold) inliers.push_back(e);
    }
    const bool converged = inliers.size() == active.size();
    active = std::move(inliers);
    if (converged) break;
    if (pass == 1) {  // the last rejection changed the graph: its components are those of the inliers
      std::vector<std::pair<ImageId, ImageId>> links;
      for (const size_t e : active) links.emplace_back(edges[e].image_id1, edges[e].image_id2);
      result.components = FindConnectedComponents(images, links);
    }
  }
  // Ceres once, on the final inliers: the linearized passes have found them and are close to the optimum.
  if (options.refine_with_ceres) RefineWithCeres(edges, active, result.gauge_image_ids, options, &result.cam_from_world);
  result.edge_is_inlier.assign(edges.size(), false);
  for (const size_t e : active) result.edge_is_inlier[e] = true;
  result.edge_residual_deg.resize(edges.size());
  for (size_t e = 0; e < edges.size(); ++e) {
    const auto& component_of = result.components.component_of;
    const bool same = component_of.at(edges[e].image_id1) == component_of.at(edges[e].image_id2);
    result.edge_residual_deg[e] =
        same ? EdgeResidualDeg(edges[e], result.cam_from_world) : std::numeric_limits<double>::quiet_NaN();
  }
  return result;
}

Rotations ChordalL2Rotations(const std::vector<RelativeRotationEdge>& edges, int max_direct_solver_images) {
  ValidateEdges(edges);
  std::vector<ImageId> images;
  std::vector<std::pair<ImageId, ImageId>> links;
  for (const RelativeRotationEdge& edge : edges) {
    images.push_back(edge.image_id1);
    images.push_back(edge.image_id2);
    links.emplace_back(edge.image_id1, edge.image_id2);
  }
  std::sort(images.begin(), images.end());
  images.erase(std::unique(images.begin(), images.end()), images.end());
  const ConnectedComponents components = FindConnectedComponents(images, links);
  std::unordered_map<ImageId, int> free_index;
  std::unordered_map<ImageId, bool> is_gauge;
  for (const auto& members : components.components) is_gauge[members.front()] = true;
  for (const ImageId id : images) {
    if (!is_gauge.count(id)) free_index.emplace(id, static_cast<int>(free_index.size()));
  }
  // Every column c of the rotations obeys R_j c = R_ij R_i c: one sparse system, three right-hand sides.
  const int n = static_cast<int>(free_index.size());
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(3 * n, 3);
  const auto add_block = [&](int row, int col, const Eigen::Matrix3d& block) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) triplets.emplace_back(3 * row + r, 3 * col + c, block(r, c));
  };
  for (const RelativeRotationEdge& edge : edges) {
    const double w = 1.0 / (edge.sigma_rad * edge.sigma_rad);
    const Eigen::Matrix3d& Rij = edge.cam2_from_cam1;
    // residual x_j - Rij x_i; a gauge image contributes its identity rotation to the right-hand side.
    const int i = free_index.count(edge.image_id1) ? free_index.at(edge.image_id1) : -1;
    const int j = free_index.count(edge.image_id2) ? free_index.at(edge.image_id2) : -1;
    if (i >= 0) add_block(i, i, w * Eigen::Matrix3d::Identity());
    if (j >= 0) add_block(j, j, w * Eigen::Matrix3d::Identity());
    if (i >= 0 && j >= 0) {
      add_block(i, j, -w * Rij.transpose());
      add_block(j, i, -w * Rij);
    } else if (i >= 0) {  // j fixed at I: minimize |I - Rij x_i|^2
      rhs.middleRows<3>(3 * i) += w * Rij.transpose();
    } else if (j >= 0) {  // i fixed at I: minimize |x_j - Rij|^2
      rhs.middleRows<3>(3 * j) += w * Rij;
    }
  }
  Rotations rotations;
  for (const auto& [id, gauge] : is_gauge) rotations[id] = Eigen::Matrix3d::Identity();
  if (n == 0) return rotations;
  Eigen::SparseMatrix<double> H(3 * n, 3 * n);
  H.setFromTriplets(triplets.begin(), triplets.end());
  const Eigen::MatrixXd solution = SolveNormalEquations(H, rhs, max_direct_solver_images);
  for (const auto& [id, index] : free_index) {
    rotations[id] = NearestRotation(solution.middleRows<3>(3 * index));
  }
  return rotations;
}

void RotationAveragingOptions::Check() const {
  CheckOptionNonNegative("RotationAveraging.max_num_l1_iterations", max_num_l1_iterations);
  CheckOptionNonNegative("RotationAveraging.max_num_robust_iterations", max_num_robust_iterations);
  CheckOptionPositive("RotationAveraging.robust_scale_sigmas", robust_scale_sigmas);
  CheckOptionPositive("RotationAveraging.step_convergence_rad", step_convergence_rad);
  CheckOptionPositive("RotationAveraging.ceres_loss_scale_sigmas", ceres_loss_scale_sigmas);
  CheckOptionNonNegative("RotationAveraging.ceres_max_num_iterations", ceres_max_num_iterations);
  CheckOptionPositive("RotationAveraging.max_edge_error_deg", max_edge_error_deg);
  CheckOptionPositive("RotationAveraging.outlier_sigma_multiple", outlier_sigma_multiple);
  CheckOptionPositive("RotationAveraging.max_direct_solver_images", max_direct_solver_images);
}

}  // namespace colmapx
