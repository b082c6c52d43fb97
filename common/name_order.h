// Position of each image in the sorted order of image names: sequential captures are numbered, so images
// close in name order were taken close in time.
#pragma once

#include <map>
#include <string>
#include <unordered_map>

#include "common/image_id.h"

namespace colmapx {

// 0 for the smallest name; equal names share a rank.
std::unordered_map<ImageId, int> NameOrderRanks(const std::map<ImageId, std::string>& image_names);

}  // namespace colmapx
