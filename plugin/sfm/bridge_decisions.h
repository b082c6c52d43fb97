// Which parts of a workspace are bridged, and with which rotation. The parts are rigid camera groups:
// each sparse model, and the images no model registered, grouped by the verified two-view geometries that
// join them (with their rotations from the averaging). Starting from the reference group (the largest
// model; with no model, the largest group), each step evaluates every group not yet bridged against the
// bridged part: one consensus rotation from every image pair across (bridge_rotation_consensus.h), and
// bridges the most certain one whose consensus is certain enough and agreed on by enough of its pairs.
// What is left is refused, with the reason; `force` bridges it anyway and marks it.
#pragma once

#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "plugin/sfm/sparse_models.h"
#include "plugin/sfm/view_graph.h"
#include "priors/bridge_rotation_consensus.h"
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

struct BridgeDecision {
  BridgeVerdict verdict = BridgeVerdict::kNoEvidence;
  int order = -1;                     // position in the bridging sequence (0: the reference); -1 when not bridged
  BridgeRotationConsensus consensus;  // against the part bridged before it (empty for the reference)
  std::vector<int> pair_edges;        // the view graph's edge of each consensus pair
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

// `models` largest first. Groups without any image pair to the rest are kNoEvidence.
BridgeDecisions DecideBridges(const std::vector<SparseModel>& models, const ViewGraph& graph,
                              const RotationAveragingResult& rotations, const BridgeDecisionOptions& options);

nlohmann::json BridgeDecisionsToJson(const BridgeDecisions& bridges, const ViewGraph& graph);

}  // namespace colmapx
