#include <iostream>

#include "plugin/commands/network_command_registry.h"
#include "plugin/commands/command_support.h"
#include "plugin/commands/network_option_registration.h"

namespace colmapx {

int RunRotationPriorEstimator(int argc, char** argv) {
  std::string database_path, image_path, pairs_path, input_path;
  RotationPriorEstimationOptions estimation;
  PriorPairSelectionOptions selection;
  colmap::OptionManager options;
  options.AddRequiredOption("database_path", &database_path);
  options.AddRequiredOption("image_path", &image_path);
  options.AddDefaultOption("pairs_path", &pairs_path, "NAME1 NAME2 per line; default: select pairs from the models");
  options.AddDefaultOption("input_path", &input_path, "sparse models, for the pair selection");
  AddRotationPriorEstimationOptions(options, &estimation);
  AddPriorShardingOptions(options, &estimation);
  AddPriorPairSelectionOptions(options, &selection);
  options.Parse(argc, argv);
  return RunCommandBody("rotation_prior_estimator", [&] {
    estimation.Check();
    selection.Check();
    const RotationPriorEstimationSummary summary =
        EstimateRotationPriors(database_path, image_path, input_path, pairs_path, selection, estimation);
    if (summary.num_duplicate_pairs > 0) {
      std::cout << "Pairs given more than once (either order), estimated once: " << summary.num_duplicate_pairs
                << std::endl;
    }
    if (summary.num_kept_trusted_priors > 0) {
      std::cout << "Pairs whose stored prior from another source was kept (--PriorEstimation.overwrite 1 replaces "
                   "them): "
                << summary.num_kept_trusted_priors << std::endl;
    }
    if (!summary.shard_folder.empty()) {
      std::cout << "Wrote " << summary.num_priors << " rotation priors of shard " << estimation.shard_index << " of "
                << estimation.num_shards << " (" << summary.num_pairs_of_run << " pairs in the run) into "
                << summary.shard_folder << "; rotation_prior_importer --input_path " << estimation.output_path
                << " merges the shards" << std::endl;
    } else if (summary.num_priors == 0) {
      std::cout << "No pairs need a rotation prior; the database is unchanged." << std::endl;
    } else {
      std::cout << "Wrote " << summary.num_priors << " rotation priors (source " << summary.source << ") into "
                << database_path << std::endl;
    }
  });
}

}  // namespace colmapx
