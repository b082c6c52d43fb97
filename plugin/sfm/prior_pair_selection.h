// Which image pairs need a rotation prior: pairs between the components that stock mapping left apart
// (models sharing no images, or groups of images linked only by verified pairs, as in a pure-rotation
// capture) and pairs linking images that nothing links. Candidates are pairs close
// in name order (sequential captures) and pairs with verified inlier matches too few for the mapper; each
// is scored by both, and the best are kept per pair of components and per unregistered image, under a global cap.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "common/defaults.h"
#include "plugin/sfm/sparse_models.h"

namespace colmapx {

struct PriorPairSelectionOptions {
  // Verified pairs with this many inlier matches already link two images.
  int min_num_inliers = kMinNumVerifiedInliers;
  int name_order_window = 10;             // candidates at most this many positions apart in name order
  int max_pairs_per_component_pair = 10;  // kept between two model components
  int max_pairs_per_unregistered_image = 3;
  int max_pairs = 1000;  // overall cap

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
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

// The selection as a pair list (NAME1 NAME2 per line, the format of matches_importer), with a header.
std::string PriorPairListText(const std::map<ImageId, std::string>& names,
                              const std::vector<PriorPairCandidate>& pairs);

// Selects the pairs of the database and the models under `models_path` (may be empty) and writes the
// pair list to `output_path`; returns the selection.
std::vector<PriorPairCandidate> WritePriorPairList(const std::string& database_path, const std::string& models_path,
                                                   const std::string& output_path,
                                                   const PriorPairSelectionOptions& options);

}  // namespace colmapx
