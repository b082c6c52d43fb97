#include "priors/connected_components.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

namespace colmapx {

ConnectedComponents FindConnectedComponents(const std::vector<ImageId>& nodes,
                                            const std::vector<std::pair<ImageId, ImageId>>& edges) {
  std::unordered_map<ImageId, size_t> index_of;
  for (const ImageId node : nodes) index_of.emplace(node, index_of.size());
  std::vector<size_t> parent(index_of.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const auto index = [&](ImageId id) {
    const auto it = index_of.find(id);
    if (it == index_of.end()) throw std::invalid_argument("edge names unknown image id " + std::to_string(id));
    return it->second;
  };
  for (const auto& [a, b] : edges) parent[find(index(a))] = find(index(b));

  std::unordered_map<size_t, std::vector<ImageId>> by_root;
  for (const auto& [id, i] : index_of) by_root[find(i)].push_back(id);
  ConnectedComponents result;
  for (auto& [root, members] : by_root) {
    std::sort(members.begin(), members.end());
    result.components.push_back(std::move(members));
  }
  std::sort(result.components.begin(), result.components.end(), [](const auto& a, const auto& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
  });
  for (size_t c = 0; c < result.components.size(); ++c) {
    for (const ImageId id : result.components[c]) result.component_of[id] = static_cast<int>(c);
  }
  return result;
}

}  // namespace colmapx
