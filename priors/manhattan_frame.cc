#include "priors/manhattan_frame.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include "common/option_checks.h"
#include "common/rotation_conventions.h"
#include "common/units.h"

namespace colmapx {
namespace {

// Below this, two planes (or a direction and a plane's normal) are too close to parallel to define a
// direction by their cross product.
constexpr double kMinCrossNorm = 0.03;  // about 1.7 deg

struct FrameScore {
  double support = 0.0;
  double inlier_length = 0.0;
  std::array<int, 3> num_segments{{0, 0, 0}};
};

// How far a segment's plane may miss a direction it is parallel to: its endpoints' error over its length,
// at most `inlier_angle_deg`.
double Tolerance(const LineSegmentPlane& segment, const ManhattanFrameOptions& options) {
  return std::min(DegToRad(options.inlier_angle_deg), 2.0 * options.endpoint_error_px / segment.length_px);
}

// The direction (column of `frame`) a segment is parallel to, or -1; `support` in [0, 1] says how well.
int DirectionOf(const LineSegmentPlane& segment, const Eigen::Matrix3d& frame, double tolerance, double* support) {
  int best = -1;
  double best_angle = tolerance;
  for (int i = 0; i < 3; ++i) {
    const double angle = std::asin(std::min(1.0, std::abs(segment.normal.dot(frame.col(i)))));
    if (angle < best_angle) {
      best_angle = angle;
      best = i;
    }
  }
  const double u = best_angle / tolerance;
  *support = best < 0 ? 0.0 : 1.0 - u * u;
  return best;
}

// Length-weighted support: long segments that meet a direction precisely count most.
FrameScore Score(const std::vector<LineSegmentPlane>& segments, const std::vector<double>& tolerances,
                 const Eigen::Matrix3d& frame) {
  FrameScore score;
  for (size_t k = 0; k < segments.size(); ++k) {
    double support = 0.0;
    const int direction = DirectionOf(segments[k], frame, tolerances[k], &support);
    if (direction < 0) continue;
    score.support += support * segments[k].length_px;
    score.inlier_length += segments[k].length_px;
    ++score.num_segments[direction];
  }
  return score;
}

bool IsUpright(const Eigen::Matrix3d& frame, double min_vertical_cos) {
  return frame.row(1).cwiseAbs().maxCoeff() >= min_vertical_cos;
}

std::vector<double> Tolerances(const std::vector<LineSegmentPlane>& segments, const ManhattanFrameOptions& options) {
  std::vector<double> tolerances;
  tolerances.reserve(segments.size());
  for (const LineSegmentPlane& segment : segments) tolerances.push_back(Tolerance(segment, options));
  return tolerances;
}

// Gauss-Newton on the inliers' squared distances n . d, with the frame perturbed as Exp(delta) * frame.
Eigen::Matrix3d Refine(const std::vector<LineSegmentPlane>& segments, const std::vector<double>& tolerances,
                       Eigen::Matrix3d frame) {
  for (int iteration = 0; iteration < 10; ++iteration) {
    Eigen::Matrix3d normal_matrix = Eigen::Matrix3d::Zero();
    Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
    int num_inliers = 0;
    for (size_t k = 0; k < segments.size(); ++k) {
      double support = 0.0;
      const int direction = DirectionOf(segments[k], frame, tolerances[k], &support);
      if (direction < 0) continue;
      const Eigen::Vector3d d = frame.col(direction);
      const double residual = segments[k].normal.dot(d);
      const Eigen::Vector3d jacobian = d.cross(segments[k].normal);
      const double weight = segments[k].length_px / (tolerances[k] * tolerances[k]);
      normal_matrix += weight * jacobian * jacobian.transpose();
      gradient += weight * residual * jacobian;
      ++num_inliers;
    }
    if (num_inliers < 3) break;
    const Eigen::Vector3d delta = -normal_matrix.ldlt().solve(gradient);
    if (!delta.allFinite()) break;
    frame = NearestRotation(RotationMatrixFromAngleAxis(delta) * frame);
    if (delta.norm() < 1e-9) break;
  }
  return frame;
}

}  // namespace

void ManhattanFrameOptions::Check() const {
  CheckOptionInRange("Manhattan.inlier_angle_deg", inlier_angle_deg, 1e-3, 10.0);
  CheckOptionPositive("Manhattan.endpoint_error_px", endpoint_error_px);
  CheckOptionPositive("Manhattan.num_hypotheses", num_hypotheses);
  CheckOptionInRange("Manhattan.max_vertical_tilt_deg", max_vertical_tilt_deg, 0.0, 90.0);
  CheckOptionPositive("Manhattan.min_segments_per_direction", min_segments_per_direction);
  CheckOptionInRange("Manhattan.min_inlier_length_fraction", min_inlier_length_fraction, 0.0, 1.0);
}

ManhattanFrameEstimate EstimateManhattanFrame(const std::vector<LineSegmentPlane>& segments,
                                              const ManhattanFrameOptions& options) {
  ManhattanFrameEstimate estimate;
  estimate.num_input_segments = static_cast<int>(segments.size());
  estimate.segments = segments;
  if (segments.size() < 3) {
    estimate.failure = "only " + std::to_string(segments.size()) + " line segments";
    return estimate;
  }
  double total_length = 0.0;
  std::vector<double> lengths;
  for (const LineSegmentPlane& segment : segments) {
    lengths.push_back(segment.length_px);
    total_length += segment.length_px;
  }
  const std::vector<double> tolerances = Tolerances(segments, options);
  const double min_vertical_cos = std::cos(DegToRad(options.max_vertical_tilt_deg));
  std::mt19937 random(options.seed);
  std::discrete_distribution<size_t> pick(lengths.begin(), lengths.end());

  bool have_best = false;
  Eigen::Matrix3d best_frame = Eigen::Matrix3d::Identity();
  double best_support = -1.0;
  for (int hypothesis = 0; hypothesis < options.num_hypotheses; ++hypothesis) {
    const Eigen::Vector3d& n1 = segments[pick(random)].normal;
    const Eigen::Vector3d& n2 = segments[pick(random)].normal;
    const Eigen::Vector3d& n3 = segments[pick(random)].normal;
    const Eigen::Vector3d d1 = n1.cross(n2);
    if (d1.norm() < kMinCrossNorm) continue;
    const Eigen::Vector3d d2 = d1.normalized().cross(n3);
    if (d2.norm() < kMinCrossNorm) continue;
    Eigen::Matrix3d frame;
    frame.col(0) = d1.normalized();
    frame.col(1) = d2.normalized();
    frame.col(2) = frame.col(0).cross(frame.col(1));
    if (!IsUpright(frame, min_vertical_cos)) continue;
    const double support = Score(segments, tolerances, frame).support;
    if (support > best_support) {
      best_support = support;
      best_frame = frame;
      have_best = true;
    }
  }
  if (!have_best) {
    estimate.failure = "no upright frame among " + std::to_string(segments.size()) + " line segments";
    return estimate;
  }
  const Eigen::Matrix3d refined = Refine(segments, tolerances, best_frame);
  estimate.cam_from_frame = IsUpright(refined, min_vertical_cos) ? refined : best_frame;
  const FrameScore score = Score(segments, tolerances, estimate.cam_from_frame);
  estimate.num_segments = score.num_segments;
  estimate.inlier_length_fraction = score.inlier_length / total_length;

  std::array<int, 3> counts = score.num_segments;
  std::sort(counts.begin(), counts.end());
  if (counts[1] < options.min_segments_per_direction) {
    estimate.failure = "too few line segments along a second direction (" + std::to_string(counts[1]) + " < " +
                       std::to_string(options.min_segments_per_direction) + ")";
  } else if (estimate.inlier_length_fraction < options.min_inlier_length_fraction) {
    estimate.failure = "the frame explains " + std::to_string(static_cast<int>(100 * estimate.inlier_length_fraction)) +
                       " % of the segments' length (< " +
                       std::to_string(static_cast<int>(100 * options.min_inlier_length_fraction)) + " %)";
  } else {
    estimate.found = true;
  }
  return estimate;
}

Eigen::Matrix3d RefineManhattanFrame(const std::vector<LineSegmentPlane>& segments,
                                     const ManhattanFrameOptions& options, const Eigen::Matrix3d& frame) {
  return Refine(segments, Tolerances(segments, options), frame);
}

const std::array<Eigen::Matrix3d, 24>& CubeRotations() {
  static const std::array<Eigen::Matrix3d, 24> rotations = [] {
    std::array<Eigen::Matrix3d, 24> result;
    std::array<int, 3> permutation{{0, 1, 2}};
    size_t count = 0;
    do {
      for (int signs = 0; signs < 8; ++signs) {
        Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
        for (int column = 0; column < 3; ++column) {
          S(permutation[column], column) = (signs >> column) & 1 ? -1.0 : 1.0;
        }
        if (S.determinant() > 0) result[count++] = S;
      }
    } while (std::next_permutation(permutation.begin(), permutation.end()));
    return result;
  }();
  return rotations;
}

Eigen::Matrix3d NearestEquivalentFrame(const Eigen::Matrix3d& reference, const Eigen::Matrix3d& frame) {
  const Eigen::Matrix3d relative = reference.transpose() * frame;
  const Eigen::Matrix3d* best = &CubeRotations()[0];
  double best_trace = -4.0;
  for (const Eigen::Matrix3d& S : CubeRotations()) {
    const double trace = (relative * S).trace();
    if (trace > best_trace) {
      best_trace = trace;
      best = &S;
    }
  }
  return frame * *best;
}

double ManhattanFrameDistanceDeg(const Eigen::Matrix3d& frame_a, const Eigen::Matrix3d& frame_b) {
  return GeodesicErrorDeg(NearestEquivalentFrame(frame_a, frame_b), frame_a);
}

}  // namespace colmapx
