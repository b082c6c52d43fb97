#include <algorithm>
#include <numeric>
#include <queue>

#include "priors/rotation_averaging.h"

namespace colmapx {

std::unordered_map<ImageId, Eigen::Matrix3d> InitializeRotationsFromSpanningTree(
    const std::vector<RelativeRotationEdge>& edges, const ConnectedComponents& components,
    const std::unordered_map<ImageId, Eigen::Matrix3d>& initial_cam_from_world, std::vector<ImageId>* gauge_image_ids) {
  // Kruskal on the most certain edges first: a maximum spanning tree for the weight 1 / sigma^2.
  std::vector<size_t> order(edges.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    if (edges[a].sigma_rad != edges[b].sigma_rad) return edges[a].sigma_rad < edges[b].sigma_rad;
    if (edges[a].num_inliers != edges[b].num_inliers) return edges[a].num_inliers > edges[b].num_inliers;
    return a < b;
  });
  std::unordered_map<ImageId, ImageId> parent;
  const auto find = [&](ImageId id) {
    while (parent.at(id) != id) id = parent[id] = parent[parent[id]];
    return id;
  };
  std::unordered_map<ImageId, std::vector<size_t>> tree;
  std::unordered_map<ImageId, int> degree;
  for (const auto& [id, component] : components.component_of) parent[id] = id;
  for (const size_t e : order) {
    const ImageId a = edges[e].image_id1, b = edges[e].image_id2;
    ++degree[a];
    ++degree[b];
    const ImageId root_a = find(a), root_b = find(b);
    if (root_a == root_b) continue;
    parent[root_a] = root_b;
    tree[a].push_back(e);
    tree[b].push_back(e);
  }

  std::unordered_map<ImageId, Eigen::Matrix3d> rotations;
  gauge_image_ids->clear();
  for (const std::vector<ImageId>& members : components.components) {
    // The gauge: the first image with a given rotation, else the image with the most edges.
    ImageId root = members.front();
    const auto given =
        std::find_if(members.begin(), members.end(), [&](ImageId id) { return initial_cam_from_world.count(id) > 0; });
    if (given != members.end()) {
      root = *given;
    } else {
      for (const ImageId id : members) {
        if (degree[id] > degree[root]) root = id;
      }
    }
    gauge_image_ids->push_back(root);
    rotations[root] = given != members.end() ? initial_cam_from_world.at(root) : Eigen::Matrix3d::Identity();
    std::queue<ImageId> queue;
    queue.push(root);
    while (!queue.empty()) {
      const ImageId current = queue.front();
      queue.pop();
      for (const size_t e : tree[current]) {
        const RelativeRotationEdge& edge = edges[e];
        const bool forward = edge.image_id1 == current;
        const ImageId next = forward ? edge.image_id2 : edge.image_id1;
        if (rotations.count(next)) continue;
        // R2 = R_21 R1, R1 = R_21^T R2.
        rotations[next] = (forward ? edge.cam2_from_cam1 : edge.cam2_from_cam1.transpose()) * rotations[current];
        queue.push(next);
      }
    }
  }
  return rotations;
}

}  // namespace colmapx
