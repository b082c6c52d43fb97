#include "plugin/prior_pair_selection.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "base/database.h"

namespace colmapx {

std::vector<PriorPairCandidate> SelectPriorPairs(const std::string& database_path,
                                                 const std::vector<SparseModel>& models,
                                                 const PriorPairSelectionOptions& options) {
  const std::map<ImageId, std::string> names = ReadDatabaseImageNames(database_path);

  std::vector<ImageId> by_name;
  for (const auto& [id, name] : names) by_name.push_back(id);
  std::sort(by_name.begin(), by_name.end(), [&](ImageId a, ImageId b) { return names.at(a) < names.at(b); });
  std::unordered_map<ImageId, int> rank;
  for (size_t k = 0; k < by_name.size(); ++k) rank[by_name[k]] = static_cast<int>(k);

  // Verified inlier matches, however few: raw matches are no signal, since the ratio test leaves a few
  // random ones between most pairs of images that share nothing.
  std::map<std::pair<ImageId, ImageId>, int> matches;
  std::vector<std::pair<colmap::image_t, colmap::image_t>> verified_pairs;
  std::vector<int> num_inliers;
  colmap::Database(database_path).ReadTwoViewGeometryNumInliers(&verified_pairs, &num_inliers);
  for (size_t k = 0; k < verified_pairs.size(); ++k) {
    const auto [a, b] = verified_pairs[k];
    matches[{std::min(a, b), std::max(a, b)}] = num_inliers[k];
  }

  // Components: models joined when they share images, and images joined by verified pairs the mapper would
  // use (a pure-rotation capture has no model but its groups are connected that way). An image linked to
  // nothing is on its own (-1): "unregistered".
  std::vector<ImageId> all_images;
  std::vector<std::pair<ImageId, ImageId>> links;
  for (const auto& [id, name] : names) all_images.push_back(id);
  for (const SparseModel& model : models) {
    for (const ImageId id : model.registered_image_ids) links.emplace_back(model.registered_image_ids.front(), id);
  }
  for (const auto& [pair, count] : matches) {
    if (count >= options.min_num_inliers) links.push_back(pair);
  }
  const ConnectedComponents components = FindConnectedComponents(all_images, links);
  const auto component = [&](ImageId id) {
    const int c = components.component_of.at(id);
    return components.components[c].size() > 1 ? c : -1;
  };

  std::map<std::pair<ImageId, ImageId>, PriorPairCandidate> candidates;
  const auto consider = [&](ImageId a, ImageId b) {
    if (a == b) return;
    const int ca = component(a), cb = component(b);
    if (ca >= 0 && ca == cb) return;  // already linked (one model, or verified pairs)
    if (a > b) std::swap(a, b);
    PriorPairCandidate candidate;
    candidate.image_id1 = a;
    candidate.image_id2 = b;
    candidate.name_distance = std::abs(rank.at(a) - rank.at(b));
    const auto it = matches.find({a, b});
    candidate.num_inliers = it == matches.end() ? 0 : it->second;
    candidate.score = std::log1p(candidate.num_inliers) + 2.0 / (1.0 + candidate.name_distance);
    candidates[{a, b}] = candidate;
  };
  for (size_t k = 0; k < by_name.size(); ++k) {
    for (size_t d = 1; d <= static_cast<size_t>(options.name_order_window) && k + d < by_name.size(); ++d) {
      consider(by_name[k], by_name[k + d]);
    }
  }
  for (const auto& [pair, count] : matches) consider(pair.first, pair.second);

  std::vector<PriorPairCandidate> ranked;
  for (const auto& [pair, candidate] : candidates) ranked.push_back(candidate);
  std::sort(ranked.begin(), ranked.end(), [](const PriorPairCandidate& a, const PriorPairCandidate& b) {
    if (a.score != b.score) return a.score > b.score;
    return std::make_pair(a.image_id1, a.image_id2) < std::make_pair(b.image_id1, b.image_id2);
  });
  std::map<std::pair<int, int>, int> per_component_pair;
  std::unordered_map<ImageId, int> per_unregistered;
  std::vector<PriorPairCandidate> selected;
  for (const PriorPairCandidate& candidate : ranked) {
    if (static_cast<int>(selected.size()) >= options.max_pairs) break;
    const int ca = component(candidate.image_id1), cb = component(candidate.image_id2);
    bool keep;
    if (ca >= 0 && cb >= 0) {
      keep = per_component_pair[{std::min(ca, cb), std::max(ca, cb)}]++ < options.max_pairs_per_component_pair;
    } else {
      keep = false;
      for (const ImageId id : {candidate.image_id1, candidate.image_id2}) {
        if (component(id) < 0 && per_unregistered[id] < options.max_pairs_per_unregistered_image) keep = true;
      }
      if (keep) {
        for (const ImageId id : {candidate.image_id1, candidate.image_id2}) {
          if (component(id) < 0) ++per_unregistered[id];
        }
      }
    }
    if (keep) selected.push_back(candidate);
  }
  return selected;
}

void AddPriorPairSelectionOptions(colmap::OptionManager* options, PriorPairSelectionOptions* selection) {
  options->AddDefaultOption("PriorPairs.min_num_inliers", &selection->min_num_inliers);
  options->AddDefaultOption("PriorPairs.name_order_window", &selection->name_order_window);
  options->AddDefaultOption("PriorPairs.max_pairs_per_component_pair", &selection->max_pairs_per_component_pair);
  options->AddDefaultOption("PriorPairs.max_pairs_per_unregistered_image", &selection->max_pairs_per_unregistered_image);
  options->AddDefaultOption("PriorPairs.max_pairs", &selection->max_pairs);
}

}  // namespace colmapx
