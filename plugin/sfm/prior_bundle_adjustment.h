// The `bundle_adjuster` command's work: COLMAP's global bundle adjustment of a model, with the database's
// rotation priors between the model's images as extra residuals (colmap_patches/0003).
#pragma once

#include <string>

#include "util/option_manager.h"

namespace colmapx {

// Adjusts the model in `input_path` as stock `bundle_adjuster` does (options' BundleAdjustment.*) and writes
// it into the existing folder `output_path`. With a `database_path`, the model must belong to it, and every
// prior of the database is checked (priors/prior_validation.h; no sigma: kDefaultPriorSigmaDeg) before the
// priors between registered images join the problem. Returns the number of priors in the problem. Throws
// std::runtime_error or std::invalid_argument naming the file or option before any work.
size_t BundleAdjustWithDatabasePriors(const std::string& input_path, const std::string& output_path,
                                      const std::string& database_path, const colmap::OptionManager& options);

}  // namespace colmapx
