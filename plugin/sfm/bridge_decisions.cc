#include "plugin/sfm/bridge_decisions.h"

#include <algorithm>
#include <iomanip>
#include <limits>
#include <sstream>

#include "common/option_checks.h"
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
         edge.sigma_rad, edge.source});
    edges->push_back(static_cast<int>(e));
  }
}

std::string RefusalReason(const BridgeRotationConsensus& consensus, const BridgeDecisionOptions& options) {
  std::ostringstream reason;
  reason << std::fixed << std::setprecision(1);
  if (consensus.num_inliers == 0) {
    reason << "none of its " << consensus.num_pairs << " image pairs across the bridge agree with another";
    return reason.str();
  }
  std::vector<std::string> parts;
  if (consensus.sigma_deg > options.max_rotation_sigma_deg) {
    reason << "the rotation across the bridge is too uncertain: sigma " << consensus.sigma_deg << " deg > "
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

bool Acceptable(const BridgeRotationConsensus& consensus, const BridgeDecisionOptions& options) {
  return consensus.num_inliers > 0 && consensus.sigma_deg <= options.max_rotation_sigma_deg &&
         consensus.inlier_fraction() >= options.min_inlier_fraction;
}

}  // namespace

void BridgeDecisionOptions::Check() const {
  CheckOptionPositive("Bridging.max_rotation_sigma_deg", max_rotation_sigma_deg);
  CheckOptionInRange("Bridging.min_inlier_fraction", min_inlier_fraction, 0.0, 1.0);
  consensus.Check();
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
// because failed matching contradicts them (ViewGraph::contradicted_priors).
std::string NoLinkReason(const ViewGraph& graph, const std::unordered_map<ImageId, Eigen::Matrix3d>& cam_from_bridged,
                         const CameraGroup& group) {
  const auto in_group = [&](ImageId id) {
    return std::binary_search(group.image_ids.begin(), group.image_ids.end(), id);
  };
  int contradicted = 0;
  for (const ContradictedPrior& prior : graph.contradicted_priors) {
    contradicted += (in_group(prior.image_id1) && cam_from_bridged.count(prior.image_id2)) ||
                    (in_group(prior.image_id2) && cam_from_bridged.count(prior.image_id1));
  }
  if (contradicted == 0) return "no image pair links it to the bridged part";
  return "its only links to the bridged part were " + std::to_string(contradicted) +
         " network priors that claim overlap where matching found none (left out; "
         "--ViewGraph.drop_contradicted_priors 0 keeps them)";
}

}  // namespace

BridgeDecisions DecideBridges(const std::vector<SparseModel>& models, const ViewGraph& graph,
                              const RotationAveragingResult& rotations, const BridgeDecisionOptions& options) {
  BridgeDecisions bridges;
  bridges.groups = ModelGroups(models);
  for (CameraGroup& group : UnregisteredGroups(models, graph, rotations)) bridges.groups.push_back(std::move(group));
  bridges.decisions.resize(bridges.groups.size());
  bridges.edge_rejected.assign(graph.edges.size(), false);
  if (bridges.groups.empty()) return bridges;

  std::unordered_map<ImageId, Eigen::Matrix3d> cam_from_bridged = bridges.groups.front().cam_from_group;
  bridges.decisions.front().verdict = BridgeVerdict::kReference;
  bridges.decisions.front().order = 0;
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
      decision.consensus = CombineCrossPairRotations(pairs, options.consensus);
      decision.bridged_from_group = decision.consensus.b_from_a.transpose();
      decision.verdict = BridgeVerdict::kRefused;
      decision.reason = RefusalReason(decision.consensus, options);
      const bool acceptable = Acceptable(decision.consensus, options);
      if (!acceptable && !options.force) continue;
      const BridgeDecision* best = chosen < 0 ? nullptr : &bridges.decisions[chosen];
      const bool best_acceptable = best && Acceptable(best->consensus, options);
      if (!best || (acceptable && !best_acceptable) ||
          (acceptable == best_acceptable && decision.consensus.sigma_deg < best->consensus.sigma_deg)) {
        chosen = static_cast<int>(g);
      }
    }
    if (chosen < 0) break;
    BridgeDecision& decision = bridges.decisions[chosen];
    decision.order = order;
    if (Acceptable(decision.consensus, options)) {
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
  }
  return bridges;
}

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
