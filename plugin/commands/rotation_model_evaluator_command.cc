#include <iostream>

#include "plugin/commands/network_command_registry.h"
#include "plugin/commands/command_support.h"
#include "plugin/commands/network_option_registration.h"

namespace colmapx {

int RunRotationModelEvaluator(int argc, char** argv) {
  std::string manifest_path, output_path;
  MethodComparisonOptions comparison;
  colmap::OptionManager options;
  options.AddRequiredOption("manifest", &manifest_path, "pairs.csv of panorama_pair_generator");
  options.AddRequiredOption("output_path", &output_path, "folder for table.md, table.csv, predictions.csv");
  AddMethodComparisonOptions(options, &comparison);
  options.Parse(argc, argv);
  return RunCommandBody("rotation_model_evaluator", [&] {
    comparison.Check();
    std::cout << CompareRotationMethods(manifest_path, output_path, comparison) << std::endl;
  });
}

}  // namespace colmapx
