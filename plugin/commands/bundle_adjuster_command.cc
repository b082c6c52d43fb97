#include <iostream>

#include "plugin/commands/command_registry.h"
#include "plugin/commands/command_support.h"
#include "plugin/sfm/prior_bundle_adjustment.h"

namespace colmapx {

// Stock COLMAP's `bundle_adjuster` (same options and output), plus the database's rotation priors.
int RunBundleAdjuster(int argc, char** argv) {
  std::string input_path, output_path, database_path;
  bool use_rotation_priors = false;
  colmap::OptionManager options;
  options.AddRequiredOption("input_path", &input_path);
  options.AddRequiredOption("output_path", &output_path);
  options.AddDefaultOption("database_path", &database_path, "rotation priors (BundleAdjustment.use_rotation_priors)");
  options.AddBundleAdjustmentOptions();
  options.AddDefaultOption("BundleAdjustment.use_rotation_priors", &use_rotation_priors);
  options.Parse(argc, argv);
  return RunCommandBody("bundle_adjuster", [&] {
    if (use_rotation_priors && database_path.empty()) {
      throw std::invalid_argument("BundleAdjustment.use_rotation_priors needs an existing `database_path`");
    }
    const size_t num_priors =
        BundleAdjustWithDatabasePriors(input_path, output_path, use_rotation_priors ? database_path : "", options);
    if (use_rotation_priors) std::cout << "Rotation priors in the problem: " << num_priors << std::endl;
  });
}

}  // namespace colmapx
