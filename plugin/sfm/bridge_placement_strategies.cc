#include "plugin/sfm/bridge_placement_strategies.h"

#include <algorithm>
#include <unordered_map>

#include "base/database.h"
#include "plugin/sfm/colmap_database.h"

namespace colmapx {
namespace {

constexpr double kCoLocatedConfidence = 0.3;     // assumption: the bridge cameras share a centre
constexpr double kUnregisteredConfidence = 0.2;  // assumption, for a single image

using PositionPriors = std::vector<std::pair<ImageId, Eigen::Vector3d>>;

// Least squares for s, b in P = s R C + b (R: the model's averaged rotation, C: its camera centres, P: their
// position priors); false when the priors fix no scale (co-located or reversed).
bool FitPosePriorFrame(const SparseModel& model, const PositionPriors& priors, const Eigen::Matrix3d& rotation,
                       PlacedModelFrame* frame) {
  Eigen::Vector3d mean_x = Eigen::Vector3d::Zero(), mean_p = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> xs;
  for (const auto& [id, p] : priors) {
    xs.push_back(rotation * model.reconstruction.Image(id).ProjectionCenter());
    mean_x += xs.back();
    mean_p += p;
  }
  mean_x /= xs.size();
  mean_p /= xs.size();
  double numerator = 0.0, denominator = 0.0;
  for (size_t k = 0; k < xs.size(); ++k) {
    numerator += (xs[k] - mean_x).dot(priors[k].second - mean_p);
    denominator += (xs[k] - mean_x).squaredNorm();
  }
  if (denominator <= 0.0 || numerator <= 0.0) return false;
  const double scale = numerator / denominator;
  *frame = {&model, rotation, scale, mean_p - scale * mean_x};
  return true;
}

// The unplaced model with the best weak-match bridge to the placed models, placed; false when none has one.
bool PlaceByWeakMatches(const colmap::Database& database, const MatchCounts& match_counts,
                        const std::vector<const SparseModel*>& unplaced, const WeakMatchOptions& options,
                        BridgePlacementState* state) {
  WeakMatchBridge best;
  for (const SparseModel* model : unplaced) {
    WeakMatchBridge bridge =
        FindWeakMatchBridge(database, match_counts, *model, state->ModelToBridgedRotation(*model),
                            state->DepthRatioScale(*model), state->placed_frames(), options);
    if (bridge.found && (!best.found || bridge.num_inliers > best.num_inliers)) best = bridge;
  }
  if (!best.found) return false;
  BridgePlacement placement;
  placement.method = PlacementMethod::kWeakMatches;
  placement.confidence = best.confidence;
  placement.weak_match = best;
  state->PlaceModel(*best.frame.model, best.frame, placement);
  return true;
}

// The unplaced model nearest to the placed part across a bridge edge, with the edge's two cameras at one
// centre; false when no edge reaches an unplaced model.
bool PlaceByCoLocatedBridge(const std::unordered_map<ImageId, const SparseModel*>& unplaced_model_of,
                            BridgePlacementState* state) {
  const BridgeEdge bridge = state->BestBridgeEdge([&](ImageId id) { return unplaced_model_of.count(id) > 0; });
  if (bridge.edge < 0) return false;
  const SparseModel& model = *unplaced_model_of.at(bridge.candidate_image);
  PlacedModelFrame frame{&model, state->ModelToBridgedRotation(model), state->DepthRatioScale(model), {}};
  frame.offset = state->placed().at(bridge.placed_image).center -
                 frame.scale * frame.rotation * model.reconstruction.Image(bridge.candidate_image).ProjectionCenter();
  BridgePlacement placement;
  placement.method = PlacementMethod::kCoLocatedBridge;
  placement.confidence = kCoLocatedConfidence;
  placement.bridge_edge = bridge.edge;
  state->PlaceModel(model, frame, placement);
  return true;
}

}  // namespace

void PlaceRotationOnly(BridgePlacementState* state) {
  const BridgeDecisions& bridges = state->bridges();
  for (size_t g = 0; g < bridges.groups.size(); ++g) {
    if (!IsInBridgedModel(bridges.decisions[g].verdict)) continue;
    BridgePlacement placement;
    placement.subject = bridges.groups[g].subject + " (no sparse model: pure rotation about one centre)";
    placement.method = PlacementMethod::kRotationOnly;
    placement.confidence = kCoLocatedConfidence;
    for (const ImageId id : bridges.groups[g].image_ids) {
      state->PlaceImage(id, {state->BridgedRotation(id), Eigen::Vector3d::Zero()});
      placement.image_ids.push_back(id);
    }
    state->result().placements.push_back(placement);
  }
}

bool PlaceByPosePriors(const std::string& database_path, int min_pose_priors_per_model, BridgePlacementState* state) {
  const colmap::Database database = OpenDatabaseForReading(database_path);
  std::vector<PlacedModelFrame> frames;
  for (const SparseModel& model : state->models()) {
    if (!state->IsBridged(model)) continue;
    PositionPriors priors;
    for (const ImageId id : model.registered_image_ids) {
      const Eigen::Vector3d prior = database.ReadImage(id).TvecPrior();
      if (prior.allFinite()) priors.emplace_back(id, prior);
    }
    if (static_cast<int>(priors.size()) < min_pose_priors_per_model) return false;
    PlacedModelFrame frame;
    if (!FitPosePriorFrame(model, priors, state->ModelToBridgedRotation(model), &frame)) return false;
    frames.push_back(frame);
  }
  for (const PlacedModelFrame& frame : frames) {  // all or none
    BridgePlacement placement;
    placement.method = PlacementMethod::kPosePriors;
    state->PlaceModel(*frame.model, frame, placement);
  }
  return true;
}

void PlaceRemainingModels(const std::string& database_path, const ModelBridgingOptions& options,
                          BridgePlacementState* state) {
  const SparseModel& reference = state->models().front();
  state->PlaceModel(reference, {&reference, Eigen::Matrix3d::Identity(), 1.0, Eigen::Vector3d::Zero()},
                    BridgePlacement());
  const colmap::Database database = OpenDatabaseForReading(database_path);
  const MatchCounts match_counts = options.use_weak_matches ? ReadMatchCounts(database_path) : MatchCounts();
  while (true) {
    std::unordered_map<ImageId, const SparseModel*> unplaced_model_of;
    std::vector<const SparseModel*> unplaced;
    for (const SparseModel& model : state->models()) {
      if (!state->IsBridged(model) || state->IsPlaced(model)) continue;
      for (const ImageId id : model.registered_image_ids) unplaced_model_of.emplace(id, &model);
      unplaced.push_back(&model);
    }
    std::sort(unplaced.begin(), unplaced.end(),
              [](const SparseModel* a, const SparseModel* b) { return a->path < b->path; });
    if (options.use_weak_matches && PlaceByWeakMatches(database, match_counts, unplaced, options.weak_matches, state)) {
      continue;
    }
    if (!PlaceByCoLocatedBridge(unplaced_model_of, state)) break;
  }
}

void PlaceUnregisteredImages(BridgePlacementState* state) {
  BridgingResult& result = state->result();
  std::unordered_map<ImageId, bool> bridged_without_model;
  const BridgeDecisions& bridges = state->bridges();
  for (size_t g = 0; g < bridges.groups.size(); ++g) {
    if (bridges.groups[g].model != nullptr || !IsInBridgedModel(bridges.decisions[g].verdict)) continue;
    for (const ImageId id : bridges.groups[g].image_ids) bridged_without_model[id] = true;
  }
  while (true) {
    const BridgeEdge bridge =
        state->BestBridgeEdge([&](ImageId id) { return bridged_without_model.count(id) && !state->IsPlaced(id); });
    if (bridge.edge < 0) break;
    state->PlaceImage(bridge.candidate_image,
                      {state->BridgedRotation(bridge.candidate_image), state->placed().at(bridge.placed_image).center});
    BridgePlacement placement;
    placement.subject = result.graph.image_names.at(bridge.candidate_image);
    placement.image_ids = {bridge.candidate_image};
    placement.method = PlacementMethod::kCoLocatedBridge;
    placement.confidence = kUnregisteredConfidence;
    placement.bridge_edge = bridge.edge;
    result.placements.push_back(placement);
  }
}

}  // namespace colmapx
