#include <iostream>

#include "plugin/commands/command_registry.h"
#include "plugin/commands/command_support.h"
#include "plugin/commands/option_registration.h"

namespace colmapx {

int RunPriorPairSelector(int argc, char** argv) {
  std::string database_path, input_path, output_path;
  PriorPairSelectionOptions selection;
  colmap::OptionManager options;
  options.AddRequiredOption("database_path", &database_path);
  options.AddDefaultOption("input_path", &input_path, "folder of sparse models (or one model); optional");
  options.AddRequiredOption("output_path", &output_path, "pair list: NAME1 NAME2 per line (matches_importer format)");
  AddPriorPairSelectionOptions(options, &selection);
  options.Parse(argc, argv);
  return RunCommandBody("prior_pair_selector", [&] {
    selection.Check();
    const size_t num_pairs = WritePriorPairList(database_path, input_path, output_path, selection).size();
    std::cout << "Selected " << num_pairs << " pairs for rotation priors: " << output_path << std::endl;
  });
}

}  // namespace colmapx
