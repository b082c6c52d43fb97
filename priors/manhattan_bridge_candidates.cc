#include "priors/manhattan_bridge_candidates.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include <Eigen/Geometry>

#include "common/option_checks.h"
#include "common/rotation_conventions.h"
#include "common/statistics.h"
#include "common/units.h"
#include "priors/manhattan_frame.h"

namespace colmapx {
namespace {

// The image's up vector (camera -y) in group coordinates.
Eigen::Vector3d ImageUp(const Eigen::Matrix3d& cam_from_group) {
  return cam_from_group.transpose() * Eigen::Vector3d(0.0, -1.0, 0.0);
}

Eigen::Matrix3d GroupFromFrame(const GroupImageFrame& image) {
  return image.cam_from_group.transpose() * image.cam_from_frame;
}

// The chordal mean of the frames aligned to `reference`, and the indices within `agreement_deg` of it.
Eigen::Matrix3d MeanOfAgreeing(const std::vector<Eigen::Matrix3d>& frames, const Eigen::Matrix3d& reference,
                               double agreement_deg, std::vector<size_t>* agreeing) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  agreeing->clear();
  for (size_t k = 0; k < frames.size(); ++k) {
    const Eigen::Matrix3d aligned = NearestEquivalentFrame(reference, frames[k]);
    if (GeodesicErrorDeg(aligned, reference) > agreement_deg) continue;
    sum += aligned;
    agreeing->push_back(k);
  }
  return agreeing->empty() ? reference : NearestRotation(sum);
}

// A rotation whose second column is the unit vector y.
Eigen::Matrix3d BasisWithYAxis(const Eigen::Vector3d& y) {
  const Eigen::Vector3d helper = std::abs(y.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d basis;
  basis.col(1) = y;
  basis.col(2) = helper.cross(y).normalized();
  basis.col(0) = basis.col(1).cross(basis.col(2));
  return basis;
}

// Up is the frame direction nearest to the images' mean up, when within max_up_angle_deg of it.
void SetUp(const Eigen::Vector3d& mean_up, const GroupManhattanFrameOptions& options, GroupManhattanFrame* group) {
  int up_axis = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(group->group_from_frame.col(i).dot(mean_up)) >
        std::abs(group->group_from_frame.col(up_axis).dot(mean_up))) {
      up_axis = i;
    }
  }
  const Eigen::Vector3d axis = group->group_from_frame.col(up_axis);
  const Eigen::Vector3d up = axis.dot(mean_up) >= 0 ? axis : Eigen::Vector3d(-axis);
  if (std::acos(std::clamp(up.dot(mean_up), -1.0, 1.0)) <= DegToRad(options.max_up_angle_deg)) {
    group->has_up = true;
    group->up = up;
  }
}

}  // namespace

void GroupManhattanFrameOptions::Check() const {
  CheckOptionPositive("Manhattan.agreement_deg", agreement_deg);
  CheckOptionPositive("Manhattan.min_agreeing_images", min_agreeing_images);
  CheckOptionInRange("Manhattan.min_agreeing_fraction", min_agreeing_fraction, 0.0, 1.0);
  CheckOptionPositive("Manhattan.min_sigma_deg", min_sigma_deg);
  CheckOptionInRange("Manhattan.max_up_angle_deg", max_up_angle_deg, 0.0, 90.0);
}

GroupManhattanFrame CombineGroupManhattanFrames(const std::vector<GroupImageFrame>& images,
                                                const GroupManhattanFrameOptions& options) {
  GroupManhattanFrame group;
  group.num_images = static_cast<int>(images.size());
  std::vector<Eigen::Matrix3d> frames;
  for (const GroupImageFrame& image : images) frames.push_back(GroupFromFrame(image));

  // Start from the image frame most others agree with, then re-average twice on its agreeing set.
  std::vector<size_t> agreeing;
  for (const Eigen::Matrix3d& start : frames) {
    std::vector<size_t> members;
    MeanOfAgreeing(frames, start, options.agreement_deg, &members);
    if (members.size() > agreeing.size()) {
      agreeing = members;
      group.group_from_frame = start;
    }
  }
  for (int iteration = 0; iteration < 2 && !agreeing.empty(); ++iteration) {
    group.group_from_frame = MeanOfAgreeing(frames, group.group_from_frame, options.agreement_deg, &agreeing);
  }
  group.num_agreeing = static_cast<int>(agreeing.size());
  if (group.num_agreeing < options.min_agreeing_images ||
      group.num_agreeing < options.min_agreeing_fraction * group.num_images) {
    group.failure = images.empty()
                        ? "no image with a Manhattan frame"
                        : std::to_string(group.num_agreeing) + " of the " + std::to_string(group.num_images) +
                              " images with a Manhattan frame agree on one";
    return group;
  }
  std::vector<double> deviations;
  double squared_sum = 0.0;
  Eigen::Vector3d up_sum = Eigen::Vector3d::Zero();
  for (const size_t k : agreeing) {
    group.agreeing_images.push_back(images[k].image_id);
    const double deviation = ManhattanFrameDistanceDeg(group.group_from_frame, frames[k]);
    deviations.push_back(deviation);
    squared_sum += deviation * deviation;
    up_sum += ImageUp(images[k].cam_from_group);
  }
  group.median_deviation_deg = Median(deviations);
  // Per axis, of a mean of the agreeing frames (an isotropic error has a mean squared angle of 3 sigma^2).
  group.sigma_deg = std::max(options.min_sigma_deg, std::sqrt(squared_sum / 3.0) / group.num_agreeing);
  group.found = true;

  SetUp(up_sum.normalized(), options, &group);
  return group;
}

GroupManhattanFrame EstimatePooledGroupManhattanFrame(const std::vector<GroupImageSegments>& images,
                                                      const ManhattanFrameOptions& frame_options,
                                                      const GroupManhattanFrameOptions& options) {
  GroupManhattanFrame group;
  group.from_pooled_segments = true;
  Eigen::Vector3d up_sum = Eigen::Vector3d::Zero();
  for (const GroupImageSegments& image : images) {
    up_sum += ImageUp(image.cam_from_group);
    group.num_images += image.has_frame ? 1 : 0;
  }
  if (static_cast<int>(images.size()) < options.min_agreeing_images) {
    group.failure = "pooled segments: " + std::to_string(images.size()) + " images (< " +
                    std::to_string(options.min_agreeing_images) + ")";
    return group;
  }
  const Eigen::Vector3d mean_up = up_sum.normalized();
  // Coordinates whose y axis is the images' mean down, where the upright prior applies as for one camera.
  const Eigen::Matrix3d pooled_from_group = BasisWithYAxis(-mean_up).transpose();
  std::vector<LineSegmentPlane> pooled;
  std::vector<size_t> first_of_image;
  for (const GroupImageSegments& image : images) {
    first_of_image.push_back(pooled.size());
    const Eigen::Matrix3d pooled_from_cam = pooled_from_group * image.cam_from_group.transpose();
    for (const LineSegmentPlane& segment : *image.segments) {
      pooled.push_back({pooled_from_cam * segment.normal, segment.length_px});
    }
  }
  first_of_image.push_back(pooled.size());
  const ManhattanFrameEstimate estimate = EstimateManhattanFrame(pooled, frame_options);
  if (!estimate.found) {
    group.failure = "pooled segments of " + std::to_string(images.size()) + " images: " + estimate.failure;
    return group;
  }
  group.group_from_frame = pooled_from_group.transpose() * estimate.cam_from_frame;

  // The jackknife: each image left out in turn.
  double squared_sum = 0.0;
  std::vector<double> deviations;
  for (size_t k = 0; k < images.size(); ++k) {
    std::vector<LineSegmentPlane> others(pooled.begin(), pooled.begin() + first_of_image[k]);
    others.insert(others.end(), pooled.begin() + first_of_image[k + 1], pooled.end());
    const double deviation =
        GeodesicErrorDeg(RefineManhattanFrame(others, frame_options, estimate.cam_from_frame), estimate.cam_from_frame);
    squared_sum += deviation * deviation;
    if (!images[k].has_frame) continue;
    const Eigen::Matrix3d own = images[k].cam_from_group.transpose() * images[k].cam_from_frame;
    const double own_deviation = ManhattanFrameDistanceDeg(group.group_from_frame, own);
    if (own_deviation <= options.agreement_deg) {
      group.agreeing_images.push_back(images[k].image_id);
      deviations.push_back(own_deviation);
    }
  }
  const double n = static_cast<double>(images.size());
  group.sigma_deg = std::max(options.min_sigma_deg, std::sqrt((n - 1.0) / n * squared_sum / 3.0));
  group.num_agreeing = static_cast<int>(group.agreeing_images.size());
  group.median_deviation_deg = deviations.empty() ? 0.0 : Median(deviations);
  group.found = true;
  SetUp(mean_up, options, &group);
  return group;
}

GroupManhattanFrame EstimateGroupManhattanFrame(const std::vector<GroupImageSegments>& images,
                                                const ManhattanFrameOptions& frame_options,
                                                const GroupManhattanFrameOptions& options) {
  std::vector<GroupImageFrame> framed;
  for (const GroupImageSegments& image : images) {
    if (image.has_frame) framed.push_back({image.image_id, image.cam_from_group, image.cam_from_frame});
  }
  const GroupManhattanFrame consensus = CombineGroupManhattanFrames(framed, options);
  if (consensus.found) return consensus;
  GroupManhattanFrame pooled = EstimatePooledGroupManhattanFrame(images, frame_options, options);
  if (!pooled.found) pooled.failure = consensus.failure + "; " + pooled.failure;
  return pooled;
}

std::vector<Eigen::Matrix3d> ManhattanBridgeCandidates(const GroupManhattanFrame& frame_a,
                                                       const GroupManhattanFrame& frame_b) {
  if (!frame_a.found || !frame_b.found) throw std::invalid_argument("a bridge candidate needs both groups' frames");
  const bool use_up = frame_a.has_up && frame_b.has_up;
  std::vector<Eigen::Matrix3d> candidates;
  for (const Eigen::Matrix3d& S : CubeRotations()) {
    const Eigen::Matrix3d b_from_a = frame_b.group_from_frame * S * frame_a.group_from_frame.transpose();
    if (use_up && (b_from_a * frame_a.up).dot(frame_b.up) < std::cos(DegToRad(45.0))) continue;
    candidates.push_back(b_from_a);
  }
  return candidates;
}

void CandidateVoteOptions::Check() const {
  CheckOptionInRange("Bridging.candidate_outlier_probability", outlier_probability, 0.0, 0.99);
  CheckOptionInRange("Bridging.min_candidate_probability", min_probability, 0.0, 1.0);
  CheckOptionInRange("Bridging.no_overlap_prior_weight", no_overlap_prior_weight, 0.0, 1.0);
  CheckOptionInRange("Bridging.small_overlap_prior_weight", small_overlap_prior_weight, 0.0, 1.0);
}

CandidateVote VoteOnBridgeCandidates(const std::vector<Eigen::Matrix3d>& candidates, double candidate_sigma_deg,
                                     const std::vector<CrossPairRotation>& pairs, const CandidateVoteOptions& options) {
  if (candidates.empty() || pairs.empty()) throw std::invalid_argument("a vote needs candidates and pairs");
  CandidateVote vote;
  vote.candidates = candidates;
  vote.candidate_sigma_deg = candidate_sigma_deg;
  vote.log_likelihood.assign(candidates.size(), 0.0);
  vote.votes.assign(candidates.size(), 0);
  std::set<ImageId> images_a, images_b;
  for (const CrossPairRotation& pair : pairs) {
    images_a.insert(pair.image_a);
    images_b.insert(pair.image_b);
  }
  vote.num_independent = static_cast<double>(std::min(images_a.size(), images_b.size()));
  const double pair_weight = vote.num_independent / pairs.size();
  const double candidate_sigma = DegToRad(candidate_sigma_deg);
  for (const CrossPairRotation& pair : pairs) {
    double weight = pair_weight;
    if (pair.from_network) {
      const OverlapClass claimed = OverlapClassFromAngleDeg(pair.pair_angle_deg);
      if (claimed == OverlapClass::kNone) weight *= options.no_overlap_prior_weight;
      if (claimed == OverlapClass::kSmall) weight *= options.small_overlap_prior_weight;
    }
    const double variance = pair.sigma_rad * pair.sigma_rad + candidate_sigma * candidate_sigma;
    size_t nearest = 0;
    double nearest_angle = std::numeric_limits<double>::infinity();
    for (size_t c = 0; c < candidates.size(); ++c) {
      const double angle = AngleAxisFromRotationMatrix(candidates[c].transpose() * pair.b_from_a).norm();
      const double likelihood =
          options.outlier_probability + (1.0 - options.outlier_probability) * std::exp(-0.5 * angle * angle / variance);
      vote.log_likelihood[c] += weight * std::log(likelihood);
      if (angle < nearest_angle) {
        nearest_angle = angle;
        nearest = c;
      }
    }
    ++vote.votes[nearest];
  }
  const double max_log_likelihood = *std::max_element(vote.log_likelihood.begin(), vote.log_likelihood.end());
  double normalizer = 0.0;
  for (const double log_likelihood : vote.log_likelihood) normalizer += std::exp(log_likelihood - max_log_likelihood);
  for (const double log_likelihood : vote.log_likelihood) {
    vote.probability.push_back(std::exp(log_likelihood - max_log_likelihood) / normalizer);
  }
  std::vector<int> order(candidates.size());
  for (size_t c = 0; c < order.size(); ++c) order[c] = static_cast<int>(c);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return vote.probability[a] > vote.probability[b]; });
  vote.winner = order[0];
  vote.runner_up = order.size() > 1 ? order[1] : -1;
  vote.decisive = vote.probability[vote.winner] >= options.min_probability;
  return vote;
}

}  // namespace colmapx
