// Model bridging as a whole (the model_bridger command's job): the bridged cameras (model_bridging.h),
// COLMAP's triangulator over them, and a bundle adjustment, with the rotation priors that survived
// averaging, of the images that bridging joined by points. A placed model that shares no point with the
// rest keeps the mapper's adjustment: across its bridge the priors are what holds its rotation, and the
// rotation averaging has already placed it by them.
#pragma once

#include <string>

#include "controllers/incremental_mapper.h"
#include "optim/bundle_adjustment.h"
#include "plugin/sfm/model_bridging.h"

namespace colmapx {

// Written beside bridges.json when network priors were left out because no matching has checked the
// overlap they claim: their image pairs, a match list for `matches_importer --match_type pairs`.
inline constexpr char kPairsToMatchFile[] = "pairs_to_match.txt";

// Writes the bridged model and bridges.json into `output_path` (staged beside it, then renamed over it).
// Refuses an output that is or holds an input, and an existing folder holding anything but an earlier
// bridged model. Throws naming the problem; the output is then untouched.
BridgingResult BridgeModelsIntoFolder(const std::string& database_path, const std::string& image_path,
                                      const std::string& models_path, const std::string& output_path,
                                      const ModelBridgingOptions& options,
                                      const colmap::IncrementalMapperOptions& mapper_options,
                                      const colmap::BundleAdjustmentOptions& bundle_adjustment_options);

}  // namespace colmapx
