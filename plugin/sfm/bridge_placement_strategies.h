// The ways model bridging places cameras in the bridged frame, in the order BridgeModels tries them
// (model_bridging.h). Each records a BridgePlacement per model or image it places.
#pragma once

#include <string>

#include "plugin/sfm/bridge_placement_state.h"

namespace colmapx {

// No sparse model (pure rotation): every image of the bridged groups at one centre.
void PlaceRotationOnly(BridgePlacementState* state);

// Every bridged model in the frame of its images' position priors (at least
// `min_pose_priors_per_model` each). Places nothing and returns false when one model cannot be placed so.
bool PlaceByPosePriors(const std::string& database_path, int min_pose_priors_per_model, BridgePlacementState* state);

// The reference model as it is, then each other bridged model: by weak matches with
// the placed part when `use_weak_matches` finds a bridge, else across its bridge edge with the co-located
// approximation.
void PlaceRemainingModels(const std::string& database_path, const ModelBridgingOptions& options,
                          BridgePlacementState* state);

// Bridged images no model registered: each at its bridge neighbour's centre.
void PlaceUnregisteredImages(BridgePlacementState* state);

}  // namespace colmapx
