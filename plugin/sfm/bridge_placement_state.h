// What the placement strategies of model bridging share: the sparse models, the view graph and its averaged
// rotations, the bridge decisions (which groups are bridged, with which rotation), and every camera placed
// so far in the bridged frame (the reference model's).
#pragma once

#include <functional>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "plugin/sfm/model_bridging.h"

namespace colmapx {

struct PlacedPose {
  Eigen::Matrix3d cam_from_world;
  Eigen::Vector3d center;
};

// The image pair of a bridge edge: one image to place, one already placed.
struct BridgeEdge {
  int edge = -1;  // index into the view graph's edges; -1: none
  ImageId candidate_image = 0;
  ImageId placed_image = 0;
};

class BridgePlacementState {
 public:
  // `models` largest first; the result's graph and rotations are set. Decides the bridges.
  BridgePlacementState(std::vector<SparseModel> models, const BridgeDecisionOptions& options, BridgingResult* result);

  const std::vector<SparseModel>& models() const { return models_; }
  BridgingResult& result() { return *result_; }
  const std::unordered_map<ImageId, PlacedPose>& placed() const { return placed_; }
  const std::vector<PlacedModelFrame>& placed_frames() const { return placed_frames_; }
  const BridgeDecisions& bridges() const { return result_->bridges; }

  // Whether the decisions put the model in the bridged model (reference, bridged or forced).
  bool IsBridged(const SparseModel& model) const;
  bool IsPlaced(const SparseModel& model) const;
  bool IsPlaced(ImageId id) const { return placed_.count(id) > 0; }

  // The rotation taking the model's world to the bridged frame (its bridge decision's).
  Eigen::Matrix3d ModelToBridgedRotation(const SparseModel& model) const;
  // The image's cam_from_world in the bridged frame, for an image of a bridged group.
  Eigen::Matrix3d BridgedRotation(ImageId id) const;
  // The scale that gives the model the reference model's median scene depth (1 when either is unknown).
  double DepthRatioScale(const SparseModel& model) const;

  // Places every image of the model that no earlier model placed: x_bridged = scale * rotation * x + offset.
  void PlaceModel(const SparseModel& model, const PlacedModelFrame& frame, BridgePlacement placement);
  void PlaceImage(ImageId id, const PlacedPose& pose) { placed_[id] = pose; }

  // Among the inlier edges from a placed image to a candidate image (not rejected by a bridge's consensus),
  // the nearest in name order, then the most certain; edge -1 when none.
  BridgeEdge BestBridgeEdge(const std::function<bool(ImageId)>& is_candidate) const;

 private:
  std::vector<SparseModel> models_;
  BridgingResult* result_;
  std::unordered_map<ImageId, int> name_rank_;
  std::unordered_map<ImageId, int> group_of_image_;
  std::unordered_map<ImageId, PlacedPose> placed_;
  std::vector<PlacedModelFrame> placed_frames_;
  double reference_depth_ = 0.0;
};

// Median depth of the model's points in the first image that observes each: the scene's scale; NaN
// without points.
double MedianSceneDepth(const colmap::Reconstruction& reconstruction);

}  // namespace colmapx
