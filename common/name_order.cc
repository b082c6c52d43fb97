#include "common/name_order.h"

#include <algorithm>
#include <vector>

namespace colmapx {

std::unordered_map<ImageId, int> NameOrderRanks(const std::map<ImageId, std::string>& image_names) {
  std::vector<std::string> sorted;
  for (const auto& [id, name] : image_names) sorted.push_back(name);
  std::sort(sorted.begin(), sorted.end());
  std::unordered_map<ImageId, int> rank;
  for (const auto& [id, name] : image_names) {
    rank[id] = static_cast<int>(std::lower_bound(sorted.begin(), sorted.end(), name) - sorted.begin());
  }
  return rank;
}

}  // namespace colmapx
