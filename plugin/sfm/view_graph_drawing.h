// A picture of a view graph: images on a circle in name order, coloured by the model that registers them
// (grey: registered by none), verified two-view pairs as grey lines, rotation priors as orange dashed lines.
#pragma once

#include <map>
#include <string>

#include <opencv2/core.hpp>

#include "plugin/sfm/view_graph.h"

namespace colmapx {

// `model_of_image`: the index of the model of each registered image (absent: unregistered).
cv::Mat DrawViewGraph(const ViewGraph& graph, const std::map<ImageId, int>& model_of_image, const std::string& title,
                      bool draw_priors);

}  // namespace colmapx
