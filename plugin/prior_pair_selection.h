// Which image pairs need a rotation prior: pairs between the components that stock mapping left apart
// (models sharing no images) and pairs linking images that no model registered. Candidates are pairs close
// in name order (sequential captures) and pairs with verified inlier matches too few for the mapper; each
// is scored by both, and the best are kept per pair of components and per unregistered image, under a global cap.
#pragma once

#include <string>
#include <vector>

#include "plugin/sparse_models.h"

namespace colmapx {

struct PriorPairSelectionOptions {
  int name_order_window = 10;             // candidates at most this many positions apart in name order
  int max_pairs_per_component_pair = 10;  // kept between two model components
  int max_pairs_per_unregistered_image = 3;
  int max_pairs = 1000;  // overall cap
};

struct PriorPairCandidate {
  ImageId image_id1 = 0;
  ImageId image_id2 = 0;
  int name_distance = 0;  // positions apart in name order
  int num_inliers = 0;    // verified inlier matches in the database (two_view_geometries)
  double score = 0.0;     // log(1 + inliers) + 2 / (1 + name distance)
};

// Best first. Throws std::runtime_error naming the file for a missing database.
std::vector<PriorPairCandidate> SelectPriorPairs(const std::string& database_path,
                                                 const std::vector<SparseModel>& models,
                                                 const PriorPairSelectionOptions& options);

}  // namespace colmapx
