#include "plugin/sfm/prior_pair_selection.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include <sstream>

#include "base/database.h"
#include "common/atomic_file.h"
#include "common/file_checks.h"
#include "common/name_order.h"
#include "common/option_checks.h"
#include "plugin/sfm/verified_pairs.h"

namespace colmapx {

namespace {

using ImagePair = std::pair<ImageId, ImageId>;

// Verified inlier matches of every pair, however few (a score, not a link): raw matches are no
// signal, since the ratio test leaves a few random ones between most pairs of images that share nothing.
std::map<ImagePair, int> VerifiedInlierCounts(const std::vector<TwoViewPair>& pairs) {
  std::map<ImagePair, int> inliers;
  for (const TwoViewPair& pair : pairs) {
    if (IsVerifiedConfiguration(pair.config)) inliers[{pair.image_id1, pair.image_id2}] = pair.num_inliers;
  }
  return inliers;
}

// Components: models joined when they share images, and images joined by verified pairs (verified_pairs.h) (a
// pure-rotation capture has no model but its groups are connected that way). An image linked to nothing is on its own:
// "unregistered".
class LinkedComponents {
 public:
  LinkedComponents(const std::map<ImageId, std::string>& names, const std::vector<SparseModel>& models,
                   const std::vector<TwoViewPair>& two_view_pairs, int min_num_inliers) {
    std::vector<ImageId> all_images;
    std::vector<ImagePair> links;
    for (const auto& [id, name] : names) all_images.push_back(id);
    for (const SparseModel& model : models) {
      for (const ImageId id : model.registered_image_ids) links.emplace_back(model.registered_image_ids.front(), id);
    }
    for (const TwoViewPair& pair : two_view_pairs) {
      if (IsVerifiedPair(pair, min_num_inliers)) links.emplace_back(pair.image_id1, pair.image_id2);
    }
    components_ = FindConnectedComponents(all_images, links);
  }

  // The component of an image, -1 for an image linked to nothing.
  int Of(ImageId id) const {
    const int c = components_.component_of.at(id);
    return components_.components[c].size() > 1 ? c : -1;
  }

 private:
  ConnectedComponents components_;
};

// Pairs close in name order and pairs with verified inliers, unless one component already links them.
std::vector<PriorPairCandidate> CollectCandidates(const std::map<ImageId, std::string>& names,
                                                  const std::map<ImagePair, int>& inliers,
                                                  const LinkedComponents& components, int name_order_window) {
  const std::unordered_map<ImageId, int> rank = NameOrderRanks(names);
  std::vector<ImageId> by_name;
  for (const auto& [id, name] : names) by_name.push_back(id);
  std::sort(by_name.begin(), by_name.end(), [&](ImageId a, ImageId b) { return rank.at(a) < rank.at(b); });

  std::map<ImagePair, PriorPairCandidate> candidates;
  const auto consider = [&](ImageId a, ImageId b) {
    if (a == b) return;
    const int ca = components.Of(a), cb = components.Of(b);
    if (ca >= 0 && ca == cb) return;  // already linked (one model, or verified pairs)
    if (a > b) std::swap(a, b);
    PriorPairCandidate candidate;
    candidate.image_id1 = a;
    candidate.image_id2 = b;
    candidate.name_distance = std::abs(rank.at(a) - rank.at(b));
    const auto it = inliers.find({a, b});
    candidate.num_inliers = it == inliers.end() ? 0 : it->second;
    candidate.score = std::log1p(candidate.num_inliers) + 2.0 / (1.0 + candidate.name_distance);
    candidates[{a, b}] = candidate;
  };
  for (size_t k = 0; k < by_name.size(); ++k) {
    for (size_t d = 1; d <= static_cast<size_t>(name_order_window) && k + d < by_name.size(); ++d) {
      consider(by_name[k], by_name[k + d]);
    }
  }
  for (const auto& [pair, count] : inliers) consider(pair.first, pair.second);

  std::vector<PriorPairCandidate> ranked;
  for (const auto& [pair, candidate] : candidates) ranked.push_back(candidate);
  std::sort(ranked.begin(), ranked.end(), [](const PriorPairCandidate& a, const PriorPairCandidate& b) {
    if (a.score != b.score) return a.score > b.score;
    return std::make_pair(a.image_id1, a.image_id2) < std::make_pair(b.image_id1, b.image_id2);
  });
  return ranked;
}

// The best candidates per pair of components and per unregistered image, under the global cap.
std::vector<PriorPairCandidate> KeepBestCandidates(const std::vector<PriorPairCandidate>& ranked,
                                                   const LinkedComponents& components,
                                                   const PriorPairSelectionOptions& options) {
  std::map<std::pair<int, int>, int> per_component_pair;
  std::unordered_map<ImageId, int> per_unregistered;
  std::vector<PriorPairCandidate> selected;
  for (const PriorPairCandidate& candidate : ranked) {
    if (static_cast<int>(selected.size()) >= options.max_pairs) break;
    const int ca = components.Of(candidate.image_id1), cb = components.Of(candidate.image_id2);
    bool keep;
    if (ca >= 0 && cb >= 0) {
      keep = per_component_pair[{std::min(ca, cb), std::max(ca, cb)}]++ < options.max_pairs_per_component_pair;
    } else {
      keep = false;
      for (const ImageId id : {candidate.image_id1, candidate.image_id2}) {
        if (components.Of(id) < 0 && per_unregistered[id] < options.max_pairs_per_unregistered_image) keep = true;
      }
      if (keep) {
        for (const ImageId id : {candidate.image_id1, candidate.image_id2}) {
          if (components.Of(id) < 0) ++per_unregistered[id];
        }
      }
    }
    if (keep) selected.push_back(candidate);
  }
  return selected;
}

}  // namespace

void PriorPairSelectionOptions::Check() const {
  CheckOptionNonNegative("PriorPairs.min_num_inliers", min_num_inliers);
  CheckOptionNonNegative("PriorPairs.name_order_window", name_order_window);
  CheckOptionNonNegative("PriorPairs.max_pairs_per_component_pair", max_pairs_per_component_pair);
  CheckOptionNonNegative("PriorPairs.max_pairs_per_unregistered_image", max_pairs_per_unregistered_image);
  CheckOptionNonNegative("PriorPairs.max_pairs", max_pairs);
}

std::vector<PriorPairCandidate> SelectPriorPairs(const std::string& database_path,
                                                 const std::vector<SparseModel>& models,
                                                 const PriorPairSelectionOptions& options) {
  const std::map<ImageId, std::string> names = ReadDatabaseImageNames(database_path);
  const std::vector<TwoViewPair> two_view_pairs = ReadTwoViewPairs(database_path);
  const std::map<ImagePair, int> inliers = VerifiedInlierCounts(two_view_pairs);
  const LinkedComponents components(names, models, two_view_pairs, options.min_num_inliers);
  return KeepBestCandidates(CollectCandidates(names, inliers, components, options.name_order_window), components,
                            options);
}

std::string PriorPairListText(const std::map<ImageId, std::string>& names,
                              const std::vector<PriorPairCandidate>& pairs) {
  std::ostringstream out;
  out << "# Image pairs that need a rotation prior, best first (score = log(1 + inliers) + 2 / (1 + name "
         "distance))\n# NAME1 NAME2\n";
  for (const PriorPairCandidate& pair : pairs)
    out << names.at(pair.image_id1) << " " << names.at(pair.image_id2) << "\n";
  return out.str();
}

std::vector<PriorPairCandidate> WritePriorPairList(const std::string& database_path, const std::string& models_path,
                                                   const std::string& output_path,
                                                   const PriorPairSelectionOptions& options) {
  RequireOutputApartFromInputs(output_path, {database_path, models_path});
  const std::map<ImageId, std::string> names = ReadDatabaseImageNames(database_path);
  const std::vector<PriorPairCandidate> pairs =
      SelectPriorPairs(database_path, ReadModelsOfDatabase(models_path, names, database_path), options);
  WriteFileAtomically(output_path, PriorPairListText(names, pairs));
  return pairs;
}

}  // namespace colmapx
