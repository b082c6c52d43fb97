// A picture of each bridge's Manhattan-frame candidates and the vote on them: one dial per bridge, seen from
// above the bridged part's vertical. Spokes: the candidate rotations, as turns about the vertical from the
// chosen one (or the most probable), longer and darker with their posterior probability; dots on the rim:
// each image pair's estimate (dark: agrees with the bridge's rotation, grey: not); red tick: the pairs'
// consensus.
#pragma once

#include <opencv2/core.hpp>

#include "plugin/sfm/bridge_decisions.h"

namespace colmapx {

// Whether any bridge had candidates to draw.
bool HasBridgeCandidates(const BridgeDecisions& bridges);

cv::Mat DrawBridgeCandidates(const BridgeDecisions& bridges);

}  // namespace colmapx
