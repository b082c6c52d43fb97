// Which parts of a workspace are bridged, and with which rotation. The parts are rigid camera groups:
// each sparse model, and the images no model registered, grouped by the verified two-view geometries that
// join them (with their rotations from the averaging). Starting from the reference group (the largest
// model; with no model, the largest group), each step evaluates every group not yet bridged against the
// bridged part: one consensus rotation from every image pair across (bridge_rotation_consensus.h), and
// bridges the most certain one whose consensus is certain enough and agreed on by enough of its pairs.
// With Manhattan frames of the images (image_manhattan_frames.h), both sides' frames leave 4 (or 24)
// candidate rotations and the pairs across only choose among them (manhattan_bridge_candidates.h): a
// bridge then needs a decisive vote, and takes the candidate's rotation where it is more certain than the
// pairs' consensus. What is left is refused, with the reason; `force` bridges it anyway and marks it.
#pragma once

#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "plugin/sfm/sparse_models.h"
#include "plugin/sfm/view_graph.h"
#include "priors/bridge_rotation_consensus.h"
#include "priors/manhattan_bridge_candidates.h"
#include "priors/manhattan_frame.h"
#include "priors/rotation_averaging.h"

namespace colmapx {

struct BridgeDecisionOptions {
  // A bridge is made only when the consensus sigma (per axis, degrees) is at most this: with honest sigmas
  // 95 % of such bridges are within 2.8 x 3.5 < 10 deg ...
  double max_rotation_sigma_deg = 3.5;
  // ... and at least this share of its pairs agree with it.
  double min_inlier_fraction = 0.5;
  // Bridge refused groups anyway (the most certain first) and mark them as forced.
  bool force = false;
  BridgeRotationConsensusOptions consensus;
  // Manhattan-frame candidates, when the images' frames are given.
  GroupManhattanFrameOptions group_frame;
  // For a part whose images' frames do not agree: the frame of their pooled segments (ModelBridging sets
  // the options the images' own frames were estimated with).
  ManhattanFrameOptions pooled_frame;
  CandidateVoteOptions candidate_vote;

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

struct CameraGroup {
  std::string subject;                 // the model's path, or a description of the images
  const SparseModel* model = nullptr;  // null for images no model registered
  std::vector<ImageId> image_ids;      // sorted
  std::unordered_map<ImageId, Eigen::Matrix3d> cam_from_group;
};

enum class BridgeVerdict { kReference, kBridged, kForced, kRefused, kNoEvidence };
const char* BridgeVerdictName(BridgeVerdict verdict);
// Reference, bridged or forced: in the bridged model.
inline bool IsInBridgedModel(BridgeVerdict verdict) {
  return verdict != BridgeVerdict::kRefused && verdict != BridgeVerdict::kNoEvidence;
}

// The Manhattan-frame candidates of one bridge: both sides' frames, and the pairs' vote among them.
struct ManhattanBridge {
  GroupManhattanFrame bridged_frame, group_frame;
  bool voted = false;  // both frames found
  CandidateVote vote;
  double nearest_candidate_to_consensus_deg = 180.0;
  bool rotation_from_candidate = false;  // else the consensus, which lies at the winning candidate
  std::string status;                    // what the candidates did for this bridge, in words
};

struct BridgeDecision {
  BridgeVerdict verdict = BridgeVerdict::kNoEvidence;
  int order = -1;                     // position in the bridging sequence (0: the reference); -1 when not bridged
  BridgeRotationConsensus consensus;  // against the part bridged before it (empty for the reference)
  bool has_manhattan = false;         // Manhattan frames were given
  ManhattanBridge manhattan;
  // The bridge's sigma (per axis, degrees): the consensus's, or the winning candidate's.
  double sigma_deg = 180.0;
  std::vector<int> pair_edges;                                       // the view graph's edge of each consensus pair
  std::vector<CrossPairRotation> pairs;                              // ... and its estimate of the rotation across
  Eigen::Matrix3d bridged_from_group = Eigen::Matrix3d::Identity();  // x_bridged = R * x_group
  std::string reason;                                                // why it was refused or forced; empty otherwise
};

struct BridgeDecisions {
  std::vector<CameraGroup> groups;        // [0]: the reference
  std::vector<BridgeDecision> decisions;  // per group
  std::vector<bool> edge_rejected;        // per view-graph edge: a pair across a bridge that its consensus rejected

  // Every group bridged on the evidence (none refused, none forced).
  bool AllBridged() const;
  // The group of every image that a group holds.
  std::unordered_map<ImageId, int> GroupOfImage() const;
};

// `models` largest first. Groups without any image pair to the rest are kNoEvidence. `image_frames`: the
// Manhattan frame estimate of every image, or empty for none.
BridgeDecisions DecideBridges(const std::vector<SparseModel>& models, const ViewGraph& graph,
                              const RotationAveragingResult& rotations,
                              const std::unordered_map<ImageId, ManhattanFrameEstimate>& image_frames,
                              const BridgeDecisionOptions& options);

nlohmann::json BridgeDecisionsToJson(const BridgeDecisions& bridges, const ViewGraph& graph);

}  // namespace colmapx
