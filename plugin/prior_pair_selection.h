// Which image pairs need a rotation prior: pairs between the components that stock mapping left apart
// (models sharing no images, or groups of images linked only by verified pairs, as in a pure-rotation
// capture) and pairs linking images that nothing links. Candidates are pairs close
// in name order (sequential captures) and pairs with verified inlier matches too few for the mapper; each
// is scored by both, and the best are kept per pair of components and per unregistered image, under a global cap.
#pragma once

#include <string>
#include <vector>

#include "plugin/sparse_models.h"
#include "util/option_manager.h"

namespace colmapx {

struct PriorPairSelectionOptions {
  int min_num_inliers = 15;               // verified pairs with this many inliers already link two images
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

// The --PriorPairs.* options of every command that selects pairs.
void AddPriorPairSelectionOptions(colmap::OptionManager* options, PriorPairSelectionOptions* selection);

// Best first. Throws std::runtime_error naming the file for a missing database.
std::vector<PriorPairCandidate> SelectPriorPairs(const std::string& database_path,
                                                 const std::vector<SparseModel>& models,
                                                 const PriorPairSelectionOptions& options);

}  // namespace colmapx
