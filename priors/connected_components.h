// Connected components of an undirected graph over image ids (union-find).
#pragma once

#include <unordered_map>
#include <utility>
#include <vector>

#include "common/image_id.h"

namespace colmapx {

struct ConnectedComponents {
  // Largest first (ties: smallest first id); ids sorted inside each component.
  std::vector<std::vector<ImageId>> components;
  // Index into `components` for every node.
  std::unordered_map<ImageId, int> component_of;
};

// Edges naming nodes outside `nodes` are an error (std::invalid_argument).
ConnectedComponents FindConnectedComponents(const std::vector<ImageId>& nodes,
                                            const std::vector<std::pair<ImageId, ImageId>>& edges);

}  // namespace colmapx
