#include "plugin/sfm/bridge_placement_state.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "common/name_order.h"
#include "common/rotation_conventions.h"

namespace colmapx {

double MedianSceneDepth(const colmap::Reconstruction& reconstruction) {
  std::vector<double> depths;
  for (const auto& [point_id, point] : reconstruction.Points3D()) {
    const colmap::Image& image = reconstruction.Image(point.Track().Elements().front().image_id);
    const double depth = (image.RotationMatrix() * point.XYZ() + image.Tvec()).z();
    if (depth > 0) depths.push_back(depth);
  }
  if (depths.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
  return depths[depths.size() / 2];
}

BridgePlacementState::BridgePlacementState(std::vector<SparseModel> models, const BridgeDecisionOptions& options,
                                           BridgingResult* result)
    : models_(std::move(models)), result_(result), name_rank_(NameOrderRanks(result->graph.image_names)) {
  result_->bridges = DecideBridges(models_, result_->graph, result_->rotations, result_->image_frames, options);
  group_of_image_ = result_->bridges.GroupOfImage();
  if (!models_.empty()) reference_depth_ = MedianSceneDepth(models_.front().reconstruction);
}

bool BridgePlacementState::IsBridged(const SparseModel& model) const {
  const int group = group_of_image_.at(model.registered_image_ids.front());
  return IsInBridgedModel(bridges().decisions[group].verdict);
}

bool BridgePlacementState::IsPlaced(const SparseModel& model) const {
  return std::any_of(placed_frames_.begin(), placed_frames_.end(),
                     [&](const PlacedModelFrame& frame) { return frame.model == &model; });
}

Eigen::Matrix3d BridgePlacementState::ModelToBridgedRotation(const SparseModel& model) const {
  return bridges().decisions[group_of_image_.at(model.registered_image_ids.front())].bridged_from_group;
}

Eigen::Matrix3d BridgePlacementState::BridgedRotation(ImageId id) const {
  const int group = group_of_image_.at(id);
  return bridges().groups[group].cam_from_group.at(id) * bridges().decisions[group].bridged_from_group.transpose();
}

double BridgePlacementState::DepthRatioScale(const SparseModel& model) const {
  const double depth = MedianSceneDepth(model.reconstruction);
  return std::isfinite(depth) && std::isfinite(reference_depth_) ? reference_depth_ / depth : 1.0;
}

void BridgePlacementState::PlaceModel(const SparseModel& model, const PlacedModelFrame& frame,
                                      BridgePlacement placement) {
  for (const ImageId id : model.registered_image_ids) {
    if (placed_.count(id)) continue;  // an image in two models keeps its first placement
    const colmap::Image& image = model.reconstruction.Image(id);
    placed_[id] = {image.RotationMatrix() * frame.rotation.transpose(),
                   frame.scale * frame.rotation * image.ProjectionCenter() + frame.offset};
    placement.image_ids.push_back(id);
  }
  placement.subject = model.path;
  placement.scale = frame.scale;
  result_->placements.push_back(placement);
  placed_frames_.push_back({&model, frame.rotation, frame.scale, frame.offset});
}

BridgeEdge BridgePlacementState::BestBridgeEdge(const std::function<bool(ImageId)>& is_candidate) const {
  BridgeEdge best;
  std::pair<long, double> best_key;
  const auto& edges = result_->graph.edges;
  for (size_t e = 0; e < edges.size(); ++e) {
    if (!result_->rotations.edge_is_inlier[e] || bridges().edge_rejected[e]) continue;
    for (const bool forward : {true, false}) {
      const ImageId candidate = forward ? edges[e].image_id2 : edges[e].image_id1;
      const ImageId placed = forward ? edges[e].image_id1 : edges[e].image_id2;
      if (!placed_.count(placed) || placed_.count(candidate) || !is_candidate(candidate)) continue;
      const std::pair<long, double> key(std::labs(name_rank_.at(candidate) - name_rank_.at(placed)),
                                        edges[e].sigma_rad);
      if (best.edge < 0 || key < best_key) {
        best = {static_cast<int>(e), candidate, placed};
        best_key = key;
      }
    }
  }
  return best;
}

}  // namespace colmapx
