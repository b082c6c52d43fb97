#include "plugin/sfm/bridge_decisions.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>

#include "common/number_format.h"
#include "common/option_checks.h"
#include "common/rotation_conventions.h"
#include "common/units.h"

namespace colmapx {
namespace {

std::vector<CameraGroup> ModelGroups(const std::vector<SparseModel>& models) {
  std::vector<CameraGroup> groups;
  for (const SparseModel& model : models) {
    CameraGroup group{model.path, &model, model.registered_image_ids, {}};
    for (const ImageId id : model.registered_image_ids) {
      group.cam_from_group[id] = model.reconstruction.Image(id).RotationMatrix();
    }
    groups.push_back(std::move(group));
  }
  return groups;
}

// Images that no model registered but the averaging rotated, joined by the verified two-view geometries
// it kept (so that each group lies in one averaged frame).
std::vector<CameraGroup> UnregisteredGroups(const std::vector<SparseModel>& models, const ViewGraph& graph,
                                            const RotationAveragingResult& rotations) {
  std::unordered_map<ImageId, bool> registered;
  for (const SparseModel& model : models) {
    for (const ImageId id : model.registered_image_ids) registered[id] = true;
  }
  std::vector<ImageId> nodes;
  for (const auto& [id, name] : graph.image_names) {
    if (!registered.count(id) && rotations.cam_from_world.count(id)) nodes.push_back(id);
  }
  std::vector<std::pair<ImageId, ImageId>> links;
  for (size_t e = 0; e < graph.edges.size(); ++e) {
    const RelativeRotationEdge& edge = graph.edges[e];
    if (edge.source != EdgeSource::kTwoViewGeometry || !rotations.edge_is_inlier[e]) continue;
    if (registered.count(edge.image_id1) || registered.count(edge.image_id2)) continue;
    links.emplace_back(edge.image_id1, edge.image_id2);
  }
  std::vector<CameraGroup> groups;
  for (const std::vector<ImageId>& members : FindConnectedComponents(nodes, links).components) {
    CameraGroup group;
    group.image_ids = members;
    group.subject = members.size() == 1 ? graph.image_names.at(members.front())
                                        : std::to_string(members.size()) + " images without a model (" +
                                              graph.image_names.at(members.front()) + " .. " +
                                              graph.image_names.at(members.back()) + ")";
    for (const ImageId id : members) group.cam_from_group[id] = rotations.cam_from_world.at(id);
    groups.push_back(std::move(group));
  }
  return groups;
}

// Every pair of the view graph (except the models' own edges) with one image bridged and one in `group`.
void CollectCrossPairs(const ViewGraph& graph, const std::unordered_map<ImageId, Eigen::Matrix3d>& cam_from_bridged,
                       const CameraGroup& group, std::vector<CrossPairRotation>* pairs, std::vector<int>* edges) {
  for (size_t e = 0; e < graph.edges.size(); ++e) {
    const RelativeRotationEdge& edge = graph.edges[e];
    if (edge.source == EdgeSource::kModel) continue;
    const bool forward = cam_from_bridged.count(edge.image_id1) && group.cam_from_group.count(edge.image_id2);
    const bool backward = cam_from_bridged.count(edge.image_id2) && group.cam_from_group.count(edge.image_id1);
    if (!forward && !backward) continue;
    const ImageId bridged = forward ? edge.image_id1 : edge.image_id2;
    const ImageId other = forward ? edge.image_id2 : edge.image_id1;
    const Eigen::Matrix3d other_from_bridged =
        forward ? edge.cam2_from_cam1 : Eigen::Matrix3d(edge.cam2_from_cam1.transpose());
    pairs->push_back(
        {bridged, other,
         ModelToModelRotation(cam_from_bridged.at(bridged), other_from_bridged, group.cam_from_group.at(other)),
         edge.sigma_rad, edge.source, edge.from_network, RotationAngleDeg(edge.cam2_from_cam1)});
    edges->push_back(static_cast<int>(e));
  }
}

std::string RefusalReason(const BridgeRotationConsensus& consensus, double sigma_deg,
                          const BridgeDecisionOptions& options) {
  std::ostringstream reason;
  reason << std::fixed << std::setprecision(1);
  if (consensus.num_inliers == 0) {
    reason << "none of its " << consensus.num_pairs << " image pairs across the bridge agree with another";
    return reason.str();
  }
  if (sigma_deg > options.max_rotation_sigma_deg) {
    reason << "the rotation across the bridge is too uncertain: sigma " << sigma_deg << " deg > "
           << options.max_rotation_sigma_deg << " (--Bridging.max_rotation_sigma_deg), from " << consensus.num_inliers
           << " agreeing pairs over " << consensus.num_images_a << " and " << consensus.num_images_b << " images";
  }
  if (consensus.inlier_fraction() < options.min_inlier_fraction) {
    if (!reason.str().empty()) reason << "; ";
    reason << "the pairs across the bridge disagree: " << consensus.num_inliers << " of " << consensus.num_pairs
           << " agree (" << 100.0 * consensus.inlier_fraction() << " % < " << 100.0 * options.min_inlier_fraction
           << " %, --Bridging.min_inlier_fraction)";
  }
  return reason.str();
}

bool Acceptable(const BridgeRotationConsensus& consensus, double sigma_deg, const BridgeDecisionOptions& options) {
  return consensus.num_inliers > 0 && sigma_deg <= options.max_rotation_sigma_deg &&
         consensus.inlier_fraction() >= options.min_inlier_fraction;
}

// The Manhattan frame of a part (cam_from_part) from its analyzed images: their own frames' consensus, or
// their pooled segments.
GroupManhattanFrame PartFrame(const std::unordered_map<ImageId, Eigen::Matrix3d>& cam_from_part,
                              const std::unordered_map<ImageId, ManhattanFrameEstimate>& image_frames,
                              const BridgeDecisionOptions& options) {
  std::vector<GroupImageSegments> images;
  for (const auto& [id, cam_from] : cam_from_part) {
    const auto frame = image_frames.find(id);
    if (frame == image_frames.end()) continue;
    const ManhattanFrameEstimate& estimate = frame->second;
    images.push_back({id, cam_from, &estimate.segments, estimate.found, estimate.cam_from_frame});
  }
  std::sort(images.begin(), images.end(),
            [](const GroupImageSegments& a, const GroupImageSegments& b) { return a.image_id < b.image_id; });
  return EstimateGroupManhattanFrame(images, options.pooled_frame, options.group_frame);
}

std::string NoFrameStatus(const ManhattanBridge& manhattan) {
  std::string status = "not used: no Manhattan frame";
  if (!manhattan.bridged_frame.found) status += " on the bridged side (" + manhattan.bridged_frame.failure + ")";
  if (!manhattan.group_frame.found) {
    status += std::string(manhattan.bridged_frame.found ? "" : " nor") + " on this side (" +
              manhattan.group_frame.failure + ")";
  }
  return status;
}

// The Manhattan frames of the bridged part and of each group, each estimated once: the bridged part's again
// only after it has grown (a part's frame may come from a RANSAC over all its images' pooled segments).
class PartFrames {
 public:
  PartFrames(const std::unordered_map<ImageId, ManhattanFrameEstimate>& image_frames, size_t num_groups,
             const BridgeDecisionOptions& options)
      : image_frames_(image_frames), options_(options), group_frames_(num_groups) {}

  bool Available() const { return !image_frames_.empty(); }
  const GroupManhattanFrame& Bridged(const std::unordered_map<ImageId, Eigen::Matrix3d>& cam_from_bridged) {
    if (!bridged_frame_) bridged_frame_ = PartFrame(cam_from_bridged, image_frames_, options_);
    return *bridged_frame_;
  }
  void BridgedPartGrew() { bridged_frame_.reset(); }
  const GroupManhattanFrame& Group(size_t g, const CameraGroup& group) {
    if (!group_frames_[g]) group_frames_[g] = PartFrame(group.cam_from_group, image_frames_, options_);
    return *group_frames_[g];
  }

 private:
  const std::unordered_map<ImageId, ManhattanFrameEstimate>& image_frames_;
  const BridgeDecisionOptions& options_;
  std::optional<GroupManhattanFrame> bridged_frame_;
  std::vector<std::optional<GroupManhattanFrame>> group_frames_;
};

// The consensus of the pairs across, then, with both sides' Manhattan frames, the candidates and their vote.
// Returns whether the bridge is acceptable; sets the decision's rotation, sigma and reason.
bool EvaluateBridge(const std::vector<CrossPairRotation>& pairs,
                    const std::unordered_map<ImageId, Eigen::Matrix3d>& cam_from_bridged, size_t g,
                    const CameraGroup& group, PartFrames* frames, const BridgeDecisionOptions& options,
                    BridgeDecision* decision) {
  BridgeRotationConsensus& consensus = decision->consensus;
  consensus = CombineCrossPairRotations(pairs, options.consensus);
  decision->sigma_deg = consensus.sigma_deg;
  decision->bridged_from_group = consensus.b_from_a.transpose();
  const bool consensus_acceptable = Acceptable(consensus, consensus.sigma_deg, options);
  decision->reason = RefusalReason(consensus, consensus.sigma_deg, options);
  if (!frames->Available()) return consensus_acceptable;

  decision->has_manhattan = true;
  ManhattanBridge& manhattan = decision->manhattan;
  manhattan.bridged_frame = frames->Bridged(cam_from_bridged);
  manhattan.group_frame = frames->Group(g, group);
  if (!manhattan.bridged_frame.found || !manhattan.group_frame.found) {
    manhattan.status = NoFrameStatus(manhattan);
    return consensus_acceptable;
  }
  manhattan.voted = true;
  const std::vector<Eigen::Matrix3d> candidates =
      ManhattanBridgeCandidates(manhattan.bridged_frame, manhattan.group_frame);
  const double candidate_sigma_deg = std::hypot(manhattan.bridged_frame.sigma_deg, manhattan.group_frame.sigma_deg);
  CandidateVote& vote = manhattan.vote;
  vote = VoteOnBridgeCandidates(candidates, candidate_sigma_deg, pairs, options.candidate_vote);
  for (const Eigen::Matrix3d& candidate : candidates) {
    manhattan.nearest_candidate_to_consensus_deg =
        std::min(manhattan.nearest_candidate_to_consensus_deg, GeodesicErrorDeg(candidate, consensus.b_from_a));
  }
  // Three sigmas of an angle (sqrt(3) sigma per axis) between the consensus and a candidate.
  const double tolerance_deg = 3.0 * std::sqrt(3.0) * std::hypot(consensus.sigma_deg, candidate_sigma_deg);
  const std::string count = std::to_string(candidates.size()) + " Manhattan candidates";
  const double winner_probability = vote.probability[vote.winner];
  const Eigen::Matrix3d& winner = candidates[vote.winner];
  const std::string chosen = "candidate " + std::to_string(vote.winner + 1) + " of " +
                             std::to_string(candidates.size()) + (vote.decisive ? " chosen" : " most probable") +
                             " with probability " + FixedDecimals(winner_probability, 4);
  const double consensus_to_winner_deg = GeodesicErrorDeg(winner, consensus.b_from_a);
  if (consensus_acceptable) {
    // The pairs decide on their own; the candidates can only make the rotation more precise.
    if (manhattan.nearest_candidate_to_consensus_deg > tolerance_deg) {
      manhattan.status = "not used: the pairs' consensus is " +
                         FixedDecimals(manhattan.nearest_candidate_to_consensus_deg, 1) +
                         " deg from the nearest of the " + count + " (more than " + FixedDecimals(tolerance_deg, 1) +
                         "): the frames disagree with the images";
      return true;
    }
    if (!vote.decisive || consensus.sigma_deg <= candidate_sigma_deg || consensus_to_winner_deg > tolerance_deg) {
      manhattan.status = chosen + "; the pairs' consensus lies " + FixedDecimals(consensus_to_winner_deg, 1) +
                         " deg from it and is kept (sigma " + FixedDecimals(consensus.sigma_deg, 2) + " deg)";
      return true;
    }
  } else if (!vote.decisive) {
    manhattan.status = "undecided among the " + count;
    decision->reason =
        "the pairs across do not choose among the " + count + ": the best has probability " +
        FixedDecimals(winner_probability, 3) + " < " + FixedDecimals(options.candidate_vote.min_probability, 3) +
        " (--Bridging.min_candidate_probability)" + (decision->reason.empty() ? "" : "; " + decision->reason);
    return false;
  }
  manhattan.status = chosen + "; its rotation is used (sigma " + FixedDecimals(candidate_sigma_deg, 2) + " deg)";
  manhattan.rotation_from_candidate = true;
  decision->bridged_from_group = winner.transpose();
  decision->sigma_deg = candidate_sigma_deg;
  ClassifyCrossPairs(pairs, winner, options.consensus.inlier_sigma_multiple, &consensus);
  decision->reason = RefusalReason(consensus, candidate_sigma_deg, options);
  return Acceptable(consensus, candidate_sigma_deg, options);
}

}  // namespace

void BridgeDecisionOptions::Check() const {
  CheckOptionPositive("Bridging.max_rotation_sigma_deg", max_rotation_sigma_deg);
  CheckOptionInRange("Bridging.min_inlier_fraction", min_inlier_fraction, 0.0, 1.0);
  consensus.Check();
  group_frame.Check();
  pooled_frame.Check();
  candidate_vote.Check();
}

const char* BridgeVerdictName(BridgeVerdict verdict) {
  switch (verdict) {
    case BridgeVerdict::kReference:
      return "reference";
    case BridgeVerdict::kBridged:
      return "bridged";
    case BridgeVerdict::kForced:
      return "forced";
    case BridgeVerdict::kRefused:
      return "refused";
    case BridgeVerdict::kNoEvidence:
      return "no_evidence";
  }
  return "?";
}

bool BridgeDecisions::AllBridged() const {
  return std::all_of(decisions.begin(), decisions.end(), [](const BridgeDecision& decision) {
    return decision.verdict == BridgeVerdict::kReference || decision.verdict == BridgeVerdict::kBridged;
  });
}

std::unordered_map<ImageId, int> BridgeDecisions::GroupOfImage() const {
  std::unordered_map<ImageId, int> group_of_image;
  for (size_t g = 0; g < groups.size(); ++g) {
    for (const ImageId id : groups[g].image_ids) group_of_image.emplace(id, static_cast<int>(g));
  }
  return group_of_image;
}

namespace {

// Why a group has no pair to the bridged part: none at all, or only network priors that were left out
// because matching contradicts the overlap they claim or never checked it (ViewGraph::contradicted_priors).
std::string NoLinkReason(const ViewGraph& graph, const std::unordered_map<ImageId, Eigen::Matrix3d>& cam_from_bridged,
                         const CameraGroup& group) {
  const auto in_group = [&](ImageId id) {
    return std::binary_search(group.image_ids.begin(), group.image_ids.end(), id);
  };
  int contradicted = 0, unchecked = 0;
  for (const ContradictedPrior& prior : graph.contradicted_priors) {
    if ((in_group(prior.image_id1) && cam_from_bridged.count(prior.image_id2)) ||
        (in_group(prior.image_id2) && cam_from_bridged.count(prior.image_id1))) {
      ++(prior.matching_tried ? contradicted : unchecked);
    }
  }
  if (contradicted + unchecked == 0) return "no image pair links it to the bridged part";
  std::string reason = "its only links to the bridged part were network priors that claim overlap: ";
  if (contradicted > 0) reason += std::to_string(contradicted) + " where matching found none";
  if (contradicted > 0 && unchecked > 0) reason += ", ";
  if (unchecked > 0) reason += std::to_string(unchecked) + " for pairs never matched";
  reason += " (left out; ";
  if (unchecked > 0) {
    reason += "matching them checks them: model_bridger lists them in pairs_to_match.txt for matches_importer; ";
  }
  return reason + "--ViewGraph.drop_contradicted_priors 0 keeps them)";
}

}  // namespace

BridgeDecisions DecideBridges(const std::vector<SparseModel>& models, const ViewGraph& graph,
                              const RotationAveragingResult& rotations,
                              const std::unordered_map<ImageId, ManhattanFrameEstimate>& image_frames,
                              const BridgeDecisionOptions& options) {
  BridgeDecisions bridges;
  bridges.groups = ModelGroups(models);
  for (CameraGroup& group : UnregisteredGroups(models, graph, rotations)) bridges.groups.push_back(std::move(group));
  bridges.decisions.resize(bridges.groups.size());
  bridges.edge_rejected.assign(graph.edges.size(), false);
  if (bridges.groups.empty()) return bridges;

  std::unordered_map<ImageId, Eigen::Matrix3d> cam_from_bridged = bridges.groups.front().cam_from_group;
  bridges.decisions.front().verdict = BridgeVerdict::kReference;
  bridges.decisions.front().order = 0;
  std::vector<bool> acceptable(bridges.groups.size(), false);
  PartFrames frames(image_frames, bridges.groups.size(), options);
  for (int order = 1;; ++order) {
    int chosen = -1;
    for (size_t g = 0; g < bridges.groups.size(); ++g) {
      BridgeDecision& decision = bridges.decisions[g];
      if (decision.order >= 0) continue;
      decision = BridgeDecision();
      std::vector<CrossPairRotation> pairs;
      CollectCrossPairs(graph, cam_from_bridged, bridges.groups[g], &pairs, &decision.pair_edges);
      if (pairs.empty()) {
        decision.reason = NoLinkReason(graph, cam_from_bridged, bridges.groups[g]);
        continue;
      }
      acceptable[g] = EvaluateBridge(pairs, cam_from_bridged, g, bridges.groups[g], &frames, options, &decision);
      decision.pairs = std::move(pairs);
      decision.verdict = BridgeVerdict::kRefused;
      if (!acceptable[g] && !options.force) continue;
      if (chosen < 0 || (acceptable[g] && !acceptable[chosen]) ||
          (acceptable[g] == acceptable[chosen] && decision.sigma_deg < bridges.decisions[chosen].sigma_deg)) {
        chosen = static_cast<int>(g);
      }
    }
    if (chosen < 0) break;
    BridgeDecision& decision = bridges.decisions[chosen];
    decision.order = order;
    if (acceptable[chosen]) {
      decision.verdict = BridgeVerdict::kBridged;
      decision.reason.clear();
    } else {
      decision.verdict = BridgeVerdict::kForced;
      decision.reason = "forced (--Bridging.force 1) although " + decision.reason;
    }
    for (size_t k = 0; k < decision.pair_edges.size(); ++k) {
      if (!decision.consensus.is_inlier[k]) bridges.edge_rejected[decision.pair_edges[k]] = true;
    }
    const Eigen::Matrix3d group_from_bridged = decision.bridged_from_group.transpose();
    for (const auto& [id, cam_from_group] : bridges.groups[chosen].cam_from_group) {
      cam_from_bridged[id] = cam_from_group * group_from_bridged;
    }
    frames.BridgedPartGrew();
  }
  return bridges;
}

namespace {

nlohmann::json GroupFrameToJson(const GroupManhattanFrame& frame) {
  nlohmann::json entry = {
      {"found", frame.found}, {"images_with_frame", frame.num_images}, {"agreeing_images", frame.num_agreeing},
      {"from_pooled_segments", frame.from_pooled_segments}};
  if (!frame.found) {
    entry["failure"] = frame.failure;
    return entry;
  }
  const QuaternionWxyz q = QuaternionFromRotationMatrix(frame.group_from_frame);
  entry["part_from_frame_qvec"] = {q[0], q[1], q[2], q[3]};
  entry["median_deviation_deg"] = frame.median_deviation_deg;
  entry["sigma_deg"] = frame.sigma_deg;
  entry["has_up"] = frame.has_up;
  return entry;
}

nlohmann::json ManhattanBridgeToJson(const ManhattanBridge& manhattan, const BridgeRotationConsensus& consensus) {
  nlohmann::json entry = {{"status", manhattan.status},
                          {"bridged_side", GroupFrameToJson(manhattan.bridged_frame)},
                          {"this_side", GroupFrameToJson(manhattan.group_frame)}};
  if (!manhattan.voted) return entry;
  const CandidateVote& vote = manhattan.vote;
  nlohmann::json candidates = nlohmann::json::array();
  for (size_t c = 0; c < vote.candidates.size(); ++c) {
    const QuaternionWxyz q = QuaternionFromRotationMatrix(vote.candidates[c]);
    candidates.push_back({{"b_from_a_qvec", {q[0], q[1], q[2], q[3]}},
                          {"angle_from_consensus_deg", GeodesicErrorDeg(vote.candidates[c], consensus.b_from_a)},
                          {"probability", vote.probability[c]},
                          {"nearest_pairs", vote.votes[c]}});
  }
  entry["candidates"] = candidates;
  entry["candidate_sigma_deg"] = vote.candidate_sigma_deg;
  entry["independent_images"] = vote.num_independent;
  entry["winner"] = vote.winner;
  entry["decisive"] = vote.decisive;
  entry["rotation_from_candidate"] = manhattan.rotation_from_candidate;
  return entry;
}

}  // namespace

nlohmann::json BridgeDecisionsToJson(const BridgeDecisions& bridges, const ViewGraph& graph) {
  nlohmann::json entries = nlohmann::json::array();
  for (size_t g = 0; g < bridges.groups.size(); ++g) {
    const CameraGroup& group = bridges.groups[g];
    const BridgeDecision& decision = bridges.decisions[g];
    nlohmann::json entry = {{"what", group.subject},
                            {"num_images", group.image_ids.size()},
                            {"has_model", group.model != nullptr},
                            {"decision", BridgeVerdictName(decision.verdict)},
                            {"order", decision.order}};
    if (!decision.reason.empty()) entry["reason"] = decision.reason;
    if (decision.verdict != BridgeVerdict::kReference && !decision.pair_edges.empty()) {
      const BridgeRotationConsensus& consensus = decision.consensus;
      entry["consensus"] = {{"pairs", consensus.num_pairs},
                            {"inliers", consensus.num_inliers},
                            {"inlier_fraction", consensus.inlier_fraction()},
                            {"images_bridged_side", consensus.num_images_a},
                            {"images_this_side", consensus.num_images_b},
                            {"sigma_deg", consensus.sigma_deg},
                            {"statistical_sigma_deg", consensus.statistical_sigma_deg},
                            {"spread_sigma_deg", consensus.spread_sigma_deg}};
      entry["sigma_deg"] = decision.sigma_deg;
      if (decision.has_manhattan) entry["manhattan"] = ManhattanBridgeToJson(decision.manhattan, consensus);
      nlohmann::json pairs = nlohmann::json::array();
      for (size_t k = 0; k < decision.pair_edges.size(); ++k) {
        const RelativeRotationEdge& edge = graph.edges[decision.pair_edges[k]];
        pairs.push_back({{"image1", graph.image_names.at(edge.image_id1)},
                         {"image2", graph.image_names.at(edge.image_id2)},
                         {"source", EdgeSourceName(edge.source)},
                         {"sigma_deg", RadToDeg(edge.sigma_rad)},
                         {"residual_deg", consensus.residual_deg[k]},
                         {"inlier", static_cast<bool>(consensus.is_inlier[k])}});
      }
      entry["pairs"] = pairs;
    }
    entries.push_back(entry);
  }
  return entries;
}

}  // namespace colmapx
